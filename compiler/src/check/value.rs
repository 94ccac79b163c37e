//! Values with units: the bridge from YAML scalars to the expression language (`expr`), and the
//! dimension/sign checks every quantity goes through. This is the only checker module that
//! knows the expression language's types.

use std::ops::Range;

use super::reader::Ctx;
use crate::front::syntax::{Kind, Node};
use crate::ir::{Interval, Poly, Qualifier, Quantity, Written};

use crate::front::expr::{self, ExprError as PErr, Quantity as Qv, Value as Parsed, Var};
use crate::front::units::Dimension as Dim;

/// The parsed value and its qualifier (only datasheet values may have one).
fn parse_text(text: &str, datasheet: bool) -> Result<(Parsed, Option<Qualifier>), PErr> {
    if !datasheet {
        return expr::parse_value(text).map(|v| (v, None));
    }
    let d = expr::parse_datasheet_value(text)?;
    let qualifier = match d.qualifier {
        None => None,
        Some((expr::Qualifier::Typical, _)) => Some(Qualifier::Typical),
        Some((expr::Qualifier::Max, _)) => Some(Qualifier::Max),
        Some((expr::Qualifier::Min, _)) => Some(Qualifier::Min),
        Some((expr::Qualifier::Sigma(1), _)) => Some(Qualifier::OneSigma),
        Some((expr::Qualifier::Sigma(k), span)) => {
            return Err(PErr {
                span,
                message: format!("a {k}σ figure: datasheet values here are 1σ"),
                hint: Some(format!(
                    "divide the value by {k} and write `1σ` after it (a {k}σ bound is {k} standard deviations)"
                )),
            });
        }
    };
    Ok((d.value, qualifier))
}

/// Which signs a value may take.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Sign {
    Any,
    /// ≥ 0 (noise intensities: 0 means "term absent").
    NonNeg,
    /// > 0.
    Pos,
}

/// What a key expects: its name in messages, its SI unit (parseable), a typical value.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Expect {
    pub what: &'static str,
    pub unit: &'static str,
    pub example: &'static str,
    pub sign: Sign,
}

impl Expect {
    pub const fn new(
        what: &'static str,
        unit: &'static str,
        example: &'static str,
        sign: Sign,
    ) -> Self {
        Expect {
            what,
            unit,
            example,
            sign,
        }
    }
}

/// Well-known dimensions, to tell the user what the value they wrote looks like.
const KNOWN: &[(&str, &str, &str)] = &[
    ("rad", "an angle (like a quantization)", "0.14 arcsec"),
    ("rad/s", "an angular rate or a bias", "10 deg/h"),
    ("rad/sqrt(s)", "an angle random walk", "0.04 deg/sqrt(h)"),
    ("rad/s/sqrt(s)", "a rate random walk", "1.25 deg/h/sqrt(h)"),
    ("rad/s/s", "a rate ramp", "0.5 deg/h/h"),
    ("s", "a time", "600 s"),
    ("Hz", "a frequency", "450 Hz"),
    ("K", "a temperature", "25 degC"),
    ("K/s", "a temperature rate", "1 K/min"),
    ("V", "a voltage", "1 mV"),
    ("V/(rad/s)", "a scale factor", "7 mV/(deg/s)"),
    ("1", "a plain number or ratio", "0.1 %"),
    ("rad/s/(m/s^2)", "a g-sensitivity", "1 deg/h/g"),
];

/// The dimension of an SI unit string (a programming error if it does not parse).
pub(crate) fn dim_of(unit: &str) -> Dim {
    expr::dim_of(unit).unwrap_or_else(|e| panic!("internal unit table: `{unit}`: {}", e.message))
}

fn describe_dim(d: &Dim) -> Option<(&'static str, &'static str)> {
    KNOWN
        .iter()
        .find(|(u, _, _)| dim_of(u) == *d)
        .map(|(_, what, ex)| (*what, *ex))
}

