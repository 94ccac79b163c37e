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
    let mf = m as f64;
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
}
