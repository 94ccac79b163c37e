//! Unit expressions and exponents: `deg/sqrt(h)`, `s^(-3/2)` → a [`Unit`] from the unit table.

use std::ops::Range;

use pest::iterators::Pair;

use super::parse::*;
use super::value::*;
use crate::front::units::{Atom, MAX_EXPONENT, Rational, Unit, UnitOpError};

// --- exponents

/// A written exponent.
#[derive(Clone, Copy, Debug)]
pub(super) enum Exp {
    Int(i64),
    Ratio(Rational),
    Real(f64),
}

/// `in_unit`: the exponent of a unit factor, where `K^2/3` can only be a mistake; in an
/// expression `dT^2/2` is a legitimate (dT^2)/2, so only `^1/n` is flagged there.
pub(super) fn parse_exponent(
    p: Pair<'_, Rule>,
    src: &str,
    in_unit: bool,
) -> Result<Exp, ExprError> {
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
        // A whole number too large for an integer is an integer exponent that is too large,
        // not "not an integer".
        if x.fract() == 0.0 || !x.is_finite() {
            return Err(err_hint(
                span_of(n),
                "exponent too large",
                format!("exponents are limited to ±{MAX_EXPONENT}"),
            ));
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
pub(super) fn exp_rational(e: Exp, span: Range<usize>, what: &str) -> Result<Rational, ExprError> {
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

/// Evaluates a `unit` pair. `top` allows a lone `degC` (an absolute temperature).
pub(super) fn eval_unit(p: Pair<'_, Rule>, src: &str, top: bool) -> Result<Unit, ExprError> {
    let span = span_of(&p);
    let items: Vec<Pair<'_, Rule>> = p.into_inner().collect();
    if top && let [factor] = items.as_slice() {
        let parts: Vec<Pair<'_, Rule>> = factor.clone().into_inner().collect();
        if let [name] = parts.as_slice()
            && name.as_rule() == Rule::unit_name
            && !name.as_str().starts_with("rt")
        {
            return lookup(name).map(Unit::from_atom);
        }
        // `(degC)` alone is still the absolute temperature.
        if let [group] = parts.as_slice()
            && group.as_rule() == Rule::unit_group
            && let Some(inner) = group
                .clone()
                .into_inner()
                .find(|r| r.as_rule() == Rule::unit)
        {
            return eval_unit(inner, src, true);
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

pub(super) fn eval_unit_factor(p: Pair<'_, Rule>, src: &str) -> Result<Unit, ExprError> {
    let span = span_of(&p);
    let mut base: Option<Unit> = None;
    for q in p.into_inner() {
        let qspan = span_of(&q);
        match q.as_rule() {
            Rule::unit_name => base = Some(compound_name(&q)?),
            Rule::unit_group | Rule::unit_sqrt => {
                let sqrt = q.as_rule() == Rule::unit_sqrt;
                let inner = q
                    .into_inner()
                    .find(|r| matches!(r.as_rule(), Rule::unit | Rule::unit_inv | Rule::unit_name))
                    .ok_or_else(|| err(qspan.clone(), "missing unit"))?;
                let u = if inner.as_rule() == Rule::unit_name {
                    compound_name(&inner)?
                } else {
                    eval_unit(inner, src, false)?
                };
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

/// A unit name inside a compound unit. There `degC` is a temperature *difference* and equals
/// `K` (`40 ppm/degC`, `1 degC/min`): every datasheet means that, and a difference has no
/// offset. `rtHz`, `rth`, `rthr` are √Hz, √h (the ASCII spellings datasheets use).
fn compound_name(q: &Pair<'_, Rule>) -> Result<Unit, ExprError> {
    if let Some(rest) = q.as_str().strip_prefix("rt")
        && ["Hz", "h", "hr", "s"].contains(&rest)
        && let Ok(a) = Atom::lookup(rest)
    {
        return Unit::from_atom(a)
            .checked_pow(Rational::HALF)
            .map_err(|e| unit_op_error(e, span_of(q)));
    }
    let a = lookup(q)?;
    if a.is_affine() {
        return Ok(Unit::from_atom(
            Atom::lookup("K").expect("K is in the table"),
        ));
    }
    Ok(Unit::from_atom(a))
}

pub(super) fn unit_op_error(e: UnitOpError, span: Range<usize>) -> ExprError {
    match e {
        UnitOpError::Affine => {
            err_hint(span, "degC cannot be part of a compound unit", AFFINE_HINT)
        }
        UnitOpError::Overflow => overflow(span),
        UnitOpError::NotFinite => err(span, "unit conversion factor is not finite"),
    }
}

pub(super) fn lookup(p: &Pair<'_, Rule>) -> Result<Atom, ExprError> {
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
