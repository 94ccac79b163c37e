//! Random streams: one `Xoshiro256PlusPlus` per term, derived from (seed, term id).
//!
//! Derivation: `Xoshiro256PlusPlus::seed_from_u64(seed)` (SplitMix64), then `long_jump()`
//! `group` times (2^192 steps each) and `jump()` `index` times (2^128 steps each), with
//! `(group, index)` from [`TermId::group_index`]. Streams therefore never overlap, and a term's
//! samples depend only on the seed and its own id: switching another term off, changing the
//! chunk size or the thread count cannot change them. Normals are `rand_distr::StandardNormal`
//! (ZIGNOR ziggurat), one `f64` per call.

use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};
use rand_xoshiro::Xoshiro256PlusPlus;

/// Stable identifiers of the random terms. Never renumber: ids are part of the
/// reproducibility contract (same seed ⇒ same samples across versions and generated code).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TermId {
    /// Turn-on bias draw.
    TurnOnBias,
    /// Turn-on scale-factor draw.
    TurnOnScaleFactor,
    /// Quantization noise.
    Quantization,
    /// Angle random walk.
    Arw,
    /// Rate random walk.
    Rrw,
    /// Bias-instability GM section j (in placement order, shortest Tc first).
    BiSection(u32),
    /// The model's i-th additional Gauss–Markov term (spec order).
    GaussMarkov(u32),
    /// Free for callers (e.g. Monte-Carlo temperature-sensor noise in tests).
    User(u32),
}

impl TermId {
    /// `(long jumps, jumps)` that lead from the seeded state to this term's stream.
    pub fn group_index(self) -> (u32, u32) {
        match self {
            TermId::TurnOnBias => (0, 0),
            TermId::TurnOnScaleFactor => (0, 1),
            TermId::Quantization => (0, 2),
            TermId::Arw => (0, 3),
            TermId::Rrw => (0, 4),
            TermId::BiSection(j) => (1, j),
            TermId::GaussMarkov(i) => (2, i),
            TermId::User(i) => (3, i),
        }
    }
}

/// A term's random stream of unit normals.
#[derive(Debug, Clone)]
pub struct Stream {
    rng: Xoshiro256PlusPlus,
}

impl Stream {
    /// The stream of term `id` for `seed`.
    pub fn new(seed: u64, id: TermId) -> Self {
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
        let (group, index) = id.group_index();
        for _ in 0..group {
            rng.long_jump();
        }
        for _ in 0..index {
            rng.jump();
        }
        Self { rng }
    }

    /// The next unit normal `w ~ N(0, 1)`.
    #[inline(always)]
    pub fn normal(&mut self) -> f64 {
        StandardNormal.sample(&mut self.rng)
    }

    /// Fill `out` with unit normals (same values as repeated [`Stream::normal`]).
    pub fn fill_normal(&mut self, out: &mut [f64]) {
        for o in out {
            *o = StandardNormal.sample(&mut self.rng);
        }
    }
}

/// The streams of one group's terms in increasing index order, each derived from the
/// previous by one `jump()`: the same streams as [`Stream::new`], but building `n` of them
/// costs `n` jumps instead of `n²/2`.
#[derive(Debug, Clone)]
pub struct StreamSeq {
    group: u32,
    index: u32,
    rng: Xoshiro256PlusPlus,
}

impl StreamSeq {
    /// Positioned at `first`; [`StreamSeq::at`] then moves forward within its group.
    pub fn new(seed: u64, first: TermId) -> Self {
        let (group, index) = first.group_index();
        Self {
            group,
            index,
            rng: Stream::new(seed, first).rng,
        }
    }

    /// The stream of `id`, equal to `Stream::new(seed, id)`. `id` must be in this sequence's
    /// group at or after the previous index (panics otherwise: a caller bug).
    pub fn at(&mut self, id: TermId) -> Stream {
        let (group, index) = id.group_index();
        assert!(
            group == self.group && index >= self.index,
            "StreamSeq::at: {id:?} is not ahead in group {}",
            self.group
        );
        for _ in self.index..index {
            self.rng.jump();
        }
        self.index = index;
        Stream {
            rng: self.rng.clone(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_differ_and_repeat() {
        let a: Vec<f64> = (0..4)
            .map({
                let mut s = Stream::new(7, TermId::Arw);
                move |_| s.normal()
            })
            .collect();
        let b: Vec<f64> = (0..4)
            .map({
                let mut s = Stream::new(7, TermId::Arw);
                move |_| s.normal()
            })
            .collect();
        let c = Stream::new(7, TermId::Rrw).normal();
        let d = Stream::new(7, TermId::BiSection(3)).normal();
        assert_eq!(a, b);
        assert_ne!(a[0], c);
        assert_ne!(c, d);
    }

    #[test]
    fn stream_seq_matches_stream_new() {
        let mut seq = StreamSeq::new(11, TermId::GaussMarkov(0));
        for i in [0, 1, 2, 5, 9] {
            let mut a = seq.at(TermId::GaussMarkov(i));
            let mut b = Stream::new(11, TermId::GaussMarkov(i));
            assert_eq!(a.normal().to_bits(), b.normal().to_bits(), "index {i}");
        }
    }
}
