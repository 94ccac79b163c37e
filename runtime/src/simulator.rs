//! The generic model (the interpreter): the paper's Fig. 2 simulation for any [`GyroModel`].
//!
//! # Per-sample operation order (the bit-exact contract)
//!
//! Generated simulators must reproduce this order exactly. For sample `k` (`t = k as f64 · dt`),
//! given the true rate `ω` and the ambient temperature `T_e`:
//!
//! 1. Thermal (if present): `(T, Ṫ) = Lag::step(T_e)`; `dT = T − T_ref`. Without a thermal
//!    model `T = T_e`, `Ṫ = 0` and no thermal polynomial is evaluated.
//! 2. Noise `n`, each present term drawn from its own stream and left-folded in this order
//!    (absent terms skipped, never added as 0.0):
//!    `Q` ([`Quantization::step`]), `N` ([`Arw::step`]), `K` ([`Rrw::step`]),
//!    ramp `R·t`, bias instability ([`GmSum::step`] over its sections), extra GM terms
//!    ([`GmSum::step`]).
//! 3. Bias `b` (rad/s), left fold: `b_on`, `b_T(dT)`, `b_Ṫ(Ṫ)` ([`ThermalCoeffs::bias`]).
//! 4. Scale factor: `S = S0`, then `S *= 1 + s_on`, then [`ThermalCoeffs::scale`].
//! 5. `a = b + n` (or whichever is present); `u = S·ω + S0·a`, or `u = S·ω` if neither.
//!    Noise and bias enter in rate units ahead of the nominal scale factor S0 (they are
//!    rate-equivalent terms), the true rate through the temperature-dependent S.
//! 6. Output chain: bandwidth filter ([`Bandwidth::step`]), saturation clamp at
//!    `u_max = S0·range` ([`saturate`]; flagged, only if the model saturates), ADC rounding
//!    ([`adc`]).
//!
//! No fused multiply-add anywhere; the turn-on draws `b_on = σ_b·w`, `s_on = σ_s·w` are the
//! first normals of their streams, drawn at construction (absent when σ = 0).

use std::string::String;
use std::vec::Vec;

use crate::KernelError;
use crate::lag::Lag;
use crate::model::GyroModel;
use crate::noise::{Arw, GmSum, GmTerm, Quantization, Rrw, bias_instability};
use crate::output::{Bandwidth, adc, saturate};
use crate::stream::{Stream, TermId};
use crate::thermal::{ThermalCoeffs, add};

/// A model or parameter the simulator cannot run.
#[derive(Debug, Clone, PartialEq)]
pub enum SimError {
    Kernel(KernelError),
    Invalid(String),
}

impl std::fmt::Display for SimError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimError::Kernel(e) => write!(f, "{e}"),
            SimError::Invalid(s) => write!(f, "{s}"),
        }
    }
}

impl std::error::Error for SimError {}

impl From<KernelError> for SimError {
    fn from(e: KernelError) -> Self {
        SimError::Kernel(e)
    }
}

/// One simulated sample of the gyro.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Output {
    /// Output voltage after the output chain, V.
    pub u_v: f64,
    /// Gyro temperature T, K.
    pub temp_gyro_k: f64,
    /// Ṫ, K/s.
    pub tdot_k_s: f64,
    /// The saturation clamp acted on this sample.
    pub saturated: bool,
}

/// Each term's contribution to one sample; absent terms are 0.0 here (reporting only).
/// Rate terms in rad/s (multiply by S0 for volts).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Terms {
    pub quantization: f64,
    pub arw: f64,
    pub rrw: f64,
    pub ramp: f64,
    pub bias_instability: f64,
    pub gauss_markov: f64,
    pub bias_turn_on: f64,
    pub bias_t: f64,
    pub bias_tdot: f64,
    /// Effective scale factor S(T, Ṫ) including the turn-on draw, V per rad/s.
    pub scale_v_per_rad_s: f64,
    /// `u` before the output chain, V.
    pub u_ideal_v: f64,
}

/// The generic simulator of one run (one seed).
#[derive(Debug, Clone)]
pub struct Simulator {
    dt: f64,
    k: u64,
    s0: f64,
    u_max: f64,
    saturate: bool,
    turn_on_bias: Option<f64>,
    turn_on_sf: Option<f64>,
    thermal: Option<(Lag, ThermalCoeffs)>,
    q: Option<Quantization>,
    n: Option<Arw>,
    rrw: Option<Rrw>,
    ramp: Option<f64>,
    bi: Option<GmSum>,
    gm: Option<GmSum>,
    filter: Option<Bandwidth>,
    adc_lsb: Option<f64>,
}

fn positive(x: f64) -> bool {
    x > 0.0 && x.is_finite()
}

fn check_intensity(x: f64, what: &str) -> Result<(), SimError> {
    if x.is_finite() && x >= 0.0 {
        Ok(())
    } else {
        Err(SimError::Invalid(format!(
            "{what} must be finite and non-negative, got {x}"
        )))
    }
}

