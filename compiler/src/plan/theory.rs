//! Exact second-order statistics of each random unit as the runtime generates it
//! (math-reference §1), for the planner's predictions.
//!
//! Two statistics per unit, both for the discrete sequence the simulator produces:
//! its Allan variance at cluster size `m`, and the variance of the *in-run bias change*
//! `x̄[0, N) − x̄[0, n)` (the scene mean minus the mean over the first `n` samples).

use sagnac_runtime::theory;

/// A random (or deterministic ramp) unit of the noise model, rates in rad/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Stat {
    /// Angle quantization Q (rad): `y_k = (Q/dt)(w_{k+1} − w_k)`.
    Quantization(f64),
    /// White rate samples with variance `s²` per sample (ARW `N` has `s² = N²/dt`).
    White(f64),
    /// Rate random walk K (rad/s/√s), interval-averaged, starting at 0.
    Rrw(f64),
    /// Rate ramp R (rad/s²), deterministic.
    Ramp(f64),
    /// Point-sampled first-order GM: stationary σ, correlation time Tc.
    Gm {
        /// Stationary σ, rad/s.
        sigma: f64,
        /// Correlation time Tc, s.
        tc: f64,
    },
}

impl Stat {
    /// Allan variance at cluster size `m` (τ = m·dt), exact for the generated sequence.
    pub fn avar(&self, m: u64, dt: f64) -> f64 {
        let tau = m as f64 * dt;
        match *self {
            Stat::Quantization(q) => theory::quantization(q, tau),
            Stat::White(s2) => s2 / m as f64,
            Stat::Rrw(k) => theory::rrw(k, tau),
            Stat::Ramp(r) => theory::ramp(r, tau),
            Stat::Gm { sigma, tc } => theory::gm_discrete(sigma, dt / tc, m),
        }
    }

    /// `E[(x̄[0,n_all) − x̄[0,n_start))²]` over runs, `n_start ≤ n_all` samples.
    pub fn bias_change_var(&self, n_all: u64, n_start: u64, dt: f64) -> f64 {
        let (na, ns) = (n_all as f64, n_start as f64);
        match *self {
            // Mean of n samples = Q(w_n − w_0)/(n dt): three independent normals.
            Stat::Quantization(q) => {
                let g = q / dt;
                g * g * (1.0 / (na * na) + 1.0 / (ns * ns) + (1.0 / ns - 1.0 / na).powi(2))
            }
            Stat::White(s2) => s2 * (1.0 / ns - 1.0 / na),
            // Brownian b from 0: E[W̄_a W̄_b] = b/2 − b²/(6a) (b ≤ a), E[W̄_a²] = a/3.
            Stat::Rrw(k) => {
                let (t, l) = (na * dt, ns * dt);
                k * k * (t / 3.0 - 2.0 * l / 3.0 + l * l / (3.0 * t))
            }
            // Mean of R·k·dt over k < n is R·dt·(n − 1)/2.
            Stat::Ramp(r) => (r * dt * (na - ns) / 2.0).powi(2),
            Stat::Gm { sigma, tc } => gm_bias_change_var(sigma, dt / tc, n_all, n_start),
        }
    }

    /// `Var(x̄)`: variance over runs of the unit's mean over the `n` samples of the scene.
    pub fn mean_var(&self, n: u64, dt: f64) -> f64 {
        let nf = n as f64;
        match *self {
            Stat::Quantization(q) => 2.0 * (q / (nf * dt)).powi(2),
            Stat::White(s2) => s2 / nf,
            // Interval-averaged walk from 0: the scene mean of a Brownian path has var T/3.
            Stat::Rrw(k) => k * k * nf * dt / 3.0,
            Stat::Ramp(r) => (r * dt * (nf - 1.0) / 2.0).powi(2),
            Stat::Gm { sigma, tc } => sigma * sigma * corr_sum(dt / tc, nf) / (nf * nf),
        }
    }

    /// `E[(x̄ − x_0)²]`: how far the scene mean drifts from the unit's start value (what a
    /// fold into a per-run constant misses). Equal to [`Stat::mean_var`] except for GM units.
    pub fn drift_var(&self, n: u64, dt: f64) -> f64 {
        match *self {
            Stat::Gm { sigma, tc } => {
                let (nf, x) = (n as f64, dt / tc);
                // Cov(x̄, x_0)/σ² = (1/N) Σ_{k<N} φ^k = (1 − φ^N)/(N(1 − φ)).
                let cov = if x > sagnac_runtime::gm::PHI_CLAMP_X {
                    1.0 / nf
                } else {
                    (-nf * x).exp_m1() / (nf * (-x).exp_m1())
                };
                let v = 1.0 + corr_sum(x, nf) / (nf * nf) - 2.0 * cov;
                sigma * sigma * v.max(0.0)
            }
            _ => self.mean_var(n, dt),
        }
    }

