//! τ sets (math-reference §2.3) resolved to averaging factors m.

use std::vec::Vec;

use super::error::AnalysisError;
use super::estimators::{Kind, max_m, terms};
use super::theta::Theta;

/// Refuse a τ set whose estimated run time exceeds this (seconds).
pub const ALL_TAUS_LIMIT_S: f64 = 60.0;

/// Wall-clock cost of one sample-term of each estimator's sum, ns, used only for the refusal
/// estimate and the Python Ctrl-C slices. Measured on the shared 2-core project VM, 21 Dec
/// 2026 20:34–20:40 UTC at load average 8.3–9.0 (the slow end: wall ≈ 2× CPU), with
/// `sagnac allan r3e5.npy --rate 100 --kind K --taus all --force` (3e5 white-noise samples,
/// test-profile binary): wall minus the per-τ cost below, over the terms of [`terms_up_to`],
/// gives OADEV 0.35, OHDEV 0.43, MDEV 3.55, TOTDEV 4.6 ns; each rounded up by ≈ 1.3 so a
/// busier machine is still not undercounted. MDEV and TOTDEV run the scalar per-τ loops,
/// not the 16-lane all-τ kernel, hence the tenfold gap. ADEV's N/m strided terms were too few
/// to time apart from the per-τ cost (its whole run fits that cost): it keeps the former
/// single figure, 1.6 ns.
fn ns_per_term(kind: Kind) -> f64 {
    match kind {
        Kind::Oadev => 0.45,
        Kind::Ohdev => 0.55,
        Kind::Adev => 1.6,
        Kind::Mdev => 4.6,
        Kind::Totdev => 6.0,
    }
}

/// Wall-clock cost of one τ beyond its sums (interval, noise identification, output row), ns:
/// the whole ADEV run above, 1.69 s for 150,000 τ, process start and load included, ≤ 11.3 µs
/// per τ, rounded up.
const NS_PER_TAU: f64 = 12_000.0;

/// The run-time model: `terms` summed over `taus` averaging factors.
fn model_seconds(kind: Kind, terms: f64, taus: f64) -> f64 {
    (terms * ns_per_term(kind) + taus * NS_PER_TAU) * 1e-9
}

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

/// Estimated seconds to evaluate `ms` on N samples (Σ terms × the kind's cost per term, plus
/// the cost per τ).
pub fn estimated_seconds(kind: Kind, n_rate: usize, ms: &[usize]) -> f64 {
    let n = n_rate as f64;
    let terms: f64 = ms.iter().map(|&m| terms_at(kind, n, m as f64)).sum();
    model_seconds(kind, terms, ms.len() as f64)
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
            let l = limit as f64;
            let est = model_seconds(kind, terms_up_to(kind, n_rate as f64, l), l);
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
                let all = model_seconds(kind, terms_up_to(kind, n as f64, l as f64), l as f64);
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

    /// An explicit list gets the same refusal as `all`: 40,000 τ on 8.64 M samples (≈ 84 s
    /// by the model) is estimated beyond the limit and refused.
    #[test]
    fn every_tau_set_gets_the_time_estimate() {
        let n = 8_640_000;
        let ms: Vec<usize> = (1..=40_000).map(|i| i * 100).collect();
        match check_time(Kind::Oadev, n, &ms) {
            Err(AnalysisError::TooSlow { estimated_s, .. }) => {
                assert!(estimated_s > ALL_TAUS_LIMIT_S, "{estimated_s}");
            }
            other => panic!("{other:?}"),
        }
        assert!(check_time(Kind::Oadev, n, &[1, 2, 4, 8]).is_ok());
    }

    /// `--taus all` against the measured runs behind [`ns_per_term`]: OADEV on 7e5 samples
    /// (≈ 5.4× the terms of the 3e5 run that took 9.7 s; the limit is ≈ 7.04e5) is accepted, where the former single
    /// 1.6 ns refused it; MDEV on 3e5 samples (108 s measured, 48 s by the former model, so
    /// accepted) and TOTDEV on 3e5 (209 s measured, 72 s by the former model) are refused.
    #[test]
    fn all_taus_refusal_follows_the_measured_runs() {
        let all = |kind, n| resolve_taus(&TauSet::All, n, 0.01, kind).map(|ms| ms.len());
        assert!(all(Kind::Oadev, 700_000).is_ok());
        assert!(matches!(
            all(Kind::Totdev, 300_000),
            Err(AnalysisError::TooSlow { .. })
        ));
        assert!(matches!(
            all(Kind::Mdev, 300_000),
            Err(AnalysisError::TooSlow { .. })
        ));
    }
}
