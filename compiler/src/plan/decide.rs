//! Stage 2: each unit's fate — the cheapest candidate that keeps the predicted Allan
//! deviation and bias within budget.

use sagnac_runtime::poly::horner;

use super::terms::*;
use super::theory::Stat;
use super::types::*;
use sagnac_runtime::theory;

/// Fixed inputs of the decision.
pub(super) struct Ctx<'a> {
    pub(super) dt: f64,
    pub(super) n: u64,
    pub(super) taus_m: &'a [u64],
    pub(super) full_avar: &'a [f64],
    /// The model's ARW N, rad/√s (the white-fold target).
    pub(super) arw: f64,
    pub(super) budget: Budget,
}

/// The accepted prunings, summed.
#[derive(Debug, Clone, Default)]
pub(super) struct Accepted {
    /// AVAR lost on the τ grid (may be negative for white folds at small m).
    pub(super) loss: Vec<f64>,
    /// AVAR of the same-seed difference from the units themselves.
    pub(super) diff: Vec<f64>,
    /// Per-sample white variance added to ARW.
    pub(super) white: f64,
    /// In-run bias-change variance of the pruned units themselves (same seed).
    pub(super) bias_var: f64,
    /// In-run bias-change variance the pruned model lacks (model error).
    pub(super) model_bias_var: f64,
    /// Rate-difference variance (about the mean) of the pruned units themselves.
    pub(super) rate_var: f64,
    /// Deterministic: Σ|bias change| and Σ max|c| of dropped thermal terms.
    pub(super) det_bias: f64,
    pub(super) det_max: f64,
    /// σ² moved into the turn-on bias.
    pub(super) turn_on: f64,
}

impl Accepted {
    pub(super) fn new(len: usize) -> Self {
        Accepted {
            loss: vec![0.0; len],
            diff: vec![0.0; len],
            ..Default::default()
        }
    }

    pub(super) fn from_terms(ctx: &Ctx, terms: &[Term], th: Option<&ThermalScene>) -> Self {
        let mut a = Accepted::new(ctx.taus_m.len());
        for t in terms {
            if let Some(d) = Delta::of(ctx, t, t.fate, th) {
                a.add(&d);
            }
        }
        a
    }

    pub(super) fn add(&mut self, d: &Delta) {
        for (l, x) in self.loss.iter_mut().zip(&d.loss) {
            *l += x;
        }
        for (l, x) in self.diff.iter_mut().zip(&d.diff) {
            *l += x;
        }
        self.white += d.white;
        self.bias_var += d.bias_var;
        self.model_bias_var += d.model_bias_var;
        self.rate_var += d.rate_var;
        self.det_bias += d.det_bias.abs();
        self.det_max += d.det_max;
        self.turn_on += d.turn_on;
    }
}

/// What pruning one term changes: the quantities [`Accepted`] sums, for one term
/// (`det_bias` signed here, summed as its magnitude).
pub(super) type Delta = Accepted;

