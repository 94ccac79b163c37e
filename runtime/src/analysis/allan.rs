//! [`allan`]: raw deviations at a τ set, noise type per τ, EDFs and confidence intervals.

use std::boxed::Box;
use std::vec::Vec;

use super::edf::EdfSpan;
use super::error::AnalysisError;
use super::estimators::{Kind, RawPoint, deviations};
use super::identify::NoiseFit;
use super::noise_id::lag1_alpha;
use super::point::{AllanPoint, Alpha};
use super::taus::{TauSet, resolve_taus_for};
use super::theta::Theta;
use crate::math::chi2::chi2_quantile;

/// Confidence level of a 1σ interval: P(|Z| < 1) for a standard normal Z.
pub const ONE_SIGMA: f64 = 0.682_689_492_137_085_9;

/// How the noise type (α) per τ is chosen for the EDF.
#[derive(Debug, Clone, PartialEq)]
pub enum NoiseSpec {
    /// Lag-1 autocorrelation noise identification (Riley) at each τ; τ with too few
    /// points take the α of the longest τ that could be identified.
    Auto,
    /// The same α at every τ.
    Fixed(Alpha),
    /// The dominant term of a fitted noise model at each τ.
    Model(Box<NoiseFit>),
}

/// Options of [`allan`].
#[derive(Debug, Clone, PartialEq)]
pub struct AllanOptions {
    /// The estimator.
    pub kind: Kind,
    /// The τ values to evaluate.
    pub taus: TauSet,
    /// Two-sided confidence level of the interval (default 1σ = 0.6827).
    pub ci_level: f64,
    /// How the noise type per τ (for the EDF) is chosen.
    pub noise: NoiseSpec,
    /// TOTDEV only: divide TOTVAR by `1 − a τ/T` (SP 1065; a from the noise type). Off by default
    /// so that the values match what Stable32 prints.
    pub totdev_bias_correction: bool,
    /// Worker threads for the long sums; 0 = available parallelism. Results do not depend on it.
    pub threads: usize,
}

impl Default for AllanOptions {
    fn default() -> Self {
        AllanOptions {
            kind: Kind::Oadev,
            taus: TauSet::Octave,
            ci_level: ONE_SIGMA,
            noise: NoiseSpec::Auto,
            totdev_bias_correction: false,
            threads: 0,
        }
    }
}

/// Compute the deviations of `opts.kind` at `opts.taus`, with confidence intervals.
pub fn allan(theta: &Theta, opts: &AllanOptions) -> Result<Vec<AllanPoint>, AnalysisError> {
    if let Some((scaled, e)) = super::pow2::normalized(theta)? {
        let mut points = allan(&scaled, opts)?;
        super::pow2::unscale_points(&mut points, e);
        return Ok(points);
    }
    let ms = resolve_taus_for(&opts.taus, theta, opts.kind)?;
    let raw = deviations(theta, opts.kind, &ms, opts.threads)?;
    let alphas = noise_alphas(theta, &raw, &opts.noise);
    finish_points(
        &raw,
        &alphas,
        opts.kind,
        theta,
        opts.ci_level,
        opts.totdev_bias_correction,
    )
}

/// α per τ for `raw` according to `spec`.
pub fn noise_alphas(theta: &Theta, raw: &[RawPoint], spec: &NoiseSpec) -> Vec<Alpha> {
    match spec {
        NoiseSpec::Fixed(a) => vec![*a; raw.len()],
        NoiseSpec::Model(fit) => raw.iter().map(|p| fit.dominant_alpha(p.tau)).collect(),
        NoiseSpec::Auto => {
            let ids: Vec<Option<Alpha>> = raw.iter().map(|p| lag1_alpha(theta, p.m)).collect();
            carry_alphas(&ids)
        }
    }
}

/// Fill τ without an identification: from the nearest shorter identified τ, else the nearest
/// longer one, else white rate noise (α = 0).
fn carry_alphas(ids: &[Option<Alpha>]) -> Vec<Alpha> {
    let first = ids.iter().flatten().next().copied().unwrap_or(0);
    let mut last = first;
    ids.iter()
        .map(|a| {
            if let Some(a) = a {
                last = *a;
            }
            last
        })
        .collect()
}

/// Attach EDF, confidence interval and (TOTDEV) bias correction to raw estimates. `span` is
/// the record length N or, better, the [`Theta`] the estimates came from (a gapped record's
/// EDF is the sum over its segments).
pub fn finish_points(
    raw: &[RawPoint],
    alphas: &[Alpha],
    kind: Kind,
    span: impl EdfSpan,
    ci_level: f64,
    totdev_bias_correction: bool,
) -> Result<Vec<AllanPoint>, AnalysisError> {
    if !(ci_level > 0.0 && ci_level < 1.0) {
        return Err(AnalysisError::BadOption(format!(
            "confidence level must be in (0, 1), got {ci_level}"
        )));
    }
    if alphas.len() != raw.len() {
        return Err(AnalysisError::BadOption(format!(
            "{} noise types for {} taus",
            alphas.len(),
            raw.len()
        )));
    }
    let p = 1.0 - ci_level;
    let n_rate = span.n_rate();
    Ok(raw
        .iter()
        .zip(alphas)
        .map(|(r, &alpha)| {
            let mut var = r.var;
            if kind == Kind::Totdev && totdev_bias_correction {
                var /= totdev_bias_factor(alpha, r.m, n_rate);
            }
            let dev = var.max(0.0).sqrt();
            let nu = span.edf(kind, alpha, r.m);
            let (lo, hi) = ci_factors(nu, p);
            AllanPoint {
                tau: r.tau,
                m: r.m,
                n: r.n,
                var: r.var,
                dev,
                dev_lo: dev * lo,
                dev_hi: dev * hi,
                edf: nu,
                alpha,
            }
        })
        .collect())
}

/// Multipliers (lo, hi) of the deviation for a two-sided interval with tail mass `p`:
/// σ² ∈ [ν s²/χ²_ν(1−p/2), ν s²/χ²_ν(p/2)] (SP 1065 eq. 45).
pub fn ci_factors(nu: f64, p: f64) -> (f64, f64) {
    let lo = (nu / chi2_quantile(nu, 1.0 - p / 2.0)).sqrt();
    let hi = (nu / chi2_quantile(nu, p / 2.0)).sqrt();
    (lo, hi)
}

/// E[TOTVAR]/AVAR = 1 − a τ/T (Howe & Peppler 2001, SP 1065): a = 0 white rate (and the
/// angle-noise types, for which SP 1065 gives no correction), 1/(3 ln 2) flicker rate,
/// 0.75 random-walk rate. T = N·dt, so τ/T = m/N.
pub fn totdev_bias_factor(alpha: Alpha, m: usize, n_rate: usize) -> f64 {
    let a = match alpha {
        a if a >= 0 => 0.0,
        -1 => 1.0 / (3.0 * core::f64::consts::LN_2),
        _ => 0.75,
    };
    1.0 - a * m as f64 / n_rate as f64
}
