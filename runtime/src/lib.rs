//! sagnac-runtime: the reference implementation of the FOG error model.
//!
//! The crate is laid out as the pipeline it serves:
//!
//! - [`kernel`] (`no_std`): polynomials, thermal lag, GM sections, Ṫ estimator, output chain,
//!   compensator and the exact Allan variances of the generators. Every transcendental
//!   function goes through `libm`, so results do not depend on the platform's math library.
//! - `imu` (feature `std`): the gyro and accelerometer triads, their simulator and calibration.
//! - [`model`] (feature `std`): the checked gyro model and scenes as plain data, profiles, and
//!   the parameter validation the simulator and the compiler share.
//! - `sim` (feature `sim`): random streams, noise generators, the simulator, the scene driver.
//! - `math`, `analysis`, `calibrate` (feature `analysis`): dense least squares, NNLS and χ²;
//!   Allan analysis and noise identification; thermal calibration.
#![cfg_attr(not(feature = "std"), no_std)]
#![warn(missing_docs)]
// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(feature = "std")]
extern crate std;

#[cfg(feature = "std")]
pub mod imu;
pub mod kernel;
#[cfg(feature = "std")]
pub mod model;
#[cfg(feature = "sim")]
pub mod sim;

#[cfg(feature = "analysis")]
pub mod analysis;
#[cfg(feature = "analysis")]
pub mod calibrate;
#[cfg(feature = "analysis")]
pub mod math;

// Generated code and the compiler use these root paths (`rt::gm`, `rt::compensator`, ...).
pub use kernel::{KernelError, compensator, digital, gm, lag, output, poly, tdot, theory, thermal};
// Generated code uses `rt::profile`.
#[cfg(feature = "std")]
pub use model::profile;
// Generated code uses `rt::noise`, `rt::stream`, `rt::scene`, `rt::simulator`.
#[cfg(feature = "sim")]
pub use sim::{kasdin, noise, scene, simulator, stream};

pub use kernel::compensator::{Compensator, CompensatorParams, Estimate, Flags};

/// The math library every kernel uses, re-exported so generated code calls the very same
/// `sin`/`exp`/`sqrt` (bit-identical results) without depending on `libm` itself.
pub use libm;
