//! `sagnac compensate SPEC RECORDING --out RATE`: the compensated rate
//! `ω′ = (u − S0·b′(T,Ṫ)) / S′(T,Ṫ)` (paper eq. 3 with eq. 7–8) of every sample, with the
//! compensator's per-sample flags, by the runtime's compensator (the same arithmetic the
//! generated `no_std` compensator runs, with its causal Ṫ estimator); for an IMU spec, ω′ and
//! f′ per axis ([`crate::steps::imu::compensate`]).

use std::fmt::Write as _;
use std::path::PathBuf;

use sagnac_runtime::compensator::Flags;
use sagnac_runtime::model::GyroModel;

use crate::args::{ColumnSel, DEG, DEG_H, OutputColumns, TemperatureColumn};
use crate::error::{Error, Result, writing};
use crate::io::columns::{Columns, load_columns};
use crate::io::{atomic, stdout};
use crate::number::fmt4;
use crate::spec::{load_spec, not_an_input};
use crate::steps::compensation::{compensate_all, compensator, error_vs_truth};

/// `sagnac compensate`'s arguments.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Output: CSV `t_s,rate_dps,flags` or .npy (rows of the same three values). `flags` is a bit set: \
1 temperature outside the calibrated range (clamped), 2 output at the range limit (saturated, \
not trusted), 4 scale-factor guard (S'/S0 outside 1 ± 5 %), 8 Ṫ estimator still warming up \
(the first --tdot-window seconds; Ṫ = 0 used).

With --rate-column (the table rate, deg/s) the summary also compares the uncompensated u/S0 and \
the compensated rate with the truth.

An IMU spec (one with `imu:`): the recording is what `sagnac sim` writes (t_s, gyro_x … accel_z, \
temp_c; by name in a CSV, by position in a .npy; every channel is compensated at temp_c). Each \
channel is compensated by its own thermal terms, then the triads' misalignment and scale \
factors are inverted and the gyros' g-sensitivity removed with the compensated specific force. \
Output: `t_s,rate_x_dps,rate_y_dps,rate_z_dps,f_x_m_s2,f_y_m_s2,f_z_m_s2,flags` (ω′ in deg/s, \
f′ in m/s², by axis); `flags` holds each channel's four bits above at bit 4c for channel c = \
gyro x, y, z, accel x, y, z (e.g. 2 << 12: accel x saturated). --output, --temperature, \
--temp-unit, --rate-column and --tdot-window are for a single gyro.

Exit codes: 0 ok, 1 bad input, 2 usage, 3 I/O failure.")]
pub struct Args {
    /// The (calibrated) gyro spec.
    spec: PathBuf,
    /// The recording (.csv or .npy).
    recording: PathBuf,
    /// Output file, .csv or .npy.
    #[arg(long)]
    out: PathBuf,
    #[command(flatten)]
    columns: OutputColumns,
    #[command(flatten)]
    temperature: TemperatureColumn,
    /// True-rate column (deg/s) for an error summary, e.g. rate_true_dps.
    #[arg(long)]
    rate_column: Option<ColumnSel>,
    /// Length of the causal Ṫ regression window, s (block means of 1 s; at most 256).
    #[arg(long, default_value_t = 120)]
    tdot_window: usize,
}

/// `--out` is `.npy` (true) or `.csv` (false).
fn is_npy(out: &std::path::Path) -> Result<bool> {
    let ext = out
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("csv") => Ok(false),
        Some("npy") => Ok(true),
        _ => Err(Error::Usage(format!(
            "--out {}: the file name must end in .csv or .npy",
            out.display()
        ))),
    }
}

fn csv_bytes(t: &[f64], rate: &[f64], flags: &[Flags]) -> Vec<u8> {
    let mut s = String::with_capacity(rate.len() * 40);
    s.push_str("t_s,rate_dps,flags\n");
    for ((t, w), f) in t.iter().zip(rate).zip(flags) {
        let _ = writeln!(s, "{t},{},{}", w * DEG, f.0);
    }
    s.into_bytes()
}

/// Compensate the recording into `--out`; print the summary.
pub fn run(args: Args) -> Result<()> {
    not_an_input(&args.out, &[&args.spec, &args.recording])?;
    let npy = is_npy(&args.out)?;
    let (checked, _) = load_spec(&args.spec)?;
    if checked.ir.imu.is_some() {
        if args.rate_column.is_some() {
            return Err(Error::Usage(
                "--rate-column is for a single gyro; an IMU recording is read by the column \
                 names `sagnac sim` writes"
                    .into(),
            ));
        }
        let (ir, rec) = (&checked.ir, &args.recording);
        return crate::steps::imu::compensate(ir, &args.spec, rec, &args.out, npy);
    }
    let model = checked.ir.model();
    // Without a thermal model the temperature is not used, so it is not read (any column
    // name is accepted and none is needed).
    let thermal = model.thermal.is_some();
    let mut wanted: Vec<(&str, &ColumnSel)> = vec![("output", &args.columns.output)];
    if thermal {
        wanted.push(("temperature", &args.temperature.temperature));
    }
    if let Some(r) = &args.rate_column {
        wanted.push(("rate", r));
    }
    let mut data = load_columns(&args.recording, &args.columns.time, &wanted)?;
    let unit = args.temperature.temp_unit;
    let temp: Vec<f64> = if thermal {
        data.cols.remove(1).iter().map(|v| unit.to_k(*v)).collect()
    } else {
        vec![f64::NAN; data.t.len()]
    };
    let mut comp = compensator(&model, data.dt, args.tdot_window).map_err(Error::Input)?;
    let (rate, flags) = compensate_all(&mut comp, &data.cols[0], &temp);
    let bytes = if npy {
        npy_bytes(&data.t, &rate, &flags).map_err(|e| Error::Io(format!("encoding .npy: {e}")))?
    } else {
        csv_bytes(&data.t, &rate, &flags)
    };
    atomic::write(&args.out, &bytes).map_err(|e| writing(&args.out, e))?;
    let mut text = summary(&model, &data, &rate, &flags);
    let _ = writeln!(text, "wrote {}", args.out.display());
    stdout::print(&text)
}

