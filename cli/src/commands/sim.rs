//! `sagnac sim SPEC --scene NAME [--seed S] [--duration D] --out FILE [--terms] [--full]
//! [--threads N]`: the scene's plan (the planner's pruned model within the scene's budget,
//! as `sagnac plan` reports it; `--full` for the spec's whole model) run by the runtime's
//! batch interpreter, streamed to CSV or `.npy`.
//!
//! Memory does not depend on the duration: samples are simulated and written in chunks; a
//! `.npy` chunk is written as its little-endian bytes at once (no per-value calls). Output
//! is bit-identical for any `--threads` (each noise term has its own random stream).
//! The file is written to a temporary name beside the target and renamed when complete, so
//! a failed or interrupted run never leaves a truncated file under the requested name.

use std::fs::File;
use std::io::{BufWriter, IsTerminal, Write};
use std::path::{Path, PathBuf};

use sagnac_runtime::model::{GyroModel, Scene};
use sagnac_runtime::scene::{Sample, SceneSim};
use sagnac_runtime::simulator::Terms;

use sagnac_compiler::plan;

use crate::args::{C0, DEG};
use crate::error::{Error, Result};
use crate::io::atomic;
use crate::spec;

/// Samples per fill call of `--terms` (one thread; the parallel run writes the pipeline's
/// own chunks).
const CHUNK: usize = 1 << 16;
/// Runs shorter than this many samples finish too fast to need a progress bar.
const PROGRESS_MIN_SAMPLES: u64 = 2_000_000;

/// `sagnac sim`'s arguments.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Examples:
  sagnac sim spec/vg910q.yaml --scene static_day --out sd.npy
  sagnac sim spec/vg910q.yaml --scene static_day --duration 1h --full --out sd_full.csv
  sagnac sim spec/vg910q.yaml --scene ins_flight --threads 1 --terms --out flight.csv
  sagnac sim spec/imu_triad.yaml --scene calibration --out cal.npy

By default the scene's plan runs: the model `sagnac plan` reports, within the scene's budget \
(slow bias-instability sections updated every k samples, terms below the budget folded or \
dropped). --full runs the spec's whole model. The samples are the same for any --threads.

An IMU spec (one with `imu:`) writes t_s, gyro_x … accel_z (each channel's output) and temp_c; \
its scenes run whole (no --duration, --terms or --full).

Exit codes: 0 ok, 1 bad input, 2 usage, 3 I/O failure.")]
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
    /// Simulate the spec's whole model instead of the scene's plan (every bias-instability
    /// section every sample; slower, the reference).
    #[arg(long)]
    full: bool,
    /// Threads for the noise generators (default: all cores); the samples do not depend on it.
    #[arg(long, value_parser = clap::value_parser!(u32).range(1..=256))]
    threads: Option<u32>,
}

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

enum Sink<'f> {
    Csv(BufWriter<&'f mut File>),
    /// Raw `<f8` rows after the header; `bytes` collects one chunk.
    Npy {
        w: BufWriter<&'f mut File>,
        bytes: Vec<u8>,
    },
}

impl Sink<'_> {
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
            Sink::Npy { bytes, .. } => {
                values
                    .iter()
                    .for_each(|v| bytes.extend_from_slice(&v.to_le_bytes()));
                Ok(())
            }
        }
    }

    /// End of a chunk: hand the collected bytes to the file.
    fn flush_chunk(&mut self) -> std::io::Result<()> {
        if let Sink::Npy { w, bytes } = self {
            w.write_all(bytes)?;
            bytes.clear();
        }
        Ok(())
    }

    fn finish(mut self) -> std::io::Result<()> {
        self.flush_chunk()?;
        match self {
            Sink::Csv(mut w) | Sink::Npy { mut w, .. } => w.flush(),
        }
    }
}

