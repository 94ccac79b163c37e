//! First-order thermal lag from ambient to gyro temperature, in the lag-error form
//! (math-reference §1.4).
//!
//! The state is `e = T_e − T`. For an ambient `T_e` linear between samples (first-order hold,
//! exact for piecewise-linear chamber profiles), with `x = h/τ`, `φ = exp(−x)`,
//! `γ = −expm1(−x)/x`:
//!
//! ```text
//! e_{k+1} = φ·e_k + γ·(T_e[k+1] − T_e[k]),   T_k = T_e[k] − e_k,   Ṫ_k = e_k / τ
//! ```
//!
//! Ṫ comes from the state itself, never from `(T_e − T)/τ` by subtraction (which loses
//! everything when τ ≪ h). For `x > 40`, φ = 0 and γ = 1/x (then Ṫ = ΔT_e/h exactly up to
//! rounding). For `x < 1e-8`, γ = 1 − x/2. Why `e` starts at 0: the gyro is taken to have
//! soaked at the initial ambient temperature before the run (T_0 = T_e[0], Ṫ_0 = 0).

use crate::kernel::error::KernelError;
use crate::kernel::gm::{PHI_CLAMP_X, check_dt};

/// The lag recursion's constants and state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lag {
    /// Pole φ = exp(−dt/τ).
    pub phi: f64,
    /// Interval-average gain γ = (1 − φ)/(dt/τ).
    pub gamma: f64,
    /// Time constant τ, s.
    pub tau: f64,
    /// Lag error `T_e − T`, K.
    pub e: f64,
    /// Ambient temperature of the previous sample, K (`None` before the first sample).
    pub prev_ambient: Option<f64>,
}

impl Lag {
    /// Lag with time constant `tau` (> 0, may be +∞ only if you want a frozen gyro) at period `dt`.
    pub fn new(tau: f64, dt: f64) -> Result<Self, KernelError> {
        if !(tau > 0.0) || tau.is_nan() {
            return Err(KernelError::NotPositive("warm-up time constant"));
        }
        check_dt(dt)?;
        let x = dt / tau;
        let (phi, gamma) = if x > PHI_CLAMP_X {
            (0.0, 1.0 / x)
        } else if x < 1e-8 {
            (libm::exp(-x), 1.0 - 0.5 * x)
        } else {
            (libm::exp(-x), -libm::expm1(-x) / x)
        };
        Ok(Self {
            phi,
            gamma,
            tau,
            e: 0.0,
            prev_ambient: None,
        })
    }

    /// Feed the ambient temperature of this sample; returns `(T, Ṫ)` of the gyro at this sample.
    ///
    /// Order: `e ← φ·e + γ·(T_e − T_e,prev)` (skipped at the first sample), `T = T_e − e`,
    /// `Ṫ = e / τ`.
    #[inline(always)]
    pub fn step(&mut self, ambient: f64) -> (f64, f64) {
        if let Some(prev) = self.prev_ambient {
            self.e = self.phi * self.e + self.gamma * (ambient - prev);
        }
        self.prev_ambient = Some(ambient);
        (ambient - self.e, self.e / self.tau)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exact lagged response to a ramp `T_e = T0 + r t` from rest at T0:
    /// `e(t) = r τ (1 − exp(−t/τ))`.
    #[test]
    fn ramp_response_is_exact() {
        let (tau, dt, r) = (600.0, 0.5, 2.0 / 60.0);
        let mut lag = Lag::new(tau, dt).unwrap();
        for k in 0..20_000u32 {
            let t = k as f64 * dt;
            let (temp, tdot) = lag.step(233.15 + r * t);
            let e = -r * tau * libm::expm1(-t / tau);
            assert!((temp - (233.15 + r * t - e)).abs() < 1e-9, "k = {k}");
            assert!((tdot - e / tau).abs() < 1e-13, "k = {k}");
        }
    }

    #[test]
    fn gamma_series_is_continuous() {
        // Either side of the switch at x = 1e-8, γ = 1 − x/2 + x²/6 − … to rounding.
        for x in [0.99e-8, 1.01e-8, 1e-6] {
            let g = Lag::new(1.0, x).unwrap().gamma;
            assert!((g - (1.0 - x / 2.0 + x * x / 6.0)).abs() < 2e-16, "x = {x}");
        }
    }
}
