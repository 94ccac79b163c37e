//! `sagnac check` (not implemented yet).

#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> u8 {
    eprintln!("error: `sagnac check` is not implemented yet");
    3
}
