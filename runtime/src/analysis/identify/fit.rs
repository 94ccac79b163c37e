//! The fit of one model structure (components with their nonlinear parameters fixed): the
//! amplitudes θ ≥ 0 minimise the log-domain χ²
//! `Σ ((ln σ̂²ᵢ − bᵢ − ln m(τᵢ; θ)) / sᵢ)²`, with bᵢ = ψ(νᵢ/2) + ln(2/νᵢ) the mean and
//! sᵢ² = ψ′(νᵢ/2) the variance of ln(χ²_ν/ν) — the exact log-bias and log-variance of an
//! estimate with ν EDF. Solved by Gauss–Newton with NNLS steps (the model is linear in θ, its
//! logarithm is not), step-halved when χ² rises.

use std::vec;
use std::vec::Vec;

use super::basis::{Comp, Ctx, dlog_shape, smooth_shapes, unit_var};
use crate::math::nnls::nnls;
use crate::math::qr;
use crate::math::special::{digamma, trigamma};

/// The data in the form the fit uses.
#[derive(Debug, Clone)]
pub struct Data {
    /// τ, s.
    pub tau: Vec<f64>,
    /// ln σ̂² − b: the de-biased log variance.
    pub y: Vec<f64>,
    /// Standard deviation of ln σ̂².
    pub s: Vec<f64>,
    /// The correlation between the points' log variances that a model implies (from
    /// [`super::corr`]); None for independent points. The fit itself stays diagonally
    /// weighted (robust to a misfit of the curve's shape); the standard errors (sandwich)
    /// and the goodness of fit use this.
    pub corr: Option<Vec<Vec<f64>>>,
    /// χ² is divided by this in the BIC: the Satterthwaite scale of the diagonal χ² under
    /// `corr` (1 for independent points).
    pub scale: f64,
}

impl Data {
    /// From (τ, σ̂², ν) triples (all positive).
    pub fn new(pts: &[(f64, f64, f64)]) -> Data {
        let tau = pts.iter().map(|p| p.0).collect();
        let y = pts
            .iter()
            .map(|&(_, v, nu)| v.ln() - (digamma(nu / 2.0) + (2.0 / nu).ln()))
            .collect();
        let s = pts
            .iter()
            .map(|&(_, _, nu)| trigamma(nu / 2.0).sqrt())
            .collect();
        Data {
            tau,
            y,
            s,
            corr: None,
            scale: 1.0,
        }
    }

    /// The same points with correlated log variances (`r`: their correlation matrix) and
    /// the BIC's χ² scale.
    pub fn correlated(&self, r: Vec<Vec<f64>>, scale: f64) -> Data {
        Data {
            corr: Some(r),
            scale,
            ..self.clone()
        }
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.tau.len()
    }
}

/// A fitted structure.
#[derive(Debug, Clone)]
pub struct Fit {
    /// The components.
    pub comps: Vec<Comp>,
    /// Their amplitudes θ ≥ 0.
    pub theta: Vec<f64>,
    /// Log-domain χ² (diagonal weights).
    pub chi2: f64,
    /// The data's BIC scale ([`Data::scale`]).
    pub scale: f64,
}

impl Fit {
    /// Free parameters: every amplitude plus the shape parameters.
    pub fn params(&self) -> usize {
        self.comps.iter().map(|c| 1 + c.shape_params()).sum()
    }

    /// Bayesian information criterion on the log-domain χ² (Schwarz 1978):
    /// χ²/g + p ln n, equal to −2 ln L + const for independent Gaussian log-variances
    /// (g = 1); with correlated points χ² is first brought to the scale of a χ² by g.
    pub fn bic(&self, n: usize) -> f64 {
        self.chi2 / self.scale + self.params() as f64 * (n as f64).ln()
    }

    /// Model variance at τ.
    pub fn model(&self, ctx: &Ctx, tau: f64) -> f64 {
        self.comps
            .iter()
            .zip(&self.theta)
            .map(|(c, t)| t * unit_var(ctx, c, tau))
            .sum()
    }
}

fn chi2_of(d: &Data, model: &[f64]) -> f64 {
    let mut r: Vec<f64> = Vec::with_capacity(d.len());
    for ((y, m), s) in d.y.iter().zip(model).zip(&d.s) {
        if !(*m > 0.0) {
            return f64::INFINITY;
        }
        r.push((y - m.ln()) / s);
    }
    r.iter().map(|v| v * v).sum()
}

fn apply(x: &[Vec<f64>], theta: &[f64]) -> Vec<f64> {
    (0..x.first().map_or(0, Vec::len))
        .map(|i| x.iter().zip(theta).map(|(c, t)| c[i] * t).sum())
        .collect()
}

