//! The model and scene types (plain data, SI units).

use std::string::String;
use std::vec::Vec;

/// A whole gyro: the paper's model (eq. 1, 7, 8 and the noise structure) in SI.
#[derive(Debug, Clone, PartialEq)]
pub struct GyroModel {
    /// Gyro name as written in the spec (e.g. `VG910Q`).
    pub name: String,
    /// Measured-rate range (symmetric, ±), rad/s. Saturation happens at `S0 · range`.
    pub range_rad_s: f64,
    /// Nominal scale factor S0, V per rad/s.
    pub scale_factor_v_per_rad_s: f64,
    /// The noise terms.
    pub noise: Noise,
    /// The turn-on (run-to-run) repeatability draws.
    pub turn_on: TurnOn,
    /// `None`: no thermal model (S = S0·(1+turn-on), b = turn-on bias).
    pub thermal: Option<Thermal>,
    /// The analog output chain.
    pub output: OutputChain,
}

/// Noise terms in IEEE 952 conventions (two-sided rate PSD).
#[derive(Debug, Clone, PartialEq)]
pub struct Noise {
    /// Angle quantization Q, rad. AVAR = 3Q²/τ².
    pub quantization_rad: f64,
    /// Angle random walk N, rad/√s. AVAR = N²/τ.
    pub arw_rad_per_sqrt_s: f64,
    /// Bias instability B, rad/s. AVAR floor = (2 ln2/π)·B².
    pub bias_instability_rad_s: f64,
    /// Bias-instability generator settings (sum of first-order GM sections).
    pub bias_instability_generator: BiGenerator,
    /// Rate random walk K, rad/s/√s. AVAR = K²τ/3.
    pub rrw_rad_per_s_sqrt_s: f64,
    /// Rate ramp R, rad/s². AVAR = R²τ²/2.
    pub rate_ramp_rad_s2: f64,
    /// Additional first-order Gauss–Markov terms, in spec order.
    pub gauss_markov: Vec<GaussMarkov>,
}

/// Where the bias-instability floor must be flat, and how densely GM sections are placed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BiGenerator {
    /// Lower end of the τ window over which the floor is flat, s.
    pub tau_lo_s: f64,
    /// Upper end of the τ window, s.
    pub tau_hi_s: f64,
    /// GM sections per decade of correlation time (default 2).
    pub sections_per_decade: f64,
}

/// First-order Gauss–Markov rate noise: stationary σ and correlation time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GaussMarkov {
    /// Stationary standard deviation, rad/s.
    pub sigma_rad_s: f64,
    /// Correlation time Tc, s.
    pub tau_s: f64,
    /// Update period in samples (≥ 1). 1: every sample (the exact AR(1) sequence). k > 1:
    /// the exact k-step transition at samples 0, k, 2k, … and the value held in between
    /// (the planner's multi-rate rule for sections whose Tc spans many samples; one normal
    /// draw per k samples). The spec language has no such field: only plans set it.
    pub update_every: u32,
}

/// Run-to-run (turn-on) draws, 1σ. Drawn once per run. Default: none.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct TurnOn {
    /// Turn-on bias 1σ, rad/s.
    pub bias_rad_s: f64,
    /// Turn-on scale-factor error 1σ, relative (0.001 = 0.1 %).
    pub scale_factor: f64,
}

/// Thermal model (paper eq. 7–8) with the warm-up lag from ambient to gyro temperature.
///
/// `dT = T − t_ref_k` in K, `Tdot` in K/s. Coefficient `i` multiplies `dT^i` (or `Tdot^i`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thermal {
    /// Warm-up (first-order lag) time constant from ambient to gyro temperature, s.
    pub tau_warmup_s: f64,
    /// Reference temperature T_ref, K.
    pub t_ref_k: f64,
    /// b_T(dT), rad/s; coefficients in rad/s/K^i.
    pub bias_t: [f64; 4],
    /// b_Ṫ(Tdot), rad/s; coefficients in rad/s/(K/s)^i.
    pub bias_tdot: [f64; 2],
    /// ΔS_T(dT), relative; coefficients in 1/K^i.
    pub sf_t: [f64; 4],
    /// ΔS_Ṫ(Tdot), relative; coefficients in 1/(K/s)^i.
    pub sf_tdot: [f64; 2],
    /// Calibrated temperature range (min, max), K. Compensation outside it is flagged.
    pub calibrated_k: (f64, f64),
}

