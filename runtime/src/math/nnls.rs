//! Lawson–Hanson active-set non-negative least squares (Solving Least Squares Problems,
//! 1974, ch. 23) for small dense problems, with Householder QR for each passive-set solve.

use std::vec;
use std::vec::Vec;

use super::qr;

/// Solve min ‖A x − b‖ subject to x ≥ 0. `a` is column-major: `a[j]` is column j (all of
/// length `b.len()`). Returns x and the passive (positive) set.
pub fn nnls(a: &[Vec<f64>], b: &[f64]) -> (Vec<f64>, Vec<bool>) {
    let n = a.len();
    let mut x = vec![0.0; n];
    let mut passive = vec![false; n];
    if n == 0 || b.is_empty() {
        return (x, passive);
    }
    // A gradient component below this is rounding noise of Aᵀb, not a descent direction.
    let tol = 1e-12
        * gradient(a, b, &x)
            .iter()
            .fold(0.0f64, |s, v| s.max(v.abs()));
    for _outer in 0..3 * n + 3 {
        let w = gradient(a, b, &x);
        let cand = (0..n)
            .filter(|&j| !passive[j] && w[j] > tol)
            .max_by(|&i, &j| w[i].total_cmp(&w[j]));
        let Some(t) = cand else { break };
        passive[t] = true;
        for _inner in 0..3 * n + 3 {
            let z = solve_passive(a, b, &passive);
            if (0..n).all(|j| !passive[j] || z[j] > 0.0) {
                x = z;
                break;
            }
            // Step from x towards z until the first passive coefficient hits zero.
            let mut step = 1.0f64;
            for j in 0..n {
                if passive[j] && z[j] <= 0.0 {
                    let d = x[j] - z[j];
                    if d > 0.0 {
                        step = step.min(x[j] / d);
                    } else {
                        step = 0.0;
                    }
                }
            }
            for j in 0..n {
                x[j] += step * (z[j] - x[j]);
                if passive[j] && x[j] <= 0.0 {
                    passive[j] = false;
                    x[j] = 0.0;
                }
            }
            if !passive.iter().any(|&p| p) {
                break;
            }
        }
    }
    (x, passive)
}

/// Aᵀ(b − A x).
fn gradient(a: &[Vec<f64>], b: &[f64], x: &[f64]) -> Vec<f64> {
    let mut r = b.to_vec();
    for (c, &xj) in a.iter().zip(x) {
        for (ri, ci) in r.iter_mut().zip(c) {
            *ri -= ci * xj;
        }
    }
    a.iter()
        .map(|c| c.iter().zip(&r).map(|(ci, ri)| ci * ri).sum())
        .collect()
}

/// Unconstrained least squares on the passive columns (others 0), Householder QR.
fn solve_passive(a: &[Vec<f64>], b: &[f64], passive: &[bool]) -> Vec<f64> {
    let cols: Vec<usize> = (0..a.len()).filter(|&j| passive[j]).collect();
    let sol = lstsq(&cols.iter().map(|&j| a[j].clone()).collect::<Vec<_>>(), b);
    let mut z = vec![0.0; a.len()];
    for (k, &j) in cols.iter().enumerate() {
        z[j] = sol[k];
    }
    z
}

/// min ‖C y − b‖ by the shared Householder QR; rank-deficient directions get 0. Fewer rows
/// than columns are padded with zero rows, which leaves the problem unchanged.
fn lstsq(cols: &[Vec<f64>], b: &[f64]) -> Vec<f64> {
    let rows = b.len().max(cols.len());
    let pad = |v: &[f64]| {
        let mut v = v.to_vec();
        v.resize(rows, 0.0);
        v
    };
    match qr::householder(cols.iter().map(|c| pad(c)).collect(), pad(b)) {
        Some(f) => qr::solve_upper_rank_deficient(&f.r, &f.qtb, 1e-13),
        None => vec![0.0; cols.len()],
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unconstrained_solution_when_positive() {
        // b = 2·c0 + 3·c1 exactly.
        let c0 = vec![1.0, 1.0, 1.0, 1.0];
        let c1 = vec![0.0, 1.0, 2.0, 3.0];
        let b: Vec<f64> = (0..4).map(|i| 2.0 + 3.0 * i as f64).collect();
        let (x, p) = nnls(&[c0, c1], &b);
        assert!((x[0] - 2.0).abs() < 1e-12 && (x[1] - 3.0).abs() < 1e-12);
        assert!(p[0] && p[1]);
    }

    #[test]
    fn negative_coefficient_clamped() {
        // Unconstrained fit of b = 2 − 0.5 i has a negative slope; NNLS must return slope 0 and
        // the best constant (the mean of b, 1) instead.
        let c0 = vec![1.0; 5];
        let c1: Vec<f64> = (0..5).map(|i| i as f64).collect();
        let b: Vec<f64> = (0..5).map(|i| 2.0 - 0.5 * i as f64).collect();
        let (x, p) = nnls(&[c0, c1], &b);
        assert_eq!(x[1], 0.0);
        assert!(!p[1]);
        assert!((x[0] - 1.0).abs() < 1e-12);
    }
}
