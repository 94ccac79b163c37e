//! `sagnac.mc` (a campaign, or one shard of it) and `sagnac.merge`, over the CLI library's
//! campaign engine: the same `Setup`, the same rows, the same merge and files as `sagnac mc`.

use std::path::PathBuf;

use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;
use sagnac_cli::campaign::{
    self, Campaign as RtCampaign, Settings, Shard as Slice, ShardResult, Value,
};

use crate::error::{cli_error, value_error};
use crate::spec::{Spec, seconds};

/// One shard of a campaign (`sagnac mc --shard I/N`): its rows, in run order. Ship it with
/// `to_json()` / `Shard.from_json()`; combine shards with `sagnac.merge`.
#[pyclass(module = "sagnac._sagnac", frozen)]
pub struct Shard {
    result: ShardResult,
}

/// A whole campaign: every run's row, in run order.
#[pyclass(module = "sagnac._sagnac", frozen)]
pub struct Campaign {
    campaign: RtCampaign,
}

fn slice_of(shard: &Bound<'_, PyAny>) -> PyResult<Slice> {
    if let Ok(s) = shard.extract::<String>() {
        return Slice::parse(&s).map_err(value_error);
    }
    let (index, count): (u64, u64) = shard
        .extract()
        .map_err(|_| value_error("shard: expected \"I/N\" or a pair (I, N)"))?;
    Slice::parse(&format!("{index}/{count}")).map_err(value_error)
}

fn times(what: &str, v: Option<&Bound<'_, PyAny>>) -> PyResult<Option<Vec<f64>>> {
    let Some(v) = v else { return Ok(None) };
    if let Ok(s) = v.extract::<String>() {
        return sagnac_cli::args::parse_times(what, &s)
            .map(Some)
            .map_err(value_error);
    }
    let items: Vec<Bound<'_, PyAny>> = v.try_iter()?.collect::<PyResult<_>>()?;
    items
        .iter()
        .map(|t| seconds(what, t))
        .collect::<PyResult<_>>()
        .map(Some)
}

/// Runs simulated between two looks at Ctrl-C, per core.
const RUNS_PER_CORE: u64 = 2;

fn run_shard(py: Python<'_>, setup: &campaign::Setup, shard: Slice) -> PyResult<ShardResult> {
    let id = &setup.identity;
    let (first, end) = shard.runs(id.total_runs());
    let r = id.runs_per_unit;
    let step = RUNS_PER_CORE * rayon::current_num_threads() as u64;
    let mut rows = Vec::with_capacity((end - first) as usize);
    let mut at = first;
    while at < end {
        let stop = (at + step).min(end);
        // Order-preserving collect, as campaign::run_shard: rows in run order.
        let chunk = py
            .detach(|| {
                (at..stop)
                    .into_par_iter()
                    .map(|i| campaign::run_one(setup, i / r, i % r))
                    .collect::<Result<Vec<_>, String>>()
            })
            .map_err(value_error)?;
        rows.extend(chunk);
        py.check_signals()?;
        at = stop;
    }
    Ok(ShardResult {
        identity: id.clone(),
        shard,
        band_s: setup.band_times(),
        rows,
    })
}

/// A Monte-Carlo campaign over `units` draws of the spec's `model.spread` and
/// `runs_per_unit` power-ons each, mirroring `sagnac mc`: `Campaign` for the whole campaign,
/// or with `shard="I/N"` (or `(I, N)`) that slice of it as a `Shard`.
///
/// `compensate_with`: a calibrated `Spec` for the compensator. `at`: times at which θ is
/// recorded (seconds, or a string like "60s,10min"); `taus`: OADEV τ; `duration`: the run
/// length; `seed`: the campaign seed. Results depend only on these, never on threads,
/// shards or timing. The GIL is released while running; Ctrl-C stops it.
#[pyfunction]
#[pyo3(signature = (spec, scene, units, runs_per_unit = 1, *, shard = None, compensate_with = None,
    at = None, taus = None, duration = None, seed = None, tdot_window = 120))]
#[allow(clippy::too_many_arguments)]
pub fn mc(
    py: Python<'_>,
    spec: &Spec,
    scene: String,
    units: u64,
    runs_per_unit: u64,
    shard: Option<&Bound<'_, PyAny>>,
    compensate_with: Option<PyRef<'_, Spec>>,
    at: Option<&Bound<'_, PyAny>>,
    taus: Option<&Bound<'_, PyAny>>,
    duration: Option<&Bound<'_, PyAny>>,
    seed: Option<u64>,
    tdot_window: usize,
) -> PyResult<Py<PyAny>> {
    let path: &PathBuf = spec
        .path
        .as_ref()
        .ok_or_else(|| value_error("mc needs a spec read from a file (sagnac.check(path)): a campaign is identified by its files' hash"))?;
    let settings = Settings {
        scene,
        units,
        runs_per_unit,
        at_s: times("at", at)?,
        taus_s: times("taus", taus)?,
        duration_s: duration.map(|d| seconds("duration", d)).transpose()?,
        seed,
        tdot_window_s: tdot_window,
    };
    let comp = compensate_with.as_ref().map(|c| &c.checked);
    let setup = campaign::setup(path, &spec.checked, comp, &settings).map_err(cli_error)?;
    let slice = shard.map(slice_of).transpose()?;
    let result = run_shard(py, &setup, slice.unwrap_or(Slice::WHOLE))?;
    if slice.is_some() {
        return Ok(Py::new(py, Shard { result })?.into_any());
    }
    let campaign = campaign::merge(vec![result]).map_err(value_error)?;
    Ok(Py::new(py, Campaign { campaign })?.into_any())
}

