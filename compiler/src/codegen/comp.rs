//! The generated `Compensator`: `sagnac_runtime::compensator::Compensator` of the model with
//! its parameters folded (same steps, same order), `no_std`, in f64 or f32.
//!
//! f32: the polynomials, scale factor, guard and division run in f32 with f32 constants. The
//! Ṫ estimator stays the runtime's f64 one: it sums ~100 temperatures of ~300 K per block and
//! regresses over ~120 block means, where f32 (ulp 3e-5 K at 300 K) would swamp the slope.
//! A model without Ṫ terms gets no Ṫ estimator: nothing reads Ṫ. The runtime keeps its
//! estimator but raises no `TDOT_WARMUP` for such a model, so outputs and flags agree.

use proc_macro2::TokenStream;
use quote::quote;
use sagnac_runtime::compensator::{Compensator, CompensatorParams};
use sagnac_runtime::model::GyroModel;
use sagnac_runtime::tdot::TdotConfig;

use super::docs::{Docs, attrs, value};
use super::lit;
use super::options::{Float, Options};
use super::parts::horner;

/// The compensator's pieces as they are built: state fields and their initialisers, the
/// constructor's statements, the per-sample body, and the type's doc lines.
#[derive(Default)]
struct Gen {
    state_fields: Vec<TokenStream>,
    state_init: Vec<TokenStream>,
    ctor: Vec<TokenStream>,
    body: Vec<TokenStream>,
    lines: Vec<String>,
}

/// The compensator items of the module: `Estimate` and `Compensator`.
pub fn compensator(model: &GyroModel, docs: &Docs, opts: &Options) -> Result<TokenStream, String> {
    let params = CompensatorParams::from_model(model, TdotConfig::default());
    Compensator::new(params, 1.0).map_err(|e| e.to_string())?;
    let f32 = opts.float == Float::F32;
    let mut g = Gen {
        lines: head_lines(model, &params, f32),
        ..Gen::default()
    };
    match &params.thermal {
        None => no_thermal(&mut g, &params, f32),
        Some((th, range)) => {
            let polys = [&th.bias_t, &th.sf_t].map(|p| &p.c[..p.len]);
            let polys_tdot = [&th.bias_tdot, &th.sf_tdot].map(|p| &p.c[..p.len]);
            let ([bias_t, sf_t], [bias_tdot, sf_tdot]) = (polys, polys_tdot);
            let uses = (
                !bias_t.is_empty() || !sf_t.is_empty(),
                !bias_tdot.is_empty() || !sf_tdot.is_empty(),
            );
            temperature(&mut g, &params, th.t_ref_k, *range, uses, f32);
            correction(&mut g, &params, [bias_t, bias_tdot, sf_t, sf_tdot], f32);
            thermal_docs(
                &mut g,
                th.t_ref_k,
                *range,
                docs,
                [bias_t, bias_tdot, sf_t, sf_tdot],
            );
        }
    }
    Ok(items(g, &params, f32))
}

/// The first doc lines of `Compensator`.
fn head_lines(model: &GyroModel, params: &CompensatorParams, f32: bool) -> Vec<String> {
    let prec = if f32 { "f32" } else { "f64" };
    let mut lines = vec![format!(
        "The {} compensator (`no_std`, {prec}): ω′ = (u − S0·b′(T,Ṫ)) / S′(T,Ṫ), the \
             spec's thermal model as the calibration estimates b′, S′.",
        model.name
    )];
    if params.thermal.is_some() {
        lines.push(String::new());
        lines.push(
            "Per sample: Ṫ from a causal estimator on the measured temperature (1 s blocks, \
             120-block least-squares slope) if the model has Ṫ terms; T clamped to the \
             calibrated range (`Flags::OUT_OF_RANGE`); S′/S0 held within ±5 % \
             (`Flags::SF_GUARD`); |u| ≥ U_MAX_V flagged `Flags::SATURATED`."
                .to_owned(),
        );
    }
    if f32 {
        lines.push(String::new());
        lines.push(
            "Arithmetic in f32 with f32 constants; the Ṫ estimator accumulates in f64.".to_owned(),
        );
    }
    lines
}

/// No thermal model: ω′ = u / S0.
fn no_thermal(g: &mut Gen, params: &CompensatorParams, f32: bool) {
    let s0 = lit::float(params.s0, f32);
    g.lines.push(String::new());
    g.lines.push(
        "No thermal model: ω′ = u / S0; |u| ≥ U_MAX_V is flagged `Flags::SATURATED`.".to_owned(),
    );
    g.body.push(quote! {
        // No thermal model: the temperature is not needed.
        let _ = temp_measured_k;
        Estimate {
            rate_rad_s: u_v / #s0,
            flags,
        }
    });
}