impl Simulator {
    /// Build the simulator of `model` for one run with `seed`, sampled every `dt` seconds.
    pub fn new(model: &GyroModel, seed: u64, dt: f64) -> Result<Self, SimError> {
        if !positive(dt) {
            return Err(SimError::Invalid(format!(
                "sample period must be positive and finite, got {dt}"
            )));
        }
        let s0 = model.scale_factor_v_per_rad_s;
        if !(s0.is_finite() && s0 != 0.0) {
            return Err(SimError::Invalid(format!(
                "scale factor must be finite and non-zero, got {s0}"
            )));
        }
        if !positive(model.range_rad_s) {
            return Err(SimError::Invalid(
                "range must be positive and finite".into(),
            ));
        }
        let nz = &model.noise;
        check_intensity(nz.quantization_rad, "quantization Q")?;
        check_intensity(nz.arw_rad_per_sqrt_s, "ARW N")?;
        check_intensity(nz.bias_instability_rad_s, "bias instability B")?;
        check_intensity(nz.rrw_rad_per_s_sqrt_s, "RRW K")?;
        check_intensity(model.turn_on.bias_rad_s, "turn-on bias")?;
        check_intensity(model.turn_on.scale_factor, "turn-on scale factor")?;
        if !nz.rate_ramp_rad_s2.is_finite() {
            return Err(SimError::Invalid("rate ramp R must be finite".into()));
        }

        let draw =
            |id: TermId, sigma: f64| (sigma > 0.0).then(|| sigma * Stream::new(seed, id).normal());
        let turn_on_bias = draw(TermId::TurnOnBias, model.turn_on.bias_rad_s);
        let turn_on_sf = draw(TermId::TurnOnScaleFactor, model.turn_on.scale_factor);

        let thermal = match &model.thermal {
            Some(th) => {
                let c =
                    ThermalCoeffs::new(th.t_ref_k, th.bias_t, th.bias_tdot, th.sf_t, th.sf_tdot);
                let all = th
                    .bias_t
                    .iter()
                    .chain(&th.bias_tdot)
                    .chain(&th.sf_t)
                    .chain(&th.sf_tdot);
                if !th.t_ref_k.is_finite() || all.into_iter().any(|x| !x.is_finite()) {
                    return Err(SimError::Invalid(
                        "thermal coefficients must be finite".into(),
                    ));
                }
                Some((Lag::new(th.tau_warmup_s, dt)?, c))
            }
            None => None,
        };

        let q = (nz.quantization_rad > 0.0)
            .then(|| Quantization::new(seed, nz.quantization_rad, dt))
            .transpose()?;
        let n = (nz.arw_rad_per_sqrt_s > 0.0)
            .then(|| Arw::new(seed, nz.arw_rad_per_sqrt_s, dt))
            .transpose()?;
        let rrw = (nz.rrw_rad_per_s_sqrt_s > 0.0)
            .then(|| Rrw::new(seed, nz.rrw_rad_per_s_sqrt_s, dt))
            .transpose()?;
        let ramp = (nz.rate_ramp_rad_s2 != 0.0).then_some(nz.rate_ramp_rad_s2);
        let bi = if nz.bias_instability_rad_s > 0.0 {
            let g = &nz.bias_instability_generator;
            Some(bias_instability(
                seed,
                nz.bias_instability_rad_s,
                g.tau_lo_s,
                g.tau_hi_s,
                g.sections_per_decade,
                dt,
            )?)
        } else {
            None
        };
        let mut gm_terms = Vec::new();
        for (i, g) in nz.gauss_markov.iter().enumerate() {
            check_intensity(g.sigma_rad_s, "Gauss-Markov sigma")?;
            if g.sigma_rad_s > 0.0 {
                gm_terms.push(GmTerm::new(
                    seed,
                    TermId::GaussMarkov(i as u32),
                    g.sigma_rad_s,
                    g.tau_s,
                    dt,
                )?);
            }
        }
        let gm = (!gm_terms.is_empty()).then_some(GmSum { terms: gm_terms });

        let out = &model.output;
        let filter = out.filter_hz.map(|f| Bandwidth::new(f, dt)).transpose()?;
        if let Some(lsb) = out.adc_lsb_v
            && !positive(lsb)
        {
            return Err(SimError::Invalid(format!(
                "ADC LSB must be positive and finite, got {lsb}"
            )));
        }
        Ok(Self {
            dt,
            k: 0,
            s0,
            u_max: s0.abs() * model.range_rad_s,
            saturate: out.saturate,
            turn_on_bias,
            turn_on_sf,
            thermal,
            q,
            n,
            rrw,
            ramp,
            bi,
            gm,
            filter,
            adc_lsb: out.adc_lsb_v,
        })
    }

    pub fn dt(&self) -> f64 {
        self.dt
    }

    /// Index of the next sample.
    pub fn index(&self) -> u64 {
        self.k
    }

