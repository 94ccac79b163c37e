use super::*;
use std::collections::BTreeMap;
use std::f64::consts::PI;

use crate::front::units::{CELSIUS_OFFSET, Rational};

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
    // Alone it is absolute; inside a compound unit it is a difference, equal to K.
    for (src, same) in [
        ("1 degC/min", "1 K/min"),
        ("50 ppm/degC", "50 ppm/K"),
        ("1 deg/h/degC", "1 deg/h/K"),
        ("2 degC^2", "2 K^2"),
        ("1 K/(degC)", "1"),
    ] {
        assert_eq!(q(src), q(same), "{src}");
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
    // Inside a compound unit degC is a difference: degC/min = K/min.
    assert_eq!(
        parse_unit("degC/min").unwrap(),
        parse_unit("K/min").unwrap()
    );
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
        dim: Dimension::new(z, z, k, z, z),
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
    let x =
        Polynomial::from_coefficients(Var::DT, &[c("1 deg/h"), c("1 deg/h")], None).unwrap_err();
    assert_eq!(x.index, 1);
    assert!(x.message.contains("angle/time/temperature"), "{x:?}");
    let x = Polynomial::from_coefficients(
        Var::Tdot,
        &[c("0 ppm"), c("20 ppm/(K/min)")],
        Some(Dimension::ANGULAR_RATE),
    )
    .unwrap_err();
    assert_eq!(x.index, 0);
    let p = Polynomial::from_coefficients(Var::Tdot, &[c("0"), c("20 ppm/(K/min)")], None).unwrap();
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
        let back = parse_value(&printed).unwrap_or_else(|e| panic!("{src} -> {printed}: {e:?}"));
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
