//! Polynomials evaluated by Horner's rule in a centred variable (dT = T − T_ref, or Ṫ).
//!
//! The operation order is part of the bit-exact contract with generated code: for
//! coefficients `c[0..=d]` (after trimming trailing zeros) the value is
//! `((c[d]·x + c[d-1])·x + …)·x + c[0]`, each step one multiply then one add, no FMA.

/// The coefficients that matter: `c` without its trailing zeros (degree = len − 1).
///
/// An empty slice means the polynomial is identically zero, i.e. the term is absent and
/// the simulator skips it (it does not add 0.0).
pub fn trimmed(c: &[f64]) -> &[f64] {
    let mut n = c.len();
    while n > 0 && c[n - 1] == 0.0 {
        n -= 1;
    }
    &c[..n]
}

/// Horner evaluation of `Σ c[i] xⁱ`, highest power first; `c` empty gives 0.0.
///
/// Callers that need the bit-exact contract pass `trimmed(c)`.
#[inline]
pub fn horner(c: &[f64], x: f64) -> f64 {
    let Some((&last, rest)) = c.split_last() else {
        return 0.0;
    };
    let mut acc = last;
    for &ci in rest.iter().rev() {
        acc = acc * x + ci;
    }
    acc
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn horner_matches_monomials() {
        let c = [0.5, 0.08, -2e-3, 5e-5];
        let x = 7.25;
        let direct = 0.5 + 0.08 * x - 2e-3 * x * x + 5e-5 * x * x * x;
        assert!((horner(&c, x) - direct).abs() < 1e-15);
        assert_eq!(horner(&[], x), 0.0);
        assert_eq!(horner(&[3.0], x), 3.0);
    }

    #[test]
    fn trimming_drops_only_trailing_zeros() {
        assert_eq!(trimmed(&[1.0, 0.0, 2.0, 0.0]), &[1.0, 0.0, 2.0]);
        assert!(trimmed(&[0.0, 0.0]).is_empty());
        assert!(trimmed(&[]).is_empty());
    }
}
