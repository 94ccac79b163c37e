//! `sagnac sim` (not implemented yet).

#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> u8 {
    eprintln!("error: `sagnac sim` is not implemented yet");
    3
}
