//! Step 2 of a sample: each present noise term with its own stream, in the runtime's fold order.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};
use sagnac_runtime::gm::GmSection;
use sagnac_runtime::kernel::noise_gains::{arw_gain, quantization_gain, rrw_gains};
use sagnac_runtime::model::Noise;
use sagnac_runtime::model::{bi_correlation_times, bi_section_sigma};

use crate::codegen::docs::value;
use crate::codegen::parts::{Dt, Parts, Stage, idx, kerr, l};

/// Step 2: each present noise term with its own stream; returns whether `t` is needed (ramp).
pub(super) fn noise(p: &mut Parts, s: Stage<'_>, nz: &Noise) -> Result<bool, String> {
    if nz.quantization_rad > 0.0 {
        quantization(p, s, nz)?;
    }
    if nz.arw_rad_per_sqrt_s > 0.0 {
        arw(p, s, nz)?;
    }
    if nz.rrw_rad_per_s_sqrt_s > 0.0 {
        rrw(p, s, nz)?;
    }
    let needs_t = nz.rate_ramp_rad_s2 != 0.0;
    if needs_t {
        let r = l(nz.rate_ramp_rad_s2);
        p.step.push(quote!(let n_ramp = #r * t;));
        p.noise.push(format_ident!("n_ramp"));
        p.term_docs.push(value(
            "rate ramp R",
            &s.docs.rate_ramp,
            nz.rate_ramp_rad_s2,
            "rad/s²",
        ));
    }
    if nz.bias_instability_rad_s > 0.0 {
        bias_instability(p, s, nz)?;
    }
    gauss_markov(p, s, nz)?;

    Ok(needs_t)
}

/// Quantization: the difference of two unit angle draws, times `Q/dt`.
fn quantization(p: &mut Parts, s: Stage<'_>, nz: &Noise) -> Result<(), String> {
    let Stage { rt, dt, docs } = s;
    let q = l(nz.quantization_rad);
    let gain = gains(
        p,
        dt,
        quote! {
            let mut q_stream = #rt::stream::Stream::new(seed, #rt::stream::TermId::Quantization);
            let q_prev = q_stream.normal();
        },
        quote! {
            let q_kernel = #rt::noise::Quantization::new(seed, #q, dt_s)?;
            let q_stream = q_kernel.stream;
            let q_prev = q_kernel.prev;
        },
        &[("q_gain", quote!(q_kernel.gain), "`Q/dt`.")],
        |dt| {
            Ok(vec![
                quantization_gain(nz.quantization_rad, dt).map_err(kerr)?,
            ])
        },
    )?;
    let gain = &gain[0];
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
    let doc = value(
        "quantization Q",
        &docs.quantization,
        nz.quantization_rad,
        "rad",
    );
    summed(p, "n_q", doc)
}

/// Angle random walk: one draw times `N/√dt`.
fn arw(p: &mut Parts, s: Stage<'_>, nz: &Noise) -> Result<(), String> {
    let Stage { rt, dt, docs } = s;
    let n = l(nz.arw_rad_per_sqrt_s);
    let gain = gains(
        p,
        dt,
        quote! {
            let arw_stream = #rt::stream::Stream::new(seed, #rt::stream::TermId::Arw);
        },
        quote! {
            let arw_kernel = #rt::noise::Arw::new(seed, #n, dt_s)?;
            let arw_stream = arw_kernel.stream;
        },
        &[("arw_gain", quote!(arw_kernel.gain), "`N/√dt`.")],
        |dt| Ok(vec![arw_gain(nz.arw_rad_per_sqrt_s, dt).map_err(kerr)?]),
    )?;
    let gain = &gain[0];
    p.field("arw_stream", quote!(#rt::stream::Stream), "ARW stream.");
    p.step
        .push(quote!(let n_arw = #gain * self.arw_stream.normal();));
    let doc = value(
        "angle random walk N",
        &docs.arw,
        nz.arw_rad_per_sqrt_s,
        "rad/√s",
    );
    summed(p, "n_arw", doc)
}

/// Rate random walk: a Brownian path, averaged over the sample (a bridge).
fn rrw(p: &mut Parts, s: Stage<'_>, nz: &Noise) -> Result<(), String> {
    let Stage { rt, dt, docs } = s;
    let k = l(nz.rrw_rad_per_s_sqrt_s);
    let g = gains(
        p,
        dt,
        quote! {
            let rrw_stream = #rt::stream::Stream::new(seed, #rt::stream::TermId::Rrw);
            let rrw_b = 0.0;
        },
        quote! {
            let rrw_kernel = #rt::noise::Rrw::new(seed, #k, dt_s)?;
            let rrw_stream = rrw_kernel.stream;
            let rrw_b = rrw_kernel.b;
        },
        &[
            ("rrw_step", quote!(rrw_kernel.step_gain), "`K·√dt`."),
            (
                "rrw_bridge",
                quote!(rrw_kernel.bridge_gain),
                "`K·√(dt/12)`.",
            ),
        ],
        |dt| {
            let (step, bridge) = rrw_gains(nz.rrw_rad_per_s_sqrt_s, dt).map_err(kerr)?;
            Ok(vec![step, bridge])
        },
    )?;
    let (step_gain, bridge_gain) = (&g[0], &g[1]);
    p.field("rrw_stream", quote!(#rt::stream::Stream), "RRW stream.");
    p.field("rrw_b", quote!(f64), "Brownian end point, rad/s.");
    p.step.push(quote! {
        let rrw_w1 = self.rrw_stream.normal();
        let rrw_w2 = self.rrw_stream.normal();
        let rrw_next = self.rrw_b + #step_gain * rrw_w1;
        let n_rrw = 0.5 * (self.rrw_b + rrw_next) + #bridge_gain * rrw_w2;
        self.rrw_b = rrw_next;
    });
    let doc = value(
        "rate random walk K",
        &docs.rrw,
        nz.rrw_rad_per_s_sqrt_s,
        "rad/s/√s",
    );
    summed(p, "n_rrw", doc)
}

/// A kernel term's gains, one expression each. With the scene's dt they are folded to literals
/// (`fold`, the runtime's own gain functions) and `known_init` starts the stream; with a
/// runtime dt, `runtime_init` builds the runtime kernel and each `(name, kernel field, doc)`
/// becomes a coefficient.
fn gains(
    p: &mut Parts,
    dt: Dt,
    known_init: TokenStream,
    runtime_init: TokenStream,
    coeffs: &[(&str, TokenStream, &str)],
    fold: impl FnOnce(f64) -> Result<Vec<f64>, String>,
) -> Result<Vec<TokenStream>, String> {
    match known_dt(dt) {
        Some(dt) => {
            let folded = fold(dt)?;
            p.init.push(known_init);
            Ok(folded.into_iter().map(l).collect())
        }
        None => {
            p.init.push(runtime_init);
            let mut out = Vec::new();
            for (name, field, doc) in coeffs {
                let c = p.coeff(name, quote!(f64), field.clone(), doc);
                out.push(quote!(self.c.#c));
            }
            Ok(out)
        }
    }
}

/// The term's sample `n` joins the noise sum, and its doc line the term list.
fn summed(p: &mut Parts, n: &str, doc: String) -> Result<(), String> {
    p.noise.push(format_ident!("{n}"));
    p.term_docs.push(doc);
    Ok(())
}

/// Bias instability: a sum of Gauss–Markov sections spread over the decades of its window.
fn bias_instability(p: &mut Parts, s: Stage<'_>, nz: &Noise) -> Result<(), String> {
    let Stage { rt, dt, docs } = s;
    let g = &nz.bias_instability_generator;
    let tcs = bi_correlation_times(g.tau_lo_s, g.tau_hi_s, g.sections_per_decade).map_err(kerr)?;
    let sigma = bi_section_sigma(nz.bias_instability_rad_s, g.sections_per_decade);
    let sections: Vec<Section> = tcs
        .iter()
        .enumerate()
        .map(|(j, &tc)| (j as u32, sigma, tc, 1))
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
    Ok(())
}

/// The model's Gauss–Markov terms with a non-zero σ, summed.
fn gauss_markov(p: &mut Parts, s: Stage<'_>, nz: &Noise) -> Result<(), String> {
    let Stage { rt, dt, docs } = s;
    let gms: Vec<Section> = nz
        .gauss_markov
        .iter()
        .enumerate()
        .filter(|(_, g)| g.sigma_rad_s > 0.0)
        .map(|(i, g)| (i as u32, g.sigma_rad_s, g.tau_s, g.update_every))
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
        for &(i, sigma, tc, _) in &gms {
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
    Ok(())
}

/// The sample period when a scene fixed it.
fn known_dt(dt: Dt) -> Option<f64> {
    match dt {
        Dt::Known(d) => Some(d),
        Dt::Runtime => None,
    }
}

/// One GM section to generate: stream index, σ, Tc, update period (samples).
type Section = (u32, f64, f64, u32);

/// A sum of GM sections with their own streams, unrolled: each `x ← φ·x + drive·w`, then
/// `n = x_0 + x_1 + …` (left to right, as `GmSum::step`). A multi-rate section (period k > 1)
/// steps with its k-step pole and drive when its countdown is 0 and holds otherwise, exactly
/// as `GmTerm::step`.
fn gm_sum(
    p: &mut Parts,
    rt: &TokenStream,
    dt: Dt,
    prefix: &str,
    id: TokenStream,
    sections: &[Section],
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
            for &(_, sigma, tc, every) in sections {
                let g = GmSection::new(sigma, tc, every as f64 * dt).map_err(kerr)?;
                phis.push(l(g.phi));
                drives.push(l(g.drive));
            }
            let sigmas = sections.iter().map(|&(_, s, _, _)| l(s));
            p.init.push(quote! {
                let mut #streams = [#(#rt::stream::Stream::new(seed, #rt::stream::TermId::#id(#ids))),*];
                let #xs = [#(#sigmas * #streams[#js].normal()),*];
            });
        }
        Dt::Runtime => {
            let locals: Vec<Ident> = (0..sections.len())
                .map(|j| format_ident!("{prefix}_{j}"))
                .collect();
            for ((&(_, sigma, tc, every), local), i) in sections.iter().zip(&locals).zip(&ids) {
                let (sl, tl) = (l(sigma), l(tc));
                p.init.push(if every == 1 {
                    quote! {
                        let #local = #rt::noise::GmTerm::new(seed, #rt::stream::TermId::#id(#i), #sl, #tl, dt_s)?;
                    }
                } else {
                    let k = Literal::u32_unsuffixed(every);
                    quote! {
                        let #local = #rt::noise::GmTerm::multirate(#rt::stream::Stream::new(seed, #rt::stream::TermId::#id(#i)), #sl, #tl, dt_s, #k)?;
                    }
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
    let multirate = sections.iter().any(|s| s.3 > 1);
    let lefts = format_ident!("{prefix}_left");
    if multirate {
        p.init.push(quote!(let #lefts = [0u32; #count];));
        p.field(
            &format!("{prefix}_left"),
            quote!([u32; #count]),
            &format!("Samples before each multi-rate {what}'s next update."),
        );
    }
    for (((j, phi), drive), s) in js.iter().zip(&phis).zip(&drives).zip(sections) {
        let update = quote! {
            self.#xs[#j] = #phi * self.#xs[#j] + #drive * self.#streams[#j].normal();
        };
        p.step.push(if s.3 > 1 {
            let k1 = Literal::u32_unsuffixed(s.3 - 1);
            quote! {
                if self.#lefts[#j] == 0 {
                    self.#lefts[#j] = #k1;
                    #update
                } else {
                    self.#lefts[#j] -= 1;
                }
            }
        } else {
            update
        });
    }
    let n = format_ident!("n_{prefix}");
    p.step.push(quote!(let #n = #(self.#xs[#js])+*;));
    Ok(())
}
