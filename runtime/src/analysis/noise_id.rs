//! Lag-1 autocorrelation noise identification (Riley & Greenhall, "Power law noise
//! identification using the lag 1 autocorrelation", 2004; SP 1065 §5.5.6).
//!
//! On the phase θ decimated by m: remove a quadratic, compute the lag-1 autocorrelation r1,
//! δ = r1/(1+r1); while δ ≥ 0.25 difference once more (d ≤ 2). Then p = −2(δ + d) and the
//! rate-PSD exponent is α = round(p) + 2 (white angle 2 … random-walk rate −2).

use std::vec::Vec;

use super::point::Alpha;
use super::theta::{Phase, Theta};

/// Fewest decimated points for which the estimate is trusted (Riley: ≥ 30).
const MIN_POINTS: usize = 32;
/// Points used at most: the identification is a local property, 2^16 points give δ to
/// ~±0.01, and this bounds time and memory at m = 1 on long records.
const MAX_POINTS: usize = 1 << 16;

/// α at averaging factor m, or None when too few decimated points remain.
pub fn lag1_alpha(theta: &Theta, m: usize) -> Option<Alpha> {
    if m == 0 {
        return None;
    }
    let mut x: Vec<f64> = match theta.phase() {
        Phase::F64(v) => v.iter().step_by(m).take(MAX_POINTS).copied().collect(),
        Phase::I64(v) => v
            .iter()
            .step_by(m)
            .take(MAX_POINTS)
            .map(|&c| c as f64)
            .collect(),
    };
    if x.len() < MIN_POINTS {
        return None;
    }
    detrend_quadratic(&mut x);
    let mut d = 0;
    loop {
        let r1 = lag1(&x)?;
        let delta = r1 / (1.0 + r1);
        if delta < 0.25 || d >= 2 {
            let p = -2.0 * (delta + d as f64);
            return Some((p.round() as Alpha + 2).clamp(-2, 2));
        }
        for i in 0..x.len() - 1 {
            x[i] = x[i + 1] - x[i];
        }
        x.pop();
        d += 1;
        if x.len() < MIN_POINTS {
            return None;
        }
    }
}

fn lag1(x: &[f64]) -> Option<f64> {
    let n = x.len() as f64;
    let mean = x.iter().sum::<f64>() / n;
    let mut num = 0.0;
    let mut den = 0.0;
    for i in 0..x.len() {
        let a = x[i] - mean;
        den += a * a;
        if i + 1 < x.len() {
            num += a * (x[i + 1] - mean);
        }
    }
    // Constant data: no noise to identify.
    if den > 0.0 { Some(num / den) } else { None }
}

/// Subtract the least-squares quadratic in the index, using orthogonal polynomials on the
/// centred index (no normal-equation cancellation).
fn detrend_quadratic(x: &mut [f64]) {
    let n = x.len();
    if n < 3 {
        return;
    }
    let c = (n as f64 - 1.0) / 2.0;
    let t = |i: usize| i as f64 - c;
    // p0 = 1, p1 = t, p2 = t² − mean(t²): orthogonal on a symmetric grid.
    let t2_mean = (0..n).map(|i| t(i) * t(i)).sum::<f64>() / n as f64;
    let p2 = |i: usize| t(i) * t(i) - t2_mean;
    let (mut s0, mut s1, mut s2, mut n1, mut n2) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, &v) in x.iter().enumerate() {
        s0 += v;
        s1 += v * t(i);
        s2 += v * p2(i);
        n1 += t(i) * t(i);
        n2 += p2(i) * p2(i);
    }
    let (c0, c1, c2) = (s0 / n as f64, s1 / n1, if n2 > 0.0 { s2 / n2 } else { 0.0 });
    for (i, v) in x.iter_mut().enumerate() {
        *v -= c0 + c1 * t(i) + c2 * p2(i);
    }
}
