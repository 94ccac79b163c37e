//! The result types shared by the estimators, the EDFs and the identification.

/// Power-law noise exponent α of the rate ("frequency") PSD, S_y(f) ∝ f^α:
/// 2 white angle (Q), 1 flicker angle, 0 white rate (ARW), −1 flicker rate (B), −2 random-walk
/// rate (K). Used to pick the EDF formula and the TOTDEV bias correction.
pub type Alpha = i32;

/// One τ of an Allan-type analysis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AllanPoint {
    /// Averaging time, s (`m · dt`).
    pub tau: f64,
    /// Averaging factor (samples per τ).
    pub m: usize,
    /// Number of terms summed (as Stable32 counts them).
    pub n: usize,
    /// The estimator's variance as defined (TOTDEV: without bias correction).
    pub var: f64,
    /// The reported deviation (TOTDEV with the bias correction if it was asked for).
    pub dev: f64,
    /// Confidence interval of the deviation at the requested level.
    pub dev_lo: f64,
    /// Upper end of that interval.
    pub dev_hi: f64,
    /// Equivalent degrees of freedom used for the interval.
    pub edf: f64,
    /// Noise exponent used for the EDF (and the TOTDEV bias correction).
    pub alpha: Alpha,
}