/// The temperature input: last finite value, Ṫ estimator (when a Ṫ term needs it), the
/// calibrated-range clamp and dT. `uses`: (T terms, Ṫ terms) present.
fn temperature(
    g: &mut Gen,
    params: &CompensatorParams,
    t_ref_k: f64,
    (lo, hi): (f64, f64),
    (uses_t, uses_tdot): (bool, bool),
    f32: bool,
) {
    let Gen {
        state_fields,
        state_init,
        ctor,
        body,
        ..
    } = g;
    let fl = if f32 { quote!(f32) } else { quote!(f64) };
    let c = |x: f64| lit::float(x, f32);
    let tref = c(t_ref_k);
    state_fields.push(quote! {
        /// Last finite measured temperature, K (T_ref before any).
        last_temp_k: #fl,
    });
    state_init.push(quote!(last_temp_k: #tref,));
    body.push(quote! {
        let mut temp = temp_measured_k;
        if temp.is_finite() {
            self.last_temp_k = temp;
        } else {
            flags.insert(Flags::OUT_OF_RANGE);
            temp = self.last_temp_k;
        }
    });
    if uses_tdot {
        let block = lit::f64(params.tdot.block_s);
        let window = proc_macro2::Literal::usize_unsuffixed(params.tdot.window_blocks);
        state_fields.push(quote! {
            /// Causal Ṫ estimator (f64 accumulation).
            tdot: rt::tdot::TdotEstimator,
        });
        ctor.push(quote! {
            let tdot = rt::tdot::TdotEstimator::new(
                rt::tdot::TdotConfig { block_s: #block, window_blocks: #window },
                dt_s,
            )?;
        });
        state_init.push(quote!(tdot,));
        let push = if f32 {
            quote!(let tdot = self.tdot.push(f64::from(temp)) as f32;)
        } else {
            quote!(let tdot = self.tdot.push(temp);)
        };
        body.push(quote! {
            #push
            if !self.tdot.ready() {
                flags.insert(Flags::TDOT_WARMUP);
            }
        });
    }
    let (lo_l, hi_l) = (c(lo), c(hi));
    // The clamped value only matters to the T polynomials.
    let clamp = if uses_t {
        quote!(temp = temp.clamp(#lo_l, #hi_l);)
    } else {
        TokenStream::new()
    };
    body.push(quote! {
        if !(#lo_l..=#hi_l).contains(&temp) {
            flags.insert(Flags::OUT_OF_RANGE);
            #clamp
        }
    });
    if uses_t {
        body.push(quote!(let dtk = temp - #tref;));
    }
}

/// Scale factor (with its ±guard), bias and the estimate, from the trimmed polynomials
/// `[b_T, b_Ṫ, ΔS_T, ΔS_Ṫ]`.
fn correction(g: &mut Gen, params: &CompensatorParams, polys: [&[f64]; 4], f32: bool) {
    let Gen { body, .. } = g;
    let [bias_t, bias_tdot, sf_t, sf_tdot] = polys;
    let c = |x: f64| lit::float(x, f32);
    let s0 = c(params.s0);
    let (dtk, tdot) = (quote!(dtk), quote!(tdot));
    let mut factors = Vec::new();
    if !sf_t.is_empty() {
        let h = horner(sf_t, &dtk, f32);
        body.push(quote!(let ds_t = #h;));
        factors.push(quote!((1.0 + ds_t)));
    }
    if !sf_tdot.is_empty() {
        let h = horner(sf_tdot, &tdot, f32);
        body.push(quote!(let ds_tdot = #h;));
        factors.push(quote!((1.0 + ds_tdot)));
    }
    let scale = if factors.is_empty() {
        s0.clone()
    } else {
        let (g_lo, g_hi) = (c(1.0 - params.sf_guard), c(1.0 + params.sf_guard));
        body.push(quote! {
            let s = #s0 #(* #factors)*;
            let ratio = s / #s0;
            let s = if (#g_lo..=#g_hi).contains(&ratio) {
                s
            } else {
                flags.insert(Flags::SF_GUARD);
                // NaN compares false with everything: fall back to the nominal S0.
                let r = if ratio.is_nan() { 1.0 } else { ratio.clamp(#g_lo, #g_hi) };
                #s0 * r
            };
        });
        quote!(s)
    };
    let mut bias = Vec::new();
    if !bias_t.is_empty() {
        let h = horner(bias_t, &dtk, f32);
        body.push(quote!(let b_t = #h;));
        bias.push(quote!(b_t));
    }
    if !bias_tdot.is_empty() {
        let h = horner(bias_tdot, &tdot, f32);
        body.push(quote!(let b_tdot = #h;));
        bias.push(quote!(b_tdot));
    }
    let rate = if bias.is_empty() {
        quote!(u_v / #scale)
    } else {
        body.push(quote!(let b = #(#bias)+*;));
        quote!((u_v - #s0 * b) / #scale)
    };
    body.push(quote! {
        Estimate {
            rate_rad_s: #rate,
            flags,
        }
    });
}

/// The doc lines of the thermal model: reference, calibrated range, present polynomials.
fn thermal_docs(g: &mut Gen, t_ref_k: f64, (lo, hi): (f64, f64), docs: &Docs, polys: [&[f64]; 4]) {
    let lines = &mut g.lines;
    let [bias_t, bias_tdot, sf_t, sf_tdot] = polys;
    lines.push(String::new());
    lines.push(format!(
        "{}; {}.",
        value("reference temperature", &docs.reference, t_ref_k, "K"),
        if docs.calibrated_range.is_empty() {
            format!("calibrated range {lo:.4e} K .. {hi:.4e} K")
        } else {
            format!(
                "calibrated range {} ({lo:.4e} K .. {hi:.4e} K)",
                docs.calibrated_range
            )
        }
    ));
    for (name, text, present) in [
        ("b_T(dT)", &docs.bias_t, !bias_t.is_empty()),
        ("b_Ṫ(Ṫ)", &docs.bias_tdot, !bias_tdot.is_empty()),
        ("ΔS_T(dT)", &docs.sf_t, !sf_t.is_empty()),
        ("ΔS_Ṫ(Ṫ)", &docs.sf_tdot, !sf_tdot.is_empty()),
    ] {
        if present {
            let t = if text.is_empty() {
                "(from the model)"
            } else {
                text
            };
            lines.push(format!("- {name} = `{t}`"));
        }
    }
}

/// The items: `Estimate` and `Compensator` around the built pieces.
fn items(g: Gen, params: &CompensatorParams, f32: bool) -> TokenStream {
    let Gen {
        state_fields,
        state_init,
        mut ctor,
        body,
        lines,
    } = g;
    let fl = if f32 { quote!(f32) } else { quote!(f64) };
    let prec = if f32 { "f32" } else { "f64" };
    let u_max = lit::float(params.u_max, f32);
    // A Δθ register's count per sample, as counts per second (the runtime's `u / dt`).
    let per_second = match (params.delta_theta, f32) {
        (false, _) => TokenStream::new(),
        (true, false) => quote!(let u_v = u_v / self.dt_s;),
        (true, true) => quote!(let u_v = u_v / (self.dt_s as f32);),
    };
    if ctor.is_empty() {
        ctor.push(quote! {
            if !(dt_s > 0.0 && dt_s.is_finite()) {
                return Err(rt::KernelError::NotPositive("sample period dt"));
            }
        });
    }
    let doc = attrs(&lines);
    let rate_doc = format!(" Estimated angular rate ω′, rad/s ({prec}).");
    let u_doc = format!(
        " Compensate one output sample `u_v` (V) with the measured gyro temperature (K), both \
         {prec}."
    );
    quote! {
        /// One compensated sample.
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub struct Estimate {
            #[doc = #rate_doc]
            pub rate_rad_s: #fl,
            /// What was clamped or is not to be trusted in this sample.
            pub flags: Flags,
        }

        #(#doc)*
        #[derive(Debug, Clone)]
        pub struct Compensator {
            /// Sample period, s.
            dt_s: f64,
            #(#state_fields)*
        }

        impl Compensator {
            /// The compensator for samples every `dt_s` seconds.
            ///
            /// # Panics
            /// If `dt_s` is not positive and finite (or too long for the Ṫ estimator's
            /// blocks); [`Compensator::try_new`] returns the error instead.
            pub fn new(dt_s: f64) -> Self {
                match Self::try_new(dt_s) {
                    Ok(c) => c,
                    Err(e) => panic!("cannot compensate at dt = {dt_s} s: {e}"),
                }
            }

            /// The compensator for samples every `dt_s` seconds, or why `dt_s` cannot be used.
            pub fn try_new(dt_s: f64) -> Result<Self, rt::KernelError> {
                #(#ctor)*
                Ok(Self {
                    dt_s,
                    #(#state_init)*
                })
            }

            /// Sample period, s.
            pub fn dt_s(&self) -> f64 {
                self.dt_s
            }

            #[doc = #u_doc]
            #[inline]
            pub fn compensate(&mut self, u_v: #fl, temp_measured_k: #fl) -> Estimate {
                #per_second
                let mut flags = Flags::NONE;
                if !(u_v.abs() < #u_max) {
                    flags.insert(Flags::SATURATED);
                }
                #(#body)*
            }
        }
    }
}
