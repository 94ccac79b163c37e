//! The gains of the white-noise generators (math-reference §1.1): pure arithmetic, so that the
//! compiler can fold them into generated code without the random streams of `sim`.

use crate::kernel::error::KernelError;
use crate::kernel::gm::check_dt;

/// Quantization Q (rad) at period `dt`: the gain `Q/dt` of the differenced white angle.
pub fn quantization_gain(q: f64, dt: f64) -> Result<f64, KernelError> {
    check_dt(dt)?;
    Ok(q / dt)
}

/// Angle random walk N (rad/√s) at period `dt`: the gain `N/√dt` of the white rate.
pub fn arw_gain(n: f64, dt: f64) -> Result<f64, KernelError> {
    check_dt(dt)?;
    Ok(n / libm::sqrt(dt))
}

/// Rate random walk K (rad/s/√s) at period `dt`: the Brownian step gain `K·√dt` and the
/// interval-mean bridge gain `K·√(dt/12)`.
pub fn rrw_gains(k: f64, dt: f64) -> Result<(f64, f64), KernelError> {
    check_dt(dt)?;
    Ok((k * libm::sqrt(dt), k * libm::sqrt(dt / 12.0)))
}
