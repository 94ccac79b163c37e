//! sagnac: one crate to depend on. `gyro!` expands a gyro spec into a module with a
//! specialised `Simulator` and `Compensator`; [`runtime`] is the reference model they use.
//!
//! ```ignore
//! sagnac::gyro!("spec/vg910q.yaml");                 // module `vg910q`
//! sagnac::gyro!("spec/vg910q.yaml", scene = "static_day", name = vg_static);
//! sagnac::gyro!("spec/vg910q.yaml", float = f32);     // f32 compensator
//! ```
//! The path is relative to the calling crate's `CARGO_MANIFEST_DIR`. Without default features
//! (`default-features = false`) the crate is `no_std`; the compensator needs nothing else.
#![no_std]

pub use sagnac_runtime as runtime;

#[doc(hidden)]
pub mod __private {
    pub use sagnac_macros::gyro_impl;
    pub use sagnac_runtime as runtime;
}

/// Expands a gyro spec into a module holding `Simulator` and `Compensator`.
///
/// Arguments: the spec path (a string literal), then optionally `scene = "NAME"`,
/// `name = module_ident`, `float = f32`.
#[cfg(feature = "sim")]
#[macro_export]
macro_rules! gyro {
    ($($args:tt)*) => {
        $crate::__private::gyro_impl!($crate, sim = true, $($args)*);
    };
}

/// Expands a gyro spec into a module holding the `no_std` `Compensator` (this build of the
/// facade has no `sim` feature, so no `Simulator` is generated).
#[cfg(not(feature = "sim"))]
#[macro_export]
macro_rules! gyro {
    ($($args:tt)*) => {
        $crate::__private::gyro_impl!($crate, sim = false, $($args)*);
    };
}
