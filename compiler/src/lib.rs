//! sagnac-compiler: the gyro spec language (YAML + a pest expression language), its checks,
//! the IR in SI units, and diagnostics. Front-ends (CLI, proc macro, build.rs) are thin over it.

pub mod units;
pub mod expr;
