//! `sagnac`: check gyro specs, simulate them, analyse recordings.

use std::process::ExitCode;

use clap::{Parser, Subcommand};

mod allan;
mod atomic;
mod calibrate;
mod check;
mod compare;
mod compensate;
mod demo;
mod gen_crate;
mod identify;
mod plan;
mod sim;

/// Exit codes: 0 success (warnings may be printed), 1 the input is wrong (a spec error,
/// a bad recording), 2 usage error (clap), 3 an I/O or internal failure.
#[derive(Parser)]
#[command(
    name = "sagnac",
    version,
    about = "Compile FOG error-model specs into simulators and compensators; analyse gyro recordings"
)]
#[command(propagate_version = true)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Check a gyro spec and print a summary of the checked model (engineering units and SI).
    Check(check::Args),
    /// Simulate a scene of a spec with the generic model; write CSV or .npy.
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
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    let code = match cli.command {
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
    };
    ExitCode::from(code)
}