/// Combine shards (any order) into the campaign, refusing shards of other campaigns or a
/// missing or repeated shard — the merge of `sagnac mc merge`.
#[pyfunction]
pub fn merge(shards: Vec<PyRef<'_, Shard>>) -> PyResult<Campaign> {
    let results = shards.iter().map(|s| s.result.clone()).collect();
    let campaign = campaign::merge(results).map_err(value_error)?;
    Ok(Campaign { campaign })
}

fn json_value<'py>(py: Python<'py>, v: &impl serde::Serialize) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(value_error)?;
    py.import("json")?.call_method1("loads", (text,))
}

#[pymethods]
impl Shard {
    /// The shard as JSON text (the `sagnac mc --shard` file's `result`; floats exact).
    fn to_json(&self) -> PyResult<String> {
        serde_json::to_string(&self.result).map_err(value_error)
    }

    /// A shard from `to_json()`'s text.
    #[staticmethod]
    fn from_json(text: &str) -> PyResult<Shard> {
        let result =
            serde_json::from_str(text).map_err(|e| value_error(format!("not a shard: {e}")))?;
        Ok(Shard { result })
    }

    /// Write the shard file `shard-IIIII-of-NNNNN.json` into `folder` (for `sagnac mc merge`).
    fn write(&self, folder: PathBuf) -> PyResult<PathBuf> {
        campaign::write_shard(&folder, &self.result).map_err(pyo3::exceptions::PyOSError::new_err)
    }

    /// This shard's index.
    #[getter]
    fn index(&self) -> u64 {
        self.result.shard.index
    }

    /// The number of shards.
    #[getter]
    fn count(&self) -> u64 {
        self.result.shard.count
    }

    /// Rows in this shard.
    fn __len__(&self) -> usize {
        self.result.rows.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "<sagnac.Shard {}/{} of `{}`: {} runs>",
            self.result.shard.index,
            self.result.shard.count,
            self.result.identity.scene,
            self.result.rows.len()
        )
    }
}

#[pymethods]
impl Campaign {
    /// The per-run rows as a dict of 1-D arrays, the columns of runs.csv (engineering units:
    /// deg, deg/h, ppm; integer columns as uint64).
    #[getter]
    fn rows<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let names = campaign::columns(&self.campaign.identity);
        let cells: Vec<Vec<Value>> = self
            .campaign
            .rows
            .iter()
            .map(campaign::row_values)
            .collect();
        let d = PyDict::new(py);
        for (j, name) in names.iter().enumerate() {
            let col = cells.iter().map(|r| r[j]);
            match cells.first().map(|r| r[j]) {
                Some(Value::Int(_)) => d.set_item(
                    name,
                    PyArray1::from_vec(py, col.map(|v| v.as_f64() as u64).collect()),
                )?,
                _ => d.set_item(
                    name,
                    PyArray1::from_vec(py, col.map(Value::as_f64).collect()),
                )?,
            }
        }
        Ok(d)
    }

    /// summary.json as a dict: percentiles with intervals, means with Monte-Carlo standard
    /// errors, θ(t) bands.
    #[getter]
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_value(py, &campaign::summary(&self.campaign))
    }

    /// What identifies the campaign (spec hash, scene, seed, units, …) as a dict.
    #[getter]
    fn identity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        json_value(py, &self.campaign.identity)
    }

    /// Write the campaign's files into `folder` — runs.csv, runs.parquet, summary.json,
    /// theta_bands.svg, the same bytes as `sagnac mc` — and return their paths.
    fn write<'py>(&self, py: Python<'py>, folder: PathBuf) -> PyResult<Bound<'py, PyList>> {
        let paths = py
            .detach(|| campaign::write_campaign(&folder, &self.campaign))
            .map_err(pyo3::exceptions::PyOSError::new_err)?;
        PyList::new(py, paths)
    }

    /// Runs in the campaign.
    fn __len__(&self) -> usize {
        self.campaign.rows.len()
    }

    fn __repr__(&self) -> String {
        let id = &self.campaign.identity;
        format!(
            "<sagnac.Campaign `{}` of {}: {} units × {} runs>",
            id.scene, id.spec, id.units, id.runs_per_unit
        )
    }
}
