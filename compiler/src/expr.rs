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

use crate::units::{Atom, CELSIUS_OFFSET, Dimension, MAX_EXPONENT, Rational, Unit, UnitOpError};

mod grammar {
    #[derive(pest_derive::Parser)]
    #[grammar = "expr.pest"]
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
            Value::Quantity(q) if !q.absolute_temperature => Some(Polynomial::constant(q.value, q.dim)),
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
            .checked_mul(&Var::Tdot.dim().checked_pow(Rational::checked_new(i64::from(j), 1)?)?)?;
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
                .expect("degree ≤ MAX_POLY_DEGREE keeps exponents small");
            if q.dim != want {
                return Err(CoefficientError {
                    index: i,
                    message: format!(
                        "coefficient {i} (of {}^{i}) should be {want}, found {}",
                        var.name(),
                        q.dim
                    ),
                    hint: Some(format!("write it in {}, e.g. `1 {}`", want.si_unit(), want.si_unit())),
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
            write!(f, "{} degC", fmt_num(self.value - CELSIUS_OFFSET))
        } else {
            f.write_str(&fmt_with_unit(self.value, self.dim))
        }
    }
}

impl fmt::Display for Polynomial {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.terms.is_empty() {
            // A zero that still parses back as a polynomial of this dimension.
            let d = self.coefficient_dim(1, 0).ok_or(fmt::Error)?;
            return write!(f, "{}*dT", fmt_with_unit(0.0, d));
        }
        for (n, ((i, j), c)) in self.terms.iter().enumerate() {
            let d = self.coefficient_dim(*i, *j).ok_or(fmt::Error)?;
            let body = fmt_with_unit(c.abs(), d);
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
    let first = inner.next().ok_or_else(|| err(0..src.len(), "empty expression"))?;
    let lo = eval_expr(first, src, 0)?;
    match inner.next() {
        Some(op) if op.as_rule() == Rule::range_op => {
            let second = inner
                .next()
                .ok_or_else(|| err(op.as_span().end()..src.len(), "a range needs an upper bound"))?;
            let hi = eval_expr(second, src, 0)?;
            let (a, b) = (range_bound(&lo)?, range_bound(&hi)?);
            if a.dim != b.dim {
                return Err(err_hint(
                    lo.span.start..hi.span.end,
                    format!("the bounds of a range differ in dimension: {} and {}", a.dim, b.dim),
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
        Some(p) if p.as_rule() == Rule::unit => eval_unit(p, src, true),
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
            value: c + CELSIUS_OFFSET,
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
            ')' => {
                if open.pop().is_none() {
                    return Err(err_hint(i..i + 1, "unmatched `)`", "remove it or add a `(` before it"));
                }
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
    err(span, format!("expression nested more than {MAX_DEPTH} levels deep"))
}

/// Turns pest's error into a message naming what was expected and what was found.
fn syntax_error(src: &str, e: &pest::error::Error<Rule>, unit_mode: bool) -> ExprError {
    let pos = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    }
    .min(src.len());
    let mut wants: Vec<&str> = Vec::new();
    if let pest::error::ErrorVariant::ParsingError { positives, .. } = &e.variant {
        for r in positives {
            let w = match r {
                Rule::number
                | Rule::quantity
                | Rule::call
                | Rule::variable
                | Rule::group
                | Rule::bare_unit
                | Rule::neg
                | Rule::pos
                | Rule::expr => "a number, unit or variable",
                Rule::unit | Rule::unit_factor | Rule::unit_name | Rule::unit_sqrt | Rule::unit_one
                | Rule::unit_group | Rule::sqrt_kw => {
                    if unit_mode {
                        "a unit"
                    } else {
                        "a number, unit or variable"
                    }
                }
                Rule::lparen => "`(`",
                Rule::rparen => "`)`",
                Rule::add | Rule::sub | Rule::mul | Rule::div | Rule::unit_mul | Rule::unit_div => {
                    "an operator"
                }
                Rule::power | Rule::unit_pow => "`^`",
                Rule::exponent | Rule::exp_number | Rule::exp_ratio | Rule::exp_sign | Rule::int => {
                    "an exponent such as `2`, `-1` or `(1/2)`"
                }
                Rule::range_op => "`..`",
                Rule::EOI => "end of input",
                _ => continue,
            };
            if !wants.contains(&w) {
                wants.push(w);
            }
        }
    }
    // `(` is implied when a value is expected.
    if wants.contains(&"a number, unit or variable") || wants.contains(&"a unit") {
        wants.retain(|w| *w != "`(`");
    }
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
    let hint = if rest.starts_with('(') && !unit_mode {
        Some("write `*` for a product: `2 * (1 + dT)`".to_string())
    } else {
        None
    };
    ExprError {
        span: pos..pos + found_len,
        message: format!("expected {expected}, found {found}"),
        hint,
    }
}

// ---------------------------------------------------------------------------------------
// Evaluation

/// An evaluated sub-expression.
#[derive(Clone, Debug)]
struct Ev {
    poly: Polynomial,
    /// Mentions dT or Tdot (decides polynomial vs quantity, and what may be divided by).
    has_var: bool,
    /// `Some(c)` for a plain `c degC` (possibly negated); `poly` then holds it in K.
    celsius: Option<f64>,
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

fn span_of(p: &Pair<'_, Rule>) -> Range<usize> {
    p.as_span().start()..p.as_span().end()
}

fn eval_expr(pair: Pair<'_, Rule>, src: &str, depth: usize) -> Result<Ev, ExprError> {
    // The Pratt parser recurses once per prefix operator: bound runs of them.
    let mut run = 0usize;
    let mut run_start = 0usize;
    for p in pair.clone().into_inner() {
        if matches!(p.as_rule(), Rule::neg | Rule::pos) {
            if run == 0 {
                run_start = p.as_span().start();
            }
            run += 1;
            if depth + run > MAX_DEPTH {
                return Err(too_deep(run_start..p.as_span().end()));
            }
        } else {
            run = 0;
        }
    }
    PRATT
        .map_primary(|p| eval_primary(p, src, depth))
        .map_prefix(|op, rhs| {
            let mut r = rhs?;
            r.span = op.as_span().start()..r.span.end;
            if op.as_rule() == Rule::neg {
                if let Some(c) = r.celsius.as_mut() {
                    *c = -*c;
                    r.poly = Polynomial::constant(*c + CELSIUS_OFFSET, Dimension::TEMPERATURE);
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
            let num = inner.next().ok_or_else(|| err(span.clone(), "missing number"))?;
            let x = parse_number(&num)?;
            match inner.next() {
                None => Ok(Ev::constant(x, Dimension::DIMENSIONLESS, span)),
                Some(u) => {
                    let unit = eval_unit(u, src, true)?;
                    if unit.is_affine() {
                        let mut e = Ev::constant(unit.to_si(x), Dimension::TEMPERATURE, span);
                        e.celsius = Some(x);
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
            let dim = arg.dim().checked_pow(Rational::HALF).ok_or_else(|| overflow(span.clone()))?;
            Ok(Ev::constant(x.sqrt(), dim, span))
        }
        Rule::variable => {
            let v = if p.as_str() == "dT" { Var::DT } else { Var::Tdot };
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
            let u = p.into_inner().next().ok_or_else(|| err(span.clone(), "missing unit"))?;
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

fn nested(inner: Pair<'_, Rule>, src: &str, depth: usize, span: Range<usize>) -> Result<Ev, ExprError> {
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

fn not_finite(span: Range<usize>) -> ExprError {
    err_hint(span, "value is not finite", "the result overflows a 64-bit float")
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

fn parse_exponent(p: Pair<'_, Rule>, src: &str) -> Result<Exp, ExprError> {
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
        let n = nums.first().ok_or_else(|| err(span.clone(), "missing exponent"))?;
        let x = sign * parse_number(n)?;
        // `s^1/2` reads as (s^1)/2 by precedence, which is never what a user means.
        let after = src[span.end..].trim_start();
        if let Some(rest) = after.strip_prefix('/')
            && rest.trim_start().starts_with(|c: char| c.is_ascii_digit())
        {
            return Err(err_hint(
                span,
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
            .ok_or_else(|| err_hint(span_of(q), "exponent too large", format!("exponents are limited to ±{MAX_EXPONENT}")))
    };
    let n = int(nums.first().ok_or_else(|| err(span.clone(), "missing exponent"))?)?;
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
        Exp::Int(_) => Err(err_hint(span, "exponent too large", format!("exponents are limited to ±{MAX_EXPONENT}"))),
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
    let exp = parse_exponent(exp_pair, src)?;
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
            return Err(err(span, format!("polynomial degree above {MAX_POLY_DEGREE}")));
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
            Exp::Ratio(r) => crate::units::pow_rational(x, r),
            Exp::Real(r) => x.powf(r),
        };
        (v, Dimension::DIMENSIONLESS)
    } else {
        let r = exp_rational(exp, op_span, "a quantity with a dimension")?;
        let dim = base.dim().checked_pow(r).ok_or_else(|| overflow(span.clone()))?;
        (crate::units::pow_rational(x, r), dim)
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
                        "the left side is in {}, the right side in {}; every term must have the same dimension",
                        l.dim().si_unit(),
                        r.dim().si_unit()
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
                poly: Polynomial { dim: l.poly.dim, terms },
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
            let dim = l.dim().checked_div(&r.dim()).ok_or_else(|| overflow(span.clone()))?;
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
        return Err(err(span, format!("polynomial degree above {MAX_POLY_DEGREE}")));
    }
    let dim = l.dim().checked_mul(&r.dim()).ok_or_else(|| overflow(span.clone()))?;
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
    if top
        && let [factor] = items.as_slice()
    {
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
            Rule::unit_factor => {
                let f = eval_unit_factor(item, src)?;
                acc = Some(match acc {
                    None => f,
                    Some(a) => {
                        let r = if pending_div { a.checked_div(&f) } else { a.checked_mul(&f) };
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
                let b = base.take().ok_or_else(|| err(span.clone(), "missing unit"))?;
                let e = q
                    .into_inner()
                    .next()
                    .ok_or_else(|| err(qspan.clone(), "missing exponent"))?;
                let r = exp_rational(parse_exponent(e, src)?, qspan.clone(), "a unit")?;
                base = Some(b.checked_pow(r).map_err(|e| unit_op_error(e, span.clone()))?);
            }
            _ => {}
        }
    }
    base.ok_or_else(|| err(span, "missing unit"))
}

fn unit_op_error(e: UnitOpError, span: Range<usize>) -> ExprError {
    match e {
        UnitOpError::Affine => err_hint(span, "degC cannot be part of a compound unit", AFFINE_HINT),
        UnitOpError::Overflow => overflow(span),
        UnitOpError::NotFinite => err(span, "unit conversion factor is not finite"),
    }
}

fn lookup(p: &Pair<'_, Rule>) -> Result<Atom, ExprError> {
    let name = p.as_str();
    Atom::lookup(name).map_err(|u| {
        let looks_like_var = ["T", "dt", "DT", "Tdot", "tdot", "Tdt", "dTdt", "T_dot"].contains(&name);
        let hint = if looks_like_var {
            Some("the variables are `dT` (T − T_ref, in K) and `Tdot` (dT/dt, in K/s)".to_string())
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

