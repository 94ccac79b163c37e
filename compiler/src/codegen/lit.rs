//! Float literals for generated code: `{x:e}` with a type suffix (shortest round-trip digits,
//! so the literal is exactly `x`), never quote's default printing (which writes 1e-300 as 300
//! digits). A negative value is a unary minus on the literal, which is exact.

use std::str::FromStr;

use proc_macro2::{Literal, TokenStream};
use quote::quote;

/// `|x|` as text: shortest round-trip digits in `{:e}` form (`0.0` for zero, which reads
/// better than `0e0`), with the type suffix.
fn text(abs: impl std::fmt::LowerExp + PartialEq + Default, suffix: &str) -> String {
    if abs == Default::default() {
        format!("0.0_{suffix}")
    } else {
        format!("{abs:e}_{suffix}")
    }
}

fn signed(lit: Literal, negative: bool) -> TokenStream {
    if negative {
        quote!(-#lit)
    } else {
        quote!(#lit)
    }
}

/// The f64 literal of a finite `x` (the model is checked finite before generation).
pub fn f64(x: f64) -> TokenStream {
    // The text is always a valid literal for a finite value; keep a non-panicking path anyway.
    let lit =
        Literal::from_str(&text(x.abs(), "f64")).unwrap_or_else(|_| Literal::f64_suffixed(x.abs()));
    signed(lit, x.is_sign_negative())
}

/// The f32 literal nearest to `x`.
pub fn f32(x: f64) -> TokenStream {
    let y = x as f32;
    let lit =
        Literal::from_str(&text(y.abs(), "f32")).unwrap_or_else(|_| Literal::f32_suffixed(y.abs()));
    signed(lit, y.is_sign_negative())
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
        assert_eq!(f64(0.0).to_string(), "0.0_f64");
        assert_eq!(f64(-0.0).to_string(), "- 0.0_f64");
        assert_eq!(f32(0.1).to_string(), "1e-1_f32");
    }
}
