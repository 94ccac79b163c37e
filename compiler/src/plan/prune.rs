//! Stage 3: the pruned model — the full model with each unit's fate applied.

use sagnac_runtime::model::GyroModel;
use sagnac_runtime::model::bi_correlation_times;
use sagnac_runtime::poly::{horner, trimmed};

use super::decide::*;
use super::terms::*;
use super::types::*;

pub(super) fn pruned_model(
    full: &GyroModel,
    terms: &[Term],
    acc: &Accepted,
    dt: f64,
    th: Option<&ThermalScene>,
) -> GyroModel {
    let mut p = full.clone();
    let nz = &mut p.noise;
    for t in terms.iter() {
        if let (Fate::Kept, Slot::Gm(i)) = (t.fate, t.slot) {
            nz.gauss_markov[i].update_every = t.every;
        }
    }
    for t in terms.iter().filter(|t| t.fate != Fate::Kept) {
        match t.slot {
            Slot::Quantization => nz.quantization_rad = 0.0,
            Slot::Arw => {}
            Slot::Rrw => nz.rrw_rad_per_s_sqrt_s = 0.0,
            Slot::Ramp => nz.rate_ramp_rad_s2 = 0.0,
            Slot::Gm(i) => nz.gauss_markov[i].sigma_rad_s = 0.0,
            Slot::BiasT | Slot::BiasTdot | Slot::SfT | Slot::SfTdot => {}
        }
    }
    if acc.white > 0.0 {
        // Per-sample variance s² of white samples is ARW N² / dt.
        nz.arw_rad_per_sqrt_s = (nz.arw_rad_per_sqrt_s.powi(2) + acc.white * dt).sqrt();
    }
    if acc.turn_on > 0.0 {
        p.turn_on.bias_rad_s = (p.turn_on.bias_rad_s.powi(2) + acc.turn_on).sqrt();
    }
    if let Some(thm) = &mut p.thermal {
        let dt0 = th.and_then(|t| t.constant_k).map(|k| k - thm.t_ref_k);
        for t in terms
            .iter()
            .filter(|t| t.stat.is_none() && t.fate != Fate::Kept)
        {
            let fold = |c: &mut [f64], x: f64| {
                let v = horner(trimmed(c), x);
                c.iter_mut().for_each(|ci| *ci = 0.0);
                c[0] = v;
            };
            let drop = |c: &mut [f64]| c.iter_mut().for_each(|ci| *ci = 0.0);
            match (t.fate, t.slot, dt0) {
                (Fate::FoldedConstant, Slot::BiasT, Some(x)) => fold(&mut thm.bias_t, x),
                (Fate::FoldedConstant, Slot::SfT, Some(x)) => fold(&mut thm.sf_t, x),
                // Ṫ ≡ 0 at constant temperature.
                (Fate::FoldedConstant, Slot::BiasTdot, _) => fold(&mut thm.bias_tdot, 0.0),
                (Fate::FoldedConstant, Slot::SfTdot, _) => fold(&mut thm.sf_tdot, 0.0),
                (_, Slot::BiasT, _) => drop(&mut thm.bias_t),
                (_, Slot::SfT, _) => drop(&mut thm.sf_t),
                (_, Slot::BiasTdot, _) => drop(&mut thm.bias_tdot),
                (_, Slot::SfTdot, _) => drop(&mut thm.sf_tdot),
                _ => {}
            }
        }
    }
    p
}

/// Normal draws per sample of a model (Q, N: one; K: two; each GM with σ > 0: one, or 1/k
/// when it is updated every k samples).
pub fn draws(m: &GyroModel) -> f64 {
    let nz = &m.noise;
    let bi = if nz.bias_instability_rad_s > 0.0 {
        let g = nz.bias_instability_generator;
        bi_correlation_times(g.tau_lo_s, g.tau_hi_s, g.sections_per_decade).map_or(0, |v| v.len())
    } else {
        0
    };
    let whole = usize::from(nz.quantization_rad > 0.0)
        + usize::from(nz.arw_rad_per_sqrt_s > 0.0)
        + 2 * usize::from(nz.rrw_rad_per_s_sqrt_s > 0.0)
        + bi;
    let gm: f64 = nz
        .gauss_markov
        .iter()
        .filter(|g| g.sigma_rad_s > 0.0)
        .map(|g| 1.0 / f64::from(g.update_every.max(1)))
        .sum();
    whole as f64 + gm
}
