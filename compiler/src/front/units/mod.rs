//! Units and dimensions: a small run-time checker with rational exponents.
//!
//! Base dimensions are angle, time, temperature and voltage; angle is a base dimension so
//! that `deg/h` (angle/time) can never be confused with `Hz` (1/time). SI base units are
//! rad, s, K and V. Unit *expressions* (`deg/sqrt(h)`, `mV/(deg/s)`) are parsed by
//! `expr::parse_unit`; this module holds the algebra, the unit table and printing.
//!
//! Printing convention (used everywhere, and parseable back): factors with positive
//! exponents joined by `·`, then each factor with a negative exponent after a `/`; an
//! integer exponent is written `^2`, a fractional one `^(1/2)`. When there is no positive
//! factor the negative exponents are written out: `s^-1`, `time^-1`.

use std::collections::BTreeMap;
use std::fmt;

mod dimension;
mod rational;
mod table;
#[cfg(test)]
mod tests;

pub use dimension::{BaseDim, Dimension};
pub use rational::Rational;
use rational::write_product;
pub use table::{Atom, Prefix, UNITS, UnitDef, UnknownUnit};

/// Offset of the Celsius scale: `T[K] = T[degC] + 273.15`.
pub const CELSIUS_OFFSET: f64 = 273.15;

/// Largest numerator or denominator accepted in a written exponent. Keeps every exponent
/// arithmetic far from `i32` overflow in practice; the algebra is checked anyway.
pub const MAX_EXPONENT: i32 = 1000;

/// Why a unit operation failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnitOpError {
    /// degC (affine) combined with something: only a lone `degC` is allowed.
    Affine,
    /// An exponent overflowed.
    Overflow,
    /// The SI conversion factor over- or underflowed.
    NotFinite,
}

/// A unit: a product of atoms with rational exponents, its SI factor and dimension.
///
/// `si = value * factor + offset`; `offset` is non-zero only for the lone affine `degC`.
/// Terms are kept merged and sorted, so two spellings of the same product (`deg/h/h`,
/// `deg·h^-2`) are equal, and printing is canonical.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    terms: BTreeMap<Atom, Rational>,
    factor: f64,
    offset: f64,
    dim: Dimension,
}

impl Unit {
    /// The empty product: dimensionless, factor 1.
    pub fn one() -> Unit {
        Unit {
            terms: BTreeMap::new(),
            factor: 1.0,
            offset: 0.0,
            dim: Dimension::DIMENSIONLESS,
        }
    }

    /// The atom to the first power.
    pub fn from_atom(a: Atom) -> Unit {
        let mut terms = BTreeMap::new();
        terms.insert(a, Rational::ONE);
        Unit {
            terms,
            factor: a.factor(),
            offset: if a.is_affine() { CELSIUS_OFFSET } else { 0.0 },
            dim: a.def().dim,
        }
    }

    /// The SI unit of a dimension (factor 1), e.g. rad·s^(-1/2).
    pub fn si(dim: Dimension) -> Unit {
        let mut terms = BTreeMap::new();
        for b in BaseDim::ALL {
            let e = dim.exponent(b);
            if !e.is_zero() {
                let atom = Atom::lookup(b.si_symbol()).expect("SI symbols are in the table");
                terms.insert(atom, e);
            }
        }
        Unit {
            terms,
            factor: 1.0,
            offset: 0.0,
            dim,
        }
    }

    /// Builds a unit from (atom, exponent) terms; repeated atoms are merged.
    pub fn from_terms(
        terms: impl IntoIterator<Item = (Atom, Rational)>,
    ) -> Result<Unit, UnitOpError> {
        let mut map: BTreeMap<Atom, Rational> = BTreeMap::new();
        for (a, e) in terms {
            let slot = map.entry(a).or_insert(Rational::ZERO);
            *slot = slot.checked_add(e).ok_or(UnitOpError::Overflow)?;
        }
        Unit::from_map(map)
    }

