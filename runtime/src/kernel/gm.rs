//! First-order Gauss–Markov section: the exact AR(1) step (math-reference §1.2).
//!
//! `x_{k+1} = φ·x_k + drive·w_k` with `φ = exp(−h/Tc)` and
//! `drive = s·√(1 − φ²)`, `1 − φ² = −expm1(−2h/Tc)` (never `1 − φ·φ`: it cancels for h ≪ Tc).
//! For `h/Tc > 40`, φ < 4e-18 is below one ulp of any sum it enters, so it is set to 0 exactly;
//! this also keeps φ from ever being subnormal (708 < h/Tc < 745), which would slow every
//! multiply by ~19x.

use crate::kernel::error::KernelError;

/// Above this `h/Tc` the pole is clamped to φ = 0 (white noise with variance s²).
pub const PHI_CLAMP_X: f64 = 40.0;

/// `exp(−x)` with the clamp to 0 for `x > 40` (never subnormal).
#[inline]
pub fn decay(x: f64) -> f64 {
    if x > PHI_CLAMP_X { 0.0 } else { libm::exp(-x) }
}

/// One GM section: pole, drive gain and state. Fields are public so that generated code can
/// hold the same values as folded constants and call the same [`GmSection::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GmSection {
    /// Pole φ = exp(−dt/Tc).
    pub phi: f64,
    /// Drive gain multiplying the unit normal.
    pub drive: f64,
    /// State x_k.
    pub x: f64,
}

impl GmSection {
    /// Section with stationary standard deviation `sigma` and correlation time `tc`, sampled
    /// every `dt`; the state starts at 0 (see [`GmSection::start_stationary`]).
    pub fn new(sigma: f64, tc: f64, dt: f64) -> Result<Self, KernelError> {
        check_section(sigma, "GM sigma", tc, dt)?;
        let x = dt / tc;
        let (phi, one_minus_phi2) = if x > PHI_CLAMP_X {
            (0.0, 1.0)
        } else {
            (libm::exp(-x), -libm::expm1(-2.0 * x))
        };
        Ok(Self {
            phi,
            drive: sigma * libm::sqrt(one_minus_phi2),
            x: 0.0,
        })
    }

    /// Section parameterised by its driving intensity `q` (`dx = −x/Tc dt + q dW`), so that
    /// `tc = ∞` (a random walk, `drive = q√h`) is a valid limit:
    /// `drive = q·√(Tc/2 · (−expm1(−2h/Tc)))`.
    pub fn from_intensity(q: f64, tc: f64, dt: f64) -> Result<Self, KernelError> {
        check_section(q, "GM intensity", tc, dt)?;
        if tc == f64::INFINITY {
            return Ok(Self {
                phi: 1.0,
                drive: q * libm::sqrt(dt),
                x: 0.0,
            });
        }
        let x = dt / tc;
        let (phi, var) = if x > PHI_CLAMP_X {
            (0.0, 0.5 * tc)
        } else {
            (libm::exp(-x), 0.5 * tc * -libm::expm1(-2.0 * x))
        };
        Ok(Self {
            phi,
            drive: q * libm::sqrt(var),
            x: 0.0,
        })
    }

    /// Stationary start: `x_0 = sigma·w` (so the process has no transient).
    #[inline]
    pub fn start_stationary(&mut self, sigma: f64, w: f64) {
        self.x = sigma * w;
    }

    /// Advance one sample with the unit normal `w`; returns the new state
    /// `x ← φ·x + drive·w` (multiply, multiply, add; no FMA).
    #[inline(always)]
    pub fn step(&mut self, w: f64) -> f64 {
        self.x = self.phi * self.x + self.drive * w;
        self.x
    }
}

/// The checks both constructors share: the named gain `x` ≥ 0, `tc` > 0 (may be +∞), `dt`.
fn check_section(x: f64, what: &'static str, tc: f64, dt: f64) -> Result<(), KernelError> {
    if !(x.is_finite() && x >= 0.0) {
        return Err(KernelError::NotNonNegative(what));
    }
    if !(tc > 0.0) || tc.is_nan() {
        return Err(KernelError::NotPositive("GM correlation time"));
    }
    check_dt(dt)
}

pub(crate) fn check_dt(dt: f64) -> Result<(), KernelError> {
    if dt > 0.0 && dt.is_finite() {
        Ok(())
    } else {
        Err(KernelError::NotPositive("sample period dt"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn clamp_gives_exact_zero_and_never_subnormal() {
        for x in [40.0001, 708.5, 720.0, 744.9, 1e3, 1e6, 1e300] {
            let g = GmSection::new(2.0, 1.0 / x, 1.0).unwrap();
            assert_eq!(g.phi, 0.0, "x = {x}");
            assert_eq!(g.drive, 2.0);
        }
        for x in [1e-17, 1e-3, 1.0, 39.9] {
            let g = GmSection::new(1.0, 1.0, x).unwrap();
            assert!(g.phi.is_normal() && g.drive.is_normal(), "x = {x}");
        }
    }

    #[test]
    fn drive_uses_expm1_for_tiny_steps() {
        // 1 − φ² ≈ 2x for x → 0; the naive form returns 0 at x = 1e-17.
        let x = 1e-17;
        let g = GmSection::new(1.0, 1.0, x).unwrap();
        let exact = libm::sqrt(2.0 * x);
        assert!((g.drive / exact - 1.0).abs() < 1e-15);
        let phi = libm::exp(-x);
        assert_eq!(1.0 - phi * phi, 0.0, "the naive form must fail here");
    }

    #[test]
    fn intensity_form_tends_to_random_walk() {
        let rw = GmSection::from_intensity(3.0, f64::INFINITY, 0.01).unwrap();
        let near = GmSection::from_intensity(3.0, 1e15, 0.01).unwrap();
        assert_eq!(rw.phi, 1.0);
        assert!((near.drive / rw.drive - 1.0).abs() < 1e-14);
    }

    #[test]
    fn bad_parameters_are_errors() {
        assert!(GmSection::new(1.0, 0.0, 1.0).is_err());
        assert!(GmSection::new(-1.0, 1.0, 1.0).is_err());
        assert!(GmSection::new(1.0, 1.0, f64::NAN).is_err());
    }
}
