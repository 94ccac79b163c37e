//! The digital chain's derived constants: the decimation filter's taps and the decimation
//! factor of a sample period. The simulator, the compiler's checks and generated code all
//! take them from here, so they agree bit for bit.

use std::format;
use std::vec;
use std::vec::Vec;

use super::types::{Decimation, Digital};
use super::validate::SimError;

/// Most taps a decimation filter may have (each costs a multiply-add per output sample).
pub const MAX_TAPS: usize = 1 << 16;

pub use crate::kernel::digital::MAX_DECIMATION;

impl Decimation {
    /// The filter's taps, newest input first, summing to 1.
    ///
    /// A CIC's taps are the `order`-fold convolution of `length` ones — whole numbers, exact
    /// in f64 below 2^53 — divided once by `length^order`, so they are the exact
    /// coefficients rounded once.
    pub fn taps(&self) -> Vec<f64> {
        match self {
            Decimation::MovingAverage { length } => {
                vec![1.0 / f64::from(*length); *length as usize]
            }
            Decimation::Cic { order, length } => {
                let mut h = vec![1.0];
                for _ in 0..*order {
                    let mut next = vec![0.0; h.len() + *length as usize - 1];
                    for (i, x) in h.iter().enumerate() {
                        for y in &mut next[i..i + *length as usize] {
                            *y += x;
                        }
                    }
                    h = next;
                }
                let norm = f64::from(*length).powi(*order as i32);
                h.iter().map(|x| x / norm).collect()
            }
            Decimation::Fir { taps } => taps.clone(),
        }
    }

    /// Number of taps, without building them (for the size checks).
    pub fn len(&self) -> u64 {
        match self {
            Decimation::MovingAverage { length } => u64::from(*length),
            Decimation::Cic { order, length } => {
                u64::from(*order) * (u64::from(*length).max(1) - 1) + 1
            }
            Decimation::Fir { taps } => taps.len() as u64,
        }
    }

    /// Never: every filter has at least one tap once validated (clippy's `len` pair).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Why the filter cannot be used, if it cannot.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |m: String| Err(SimError::Invalid(m));
        match self {
            Decimation::MovingAverage { length } if *length == 0 => {
                return bad("a moving average needs a length of at least 1".into());
            }
            Decimation::Cic { order, length } if *order == 0 || *length == 0 => {
                return bad("a CIC filter needs an order and a length of at least 1".into());
            }
            Decimation::Cic { order, length }
                if f64::from(*length).powi(*order as i32) >= 2f64.powi(53) =>
            {
                return bad(format!(
                    "a CIC of order {order} and length {length} has a gain length^order beyond 2^53"
                ));
            }
            Decimation::Fir { taps } => {
                if taps.iter().any(|t| !t.is_finite()) {
                    return bad("FIR taps must be finite".into());
                }
                let sum: f64 = taps.iter().sum();
                if !((sum - 1.0).abs() <= 1e-9) {
                    return bad(format!(
                        "FIR taps sum to {sum}; a decimation filter needs unit DC gain (divide them by their sum)"
                    ));
                }
            }
            _ => {}
        }
        let n = self.len();
        if n == 0 || n > MAX_TAPS as u64 {
            return bad(format!(
                "a decimation filter of {n} taps is outside 1 ..= {MAX_TAPS}"
            ));
        }
        Ok(())
    }
}

/// Internal samples per output sample at output period `dt`: `internal_rate · dt`, which must
/// be a whole number (within 1e-9) in `1 ..= MAX_DECIMATION`; 1 without an internal rate.
pub fn decimation_factor(d: &Digital, dt: f64) -> Result<u32, SimError> {
    d.decimation_factor(dt)
}

impl Digital {
    /// [`decimation_factor`] of this output.
    pub fn decimation_factor(&self, dt: f64) -> Result<u32, SimError> {
        decimation_factor_of(self, dt)
    }
}

fn decimation_factor_of(d: &Digital, dt: f64) -> Result<u32, SimError> {
    let Some(fs) = d.internal_rate_hz else {
        return Ok(1);
    };
    crate::kernel::digital::decimation_factor(fs, dt).map_err(|e| {
        SimError::Invalid(format!(
            "{e}: {} Hz is not {fs} Hz divided by a whole number 1 ..= {MAX_DECIMATION}",
            1.0 / dt
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cic_taps_are_a_convolution_of_boxcars() {
        let t = Decimation::Cic {
            order: 2,
            length: 3,
        }
        .taps();
        let want = [1.0, 2.0, 3.0, 2.0, 1.0].map(|x| x / 9.0);
        assert_eq!(t, want);
        assert_eq!(
            Decimation::Cic {
                order: 3,
                length: 4
            }
            .len(),
            10
        );
        assert_eq!(
            Decimation::MovingAverage { length: 4 }.taps(),
            vec![0.25; 4]
        );
    }

    #[test]
    fn decimation_factor_must_be_whole() {
        use crate::model::DigitalQuantity;
        let d = |fs| Digital {
            quantity: DigitalQuantity::Rate,
            register_bits: None,
            internal_rate_hz: Some(fs),
            decimation: None,
        };
        assert_eq!(decimation_factor(&d(5000.0), 1e-3), Ok(5));
        assert_eq!(decimation_factor(&d(819.2), 1.0 / 204.8), Ok(4));
        assert!(decimation_factor(&d(5000.0), 1.0 / 3000.0).is_err());
        assert!(decimation_factor(&d(500.0), 1e-3).is_err());
        assert!(
            Decimation::Fir {
                taps: vec![0.5, 0.6]
            }
            .validate()
            .is_err()
        );
    }
}
