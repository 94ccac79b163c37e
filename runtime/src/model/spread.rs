//! Unit-to-unit spread: the 1σ by which one manufactured unit's coefficients differ from the
//! spec's nominal values. A *unit* is one draw of every spread (its own model); a *run* is one
//! power-on of a unit (the turn-on draws and the noise seed). Drawing lives in
//! `crate::sim::fleet` (it needs rand); this is the plain data the compiler lowers to.

/// 1σ spread of each coefficient, in the coefficient's own SI unit; 0 means "the same in
/// every unit". Noise intensities drawn below zero are clamped to zero.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Spread {
    /// Quantization Q, rad.
    pub quantization_rad: f64,
    /// Angle random walk N, rad/√s.
    pub arw_rad_per_sqrt_s: f64,
    /// Bias instability B, rad/s.
    pub bias_instability_rad_s: f64,
    /// Rate random walk K, rad/s/√s.
    pub rrw_rad_per_s_sqrt_s: f64,
    /// Rate ramp R, rad/s².
    pub rate_ramp_rad_s2: f64,
    /// b_T coefficients, rad/s/K^i.
    pub bias_t: [f64; 4],
    /// b_Ṫ coefficients, rad/s/(K/s)^i.
    pub bias_tdot: [f64; 2],
    /// ΔS_T coefficients, 1/K^i.
    pub sf_t: [f64; 4],
    /// ΔS_Ṫ coefficients, 1/(K/s)^i.
    pub sf_tdot: [f64; 2],
}

impl Spread {
    /// Every unit is the nominal model.
    pub fn is_none(&self) -> bool {
        *self == Spread::default()
    }

    /// The thermal coefficients spread (a unit then needs a thermal model).
    pub fn has_thermal(&self) -> bool {
        self.bias_t
            .iter()
            .chain(&self.bias_tdot)
            .chain(&self.sf_t)
            .chain(&self.sf_tdot)
            .any(|&s| s != 0.0)
    }
}
