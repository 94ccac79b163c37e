//! The expression language: quantities with units, ranges and polynomials in `dT`, `Tdot`.
//!
//! ```text
//! 0.04 deg/sqrt(h)          quantity (number + unit; the unit binds tighter than operators)
//! -40 degC .. 60 degC       range (degC only as a plain absolute temperature)
//! 0.5 deg/h + 0.08 deg/h/K*dT - 2e-3 deg/h/K^2*dT^2
//!                           polynomial in dT = T - T_ref [K] and Tdot [K/s]
//! ```
//!
//! Entry points: [`parse_value`], [`parse_unit`], [`Polynomial::from_coefficients`].
//! Every result is in SI (rad, s, K, V) and finite. Errors carry byte spans into the
//! parsed string; no input panics (nesting is limited to [`MAX_DEPTH`]).

use std::collections::BTreeMap;
use std::fmt;
use std::ops::Range;
use std::sync::LazyLock;

use pest::Parser as _;
use pest::iterators::Pair;
use pest::pratt_parser::{Assoc, Op, PrattParser};

use crate::front::units::{Atom, CELSIUS_OFFSET, Dimension, MAX_EXPONENT, Rational, Unit, UnitOpError};

mod grammar {
    #[derive(pest_derive::Parser)]
    #[grammar = "front/expr/expr.pest"]
    pub struct ExprParser;
}
use grammar::{ExprParser, Rule};

/// Deepest nesting (parentheses plus unary operators) accepted.
pub const MAX_DEPTH: usize = 64;
/// Highest total power of a variable a polynomial may reach while it is expanded.
pub const MAX_POLY_DEGREE: u32 = 32;

const AFFINE_HINT: &str = "degC is an absolute temperature; temperature differences and rates \
     are written in K, e.g. `1 K/min`, `50 ppm/K`";

/// An error in an expression, with the byte range it refers to in the parsed string.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("{message}")]
pub struct ExprError {
    pub span: Range<usize>,
    pub message: String,
    pub hint: Option<String>,
}

fn err(span: Range<usize>, message: impl Into<String>) -> ExprError {
    ExprError {
        span,
        message: message.into(),
        hint: None,
    }
}

fn err_hint(span: Range<usize>, message: impl Into<String>, hint: impl Into<String>) -> ExprError {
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
    pub const fn name(self) -> &'static str {
        match self {
            Var::DT => "dT",
            Var::Tdot => "Tdot",
        }
    }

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
    Quantity(Quantity),
    /// `lo .. hi`; both bounds have the same dimension (order is not checked here).
    Range(Quantity, Quantity),
    /// Any expression that mentions `dT` or `Tdot` (even if it cancels out).
    Polynomial(Polynomial),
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
        }
    }
}

/// A coefficient of the list form that does not fit.
#[derive(Clone, Debug, PartialEq)]
pub struct CoefficientError {
    /// Index of the offending coefficient in the list.
    pub index: usize,
    pub message: String,
    pub hint: Option<String>,
}

impl Polynomial {
    pub fn constant(value: f64, dim: Dimension) -> Polynomial {
        let mut terms = BTreeMap::new();
        if value != 0.0 {
            terms.insert((0, 0), value);
        }
        Polynomial { dim, terms }
    }

    fn var(v: Var) -> Polynomial {
        let key = match v {
            Var::DT => (1, 0),
            Var::Tdot => (0, 1),
        };
        Polynomial {
            dim: v.dim(),
            terms: BTreeMap::from([(key, 1.0)]),
        }
    }

