//! The integrated angle θ ("phase") built from rate samples.
//!
//! θ is stored in sample units — θ_k = Σ_{i<k} (y_i − c), c the mean (or the rounded mean for
//! integers) — and the physical angle is `scale · dt · θ`. Removing the mean before the sum
//! keeps |θ| at the random-walk size instead of N·offset, which is what keeps the f64 second
//! differences exact to ~1e-10 at 1e8 samples (math-reference §2.2); the constant cancels in
//! every Allan-type difference. Integer records use exact i64 sums, converted to f64 only after
//! differencing.

use std::vec::Vec;

use super::error::AnalysisError;

/// Largest |θ| (sample units) allowed on the i64 path: Hadamard third differences and TOTDEV
/// reflections combine at most 8 (resp. 12) values, so every difference stays below 2^61.
const I64_THETA_LIMIT: i64 = 1 << 57;

/// The stored angle: f64 or exact i64, N+1 points starting at 0.
#[derive(Debug, Clone, PartialEq)]
pub enum Phase {
    /// Floating-point angle (rate units × s).
    F64(Vec<f64>),
    /// Exact integer angle in sample (code) units; the deviations scale it back.
    I64(Vec<i64>),
}

/// Angle record for the estimators.
#[derive(Debug, Clone, PartialEq)]
pub struct Theta {
    phase: Phase,
    dt: f64,
    scale: f64,
}

fn check_dt(dt: f64) -> Result<(), AnalysisError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(AnalysisError::BadDt(dt))
    }
}

fn check_scale(scale: f64) -> Result<(), AnalysisError> {
    if scale.is_finite() && scale != 0.0 {
        Ok(())
    } else {
        Err(AnalysisError::BadOption(format!(
            "scale must be finite and non-zero, got {scale}"
        )))
    }
}

/// Streaming mean of f64 samples (Neumaier-compensated) that also rejects NaN/inf with
/// the sample index. First pass of a two-pass θ build.
#[derive(Debug, Clone, Default)]
pub struct RateMean {
    sum: f64,
    comp: f64,
    n: usize,
}

impl RateMean {
    /// An empty mean.
    pub fn new() -> Self {
        Self::default()
    }
    /// Add one rate sample; a non-finite one is an error naming its index.
    pub fn push(&mut self, y: f64) -> Result<(), AnalysisError> {
        if !y.is_finite() {
            return Err(AnalysisError::NonFinite {
                index: self.n,
                value: y,
            });
        }
        let t = self.sum + y;
        if self.sum.abs() >= y.abs() {
            self.comp += (self.sum - t) + y;
        } else {
            self.comp += (y - t) + self.sum;
        }
        self.sum = t;
        self.n += 1;
        Ok(())
    }
    /// Samples pushed so far.
    pub fn count(&self) -> usize {
        self.n
    }
    /// Mean of the pushed samples (0 when empty).
    pub fn mean(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            (self.sum + self.comp) / self.n as f64
        }
    }
}

/// Builds a [`Theta`] one sample at a time (second pass of a two-pass build), so a recording
/// can be streamed from disk with only θ in memory.
#[derive(Debug, Clone)]
pub struct ThetaBuilder {
    phase: Phase,
    offset_f: f64,
    offset_i: i64,
    acc_f: f64,
    acc_i: i64,
    dt: f64,
    scale: f64,
}

impl ThetaBuilder {
    /// f64 path; `offset` should be the mean of the samples (any nearby constant is exact
    /// mathematically, the mean is best numerically). `capacity` = expected sample count.
    pub fn f64(offset: f64, dt: f64, scale: f64, capacity: usize) -> Result<Self, AnalysisError> {
        check_dt(dt)?;
        check_scale(scale)?;
        if !offset.is_finite() {
            return Err(AnalysisError::BadOption(format!(
                "offset {offset} not finite"
            )));
        }
        let mut v = Vec::with_capacity(capacity.saturating_add(1));
        v.push(0.0);
        Ok(ThetaBuilder {
            phase: Phase::F64(v),
            offset_f: offset,
            offset_i: 0,
            acc_f: 0.0,
            acc_i: 0,
            dt,
            scale,
        })
    }

    /// Exact integer path; `offset` should be the rounded mean of the codes.
    pub fn i64(offset: i64, dt: f64, scale: f64, capacity: usize) -> Result<Self, AnalysisError> {
        check_dt(dt)?;
        check_scale(scale)?;
        let mut v = Vec::with_capacity(capacity.saturating_add(1));
        v.push(0);
        Ok(ThetaBuilder {
            phase: Phase::I64(v),
            offset_f: 0.0,
            offset_i: offset,
            acc_f: 0.0,
            acc_i: 0,
            dt,
            scale,
        })
    }

    /// Number of rate samples pushed so far.
    pub fn count(&self) -> usize {
        match &self.phase {
            Phase::F64(v) => v.len() - 1,
            Phase::I64(v) => v.len() - 1,
        }
    }

    /// Append one rate sample (f64 path; on the i64 path the value must be an integer).
    pub fn push(&mut self, y: f64) -> Result<(), AnalysisError> {
        let index = self.count();
        if !y.is_finite() {
            return Err(AnalysisError::NonFinite { index, value: y });
        }
        match &mut self.phase {
            Phase::F64(v) => {
                self.acc_f += y - self.offset_f;
                v.push(self.acc_f);
                Ok(())
            }
            Phase::I64(_) => {
                if y.fract() != 0.0 || y.abs() >= 9.0e18 {
                    return Err(AnalysisError::BadOption(format!(
                        "sample {index} = {y} is not an integer code"
                    )));
                }
                self.push_i64(y as i64)
            }
        }
    }

