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

use pest::Parser as _;

use crate::front::units::{Dimension, Unit};

mod eval;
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
    CoefficientError, ExprError, MAX_DEPTH, MAX_POLY_DEGREE, Polynomial, Quantity, Value, Var,
};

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
