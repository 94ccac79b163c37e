//! Units and dimensions: a small run-time checker with rational exponents.
//!
//! Base dimensions are angle, time, temperature and voltage; angle is a base dimension so
//! that `deg/h` (angle/time) can never be confused with `Hz` (1/time). SI base units are
//! rad, s, K and V. Unit *expressions* (`deg/sqrt(h)`, `mV/(deg/s)`) are parsed by
//! [`crate::front::expr::parse_unit`]; this module holds the algebra, the unit table and printing.
//!
//! Printing convention (used everywhere, and parseable back): factors with positive
//! exponents joined by `·`, then each factor with a negative exponent after a `/`; an
//! integer exponent is written `^2`, a fractional one `^(1/2)`. When there is no positive
//! factor the negative exponents are written out: `s^-1`, `time^-1`.

use std::collections::BTreeMap;
use std::fmt;
use std::ops::{Div, Mul};

/// Offset of the Celsius scale: `T[K] = T[degC] + 273.15`.
pub const CELSIUS_OFFSET: f64 = 273.15;

/// Largest numerator or denominator accepted in a written exponent. Keeps every exponent
/// arithmetic far from `i32` overflow in practice; the algebra is checked anyway.
pub const MAX_EXPONENT: i32 = 1000;

// ---------------------------------------------------------------------------------------
// Rational

/// A reduced fraction `num/den` with `den > 0` and `num > i32::MIN`, used for dimension
/// exponents. Arithmetic is checked (`checked_*` return `None` on overflow).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Rational {
    num: i32,
    den: i32,
}

const fn gcd(mut a: i64, mut b: i64) -> i64 {
    if a < 0 {
        a = -a;
    }
    if b < 0 {
        b = -b;
    }
    while b != 0 {
        let t = a % b;
        a = b;
        b = t;
    }
    a
}

impl Rational {
    /// 0.
    pub const ZERO: Rational = Rational { num: 0, den: 1 };
    /// 1.
    pub const ONE: Rational = Rational { num: 1, den: 1 };
    /// 1/2.
    pub const HALF: Rational = Rational { num: 1, den: 2 };

    /// `num/den`, reduced. Panics if `den == 0` (a programming error: use
    /// [`Rational::checked_new`] for values that come from user input).
    pub const fn new(num: i32, den: i32) -> Rational {
        match Rational::checked_new(num as i64, den as i64) {
            Some(r) => r,
            None => panic!("Rational::new: zero denominator or overflow"),
        }
    }

    /// `num/den`, reduced, or `None` if `den == 0` or the reduced fraction does not fit i32.
    pub const fn checked_new(num: i64, den: i64) -> Option<Rational> {
        if den == 0 {
            return None;
        }
        let g = gcd(num, den);
        let (mut n, mut d) = if g == 0 { (0, 1) } else { (num / g, den / g) };
        if d < 0 {
            n = -n;
            d = -d;
        }
        // Excluding i32::MIN keeps negation total.
        if n <= i32::MIN as i64 || n > i32::MAX as i64 || d > i32::MAX as i64 {
            return None;
        }
        Some(Rational {
            num: n as i32,
            den: d as i32,
        })
    }

    /// `n/1`. Panics for `i32::MIN` (outside the representable range).
    pub const fn integer(n: i32) -> Rational {
        Rational::new(n, 1)
    }

    /// The numerator.
    pub const fn num(self) -> i32 {
        self.num
    }

    /// The denominator (positive).
    pub const fn den(self) -> i32 {
        self.den
    }

    /// True for 0.
    pub const fn is_zero(self) -> bool {
        self.num == 0
    }

    /// True when the denominator is 1.
    pub const fn is_integer(self) -> bool {
        self.den == 1
    }

    /// The value as a float.
    pub fn to_f64(self) -> f64 {
        f64::from(self.num) / f64::from(self.den)
    }

