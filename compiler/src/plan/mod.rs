//! The scene planner (issue 5): model only what a scene needs.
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

mod report;
pub mod theory;

use sagnac_runtime::lag::Lag;
use sagnac_runtime::model::{GaussMarkov, GyroModel, RateProfile, Scene, Thermal};
use sagnac_runtime::noise::{bi_correlation_times, bi_section_sigma};
use sagnac_runtime::poly::{horner, trimmed};
use sagnac_runtime::profile::Ambient;

pub use theory::Stat;

/// rad/s per deg/h.
pub const RAD_S_PER_DEG_H: f64 = std::f64::consts::PI / 180.0 / 3600.0;
/// Default ADEV budget: 1 % — below what an Allan plot with realistic confidence intervals
/// can show, so a pruned simulation is indistinguishable in the Allan domain.
pub const DEFAULT_ADEV: f64 = 0.01;
/// Default bias budget: 0.01 deg/h, an order below a navigation-grade gyro's bias stability.
/// Default bias budget, relative: 1 % of the full noise model's own bias spread over the scene
/// (1σ of the scene-mean rate noise), the same standard as the ADEV default.
pub const DEFAULT_BIAS_REL: f64 = 0.01;

/// Above this `dt/Tc` a GM unit is a candidate for white noise (φ ≤ e^-1: nearly uncorrelated
/// from sample to sample; the exact AVAR decides whether the fold fits the budget).
const FAST_X: f64 = 1.0;
/// Below this `duration/Tc` a GM unit is a candidate for the turn-on bias.
const SLOW_U: f64 = 1.0;
/// Steps of the temperature trajectory the planner evaluates the thermal terms on.
const THERMAL_STEPS: u64 = 100_000;

/// An accuracy budget, SI, as resolved for one plan. Both bounds always apply.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Allowed relative change of the Allan deviation over [dt, duration] (0.01 = 1 %).
    pub adev_rel: f64,
    /// Allowed bias error over the scene (3σ), rad/s.
    pub bias_rad_s: f64,
    /// Which of the two were defaults (for the report).
    pub default_adev: bool,
    pub default_bias: bool,
}

/// The user's budget: absent values take [`DEFAULT_ADEV`] and [`DEFAULT_BIAS_REL`] of the
/// model's own bias spread over the scene.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BudgetSpec {
    pub adev_rel: Option<f64>,
    pub bias_rad_s: Option<f64>,
}

impl BudgetSpec {
    pub fn new(adev_rel: Option<f64>, bias_rad_s: Option<f64>) -> Self {
        BudgetSpec {
            adev_rel,
            bias_rad_s,
        }
    }

    fn resolve(self, spread_rad_s: f64) -> Budget {
        Budget {
            adev_rel: self.adev_rel.unwrap_or(DEFAULT_ADEV),
            bias_rad_s: self.bias_rad_s.unwrap_or(DEFAULT_BIAS_REL * spread_rad_s),
            default_adev: self.adev_rel.is_none(),
            default_bias: self.bias_rad_s.is_none(),
        }
    }
}

/// Where a term lives in the model.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Slot {
    Quantization,
    Arw,
    Rrw,
    Ramp,
    /// Index in the full model's Gauss–Markov list (its stream id).
    Gm(usize),
    BiasT,
    BiasTdot,
    SfT,
    SfTdot,
}

/// What the plan does with a term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fate {
    Kept,
    Dropped,
    /// Replaced by white noise merged into ARW.
    FoldedWhite,
    /// Replaced by its start value, merged into the turn-on bias.
    FoldedTurnOn,
    /// A thermal polynomial replaced by its value at the scene's constant temperature.
    FoldedConstant,
}

impl Fate {
    pub fn label(self) -> &'static str {
        match self {
            Fate::Kept => "kept",
            Fate::Dropped => "dropped",
            Fate::FoldedWhite => "folded→ARW",
            Fate::FoldedTurnOn => "folded→turn-on",
            Fate::FoldedConstant => "folded→const",
        }
    }
}

/// One term of the full model and its fate.
#[derive(Debug, Clone, PartialEq)]
pub struct Term {
    pub name: String,
    pub slot: Slot,
    /// Statistics of a noise unit; `None` for a thermal term.
    pub stat: Option<Stat>,
    pub fate: Fate,
    pub why: String,
    /// The term's own ADEV at the plan's characteristic τs (rad/s); empty for thermal terms.
    pub adev: Vec<f64>,
    /// Noise: 1σ of the term's scene mean (its bias spread over the scene, rad/s). Thermal:
    /// its largest absolute contribution to the rate error over the scene (rad/s).
    pub bias: f64,
}