/// The text of a scalar node and the byte offset of that text in the file (past any quote),
/// or `None` after reporting a non-scalar.
pub(crate) fn scalar_text(
    ctx: &mut Ctx,
    node: &Node,
    path: &str,
    expected: &str,
) -> Option<(String, usize)> {
    match &node.kind {
        Kind::Str(s) => {
            let start = node.span.start;
            let quoted = matches!(ctx.src.as_bytes().get(start), Some(b'"' | b'\''));
            Some((s.clone(), start + usize::from(quoted)))
        }
        // Plain numbers: take the text as written, so `1e-3` reads as the user wrote it.
        Kind::Int(_) | Kind::Float(_) => {
            let text = ctx
                .src
                .get(node.span.clone())
                .filter(|t| !t.is_empty())
                .map_or_else(|| node_number_text(&node.kind), str::to_owned);
            Some((text, node.span.start))
        }
        _ => {
            ctx.wrong_type(node, path, expected);
            None
        }
    }
}

fn node_number_text(k: &Kind) -> String {
    match k {
        Kind::Int(i) => i.to_string(),
        Kind::Float(f) => f.to_string(),
        _ => String::new(),
    }
}

/// Parse a node's text; map an expression error to the file and report it.
pub(crate) fn parse_node(
    ctx: &mut Ctx,
    node: &Node,
    path: &str,
    expected: &str,
) -> Option<(Parsed, String)> {
    parse_node_in(ctx, node, path, expected, false).map(|(p, t, _)| (p, t))
}

/// [`parse_node`]; `datasheet` also reads a qualifier after the value.
fn parse_node_in(
    ctx: &mut Ctx,
    node: &Node,
    path: &str,
    expected: &str,
    datasheet: bool,
) -> Option<(Parsed, String, Option<Qualifier>)> {
    let (text, base) = scalar_text(ctx, node, path, expected)?;
    match parse_text(&text, datasheet) {
        Ok((p, q)) => Some((p, text, q)),
        Err(e) => {
            report_expr_error(ctx, node, base, &text, path, e);
            None
        }
    }
}

fn report_expr_error(ctx: &mut Ctx, node: &Node, base: usize, text: &str, path: &str, e: PErr) {
    // Offsets inside the text map to the file only for plain/simple-quoted text of the same
    // length; otherwise (escapes, folding) underline the whole value.
    let end = node.span.end.max(base);
    let span = if base + text.len() <= end {
        (base + e.span.start.min(text.len()))..(base + e.span.end.min(text.len()))
    } else {
        node.span.clone()
    };
    let d = ctx.error(span, format!("in `{path}`: {}", e.message));
    if let Some(h) = e.hint {
        d.add_help(h);
    }
}

/// A single quantity with the expected dimension and sign.
pub(crate) fn quantity(ctx: &mut Ctx, node: &Node, path: &str, ex: &Expect) -> Option<Quantity> {
    quantity_in(ctx, node, path, ex, false).map(|(q, _)| q)
}

/// A datasheet quantity: [`quantity`], plus how it was written (`±`, a qualifier).
pub(crate) fn datasheet_quantity(
    ctx: &mut Ctx,
    node: &Node,
    path: &str,
    ex: &Expect,
) -> Option<(Quantity, Written)> {
    quantity_in(ctx, node, path, ex, true)
}

