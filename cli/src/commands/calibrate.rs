//! `sagnac calibrate SPEC RECORDING --out CALIBRATED.yaml`: fit the thermal model (S0, ΔS_T
//! cubic, ΔS_Ṫ linear, b_T cubic, b_Ṫ linear) to a thermal-chamber / rate-table recording and
//! write the spec with the fitted values and their standard errors.

use std::path::{Path, PathBuf};

use sagnac_compiler::emit;
use sagnac_compiler::writeback::from_analysis::thermal_fit;
use sagnac_runtime::calibrate::{self, CalibError, Options, Raw, Recording, Samples};

use crate::args::{ColumnSel, OutputColumns, RateUnit, TempUnit, TemperatureColumn};
use crate::error::{Error, Result, writing};
use crate::io::columns::load_columns;
use crate::io::recording::NpyRows;
use crate::io::row_checks::RowChecks;
use crate::io::{atomic, stdout};
use crate::spec::{file_name, load_spec, not_an_input};
use crate::steps::thermal::report;

/// `sagnac calibrate`'s arguments.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Recording: CSV with a header (or .npy with the columns as indices) holding time, table rate, \
gyro output and gyro temperature; the defaults are the names `sagnac sim` writes. Samples at \
the output range (|u| ≥ S0·range) are left out of the fit, as are samples within --settle \
seconds of a change of the table rate.

Standard errors come from the spec's noise model (bias instability and rate random walk \
correlate the residual over hours; a white-noise formula would be far too optimistic). Run \
`sagnac identify` on a static recording first if the spec's noise section is not measured.