    fn from_map(mut terms: BTreeMap<Atom, Rational>) -> Result<Unit, UnitOpError> {
        terms.retain(|_, e| !e.is_zero());
        if terms.keys().any(Atom::is_affine) {
            return match terms.iter().next() {
                Some((a, e)) if terms.len() == 1 && *e == Rational::ONE => Ok(Unit::from_atom(*a)),
                _ => Err(UnitOpError::Affine),
            };
        }
        let mut factor = 1.0;
        let mut dim = Dimension::DIMENSIONLESS;
        for (a, e) in &terms {
            factor *= pow_rational(a.factor(), *e);
            dim = dim
                .checked_mul(&a.def().dim.checked_pow(*e).ok_or(UnitOpError::Overflow)?)
                .ok_or(UnitOpError::Overflow)?;
        }
        if !factor.is_finite() || factor == 0.0 {
            return Err(UnitOpError::NotFinite);
        }
        Ok(Unit {
            terms,
            factor,
            offset: 0.0,
            dim,
        })
    }

    /// Multiply a value in this unit by this (then add [`Unit::offset`]) to get SI.
    pub fn factor(&self) -> f64 {
        self.factor
    }

    /// The SI offset: 273.15 for `degC`, else 0.
    pub fn offset(&self) -> f64 {
        self.offset
    }

    /// The unit's dimension.
    pub fn dim(&self) -> Dimension {
        self.dim
    }

    /// True for the lone affine unit `degC`.
    pub fn is_affine(&self) -> bool {
        self.offset != 0.0
    }

    /// Atoms and their exponents, in canonical order.
    pub fn terms(&self) -> impl Iterator<Item = (Atom, Rational)> + '_ {
        self.terms.iter().map(|(a, e)| (*a, *e))
    }

    /// A value in this unit, converted to SI.
    pub fn to_si(&self, value: f64) -> f64 {
        value * self.factor + self.offset
    }

    /// An SI value expressed in this unit.
    pub fn from_si(&self, si: f64) -> f64 {
        (si - self.offset) / self.factor
    }

    /// The product unit; affine units cannot be multiplied.
    pub fn checked_mul(&self, o: &Unit) -> Result<Unit, UnitOpError> {
        if self.is_affine() || o.is_affine() {
            return Err(UnitOpError::Affine);
        }
        Unit::from_terms(self.terms().chain(o.terms()))
    }

    /// The quotient unit; affine units cannot be divided.
    pub fn checked_div(&self, o: &Unit) -> Result<Unit, UnitOpError> {
        if self.is_affine() || o.is_affine() {
            return Err(UnitOpError::Affine);
        }
        let inv = o
            .terms()
            .map(|(a, e)| e.checked_neg().map(|e| (a, e)))
            .collect::<Option<Vec<_>>>()
            .ok_or(UnitOpError::Overflow)?;
        Unit::from_terms(self.terms().chain(inv))
    }

    /// The unit raised to `p`; affine units cannot be raised.
    pub fn checked_pow(&self, p: Rational) -> Result<Unit, UnitOpError> {
        if self.is_affine() {
            return Err(UnitOpError::Affine);
        }
        let terms = self
            .terms()
            .map(|(a, e)| e.checked_mul(p).map(|e| (a, e)))
            .collect::<Option<Vec<_>>>()
            .ok_or(UnitOpError::Overflow)?;
        Unit::from_terms(terms)
    }
}

/// `x^e`, exact paths for integer and half-integer exponents (the common cases), so that
/// e.g. `h^(-1/2)` is `1/60` correctly rounded.
pub fn pow_rational(x: f64, e: Rational) -> f64 {
    match e.den() {
        1 => x.powi(e.num()),
        2 => x.sqrt().powi(e.num()),
        _ => x.powf(e.to_f64()),
    }
}

impl fmt::Display for Unit {
    /// Canonical form, e.g. `mV·s/deg`, `deg/h^(1/2)`; `1` for the empty product.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<(String, Rational)> = self.terms().map(|(a, e)| (a.symbol(), e)).collect();
        let factors: Vec<(&str, Rational)> = names.iter().map(|(n, e)| (n.as_str(), *e)).collect();
        write_product(f, &factors, "1")
    }
}
