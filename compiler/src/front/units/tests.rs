use super::*;
use std::f64::consts::PI;

#[test]
fn rational_reduces_and_prints() {
    assert_eq!(Rational::new(2, -4), Rational::new(-1, 2));
    assert_eq!(Rational::new(-2, 4).to_string(), "-1/2");
    assert_eq!(Rational::new(6, 3).to_string(), "2");
    assert_eq!(Rational::checked_new(1, 0), None);
    assert_eq!(Rational::checked_new(i64::from(i32::MAX) + 1, 1), None);
    assert_eq!(
        Rational::new(1, 2).checked_add(Rational::new(1, 3)),
        Some(Rational::new(5, 6))
    );
    assert_eq!(Rational::integer(i32::MAX).checked_add(Rational::ONE), None);
    assert_eq!(Rational::checked_new(i64::from(i32::MIN), 1), None);
    assert_eq!(
        Rational::integer(-i32::MAX).checked_neg(),
        Some(Rational::integer(i32::MAX))
    );
}

#[test]
fn dimension_display() {
    let arw = Dimension::ANGLE / Dimension::TIME.pow(Rational::HALF);
    assert_eq!(arw.to_string(), "angle/time^(1/2)");
    assert_eq!(arw.si_unit(), "rad/s^(1/2)");
    let rrw = Dimension::ANGLE / Dimension::TIME.pow(Rational::new(3, 2));
    assert_eq!(rrw.to_string(), "angle/time^(3/2)");
    assert_eq!(Dimension::FREQUENCY.to_string(), "time^-1");
    assert_eq!(Dimension::FREQUENCY.si_unit(), "s^-1");
    assert_eq!(Dimension::DIMENSIONLESS.to_string(), "dimensionless");
    assert_eq!(Dimension::DIMENSIONLESS.si_unit(), "1");
    let sf = Dimension::VOLTAGE / Dimension::ANGULAR_RATE;
    assert_eq!(sf.to_string(), "time·voltage/angle");
    assert_eq!(sf.si_unit(), "s·V/rad");
}

#[test]
fn angle_rate_is_not_frequency() {
    assert_ne!(Dimension::ANGULAR_RATE, Dimension::FREQUENCY);
}

#[test]
fn lookup_prefixes_and_aliases() {
    let f = |n: &str| Atom::lookup(n).map(|a| a.factor());
    assert_eq!(f("mV"), Ok(1e-3));
    assert_eq!(f("µV"), Ok(1e-6));
    assert_eq!(f("\u{3bc}V"), Ok(1e-6));
    assert_eq!(f("uV"), Ok(1e-6));
    assert_eq!(f("kHz"), Ok(1e3));
    assert_eq!(f("MHz"), Ok(1e6));
    assert_eq!(f("mrad"), Ok(1e-3));
    assert_eq!(f("ms"), Ok(1e-3));
    assert_eq!(f("min"), Ok(60.0));
    assert_eq!(f("hr"), Ok(3600.0));
    assert_eq!(f("sec"), Ok(1.0));
    assert_eq!(f("°"), Ok(PI / 180.0));
    assert_eq!(Atom::lookup("°C").map(|a| a.is_affine()), Ok(true));
    assert_eq!(Atom::lookup("µV").map(|a| a.symbol()), Ok("µV".to_string()));
    // Prefixes only on SI-style units, deg and dps (`mdeg`, `mdps`); not on g, which has
    // its datasheet's own `mg` and `µg` (= `ug`, Greek `μg`) instead.
    assert_eq!(f("mdeg"), Ok(1e-3 * PI / 180.0));
    assert_eq!(f("mdps"), Ok(1e-3 * PI / 180.0));
    assert_eq!(f("mg"), Ok(9.806_65e-3));
    assert_eq!(f("ug"), Ok(9.806_65e-6));
    assert_eq!(f("μg"), Ok(9.806_65e-6));
    assert!(Atom::lookup("kg").is_err());
    assert!(Atom::lookup("kh").is_err());
    assert!(Atom::lookup("mdegC").is_err());
}

#[test]
fn unknown_units_suggest() {
    let s = |n: &str| Atom::lookup(n).unwrap_err().suggestion;
    assert_eq!(s("degs"), Some("deg".into()));
    assert_eq!(s("hz"), Some("Hz".into()));
    assert_eq!(s("arcsek"), Some("arcsec".into()));
    assert_eq!(s("C"), Some("degC".into()));
    assert_eq!(s("furlong"), None);
}

#[test]
fn unit_algebra_and_affine() {
    let deg = Unit::from_atom(Atom::lookup("deg").unwrap());
    let h = Unit::from_atom(Atom::lookup("h").unwrap());
    let arw = deg
        .checked_div(&h.checked_pow(Rational::HALF).unwrap())
        .unwrap();
    assert_eq!(arw.to_string(), "deg/h^(1/2)");
    assert_eq!(arw.factor(), (PI / 180.0) / 60.0);
    let c = Unit::from_atom(Atom::lookup("degC").unwrap());
    assert!((c.to_si(-40.0) - 233.15).abs() < 1e-13);
    assert_eq!(c.checked_div(&h), Err(UnitOpError::Affine));
    assert_eq!(h.checked_div(&c), Err(UnitOpError::Affine));
    assert_eq!(
        c.checked_pow(Rational::integer(2)),
        Err(UnitOpError::Affine)
    );
    let gone = deg.checked_div(&deg).unwrap();
    assert_eq!(gone, Unit::one());
    assert_eq!(gone.to_string(), "1");
}
