//! The loop's steps, mirroring the CLI: `identify` (noise terms of a static record),
//! `calibrate` (the thermal fit), `compensate`, `compare` and `plan`. Each returns plain
//! Python / NumPy objects, and `to_yaml(spec)` where the CLI writes a spec.

use std::path::Path;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sagnac_compiler::emit;
use sagnac_compiler::writeback::from_analysis::{bi_is_map, spec_noise, thermal_fit};
use sagnac_runtime::analysis::NoiseFit as RtNoiseFit;
use sagnac_runtime::calibrate::{CalibError, Calibration as RtCalibration, Options, Recording};

use crate::allan::theta_of;
use crate::error::value_error;
use crate::input::{f64s, rate as rate_input};
use crate::spec::Spec;

const DEG: f64 = 180.0 / std::f64::consts::PI;
const C0: f64 = 273.15;

/// The spec's text with `edits` applied, CSV paths still valid from the spec's folder.
fn edited(spec: &Spec, edits: &[emit::Edit]) -> PyResult<String> {
    let base = spec
        .path
        .as_deref()
        .and_then(Path::parent)
        .unwrap_or(Path::new(""));
    emit::apply(&spec.name, &spec.text, base, edits).map_err(value_error)
}

/// Noise terms Q, N, B, K, R of a static rate record (`sagnac identify`).
#[pyclass(module = "sagnac._sagnac", frozen)]
pub struct NoiseFit {
    fit: RtNoiseFit,
    header: String,
}

/// Identify the noise terms (Q, N, B, K, R) of a static record `y` in deg/s sampled at
/// `rate` Hz: weighted NNLS on the overlapping Allan variance at octave τ ≤ T/4, EDF weights
/// from the fitted model's noise types — `sagnac identify`'s computation.
///
/// >>> fit = sagnac.identify(rate_dps, rate=100.0)
/// >>> fit.terms["N"]["value"], fit.terms["N"]["unit"]     # ARW in deg/sqrt(h)
/// >>> open("identified.yaml", "w").write(fit.to_yaml(spec))
#[pyfunction]
#[pyo3(signature = (y, rate, *, threads = 0))]
pub fn identify(
    py: Python<'_>,
    y: &Bound<'_, PyAny>,
    rate: f64,
    threads: usize,
) -> PyResult<NoiseFit> {
    if !(rate.is_finite() && rate > 0.0) {
        return Err(value_error(format!(
            "rate must be a positive sample rate in Hz, got {rate}"
        )));
    }
    let y = rate_input(y, "y")?;
    let samples = y.slice()?;
    let n = match &samples {
        crate::input::RateSlice::F64(a) => a.len(),
        crate::input::RateSlice::F32(a) => a.len(),
        crate::input::RateSlice::I64(a) => a.len(),
    };
    let fit = py
        .detach(|| {
            let theta = theta_of(samples, 1.0 / rate).map_err(|e| e.to_string())?;
            sagnac_cli::steps::noise::identify_theta(&theta, threads)
        })
        .map_err(value_error)?;
    let header = format!("{n} samples at {rate} Hz, OADEV, input taken as deg/s");
    Ok(NoiseFit { fit, header })
}

fn status(t: &sagnac_runtime::analysis::Term) -> &'static str {
    match t.status {
        sagnac_runtime::analysis::Status::Identified => "identified",
        sagnac_runtime::analysis::Status::UpperBound => "upper bound",
        sagnac_runtime::analysis::Status::NotIdentified => "not identified",
    }
}

