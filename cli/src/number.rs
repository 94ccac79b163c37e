//! The CLI's one significant-digit number formatter. Every report prints numbers through
//! [`Sig`], so the digits of a table are chosen in one place (the snapshots pin them).

/// How a number is spelled after rounding to `digits` significant digits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Style {
    /// Fixed decimals inside `[1e-3, 1e5)`, `d.ddde±x` outside (tables: `0.01234`, `1.234e5`).
    Fixed,
    /// The shortest text of the rounded value, exponent form outside `[1e-4, 1e7)`
    /// (summaries: `0.04`, `1.1636e-5`).
    Shortest,
    /// Exponent form with trailing zeros of the mantissa dropped (`1.1636e-5`, `1e0`).
    Exponent,
}

/// A number formatter: `Sig::new(4, Style::Fixed).fmt(x)`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Sig {
    /// Significant digits (≥ 1).
    pub digits: usize,
    /// Spelling.
    pub style: Style,
}

impl Sig {
    /// A formatter with `digits` significant digits.
    pub const fn new(digits: usize, style: Style) -> Sig {
        Sig { digits, style }
    }

    /// `x` formatted; 0 is `0`, non-finite values as Rust prints them.
    pub fn fmt(self, x: f64) -> String {
        if x == 0.0 {
            return "0".into();
        }
        if !x.is_finite() {
            return format!("{x}");
        }
        let p = self.digits.max(1) - 1;
        match self.style {
            Style::Fixed => {
                let a = x.abs();
                if (1e-3..1e5).contains(&a) {
                    let decimals = (p as i32 - a.log10().floor() as i32).max(0) as usize;
                    format!("{x:.decimals$}")
                } else {
                    format!("{x:.p$e}")
                }
            }
            Style::Shortest => {
                let rounded: f64 = format!("{x:.p$e}").parse().unwrap_or(x);
                if (1e-4..1e7).contains(&rounded.abs()) {
                    format!("{rounded}")
                } else {
                    format!("{rounded:e}")
                }
            }
            Style::Exponent => {
                let s = format!("{x:.p$e}");
                match s.split_once('e') {
                    Some((m, e)) if m.contains('.') => {
                        format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
                    }
                    _ => s,
                }
            }
        }
    }
}

/// Four significant digits, fixed: the loop commands' reports.
pub fn fmt4(x: f64) -> String {
    Sig::new(4, Style::Fixed).fmt(x)
}

/// Six significant digits, shortest: `sagnac check`'s engineering values.
pub fn sig6(x: f64) -> String {
    Sig::new(6, Style::Shortest).fmt(x)
}

/// Five significant digits in exponent form: `sagnac check`'s SI values.
pub fn si5(x: f64) -> String {
    Sig::new(5, Style::Exponent).fmt(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fixed_four_digits() {
        assert_eq!(fmt4(0.0), "0");
        assert_eq!(fmt4(1.0), "1.000");
        assert_eq!(fmt4(123.456), "123.5");
        assert_eq!(fmt4(0.012345), "0.01235");
        assert_eq!(fmt4(-2.5e-5), "-2.500e-5");
        assert_eq!(fmt4(123456.0), "1.235e5");
        assert_eq!(fmt4(f64::NAN), "NaN");
    }

    #[test]
    fn shortest_six_digits() {
        assert_eq!(sig6(0.04), "0.04");
        assert_eq!(sig6(1000.0), "1000");
        assert_eq!(sig6(1.0 / 3.0), "0.333333");
        assert_eq!(sig6(1.1636e-5), "1.1636e-5");
        assert_eq!(sig6(2.5e7), "2.5e7");
    }

    #[test]
    fn exponent_five_digits() {
        assert_eq!(si5(1.0), "1e0");
        assert_eq!(si5(1.163_552e-5), "1.1636e-5");
        assert_eq!(si5(0.0), "0");
    }
}