fn quantity_in(
    ctx: &mut Ctx,
    node: &Node,
    path: &str,
    ex: &Expect,
    datasheet: bool,
) -> Option<(Quantity, Written)> {
    // A bare 0 is zero in every unit (`rate_ramp: 0`), as in the coefficient-list form.
    if ex.sign != Sign::Pos && (node.kind == Kind::Int(0) || node.kind == Kind::Float(0.0)) {
        let q = Quantity {
            si: 0.0,
            span: node.span.clone(),
            text: ctx.src.get(node.span.clone()).unwrap_or("0").to_owned(),
        };
        return Some((q, Written::default()));
    }
    let expected = format!("a quantity like `{}`", ex.example);
    let (parsed, text, qualifier) = parse_node_in(ctx, node, path, &expected, datasheet)?;
    let mut written = Written {
        plus_minus: false,
        qualifier,
    };
    let q = match parsed {
        Parsed::Quantity(q) => q,
        Parsed::Polynomial(ref p) if p.is_constant() => Qv {
            value: p.constant_term(),
            dim: p.dim,
            absolute_temperature: false,
        },
        // `±x` where a magnitude is expected is that magnitude (`range: ±490 deg/s`).
        Parsed::Symmetric(q) if ex.sign != Sign::Any => {
            written.plus_minus = true;
            q
        }
        Parsed::Symmetric(_) => {
            let magnitude = text.trim_start_matches(['±', '+', '/', '-']).trim();
            ctx.error(
                node.span.clone(),
                format!("`{path}` takes one signed value; `±` leaves the sign open"),
            )
            .add_help(format!("write `{magnitude}` or `-{magnitude}`"));
            return None;
        }
        Parsed::Range(..) => {
            ctx.error(
                node.span.clone(),
                format!("`{path}` takes one value, found a range"),
            )
            .add_help(format!("write e.g. `{}`", ex.example));
            return None;
        }
        Parsed::Polynomial(_) => {
            ctx.error(
                node.span.clone(),
                format!("`{path}` takes one value, found a polynomial in dT or Tdot"),
            )
            .add_help(format!("write e.g. `{}`", ex.example));
            return None;
        }
    };
    let q = check_qv(ctx, node.span.clone(), &text, path, ex, q)?;
    let q = Quantity {
        si: q,
        span: node.span.clone(),
        text,
    };
    Some((q, written))
}

/// Dimension, finiteness and sign of one parsed quantity; returns its SI value.
pub(crate) fn check_qv(
    ctx: &mut Ctx,
    span: Range<usize>,
    text: &str,
    path: &str,
    ex: &Expect,
    q: Qv,
) -> Option<f64> {
    let want = dim_of(ex.unit);
    if q.dim != want {
        dimension_error(ctx, span, text, path, ex, &want, &q.dim);
        return None;
    }
    if !q.value.is_finite() {
        ctx.error(span, format!("`{path}` is not a finite number: `{text}`"));
        return None;
    }
    let bad = match ex.sign {
        Sign::Any => None,
        Sign::NonNeg if q.value < 0.0 => Some("must not be negative"),
        Sign::Pos if q.value <= 0.0 => Some("must be positive"),
        _ => None,
    };
    if let Some(why) = bad {
        let d = ctx.error(span, format!("{} `{path}` {why}, found `{text}`", ex.what));
        if ex.sign == Sign::NonNeg {
            d.add_help("0 means the term is absent");
        }
        return None;
    }
    Some(q.value)
}

fn dimension_error(
    ctx: &mut Ctx,
    span: Range<usize>,
    text: &str,
    path: &str,
    ex: &Expect,
    want: &Dim,
    found: &Dim,
) {
    let mut msg = format!(
        "{} `{path}` expects {}, found {}",
        ex.what,
        dim_text(want),
        dim_text(found)
    );
    let found_desc = describe_dim(found);
    if let Some((what, _)) = found_desc {
        msg.push_str(&format!(": `{text}` is {what}"));
    }
    let d = ctx.error(span, msg);
    d.add_help(format!("{} reads like `{}`", article(ex.what), ex.example));
}

fn article(what: &str) -> String {
    // "an ARW", "an RRW", "an angle", but "a bias", "a scale factor".
    let first = what.chars().next().unwrap_or('x');
    let acronym = what
        .split_whitespace()
        .next()
        .is_some_and(|w| w.len() > 1 && w.chars().all(|c| c.is_ascii_uppercase()));
    let an = if acronym {
        "AEFHILMNORSX".contains(first)
    } else {
        "aeiouAEIOU".contains(first)
    };
    format!("{} {what}", if an { "an" } else { "a" })
}

