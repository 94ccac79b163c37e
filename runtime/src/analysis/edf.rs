//! Equivalent degrees of freedom (EDF) of the variance estimators.
//!
//! * OADEV: NIST SP 1065 Table 5 closed forms (Howe, Allan & Barnes 1981 / Stein 1985).
//! * ADEV, MDEV, OHDEV: Greenhall & Riley, "Uncertainty of stability variances based on
//!   finite differences", PTTI 2003 — the general algorithm, implemented from the paper.
//! * TOTDEV: SP 1065 Table 7, ν = b·(T/τ) − c.
//!
//! N in the formulas below is the number of phase points, Nx = N_rate + 1.

use super::estimators::{Kind, terms};
use super::point::Alpha;
use super::theta::Theta;

/// What the EDF of an estimate depends on besides the noise type: the record length, or a
/// [`Theta`] (whose gaps, if any, split it into independent segments).
pub trait EdfSpan {
    /// EDF of `kind` at averaging factor m.
    fn edf(&self, kind: Kind, alpha: Alpha, m: usize) -> f64;
    /// Rate samples in the record (all segments).
    fn n_rate(&self) -> usize;
}

impl EdfSpan for usize {
    fn edf(&self, kind: Kind, alpha: Alpha, m: usize) -> f64 {
        edf(kind, alpha, m, *self)
    }
    fn n_rate(&self) -> usize {
        *self
    }
}

/// A gapped record: the sum of the segments' EDFs over the segments that hold at least one
/// difference at m. The segments share no difference, so their variance estimates are
/// independent for white noise and nearly so otherwise (the correlation across a gap of the
/// slow noise types is neglected, which makes ν slightly optimistic there).
impl EdfSpan for &Theta {
    fn edf(&self, kind: Kind, alpha: Alpha, m: usize) -> f64 {
        if self.gaps().is_empty() {
            return edf(kind, alpha, m, self.len_rate());
        }
        self.segments()
            .filter(|r| terms(kind, r.len() + 1, m) > 0)
            .map(|r| edf(kind, alpha, m, r.len()))
            .sum()
    }
    fn n_rate(&self) -> usize {
        self.len_rate()
    }
}

/// EDF of `kind` at averaging factor m for N rate samples and noise exponent α (clamped to the
/// domain the formula supports).
pub fn edf(kind: Kind, alpha: Alpha, m: usize, n_rate: usize) -> f64 {
    let nx = n_rate + 1;
    let nu = match kind {
        Kind::Oadev => edf_table5_oadev(alpha, m, nx),
        Kind::Adev => edf_greenhall(alpha, 2, m, m, 1, nx),
        Kind::Mdev => edf_greenhall(alpha, 2, m, 1, m, nx),
        Kind::Ohdev => edf_greenhall(alpha, 3, m, m, m, nx),
        Kind::Totdev => edf_totdev(alpha, m, n_rate),
    };
    if nu.is_finite() && nu > 0.0 {
        nu
    } else {
        edf_simple(m, n_rate)
    }
}

/// EDF of the strided estimators of [`deviations_strided`](super::deviations_strided):
/// Greenhall–Riley with stride m/S, S = min(m, per_tau); unchanged for the other kinds and
/// whenever the stride is 1.
pub fn edf_strided(kind: Kind, alpha: Alpha, m: usize, n_rate: usize, per_tau: usize) -> f64 {
    let stride = (m / per_tau.max(1)).max(1);
    if stride == 1 || !matches!(kind, Kind::Oadev | Kind::Ohdev) {
        return edf(kind, alpha, m, n_rate);
    }
    let d = if kind == Kind::Oadev { 2 } else { 3 };
    // S = m / stride (integer stride, so S may exceed per_tau slightly).
    let s = m / stride;
    let nu = edf_greenhall(alpha, d, m, m, s, n_rate + 1);
    if nu.is_finite() && nu > 0.0 {
        nu
    } else {
        edf_simple(m, n_rate)
    }
}

