//! Property tests of the unit algebra and the expression parser (proptest, default 256 cases).

use proptest::prelude::*;
use sagnac_compiler::convert::convert_to;
use sagnac_compiler::expr::{
    Polynomial, Value, Var, parse_datasheet_value, parse_unit, parse_value,
};
use sagnac_compiler::units::{Atom, Dimension, Rational, Unit};

/// Non-affine atoms of the table, with every allowed prefix.
fn atoms() -> Vec<Atom> {
    Atom::all().into_iter().filter(|a| !a.is_affine()).collect()
}

/// A spelling of an atom users may write: canonical, or an alias / other micro sign.
fn spell(a: Atom, variant: u8) -> String {
    let s = a.symbol();
    match (s.as_str(), variant % 3) {
        ("deg", 1) => "°".into(),
        ("s", 1) => "sec".into(),
        ("h", 1) => "hr".into(),
        (_, 1) if s.starts_with('µ') => s.replacen('µ', "u", 1),
        (_, 2) if s.starts_with('µ') => s.replacen('µ', "\u{3bc}", 1),
        _ => s,
    }
}

fn rational() -> impl Strategy<Value = Rational> {
    (-6i64..=6, 1i64..=4).prop_map(|(n, d)| Rational::checked_new(n, d).unwrap())
}

fn nonzero_exponent() -> impl Strategy<Value = Rational> {
    rational().prop_filter("non-zero", |r| !r.is_zero())
}

/// One written factor: atom index, exponent, separator before it, spelling variant, and
/// whether a 1/2 exponent is written as `sqrt(...)`.
type Factor = (usize, Rational, u8, u8, bool);

fn factors() -> impl Strategy<Value = Vec<Factor>> {
    let n = atoms().len();
    prop::collection::vec(
        (0..n, nonzero_exponent(), 0u8..3, 0u8..3, any::<bool>()),
        1..5,
    )
}

/// The source text of a unit expression and the (atom, exponent) terms it denotes.
fn render(fs: &[Factor]) -> (String, Vec<(Atom, Rational)>) {
    let table = atoms();
    let mut src = String::new();
    let mut terms = Vec::new();
    for (i, (ai, e, sep, variant, sqrt)) in fs.iter().enumerate() {
        let a = table[*ai];
        let mut divide = false;
        if i > 0 {
            src.push_str(match sep {
                0 => "*",
                1 => " · ",
                _ => {
                    divide = true;
                    " / "
                }
            });
        }
        let name = spell(a, *variant);
        if *sqrt && *e == Rational::HALF {
            // Both spellings of a square root: `sqrt(h)` and `√h`.
            if variant % 2 == 0 {
                src.push_str(&format!("sqrt({name})"));
            } else {
                src.push_str(&format!("√{name}"));
            }
        } else if *e == Rational::ONE && *variant == 2 {
            // A parenthesised group, also as the first factor after a number.
            src.push_str(&format!("({name})"));
        } else if *e == Rational::ONE {
            src.push_str(&name);
        } else if e.is_integer() {
            src.push_str(&format!("{name}^{e}"));
        } else {
            src.push_str(&format!("{name}^({e})"));
        }
        terms.push((a, if divide { e.checked_neg().unwrap() } else { *e }));
    }
    (src, terms)
}

fn dimension() -> impl Strategy<Value = Dimension> {
    (rational(), rational(), rational(), rational(), rational())
        .prop_map(|(a, t, k, v, l)| Dimension::new(a, t, k, v, l))
}

/// Finite values over many magnitudes, both signs.
fn value() -> impl Strategy<Value = f64> {
    (-1.0f64..1.0, -30i32..30).prop_map(|(m, e)| m * 10f64.powi(e))
}

/// `|a - b|` within `n` units of relative rounding of the larger magnitude.
fn within_ulps(a: f64, b: f64, n: f64) -> bool {
    (a - b).abs() <= n * f64::EPSILON * a.abs().max(b.abs())
}

