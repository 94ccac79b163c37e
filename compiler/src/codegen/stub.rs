//! The stub module: the public items and signatures of a generated module, without logic.
//! The proc macro emits it next to `compile_error!` when the spec has errors, so code that uses
//! the module type-checks and the user sees one error (the spec's), not one per use.

use proc_macro2::TokenStream;
use quote::{format_ident, quote};

use super::api;
use super::options::{Float, Options};

/// The stub module `module_name` for `opts` (see the module docs).
pub fn stub_module(module_name: &str, opts: &Options) -> TokenStream {
    let name = syn::parse_str::<syn::Ident>(module_name).unwrap_or_else(|_| format_ident!("gyro"));
    let rt = &opts.runtime;
    let fl = match opts.float {
        Float::F64 => quote!(f64),
        Float::F32 => quote!(f32),
    };
    let (sample_type, free_types) = (api::sample_type(), api::free_types());
    let sim = match (opts.simulator, opts.scene.is_some()) {
        (false, _) => TokenStream::new(),
        (true, true) => quote! {
            pub const DT_S: f64 = 1.0;
            pub const SAMPLES: u64 = 0;
            pub const SCENE: &str = "";
            pub const SCENE_SEED: u64 = 0;
            #sample_type
            #[derive(Debug, Clone, Default)]
            pub struct Simulator {}
            impl Simulator {
                pub fn new(_seed: u64) -> Self { unimplemented!() }
                pub fn dt_s(&self) -> f64 { unimplemented!() }
                pub fn index(&self) -> u64 { unimplemented!() }
                pub fn remaining(&self) -> u64 { unimplemented!() }
                pub fn turn_on(&self) -> (f64, f64) { unimplemented!() }
                pub fn next_sample(&mut self) -> Sample { unimplemented!() }
                pub fn fill(&mut self, _buf: &mut [Sample]) -> usize { unimplemented!() }
            }
            impl Iterator for Simulator {
                type Item = Sample;
                fn next(&mut self) -> Option<Sample> { unimplemented!() }
            }
            impl ExactSizeIterator for Simulator {}
        },
        (true, false) => quote! {
            #free_types
            #[derive(Debug, Clone)]
            pub struct Simulator {}
            impl Simulator {
                pub fn new(_seed: u64, _dt_s: f64) -> Self { unimplemented!() }
                pub fn try_new(_seed: u64, _dt_s: f64) -> Result<Self, rt::KernelError> { unimplemented!() }
                pub fn dt_s(&self) -> f64 { unimplemented!() }
                pub fn index(&self) -> u64 { unimplemented!() }
                pub fn turn_on(&self) -> (f64, f64) { unimplemented!() }
                pub fn step(&mut self, _rate_true_rad_s: f64, _temp_ambient_k: f64) -> Output { unimplemented!() }
                pub fn fill(&mut self, _rate_true_rad_s: &[f64], _temp_ambient_k: &[f64], _out: &mut [Output]) -> Result<(), LengthMismatch> { unimplemented!() }
            }
        },
    };
    quote! {
        /// Stub: the gyro spec has errors (see the compile error).
        #[allow(unused, clippy::all)]
        pub mod #name {
            use #rt as rt;
            pub use rt::compensator::Flags;
            pub const GYRO: &str = "";
            pub const S0_V_PER_RAD_S: f64 = 1.0;
            pub const RANGE_RAD_S: f64 = 1.0;
            pub const U_MAX_V: f64 = 1.0;
            #[derive(Debug, Clone, Copy, PartialEq)]
            pub struct Estimate {
                pub rate_rad_s: #fl,
                pub flags: Flags,
            }
            #[derive(Debug, Clone)]
            pub struct Compensator {}
            impl Compensator {
                pub fn new(_dt_s: f64) -> Self { unimplemented!() }
                pub fn try_new(_dt_s: f64) -> Result<Self, rt::KernelError> { unimplemented!() }
                pub fn dt_s(&self) -> f64 { unimplemented!() }
                pub fn compensate(&mut self, _u_v: #fl, _temp_measured_k: #fl) -> Estimate { unimplemented!() }
            }
            #sim
        }
    }
}
