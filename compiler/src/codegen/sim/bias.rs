//! Steps 3–5 of a sample: turn-on draws, thermal bias and scale-factor polynomials, and
//! `u = S·ω + S0·(b + n)`.

use proc_macro2::{Ident, TokenStream};
use quote::{format_ident, quote};
use sagnac_runtime::model::GyroModel;

use crate::codegen::docs::{Docs, value};
use crate::codegen::parts::{Parts, horner, l};

/// The model's thermal polynomials, trimmed (empty for an absent one), SI.
pub(super) struct ThermalPolys<'a> {
    pub(super) bias_t: &'a [f64],
    pub(super) bias_tdot: &'a [f64],
    pub(super) sf_t: &'a [f64],
    pub(super) sf_tdot: &'a [f64],
}

/// Steps 3–5: pushes the bias and scale-factor statements and ends with `let u = ...;`.
pub(super) fn bias_and_scale(
    p: &mut Parts,
    rt: &TokenStream,
    model: &GyroModel,
    docs: &Docs,
    polys: &ThermalPolys<'_>,
) {
    let s0 = model.scale_factor_v_per_rad_s;
    let (mut bias_terms, mut scale) = turn_on(p, rt, model, docs);
    let dtk = quote!(dtk);
    let tdot = quote!(tdot_k_s);
    let bias = [
        (
            polys.bias_t,
            &dtk,
            "b_t",
            "b_T(dT)",
            docs.bias_t.as_str(),
            "rad/s, dT in K",
        ),
        (
            polys.bias_tdot,
            &tdot,
            "b_tdot",
            "b_Ṫ(Ṫ)",
            docs.bias_tdot.as_str(),
            "rad/s, Ṫ in K/s",
        ),
    ];
    for (c, x, name, label, text, unit) in bias {
        if let Some(b) = poly_term(p, c, x, name, label, (text, unit)) {
            bias_terms.push(quote!(#b));
        }
    }
    let sf = [
        (
            polys.sf_t,
            &dtk,
            "ds_t",
            "ΔS_T(dT)",
            docs.sf_t.as_str(),
            "relative",
        ),
        (
            polys.sf_tdot,
            &tdot,
            "ds_tdot",
            "ΔS_Ṫ(Ṫ)",
            docs.sf_tdot.as_str(),
            "relative",
        ),
    ];
    let mut scale_factors: Vec<TokenStream> = Vec::new();
    for (c, x, name, label, text, unit) in sf {
        if let Some(ds) = poly_term(p, c, x, name, label, (text, unit)) {
            scale_factors.push(quote!((1.0 + #ds)));
        }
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
}

/// Steps 3–4, turn-on part: the bias and scale-factor draws of this run. Returns the bias
/// summands so far and the scale-factor expression.
fn turn_on(
    p: &mut Parts,
    rt: &TokenStream,
    model: &GyroModel,
    docs: &Docs,
) -> (Vec<TokenStream>, TokenStream) {
    let s0 = model.scale_factor_v_per_rad_s;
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
    if on.scale_factor > 0.0 {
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
    (bias_terms, scale)
}

/// One thermal polynomial `c` in `x`, bound to the local `name`, with its doc line
/// `label = text (unit)`; `None` for an absent polynomial.
fn poly_term(
    p: &mut Parts,
    c: &[f64],
    x: &TokenStream,
    name: &str,
    label: &str,
    (text, unit): (&str, &str),
) -> Option<Ident> {
    if c.is_empty() {
        return None;
    }
    let id = format_ident!("{name}");
    let h = horner(c, x, false);
    p.step.push(quote!(let #id = #h;));
    p.term_docs
        .push(format!("{label} = {} ({unit})", or_si(text, c)));
    Some(id)
}

fn or_si(text: &str, c: &[f64]) -> String {
    if text.is_empty() {
        let terms: Vec<String> = c.iter().map(|x| format!("{x:.4e}")).collect();
        format!("[{}] (ascending powers, SI)", terms.join(", "))
    } else {
        format!("`{text}`")
    }
}
