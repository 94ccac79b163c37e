//! A scene's profiles as generated code: ω(t) and T_e(t) for `t = k as f64 · DT_S`, with the
//! arithmetic of `sagnac_runtime::profile` (the same functions for tables and steps; sinusoids
//! unrolled, `2π·f` folded exactly as the runtime forms it before multiplying by t).

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};
use sagnac_runtime::model::{AmbientProfile, RateProfile};

use super::lit;

/// One profile: its per-sample expression (in terms of `t`), and the statics and cursor
/// field it needs.
pub struct ProfileCode {
    pub expr: TokenStream,
    pub statics: TokenStream,
    /// A `usize` cursor field to declare and start at 0.
    pub cursor: Option<Ident>,
}

fn array(xs: &[f64]) -> (TokenStream, Literal) {
    let items = xs.iter().map(|&x| lit::f64(x));
    (quote!([#(#items),*]), Literal::usize_unsuffixed(xs.len()))
}

fn table(
    rt: &TokenStream,
    prefix: &str,
    doc_t: &str,
    doc_v: &str,
    ts: &[f64],
    vs: &[f64],
    steps: bool,
) -> ProfileCode {
    let t_name = format_ident!("{}_T_S", prefix.to_uppercase());
    let v_name = format_ident!("{}_VALUES", prefix.to_uppercase());
    let cursor = format_ident!("{}_cursor", prefix);
    let (t_arr, n) = array(ts);
    let (v_arr, _) = array(vs);
    let f = if steps {
        quote!(#rt::profile::steps_at)
    } else {
        quote!(#rt::profile::interp)
    };
    ProfileCode {
        expr: quote!(#f(&#t_name, &#v_name, t, &mut self.#cursor)),
        statics: quote! {
            #[doc = #doc_t]
            static #t_name: [f64; #n] = #t_arr;
            #[doc = #doc_v]
            static #v_name: [f64; #n] = #v_arr;
        },
        cursor: Some(cursor),
    }
}

/// ω(t), rad/s.
pub fn rate(rt: &TokenStream, p: &RateProfile) -> ProfileCode {
    let plain = |expr| ProfileCode {
        expr,
        statics: TokenStream::new(),
        cursor: None,
    };
    match p {
        RateProfile::Static => plain(quote!(0.0)),
        RateProfile::Constant(w) => plain(lit::f64(*w)),
        RateProfile::Steps {
            start_s,
            rates_rad_s,
        } => table(
            rt,
            "rate",
            " Start times of the rate steps, s.",
            " Rate of each step, rad/s.",
            start_s,
            rates_rad_s,
            true,
        ),
        RateProfile::Sinusoid {
            offset_rad_s,
            components,
        } => {
            let mut expr = lit::f64(*offset_rad_s);
            for c in components {
                let a = lit::f64(c.amplitude_rad_s);
                // The runtime forms `TAU·f` first, then multiplies by t: fold the product.
                let w = lit::f64(core::f64::consts::TAU * c.frequency_hz);
                // `x + 0.0` is `x` unless x is −0.0, which `w·t` with w ≥ 0, t ≥ 0 never is.
                let arg = if c.phase_rad == 0.0 && c.frequency_hz >= 0.0 {
                    quote!(#w * t)
                } else {
                    let ph = lit::f64(c.phase_rad);
                    quote!(#w * t + #ph)
                };
                expr = quote!(#expr + #a * #rt::libm::sin(#arg));
            }
            plain(expr)
        }
        RateProfile::Table { t_s, rate_rad_s } => table(
            rt,
            "rate",
            " Rate table times, s.",
            " Rate table values, rad/s (linear between points, held at the ends).",
            t_s,
            rate_rad_s,
            false,
        ),
    }
}

/// T_e(t), K: piecewise linear, held at the ends (a single breakpoint is a constant).
pub fn ambient(rt: &TokenStream, p: &AmbientProfile) -> ProfileCode {
    if p.t_s.len() == 1 && p.temp_k.len() == 1 {
        return ProfileCode {
            expr: lit::f64(p.temp_k[0]),
            statics: TokenStream::new(),
            cursor: None,
        };
    }
    table(
        rt,
        "ambient",
        " Ambient-temperature breakpoints, s.",
        " Ambient temperature at each breakpoint, K (linear between, held at the ends).",
        &p.t_s,
        &p.temp_k,
        false,
    )
}
