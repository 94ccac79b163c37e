//! Noise identification on the Allan polynomial (math-reference §3.1):
//! σ²(τ) = Σ_{k=−2}^{2} A_k τ^k by weighted non-negative least squares with IRLS weights
//! from the model, column scaling, and standard errors from (XᵀWX)⁻¹ on the active set.

use std::vec::Vec;

use super::error::AnalysisError;
use super::estimators::Kind;
use super::point::{AllanPoint, Alpha};
use crate::math::nnls::nnls;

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

/// One identified coefficient, in the input's units (rate u, angle u·s):
/// Q [u·s], N [u·√s], B [u], K [u/√s], R [u/s].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Term {
    /// Coefficient value (0 when the NNLS bound is active).
    pub value: f64,
    /// Standard error from the active-set covariance; None at the bound.
    pub std_err: Option<f64>,
    /// 95 % interval, mapped from A_k ± 1.96 SE(A_k) (so it stays ≥ 0).
    pub ci95: (f64, f64),
    /// False when the term never exceeds 30 % of the model σ² over the fitted τ range.
    pub identified: bool,
    /// The polynomial coefficient A_k and its standard error.
    pub a: f64,
    /// 1σ standard error of the fitted Allan-polynomial coefficient, when it could be estimated.
    pub a_std_err: Option<f64>,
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
    /// Bias instability B.
    pub b: Term,
    /// Rate random walk K.
    pub k: Term,
    /// Rate ramp R.
    pub r: Term,
    /// Smallest deviation over the fitted points and its τ.
    pub min_dev: f64,
    /// τ of the smallest deviation, s.
    pub min_tau: f64,
    /// "Bias drift" as some makers define it: σ_min / 0.6643 (IEEE 952 flat-floor reading).
    pub b_from_min: f64,
    /// Points used, τ range.
    pub points: usize,
    /// τ range of the points used (first, last), s.
    pub tau_range: (f64, f64),
    /// Reduced χ² of the final weighted fit (≈ 1 when the model and the EDFs are right).
    pub chi2_red: f64,
}

/// Exponents k of τ^k in column order Q, N, B, K, R.
const POW: [i32; 5] = [-2, -1, 0, 1, 2];
/// (2 ln 2)/π: flicker-floor factor of the Allan variance.
const FLICKER: f64 = 2.0 * core::f64::consts::LN_2 / core::f64::consts::PI;
/// sqrt((2 ln 2)/π) = 0.66428: B = σ_min / this.
pub const FLOOR_FACTOR: f64 = 0.664_282_518_816_422_5;
/// IRLS passes after the first (estimate-weighted) one.
const IRLS_PASSES: usize = 4;
/// Contribution threshold for "identified".
const IDENTIFIED_FRACTION: f64 = 0.3;

