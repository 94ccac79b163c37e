//! The checked IR: every number finite and in SI (rad, s, K, V, Hz, relative), each with the
//! span and text it came from. Order is deterministic (file order for scenes and GM terms).
//!
//! [`Ir`]'s `Display` is a stable, line-oriented form for snapshots: one value per line, the SI
//! value with full (shortest round-trip) precision, then `# <source text>`.

mod display;
pub mod imu;
pub(crate) mod lower;

use std::ops::Range;
use std::path::PathBuf;

/// A checked number in SI, with where it came from.
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    /// The value in SI.
    pub si: f64,
    /// Byte range in the spec; empty for defaults.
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
    /// Lower bound, SI.
    pub lo: f64,
    /// Upper bound, SI.
    pub hi: f64,
    /// Byte range in the spec; empty for defaults.
    pub span: Range<usize>,
    /// The source text, as written; empty for defaults.
    pub text: String,
}

/// A polynomial in one variable (`dT` in K or `Tdot` in K/s), coefficients in SI, ascending
/// powers; always as long as the model's maximum degree + 1 (missing powers are 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Poly {
    /// Coefficients, SI, ascending powers.
    pub coeffs: Vec<f64>,
    /// Byte range in the spec; empty for defaults.
    pub span: Range<usize>,
    /// The source text, as written; empty for defaults.
    pub text: String,
}

impl Poly {
    /// The zero polynomial with `len` coefficients (an absent term).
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

/// A checked spec: every section resolved, every number in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Ir {
    /// The spec file as named by the caller.
    pub file: String,
    /// Every file read (the spec first, then CSVs in the order they were read), as paths the
    /// caller can open (the spec path as given, CSVs joined to the spec's directory).
    pub files_read: Vec<PathBuf>,
    /// Value of the `sagnac:` format-version key.
    pub format_version: u32,
    /// The gyro's name (`gyro:`).
    pub gyro: String,
    /// The spec's `description`, if any.
    pub description: Option<String>,
    /// The maker's figures.
    pub datasheet: Datasheet,
    /// The error model.
    pub model: Model,
    /// The built-in scenes, in file order.
    pub scenes: Vec<Scene>,
    /// The `imu:` section (three gyros, optionally three accelerometers); `None`: one gyro.
    pub imu: Option<imu::Imu>,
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
    /// In-run bias instability in the datasheet's convention, with the B it implies.
    pub bias_instability: Option<DatasheetBiasInstability>,
    /// Turn-on to turn-on bias repeatability, 1σ, rad/s.
    pub bias_repeatability: Option<Quantity>,
    /// Scale-factor nonlinearity, relative (of full scale).
    pub sf_nonlinearity: Option<Quantity>,
    /// Output data rate of a digital gyro, Hz.
    pub output_data_rate: Option<Quantity>,
    /// Bias sensitivity to acceleration, rad/s per m/s².
    pub g_sensitivity: Option<Quantity>,
    /// How values were qualified (`±`, `typ`, `max`, `min`, `1σ`), by datasheet key, in
    /// file order; keys written plainly are absent.
    pub notation: Vec<(String, Written)>,
}

/// How a datasheet value was written beside its number: metadata, shown by `check`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Written {
    /// Written with `±` (`±490 deg/s`).
    pub plus_minus: bool,
    /// The qualifier after the value, if any.
    pub qualifier: Option<Qualifier>,
}

/// A qualifier after a datasheet value.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Qualifier {
    /// `typ`, `typical`.
    Typical,
    /// `max`.
    Max,
    /// `min`.
    Min,
    /// `1σ`, `1sigma`.
    OneSigma,
}

impl Qualifier {
    /// The canonical spelling.
    pub const fn text(self) -> &'static str {
        match self {
            Qualifier::Typical => "typ",
            Qualifier::Max => "max",
            Qualifier::Min => "min",
            Qualifier::OneSigma => "1σ",
        }
    }
}

/// sqrt(2 ln 2 / π) = 0.66428…: the flat Allan deviation of flicker rate noise of coefficient
/// B is this times B (IEEE 952; math-reference §1.1, §1.3).
pub const ALLAN_FLOOR_PER_B: f64 = 0.664_282_470_267_960_1;

