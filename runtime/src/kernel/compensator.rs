//! The compensator (paper eq. 3 with eq. 7–8): `ω′ = (u − S0·b′(T,Ṫ)) / S′(T,Ṫ)`, `no_std`.
//!
//! `b′` and `S′` are the model's thermal polynomials (the calibration's estimates); the
//! turn-on draws are unknown to the compensator and stay in the residual, as in the paper's
//! δω = Δb + δS·ω + ε. Per sample:
//!
//! 1. Ṫ from the causal estimator ([`crate::kernel::tdot`]) fed with the measured temperature.
//! 2. T clamped to the calibrated range (a cubic extrapolates like z³); flag
//!    [`Flags::OUT_OF_RANGE`]. A non-finite temperature is flagged the same way and replaced
//!    by the last finite one (T_ref before any).
//! 3. `S′/S0` must lie in `[1 − ε, 1 + ε]`; otherwise it is clamped to that interval and
//!    [`Flags::SF_GUARD`] set — never a division by ~0, ±inf or a sign flip.
//! 4. `|u| ≥ u_max` sets [`Flags::SATURATED`]: the estimate of such a sample is not trusted.
//!
//! A digital gyro's counts go in as they are (S0 in counts per rad/s); a Δθ output's counts
//! per sample are first divided by dt (`u = c / dt`, counts per second; S0 in counts per rad).

use crate::kernel::error::KernelError;
use crate::kernel::tdot::{TdotConfig, TdotEstimator};
use crate::kernel::thermal::ThermalCoeffs;

/// Per-sample flags, a bit set.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
pub struct Flags(pub u8);

impl Flags {
    /// No flag set.
    pub const NONE: Flags = Flags(0);
    /// The measured temperature was outside the calibrated range (or not finite) and clamped.
    pub const OUT_OF_RANGE: Flags = Flags(1);
    /// The input was at or beyond the output range `±u_max`.
    pub const SATURATED: Flags = Flags(2);
    /// `S′/S0` left `[1 − ε, 1 + ε]` and was clamped.
    pub const SF_GUARD: Flags = Flags(4);
    /// The Ṫ estimator's window is not full yet; Ṫ = 0 was used.
    pub const TDOT_WARMUP: Flags = Flags(8);

    /// Every flag of `other` is set (false for an empty `other`).
    pub fn contains(self, other: Flags) -> bool {
        self.0 & other.0 == other.0 && other.0 != 0
    }
    /// No flag set.
    pub fn is_empty(self) -> bool {
        self.0 == 0
    }
    /// Set the flags of `other`.
    pub fn insert(&mut self, other: Flags) {
        self.0 |= other.0;
    }
}

/// Everything the compensator needs, as plain `Copy` data (the code generator folds it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CompensatorParams {
    /// Nominal scale factor S0, V per rad/s.
    pub s0: f64,
    /// Output range in volts (or counts, counts per second), `S0 · range`.
    pub u_max: f64,
    /// The input is a Δθ count per sample: `u = input / dt` before everything else.
    pub delta_theta: bool,
    /// Thermal model and its calibrated range (min, max) in K; `None`: ω′ = u/S0.
    pub thermal: Option<(ThermalCoeffs, (f64, f64))>,
    /// Relative S′ guard ε (0.05 = 5 %).
    pub sf_guard: f64,
    /// Settings of the causal Ṫ estimator.
    pub tdot: TdotConfig,
}

/// One compensated sample.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// Compensated rate ω′, rad/s.
    pub rate_rad_s: f64,
    /// What happened on this sample.
    pub flags: Flags,
}

/// The causal compensator: measured voltage and temperature in, rate estimate out, sample by sample.
#[derive(Debug, Clone)]
pub struct Compensator {
    p: CompensatorParams,
    dt: f64,
    tdot: Option<TdotEstimator>,
    last_temp_k: f64,
}

impl Compensator {
    /// The compensator of `p` at sample period `dt`; errors name the unusable parameter.
    pub fn new(p: CompensatorParams, dt: f64) -> Result<Self, KernelError> {
        if !(p.s0.is_finite() && p.s0 != 0.0) {
            return Err(KernelError::NotPositive("scale factor S0"));
        }
        if !(p.u_max > 0.0) {
            return Err(KernelError::NotPositive("output range u_max"));
        }
        if !(p.sf_guard > 0.0 && p.sf_guard < 1.0) {
            return Err(KernelError::OutOfRange("S' guard must lie in (0, 1)"));
        }
        let (tdot, last_temp_k) = match &p.thermal {
            Some((th, (lo, hi))) => {
                if !(lo <= hi) {
                    return Err(KernelError::OutOfRange("calibrated range is inverted"));
                }
                (Some(TdotEstimator::new(p.tdot, dt)?), th.t_ref_k)
            }
            None => {
                crate::kernel::gm::check_dt(dt)?;
                (None, 0.0)
            }
        };
        Ok(Self {
            p,
            dt,
            tdot,
            last_temp_k,
        })
    }

