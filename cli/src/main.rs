//! `sagnac`: check gyro specs, simulate them, analyse recordings. A thin shell over the
//! `sagnac_cli` library, where the commands live and are tested.

use std::process::ExitCode;

use clap::Parser;
use sagnac_cli::Cli;

fn main() -> ExitCode {
    sagnac_cli::main_with(Cli::parse())
}
