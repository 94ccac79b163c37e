//! The analog output chain after `u = S·ω + S0·(b + n)`: optional bandwidth filter, then the
//! saturation clamp, then optional ADC rounding (math-reference §1.5).

use crate::kernel::error::KernelError;
use crate::kernel::gm::{PHI_CLAMP_X, check_dt};

/// Exact first-order low-pass (corner `f_c`, τ_f = 1/(2π f_c)), step-invariant (ZOH) form:
/// `y_k = φ·y_{k−1} + (1 − φ)·u_k`, `φ = exp(−h/τ_f)`, `1 − φ = −expm1(−h/τ_f)`.
///
/// Why ZOH: every simulated sample is an interval value (ARW is integrate-and-dump, N/√dt),
/// i.e. the input is piecewise constant over each sample period, and for such an input the
/// step-invariant recursion is the exact continuous filter response at the sample instants.
/// The filter starts settled on the first input (`y_0 = u_0`), so there is no start transient.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bandwidth {
    /// Pole φ = exp(−h/τ_f).
    pub phi: f64,
    /// `1 − φ`, computed as `−expm1(−h/τ_f)`.
    pub one_minus_phi: f64,
    /// Filter state; `None` before the first sample.
    pub y: Option<f64>,
}

impl Bandwidth {
    /// Filter with corner `corner_hz` sampled every `dt`; both must be positive and finite.
    pub fn new(corner_hz: f64, dt: f64) -> Result<Self, KernelError> {
        if !(corner_hz > 0.0 && corner_hz.is_finite()) {
            return Err(KernelError::NotPositive("bandwidth filter corner"));
        }
        check_dt(dt)?;
        let x = dt * (core::f64::consts::TAU * corner_hz);
        let (phi, one_minus_phi) = if x > PHI_CLAMP_X {
            (0.0, 1.0)
        } else {
            (libm::exp(-x), -libm::expm1(-x))
        };
        Ok(Self {
            phi,
            one_minus_phi,
            y: None,
        })
    }

    /// Order: `φ·y + (1−φ)·u` (two multiplies, one add).
    #[inline(always)]
    pub fn step(&mut self, u: f64) -> f64 {
        let y = match self.y {
            Some(y) => self.phi * y + self.one_minus_phi * u,
            None => u,
        };
        self.y = Some(y);
        y
    }
}

/// Clamp to `[−u_max, u_max]`; the flag is true when the sample was clamped.
/// A NaN input stays NaN and is flagged (it cannot be trusted either).
#[inline(always)]
pub fn saturate(u: f64, u_max: f64) -> (f64, bool) {
    if u > u_max {
        (u_max, true)
    } else if u < -u_max {
        (-u_max, true)
    } else if u.is_nan() {
        (u, true)
    } else {
        (u, false)
    }
}

/// Round to the nearest multiple of the LSB (ties away from zero): `round(u / lsb) · lsb`.
#[inline(always)]
pub fn adc(u: f64, lsb: f64) -> f64 {
    libm::round(u / lsb) * lsb
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn filter_step_response_is_exact() {
        let (fc, dt) = (450.0, 1e-3);
        let mut f = Bandwidth::new(fc, dt).unwrap();
        f.step(0.0);
        for k in 1..50 {
            let y = f.step(1.0);
            let exact = -libm::expm1(-(k as f64) * dt * core::f64::consts::TAU * fc);
            assert!((y - exact).abs() < 1e-15, "k = {k}");
        }
    }

    #[test]
    fn saturation_and_adc() {
        assert_eq!(saturate(1.2, 1.05), (1.05, true));
        assert_eq!(saturate(-1.2, 1.05), (-1.05, true));
        assert_eq!(saturate(0.3, 1.05), (0.3, false));
        assert!(saturate(f64::NAN, 1.05).1);
        assert_eq!(adc(0.26, 0.1), 0.30000000000000004);
        assert_eq!(adc(-0.04, 0.1), -0.0);
    }
}
