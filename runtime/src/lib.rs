//! sagnac-runtime: the reference implementation of the FOG error model.
//!
//! The core (polynomials, thermal lag, GM sections, output chain, compensator) is `no_std` and
//! uses `libm` for every transcendental function, so results do not depend on the platform's
//! math library. Feature `std` adds the model types and profiles; `sim` the simulator;
//! `analysis` Allan analysis and noise identification.
#![cfg_attr(not(feature = "std"), no_std)]
// `!(x > 0.0)` is deliberate throughout: unlike `x <= 0.0` it also rejects NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

#[cfg(feature = "std")]
extern crate std;

pub mod compensator;
pub mod gm;
pub mod lag;
pub mod output;
pub mod poly;
pub mod tdot;
pub mod theory;
pub mod thermal;

#[cfg(feature = "std")]
mod from_model;
#[cfg(feature = "std")]
pub mod model;
#[cfg(feature = "std")]
pub mod profile;

#[cfg(feature = "sim")]
pub mod kasdin;
#[cfg(feature = "sim")]
pub mod noise;
#[cfg(feature = "sim")]
pub mod scene;
#[cfg(feature = "sim")]
pub mod simulator;
#[cfg(feature = "sim")]
pub mod stream;

#[cfg(feature = "analysis")]
pub mod analysis;
#[cfg(feature = "analysis")]
pub mod calibrate;

pub use compensator::{Compensator, CompensatorParams, Estimate, Flags};

/// The math library every kernel uses, re-exported so generated code calls the very same
/// `sin`/`exp`/`sqrt` (bit-identical results) without depending on `libm` itself.
pub use libm;

/// A kernel parameter that cannot be used (the message names it).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelError {
    NotPositive(&'static str),
    NotNonNegative(&'static str),
    OutOfRange(&'static str),
}

impl core::fmt::Display for KernelError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            KernelError::NotPositive(what) => write!(f, "{what} must be positive and finite"),
            KernelError::NotNonNegative(what) => {
                write!(f, "{what} must be non-negative and finite")
            }
            KernelError::OutOfRange(what) => write!(f, "{what}"),
        }
    }
}

impl core::error::Error for KernelError {}
