//! The public API around the generated per-sample code: `Output`/`Sample`, `Simulator`'s
//! constructors, `step` or `next_sample`, the batch `fill` and (with a scene) `Iterator`.

use proc_macro2::{Ident, TokenStream};
use quote::quote;
use sagnac_runtime::model::Scene;

use super::docs::{self, Docs};
use super::parts::{DigitalGen, Parts, l};
use super::profile;

fn turn_on_accessor(p: &Parts) -> TokenStream {
    let has = |n: &str| p.field_names.iter().any(|f| f == n);
    let b = if has("bias_on") {
        quote!(self.bias_on)
    } else {
        quote!(0.0)
    };
    let s = if has("sf_on") {
        quote!(self.sf_on)
    } else {
        quote!(0.0)
    };
    quote! {
        /// This run's turn-on draws: (bias, rad/s; scale-factor error, relative); 0.0 for an
        /// absent term.
        pub fn turn_on(&self) -> (f64, f64) {
            (#b, #s)
        }
    }
}

/// Without a scene: `new(seed, dt_s)`, `step(rate, temp)`, `fill`.
// Long: one `quote!` template of generated code, kept whole so it reads as the emitted API.
pub(super) fn free_items(
    p: &Parts,
    head: Vec<TokenStream>,
    needs_t: bool,
    dig: Option<&DigitalGen>,
) -> TokenStream {
    let fields = &p.fields;
    let names = &p.field_names;
    let init = &p.init;
    let step = &p.step;
    let has_coeffs = !p.coeff_fields.is_empty();
    let (coeff_struct, coeff_field, coeff_init) = if has_coeffs {
        let cf = &p.coeff_fields;
        let ci = &p.coeff_inits;
        (
            quote! {
                /// The constants that depend on the sample period, from the runtime's own
                /// constructors (the values its generic model uses).
                #[derive(Debug, Clone, Copy)]
                struct Coeffs {
                    #(#cf)*
                }
            },
            quote! {
                /// Sample-period-dependent constants.
                c: Coeffs,
            },
            quote!(c: Coeffs { #(#ci)* },),
        )
    } else {
        (TokenStream::new(), TokenStream::new(), TokenStream::new())
    };
    let t = if needs_t {
        quote!(let t = self.k as f64 * self.dt_s;)
    } else {
        TokenStream::new()
    };
    let turn_on = turn_on_accessor(p);
    let free_types = free_types();
    let d = digital_pieces(dig, needs_t);
    let (d_statics, d_fields, d_inits, d_methods) = (&d.statics, &d.fields, &d.inits, &d.methods);
    let (prelude, dt_field) = match dig {
        Some(g) => (g.prelude.clone(), quote!(dt_s: dt_out_s,)),
        None => (TokenStream::new(), quote!(dt_s,)),
    };
    let step_body = match dig {
        Some(g) => {
            let body = internal_loop(g, true);
            quote! {
                self.k += 1;
                #body
                Output {
                    u_v: u,
                    temp_gyro_k,
                    tdot_k_s,
                    saturated,
                }
            }
        }
        None => quote! {
            #t
            self.k += 1;
            #(#step)*
            Output {
                u_v: u,
                temp_gyro_k,
                tdot_k_s,
                saturated,
            }
        },
    };
    let internal = match dig {
        Some(g) => internal_method(p, g, needs_t, true),
        None => TokenStream::new(),
    };
    quote! {
        #free_types

        #coeff_struct

        #d_statics

        #(#head)*
        #[derive(Debug, Clone)]
        pub struct Simulator {
            /// Sample period, s.
            dt_s: f64,
            /// Index of the next sample.
            k: u64,
            #coeff_field
            #(#fields)*
            #d_fields
        }

        impl Simulator {
            /// The simulator of one run with `seed`, sampled every `dt_s` seconds.
            ///
            /// # Panics
            /// If `dt_s` is not positive and finite; [`Simulator::try_new`] returns the error
            /// instead.
            pub fn new(seed: u64, dt_s: f64) -> Self {
                match Self::try_new(seed, dt_s) {
                    Ok(sim) => sim,
                    Err(e) => panic!("cannot simulate at dt = {dt_s} s: {e}"),
                }
            }

            /// The simulator of one run with `seed`, sampled every `dt_s` seconds, or why
            /// `dt_s` cannot be used.
            pub fn try_new(seed: u64, dt_s: f64) -> Result<Self, rt::KernelError> {
                if !(dt_s > 0.0 && dt_s.is_finite()) {
                    return Err(rt::KernelError::NotPositive("sample period dt"));
                }
                #prelude
                #(#init)*
                Ok(Self {
                    #dt_field
                    k: 0,
                    #coeff_init
                    #(#names,)*
                    #d_inits
                })
            }

            /// Sample period, s.
            pub fn dt_s(&self) -> f64 {
                self.dt_s
            }

            /// Index of the next sample (its time is `index · dt_s`).
            pub fn index(&self) -> u64 {
                self.k
            }

            #turn_on

            /// Simulate one sample from the true rate (rad/s) and the ambient temperature (K).
            #[inline]
            pub fn step(&mut self, rate_true_rad_s: f64, temp_ambient_k: f64) -> Output {
                #step_body
            }

            #internal
            #d_methods

            /// Batch form of [`Simulator::step`]: `out[i]` from `rate_true_rad_s[i]` and
            /// `temp_ambient_k[i]`; identical to calling `step` per sample.
            pub fn fill(
                &mut self,
                rate_true_rad_s: &[f64],
                temp_ambient_k: &[f64],
                out: &mut [Output],
            ) -> Result<(), LengthMismatch> {
                if rate_true_rad_s.len() != out.len() || temp_ambient_k.len() != out.len() {
                    return Err(LengthMismatch {
                        rate: rate_true_rad_s.len(),
                        temp_ambient_k: temp_ambient_k.len(),
                        out: out.len(),
                    });
                }
                for ((o, &w), &te) in out.iter_mut().zip(rate_true_rad_s).zip(temp_ambient_k) {
                    *o = self.step(w, te);
                }
                Ok(())
            }
        }
    }
}

/// With a scene: `new(seed)`, `next_sample`, `Iterator`, `fill`.
// Long: one `quote!` template of generated code, kept whole so it reads as the emitted API.
pub(super) fn scene_items(
    rt: &TokenStream,
    p: &Parts,
    s: &Scene,
    dt: f64,
    docs: &Docs,
    head: Vec<TokenStream>,
    (samples, dig, needs_t): (u64, Option<&DigitalGen>, bool),
) -> TokenStream {
    let fields = &p.fields;
    let names = &p.field_names;
    let init = &p.init;
    let step = &p.step;
    let rate = profile::rate(rt, &s.rate);
    let ambient = profile::ambient(rt, &s.ambient);
    let cursors: Vec<&Ident> = [&rate.cursor, &ambient.cursor]
        .into_iter()
        .flatten()
        .collect();
    let (rate_expr, ambient_expr) = (&rate.expr, &ambient.expr);
    let (rate_statics, ambient_statics) = (&rate.statics, &ambient.statics);
    let dtl = l(dt);
    let name = &s.name;
    let seed = s.seed;
    let line = docs::scene_line(s, docs.scene.as_ref());
    let scene_doc = format!(" Scene `{name}`: {line}.");
    let dt_doc = format!(
        " Sample period of scene `{name}`, s (1 / {} Hz).",
        s.sample_rate_hz
    );
    let n_doc = format!(
        " Samples in scene `{name}`: round(duration · rate) = {samples} ({} s).",
        s.duration_s
    );
    let turn_on = turn_on_accessor(p);
    let sample_type = sample_type();
    let d = digital_pieces(dig, needs_t);
    let (d_statics, d_fields, d_inits) = (&d.statics, &d.fields, &d.inits);
    let (body, internal) = match dig {
        Some(g) => (
            internal_loop(g, false),
            internal_method(p, g, needs_t, false),
        ),
        None => (quote!(#(#step)*), TokenStream::new()),
    };
    quote! {
        #d_statics

        #[doc = #dt_doc]
        pub const DT_S: f64 = #dtl;
        #[doc = #n_doc]
        pub const SAMPLES: u64 = #samples;
        /// Name of the built-in scene.
        pub const SCENE: &str = #name;
        /// The scene's own seed (used by `Simulator::default()`).
        pub const SCENE_SEED: u64 = #seed;

        #rate_statics
        #ambient_statics

        #sample_type

        #(#head)*
        #[doc = ""]
        #[doc = #scene_doc]
        #[doc = " The iterator ends after `SAMPLES` samples; `next_sample` goes on past the end"]
        #[doc = " with the profiles held at their last values."]
        #[derive(Debug, Clone)]
        pub struct Simulator {
            /// Index of the next sample.
            k: u64,
            #(
                /// Profile segment cache.
                #cursors: usize,
            )*
            #(#fields)*
            #d_fields
        }

        impl Default for Simulator {
            /// The run with the scene's own seed.
            fn default() -> Self {
                Self::new(SCENE_SEED)
            }
        }

        impl Simulator {
            /// The scene run with `seed`.
            pub fn new(seed: u64) -> Self {
                #(#init)*
                Self {
                    k: 0,
                    #(#cursors: 0,)*
                    #(#names,)*
                    #d_inits
                }
            }

            /// Sample period, s.
            pub fn dt_s(&self) -> f64 {
                DT_S
            }

            /// Index of the next sample.
            pub fn index(&self) -> u64 {
                self.k
            }

            /// Samples left before the end of the scene.
            pub fn remaining(&self) -> u64 {
                SAMPLES.saturating_sub(self.k)
            }

            #turn_on

            /// The next sample (past the end of the scene the profiles hold their last values).
            #[inline]
            pub fn next_sample(&mut self) -> Sample {
                let t = self.k as f64 * DT_S;
                self.k += 1;
                let rate_true_rad_s = #rate_expr;
                let temp_ambient_k = #ambient_expr;
                #body
                Sample {
                    t_s: t,
                    rate_true_rad_s,
                    temp_ambient_k,
                    temp_gyro_k,
                    u_v: u,
                    saturated,
                }
            }

            #internal

            /// Fill `buf` with the next samples, up to the end of the scene; returns how many
            /// were written (0 at the end).
            pub fn fill(&mut self, buf: &mut [Sample]) -> usize {
                let n = buf
                    .len()
                    .min(usize::try_from(self.remaining()).unwrap_or(usize::MAX));
                for s in &mut buf[..n] {
                    *s = self.next_sample();
                }
                n
            }
        }

        impl Iterator for Simulator {
            type Item = Sample;

            fn next(&mut self) -> Option<Sample> {
                if self.k >= SAMPLES {
                    None
                } else {
                    Some(self.next_sample())
                }
            }

            fn size_hint(&self) -> (usize, Option<usize>) {
                let n = usize::try_from(self.remaining()).unwrap_or(usize::MAX);
                (n, Some(n))
            }
        }

        impl ExactSizeIterator for Simulator {}
    }
}

/// The digital tail's module items, state fields and initialisers (empty for an analog model).
struct DigitalPieces {
    statics: TokenStream,
    fields: TokenStream,
    inits: TokenStream,
    methods: TokenStream,
}

fn digital_pieces(dig: Option<&DigitalGen>, needs_t: bool) -> DigitalPieces {
    let Some(g) = dig else {
        return DigitalPieces {
            statics: TokenStream::new(),
            fields: TokenStream::new(),
            inits: TokenStream::new(),
            methods: TokenStream::new(),
        };
    };
    let (f, i) = (&g.fields, &g.inits);
    let (ki_field, ki_init) = if needs_t {
        (
            quote! {
                /// Index of the next internal sample (its time is `ki · dt / R`).
                ki: u64,
            },
            quote!(ki: 0,),
        )
    } else {
        (TokenStream::new(), TokenStream::new())
    };
    DigitalPieces {
        statics: g.statics.clone(),
        fields: quote!(#ki_field #(#f)*),
        inits: quote!(#ki_init #(#i)*),
        methods: TokenStream::new(),
    }
}

/// The `R` internal samples of an output sample and the digital tail: binds `u` (the
/// register count), `saturated`, `temp_gyro_k` (and `tdot_k_s` without a scene).
fn internal_loop(g: &DigitalGen, with_tdot: bool) -> TokenStream {
    let (r, push, tail) = (&g.r, &g.push, &g.tail);
    // With a filter the last internal `u` is not the output.
    let u = if push.is_empty() {
        quote!(u)
    } else {
        quote!(_)
    };
    let (last0, bind, keep, out) = if with_tdot {
        (
            quote!((0.0, 0.0, 0.0)),
            quote!(let (u, sat, temp_gyro_k, tdot_k_s) = self.internal(rate_true_rad_s, temp_ambient_k);),
            quote!((u, temp_gyro_k, tdot_k_s)),
            quote!(let (#u, temp_gyro_k, tdot_k_s) = last;),
        )
    } else {
        (
            quote!((0.0, 0.0)),
            quote!(let (u, sat, temp_gyro_k) = self.internal(rate_true_rad_s, temp_ambient_k);),
            quote!((u, temp_gyro_k)),
            quote!(let (#u, temp_gyro_k) = last;),
        )
    };
    quote! {
        // R internal samples, then the decimation filter and the register.
        let mut saturated = false;
        let mut last = #last0;
        for _ in 0..#r {
            #bind
            saturated |= sat;
            #push
            last = #keep;
        }
        #out
        #tail
    }
}

/// `fn internal`: one internal sample of the analog stages (steps 1–6).
fn internal_method(p: &Parts, g: &DigitalGen, needs_t: bool, with_tdot: bool) -> TokenStream {
    let step = &p.step;
    let dti = &g.dt_int;
    let t = if needs_t {
        quote! {
            let t = self.ki as f64 * #dti;
            self.ki += 1;
        }
    } else {
        TokenStream::new()
    };
    let (ty, ret) = if with_tdot {
        (
            quote!((f64, bool, f64, f64)),
            quote!((u, saturated, temp_gyro_k, tdot_k_s)),
        )
    } else {
        (
            quote!((f64, bool, f64)),
            quote!((u, saturated, temp_gyro_k)),
        )
    };
    quote! {
        /// One internal sample: (u before the register, saturated, T, and Ṫ without a scene).
        #[inline(always)]
        fn internal(&mut self, rate_true_rad_s: f64, temp_ambient_k: f64) -> #ty {
            #t
            #(#step)*
            #ret
        }
    }
}

/// Without a scene: `Output` and `LengthMismatch`, shared with the stub module.
pub(super) fn free_types() -> TokenStream {
    quote! {
    /// One simulated sample.
    #[derive(Debug, Clone, Copy, PartialEq, Default)]
    pub struct Output {
        /// Output voltage after the output chain, V.
        pub u_v: f64,
        /// Gyro temperature T, K.
        pub temp_gyro_k: f64,
        /// Ṫ, K/s.
        pub tdot_k_s: f64,
        /// The saturation clamp acted on this sample.
        pub saturated: bool,
    }

    /// The slices given to [`Simulator::fill`] differ in length.
    #[derive(Debug, Clone, Copy, PartialEq, Eq)]
    pub struct LengthMismatch {
        /// Length of the true-rate slice.
        pub rate: usize,
        /// Length of the ambient-temperature slice.
        pub temp_ambient_k: usize,
        /// Length of the output slice.
        pub out: usize,
    }

    impl core::fmt::Display for LengthMismatch {
        fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
            write!(
                f,
                "batch lengths differ: rate {}, temperature {}, output {}",
                self.rate, self.temp_ambient_k, self.out
            )
        }
    }

    impl core::error::Error for LengthMismatch {}
    }
}

/// With a scene: `Sample`, shared with the stub module.
pub(super) fn sample_type() -> TokenStream {
    quote! {
    /// One sample of the scene.
    #[derive(Debug, Clone, Copy, PartialEq, Default)]
    pub struct Sample {
        /// Time of the sample, s (`index · DT_S`).
        pub t_s: f64,
        /// True angular rate ω, rad/s.
        pub rate_true_rad_s: f64,
        /// Ambient temperature T_e, K.
        pub temp_ambient_k: f64,
        /// Gyro temperature T, K.
        pub temp_gyro_k: f64,
        /// Output voltage after the output chain, V.
        pub u_v: f64,
        /// The saturation clamp acted on this sample.
        pub saturated: bool,
    }
    }
}
