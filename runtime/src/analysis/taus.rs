//! τ sets (math-reference §2.3) resolved to averaging factors m.

use std::vec::Vec;

use super::error::AnalysisError;
use super::estimators::{Kind, max_m, terms};
use super::theta::Theta;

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

/// Terms the estimator sums at averaging factor `m` on N rate samples (estimators.rs:
/// OADEV N − 2m, OHDEV N − 3m, ADEV N/m, MDEV two passes over N − 3m, TOTDEV N with the
/// reflections).
fn terms_at(kind: Kind, n: f64, m: f64) -> f64 {
    let t = match kind {
        Kind::Oadev => n - 2.0 * m,
        Kind::Ohdev => n - 3.0 * m,
        Kind::Adev => n / m,
        Kind::Mdev => 2.0 * (n - 3.0 * m),
        Kind::Totdev => n,
    };
    t.max(0.0)
}

/// Σ over m = 1..=L of [`terms_at`], in closed form (so `--taus all` is estimated before the
/// list 1..=L is allocated) — the same cost model as an explicit list of every m.
fn terms_up_to(kind: Kind, n: f64, l: f64) -> f64 {
    let s1 = l * (l + 1.0) / 2.0; // Σ m
    let t = match kind {
        Kind::Oadev => n * l - 2.0 * s1,
        Kind::Ohdev => n * l - 3.0 * s1,
        // Σ 1/m ≤ ln L + 1: an upper bound, so the estimate never undercounts.
        Kind::Adev => n * (l.ln() + 1.0),
        Kind::Mdev => 2.0 * (n * l - 3.0 * s1),
        Kind::Totdev => n * l,
    };
    t.max(0.0)
}

/// Estimated seconds to evaluate `ms` on N samples (Σ terms × 1.6 ns).
pub fn estimated_seconds(kind: Kind, n_rate: usize, ms: &[usize]) -> f64 {
    let n = n_rate as f64;
    let terms: f64 = ms.iter().map(|&m| terms_at(kind, n, m as f64)).sum();
    terms * NS_PER_TERM * 1e-9
}

/// Refuse evaluating `ms` when it is estimated to take more than [`ALL_TAUS_LIMIT_S`]: every
/// τ set gets the guard `--taus all` has (the CLI's `--force` skips this check).
pub fn check_time(kind: Kind, n_rate: usize, ms: &[usize]) -> Result<(), AnalysisError> {
    let est = estimated_seconds(kind, n_rate, ms);
    if est > ALL_TAUS_LIMIT_S {
        return Err(AnalysisError::TooSlow {
            estimated_s: est,
            limit_s: ALL_TAUS_LIMIT_S,
        });
    }
    Ok(())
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
            // Estimate before allocating 1..limit (which could itself be huge), with the
            // cost model of every other τ set ([`estimated_seconds`]).
            let est = terms_up_to(kind, n_rate as f64, limit as f64) * NS_PER_TERM * 1e-9;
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

/// [`resolve_taus`] for a record that may have gaps: τ is bounded by the longest contiguous
/// segment, and the generated sets (octave, decade, all) stop before the first τ at which
/// fewer than half of the differences of a gap-free record of the same length survive (there
/// the estimate rests on a few segments; an explicit list still gets it).
pub fn resolve_taus_for(
    set: &TauSet,
    theta: &Theta,
    kind: Kind,
) -> Result<Vec<usize>, AnalysisError> {
    let ms = resolve_taus(set, theta.longest_segment(), theta.dt(), kind)?;
    if theta.gaps().is_empty() || matches!(set, TauSet::Seconds(_) | TauSet::Factors(_)) {
        return Ok(ms);
    }
    let nx = theta.len_rate() + 1;
    let kept = |m: usize| -> usize { theta.segments().map(|r| terms(kind, r.len() + 1, m)).sum() };
    Ok(ms
        .into_iter()
        .take_while(|&m| 2 * kept(m) >= terms(kind, nx, m))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--taus all` is estimated (in closed form) no lower than the explicit list of every m,
    /// so it stays under the limit it states; for every estimator.
    #[test]
    fn all_taus_estimate_is_the_list_estimate() {
        for kind in [
            Kind::Oadev,
            Kind::Adev,
            Kind::Mdev,
            Kind::Ohdev,
            Kind::Totdev,
        ] {
            for n in [10usize, 101, 1000, 54_321] {
                let l = max_m(kind, n);
                let ms: Vec<usize> = (1..=l).collect();
                let list = estimated_seconds(kind, n, &ms);
                let all = terms_up_to(kind, n as f64, l as f64) * NS_PER_TERM * 1e-9;
                assert!(
                    all >= list * (1.0 - 1e-12),
                    "{kind:?} N={n}: {all} < {list}"
                );
                if kind != Kind::Adev {
                    assert!(
                        (all - list).abs() <= 1e-9 * list,
                        "{kind:?} N={n}: {all} vs {list}"
                    );
                } else {
                    assert!(all <= 1.5 * list + 1e-12, "{kind:?} N={n}: {all} vs {list}");
                }
            }
        }
    }

    /// An explicit list gets the same refusal as `all`: 20,000 τ on 8.64 M samples (issue 15
    /// item 8, hours there) is estimated beyond the limit and refused.
    #[test]
    fn every_tau_set_gets_the_time_estimate() {
        let n = 8_640_000;
        let ms: Vec<usize> = (1..=20_000).map(|i| i * 100).collect();
        match check_time(Kind::Oadev, n, &ms) {
            Err(AnalysisError::TooSlow { estimated_s, .. }) => {
                assert!(estimated_s > ALL_TAUS_LIMIT_S, "{estimated_s}");
            }
            other => panic!("{other:?}"),
        }
        assert!(check_time(Kind::Oadev, n, &[1, 2, 4, 8]).is_ok());
    }
}