/// The simple rule (IEEE 952 Annex C): N/m − 1 independent differences; at least 1.
pub fn edf_simple(m: usize, n_rate: usize) -> f64 {
    (n_rate as f64 / m as f64 - 1.0).max(1.0)
}

/// SP 1065 Table 5, overlapping Allan variance; `nx` phase points.
pub fn edf_table5_oadev(alpha: Alpha, m: usize, nx: usize) -> f64 {
    let n = nx as f64;
    let m = m as f64;
    match alpha.clamp(-2, 2) {
        2 => (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m)),
        1 => {
            let a = ((n - 1.0) / (2.0 * m)).ln();
            let b = ((2.0 * m + 1.0) * (n - 1.0) / 4.0).ln();
            (a * b).max(0.0).sqrt().exp()
        }
        0 => {
            (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n) * 4.0 * m * m / (4.0 * m * m + 5.0)
        }
        -1 => {
            if m == 1.0 {
                // The squared numerator: ν ≈ N for a long record (math-reference §2.4).
                2.0 * (n - 2.0) * (n - 2.0) / (2.3 * n - 4.9)
            } else {
                5.0 * n * n / (4.0 * m * (n + 3.0 * m))
            }
        }
        _ => {
            (n - 2.0) / (m * (n - 3.0) * (n - 3.0))
                * ((n - 1.0) * (n - 1.0) - 3.0 * m * (n - 1.0) + 4.0 * m * m)
        }
    }
}

/// SP 1065 Table 7: TOTVAR EDF b(T/τ) − c with T/τ = N/m; angle-noise types use the white
/// rate row (the table has no PM rows), α ≤ −2 the random-walk row.
pub fn edf_totdev(alpha: Alpha, m: usize, n_rate: usize) -> f64 {
    let (b, c) = match alpha {
        a if a >= 0 => (1.50, 0.0),
        -1 => (1.17, 0.22),
        _ => (0.93, 0.36),
    };
    b * (n_rate as f64 / m as f64) - c
}

/// Kernel sw(t) for rate exponent α (Greenhall & Riley 2003, eq. for the generalised
/// autocovariance of the phase): constant factors drop out of the EDF ratio.
fn sw(t: f64, alpha: i32) -> f64 {
    let a = t.abs();
    let tlog = |p: i32| if a == 0.0 { 0.0 } else { t.powi(p) * a.ln() };
    match alpha {
        2 => -a,
        1 => tlog(2),
        0 => a * a * a,
        -1 => tlog(4),
        -2 => a.powi(5),
        -3 => tlog(6),
        _ => a.powi(7),
    }
}

/// sx: the phase averaged over 1/F (F = ∞ means the limit, which raises α by 2).
fn sx(t: f64, f: Option<f64>, alpha: i32) -> f64 {
    match f {
        None => sw(t, alpha + 2),
        Some(f) => f * f * (2.0 * sw(t, alpha) - sw(t - 1.0 / f, alpha) - sw(t + 1.0 / f, alpha)),
    }
}

/// sz: the d-th difference operator's autocorrelation (binomial(2d, d ± k) weights) on sx.
fn sz(t: f64, f: Option<f64>, alpha: i32, d: u32) -> f64 {
    const W: [[f64; 4]; 3] = [
        [2.0, -1.0, 0.0, 0.0],
        [6.0, -4.0, 1.0, 0.0],
        [20.0, -15.0, 6.0, -1.0],
    ];
    let w = &W[(d - 1) as usize];
    let mut s = w[0] * sx(t, f, alpha);
    for (k, &c) in w.iter().enumerate().skip(1).take(d as usize) {
        let k = k as f64;
        s += c * (sx(t - k, f, alpha) + sx(t + k, f, alpha));
    }
    s
}