/// The datasheet's bias instability and how it is meant.
#[derive(Debug, Clone, PartialEq)]
pub struct DatasheetBiasInstability {
    /// Which figure the datasheet states.
    pub convention: BiasConvention,
    /// The figure as stated, rad/s.
    pub stated: Quantity,
    /// The IEEE 952 coefficient B it implies, rad/s (σmin / 0.6643 for an Allan minimum).
    pub b: f64,
}

/// What a datasheet's "bias instability" figure is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BiasConvention {
    /// `allan_minimum:` the minimum of the Allan deviation (ADI's "in-run bias stability").
    AllanMinimum,
    /// `floor:` the IEEE 952 coefficient B itself.
    Floor,
}

/// The error model: noise, turn-on, thermal and output terms.
#[derive(Debug, Clone, PartialEq)]
pub struct Model {
    /// Noise terms.
    pub noise: Noise,
    /// Turn-on (run-to-run) errors.
    pub turn_on: TurnOn,
    /// The thermal model, if the spec has one.
    pub thermal: Option<Thermal>,
    /// The output chain.
    pub output: Output,
    /// Unit-to-unit spread (`model.spread`), if the spec states one.
    pub spread: Option<Spread>,
}

/// Unit-to-unit 1σ of coefficients, each in its coefficient's SI unit (`None`: no spread).
#[derive(Debug, Clone, PartialEq)]
pub struct Spread {
    /// Q, rad.
    pub quantization: Option<Quantity>,
    /// N, rad/√s.
    pub arw: Option<Quantity>,
    /// B, rad/s.
    pub bias_instability: Option<Quantity>,
    /// K, rad/s/√s.
    pub rrw: Option<Quantity>,
    /// R, rad/s².
    pub rate_ramp: Option<Quantity>,
    /// b_T coefficients' 1σ, rad/s per K^i.
    pub bias_t: Option<Poly>,
    /// b_Ṫ coefficients' 1σ.
    pub bias_tdot: Option<Poly>,
    /// ΔS_T coefficients' 1σ.
    pub sf_t: Option<Poly>,
    /// ΔS_Ṫ coefficients' 1σ.
    pub sf_tdot: Option<Poly>,
}

/// Noise terms (IEEE 952); an absent term is `None` and lowers to 0.
#[derive(Debug, Clone, PartialEq)]
pub struct Noise {
    /// Q, rad.
    pub quantization: Option<Quantity>,
    /// N, rad/√s.
    pub arw: Option<Quantity>,
    /// Bias instability B with its window and section density.
    pub bias_instability: Option<BiasInstability>,
    /// K, rad/s/√s.
    pub rrw: Option<Quantity>,
    /// R, rad/s².
    pub rate_ramp: Option<Quantity>,
    /// Explicit Gauss–Markov terms, in file order.
    pub gauss_markov: Vec<GaussMarkov>,
}

/// Bias instability as the spec writes it.
#[derive(Debug, Clone, PartialEq)]
pub struct BiasInstability {
    /// B, rad/s.
    pub value: Quantity,
    /// τ window (s) over which the generated floor is flat; default 0.1 s .. 1e4 s.
    pub window: Interval,
    /// GM sections per decade; default 2.
    pub sections_per_decade: Quantity,
}

/// One first-order Gauss–Markov term.
#[derive(Debug, Clone, PartialEq)]
pub struct GaussMarkov {
    /// Stationary σ, rad/s.
    pub sigma: Quantity,
    /// Correlation time, s.
    pub correlation_time: Quantity,
}

/// Errors drawn once per run.
#[derive(Debug, Clone, PartialEq)]
pub struct TurnOn {
    /// Turn-on bias 1σ, rad/s (0 if absent).
    pub bias: Option<Quantity>,
    /// Turn-on scale-factor error 1σ, relative (0 if absent).
    pub scale_factor: Option<Quantity>,
}

/// The thermal model: warm-up lag and the bias and scale-factor polynomials.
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

/// The output chain: filter, saturation, ADC or digital register.
#[derive(Debug, Clone, PartialEq)]
pub struct Output {
    /// The output clamps at ±S0·range.
    pub saturation: bool,
    /// ADC LSB, V.
    pub adc_resolution: Option<Quantity>,
    /// Bandwidth-filter corner, Hz (`datasheet` resolved to the datasheet bandwidth).
    pub filter: Option<Quantity>,
    /// A digital register instead of a voltage (then S0 = 1/LSB).
    pub digital: Option<DigitalOutput>,
}