/// Variance multiplier c_k with A_k τ^k = c_k · coef² · τ^k for the estimator family.
/// AVAR: 3, 1, 2ln2/π, 1/3, 1/2 (IEEE 952). OHVAR (math-reference §2.1): 10/3, 1,
/// 0.81128·2ln2/π, 1/6, and no ramp term (the Hadamard variance is blind to it).
fn multipliers(kind: Kind) -> Result<[f64; 5], AnalysisError> {
    match kind {
        Kind::Oadev | Kind::Adev | Kind::Totdev => Ok([3.0, 1.0, FLICKER, 1.0 / 3.0, 0.5]),
        Kind::Ohdev => Ok([10.0 / 3.0, 1.0, 0.811_28 * FLICKER, 1.0 / 6.0, 0.0]),
        Kind::Mdev => Err(AnalysisError::Fit(
            "the modified Allan variance has no simple polynomial; use oadev, adev, ohdev or totdev"
                .into(),
        )),
    }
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

/// Identify Q, N, B, K, R from Allan-type variances of `kind`.
pub fn identify(points: &[FitPoint], kind: Kind) -> Result<NoiseFit, AnalysisError> {
    let c = multipliers(kind)?;
    let cols: Vec<usize> = (0..5).filter(|&j| c[j] > 0.0).collect();
    for p in points {
        if !(p.tau.is_finite() && p.tau > 0.0 && p.var.is_finite() && p.var >= 0.0) {
            return Err(AnalysisError::Fit(format!(
                "bad point tau {} var {}",
                p.tau, p.var
            )));
        }
    }
    if points.is_empty() {
        return Err(AnalysisError::Fit("no points to fit".into()));
    }
    let vmax = points.iter().fold(0.0f64, |s, p| s.max(p.var));
    let (min_i, min_p) = points
        .iter()
        .enumerate()
        .min_by(|a, b| a.1.var.total_cmp(&b.1.var))
        .ok_or_else(|| AnalysisError::Fit("no points".into()))?;
    let _ = min_i;
    let min_dev = min_p.var.sqrt();
    let tau_range = (
        points.iter().map(|p| p.tau).fold(f64::INFINITY, f64::min),
        points.iter().map(|p| p.tau).fold(0.0, f64::max),
    );
    let fit = if vmax > 0.0 {
        irls(points, &cols, vmax)
    } else {
        Irls::default()
    };
    let a = fit.a;
    let model_at: Vec<f64> = points.iter().map(|p| poly(&a, p.tau)).collect();
    let term = |j: usize| term(j, &c, &fit, points, &model_at);
    Ok(NoiseFit {
        kind,
        q: term(0),
        n: term(1),
        b: term(2),
        k: term(3),
        r: term(4),
        min_dev,
        min_tau: min_p.tau,
        b_from_min: min_dev / FLOOR_FACTOR,
        points: points.len(),
        tau_range,
        chi2_red: fit.chi2_red,
    })
}

/// The iteratively reweighted NNLS fit of the Allan polynomial.
#[derive(Default)]
struct Irls {
    a: [f64; 5],
    active: [bool; 5],
    cov: [[f64; 5]; 5],
    chi2_red: f64,
}

/// Weighted NNLS of the variances on the columns `cols` of the Allan polynomial, reweighted
/// from the model `IRLS_PASSES` times.
fn irls(points: &[FitPoint], cols: &[usize], vmax: f64) -> Irls {
    let mut a = [0.0f64; 5];
    let mut active = [false; 5];
    let mut cov = [[0.0f64; 5]; 5];
    let mut chi2_red = 0.0;
    // Variances must never be 0 in a weight (constant stretches of quantised data).
    let floor = vmax * 1e-12;
    let mut sigma2: Vec<f64> = points.iter().map(|p| p.var.max(floor)).collect();
    for pass in 0..=IRLS_PASSES {
        // Row weight 1/sd(σ̂²) = sqrt(ν/2)/σ², var(σ̂²) ≈ 2σ⁴/ν.
        let w: Vec<f64> = points
            .iter()
            .zip(&sigma2)
            .map(|(p, s2)| (p.edf / 2.0).sqrt() / s2)
            .collect();
        let raw_cols: Vec<Vec<f64>> = cols
            .iter()
            .map(|&j| {
                points
                    .iter()
                    .zip(&w)
                    .map(|(p, wi)| wi * p.tau.powi(POW[j]))
                    .collect()
            })
            .collect();
        // Column scaling to unit norm: τ^-2 … τ^2 spans ~1e12 or more.
        let norms: Vec<f64> = raw_cols
            .iter()
            .map(|col| {
                col.iter()
                    .map(|v| v * v)
                    .sum::<f64>()
                    .sqrt()
                    .max(f64::MIN_POSITIVE)
            })
            .collect();
        let scaled: Vec<Vec<f64>> = raw_cols
            .iter()
            .zip(&norms)
            .map(|(col, nrm)| col.iter().map(|v| v / nrm).collect())
            .collect();
        let rhs: Vec<f64> = points.iter().zip(&w).map(|(p, wi)| wi * p.var).collect();
        let (x, passive) = nnls(&scaled, &rhs);
        a = [0.0; 5];
        active = [false; 5];
        for (k, &j) in cols.iter().enumerate() {
            a[j] = x[k] / norms[k];
            active[j] = passive[k] && x[k] > 0.0;
        }
        let model: Vec<f64> = points.iter().map(|p| poly(&a, p.tau)).collect();
        if pass == IRLS_PASSES {
            let resid: f64 = points
                .iter()
                .zip(&w)
                .zip(&model)
                .map(|((p, wi), mo)| (wi * (p.var - mo)).powi(2))
                .sum();
            let dof = points.len() as f64 - active.iter().filter(|&&b| b).count() as f64;
            chi2_red = if dof > 0.0 { resid / dof } else { f64::NAN };
            cov = covariance(&scaled, &norms, cols, &active);
            break;
        }
        // Next weights from the model; fall back to the estimate where the model is 0.
        sigma2 = model
            .iter()
            .zip(points)
            .map(|(mo, p)| if *mo > floor { *mo } else { p.var.max(floor) })
            .collect();
    }
    Irls {
        a,
        active,
        cov,
        chi2_red,
    }
}

/// Term `j` of the fit: value `√(A/c)`, its standard error and 95 % interval, and whether it
/// matters anywhere in the fitted range.
fn term(j: usize, c: &[f64; 5], fit: &Irls, points: &[FitPoint], model_at: &[f64]) -> Term {
    let (a, active, cov) = (&fit.a, &fit.active, &fit.cov);
    let cj = c[j];
    let value = if cj > 0.0 { (a[j] / cj).sqrt() } else { 0.0 };
    let se_a = if active[j] {
        Some(cov[j][j].max(0.0).sqrt())
    } else {
        None
    };
    // d sqrt(A/c)/dA = 1/(2 c v).
    let std_err = se_a.filter(|_| value > 0.0).map(|s| s / (2.0 * cj * value));
    let z = 1.959_963_984_540_054;
    let ci95 = match se_a {
        Some(s) if cj > 0.0 => (
            ((a[j] - z * s).max(0.0) / cj).sqrt(),
            ((a[j] + z * s) / cj).sqrt(),
        ),
        _ => (value, value),
    };
    let identified = a[j] > 0.0
        && points
            .iter()
            .zip(model_at)
            .any(|(p, &mo)| mo > 0.0 && a[j] * p.tau.powi(POW[j]) > IDENTIFIED_FRACTION * mo);
    Term {
        value,
        std_err,
        ci95,
        identified,
        a: a[j],
        a_std_err: se_a,
    }
}

fn poly(a: &[f64; 5], tau: f64) -> f64 {
    a.iter().zip(POW).map(|(ak, k)| ak * tau.powi(k)).sum()
}

/// (XᵀWX)⁻¹ of the active columns in A-units: inverse of the scaled normal matrix, unscaled.
fn covariance(
    scaled: &[Vec<f64>],
    norms: &[f64],
    cols: &[usize],
    active: &[bool; 5],
) -> [[f64; 5]; 5] {
    let idx: Vec<usize> = (0..cols.len()).filter(|&k| active[cols[k]]).collect();
    let p = idx.len();
    let mut out = [[0.0; 5]; 5];
    if p == 0 {
        return out;
    }
    let mut g = vec![vec![0.0; p]; p];
    for (r, &i) in idx.iter().enumerate() {
        for (s, &j) in idx.iter().enumerate() {
            g[r][s] = scaled[i].iter().zip(&scaled[j]).map(|(a, b)| a * b).sum();
        }
    }
    let Some(inv) = invert_spd(&g) else {
        return out;
    };
    for (r, &i) in idx.iter().enumerate() {
        for (s, &j) in idx.iter().enumerate() {
            out[cols[i]][cols[j]] = inv[r][s] / (norms[i] * norms[j]);
        }
    }
    out
}

/// Inverse of a small symmetric positive-definite matrix by Cholesky; None if singular.
/// (Index loops: the triangular recurrences read clearer with explicit indices.)
#[allow(clippy::needless_range_loop)]
fn invert_spd(g: &[Vec<f64>]) -> Option<Vec<Vec<f64>>> {
    let n = g.len();
    let mut l = vec![vec![0.0; n]; n];
    for i in 0..n {
        for j in 0..=i {
            let mut s = g[i][j];
            for k in 0..j {
                s -= l[i][k] * l[j][k];
            }
            if i == j {
                if s <= 1e-14 * g[i][i].abs() {
                    return None;
                }
                l[i][i] = s.sqrt();
            } else {
                l[i][j] = s / l[j][j];
            }
        }
    }
    // inv = L⁻ᵀ L⁻¹; solve column by column.
    let mut inv = vec![vec![0.0; n]; n];
    for c in 0..n {
        let mut y = vec![0.0; n];
        for i in 0..n {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for k in 0..i {
                s -= l[i][k] * y[k];
            }
            y[i] = s / l[i][i];
        }
        let mut x = vec![0.0; n];
        for i in (0..n).rev() {
            let mut s = y[i];
            for k in i + 1..n {
                s -= l[k][i] * x[k];
            }
            x[i] = s / l[i][i];
        }
        for i in 0..n {
            inv[i][c] = x[i];
        }
    }
    Some(inv)
}

impl NoiseFit {
    /// The polynomial coefficients A_k (k = −2..2) as fitted.
    pub fn coefficients(&self) -> [f64; 5] {
        [self.q.a, self.n.a, self.b.a, self.k.a, self.r.a]
    }

    /// Model variance at τ.
    pub fn avar(&self, tau: f64) -> f64 {
        poly(&self.coefficients(), tau)
    }

    /// Each term's variance contribution at τ, order Q, N, B, K, R.
    pub fn contributions(&self, tau: f64) -> [f64; 5] {
        let a = self.coefficients();
        core::array::from_fn(|j| a[j] * tau.powi(POW[j]))
    }

    /// Noise exponent α of the term that dominates at τ (for the EDF): Q → 2, N → 0, B → −1,
    /// K and R → −2 (the ramp has no convergent power-law EDF; RWFM is the nearest).
    pub fn dominant_alpha(&self, tau: f64) -> Alpha {
        let c = self.contributions(tau);
        let (j, v) = c
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap_or((1, &0.0));
        if *v <= 0.0 {
            return 0;
        }
        [2, 0, -1, -2, -2][j]
    }
}