    /// `E[(1/N) Σ_k (x_k − x̄)²]`: the mean square of the unit about its scene mean.
    pub fn var_about_mean(&self, n: u64, dt: f64) -> f64 {
        let nf = n as f64;
        let t = nf * dt;
        match *self {
            Stat::Quantization(q) => 2.0 * (q / dt).powi(2) * (1.0 - 1.0 / (nf * nf)),
            Stat::White(s2) => s2 * (1.0 - 1.0 / nf),
            // A Brownian path's mean square about its own mean over [0, T] is T/6 on average.
            Stat::Rrw(k) => k * k * t / 6.0,
            Stat::Ramp(r) => r * r * t * t / 12.0,
            Stat::Gm { sigma, tc } => {
                sigma * sigma * (1.0 - corr_sum(dt / tc, nf) / (nf * nf)).max(0.0)
            }
        }
    }
}

/// `Σ_{i,j<n} φ^|i−j|` for `φ = exp(−x)` (x > 40: φ = 0 as in the runtime's clamp).
fn corr_sum(x: f64, n: f64) -> f64 {
    if x > sagnac_runtime::gm::PHI_CLAMP_X {
        return n;
    }
    let phi = (-x).exp();
    let a = -(-x).exp_m1(); // 1 − φ
    let an = -(-n * x).exp_m1(); // 1 − φⁿ
    n * (1.0 + phi) / a - 2.0 * phi * an / (a * a)
}

/// Discrete AR(1) form of the bias change: nested means over `[0, n_s)` ⊂ `[0, n_a)`.
fn gm_bias_change_var(sigma: f64, x: f64, n_all: u64, n_start: u64) -> f64 {
    let (na, ns) = (n_all as f64, n_start as f64);
    let s_a = corr_sum(x, na);
    let s_s = corr_sum(x, ns);
    // Σ_{i<ns} Σ_{ns≤j<na} φ^(j−i) = φ(1−φ^ns)(1−φ^(na−ns))/(1−φ)².
    let cross = if x > sagnac_runtime::gm::PHI_CLAMP_X {
        0.0
    } else {
        let a = -(-x).exp_m1();
        (-x).exp() * -(-ns * x).exp_m1() * -(-(na - ns) * x).exp_m1() / (a * a)
    };
    let v = s_a / (na * na) + s_s / (ns * ns) - 2.0 * (s_s + cross) / (na * ns);
    sigma * sigma * v.max(0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Brute-force nested-mean variance from the AR(1) autocovariance.
    fn brute(x: f64, na: usize, ns: usize) -> f64 {
        let phi = (-x).exp();
        let c = |i: usize, j: usize| phi.powi((i as i64 - j as i64).unsigned_abs() as i32);
        let mut v = 0.0;
        for i in 0..na {
            for j in 0..na {
                let wi = 1.0 / na as f64 - if i < ns { 1.0 / ns as f64 } else { 0.0 };
                let wj = 1.0 / na as f64 - if j < ns { 1.0 / ns as f64 } else { 0.0 };
                v += wi * wj * c(i, j);
            }
        }
        v
    }

    #[test]
    fn gm_bias_change_matches_brute_force() {
        for x in [1e-4, 0.05, 0.7, 3.0] {
            let got = Stat::Gm {
                sigma: 1.0,
                tc: 1.0 / x,
            }
            .bias_change_var(300, 7, 1.0);
            let want = brute(x, 300, 7);
            assert!((got / want - 1.0).abs() < 1e-9, "x = {x}: {got} vs {want}");
        }
    }

    #[test]
    fn mean_and_drift_of_a_slow_gm() {
        // u = T/Tc ≪ 1: Var(x̄) → σ², E[(x̄ − x_0)²] → σ²·2u/3 − …
        let s = Stat::Gm {
            sigma: 1.0,
            tc: 1e6,
        };
        assert!((s.mean_var(1000, 1.0) - 1.0).abs() < 1e-3);
        let u = 1e-3;
        assert!((s.drift_var(1000, 1.0) / (2.0 * u / 3.0) - 1.0).abs() < 2e-3);
        assert_eq!(Stat::White(4.0).drift_var(100, 1.0), 0.04);
    }

    #[test]
    fn white_and_walk_limits() {
        // A GM with φ = 0 is white with variance σ²: both forms agree exactly.
        let g = Stat::Gm {
            sigma: 2.0,
            tc: 1e-3,
        }
        .bias_change_var(1000, 10, 1.0);
        let w = Stat::White(4.0).bias_change_var(1000, 10, 1.0);
        assert!((g / w - 1.0).abs() < 1e-12);
        // RRW: a walk from 0, no start window (n_start = 1 sample ≈ 0 s) → T/3 − … ≈ K²T/3.
        let r = Stat::Rrw(1.0).bias_change_var(1_000_000, 1, 1e-3);
        assert!((r / (1000.0 / 3.0) - 1.0).abs() < 1e-3);
    }
}
