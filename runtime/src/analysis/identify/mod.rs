//! Noise identification (math-reference §3, docs/identification.md): a model of Allan-type
//! variances built from the terms real sensors show — Q, N, B (the spec's flat floor over a
//! fitted τ window), K, R and first-order Gauss–Markov terms (σ and Tc fitted) — chosen by
//! stepwise BIC, fitted in the log domain with the exact log-bias and log-variance of a
//! χ²_ν/ν estimate, with a goodness-of-fit gate (χ², its p-value, inflated standard errors).
//!
//! Modules: [`basis`] (each component's AVAR), [`fit`] (one structure's amplitudes),
//! [`select`] (which components), [`gof`] (the gate and the statuses).

mod basis;
mod corr;
mod fit;
mod gof;
mod narrow;
mod select;

use std::string::String;
use std::vec::Vec;

use super::error::AnalysisError;
use super::estimators::Kind;
use super::point::{AllanPoint, Alpha};
pub use basis::Comp as Component;
use basis::{Comp, Ctx, unit_var};
pub use corr::correlation as variance_correlation;
use fit::Data;
use select::Span;

/// One point of the fit: τ, the variance estimate and its EDF.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FitPoint {
    /// Averaging time, s.
    pub tau: f64,
    /// Allan-type variance at τ.
    pub var: f64,
    /// Equivalent degrees of freedom of that variance (sets the fit weight).
    pub edf: f64,
}

/// What the data say about one term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Status {
    /// In the selected model, and its 95 % interval excludes 0.
    Identified,
    /// Not significant: the data bound it from above (`ci95.1` is the 95 % bound).
    UpperBound,
    /// The data say nothing about it (no sensitivity over the fitted τ range).
    NotIdentified,
}

/// One coefficient, in the input's units (rate u, angle u·s): Q [u·s], N [u·√s], B [u],
/// K [u/√s], R [u/s], GM σ [u].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    /// Coefficient value (0 when the term is not in the model).
    pub value: f64,
    /// Standard error (inflated by √χ²ᵣ on a poor fit); None when not estimated.
    pub std_err: Option<f64>,
    /// 95 % interval, mapped from θ ± 1.96 SE(θ) with θ = value² (so it stays ≥ 0).
    pub ci95: (f64, f64),
    /// Identified, upper bound or not identified.
    pub status: Status,
    /// The amplitude θ = value² (the variance coefficient the fit is linear in).
    pub a: f64,
    /// Standard error of θ.
    pub a_std_err: Option<f64>,
}

impl Term {
    /// Is the term identified (significant)?
    pub fn identified(&self) -> bool {
        self.status == Status::Identified
    }

    fn absent() -> Term {
        Term {
            value: 0.0,
            std_err: None,
            ci95: (0.0, 0.0),
            status: Status::NotIdentified,
            a: 0.0,
            a_std_err: None,
        }
    }
}

/// A fitted first-order Gauss–Markov term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GmTerm {
    /// Stationary σ (rate units).
    pub sigma: Term,
    /// Correlation time Tc, s.
    pub tc: f64,
    /// 95 % interval of Tc (from SE of ln Tc), s; (tc, tc) when not estimated.
    pub tc_ci95: (f64, f64),
}

/// A fitted narrow-band rate component ([`Component::Nb`]): autocovariance
/// σ²e^(−|h|/Tc)cos(2πf0h). The spec language has no such noise term.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NarrowBand {
    /// Stationary σ (rate units).
    pub sigma: Term,
    /// Centre frequency, Hz (as sampled: a line above Nyquist shows at its alias).
    pub f0: f64,
    /// 95 % interval of f0 (from SE of ln f0), Hz.
    pub f0_ci95: (f64, f64),
    /// Correlation time of the envelope, s (bandwidth 1/(π Tc) Hz).
    pub tc: f64,
    /// 95 % interval of Tc, s.
    pub tc_ci95: (f64, f64),
}

