//! `sagnac allan` (not implemented yet).

#[derive(clap::Args)]
pub struct Args {}

pub fn run(_args: Args) -> u8 {
    eprintln!("error: `sagnac allan` is not implemented yet");
    3
}
