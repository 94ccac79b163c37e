//! The values of the language (quantities, polynomials, ranges) in SI, their printed form,
//! the error type, and the exact decimal arithmetic behind `degC`.

use std::collections::BTreeMap;
use std::fmt;
use std::ops::Range;

use crate::front::units::{CELSIUS_OFFSET, Dimension, Rational};

/// Deepest nesting (parentheses plus unary operators) accepted.
pub const MAX_DEPTH: usize = 64;
/// Highest total power of a variable a polynomial may reach while it is expanded.
pub const MAX_POLY_DEGREE: u32 = 32;

pub(super) const AFFINE_HINT: &str = "degC is an absolute temperature; temperature differences and rates \
     are written in K, e.g. `1 K/min`, `50 ppm/K`";

/// An error in an expression, with the byte range it refers to in the parsed string.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ExprError {
    /// Byte range in the parsed string.
    pub span: Range<usize>,
    /// What is wrong, one line.
    pub message: String,
    /// How to fix it, if there is a clear way.
    pub hint: Option<String>,
}

pub(super) fn err(span: Range<usize>, message: impl Into<String>) -> ExprError {
    ExprError {
        span,
        message: message.into(),
        hint: None,
    }
}

pub(super) fn err_hint(
    span: Range<usize>,
    message: impl Into<String>,
    hint: impl Into<String>,
) -> ExprError {
    ExprError {
        span,
        message: message.into(),
        hint: Some(hint.into()),
    }
}

// ---------------------------------------------------------------------------------------
// Public values

/// A polynomial variable.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Var {
    /// `dT` = T − T_ref, a temperature difference in K.
    DT,
    /// `Tdot`, the temperature rate in K/s.
    Tdot,
}

impl Var {
    /// The name as written in expressions.
    pub const fn name(self) -> &'static str {
        match self {
            Var::DT => "dT",
            Var::Tdot => "Tdot",
        }
    }

    /// The variable's dimension.
    pub const fn dim(self) -> Dimension {
        match self {
            Var::DT => Dimension::TEMPERATURE,
            Var::Tdot => Dimension::TEMPERATURE_RATE,
        }
    }
}

/// A scalar in SI units.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Quantity {
    /// The value in SI units (rad, s, K, V); for `-40 degC` it is 233.15 (K).
    pub value: f64,
    /// The value's dimension.
    pub dim: Dimension,
    /// Written in degC, i.e. an absolute temperature (not a difference).
    pub absolute_temperature: bool,
}

/// A polynomial in `dT` and `Tdot`, expanded: `Σ c[(i, j)] · dT^i · Tdot^j`.
///
/// Coefficients are in SI (for the term (i, j) the coefficient has dimension
/// `dim / (K^i · (K/s)^j)`); terms with a zero coefficient are not stored.
#[derive(Clone, Debug, PartialEq)]
pub struct Polynomial {
    /// Dimension of the polynomial's value.
    pub dim: Dimension,
    /// (dT exponent, Tdot exponent) → SI coefficient.
    pub terms: BTreeMap<(u32, u32), f64>,
}

/// A parsed expression.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    /// A single quantity.
    Quantity(Quantity),
    /// `lo .. hi`; both bounds have the same dimension (order is not checked here).
    Range(Quantity, Quantity),
    /// Any expression that mentions `dT` or `Tdot` (even if it cancels out).
    Polynomial(Polynomial),
    /// `±x`, x ≥ 0 and not an absolute temperature: a magnitude where one value is
    /// expected, the range `-x .. x` where a range is.
    Symmetric(Quantity),
}

/// A qualifier written after a datasheet value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Qualifier {
    /// `typ`, `typical`.
    Typical,
    /// `max`.
    Max,
    /// `min`.
    Min,
    /// `1σ`, `1sigma` (and `3σ` …: the number as written).
    Sigma(u32),
}

/// A datasheet value and its qualifier, if one was written.
#[derive(Clone, Debug, PartialEq)]
pub struct DatasheetValue {
    /// The value.
    pub value: Value,
    /// The qualifier and its byte range in the parsed string.
    pub qualifier: Option<(Qualifier, Range<usize>)>,
}

