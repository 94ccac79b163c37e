//! The datasheet notations (issue 11): `±`, `√`, `rtHz`, unit groups after a number, `degC`
//! inside a compound unit, the datasheet units and qualifiers. Each notation is checked
//! against the spelling it must equal, so a wrong factor fails.

use super::*;
use std::f64::consts::PI;

const DEG: f64 = PI / 180.0;

fn q(src: &str) -> Quantity {
    match parse_value(src) {
        Ok(Value::Quantity(q)) => q,
        other => panic!("{src}: {other:?}"),
    }
}

/// `a` and `b` parse to the same quantity (within a few ulp: factors multiply in another
/// order).
fn same(a: &str, b: &str) {
    let (x, y) = (q(a), q(b));
    assert_eq!(x.dim, y.dim, "{a} vs {b}");
    let tol = 4.0 * f64::EPSILON * x.value.abs().max(y.value.abs());
    assert!(
        (x.value - y.value).abs() <= tol,
        "{a} = {} vs {b} = {}",
        x.value,
        y.value
    );
}

fn e(src: &str) -> ExprError {
    parse_value(src).expect_err(src)
}

#[test]
fn root_sign_is_sqrt() {
    same("2 deg/√h", "2 deg/sqrt(h)");
    same("0.7 deg/h/√Hz", "0.7 deg/h/sqrt(Hz)");
    same("0.7 deg/h/√(Hz)", "0.7 deg/h/sqrt(Hz)");
    same("1 √h", "1 h^(1/2)");
    same("√(4) * 1 deg/h", "2 deg/h");
    same("1 deg/√h^3", "1 deg/h^(3/2)");
    same("0.1 deg/h/rtHz", "0.1 deg/h/sqrt(Hz)");
    same("0.1 deg/rth", "0.1 deg/sqrt(h)");
    same("0.1 deg/rthr", "0.1 deg/sqrt(h)");
    // `√` needs a name or parentheses: `√2` is not a unit.
    assert!(parse_value("2 deg/√2").is_err());
}

#[test]
fn unit_groups_after_a_number() {
    same("0.05 (deg/s)/sqrt(Hz)", "0.05 deg/s/sqrt(Hz)");
    same("20 (1/s)", "20 Hz");
    same("3 (deg/s)^2", "3 deg^2/s^2");
    same("5 (mV)/(deg/s)", "5 mV/(deg/s)");
    // Not a unit: the `(` is a missing `*`, reported at the `(` with the product hint.
    for src in ["2 (1 + dT)", "50 ppm/K (dT)", "2 (3, 4)"] {
        let x = e(src);
        assert_eq!(x.span.start, src.find('(').unwrap(), "{src}: {x:?}");
        assert!(
            x.hint.as_deref().unwrap_or("").contains("`*`"),
            "{src}: {x:?}"
        );
    }
    // Still a polynomial with its `*`.
    let p = parse_value("2 (K)^-1 * dT").unwrap();
    assert!(matches!(p, Value::Polynomial(_)), "{p:?}");
}

#[test]
fn datasheet_units() {
    same("14 mdps/sqrt(Hz)", "0.014 deg/s/sqrt(Hz)");
    same("1 dps", "1 deg/s");
    same("1 dph", "1 deg/h");
    same("3 mdeg", "0.003 deg");
    same("3 µdeg", "3e-6 deg");
    same("4 mrad", "4e-3 rad");
    same("4 µrad", "4e-6 rad");
    same("4 urad", "4e-6 rad");
    assert_eq!(q("20 LSB/(deg/s)").value, 20.0 / DEG);
    assert_eq!(q("20 LSB/(deg/s)").dim, dim_of("s/rad").unwrap());
    same("0.05 deg/s/LSB", "0.05 deg/s");
    // g = 9.80665 m/s² exactly; a g-sensitivity is rate per acceleration.
    same("1 g", "9.80665 m/s^2");
    same("1 deg/h/g", "1 deg/h/(9.80665 m/s^2)");
    // Accelerometer datasheets' milli-g and micro-g are units of their own; `g` takes no prefix.
    same("1 mg", "9.80665e-3 m/s^2");
    same("25 µg/√Hz", "25e-6 g/sqrt(Hz)");
    same("25 ug/rtHz", "25e-6 g/sqrt(Hz)");
    assert!(parse_value("1 kg").is_err(), "no prefix on g");
}