    /// `self + o`, `None` on overflow.
    pub fn checked_add(self, o: Rational) -> Option<Rational> {
        let (a, b, c, d) = (
            i64::from(self.num),
            i64::from(self.den),
            i64::from(o.num),
            i64::from(o.den),
        );
        Rational::checked_new(a * d + c * b, b * d)
    }

    /// `self − o`, `None` on overflow.
    pub fn checked_sub(self, o: Rational) -> Option<Rational> {
        self.checked_add(o.checked_neg()?)
    }

    /// `self · o`, `None` on overflow.
    pub fn checked_mul(self, o: Rational) -> Option<Rational> {
        Rational::checked_new(
            i64::from(self.num) * i64::from(o.num),
            i64::from(self.den) * i64::from(o.den),
        )
    }

    /// `−self`, `None` on overflow.
    pub fn checked_neg(self) -> Option<Rational> {
        Rational::checked_new(-i64::from(self.num), i64::from(self.den))
    }
}

impl fmt::Display for Rational {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.den == 1 {
            write!(f, "{}", self.num)
        } else {
            write!(f, "{}/{}", self.num, self.den)
        }
    }
}

/// Writes `^e` for an exponent other than 1: `^2`, `^-1`, `^(1/2)`, `^(-3/2)`.
fn write_exponent(f: &mut impl fmt::Write, e: Rational) -> fmt::Result {
    if e == Rational::ONE {
        Ok(())
    } else if e.is_integer() {
        write!(f, "^{e}")
    } else {
        write!(f, "^({e})")
    }
}

/// Writes `factors` (symbol, exponent) in the module's printing convention.
/// Zero exponents must already be removed; `empty` is written when nothing is left.
fn write_product(
    f: &mut impl fmt::Write,
    factors: &[(&str, Rational)],
    empty: &str,
) -> fmt::Result {
    if factors.is_empty() {
        return f.write_str(empty);
    }
    let has_positive = factors.iter().any(|(_, e)| e.num > 0);
    if !has_positive {
        for (i, (name, e)) in factors.iter().enumerate() {
            if i > 0 {
                f.write_str("·")?;
            }
            f.write_str(name)?;
            write_exponent(f, *e)?;
        }
        return Ok(());
    }
    let mut first = true;
    for (name, e) in factors.iter().filter(|(_, e)| e.num > 0) {
        if !first {
            f.write_str("·")?;
        }
        first = false;
        f.write_str(name)?;
        write_exponent(f, *e)?;
    }
    for (name, e) in factors.iter().filter(|(_, e)| e.num < 0) {
        f.write_str("/")?;
        f.write_str(name)?;
        // Total: `num > i32::MIN` is an invariant of Rational.
        write_exponent(
            f,
            Rational {
                num: -e.num,
                den: e.den,
            },
        )?;
    }
    Ok(())
}

// ---------------------------------------------------------------------------------------
// Dimension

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
}

impl BaseDim {
    /// Every base dimension, in exponent order.
    pub const ALL: [BaseDim; 4] = [
        BaseDim::Angle,
        BaseDim::Time,
        BaseDim::Temperature,
        BaseDim::Voltage,
    ];

    /// The name used in messages (`angle`, `time`, ...).
    pub const fn name(self) -> &'static str {
        match self {
            BaseDim::Angle => "angle",
            BaseDim::Time => "time",
            BaseDim::Temperature => "temperature",
            BaseDim::Voltage => "voltage",
        }
    }

    /// The SI unit's symbol.
    pub const fn si_symbol(self) -> &'static str {
        match self {
            BaseDim::Angle => "rad",
            BaseDim::Time => "s",
            BaseDim::Temperature => "K",
            BaseDim::Voltage => "V",
        }
    }
}

/// A physical dimension: one rational exponent per [`BaseDim`]. All zero = dimensionless.
///
/// `Display` prints e.g. `angle/time^(1/2)`; [`Dimension::si_unit`] prints `rad/s^(1/2)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Dimension([Rational; 4]);

impl Dimension {
    /// A pure number.
    pub const DIMENSIONLESS: Dimension = Dimension([Rational::ZERO; 4]);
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