/// What a digital output register holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DigitalQuantity {
    /// The rate, in counts of a rate LSB.
    Rate,
    /// The angle increment per sample, in counts of an angle LSB (remainder carried).
    DeltaTheta,
}

/// `model.output.digital`: the register, its LSB and the decimation to the output rate.
#[derive(Debug, Clone, PartialEq)]
pub struct DigitalOutput {
    /// Rate or Δθ register.
    pub quantity: DigitalQuantity,
    /// One count: rad/s (rate) or rad (Δθ).
    pub lsb: Quantity,
    /// Two's-complement register width.
    pub register_bits: Option<u32>,
    /// Internal sampling rate, Hz.
    pub internal_rate: Option<Quantity>,
    /// The decimation filter, its span and source text.
    pub decimation: Option<(sagnac_runtime::model::Decimation, Range<usize>, String)>,
}

/// A built-in scene: a rate and an ambient-temperature profile over a duration.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// The scene's key in `scenes:`.
    pub name: String,
    /// Byte range of the scene in the spec.
    pub span: Range<usize>,
    /// Hz.
    pub sample_rate: Quantity,
    /// s.
    pub duration: Quantity,
    /// True rate over time.
    pub rate: RateProfile,
    /// Ambient temperature over time.
    pub ambient: AmbientProfile,
    /// Seed of the scene's run.
    pub seed: u64,
    /// Accuracy budget for planning the scene (`sagnac plan`); `None`: the planner's defaults.
    pub budget: Option<Budget>,
    /// An IMU spec's attitude, Earth rate and table axes; `None` for a single-gyro spec.
    pub motion: Option<imu::Motion>,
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
    /// Number of samples the scene produces: round(duration · rate), as the runtime counts.
    pub fn samples(&self) -> u64 {
        // Both are checked finite and positive; the product is checked ≥ 2 and < 2^63.
        (self.duration.si * self.sample_rate.si).round() as u64
    }
}

/// A scene's true rate over time.
#[derive(Debug, Clone, PartialEq)]
pub enum RateProfile {
    /// Zero rate.
    Static,
    /// rad/s.
    Constant(Quantity),
    /// Each rate held for `dwell` in turn, the list repeating over the duration.
    Steps {
        /// How long each rate is held, s.
        dwell: Quantity,
        /// The rates, rad/s.
        rates: Vec<Quantity>,
    },
    /// `offset + Σ amplitude · sin(2π·frequency·t + phase)`.
    Sinusoid {
        /// Constant offset, rad/s.
        offset: Quantity,
        /// The sine components.
        components: Vec<SineComponent>,
    },
    /// From a CSV file: t (s), rate (rad/s); linear interpolation, held at the ends.
    Table(Table),
}

/// One sine component of a rate profile.
#[derive(Debug, Clone, PartialEq)]
pub struct SineComponent {
    /// rad/s.
    pub amplitude: Quantity,
    /// Hz.
    pub frequency: Quantity,
    /// rad.
    pub phase: Quantity,
}

/// A profile table read from a CSV file.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// The CSV path as written in the spec.
    pub file: String,
    /// Byte range of the `file` value in the spec.
    pub span: Range<usize>,
    /// Sample times, s, increasing.
    pub t_s: Vec<f64>,
    /// SI values (rad/s or K).
    pub values: Vec<f64>,
}

/// A scene's ambient temperature over time.
#[derive(Debug, Clone, PartialEq)]
pub enum AmbientProfile {
    /// K.
    Constant(Quantity),
    /// Hold `from` until `start`, go linearly to `to` in `over`, then hold.
    Ramp {
        /// Start temperature, K.
        from: Quantity,
        /// End temperature, K.
        to: Quantity,
        /// When the ramp starts, s.
        start: Quantity,
        /// Ramp time, s (given, or |to − from| / rate).
        over: Quantity,
    },
    /// Soak at one extreme, ramp to the other with the next rate of `ramps`, soak, ... The
    /// first soak is at `low` if the first ramp is positive, else at `high`.
    SoakCycle {
        /// Lower soak temperature, K.
        low: Quantity,
        /// Upper soak temperature, K.
        high: Quantity,
        /// Soak time at each extreme, s.
        soak: Quantity,
        /// Signed ramp rates, K/s, alternating in sign.
        ramps: Vec<Quantity>,
    },
    /// From a CSV file: t (s), temperature (K).
    Table(Table),
}