/// Bias-instability placement: the spec's window, the scene's, and the sections used.
#[derive(Debug, Clone, PartialEq)]
pub struct BiPlacement {
    pub b_rad_s: f64,
    pub spec_window_s: (f64, f64),
    pub scene_window_s: (f64, f64),
    pub window_s: (f64, f64),
    pub per_decade: f64,
    /// Slots of the sections in the full model's GM list.
    pub slots: std::ops::Range<usize>,
}

/// The planner's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    pub gyro: String,
    pub scene: String,
    pub dt: f64,
    pub samples: u64,
    pub budget: Budget,
    pub full: GyroModel,
    pub pruned: GyroModel,
    pub terms: Vec<Term>,
    pub bi: Option<BiPlacement>,
    /// Cluster sizes of the prediction grid (8 per decade up to `floor((N−1)/2)`).
    pub taus_m: Vec<u64>,
    /// Characteristic cluster sizes for the report: 1, the geometric middle, the largest.
    pub char_m: Vec<u64>,
    /// Noise AVAR of the full model on `taus_m`, (rad/s)².
    pub full_avar: Vec<f64>,
    /// Predicted `|σ_P/σ_F − 1|` on `taus_m` (expected values; the budgeted quantity).
    pub curve_err: Vec<f64>,
    /// Predicted `ADEV(full − pruned)/ADEV(full)` on `taus_m` for one seed.
    pub diff_ratio: Vec<f64>,
    /// Predicted 1σ bias error over the scene of the pruned model (random part, rad/s). The
    /// budgeted quantity (with `bias_det`, at 3σ).
    pub bias_rms: f64,
    /// Predicted 1σ of the same-seed scene-mean difference, rad/s, once the per-run
    /// constants the folds re-draw are taken out: `bias_rms` plus the realization change of
    /// white folds (merged into one ARW stream, the samples differ, the statistics do not).
    pub seed_bias_rms: f64,
    /// Deterministic bias error over the scene (scene means of dropped thermal terms), rad/s.
    pub bias_det: f64,
    /// 1σ bias spread over the scene of the full noise model, rad/s (sets the default budget).
    pub bias_spread: f64,
    /// Predicted rms of the same-seed rate difference about its mean, rad/s.
    pub rate_rms: f64,
    /// Normal draws per sample: full, pruned.
    pub draws: (usize, usize),
}

impl Plan {
    /// Largest predicted curve error and the τ (s) where it occurs.
    pub fn max_curve_err(&self) -> (f64, f64) {
        max_at(&self.curve_err, &self.taus_m, self.dt)
    }
    /// Largest predicted same-seed difference ratio and its τ (s).
    pub fn max_diff_ratio(&self) -> (f64, f64) {
        max_at(&self.diff_ratio, &self.taus_m, self.dt)
    }
    /// Predicted 3σ in-run bias difference (rad/s), the budgeted quantity.
    pub fn bias_3sigma(&self) -> f64 {
        3.0 * self.bias_rms + self.bias_det
    }
    /// The terms with a given fate.
    pub fn with_fate(&self, fate: Fate) -> impl Iterator<Item = &Term> {
        self.terms.iter().filter(move |t| t.fate == fate)
    }
}

fn max_at(v: &[f64], m: &[u64], dt: f64) -> (f64, f64) {
    v.iter().zip(m).fold(
        (0.0, m.first().map_or(dt, |&m| m as f64 * dt)),
        |acc, (&e, &m)| {
            if e > acc.0 { (e, m as f64 * dt) } else { acc }
        },
    )
}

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

/// 8 cluster sizes per decade, `1 ..= m_max`, deduplicated, always ending at `m_max`.
fn tau_grid(m_max: u64) -> Vec<u64> {
    let mut out = Vec::new();
    let mut i = 0i32;
    loop {
        let m = 10f64.powf(i as f64 / 8.0).round() as u64;
        if m >= m_max {
            break;
        }
        if out.last() != Some(&m) {
            out.push(m);
        }
        i += 1;
    }
    out.push(m_max);
    out
}

