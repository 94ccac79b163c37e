//! Noise generators, exact in discrete time (math-reference §1.1–1.3). Each owns its
//! [`Stream`]; rates are in rad/s, time index `k` → `t = k as f64 · dt`.
//!
//! Draw order within a term is fixed and documented on each `step`.

use std::vec::Vec;

use crate::kernel::KernelError;
use crate::kernel::gm::GmSection;
use crate::kernel::noise_gains::{arw_gain, quantization_gain, rrw_gains};
use crate::sim::stream::{Stream, StreamSeq, TermId};

// The placement rule is pure math (the compiler uses it without rand); kept at this path.
pub use crate::model::{bi_correlation_times, bi_section_sigma};

/// Quantization (angle) noise: `y_k = (Q/dt)·(w_{k+1} − w_k)`, i.e. differenced white angle
/// noise `e = Q·w`; AVAR = 3Q²/τ² exactly. The first `w` is drawn at construction.
#[derive(Debug, Clone)]
pub struct Quantization {
    /// The term's random stream.
    pub stream: Stream,
    /// `Q / dt`.
    pub gain: f64,
    /// The previous white-angle draw w_k.
    pub prev: f64,
}

impl Quantization {
    /// Generator of intensity `q` (rad) at period `dt`.
    pub fn new(seed: u64, q: f64, dt: f64) -> Result<Self, KernelError> {
        let gain = quantization_gain(q, dt)?;
        let mut stream = Stream::new(seed, TermId::Quantization);
        let prev = stream.normal();
        Ok(Self { stream, gain, prev })
    }

    /// One draw; `gain·(w − prev)`.
    #[inline(always)]
    pub fn step(&mut self) -> f64 {
        let w = self.stream.normal();
        let y = self.gain * (w - self.prev);
        self.prev = w;
        y
    }
}

/// Angle random walk: white rate samples `y_k = (N/√dt)·w_k`; AVAR = N²/τ.
#[derive(Debug, Clone)]
pub struct Arw {
    /// The term's random stream.
    pub stream: Stream,
    /// `N / √dt`.
    pub gain: f64,
}

impl Arw {
    /// Generator of intensity `n` (rad/√s) at period `dt`.
    pub fn new(seed: u64, n: f64, dt: f64) -> Result<Self, KernelError> {
        Ok(Self {
            gain: arw_gain(n, dt)?,
            stream: Stream::new(seed, TermId::Arw),
        })
    }

    /// One draw; `gain·w`.
    #[inline(always)]
    pub fn step(&mut self) -> f64 {
        self.gain * self.stream.normal()
    }
}

/// Rate random walk, interval-averaged (exact for every m): with Brownian end points
/// `b_{k+1} = b_k + K√dt·w1_k`, the interval mean is `(b_k + b_{k+1})/2 + K√(dt/12)·w2_k`.
/// `b_0 = 0` (the walk starts at zero at turn-on).
#[derive(Debug, Clone)]
pub struct Rrw {
    /// The term's random stream.
    pub stream: Stream,
    /// `K·√dt`.
    pub step_gain: f64,
    /// `K·√(dt/12)`.
    pub bridge_gain: f64,
    /// Brownian end point b_k, rad/s.
    pub b: f64,
}

impl Rrw {
    /// Generator of intensity `k` (rad/s/√s) at period `dt`.
    pub fn new(seed: u64, k: f64, dt: f64) -> Result<Self, KernelError> {
        let (step_gain, bridge_gain) = rrw_gains(k, dt)?;
        Ok(Self {
            stream: Stream::new(seed, TermId::Rrw),
            step_gain,
            bridge_gain,
            b: 0.0,
        })
    }

    /// Draws `w1` then `w2`; `b' = b + step_gain·w1`, `y = 0.5·(b + b') + bridge_gain·w2`.
    #[inline(always)]
    pub fn step(&mut self) -> f64 {
        let w1 = self.stream.normal();
        let w2 = self.stream.normal();
        let next = self.b + self.step_gain * w1;
        let y = 0.5 * (self.b + next) + self.bridge_gain * w2;
        self.b = next;
        y
    }
}

/// A GM section with its own stream, started stationary (`x_0 = σ·w_0`, first draw).
///
/// Multi-rate (`every = k > 1`): the section steps with the exact k-step transition
/// (`GmSection::new(σ, Tc, k·dt)`) at samples 0, k, 2k, … and holds its value in between;
/// `left` counts the samples until the next update. `every = 1` is the plain AR(1) sequence.
#[derive(Debug, Clone)]
pub struct GmTerm {
    /// The term's random stream.
    pub stream: Stream,
    /// The GM recursion (pole and drive of one update period).
    pub section: GmSection,
    /// Update period, samples (≥ 1).
    pub every: u32,
    /// Samples left before the next update (0: update on the next step).
    pub left: u32,
}

