//! The pieces a generated module is assembled from, shared by the simulator stages, the public
//! API around them and the compensator: the [`Parts`] accumulator, [`Dt`] and Horner form.

use proc_macro2::{Ident, Literal, TokenStream};
use quote::{format_ident, quote};

use super::docs::Docs;
use super::lit;

/// Where dt-dependent constants come from.
#[derive(Clone, Copy)]
pub(crate) enum Dt {
    /// A scene fixed dt: fold them to literals now.
    Known(f64),
    /// dt is a `try_new` argument: the runtime's constructors compute them there.
    Runtime,
}

/// What every simulator stage reads: the runtime's path in generated code, where dt-dependent
/// constants come from, and the spec's source texts for the doc comments.
#[derive(Clone, Copy)]
pub(crate) struct Stage<'a> {
    pub(crate) rt: &'a TokenStream,
    pub(crate) dt: Dt,
    pub(crate) docs: &'a Docs,
}

#[derive(Default)]
pub(crate) struct Parts {
    /// State fields: doc, name, type.
    pub(crate) fields: Vec<TokenStream>,
    pub(crate) field_names: Vec<Ident>,
    /// Statements of the constructor that bind every field name (and coefficient locals).
    pub(crate) init: Vec<TokenStream>,
    /// Runtime-mode coefficient fields and their initialisers.
    pub(crate) coeff_fields: Vec<TokenStream>,
    pub(crate) coeff_inits: Vec<TokenStream>,
    /// Per-sample statements, in the runtime's order.
    pub(crate) step: Vec<TokenStream>,
    /// Noise summands (locals), in fold order.
    pub(crate) noise: Vec<Ident>,
    /// Doc lines listing the model's terms.
    pub(crate) term_docs: Vec<String>,
}

impl Parts {
    pub(crate) fn field(&mut self, name: &str, ty: TokenStream, doc: &str) -> Ident {
        let id = format_ident!("{name}");
        let doc = format!(" {doc}");
        self.fields.push(quote!(#[doc = #doc] #id: #ty,));
        self.field_names.push(id.clone());
        id
    }

    pub(crate) fn coeff(
        &mut self,
        name: &str,
        ty: TokenStream,
        init: TokenStream,
        doc: &str,
    ) -> Ident {
        let id = format_ident!("{name}");
        let doc = format!(" {doc}");
        self.coeff_fields.push(quote!(#[doc = #doc] #id: #ty,));
        self.coeff_inits.push(quote!(#id: #init,));
        id
    }
}

pub(crate) fn l(x: f64) -> TokenStream {
    lit::f64(x)
}

pub(crate) fn idx(i: usize) -> Literal {
    Literal::usize_unsuffixed(i)
}

/// Horner form over the trimmed coefficients `c` (non-empty) in the variable `x`:
/// `((c3·x + c2)·x + c1)·x + c0`, one multiply and one add per step as the runtime does it.
pub(crate) fn horner(c: &[f64], x: &TokenStream, f32: bool) -> TokenStream {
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

pub(crate) fn kerr(e: impl std::fmt::Display) -> String {
    e.to_string()
}

/// What the API around the internal samples needs of the digital tail.
pub(crate) struct DigitalGen {
    /// Items at module level (the taps).
    pub(crate) statics: TokenStream,
    /// Extra state fields and their initialisers (`name: value,`).
    pub(crate) fields: Vec<TokenStream>,
    pub(crate) inits: Vec<TokenStream>,
    /// Statements of the constructor (free mode: after the dt check, before the stages; they
    /// rebind `dt_s` to the internal period and bind `dt_out_s`, `r`).
    pub(crate) prelude: TokenStream,
    /// The decimation factor: a literal, or `self.r`.
    pub(crate) r: TokenStream,
    /// The internal sample period in the per-sample code: a literal, or `self.dt_int_s`.
    pub(crate) dt_int: TokenStream,
    /// The output period in the per-sample code.
    pub(crate) dt_out: TokenStream,
    /// Per internal sample: `u` into the filter.
    pub(crate) push: TokenStream,
    /// After the internal samples: from `u` (the last) to the register count `u`, and
    /// `saturated` updated by the register clamp.
    pub(crate) tail: TokenStream,
    /// Doc lines.
    pub(crate) docs: Vec<String>,
}
