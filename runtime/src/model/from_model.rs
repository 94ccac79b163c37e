//! Compensator parameters from the shared model contract.

use super::types::GyroModel;
use crate::kernel::KernelError;
use crate::kernel::compensator::{Compensator, CompensatorParams};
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
        Self {
            s0,
            u_max: s0.abs() * model.range_rad_s,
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

impl Compensator {
    /// `Compensator::new(CompensatorParams::from_model(model, TdotConfig::default()), dt)`.
    pub fn from_model(model: &GyroModel, dt: f64) -> Result<Self, KernelError> {
        Compensator::new(
            CompensatorParams::from_model(model, TdotConfig::default()),
            dt,
        )
    }
}
