//! Placement of the bias-instability GM sections (math-reference §1.3c): pure math, shared by
//! the simulator, the calibration's noise covariance and the compiler's constant folding.

use std::vec::Vec;

use crate::kernel::KernelError;

/// Correlation times of the bias-instability sections (placement rule §1.3c):
/// `Tc_min = τ_lo/19`, `Tc_max = 6.3·τ_hi`, `Tc_j = Tc_min·10^(j/n)` for
/// `j = 0..J`, `J = ceil(n·log10(Tc_max/Tc_min)) + 1`, so the last pole is at or above Tc_max
/// and the floor is within 2 % over the whole `[τ_lo, τ_hi]`. (The reference's worked example
/// counts one pole fewer, which leaves the top of the window short by up to one pole spacing.)
pub fn bi_correlation_times(
    tau_lo: f64,
    tau_hi: f64,
    per_decade: f64,
) -> Result<Vec<f64>, KernelError> {
    if !(tau_lo > 0.0 && tau_lo.is_finite()) {
        return Err(KernelError::NotPositive("bias-instability window start"));
    }
    if !(tau_hi > tau_lo && tau_hi.is_finite()) {
        return Err(KernelError::OutOfRange(
            "bias-instability window must satisfy 0 < tau_lo < tau_hi",
        ));
    }
    if !(per_decade > 0.0 && per_decade <= 100.0) {
        return Err(KernelError::OutOfRange(
            "bias-instability sections per decade must lie in (0, 100]",
        ));
    }
    let tc_min = tau_lo / 19.0;
    let tc_max = 6.3 * tau_hi;
    let decades = libm::log10(tc_max / tc_min);
    // Guard against 14.000000000000002 → 15 from rounding of log10.
    let count = libm::ceil(per_decade * decades - 1e-9) + 1.0;
    // `!(count <= …)` also catches a window so wide that its ratio is infinite.
    if !(count <= 10_000.0) {
        return Err(KernelError::OutOfRange(
            "bias-instability window needs more than 10000 sections",
        ));
    }
    Ok((0..count as usize)
        .map(|j| tc_min * libm::pow(10.0, j as f64 / per_decade))
        .collect())
}

/// Stationary σ of each bias-instability section: `s_j² = B²·ln10/(π n)`.
pub fn bi_section_sigma(b: f64, per_decade: f64) -> f64 {
    b * libm::sqrt(core::f64::consts::LN_10 / (core::f64::consts::PI * per_decade))
}
