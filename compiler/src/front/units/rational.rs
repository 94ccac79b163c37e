//! Rational exponents (checked arithmetic) and the shared printing of unit and dimension
//! products.

use std::fmt;

/// A reduced fraction `num/den` with `den > 0` and `num > i32::MIN`, used for dimension
/// exponents. Arithmetic is checked (`checked_*` return `None` on overflow).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Rational {
    num: i32,
    den: i32,
}

pub(super) const fn gcd(mut a: i64, mut b: i64) -> i64 {
    if a < 0 {
        a = -a;
    }
    if b < 0 {
        b = -b;
    }
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rational {
    /// 0.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// 1.
    pub const ONE: Rational = Rational { num: 1, den: 1 };
    /// 1/2.
    pub const HALF: Rational = Rational { num: 1, den: 2 };

    /// `num/den`, reduced. Panics if `den == 0` (a programming error: use
    /// [`Rational::checked_new`] for values that come from user input).
    pub const fn new(num: i32, den: i32) -> Rational {
        match Rational::checked_new(num as i64, den as i64) {
            Some(r) => r,
            None => panic!("Rational::new: zero denominator or overflow"),
        }
    }

    /// `num/den`, reduced, or `None` if `den == 0` or the reduced fraction does not fit i32.
    pub const fn checked_new(num: i64, den: i64) -> Option<Rational> {
        if den == 0 {
            return None;
        }
        let g = gcd(num, den);
        let (mut n, mut d) = if g == 0 { (0, 1) } else { (num / g, den / g) };
        if d < 0 {
            n = -n;
            d = -d;
        }
        // Excluding i32::MIN keeps negation total.
        if n <= i32::MIN as i64 || n > i32::MAX as i64 || d > i32::MAX as i64 {
            return None;
        }
        Some(Rational {
            num: n as i32,
            den: d as i32,
        })
    }

    /// `n/1`. Panics for `i32::MIN` (outside the representable range).
    pub const fn integer(n: i32) -> Rational {
        Rational::new(n, 1)
    }

    /// The numerator.
    pub const fn num(self) -> i32 {
        self.num
    }

    /// The denominator (positive).
    pub const fn den(self) -> i32 {
        self.den
    }

    /// True for 0.
    pub const fn is_zero(self) -> bool {
        self.num == 0
    }

    /// True when the denominator is 1.
    pub const fn is_integer(self) -> bool {
        self.den == 1
    }

    /// The value as a float.
    pub fn to_f64(self) -> f64 {
        f64::from(self.num) / f64::from(self.den)
    }

    /// `self + o`, `None` on overflow.
    pub fn checked_add(self, o: Rational) -> Option<Rational> {
        let (a, b, c, d) = (
            i64::from(self.num),
            i64::from(self.den),
            i64::from(o.num),
            i64::from(o.den),
        );
        Rational::checked_new(a * d + c * b, b * d)
    }

    /// `self − o`, `None` on overflow.
    pub fn checked_sub(self, o: Rational) -> Option<Rational> {
        self.checked_add(o.checked_neg()?)
    }

    /// `self · o`, `None` on overflow.
    pub fn checked_mul(self, o: Rational) -> Option<Rational> {
        Rational::checked_new(
            i64::from(self.num) * i64::from(o.num),
            i64::from(self.den) * i64::from(o.den),
        )
    }

    /// `−self`, `None` on overflow.
    pub fn checked_neg(self) -> Option<Rational> {
        Rational::checked_new(-i64::from(self.num), i64::from(self.den))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

/// Writes `^e` for an exponent other than 1: `^2`, `^-1`, `^(1/2)`, `^(-3/2)`.
pub(super) fn write_exponent(f: &mut impl fmt::Write, e: Rational) -> fmt::Result {
    if e == Rational::ONE {
        Ok(())
    } else if e.is_integer() {
        write!(f, "^{e}")
    } else {
        write!(f, "^({e})")
    }
}

/// Writes `factors` (symbol, exponent) in the module's printing convention.
/// Zero exponents must already be removed; `empty` is written when nothing is left.
pub(super) fn write_product(
    f: &mut impl fmt::Write,
    factors: &[(&str, Rational)],
    empty: &str,
) -> fmt::Result {
    if factors.is_empty() {
        return f.write_str(empty);
    }
    let has_positive = factors.iter().any(|(_, e)| e.num > 0);
    if !has_positive {
        for (i, (name, e)) in factors.iter().enumerate() {
            if i > 0 {
                f.write_str("·")?;
            }
            f.write_str(name)?;
            write_exponent(f, *e)?;
        }
        return Ok(());
    }
    let mut first = true;
    for (name, e) in factors.iter().filter(|(_, e)| e.num > 0) {
        if !first {
            f.write_str("·")?;
        }
        first = false;
        f.write_str(name)?;
        write_exponent(f, *e)?;
    }
    for (name, e) in factors.iter().filter(|(_, e)| e.num < 0) {
        f.write_str("/")?;
        f.write_str(name)?;
        // Total: `num > i32::MIN` is an invariant of Rational.
        write_exponent(
            f,
            Rational {
                num: -e.num,
                den: e.den,
            },
        )?;
    }
    Ok(())
}
