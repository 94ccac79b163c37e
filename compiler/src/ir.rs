//! The checked IR: every number finite and in SI (rad, s, K, V, Hz, relative), each with the
//! span and text it came from. Order is deterministic (file order for scenes and GM terms).
//!
//! [`Ir`]'s `Display` is a stable, line-oriented form for snapshots: one value per line, the SI
//! value with full (shortest round-trip) precision, then `# <source text>`.

use std::fmt::{self, Write as _};
use std::ops::Range;
use std::path::PathBuf;

/// A checked number in SI, with where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    pub si: f64,
    pub span: Range<usize>,
    /// The source text, as written (e.g. `0.04 deg/sqrt(h)`); empty for defaults.
    pub text: String,
}

impl Quantity {
    /// A value the user did not write (a documented default).
    pub fn default_value(si: f64) -> Self {
        Quantity {
            si,
            span: 0..0,
            text: String::new(),
        }
    }
}

/// A checked closed interval `lo .. hi` (lo < hi), SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
    pub span: Range<usize>,
    pub text: String,
}

/// A polynomial in one variable (`dT` in K or `Tdot` in K/s), coefficients in SI, ascending
/// powers; always as long as the model's maximum degree + 1 (missing powers are 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Poly {
    pub coeffs: Vec<f64>,
    pub span: Range<usize>,
    pub text: String,
}

impl Poly {
    pub fn zero(len: usize) -> Self {
        Poly {
            coeffs: vec![0.0; len],
            span: 0..0,
            text: String::new(),
        }
    }

