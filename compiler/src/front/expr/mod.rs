//! The expression language: quantities with units, ranges and polynomials in `dT`, `Tdot`.
//!
//! ```text
//! 0.04 deg/sqrt(h)          quantity (number + unit; the unit binds tighter than operators)
//! -40 degC .. 60 degC       range (a lone degC is an absolute temperature)
//! ±490 deg/s                a symmetric value (a magnitude, or the range -x .. x)
//! 0.5 deg/h + 0.08 deg/h/K*dT - 2e-3 deg/h/K^2*dT^2
//!                           polynomial in dT = T - T_ref [K] and Tdot [K/s]
//! ```
//!
//! Entry points: [`parse_value`], [`parse_unit`], [`Polynomial::from_coefficients`].
//! Every result is in SI (rad, s, K, V) and finite. Errors carry byte spans into the
//! parsed string; no input panics (nesting is limited to [`MAX_DEPTH`]).

use pest::Parser as _;

use crate::front::units::{Dimension, Unit};

mod eval;
#[cfg(test)]
mod notation_tests;
mod parse;
#[cfg(test)]
mod tests;
mod unit;
mod value;

use eval::{eval_expr, finish, range_bound};
use parse::{ExprParser, Rule, prescan, syntax_error};
use unit::eval_unit;
use value::{err, err_hint};

pub use value::{
    CoefficientError, DatasheetValue, ExprError, MAX_DEPTH, MAX_POLY_DEGREE, Polynomial, Qualifier,
    Quantity, Value, Var,
};

/// Parses a quantity, a range, a `±` value or a polynomial.
pub fn parse_value(src: &str) -> Result<Value, ExprError> {
    parse_top(src, Rule::value_top).map(|d| d.value)
}

/// Parses a datasheet value: [`parse_value`]'s language, optionally followed by a qualifier
/// (`typ`, `typical`, `max`, `min`, `1σ`, `1sigma`; `3σ` is read and left to the caller).
pub fn parse_datasheet_value(src: &str) -> Result<DatasheetValue, ExprError> {
    parse_top(src, Rule::datasheet_top)
}

fn parse_top(src: &str, rule: Rule) -> Result<DatasheetValue, ExprError> {
    prescan(src)?;
    let top = ExprParser::parse(rule, src)
        .map_err(|e| syntax_error(src, &e, false))?
        .next()
        .ok_or_else(|| err(0..src.len(), "empty expression"))?;
    let mut inner = top.into_inner().peekable();
    let symmetric = inner
        .next_if(|p| p.as_rule() == Rule::plus_minus)
        .map(|p| p.as_span().start());
    let first = inner
        .next()
        .ok_or_else(|| err(0..src.len(), "empty expression"))?;
    let lo = eval_expr(first, src, 0)?;
    let mut qualifier = None;
    let mut value = match symmetric {
        Some(start) => Some(plus_minus(lo.clone(), start)?),
        None => None,
    };
    while let Some(op) = inner.next() {
        match op.as_rule() {
            Rule::range_op => {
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
                value = Some(Value::Range(a, b));
            }
            Rule::qualifier => qualifier = Some((qualifier_of(&op), parse::span_of(&op))),
            _ => {}
        }
    }
    Ok(DatasheetValue {
        value: value.unwrap_or_else(|| finish(lo)),
        qualifier,
    })
}

/// `±x`: x must be a plain non-negative quantity (not a polynomial, not an absolute degC).
fn plus_minus(e: eval::Ev, start: usize) -> Result<Value, ExprError> {
    let span = start..e.span.end;
    if e.celsius.is_some() {
        return Err(err_hint(
            span,
            "`±` on an absolute temperature in degC is ambiguous",
            "write the range out, e.g. `-40 degC .. 40 degC`",
        ));
    }
    let q = range_bound(&e).map_err(|mut x| {
        x.message = "`±` takes a quantity, not an expression in dT or Tdot".into();
        x
    })?;
    if q.value < 0.0 {
        return Err(err_hint(
            span,
            "`±` takes a magnitude, found a negative value",
            "write e.g. `±490 deg/s`",
        ));
    }
    Ok(Value::Symmetric(q))
}

fn qualifier_of(p: &pest::iterators::Pair<'_, Rule>) -> Qualifier {
    let body = p.clone().into_inner().next();
    match body {
        Some(b) if b.as_rule() == Rule::q_sigma => {
            let digits: String = b
                .as_str()
                .chars()
                .take_while(char::is_ascii_digit)
                .collect();
            Qualifier::Sigma(digits.parse().unwrap_or(u32::MAX))
        }
        Some(b) => match b.as_str() {
            "max" => Qualifier::Max,
            "min" => Qualifier::Min,
            _ => Qualifier::Typical,
        },
        None => Qualifier::Typical,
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
