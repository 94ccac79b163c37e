//! Exact expected Allan variances of the generated sequences (math-reference §1), for tests,
//! for the identification's model curves and for anyone checking a simulation.
//!
//! `m` is the cluster size (τ = m·dt); all results are AVAR (variance), in the squared units
//! of the rate.

use core::f64::consts::{LN_2, PI};

/// Quantization Q (angle): `3Q²/τ²`, exact for every m.
pub fn quantization(q: f64, tau: f64) -> f64 {
    3.0 * q * q / (tau * tau)
}

/// Angle random walk N: `N²/τ`, exact for every m.
pub fn arw(n: f64, tau: f64) -> f64 {
    n * n / tau
}

/// Rate random walk K (interval-averaged generator): `K²τ/3`, exact for every m.
pub fn rrw(k: f64, tau: f64) -> f64 {
    k * k * tau / 3.0
}

/// Rate ramp R: `R²τ²/2`.
pub fn ramp(r: f64, tau: f64) -> f64 {
    0.5 * r * r * tau * tau
}

/// Bias-instability floor `(2 ln2/π)·B²`.
pub fn bias_instability_floor(b: f64) -> f64 {
    2.0 * LN_2 / PI * b * b
}

/// Exact AVAR of a point-sampled stationary AR(1) sequence (GM section with stationary
/// variance `s²`, `x = dt/Tc`), for cluster size `m`:
/// `A(m) = s²/m² [ m + 2φ(m(1−φ) − (1−φᵐ))/(1−φ)² − φ(1−φᵐ)²/(1−φ)² ]`,
/// with `1−φ = −expm1(−x)` and `1−φᵐ = −expm1(−m x)`.
pub fn gm_discrete(s: f64, x: f64, m: u64) -> f64 {
    gm_discrete_at(s, x, m as f64)
}

/// [`gm_discrete`] at a real averaging factor m ≥ 1: the same closed form, smooth between the
/// integers (a model curve drawn or fitted at any τ, not a staircase).
pub fn gm_discrete_at(s: f64, x: f64, mf: f64) -> f64 {
    if x > crate::kernel::gm::PHI_CLAMP_X {
        // White: AVAR of m-averages of white noise.
        return s * s / mf;
    }
    let phi = libm::exp(-x);
    let a = -libm::expm1(-x);
    let am = -libm::expm1(-mf * x);
    let inner = mf + 2.0 * phi * (mf * a - am) / (a * a) - phi * am * am / (a * a);
    s * s * inner / (mf * mf)
}

/// Exact AVAR of a multi-rate GM section (stationary variance `s²`) that takes the exact
/// k-step AR(1) transition every `k` samples (`u = k·dt/Tc`, pole `ρ = e^−u`) and holds its
/// value in between, at cluster size `m`, averaged over the phase of the clusters against the
/// update grid (what the overlapping estimator averages over). With that phase average the
/// held sequence is stationary with the autocovariance of the AR(1) blocks interpolated
/// linearly between multiples of k: `R(qk + r) = s²ρ^q (1 − r(1−ρ)/k)`, `0 ≤ r < k`; then
/// `A(m) = (4S(m) − S(2m))/(2m²)` with `S(j) = Σ_{|d|<j} (j − |d|) R(d)` in closed form.
/// `k = 1` is [`gm_discrete`] (same value to rounding).
pub fn gm_held(s: f64, u: f64, k: u64, m: u64) -> f64 {
    let sum = |j: u64| 2.0 * held_weighted_sum(u, k, j) - j as f64;
    let mf = m as f64;
    s * s * (4.0 * sum(m) - sum(2 * m)) / (2.0 * mf * mf)
}

/// Variance of the mean of `n` samples of the held sequence of [`gm_held`] (phase-averaged):
/// `S(n)/n²`.
pub fn gm_held_mean_var(s: f64, u: f64, k: u64, n: u64) -> f64 {
    let nf = n as f64;
    s * s * (2.0 * held_weighted_sum(u, k, n) - nf) / (nf * nf)
}

/// `T(j) = Σ_{d<j} (j − d)·R(d)/s²` for the held autocovariance of [`gm_held`]: full blocks
/// `q < Q = ⌊j/k⌋` in closed form (geometric sums via expm1), the partial block by its
/// polynomial sums.
fn held_weighted_sum(u: f64, k: u64, j: u64) -> f64 {
    let (q, p) = (j / k, (j % k) as f64);
    let kf = k as f64;
    let white = u > crate::kernel::gm::PHI_CLAMP_X;
    let rho = if white { 0.0 } else { libm::exp(-u) };
    let a1 = if white { 1.0 } else { -libm::expm1(-u) }; // 1 − ρ
    let beta = a1 / kf;
    // Σ_{r<k} r and Σ r², and the per-block coefficients of Σ_r (J − r)(1 − βr) = J·a − c.
    let s1 = kf * (kf - 1.0) / 2.0;
    let s2 = (kf - 1.0) * kf * (2.0 * kf - 1.0) / 6.0;
    let (a, c) = (kf - beta * s1, s1 - beta * s2);
    // G0 = Σ_{q<Q} ρ^q, H = Σ_{q<Q} (Q − q) ρ^q; ρ^Q.
    let (g0, h, rho_q) = if q == 0 {
        (0.0, 0.0, 1.0)
    } else if white {
        (1.0, q as f64, 0.0)
    } else if q <= 64 {
        // Short sums directly: the closed form of H cancels when Q(1 − ρ) is small.
        let (mut g0, mut h, mut r) = (0.0, 0.0, 1.0);
        for i in 0..q {
            g0 += r;
            h += (q - i) as f64 * r;
            r *= rho;
        }
        (g0, h, libm::exp(-(q as f64) * u))
    } else {
        let qf = q as f64;
        let aq = -libm::expm1(-qf * u); // 1 − ρ^Q
        (aq / a1, qf / a1 - rho * aq / (a1 * a1), 1.0 - aq)
    };
    let t1 = p * (p - 1.0) / 2.0;
    let t2 = (p - 1.0) * p * (2.0 * p - 1.0) / 6.0;
    kf * a * h + (p * a - c) * g0 + rho_q * (p * p - t1 - beta * (p * t1 - t2))
}