impl Delta {
    /// The change for `term` under `fate`; `None` for kept terms.
    pub(super) fn of(
        ctx: &Ctx,
        term: &Term,
        fate: Fate,
        th: Option<&ThermalScene>,
    ) -> Option<Delta> {
        if fate == Fate::Kept {
            return held(ctx, term);
        }
        let len = ctx.taus_m.len();
        let mut d = Delta {
            loss: vec![0.0; len],
            diff: vec![0.0; len],
            white: 0.0,
            bias_var: 0.0,
            model_bias_var: 0.0,
            rate_var: 0.0,
            det_bias: 0.0,
            det_max: 0.0,
            turn_on: 0.0,
        };
        match term.stat {
            Some(s) => {
                let own: Vec<f64> = ctx.taus_m.iter().map(|&m| s.avar(m, ctx.dt)).collect();
                d.diff.clone_from(&own);
                d.loss = own;
                // Same seed, the unit's own realization is missing from the pruned run (its
                // start value too, for turn-on folds: the tests take the re-drawn constants out).
                d.bias_var = if fate == Fate::FoldedTurnOn {
                    s.drift_var(ctx.n, ctx.dt)
                } else {
                    s.mean_var(ctx.n, ctx.dt)
                };
                d.model_bias_var = d.bias_var;
                d.rate_var = s.var_about_mean(ctx.n, ctx.dt);
                if let (Fate::FoldedWhite, Stat::Gm { sigma, tc }) = (fate, s) {
                    // Long-τ AVAR of the AR(1) sequence is σ²(1+φ)/(1−φ)/m: match it.
                    let x = ctx.dt / tc;
                    let s2 = if x > sagnac_runtime::gm::PHI_CLAMP_X {
                        sigma * sigma
                    } else {
                        sigma * sigma * (1.0 + (-x).exp()) / -(-x).exp_m1()
                    };
                    d.white = s2;
                    // The replacement's own in-run bias change nearly equals the unit's.
                    d.model_bias_var = (d.bias_var - Stat::White(s2).mean_var(ctx.n, ctx.dt)).abs();
                    for (l, &m) in d.loss.iter_mut().zip(ctx.taus_m) {
                        *l -= s2 / m as f64;
                    }
                }
                if let (Fate::FoldedTurnOn, Stat::Gm { sigma, .. }) = (fate, s) {
                    d.turn_on = sigma * sigma;
                }
            }
            None => {
                if fate == Fate::Dropped {
                    let ts = th?;
                    let (max, change) = thermal_effect(term, ts)?;
                    d.det_bias = change;
                    d.det_max = max;
                }
            }
        }
        Some(d)
    }
}

/// The change a multi-rate GM unit makes (`every > 1`), `None` for any other kept term.
///
/// Model error: the held sequence's exact AVAR ([`theory::gm_held`]) against the AR(1)'s,
/// and the change of its scene-mean variance. Same seed: both start from the same `x_0` and
/// draw their innovations from the one stream at different paces, so the innovations are
/// taken as independent — the difference has about twice the unit's AVAR, drift and spread.
fn held(ctx: &Ctx, term: &Term) -> Option<Delta> {
    let (Some(s @ Stat::Gm { sigma, tc }), true) = (term.stat, term.every > 1) else {
        return None;
    };
    let k = u64::from(term.every);
    // The runtime's k-step pole: GmSection::new(σ, Tc, k·dt) takes x = (k·dt)/Tc.
    let u = (f64::from(term.every) * ctx.dt) / tc;
    let mut loss = Vec::with_capacity(ctx.taus_m.len());
    let mut diff = Vec::with_capacity(ctx.taus_m.len());
    for &m in ctx.taus_m {
        let (exact, h) = (s.avar(m, ctx.dt), theory::gm_held(sigma, u, k, m));
        loss.push(exact - h);
        diff.push(exact + h);
    }
    let mean_held = theory::gm_held_mean_var(sigma, u, k, ctx.n);
    Some(Delta {
        loss,
        diff,
        bias_var: 2.0 * s.drift_var(ctx.n, ctx.dt),
        model_bias_var: (s.mean_var(ctx.n, ctx.dt) - mean_held).abs(),
        rate_var: 2.0 * s.var_about_mean(ctx.n, ctx.dt),
        ..Accepted::new(0)
    })
}

