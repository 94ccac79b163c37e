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
//! # A digital output ([`crate::kernel::digital`])
//!
//! Steps 1–6 (without the ADC) run at the internal rate, `R` times per output sample
//! ([`crate::model::internal_dt`]), with the true rate and the ambient temperature of the
//! output sample held over its `R` internal samples, and `t = k_int · dt / R` for the ramp.
//! Each internal `u` is pushed into the decimation filter ([`Fir::push`]); after the `R`-th,
//! `y = Fir::output(taps)` (without a filter, `y` is the last internal `u`). Then the rate
//! output is `rate_counts(y)`, the Δθ output `DeltaTheta::step(y · dt)`; then the register
//! clamp ([`Register::clamp`]). The sample is flagged saturated when any of its internal
//! samples or the register clamped. Temperatures are those of the last internal sample.
//!
//! # For generated code
//!
//! Build the same kernels with the same arguments (constants may be folded, but compute
//! them with these constructors so the bits agree): [`Stream::new`]`(seed, TermId::…)`,
//! [`Quantization::new`], [`Arw::new`], [`Rrw::new`], [`crate::sim::noise::bias_instability`]
//! (or [`GmTerm::new`] per section with [`crate::sim::noise::bi_correlation_times`] and
//! [`crate::sim::noise::bi_section_sigma`]), [`GmTerm::new`] with `TermId::GaussMarkov(i)` for the
//! i-th model GM term (index in the model's list, even if an earlier one has σ = 0),
//! [`Lag::new`], [`ThermalCoeffs::new`], [`Bandwidth::new`]; `u_max = |S0|·range`.
//! Constructors draw their start values (Q's first `w`, each GM's stationary `x_0`) from
//! their own streams; nothing else is drawn outside `step`.
//!
//! No fused multiply-add anywhere; the turn-on draws `b_on = σ_b·w`, `s_on = σ_s·w` are the
//! first normals of their streams, drawn at construction (absent when σ = 0).

use std::vec::Vec;

use crate::kernel::digital::{DeltaTheta, Fir, Register, rate_counts};
use crate::kernel::lag::Lag;
use crate::kernel::output::{Bandwidth, adc, saturate};
use crate::kernel::thermal::{ThermalCoeffs, add};
use crate::model::{DigitalQuantity, GyroModel, internal_dt, validate_simulator};
use crate::sim::batch::{self, ChunkNoise, Units};
use crate::sim::noise::{Arw, GmSum, GmTerm, Quantization, Rrw, bias_instability};
use crate::sim::stream::{Stream, StreamSeq, TermId};

// The error type lives with the validation (no rand); kept at this path.
pub use crate::model::SimError;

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
    /// Quantization, rad/s.
    pub quantization: f64,
    /// Angle random walk, rad/s.
    pub arw: f64,
    /// Rate random walk, rad/s.
    pub rrw: f64,
    /// Rate ramp, rad/s.
    pub ramp: f64,
    /// Bias instability (sum of its sections), rad/s.
    pub bias_instability: f64,
    /// Gauss–Markov terms (sum), rad/s.
    pub gauss_markov: f64,
    /// Turn-on bias draw, rad/s.
    pub bias_turn_on: f64,
    /// Thermal bias b_T(dT), rad/s.
    pub bias_t: f64,
    /// Thermal bias b_Ṫ(Ṫ), rad/s.
    pub bias_tdot: f64,
    /// Effective scale factor S(T, Ṫ) including the turn-on draw, V per rad/s.
    pub scale_v_per_rad_s: f64,
    /// `u` before the output chain, V.
    pub u_ideal_v: f64,
}

/// The generic simulator of one run (one seed).
#[derive(Debug, Clone)]
pub struct Simulator {
    core: Core,
    gens: Gens,
    /// The digital tail, if the model has one.
    digital: Option<DigitalTail>,
    /// Output sample period, s.
    dt_out: f64,
    /// Index of the next output sample.
    k_out: u64,
}

/// The digital output chain after the internal samples ([`crate::kernel::digital`]).
#[derive(Debug, Clone)]
struct DigitalTail {
    /// Internal samples per output sample.
    r: u32,
    /// Decimation filter: its taps and state.
    fir: Option<(Vec<f64>, Fir<Vec<f64>>)>,
    /// `Some` for a Δθ output.
    dtheta: Option<DeltaTheta>,
    register: Option<Register>,
}

/// Everything but the random generators (so the noise source can be borrowed separately).
#[derive(Debug, Clone)]
struct Core {
    dt: f64,
    k: u64,
    s0: f64,
    u_max: f64,
    saturate: bool,
    turn_on_bias: Option<f64>,
    turn_on_sf: Option<f64>,
    thermal: Option<(Lag, ThermalCoeffs)>,
    ramp: Option<f64>,
    filter: Option<Bandwidth>,
    adc_lsb: Option<f64>,
}