    /// Horner evaluation.
    pub fn eval(&self, x: f64) -> f64 {
        self.coeffs.iter().rev().fold(0.0, |acc, c| acc * x + c)
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Ir {
    /// The spec file as named by the caller.
    pub file: String,
    /// Every file read (the spec first, then CSVs in the order they were read), as paths the
    /// caller can open (the spec path as given, CSVs joined to the spec's directory).
    pub files_read: Vec<PathBuf>,
    /// Value of the `sagnac:` format-version key.
    pub format_version: u32,
    pub gyro: String,
    pub description: Option<String>,
    pub datasheet: Datasheet,
    pub model: Model,
    pub scenes: Vec<Scene>,
}

/// The maker's figures. `range` and `scale_factor` are required (they set the output
/// chain); the rest are optional and only used for consistency checks and summaries.
#[derive(Debug, Clone, PartialEq)]
pub struct Datasheet {
    /// Measured-rate range, ±, rad/s.
    pub range: Quantity,
    /// Nominal scale factor S0, V/(rad/s).
    pub scale_factor: Quantity,
    /// Operating bandwidth, Hz.
    pub bandwidth: Option<Quantity>,
    /// Angle random walk, rad/√s.
    pub arw: Option<Quantity>,
    /// Bias drift 1σ, rad/s.
    pub bias_drift: Option<Quantity>,
    /// Scale-factor stability 1σ, relative.
    pub sf_stability: Option<Quantity>,
    /// Operating temperature range, K.
    pub operating_temperature: Option<Interval>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    pub noise: Noise,
    pub turn_on: TurnOn,
    pub thermal: Option<Thermal>,
    pub output: Output,
}

/// Noise terms (IEEE 952); an absent term is `None` and lowers to 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Noise {
    /// Q, rad.
    pub quantization: Option<Quantity>,
    /// N, rad/√s.
    pub arw: Option<Quantity>,
    pub bias_instability: Option<BiasInstability>,
    /// K, rad/s/√s.
    pub rrw: Option<Quantity>,
    /// R, rad/s².
    pub rate_ramp: Option<Quantity>,
    pub gauss_markov: Vec<GaussMarkov>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct BiasInstability {
    /// B, rad/s.
    pub value: Quantity,
    /// τ window (s) over which the generated floor is flat; default 0.1 s .. 1e4 s.
    pub window: Interval,
    /// GM sections per decade; default 2.
    pub sections_per_decade: Quantity,
}

#[derive(Debug, Clone, PartialEq)]
pub struct GaussMarkov {
    /// Stationary σ, rad/s.
    pub sigma: Quantity,
    /// Correlation time, s.
    pub correlation_time: Quantity,
}

#[derive(Debug, Clone, PartialEq)]
pub struct TurnOn {
    /// Turn-on bias 1σ, rad/s (0 if absent).
    pub bias: Option<Quantity>,
    /// Turn-on scale-factor error 1σ, relative (0 if absent).
    pub scale_factor: Option<Quantity>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Thermal {
    /// Warm-up time constant, s.
    pub warmup_time_constant: Quantity,
    /// Reference temperature, K.
    pub reference: Quantity,
    /// Calibrated temperature range, K.
    pub calibrated_range: Interval,
    /// b_T(dT): rad/s per K^i, 4 coefficients.
    pub bias_t: Poly,
    /// b_Ṫ(Tdot): rad/s per (K/s)^i, 2 coefficients.
    pub bias_tdot: Poly,
    /// ΔS_T(dT): relative per K^i, 4 coefficients.
    pub sf_t: Poly,
    /// ΔS_Ṫ(Tdot): relative per (K/s)^i, 2 coefficients.
    pub sf_tdot: Poly,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    pub saturation: bool,
    /// ADC LSB, V.
    pub adc_resolution: Option<Quantity>,
    /// Bandwidth-filter corner, Hz (`datasheet` resolved to the datasheet bandwidth).
    pub filter: Option<Quantity>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    pub name: String,
    pub span: Range<usize>,
    /// Hz.
    pub sample_rate: Quantity,
    /// s.
    pub duration: Quantity,
    pub rate: RateProfile,
    pub ambient: AmbientProfile,
    pub seed: u64,
    /// Accuracy budget for planning the scene (`sagnac plan`); `None`: the planner's defaults.
    pub budget: Option<Budget>,
}

/// An allowed error for a scene's plan; an absent value takes the planner's default
/// (`sagnac_compiler::plan::DEFAULT_ADEV`, `DEFAULT_BIAS_RAD_S`).
#[derive(Debug, Clone, PartialEq)]
pub struct Budget {
    /// Allowed relative change of the Allan deviation over [dt, duration] (0.01 = 1 %).
    pub adev: Option<Quantity>,
    /// Allowed in-run bias error (3σ), rad/s.
    pub bias: Option<Quantity>,
}

impl Scene {
    /// Number of samples the scene produces: floor(duration · rate).
    pub fn samples(&self) -> u64 {
        // Both are checked finite and positive; the product is checked ≥ 2 and < 2^63.
        (self.duration.si * self.sample_rate.si).floor() as u64
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum RateProfile {
    Static,
    /// rad/s.
    Constant(Quantity),
    /// Each rate held for `dwell` in turn, the list repeating over the duration.
    Steps {
        dwell: Quantity,
        rates: Vec<Quantity>,
    },
    Sinusoid {
        offset: Quantity,
        components: Vec<SineComponent>,
    },
    /// From a CSV file: t (s), rate (rad/s); linear interpolation, held at the ends.
    Table(Table),
}

#[derive(Debug, Clone, PartialEq)]
pub struct SineComponent {
    /// rad/s.
    pub amplitude: Quantity,
    /// Hz.
    pub frequency: Quantity,
    /// rad.
    pub phase: Quantity,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The CSV path as written in the spec.
    pub file: String,
    pub span: Range<usize>,
    pub t_s: Vec<f64>,
    /// SI values (rad/s or K).
    pub values: Vec<f64>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum AmbientProfile {
    /// K.
    Constant(Quantity),
    /// Hold `from` until `start`, go linearly to `to` in `over`, then hold.
    Ramp {
        from: Quantity,
        to: Quantity,
        start: Quantity,
        /// Ramp time, s (given, or |to − from| / rate).
        over: Quantity,
    },
    /// Soak at one extreme, ramp to the other with the next rate of `ramps`, soak, ... The
    /// first soak is at `low` if the first ramp is positive, else at `high`.
    SoakCycle {
        low: Quantity,
        high: Quantity,
        soak: Quantity,
        /// Signed ramp rates, K/s, alternating in sign.
        ramps: Vec<Quantity>,
    },
    /// From a CSV file: t (s), temperature (K).
    Table(Table),
}

// ---------------------------------------------------------------------------------------
// Printed form.

fn num(x: f64) -> String {
    format!("{x:e}")
}

fn src_note(text: &str) -> String {
    if text.is_empty() {
        "  # default".to_owned()
    } else {
        format!("  # {}", text.replace('\n', " "))
    }
}

struct Out {
    s: String,
}

impl Out {
    fn line(&mut self, indent: usize, text: &str) {
        let _ = writeln!(self.s, "{:indent$}{text}", "", indent = indent * 2);
    }
    fn q(&mut self, indent: usize, key: &str, q: &Quantity, unit: &str) {
        let unit = if unit.is_empty() {
            String::new()
        } else {
            format!(" {unit}")
        };
        self.line(
            indent,
            &format!("{key} = {}{unit}{}", num(q.si), src_note(&q.text)),
        );
    }
    fn oq(&mut self, indent: usize, key: &str, q: &Option<Quantity>, unit: &str) {
        match q {
            Some(q) => self.q(indent, key, q, unit),
            None => self.line(indent, &format!("{key} = none")),
        }
    }
    fn interval(&mut self, indent: usize, key: &str, r: &Interval, unit: &str) {
        self.line(
            indent,
            &format!(
                "{key} = {} .. {} {unit}{}",
                num(r.lo),
                num(r.hi),
                src_note(&r.text)
            ),
        );
    }
    fn poly(&mut self, indent: usize, key: &str, p: &Poly, units: &[&str]) {
        let terms: Vec<String> = p
            .coeffs
            .iter()
            .zip(units)
            .map(|(c, u)| {
                if u.is_empty() {
                    num(*c)
                } else {
                    format!("{} {u}", num(*c))
                }
            })
            .collect();
        self.line(
            indent,
            &format!("{key} = [{}]{}", terms.join(", "), src_note(&p.text)),
        );
    }
    fn table(&mut self, indent: usize, t: &Table, unit: &str) {
        self.line(
            indent,
            &format!("table {:?}: {} points", t.file, t.t_s.len()),
        );
        // Long tables: the first and last points are enough to pin the conversion.
        const SHOWN: usize = 20;
        let n = t.t_s.len();
        for (i, (tt, v)) in t.t_s.iter().zip(&t.values).enumerate() {
            if n > 2 * SHOWN && i == SHOWN {
                self.line(indent + 1, &format!("… {} more points", n - 2 * SHOWN));
            }
            if n <= 2 * SHOWN || i < SHOWN || i >= n - SHOWN {
                self.line(indent + 1, &format!("{} s -> {} {unit}", num(*tt), num(*v)));
            }
        }
    }
}

impl fmt::Display for Ir {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut o = Out { s: String::new() };
        o.line(0, &format!("sagnac {}", self.format_version));
        o.line(0, &format!("gyro {:?}", self.gyro));
        if let Some(d) = &self.description {
            o.line(0, &format!("description {d:?}"));
        }
        let files: Vec<String> = self
            .files_read
            .iter()
            .map(|p| format!("{:?}", p.display().to_string()))
            .collect();
        o.line(0, &format!("files_read [{}]", files.join(", ")));

        let d = &self.datasheet;
        o.line(0, "datasheet");
        o.q(1, "range", &d.range, "rad/s");
        o.q(1, "scale_factor", &d.scale_factor, "V/(rad/s)");
        o.oq(1, "bandwidth", &d.bandwidth, "Hz");
        o.oq(1, "arw", &d.arw, "rad/√s");
        o.oq(1, "bias_drift", &d.bias_drift, "rad/s");
        o.oq(1, "sf_stability", &d.sf_stability, "");
        match &d.operating_temperature {
            Some(r) => o.interval(1, "operating_temperature", r, "K"),
            None => o.line(1, "operating_temperature = none"),
        }

        let m = &self.model;
        o.line(0, "model");
        o.line(1, "noise");
        let n = &m.noise;
        o.oq(2, "quantization", &n.quantization, "rad");
        o.oq(2, "arw", &n.arw, "rad/√s");
        match &n.bias_instability {
            Some(b) => {
                o.q(2, "bias_instability", &b.value, "rad/s");
                o.interval(3, "window", &b.window, "s");
                o.q(3, "sections_per_decade", &b.sections_per_decade, "");
            }
            None => o.line(2, "bias_instability = none"),
        }
        o.oq(2, "rrw", &n.rrw, "rad/s/√s");
        o.oq(2, "rate_ramp", &n.rate_ramp, "rad/s²");
        for (i, g) in n.gauss_markov.iter().enumerate() {
            o.line(2, &format!("gauss_markov[{i}]"));
            o.q(3, "sigma", &g.sigma, "rad/s");
            o.q(3, "correlation_time", &g.correlation_time, "s");
        }
        o.line(1, "turn_on");
        o.oq(2, "bias", &m.turn_on.bias, "rad/s");
        o.oq(2, "scale_factor", &m.turn_on.scale_factor, "");
        match &m.thermal {
            Some(t) => {
                o.line(1, "thermal");
                o.q(2, "warmup_time_constant", &t.warmup_time_constant, "s");
                o.q(2, "reference", &t.reference, "K");
                o.interval(2, "calibrated_range", &t.calibrated_range, "K");
                o.poly(
                    2,
                    "bias_t",
                    &t.bias_t,
                    &["rad/s", "rad/s/K", "rad/s/K²", "rad/s/K³"],
                );
                o.poly(2, "bias_tdot", &t.bias_tdot, &["rad/s", "rad/s/(K/s)"]);
                o.poly(2, "sf_t", &t.sf_t, &["", "1/K", "1/K²", "1/K³"]);
                o.poly(2, "sf_tdot", &t.sf_tdot, &["", "1/(K/s)"]);
            }
            None => o.line(1, "thermal = none"),
        }
        o.line(1, "output");
        o.line(2, &format!("saturation = {}", m.output.saturation));
        o.oq(2, "adc_resolution", &m.output.adc_resolution, "V");
        o.oq(2, "filter", &m.output.filter, "Hz");

        for s in &self.scenes {
            o.line(0, &format!("scene {:?}", s.name));
            o.q(1, "sample_rate", &s.sample_rate, "Hz");
            o.q(1, "duration", &s.duration, "s");
            o.line(1, &format!("samples = {}", s.samples()));
            o.line(1, &format!("seed = {}", s.seed));
            // Printed only when written, so specs without budgets print as before.
            if let Some(b) = &s.budget {
                o.line(1, "budget");
                o.oq(2, "adev", &b.adev, "");
                o.oq(2, "bias", &b.bias, "rad/s");
            }
            match &s.rate {
                RateProfile::Static => o.line(1, "rate static"),
                RateProfile::Constant(q) => {
                    o.line(1, "rate constant");
                    o.q(2, "value", q, "rad/s");
                }
                RateProfile::Steps { dwell, rates } => {
                    o.line(1, "rate steps");
                    o.q(2, "dwell", dwell, "s");
                    for (i, r) in rates.iter().enumerate() {
                        o.q(2, &format!("rates[{i}]"), r, "rad/s");
                    }
                }
                RateProfile::Sinusoid { offset, components } => {
                    o.line(1, "rate sinusoid");
                    o.q(2, "offset", offset, "rad/s");
                    for (i, c) in components.iter().enumerate() {
                        o.line(2, &format!("components[{i}]"));
                        o.q(3, "amplitude", &c.amplitude, "rad/s");
                        o.q(3, "frequency", &c.frequency, "Hz");
                        o.q(3, "phase", &c.phase, "rad");
                    }
                }
                RateProfile::Table(t) => {
                    o.line(1, "rate csv");
                    o.table(2, t, "rad/s");
                }
            }
            match &s.ambient {
                AmbientProfile::Constant(q) => {
                    o.line(1, "ambient constant");
                    o.q(2, "value", q, "K");
                }
                AmbientProfile::Ramp {
                    from,
                    to,
                    start,
                    over,
                } => {
                    o.line(1, "ambient ramp");
                    o.q(2, "from", from, "K");
                    o.q(2, "to", to, "K");
                    o.q(2, "start", start, "s");
                    o.q(2, "over", over, "s");
                }
                AmbientProfile::SoakCycle {
                    low,
                    high,
                    soak,
                    ramps,
                } => {
                    o.line(1, "ambient soak_cycle");
                    o.q(2, "low", low, "K");
                    o.q(2, "high", high, "K");
                    o.q(2, "soak", soak, "s");
                    for (i, r) in ramps.iter().enumerate() {
                        o.q(2, &format!("ramps[{i}]"), r, "K/s");
                    }
                }
                AmbientProfile::Table(t) => {
                    o.line(1, "ambient csv");
                    o.table(2, t, "K");
                }
            }
        }
        f.write_str(&o.s)
    }
}
