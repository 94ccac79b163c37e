//! The planner's vocabulary: budgets, slots, fates, terms and the plan itself.

use sagnac_runtime::model::GyroModel;

use super::theory::Stat;

/// Default ADEV budget: 1 % — below what an Allan plot with realistic confidence intervals
/// can show, so a pruned simulation is indistinguishable in the Allan domain.
pub const DEFAULT_ADEV: f64 = 0.01;
/// Default bias budget, relative: 1 % of the full noise model's own bias spread over the scene
/// (1σ of the scene-mean rate noise), the same standard as the ADEV default.
pub const DEFAULT_BIAS_REL: f64 = 0.01;

/// Above this `dt/Tc` a GM unit is a candidate for white noise (φ ≤ e^-1: nearly uncorrelated
/// from sample to sample; the exact AVAR decides whether the fold fits the budget).
pub(super) const FAST_X: f64 = 1.0;
/// Below this `duration/Tc` a GM unit is a candidate for the turn-on bias.
pub(super) const SLOW_U: f64 = 1.0;
/// Share of the ADEV and bias budgets the multi-rate stage may use (the rest is the prunings').
pub(super) const MULTIRATE_SHARE: f64 = 0.5;
/// Longest multi-rate update period, samples (a power of two).
pub(super) const MAX_EVERY: u32 = 1 << 24;
/// Steps of the temperature trajectory the planner evaluates the thermal terms on.
pub(super) const THERMAL_STEPS: u64 = 100_000;

/// An accuracy budget, SI, as resolved for one plan. Both bounds always apply.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Allowed relative change of the Allan deviation over [dt, duration] (0.01 = 1 %).
    pub adev_rel: f64,
    /// Allowed bias error over the scene (3σ), rad/s.
    pub bias_rad_s: f64,
    /// Which of the two were defaults (for the report).
    pub default_adev: bool,
    /// The bias budget was the default.
    pub default_bias: bool,
}

/// The user's budget: absent values take [`DEFAULT_ADEV`] and [`DEFAULT_BIAS_REL`] of the
/// model's own bias spread over the scene.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct BudgetSpec {
    /// ADEV budget, relative; `None`: [`DEFAULT_ADEV`].
    pub adev_rel: Option<f64>,
    /// Bias budget (3σ), rad/s; `None`: [`DEFAULT_BIAS_REL`] of the spread.
    pub bias_rad_s: Option<f64>,
}

impl BudgetSpec {
    /// A budget from optional ADEV (relative) and bias (rad/s) bounds.
    pub fn new(adev_rel: Option<f64>, bias_rad_s: Option<f64>) -> Self {
        BudgetSpec {
            adev_rel,
            bias_rad_s,
        }
    }

    pub(super) fn resolve(self, spread_rad_s: f64) -> Budget {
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
    /// Quantization noise.
    Quantization,
    /// Angle random walk.
    Arw,
    /// Rate random walk.
    Rrw,
    /// Rate ramp.
    Ramp,
    /// Index in the full model's Gauss–Markov list (its stream id).
    Gm(usize),
    /// Thermal bias polynomial in dT.
    BiasT,
    /// Thermal bias polynomial in Ṫ.
    BiasTdot,
    /// Thermal scale-factor polynomial in dT.
    SfT,
    /// Thermal scale-factor polynomial in Ṫ.
    SfTdot,
}

/// What the plan does with a term.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fate {
    /// Simulated as in the full model.
    Kept,
    /// Left out (σ or coefficients 0).
    Dropped,
    /// Replaced by white noise merged into ARW.
    FoldedWhite,
    /// Replaced by its start value, merged into the turn-on bias.
    FoldedTurnOn,
    /// A thermal polynomial replaced by its value at the scene's constant temperature.
    FoldedConstant,
}

impl Fate {
    /// A short label for reports.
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
    /// The term as the report names it.
    pub name: String,
    /// Where it lives in the model.
    pub slot: Slot,
    /// Statistics of a noise unit; `None` for a thermal term.
    pub stat: Option<Stat>,
    /// What the plan does with it.
    pub fate: Fate,
    /// Update period in samples of a kept Gauss–Markov unit (multi-rate: the exact k-step
    /// transition every `every` samples, held in between); 1 for every other term.
    pub every: u32,
    /// Why, in one line.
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
    /// Bias instability B, rad/s.
    pub b_rad_s: f64,
    /// The spec's τ window, s.
    pub spec_window_s: (f64, f64),
    /// The scene's τ window `[dt, duration]`, s.
    pub scene_window_s: (f64, f64),
    /// The window the sections cover (the union), s.
    pub window_s: (f64, f64),
    /// Sections per decade.
    pub per_decade: f64,
    /// Slots of the sections in the full model's GM list.
    pub slots: std::ops::Range<usize>,
}

/// The planner's result.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// The gyro's name.
    pub gyro: String,
    /// The scene's name.
    pub scene: String,
    /// Sample period, s.
    pub dt: f64,
    /// Samples in the scene.
    pub samples: u64,
    /// The budget, resolved.
    pub budget: Budget,
    /// The spec's model made explicit for the scene.
    pub full: GyroModel,
    /// The model the plan simulates.
    pub pruned: GyroModel,
    /// Every term of the full model with its fate.
    pub terms: Vec<Term>,
    /// Where the bias-instability sections went, if the model has them.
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
    /// Normal draws per sample (on average: a multi-rate unit counts 1/k): full, pruned.
    pub draws: (f64, f64),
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

pub(super) fn max_at(v: &[f64], m: &[u64], dt: f64) -> (f64, f64) {
    v.iter().zip(m).fold(
        (0.0, m.first().map_or(dt, |&m| m as f64 * dt)),
        |acc, (&e, &m)| {
            if e > acc.0 { (e, m as f64 * dt) } else { acc }
        },
    )
}