    /// The parameters it was built with.
    pub fn params(&self) -> &CompensatorParams {
        &self.p
    }

    /// Compensate one output sample `u_v` (V) with the measured gyro temperature (K).
    pub fn compensate(&mut self, u_v: f64, temp_measured_k: f64) -> Estimate {
        let u_v = if self.p.delta_theta {
            u_v / self.dt
        } else {
            u_v
        };
        let mut flags = Flags::NONE;
        if !(u_v.abs() < self.p.u_max) {
            flags.insert(Flags::SATURATED);
        }
        let s0 = self.p.s0;
        let (Some((th, (lo, hi))), Some(est)) = (&self.p.thermal, &mut self.tdot) else {
            return Estimate {
                rate_rad_s: u_v / s0,
                flags,
            };
        };
        let mut temp = temp_measured_k;
        if temp.is_finite() {
            self.last_temp_k = temp;
        } else {
            flags.insert(Flags::OUT_OF_RANGE);
            temp = self.last_temp_k;
        }
        let tdot = est.push(temp);
        // A model without Ṫ terms does not use Ṫ: no warm-up to flag (as generated code).
        if !est.ready() && th.uses_tdot() {
            flags.insert(Flags::TDOT_WARMUP);
        }
        if temp < *lo || temp > *hi {
            flags.insert(Flags::OUT_OF_RANGE);
            temp = temp.clamp(*lo, *hi);
        }
        let dtk = temp - th.t_ref_k;
        let mut s = th.scale(s0, dtk, tdot);
        let ratio = s / s0;
        let eps = self.p.sf_guard;
        if !(ratio >= 1.0 - eps && ratio <= 1.0 + eps) {
            flags.insert(Flags::SF_GUARD);
            // NaN compares false with everything: fall back to the nominal S0.
            let r = if ratio.is_nan() {
                1.0
            } else {
                ratio.clamp(1.0 - eps, 1.0 + eps)
            };
            s = s0 * r;
        }
        let rate = match th.bias(None, dtk, tdot) {
            Some(b) => (u_v - s0 * b) / s,
            None => u_v / s,
        };
        Estimate {
            rate_rad_s: rate,
            flags,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn params(sf_t: [f64; 4]) -> CompensatorParams {
        let th = ThermalCoeffs::new(298.15, [1e-5, 0.0, 0.0, 0.0], [0.0; 2], sf_t, [0.0; 2]);
        CompensatorParams {
            s0: 0.4,
            u_max: 1.05,
            delta_theta: false,
            thermal: Some((th, (233.15, 333.15))),
            sf_guard: 0.05,
            tdot: TdotConfig {
                block_s: 1.0,
                window_blocks: 4,
            },
        }
    }

    #[test]
    fn inverts_the_model_inside_the_range() {
        let mut c = Compensator::new(params([1e-3, 0.0, 0.0, 0.0]), 1.0).unwrap();
        let omega = 0.1;
        let s = 0.4 * (1.0 + 1e-3);
        let u = s * omega + 0.4 * 1e-5;
        let mut e = c.compensate(u, 300.0);
        for _ in 0..5 {
            e = c.compensate(u, 300.0);
        }
        assert!((e.rate_rad_s - omega).abs() < 1e-15);
        assert!(e.flags.is_empty(), "{:?}", e.flags);
    }

    #[test]
    fn guard_and_saturation_flags() {
        // ΔS_T = −1 at the reference: S' = 0 must not be divided by.
        let mut c = Compensator::new(params([-1.0, 0.0, 0.0, 0.0]), 1.0).unwrap();
        let e = c.compensate(2.0, 298.15);
        assert!(e.flags.contains(Flags::SF_GUARD) && e.flags.contains(Flags::SATURATED));
        assert!(e.rate_rad_s.is_finite() && e.rate_rad_s > 0.0);
        let e = c.compensate(0.1, f64::NAN);
        assert!(e.flags.contains(Flags::OUT_OF_RANGE) && e.rate_rad_s.is_finite());
    }
}
