//! The generated `Simulator`: the runtime's per-sample operation order
//! (`sagnac_runtime::simulator`, steps 1–6) with the model's constants as literals.
//!
//! Two modes: with a scene, dt is known and every dt-dependent constant (GM poles, gains, lag
//! and filter coefficients) is folded by calling the runtime's constructors here, at generation
//! time; without one, `Simulator::try_new(seed, dt_s)` calls the same constructors and keeps
//! their results in a private `Coeffs` struct. Either way the values are those of the generic
//! model, and the per-sample arithmetic is the same sequence of operations.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};
use sagnac_runtime::gm::GmSection;
use sagnac_runtime::lag::Lag;
use sagnac_runtime::model::{GyroModel, Scene};
use sagnac_runtime::noise::{Arw, Quantization, Rrw, bi_correlation_times, bi_section_sigma};
use sagnac_runtime::output::Bandwidth;
use sagnac_runtime::scene::SceneSim;
use sagnac_runtime::simulator::Simulator;
use sagnac_runtime::thermal::ThermalCoeffs;

use super::api::{free_items, scene_items};
use super::docs::{Docs, attrs, value};
use super::lit;

/// Where dt-dependent constants come from.
#[derive(Clone, Copy)]
enum Dt {
    /// A scene fixed dt: fold them to literals now.
    Known(f64),
    /// dt is a `try_new` argument: the runtime's constructors compute them there.
    Runtime,
}

#[derive(Default)]
pub(super) struct Parts {
    /// State fields: doc, name, type.
    pub(super) fields: Vec<TokenStream>,
    pub(super) field_names: Vec<Ident>,
    /// Statements of the constructor that bind every field name (and coefficient locals).
    pub(super) init: Vec<TokenStream>,
    /// Runtime-mode coefficient fields and their initialisers.
    pub(super) coeff_fields: Vec<TokenStream>,
    pub(super) coeff_inits: Vec<TokenStream>,
    /// Per-sample statements, in the runtime's order.
    pub(super) step: Vec<TokenStream>,
    /// Noise summands (locals), in fold order.
    pub(super) noise: Vec<Ident>,
    /// Doc lines listing the model's terms.
    pub(super) term_docs: Vec<String>,
}