/// The spec's model with bias instability as explicit GM sections over the union window.
fn full_model(
    model: &GyroModel,
    dt: f64,
    duration: f64,
) -> Result<(GyroModel, Option<BiPlacement>), String> {
    let mut full = model.clone();
    let b = model.noise.bias_instability_rad_s;
    if !(b > 0.0) {
        return Ok((full, None));
    }
    let g = model.noise.bias_instability_generator;
    let window = (g.tau_lo_s.min(dt), g.tau_hi_s.max(duration));
    let tcs = bi_correlation_times(window.0, window.1, g.sections_per_decade)
        .map_err(|e| e.to_string())?;
    let sigma = bi_section_sigma(b, g.sections_per_decade);
    let first = full.noise.gauss_markov.len();
    full.noise
        .gauss_markov
        .extend(tcs.iter().map(|&tc| GaussMarkov {
            sigma_rad_s: sigma,
            tau_s: tc,
        }));
    full.noise.bias_instability_rad_s = 0.0;
    Ok((
        full,
        Some(BiPlacement {
            b_rad_s: b,
            spec_window_s: (g.tau_lo_s, g.tau_hi_s),
            scene_window_s: (dt, duration),
            window_s: window,
            per_decade: g.sections_per_decade,
            slots: first..first + tcs.len(),
        }),
    ))
}

fn noise_terms(
    full: &GyroModel,
    bi: Option<&BiPlacement>,
    dt: f64,
    char_m: &[u64],
    n: u64,
) -> Vec<Term> {
    let nz = &full.noise;
    let mut out = Vec::new();
    let mut push = |name: String, slot: Slot, stat: Stat| {
        out.push(Term {
            name,
            slot,
            stat: Some(stat),
            fate: Fate::Kept,
            why: String::new(),
            adev: char_m.iter().map(|&m| stat.avar(m, dt).sqrt()).collect(),
            bias: stat.mean_var(n, dt).sqrt(),
        })
    };
    if nz.quantization_rad > 0.0 {
        push(
            "quantization Q".into(),
            Slot::Quantization,
            Stat::Quantization(nz.quantization_rad),
        );
    }
    if nz.arw_rad_per_sqrt_s > 0.0 {
        let s2 = nz.arw_rad_per_sqrt_s.powi(2) / dt;
        push("angle random walk N".into(), Slot::Arw, Stat::White(s2));
    }
    if nz.rrw_rad_per_s_sqrt_s > 0.0 {
        push(
            "rate random walk K".into(),
            Slot::Rrw,
            Stat::Rrw(nz.rrw_rad_per_s_sqrt_s),
        );
    }
    if nz.rate_ramp_rad_s2 != 0.0 {
        push(
            "rate ramp R".into(),
            Slot::Ramp,
            Stat::Ramp(nz.rate_ramp_rad_s2),
        );
    }
    for (i, g) in nz.gauss_markov.iter().enumerate() {
        if !(g.sigma_rad_s > 0.0) {
            continue;
        }
        let name = match bi {
            Some(p) if p.slots.contains(&i) => {
                format!(
                    "BI section {} (Tc {})",
                    i - p.slots.start,
                    report::secs(g.tau_s)
                )
            }
            _ => format!("Gauss-Markov [{i}] (Tc {})", report::secs(g.tau_s)),
        };
        push(
            name,
            Slot::Gm(i),
            Stat::Gm {
                sigma: g.sigma_rad_s,
                tc: g.tau_s,
            },
        );
    }
    out
}

/// The gyro temperature over the scene (coarse lag run) and the rate's bound.
struct ThermalScene {
    /// Ambient constant over the whole scene: T ≡ T_e, Ṫ ≡ 0 exactly.
    constant_k: Option<f64>,
    /// (dT, Ṫ) at each coarse step.
    traj: Vec<(f64, f64)>,
    omega_max: f64,
    /// The model's thermal polynomials (trimmed), by slot.
    polys: Vec<(Slot, Vec<f64>)>,
}

impl ThermalScene {
    fn new(th: &Thermal, scene: &Scene, dt: f64, n: u64) -> Result<Self, String> {
        let amb = &scene.ambient;
        if amb.t_s.is_empty() || amb.t_s.len() != amb.temp_k.len() {
            return Err("ambient profile needs matching, non-empty lists".into());
        }
        let constant_k = amb
            .temp_k
            .iter()
            .all(|&t| t == amb.temp_k[0])
            .then_some(amb.temp_k[0]);
        let steps = n.min(THERMAL_STEPS);
        let h = n as f64 * dt / steps as f64;
        let mut lag = Lag::new(th.tau_warmup_s, h).map_err(|e| e.to_string())?;
        let mut ambient = Ambient::new(amb);
        let traj = (0..steps)
            .map(|k| {
                let (t, tdot) = lag.step(ambient.at(k as f64 * h));
                (t - th.t_ref_k, tdot)
            })
            .collect();
        Ok(ThermalScene {
            constant_k,
            traj,
            omega_max: omega_max(&scene.rate),
            polys: [
                (Slot::BiasT, &th.bias_t[..]),
                (Slot::BiasTdot, &th.bias_tdot[..]),
                (Slot::SfT, &th.sf_t[..]),
                (Slot::SfTdot, &th.sf_tdot[..]),
            ]
            .into_iter()
            .map(|(s, c)| (s, trimmed(c).to_vec()))
            .collect(),
        })
    }

