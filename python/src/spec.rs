//! `Spec` (a checked spec), `simulate` (a scene into NumPy columns, as `sagnac sim` writes
//! them), and the per-sample `Simulator` and `Compensator` objects.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use sagnac_compiler::Checked;
use sagnac_runtime::compensator::Compensator as RtCompensator;
use sagnac_runtime::model::Scene;
use sagnac_runtime::scene::{Sample, SceneSim};
use sagnac_runtime::simulator::{Output, Simulator as RtSimulator};

use crate::error::{diagnostics_list, spec_error, value_error};
use crate::input::{F64s, f64s_or_scalar};

/// Samples simulated between two looks at Ctrl-C (and two GIL releases).
const CHUNK: usize = 1 << 16;
const DEG: f64 = 180.0 / std::f64::consts::PI;
const C0: f64 = 273.15;

/// A gyro spec that passed every check.
///
/// Make one with `sagnac.check(path)` or `Spec.from_str(text)`; a spec that does not check
/// raises `sagnac.SpecError`.
///
/// >>> spec = sagnac.check("spec/vg910q.yaml")
/// >>> spec.scenes
/// ['static_day', ...]
#[pyclass(module = "sagnac._sagnac", frozen)]
pub struct Spec {
    pub checked: Checked,
    /// The spec file, when it was read from one.
    pub path: Option<PathBuf>,
    /// Its text.
    pub text: String,
    /// The name used in messages.
    pub name: String,
}

/// Check the spec at `path` (CSV profiles inside the spec's folder).
#[pyfunction]
pub fn check(py: Python<'_>, path: PathBuf) -> PyResult<Spec> {
    let name = path.display().to_string();
    let checked = py
        .detach(|| sagnac_compiler::compile_file(&path))
        .map_err(|d| spec_error(py, &d))?;
    let text = std::fs::read_to_string(&path).unwrap_or_default();
    Ok(Spec {
        checked,
        path: Some(path),
        text,
        name,
    })
}

impl Spec {
    /// The scene `name`, or a `ValueError` listing the scenes.
    pub fn scene(&self, name: &str) -> PyResult<Scene> {
        let ir = &self.checked.ir;
        ir.scene(name).ok_or_else(|| {
            let names: Vec<&str> = ir.scene_names().collect();
            let mut m = format!("no scene `{name}` in {}", self.name);
            if let Some(s) = sagnac_cli::spec::closest(name, &names) {
                m.push_str(&format!("; did you mean `{s}`?"));
            }
            m.push_str(&format!(" (scenes: {})", names.join(", ")));
            value_error(m)
        })
    }
}

/// A duration in seconds, or a string in the spec language (`"2h"`, `"90 min"`).
pub fn seconds(what: &str, v: &Bound<'_, PyAny>) -> PyResult<f64> {
    if let Ok(s) = v.extract::<String>() {
        return sagnac_cli::args::parse_time(what, &s).map_err(value_error);
    }
    let t: f64 = v.extract()?;
    if !(t.is_finite() && t > 0.0) {
        return Err(value_error(format!(
            "{what} must be a positive time, got {t}"
        )));
    }
    Ok(t)
}

fn column<'py>(py: Python<'py>, d: &Bound<'py, PyDict>, name: &str, v: Vec<f64>) -> PyResult<()> {
    // from_vec hands the Vec's buffer to NumPy: no copy on the way out either.
    d.set_item(name, PyArray1::from_vec(py, v))
}

#[pymethods]
impl Spec {
    /// Check a spec given as text. `name` names it in messages; CSV profiles are read
    /// relative to (and only inside) `base_dir` (default: the current folder).
    #[staticmethod]
    #[pyo3(signature = (text, name = "<string>", base_dir = None))]
    fn from_str(
        py: Python<'_>,
        text: String,
        name: &str,
        base_dir: Option<PathBuf>,
    ) -> PyResult<Spec> {
        let base = base_dir.unwrap_or_else(|| PathBuf::from("."));
        let checked =
            sagnac_compiler::compile_str(name, &text, &base).map_err(|d| spec_error(py, &d))?;
        Ok(Spec {
            checked,
            path: None,
            text,
            name: name.to_string(),
        })
    }

    /// The spec's scene names.
    #[getter]
    fn scenes(&self) -> Vec<String> {
        self.checked.ir.scene_names().map(str::to_string).collect()
    }

