//! `sagnac sim SPEC --scene NAME [--seed S] [--duration D] --out FILE [--terms]`: the generic
//! model (the runtime's interpreter) over one scene, streamed to CSV or `.npy`.
//!
//! Memory does not depend on the duration: samples are simulated and written in chunks.
//! The file is written to a temporary name beside the target and renamed when complete, so
//! a failed or interrupted run never leaves a truncated file under the requested name.

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};

use sagnac_runtime::scene::{Sample, SceneSim};
use sagnac_runtime::simulator::Terms;

const CHUNK: usize = 1 << 16;
/// Runs shorter than this many samples finish too fast to need a progress bar.
const PROGRESS_MIN_SAMPLES: u64 = 2_000_000;

#[derive(clap::Args)]
pub struct Args {
    /// The gyro spec (YAML).
    spec: PathBuf,
    /// Scene to simulate (one of the spec's `scenes`).
    #[arg(long)]
    scene: String,
    /// Seed (default: the scene's seed).
    #[arg(long)]
    seed: Option<u64>,
    /// Duration in the spec language's units, e.g. `2h`, `2 h`, `7200 s` (default: the scene's).
    #[arg(long)]
    duration: Option<String>,
    /// Output file: `.csv` (header with units in the column names) or `.npy` (2-D f64 array,
    /// one row per sample, columns in the CSV order; `saturated` as 0.0/1.0).
    #[arg(long)]
    out: PathBuf,
    /// Also write each term's contribution (rate terms in deg/s, S in V/(deg/s)).
    #[arg(long)]
    terms: bool,
}

const DEG: f64 = 180.0 / std::f64::consts::PI;
const C0: f64 = 273.15;
const BASE_COLUMNS: [&str; 6] = [
    "t_s",
    "rate_true_dps",
    "temp_ambient_c",
    "temp_gyro_c",
    "u_v",
    "saturated",
];
const TERM_COLUMNS: [&str; 11] = [
    "quantization_dps",
    "arw_dps",
    "rrw_dps",
    "ramp_dps",
    "bias_instability_dps",
    "gauss_markov_dps",
    "bias_turn_on_dps",
    "bias_t_dps",
    "bias_tdot_dps",
    "scale_v_per_dps",
    "u_ideal_v",
];

fn row(s: &Sample, t: Option<&Terms>, out: &mut Vec<f64>) {
    out.clear();
    out.extend_from_slice(&[
        s.t_s,
        s.rate_true_rad_s * DEG,
        s.temp_ambient_k - C0,
        s.temp_gyro_k - C0,
        s.u_v,
        if s.saturated { 1.0 } else { 0.0 },
    ]);
    if let Some(t) = t {
        out.extend_from_slice(&[
            t.quantization * DEG,
            t.arw * DEG,
            t.rrw * DEG,
            t.ramp * DEG,
            t.bias_instability * DEG,
            t.gauss_markov * DEG,
            t.bias_turn_on * DEG,
            t.bias_t * DEG,
            t.bias_tdot * DEG,
            t.scale_v_per_rad_s / DEG,
            t.u_ideal_v,
        ]);
    }
}

enum Format {
    Csv,
    Npy,
}

enum Sink {
    Csv(BufWriter<File>),
    Npy(npyz::NpyWriter<f64, BufWriter<File>>),
}

impl Sink {
    fn write_row(&mut self, values: &[f64]) -> std::io::Result<()> {
        match self {
            Sink::Csv(w) => {
                for (i, v) in values.iter().enumerate() {
                    if i > 0 {
                        w.write_all(b",")?;
                    }
                    // Shortest representation that round-trips the f64 exactly.
                    write!(w, "{v}")?;
                }
                w.write_all(b"\n")
            }
            Sink::Npy(w) => values.iter().try_for_each(|v| w.push(v)),
        }
    }

    fn finish(self) -> std::io::Result<()> {
        match self {
            Sink::Csv(mut w) => {
                w.flush()?;
                w.into_inner().map_err(|e| e.into_error())?.sync_all()
            }
            Sink::Npy(w) => w.finish(),
        }
    }
}

