//! `sagnac export`: the spec in another tool's terms (today: a MATLAB `imuSensor` script).

use std::path::PathBuf;

use crate::error::{Error, Result, writing};
use crate::io::atomic;

/// `sagnac export`'s arguments.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  sagnac export --matlab spec/imu_triad.yaml\n  \
sagnac export --matlab spec/imu_triad.yaml --out imu_triad.m\n\n\
The script builds `imu = imuSensor(...)` from gyroparams/accelparams (every value in SI) and \
lists in comments the spec's terms imuSensor cannot express."
)]
pub struct Args {
    /// The spec (YAML).
    pub spec: PathBuf,
    /// Write a MATLAB script (the only format so far).
    #[arg(long, required = true)]
    pub matlab: bool,
    /// Write the script to this file (atomically) instead of standard output.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Check the spec and write the script.
pub fn run(args: Args) -> Result<()> {
    let checked = crate::spec::compile_file(&args.spec).map_err(|d| {
        eprint!("{}", d.render_plain());
        Error::Diagnosed { unreadable: false }
    })?;
    if !checked.warnings.is_empty() {
        eprint!("{}", checked.warnings.render_plain());
    }
    let script = sagnac_compiler::export::matlab(&checked.ir);
    match &args.out {
        Some(out) => {
            let read: Vec<&std::path::Path> =
                checked.ir.files_read.iter().map(|p| p.as_path()).collect();
            crate::spec::not_an_input(out, &read)?;
            atomic::write(out, script.as_bytes()).map_err(|e| writing(out, e))
        }
        None => {
            print!("{script}");
            Ok(())
        }
    }
}