    /// Exponents of angle, time, temperature and voltage.
    pub const fn new(
        angle: Rational,
        time: Rational,
        temperature: Rational,
        voltage: Rational,
    ) -> Self {
        Dimension([angle, time, temperature, voltage])
    }

    /// Integer exponents of angle, time, temperature and voltage.
    pub const fn from_ints(angle: i32, time: i32, temperature: i32, voltage: i32) -> Self {
        Dimension([
            Rational::integer(angle),
            Rational::integer(time),
            Rational::integer(temperature),
            Rational::integer(voltage),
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
        let mut out = [Rational::ZERO; 4];
        for (i, e) in out.iter_mut().enumerate() {
            *e = self.0[i].checked_add(o.0[i])?;
        }
        Some(Dimension(out))
    }

    /// The quotient's dimension, `None` on exponent overflow.
    pub fn checked_div(&self, o: &Dimension) -> Option<Dimension> {
        let mut out = [Rational::ZERO; 4];
        for (i, e) in out.iter_mut().enumerate() {
            *e = self.0[i].checked_sub(o.0[i])?;
        }
        Some(Dimension(out))
    }

    /// The dimension raised to `p`, `None` on exponent overflow.
    pub fn checked_pow(&self, p: Rational) -> Option<Dimension> {
        let mut out = [Rational::ZERO; 4];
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
    /// Parses back with [`crate::front::expr::parse_unit`] to factor 1 and this dimension.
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

// ---------------------------------------------------------------------------------------
// Unit table

/// An SI prefix, allowed only on the SI-style units (s, Hz, V, rad, K).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Prefix {
    /// No prefix.
    None,
    /// µ (or `u`), 1e-6.
    Micro,
    /// m, 1e-3.
    Milli,
    /// k, 1e3.
    Kilo,
    /// M, 1e6.
    Mega,
}

impl Prefix {
    /// The prefix's factor.
    pub const fn factor(self) -> f64 {
        match self {
            Prefix::None => 1.0,
            Prefix::Micro => 1e-6,
            Prefix::Milli => 1e-3,
            Prefix::Kilo => 1e3,
            Prefix::Mega => 1e6,
        }
    }

    /// The canonical symbol; micro prints as U+00B5 (MICRO SIGN).
    pub const fn symbol(self) -> &'static str {
        match self {
            Prefix::None => "",
            Prefix::Micro => "\u{b5}",
            Prefix::Milli => "m",
            Prefix::Kilo => "k",
            Prefix::Mega => "M",
        }
    }

    const PARSE: [(&'static str, Prefix); 6] = [
        ("\u{b5}", Prefix::Micro),
        ("\u{3bc}", Prefix::Micro),
        ("u", Prefix::Micro),
        ("m", Prefix::Milli),
        ("k", Prefix::Kilo),
        ("M", Prefix::Mega),
    ];
}

/// One entry of the unit table.
#[derive(Debug)]
pub struct UnitDef {
    /// Canonical symbol (what printing uses).
    pub symbol: &'static str,
    /// Multiply a value in this unit by `factor` to get SI.
    pub factor: f64,
    /// The unit's dimension.
    pub dim: Dimension,
    /// Accepts the SI prefixes µ/u, m, k, M.
    pub prefixable: bool,
    /// Affine (degC): only valid alone, as an absolute temperature.
    pub affine: bool,
}

const fn def(symbol: &'static str, factor: f64, dim: Dimension, prefixable: bool) -> UnitDef {
    UnitDef {
        symbol,
        factor,
        dim,
        prefixable,
        affine: false,
    }
}

const PI: f64 = std::f64::consts::PI;

/// The unit table, in canonical print order.
pub static UNITS: [UnitDef; 14] = [
    def("rad", 1.0, Dimension::ANGLE, true),
    def("deg", PI / 180.0, Dimension::ANGLE, false),
    def("arcmin", PI / 10_800.0, Dimension::ANGLE, false),
    def("arcsec", PI / 648_000.0, Dimension::ANGLE, false),
    def("s", 1.0, Dimension::TIME, true),
    def("min", 60.0, Dimension::TIME, false),
    def("h", 3600.0, Dimension::TIME, false),
    def("Hz", 1.0, Dimension::FREQUENCY, true),
    def("K", 1.0, Dimension::TEMPERATURE, true),
    UnitDef {
        symbol: "degC",
        factor: 1.0,
        dim: Dimension::TEMPERATURE,
        prefixable: false,
        affine: true,
    },
    def("V", 1.0, Dimension::VOLTAGE, true),
    def("%", 1e-2, Dimension::DIMENSIONLESS, false),
    def("ppm", 1e-6, Dimension::DIMENSIONLESS, false),
    def("ppb", 1e-9, Dimension::DIMENSIONLESS, false),
];

/// Alternative spellings users write, mapped to the canonical symbol.
const ALIASES: [(&str, &str); 4] = [("°", "deg"), ("°C", "degC"), ("sec", "s"), ("hr", "h")];

/// A unit atom: a table entry with an optional prefix, e.g. `mV`, `kHz`, `deg`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Atom {
    index: u8,
    prefix: Prefix,
}

impl Atom {
    /// The table entry.
    pub fn def(&self) -> &'static UnitDef {
        &UNITS[usize::from(self.index)]
    }

    /// The prefix (possibly none).
    pub fn prefix(&self) -> Prefix {
        self.prefix
    }

    /// Multiply a value in this atom by this to get SI.
    pub fn factor(&self) -> f64 {
        self.prefix.factor() * self.def().factor
    }

    /// True for `degC`.
    pub fn is_affine(&self) -> bool {
        self.def().affine
    }

    /// Canonical symbol, e.g. `µV`.
    pub fn symbol(&self) -> String {
        format!("{}{}", self.prefix.symbol(), self.def().symbol)
    }

    /// Looks a unit name up: exact symbols and aliases first, then prefix + SI-style unit.
    pub fn lookup(name: &str) -> Result<Atom, UnknownUnit> {
        let canonical = ALIASES
            .iter()
            .find(|(alias, _)| *alias == name)
            .map_or(name, |(_, c)| *c);
        if let Some(i) = UNITS.iter().position(|d| d.symbol == canonical) {
            return Ok(Atom {
                index: i as u8,
                prefix: Prefix::None,
            });
        }
        for (p, prefix) in Prefix::PARSE {
            if let Some(rest) = name.strip_prefix(p)
                && let Some(i) = UNITS.iter().position(|d| d.prefixable && d.symbol == rest)
            {
                return Ok(Atom {
                    index: i as u8,
                    prefix,
                });
            }
        }
        Err(UnknownUnit {
            name: name.to_string(),
            suggestion: suggest(name),
        })
    }

    /// Every atom in the table (with every allowed prefix), in canonical order.
    pub fn all() -> Vec<Atom> {
        let prefixes = [
            Prefix::None,
            Prefix::Micro,
            Prefix::Milli,
            Prefix::Kilo,
            Prefix::Mega,
        ];
        let mut out = Vec::new();
        for (i, d) in UNITS.iter().enumerate() {
            for p in prefixes {
                if p == Prefix::None || d.prefixable {
                    out.push(Atom {
                        index: i as u8,
                        prefix: p,
                    });
                }
            }
        }
        out
    }
}

/// An unknown unit name, with a "did you mean" suggestion when one is close.
#[derive(Clone, Debug, PartialEq)]
pub struct UnknownUnit {
    /// The name as written.
    pub name: String,
    /// A known name it is probably a typo of.
    pub suggestion: Option<String>,
}

/// The closest known name, if it is close enough to be a plausible typo.
fn suggest(name: &str) -> Option<String> {
    // Names users write for things the table spells differently.
    match name {
        "C" | "degc" | "celsius" | "Celsius" => return Some("degC".into()),
        "dps" => return Some("deg/s".into()),
        "dph" => return Some("deg/h".into()),
        _ => {}
    }
    let mut candidates: Vec<String> = Atom::all().iter().map(Atom::symbol).collect();
    candidates.extend(ALIASES.iter().map(|(a, _)| a.to_string()));
    candidates.push("u".to_string() + "V");
    if let Some(c) = candidates.iter().find(|c| c.eq_ignore_ascii_case(name)) {
        return Some(c.clone());
    }
    let len = name.chars().count();
    // Allow one edit for short names, two for longer ones; never "suggest" a rewrite of
    // most of the name.
    let limit = if len <= 3 { 1 } else { 2 };
    candidates
        .into_iter()
        .map(|c| (strsim::levenshtein(name, &c), c))
        .filter(|(d, c)| *d <= limit && *d < len.max(c.chars().count()))
        .min_by(|a, b| a.0.cmp(&b.0).then_with(|| a.1.len().cmp(&b.1.len())))
        .map(|(_, c)| c)
}

// ---------------------------------------------------------------------------------------
// Unit

/// Why a unit operation failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum UnitOpError {
    /// degC (affine) combined with something: only a lone `degC` is allowed.
    Affine,
    /// An exponent overflowed.
    Overflow,
    /// The SI conversion factor over- or underflowed.
    NotFinite,
}

