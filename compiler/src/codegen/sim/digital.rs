//! The digital tail of a sample (`sagnac_runtime::simulator`, "A digital output"): the
//! internal samples through the decimation filter, then the rate or Δθ register and its clamp.
//! The per-internal-sample code is the analog stages' (steps 1–6), run `R` times.

use proc_macro2::TokenStream;
use quote::quote;
use sagnac_runtime::digital::Register;
use sagnac_runtime::model::{DigitalQuantity, GyroModel};

use crate::codegen::parts::{DigitalGen, Dt, l};

/// The digital tail of `model` at output period `dt`, or `None` for an analog output.
pub(crate) fn digital(
    rt: &TokenStream,
    model: &GyroModel,
    dt: Dt,
    needs_t: bool,
) -> Result<Option<DigitalGen>, String> {
    let Some(d) = &model.output.digital else {
        return Ok(None);
    };
    let mut g = DigitalGen {
        statics: TokenStream::new(),
        fields: Vec::new(),
        inits: Vec::new(),
        prelude: TokenStream::new(),
        r: TokenStream::new(),
        dt_int: TokenStream::new(),
        dt_out: TokenStream::new(),
        push: TokenStream::new(),
        tail: TokenStream::new(),
        docs: Vec::new(),
    };
    match dt {
        Dt::Known(dt) => {
            let r = sagnac_runtime::model::decimation_factor(d, dt).map_err(|e| e.to_string())?;
            let (rl, dti, dto) = (
                proc_macro2::Literal::u32_unsuffixed(r),
                l(dt / f64::from(r)),
                l(dt),
            );
            g.r = quote!(#rl);
            g.dt_int = quote!(#dti);
            g.dt_out = quote!(#dto);
        }
        Dt::Runtime => {
            let r = match d.internal_rate_hz {
                Some(fs) => {
                    let fsl = l(fs);
                    quote!(#rt::digital::decimation_factor(#fsl, dt_s)?)
                }
                None => quote!(1u32),
            };
            // The stages' constructors below read `dt_s`: the internal period, as the
            // generic model builds them.
            g.prelude = quote! {
                let r: u32 = #r;
                let dt_out_s = dt_s;
                let dt_s = dt_s / f64::from(r);
            };
            g.fields.push(quote! {
                /// Internal samples per output sample.
                r: u32,
            });
            g.inits.push(quote!(r,));
            // Only the rate ramp reads the internal time.
            if needs_t {
                g.fields.push(quote! {
                    /// Internal sample period, s.
                    dt_int_s: f64,
                });
                g.inits.push(quote!(dt_int_s: dt_s,));
            }
            g.r = quote!(self.r);
            g.dt_int = quote!(self.dt_int_s);
            g.dt_out = quote!(self.dt_s);
        }
    }
    if let Some(f) = &d.decimation {
        let taps = f.taps();
        let n = taps.len();
        let tl: Vec<TokenStream> = taps.iter().map(|&x| l(x)).collect();
        let doc = format!(" Decimation filter taps, newest input first ({f:?}).");
        g.statics = quote! {
            #[doc = #doc]
            const DECIMATION_TAPS: [f64; #n] = [#(#tl),*];
        };
        g.fields.push(quote! {
            /// Decimation filter state (the last internal samples).
            fir: #rt::digital::Fir<[f64; #n]>,
        });
        g.inits
            .push(quote!(fir: #rt::digital::Fir { ring: [0.0; #n], head: 0, primed: false },));
        g.push = quote!(self.fir.push(u););
        g.tail
            .extend(quote!(let u = self.fir.output(&DECIMATION_TAPS);));
        g.docs.push(format!("decimation filter {f:?} ({n} taps)"));
    }
    if let Some(fs) = d.internal_rate_hz {
        g.docs.push(format!("internal sampling rate {fs:.6e} Hz"));
    }
    let dto = &g.dt_out;
    match d.quantity {
        DigitalQuantity::Rate => {
            g.tail.extend(quote!(let u = #rt::digital::rate_counts(u);));
            g.docs
                .push("rate register: whole counts of 1/S0 rad/s".to_owned());
        }
        DigitalQuantity::DeltaTheta => {
            g.fields.push(quote! {
                /// Δθ remainder carried to the next sample, counts.
                dtheta: #rt::digital::DeltaTheta,
            });
            g.inits
                .push(quote!(dtheta: #rt::digital::DeltaTheta::new(),));
            g.tail.extend(quote!(let u = self.dtheta.step(u * #dto);));
            g.docs.push(
                "Δθ register: whole counts of 1/S0 rad per sample, remainder carried".to_owned(),
            );
        }
    }
    if let Some(bits) = d.register_bits {
        let reg = Register::new(bits).map_err(|e| e.to_string())?;
        let (lo, hi) = (l(reg.min), l(reg.max));
        g.tail.extend(quote! {
            let (u, clamped) = #rt::digital::Register { min: #lo, max: #hi }.clamp(u);
            let saturated = saturated | clamped;
        });
        g.docs.push(format!("{bits}-bit register"));
    }
    Ok(Some(g))
}