impl Value {
    /// The value as a single quantity: a quantity, or a polynomial with only a constant term.
    pub fn as_quantity(&self) -> Option<Quantity> {
        match self {
            Value::Quantity(q) => Some(*q),
            Value::Polynomial(p) if p.is_constant() => Some(Quantity {
                value: p.constant_term(),
                dim: p.dim,
                absolute_temperature: false,
            }),
            _ => None,
        }
    }

    /// The value as a polynomial: a polynomial, or a quantity as a constant polynomial
    /// (an absolute degC temperature is not a polynomial coefficient: `None`).
    pub fn as_polynomial(&self) -> Option<Polynomial> {
        match self {
            Value::Polynomial(p) => Some(p.clone()),
            Value::Quantity(q) if !q.absolute_temperature => {
                Some(Polynomial::constant(q.value, q.dim))
            }
            _ => None,
        }
    }

    /// "a quantity", "a range" or "a polynomial", for messages.
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Quantity(_) => "a quantity",
            Value::Range(..) => "a range",
            Value::Polynomial(_) => "a polynomial",
            Value::Symmetric(_) => "a ± value",
        }
    }
}

/// A coefficient of the list form that does not fit.
#[derive(Clone, Debug, PartialEq)]
pub struct CoefficientError {
    /// Index of the offending coefficient in the list.
    pub index: usize,
    /// What is wrong with the coefficient.
    pub message: String,
    /// How to fix it, if there is a clear way.
    pub hint: Option<String>,
}

impl Polynomial {
    /// The constant polynomial `value` (no terms when it is 0).
    pub fn constant(value: f64, dim: Dimension) -> Polynomial {
        let mut terms = BTreeMap::new();
        if value != 0.0 {
            terms.insert((0, 0), value);
        }
        Polynomial { dim, terms }
    }

    pub(super) fn var(v: Var) -> Polynomial {
        let key = match v {
            Var::DT => (1, 0),
            Var::Tdot => (0, 1),
        };
        Polynomial {
            dim: v.dim(),
            terms: BTreeMap::from([(key, 1.0)]),
        }
    }

    pub(super) fn exponent_of(key: (u32, u32), v: Var) -> u32 {
        match v {
            Var::DT => key.0,
            Var::Tdot => key.1,
        }
    }

    /// Highest power of `v` with a non-zero coefficient.
    pub fn degree_in(&self, v: Var) -> u32 {
        self.terms
            .keys()
            .map(|k| Polynomial::exponent_of(*k, v))
            .max()
            .unwrap_or(0)
    }

    /// Coefficients of `v^0, v^1, …, v^degree` (at least one entry), or `None` if the other
    /// variable appears.
    pub fn coefficients(&self, v: Var) -> Option<Vec<f64>> {
        let other = match v {
            Var::DT => Var::Tdot,
            Var::Tdot => Var::DT,
        };
        if self.degree_in(other) > 0 {
            return None;
        }
        let mut out = vec![0.0; self.degree_in(v) as usize + 1];
        for (k, c) in &self.terms {
            out[Polynomial::exponent_of(*k, v) as usize] = *c;
        }
        Some(out)
    }

    /// No variable term.
    pub fn is_constant(&self) -> bool {
        self.terms.keys().all(|k| *k == (0, 0))
    }

    /// The coefficient of `dT^0 · Tdot^0`.
    pub fn constant_term(&self) -> f64 {
        self.terms.get(&(0, 0)).copied().unwrap_or(0.0)
    }

    /// The polynomial's value at `dT` [K] and `Tdot` [K/s], in SI.
    pub fn eval(&self, dt: f64, tdot: f64) -> f64 {
        self.terms
            .iter()
            .map(|((i, j), c)| c * dt.powi(*i as i32) * tdot.powi(*j as i32))
            .sum()
    }

    /// Dimension of the coefficient of `dT^i · Tdot^j`.
    pub fn coefficient_dim(&self, i: u32, j: u32) -> Option<Dimension> {
        let vars = Var::DT
            .dim()
            .checked_pow(Rational::checked_new(i64::from(i), 1)?)?
            .checked_mul(
                &Var::Tdot
                    .dim()
                    .checked_pow(Rational::checked_new(i64::from(j), 1)?)?,
            )?;
        self.dim.checked_div(&vars)
    }