/// Fit the amplitudes of `comps` to `d`.
pub fn fit(ctx: &Ctx, d: &Data, comps: &[Comp]) -> Fit {
    let x: Vec<Vec<f64>> = comps
        .iter()
        .map(|c| d.tau.iter().map(|&t| unit_var(ctx, c, t)).collect())
        .collect();
    let mut theta = vec![0.0; comps.len()];
    let mut chi2 = f64::INFINITY;
    // Linearisation point: the de-biased estimates themselves on the first pass.
    let mut m0: Vec<f64> = d.y.iter().map(|y| y.exp()).collect();
    for _ in 0..40 {
        // ln m ≈ ln m0 + (Xθ − m0)/m0: rows weighted 1/(m0 s), target m0 (1 + y − ln m0).
        let w: Vec<f64> = m0.iter().zip(&d.s).map(|(m, s)| 1.0 / (m * s)).collect();
        let cols: Vec<Vec<f64>> = x
            .iter()
            .map(|c| c.iter().zip(&w).map(|(v, wi)| v * wi).collect())
            .collect();
        let norms: Vec<f64> = cols
            .iter()
            .map(|c| qr::norm2(c).max(f64::MIN_POSITIVE))
            .collect();
        let scaled: Vec<Vec<f64>> = cols
            .iter()
            .zip(&norms)
            .map(|(c, n)| c.iter().map(|v| v / n).collect())
            .collect();
        let rhs: Vec<f64> = (0..d.len())
            .map(|i| w[i] * m0[i] * (1.0 + d.y[i] - m0[i].ln()))
            .collect();
        let (z, _) = nnls(&scaled, &rhs);
        let step: Vec<f64> = z.iter().zip(&norms).map(|(v, n)| v / n).collect();
        // Step-halve towards the previous θ while χ² rises (θ stays ≥ 0 on the segment).
        let mut cand = step.clone();
        let mut c2 = chi2_of(d, &apply(&x, &cand));
        let mut halvings = 0;
        while c2 > chi2 && halvings < 20 {
            for (c, t) in cand.iter_mut().zip(&theta) {
                *c = 0.5 * (*c + *t);
            }
            c2 = chi2_of(d, &apply(&x, &cand));
            halvings += 1;
        }
        if c2 > chi2 {
            break;
        }
        let done = (chi2 - c2).abs() <= 1e-9 * c2.max(1e-300);
        theta = cand;
        chi2 = c2;
        m0 = apply(&x, &theta);
        if done || m0.iter().any(|m| !(*m > 0.0)) {
            break;
        }
    }
    Fit {
        comps: comps.to_vec(),
        theta,
        chi2,
        scale: d.scale,
    }
}

/// A covariance matrix with its rows' labels: (index into the components, 0 for the
/// amplitude or 1 + k for ln of smooth shape k: Tc, then f0).
pub type Labelled = (Vec<(usize, u8)>, Vec<Vec<f64>>);

/// The design columns of `f`'s free parameters at its θ (rows divided by model·s): the
/// amplitude of each component with θ > 0, then ln of its smooth shapes.
fn labelled_columns(ctx: &Ctx, d: &Data, f: &Fit) -> (Vec<(usize, u8)>, Vec<Vec<f64>>) {
    let model: Vec<f64> = d.tau.iter().map(|&t| f.model(ctx, t)).collect();
    let mut labels = Vec::new();
    let mut cols = Vec::new();
    for (j, c) in f.comps.iter().enumerate() {
        if !(f.theta[j] > 0.0) {
            continue;
        }
        labels.push((j, 0));
        cols.push(
            (0..d.len())
                .map(|i| unit_var(ctx, c, d.tau[i]) / (model[i] * d.s[i]))
                .collect::<Vec<f64>>(),
        );
        for k in 0..smooth_shapes(c) {
            labels.push((j, 1 + k as u8));
            cols.push(
                (0..d.len())
                    .map(|i| f.theta[j] * dlog_shape(ctx, c, k, d.tau[i]) / (model[i] * d.s[i]))
                    .collect(),
            );
        }
    }
    (labels, cols)
}

/// Covariance of the free parameters of `f` (see [`labelled_columns`]); None when singular.
pub fn covariance(ctx: &Ctx, d: &Data, f: &Fit) -> Option<Labelled> {
    let (labels, cols) = labelled_columns(ctx, d, f);
    cov_of(d, &labels, cols)
}

/// Covariance of the amplitudes of `comps` at θ (also where some θ are 0: the unconstrained
/// local curvature, used for upper bounds).
pub fn amplitude_covariance(ctx: &Ctx, d: &Data, f: &Fit) -> Option<Labelled> {
    let model: Vec<f64> = d.tau.iter().map(|&t| f.model(ctx, t)).collect();
    let labels: Vec<(usize, u8)> = (0..f.comps.len()).map(|j| (j, 0)).collect();
    let cols = f
        .comps
        .iter()
        .map(|c| {
            (0..d.len())
                .map(|i| unit_var(ctx, c, d.tau[i]) / (model[i] * d.s[i]))
                .collect()
        })
        .collect();
    cov_of(d, &labels, cols)
}

