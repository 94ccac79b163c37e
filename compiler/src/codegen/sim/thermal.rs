//! Step 1 of a sample: the warm-up lag (or T = T_e), Ṫ and dT.

use quote::quote;
use sagnac_runtime::lag::Lag;

use crate::codegen::docs::value;
use crate::codegen::parts::{Dt, Parts, Stage, kerr, l};

/// Step 1: the warm-up lag (or T = T_e), Ṫ and dT = T − T_ref as far as they are used.
pub(super) fn thermal(
    p: &mut Parts,
    s: Stage<'_>,
    th: Option<&sagnac_runtime::model::Thermal>,
    (needs_tdot, needs_dtk): (bool, bool),
) -> Result<(), String> {
    let Stage { rt, dt, docs } = s;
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