    /// The list form: `coeffs[i]` multiplies `var^i`. The polynomial's dimension is
    /// `result_dim` if given, else that of `coeffs[0]`; each coefficient must then have
    /// dimension `result_dim / dim(var)^i`.
    pub fn from_coefficients(
        var: Var,
        coeffs: &[Quantity],
        result_dim: Option<Dimension>,
    ) -> Result<Polynomial, CoefficientError> {
        let first = coeffs.first().ok_or_else(|| CoefficientError {
            index: 0,
            message: "a coefficient list needs at least one coefficient".into(),
            hint: None,
        })?;
        let dim = result_dim.unwrap_or(first.dim);
        let mut terms = BTreeMap::new();
        for (i, q) in coeffs.iter().enumerate() {
            if q.absolute_temperature {
                return Err(CoefficientError {
                    index: i,
                    message: "a coefficient cannot be an absolute temperature in degC".into(),
                    hint: Some(AFFINE_HINT.into()),
                });
            }
            let power = u32::try_from(i)
                .ok()
                .filter(|p| *p <= MAX_POLY_DEGREE)
                .ok_or_else(|| CoefficientError {
                    index: i,
                    message: format!("more than {} coefficients", MAX_POLY_DEGREE + 1),
                    hint: None,
                })?;
            let key = match var {
                Var::DT => (power, 0),
                Var::Tdot => (0, power),
            };
            let p = Polynomial {
                dim,
                terms: BTreeMap::new(),
            };
            let want = p
                .coefficient_dim(key.0, key.1)
                .ok_or_else(|| CoefficientError {
                    index: i,
                    message: "dimension exponent too large".into(),
                    hint: None,
                })?;
            if q.dim != want {
                return Err(CoefficientError {
                    index: i,
                    message: format!(
                        "coefficient {i} (of {}^{i}) should be {want}, found {}",
                        var.name(),
                        q.dim
                    ),
                    hint: Some(format!(
                        "write it in {}, e.g. `1 {}`",
                        want.si_unit(),
                        want.si_unit()
                    )),
                });
            }
            if q.value != 0.0 {
                terms.insert(key, q.value);
            }
        }
        Ok(Polynomial { dim, terms })
    }
}

// ---------------------------------------------------------------------------------------
// Printing (canonical: parses back to the same value and dimension)

/// Shortest round-trip decimal; scientific notation outside [1e-4, 1e15).
pub(super) fn fmt_num(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

pub(super) fn fmt_with_unit(value: f64, dim: Dimension) -> String {
    if dim.is_dimensionless() {
        fmt_num(value)
    } else {
        format!("{} {}", fmt_num(value), dim.si_unit())
    }
}

impl fmt::Display for Quantity {
    /// SI form (`1.1635528346628863e-5 rad/s^(1/2)`), or `-40 degC` for absolute temperatures.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.absolute_temperature {
            write!(f, "{} degC", celsius_text(self.value))
        } else {
            f.write_str(&fmt_with_unit(self.value, self.dim))
        }
    }
}

impl fmt::Display for Polynomial {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        // The coefficient with its SI unit; written as a quotient if the exponents of the
        // coefficient's dimension would overflow (then it no longer parses, but prints).
        let coefficient = |c: f64, i: u32, j: u32| match self.coefficient_dim(i, j) {
            Some(d) => fmt_with_unit(c, d),
            None => format!("{} {}/K^{i}/(K/s)^{j}", fmt_num(c), self.dim.si_unit()),
        };
        if self.terms.is_empty() {
            // A zero that still parses back as a polynomial of this dimension.
            return write!(f, "{}*dT", coefficient(0.0, 1, 0));
        }
        for (n, ((i, j), c)) in self.terms.iter().enumerate() {
            let body = coefficient(c.abs(), *i, *j);
            match (n, c.is_sign_negative()) {
                (0, true) => write!(f, "-{body}")?,
                (0, false) => f.write_str(&body)?,
                (_, true) => write!(f, " - {body}")?,
                (_, false) => write!(f, " + {body}")?,
            }
            for (v, e) in [(Var::DT, *i), (Var::Tdot, *j)] {
                match e {
                    0 => {}
                    1 => write!(f, "*{}", v.name())?,
                    _ => write!(f, "*{}^{e}", v.name())?,
                }
            }
        }
        Ok(())
    }
}

impl fmt::Display for Value {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Value::Quantity(q) => q.fmt(f),
            Value::Range(a, b) => write!(f, "{a} .. {b}"),
            Value::Polynomial(p) => p.fmt(f),
            Value::Symmetric(q) => write!(f, "±{q}"),
        }
    }
}