fn cov_of(d: &Data, labels: &[(usize, u8)], cols: Vec<Vec<f64>>) -> Option<Labelled> {
    if cols.is_empty() || cols[0].len() < cols.len() {
        return None;
    }
    let norms: Vec<f64> = cols.iter().map(|c| qr::norm2(c)).collect();
    if norms.iter().any(|n| !(*n > 0.0 && n.is_finite())) {
        return None;
    }
    let scaled: Vec<Vec<f64>> = cols
        .iter()
        .zip(&norms)
        .map(|(c, n)| c.iter().map(|v| v / n).collect())
        .collect();
    let rows = scaled[0].len();
    let q = qr::householder(scaled.clone(), vec![0.0; rows])?;
    // Refuse a numerically singular system rather than report huge, meaningless errors.
    let sv = qr::singular_values(&q.r);
    let (smax, smin) = sv
        .iter()
        .fold((0.0f64, f64::INFINITY), |(a, b), &s| (a.max(s), b.min(s)));
    if !(smin > 1e-10 * smax) {
        return None;
    }
    let g = qr::gram_inverse(&q.r)?;
    let p = labels.len();
    // Correlated points: the sandwich (JᵀJ)⁻¹ JᵀCJ (JᵀJ)⁻¹ of the diagonally weighted fit.
    let g = match &d.corr {
        Some(c) => {
            let cj: Vec<Vec<f64>> = scaled
                .iter()
                .map(|col| (0..rows).map(|i| qr::dot(&c[i], col)).collect())
                .collect();
            let b: Vec<Vec<f64>> = (0..p)
                .map(|a| (0..p).map(|k| qr::dot(&scaled[a], &cj[k])).collect())
                .collect();
            let gb: Vec<Vec<f64>> = (0..p)
                .map(|a| {
                    (0..p)
                        .map(|k| (0..p).map(|l| g[a][l] * b[l][k]).sum())
                        .collect()
                })
                .collect();
            (0..p)
                .map(|a| {
                    (0..p)
                        .map(|k| (0..p).map(|l| gb[a][l] * g[l][k]).sum())
                        .collect()
                })
                .collect()
        }
        None => g,
    };
    let cov = (0..p)
        .map(|a| (0..p).map(|b| g[a][b] / (norms[a] * norms[b])).collect())
        .collect();
    Some((labels.to_vec(), cov))
}

/// Satterthwaite's match of the diagonal χ² of a fit with design columns `cols` (rows
/// divided by s) to g·χ²_h under the points' correlation C: the residuals are (I − H)e,
/// e ~ N(0, C), so χ² has mean tr M and variance 2 tr M², M = (I − H) C (I − H).
/// Independent points give g = 1, h = n − p.
pub fn satterthwaite(d: &Data, cols: &[Vec<f64>]) -> (f64, f64) {
    let n = d.len();
    // Orthonormal basis of the columns (modified Gram–Schmidt, dependent ones dropped).
    let mut basis: Vec<Vec<f64>> = Vec::new();
    for c in cols {
        let mut v = c.clone();
        let n0 = qr::norm2(&v);
        for q in &basis {
            let a = qr::dot(q, &v);
            for (x, y) in v.iter_mut().zip(q) {
                *x -= a * y;
            }
        }
        let nv = qr::norm2(&v);
        if nv > 1e-10 * n0 && nv > 0.0 {
            basis.push(v.iter().map(|x| x / nv).collect());
        }
    }
    let Some(c) = &d.corr else {
        let dof = (n - basis.len()) as f64;
        return (1.0, dof);
    };
    // P = I − QQᵀ; M = P C P.
    let proj = |v: &[f64]| -> Vec<f64> {
        let mut out = v.to_vec();
        for q in &basis {
            let a = qr::dot(q, v);
            for (x, y) in out.iter_mut().zip(q) {
                *x -= a * y;
            }
        }
        out
    };
    let pc: Vec<Vec<f64>> = c.iter().map(|row| proj(row)).collect(); // rows of C P (C symmetric)
    let pcp: Vec<Vec<f64>> = (0..n)
        .map(|j| proj(&(0..n).map(|i| pc[i][j]).collect::<Vec<f64>>()))
        .collect();
    let tr: f64 = (0..n).map(|i| pcp[i][i]).sum();
    let tr2: f64 = pcp.iter().flatten().map(|v| v * v).sum();
    if !(tr > 0.0 && tr2 > 0.0) {
        return (1.0, (n - basis.len()) as f64);
    }
    (tr2 / tr, tr * tr / tr2)
}

/// The design columns of `f`'s free parameters at its θ.
pub fn free_columns(ctx: &Ctx, d: &Data, f: &Fit) -> Vec<Vec<f64>> {
    labelled_columns(ctx, d, f).1
}