/// Result of [`identify`].
#[derive(Debug, Clone, PartialEq)]
pub struct NoiseFit {
    /// The estimator whose points were fitted.
    pub kind: Kind,
    /// Quantization Q (angle units).
    pub q: Term,
    /// Angle random walk N.
    pub n: Term,
    /// Correlation time of the angle low-pass when Q was fitted as low-passed angle noise
    /// ([`Component::Qf`]), s.
    pub q_filter: Option<f64>,
    /// Bias instability B.
    pub b: Term,
    /// The τ window of B's flat floor (the spec's generator), None for the flat IEEE floor.
    pub b_window: Option<(f64, f64)>,
    /// Rate random walk K.
    pub k: Term,
    /// Rate ramp R.
    pub r: Term,
    /// First-order Gauss–Markov terms, by increasing Tc.
    pub gm: Vec<GmTerm>,
    /// A narrow-band component, when the data showed one.
    pub nb: Option<NarrowBand>,
    /// Smallest deviation over the fitted points.
    pub min_dev: f64,
    /// τ of the smallest deviation, s.
    pub min_tau: f64,
    /// "Bias drift" as some makers define it: σ_min / 0.6643 (IEEE 952 flat-floor reading).
    pub b_from_min: f64,
    /// Points used.
    pub points: usize,
    /// τ range of the points used (first, last), s.
    pub tau_range: (f64, f64),
    /// Log-domain χ² of the selected model.
    pub chi2: f64,
    /// Its degrees of freedom (points − free parameters).
    pub dof: f64,
    /// Reduced χ² (χ²/dof; ≈ 1 when the model and the EDFs are right).
    pub chi2_red: f64,
    /// P(χ²_dof ≥ χ²): the goodness-of-fit p-value.
    pub p_value: f64,
    /// On a poor fit (p < [`POOR_FIT_P`]), the τ span (s) where the residuals are largest.
    pub poor_fit: Option<(f64, f64)>,
    /// Factor the standard errors were multiplied by (√χ²ᵣ on a poor fit, else 1).
    pub se_inflation: f64,
    /// Bayesian information criterion of the selected model.
    pub bic: f64,
    /// Sample interval used for the exact discrete GM variances, s.
    pub dt: Option<f64>,
    /// Standardised log residuals (ln σ̂² − bias − ln model)/sd, one per point.
    pub residuals: Vec<f64>,
}

/// A fit whose χ² p-value is below this is reported as a poor fit.
pub const POOR_FIT_P: f64 = 0.01;
/// sqrt((2 ln 2)/π) = 0.66428: B = σ_min / this.
pub const FLOOR_FACTOR: f64 = 0.664_282_518_816_422_5;

/// Options of [`identify_with`].
#[derive(Debug, Clone, PartialEq)]
pub struct IdentifyOptions {
    /// The estimator family of the points.
    pub kind: Kind,
    /// Sample interval, s (exact discrete Gauss–Markov variances near Tc ~ dt), if known.
    pub dt: Option<f64>,
    /// Fit exactly these components (shapes fitted) instead of selecting by BIC.
    pub forced: Option<Vec<Component>>,
    /// Samples of the recording (with `dt`: the points' correlation enters the χ²).
    pub samples: Option<usize>,
    /// A previous model (components and amplitudes) whose implied correlation the χ² uses;
    /// without it, a first selection with independent points supplies the model.
    pub prior: Option<Vec<(Component, f64)>>,
}

/// The fit points the identification should use: m ≤ N/4 (Stable32's stop ratio, at least
/// four clusters), positive finite EDF.
pub fn fit_points(points: &[AllanPoint], n_rate: usize) -> Vec<FitPoint> {
    points
        .iter()
        .filter(|p| p.m.saturating_mul(4) <= n_rate && p.edf.is_finite() && p.edf > 0.0)
        .map(|p| FitPoint {
            tau: p.tau,
            var: p.var,
            edf: p.edf,
        })
        .collect()
}