/// A unit: a product of atoms with rational exponents, its SI factor and dimension.
///
/// `si = value * factor + offset`; `offset` is non-zero only for the lone affine `degC`.
/// Terms are kept merged and sorted, so two spellings of the same product (`deg/h/h`,
/// `deg·h^-2`) are equal, and printing is canonical.
#[derive(Clone, Debug, PartialEq)]
pub struct Unit {
    terms: BTreeMap<Atom, Rational>,
    factor: f64,
    offset: f64,
    dim: Dimension,
}

impl Unit {
    /// The empty product: dimensionless, factor 1.
    pub fn one() -> Unit {
        Unit {
            terms: BTreeMap::new(),
            factor: 1.0,
            offset: 0.0,
            dim: Dimension::DIMENSIONLESS,
        }
    }

    /// The atom to the first power.
    pub fn from_atom(a: Atom) -> Unit {
        let mut terms = BTreeMap::new();
        terms.insert(a, Rational::ONE);
        Unit {
            terms,
            factor: a.factor(),
            offset: if a.is_affine() { CELSIUS_OFFSET } else { 0.0 },
            dim: a.def().dim,
        }
    }

    /// The SI unit of a dimension (factor 1), e.g. rad·s^(-1/2).
    pub fn si(dim: Dimension) -> Unit {
        let mut terms = BTreeMap::new();
        for b in BaseDim::ALL {
            let e = dim.exponent(b);
            if !e.is_zero() {
                let atom = Atom::lookup(b.si_symbol()).expect("SI symbols are in the table");
                terms.insert(atom, e);
            }
        }
        Unit {
            terms,
            factor: 1.0,
            offset: 0.0,
            dim,
        }
    }