    /// (max |c|, scene mean of c) for a contribution c(dT, Ṫ).
    fn effect(&self, c: impl Fn(f64, f64) -> f64) -> (f64, f64) {
        let (mut max, mut sum) = (0.0f64, 0.0);
        for &(d, r) in &self.traj {
            let v = c(d, r);
            max = max.max(v.abs());
            sum += v;
        }
        (max, sum / self.traj.len() as f64)
    }
}

fn omega_max(r: &RateProfile) -> f64 {
    let amax = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    match r {
        RateProfile::Static => 0.0,
        RateProfile::Constant(w) => w.abs(),
        RateProfile::Steps { rates_rad_s, .. } => amax(rates_rad_s),
        RateProfile::Sinusoid {
            offset_rad_s,
            components,
        } => {
            offset_rad_s.abs()
                + components
                    .iter()
                    .map(|c| c.amplitude_rad_s.abs())
                    .sum::<f64>()
        }
        RateProfile::Table { rate_rad_s, .. } => amax(rate_rad_s),
    }
}

fn thermal_terms(th: &Thermal, ts: &ThermalScene) -> Vec<Term> {
    let w = ts.omega_max;
    let polys: [(&str, Slot, &[f64], bool); 4] = [
        ("thermal bias b_T(dT)", Slot::BiasT, &th.bias_t, true),
        (
            "thermal bias b_Tdot(Tdot)",
            Slot::BiasTdot,
            &th.bias_tdot,
            true,
        ),
        ("thermal SF dS_T(dT)", Slot::SfT, &th.sf_t, false),
        ("thermal SF dS_Tdot(Tdot)", Slot::SfTdot, &th.sf_tdot, false),
    ];
    let mut out = Vec::new();
    for (name, slot, c, is_bias) in polys {
        let c = trimmed(c);
        if c.is_empty() {
            continue;
        }
        let on_t = matches!(slot, Slot::BiasT | Slot::SfT);
        let scale = if is_bias { 1.0 } else { w };
        let (max, _) = ts.effect(|d, r| scale * horner(c, if on_t { d } else { r }));
        out.push(Term {
            name: name.into(),
            slot,
            stat: None,
            fate: Fate::Kept,
            why: String::new(),
            adev: Vec::new(),
            bias: max,
        });
    }
    out
}

/// Fixed inputs of the decision.
struct Ctx<'a> {
    dt: f64,
    n: u64,
    taus_m: &'a [u64],
    full_avar: &'a [f64],
    /// The model's ARW N, rad/√s (the white-fold target).
    arw: f64,
    budget: Budget,
}

/// The accepted prunings, summed.
#[derive(Debug, Clone, Default)]
struct Accepted {
    /// AVAR lost on the τ grid (may be negative for white folds at small m).
    loss: Vec<f64>,
    /// AVAR of the same-seed difference from the units themselves.
    diff: Vec<f64>,
    /// Per-sample white variance added to ARW.
    white: f64,
    /// In-run bias-change variance of the pruned units themselves (same seed).
    bias_var: f64,
    /// In-run bias-change variance the pruned model lacks (model error).
    model_bias_var: f64,
    /// Rate-difference variance (about the mean) of the pruned units themselves.
    rate_var: f64,
    /// Deterministic: Σ|bias change| and Σ max|c| of dropped thermal terms.
    det_bias: f64,
    det_max: f64,
    /// σ² moved into the turn-on bias.
    turn_on: f64,
}

impl Accepted {
    fn new(len: usize) -> Self {
        Accepted {
            loss: vec![0.0; len],
            diff: vec![0.0; len],
            ..Default::default()
        }
    }