/// A range `lo .. hi` of the expected dimension, lo < hi.
pub(crate) fn interval(ctx: &mut Ctx, node: &Node, path: &str, ex: &Expect) -> Option<Interval> {
    let expected = format!("a range like `{}`", ex.example);
    let (parsed, text) = parse_node(ctx, node, path, &expected)?;
    let (lo, hi) = match parsed {
        Parsed::Range(lo, hi) => (lo, hi),
        // `±x` is the range -x .. x.
        Parsed::Symmetric(q) => (
            Qv {
                value: -q.value,
                ..q
            },
            q,
        ),
        _ => {
            ctx.error(
                node.span.clone(),
                format!("`{path}` expects a range `lo .. hi`"),
            )
            .add_help(format!("write e.g. `{}`", ex.example));
            return None;
        }
    };
    let lo = check_qv(ctx, node.span.clone(), &text, path, ex, lo);
    let hi = check_qv(ctx, node.span.clone(), &text, path, ex, hi);
    let (lo, hi) = (lo?, hi?);
    if lo >= hi {
        ctx.error(
            node.span.clone(),
            format!("inverted range in `{path}`: `{text}` has lo ≥ hi"),
        )
        .add_help("write the lower end first");
        return None;
    }
    Some(Interval {
        lo,
        hi,
        span: node.span.clone(),
        text,
    })
}

/// What a polynomial key expects.
pub(crate) struct PolyExpect {
    pub what: &'static str,
    /// The variable it may use.
    pub var: Var,
    /// SI unit of coefficient i (its length is the maximum degree + 1).
    pub coef_units: &'static [&'static str],
    pub example: &'static str,
}

/// What a thermal polynomial gives: the bias or the scale factor.
#[derive(Clone, Copy)]
pub(crate) enum Coef {
    Bias,
    ScaleFactor,
}

impl PolyExpect {
    /// The thermal polynomial of `coef` in `var` (eq. 7-8: cubic in dT, linear in Tdot).
    pub(crate) const fn thermal(coef: Coef, var: Var, example: &'static str) -> Self {
        let what = match (coef, var) {
            (Coef::Bias, Var::DT) => "bias-vs-temperature coefficient",
            (Coef::Bias, Var::Tdot) => "bias-vs-temperature-rate coefficient",
            (Coef::ScaleFactor, Var::DT) => "scale-factor-vs-temperature coefficient",
            (Coef::ScaleFactor, Var::Tdot) => "scale-factor-vs-temperature-rate coefficient",
        };
        let coef_units: &[&str] = match (coef, var) {
            (Coef::Bias, Var::DT) => &["rad/s", "rad/s/K", "rad/s/K^2", "rad/s/K^3"],
            (Coef::Bias, Var::Tdot) => &["rad/s", "rad/s/(K/s)"],
            (Coef::ScaleFactor, Var::DT) => &["1", "1/K", "1/K^2", "1/K^3"],
            (Coef::ScaleFactor, Var::Tdot) => &["1", "1/(K/s)"],
        };
        PolyExpect {
            what,
            var,
            coef_units,
            example,
        }
    }
}

/// A polynomial in `pe.var`, either an expression string or a YAML list of coefficients.
pub(crate) fn poly(ctx: &mut Ctx, node: &Node, path: &str, pe: &PolyExpect) -> Option<Poly> {
    match &node.kind {
        Kind::Seq(items) => poly_list(ctx, node, items, path, pe),
        _ => poly_expr(ctx, node, path, pe),
    }
}

/// The list form `[c0, c1, ...]`: one quantity per power.
fn poly_list(
    ctx: &mut Ctx,
    node: &Node,
    items: &[Node],
    path: &str,
    pe: &PolyExpect,
) -> Option<Poly> {
    let max_deg = pe.coef_units.len() - 1;
    let mut coeffs = vec![0.0; pe.coef_units.len()];
    if items.len() > coeffs.len() {
        ctx.error(
            items[coeffs.len()].span.clone(),
            format!(
                "`{path}` has {} coefficients; the model allows degree {max_deg} ({} coefficients) in {}",
                items.len(),
                coeffs.len(),
                pe.var.name()
            ),
        );
        return None;
    }
    let mut ok = true;
    for (i, item) in items.iter().enumerate() {
        let sub = format!("{path}[{i}]");
        // A bare 0 is a zero coefficient whatever its unit.
        if matches!(item.kind, Kind::Int(0)) || item.kind == Kind::Float(0.0) {
            continue;
        }
        let ex = Expect::new(pe.what, pe.coef_units[i], pe.example, Sign::Any);
        match quantity(ctx, item, &sub, &ex) {
            Some(q) => coeffs[i] = q.si,
            None => ok = false,
        }
    }
    let texts: Vec<&str> = items
        .iter()
        .map(|it| ctx.src.get(it.span.clone()).unwrap_or("?"))
        .collect();
    let text = format!("[{}]", texts.join(", "));
    ok.then(|| Poly {
        coeffs,
        span: node.span.clone(),
        text,
    })
}