/// The output chain after u = S·ω + S0·(b + n), analog or digital. Default: ideal (no
/// saturation, filter, ADC or digital register).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct OutputChain {
    /// Clamp |u| to S0·range and flag the sample.
    pub saturate: bool,
    /// Optional first-order bandwidth filter, corner in Hz.
    pub filter_hz: Option<f64>,
    /// Optional ADC resolution (LSB), V (analog chain only).
    pub adc_lsb_v: Option<f64>,
    /// `Some`: a digital output register instead of a voltage. Then S0 is in counts per
    /// rad/s (rate output, `1/LSB`) or counts per rad (Δθ output, `1/LSB`), and `u` in
    /// counts or counts per second.
    pub digital: Option<Digital>,
}

/// A digital gyro's output: the register it writes, sampled at an internal rate and decimated
/// to the output rate through an FIR filter ([`crate::kernel::digital`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Digital {
    /// What each register sample holds.
    pub quantity: DigitalQuantity,
    /// Two's-complement register width; `None`: the counts are not clamped.
    pub register_bits: Option<u32>,
    /// Internal sampling rate, Hz; `None`: the output rate (nothing to decimate).
    pub internal_rate_hz: Option<f64>,
    /// The decimation filter at the internal rate; `None`: the last internal sample is taken.
    pub decimation: Option<Decimation>,
}

/// What a digital output sample holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DigitalQuantity {
    /// The rate, in whole counts of the rate LSB.
    Rate,
    /// The angle increment over the sample, in whole counts of the angle LSB, remainder carried.
    DeltaTheta,
}

/// A decimation filter at the internal rate, unit DC gain.
#[derive(Debug, Clone, PartialEq)]
pub enum Decimation {
    /// Mean of the last `length` internal samples.
    MovingAverage {
        /// Samples averaged.
        length: u32,
    },
    /// A cascaded integrator-comb filter: `order` moving averages of `length` in series
    /// (differential delay 1): `H(z) = ((1 − z^−L) / (L (1 − z^−1)))^order`.
    Cic {
        /// Number of integrator-comb stages.
        order: u32,
        /// Length of each stage, internal samples.
        length: u32,
    },
    /// An FIR given by its taps, newest input first (`taps[0]` multiplies the newest sample).
    Fir {
        /// The taps; they sum to 1.
        taps: Vec<f64>,
    },
}

/// A simulation scene: what the gyro sees, for how long, how it is sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct Scene {
    /// Scene name as written in the spec.
    pub name: String,
    /// Sample rate, Hz.
    pub sample_rate_hz: f64,
    /// Duration, s.
    pub duration_s: f64,
    /// The true rate the gyro sees.
    pub rate: RateProfile,
    /// The ambient temperature.
    pub ambient: AmbientProfile,
    /// Seed of the run (the random streams derive from it).
    pub seed: u64,
}

/// The true angular rate ω(t), rad/s.
#[derive(Debug, Clone, PartialEq)]
pub enum RateProfile {
    /// At rest: ω = 0.
    Static,
    /// A constant rate, rad/s.
    Constant(f64),
    /// Piecewise constant: `rates_rad_s[i]` from `start_s[i]` until the next start
    /// (the first start is 0; the last value holds to the end).
    Steps {
        /// Start time of each step, s.
        start_s: Vec<f64>,
        /// Rate of each step, rad/s.
        rates_rad_s: Vec<f64>,
    },
    /// `offset + Σ amplitude_i · sin(2π f_i t + phase_i)`.
    Sinusoid {
        /// Constant offset, rad/s.
        offset_rad_s: f64,
        /// The sine components.
        components: Vec<SineComponent>,
    },
    /// Linear interpolation in a table (held at the ends); from a CSV file.
    Table {
        /// Table times, s.
        t_s: Vec<f64>,
        /// Table rates, rad/s.
        rate_rad_s: Vec<f64>,
    },
}

/// One sine component of [`RateProfile::Sinusoid`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SineComponent {
    /// Amplitude, rad/s.
    pub amplitude_rad_s: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Phase at t = 0, rad.
    pub phase_rad: f64,
}

/// Ambient temperature T_e(t): every profile (constant, ramp, soak cycle, CSV) is
/// lowered to a piecewise-linear curve, held at its ends. The thermal lag's ramp-invariant
/// recursion is exact for it.
#[derive(Debug, Clone, PartialEq)]
pub struct AmbientProfile {
    /// Breakpoint times, strictly increasing, s (at least one).
    pub t_s: Vec<f64>,
    /// Temperature at each breakpoint, K.
    pub temp_k: Vec<f64>,
}