/// The NPY 1.0 header of a C-order `<f8` array `rows × cols`: magic, version, header length,
/// the dict padded with spaces to a 64-byte boundary, newline. Written by hand (not npyz's
/// writer) so the rows can follow as raw bytes, chunk by chunk.
fn npy_header(rows: u64, cols: usize) -> Vec<u8> {
    let dict = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({rows}, {cols}), }}");
    let unpadded = 10 + dict.len() + 1;
    let len = unpadded.div_ceil(64) * 64 - 10;
    let mut h = b"\x93NUMPY\x01\x00".to_vec();
    h.extend_from_slice(&(len as u16).to_le_bytes());
    h.extend_from_slice(dict.as_bytes());
    h.resize(10 + len - 1, b' ');
    h.push(b'\n');
    h
}

/// Parse `--duration` with the spec language; it must be a positive time.
fn parse_duration(src: &str) -> Result<f64, String> {
    crate::args::parse_time("--duration", src)
}

fn out_format(out: &Path) -> Result<Format> {
    match out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .as_deref()
    {
        Some("csv") => Ok(Format::Csv),
        Some("npy") => Ok(Format::Npy),
        _ => Err(Error::Usage(format!(
            "--out {}: the file name must end in .csv or .npy",
            out.display()
        ))),
    }
}

/// The checked spec, its warnings printed.
fn compiled(spec: &Path) -> Result<sagnac_compiler::Checked> {
    let checked = crate::spec::compile_file(spec).map_err(|d| {
        eprint!("{}", d.render(std::io::stderr().is_terminal()));
        Error::Diagnosed { unreadable: false }
    })?;
    if !checked.warnings.is_empty() {
        eprint!(
            "{}",
            checked.warnings.render(std::io::stderr().is_terminal())
        );
    }
    Ok(checked)
}

/// The model to simulate (the scene's plan unless `--full`) and the scene, with `--duration`.
fn model_and_scene(
    args: &Args,
    ir: &sagnac_compiler::Ir,
    duration: Option<f64>,
) -> Result<(GyroModel, Scene)> {
    let Some(mut scene) = ir.scene(&args.scene) else {
        return Err(crate::spec::no_scene(&args.scene, &args.spec, ir));
    };
    if let Some(d) = duration {
        scene.duration_s = d;
    }
    // A scene too short to plan (under 4 samples) has nothing to save: the whole model runs,
    // and the scene driver says what is wrong if it cannot run at all.
    if args.full || plan::scene_samples(&scene).is_err() {
        return Ok((ir.model(), scene));
    }
    let budget = plan::scene_budget(ir, &args.scene).unwrap_or_default();
    let p = plan::plan(&ir.model(), &scene, budget)
        .map_err(|e| Error::Input(format!("cannot plan scene `{}`: {e}", args.scene)))?;
    Ok((p.pruned, scene))
}

/// Simulate and stream the samples into `file`.
fn stream(
    args: &Args,
    format: &Format,
    sim: &mut SceneSim,
    file: &mut File,
) -> std::io::Result<()> {
    let columns: Vec<&str> = BASE_COLUMNS
        .iter()
        .chain(if args.terms {
            TERM_COLUMNS.iter()
        } else {
            [].iter()
        })
        .copied()
        .collect();
    let file = BufWriter::new(file);
    let mut sink = match format {
        Format::Csv => {
            let mut w = file;
            writeln!(w, "{}", columns.join(","))?;
            Sink::Csv(w)
        }
        Format::Npy => {
            let mut w = file;
            w.write_all(&npy_header(sim.len(), columns.len()))?;
            Sink::Npy {
                w,
                bytes: Vec::with_capacity(CHUNK * columns.len() * 8),
            }
        }
    };
    let bar = if sim.len() >= PROGRESS_MIN_SAMPLES && std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(sim.len())
    } else {
        indicatif::ProgressBar::hidden()
    };
    let mut samples = vec![Sample::default(); if args.terms { CHUNK } else { 0 }];
    let mut terms = vec![Terms::default(); if args.terms { CHUNK } else { 0 }];
    let mut values = Vec::with_capacity(columns.len());
    // Output is bit-identical for any thread count (one random stream per term).
    let threads = args.threads.map_or_else(
        || std::thread::available_parallelism().map_or(1, |n| n.get()),
        |t| t as usize,
    );
    if !args.terms {
        // One pipeline for the whole run: the rows of a chunk are written while the other
        // threads generate the next.
        sim.run_parallel(threads, |chunk| {
            for sample in chunk {
                row(sample, None, &mut values);
                sink.write_row(&values)?;
            }
            bar.inc(chunk.len() as u64);
            sink.flush_chunk()
        })?;
    } else {
        loop {
            let n = sim.fill_terms(&mut samples, &mut terms);
            if n == 0 {
                break;
            }
            for (i, sample) in samples[..n].iter().enumerate() {
                row(sample, terms.get(i), &mut values);
                sink.write_row(&values)?;
            }
            sink.flush_chunk()?;
            bar.inc(n as u64);
        }
    }
    bar.finish_and_clear();
    sink.finish()
}

