//! Allan-type stability analysis of rate recordings, confidence intervals and noise
//! identification (math-reference §2, §3).
//!
//! Pipeline: rate samples → [`Theta`] (integrated angle, mean removed, f64 or exact i64) →
//! [`allan`] (OADEV/ADEV/MDEV/OHDEV/TOTDEV at a [`TauSet`], with χ² confidence intervals from
//! equivalent degrees of freedom) → [`identify`] (weighted NNLS on the Allan polynomial).
//!
//! Units: whatever the rate samples are in (rad/s, deg/s, V …); τ in seconds. The deviations
//! are in rate units, the identified Q, N, B, K, R in the matching angle/rate units.

mod allan;
mod angle;
pub mod compare;
mod edf;
mod error;
mod estimators;
mod identify;
mod multi;
mod noise_id;
mod point;
mod pow2;
mod taus;
mod theta;

pub use crate::math::chi2::{chi2_cdf, chi2_quantile};
pub use crate::math::nnls::nnls;
pub use allan::{
    AllanOptions, NoiseSpec, ONE_SIGMA, allan, ci_factors, finish_points, noise_alphas,
    totdev_bias_factor,
};
pub use edf::{EdfSpan, edf, edf_greenhall, edf_simple, edf_strided, edf_table5_oadev, edf_totdev};
pub use error::AnalysisError;
pub use estimators::{Kind, RawPoint, deviations, deviations_strided, max_m};
pub use identify::{
    Component, FLOOR_FACTOR, FitPoint, GmTerm, IdentifyOptions, NarrowBand, NoiseFit, POOR_FIT_P,
    Status, Term, fit_points, identify, identify_with, variance_correlation,
};
pub use noise_id::lag1_alpha;
pub use point::{AllanPoint, Alpha};
pub use pow2::{normalize, normalized, unscale_fit, unscale_points};
pub use taus::{
    ALL_TAUS_LIMIT_S, TauSet, check_time, estimated_seconds, resolve_taus, resolve_taus_for,
};
pub use theta::{Phase, RateMean, Theta, ThetaBuilder, rounded_mean};

/// Peak memory of an analysis per rate sample, bytes: θ (8 B, f64 or i64) and as much again
/// for a normalised copy ([`normalized`]) when the data lie near the f64 limits. The CLI
/// refuses a recording whose count times this exceeds its memory budget.
pub const BYTES_PER_SAMPLE: u64 = 16;
