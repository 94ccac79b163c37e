//! τ sets (math-reference §2.3) resolved to averaging factors m.

use std::vec::Vec;

use super::error::AnalysisError;
use super::estimators::{Kind, max_m};

/// Refuse a τ set whose estimated run time exceeds this (seconds).
pub const ALL_TAUS_LIMIT_S: f64 = 60.0;

/// Cost of one sample-term of an overlapping sum on the reference machine (math-ref §6:
/// 1.55–1.67 ns measured), used only for the refusal estimate.
const NS_PER_TERM: f64 = 1.6;

/// Which averaging factors m an analysis evaluates.
#[derive(Debug, Clone, PartialEq)]
pub enum TauSet {
    /// m = 1, 2, 4, … up to the estimator's limit.
    Octave,
    /// m = 1, 2, 4, 10, 20, 40, 100, … (Stable32/allantools decade).
    Decade,
    /// Every m up to the limit (refused when estimated to take more than a minute).
    All,
    /// τ in seconds, each rounded to a whole number of samples.
    Seconds(Vec<f64>),
    /// Averaging factors directly.
    Factors(Vec<usize>),
}

/// Estimated seconds to evaluate `ms` on N samples (Σ terms × 1.6 ns).
pub fn estimated_seconds(kind: Kind, n_rate: usize, ms: &[usize]) -> f64 {
    let n = n_rate as f64;
    let terms: f64 = ms
        .iter()
        .map(|&m| match kind {
            Kind::Adev => n / m as f64,
            Kind::Mdev => 2.0 * n,
            _ => n,
        })
        .sum();
    terms * NS_PER_TERM * 1e-9
}

fn powers_of_two(limit: usize) -> Vec<usize> {
    let mut v = Vec::new();
    let mut m = 1usize;
    while m <= limit {
        v.push(m);
        match m.checked_mul(2) {
            Some(n) => m = n,
            None => break,
        }
    }
    v
}

fn decade(limit: usize) -> Vec<usize> {
    let mut v = Vec::new();
    let mut d = 1usize;
    'outer: loop {
        for k in [1usize, 2, 4] {
            match d.checked_mul(k) {
                Some(m) if m <= limit => v.push(m),
                _ => break 'outer,
            }
        }
        match d.checked_mul(10) {
            Some(n) => d = n,
            None => break,
        }
    }
    v
}

/// Resolve a τ set to sorted, distinct averaging factors for this record and estimator.
pub fn resolve_taus(
    set: &TauSet,
    n_rate: usize,
    dt: f64,
    kind: Kind,
) -> Result<Vec<usize>, AnalysisError> {
    if !(dt.is_finite() && dt > 0.0) {
        return Err(AnalysisError::BadDt(dt));
    }
    let limit = max_m(kind, n_rate);
    if limit == 0 {
        return Err(AnalysisError::TooShort {
            n: n_rate,
            needed: n_rate + 1,
        });
    }
    let mut ms = match set {
        TauSet::Octave => powers_of_two(limit),
        TauSet::Decade => decade(limit),
        TauSet::All => {
            // Estimate before allocating 1..limit (which could itself be huge).
            let n = n_rate as f64;
            let l = limit as f64;
            // Σ_{m=1}^{L} (N − 2m) = N L − L(L+1); ADEV sums N/m terms, MDEV does ~2 passes.
            let overlapping = n * l - l * (l + 1.0);
            let terms = match kind {
                Kind::Adev => n * (l.ln() + 0.577),
                Kind::Mdev => 2.0 * overlapping,
                _ => overlapping,
            };
            let est = terms * NS_PER_TERM * 1e-9;
            if est > ALL_TAUS_LIMIT_S {
                return Err(AnalysisError::TooSlow {
                    estimated_s: est,
                    limit_s: ALL_TAUS_LIMIT_S,
                });
            }
            (1..=limit).collect()
        }
        TauSet::Seconds(taus) => {
            let mut v = Vec::with_capacity(taus.len());
            for &tau in taus {
                let r = tau / dt;
                if !(tau.is_finite() && tau > 0.0 && r.round() >= 1.0) {
                    return Err(AnalysisError::BadOption(format!(
                        "tau {tau} s is not a positive multiple of the sample period {dt} s"
                    )));
                }
                if r.round() > limit as f64 {
                    return Err(AnalysisError::TauOutOfRange {
                        tau,
                        m: if r < usize::MAX as f64 {
                            r.round() as usize
                        } else {
                            usize::MAX
                        },
                        max_m: limit,
                    });
                }
                v.push(r.round() as usize);
            }
            v
        }
        TauSet::Factors(f) => {
            for &m in f {
                if m == 0 || m > limit {
                    return Err(AnalysisError::TauOutOfRange {
                        tau: m as f64 * dt,
                        m,
                        max_m: limit,
                    });
                }
            }
            f.clone()
        }
    };
    ms.sort_unstable();
    ms.dedup();
    Ok(ms)
}