/// The expression form, e.g. `0.5 deg/h + 0.08 deg/h/K*dT`.
fn poly_expr(ctx: &mut Ctx, node: &Node, path: &str, pe: &PolyExpect) -> Option<Poly> {
    let max_deg = pe.coef_units.len() - 1;
    let mut coeffs = vec![0.0; pe.coef_units.len()];
    let expected = format!(
        "a polynomial like `{}` or a list of coefficients",
        pe.example
    );
    let (parsed, text) = parse_node(ctx, node, path, &expected)?;
    let span = node.span.clone();
    let p = match parsed.as_polynomial() {
        Some(p) => p,
        None => {
            ctx.error(
                span,
                format!(
                    "`{path}` expects a polynomial in {}, found {}",
                    pe.var.name(),
                    parsed.kind()
                ),
            )
            .add_help(format!("write e.g. `{}`", pe.example));
            return None;
        }
    };
    let want = dim_of(pe.coef_units[0]);
    if p.dim != want {
        let d = ctx.error(
            span,
            format!(
                "{} `{path}` must be {} in value, found {}",
                pe.what,
                dim_text(&want),
                dim_text(&p.dim)
            ),
        );
        d.add_help(format!("write e.g. `{}`", pe.example));
        return None;
    }
    let var = pe.var;
    let other = if var == Var::DT { Var::Tdot } else { Var::DT };
    if p.degree_in(other) > 0 {
        ctx.error(
            span,
            format!(
                "`{path}` is a polynomial in `{}`, but it uses `{}`",
                pe.var.name(),
                other.name()
            ),
        )
        .add_help(if var == Var::DT {
            "temperature-rate terms go in the `_tdot` polynomial".to_owned()
        } else {
            "temperature terms go in the `_t` polynomial".to_owned()
        });
        return None;
    }
    let deg = p.degree_in(var) as usize;
    if deg > max_deg {
        ctx.error(
            span,
            format!(
                "`{path}` has degree {deg} in {}; the model allows degree {max_deg} at most",
                pe.var.name()
            ),
        )
        .add_note("eq. 7-8: b_T and ΔS_T are cubic in dT, b_Ṫ and ΔS_Ṫ linear in Tdot");
        return None;
    }
    for (i, c) in p
        .coefficients(var)
        .unwrap_or_default()
        .into_iter()
        .enumerate()
    {
        if !c.is_finite() {
            ctx.error(
                node.span.clone(),
                format!("`{path}` has a non-finite coefficient"),
            );
            return None;
        }
        coeffs[i] = c;
    }
    Some(Poly {
        coeffs,
        span: node.span.clone(),
        text,
    })
}

/// A dimension as users read it: `angle/√time` rather than `angle/time^(1/2)`.
pub(crate) fn dim_text(d: &Dim) -> String {
    // Compound dimensions as a gyro engineer reads them, not in canonical order
    // (a scale factor is `time·voltage/angle` canonically).
    const READABLE: &[(&str, &str)] = &[
        ("V/(rad/s)", "voltage/(angle/time)"),
        ("Hz", "1/time"),
        ("1/K", "1/temperature"),
        ("1/(K/s)", "1/(temperature/time)"),
        ("rad/s/(K/s)", "(angle/time)/(temperature/time)"),
        ("rad/s/(m/s^2)", "(angle/time)/acceleration"),
    ];
    if let Some((_, text)) = READABLE.iter().find(|(u, _)| dim_of(u) == *d) {
        return (*text).to_owned();
    }
    let mut s = d.to_string();
    for b in ["angle", "time", "temperature", "voltage"] {
        s = s.replace(&format!("{b}^(1/2)"), &format!("√{b}"));
    }
    s
}
