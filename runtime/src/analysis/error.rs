//! Errors of the analysis: all user-reachable failures are values, never panics.

use std::fmt;
use std::string::String;

/// An analysis that cannot run on its input or options (Display: the message for the user).
#[derive(Debug, Clone, PartialEq)]
pub enum AnalysisError {
    /// A NaN or infinite sample; the index is 0-based in the rate record.
    NonFinite {
        /// 0-based sample index.
        index: usize,
        /// The offending value.
        value: f64,
    },
    /// Fewer samples than the analysis needs.
    TooShort {
        /// Samples given.
        n: usize,
        /// Samples needed.
        needed: usize,
    },
    /// Sample period not finite and positive.
    BadDt(f64),
    /// A τ that cannot be evaluated for this record and estimator.
    TauOutOfRange {
        /// The τ asked for, s.
        tau: f64,
        /// Its averaging factor.
        m: usize,
        /// The largest averaging factor this record allows.
        max_m: usize,
    },
    /// `--taus all` (or a huge list) would take too long; the estimate is in seconds.
    TooSlow {
        /// Estimated run time, s.
        estimated_s: f64,
        /// The limit, s.
        limit_s: f64,
    },
    /// The integer path would overflow i64; use the f64 path (or rescale).
    IntegerOverflow {
        /// 0-based sample index where the angle leaves the safe range.
        index: usize,
    },
    /// An option out of its domain.
    BadOption(String),
    /// Identification cannot run on this input.
    Fit(String),
}

impl fmt::Display for AnalysisError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AnalysisError::NonFinite { index, value } => write!(
                f,
                "sample {index} is {value}; gaps and NaN are not allowed (split the record)"
            ),
            AnalysisError::TooShort { n, needed } => {
                write!(f, "record has {n} samples, at least {needed} are needed")
            }
            AnalysisError::BadDt(dt) => {
                write!(
                    f,
                    "sample period must be finite and > 0, got {}",
                    short(*dt)
                )
            }
            AnalysisError::TauOutOfRange { tau, m, max_m } => write!(
                f,
                "tau {} s (m = {m}) is beyond this record: the largest m is {max_m}",
                short(*tau)
            ),
            AnalysisError::TooSlow {
                estimated_s,
                limit_s,
            } => write!(
                f,
                "refused: this tau set would take about {} (limit {limit_s:.0} s); use octave, decade or a list",
                human_seconds(*estimated_s)
            ),
            AnalysisError::IntegerOverflow { index } => write!(
                f,
                "integer angle sum would overflow the exact i64 path at sample {index}"
            ),
            AnalysisError::BadOption(s) => write!(f, "{s}"),
            AnalysisError::Fit(s) => write!(f, "noise identification: {s}"),
        }
    }
}

impl std::error::Error for AnalysisError {}

/// A number as Rust prints it inside [1e-4, 1e7), in exponent form outside (never 300 digits).
fn short(x: f64) -> String {
    if x == 0.0 || !x.is_finite() || (1e-4..1e7).contains(&x.abs()) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn human_seconds(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else if s < 2.0 * 86400.0 {
        format!("{:.1} h", s / 3600.0)
    } else {
        format!("{:.0} days", s / 86400.0)
    }
}