/// Stage 1 (before the prunings): update slow GM units every k samples. Units that are not
/// white at this rate (`dt < Tc`) get power-of-two periods k ≤ min(Tc/dt, N/8, [`MAX_EVERY`]),
/// doubled in rounds while the predicted change of all of them stays within
/// [`MULTIRATE_SHARE`] of the budget.
pub(super) fn multirate(ctx: &Ctx, terms: &mut [Term], duration: f64, th: Option<&ThermalScene>) {
    let share = Ctx {
        budget: Budget {
            adev_rel: ctx.budget.adev_rel * MULTIRATE_SHARE,
            bias_rad_s: ctx.budget.bias_rad_s * MULTIRATE_SHARE,
            ..ctx.budget
        },
        ..*ctx
    };
    let mut slow: Vec<(f64, usize)> = terms
        .iter()
        .enumerate()
        .filter_map(|(i, t)| match t.stat {
            Some(Stat::Gm { tc, .. })
                if matches!(
                    candidate(t, ctx.dt, duration, th),
                    Some(Fate::Dropped | Fate::FoldedTurnOn)
                ) =>
            {
                Some((tc, i))
            }
            _ => None,
        })
        .collect();
    slow.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    // Each unit's largest period; units the turn-on fold can take within the share cost no
    // draws at all and are left to the prunings.
    let mut tops: Vec<(usize, u32)> = Vec::new();
    for (tc, i) in slow {
        if candidate(&terms[i], ctx.dt, duration, th) == Some(Fate::FoldedTurnOn)
            && let Some(d) = Delta::of(&share, &terms[i], Fate::FoldedTurnOn, th)
        {
            let mut trial = Accepted::from_terms(&share, terms, th);
            trial.add(&d);
            if share.fits(&trial) {
                continue;
            }
        }
        let top = (tc / ctx.dt)
            .min(ctx.n as f64 / 8.0)
            .min(f64::from(MAX_EVERY));
        if top >= 2.0 {
            tops.push((i, 1u32 << (top.log2().floor() as u32)));
        }
    }
    // Rounds of doubling, shortest Tc first: every round offers each unit one more halving
    // of its draws, so the share is spread over the units instead of spent on the first.
    let mut grew = true;
    while grew {
        grew = false;
        for &(i, top) in &tops {
            let k = terms[i].every;
            if k >= top {
                continue;
            }
            terms[i].every = k * 2;
            if share.fits(&Accepted::from_terms(&share, terms, th)) {
                grew = true;
            } else {
                terms[i].every = k;
            }
        }
    }
}

/// (max |c|, scene mean) of a thermal term.
pub(super) fn thermal_effect(term: &Term, ts: &ThermalScene) -> Option<(f64, f64)> {
    let c = &ts.polys.iter().find(|(s, _)| *s == term.slot)?.1;
    let on_t = matches!(term.slot, Slot::BiasT | Slot::SfT);
    let scale = if matches!(term.slot, Slot::BiasT | Slot::BiasTdot) {
        1.0
    } else {
        ts.omega_max
    };
    Some(ts.effect(|d, r| scale * horner(c, if on_t { d } else { r })))
}

impl Ctx<'_> {
    /// Predicted curve error and same-seed difference ratio on the τ grid.
    pub(super) fn curve(&self, a: &Accepted) -> (Vec<f64>, Vec<f64>) {
        let g = self.arw / self.dt.sqrt();
        let g2 = (g * g + a.white).sqrt();
        let mismatch = (g2 - g).powi(2);
        let mut curve = Vec::with_capacity(self.taus_m.len());
        let mut diff = Vec::with_capacity(self.taus_m.len());
        for (i, &m) in self.taus_m.iter().enumerate() {
            let af = self.full_avar[i];
            if !(af > 0.0) {
                curve.push(if a.det_max > 0.0 { f64::INFINITY } else { 0.0 });
                diff.push(0.0);
                continue;
            }
            let ap = (af - a.loss[i]).max(0.0);
            // A bounded deterministic signal |c| ≤ M has AVAR ≤ 2M²; by the triangle
            // inequality it moves the ADEV by at most √2·M.
            let det = std::f64::consts::SQRT_2 * a.det_max / af.sqrt();
            curve.push(((ap / af).sqrt() - 1.0).abs() + det);
            let ad = a.diff[i] + mismatch / m as f64;
            diff.push((ad / af).sqrt() + det);
        }
        (curve, diff)
    }

    /// Variance of the same-seed in-run bias difference (random part).
    pub(super) fn bias_var(&self, a: &Accepted) -> f64 {
        let g = self.arw / self.dt.sqrt();
        let mismatch = ((g * g + a.white).sqrt() - g).powi(2);
        a.bias_var + Stat::White(mismatch).mean_var(self.n, self.dt)
    }

    pub(super) fn rate_var(&self, a: &Accepted) -> f64 {
        let g = self.arw / self.dt.sqrt();
        let mismatch = ((g * g + a.white).sqrt() - g).powi(2);
        a.rate_var + mismatch * (1.0 - 1.0 / self.n as f64)
    }

    pub(super) fn fits(&self, a: &Accepted) -> bool {
        let (curve, _) = self.curve(a);
        let worst = curve.iter().fold(0.0f64, |x, &y| x.max(y));
        worst <= self.budget.adev_rel
            && 3.0 * a.model_bias_var.sqrt() + a.det_bias <= self.budget.bias_rad_s
    }
}

