//! sagnac-runtime: the reference implementation of the FOG error model.
//!
//! The core (polynomials, thermal lag, compensator arithmetic) is `no_std` and uses `libm`.
//! Feature `std` adds the model types; `sim` the simulator; `analysis` Allan analysis and
//! noise identification.
#![cfg_attr(not(feature = "std"), no_std)]

#[cfg(feature = "std")]
extern crate std;

#[cfg(feature = "std")]
pub mod model;
