//! `sagnac.allan`: Allan-type deviations with confidence intervals, the same computation as
//! `sagnac allan` (power-of-two normalisation, lag-1 noise identification per τ, χ² intervals).

use numpy::PyArray1;
use pyo3::prelude::*;
use sagnac_runtime::analysis::{
    self, AllanPoint, Kind, NoiseSpec, ONE_SIGMA, RawPoint, TauSet, Theta,
};

use crate::error::value_error;
use crate::input::{RateSlice, rate as rate_input};

/// Seconds of estimator work between two looks at Ctrl-C, by the run-time model of
/// `analysis::estimated_seconds` (per-kind costs measured on the loaded project VM, so a
/// slice takes about a second there and less on a free machine); below it one pass computes
/// every τ (1e7 samples at octave τ in one pass).
const SLICE_S: f64 = 1.0;

/// The result of `sagnac.allan`: one entry per τ, as arrays.
#[pyclass(module = "sagnac._sagnac", frozen, get_all)]
pub struct AllanResult {
    /// The estimator (oadev, adev, mdev, ohdev, totdev).
    pub kind: String,
    /// Averaging times, s.
    pub tau: Py<PyArray1<f64>>,
    /// Averaging factors (samples per τ).
    pub m: Py<PyArray1<u64>>,
    /// Terms summed at each τ (as Stable32 counts them).
    pub n: Py<PyArray1<u64>>,
    /// Deviations, in the input's units.
    pub dev: Py<PyArray1<f64>>,
    /// Lower end of the confidence interval.
    pub dev_lo: Py<PyArray1<f64>>,
    /// Upper end of the confidence interval.
    pub dev_hi: Py<PyArray1<f64>>,
    /// Equivalent degrees of freedom of each interval.
    pub edf: Py<PyArray1<f64>>,
    /// Noise exponent α used for each EDF (2 white angle … −2 random-walk rate).
    pub alpha: Py<PyArray1<i64>>,
    /// Two-sided confidence level of the intervals.
    pub ci: f64,
    /// True when the integer input took the exact i64 path.
    pub exact: bool,
}

#[pymethods]
impl AllanResult {
    fn __len__(&self, py: Python<'_>) -> usize {
        self.tau.bind(py).len().unwrap_or(0)
    }

    fn __repr__(&self, py: Python<'_>) -> String {
        format!(
            "<sagnac.AllanResult {} at {} τ, {:.1} % intervals>",
            self.kind,
            self.__len__(py),
            self.ci * 100.0
        )
    }
}

pub fn kind_of(kind: &str) -> PyResult<Kind> {
    Ok(match kind.to_ascii_lowercase().as_str() {
        "oadev" => Kind::Oadev,
        "adev" => Kind::Adev,
        "mdev" => Kind::Mdev,
        "ohdev" => Kind::Ohdev,
        "totdev" => Kind::Totdev,
        _ => {
            return Err(value_error(format!(
                "kind `{kind}`: expected one of oadev, adev, mdev, ohdev, totdev"
            )));
        }
    })
}

/// `"octave"`, `"decade"`, `"all"`, or a sequence of τ in seconds.
pub fn taus_of(taus: &Bound<'_, PyAny>) -> PyResult<TauSet> {
    if let Ok(s) = taus.extract::<String>() {
        return match s.to_ascii_lowercase().as_str() {
            "octave" => Ok(TauSet::Octave),
            "decade" => Ok(TauSet::Decade),
            "all" => Ok(TauSet::All),
            _ => Err(value_error(format!(
                "taus `{s}`: expected \"octave\", \"decade\", \"all\" or a sequence of τ in seconds"
            ))),
        };
    }
    let v: Vec<f64> = taus.extract().map_err(|_| {
        value_error("taus: expected \"octave\", \"decade\", \"all\" or a sequence of τ in seconds")
    })?;
    Ok(TauSet::Seconds(v))
}

/// θ of a rate record: `y` in place, sample period `dt`.
pub fn theta_of(y: RateSlice<'_>, dt: f64) -> Result<Theta, analysis::AnalysisError> {
    match y {
        RateSlice::F64(a) => {
            let buf = sagnac_cli::io::memory::huge_page_buffer(a.len() + 1);
            Theta::from_rate_in(a, dt, 1.0, buf)
        }
        RateSlice::F32(a) => Theta::from_rate_f32(a, dt, 1.0),
        RateSlice::I64(a) => Theta::from_codes(a, dt, 1.0),
    }
}

