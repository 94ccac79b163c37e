//! The unit table: atoms (a table entry with an optional SI prefix), aliases and
//! "did you mean" suggestions for unknown names.

use super::dimension::*;

/// An SI prefix, allowed only on the SI-style units (s, Hz, V, rad, K, m) and deg, dps.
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

pub(super) const fn def(
    symbol: &'static str,
    factor: f64,
    dim: Dimension,
    prefixable: bool,
) -> UnitDef {
    UnitDef {
        symbol,
        factor,
        dim,
        prefixable,
        affine: false,
    }
}

pub(super) const PI: f64 = std::f64::consts::PI;

/// The unit table, in canonical print order.
pub static UNITS: [UnitDef; 21] = [
    def("rad", 1.0, Dimension::ANGLE, true),
    // Prefixed on datasheets: `mdeg`, `µdeg`.
    def("deg", PI / 180.0, Dimension::ANGLE, true),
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
    // Datasheet shorthands for deg/s and deg/h (`14 mdps/sqrt(Hz)`, `0.01 dph`).
    def("dps", PI / 180.0, Dimension::ANGULAR_RATE, true),
    def("dph", PI / 648_000.0, Dimension::ANGULAR_RATE, false),
    // One count of a digital output: a dimensionless 1 (`20 LSB/(deg/s)`, `0.05 deg/s/LSB`).
    def("LSB", 1.0, Dimension::DIMENSIONLESS, false),
    // Length exists for accelerations only (`deg/h/g`, `m/s^2`).
    def("m", 1.0, Dimension::LENGTH, true),
    // Standard gravity (exact by definition, CGPM 1901); no prefixes: `mg` would read as milligram.
    def("g", 9.806_65, Dimension::ACCELERATION, false),
    // The accelerometer datasheet's milli-g and micro-g (there is no mass here to confuse
    // them with), as their own units so `g` itself stays unprefixed (`kg`, `Mg` are errors).
    def("mg", 9.806_65e-3, Dimension::ACCELERATION, false),
    def("µg", 9.806_65e-6, Dimension::ACCELERATION, false),
];

/// Alternative spellings users write, mapped to the canonical symbol.
pub(super) const ALIASES: [(&str, &str); 6] = [
    ("°", "deg"),
    ("°C", "degC"),
    ("sec", "s"),
    ("hr", "h"),
    ("ug", "µg"),
    ("μg", "µg"),
];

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
pub(super) fn suggest(name: &str) -> Option<String> {
    // Names users write for things the table spells differently.
    match name {
        "C" | "degc" | "celsius" | "Celsius" => return Some("degC".into()),
        "rtHZ" | "rthz" | "rtHz." => return Some("rtHz".into()),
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