    /// Output range `S0·range`, V.
    pub fn u_max(&self) -> f64 {
        self.u_max
    }

    /// The turn-on draws of this run: (bias rad/s, relative SF); 0.0 when absent.
    pub fn turn_on(&self) -> (f64, f64) {
        (
            self.turn_on_bias.unwrap_or(0.0),
            self.turn_on_sf.unwrap_or(0.0),
        )
    }

    /// Simulate one sample.
    #[inline]
    pub fn step(&mut self, rate_true_rad_s: f64, temp_ambient_k: f64) -> Output {
        self.advance::<false>(rate_true_rad_s, temp_ambient_k, &mut Terms::default())
    }

    /// Simulate one sample and report each term's contribution.
    pub fn step_terms(&mut self, rate_true_rad_s: f64, temp_ambient_k: f64) -> (Output, Terms) {
        let mut terms = Terms::default();
        let out = self.advance::<true>(rate_true_rad_s, temp_ambient_k, &mut terms);
        (out, terms)
    }

    /// Batch form of [`Simulator::step`]: `out[i]` from `rate[i]`, `temp_ambient_k[i]`.
    /// Identical to calling `step` per sample, whatever the chunking.
    pub fn fill(
        &mut self,
        rate: &[f64],
        temp_ambient_k: &[f64],
        out: &mut [Output],
    ) -> Result<(), SimError> {
        if rate.len() != out.len() || temp_ambient_k.len() != out.len() {
            return Err(SimError::Invalid(format!(
                "batch lengths differ: rate {}, temperature {}, output {}",
                rate.len(),
                temp_ambient_k.len(),
                out.len()
            )));
        }
        let mut scratch = Terms::default();
        for ((o, &w), &te) in out.iter_mut().zip(rate).zip(temp_ambient_k) {
            *o = self.advance::<false>(w, te, &mut scratch);
        }
        Ok(())
    }

    #[inline(always)]
    fn advance<const TERMS: bool>(&mut self, omega: f64, te: f64, terms: &mut Terms) -> Output {
        let t = self.k as f64 * self.dt;
        self.k += 1;

        // 1. thermal
        let (temp, tdot, dtk) = match &mut self.thermal {
            Some((lag, c)) => {
                let (temp, tdot) = lag.step(te);
                (temp, tdot, temp - c.t_ref_k)
            }
            None => (te, 0.0, 0.0),
        };

        // 2. noise, fixed order
        let mut n: Option<f64> = None;
        if let Some(g) = &mut self.q {
            let y = g.step();
            n = add(n, Some(y));
            if TERMS {
                terms.quantization = y;
            }
        }
        if let Some(g) = &mut self.n {
            let y = g.step();
            n = add(n, Some(y));
            if TERMS {
                terms.arw = y;
            }
        }
        if let Some(g) = &mut self.rrw {
            let y = g.step();
            n = add(n, Some(y));
            if TERMS {
                terms.rrw = y;
            }
        }
        if let Some(r) = self.ramp {
            let y = r * t;
            n = add(n, Some(y));
            if TERMS {
                terms.ramp = y;
            }
        }
        if let Some(g) = &mut self.bi {
            let y = g.step();
            n = add(n, y);
            if TERMS {
                terms.bias_instability = y.unwrap_or(0.0);
            }
        }
        if let Some(g) = &mut self.gm {
            let y = g.step();
            n = add(n, y);
            if TERMS {
                terms.gauss_markov = y.unwrap_or(0.0);
            }
        }

        // 3–4. bias and scale factor
        let mut s = self.s0;
        if let Some(d) = self.turn_on_sf {
            s *= 1.0 + d;
        }
        let mut b = self.turn_on_bias;
        if let Some((_, c)) = &self.thermal {
            b = c.bias(b, dtk, tdot);
            s = c.scale(s, dtk, tdot);
            if TERMS {
                terms.bias_t = c.bias_t.eval(dtk).unwrap_or(0.0);
                terms.bias_tdot = c.bias_tdot.eval(tdot).unwrap_or(0.0);
            }
        }
        if TERMS {
            terms.bias_turn_on = self.turn_on_bias.unwrap_or(0.0);
            terms.scale_v_per_rad_s = s;
        }

        // 5. u = S·ω + S0·(b + n)
        let mut u = s * omega;
        if let Some(a) = add(b, n) {
            u += self.s0 * a;
        }
        if TERMS {
            terms.u_ideal_v = u;
        }

        // 6. output chain
        if let Some(f) = &mut self.filter {
            u = f.step(u);
        }
        let mut saturated = false;
        if self.saturate {
            (u, saturated) = saturate(u, self.u_max);
        }
        if let Some(lsb) = self.adc_lsb {
            u = adc(u, lsb);
        }
        Output {
            u_v: u,
            temp_gyro_k: temp,
            tdot_k_s: tdot,
            saturated,
        }
    }
}