#[pymethods]
impl NoiseFit {
    /// The terms in engineering units: {"Q": {"value", "std_err", "ci95", "unit",
    /// "identified", "status"}, "N": …} (Q arcsec, N deg/sqrt(h), B deg/h, K deg/h/sqrt(h),
    /// R deg/h^2); status is "identified", "upper bound" (ci95[1] is the bound) or
    /// "not identified".
    #[getter]
    fn terms<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        use sagnac_cli::steps::noise::{UNITS_ASCII, rows};
        let d = PyDict::new(py);
        for (name, k, unit, t) in rows(&self.fit, &UNITS_ASCII) {
            let x = PyDict::new(py);
            x.set_item("value", t.value * k)?;
            x.set_item("std_err", t.std_err.map(|v| v * k))?;
            x.set_item("ci95", (t.ci95.0 * k, t.ci95.1 * k))?;
            x.set_item("unit", unit)?;
            x.set_item("identified", t.identified())?;
            x.set_item("status", status(&t))?;
            d.set_item(name, x)?;
        }
        Ok(d)
    }

    /// The Gauss–Markov terms: [{"sigma", "std_err", "ci95", "unit": "deg/h", "tc_s",
    /// "tc_ci95_s", "status"}], by increasing correlation time.
    #[getter]
    fn gauss_markov<'py>(&self, py: Python<'py>) -> PyResult<Vec<Bound<'py, PyDict>>> {
        self.fit
            .gm
            .iter()
            .map(|g| {
                let x = PyDict::new(py);
                let t = g.sigma;
                x.set_item("sigma", t.value * 3600.0)?;
                x.set_item("std_err", t.std_err.map(|v| v * 3600.0))?;
                x.set_item("ci95", (t.ci95.0 * 3600.0, t.ci95.1 * 3600.0))?;
                x.set_item("unit", "deg/h")?;
                x.set_item("tc_s", g.tc)?;
                x.set_item("tc_ci95_s", g.tc_ci95)?;
                x.set_item("status", status(&t))?;
                Ok(x)
            })
            .collect()
    }

    /// P(χ² ≥ observed) of the fit; below 0.01 the fit is poor.
    #[getter]
    fn p_value(&self) -> f64 {
        self.fit.p_value
    }

    /// Is the fit poor (p < 0.01: standard errors inflated, `to_yaml` still allowed)?
    #[getter]
    fn poor_fit(&self) -> bool {
        self.fit.poor_fit.is_some()
    }

    /// The smallest deviation of the fitted curve, deg/h, and its τ, s.
    #[getter]
    fn min_dev_deg_h(&self) -> f64 {
        self.fit.min_dev * 3600.0
    }

    /// τ of the curve's minimum, s.
    #[getter]
    fn min_tau_s(&self) -> f64 {
        self.fit.min_tau
    }

    /// Reduced χ² of the fit.
    #[getter]
    fn chi2_red(&self) -> f64 {
        self.fit.chi2_red
    }

    /// The table `sagnac identify` prints.
    fn report(&self) -> String {
        sagnac_cli::steps::noise::report(&self.header, &self.fit)
    }

    /// `spec`'s text with its noise section replaced by these terms (what `sagnac identify
    /// --spec S --out S2` writes); comments and everything else kept.
    #[pyo3(signature = (spec, note = "identified by sagnac.identify"))]
    fn to_yaml(&self, spec: &Spec, note: &str) -> PyResult<String> {
        edited(
            spec,
            &emit::noise_edits(&spec_noise(&self.fit), bi_is_map(&spec.text), note),
        )
    }

    fn __repr__(&self) -> String {
        self.report()
    }
}

/// A thermal calibration (`sagnac calibrate`).
#[pyclass(module = "sagnac._sagnac", frozen)]
pub struct Calibration {
    cal: RtCalibration,
    tau_warmup_s: f64,
    has_thermal: bool,
}

/// Fit the thermal model (S0, ΔS_T, ΔS_Ṫ, b_T, b_Ṫ) to a chamber / rate-table recording:
/// times `t_s` (s), table rate `rate_dps` (deg/s), output `u_v` (V), gyro temperature
/// `temp_c` (°C) — the columns `spec.simulate` returns. `window`: the Savitzky–Golay Ṫ window
/// (odd samples; default the MSE rule); `settle`: seconds left out after each rate change.
#[pyfunction]
#[pyo3(signature = (spec, t_s, rate_dps, u_v, temp_c, *, window = None, tdot = true, settle = 0.0))]
#[allow(clippy::too_many_arguments)]
pub fn calibrate(
    py: Python<'_>,
    spec: &Spec,
    t_s: &Bound<'_, PyAny>,
    rate_dps: &Bound<'_, PyAny>,
    u_v: &Bound<'_, PyAny>,
    temp_c: &Bound<'_, PyAny>,
    window: Option<usize>,
    tdot: bool,
    settle: f64,
) -> PyResult<Calibration> {
    let half_width = match window {
        Some(l) if l >= 3 && l % 2 == 1 => Some(l / 2),
        Some(l) => {
            return Err(value_error(format!(
                "window {l}: an odd number of samples ≥ 3"
            )));
        }
        None => None,
    };
    let model = spec.checked.ir.model();
    let (t, w, u, tc) = (
        f64s(t_s, "t_s")?,
        f64s(rate_dps, "rate_dps")?,
        f64s(u_v, "u_v")?,
        f64s(temp_c, "temp_c")?,
    );
    let (t, w, u, tc) = (t.as_slice()?, w.as_slice()?, u.as_slice()?, tc.as_slice()?);
    if [w.len(), u.len(), tc.len()].iter().any(|&n| n != t.len()) {
        return Err(value_error(
            "t_s, rate_dps, u_v and temp_c must have the same length",
        ));
    }
    let (t_ref, tau_warmup_s, has_thermal) = match &model.thermal {
        Some(th) => (th.t_ref_k, th.tau_warmup_s, true),
        None => (25.0 + C0, 600.0, false),
    };
    let s0 = model.scale_factor_v_per_rad_s;
    let opts = Options {
        s0,
        u_max: Some(s0.abs() * model.range_rad_s),
        t_ref_k: t_ref,
        half_width,
        tdot_terms: tdot,
        noise: Some(model.noise.clone()),
        settle_s: settle,
    };
    let cal = py
        .detach(|| {
            let w: Vec<f64> = w.iter().map(|v| v / DEG).collect();
            let tk: Vec<f64> = tc.iter().map(|v| v + C0).collect();
            let rec = Recording {
                t_s: t,
                rate_rad_s: &w,
                u_v: u,
                temp_k: &tk,
            };
            sagnac_runtime::calibrate::calibrate(&rec, &opts)
        })
        .map_err(|e| match e {
            CalibError::Input(m) => value_error(m),
            CalibError::Inseparable { message, .. } => value_error(message),
        })?;
    Ok(Calibration {
        cal,
        tau_warmup_s,
        has_thermal,
    })
}

