//! The model's components and the Allan variance of each at unit amplitude (math-reference
//! §1): the fit is linear in the amplitudes θ (Q², N², B², K², R², s² of a Gauss–Markov
//! term) once the nonlinear parameters (the bias-instability window, the GM correlation
//! times) are fixed.

use crate::kernel::theory;
use crate::model::{bi_correlation_times, bi_section_sigma};

use crate::analysis::estimators::Kind;

/// GM sections per decade of the bias-instability floor, as the spec's default generator.
pub const B_SECTIONS_PER_DECADE: f64 = 2.0;
/// (2 ln 2)/π: the flicker floor factor.
const FLICKER: f64 = 2.0 * core::f64::consts::LN_2 / core::f64::consts::PI;

/// One component of a noise model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Comp {
    /// Angle quantization Q: 3Q²/τ².
    Q,
    /// Angle random walk N: N²/τ.
    N,
    /// Bias instability B: the spec's generator (GM sections flat at (2 ln2/π)B² over the
    /// window τ_lo..τ_hi), or the flat IEEE 952 floor when `None`.
    B(Option<(f64, f64)>),
    /// Rate random walk K: K²τ/3.
    K,
    /// Rate ramp R: R²τ²/2.
    R,
    /// First-order Gauss–Markov with correlation time Tc (s); amplitude s².
    Gm(f64),
    /// Low-passed angle noise: a first-order Gauss–Markov *angle* with correlation time Tc
    /// and variance Q² (amplitude Q²), AVAR = Q²(3 − 4e^−x + e^−2x)/τ², x = τ/Tc; → 3Q²/τ²
    /// (quantization) for τ ≫ Tc. With a rate GM of the same order it models a sensor's
    /// output filter at the first octaves (ADEV below the τ^-1/2 line, then a bump).
    Qf(f64),
    /// Narrow-band rate (f0 Hz, Tc s): autocovariance s²e^(−|h|/Tc)cos(2πf0h), amplitude s²
    /// ([`super::narrow`]); a resonance or vibration line near the first octaves.
    Nb(f64, f64),
}

impl Comp {
    /// Nonlinear parameters this component adds to the count (BIC, degrees of freedom).
    pub fn shape_params(&self) -> usize {
        match self {
            Comp::B(Some(_)) | Comp::Nb(..) => 2,
            Comp::Gm(_) | Comp::Qf(_) => 1,
            _ => 0,
        }
    }

    /// Same kind of component (for "is it already in the model").
    pub fn same_kind(&self, other: &Comp) -> bool {
        core::mem::discriminant(self) == core::mem::discriminant(other)
    }
}

/// Evaluation context: the estimator and the sample interval (exact discrete GM AVAR when
/// known).
#[derive(Debug, Clone, Copy)]
pub struct Ctx {
    /// Estimator family.
    pub kind: Kind,
    /// Sample interval, s, if known.
    pub dt: Option<f64>,
}

/// Is `c` supported for this estimator? OHVAR: no ramp, no GM, flat B only.
pub fn supported(ctx: &Ctx, c: &Comp) -> bool {
    match ctx.kind {
        Kind::Ohdev => matches!(c, Comp::Q | Comp::N | Comp::B(None) | Comp::K),
        _ => true,
    }
}

/// Unit-amplitude GM Allan variance at τ.
fn gm_unit(ctx: &Ctx, tau: f64, tc: f64) -> f64 {
    match ctx.dt {
        Some(dt) if tc < 100.0 * dt => theory::gm_discrete_at(1.0, dt / tc, (tau / dt).max(1.0)),
        _ => theory::gm_continuous(1.0, tau, tc),
    }
}

/// Allan-type variance of component `c` at τ for unit amplitude.
pub fn unit_var(ctx: &Ctx, c: &Comp, tau: f64) -> f64 {
    let hadamard = ctx.kind == Kind::Ohdev;
    match *c {
        Comp::Q if hadamard => 10.0 / 3.0 / (tau * tau),
        Comp::Q => theory::quantization(1.0, tau),
        Comp::N => theory::arw(1.0, tau),
        Comp::B(None) if hadamard => 0.811_28 * FLICKER,
        Comp::B(None) => theory::bias_instability_floor(1.0),
        Comp::B(Some((lo, hi))) => {
            let s = bi_section_sigma(1.0, B_SECTIONS_PER_DECADE);
            bi_correlation_times(lo, hi, B_SECTIONS_PER_DECADE)
                .map(|tcs| tcs.iter().map(|&tc| s * s * gm_unit(ctx, tau, tc)).sum())
                .unwrap_or(0.0)
        }
        Comp::K if hadamard => tau / 6.0,
        Comp::K => theory::rrw(1.0, tau),
        Comp::R => theory::ramp(1.0, tau),
        Comp::Gm(tc) => gm_unit(ctx, tau, tc),
        Comp::Nb(f0, tc) => match ctx.dt {
            Some(dt) => super::narrow::avar_discrete(f0, tc, dt, (tau / dt).max(1.0)),
            None => super::narrow::avar_continuous(f0, tc, tau),
        },
        Comp::Qf(tc) => {
            // Second difference of a stationary AR(1) angle: exact at every integer m too.
            let x = tau / tc;
            (-4.0 * libm::expm1(-x) + libm::expm1(-2.0 * x)) / (tau * tau)
        }
    }
}

/// Continuous shape parameters of a component that the covariance carries (ln Tc, then
/// ln f0); the bias-instability window is searched, not differentiated.
pub fn smooth_shapes(c: &Comp) -> usize {
    match c {
        Comp::Gm(_) | Comp::Qf(_) => 1,
        Comp::Nb(..) => 2,
        _ => 0,
    }
}

/// d unit_var / d ln(shape k) (k = 0: Tc, k = 1: f0) by a central difference.
pub fn dlog_shape(ctx: &Ctx, c: &Comp, k: usize, tau: f64) -> f64 {
    let h = 1e-4f64;
    let at = |f: f64| match (*c, k) {
        (Comp::Gm(tc), 0) => unit_var(ctx, &Comp::Gm(tc * f), tau),
        (Comp::Qf(tc), 0) => unit_var(ctx, &Comp::Qf(tc * f), tau),
        (Comp::Nb(f0, tc), 0) => unit_var(ctx, &Comp::Nb(f0, tc * f), tau),
        (Comp::Nb(f0, tc), 1) => unit_var(ctx, &Comp::Nb(f0 * f, tc), tau),
        _ => 0.0,
    };
    (at(h.exp()) - at((-h).exp())) / (2.0 * h)
}