/// The random noise generators, each with its own stream.
#[derive(Debug, Clone)]
struct Gens {
    q: Option<Quantization>,
    n: Option<Arw>,
    rrw: Option<Rrw>,
    bi: Option<GmSum>,
    gm: Option<GmSum>,
}

/// One sample's random terms, in the order they are added; `None`: the term is absent.
#[derive(Clone, Copy)]
struct Draws {
    q: Option<f64>,
    arw: Option<f64>,
    rrw: Option<f64>,
    bi: Option<f64>,
    gm: Option<f64>,
}

/// Where a sample's random terms come from: live generators, or buffers filled ahead
/// (possibly on other threads). Each term has its own stream, so drawing all five at once
/// gives the same values as drawing them one by one.
trait NoiseSrc {
    fn draw(&mut self) -> Draws;
}

impl NoiseSrc for Gens {
    #[inline(always)]
    fn draw(&mut self) -> Draws {
        Draws {
            q: self.q.as_mut().map(Quantization::step),
            arw: self.n.as_mut().map(Arw::step),
            rrw: self.rrw.as_mut().map(Rrw::step),
            bi: self.bi.as_mut().and_then(GmSum::step),
            gm: self.gm.as_mut().and_then(GmSum::step),
        }
    }
}

/// A chunk's buffered random terms; each `draw` takes index `i` and moves on.
struct BufSrc<'a> {
    b: &'a ChunkNoise,
    i: usize,
}

impl NoiseSrc for BufSrc<'_> {
    #[inline(always)]
    fn draw(&mut self) -> Draws {
        let (b, i) = (self.b, self.i);
        let at = |v: &Option<Vec<f64>>| v.as_ref().map(|v| v[i]);
        self.i += 1;
        Draws {
            q: at(&b.q),
            arw: at(&b.arw),
            rrw: at(&b.rrw),
            bi: at(&b.bi),
            gm: at(&b.gm),
        }
    }
}

/// Samples per chunk of the batch path on one thread (bounds its buffer memory: units ×
/// 16384 × 8 B, in L2).
const PAR_CHUNK: usize = 1 << 14;
/// On more threads: long enough that spawning a thread per chunk costs under 1 %.
const PAR_CHUNK_MT: usize = 1 << 16;

