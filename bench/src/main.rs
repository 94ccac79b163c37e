//! `sagnac-bench`: measures sagnac's speed against its error and prints Markdown sections of
//! BENCHMARKS.md. `bash bench/run.sh` runs every section and assembles the file.
//!
//! Sections: `machine`, `bi`, `sim`, `comp`, `oadev FILE.npy DT OUT.json`, `scale LABEL
//! [generic2]`. Timings are medians of [`timing::REPS`] runs of a fixed workload, wall clock.

mod bi;
mod comp;
mod oadev;
mod scale;
mod scenes;
mod sim;
mod timing;

use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let res = match args.first().map(String::as_str) {
        Some("machine") => timing::machine(),
        Some("bi") => bi::run(),
        Some("sim") => sim::run(),
        Some("comp") => comp::run(),
        Some("oadev") => oadev::run(&args[1..]),
        Some("scale") => scale::run(&args[1..]),
        _ => Err(
            "usage: sagnac-bench machine|bi|sim|comp|oadev FILE DT OUT|scale LABEL [generic2]"
                .to_owned(),
        ),
    };
    match res {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("sagnac-bench: {e}");
            ExitCode::FAILURE
        }
    }
}