/// Identify the noise model of `points` (estimator `kind`, sample interval unknown).
pub fn identify(points: &[FitPoint], kind: Kind) -> Result<NoiseFit, AnalysisError> {
    identify_with(
        points,
        &IdentifyOptions {
            kind,
            dt: None,
            forced: None,
            samples: None,
            prior: None,
        },
    )
}

/// Identify with options (sample interval, a forced structure).
pub fn identify_with(
    points: &[FitPoint],
    opts: &IdentifyOptions,
) -> Result<NoiseFit, AnalysisError> {
    let used = usable_points(points, opts.kind)?;
    let ctx = Ctx {
        kind: opts.kind,
        dt: opts.dt,
    };
    if used.is_empty() && !points.is_empty() && points.iter().all(|p| p.var == 0.0) {
        return Ok(constant_input(&ctx, points));
    }
    if used.len() < 2 {
        return Err(AnalysisError::Fit(format!(
            "{} usable points (positive variance and EDF); need at least 2",
            used.len()
        )));
    }
    let triples: Vec<(f64, f64, f64)> = used.iter().map(|p| (p.tau, p.var, p.edf)).collect();
    let data = Data::new(&triples);
    let span = Span {
        lo: used.iter().map(|p| p.tau).fold(f64::INFINITY, f64::min),
        hi: used.iter().map(|p| p.tau).fold(0.0, f64::max),
    };
    let choose = |data: &Data| match &opts.forced {
        Some(kinds) => {
            let kinds: Vec<Comp> = kinds
                .iter()
                .filter(|c| basis::supported(&ctx, c))
                .copied()
                .collect();
            select::forced(&ctx, data, span, &kinds)
        }
        None => select::select(&ctx, data, span),
    };
    let (best, data) = correlated_round(&ctx, opts, data, &choose);
    if !best.chi2.is_finite() {
        return Err(AnalysisError::Fit("no model fits these points".into()));
    }
    let min_p = used
        .iter()
        .min_by(|a, b| a.var.total_cmp(&b.var))
        .copied()
        .unwrap_or(used[0]);
    Ok(gof::assemble(
        &ctx,
        &data,
        best,
        gof::Summary {
            min_dev: min_p.var.sqrt(),
            min_tau: min_p.tau,
            span: (span.lo, span.hi),
        },
    ))
}

/// The points checked, and the ones a log-domain fit can use: a zero variance (constant
/// stretch of quantised data) has no logarithm and is left out.
fn usable_points(points: &[FitPoint], kind: Kind) -> Result<Vec<FitPoint>, AnalysisError> {
    if kind == Kind::Mdev {
        return Err(AnalysisError::Fit(
            "the modified Allan variance has no model here; use oadev, adev, ohdev or totdev"
                .into(),
        ));
    }
    for p in points {
        if !(p.tau.is_finite() && p.tau > 0.0 && p.var.is_finite() && p.var >= 0.0) {
            return Err(AnalysisError::Fit(format!(
                "bad point tau {} var {}",
                p.tau, p.var
            )));
        }
    }
    Ok(points
        .iter()
        .filter(|p| p.var > 0.0 && p.edf.is_finite() && p.edf > 0.0)
        .copied()
        .collect())
}

/// Constant input: nothing to identify, every term absent.
fn constant_input(ctx: &Ctx, points: &[FitPoint]) -> NoiseFit {
    let empty = fit::Fit {
        comps: Vec::new(),
        theta: Vec::new(),
        chi2: 0.0,
        scale: 1.0,
    };
    let span = points.iter().fold((f64::INFINITY, 0.0f64), |(a, b), p| {
        (a.min(p.tau), b.max(p.tau))
    });
    gof::assemble(
        ctx,
        &Data::new(&[]),
        empty,
        gof::Summary {
            min_dev: 0.0,
            min_tau: points[0].tau,
            span,
        },
    )
}

