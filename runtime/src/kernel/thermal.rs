//! Scale factor and bias versus temperature and its rate (paper eq. 7–8).
//!
//! ```text
//! S = S0 · (1 + s_on) · (1 + ΔS_T(dT)) · (1 + ΔS_Ṫ(Ṫ))      multiplied left to right
//! b = b_on + b_T(dT) + b_Ṫ(Ṫ)                                  added left to right
//! ```
//!
//! `dT = T − T_ref`. Each polynomial is evaluated by [`crate::kernel::poly::horner`] over its
//! trimmed coefficients; an all-zero polynomial is absent and its factor or summand is skipped
//! (not multiplied by 1.0 or added as 0.0), so generated code that omits it is bit-identical.

use crate::kernel::poly::{horner, trimmed};

/// A polynomial of degree < N, stored with its effective length (trailing zeros trimmed).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Poly<const N: usize> {
    /// Coefficients, lowest power first.
    pub c: [f64; N],
    /// Number of coefficients in use (trailing zeros trimmed).
    pub len: usize,
}

impl<const N: usize> Poly<N> {
    /// The polynomial with coefficients `c` (trailing zeros trimmed).
    pub fn new(c: [f64; N]) -> Self {
        let len = trimmed(&c).len();
        Self { c, len }
    }

    /// `None` when the polynomial is identically zero (the term is absent).
    #[inline(always)]
    pub fn eval(&self, x: f64) -> Option<f64> {
        if self.len == 0 {
            None
        } else {
            Some(horner(&self.c[..self.len], x))
        }
    }
}

/// The thermal coefficients of eq. 7–8, in SI (rad/s, relative; per K, per K/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ThermalCoeffs {
    /// Reference temperature T_ref, K.
    pub t_ref_k: f64,
    /// Bias b_T(dT), rad/s per K^i.
    pub bias_t: Poly<4>,
    /// Bias b_Ṫ(Ṫ), rad/s per (K/s)^i.
    pub bias_tdot: Poly<2>,
    /// Relative scale-factor change ΔS_T(dT) per K^i.
    pub sf_t: Poly<4>,
    /// Relative scale-factor change ΔS_Ṫ(Ṫ) per (K/s)^i.
    pub sf_tdot: Poly<2>,
}

impl ThermalCoeffs {
    /// Coefficients from the model's arrays (lowest power first).
    pub fn new(
        t_ref_k: f64,
        bias_t: [f64; 4],
        bias_tdot: [f64; 2],
        sf_t: [f64; 4],
        sf_tdot: [f64; 2],
    ) -> Self {
        Self {
            t_ref_k,
            bias_t: Poly::new(bias_t),
            bias_tdot: Poly::new(bias_tdot),
            sf_t: Poly::new(sf_t),
            sf_tdot: Poly::new(sf_tdot),
        }
    }

    /// The model has a Ṫ term (b_Ṫ or ΔS_Ṫ not identically zero), so Ṫ must be estimated.
    pub fn uses_tdot(&self) -> bool {
        self.bias_tdot.len > 0 || self.sf_tdot.len > 0
    }

    /// `s · (1 + ΔS_T(dT)) · (1 + ΔS_Ṫ(Ṫ))`, absent factors skipped.
    #[inline(always)]
    pub fn scale(&self, mut s: f64, dt_k: f64, tdot: f64) -> f64 {
        if let Some(d) = self.sf_t.eval(dt_k) {
            s *= 1.0 + d;
        }
        if let Some(d) = self.sf_tdot.eval(tdot) {
            s *= 1.0 + d;
        }
        s
    }

    /// `acc + b_T(dT) + b_Ṫ(Ṫ)` (rad/s), absent summands skipped; `None` if nothing is present.
    #[inline(always)]
    pub fn bias(&self, acc: Option<f64>, dt_k: f64, tdot: f64) -> Option<f64> {
        let acc = add(acc, self.bias_t.eval(dt_k));
        add(acc, self.bias_tdot.eval(tdot))
    }
}

/// Left-fold addition of optional terms: absent terms are skipped, never added as 0.0.
#[inline(always)]
pub fn add(acc: Option<f64>, term: Option<f64>) -> Option<f64> {
    match (acc, term) {
        (Some(a), Some(t)) => Some(a + t),
        (None, t) => t,
        (a, None) => a,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn absent_terms_are_skipped() {
        let th = ThermalCoeffs::new(298.15, [0.0; 4], [0.0; 2], [0.0; 4], [0.0; 2]);
        assert_eq!(th.bias(None, 3.0, 0.1), None);
        assert_eq!(th.scale(0.4, 3.0, 0.1), 0.4);
        let th = ThermalCoeffs::new(
            298.15,
            [1.0, 2.0, 0.0, 0.0],
            [0.0, 3.0],
            [1e-3, 0.0, 0.0, 0.0],
            [0.0; 2],
        );
        assert_eq!(th.bias_t.len, 2);
        assert_eq!(
            th.bias(Some(0.5), 2.0, 1.0),
            Some(0.5 + (2.0 * 2.0 + 1.0) + 3.0 * 1.0)
        );
        assert_eq!(th.scale(2.0, 7.0, 1.0), 2.0 * (1.0 + 1e-3));
    }
}