#[pymethods]
impl Calibration {
    /// Coefficients in engineering units: {"b_T[0]": {"value", "std_err", "unit"}, …}.
    #[getter]
    fn coefficients<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let d = PyDict::new(py);
        for (name, c, k, unit) in sagnac_cli::steps::thermal::coefficient_rows(&self.cal) {
            let x = PyDict::new(py);
            x.set_item("value", c.value * k)?;
            x.set_item("std_err", c.std_err * k)?;
            x.set_item("unit", unit)?;
            d.set_item(name, x)?;
        }
        Ok(d)
    }

    /// Fitted scale factor at T_ref, V per (deg/s).
    #[getter]
    fn scale_factor_v_per_dps(&self) -> f64 {
        self.cal.scale_factor.value / DEG
    }

    /// RMS of the fit's residual, deg/h.
    #[getter]
    fn residual_rms_deg_h(&self) -> f64 {
        self.cal.residual_rms_rad_s * DEG * 3600.0
    }

    /// The report `sagnac calibrate` prints.
    fn report(&self) -> String {
        sagnac_cli::steps::thermal::report("the recording", &self.cal)
    }

    /// `spec`'s text with the fitted thermal model written in (what `sagnac calibrate
    /// --out` writes). A fit the checker refuses (usually a unit or sign of the input) is a
    /// ValueError.
    #[pyo3(signature = (spec, note = "fitted by sagnac.calibrate"))]
    fn to_yaml(&self, spec: &Spec, note: &str) -> PyResult<String> {
        let fit = thermal_fit(&self.cal, self.tau_warmup_s);
        edited(spec, &emit::thermal_edits(&fit, self.has_thermal, note))
    }

    fn __repr__(&self) -> String {
        self.report()
    }
}

/// Compensate a recording with the spec's thermal model (`sagnac compensate`): output `u_v`
/// (V) and measured gyro temperature `temp_c` (°C) at `rate` Hz in; a dict with `rate_dps`
/// and per-sample `flags` (uint8: 1 out of the calibrated range, 2 saturated, 4 scale-factor
/// guard, 8 Ṫ window warming up) out.
#[pyfunction]
#[pyo3(signature = (spec, u_v, temp_c, rate, *, tdot_window = 120))]
pub fn compensate<'py>(
    py: Python<'py>,
    spec: &Spec,
    u_v: &Bound<'py, PyAny>,
    temp_c: &Bound<'py, PyAny>,
    rate: f64,
    tdot_window: usize,
) -> PyResult<Bound<'py, PyDict>> {
    if !(rate.is_finite() && rate > 0.0) {
        return Err(value_error(format!(
            "rate must be a positive sample rate in Hz, got {rate}"
        )));
    }
    let mut comp = sagnac_cli::steps::compensation::compensator(
        &spec.checked.ir.model(),
        1.0 / rate,
        tdot_window,
    )
    .map_err(value_error)?;
    let (u, t) = (f64s(u_v, "u_v")?, f64s(temp_c, "temp_c")?);
    let (u, t) = (u.as_slice()?, t.as_slice()?);
    if u.len() != t.len() {
        return Err(value_error("u_v and temp_c must have the same length"));
    }
    let (rate_dps, flags) = py.detach(|| {
        let tk: Vec<f64> = t.iter().map(|v| v + C0).collect();
        let (r, f) = sagnac_cli::steps::compensation::compensate_all(&mut comp, u, &tk);
        (
            r.into_iter().map(|v| v * DEG).collect::<Vec<f64>>(),
            f.into_iter().map(|f| f.0).collect::<Vec<u8>>(),
        )
    });
    let d = PyDict::new(py);
    d.set_item("rate_dps", PyArray1::from_vec(py, rate_dps))?;
    d.set_item("flags", PyArray1::from_vec(py, flags))?;
    Ok(d)
}