fn npy_bytes(t: &[f64], rate: &[f64], flags: &[Flags]) -> std::io::Result<Vec<u8>> {
    use npyz::WriterBuilder;
    let mut buf = Vec::new();
    {
        let mut w = npyz::WriteOptions::new()
            .default_dtype()
            .shape(&[t.len() as u64, 3])
            .writer(&mut buf)
            .begin_nd()?;
        for ((t, r), f) in t.iter().zip(rate).zip(flags) {
            w.push(t)?;
            w.push(&(r * DEG))?;
            w.push(&f64::from(f.0))?;
        }
        w.finish()?;
    }
    Ok(buf)
}

fn summary(model: &GyroModel, data: &Columns, rate: &[f64], flags: &[Flags]) -> String {
    let n = rate.len();
    let count = |f: Flags| flags.iter().filter(|x| x.contains(f)).count();
    let mut s = format!(
        "# compensated {n} samples at {} Hz; flagged: {} out of range, {} saturated, {} SF guard, {} Tdot warm-up\n",
        fmt4(1.0 / data.dt),
        count(Flags::OUT_OF_RANGE),
        count(Flags::SATURATED),
        count(Flags::SF_GUARD),
        count(Flags::TDOT_WARMUP),
    );
    if model.thermal.is_none() {
        s.push_str("the spec has no thermal model: rate = u/S0\n");
    }
    // cols: output, then the truth with --rate-column (the temperature is taken out).
    if let Some(truth) = data.cols.get(1) {
        let s0 = model.scale_factor_v_per_rad_s;
        let truth: Vec<f64> = truth.iter().map(|w| w / DEG).collect();
        let (raw, comp) = error_vs_truth(&data.cols[0], rate, flags, &truth, s0, data.dt);
        let _ = writeln!(
            s,
            "error vs the true rate over {} unflagged 100 s blocks: uncompensated u/S0 mean {} deg/h, rms {} deg/h; compensated mean {} deg/h, rms {} deg/h",
            raw.blocks,
            fmt4(raw.mean * DEG_H),
            fmt4(raw.rms * DEG_H),
            fmt4(comp.mean * DEG_H),
            fmt4(comp.rms * DEG_H)
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::repo_spec;

    #[test]
    fn summary_of_a_small_recording() {
        let model = sagnac_compiler::compile_file(&repo_spec("vg910q.yaml"))
            .unwrap()
            .ir
            .model();
        let s0 = model.scale_factor_v_per_rad_s;
        let n = 400;
        let truth_dps = vec![1.0; n];
        let data = Columns {
            t: (0..n).map(|i| i as f64).collect(),
            // Output of a perfect gyro at 1 deg/s, temperature at the reference.
            cols: vec![vec![s0 / DEG; n], truth_dps],
            dt: 1.0,
            gaps: Vec::new(),
        };
        let temp = vec![25.0 + crate::args::C0; n];
        let mut comp = compensator(&model, data.dt, 120).unwrap();
        let (rate, flags) = compensate_all(&mut comp, &data.cols[0], &temp);
        let s = summary(&model, &data, &rate, &flags);
        assert!(
            s.starts_with("# compensated 400 samples at 1.000 Hz; flagged:"),
            "{s}"
        );
        assert!(s.contains("error vs the true rate over"), "{s}");
    }

    #[test]
    fn output_files() {
        assert!(is_npy(std::path::Path::new("x.NPY")).unwrap());
        assert!(!is_npy(std::path::Path::new("x.csv")).unwrap());
        assert_eq!(
            is_npy(std::path::Path::new("x")).unwrap_err().exit_code(),
            2
        );
        let csv = csv_bytes(&[0.0, 0.5], &[0.0, 1.0 / DEG], &[Flags(0), Flags(8)]);
        let text = String::from_utf8(csv).unwrap();
        assert!(
            text.starts_with("t_s,rate_dps,flags\n0,0,0\n0.5,"),
            "{text}"
        );
        assert!(text.ends_with(",8\n"), "{text}");
        let npy = npy_bytes(&[0.0], &[0.0], &[Flags(2)]).unwrap();
        assert!(npy.starts_with(b"\x93NUMPY"));
    }
}
