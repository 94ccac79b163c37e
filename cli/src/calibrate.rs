//! `sagnac calibrate SPEC RECORDING --out CALIBRATED.yaml`: fit the thermal model (S0, ΔS_T
//! cubic, ΔS_Ṫ linear, b_T cubic, b_Ṫ linear) to a thermal-chamber / rate-table recording and
//! write the spec with the fitted values and their standard errors.
//!
//! Also the helpers the other loop commands share: spec loading, column loading with
//! line-numbered errors, refusing to overwrite inputs.

use std::fmt::Write as _;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use sagnac_compiler::Checked;
use sagnac_compiler::emit::{self, ThermalFit};
use sagnac_runtime::calibrate::{self, CalibError, Calibration, Options, Recording, StdErrMethod};

use crate::allan::recording::{ColumnSel, Table, read_table};

pub(crate) type Failure = (u8, String);

pub(crate) const DEG: f64 = 180.0 / std::f64::consts::PI;
pub(crate) const DEG_H: f64 = DEG * 3600.0;
pub(crate) const C0: f64 = 273.15;

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RateUnit {
    #[value(name = "deg/s")]
    DegS,
    #[value(name = "rad/s")]
    RadS,
}

impl RateUnit {
    pub(crate) fn to_rad_s(self) -> f64 {
        match self {
            RateUnit::DegS => 1.0 / DEG,
            RateUnit::RadS => 1.0,
        }
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TempUnit {
    #[value(name = "degC")]
    DegC,
    K,
}

impl TempUnit {
    pub(crate) fn to_k(self, v: f64) -> f64 {
        match self {
            TempUnit::DegC => v + C0,
            TempUnit::K => v,
        }
    }
}

#[derive(clap::Args)]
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
    /// Time column (s).
    #[arg(long, default_value = "t_s")]
    time: ColumnSel,
    /// Table-rate column.
    #[arg(long, default_value = "rate_true_dps")]
    rate: ColumnSel,
    /// Gyro output column (V).
    #[arg(long, default_value = "u_v")]
    output: ColumnSel,
    /// Gyro temperature column.
    #[arg(long, default_value = "temp_gyro_c")]
    temperature: ColumnSel,
    /// Unit of the table-rate column.
    #[arg(long, value_enum, default_value_t = RateUnit::DegS)]
    rate_unit: RateUnit,
    /// Unit of the temperature column.
    #[arg(long, value_enum, default_value_t = TempUnit::DegC)]
    temp_unit: TempUnit,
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

/// Check a spec, printing its diagnostics; returns it with its source text.
pub(crate) fn load_spec(path: &Path) -> Result<(Checked, String), Failure> {
    let checked = match sagnac_compiler::compile_file(path) {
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
    let src = std::fs::read_to_string(path)
        .map_err(|e| (3, format!("reading {}: {e}", path.display())))?;
    Ok((checked, src))
}

pub(crate) fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Refuse an output path that is one of the inputs.
pub(crate) fn not_an_input(out: &Path, inputs: &[&Path]) -> Result<(), Failure> {
    for i in inputs {
        if same_file(out, i) {
            return Err((
                1,
                format!(
                    "{} is an input of this command; refusing to overwrite it",
                    out.display()
                ),
            ));
        }
    }
    Ok(())
}

/// Selected columns of a recording, checked: finite, time strictly increasing and uniform.
pub(crate) struct Columns {
    pub t: Vec<f64>,
    pub cols: Vec<Vec<f64>>,
    pub dt: f64,
}

/// Where row `i` is, for messages: `file:line` for CSV, `file: row i` for .npy.
fn at(shown: &str, table: &Table, i: usize) -> String {
    match table.lines.get(i) {
        Some(l) => format!("{shown}:{l}"),
        None => format!("{shown}: row {i}"),
    }
}

pub(crate) fn load_columns(
    path: &Path,
    time: &ColumnSel,
    wanted: &[(&str, &ColumnSel)],
) -> Result<Columns, Failure> {
    let shown = path.display().to_string();
    let table = read_table(path).map_err(|e| (e.exit_code(), e.to_string()))?;
    if table.rows() == 0 {
        return Err((1, format!("{shown}: no data rows")));
    }
    let find = |what: &str, sel: &ColumnSel| {
        table
            .find(sel)
            .map_err(|e| (1, format!("{shown}: {what} column: {e}")))
    };
    let tc = find("time", time)?;
    let mut idx = Vec::new();
    for (what, sel) in wanted {
        idx.push((what, find(what, sel)?));
    }
    for (what, c) in std::iter::once((&"time", tc)).chain(idx.iter().map(|(w, c)| (*w, *c))) {
        if let Some(i) = table.columns[c].iter().position(|v| !v.is_finite()) {
            return Err((
                1,
                format!(
                    "{}: {what} (`{}`) is {}; NaN and infinite values are not allowed",
                    at(&shown, &table, i),
                    table.names[c],
                    table.columns[c][i]
                ),
            ));
        }
    }
    let t = table.columns[tc].clone();
    for i in 1..t.len() {
        if t[i] == t[i - 1] {
            return Err((
                1,
                format!(
                    "{}: time {} s repeats the previous row (duplicated sample?)",
                    at(&shown, &table, i),
                    t[i]
                ),
            ));
        }
        if t[i] < t[i - 1] {
            return Err((
                1,
                format!(
                    "{}: time {} s is before the previous row's {} s; time must increase",
                    at(&shown, &table, i),
                    t[i],
                    t[i - 1]
                ),
            ));
        }
    }
    if t.len() < 2 {
        return Err((1, format!("{shown}: a single row is not a recording")));
    }
    let dt = (t[t.len() - 1] - t[0]) / (t.len() - 1) as f64;
    for i in 1..t.len() {
        let step = t[i] - t[i - 1];
        if (step - dt).abs() > 0.01 * dt {
            return Err((
                1,
                format!(
                    "{}: time step {step} s, the mean period is {dt} s: gaps and jitter over 1 % \
                     are not supported (split the recording at the gap)",
                    at(&shown, &table, i)
                ),
            ));
        }
    }
    let cols = idx.iter().map(|(_, c)| table.columns[*c].clone()).collect();
    Ok(Columns { t, cols, dt })
}

fn run_inner(args: &Args) -> Result<(), Failure> {
    if let Some(out) = &args.out {
        not_an_input(out, &[&args.spec, &args.recording])?;
    }
    let (checked, src) = load_spec(&args.spec)?;
    let ir = &checked.ir;
    let model = ir.model();
    let data = load_columns(
        &args.recording,
        &args.time,
        &[
            ("rate", &args.rate),
            ("output", &args.output),
            ("temperature", &args.temperature),
        ],
    )?;
    let k_rate = args.rate_unit.to_rad_s();
    let w: Vec<f64> = data.cols[0].iter().map(|v| v * k_rate).collect();
    let temp: Vec<f64> = data.cols[2]
        .iter()
        .map(|v| args.temp_unit.to_k(*v))
        .collect();
    let half_width = match args.window {
        Some(l) if l >= 3 && l % 2 == 1 => Some(l / 2),
        Some(l) => {
            return Err((
                1,
                format!("--window {l}: the window must be an odd number of samples ≥ 3"),
            ));
        }
        None => None,
    };
    let (t_ref, tau_warmup, has_thermal) = match &model.thermal {
        Some(th) => (th.t_ref_k, th.tau_warmup_s, true),
        None => (25.0 + C0, 600.0, false),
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
        rate_rad_s: &w,
        u_v: &data.cols[1],
        temp_k: &temp,
    };
    let shown = args.recording.display().to_string();
    let cal = calibrate::calibrate(&rec, &opts).map_err(|e| match e {
        CalibError::Input(m) => (1, format!("{shown}: {m}")),
        CalibError::Inseparable { message, .. } => (1, format!("{shown}: {message}")),
    })?;
    print!("{}", report(&shown, &cal, s0));
    if let Some(out) = &args.out {
        let fit = thermal_fit(&cal, tau_warmup);
        let note = format!(
            "fitted by sagnac calibrate from {}",
            file_name(&args.recording)
        );
        let edits = emit::thermal_edits(&fit, has_thermal, &note);
        let base = args.spec.parent().unwrap_or(Path::new(""));
        let text = emit::apply(&args.spec.display().to_string(), &src, base, &edits)
            .map_err(|e| (3, e))?;
        crate::atomic::write(out, text.as_bytes())
            .map_err(|e| (3, format!("writing {}: {e}", out.display())))?;
        println!("wrote {}", out.display());
    }
    Ok(())
}

pub(crate) fn file_name(p: &Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

pub(crate) fn thermal_fit(cal: &Calibration, tau_warmup_s: f64) -> ThermalFit {
    let v4 = |c: &[calibrate::Coef; 4]| [c[0].value, c[1].value, c[2].value, c[3].value];
    let s4 = |c: &[calibrate::Coef; 4]| [c[0].std_err, c[1].std_err, c[2].std_err, c[3].std_err];
    ThermalFit {
        bias_t: v4(&cal.bias_t),
        bias_tdot: [0.0, cal.bias_tdot[1].value],
        sf_t: v4(&cal.sf_t),
        sf_tdot: [0.0, cal.sf_tdot[1].value],
        bias_t_se: s4(&cal.bias_t),
        bias_tdot_se: [0.0, cal.bias_tdot[1].std_err],
        sf_t_se: s4(&cal.sf_t),
        sf_tdot_se: [0.0, cal.sf_tdot[1].std_err],
        calibrated_k: cal.calibrated_k,
        t_ref_k: cal.t_ref_k,
        tau_warmup_s,
    }
}

/// Engineering-unit rows: (name, SI coefficient, factor to the unit, unit).
pub(crate) fn coefficient_rows(
    cal: &Calibration,
) -> Vec<(String, calibrate::Coef, f64, &'static str)> {
    let mut rows = Vec::new();
    let bias_units = ["deg/h", "deg/h/K", "deg/h/K^2", "deg/h/K^3"];
    let sf_units = ["ppm", "ppm/K", "ppm/K^2", "ppm/K^3"];
    for (i, (c, unit)) in cal.bias_t.iter().zip(bias_units).enumerate() {
        rows.push((format!("b_T[{i}]"), *c, DEG_H, unit));
    }
    rows.push((
        "b_Tdot[1]".into(),
        cal.bias_tdot[1],
        DEG_H / 60.0,
        "deg/h/(K/min)",
    ));
    for (i, (c, unit)) in cal.sf_t.iter().zip(sf_units).enumerate() {
        rows.push((format!("dS_T[{i}]"), *c, 1e6, unit));
    }
    rows.push((
        "dS_Tdot[1]".into(),
        cal.sf_tdot[1],
        1e6 / 60.0,
        "ppm/(K/min)",
    ));
    rows
}

/// Fixed-precision report (stable for snapshots: 4 significant digits).
pub(crate) fn report(shown: &str, cal: &Calibration, s0: f64) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "# thermal calibration of {shown}: {} samples at {} Hz, {} fitted ({} at the output range, {} settling)",
        cal.samples,
        fmt4(1.0 / cal.dt),
        cal.used,
        cal.excluded_saturated,
        cal.excluded_settling
    );
    let _ = writeln!(
        s,
        "calibrated range: {:.2} degC .. {:.2} degC (reference {:.2} degC); |Tdot| up to {} K/min",
        cal.calibrated_k.0 - C0,
        cal.calibrated_k.1 - C0,
        cal.t_ref_k - C0,
        fmt4(cal.tdot_max_k_s * 60.0)
    );
    let win = 2 * cal.window.half_width + 1;
    if cal.window_given {
        let _ = writeln!(
            s,
            "Tdot: Savitzky-Golay, window {win} samples ({} s), given",
            fmt4(win as f64 * cal.dt)
        );
    } else {
        let _ = writeln!(
            s,
            "Tdot: Savitzky-Golay, window {win} samples ({} s) by the MSE rule (sigma_T {} K, rms T''' {} K/s^3)",
            fmt4(win as f64 * cal.dt),
            fmt4(cal.window.sigma_t),
            fmt4(cal.window.t3_rms)
        );
    }
    let _ = writeln!(
        s,
        "design: equilibrated condition number {}, Tdot independent of T {:.1} %, {} Gauss-Newton steps",
        fmt4(cal.condition),
        100.0 * cal.tdot_independence,
        cal.gauss_newton_steps
    );
    let _ = writeln!(
        s,
        "standard errors: {}",
        match cal.std_err {
            StdErrMethod::NoiseModel => "from the spec's noise model (correlated noise included)",
            StdErrMethod::WhiteResidual => "white residual (optimistic if the noise is correlated)",
        }
    );
    let _ = writeln!(s, "{:<11} {:>13} {:>11}  unit", "term", "value", "std_err");
    let _ = writeln!(
        s,
        "{:<11} {:>13} {:>11}  mV/(deg/s)",
        "S0",
        fmt4(cal.scale_factor.value * 1e3 / DEG),
        fmt4(cal.scale_factor.std_err * 1e3 / DEG)
    );
    for (name, c, k, unit) in coefficient_rows(cal) {
        if name.contains("Tdot") && c.value == 0.0 && c.std_err == 0.0 {
            let _ = writeln!(s, "{name:<11} {:>13} {:>11}  {unit}", "not fitted", "-");
            continue;
        }
        let _ = writeln!(
            s,
            "{name:<11} {:>13} {:>11}  {unit}",
            fmt4(c.value * k),
            fmt4(c.std_err * k)
        );
    }
    let _ = write!(
        s,
        "residual rms {} deg/h",
        fmt4(cal.residual_rms_rad_s * DEG_H)
    );
    if let Some(p) = cal.predicted_rms_rad_s {
        let _ = write!(s, " (noise model predicts {} deg/h", fmt4(p * DEG_H));
        let ratio = cal.residual_rms_rad_s / p;
        if !(0.8..=1.25).contains(&ratio) {
            let _ = write!(
                s,
                "; the ratio {ratio:.2} says the noise section or the model does not match this gyro"
            );
        }
        s.push(')');
    }
    s.push('\n');
    let _ = s0;
    s
}

/// Four significant digits, exponent form outside [1e-3, 1e5).
pub(crate) fn fmt4(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    if !v.is_finite() {
        return format!("{v}");
    }
    let a = v.abs();
    if (1e-3..1e5).contains(&a) {
        let digits = (3 - a.log10().floor() as i32).max(0) as usize;
        format!("{v:.digits$}")
    } else {
        format!("{v:.3e}")
    }
}