An IMU spec (one with `imu:`): the recording is what `sagnac sim` writes for the scene \
given by --scene (default: the spec's one scene with a built-in `profile:`); each dwell's known \
rate and specific force come from that scene. Fitted: both triads' scale factors, misalignment \
and biases, and the gyros' g-sensitivity, with standard errors from the dwell scatter; --out \
writes them with `std_err`.

Exit codes: 0 ok, 1 bad input or the data cannot be calibrated (the message says what to \
record), 2 usage, 3 I/O failure.")]
pub struct Args {
    /// The gyro spec (its datasheet scale factor and range, thermal reference, noise model).
    spec: PathBuf,
    /// The recording (.csv or .npy).
    recording: PathBuf,
    /// Write the calibrated spec here (the input spec is never overwritten).
    #[arg(long)]
    out: Option<PathBuf>,
    #[command(flatten)]
    columns: OutputColumns,
    /// Table-rate column.
    #[arg(long, default_value = "rate_true_dps")]
    rate: ColumnSel,
    #[command(flatten)]
    temperature: TemperatureColumn,
    /// Unit of the table-rate column.
    #[arg(long, value_enum, default_value_t = RateUnit::DegS)]
    rate_unit: RateUnit,
    /// Savitzky–Golay window for Ṫ in samples (odd, ≥ 3); default: the MSE-optimal rule.
    #[arg(long)]
    window: Option<usize>,
    /// Leave out samples within this many seconds of a table-rate change.
    #[arg(long, default_value_t = 0.0)]
    settle: f64,
    /// An IMU spec: the recorded scene (default: its one scene with a built-in `profile:`).
    #[arg(long)]
    scene: Option<String>,
    /// Fit without the Ṫ terms (to see what they are worth; not for production).
    #[arg(long)]
    no_tdot: bool,
    /// Standard errors from the residual as if it were white (ignores the spec's noise model).
    #[arg(long)]
    white_se: bool,
}

/// `--window` as a half width (None: the MSE rule).
fn half_width(window: Option<usize>) -> Result<Option<usize>> {
    match window {
        Some(l) if l >= 3 && l % 2 == 1 => Ok(Some(l / 2)),
        Some(l) => Err(Error::Input(format!(
            "--window {l}: the window must be an odd number of samples ≥ 3"
        ))),
        None => Ok(None),
    }
}

/// The fit gave a model the checker refuses: almost always a unit or a
/// sign of the recording, so say which flags change them — the input is wrong (exit 1), not
/// the tool.
fn implausible(
    shown: &str,
    args: &Args,
    cal: &calibrate::Calibration,
    s0_datasheet: f64,
    why: &str,
) -> Error {
    let first = why
        .lines()
        .map(str::trim)
        .find(|l| l.starts_with("error"))
        .unwrap_or("")
        .trim_start_matches("error: ");
    let ratio = cal.scale_factor.value / s0_datasheet;
    let mut hints = Vec::new();
    if args.rate_unit == RateUnit::DegS {
        hints.push("is the table rate in rad/s? add --rate-unit rad/s");
    }
    if args.temperature.temp_unit == crate::args::TempUnit::DegC {
        hints.push("is the temperature in K? add --temp-unit k");
    }
    if ratio < 0.0 {
        hints.push("the fitted scale factor has the opposite sign of the datasheet's: is the output inverted?");
    }
    Error::Input(format!(
        "{shown}: the fitted thermal model is implausible (fitted S0 = {:.4} × the datasheet's; \
         the calibrated spec would not check: {first}). Usually a unit or a sign of the \
         recording is wrong: {}",
        ratio,
        hints.join("; ")
    ))
}

fn calib_err(shown: &str, e: CalibError) -> Error {
    match e {
        CalibError::Input(m) => Error::Input(format!("{shown}: {m}")),
        CalibError::Inseparable { message, .. } => Error::Input(format!("{shown}: {message}")),
    }
}

/// The columns the fit reads, in [`Samples::read`]'s order.
fn wanted(args: &Args) -> [(&'static str, &ColumnSel); 4] {
    [
        ("time", &args.columns.time),
        ("rate", &args.rate),
        ("output", &args.columns.output),
        ("temperature", &args.temperature.temperature),
    ]
}

/// A CSV recording: loaded into memory (the columns, checked), then fitted.
fn fit_in_memory(args: &Args, opts: &Options, shown: &str) -> Result<calibrate::Calibration> {
    // Refuse before loading when the columns cannot fit (12 h at 1 kHz once aborted
    // after 28 s).
    crate::io::memory::ensure(
        shown,
        "calibrating",
        crate::io::recording::rows_at_most(&args.recording)?,
        calibrate::BYTES_PER_SAMPLE,
    )?;
    let w = wanted(args);
    let mut data = load_columns(&args.recording, w[0].1, &w[1..])?;
    // Units converted in place: no second copy of a long record.
    let k_rate = args.rate_unit.to_rad_s();
    data.cols[0].iter_mut().for_each(|v| *v *= k_rate);
    let unit = args.temperature.temp_unit;
    data.cols[2].iter_mut().for_each(|v| *v = unit.to_k(*v));
    let rec = Recording {
        t_s: &data.t,
        rate_rad_s: &data.cols[0],
        u_v: &data.cols[1],
        temp_k: &data.cols[2],
    };
    calibrate::calibrate(&rec, opts).map_err(|e| calib_err(shown, e))
}

/// Rows per read of the checking pass.
const CHECK_ROWS: usize = 1 << 16;

/// A `.npy` recording: read again for every pass of the fit, never held (memory independent
/// of the record length); checked first as [`load_columns`] checks a table.
fn fit_streamed(args: &Args, opts: &Options, shown: &str) -> Result<calibrate::Calibration> {
    let w = wanted(args);
    let mut rows = NpyRows::open(&args.recording, &w)?;
    let names = w
        .iter()
        .map(|(what, sel)| {
            let name = match sel {
                ColumnSel::Index(i) => i.to_string(),
                ColumnSel::Name(n) => n.clone(),
            };
            (what.to_string(), name)
        })
        .collect();
    let mut checks = RowChecks::new(names, true);
    let mut raw = Raw::default();
    let n = rows.rows();
    let mut a = 0;
    while a < n {
        let len = CHECK_ROWS.min(n - a);
        let mut cols = raw.columns_mut();
        rows.read(a, len, &mut cols)?;
        for i in 0..len {
            checks.push(&[raw.t_s[i], raw.rate_rad_s[i], raw.u_v[i], raw.temp_k[i]]);
        }
        a += len;
    }
    checks.finish(shown, |i| format!("{shown}: row {i}"))?;
    let mut src = NpySamples {
        rows,
        k_rate: args.rate_unit.to_rad_s(),
        unit: args.temperature.temp_unit,
        failed: None,
    };
    let fit = calibrate::calibrate_samples(&mut src, opts);
    if let Some(e) = src.failed {
        return Err(e);
    }
    fit.map_err(|e| calib_err(shown, e))
}

/// The four columns of a `.npy` recording by ranges, in SI units; the first read error kept
/// (the fit sees only that it failed) for its exit code.
struct NpySamples {
    rows: NpyRows,
    k_rate: f64,
    unit: TempUnit,
    failed: Option<Error>,
}

impl Samples for NpySamples {
    fn samples(&self) -> usize {
        self.rows.rows()
    }
    fn read(
        &mut self,
        start: usize,
        len: usize,
        out: &mut Raw,
    ) -> std::result::Result<(), CalibError> {
        if let Err(e) = self.rows.read(start, len, &mut out.columns_mut()) {
            let m = e.message().unwrap_or("read failed").to_string();
            self.failed.get_or_insert(e);
            return Err(CalibError::Input(m));
        }
        out.rate_rad_s.iter_mut().for_each(|v| *v *= self.k_rate);
        let unit = self.unit;
        out.temp_k.iter_mut().for_each(|v| *v = unit.to_k(*v));
        Ok(())
    }
}

/// Fit the thermal model; print the report, write the calibrated spec with `--out`.
pub fn run(args: Args) -> Result<()> {
    if let Some(out) = &args.out {
        not_an_input(out, &[&args.spec, &args.recording])?;
    }
    let (checked, src) = load_spec(&args.spec)?;
    if checked.ir.imu.is_some() {
        if args.window.is_some() || args.no_tdot || args.white_se {
            return Err(Error::Usage(
                "--window, --no-tdot and --white-se are for a single gyro's thermal fit; an \
                 IMU's fit takes its standard errors from the dwell scatter"
                    .into(),
            ));
        }
        return crate::steps::imu::calibrate(crate::steps::imu::CalibrateIn {
            spec: &args.spec,
            src: &src,
            ir: &checked.ir,
            recording: &args.recording,
            scene: args.scene.as_deref(),
            out: args.out.as_deref(),
            settle_s: args.settle,
        });
    }
    let model = checked.ir.model();
    let half_width = half_width(args.window)?;
    let (t_ref, tau_warmup, has_thermal) = match &model.thermal {
        Some(th) => (th.t_ref_k, th.tau_warmup_s, true),
        None => (25.0 + crate::args::C0, 600.0, false),
    };
    let s0 = model.scale_factor_v_per_rad_s;
    let opts = Options {
        s0,
        u_max: Some(s0.abs() * model.range_rad_s),
        t_ref_k: t_ref,
        half_width,
        tdot_terms: !args.no_tdot,
        noise: (!args.white_se).then(|| model.noise.clone()),
        settle_s: args.settle,
    };
    let shown = args.recording.display().to_string();
    let cal = if crate::io::recording::is_npy(&args.recording) {
        fit_streamed(&args, &opts, &shown)?
    } else {
        fit_in_memory(&args, &opts, &shown)?
    };
    stdout::print(&report(&shown, &cal))?;
    if let Some(out) = &args.out {
        let fit = thermal_fit(&cal, tau_warmup);
        let note = format!(
            "fitted by sagnac calibrate from {}",
            file_name(&args.recording)
        );
        let edits = emit::thermal_edits(&fit, has_thermal, &note);
        let base = args.spec.parent().unwrap_or(Path::new(""));
        let text = emit::apply(&args.spec.display().to_string(), &src, base, &edits)
            .map_err(|e| implausible(&shown, &args, &cal, s0, &e))?;
        let out_dir = out.parent().unwrap_or(Path::new(""));
        let spec_name = args.spec.display().to_string();
        let text = emit::rebase_files(&spec_name, &text, base, out_dir).map_err(Error::Io)?;
        atomic::write(out, text.as_bytes()).map_err(|e| writing(out, e))?;
        stdout::print(&format!("wrote {}\n", out.display()))?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::parse;

    #[test]
    fn arguments_and_defaults() {
        let a = parse::<Args>(&["calibrate", "s.yaml", "r.csv", "--temp-unit", "k"]);
        assert_eq!(a.columns.time, ColumnSel::Name("t_s".into()));
        assert_eq!(a.columns.output, ColumnSel::Name("u_v".into()));
        assert_eq!(a.rate, ColumnSel::Name("rate_true_dps".into()));
        assert_eq!(a.temperature.temp_unit, TempUnit::K);
        assert_eq!(a.rate_unit, RateUnit::DegS);
    }

    #[test]
    fn windows() {
        assert_eq!(half_width(Some(5)).unwrap(), Some(2));
        assert_eq!(half_width(None).unwrap(), None);
        assert_eq!(half_width(Some(4)).unwrap_err().exit_code(), 1);
    }

    /// The `.npy` read in passes (in chunks far shorter than the record, 6 h at 10 Hz) gives
    /// the fit of the same columns loaded into memory: coefficients and standard errors to
    /// 1e-9 relative (the passes fold the same values in the same order, so in fact equal).
    #[test]
    fn streamed_npy_fit_equals_the_in_memory_fit() {
        let dir = std::env::temp_dir().join(format!("sagnac-calib-stream-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let rec = dir.join("chamber.npy");
        let spec = crate::testing::repo_spec("vg910q.yaml");
        let (spec, rec_s) = (spec.to_str().unwrap(), rec.to_str().unwrap());
        crate::commands::sim::run(parse(&[
            "sim",
            spec,
            "--scene",
            "thermal_chamber",
            "--duration",
            "6 h",
            "--out",
            rec_s,
        ]))
        .unwrap();
        let args = parse::<Args>(&[
            "calibrate",
            spec,
            rec_s,
            "--time",
            "0",
            "--rate",
            "1",
            "--output",
            "4",
            "--temperature",
            "3",
            "--settle",
            "2",
        ]);
        let (checked, _) = load_spec(&args.spec).unwrap();
        let model = checked.ir.model();
        let s0 = model.scale_factor_v_per_rad_s;
        let opts = Options {
            s0,
            u_max: Some(s0.abs() * model.range_rad_s),
            t_ref_k: model.thermal.as_ref().unwrap().t_ref_k,
            half_width: None,
            tdot_terms: true,
            noise: Some(model.noise.clone()),
            settle_s: args.settle,
        };
        let streamed = fit_streamed(&args, &opts, rec_s).unwrap();
        let in_memory = fit_in_memory(&args, &opts, rec_s).unwrap();
        assert!(streamed.samples > 3 * (1 << 16) && streamed.excluded_settling > 0);
        let coefs = |c: &calibrate::Calibration| {
            let mut v: Vec<calibrate::Coef> = Vec::new();
            v.extend(
                c.sf_t
                    .iter()
                    .chain(&c.bias_t)
                    .chain(&c.sf_tdot)
                    .chain(&c.bias_tdot),
            );
            v.push(c.scale_factor);
            v
        };
        let rel = |a: f64, b: f64| {
            if a == b {
                0.0
            } else {
                (a - b).abs() / a.abs().max(b.abs())
            }
        };
        for (a, b) in coefs(&streamed).iter().zip(&coefs(&in_memory)) {
            assert!(
                rel(a.value, b.value) <= 1e-9 && rel(a.std_err, b.std_err) <= 1e-9,
                "{a:?} vs {b:?}"
            );
        }
        assert_eq!(streamed, in_memory);
        let _ = std::fs::remove_dir_all(&dir);
    }
}