/// Raw estimates at `ms`, in slices of about [`SLICE_S`] with the GIL released, checking
/// for Ctrl-C between slices. Each τ's sum does not depend on the slicing.
fn raw_in_slices(
    py: Python<'_>,
    theta: &Theta,
    kind: Kind,
    ms: &[usize],
) -> PyResult<Vec<RawPoint>> {
    let n = theta.len_rate();
    let mut out = Vec::with_capacity(ms.len());
    let mut start = 0;
    while start < ms.len() {
        let mut end = start + 1;
        while end < ms.len() && analysis::estimated_seconds(kind, n, &ms[start..=end]) < SLICE_S {
            end += 1;
        }
        let slice = &ms[start..end];
        let raw = py
            .detach(|| analysis::deviations(theta, kind, slice, 0))
            .map_err(value_error)?;
        out.extend(raw);
        py.check_signals()?;
        start = end;
    }
    Ok(out)
}

/// The points of `kind` at `taus` with `ci` intervals (what `sagnac allan` prints).
pub fn points(
    py: Python<'_>,
    theta: Theta,
    kind: Kind,
    taus: &TauSet,
    ci: f64,
) -> PyResult<Vec<AllanPoint>> {
    if !(ci > 0.0 && ci < 1.0) {
        return Err(value_error(format!(
            "ci must lie strictly between 0 and 1, got {ci}"
        )));
    }
    let (theta, e) = match py
        .detach(|| analysis::normalized(&theta))
        .map_err(value_error)?
    {
        Some((t, e)) => (t, e),
        None => (theta, 0),
    };
    let ms = analysis::resolve_taus_for(taus, &theta, kind).map_err(value_error)?;
    analysis::check_time(kind, theta.len_rate(), &ms).map_err(value_error)?;
    let raw = raw_in_slices(py, &theta, kind, &ms)?;
    let mut pts = py
        .detach(|| {
            let alphas = analysis::noise_alphas(&theta, &raw, &NoiseSpec::Auto);
            analysis::finish_points(&raw, &alphas, kind, &theta, ci, false)
        })
        .map_err(value_error)?;
    analysis::unscale_points(&mut pts, e);
    Ok(pts)
}

pub fn result(py: Python<'_>, kind: Kind, pts: &[AllanPoint], ci: f64, exact: bool) -> AllanResult {
    let f =
        |g: fn(&AllanPoint) -> f64| PyArray1::from_vec(py, pts.iter().map(g).collect()).unbind();
    let u = |g: fn(&AllanPoint) -> usize| {
        PyArray1::from_vec(py, pts.iter().map(|p| g(p) as u64).collect()).unbind()
    };
    AllanResult {
        kind: kind.name().to_string(),
        tau: f(|p| p.tau),
        m: u(|p| p.m),
        n: u(|p| p.n),
        dev: f(|p| p.dev),
        dev_lo: f(|p| p.dev_lo),
        dev_hi: f(|p| p.dev_hi),
        edf: f(|p| p.edf),
        alpha: PyArray1::from_vec(py, pts.iter().map(|p| i64::from(p.alpha)).collect()).unbind(),
        ci,
        exact,
    }
}

/// Allan-type deviation of the rate record `y` sampled at `rate` Hz.
///
/// `kind`: "oadev" (default), "adev", "mdev", "ohdev" or "totdev". `taus`: "octave"
/// (default), "decade", "all", or a sequence of τ in seconds (each rounded to whole
/// samples). `ci`: two-sided confidence level of the χ² intervals (default 1σ).
///
/// `y` is any 1-D array of real numbers; a C-contiguous float64 or float32 array is read in
/// place (no copy), integers take the exact integer path. NaN/inf and 2-D input raise
/// `ValueError`. The GIL is released while the sums run; Ctrl-C stops long ones.
///
/// >>> r = sagnac.allan(y, rate=100.0)
/// >>> r.tau, r.dev, r.dev_lo, r.dev_hi
#[pyfunction]
#[pyo3(
    signature = (y, rate, kind = "oadev", taus = None, ci = ONE_SIGMA),
    text_signature = "(y, rate, kind='oadev', taus='octave', ci=0.6826894921370859)"
)]
pub fn allan(
    py: Python<'_>,
    y: &Bound<'_, PyAny>,
    rate: f64,
    kind: &str,
    taus: Option<&Bound<'_, PyAny>>,
    ci: f64,
) -> PyResult<AllanResult> {
    let kind = kind_of(kind)?;
    let taus = match taus {
        Some(t) => taus_of(t)?,
        None => TauSet::Octave,
    };
    if !(rate.is_finite() && rate > 0.0) {
        return Err(value_error(format!(
            "rate must be a positive sample rate in Hz, got {rate}"
        )));
    }
    let y = rate_input(y, "y")?;
    let samples = y.slice()?;
    let theta = py
        .detach(|| theta_of(samples, 1.0 / rate))
        .map_err(value_error)?;
    let exact = theta.is_exact();
    let pts = points(py, theta, kind, &taus, ci)?;
    Ok(result(py, kind, &pts, ci, exact))
}

/// The address of the first sample `allan` reads from `y` (tests: no copy on the way in).
#[pyfunction]
pub fn _input_pointer(y: &Bound<'_, PyAny>) -> PyResult<usize> {
    Ok(rate_input(y, "y")?.pointer())
}
