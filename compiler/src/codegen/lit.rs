//! Float literals for generated code: `{x:e}` with a type suffix (shortest round-trip digits,
//! so the literal is exactly `x`), never quote's default printing (which writes 1e-300 as 300
//! digits). A negative value is a unary minus on the literal, which is exact.

use std::str::FromStr;

use proc_macro2::{Literal, TokenStream};
use quote::quote;

fn literal(text: &str, fallback: impl FnOnce() -> Literal) -> Literal {
    // The text is always a valid float literal for a finite value; keep a non-panicking path.
    Literal::from_str(text).unwrap_or_else(|_| fallback())
}

/// The f64 literal of a finite `x` (the model is checked finite before generation).
pub fn f64(x: f64) -> TokenStream {
    let lit = literal(&format!("{:e}_f64", x.abs()), || {
        Literal::f64_suffixed(x.abs())
    });
    if x.is_sign_negative() {
        quote!(-#lit)
    } else {
        quote!(#lit)
    }
}

/// The f32 literal nearest to `x`.
pub fn f32(x: f64) -> TokenStream {
    let y = x as f32;
    let lit = literal(&format!("{:e}_f32", y.abs()), || {
        Literal::f32_suffixed(y.abs())
    });
    if y.is_sign_negative() {
        quote!(-#lit)
    } else {
        quote!(#lit)
    }
}

/// The literal in the requested precision.
pub fn float(x: f64, f32: bool) -> TokenStream {
    if f32 { self::f32(x) } else { self::f64(x) }
}

/// `x` as a positive literal and whether to subtract it (`a - c` is exactly `a + (-c)`).
pub fn abs_and_sign(x: f64, f32: bool) -> (TokenStream, bool) {
    (float(x.abs(), f32), x.is_sign_negative())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn literals_round_trip_and_stay_short() {
        for x in [
            1e-300,
            0.1,
            3.0,
            1.0 / 3.0,
            6.0e23,
            f64::MIN_POSITIVE,
            5e-324,
        ] {
            let s = f64(x).to_string();
            let v: f64 = s.trim_end_matches("_f64").parse().unwrap();
            assert_eq!(v.to_bits(), x.to_bits(), "{s}");
            assert!(s.len() < 32, "{s}");
        }
        assert_eq!(f64(-2.5).to_string(), "- 2.5e0_f64");
        assert_eq!(f64(0.0).to_string(), "0e0_f64");
        assert_eq!(f32(0.1).to_string(), "1e-1_f32");
    }
}