    /// Builds a unit from (atom, exponent) terms; repeated atoms are merged.
    pub fn from_terms(
        terms: impl IntoIterator<Item = (Atom, Rational)>,
    ) -> Result<Unit, UnitOpError> {
        let mut map: BTreeMap<Atom, Rational> = BTreeMap::new();
        for (a, e) in terms {
            let slot = map.entry(a).or_insert(Rational::ZERO);
            *slot = slot.checked_add(e).ok_or(UnitOpError::Overflow)?;
        }
        Unit::from_map(map)
    }

    fn from_map(mut terms: BTreeMap<Atom, Rational>) -> Result<Unit, UnitOpError> {
        terms.retain(|_, e| !e.is_zero());
        if terms.keys().any(Atom::is_affine) {
            return match terms.iter().next() {
                Some((a, e)) if terms.len() == 1 && *e == Rational::ONE => Ok(Unit::from_atom(*a)),
                _ => Err(UnitOpError::Affine),
            };
        }
        let mut factor = 1.0;
        let mut dim = Dimension::DIMENSIONLESS;
        for (a, e) in &terms {
            factor *= pow_rational(a.factor(), *e);
            dim = dim
                .checked_mul(&a.def().dim.checked_pow(*e).ok_or(UnitOpError::Overflow)?)
                .ok_or(UnitOpError::Overflow)?;
        }
        if !factor.is_finite() || factor == 0.0 {
            return Err(UnitOpError::NotFinite);
        }
        Ok(Unit {
            terms,
            factor,
            offset: 0.0,
            dim,
        })
    }