/// What `scene` needs of the spec's model (`sagnac plan`): each term's predicted
/// contribution, kept / folded / dropped and why, and the pruned model's predicted error.
/// Returns the printed plan.
#[pyfunction]
pub fn plan(spec: &Spec, scene: &str) -> PyResult<String> {
    match sagnac_compiler::plan::plan_scene(&spec.checked.ir, scene) {
        None => Err(spec
            .scene(scene)
            .err()
            .unwrap_or_else(|| value_error(format!("no scene `{scene}`")))),
        Some(Err(e)) => Err(value_error(format!("cannot plan scene `{scene}`: {e}"))),
        Some(Ok(plan)) => Ok(plan.to_string()),
    }
}

/// Compare a recording with the spec's simulation (`sagnac compare`, the paper's Fig. 3):
/// the output `u_v` (V) at `rate` Hz against a simulation of `scene` (default: the first
/// static one) of the same length with `seed` (default: the scene's + 1). Both as rate u/S0
/// in deg/h: their OADEV at octave τ with `ci` intervals and a verdict per τ. Returns a dict:
/// tau, dev_recorded, dev_simulated (arrays over the compared τ), inside (bool array),
/// text (the CLI's table).
#[pyfunction]
#[pyo3(signature = (spec, u_v, rate, *, scene = None, seed = None, ci = 0.95))]
pub fn compare<'py>(
    py: Python<'py>,
    spec: &Spec,
    u_v: &Bound<'py, PyAny>,
    rate: f64,
    scene: Option<String>,
    seed: Option<u64>,
    ci: f64,
) -> PyResult<Bound<'py, PyDict>> {
    use sagnac_cli::steps::comparison::{WINDOWS, simulate_output, table};
    if !(rate.is_finite() && rate > 0.0) {
        return Err(value_error(format!(
            "rate must be a positive sample rate in Hz, got {rate}"
        )));
    }
    if !(ci > 0.0 && ci < 1.0) {
        return Err(value_error(format!(
            "ci must lie strictly between 0 and 1, got {ci}"
        )));
    }
    let ir = &spec.checked.ir;
    let name = match scene {
        Some(s) => s,
        None => ir
            .scenes
            .iter()
            .find(|s| matches!(s.rate, sagnac_compiler::ir::RateProfile::Static))
            .map(|s| s.name.clone())
            .ok_or_else(|| {
                value_error(format!(
                    "{} has no static scene; choose one with scene=",
                    spec.name
                ))
            })?,
    };
    let u = f64s(u_v, "u_v")?;
    let u = u.as_slice()?;
    let (n, dt) = (u.len(), 1.0 / rate);
    let duration = n as f64 * dt;
    let sc = match ir.scene_with_duration(&name, duration) {
        None => {
            return Err(spec
                .scene(&name)
                .err()
                .unwrap_or_else(|| value_error("no scene")));
        }
        Some(s) => s.map_err(value_error)?,
    };
    if ((sc.sample_rate_hz - rate) / rate).abs() > 1e-6 {
        return Err(value_error(format!(
            "the recording is sampled at {rate} Hz, scene `{name}` at {} Hz; compare at the same rate",
            sc.sample_rate_hz
        )));
    }
    let model = ir.model();
    let seed = seed.unwrap_or(sc.seed.wrapping_add(1));
    let s0 = model.scale_factor_v_per_rad_s;
    let deg_h = DEG * 3600.0;
    let c = py
        .detach(|| {
            let mut sim = simulate_output(&model, &sc, seed, duration)?;
            sim.truncate(n);
            if sim.len() < n {
                return Err("the simulation is shorter than the recording".to_string());
            }
            let rec: Vec<f64> = u.iter().map(|u| u / s0 * deg_h).collect();
            let sim: Vec<f64> = sim.iter().map(|u| u / s0 * deg_h).collect();
            let windows = WINDOWS.map(|(w, _)| w);
            sagnac_runtime::analysis::compare::compare_rates(&rec, &sim, dt, ci, &windows)
                .map_err(|e| e.to_string())
        })
        .map_err(value_error)?;
    let d = PyDict::new(py);
    let v = &c.verdicts;
    d.set_item(
        "tau",
        PyArray1::from_vec(py, v.iter().map(|v| v.a.tau).collect()),
    )?;
    d.set_item(
        "dev_recorded",
        PyArray1::from_vec(py, v.iter().map(|v| v.a.dev).collect()),
    )?;
    d.set_item(
        "dev_simulated",
        PyArray1::from_vec(py, v.iter().map(|v| v.b.dev).collect()),
    )?;
    d.set_item(
        "inside",
        PyArray1::from_vec(py, v.iter().map(|v| v.inside).collect()),
    )?;
    d.set_item("seed", seed)?;
    d.set_item("text", table(&c, ci, ("recorded", "simulated")))?;
    Ok(d)
}
