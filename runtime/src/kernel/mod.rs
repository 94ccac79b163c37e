//! The `no_std` kernel: every per-sample computation of the error model and its compensator,
//! plus the exact Allan variances of the generated sequences ([`theory`]).
//!
//! Nothing here allocates; generated code calls these functions with folded constants, so
//! their arithmetic (order of operations, no FMA, `libm`) is part of the bit-identity contract.

pub mod compensator;
pub mod digital;
mod error;
pub mod gm;
pub mod imu;
pub mod lag;
pub mod noise_gains;
pub mod output;
pub mod poly;
pub mod tdot;
pub mod theory;
pub mod thermal;
pub mod triad;

pub use error::KernelError;
