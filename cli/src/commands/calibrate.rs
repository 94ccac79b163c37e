//! `sagnac calibrate SPEC RECORDING --out CALIBRATED.yaml`: fit the thermal model (S0, ΔS_T
//! cubic, ΔS_Ṫ linear, b_T cubic, b_Ṫ linear) to a thermal-chamber / rate-table recording and
//! write the spec with the fitted values and their standard errors.

use std::path::{Path, PathBuf};

use sagnac_compiler::emit;
use sagnac_compiler::writeback::from_analysis::thermal_fit;
use sagnac_runtime::calibrate::{self, CalibError, Options, Recording};

use crate::args::{ColumnSel, OutputColumns, RateUnit, TemperatureColumn};
use crate::error::{Error, Result, writing};
use crate::io::columns::load_columns;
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

/// The fit gave a model the checker refuses (issue 15 item 20): almost always a unit or a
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

/// Fit the thermal model; print the report, write the calibrated spec with `--out`.
pub fn run(args: Args) -> Result<()> {
    if let Some(out) = &args.out {
        not_an_input(out, &[&args.spec, &args.recording])?;
    }
    let (checked, src) = load_spec(&args.spec)?;
    let model = checked.ir.model();
    // The fit holds its design matrix and work arrays in memory: refuse before starting when
    // they cannot fit (issue 15: 12 h at 1 kHz aborted after 28 s).
    crate::io::memory::ensure(
        &args.recording.display().to_string(),
        "calibrating",
        crate::io::recording::rows_at_most(&args.recording)?,
        calibrate::BYTES_PER_SAMPLE,
    )?;
    let mut data = load_columns(
        &args.recording,
        &args.columns.time,
        &[
            ("rate", &args.rate),
            ("output", &args.columns.output),
            ("temperature", &args.temperature.temperature),
        ],
    )?;
    // Units converted in place: no second copy of a long record.
    let k_rate = args.rate_unit.to_rad_s();
    data.cols[0].iter_mut().for_each(|v| *v *= k_rate);
    let unit = args.temperature.temp_unit;
    data.cols[2].iter_mut().for_each(|v| *v = unit.to_k(*v));
    let (w, temp) = (&data.cols[0], &data.cols[2]);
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
    let rec = Recording {
        t_s: &data.t,
        rate_rad_s: w,
        u_v: &data.cols[1],
        temp_k: temp,
    };
    let shown = args.recording.display().to_string();
    let cal = calibrate::calibrate(&rec, &opts).map_err(|e| match e {
        CalibError::Input(m) => Error::Input(format!("{shown}: {m}")),
        CalibError::Inseparable { message, .. } => Error::Input(format!("{shown}: {message}")),
    })?;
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
    use crate::args::TempUnit;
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
}