#[test]
fn degc_inside_a_compound_unit_is_a_difference() {
    same("40 ppm/degC", "40 ppm/K");
    same("1 degC/min", "1 K/min");
    same("2 ppm/degC^2", "2 ppm/K^2");
    same("2 ppm/°C", "2 ppm/K");
    let p = parse_value("0.01 deg/s/degC*dT").unwrap();
    let Value::Polynomial(p) = p else {
        panic!("{p:?}")
    };
    assert_eq!(p.coefficients(Var::DT).unwrap()[1], 0.01 * DEG);
    // A lone degC (also in parentheses) stays absolute.
    assert!(q("25 degC").absolute_temperature);
    assert!(q("25 (degC)").absolute_temperature);
    assert_eq!(q("25 (degC)").value, q("25 degC").value);
    // Mixing absolute and K stays an error, with the hint that names K.
    let x = e("20 degC + 5 K");
    assert!(x.message.contains("cannot be used in arithmetic"), "{x:?}");
    assert!(x.hint.unwrap().contains("`1 K/min`"));
}

#[test]
fn plus_minus() {
    let v = parse_value("±490 deg/s").unwrap();
    assert_eq!(v, Value::Symmetric(q("490 deg/s")));
    assert_eq!(v.to_string(), format!("±{}", q("490 deg/s")));
    assert_eq!(parse_value("+/-490 deg/s").unwrap(), v);
    assert_eq!(parse_value("± 490 deg/s").unwrap(), v);
    assert!(e("±-5 deg/s").message.contains("magnitude"));
    assert!(e("±40 degC").message.contains("ambiguous"));
    assert!(e("±5 deg/h*dT").message.contains("not an expression"));
    // `±` is a prefix of the whole value, not an operator: no `1 ± 2`, no `±a .. b`.
    assert!(parse_value("1 deg ± 2 deg").is_err());
    assert!(parse_value("±1 deg .. 2 deg").is_err());
    // `+-` keeps its old meaning, +(-x).
    assert_eq!(q("+-2 deg").value, -2.0 * DEG);
}

#[test]
fn qualifiers() {
    let d = |src: &str| parse_datasheet_value(src).unwrap_or_else(|e| panic!("{src}: {e:?}"));
    for (src, want) in [
        ("0.012 deg/sqrt(h) max", Qualifier::Max),
        ("2 deg/h 1sigma", Qualifier::Sigma(1)),
        ("2 deg/h 1σ", Qualifier::Sigma(1)),
        ("6 deg/h 3σ", Qualifier::Sigma(3)),
        ("0.5 % typ", Qualifier::Typical),
        ("0.5 % typical", Qualifier::Typical),
        ("10 deg/h min", Qualifier::Min),
        ("±490 deg/s max", Qualifier::Max),
    ] {
        let v = d(src);
        let (got, span) = v.qualifier.unwrap_or_else(|| panic!("{src}: no qualifier"));
        assert_eq!(got, want, "{src}");
        assert_eq!(span.end, src.len(), "{src}");
        let stripped = src[..span.start].trim_end();
        assert_eq!(v.value, parse_value(stripped).unwrap(), "{src}");
    }
    // `5 min` is five minutes, not a qualifier; `5 min min` is both.
    assert_eq!(d("5 min").qualifier, None);
    assert_eq!(d("5 min").value, Value::Quantity(q("300 s")));
    assert_eq!(d("5 min min").qualifier.map(|x| x.0), Some(Qualifier::Min));
    // Outside a datasheet a qualifier is refused with a hint that says where it may go.
    let x = e("0.012 deg/sqrt(h) max");
    assert!(x.hint.unwrap().contains("only in `datasheet:`"));
    assert!(parse_datasheet_value("2 deg/h maximum").is_err());
}