    fn exponent_of(key: (u32, u32), v: Var) -> u32 {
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
fn fmt_num(x: f64) -> String {
    let a = x.abs();
    if a == 0.0 || (1e-4..1e15).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

fn fmt_with_unit(value: f64, dim: Dimension) -> String {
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
        }
    }
}

// ---------------------------------------------------------------------------------------
// Parsing entry points

/// Parses a quantity, a range or a polynomial.
pub fn parse_value(src: &str) -> Result<Value, ExprError> {
    prescan(src)?;
    let top = ExprParser::parse(Rule::value_top, src)
        .map_err(|e| syntax_error(src, &e, false))?
        .next()
        .ok_or_else(|| err(0..src.len(), "empty expression"))?;
    let mut inner = top.into_inner();
    let first = inner
        .next()
        .ok_or_else(|| err(0..src.len(), "empty expression"))?;
    let lo = eval_expr(first, src, 0)?;
    match inner.next() {
        Some(op) if op.as_rule() == Rule::range_op => {
            let second = inner.next().ok_or_else(|| {
                err(
                    op.as_span().end()..src.len(),
                    "a range needs an upper bound",
                )
            })?;
            let hi = eval_expr(second, src, 0)?;
            let (a, b) = (range_bound(&lo)?, range_bound(&hi)?);
            if a.dim != b.dim {
                return Err(err_hint(
                    lo.span.start..hi.span.end,
                    format!(
                        "the bounds of a range differ in dimension: {} and {}",
                        a.dim, b.dim
                    ),
                    "write both bounds in units of the same kind, e.g. `-40 degC .. 60 degC`",
                ));
            }
            Ok(Value::Range(a, b))
        }
        _ => Ok(finish(lo)),
    }
}

/// Parses a unit expression such as `deg/sqrt(h)`, `mV/(deg/s)`, `s^(-3/2)` or `1`.
/// A lone `degC` is accepted (as an affine unit, see [`Unit::offset`]).
pub fn parse_unit(src: &str) -> Result<Unit, ExprError> {
    prescan(src)?;
    let top = ExprParser::parse(Rule::unit_top, src)
        .map_err(|e| syntax_error(src, &e, true))?
        .next()
        .ok_or_else(|| err(0..src.len(), "empty unit"))?;
    match top.into_inner().next() {
        Some(p) if matches!(p.as_rule(), Rule::unit | Rule::unit_inv) => eval_unit(p, src, true),
        _ => Ok(Unit::one()),
    }
}

/// The dimension of a unit expression, e.g. `dim_of("rad/s^(1/2)")`.
pub fn dim_of(unit: &str) -> Result<Dimension, ExprError> {
    parse_unit(unit).map(|u| u.dim())
}

fn range_bound(e: &Ev) -> Result<Quantity, ExprError> {
    if e.has_var {
        return Err(err(
            e.span.clone(),
            "a range bound must be a quantity, not an expression in dT or Tdot",
        ));
    }
    match finish(e.clone()) {
        Value::Quantity(q) => Ok(q),
        _ => Err(err(e.span.clone(), "a range bound must be a quantity")),
    }
}

fn finish(e: Ev) -> Value {
    if let Some(c) = e.celsius {
        return Value::Quantity(Quantity {
            value: c.kelvin(),
            dim: Dimension::TEMPERATURE,
            absolute_temperature: true,
        });
    }
    if e.has_var {
        Value::Polynomial(e.poly)
    } else {
        Value::Quantity(Quantity {
            value: e.poly.constant_term(),
            dim: e.poly.dim,
            absolute_temperature: false,
        })
    }
}

/// Checks parentheses before pest runs: gives precise messages for unbalanced ones, and
/// bounds the recursion depth of the generated parser.
fn prescan(src: &str) -> Result<(), ExprError> {
    let mut open: Vec<usize> = Vec::new();
    for (i, ch) in src.char_indices() {
        match ch {
            '(' => {
                open.push(i);
                if open.len() > MAX_DEPTH {
                    return Err(too_deep(i..i + 1));
                }
            }
            // The guard pops the matching `(`; only an unmatched `)` enters the arm.
            ')' if open.pop().is_none() => {
                return Err(err_hint(
                    i..i + 1,
                    "unmatched `)`",
                    "remove it or add a `(` before it",
                ));
            }
            _ => {}
        }
    }
    match open.last() {
        Some(&i) => Err(err_hint(i..i + 1, "unclosed `(`", "add the matching `)`")),
        None => Ok(()),
    }
}

fn too_deep(span: Range<usize>) -> ExprError {
    err(
        span,
        format!("expression nested more than {MAX_DEPTH} levels deep"),
    )
}

/// Turns pest's error into a message naming what was expected and what was found.
fn syntax_error(src: &str, e: &pest::error::Error<Rule>, unit_mode: bool) -> ExprError {
    let pos = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    }
    .min(src.len());
    // What was expected, in a fixed order; unit rules tried after a number read as "a unit".
    const VALUE: &str = "a number, unit or variable";
    const ORDER: [&str; 9] = [
        VALUE,
        "a unit",
        "`(`",
        "an operator",
        "`^`",
        "an exponent such as `2`, `-1` or `(1/2)`",
        "`)`",
        "`..`",
        "end of input",
    ];
    let mut seen = [false; ORDER.len()];
    if let pest::error::ErrorVariant::ParsingError { positives, .. } = &e.variant {
        for r in positives {
            let i = match r {
                Rule::number
                | Rule::quantity
                | Rule::call
                | Rule::variable
                | Rule::group
                | Rule::bare_unit
                | Rule::neg
                | Rule::pos
                | Rule::expr => usize::from(unit_mode),
                Rule::unit
                | Rule::unit_factor
                | Rule::unit_name
                | Rule::unit_sqrt
                | Rule::unit_one
                | Rule::unit_inv
                | Rule::unit_group
                | Rule::sqrt_kw => 1,
                Rule::lparen => 2,
                Rule::add | Rule::sub | Rule::mul | Rule::div | Rule::unit_mul | Rule::unit_div => {
                    3
                }
                Rule::power | Rule::unit_pow => 4,
                Rule::exponent
                | Rule::exp_number
                | Rule::exp_ratio
                | Rule::exp_sign
                | Rule::int => 5,
                Rule::rparen => 6,
                Rule::range_op => 7,
                Rule::EOI => 8,
                _ => continue,
            };
            seen[i] = true;
        }
    }
    // A value subsumes a unit, and either implies `(`.
    if seen[0] {
        seen[1] = false;
    }
    if seen[0] || seen[1] {
        seen[2] = false;
    }
    let wants: Vec<&str> = ORDER
        .iter()
        .zip(seen)
        .filter(|(_, s)| *s)
        .map(|(w, _)| *w)
        .collect();
    let rest = &src[pos..];
    let found_len = match rest.chars().next() {
        None => 0,
        Some(c) if c.is_alphanumeric() || c == '_' => rest
            .char_indices()
            .find(|(_, c)| !(c.is_alphanumeric() || *c == '_' || *c == '.'))
            .map_or(rest.len(), |(i, _)| i),
        Some(c) => c.len_utf8(),
    };
    let found = if found_len == 0 {
        "end of input".to_string()
    } else {
        format!("`{}`", &rest[..found_len])
    };
    let expected = match wants.as_slice() {
        [] => "a valid expression".to_string(),
        [one] => one.to_string(),
        [init @ .., last] => format!("{} or {last}", init.join(", ")),
    };
    let product_missing = seen[3]
        && !unit_mode
        && (rest.starts_with('(') || rest.starts_with("dT") || rest.starts_with("Tdot"));
    let hint = if rest.starts_with(',') {
        Some("the decimal separator is `.`; several values are written as a YAML list".to_string())
    } else {
        product_missing
            .then(|| "write `*` for a product, e.g. `2 * (1 + dT)`, `50 ppm/K * dT`".to_string())
    };
    ExprError {
        span: pos..pos + found_len,
        message: format!("expected {expected}, found {found}"),
        hint,
    }
}

// ---------------------------------------------------------------------------------------
// Evaluation

/// A plain `c degC`, kept as the written decimal so that `-40 degC` is exactly the double
/// nearest to 233.15 K (f64 `-40.0 + 273.15` is not).
#[derive(Clone, Copy, Debug)]
struct Celsius {
    value: f64,
    exact: Option<Decimal>,
}

impl Celsius {
    fn neg(self) -> Celsius {
        Celsius {
            value: -self.value,
            exact: self.exact.map(|d| Decimal { m: -d.m, e: d.e }),
        }
    }

    fn kelvin(self) -> f64 {
        self.exact
            .and_then(|d| d.add(Decimal::CELSIUS_OFFSET))
            .and_then(Decimal::to_f64)
            .unwrap_or(self.value + CELSIUS_OFFSET)
    }
}

/// An exact decimal `m · 10^e`, for the Celsius offset only.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Decimal {
    m: i128,
    e: i32,
}

impl Decimal {
    const CELSIUS_OFFSET: Decimal = Decimal { m: 27315, e: -2 };

