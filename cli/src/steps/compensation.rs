//! Compensating a recording with a spec's thermal model (`sagnac compensate`, the demo) and
//! the error against the true rate that both summarise.

use sagnac_runtime::analysis::compare::{BlockStats, block_stats};
use sagnac_runtime::compensator::{Compensator, CompensatorParams, Flags};
use sagnac_runtime::model::GyroModel;
use sagnac_runtime::tdot::TdotConfig;
use sagnac_runtime::thermal::ThermalCoeffs;

/// The compensator of `model` (guard ε = 5 %, causal Ṫ over `window_s` 1 s blocks).
pub fn compensator(model: &GyroModel, dt: f64, window_s: usize) -> Result<Compensator, String> {
    let s0 = model.scale_factor_v_per_rad_s;
    let (u_max, delta_theta) = sagnac_runtime::model::output_range(model);
    let thermal = model.thermal.as_ref().map(|th| {
        (
            ThermalCoeffs::new(th.t_ref_k, th.bias_t, th.bias_tdot, th.sf_t, th.sf_tdot),
            th.calibrated_k,
        )
    });
    Compensator::new(
        CompensatorParams {
            s0,
            u_max,
            delta_theta,
            thermal,
            sf_guard: 0.05,
            tdot: TdotConfig {
                block_s: 1.0,
                window_blocks: window_s,
            },
        },
        dt,
    )
    .map_err(|e| format!("cannot build the compensator: {e}"))
}

/// Compensated rates (rad/s) and flags of a whole recording.
pub fn compensate_all(comp: &mut Compensator, u: &[f64], temp_k: &[f64]) -> (Vec<f64>, Vec<Flags>) {
    u.iter()
        .zip(temp_k)
        .map(|(&u, &t)| {
            let e = comp.compensate(u, t);
            (e.rate_rad_s, e.flags)
        })
        .unzip()
}

/// Error vs the true rate (rad/s) over unflagged 100 s blocks: of the uncompensated `u/S0`
/// and of the compensated `rate` (rad/s).
pub fn error_vs_truth(
    u: &[f64],
    rate: &[f64],
    flags: &[Flags],
    truth_rad_s: &[f64],
    s0: f64,
    dt: f64,
) -> (BlockStats, BlockStats) {
    let ok: Vec<bool> = flags.iter().map(|f| f.is_empty()).collect();
    let block = ((100.0 / dt).round() as usize).max(1);
    let raw_err: Vec<f64> = u.iter().zip(truth_rad_s).map(|(u, w)| u / s0 - w).collect();
    let comp_err: Vec<f64> = rate.iter().zip(truth_rad_s).map(|(r, w)| r - w).collect();
    (
        block_stats(&raw_err, &ok, block),
        block_stats(&comp_err, &ok, block),
    )
}
