//! Causal Ṫ estimator from a measured temperature, `no_std`, fixed-size state
//! (choice from math-reference §4.3).
//!
//! 1. Block-average the measured temperature over `block` samples (≈ 1 s): this removes the
//!    sensor noise at the gyro rate (never differentiate at the gyro rate: at 1 kHz a first
//!    difference of 0.01 K noise is 14 K/s).
//! 2. Least-squares slope over the last `L` block means (≈ 120 s), a one-sided (causal)
//!    regression held in a ring buffer of at most [`MAX_WINDOW`] values.
//!
//! Delay: the slope of a causal window estimates Ṫ at the window centre, ≈ `L·Δ/2` behind the
//! newest sample (Δ = block length in s; ≈ 60 s for 120 × 1 s); a constant ramp has no error,
//! a curved profile an error ≈ T̈·LΔ/2. Noise (white sensor noise σ_T per sample):
//! `σ_Ṫ = (σ_T/√block)·√(12/(L(L²−1)))/Δ`, e.g. σ_T = 0.01 K at 100 Hz, L = 120, Δ = 1 s:
//! 2.6e-6 K/s = 1.6e-4 K/min. Until the window is full the estimate is 0 and `ready()` is false.

use crate::kernel::error::KernelError;

/// Largest regression window (block means) the fixed buffer holds.
pub const MAX_WINDOW: usize = 256;

/// Estimator settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TdotConfig {
    /// Block-average length, s (rounded to a whole number of samples, at least 1).
    pub block_s: f64,
    /// Regression window in blocks, 2..=MAX_WINDOW.
    pub window_blocks: usize,
}

impl Default for TdotConfig {
    fn default() -> Self {
        Self {
            block_s: 1.0,
            window_blocks: 120,
        }
    }
}

/// Causal Ṫ estimator: block means of the temperature and the least-squares slope over the last blocks.
#[derive(Debug, Clone)]
pub struct TdotEstimator {
    block: u32,
    in_block: u32,
    sum: f64,
    buf: [f64; MAX_WINDOW],
    window: usize,
    head: usize,
    filled: usize,
    /// `12 / (L(L²−1)Δ)`: the LS slope normalisation.
    norm: f64,
    estimate: f64,
}

impl TdotEstimator {
    /// The estimator of `cfg` at sample period `dt`; errors name the unusable setting.
    pub fn new(cfg: TdotConfig, dt: f64) -> Result<Self, KernelError> {
        crate::kernel::gm::check_dt(dt)?;
        if !(cfg.block_s > 0.0 && cfg.block_s.is_finite()) {
            return Err(KernelError::NotPositive("Tdot block length"));
        }
        if !(2..=MAX_WINDOW).contains(&cfg.window_blocks) {
            return Err(KernelError::OutOfRange(
                "Tdot window must hold 2..=256 blocks",
            ));
        }
        let samples = libm::round(cfg.block_s / dt);
        if !(samples <= u32::MAX as f64) {
            return Err(KernelError::OutOfRange(
                "Tdot block too long for the sample period",
            ));
        }
        let block = (samples as u32).max(1);
        let l = cfg.window_blocks as f64;
        let delta = block as f64 * dt;
        Ok(Self {
            block,
            in_block: 0,
            sum: 0.0,
            buf: [0.0; MAX_WINDOW],
            window: cfg.window_blocks,
            head: 0,
            filled: 0,
            norm: 12.0 / (l * (l * l - 1.0) * delta),
            estimate: 0.0,
        })
    }

    /// True once the regression window is full.
    pub fn ready(&self) -> bool {
        self.filled == self.window
    }

    /// Feed one measured temperature (K); returns the current Ṫ estimate (K/s), updated at
    /// the end of each block.
    pub fn push(&mut self, temp_k: f64) -> f64 {
        self.sum += temp_k;
        self.in_block += 1;
        if self.in_block == self.block {
            let mean = self.sum / self.block as f64;
            self.sum = 0.0;
            self.in_block = 0;
            self.buf[self.head] = mean;
            self.head = (self.head + 1) % self.window;
            self.filled = (self.filled + 1).min(self.window);
            if self.ready() {
                self.estimate = self.slope(mean);
            }
        }
        self.estimate
    }

    /// LS slope over the full window; values are taken relative to the newest mean so the
    /// weighted sum does not carry ~300 K magnitudes.
    fn slope(&self, newest: f64) -> f64 {
        let c = (self.window as f64 - 1.0) * 0.5;
        let mut acc = 0.0;
        for i in 0..self.window {
            // Oldest value sits at `head` once the ring is full.
            let v = self.buf[(self.head + i) % self.window];
            acc += (i as f64 - c) * (v - newest);
        }
        acc * self.norm
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_slope_is_exact_after_warmup() {
        let dt = 0.01;
        let r = 1.0 / 60.0;
        let mut est = TdotEstimator::new(TdotConfig::default(), dt).unwrap();
        let mut last = 0.0;
        for k in 0..20_000u32 {
            last = est.push(250.0 + r * (k as f64 * dt));
            if k < 120 * 100 - 1 {
                assert!(!est.ready());
                assert_eq!(last, 0.0);
            }
        }
        assert!(est.ready());
        assert!((last - r).abs() < 1e-10, "{last}");
    }

    #[test]
    fn bad_configs_are_errors() {
        assert!(
            TdotEstimator::new(
                TdotConfig {
                    block_s: 1.0,
                    window_blocks: 1
                },
                0.01
            )
            .is_err()
        );
        assert!(
            TdotEstimator::new(
                TdotConfig {
                    block_s: 1.0,
                    window_blocks: 257
                },
                0.01
            )
            .is_err()
        );
        assert!(
            TdotEstimator::new(
                TdotConfig {
                    block_s: f64::NAN,
                    window_blocks: 10
                },
                0.01
            )
            .is_err()
        );
        assert!(
            TdotEstimator::new(
                TdotConfig {
                    block_s: 1e300,
                    window_blocks: 10
                },
                1e-300
            )
            .is_err()
        );
    }
}
