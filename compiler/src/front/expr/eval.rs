//! The evaluator: a pest pair tree → a polynomial in SI with its dimension, through pest's
//! Pratt parser, with every arithmetic step checked for dimension, degree and overflow.

use std::collections::BTreeMap;
use std::ops::Range;
use std::sync::LazyLock;

use pest::iterators::Pair;
use pest::pratt_parser::{Assoc, Op, PrattParser};

use super::parse::*;
use super::unit::*;
use super::value::*;
use crate::front::units::{Dimension, Rational};

pub(super) fn range_bound(e: &Ev) -> Result<Quantity, ExprError> {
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

pub(super) fn finish(e: Ev) -> Value {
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

/// An evaluated sub-expression.
#[derive(Clone, Debug)]
pub(super) struct Ev {
    pub(super) poly: Polynomial,
    /// Mentions dT or Tdot (decides polynomial vs quantity, and what may be divided by).
    pub(super) has_var: bool,
    /// `Some(c)` for a plain `c degC` (possibly negated); `poly` then holds it in K.
    pub(super) celsius: Option<Celsius>,
    pub(super) span: Range<usize>,
}

impl Ev {
    pub(super) fn constant(value: f64, dim: Dimension, span: Range<usize>) -> Ev {
        Ev {
            poly: Polynomial::constant(value, dim),
            has_var: false,
            celsius: None,
            span,
        }
    }

    pub(super) fn dim(&self) -> Dimension {
        self.poly.dim
    }

    pub(super) fn no_celsius(&self) -> Result<(), ExprError> {
        match self.celsius {
            Some(_) => Err(err_hint(
                self.span.clone(),
                "an absolute temperature in degC cannot be used in arithmetic",
                AFFINE_HINT,
            )),
            None => Ok(()),
        }
    }

    pub(super) fn degree(&self) -> (u32, u32) {
        (self.poly.degree_in(Var::DT), self.poly.degree_in(Var::Tdot))
    }
}

pub(super) static PRATT: LazyLock<PrattParser<Rule>> = LazyLock::new(|| {
    PrattParser::new()
        .op(Op::infix(Rule::add, Assoc::Left) | Op::infix(Rule::sub, Assoc::Left))
        .op(Op::infix(Rule::mul, Assoc::Left) | Op::infix(Rule::div, Assoc::Left))
        .op(Op::prefix(Rule::neg) | Op::prefix(Rule::pos))
        .op(Op::postfix(Rule::power))
});

pub(super) fn eval_expr(pair: Pair<'_, Rule>, src: &str, depth: usize) -> Result<Ev, ExprError> {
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

pub(super) fn eval_primary(p: Pair<'_, Rule>, src: &str, depth: usize) -> Result<Ev, ExprError> {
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
                    if v == 0.0 && x != 0.0 {
                        return Err(err(
                            span,
                            "value is too small (it underflows to 0 in SI units)",
                        ));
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

pub(super) fn nested(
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

/// "in K^2", or "dimensionless", for messages.
pub(super) fn in_units(d: &Dimension) -> String {
    if d.is_dimensionless() {
        "dimensionless".into()
    } else {
        format!("in {}", d.si_unit())
    }
}

pub(super) fn power(base: Ev, op: Pair<'_, Rule>, src: &str) -> Result<Ev, ExprError> {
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

pub(super) fn binary(l: Ev, op: Rule, r: Ev) -> Result<Ev, ExprError> {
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

pub(super) fn mul_ev(l: Ev, r: &Ev, span: Range<usize>) -> Result<Ev, ExprError> {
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