impl GmTerm {
    /// Section `id` with stationary σ `sigma` and correlation time `tc`, sampled every `dt`.
    pub fn new(seed: u64, id: TermId, sigma: f64, tc: f64, dt: f64) -> Result<Self, KernelError> {
        Self::with_stream(Stream::new(seed, id), sigma, tc, dt)
    }

    /// [`GmTerm::new`] on a stream already derived (e.g. by [`StreamSeq`], for many terms).
    pub fn with_stream(stream: Stream, sigma: f64, tc: f64, dt: f64) -> Result<Self, KernelError> {
        Self::multirate(stream, sigma, tc, dt, 1)
    }

    /// [`GmTerm::with_stream`] updated every `every` samples (see the type's docs).
    pub fn multirate(
        mut stream: Stream,
        sigma: f64,
        tc: f64,
        dt: f64,
        every: u32,
    ) -> Result<Self, KernelError> {
        if every == 0 {
            return Err(KernelError::NotPositive("GM update period"));
        }
        let mut section = GmSection::new(sigma, tc, every as f64 * dt)?;
        section.start_stationary(sigma, stream.normal());
        Ok(Self {
            stream,
            section,
            every,
            left: 0,
        })
    }

    /// One sample: on an update sample one draw and the new state `φ·x + drive·w`, else the
    /// held state.
    #[inline(always)]
    pub fn step(&mut self) -> f64 {
        if self.left == 0 {
            self.left = self.every - 1;
            let w = self.stream.normal();
            self.section.step(w)
        } else {
            self.left -= 1;
            self.section.x
        }
    }
}

/// A sum of GM terms, added in order: `((x_0 + x_1) + x_2) + …` (no leading 0.0).
#[derive(Debug, Clone)]
pub struct GmSum {
    /// The terms, in summation order.
    pub terms: Vec<GmTerm>,
}

impl GmSum {
    /// `None` for an empty sum.
    #[inline(always)]
    pub fn step(&mut self) -> Option<f64> {
        let mut it = self.terms.iter_mut();
        let mut acc = it.next()?.step();
        for t in it {
            acc += t.step();
        }
        Some(acc)
    }
}

/// Bias instability B as a sum of GM sections (streams `TermId::BiSection(j)`).
pub fn bias_instability(
    seed: u64,
    b: f64,
    tau_lo: f64,
    tau_hi: f64,
    per_decade: f64,
    dt: f64,
) -> Result<GmSum, KernelError> {
    let sigma = bi_section_sigma(b, per_decade);
    let mut seq = StreamSeq::new(seed, TermId::BiSection(0));
    let terms = bi_correlation_times(tau_lo, tau_hi, per_decade)?
        .into_iter()
        .enumerate()
        .map(|(j, tc)| GmTerm::with_stream(seq.at(TermId::BiSection(j as u32)), sigma, tc, dt))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(GmSum { terms })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A multi-rate term is the k-step AR(1) chain on its own stream, each value held for k
    /// samples from sample 0; period 1 is the plain section.
    #[test]
    fn multirate_gm_holds_the_k_step_chain() {
        let (sigma, tc, dt, k) = (2.0, 50.0, 0.1, 5u32);
        let stream = Stream::new(3, TermId::GaussMarkov(0));
        let mut held = GmTerm::multirate(stream.clone(), sigma, tc, dt, k).unwrap();
        let mut chain = GmSection::new(sigma, tc, k as f64 * dt).unwrap();
        let mut s = stream;
        chain.start_stationary(sigma, s.normal());
        for block in 0..20 {
            let want = chain.step(s.normal());
            for j in 0..k {
                assert_eq!(
                    held.step().to_bits(),
                    want.to_bits(),
                    "block {block} sample {j}"
                );
            }
        }
        let mut one = GmTerm::multirate(Stream::new(3, TermId::Arw), sigma, tc, dt, 1).unwrap();
        let mut plain = GmTerm::new(3, TermId::Arw, sigma, tc, dt).unwrap();
        for _ in 0..10 {
            assert_eq!(one.step().to_bits(), plain.step().to_bits());
        }
        assert!(GmTerm::multirate(Stream::new(3, TermId::Arw), sigma, tc, dt, 0).is_err());
    }

    #[test]
    fn placement_covers_the_window() {
        let tcs = bi_correlation_times(0.1, 1e4, 2.0).unwrap();
        assert_eq!(tcs.len(), 16);
        assert!((tcs[0] - 0.1 / 19.0).abs() < 1e-15);
        assert!(*tcs.last().unwrap() >= 6.3e4);
        let tcs = bi_correlation_times(1.9, 0.1 / 6.3 * 1e4, 2.0).unwrap();
        // Exactly 4 decades: 8 spacings, 9 poles, no spurious extra pole.
        assert_eq!(tcs.len(), 9);
        assert!(bi_correlation_times(1.0, 1.0, 2.0).is_err());
        assert!(bi_correlation_times(1.0, 2.0, 0.0).is_err());
    }
}