/// The candidate fate of a term (what pruning it would mean), or `None` if it must stay.
pub(super) fn candidate(
    t: &Term,
    dt: f64,
    duration: f64,
    th: Option<&ThermalScene>,
) -> Option<Fate> {
    match (t.slot, t.stat) {
        // ARW is the white-fold target and costs one draw: always kept.
        (Slot::Arw, _) => None,
        (_, Some(Stat::Gm { tc, .. })) => Some(if dt / tc >= FAST_X {
            Fate::FoldedWhite
        } else if duration / tc <= SLOW_U {
            Fate::FoldedTurnOn
        } else {
            Fate::Dropped
        }),
        (_, Some(_)) => Some(Fate::Dropped),
        (_, None) => Some(match th.and_then(|ts| ts.constant_k) {
            Some(_) => Fate::FoldedConstant,
            None => Fate::Dropped,
        }),
    }
}

/// Greedy: exact folds always; then the cheapest prunings first while the budget holds.
/// Multi-rate units (chosen before) stay: pruning them would save under one draw in k.
pub(super) fn decide(ctx: &Ctx, terms: &mut [Term], duration: f64, th: Option<&ThermalScene>) {
    let mut acc = Accepted::from_terms(ctx, terms, th);
    let mut order: Vec<(f64, usize, Fate)> = Vec::new();
    for (i, t) in terms.iter().enumerate() {
        if t.every > 1 {
            continue;
        }
        let Some(f) = candidate(t, ctx.dt, duration, th) else {
            continue;
        };
        if f == Fate::FoldedConstant {
            order.push((-1.0, i, f));
            continue;
        }
        let Some(d) = Delta::of(ctx, t, f, th) else {
            continue;
        };
        // Score: worst share of the full AVAR (|loss|) plus bias share of the budget.
        let avar_share = d
            .loss
            .iter()
            .zip(ctx.full_avar)
            .map(|(l, a)| if *a > 0.0 { l.abs() / a } else { f64::INFINITY })
            .fold(0.0f64, f64::max);
        let b = ctx.budget.bias_rad_s.max(f64::MIN_POSITIVE);
        let score = avar_share + (3.0 * d.model_bias_var.sqrt() + d.det_bias.abs()) / b;
        order.push((score, i, f));
    }
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    for (_, i, f) in order {
        let d = Delta::of(ctx, &terms[i], f, th);
        let mut trial = acc.clone();
        if let Some(d) = &d {
            trial.add(d);
        }
        if f == Fate::FoldedConstant || ctx.fits(&trial) {
            acc = trial;
            terms[i].fate = f;
        }
    }
    for t in terms.iter_mut() {
        t.why = super::report::why(
            t,
            ctx.dt,
            duration,
            ctx.taus_m,
            ctx.full_avar,
            th.and_then(|x| x.constant_k),
        );
        if t.every > 1 {
            t.why = format!(
                "multi-rate: exact {}-step update, held in between; {}",
                t.every, t.why
            );
        }
    }
}
