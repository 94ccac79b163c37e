//! Step 6 of a sample: bandwidth filter, saturation clamp, ADC rounding.

use quote::quote;
use sagnac_runtime::model::GyroModel;
use sagnac_runtime::output::Bandwidth;

use crate::codegen::docs::value;
use crate::codegen::parts::{Dt, Parts, Stage, kerr, l};

/// Step 6: bandwidth filter, saturation clamp, ADC rounding.
pub(super) fn output_chain(p: &mut Parts, s: Stage<'_>, model: &GyroModel) -> Result<(), String> {
    let Stage { rt, dt, docs } = s;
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