/// Simulate the scene into `--out`, atomically.
pub fn run(args: Args) -> Result<()> {
    let format = out_format(&args.out)?;
    if spec::same_file(&args.spec, &args.out) {
        return Err(Error::Input(format!(
            "--out {} is the spec file itself; refusing to overwrite it",
            args.out.display()
        )));
    }
    let duration = args
        .duration
        .as_deref()
        .map(parse_duration)
        .transpose()
        .map_err(Error::Input)?;
    let checked = compiled(&args.spec)?;
    if checked.ir.imu.is_some() {
        if args.duration.is_some() || args.terms || args.full {
            return Err(Error::Usage(
                "--duration, --terms and --full are for a single-gyro spec; an IMU scene runs \
                 whole with every term"
                    .into(),
            ));
        }
        let npy = matches!(format, Format::Npy);
        let (ir, seed) = (&checked.ir, args.seed);
        return crate::steps::imu::simulate(ir, &args.spec, &args.scene, seed, &args.out, npy);
    }
    let (model, scene) = model_and_scene(&args, &checked.ir, duration)?;
    let mut sim = SceneSim::new(&model, &scene, args.seed, duration)
        .map_err(|e| Error::Input(format!("cannot simulate: {e}")))?;
    atomic::write_with(&args.out, |f| stream(&args, &format, &mut sim, f))
        .map_err(|e| crate::error::writing(&args.out, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn output_formats() {
        assert!(matches!(out_format(Path::new("a.CSV")), Ok(Format::Csv)));
        assert!(matches!(out_format(Path::new("a.npy")), Ok(Format::Npy)));
        assert_eq!(out_format(Path::new("a.txt")).err().unwrap().exit_code(), 2);
    }

    #[test]
    fn rows_in_engineering_units() {
        let s = Sample {
            t_s: 1.0,
            rate_true_rad_s: std::f64::consts::PI,
            temp_ambient_k: C0,
            temp_gyro_k: C0 + 1.0,
            u_v: 0.5,
            saturated: true,
        };
        let mut v = Vec::new();
        row(&s, None, &mut v);
        let want = [1.0, 180.0, 0.0, 1.0, 0.5, 1.0];
        assert!(
            v.iter().zip(want).all(|(a, b)| (a - b).abs() < 1e-9),
            "{v:?}"
        );
    }

    #[test]
    fn npy_header_is_aligned_and_readable() {
        let mut bytes = npy_header(3, 2);
        assert_eq!(bytes.len() % 64, 0);
        for v in [1.0f64, 2.0, 3.0, 4.0, 5.0, -6.5] {
            bytes.extend_from_slice(&v.to_le_bytes());
        }
        let npy = npyz::NpyFile::new(&bytes[..]).unwrap();
        assert_eq!(npy.shape(), &[3, 2]);
        let v: Vec<f64> = npy.into_vec().unwrap();
        assert_eq!(v, [1.0, 2.0, 3.0, 4.0, 5.0, -6.5]);
    }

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