    /// Append one integer code (i64 path; on the f64 path it is converted).
    pub fn push_i64(&mut self, code: i64) -> Result<(), AnalysisError> {
        let index = self.count();
        match &mut self.phase {
            Phase::F64(v) => {
                self.acc_f += code as f64 - self.offset_f;
                v.push(self.acc_f);
                Ok(())
            }
            Phase::I64(v) => {
                let next = code
                    .checked_sub(self.offset_i)
                    .and_then(|d| self.acc_i.checked_add(d))
                    .filter(|s| s.abs() < I64_THETA_LIMIT)
                    .ok_or(AnalysisError::IntegerOverflow { index })?;
                self.acc_i = next;
                v.push(next);
                Ok(())
            }
        }
    }

    /// The integrated angle of everything pushed.
    pub fn finish(self) -> Result<Theta, AnalysisError> {
        let n = self.count();
        if n < 2 {
            return Err(AnalysisError::TooShort { n, needed: 2 });
        }
        Ok(Theta {
            phase: self.phase,
            dt: self.dt,
            scale: self.scale,
        })
    }
}

impl Theta {
    /// θ from f64 rate samples, mean removed (two passes over `y`).
    pub fn from_rate(y: &[f64], dt: f64) -> Result<Self, AnalysisError> {
        Self::from_rate_scaled(y, dt, 1.0)
    }

    /// As [`Theta::from_rate`], with every sample multiplied by `scale` (e.g. 1/S0).
    pub fn from_rate_scaled(y: &[f64], dt: f64, scale: f64) -> Result<Self, AnalysisError> {
        Self::from_slice(y, dt, scale, |v| v)
    }

    /// θ from f32 rate samples; every sum is f64.
    pub fn from_rate_f32(y: &[f32], dt: f64, scale: f64) -> Result<Self, AnalysisError> {
        Self::from_slice(y, dt, scale, f64::from)
    }

    /// Tight two-pass build from memory (the streaming builder costs a branch per sample).
    fn from_slice<T: Copy>(
        y: &[T],
        dt: f64,
        scale: f64,
        f: impl Fn(T) -> f64,
    ) -> Result<Self, AnalysisError> {
        check_dt(dt)?;
        check_scale(scale)?;
        // Pass 1: the mean from blocked four-accumulator sums. A NaN or inf anywhere makes
        // the total non-finite; only then search for the first offending index.
        let mut total = 0.0;
        for block in y.chunks(4096) {
            let mut a = [0.0f64; 4];
            for (i, &v) in block.iter().enumerate() {
                a[i % 4] += f(v);
            }
            total += (a[0] + a[1]) + (a[2] + a[3]);
        }
        if !total.is_finite() {
            if let Some((index, &v)) = y.iter().enumerate().find(|(_, v)| !f(**v).is_finite()) {
                return Err(AnalysisError::NonFinite { index, value: f(v) });
            }
            return Err(AnalysisError::BadOption(
                "the sample sum overflows f64; rescale the data".into(),
            ));
        }
        if y.len() < 2 {
            return Err(AnalysisError::TooShort {
                n: y.len(),
                needed: 2,
            });
        }
        let mean = total / y.len() as f64;
        // Pass 2: cumulative sum of the centred samples.
        let mut theta = Vec::with_capacity(y.len() + 1);
        theta.push(0.0);
        let mut acc = 0.0;
        theta.extend(y.iter().map(|&v| {
            acc += f(v) - mean;
            acc
        }));
        Ok(Theta {
            phase: Phase::F64(theta),
            dt,
            scale,
        })
    }

    /// Exact θ from integer codes; physical rate = `scale · code`.
    pub fn from_codes(codes: &[i64], dt: f64, scale: f64) -> Result<Self, AnalysisError> {
        let mut b = ThetaBuilder::i64(rounded_mean(codes), dt, scale, codes.len())?;
        for &c in codes {
            b.push_i64(c)?;
        }
        b.finish()
    }

    /// Number of rate samples N (θ has N+1 points).
    pub fn len_rate(&self) -> usize {
        match &self.phase {
            Phase::F64(v) => v.len() - 1,
            Phase::I64(v) => v.len() - 1,
        }
    }
    /// Sample period, s.
    pub fn dt(&self) -> f64 {
        self.dt
    }
    /// Rate units per stored unit.
    pub fn scale(&self) -> f64 {
        self.scale
    }
    /// The stored angle points.
    pub fn phase(&self) -> &Phase {
        &self.phase
    }
    /// True for the exact integer path.
    pub fn is_exact(&self) -> bool {
        matches!(self.phase, Phase::I64(_))
    }
    /// The stored angle and the scale, for the exact power-of-two rescaling in `pow2`.
    pub(super) fn parts_mut(&mut self) -> (&mut Phase, &mut f64) {
        (&mut self.phase, &mut self.scale)
    }
}

/// Mean of integer codes rounded to an integer, exact (i128 sum).
pub fn rounded_mean(codes: &[i64]) -> i64 {
    if codes.is_empty() {
        return 0;
    }
    let s: i128 = codes.iter().map(|&c| i128::from(c)).sum();
    let n = codes.len() as i128;
    // Round half away from zero; the offset only has to be near the mean.
    let q = (2 * s + s.signum() * n) / (2 * n);
    q as i64
}