proptest! {
    #[test]
    fn unit_parses_to_its_terms_and_print_parse_is_identity(fs in factors()) {
        let (src, terms) = render(&fs);
        let parsed = parse_unit(&src).map_err(|e| TestCaseError::fail(format!("{src}: {e:?}")))?;
        prop_assert_eq!(&parsed, &Unit::from_terms(terms).unwrap(), "{}", src);
        let printed = parsed.to_string();
        let back = parse_unit(&printed).map_err(|e| TestCaseError::fail(format!("{printed}: {e:?}")))?;
        prop_assert_eq!(&back, &parsed, "{} -> {}", src, printed);
        prop_assert_eq!(back.to_string(), printed);
    }

    #[test]
    fn quantity_print_parse_is_identity(fs in factors(), x in value()) {
        let (unit, _) = render(&fs);
        let src = format!("{x:e} {unit}");
        let v = parse_value(&src).map_err(|e| TestCaseError::fail(format!("{src}: {e:?}")))?;
        let printed = v.to_string();
        let back = parse_value(&printed).map_err(|e| TestCaseError::fail(format!("{printed}: {e:?}")))?;
        prop_assert_eq!(back, v, "{} -> {}", src, printed);
    }

    #[test]
    fn plus_minus_and_qualifiers_keep_the_value(fs in factors(), x in value(), k in 0usize..6) {
        let (unit, _) = render(&fs);
        let plain = parse_value(&format!("{:e} {unit}", x.abs())).unwrap();
        let Value::Quantity(q) = plain.clone() else {
            return Err(TestCaseError::fail(format!("{unit}: {plain:?}")));
        };
        prop_assert_eq!(parse_value(&format!("±{:e} {unit}", x.abs())).unwrap(), Value::Symmetric(q));
        let word = ["typ", "typical", "max", "min", "1σ", "1sigma"][k];
        let d = parse_datasheet_value(&format!("{:e} {unit} {word}", x.abs())).unwrap();
        prop_assert_eq!(d.value, plain);
        prop_assert!(d.qualifier.is_some());
    }

    #[test]
    fn celsius_print_parse_is_identity(c in -300.0f64..2000.0) {
        // Round the input to 0.01 degC the way users write temperatures.
        let src = format!("{:.2} degC .. {c:e} degC", c);
        let v = parse_value(&src).unwrap();
        let printed = v.to_string();
        prop_assert_eq!(parse_value(&printed).unwrap(), v, "{} -> {}", src, printed);
    }

    #[test]
    fn dimension_laws(a in dimension(), b in dimension(), c in dimension(),
                      p in rational(), q in rational()) {
        prop_assert_eq!(a * b, b * a);
        prop_assert_eq!((a * b) * c, a * (b * c));
        prop_assert!((a / a).is_dimensionless());
        prop_assert_eq!(a * Dimension::DIMENSIONLESS, a);
        prop_assert_eq!(a.pow(p) * a.pow(q), a.pow(p.checked_add(q).unwrap()));
        prop_assert_eq!((a * b).pow(p), a.pow(p) * b.pow(p));
        prop_assert_eq!((a / b) * b, a);
        // The printed SI unit is parseable and denotes the same dimension with factor 1.
        let si = parse_unit(&a.si_unit()).unwrap();
        prop_assert_eq!(si.dim(), a);
        prop_assert_eq!(si.factor(), 1.0);
    }

    #[test]
    fn conversions_round_trip(fs in factors(), x in value()) {
        let (unit, _) = render(&fs);
        let u = parse_unit(&unit).unwrap();
        // SI -> unit -> SI: one division and one multiplication, each rounding to within half
        // an ulp, so the result is within 2 ulp-equivalents of x.
        let y = convert_to(x, u.dim(), &unit).unwrap();
        prop_assert!(within_ulps(u.to_si(y), x, 2.0), "{} {}: {} vs {}", x, unit, u.to_si(y), x);
        // And a value written in the unit, through SI, back to the unit.
        let si = parse_value(&format!("{x:e} {unit}")).unwrap().as_quantity().unwrap();
        let back = convert_to(si.value, si.dim, &unit).unwrap();
        prop_assert!(within_ulps(back, x, 2.0), "{} {}: {}", x, unit, back);
    }

    #[test]
    fn celsius_conversion_round_trips(k in 0.0f64..5000.0) {
        let c = convert_to(k, Dimension::TEMPERATURE, "degC").unwrap();
        let u = parse_unit("degC").unwrap();
        // Two roundings of sums whose magnitude is at most max(k, 273.15 + |c|).
        let scale = k.max(273.15 + c.abs());
        prop_assert!((u.to_si(c) - k).abs() <= 2.0 * f64::EPSILON * scale);
    }

    #[test]
    fn product_of_polynomials_expands_exactly(a in prop::collection::vec(-9i32..=9, 2..5),
                                              b in prop::collection::vec(-9i32..=9, 2..5)) {
        // Small integer coefficients: every product and sum is exact in f64, so the expanded
        // coefficients must equal the integer convolution exactly.
        let write = |c: &[i32]| {
            c.iter().enumerate().map(|(i, k)| match i {
                0 => format!("{k}"),
                _ => format!("{k}/K^{i}*dT^{i}"),
            }).collect::<Vec<_>>().join(" + ")
        };
        let src = format!("({}) * ({})", write(&a), write(&b));
        let p = match parse_value(&src).unwrap() {
            Value::Polynomial(p) => p,
            v => return Err(TestCaseError::fail(format!("{src}: {v:?}"))),
        };
        let mut want = vec![0i64; a.len() + b.len() - 1];
        for (i, x) in a.iter().enumerate() {
            for (j, y) in b.iter().enumerate() {
                want[i + j] += i64::from(*x) * i64::from(*y);
            }
        }
        while want.len() > 1 && want.last() == Some(&0) {
            want.pop();
        }
        let want: Vec<f64> = want.into_iter().map(|w| w as f64).collect();
        prop_assert_eq!(p.coefficients(Var::DT).unwrap(), want, "{}", src);
        prop_assert!(p.dim.is_dimensionless());
        let list: Vec<_> = p.coefficients(Var::DT).unwrap().iter().enumerate().map(|(i, c)| {
            parse_value(&format!("{c} K^-{i}")).unwrap().as_quantity().unwrap()
        }).collect();
        prop_assert_eq!(Polynomial::from_coefficients(Var::DT, &list, None).unwrap(), p);
    }

    #[test]
    fn parse_never_panics_on_arbitrary_strings(s in any::<String>()) {
        let _ = parse_value(&s);
        let _ = parse_unit(&s);
    }

    #[test]
    fn parse_never_panics_on_expression_like_strings(
        s in "[0-9eE.+\\-*/^()· a-zA-Z°µ%_]{0,60}|(dT|Tdot|sqrt|\\(|\\)|\\^|-|[0-9]|deg|h|K|degC|\\.\\.| |/|\\*){0,40}"
    ) {
        if let Err(e) = parse_value(&s) {
            // Spans are byte ranges inside the input, on character boundaries.
            prop_assert!(e.span.start <= e.span.end && e.span.end <= s.len(), "{:?}: {:?}", s, e);
            prop_assert!(s.is_char_boundary(e.span.start) && s.is_char_boundary(e.span.end));
        }
        if let Err(e) = parse_unit(&s) {
            prop_assert!(e.span.end <= s.len() && s.is_char_boundary(e.span.end), "{:?}: {:?}", s, e);
        }
    }

    #[test]
    fn mutated_valid_expressions_never_panic(which in 0usize..6, edits in
        prop::collection::vec((any::<prop::sample::Index>(), 0u8..3, "[()^*/.+\\-0-9a-zµ°]"), 1..6)) {
        let valid = [
            "0.5 deg/h + 0.08 deg/h/K*dT - 2e-3 deg/h/K^2*dT^2 + 5e-5 deg/h/K^3*dT^3",
            "1.5 deg/h/(K/min) * Tdot",
            "-40 degC .. 60 degC",
            "7 mV/(deg/s)",
            "(1 + 0.01/K*dT)^2",
            "2.4 deg/h/sqrt(Hz)",
        ];
        let mut s: Vec<char> = valid[which].chars().collect();
        for (at, op, text) in &edits {
            let i = at.index(s.len() + 1);
            match op {
                0 => { s.splice(i..i, text.chars()); }
                1 if i < s.len() => { s.remove(i); }
                _ if i < s.len() => { s[i] = text.chars().next().unwrap_or('x'); }
                _ => {}
            }
        }
        let s: String = s.into_iter().collect();
        if let Err(e) = parse_value(&s) {
            prop_assert!(e.span.end <= s.len() && s.is_char_boundary(e.span.end), "{:?}: {:?}", s, e);
        }
    }
}
