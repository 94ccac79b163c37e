//! What to generate and for which runtime path.

use proc_macro2::TokenStream;
use quote::quote;

/// Precision of the generated compensator's arithmetic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Float {
    /// `f64` throughout.
    F64,
    /// `f32` arithmetic in the compensator (the simulator stays `f64`).
    F32,
}

/// What to generate and how generated code reaches the runtime.
#[derive(Debug, Clone)]
pub struct Options {
    /// Path root of the runtime crate in generated code, e.g. `::sagnac_runtime` or
    /// `$crate::__private::runtime`.
    pub runtime: TokenStream,
    /// Module name; default: the gyro name in snake case (VG910Q → `vg910q`).
    pub module_name: Option<String>,
    /// Build this scene's profiles into the simulator.
    pub scene: Option<String>,
    /// Precision of the compensator (the simulator is always f64).
    pub float: Float,
    /// The spec path as shown in the header and doc comments.
    pub spec_label: String,
    /// `false`: emit only the `no_std` compensator (firmware builds).
    pub simulator: bool,
    /// Generate the scene's pruned model (`crate::plan`): terms the scene cannot see are
    /// folded or dropped against its budget. Needs `scene`.
    pub plan: bool,
}

impl Options {
    /// f64, simulator and compensator, no scene, runtime at `::sagnac_runtime`.
    pub fn new(spec_label: impl Into<String>) -> Self {
        Options {
            runtime: quote!(::sagnac_runtime),
            module_name: None,
            scene: None,
            float: Float::F64,
            spec_label: spec_label.into(),
            simulator: true,
            plan: false,
        }
    }
}