impl Parts {
    fn field(&mut self, name: &str, ty: TokenStream, doc: &str) -> Ident {
        let id = format_ident!("{name}");
        let doc = format!(" {doc}");
        self.fields.push(quote!(#[doc = #doc] #id: #ty,));
        self.field_names.push(id.clone());
        id
    }

    fn coeff(&mut self, name: &str, ty: TokenStream, init: TokenStream, doc: &str) -> Ident {
        let id = format_ident!("{name}");
        let doc = format!(" {doc}");
        self.coeff_fields.push(quote!(#[doc = #doc] #id: #ty,));
        self.coeff_inits.push(quote!(#id: #init,));
        id
    }
}

fn l(x: f64) -> TokenStream {
    lit::f64(x)
}

fn idx(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

/// Horner form over the trimmed coefficients `c` (non-empty) in the variable `x`:
/// `((c3·x + c2)·x + c1)·x + c0`, one multiply and one add per step as the runtime does it.
pub fn horner(c: &[f64], x: &TokenStream, f32: bool) -> TokenStream {
    let d = c.len() - 1;
    let mut acc = lit::float(c[d], f32);
    for i in (0..d).rev() {
        let (abs, neg) = lit::abs_and_sign(c[i], f32);
        let op = if neg { quote!(-) } else { quote!(+) };
        acc = if i + 1 == d {
            quote!(#acc * #x #op #abs)
        } else {
            quote!((#acc) * #x #op #abs)
        };
    }
    acc
}

fn kerr(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// The simulator items of the module.
pub fn simulator(
    model: &GyroModel,
    scene: Option<&Scene>,
    docs: &Docs,
    rt: &TokenStream,
) -> Result<TokenStream, String> {
    // Reject what the generic model rejects, with its message.
    // The scene driver's own sample count: round(duration · rate).
    let (dt, samples) = match scene {
        Some(s) => {
            let sim = SceneSim::new(model, s, None, None).map_err(kerr)?;
            (Dt::Known(sim.dt()), sim.len())
        }
        None => {
            Simulator::new(model, 0, 1.0).map_err(kerr)?;
            (Dt::Runtime, 0)
        }
    };
    let mut p = Parts::default();
    let s0 = model.scale_factor_v_per_rad_s;
    let nz = &model.noise;
    let th = model.thermal.as_ref();
    let coeffs =
        th.map(|t| ThermalCoeffs::new(t.t_ref_k, t.bias_t, t.bias_tdot, t.sf_t, t.sf_tdot));
    let poly = |p: &sagnac_runtime::thermal::Poly<4>| p.c[..p.len].to_vec();
    let poly2 = |p: &sagnac_runtime::thermal::Poly<2>| p.c[..p.len].to_vec();
    let (bias_t, bias_tdot, sf_t, sf_tdot) = match &coeffs {
        Some(c) => (
            poly(&c.bias_t),
            poly2(&c.bias_tdot),
            poly(&c.sf_t),
            poly2(&c.sf_tdot),
        ),
        None => (vec![], vec![], vec![], vec![]),
    };
    let needs_dtk = !bias_t.is_empty() || !sf_t.is_empty();
    let tdot_in_model = !bias_tdot.is_empty() || !sf_tdot.is_empty();
    // The scene-less `Output` reports Ṫ; a scene's `Sample` does not.
    let needs_tdot = tdot_in_model || scene.is_none();

    // 1. thermal
    thermal(&mut p, rt, dt, th, docs, needs_tdot, needs_dtk)?;
    // 2. noise, in the runtime's fold order
    let needs_t = noise(&mut p, rt, dt, nz, docs)?;
    // 3–4. bias and scale factor
    let on = &model.turn_on;
    let mut bias_terms: Vec<TokenStream> = Vec::new();
    if on.bias_rad_s > 0.0 {
        let sb = l(on.bias_rad_s);
        p.field(
            "bias_on",
            quote!(f64),
            "This run's turn-on bias draw, rad/s.",
        );
        p.init.push(quote! {
            let bias_on = #sb * #rt::stream::Stream::new(seed, #rt::stream::TermId::TurnOnBias).normal();
        });
        bias_terms.push(quote!(self.bias_on));
        p.term_docs.push(value(
            "turn-on bias 1σ",
            &docs.turn_on_bias,
            on.bias_rad_s,
            "rad/s",
        ));
    }
    let mut scale = l(s0);
    let sf_on = on.scale_factor > 0.0;
    if sf_on {
        let ss = l(on.scale_factor);
        let s0l = l(s0);
        p.field(
            "sf_on",
            quote!(f64),
            "This run's turn-on scale-factor draw, relative.",
        );
        p.field("s_on", quote!(f64), "`S0·(1 + sf_on)`, V per rad/s.");
        p.init.push(quote! {
            let sf_on = #ss * #rt::stream::Stream::new(seed, #rt::stream::TermId::TurnOnScaleFactor).normal();
            let s_on = #s0l * (1.0 + sf_on);
        });
        scale = quote!(self.s_on);
        p.term_docs.push(value(
            "turn-on scale factor 1σ",
            &docs.turn_on_scale_factor,
            on.scale_factor,
            "",
        ));
    }
    let dtk = quote!(dtk);
    let tdot = quote!(tdot_k_s);
    if !bias_t.is_empty() {
        let h = horner(&bias_t, &dtk, false);
        p.step.push(quote!(let b_t = #h;));
        bias_terms.push(quote!(b_t));
        p.term_docs.push(format!(
            "b_T(dT) = {} (rad/s, dT in K)",
            or_si(&docs.bias_t, &bias_t)
        ));
    }
    if !bias_tdot.is_empty() {
        let h = horner(&bias_tdot, &tdot, false);
        p.step.push(quote!(let b_tdot = #h;));
        bias_terms.push(quote!(b_tdot));
        p.term_docs.push(format!(
            "b_Ṫ(Ṫ) = {} (rad/s, Ṫ in K/s)",
            or_si(&docs.bias_tdot, &bias_tdot)
        ));
    }
    let mut scale_factors: Vec<TokenStream> = Vec::new();
    if !sf_t.is_empty() {
        let h = horner(&sf_t, &dtk, false);
        p.step.push(quote!(let ds_t = #h;));
        scale_factors.push(quote!((1.0 + ds_t)));
        p.term_docs.push(format!(
            "ΔS_T(dT) = {} (relative)",
            or_si(&docs.sf_t, &sf_t)
        ));
    }
    if !sf_tdot.is_empty() {
        let h = horner(&sf_tdot, &tdot, false);
        p.step.push(quote!(let ds_tdot = #h;));
        scale_factors.push(quote!((1.0 + ds_tdot)));
        p.term_docs.push(format!(
            "ΔS_Ṫ(Ṫ) = {} (relative)",
            or_si(&docs.sf_tdot, &sf_tdot)
        ));
    }
    if !scale_factors.is_empty() {
        p.step.push(quote!(let s = #scale #(* #scale_factors)*;));
        scale = quote!(s);
    }

    // 5. u = S·ω + S0·(b + n)
    // A single summand is used as it is (no `let n = n_arw;`).
    match p.noise.as_slice() {
        [] => {}
        [one] => bias_terms.push(quote!(#one)),
        many => {
            let many = many.to_vec();
            p.step.push(quote!(let n = #(#many)+*;));
            bias_terms.push(quote!(n));
        }
    }
    let s0l = l(s0);
    if bias_terms.is_empty() {
        p.step.push(quote!(let u = #scale * rate_true_rad_s;));
    } else {
        p.step.push(quote!(let a = #(#bias_terms)+*;));
        p.step
            .push(quote!(let u = #scale * rate_true_rad_s + #s0l * a;));
    }

    // 6. output chain
    output_chain(&mut p, rt, dt, model, docs)?;

    let mut head = vec![
        format!(
            "The {} simulator: one run (one seed) of the paper's error model.",
            model.name
        ),
        String::new(),
        format!(
            "Same seed, same inputs ⇒ bit-identical output to \
             `sagnac_runtime::simulator::Simulator` of this model. Scale factor S0 = {}.",
            if docs.scale_factor.is_empty() {
                format!("{s0:.4e} V/(rad/s)")
            } else {
                format!("{} ({s0:.4e} V/(rad/s))", docs.scale_factor)
            }
        ),
        String::new(),
        "Terms (as written in the spec, SI in brackets):".to_owned(),
    ];
    if p.term_docs.is_empty() {
        head.push("- none: the output is S0·ω".to_owned());
    }
    head.extend(p.term_docs.iter().map(|d| format!("- {d}")));
    let head = attrs(&head);

    match (scene, dt) {
        (Some(s), Dt::Known(dt)) => Ok(scene_items(rt, &p, s, dt, docs, head, samples)),
        _ => Ok(free_items(&p, head, needs_t)),
    }
}

/// Step 1: the warm-up lag (or T = T_e), Ṫ and dT = T − T_ref as far as they are used.
fn thermal(
    p: &mut Parts,
    rt: &TokenStream,
    dt: Dt,
    th: Option<&sagnac_runtime::model::Thermal>,
    docs: &Docs,
    needs_tdot: bool,
    needs_dtk: bool,
) -> Result<(), String> {
    if let Some(th) = th {
        let tau = l(th.tau_warmup_s);
        let (phi, gamma) = match dt {
            Dt::Known(dt) => {
                let lag = Lag::new(th.tau_warmup_s, dt).map_err(kerr)?;
                (l(lag.phi), l(lag.gamma))
            }
            Dt::Runtime => {
                let c = p.coeff(
                    "lag",
                    quote!(#rt::lag::Lag),
                    quote!(#rt::lag::Lag::new(#tau, dt_s)?),
                    "Warm-up lag constants for this dt (its state is unused here).",
                );
                (quote!(self.c.#c.phi), quote!(self.c.#c.gamma))
            }
        };
        p.field("lag_e", quote!(f64), "Lag error `T_e − T`, K.");
        p.field(
            "lag_prev_k",
            quote!(Option<f64>),
            "Ambient temperature of the previous sample, K.",
        );
        p.init.push(quote!(let lag_e = 0.0;));
        p.init.push(quote!(let lag_prev_k = None;));
        p.step.push(quote! {
            if let Some(prev) = self.lag_prev_k {
                self.lag_e = #phi * self.lag_e + #gamma * (temp_ambient_k - prev);
            }
            self.lag_prev_k = Some(temp_ambient_k);
            let temp_gyro_k = temp_ambient_k - self.lag_e;
        });
        if needs_tdot {
            p.step.push(quote!(let tdot_k_s = self.lag_e / #tau;));
        }
        if needs_dtk {
            let tref = l(th.t_ref_k);
            p.step.push(quote!(let dtk = temp_gyro_k - #tref;));
        }
        p.term_docs.push(value(
            "warm-up time constant",
            &docs.warmup_time_constant,
            th.tau_warmup_s,
            "s",
        ));
        p.term_docs.push(value(
            "reference temperature",
            &docs.reference,
            th.t_ref_k,
            "K",
        ));
    } else {
        p.step.push(quote!(let temp_gyro_k = temp_ambient_k;));
        if needs_tdot {
            p.step.push(quote!(let tdot_k_s = 0.0;));
        }
    }

    Ok(())
}

/// Step 2: each present noise term with its own stream; returns whether `t` is needed (ramp).
fn noise(
    p: &mut Parts,
    rt: &TokenStream,
    dt: Dt,
    nz: &sagnac_runtime::model::Noise,
    docs: &Docs,
) -> Result<bool, String> {
    let known_dt = |dt: Dt| match dt {
        Dt::Known(d) => Some(d),
        Dt::Runtime => None,
    };
    if nz.quantization_rad > 0.0 {
        let q = l(nz.quantization_rad);
        let gain = match known_dt(dt) {
            Some(dt) => l(Quantization::new(0, nz.quantization_rad, dt)
                .map_err(kerr)?
                .gain),
            None => {
                p.init.push(quote! {
                    let q_kernel = #rt::noise::Quantization::new(seed, #q, dt_s)?;
                    let q_stream = q_kernel.stream;
                    let q_prev = q_kernel.prev;
                });
                let c = p.coeff("q_gain", quote!(f64), quote!(q_kernel.gain), "`Q/dt`.");
                quote!(self.c.#c)
            }
        };
        if known_dt(dt).is_some() {
            p.init.push(quote! {
                let mut q_stream = #rt::stream::Stream::new(seed, #rt::stream::TermId::Quantization);
                let q_prev = q_stream.normal();
            });
        }
        p.field(
            "q_stream",
            quote!(#rt::stream::Stream),
            "Quantization stream.",
        );
        p.field("q_prev", quote!(f64), "Previous unit angle draw.");
        p.step.push(quote! {
            let q_w = self.q_stream.normal();
            let n_q = #gain * (q_w - self.q_prev);
            self.q_prev = q_w;
        });
        p.noise.push(format_ident!("n_q"));
        p.term_docs.push(value(
            "quantization Q",
            &docs.quantization,
            nz.quantization_rad,
            "rad",
        ));
    }
    if nz.arw_rad_per_sqrt_s > 0.0 {
        let n = l(nz.arw_rad_per_sqrt_s);
        let gain = match known_dt(dt) {
            Some(dt) => {
                p.init.push(quote! {
                    let arw_stream = #rt::stream::Stream::new(seed, #rt::stream::TermId::Arw);
                });
                l(Arw::new(0, nz.arw_rad_per_sqrt_s, dt).map_err(kerr)?.gain)
            }
            None => {
                p.init.push(quote! {
                    let arw_kernel = #rt::noise::Arw::new(seed, #n, dt_s)?;
                    let arw_stream = arw_kernel.stream;
                });
                let c = p.coeff("arw_gain", quote!(f64), quote!(arw_kernel.gain), "`N/√dt`.");
                quote!(self.c.#c)
            }
        };
        p.field("arw_stream", quote!(#rt::stream::Stream), "ARW stream.");
        p.step
            .push(quote!(let n_arw = #gain * self.arw_stream.normal();));
        p.noise.push(format_ident!("n_arw"));
        p.term_docs.push(value(
            "angle random walk N",
            &docs.arw,
            nz.arw_rad_per_sqrt_s,
            "rad/√s",
        ));
    }
    if nz.rrw_rad_per_s_sqrt_s > 0.0 {
        let k = l(nz.rrw_rad_per_s_sqrt_s);
        let (step_gain, bridge_gain) = match known_dt(dt) {
            Some(dt) => {
                p.init.push(quote! {
                    let rrw_stream = #rt::stream::Stream::new(seed, #rt::stream::TermId::Rrw);
                    let rrw_b = 0.0;
                });
                let r = Rrw::new(0, nz.rrw_rad_per_s_sqrt_s, dt).map_err(kerr)?;
                (l(r.step_gain), l(r.bridge_gain))
            }
            None => {
                p.init.push(quote! {
                    let rrw_kernel = #rt::noise::Rrw::new(seed, #k, dt_s)?;
                    let rrw_stream = rrw_kernel.stream;
                    let rrw_b = rrw_kernel.b;
                });
                let a = p.coeff(
                    "rrw_step",
                    quote!(f64),
                    quote!(rrw_kernel.step_gain),
                    "`K·√dt`.",
                );
                let b = p.coeff(
                    "rrw_bridge",
                    quote!(f64),
                    quote!(rrw_kernel.bridge_gain),
                    "`K·√(dt/12)`.",
                );
                (quote!(self.c.#a), quote!(self.c.#b))
            }
        };
        p.field("rrw_stream", quote!(#rt::stream::Stream), "RRW stream.");
        p.field("rrw_b", quote!(f64), "Brownian end point, rad/s.");
        p.step.push(quote! {
            let rrw_w1 = self.rrw_stream.normal();
            let rrw_w2 = self.rrw_stream.normal();
            let rrw_next = self.rrw_b + #step_gain * rrw_w1;
            let n_rrw = 0.5 * (self.rrw_b + rrw_next) + #bridge_gain * rrw_w2;
            self.rrw_b = rrw_next;
        });
        p.noise.push(format_ident!("n_rrw"));
        p.term_docs.push(value(
            "rate random walk K",
            &docs.rrw,
            nz.rrw_rad_per_s_sqrt_s,
            "rad/s/√s",
        ));
    }
    let needs_t = nz.rate_ramp_rad_s2 != 0.0;
    if needs_t {
        let r = l(nz.rate_ramp_rad_s2);
        p.step.push(quote!(let n_ramp = #r * t;));
        p.noise.push(format_ident!("n_ramp"));
        p.term_docs.push(value(
            "rate ramp R",
            &docs.rate_ramp,
            nz.rate_ramp_rad_s2,
            "rad/s²",
        ));
    }
    if nz.bias_instability_rad_s > 0.0 {
        let g = &nz.bias_instability_generator;
        let tcs =
            bi_correlation_times(g.tau_lo_s, g.tau_hi_s, g.sections_per_decade).map_err(kerr)?;
        let sigma = bi_section_sigma(nz.bias_instability_rad_s, g.sections_per_decade);
        let sections: Vec<(u32, f64, f64)> = tcs
            .iter()
            .enumerate()
            .map(|(j, &tc)| (j as u32, sigma, tc))
            .collect();
        gm_sum(
            p,
            rt,
            dt,
            "bi",
            quote!(BiSection),
            &sections,
            "bias-instability section",
        )?;
        p.noise.push(format_ident!("n_bi"));
        p.term_docs.push(format!(
            "{}, as {} Gauss–Markov sections (Tc {:.3e} s … {:.3e} s, {} per decade, \
             flat floor over τ {})",
            value(
                "bias instability B",
                &docs.bias_instability,
                nz.bias_instability_rad_s,
                "rad/s"
            ),
            tcs.len(),
            tcs[0],
            tcs[tcs.len() - 1],
            g.sections_per_decade,
            if docs.bias_instability_window.is_empty() {
                format!("{:.3e} s .. {:.3e} s", g.tau_lo_s, g.tau_hi_s)
            } else {
                docs.bias_instability_window.clone()
            }
        ));
    }
    let gms: Vec<(u32, f64, f64)> = nz
        .gauss_markov
        .iter()
        .enumerate()
        .filter(|(_, g)| g.sigma_rad_s > 0.0)
        .map(|(i, g)| (i as u32, g.sigma_rad_s, g.tau_s))
        .collect();
    if !gms.is_empty() {
        gm_sum(
            p,
            rt,
            dt,
            "gm",
            quote!(GaussMarkov),
            &gms,
            "Gauss–Markov term",
        )?;
        p.noise.push(format_ident!("n_gm"));
        for &(i, sigma, tc) in &gms {
            let (ts, tt) = docs
                .gauss_markov
                .get(i as usize)
                .cloned()
                .unwrap_or_default();
            p.term_docs.push(format!(
                "Gauss–Markov term {i}: {}, {}",
                value("σ", &ts, sigma, "rad/s"),
                value("Tc", &tt, tc, "s")
            ));
        }
    }

    Ok(needs_t)
}

/// Step 6: bandwidth filter, saturation clamp, ADC rounding.
fn output_chain(
    p: &mut Parts,
    rt: &TokenStream,
    dt: Dt,
    model: &GyroModel,
    docs: &Docs,
) -> Result<(), String> {
    let s0 = model.scale_factor_v_per_rad_s;
    let out = &model.output;
    if let Some(fc) = out.filter_hz {
        let (phi, omp) = match dt {
            Dt::Known(dt) => {
                let f = Bandwidth::new(fc, dt).map_err(kerr)?;
                (l(f.phi), l(f.one_minus_phi))
            }
            Dt::Runtime => {
                let fcl = l(fc);
                let c = p.coeff(
                    "filter",
                    quote!(#rt::output::Bandwidth),
                    quote!(#rt::output::Bandwidth::new(#fcl, dt_s)?),
                    "Bandwidth-filter constants for this dt (its state is unused here).",
                );
                (quote!(self.c.#c.phi), quote!(self.c.#c.one_minus_phi))
            }
        };
        p.field(
            "filter_y",
            quote!(Option<f64>),
            "Bandwidth-filter output, V.",
        );
        p.init.push(quote!(let filter_y = None;));
        p.step.push(quote! {
            let u = match self.filter_y {
                Some(y) => #phi * y + #omp * u,
                None => u,
            };
            self.filter_y = Some(u);
        });
        p.term_docs
            .push(value("bandwidth filter corner", &docs.filter, fc, "Hz"));
    }
    if out.saturate {
        let umax = l(s0.abs() * model.range_rad_s);
        p.step
            .push(quote!(let (u, saturated) = #rt::output::saturate(u, #umax);));
        p.term_docs.push(format!(
            "saturation at ±{:.4e} V (range {})",
            s0.abs() * model.range_rad_s,
            if docs.range.is_empty() {
                format!("{:.4e} rad/s", model.range_rad_s)
            } else {
                docs.range.clone()
            }
        ));
    } else {
        p.step.push(quote!(let saturated = false;));
    }
    if let Some(lsb) = out.adc_lsb_v {
        let lsbl = l(lsb);
        p.step.push(quote!(let u = #rt::output::adc(u, #lsbl);));
        p.term_docs
            .push(value("ADC LSB", &docs.adc_resolution, lsb, "V"));
    }

    Ok(())
}

fn or_si(text: &str, c: &[f64]) -> String {
    if text.is_empty() {
        let terms: Vec<String> = c.iter().map(|x| format!("{x:.4e}")).collect();
        format!("[{}] (ascending powers, SI)", terms.join(", "))
    } else {
        format!("`{text}`")
    }
}

/// A sum of GM sections with their own streams, unrolled: each `x ← φ·x + drive·w`, then
/// `n = x_0 + x_1 + …` (left to right, as `GmSum::step`).
fn gm_sum(
    p: &mut Parts,
    rt: &TokenStream,
    dt: Dt,
    prefix: &str,
    id: TokenStream,
    sections: &[(u32, f64, f64)],
    what: &str,
) -> Result<(), String> {
    let count = idx(sections.len());
    let xs = format_ident!("{prefix}_x");
    let streams = format_ident!("{prefix}_stream");
    let ids: Vec<Literal> = sections
        .iter()
        .map(|&(i, ..)| Literal::u32_unsuffixed(i))
        .collect();
    let js: Vec<Literal> = (0..sections.len()).map(idx).collect();
    let mut phis = Vec::new();
    let mut drives = Vec::new();
    match dt {
        Dt::Known(dt) => {
            for &(_, sigma, tc) in sections {
                let g = GmSection::new(sigma, tc, dt).map_err(kerr)?;
                phis.push(l(g.phi));
                drives.push(l(g.drive));
            }
            let sigmas = sections.iter().map(|&(_, s, _)| l(s));
            p.init.push(quote! {
                let mut #streams = [#(#rt::stream::Stream::new(seed, #rt::stream::TermId::#id(#ids))),*];
                let #xs = [#(#sigmas * #streams[#js].normal()),*];
            });
        }
        Dt::Runtime => {
            let locals: Vec<Ident> = (0..sections.len())
                .map(|j| format_ident!("{prefix}_{j}"))
                .collect();
            for ((&(_, sigma, tc), local), i) in sections.iter().zip(&locals).zip(&ids) {
                let (sl, tl) = (l(sigma), l(tc));
                p.init.push(quote! {
                    let #local = #rt::noise::GmTerm::new(seed, #rt::stream::TermId::#id(#i), #sl, #tl, dt_s)?;
                });
            }
            p.init.push(quote! {
                let #xs = [#(#locals.section.x),*];
                let #streams = [#(#locals.stream),*];
            });
            let c = p.coeff(
                &format!("{prefix}_sections"),
                quote!([#rt::gm::GmSection; #count]),
                quote!([#(#locals.section),*]),
                &format!("Pole and drive of each {what} for this dt (states unused here)."),
            );
            for j in &js {
                phis.push(quote!(self.c.#c[#j].phi));
                drives.push(quote!(self.c.#c[#j].drive));
            }
        }
    }
    p.field(
        &format!("{prefix}_stream"),
        quote!([#rt::stream::Stream; #count]),
        &format!("One stream per {what}."),
    );
    p.field(
        &format!("{prefix}_x"),
        quote!([f64; #count]),
        &format!("State of each {what}, rad/s."),
    );
    for ((j, phi), drive) in js.iter().zip(&phis).zip(&drives) {
        p.step.push(quote! {
            self.#xs[#j] = #phi * self.#xs[#j] + #drive * self.#streams[#j].normal();
        });
    }
    let n = format_ident!("n_{prefix}");
    p.step.push(quote!(let #n = #(self.#xs[#js])+*;));
    Ok(())
}