/// Parse `--duration` with the spec language; it must be a positive time.
fn parse_duration(src: &str) -> Result<f64, String> {
    let value =
        sagnac_compiler::expr::parse_value(src).map_err(|e| format!("--duration `{src}`: {e}"))?;
    let q = value.as_quantity().ok_or_else(|| {
        format!(
            "--duration `{src}`: expected a time such as `2 h`, found a {}",
            value.kind()
        )
    })?;
    let time = sagnac_compiler::expr::dim_of("s").map_err(|e| e.to_string())?;
    if q.dim != time {
        return Err(format!(
            "--duration `{src}`: expected a time such as `2 h` or `7200 s`, found dimension {}",
            q.dim
        ));
    }
    if !(q.value > 0.0 && q.value.is_finite()) {
        return Err(format!("--duration `{src}`: must be positive"));
    }
    Ok(q.value)
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

pub fn run(args: Args) -> u8 {
    match run_inner(&args) {
        Ok(()) => 0,
        Err((code, msg)) => {
            if !msg.is_empty() {
                eprintln!("error: {msg}");
            }
            code
        }
    }
}

fn run_inner(args: &Args) -> Result<(), (u8, String)> {
    let format = match args
        .out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("csv") => Format::Csv,
        Some("npy") => Format::Npy,
        _ => {
            return Err((
                2,
                format!(
                    "--out {}: the file name must end in .csv or .npy",
                    args.out.display()
                ),
            ));
        }
    };
    if same_file(&args.spec, &args.out) {
        return Err((
            1,
            format!(
                "--out {} is the spec file itself; refusing to overwrite it",
                args.out.display()
            ),
        ));
    }
    let checked = match sagnac_compiler::compile_file(&args.spec) {
        Ok(c) => c,
        Err(d) => {
            eprint!("{}", d.render(std::io::stderr().is_terminal()));
            return Err((1, String::new()));
        }
    };
    if !checked.warnings.is_empty() {
        eprint!(
            "{}",
            checked.warnings.render(std::io::stderr().is_terminal())
        );
    }
    let ir = &checked.ir;
    let Some(scene) = ir.scene(&args.scene) else {
        let names: Vec<&str> = ir.scene_names().collect();
        let list = if names.is_empty() {
            "the spec has no scenes".to_string()
        } else {
            format!("scenes: {}", names.join(", "))
        };
        return Err((
            1,
            format!(
                "no scene `{}` in {} ({list})",
                args.scene,
                args.spec.display()
            ),
        ));
    };
    let duration = args
        .duration
        .as_deref()
        .map(parse_duration)
        .transpose()
        .map_err(|e| (1, e))?;
    let model = ir.model();
    let mut sim = SceneSim::new(&model, &scene, args.seed, duration)
        .map_err(|e| (1, format!("cannot simulate: {e}")))?;

    let columns: Vec<&str> = BASE_COLUMNS
        .iter()
        .chain(if args.terms {
            TERM_COLUMNS.iter()
        } else {
            [].iter()
        })
        .copied()
        .collect();
    let dir = args
        .out
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let file_name = args
        .out
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{file_name}.tmp-{}", std::process::id()));
    let io_err = |e: std::io::Error| (3, format!("writing {}: {e}", tmp.display()));

    let result = (|| {
        let file = BufWriter::new(File::create(&tmp)?);
        let mut sink = match format {
            Format::Csv => {
                let mut w = file;
                writeln!(w, "{}", columns.join(","))?;
                Sink::Csv(w)
            }
            Format::Npy => {
                use npyz::WriterBuilder;
                let w = npyz::WriteOptions::new()
                    .default_dtype()
                    .shape(&[sim.len(), columns.len() as u64])
                    .writer(file)
                    .begin_nd()?;
                Sink::Npy(w)
            }
        };
        let bar = if sim.len() >= PROGRESS_MIN_SAMPLES && std::io::stderr().is_terminal() {
            indicatif::ProgressBar::new(sim.len())
        } else {
            indicatif::ProgressBar::hidden()
        };
        let mut samples = vec![Sample::default(); CHUNK];
        let mut terms = vec![Terms::default(); if args.terms { CHUNK } else { 0 }];
        let mut values = Vec::with_capacity(columns.len());
        // Output is bit-identical for any thread count (one random stream per term).
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        loop {
            let n = if args.terms {
                sim.fill_terms(&mut samples, &mut terms)
            } else {
                sim.fill_parallel(&mut samples, threads)
            };
            if n == 0 {
                break;
            }
            for (i, sample) in samples[..n].iter().enumerate() {
                row(sample, terms.get(i), &mut values);
                sink.write_row(&values)?;
            }
            bar.inc(n as u64);
        }
        bar.finish_and_clear();
        sink.finish()
    })();
    if let Err(e) = result {
        let _ = std::fs::remove_file(&tmp);
        return Err(io_err(e));
    }
    std::fs::rename(&tmp, &args.out).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        (
            3,
            format!("renaming {} to {}: {e}", tmp.display(), args.out.display()),
        )
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn durations_in_the_spec_language() {
        assert_eq!(parse_duration("2h").unwrap(), 7200.0);
        assert_eq!(parse_duration("2 h").unwrap(), 7200.0);
        assert_eq!(parse_duration("7200 s").unwrap(), 7200.0);
        assert!(parse_duration("2 V").is_err());
        assert!(parse_duration("-1 s").is_err());
        assert!(parse_duration("h h (").is_err());
    }
}