/// With the record's length known, the χ², the BIC and the standard errors use the
/// correlation between the points that a model implies: the prior's, or a first
/// selection's with independent points.
fn correlated_round(
    ctx: &Ctx,
    opts: &IdentifyOptions,
    data: Data,
    choose: &dyn Fn(&Data) -> fit::Fit,
) -> (fit::Fit, Data) {
    let record = opts.dt.zip(opts.samples);
    match record {
        Some((dt, samples)) => {
            let prior = match &opts.prior {
                Some(p) => fit::Fit {
                    comps: p.iter().map(|c| c.0).collect(),
                    theta: p.iter().map(|c| c.1).collect(),
                    chi2: 0.0,
                    scale: 1.0,
                },
                None => choose(&data),
            };
            let comps: Vec<(Comp, f64)> = prior
                .comps
                .iter()
                .copied()
                .zip(prior.theta.clone())
                .collect();
            match corr::correlation(opts.kind, &comps, &data.tau, samples, dt) {
                Some(r) => {
                    let with_r = data.correlated(r, 1.0);
                    let (g, _) =
                        fit::satterthwaite(&with_r, &fit::free_columns(ctx, &with_r, &prior));
                    let data = data.correlated(with_r.corr.unwrap_or_default(), g);
                    (choose(&data), data)
                }
                None => (choose(&data), data),
            }
        }
        None => (choose(&data), data),
    }
}

impl NoiseFit {
    /// The components of the fitted model with their amplitudes θ.
    pub fn components(&self) -> Vec<(Component, f64)> {
        let mut v = Vec::new();
        if self.q.a > 0.0 {
            v.push((self.q_filter.map_or(Comp::Q, Comp::Qf), self.q.a));
        }
        if self.n.a > 0.0 {
            v.push((Comp::N, self.n.a));
        }
        if self.b.a > 0.0 {
            v.push((Comp::B(self.b_window), self.b.a));
        }
        if self.k.a > 0.0 {
            v.push((Comp::K, self.k.a));
        }
        if self.r.a > 0.0 {
            v.push((Comp::R, self.r.a));
        }
        for g in &self.gm {
            v.push((Comp::Gm(g.tc), g.sigma.a));
        }
        if let Some(b) = &self.nb {
            v.push((Comp::Nb(b.f0, b.tc), b.sigma.a));
        }
        v
    }

    fn ctx(&self) -> Ctx {
        Ctx {
            kind: self.kind,
            dt: self.dt,
        }
    }

    /// Model variance at τ.
    pub fn avar(&self, tau: f64) -> f64 {
        self.contributions(tau).iter().map(|c| c.1).sum()
    }

    /// Each fitted component's variance contribution at τ, with its label ("N", "GM1" …).
    pub fn contributions(&self, tau: f64) -> Vec<(String, f64)> {
        let ctx = self.ctx();
        let mut gm = 0;
        self.components()
            .into_iter()
            .map(|(c, a)| {
                let label = match c {
                    Comp::Q | Comp::Qf(_) => "Q".into(),
                    Comp::N => "N".into(),
                    Comp::B(_) => "B".into(),
                    Comp::K => "K".into(),
                    Comp::R => "R".into(),
                    Comp::Nb(..) => "NB".into(),
                    Comp::Gm(_) => {
                        gm += 1;
                        std::format!("GM{gm}")
                    }
                };
                (label, a * unit_var(&ctx, &c, tau))
            })
            .collect()
    }

    /// Noise exponent α for the EDF at τ, from the model's local log-log slope μ of AVAR
    /// (power law τ^μ ↔ α = −μ − 1): μ ≤ −1.5 → 2 (Q), ≤ −0.5 → 0 (N), ≤ 0.5 → −1 (B),
    /// else −2 (K; the ramp has no convergent power-law EDF, RWFM is the nearest).
    pub fn dominant_alpha(&self, tau: f64) -> Alpha {
        let h = 0.05f64;
        let (a, b) = (self.avar(tau * (-h).exp()), self.avar(tau * h.exp()));
        if !(a > 0.0 && b > 0.0) {
            return 0;
        }
        let mu = (b / a).ln() / (2.0 * h);
        if mu <= -1.5 {
            2
        } else if mu <= -0.5 {
            0
        } else if mu <= 0.5 {
            -1
        } else {
            -2
        }
    }
}