    /// Warnings the spec drew (same dicts as `SpecError.diagnostics`).
    #[getter]
    fn warnings<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        diagnostics_list(py, &self.checked.warnings)
    }

    /// The spec file (None for `from_str`).
    #[getter]
    fn path(&self) -> Option<PathBuf> {
        self.path.clone()
    }

    /// The spec's text.
    #[getter]
    fn text(&self) -> &str {
        &self.text
    }

    /// Nominal scale factor S0, V per rad/s.
    #[getter]
    fn scale_factor_v_per_rad_s(&self) -> f64 {
        self.checked.ir.model().scale_factor_v_per_rad_s
    }

    fn __repr__(&self) -> String {
        format!("<sagnac.Spec {} scenes={:?}>", self.name, self.scenes())
    }

    /// The checked model in SI units (the stable printed form of the IR).
    fn __str__(&self) -> String {
        self.checked.ir.to_string()
    }

    /// Simulate `scene` with the spec's whole reference model (as `sagnac sim --full`; the
    /// CLI's default runs the scene's plan): a dict of 1-D arrays, the columns of `sagnac sim`
    /// (t_s, rate_true_dps, temp_ambient_c, temp_gyro_c, u_v, saturated).
    ///
    /// `seed` defaults to the scene's; `duration` (seconds, or a string such as "2h") to
    /// the scene's. The GIL is released while simulating; Ctrl-C stops it.
    ///
    /// >>> d = spec.simulate("static_day", seed=1, duration="10 min")
    /// >>> d["u_v"].shape
    /// (60000,)
    #[pyo3(signature = (scene, *, seed = None, duration = None))]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        scene: &str,
        seed: Option<u64>,
        duration: Option<Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let model = self.checked.ir.model();
        let scene = self.scene(scene)?;
        let duration = duration.map(|d| seconds("duration", &d)).transpose()?;
        let mut sim = SceneSim::new(&model, &scene, seed, duration)
            .map_err(|e| value_error(format!("cannot simulate: {e}")))?;
        let n = usize::try_from(sim.len()).map_err(value_error)?;
        let mut cols: [Vec<f64>; 5] = std::array::from_fn(|_| Vec::with_capacity(n));
        let mut saturated: Vec<bool> = Vec::with_capacity(n);
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        // One pipeline for the whole run (the rows of chunk c are appended while the other
        // threads generate c + 1); Ctrl-C is looked at after each chunk, the GIL taken back
        // for just that.
        py.detach(|| {
            sim.run_parallel(threads, |chunk: &[Sample]| {
                for s in chunk {
                    cols[0].push(s.t_s);
                    cols[1].push(s.rate_true_rad_s * DEG);
                    cols[2].push(s.temp_ambient_k - C0);
                    cols[3].push(s.temp_gyro_k - C0);
                    cols[4].push(s.u_v);
                    saturated.push(s.saturated);
                }
                Python::attach(|py| py.check_signals())
            })
        })?;
        let d = PyDict::new(py);
        let [t, w, ta, tg, u] = cols;
        column(py, &d, "t_s", t)?;
        column(py, &d, "rate_true_dps", w)?;
        column(py, &d, "temp_ambient_c", ta)?;
        column(py, &d, "temp_gyro_c", tg)?;
        column(py, &d, "u_v", u)?;
        d.set_item("saturated", PyArray1::from_vec(py, saturated))?;
        Ok(d)
    }

    /// A per-sample simulator of the spec's model at output period `dt` (s), seeded with
    /// `seed`: `step(rate_rad_s, temp_ambient_k)` and `fill(rate, temp)` on arrays. SI units
    /// (the generated `Simulator`'s contract).
    fn simulator(&self, dt: f64, seed: u64) -> PyResult<Simulator> {
        let sim = RtSimulator::new(&self.checked.ir.model(), seed, dt)
            .map_err(|e| value_error(format!("cannot build the simulator: {e}")))?;
        Ok(Simulator { sim })
    }

    /// The spec's compensator at sample period `dt` (s): `step(u_v, temp_k)` and
    /// `fill(u, temp)`; Ṫ from a causal window of `tdot_window` 1 s blocks.
    #[pyo3(signature = (dt, tdot_window = 120))]
    fn compensator(&self, dt: f64, tdot_window: usize) -> PyResult<Compensator> {
        let comp =
            sagnac_cli::steps::compensation::compensator(&self.checked.ir.model(), dt, tdot_window)
                .map_err(value_error)?;
        Ok(Compensator { comp })
    }
}

/// The generic simulator of one run (SI units: rad/s in, K, V out).
#[pyclass(module = "sagnac._sagnac")]
pub struct Simulator {
    sim: RtSimulator,
}

fn outputs<'py>(py: Python<'py>, out: &[Output]) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    column(py, &d, "u_v", out.iter().map(|o| o.u_v).collect())?;
    column(
        py,
        &d,
        "temp_gyro_k",
        out.iter().map(|o| o.temp_gyro_k).collect(),
    )?;
    column(py, &d, "tdot_k_s", out.iter().map(|o| o.tdot_k_s).collect())?;
    d.set_item(
        "saturated",
        PyArray1::from_vec(py, out.iter().map(|o| o.saturated).collect()),
    )?;
    Ok(d)
}