    /// Parses `[-]digits[.digits][e[±]digits]`; `None` if it does not fit.
    fn parse(s: &str) -> Option<Decimal> {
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

    fn add(self, o: Decimal) -> Option<Decimal> {
        let e = self.e.min(o.e);
        let scale = |d: Decimal| -> Option<i128> {
            d.m.checked_mul(10i128.checked_pow(u32::try_from(d.e - e).ok()?)?)
        };
        Some(Decimal {
            m: scale(self)?.checked_add(scale(o)?)?,
            e,
        })
    }

    fn to_f64(self) -> Option<f64> {
        format!("{}e{}", self.m, self.e).parse().ok()
    }

    /// Plain decimal notation when short, else `me<e>`; parses back to the same decimal.
    fn render(self) -> String {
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
fn celsius_text(value_k: f64) -> String {
    Decimal::parse(&format!("{value_k:e}"))
        .and_then(|d| d.add(Decimal { m: -27315, e: -2 }))
        .map(Decimal::render)
        .unwrap_or_else(|| fmt_num(value_k - CELSIUS_OFFSET))
}

/// An evaluated sub-expression.
#[derive(Clone, Debug)]
struct Ev {
    poly: Polynomial,
    /// Mentions dT or Tdot (decides polynomial vs quantity, and what may be divided by).
    has_var: bool,
    /// `Some(c)` for a plain `c degC` (possibly negated); `poly` then holds it in K.
    celsius: Option<Celsius>,
    span: Range<usize>,
}

impl Ev {
    fn constant(value: f64, dim: Dimension, span: Range<usize>) -> Ev {
        Ev {
            poly: Polynomial::constant(value, dim),
            has_var: false,
            celsius: None,
            span,
        }
    }

    fn dim(&self) -> Dimension {
        self.poly.dim
    }

    fn no_celsius(&self) -> Result<(), ExprError> {
        match self.celsius {
            Some(_) => Err(err_hint(
                self.span.clone(),
                "an absolute temperature in degC cannot be used in arithmetic",
                AFFINE_HINT,
            )),
            None => Ok(()),
        }
    }

    fn degree(&self) -> (u32, u32) {
        (self.poly.degree_in(Var::DT), self.poly.degree_in(Var::Tdot))
    }
}

static PRATT: LazyLock<PrattParser<Rule>> = LazyLock::new(|| {
    PrattParser::new()
        .op(Op::infix(Rule::add, Assoc::Left) | Op::infix(Rule::sub, Assoc::Left))
        .op(Op::infix(Rule::mul, Assoc::Left) | Op::infix(Rule::div, Assoc::Left))
        .op(Op::prefix(Rule::neg) | Op::prefix(Rule::pos))
        .op(Op::postfix(Rule::power))
});

/// The pair's byte range without the trailing whitespace pest's implicit `WHITESPACE`
/// leaves inside a rule.
fn span_of(p: &Pair<'_, Rule>) -> Range<usize> {
    let start = p.as_span().start();
    start..start + p.as_str().trim_end().len()
}

fn eval_expr(pair: Pair<'_, Rule>, src: &str, depth: usize) -> Result<Ev, ExprError> {
    // The Pratt parser recurses once per prefix operator: a run of them counts towards the
    // depth of the primary it applies to (and of anything nested in that primary).
    let mut run = 0usize;
    let mut run_start = 0usize;
    let mut runs: Vec<usize> = Vec::new();
    for p in pair.clone().into_inner() {
        match p.as_rule() {
            Rule::neg | Rule::pos => {
                if run == 0 {
                    run_start = p.as_span().start();
                }
                run += 1;
                if depth + run > MAX_DEPTH {
                    return Err(too_deep(run_start..p.as_span().end()));
                }
            }
            Rule::add | Rule::sub | Rule::mul | Rule::div | Rule::power => run = 0,
            _ => {
                runs.push(run);
                run = 0;
            }
        }
    }
    let mut next_primary = 0usize;
    PRATT
        .map_primary(|p| {
            let prefixes = runs.get(next_primary).copied().unwrap_or(0);
            next_primary += 1;
            eval_primary(p, src, depth + prefixes)
        })
        .map_prefix(|op, rhs| {
            let mut r = rhs?;
            r.span = op.as_span().start()..r.span.end;
            if op.as_rule() == Rule::neg {
                if let Some(c) = r.celsius.as_mut() {
                    *c = c.neg();
                    r.poly = Polynomial::constant(c.kelvin(), Dimension::TEMPERATURE);
                } else {
                    for v in r.poly.terms.values_mut() {
                        *v = -*v;
                    }
                }
            }
            Ok(r)
        })
        .map_postfix(|lhs, op| power(lhs?, op, src))
        .map_infix(|lhs, op, rhs| binary(lhs?, op.as_rule(), rhs?))
        .parse(pair.into_inner())
}

fn eval_primary(p: Pair<'_, Rule>, src: &str, depth: usize) -> Result<Ev, ExprError> {
    let span = span_of(&p);
    match p.as_rule() {
        Rule::quantity => {
            let mut inner = p.into_inner();
            let num = inner
                .next()
                .ok_or_else(|| err(span.clone(), "missing number"))?;
            let x = parse_number(&num)?;
            match inner.next() {
                None => Ok(Ev::constant(x, Dimension::DIMENSIONLESS, span)),
                Some(u) => {
                    let unit = eval_unit(u, src, true)?;
                    if unit.is_affine() {
                        let c = Celsius {
                            value: x,
                            exact: Decimal::parse(num.as_str()),
                        };
                        let mut e = Ev::constant(c.kelvin(), Dimension::TEMPERATURE, span);
                        e.celsius = Some(c);
                        return Ok(e);
                    }
                    let v = x * unit.factor();
                    if !v.is_finite() {
                        return Err(not_finite(span));
                    }
                    Ok(Ev::constant(v, unit.dim(), span))
                }
            }
        }
        Rule::call => {
            let inner = p
                .into_inner()
                .find(|q| q.as_rule() == Rule::expr)
                .ok_or_else(|| err(span.clone(), "missing argument"))?;
            let arg = nested(inner, src, depth, span.clone())?;
            arg.no_celsius()?;
            if arg.has_var {
                return Err(err_hint(
                    span,
                    "sqrt of an expression in dT or Tdot is not a polynomial",
                    "thermal terms are polynomials: sums of coefficient·dT^n·Tdot^m",
                ));
            }
            let x = arg.poly.constant_term();
            if x < 0.0 {
                return Err(err(span, "square root of a negative value"));
            }
            let dim = arg
                .dim()
                .checked_pow(Rational::HALF)
                .ok_or_else(|| overflow(span.clone()))?;
            Ok(Ev::constant(x.sqrt(), dim, span))
        }
        Rule::variable => {
            let v = if p.as_str() == "dT" {
                Var::DT
            } else {
                Var::Tdot
            };
            Ok(Ev {
                poly: Polynomial::var(v),
                has_var: true,
                celsius: None,
                span,
            })
        }
        Rule::group => {
            let inner = p
                .into_inner()
                .find(|q| q.as_rule() == Rule::expr)
                .ok_or_else(|| err(span.clone(), "empty parentheses"))?;
            let mut e = nested(inner, src, depth, span.clone())?;
            e.span = span;
            Ok(e)
        }
        Rule::bare_unit => {
            let u = p
                .into_inner()
                .next()
                .ok_or_else(|| err(span.clone(), "missing unit"))?;
            let unit = eval_unit(u, src, true)?;
            if unit.is_affine() {
                return Err(err_hint(
                    span,
                    "degC needs a number before it",
                    "write an absolute temperature like `25 degC`",
                ));
            }
            Ok(Ev::constant(unit.factor(), unit.dim(), span))
        }
        _ => Err(err(span, "unexpected token")),
    }
}

fn nested(
    inner: Pair<'_, Rule>,
    src: &str,
    depth: usize,
    span: Range<usize>,
) -> Result<Ev, ExprError> {
    if depth + 1 > MAX_DEPTH {
        return Err(too_deep(span));
    }
    eval_expr(inner, src, depth + 1)
}

fn parse_number(p: &Pair<'_, Rule>) -> Result<f64, ExprError> {
    let span = span_of(p);
    let x: f64 = p
        .as_str()
        .parse()
        .map_err(|_| err(span.clone(), "not a number"))?;
    if !x.is_finite() {
        return Err(err(span, "number is too large (not finite in f64)"));
    }
    Ok(x)
}

/// "in K^2", or "dimensionless", for messages.
fn in_units(d: &Dimension) -> String {
    if d.is_dimensionless() {
        "dimensionless".into()
    } else {
        format!("in {}", d.si_unit())
    }
}

fn not_finite(span: Range<usize>) -> ExprError {
    err_hint(
        span,
        "value is not finite",
        "the result overflows a 64-bit float",
    )
}

fn overflow(span: Range<usize>) -> ExprError {
    err(span, "exponent too large")
}

// --- exponents

/// A written exponent.
#[derive(Clone, Copy, Debug)]
enum Exp {
    Int(i64),
    Ratio(Rational),
    Real(f64),
}

/// `in_unit`: the exponent of a unit factor, where `K^2/3` can only be a mistake; in an
/// expression `dT^2/2` is a legitimate (dT^2)/2, so only `^1/n` is flagged there.
fn parse_exponent(p: Pair<'_, Rule>, src: &str, in_unit: bool) -> Result<Exp, ExprError> {
    let span = span_of(&p);
    let body = p
        .into_inner()
        .find(|q| matches!(q.as_rule(), Rule::exp_number | Rule::exp_ratio))
        .ok_or_else(|| err(span.clone(), "missing exponent"))?;
    let mut negative = false;
    let mut nums: Vec<Pair<'_, Rule>> = Vec::new();
    for q in body.clone().into_inner() {
        match q.as_rule() {
            Rule::exp_sign => negative = q.as_str() == "-",
            Rule::number | Rule::int => nums.push(q),
            _ => {}
        }
    }
    let sign = if negative { -1.0 } else { 1.0 };
    if body.as_rule() == Rule::exp_number {
        let n = nums
            .first()
            .ok_or_else(|| err(span.clone(), "missing exponent"))?;
        let x = sign * parse_number(n)?;
        // `s^1/2` reads as (s^1)/2 by precedence, which is never what a user means.
        let after = src[span.end..].trim_start();
        if (in_unit || x == 1.0)
            && let Some(rest) = after.strip_prefix('/')
            && rest.trim_start().starts_with(|c: char| c.is_ascii_digit())
        {
            let digits = rest.trim_start();
            let tail = digits.len()
                - digits
                    .trim_start_matches(|c: char| c.is_ascii_digit())
                    .len();
            let end = src.len() - (digits.len() - tail);
            return Err(err_hint(
                span.start..end,
                "ambiguous exponent: `^1/2` would mean (x^1)/2",
                "write a fractional exponent in parentheses, e.g. `s^(1/2)`, or use `sqrt(...)`",
            ));
        }
        if x.fract() == 0.0 && x.abs() <= 2f64.powi(53) {
            return Ok(Exp::Int(x as i64));
        }
        return Ok(Exp::Real(x));
    }
    let int = |q: &Pair<'_, Rule>| -> Result<i64, ExprError> {
        q.as_str()
            .parse::<i64>()
            .ok()
            .filter(|n| *n <= i64::from(MAX_EXPONENT))
            .ok_or_else(|| {
                err_hint(
                    span_of(q),
                    "exponent too large",
                    format!("exponents are limited to ±{MAX_EXPONENT}"),
                )
            })
    };
    let n = int(nums
        .first()
        .ok_or_else(|| err(span.clone(), "missing exponent"))?)?;
    let d = match nums.get(1) {
        Some(q) => int(q)?,
        None => 1,
    };
    let n = if negative { -n } else { n };
    Rational::checked_new(n, d)
        .map(Exp::Ratio)
        .ok_or_else(|| err(span, "zero denominator in exponent"))
}

/// The exponent as a Rational usable on a dimension or unit, if it is one.
fn exp_rational(e: Exp, span: Range<usize>, what: &str) -> Result<Rational, ExprError> {
    match e {
        Exp::Int(n) if n.abs() <= i64::from(MAX_EXPONENT) => {
            Ok(Rational::checked_new(n, 1).expect("small integer"))
        }
        Exp::Int(_) => Err(err_hint(
            span,
            "exponent too large",
            format!("exponents are limited to ±{MAX_EXPONENT}"),
        )),
        Exp::Ratio(r) => Ok(r),
        Exp::Real(_) => Err(err_hint(
            span,
            format!("{what} can only be raised to an integer or a ratio"),
            "write a fractional exponent in parentheses, e.g. `s^(1/2)`",
        )),
    }
}

fn power(base: Ev, op: Pair<'_, Rule>, src: &str) -> Result<Ev, ExprError> {
    let op_span = span_of(&op);
    let span = base.span.start..op_span.end;
    let exp_pair = op
        .into_inner()
        .next()
        .ok_or_else(|| err(op_span.clone(), "missing exponent"))?;
    let exp = parse_exponent(exp_pair, src, false)?;
    base.no_celsius()?;
    if base.has_var {
        let n = match exp {
            Exp::Int(n) if n >= 0 => n,
            Exp::Ratio(r) if r.is_integer() && r.num() >= 0 => i64::from(r.num()),
            _ => {
                return Err(err_hint(
                    span,
                    "not a polynomial: dT and Tdot may only be raised to 0, 1, 2, …",
                    "thermal terms are polynomials: sums of coefficient·dT^n·Tdot^m",
                ));
            }
        };
        let (i, j) = base.degree();
        let too_big = |d: u32| i64::from(d) * n > i64::from(MAX_POLY_DEGREE);
        if too_big(i) || too_big(j) || n > i64::from(MAX_POLY_DEGREE) {
            return Err(err(
                span,
                format!("polynomial degree above {MAX_POLY_DEGREE}"),
            ));
        }
        let mut acc = Ev {
            poly: Polynomial::constant(1.0, Dimension::DIMENSIONLESS),
            has_var: true,
            celsius: None,
            span: span.clone(),
        };
        for _ in 0..n {
            acc = mul_ev(acc, &base, span.clone())?;
        }
        acc.span = span;
        return Ok(acc);
    }
    let x = base.poly.constant_term();
    let (value, dim) = if base.dim().is_dimensionless() {
        let v = match exp {
            Exp::Int(n) => match i32::try_from(n) {
                Ok(n) => x.powi(n),
                Err(_) => x.powf(n as f64),
            },
            Exp::Ratio(r) => crate::front::units::pow_rational(x, r),
            Exp::Real(r) => x.powf(r),
        };
        (v, Dimension::DIMENSIONLESS)
    } else {
        let r = exp_rational(exp, op_span, "a quantity with a dimension")?;
        let dim = base
            .dim()
            .checked_pow(r)
            .ok_or_else(|| overflow(span.clone()))?;
        (crate::front::units::pow_rational(x, r), dim)
    };
    if !value.is_finite() {
        return Err(not_finite(span));
    }
    Ok(Ev::constant(value, dim, span))
}

// --- arithmetic

fn binary(l: Ev, op: Rule, r: Ev) -> Result<Ev, ExprError> {
    let span = l.span.start..r.span.end;
    l.no_celsius()?;
    r.no_celsius()?;
    let out = match op {
        Rule::add | Rule::sub => {
            if l.dim() != r.dim() {
                let verb = if op == Rule::add { "add" } else { "subtract" };
                return Err(err_hint(
                    span,
                    format!("cannot {verb} {} and {}", l.dim(), r.dim()),
                    format!(
                        "every term of a sum must have the same dimension; the left side is {}, the right side {}",
                        in_units(&l.dim()),
                        in_units(&r.dim())
                    ),
                ));
            }
            let sign = if op == Rule::add { 1.0 } else { -1.0 };
            let mut terms = l.poly.terms;
            for (k, c) in r.poly.terms {
                *terms.entry(k).or_insert(0.0) += sign * c;
            }
            terms.retain(|_, c| *c != 0.0);
            Ev {
                poly: Polynomial {
                    dim: l.poly.dim,
                    terms,
                },
                has_var: l.has_var || r.has_var,
                celsius: None,
                span,
            }
        }
        Rule::mul => mul_ev(l, &r, span)?,
        Rule::div => {
            if r.has_var {
                return Err(err_hint(
                    r.span,
                    "dividing by an expression in dT or Tdot is not a polynomial",
                    "thermal terms are polynomials: sums of coefficient·dT^n·Tdot^m",
                ));
            }
            let c = r.poly.constant_term();
            if c == 0.0 {
                return Err(err(r.span, "division by zero"));
            }
            let dim = l
                .dim()
                .checked_div(&r.dim())
                .ok_or_else(|| overflow(span.clone()))?;
            let mut terms = l.poly.terms;
            for v in terms.values_mut() {
                *v /= c;
            }
            terms.retain(|_, c| *c != 0.0);
            Ev {
                poly: Polynomial { dim, terms },
                has_var: l.has_var,
                celsius: None,
                span,
            }
        }
        _ => return Err(err(span, "unexpected operator")),
    };
    if out.poly.terms.values().any(|c| !c.is_finite()) {
        return Err(not_finite(out.span));
    }
    Ok(out)
}

fn mul_ev(l: Ev, r: &Ev, span: Range<usize>) -> Result<Ev, ExprError> {
    let (li, lj) = l.degree();
    let (ri, rj) = r.degree();
    if li + ri > MAX_POLY_DEGREE || lj + rj > MAX_POLY_DEGREE {
        return Err(err(
            span,
            format!("polynomial degree above {MAX_POLY_DEGREE}"),
        ));
    }
    let dim = l
        .dim()
        .checked_mul(&r.dim())
        .ok_or_else(|| overflow(span.clone()))?;
    let mut terms: BTreeMap<(u32, u32), f64> = BTreeMap::new();
    for ((a, b), x) in &l.poly.terms {
        for ((c, d), y) in &r.poly.terms {
            *terms.entry((a + c, b + d)).or_insert(0.0) += x * y;
        }
    }
    terms.retain(|_, c| *c != 0.0);
    if terms.values().any(|c| !c.is_finite()) {
        return Err(not_finite(span));
    }
    Ok(Ev {
        poly: Polynomial { dim, terms },
        has_var: l.has_var || r.has_var,
        celsius: None,
        span,
    })
}

// --- units

/// Evaluates a `unit` pair. `top` allows a lone `degC` (an absolute temperature).
fn eval_unit(p: Pair<'_, Rule>, src: &str, top: bool) -> Result<Unit, ExprError> {
    let span = span_of(&p);
    let items: Vec<Pair<'_, Rule>> = p.into_inner().collect();
    if top && let [factor] = items.as_slice() {
        let parts: Vec<Pair<'_, Rule>> = factor.clone().into_inner().collect();
        if let [name] = parts.as_slice()
            && name.as_rule() == Rule::unit_name
        {
            return lookup(name).map(Unit::from_atom);
        }
    }
    let mut acc: Option<Unit> = None;
    let mut pending_div = false;
    for item in items {
        match item.as_rule() {
            Rule::unit_mul => pending_div = false,
            Rule::unit_div => pending_div = true,
            Rule::unit_factor | Rule::unit_one => {
                let f = if item.as_rule() == Rule::unit_one {
                    Unit::one()
                } else {
                    eval_unit_factor(item, src)?
                };
                acc = Some(match acc {
                    None => f,
                    Some(a) => {
                        let r = if pending_div {
                            a.checked_div(&f)
                        } else {
                            a.checked_mul(&f)
                        };
                        r.map_err(|e| unit_op_error(e, span.clone()))?
                    }
                });
            }
            _ => {}
        }
    }
    acc.ok_or_else(|| err(span, "missing unit"))
}

fn eval_unit_factor(p: Pair<'_, Rule>, src: &str) -> Result<Unit, ExprError> {
    let span = span_of(&p);
    let mut base: Option<Unit> = None;
    for q in p.into_inner() {
        let qspan = span_of(&q);
        match q.as_rule() {
            Rule::unit_name => {
                let a = lookup(&q)?;
                if a.is_affine() {
                    return Err(err_hint(
                        qspan,
                        "degC cannot be part of a compound unit",
                        AFFINE_HINT,
                    ));
                }
                base = Some(Unit::from_atom(a));
            }
            Rule::unit_group | Rule::unit_sqrt => {
                let sqrt = q.as_rule() == Rule::unit_sqrt;
                let inner = q
                    .into_inner()
                    .find(|r| r.as_rule() == Rule::unit)
                    .ok_or_else(|| err(qspan.clone(), "missing unit"))?;
                let u = eval_unit(inner, src, false)?;
                base = Some(if sqrt {
                    u.checked_pow(Rational::HALF)
                        .map_err(|e| unit_op_error(e, qspan))?
                } else {
                    u
                });
            }
            Rule::unit_pow => {
                let b = base
                    .take()
                    .ok_or_else(|| err(span.clone(), "missing unit"))?;
                let e = q
                    .into_inner()
                    .next()
                    .ok_or_else(|| err(qspan.clone(), "missing exponent"))?;
                let r = exp_rational(parse_exponent(e, src, true)?, qspan.clone(), "a unit")?;
                base = Some(
                    b.checked_pow(r)
                        .map_err(|e| unit_op_error(e, span.clone()))?,
                );
            }
            _ => {}
        }
    }
    base.ok_or_else(|| err(span, "missing unit"))
}

fn unit_op_error(e: UnitOpError, span: Range<usize>) -> ExprError {
    match e {
        UnitOpError::Affine => {
            err_hint(span, "degC cannot be part of a compound unit", AFFINE_HINT)
        }
        UnitOpError::Overflow => overflow(span),
        UnitOpError::NotFinite => err(span, "unit conversion factor is not finite"),
    }
}

fn lookup(p: &Pair<'_, Rule>) -> Result<Atom, ExprError> {
    let name = p.as_str();
    Atom::lookup(name).map_err(|u| {
        let looks_like_var =
            ["T", "dt", "DT", "Tdot", "tdot", "Tdt", "dTdt", "T_dot"].contains(&name);
        let fahrenheit = ["F", "degF", "°F", "fahrenheit", "Fahrenheit"].contains(&name);
        let hint = if looks_like_var {
            Some("the variables are `dT` (T − T_ref, in K) and `Tdot` (dT/dt, in K/s)".to_string())
        } else if fahrenheit {
            Some("Fahrenheit is not supported: write temperatures in degC or K".to_string())
        } else {
            u.suggestion.map(|s| format!("did you mean `{s}`?"))
        };
        ExprError {
            span: span_of(p),
            message: format!("unknown unit `{name}`"),
            hint,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI;

    const DEG: f64 = PI / 180.0;

    /// Relative agreement within a few ulp: the parser multiplies unit factors in its own
    /// canonical order, so the last bits may differ from a hand-written product.
    fn close(a: f64, b: f64) -> bool {
        a == b || (a - b).abs() <= 4.0 * f64::EPSILON * a.abs().max(b.abs())
    }

    fn q(src: &str) -> Quantity {
        match parse_value(src) {
            Ok(Value::Quantity(q)) => q,
            other => panic!("{src}: {other:?}"),
        }
    }

    fn poly(src: &str) -> Polynomial {
        match parse_value(src) {
            Ok(Value::Polynomial(p)) => p,
            other => panic!("{src}: {other:?}"),
        }
    }

    fn e(src: &str) -> ExprError {
        match parse_value(src) {
            Err(e) => e,
            Ok(v) => panic!("{src}: expected an error, got {v:?}"),
        }
    }

    fn d(unit: &str) -> Dimension {
        dim_of(unit).unwrap()
    }

    fn assert_q(src: &str, value: f64, dim: &str) {
        let got = q(src);
        assert!(close(got.value, value), "{src}: {} vs {value}", got.value);
        assert_eq!(got.dim, d(dim), "{src}");
    }

    fn assert_coeffs(p: &Polynomial, v: Var, want: &[f64]) {
        let got = p.coefficients(v).unwrap();
        assert_eq!(got.len(), want.len(), "{got:?} vs {want:?}");
        for (g, w) in got.iter().zip(want) {
            assert!(close(*g, *w), "{got:?} vs {want:?}");
        }
    }

    #[test]
    fn paper_quantities_in_si() {
        assert_q("0.04 deg/sqrt(h)", 0.04 * DEG / 60.0, "rad/s^(1/2)");
        assert!((q("0.04 deg/sqrt(h)").value - 1.1636e-5).abs() < 5e-10);
        assert_q("7 mV/(deg/s)", 7e-3 / DEG, "V·s/rad");
        assert!((q("7 mV/(deg/s)").value - 0.4010705).abs() < 1e-7);
        assert_q(
            "1.25 deg/h/sqrt(h)",
            1.25 * DEG / 3600.0 / 60.0,
            "rad/s^(3/2)",
        );
        // Same dimension as an ARW: per sqrt(Hz) is per sqrt(1/s).
        assert_q("2.4 deg/h/sqrt(Hz)", 2.4 * DEG / 3600.0, "rad/s^(1/2)");
        assert_q("0.1 %", 1e-3, "1");
        assert_q("50 ppm/K", 5e-5, "K^-1");
        assert_q("600 s", 600.0, "s");
        assert_q("600s", 600.0, "s");
        assert_q("2h", 7200.0, "s");
        assert_q("450 Hz", 450.0, "s^-1");
        assert_q("0.14 arcsec", 0.14 * PI / 648_000.0, "rad");
        assert_q("10 deg/h", 10.0 * DEG / 3600.0, "rad/s");
        assert_q("1 K/min", 1.0 / 60.0, "K/s");
        assert_q("3 µV", 3e-6, "V");
        assert_q("3 μV", 3e-6, "V");
        assert_q("2 kHz", 2e3, "Hz");
        assert_q("5 mrad", 5e-3, "rad");
        assert_q("20 ms", 0.02, "s");
        assert_q("3 arcmin", 3.0 * PI / 10_800.0, "rad");
        assert_q("1 ppb", 1e-9, "1");
        assert_q("12", 12.0, "1");
        assert_q("0.5°/h", 0.5 * DEG / 3600.0, "rad/s");
        assert_q("1 deg/hr", DEG / 3600.0, "rad/s");
        let t = q("-40 degC");
        assert_eq!((t.value, t.absolute_temperature), (233.15, true));
        assert_eq!(t.dim, Dimension::TEMPERATURE);
        assert_eq!(q("25 °C").value, 298.15);
        assert!(!q("300 K").absolute_temperature);
    }

    #[test]
    fn unit_exponents() {
        assert_q("2 K^2", 2.0, "K·K");
        assert_q("2 K^-1", 2.0, "1/K");
        assert_q("4 s^(1/2)", 4.0, "sqrt(s)");
        assert_q("4 s^(-3/2)", 4.0, "1/s/sqrt(s)");
        assert_q("1 h^(1/2)", 60.0, "s^(1/2)");
        assert_q("1 deg/h/h", DEG / 3600.0 / 3600.0, "rad/s^2");
        assert_q("1 V*s", 1.0, "V·s");
        assert_q("(2 s)^2", 4.0, "s^2");
        assert_q("sqrt(4 s^2)", 2.0, "s");
        assert_q("2^10", 1024.0, "1");
        // A number binds its unit tighter than `/`.
        assert_q("1/2 s", 0.5, "s^-1");
        let e = e("1 s^1/2");
        assert!(e.message.contains("ambiguous exponent"), "{e:?}");
        assert_eq!(e.span, 4..7);
        assert!(e.hint.unwrap().contains("s^(1/2)"));
        assert!(e_msg("1 s^0.5").contains("integer or a ratio"));
        assert!(e_msg("dT^1/2").contains("ambiguous exponent"));
        // Standard precedence where it is clearly meant: (dT^2)/2.
        assert_eq!(poly("dT^2/2").terms, BTreeMap::from([((2, 0), 0.5)]));
    }

    fn e_msg(src: &str) -> String {
        e(src).message
    }

    #[test]
    fn ranges() {
        match parse_value("-40 degC .. 60 degC").unwrap() {
            Value::Range(a, b) => {
                assert_eq!((a.value, b.value), (233.15, 333.15));
                assert!(a.absolute_temperature && b.absolute_temperature);
            }
            v => panic!("{v:?}"),
        }
        assert!(parse_value("1..2 kHz").is_err());
        match parse_value("1 kHz..2 kHz").unwrap() {
            Value::Range(a, b) => assert_eq!((a.value, b.value), (1e3, 2e3)),
            v => panic!("{v:?}"),
        }
    }

    #[test]
    fn range_errors() {
        let err = e("1 s .. 2 V");
        assert!(err.message.contains("time and voltage"), "{err:?}");
        let err = e("0 K .. dT");
        assert_eq!(err.span, 7..9);
        assert!(e_msg("1 s ..").starts_with("expected"));
    }

    #[test]
    fn vg910q_polynomials() {
        let b = poly("0.5 deg/h + 0.08 deg/h/K*dT - 2e-3 deg/h/K^2*dT^2 + 5e-5 deg/h/K^3*dT^3");
        assert_eq!(b.dim, Dimension::ANGULAR_RATE);
        let r = DEG / 3600.0;
        assert_coeffs(&b, Var::DT, &[0.5 * r, 0.08 * r, -2e-3 * r, 5e-5 * r]);
        assert_eq!(b.degree_in(Var::DT), 3);
        assert_eq!(b.degree_in(Var::Tdot), 0);
        assert_eq!(b.coefficients(Var::Tdot), None);

        let bt = poly("1.5 deg/h/(K/min) * Tdot");
        assert_eq!(bt.dim, Dimension::ANGULAR_RATE);
        assert_coeffs(&bt, Var::Tdot, &[0.0, 1.5 * r * 60.0]);

        let s = poly("50 ppm/K*dT + 0.2 ppm/K^2*dT^2 - 0.01 ppm/K^3*dT^3");
        assert_eq!(s.dim, Dimension::DIMENSIONLESS);
        assert_coeffs(&s, Var::DT, &[0.0, 50e-6, 0.2e-6, -0.01e-6]);

        let st = poly("20 ppm/(K/min)*Tdot");
        assert_coeffs(&st, Var::Tdot, &[0.0, 20e-6 * 60.0]);
    }

    #[test]
    fn polynomial_expansion() {
        let p = poly("(1 + 0.01/K*dT)^2");
        assert_coeffs(&p, Var::DT, &[1.0, 0.02, 1e-4]);
        let p = poly("-(dT - 2 K)*(dT + 2 K)");
        assert_coeffs(&p, Var::DT, &[4.0, 0.0, -1.0]);
        assert_eq!(p.dim, d("K^2"));
        let p = poly("2 deg/h/K/(K/s)*dT*Tdot + 1 deg/h");
        assert!(p.coefficients(Var::DT).is_none());
        assert_eq!(p.terms.len(), 2);
        assert!(close(p.terms[&(1, 1)], 2.0 * DEG / 3600.0));
        // Variables are reserved: the unit stops before `*dT`.
        let p = poly("3 deg/h/K*dT");
        assert_coeffs(&p, Var::DT, &[0.0, 3.0 * DEG / 3600.0]);
        // Cancels to a constant, still reported as a polynomial (it mentions dT).
        let p = poly("dT - dT + 1 K");
        assert!(p.is_constant());
        assert_eq!(
            parse_value("dT - dT + 1 K")
                .unwrap()
                .as_quantity()
                .unwrap()
                .value,
            1.0
        );
        assert!(close(p.eval(0.0, 0.0), 1.0));
        let b = poly("1 K + 2*dT + 3/K*dT^2");
        assert_eq!(b.eval(2.0, 0.0), 1.0 + 4.0 + 12.0);
        assert_eq!(poly("dT^0 * 1 s").terms, BTreeMap::from([((0, 0), 1.0)]));
    }

    #[test]
    fn non_polynomials_point_at_the_offender() {
        let x = e("1 + 1/dT");
        assert_eq!(x.span, 6..8);
        assert!(x.message.contains("dividing by"), "{x:?}");
        let x = e("2 * sqrt(dT)");
        assert_eq!(x.span, 4..12);
        let x = e("dT^0.5");
        assert_eq!(x.span, 0..6);
        assert!(x.message.contains("not a polynomial"));
        let x = e("1 + dT^-1");
        assert_eq!(x.span, 4..9);
        let x = e("1/(1 K + dT)");
        assert_eq!(x.span, 2..12);
        let x = e("dT^(1/2)");
        assert!(x.message.contains("not a polynomial"));
        assert!(e_msg("dT^40").contains("degree above"));
        assert!(e_msg("(1 + dT/K)^20 * (1 + dT/K)^20").contains("degree above"));
        assert_eq!(poly("(1 + dT/K)^16 * (1 + dT/K)^16").degree_in(Var::DT), 32);
    }

    #[test]
    fn dimension_mismatch_names_both() {
        let x = e("1 deg/h + 0.04 deg/sqrt(h)");
        assert_eq!(x.message, "cannot add angle/time and angle/time^(1/2)");
        assert_eq!(x.span, 0..26);
        let x = e("1 K + dT - 1 s");
        assert!(x.message.contains("subtract temperature and time"), "{x:?}");
        assert!(e_msg("1 Hz + 1 deg/s").contains("time^-1 and angle/time"));
    }

    #[test]
    fn degc_is_affine() {
        for (src, span) in [
            ("1 degC/min", 2..6),
            ("50 ppm/degC", 7..11),
            ("1 deg/h/degC", 8..12),
            ("2 degC^2", 2..6),
            ("1 K/(degC)", 5..9),
        ] {
            let x = e(src);
            assert_eq!(x.span, span, "{src}");
            assert!(x.message.contains("compound unit"), "{src}: {x:?}");
            assert!(x.hint.as_deref().unwrap().contains("1 K/min"), "{src}");
        }
        assert!(parse_value("1 K/min").is_ok());
        let x = e("20 degC * 2");
        assert_eq!(x.span, 0..7);
        assert!(x.hint.unwrap().contains("in K"));
        assert!(parse_value("20 degC + 1 K").is_err());
        assert!(parse_value("degC").is_err());
        assert!(parse_value("(20 degC)").is_ok());
        assert_eq!(q("-(20 degC)").value, 253.15);
    }

    #[test]
    fn unknown_units_suggest() {
        let x = e("10 deg/hour");
        assert_eq!(x.message, "unknown unit `hour`");
        assert_eq!(x.span, 7..11);
        let x = e("0.04 degs/sqrt(h)");
        assert_eq!(x.hint.as_deref(), Some("did you mean `deg`?"));
        let x = e("450 hz");
        assert_eq!(x.hint.as_deref(), Some("did you mean `Hz`?"));
        let x = e("1 deg/h/K * T");
        assert!(x.hint.unwrap().contains("`dT`"));
        let x = e("20 °F");
        assert!(x.hint.unwrap().contains("Fahrenheit"));
    }

    #[test]
    fn syntax_errors_are_readable() {
        let x = e("");
        assert_eq!(
            x.message,
            "expected a number, unit or variable, found end of input"
        );
        assert_eq!(x.span, 0..0);
        let x = e("0.04 deg/");
        assert_eq!(x.span, 9..9);
        assert!(
            x.message.starts_with("expected a number, unit or variable"),
            "{x:?}"
        );
        let x = e("1 2");
        assert!(x.message.contains("an operator"), "{x:?}");
        assert!(x.message.ends_with("found `2`"), "{x:?}");
        assert_eq!(x.span, 2..3);
        let x = e("7 mV/(deg/s");
        assert_eq!((x.message.as_str(), x.span), ("unclosed `(`", 5..6));
        let x = e("7 mV/deg/s)");
        assert_eq!((x.message.as_str(), x.span), ("unmatched `)`", 10..11));
        let x = e("2 (1 + dT)");
        assert_eq!(
            x.message,
            "expected an operator, `^`, `..` or end of input, found `(`"
        );
        assert!(x.hint.unwrap().contains('*'));
        let x = e("50 ppm/K dT");
        assert_eq!(x.span, 9..11);
        assert!(x.hint.unwrap().contains("50 ppm/K * dT"));
        let x = e("1,5 s");
        assert_eq!(x.span, 1..2);
        assert!(x.hint.unwrap().contains("decimal separator"));
        let x = e("1 s^");
        assert!(x.message.contains("exponent"), "{x:?}");
    }

    #[test]
    fn limits_and_overflow() {
        assert_eq!(e_msg("1e400 s"), "number is too large (not finite in f64)");
        assert_eq!(e_msg("1e300 s * 1e300 s"), "value is not finite");
        assert_eq!(e_msg("(1e200)^2"), "value is not finite");
        assert_eq!(e_msg("1 h^1000"), "unit conversion factor is not finite");
        assert!(e_msg("1 s^100000").contains("exponent"));
        assert!(e_msg("1 s^(1/0)").contains("zero denominator"));
        assert!(e_msg("1 s / 0").contains("division by zero"));
        assert!(e_msg("sqrt(-1)").contains("negative"));
        let deep = format!(
            "{}1{}",
            "(".repeat(MAX_DEPTH + 1),
            ")".repeat(MAX_DEPTH + 1)
        );
        assert!(e_msg(&deep).contains("nested"));
        let ok = format!("{}1 s{}", "(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH));
        assert_q(&ok, 1.0, "s");
        let negs = format!("{}1", "-".repeat(100_000));
        assert!(e_msg(&negs).contains("nested"));
        let mixed = format!("{}1{}", "-(".repeat(40), ")".repeat(40));
        assert!(e_msg(&mixed).contains("nested"));
        let long = vec!["1 s"; 20_000].join(" + ");
        assert_q(&long, 20_000.0, "s");
    }

    #[test]
    fn garbage_never_panics() {
        for src in [
            "\u{0}",
            "°",
            "µ",
            "%%",
            "..",
            "1..",
            "^",
            "(",
            ")",
            "sqrt",
            "sqrt()",
            "dT^",
            "1e",
            "e5",
            "1 s^(",
            "1 s^(1/",
            "--",
            "1 ** 2",
            "Tdot Tdot",
            "1 \u{202e}s",
            "🙂",
            "1 s^(-0/5)",
            "deg/deg",
            "1 ° C",
            "1 s·",
            "··",
            "1 * * dT",
            "2 s^-2147483648",
            "9999999999999999999 s^9",
            "dT^9007199254740993",
            "1 s^(2147483647/2147483646)",
        ] {
            let _ = parse_value(src);
            let _ = parse_unit(src);
        }
    }

    #[test]
    fn parse_unit_forms() {
        let u = parse_unit("deg/sqrt(h)").unwrap();
        assert_eq!(u.to_string(), "deg/h^(1/2)");
        assert_eq!(u.factor(), DEG / 60.0);
        assert_eq!(parse_unit("mV/(deg/s)").unwrap().to_string(), "s·mV/deg");
        assert_eq!(parse_unit("1/s").unwrap().to_string(), "s^-1");
        assert_eq!(
            parse_unit("1/K/s").unwrap(),
            parse_unit("K^-1·s^-1").unwrap()
        );
        assert_eq!(parse_unit("1").unwrap(), Unit::one());
        assert_eq!(parse_unit("uV").unwrap(), parse_unit("µV").unwrap());
        assert_eq!(parse_unit("degC").unwrap().offset(), CELSIUS_OFFSET);
        assert!(parse_unit("degC/min").is_err());
        assert!(parse_unit("deg/h/dT").is_err());
        assert!(parse_unit("2 s").is_err());
        for si in ["rad/s^(1/2)", "s·V/rad", "s^-1", "K^-1", "rad/s^(3/2)"] {
            let u = parse_unit(si).unwrap();
            assert_eq!(u.factor(), 1.0);
            assert_eq!(u.dim().si_unit(), si);
        }
    }

    #[test]
    fn extreme_dimensions_print_without_panicking() {
        let k = Rational::checked_new(-i64::from(i32::MAX), 1).unwrap();
        let z = Rational::ZERO;
        let p = Polynomial {
            dim: Dimension::new(z, z, k, z),
            terms: BTreeMap::from([((1, 0), 1.0)]),
        };
        assert!(p.to_string().ends_with("*dT"));
        let q = Quantity {
            value: 1.0,
            dim: p.dim,
            absolute_temperature: false,
        };
        assert!(Polynomial::from_coefficients(Var::DT, &[q, q], None).is_err());
    }

    #[test]
    fn coefficient_list_form() {
        let r = DEG / 3600.0;
        let c = |s: &str| q(s);
        let p = Polynomial::from_coefficients(
            Var::DT,
            &[
                c("0.5 deg/h"),
                c("0.08 deg/h/K"),
                c("-2e-3 deg/h/K^2"),
                c("5e-5 deg/h/K^3"),
            ],
            None,
        )
        .unwrap();
        assert_eq!(
            p,
            poly("0.5 deg/h + 0.08 deg/h/K*dT - 2e-3 deg/h/K^2*dT^2 + 5e-5 deg/h/K^3*dT^3")
        );
        assert_coeffs(&p, Var::DT, &[0.5 * r, 0.08 * r, -2e-3 * r, 5e-5 * r]);
        let x = Polynomial::from_coefficients(Var::DT, &[c("1 deg/h"), c("1 deg/h")], None)
            .unwrap_err();
        assert_eq!(x.index, 1);
        assert!(x.message.contains("angle/time/temperature"), "{x:?}");
        let x = Polynomial::from_coefficients(
            Var::Tdot,
            &[c("0 ppm"), c("20 ppm/(K/min)")],
            Some(Dimension::ANGULAR_RATE),
        )
        .unwrap_err();
        assert_eq!(x.index, 0);
        let p =
            Polynomial::from_coefficients(Var::Tdot, &[c("0"), c("20 ppm/(K/min)")], None).unwrap();
        assert_coeffs(&p, Var::Tdot, &[0.0, 20e-6 * 60.0]);
        assert!(Polynomial::from_coefficients(Var::DT, &[], None).is_err());
        assert!(Polynomial::from_coefficients(Var::DT, &[c("25 degC")], None).is_err());
    }

    #[test]
    fn printing_parses_back() {
        for src in [
            "0.04 deg/sqrt(h)",
            "7 mV/(deg/s)",
            "-40 degC",
            "1e-300 s",
            "-3 ppm",
            "2.4 deg/h/sqrt(Hz)",
            "0.5 deg/h + 0.08 deg/h/K*dT - 2e-3 deg/h/K^2*dT^2 + 5e-5 deg/h/K^3*dT^3",
            "1.5 deg/h/(K/min) * Tdot - 3 deg/h/K/(K/s)*dT*Tdot",
            "(1 + 0.01/K*dT)^2",
            "-dT",
            "dT - dT",
            "0 K .. 1 K",
        ] {
            let v = parse_value(src).unwrap();
            let printed = v.to_string();
            let back =
                parse_value(&printed).unwrap_or_else(|e| panic!("{src} -> {printed}: {e:?}"));
            assert_eq!(back, v, "{src} -> {printed}");
        }
        assert_eq!(
            q("0.04 deg/sqrt(h)").to_string(),
            "1.1635528346628864e-5 rad/s^(1/2)"
        );
        assert_eq!(q("-40 degC").to_string(), "-40 degC");
        assert_eq!(poly("2 ppm/K*dT").to_string(), "2e-6 K^-1*dT");
    }

    #[test]
    fn deep_nesting_fits_a_small_stack() {
        // The CLI and the checker may run on a 2 MiB thread in a debug build; every input
        // within the nesting limit must parse there. Checked with
        // `CARGO_PROFILE_TEST_OPT_LEVEL=0 cargo test -p sagnac-compiler --lib deep_nesting`.
        let n = MAX_DEPTH;
        let inputs = [
            format!("{}1 s{}", "(".repeat(n), ")".repeat(n)),
            format!("{}1 s{}", "-(".repeat(n / 2), ")".repeat(n / 2)),
            format!("{}4{}", "sqrt(".repeat(n), ")".repeat(n)),
            format!("1 s/{}s{}", "(".repeat(n), ")".repeat(n)),
            format!("{}dT{}", "(1 K + ".repeat(n), ")".repeat(n)),
            // s^(1/2^64) overflows the exponent: an error, not a panic.
            format!("1 s/{}s{}", "sqrt(".repeat(n), ")".repeat(n)),
        ];
        let t = std::thread::Builder::new()
            .stack_size(2 << 20)
            .spawn(move || {
                inputs
                    .iter()
                    .map(|s| parse_value(s).is_ok())
                    .collect::<Vec<_>>()
            })
            .unwrap();
        assert_eq!(t.join().unwrap(), vec![true, true, true, true, true, false]);
    }
}