impl Simulator {
    /// Build the simulator of `model` for one run with `seed`, sampled every `dt` seconds.
    pub fn new(model: &GyroModel, seed: u64, dt_out: f64) -> Result<Self, SimError> {
        validate_simulator(model, dt_out)?;
        // Everything before the digital tail runs at the internal period.
        let (r, dt) = internal_dt(model, dt_out)?;
        let s0 = model.scale_factor_v_per_rad_s;
        let nz = &model.noise;

        let draw =
            |id: TermId, sigma: f64| (sigma > 0.0).then(|| sigma * Stream::new(seed, id).normal());
        let turn_on_bias = draw(TermId::TurnOnBias, model.turn_on.bias_rad_s);
        let turn_on_sf = draw(TermId::TurnOnScaleFactor, model.turn_on.scale_factor);

        let thermal = match &model.thermal {
            Some(th) => {
                let c =
                    ThermalCoeffs::new(th.t_ref_k, th.bias_t, th.bias_tdot, th.sf_t, th.sf_tdot);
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
        let mut gm_streams = StreamSeq::new(seed, TermId::GaussMarkov(0));
        for (i, g) in nz.gauss_markov.iter().enumerate() {
            if g.sigma_rad_s > 0.0 {
                gm_terms.push(GmTerm::multirate(
                    gm_streams.at(TermId::GaussMarkov(i as u32)),
                    g.sigma_rad_s,
                    g.tau_s,
                    dt,
                    g.update_every,
                )?);
            }
        }
        let gm = (!gm_terms.is_empty()).then_some(GmSum { terms: gm_terms });

        let out = &model.output;
        let filter = out.filter_hz.map(|f| Bandwidth::new(f, dt)).transpose()?;
        let digital = match &out.digital {
            Some(d) => Some(DigitalTail {
                r,
                fir: match &d.decimation {
                    Some(f) => {
                        let taps = f.taps();
                        let ring = Fir::new(vec![0.0; taps.len()])?;
                        Some((taps, ring))
                    }
                    None => None,
                },
                dtheta: (d.quantity == DigitalQuantity::DeltaTheta).then(DeltaTheta::new),
                register: d.register_bits.map(Register::new).transpose()?,
            }),
            None => None,
        };
        Ok(Self {
            digital,
            dt_out,
            k_out: 0,
            core: Core {
                dt,
                k: 0,
                s0,
                u_max: s0.abs() * model.range_rad_s,
                saturate: out.saturate,
                turn_on_bias,
                turn_on_sf,
                thermal,
                ramp,
                filter,
                adc_lsb: out.adc_lsb_v,
            },
            gens: Gens { q, n, rrw, bi, gm },
        })
    }

    /// Sample period, s.
    pub fn dt(&self) -> f64 {
        self.dt_out
    }

    /// Index of the next sample.
    pub fn index(&self) -> u64 {
        self.k_out
    }

    /// Internal samples per output sample (1 without a digital internal rate).
    pub fn decimation(&self) -> u32 {
        self.digital.as_ref().map_or(1, |d| d.r)
    }

    /// Output range `S0·range`, V.
    pub fn u_max(&self) -> f64 {
        self.core.u_max
    }

    /// The turn-on draws of this run: (bias rad/s, relative SF); 0.0 when absent.
    pub fn turn_on(&self) -> (f64, f64) {
        (
            self.core.turn_on_bias.unwrap_or(0.0),
            self.core.turn_on_sf.unwrap_or(0.0),
        )
    }

    /// Simulate one sample.
    #[inline]
    pub fn step(&mut self, rate_true_rad_s: f64, temp_ambient_k: f64) -> Output {
        self.next::<false>(rate_true_rad_s, temp_ambient_k, &mut Terms::default())
    }

    /// The next sample, each term's contribution into `terms` with `TERMS`.
    #[inline]
    fn next<const TERMS: bool>(
        &mut self,
        w: f64,
        temp_ambient_k: f64,
        terms: &mut Terms,
    ) -> Output {
        self.k_out += 1;
        sample::<TERMS, _>(
            &mut self.core,
            self.digital.as_mut(),
            self.dt_out,
            &mut self.gens,
            w,
            temp_ambient_k,
            terms,
        )
    }

    /// Simulate one sample and report each term's contribution.
    pub fn step_terms(&mut self, rate_true_rad_s: f64, temp_ambient_k: f64) -> (Output, Terms) {
        let mut terms = Terms::default();
        let out = self.next::<true>(rate_true_rad_s, temp_ambient_k, &mut terms);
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
        check_batch(rate, temp_ambient_k, out)?;
        let mut scratch = Terms::default();
        for ((o, &w), &te) in out.iter_mut().zip(rate).zip(temp_ambient_k) {
            *o = self.next::<false>(w, te, &mut scratch);
        }
        Ok(())
    }

    /// [`Simulator::fill`] through the batch path ([`crate::sim::batch`]): per chunk, the
    /// random units (Q, N, K, each exact GM section) generated into per-unit buffers on up to
    /// `threads` threads, the GM sums folded lane-wise, then the samples combined serially in
    /// the documented order. Each unit draws only from its own stream, so the output is
    /// bit-identical to `fill` for any thread count and any batch length.
    pub fn fill_parallel(
        &mut self,
        rate: &[f64],
        temp_ambient_k: &[f64],
        out: &mut [Output],
        threads: usize,
    ) -> Result<(), SimError> {
        check_batch(rate, temp_ambient_k, out)?;
        let mut d = SliceDriver {
            rate,
            temp_ambient_k,
            out,
            j: 0,
        };
        self.fill_driven(rate.len(), threads, &mut d);
        Ok(())
    }

    /// `len` samples through the batch path as [`Simulator::fill_parallel`], the inputs
    /// taken from and the outputs handed to `d` sample by sample, on the calling thread.
    /// One pipeline runs the whole call (the threads' next chunk overlaps `d`'s work on
    /// this one), so a long run in one call is what lets a second thread pay. Returns false
    /// when [`Driver::chunk_done`] stopped it (the simulator is then spent: its random units
    /// are ahead of the samples handed out).
    pub fn fill_driven(&mut self, len: usize, threads: usize, d: &mut impl Driver) -> bool {
        let g = &mut self.gens;
        let units = Units {
            q: g.q.as_mut(),
            n: g.n.as_mut(),
            rrw: g.rrw.as_mut(),
            bi: g.bi.as_mut(),
            gm: g.gm.as_mut(),
        };
        let core = &mut self.core;
        let mut scratch = Terms::default();
        // Each output sample takes R internal samples of every unit: the chunks run over
        // internal samples, a whole number of output samples each.
        let r = self.digital.as_ref().map_or(1, |d| d.r as usize);
        let per = if threads > 1 { PAR_CHUNK_MT } else { PAR_CHUNK };
        let chunk = (per / r).max(1) * r;
        let (digital, dt_out, k_out) = (&mut self.digital, self.dt_out, &mut self.k_out);
        let mut go = true;
        batch::run(units, len * r, chunk, threads, |noise, start, n| {
            let mut src = BufSrc { b: noise, i: 0 };
            for _ in start / r..(start + n) / r {
                *k_out += 1;
                let (w, te) = d.inputs();
                let o = sample::<false, _>(
                    core,
                    digital.as_mut(),
                    dt_out,
                    &mut src,
                    w,
                    te,
                    &mut scratch,
                );
                d.output(o);
            }
            go = d.chunk_done();
            go
        });
        go
    }
}

/// What [`Simulator::fill_driven`] runs against: the inputs of each sample, in order, and
/// where its output goes.
pub trait Driver {
    /// The true rate (rad/s) and ambient temperature (K) of the next sample.
    fn inputs(&mut self) -> (f64, f64);
    /// The output of the sample whose inputs came last.
    fn output(&mut self, o: Output);
    /// The end of a chunk of samples; false stops the run.
    fn chunk_done(&mut self) -> bool {
        true
    }
}

/// [`Simulator::fill_parallel`]'s driver: inputs from slices, outputs into one.
struct SliceDriver<'a> {
    rate: &'a [f64],
    temp_ambient_k: &'a [f64],
    out: &'a mut [Output],
    j: usize,
}

impl Driver for SliceDriver<'_> {
    #[inline]
    fn inputs(&mut self) -> (f64, f64) {
        (self.rate[self.j], self.temp_ambient_k[self.j])
    }
    #[inline]
    fn output(&mut self, o: Output) {
        self.out[self.j] = o;
        self.j += 1;
    }
}

