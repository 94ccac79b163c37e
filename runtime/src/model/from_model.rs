//! Compensator parameters from the shared model contract.

use super::types::{DigitalQuantity, GyroModel};
use crate::kernel::KernelError;
use crate::kernel::compensator::{Compensator, CompensatorParams};
use crate::kernel::digital::Register;
use crate::kernel::tdot::TdotConfig;
use crate::kernel::thermal::ThermalCoeffs;

/// Default S′ guard: a FOG's scale factor moves < 1 %, so 5 % means corrupted coefficients
/// or a wild extrapolation.
pub const DEFAULT_SF_GUARD: f64 = 0.05;

impl CompensatorParams {
    /// The compensator of `model` (its thermal polynomials as b′, S′) with the given Ṫ
    /// estimator settings and the default 5 % S′ guard.
    pub fn from_model(model: &GyroModel, tdot: TdotConfig) -> Self {
        let s0 = model.scale_factor_v_per_rad_s;
        let (u_max, delta_theta) = output_range(model);
        Self {
            s0,
            u_max,
            delta_theta,
            thermal: model.thermal.as_ref().map(|th| {
                (
                    ThermalCoeffs::new(th.t_ref_k, th.bias_t, th.bias_tdot, th.sf_t, th.sf_tdot),
                    th.calibrated_k,
                )
            }),
            sf_guard: DEFAULT_SF_GUARD,
            tdot,
        }
    }
}

/// The compensator's saturation level `u_max` and whether its input is a Δθ count: `S0·range`
/// (V, counts, or counts per second), for a rate register the smaller of that and the
/// register's largest count.
pub fn output_range(model: &GyroModel) -> (f64, bool) {
    let u_max = model.scale_factor_v_per_rad_s.abs() * model.range_rad_s;
    match &model.output.digital {
        Some(d) if d.quantity == DigitalQuantity::DeltaTheta => (u_max, true),
        Some(d) => {
            let reg = d.register_bits.and_then(|b| Register::new(b).ok());
            (reg.map_or(u_max, |r| u_max.min(r.max)), false)
        }
        None => (u_max, false),
    }
}

impl Compensator {
    /// `Compensator::new(CompensatorParams::from_model(model, TdotConfig::default()), dt)`.
    pub fn from_model(model: &GyroModel, dt: f64) -> Result<Self, KernelError> {
        Compensator::new(
            CompensatorParams::from_model(model, TdotConfig::default()),
            dt,
        )
    }
}