    /// Multiply a value in this unit by this (then add [`Unit::offset`]) to get SI.
    pub fn factor(&self) -> f64 {
        self.factor
    }

    /// The SI offset: 273.15 for `degC`, else 0.
    pub fn offset(&self) -> f64 {
        self.offset
    }

    /// The unit's dimension.
    pub fn dim(&self) -> Dimension {
        self.dim
    }

    /// True for the lone affine unit `degC`.
    pub fn is_affine(&self) -> bool {
        self.offset != 0.0
    }

    /// Atoms and their exponents, in canonical order.
    pub fn terms(&self) -> impl Iterator<Item = (Atom, Rational)> + '_ {
        self.terms.iter().map(|(a, e)| (*a, *e))
    }

    /// A value in this unit, converted to SI.
    pub fn to_si(&self, value: f64) -> f64 {
        value * self.factor + self.offset
    }

    /// An SI value expressed in this unit.
    pub fn from_si(&self, si: f64) -> f64 {
        (si - self.offset) / self.factor
    }

    /// The product unit; affine units cannot be multiplied.
    pub fn checked_mul(&self, o: &Unit) -> Result<Unit, UnitOpError> {
        if self.is_affine() || o.is_affine() {
            return Err(UnitOpError::Affine);
        }
        Unit::from_terms(self.terms().chain(o.terms()))
    }

    /// The quotient unit; affine units cannot be divided.
    pub fn checked_div(&self, o: &Unit) -> Result<Unit, UnitOpError> {
        if self.is_affine() || o.is_affine() {
            return Err(UnitOpError::Affine);
        }
        let inv = o
            .terms()
            .map(|(a, e)| e.checked_neg().map(|e| (a, e)))
            .collect::<Option<Vec<_>>>()
            .ok_or(UnitOpError::Overflow)?;
        Unit::from_terms(self.terms().chain(inv))
    }

    /// The unit raised to `p`; affine units cannot be raised.
    pub fn checked_pow(&self, p: Rational) -> Result<Unit, UnitOpError> {
        if self.is_affine() {
            return Err(UnitOpError::Affine);
        }
        let terms = self
            .terms()
            .map(|(a, e)| e.checked_mul(p).map(|e| (a, e)))
            .collect::<Option<Vec<_>>>()
            .ok_or(UnitOpError::Overflow)?;
        Unit::from_terms(terms)
    }
}

/// `x^e`, exact paths for integer and half-integer exponents (the common cases), so that
/// e.g. `h^(-1/2)` is `1/60` correctly rounded.
pub fn pow_rational(x: f64, e: Rational) -> f64 {
    match e.den() {
        1 => x.powi(e.num()),
        2 => x.sqrt().powi(e.num()),
        _ => x.powf(e.to_f64()),
    }
}

impl fmt::Display for Unit {
    /// Canonical form, e.g. `mV·s/deg`, `deg/h^(1/2)`; `1` for the empty product.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<(String, Rational)> = self.terms().map(|(a, e)| (a.symbol(), e)).collect();
        let factors: Vec<(&str, Rational)> = names.iter().map(|(n, e)| (n.as_str(), *e)).collect();
        write_product(f, &factors, "1")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
        // Prefixes only on SI-style units.
        assert!(Atom::lookup("mdeg").is_err());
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
}