pub(super) fn not_finite(span: Range<usize>) -> ExprError {
    err_hint(
        span,
        "value is not finite",
        "the result overflows a 64-bit float",
    )
}

pub(super) fn overflow(span: Range<usize>) -> ExprError {
    err(span, "exponent too large")
}

/// A plain `c degC`, kept as the written decimal so that `-40 degC` is exactly the double
/// nearest to 233.15 K (f64 `-40.0 + 273.15` is not).
#[derive(Clone, Copy, Debug)]
pub(super) struct Celsius {
    pub(super) value: f64,
    pub(super) exact: Option<Decimal>,
}

impl Celsius {
    pub(super) fn neg(self) -> Celsius {
        Celsius {
            value: -self.value,
            exact: self.exact.map(|d| Decimal { m: -d.m, e: d.e }),
        }
    }

    pub(super) fn kelvin(self) -> f64 {
        self.exact
            .and_then(|d| d.add(Decimal::CELSIUS_OFFSET))
            .and_then(Decimal::to_f64)
            .unwrap_or(self.value + CELSIUS_OFFSET)
    }
}

/// An exact decimal `m · 10^e`, for the Celsius offset only.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Decimal {
    pub(super) m: i128,
    pub(super) e: i32,
}

impl Decimal {
    pub(super) const CELSIUS_OFFSET: Decimal = Decimal { m: 27315, e: -2 };

    /// Parses `[-]digits[.digits][e[±]digits]`; `None` if it does not fit.
    pub(super) fn parse(s: &str) -> Option<Decimal> {
        let (neg, s) = match s.strip_prefix('-') {
            Some(rest) => (true, rest),
            None => (false, s.strip_prefix('+').unwrap_or(s)),
        };
        let (mant, exp) = match s.find(['e', 'E']) {
            Some(i) => (&s[..i], s[i + 1..].parse::<i32>().ok()?),
            None => (s, 0),
        };
        let (int, frac) = mant.split_once('.').unwrap_or((mant, ""));
        let digits = format!("{int}{frac}");
        if digits.is_empty() || digits.len() > 36 || !digits.bytes().all(|b| b.is_ascii_digit()) {
            return None;
        }
        let m: i128 = digits.parse().ok()?;
        let e = exp.checked_sub(i32::try_from(frac.len()).ok()?)?;
        Some(Decimal {
            m: if neg { -m } else { m },
            e,
        })
    }

    pub(super) fn add(self, o: Decimal) -> Option<Decimal> {
        let e = self.e.min(o.e);
        let scale = |d: Decimal| -> Option<i128> {
            d.m.checked_mul(10i128.checked_pow(u32::try_from(d.e - e).ok()?)?)
        };
        Some(Decimal {
            m: scale(self)?.checked_add(scale(o)?)?,
            e,
        })
    }

    pub(super) fn to_f64(self) -> Option<f64> {
        format!("{}e{}", self.m, self.e).parse().ok()
    }

    /// Plain decimal notation when short, else `me<e>`; parses back to the same decimal.
    pub(super) fn render(self) -> String {
        let (mut m, mut e) = (self.m, self.e);
        while m != 0 && m % 10 == 0 {
            m /= 10;
            e += 1;
        }
        if m == 0 {
            return "0".into();
        }
        let sign = if m < 0 { "-" } else { "" };
        let digits = m.unsigned_abs().to_string();
        match e {
            0..=6 => format!("{sign}{digits}{}", "0".repeat(e as usize)),
            -30..=-1 => {
                let point = e.unsigned_abs() as usize;
                if digits.len() > point {
                    let (a, b) = digits.split_at(digits.len() - point);
                    format!("{sign}{a}.{b}")
                } else {
                    format!("{sign}0.{}{digits}", "0".repeat(point - digits.len()))
                }
            }
            _ => format!("{sign}{digits}e{e}"),
        }
    }
}

/// `value_k` (an absolute temperature in K) in degC, exactly in decimal where possible.
pub(super) fn celsius_text(value_k: f64) -> String {
    Decimal::parse(&format!("{value_k:e}"))
        .and_then(|d| d.add(Decimal { m: -27315, e: -2 }))
        .map(Decimal::render)
        .unwrap_or_else(|| fmt_num(value_k - CELSIUS_OFFSET))
}