fn check_batch(rate: &[f64], temp_ambient_k: &[f64], out: &[Output]) -> Result<(), SimError> {
    if rate.len() != out.len() || temp_ambient_k.len() != out.len() {
        return Err(SimError::Invalid(format!(
            "batch lengths differ: rate {}, temperature {}, output {}",
            rate.len(),
            temp_ambient_k.len(),
            out.len()
        )));
    }
    Ok(())
}

/// One output sample: the internal samples and the digital tail, or one analog sample.
#[inline(always)]
fn sample<const TERMS: bool, S: NoiseSrc>(
    core: &mut Core,
    digital: Option<&mut DigitalTail>,
    dt_out: f64,
    src: &mut S,
    omega: f64,
    te: f64,
    terms: &mut Terms,
) -> Output {
    let Some(d) = digital else {
        return core.advance::<TERMS, S>(src, omega, te, terms);
    };
    let mut o = Output::default();
    let mut saturated = false;
    for _ in 0..d.r {
        o = core.advance::<TERMS, S>(src, omega, te, terms);
        saturated |= o.saturated;
        if let Some((_, fir)) = &mut d.fir {
            fir.push(o.u_v);
        }
    }
    let y = match &d.fir {
        Some((taps, fir)) => fir.output(taps),
        None => o.u_v,
    };
    let mut c = match &mut d.dtheta {
        Some(q) => q.step(y * dt_out),
        None => rate_counts(y),
    };
    if let Some(reg) = &d.register {
        let clamped;
        (c, clamped) = reg.clamp(c);
        saturated |= clamped;
    }
    Output {
        u_v: c,
        saturated,
        ..o
    }
}

/// Add a present noise term to the running sum `n` (and report it when `TERMS`).
#[inline(always)]
fn noise_term<const TERMS: bool>(n: &mut Option<f64>, y: Option<f64>, slot: &mut f64) {
    if let Some(y) = y {
        *n = add(*n, Some(y));
        if TERMS {
            *slot = y;
        }
    }
}

impl Core {
    #[inline(always)]
    fn advance<const TERMS: bool, S: NoiseSrc>(
        &mut self,
        src: &mut S,
        omega: f64,
        te: f64,
        terms: &mut Terms,
    ) -> Output {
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
        let d = src.draw();
        noise_term::<TERMS>(&mut n, d.q, &mut terms.quantization);
        noise_term::<TERMS>(&mut n, d.arw, &mut terms.arw);
        noise_term::<TERMS>(&mut n, d.rrw, &mut terms.rrw);
        noise_term::<TERMS>(&mut n, self.ramp.map(|r| r * t), &mut terms.ramp);
        noise_term::<TERMS>(&mut n, d.bi, &mut terms.bias_instability);
        noise_term::<TERMS>(&mut n, d.gm, &mut terms.gauss_markov);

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