/// Continuous-time GM AVAR `s²(2u − 3 + 4e^−u − e^−2u)/u²`, `u = τ/Tc` (series below 1e-3).
pub fn gm_continuous(s: f64, tau: f64, tc: f64) -> f64 {
    let u = tau / tc;
    if u < 1e-3 {
        s * s * (2.0 * u / 3.0 - u * u / 2.0 + 7.0 * u * u * u / 30.0)
    } else {
        let em = libm::expm1(-u);
        let em2 = libm::expm1(-2.0 * u);
        // 2u − 3 + 4e^−u − e^−2u = 2u + 4·expm1(−u) − expm1(−2u)  (the constants cancel exactly)
        s * s * (2.0 * u + 4.0 * em - em2) / (u * u)
    }
}

/// Kasdin flicker AVAR relative to `(2 ln2/π)B²` at small m (math-reference §1.3 table,
/// stationary limit). `None` where the table has no entry; for m ≥ 1024 it is 1.0001 → 1.
pub fn kasdin_ratio(m: u64) -> Option<f64> {
    Some(match m {
        1 => 1.0 / LN_2,
        2 => 1.1542,
        4 => 1.0500,
        8 => 1.0154,
        16 => 1.0046,
        64 => 1.0004,
        256 => 1.0000,
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn discrete_gm_tends_to_continuous_for_fine_sampling() {
        // dt ≪ Tc: the point-sampled AR(1) AVAR approaches the continuous formula.
        let (s, tc, dt) = (1.0, 10.0, 1e-4);
        for m in [10_000u64, 50_000, 200_000] {
            let d = gm_discrete(s, dt / tc, m);
            let c = gm_continuous(s, m as f64 * dt, tc);
            assert!((d / c - 1.0).abs() < 2e-3, "m = {m}: {d} vs {c}");
        }
        // Peak 0.61736 s at τ = 1.8927 Tc.
        assert!((libm::sqrt(gm_continuous(1.0, 1.8927, 1.0)) - 0.61736).abs() < 1e-5);
    }

    #[test]
    fn discrete_gm_white_limit() {
        assert_eq!(gm_discrete(2.0, 100.0, 4), 1.0);
        // m = 1: AVAR = s²(1 − φ).
        let x = 0.3;
        assert!((gm_discrete(1.0, x, 1) - (1.0 - libm::exp(-x))).abs() < 1e-15);
    }

    /// Brute force for [`gm_held`]: the exact covariance of the held sequence at each phase
    /// of the update grid, the Allan weights applied, averaged over the phases.
    fn held_brute(u: f64, k: usize, m: usize) -> f64 {
        let rho = libm::exp(-u);
        let mut total = 0.0;
        for phase in 0..k {
            let block = |i: usize| ((i + phase) / k) as i64;
            let w = |i: usize| if i < m { -1.0 } else { 1.0 } / m as f64;
            let mut v = 0.0;
            for i in 0..2 * m {
                for j in 0..2 * m {
                    let d = (block(i) - block(j)).unsigned_abs() as i32;
                    v += w(i) * w(j) * libm::pow(rho, d as f64);
                }
            }
            total += v / 2.0;
        }
        total / k as f64
    }

    #[test]
    fn held_gm_matches_brute_force() {
        for (u, k) in [(0.3, 1usize), (0.05, 4), (1e-3, 7), (0.8, 16), (2e-4, 3)] {
            for m in [1usize, 2, 3, 5, 8, 13, 40, 100] {
                let got = gm_held(1.0, u, k as u64, m as u64);
                let want = held_brute(u, k, m);
                assert!(
                    (got / want - 1.0).abs() < 1e-8,
                    "u {u} k {k} m {m}: {got} vs {want}"
                );
            }
        }
        // k = 1 is the plain AR(1) sequence; long sums take the closed form.
        for m in [1u64, 10, 1000, 100_000] {
            let (a, b) = (gm_held(2.0, 1e-3, 1, m), gm_discrete(2.0, 1e-3, m));
            assert!((a / b - 1.0).abs() < 1e-9, "m {m}: {a} vs {b}");
        }
    }
}
