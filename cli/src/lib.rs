//! `sagnac`: check gyro specs, simulate them, analyse recordings — the command line as a
//! library, so every command is a function that returns its [`Error`] (with the exit code)
//! and can be tested without the binary.
//!
//! Layout: [`commands`] (one module per subcommand; they never import each other), and what
//! they share: [`campaign`] (the Monte-Carlo engine), [`steps`] (the loop's steps and reports), [`summary`] (a checked spec in
//! engineering units), [`io`] (recordings, checked columns, atomic writes, plots), [`args`]
//! (flattened argument groups), [`spec`] (loading specs, input guards), [`number`] (the
//! number formatter) and [`error`].

pub mod args;
pub mod campaign;
pub mod commands;
pub mod error;
pub mod io;
pub mod number;
pub mod spec;
pub mod steps;
pub mod summary;
#[cfg(test)]
mod testing;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

pub use error::Error;

use commands::{
    allan, calibrate, check, compare, compensate, demo, export, gen_crate, identify, mc, plan, sim,
};

/// Exit codes: 0 success (warnings may be printed), 1 the input is wrong (a spec error,
/// a bad recording), 2 usage error (clap), 3 an I/O or internal failure.
#[derive(Parser, Debug)]
#[command(
    name = "sagnac",
    version,
    about = "Compile FOG error-model specs into simulators and compensators; analyse gyro recordings"
)]
#[command(propagate_version = true)]
pub struct Cli {
    /// The subcommand.
    #[command(subcommand)]
    pub command: Command,
    /// Let a spec's CSV profiles be read from outside the spec's folder (by default a spec
    /// reads only files inside its own folder).
    #[arg(long, global = true)]
    pub allow_outside_spec_dir: bool,
}

/// The subcommands.
#[derive(Subcommand, Debug)]
pub enum Command {
    /// Check a gyro spec and print a summary of the checked model (engineering units and SI).
    Check(check::Args),
    /// Simulate a scene of a spec (its plan, or --full the whole model); write CSV or .npy.
    Sim(sim::Args),
    /// Allan deviation (and friends) of a recording, with confidence intervals.
    Allan(allan::Args),
    /// Write a standalone crate with the spec's specialised simulator and compensator.
    Gen(gen_crate::Args),
    /// Fit the thermal model (S0, ΔS_T, ΔS_Ṫ, b_T, b_Ṫ) to a chamber recording; write the spec.
    Calibrate(calibrate::Args),
    /// Identify the noise terms (Q, N, B, K, R) of a static recording; write them into a spec.
    Identify(identify::Args),
    /// Compensate a recording with a spec's thermal model: rate and per-sample flags.
    Compensate(compensate::Args),
    /// Compare a recording with the spec's simulation: averages, Allan curves, verdicts.
    Compare(compare::Args),
    /// The whole loop on the bundled VG910Q spec: simulate, identify, calibrate, compensate, compare.
    Demo(demo::Args),
    /// Plan a scene: which terms it needs, which fold or drop, and the predicted error.
    Plan(plan::Args),
    /// A Monte-Carlo campaign over units and runs (all cores, shardable across machines).
    Mc(mc::Args),
    /// Export the spec for another tool: `--matlab` writes an imuSensor script.
    Export(export::Args),
}

/// Run one command.
pub fn run(command: Command) -> error::Result<()> {
    match command {
        Command::Check(a) => check::run(a),
        Command::Sim(a) => sim::run(a),
        Command::Allan(a) => allan::run(a),
        Command::Gen(a) => gen_crate::run(a),
        Command::Calibrate(a) => calibrate::run(a),
        Command::Identify(a) => identify::run(a),
        Command::Compensate(a) => compensate::run(a),
        Command::Compare(a) => compare::run(a),
        Command::Demo(a) => demo::run(a),
        Command::Plan(a) => plan::run(a),
        Command::Mc(a) => mc::run(a),
        Command::Export(a) => export::run(a),
    }
}

/// The whole program: run the parsed command, report its error, return the exit code.
pub fn main_with(cli: Cli) -> ExitCode {
    io::signals::install();
    io::guard::begin(cli.allow_outside_spec_dir);
    error::exit(run(cli.command))
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    #[test]
    fn the_command_line_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn usage_errors_are_clap_errors() {
        let e = Cli::try_parse_from(["sagnac", "sim", "spec.yaml"]).unwrap_err();
        assert_eq!(e.exit_code(), 2);
    }
}
