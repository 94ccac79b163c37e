//! The summary's cells: a value in engineering units with its SI value beside it, and the
//! aligned rows.

use std::fmt::Write as _;

use sagnac_compiler::expr::parse_unit;
use sagnac_compiler::ir::{Interval, Poly, Quantity};

use crate::number::{si5, sig6};

/// `value unit (si si_unit)`; `unit` is parseable, `shown` is how it is printed.
pub fn eng(x: f64, unit: &str, shown: &str, si_unit: &str) -> String {
    let v = parse_unit(unit).map_or(x, |u| u.from_si(x));
    let si_part = if si_unit.is_empty() {
        si5(x)
    } else {
        format!("{} {si_unit}", si5(x))
    };
    format!("{} {shown} ({si_part})", sig6(v))
}

pub fn opt(q: &Option<Quantity>, f: impl Fn(f64) -> String) -> String {
    q.as_ref().map_or_else(|| "—".to_owned(), |q| f(q.si))
}

pub fn rate(x: f64) -> String {
    eng(x, "deg/h", "deg/h", "rad/s")
}
pub fn rel(x: f64) -> String {
    eng(x, "ppm", "ppm", "")
}
pub fn temp(x: f64) -> String {
    eng(x, "degC", "degC", "K")
}
pub fn interval_temp(r: &Interval) -> String {
    let c = |k: f64| sig6(parse_unit("degC").map_or(k, |u| u.from_si(k)));
    format!(
        "{} .. {} degC ({} .. {} K)",
        c(r.lo),
        c(r.hi),
        sig6(r.lo),
        sig6(r.hi)
    )
}

/// A time in the largest unit that gives a value ≥ 1 (h, min, s, ms).
pub fn time(x: f64) -> String {
    // Prefer the largest unit that gives a whole number; fall back to s (or ms below 1 s).
    let whole = |f: f64| x >= f && (x / f).fract() == 0.0;
    let (u, f) = if whole(3600.0) {
        ("h", 3600.0)
    } else if whole(60.0) {
        ("min", 60.0)
    } else if x >= 1.0 || x == 0.0 {
        ("s", 1.0)
    } else {
        ("ms", 1e-3)
    };
    format!("{} {u}", sig6(x / f))
}

pub fn row(out: &mut String, indent: usize, label: &str, value: &str) {
    // Values line up in one column whatever the label's indent.
    let width = 28usize.saturating_sub(indent);
    let _ = writeln!(out, "{:indent$}{label:<width$} {value}", "");
}

pub fn poly_rows(out: &mut String, label: &str, var: &str, p: &Poly, units: &[Units]) {
    row(
        out,
        4,
        label,
        if p.text.is_empty() {
            "0 (absent)"
        } else {
            &p.text
        },
    );
    for (i, (c, (u, shown, si_u))) in p.coeffs.iter().zip(units).enumerate() {
        let power = match i {
            0 => String::new(),
            1 => format!("·{var}"),
            _ => format!("·{var}^{i}"),
        };
        row(out, 6, &format!("c{i}{power}"), &eng(*c, u, shown, si_u));
    }
}

/// Units of a polynomial's coefficients: (parseable, printed, SI).
pub type Units = (&'static str, &'static str, &'static str);
