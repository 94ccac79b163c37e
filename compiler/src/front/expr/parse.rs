//! The pest glue: the grammar, a bracket pre-scan (precise messages, bounded depth) and
//! pest's errors turned into messages that name what was expected.

use std::ops::Range;

use pest::iterators::Pair;

use super::value::*;

pub(super) mod grammar {
    #[derive(pest_derive::Parser)]
    #[grammar = "front/expr/expr.pest"]
    pub struct ExprParser;
}
pub(super) use grammar::{ExprParser, Rule};

/// Checks parentheses before pest runs: gives precise messages for unbalanced ones, and
/// bounds the recursion depth of the generated parser.
pub(super) fn prescan(src: &str) -> Result<(), ExprError> {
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

pub(super) fn too_deep(span: Range<usize>) -> ExprError {
    err(
        span,
        format!("expression nested more than {MAX_DEPTH} levels deep"),
    )
}

/// Turns pest's error into a message naming what was expected and what was found.
pub(super) fn syntax_error(src: &str, e: &pest::error::Error<Rule>, unit_mode: bool) -> ExprError {
    let pos = match e.location {
        pest::error::InputLocation::Pos(p) => p,
        pest::error::InputLocation::Span((s, _)) => s,
    }
    .min(src.len());
    let (seen, wants) = expected_kinds(e, unit_mode);
    let rest = &src[pos..];
    let (found_len, found) = found_token(rest);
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
    } else if seen[3] && !unit_mode && is_qualifier(rest) {
        Some("a qualifier (`typ`, `max`, `min`, `1σ`) may follow a value only in `datasheet:`; here write the value alone".to_string())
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

/// `rest` starts with a datasheet qualifier word.
fn is_qualifier(rest: &str) -> bool {
    let word: String = rest
        .chars()
        .take_while(|c| c.is_alphanumeric() || *c == '_')
        .collect();
    ["typ", "typical", "max", "min", "1σ", "1sigma"].contains(&word.as_str())
}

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

/// The kinds of token pest expected (flags in [`ORDER`]), and their names in that order.
fn expected_kinds(
    e: &pest::error::Error<Rule>,
    unit_mode: bool,
) -> ([bool; ORDER.len()], Vec<&'static str>) {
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
                | Rule::plus_minus
                // An empty input reports only the top rule.
                | Rule::value_top
                | Rule::datasheet_top
                | Rule::expr => usize::from(unit_mode),
                Rule::unit
                | Rule::unit_factor
                | Rule::unit_name
                | Rule::unit_sqrt
                | Rule::unit_one
                | Rule::unit_inv
                | Rule::unit_group
                | Rule::sqrt_kw
                | Rule::root_sign => 1,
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
    (seen, wants)
}

/// The token at the error: its byte length and how a message names it.
fn found_token(rest: &str) -> (usize, String) {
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
    (found_len, found)
}

// ---------------------------------------------------------------------------------------
// Evaluation

/// The pair's byte range without the trailing whitespace pest's implicit `WHITESPACE`
/// leaves inside a rule.
pub(super) fn span_of(p: &Pair<'_, Rule>) -> Range<usize> {
    let start = p.as_span().start();
    start..start + p.as_str().trim_end().len()
}

/// A `number` pair as a finite f64.
pub(super) fn parse_number(p: &Pair<'_, Rule>) -> Result<f64, ExprError> {
    let span = span_of(p);
    let x: f64 = p
        .as_str()
        .parse()
        .map_err(|_| err(span.clone(), "not a number"))?;
    if !x.is_finite() {
        return Err(err(span, "number is too large (not finite in f64)"));
    }
    let mantissa = p.as_str().split(['e', 'E']).next().unwrap_or("");
    if x == 0.0 && mantissa.bytes().any(|b| matches!(b, b'1'..=b'9')) {
        return Err(err(span, "number is too small (it underflows to 0 in f64)"));
    }
    Ok(x)
}