    fn from_terms(ctx: &Ctx, terms: &[Term], th: Option<&ThermalScene>) -> Self {
        let mut a = Accepted::new(ctx.taus_m.len());
        for t in terms {
            if let Some(d) = Delta::of(ctx, t, t.fate, th) {
                a.add(&d);
            }
        }
        a
    }

    fn add(&mut self, d: &Delta) {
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

/// What pruning one term changes.
struct Delta {
    loss: Vec<f64>,
    diff: Vec<f64>,
    white: f64,
    bias_var: f64,
    model_bias_var: f64,
    rate_var: f64,
    det_bias: f64,
    det_max: f64,
    turn_on: f64,
}

impl Delta {
    /// The change for `term` under `fate`; `None` for kept terms.
    fn of(ctx: &Ctx, term: &Term, fate: Fate, th: Option<&ThermalScene>) -> Option<Delta> {
        if fate == Fate::Kept {
            return None;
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

/// (max |c|, scene mean) of a thermal term.
fn thermal_effect(term: &Term, ts: &ThermalScene) -> Option<(f64, f64)> {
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
    fn curve(&self, a: &Accepted) -> (Vec<f64>, Vec<f64>) {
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
    fn bias_var(&self, a: &Accepted) -> f64 {
        let g = self.arw / self.dt.sqrt();
        let mismatch = ((g * g + a.white).sqrt() - g).powi(2);
        a.bias_var + Stat::White(mismatch).mean_var(self.n, self.dt)
    }

    fn rate_var(&self, a: &Accepted) -> f64 {
        let g = self.arw / self.dt.sqrt();
        let mismatch = ((g * g + a.white).sqrt() - g).powi(2);
        a.rate_var + mismatch * (1.0 - 1.0 / self.n as f64)
    }

    fn fits(&self, a: &Accepted) -> bool {
        let (curve, _) = self.curve(a);
        let worst = curve.iter().fold(0.0f64, |x, &y| x.max(y));
        worst <= self.budget.adev_rel
            && 3.0 * a.model_bias_var.sqrt() + a.det_bias <= self.budget.bias_rad_s
    }
}

/// The candidate fate of a term (what pruning it would mean), or `None` if it must stay.
fn candidate(t: &Term, dt: f64, duration: f64, th: Option<&ThermalScene>) -> Option<Fate> {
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
fn decide(ctx: &Ctx, terms: &mut [Term], duration: f64, th: Option<&ThermalScene>) {
    let mut acc = Accepted::new(ctx.taus_m.len());
    let mut order: Vec<(f64, usize, Fate)> = Vec::new();
    for (i, t) in terms.iter().enumerate() {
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
        t.why = report::why(
            t,
            ctx.dt,
            duration,
            ctx.taus_m,
            ctx.full_avar,
            th.and_then(|x| x.constant_k),
        );
    }
}

fn pruned_model(
    full: &GyroModel,
    terms: &[Term],
    acc: &Accepted,
    dt: f64,
    th: Option<&ThermalScene>,
) -> GyroModel {
    let mut p = full.clone();
    let nz = &mut p.noise;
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

/// Normal draws per sample of a model (Q, N: one; K: two; each GM with σ > 0: one).
pub fn draws(m: &GyroModel) -> usize {
    let nz = &m.noise;
    let bi = if nz.bias_instability_rad_s > 0.0 {
        let g = nz.bias_instability_generator;
        bi_correlation_times(g.tau_lo_s, g.tau_hi_s, g.sections_per_decade).map_or(0, |v| v.len())
    } else {
        0
    };
    usize::from(nz.quantization_rad > 0.0)
        + usize::from(nz.arw_rad_per_sqrt_s > 0.0)
        + 2 * usize::from(nz.rrw_rad_per_s_sqrt_s > 0.0)
        + nz.gauss_markov
            .iter()
            .filter(|g| g.sigma_rad_s > 0.0)
            .count()
        + bi
}

#[cfg(test)]
mod tests;

/// Plan the spec's scene `name` with the scene's own budget (defaults where absent);
/// `None` if there is no such scene.
pub fn plan_scene(ir: &crate::Ir, name: &str) -> Option<Result<Plan, String>> {
    let s = ir.scenes.iter().find(|s| s.name == name)?;
    let b = s.budget.as_ref();
    let budget = BudgetSpec::new(
        b.and_then(|b| b.adev.as_ref()).map(|q| q.si),
        b.and_then(|b| b.bias.as_ref()).map(|q| q.si),
    );
    Some(plan(&ir.model(), &crate::ir::lower_scene(s), budget))
}
