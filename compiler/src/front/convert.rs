//! Conversions between SI values and unit texts. They sit above both `units` and `expr`
//! because reading a unit text needs the expression parser, and the unit algebra must not.

use super::expr::{ExprError, parse_unit};
use super::units::Dimension;

/// Converts an SI value of dimension `dim` into the unit written in `unit`, e.g.
/// `convert_to(1.1636e-5, dim, "deg/sqrt(h)") ≈ 0.04`. `degC` is handled affinely.
pub fn convert_to(value_si: f64, dim: Dimension, unit: &str) -> Result<f64, ExprError> {
    let u = parse_unit(unit)?;
    if u.dim() != dim {
        return Err(ExprError {
            span: 0..unit.len(),
            message: format!(
                "cannot express a value of dimension {dim} in `{unit}`, which is {}",
                u.dim()
            ),
            hint: Some(format!("the SI unit of {dim} is {}", dim.si_unit())),
        });
    }
    Ok(u.from_si(value_si))
}

/// Converts a value written in `unit` to SI, returning it with its dimension.
pub fn convert_from(value: f64, unit: &str) -> Result<(f64, Dimension), ExprError> {
    let u = parse_unit(unit)?;
    Ok((u.to_si(value), u.dim()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::front::units::Rational;

    #[test]
    fn convert_to_named_units() {
        let arw = Dimension::ANGLE / Dimension::TIME.pow(Rational::HALF);
        let v = convert_to(1.1635528346628863e-5, arw, "deg/sqrt(h)").unwrap();
        assert!((v - 0.04).abs() < 1e-15, "{v}");
        let t = convert_to(233.15, Dimension::TEMPERATURE, "degC").unwrap();
        assert!((t + 40.0).abs() < 1e-12, "{t}");
        let e = convert_to(1.0, arw, "deg/h").unwrap_err();
        assert!(e.message.contains("angle/time^(1/2)"), "{}", e.message);
        assert!(e.message.ends_with("which is angle/time"), "{}", e.message);
        let (si, dim) = convert_from(450.0, "Hz").unwrap();
        assert_eq!((si, dim), (450.0, Dimension::FREQUENCY));
    }
}