/// The longer of two batch inputs fixes the length; a scalar repeats.
fn pair<'py>(
    a: &Bound<'py, PyAny>,
    an: &str,
    b: &Bound<'py, PyAny>,
    bn: &str,
) -> PyResult<(F64s<'py>, F64s<'py>)> {
    let a = f64s_or_scalar(a, an, None)?;
    let n = match &a {
        F64s::Array(_) => Some(a.as_slice().len()),
        F64s::Scalar(_) => None,
    };
    let b = f64s_or_scalar(b, bn, n)?;
    let a = match (a, &b) {
        (F64s::Scalar(v), F64s::Array(_)) => F64s::Scalar(vec![v[0]; b.as_slice().len()]),
        (a, _) => a,
    };
    Ok((a, b))
}

#[pymethods]
impl Simulator {
    /// One sample: true rate (rad/s) and ambient temperature (K) in; a dict with u_v,
    /// temp_gyro_k, tdot_k_s, saturated out.
    fn step<'py>(
        &mut self,
        py: Python<'py>,
        rate_rad_s: f64,
        temp_ambient_k: f64,
    ) -> PyResult<Bound<'py, PyDict>> {
        let o = self.sim.step(rate_rad_s, temp_ambient_k);
        let d = PyDict::new(py);
        d.set_item("u_v", o.u_v)?;
        d.set_item("temp_gyro_k", o.temp_gyro_k)?;
        d.set_item("tdot_k_s", o.tdot_k_s)?;
        d.set_item("saturated", o.saturated)?;
        Ok(d)
    }

    /// Many samples: arrays (or scalars) of true rate (rad/s) and ambient temperature (K);
    /// the same as calling `step` per sample. A dict of arrays out.
    fn fill<'py>(
        &mut self,
        py: Python<'py>,
        rate_rad_s: &Bound<'py, PyAny>,
        temp_ambient_k: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (w, te) = pair(rate_rad_s, "rate_rad_s", temp_ambient_k, "temp_ambient_k")?;
        let (w, te) = (w.as_slice(), te.as_slice());
        let mut out = vec![Output::default(); w.len()];
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        for start in (0..w.len()).step_by(CHUNK) {
            let end = (start + CHUNK).min(w.len());
            let sim = &mut self.sim;
            py.detach(|| {
                sim.fill_parallel(
                    &w[start..end],
                    &te[start..end],
                    &mut out[start..end],
                    threads,
                )
            })
            .map_err(|e| value_error(e.to_string()))?;
            py.check_signals()?;
        }
        outputs(py, &out)
    }

    /// Output period, s.
    #[getter]
    fn dt(&self) -> f64 {
        self.sim.dt()
    }
}

/// The spec's compensator: `ω′ = (u − S0·b′(T,Ṫ)) / S′(T,Ṫ)` per sample, with flags
/// (1 temperature out of the calibrated range, 2 saturated, 4 scale-factor guard,
/// 8 Ṫ window warming up).
#[pyclass(module = "sagnac._sagnac")]
pub struct Compensator {
    comp: RtCompensator,
}

#[pymethods]
impl Compensator {
    /// One sample: output (V) and measured temperature (K) in; (rate_rad_s, flags) out.
    fn step(&mut self, u_v: f64, temp_k: f64) -> (f64, u8) {
        let e = self.comp.compensate(u_v, temp_k);
        (e.rate_rad_s, e.flags.0)
    }

    /// Many samples: arrays (or scalars) of output (V) and measured temperature (K); a dict
    /// with rate_rad_s (float64) and flags (uint8).
    fn fill<'py>(
        &mut self,
        py: Python<'py>,
        u_v: &Bound<'py, PyAny>,
        temp_k: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let (u, t) = pair(u_v, "u_v", temp_k, "temp_k")?;
        let (u, t) = (u.as_slice(), t.as_slice());
        let mut rate = Vec::with_capacity(u.len());
        let mut flags = Vec::with_capacity(u.len());
        for start in (0..u.len()).step_by(CHUNK) {
            let end = (start + CHUNK).min(u.len());
            let comp = &mut self.comp;
            py.detach(|| {
                for (&u, &t) in u[start..end].iter().zip(&t[start..end]) {
                    let e = comp.compensate(u, t);
                    rate.push(e.rate_rad_s);
                    flags.push(e.flags.0);
                }
            });
            py.check_signals()?;
        }
        let d = PyDict::new(py);
        column(py, &d, "rate_rad_s", rate)?;
        d.set_item("flags", PyArray1::from_vec(py, flags))?;
        Ok(d)
    }
}