/// BasicSum(J, M, S, F) of the paper: sz(0)² + (1 − J/M) sz(J/S)² + 2 Σ_{j<J} (1 − j/M) sz(j/S)².
fn basic_sum(j: f64, mm: f64, s: f64, f: Option<f64>, alpha: i32, d: u32) -> f64 {
    let mut sum = sz(0.0, f, alpha, d).powi(2) + (1.0 - j / mm) * sz(j / s, f, alpha, d).powi(2);
    let jn = j as u64;
    for i in 1..jn {
        let i = i as f64;
        sum += 2.0 * (1.0 - i / mm) * sz(i / s, f, alpha, d).powi(2);
    }
    sum
}

/// Largest number of BasicSum terms evaluated directly (the paper's J_max).
const J_MAX: f64 = 100.0;
/// For α = 1 the finite-F kernel is a second difference of t² ln|t| with step 1/F; beyond this
/// F the difference loses digits, and the EDF depends on F only through ln F.
const F_ALPHA1_MAX: f64 = 1.0e4;

/// Greenhall–Riley EDF for a variance built from the d-th difference (d = 2 Allan/modified
/// Allan, d = 3 Hadamard) of phase averaged over m/F samples, stride m/S, `nx` phase points.
/// F = m, S = 1: non-overlapping; F = m, S = m: overlapping; F = 1, S = m: modified.
pub fn edf_greenhall(alpha: Alpha, d: u32, m: usize, f: usize, s: usize, nx: usize) -> f64 {
    if !(1..=3).contains(&d) || m == 0 || f == 0 || s == 0 {
        return f64::NAN;
    }
    // Domain of the variance: α + 2d > 1.
    let alpha = alpha.clamp(2 - 2 * d as i32, 2);
    let (mf, ff, sf, n, df) = (m as f64, f as f64, s as f64, nx as f64, d as f64);
    let modified = f == 1 && m > 1;
    let l = mf / ff + mf * df;
    if n < l {
        return f64::NAN;
    }
    let big_m = 1.0 + (sf * (n - l) / mf).floor();
    let j = big_m.min((df + 1.0) * sf);
    let r = big_m / sf;

    // White angle noise, unmodified: closed form (paper, case α = 2, K = ceil(r) > d).
    if alpha == 2 && !modified && r.ceil() > df {
        let a0 = binom(4 * d, 2 * d) / binom(2 * d, d).powi(2);
        let a1 = df / 2.0;
        return big_m / (a0 - a1 / r);
    }
    // Averaging filter: finite F for modified variances and for α ≥ 1 (where the F → ∞
    // limit does not exist); otherwise the limit F = ∞ once m(d+1) > J_MAX (paper's variant b).
    let f_kernel = if modified || f == 1 {
        Some(ff)
    } else if alpha == 1 {
        Some(ff.min(F_ALPHA1_MAX))
    } else if alpha == 2 || mf * (df + 1.0) <= J_MAX {
        Some(ff)
    } else {
        None
    };
    let sz0 = sz(0.0, f_kernel, alpha, d).powi(2);
    if j <= J_MAX || (alpha == 2 && j <= 1.0e6) {
        return sz0 * big_m / basic_sum(j, big_m, sf, f_kernel, alpha, d);
    }
    // Too many terms: evaluate the same sum on a coarser stride S' with the same r = M/S, so
    // that J' = J_MAX (the paper's m' = J_max/r device, used for every r). The sum is a
    // Riemann sum of a smooth function of j/S, so this changes 1/ν by O(1/J_MAX²).
    let s2 = if r > df + 1.0 {
        J_MAX / (df + 1.0)
    } else {
        J_MAX / r
    };
    let m2 = r * s2;
    let j2 = m2.min((df + 1.0) * s2).floor();
    sz0 * m2 / basic_sum(j2, m2, s2, f_kernel, alpha, d)
}

fn binom(n: u32, k: u32) -> f64 {
    let mut c = 1.0;
    for i in 0..k {
        c = c * f64::from(n - i) / f64::from(i + 1);
    }
    c
}
