//! The scene planner: model only what a scene needs.
//!
//! For a (model, scene, budget) the planner builds two runtime models:
//!
//! * **full**: the spec's model made explicit for the scene. Bias instability becomes explicit
//!   GM sections appended to the model's Gauss–Markov list, placed (rule §1.3c) over the union
//!   of the spec's window and the scene's window `[dt, duration]`, so every τ the scene can
//!   show is covered.
//! * **pruned**: the same list with each unit's fate applied — kept, dropped (σ = 0), folded to
//!   white noise merged into ARW, folded into the turn-on bias, or (thermal polynomials at
//!   constant temperature) folded to their constant value.
//!
//! Both are plain [`GyroModel`]s, so the generic model and the code generator honour the plan
//! without knowing about it. GM stream ids are list positions (`TermId::GaussMarkov(i)`, also
//! for σ = 0 entries), so kept units draw the very same numbers in both models and a full and a
//! pruned run of one seed can be compared sample by sample.
//!
//! Budget semantics (see [`Budget`]): the ADEV budget bounds the *expected* relative change of
//! the Allan deviation of the rate noise, `|σ_P(τ)/σ_F(τ) − 1|`, at every τ = m·dt up to
//! `floor((N−1)/2)·dt`. The bias budget is a 3σ bound on the error of the scene-mean rate
//! error (the "bias over the scene") that the pruned model makes: a dropped unit misses its
//! whole scene mean, a unit folded into the turn-on bias misses the drift of its scene mean
//! away from its start value, a white fold misses nothing but the tiny change of the mean's
//! variance. Dropped thermal terms count with their deterministic scene mean.

// `!(x > 0.0)` is deliberate: unlike `x <= 0.0` it also catches NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod decide;
mod prune;
mod report;
mod terms;
pub mod theory;
mod types;

use sagnac_runtime::model::{GyroModel, Scene};

pub use theory::Stat;
pub use types::*;

use decide::{Accepted, Ctx, decide, multirate};
pub use prune::draws;
use prune::pruned_model;
use terms::{ThermalScene, full_model, noise_terms, tau_grid, thermal_terms};

/// Samples of a scene as the runtime's scene driver counts them.
pub fn scene_samples(scene: &Scene) -> Result<u64, String> {
    let fs = scene.sample_rate_hz;
    let n = (scene.duration_s * fs).round();
    if !(fs > 0.0 && fs.is_finite() && n >= 4.0 && n < 2f64.powi(53)) {
        return Err(format!(
            "scene `{}`: {} Hz over {} s cannot be planned (needs at least 4 samples)",
            scene.name, fs, scene.duration_s
        ));
    }
    Ok(n as u64)
}

/// Plan `scene` for `model` within `budget`.
pub fn plan(model: &GyroModel, scene: &Scene, spec: BudgetSpec) -> Result<Plan, String> {
    let n = scene_samples(scene)?;
    let ok = |x: Option<f64>| x.is_none_or(|x| x >= 0.0 && x.is_finite());
    if !(ok(spec.adev_rel) && ok(spec.bias_rad_s)) {
        return Err("the budget must be finite and non-negative".into());
    }
    let dt = 1.0 / scene.sample_rate_hz;
    let duration = n as f64 * dt;
    let m_max = ((n - 1) / 2).max(1);
    let taus_m = tau_grid(m_max);
    let mid = ((m_max as f64).sqrt().round() as u64).clamp(1, m_max);
    let mut char_m = vec![1, mid, m_max];
    char_m.dedup();

    let (full, bi) = full_model(model, dt, duration)?;
    let mut terms = noise_terms(&full, bi.as_ref(), dt, &char_m, n);
    let bias_spread = terms
        .iter()
        .filter_map(|t| t.stat)
        .map(|s| s.mean_var(n, dt))
        .sum::<f64>()
        .sqrt();
    let budget = spec.resolve(bias_spread);
    let full_avar: Vec<f64> = taus_m
        .iter()
        .map(|&m| {
            terms
                .iter()
                .filter_map(|t| t.stat)
                .map(|s| s.avar(m, dt))
                .sum()
        })
        .collect();

    let thermal = match &model.thermal {
        Some(th) => Some(ThermalScene::new(th, scene, dt, n)?),
        None => None,
    };
    if let (Some(th), Some(ts)) = (&model.thermal, &thermal) {
        terms.extend(thermal_terms(th, ts));
    }

    let ctx = Ctx {
        dt,
        n,
        taus_m: &taus_m,
        full_avar: &full_avar,
        arw: model.noise.arw_rad_per_sqrt_s,
        budget,
    };
    multirate(&ctx, &mut terms, duration, thermal.as_ref());
    decide(&ctx, &mut terms, duration, thermal.as_ref());
    let acc = Accepted::from_terms(&ctx, &terms, thermal.as_ref());
    let (curve_err, diff_ratio) = ctx.curve(&acc);
    let pruned = pruned_model(&full, &terms, &acc, dt, thermal.as_ref());
    let bias_rms = acc.model_bias_var.sqrt();
    let (seed_bias_rms, rate_rms) = (ctx.bias_var(&acc).sqrt(), ctx.rate_var(&acc).sqrt());
    Ok(Plan {
        gyro: model.name.clone(),
        scene: scene.name.clone(),
        dt,
        samples: n,
        budget,
        draws: (draws(&full), draws(&pruned)),
        full,
        pruned,
        bi,
        char_m,
        full_avar,
        curve_err,
        diff_ratio,
        bias_rms,
        seed_bias_rms,
        bias_det: acc.det_bias,
        rate_rms,
        bias_spread,
        taus_m,
        terms,
    })
}

#[cfg(test)]
mod tests;

/// Plan the spec's scene `name` with the scene's own budget (defaults where absent);
/// `None` if there is no such scene.
pub fn plan_scene(ir: &crate::Ir, name: &str) -> Option<Result<Plan, String>> {
    let s = ir.scenes.iter().find(|s| s.name == name)?;
    Some(plan(
        &ir.model(),
        &crate::ir::lower::lower_scene(s),
        scene_budget(ir, name)?,
    ))
}

/// The budget the spec's scene `name` asks for (defaults where absent); `None` if there is
/// no such scene.
pub fn scene_budget(ir: &crate::Ir, name: &str) -> Option<BudgetSpec> {
    let s = ir.scenes.iter().find(|s| s.name == name)?;
    let b = s.budget.as_ref();
    Some(BudgetSpec::new(
        b.and_then(|b| b.adev.as_ref()).map(|q| q.si),
        b.and_then(|b| b.bias.as_ref()).map(|q| q.si),
    ))
}
