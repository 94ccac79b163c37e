//! Dimensions over the base dimensions angle, time, temperature, voltage and length (the
//! last only for accelerations: a gyro's g-sensitivity is per g).

use std::fmt;
use std::ops::{Div, Mul};

use super::rational::*;

/// A base dimension. The SI unit of each is rad, s, K, V.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum BaseDim {
    /// Angle (rad).
    Angle = 0,
    /// Time (s).
    Time = 1,
    /// Temperature (K).
    Temperature = 2,
    /// Voltage (V).
    Voltage = 3,
    /// Length (m).
    Length = 4,
}

impl BaseDim {
    /// Every base dimension, in exponent order.
    pub const ALL: [BaseDim; 5] = [
        BaseDim::Angle,
        BaseDim::Time,
        BaseDim::Temperature,
        BaseDim::Voltage,
        BaseDim::Length,
    ];

    /// The name used in messages (`angle`, `time`, ...).
    pub const fn name(self) -> &'static str {
        match self {
            BaseDim::Angle => "angle",
            BaseDim::Time => "time",
            BaseDim::Temperature => "temperature",
            BaseDim::Voltage => "voltage",
            BaseDim::Length => "length",
        }
    }

    /// The SI unit's symbol.
    pub const fn si_symbol(self) -> &'static str {
        match self {
            BaseDim::Angle => "rad",
            BaseDim::Time => "s",
            BaseDim::Temperature => "K",
            BaseDim::Voltage => "V",
            BaseDim::Length => "m",
        }
    }
}

/// A physical dimension: one rational exponent per [`BaseDim`]. All zero = dimensionless.
///
/// `Display` prints e.g. `angle/time^(1/2)`; [`Dimension::si_unit`] prints `rad/s^(1/2)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Dimension([Rational; 5]);

impl Dimension {
    /// A pure number.
    pub const DIMENSIONLESS: Dimension = Dimension([Rational::ZERO; 5]);
    /// rad.
    pub const ANGLE: Dimension = Dimension::from_ints(1, 0, 0, 0);
    /// s.
    pub const TIME: Dimension = Dimension::from_ints(0, 1, 0, 0);
    /// K.
    pub const TEMPERATURE: Dimension = Dimension::from_ints(0, 0, 1, 0);
    /// V.
    pub const VOLTAGE: Dimension = Dimension::from_ints(0, 0, 0, 1);
    /// 1/time (Hz).
    pub const FREQUENCY: Dimension = Dimension::from_ints(0, -1, 0, 0);
    /// angle/time: a rate (deg/h, deg/s) or a bias.
    pub const ANGULAR_RATE: Dimension = Dimension::from_ints(1, -1, 0, 0);
    /// temperature/time: `Tdot`.
    pub const TEMPERATURE_RATE: Dimension = Dimension::from_ints(0, -1, 1, 0);
    /// m.
    pub const LENGTH: Dimension = Dimension([
        Rational::ZERO,
        Rational::ZERO,
        Rational::ZERO,
        Rational::ZERO,
        Rational::ONE,
    ]);
    /// length/time², an acceleration (`g`).
    pub const ACCELERATION: Dimension = Dimension([
        Rational::ZERO,
        Rational::integer(-2),
        Rational::ZERO,
        Rational::ZERO,
        Rational::ONE,
    ]);

    /// Exponents of angle, time, temperature, voltage and length.
    pub const fn new(
        angle: Rational,
        time: Rational,
        temperature: Rational,
        voltage: Rational,
        length: Rational,
    ) -> Self {
        Dimension([angle, time, temperature, voltage, length])
    }

    /// Integer exponents of angle, time, temperature and voltage (length 0).
    pub const fn from_ints(angle: i32, time: i32, temperature: i32, voltage: i32) -> Self {
        Dimension([
            Rational::integer(angle),
            Rational::integer(time),
            Rational::integer(temperature),
            Rational::integer(voltage),
            Rational::ZERO,
        ])
    }

    /// The exponent of base dimension `b`.
    pub const fn exponent(&self, b: BaseDim) -> Rational {
        self.0[b as usize]
    }

    /// True when every exponent is 0.
    pub fn is_dimensionless(&self) -> bool {
        self.0.iter().all(|e| e.is_zero())
    }

    /// The product's dimension, `None` on exponent overflow.
    pub fn checked_mul(&self, o: &Dimension) -> Option<Dimension> {
        let mut out = [Rational::ZERO; 5];
        for (i, e) in out.iter_mut().enumerate() {
            *e = self.0[i].checked_add(o.0[i])?;
        }
        Some(Dimension(out))
    }

    /// The quotient's dimension, `None` on exponent overflow.
    pub fn checked_div(&self, o: &Dimension) -> Option<Dimension> {
        let mut out = [Rational::ZERO; 5];
        for (i, e) in out.iter_mut().enumerate() {
            *e = self.0[i].checked_sub(o.0[i])?;
        }
        Some(Dimension(out))
    }

    /// The dimension raised to `p`, `None` on exponent overflow.
    pub fn checked_pow(&self, p: Rational) -> Option<Dimension> {
        let mut out = [Rational::ZERO; 5];
        for (i, e) in out.iter_mut().enumerate() {
            *e = self.0[i].checked_mul(p)?;
        }
        Some(Dimension(out))
    }

    /// `self^p`. Panics on exponent overflow (like integer arithmetic); input-driven code
    /// uses [`Dimension::checked_pow`].
    pub fn pow(&self, p: Rational) -> Dimension {
        self.checked_pow(p).expect("dimension exponent overflow")
    }

    /// The SI unit of this dimension, e.g. `rad/s^(1/2)`; `1` when dimensionless.
    /// Parses back with `expr::parse_unit` to factor 1 and this dimension.
    pub fn si_unit(&self) -> String {
        self.render(|b| b.si_symbol(), "1")
    }

    fn render(&self, name: impl Fn(BaseDim) -> &'static str, empty: &str) -> String {
        let factors: Vec<(&str, Rational)> = BaseDim::ALL
            .iter()
            .filter(|b| !self.exponent(**b).is_zero())
            .map(|b| (name(*b), self.exponent(*b)))
            .collect();
        let mut s = String::new();
        // Writing into a String cannot fail.
        let _ = write_product(&mut s, &factors, empty);
        s
    }
}

impl fmt::Display for Dimension {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(|b| b.name(), "dimensionless"))
    }
}

impl Mul for Dimension {
    type Output = Dimension;
    /// Panics on exponent overflow; see [`Dimension::checked_mul`].
    fn mul(self, o: Dimension) -> Dimension {
        self.checked_mul(&o).expect("dimension exponent overflow")
    }
}

impl Div for Dimension {
    type Output = Dimension;
    /// Panics on exponent overflow; see [`Dimension::checked_div`].
    fn div(self, o: Dimension) -> Dimension {
        self.checked_div(&o).expect("dimension exponent overflow")
    }
}
