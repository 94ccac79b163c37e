//! Shared helpers of the runtime's simulator tests: a private overlapping AVAR, the SP 1065
//! Table 5 EDFs, and small model builders. (The real Allan analysis lives in `analysis`;
//! this one is deliberately independent of it.)
#![allow(dead_code)]

use sagnac_runtime::model::{BiGenerator, GyroModel, Noise, OutputChain, Thermal, TurnOn};

pub const DEG: f64 = std::f64::consts::PI / 180.0;

/// z for a two-sided 99.9 % interval.
pub const Z999: f64 = 3.2905;

/// Fully overlapping AVAR of rate samples `y` (period `dt`) at cluster size `m`, from the
/// mean-removed angle θ (θ_0 = 0, N+1 points).
pub fn oavar(y: &[f64], dt: f64, m: usize) -> f64 {
    let theta = angle(y, dt);
    oavar_theta(&theta, dt, m)
}

pub fn angle(y: &[f64], dt: f64) -> Vec<f64> {
    let mean = y.iter().sum::<f64>() / y.len() as f64;
    let mut theta = Vec::with_capacity(y.len() + 1);
    let mut acc = 0.0;
    theta.push(0.0);
    for &v in y {
        acc += (v - mean) * dt;
        theta.push(acc);
    }
    theta
}

pub fn oavar_theta(theta: &[f64], dt: f64, m: usize) -> f64 {
    let nx = theta.len();
    assert!(nx > 2 * m, "m = {m} too large for {nx} points");
    let tau = m as f64 * dt;
    let terms = nx - 2 * m;
    let mut acc = 0.0;
    for k in 0..terms {
        let d = theta[k + 2 * m] - 2.0 * theta[k + m] + theta[k];
        acc += d * d;
    }
    acc / (2.0 * tau * tau * terms as f64)
}

/// Noise types of SP 1065 Table 5 (overlapping ADEV EDF).
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    WhitePm,
    WhiteFm,
    FlickerFm,
    RandomWalkFm,
}

/// EDF of the overlapping AVAR for `nx` phase points at cluster size m (SP 1065 Table 5).
/// Flicker FM at m = 1 has two published forms; the smaller (more conservative) is used.
pub fn edf(kind: Kind, nx: usize, m: usize) -> f64 {
    let n = nx as f64;
    let m = m as f64;
    match kind {
        Kind::WhitePm => (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m)),
        Kind::WhiteFm => {
            (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n) * 4.0 * m * m / (4.0 * m * m + 5.0)
        }
        Kind::FlickerFm => {
            let general = 5.0 * n * n / (4.0 * m * (n + 3.0 * m));
            if m < 2.0 {
                general.min(2.0 * (n - 2.0) * (n - 2.0) / (2.3 * n - 4.9))
            } else {
                general
            }
        }
        Kind::RandomWalkFm => {
            (n - 2.0) / (m * (n - 3.0) * (n - 3.0))
                * ((n - 1.0) * (n - 1.0) - 3.0 * m * (n - 1.0) + 4.0 * m * m)
        }
    }
}

/// Relative 99.9 % tolerance of the mean of `seeds` independent AVAR estimates with EDF ν
/// each: one estimate has relative std √(2/ν) (ν s²/σ² ~ χ²_ν), the mean √(2/(ν·seeds)),
/// bounded at z = 3.29.
pub fn mean_tolerance(nu: f64, seeds: usize) -> f64 {
    Z999 * (2.0 / (nu * seeds as f64)).sqrt()
}

pub fn mean(x: &[f64]) -> f64 {
    x.iter().sum::<f64>() / x.len() as f64
}

pub fn sample_std(x: &[f64]) -> f64 {
    let m = mean(x);
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (x.len() as f64 - 1.0)).sqrt()
}

/// Two-sided 99.9 % Student-t quantile for 19 degrees of freedom (20 seeds).
pub const T999_19: f64 = 3.883;

/// Octave cluster sizes 1, 2, 4, … up to `max`.
pub fn octaves(max: usize) -> Vec<usize> {
    std::iter::successors(Some(1usize), |m| Some(m * 2))
        .take_while(|&m| m <= max)
        .collect()
}

/// A model with no noise, no turn-on, no thermal model, no output chain: the tests switch on
/// what they need. S0 = 7 mV/(deg/s), range 150 deg/s.
pub fn bare_model() -> GyroModel {
    GyroModel {
        name: "test".into(),
        range_rad_s: 150.0 * DEG,
        scale_factor_v_per_rad_s: 7e-3 / DEG,
        noise: Noise {
            quantization_rad: 0.0,
            arw_rad_per_sqrt_s: 0.0,
            bias_instability_rad_s: 0.0,
            bias_instability_generator: BiGenerator {
                tau_lo_s: 0.1,
                tau_hi_s: 1e4,
                sections_per_decade: 2.0,
            },
            rrw_rad_per_s_sqrt_s: 0.0,
            rate_ramp_rad_s2: 0.0,
            gauss_markov: vec![],
        },
        turn_on: TurnOn {
            bias_rad_s: 0.0,
            scale_factor: 0.0,
        },
        thermal: None,
        output: OutputChain {
            saturate: false,
            filter_hz: None,
            adc_lsb_v: None,
            digital: None,
        },
    }
}

/// The VG910Q of the issue (illustrative values), in SI.
pub fn vg910q() -> GyroModel {
    let mut m = bare_model();
    m.name = "VG910Q".into();
    m.noise.quantization_rad = 0.14 / 3600.0 * DEG;
    m.noise.arw_rad_per_sqrt_s = 0.04 / 60.0 * DEG;
    m.noise.bias_instability_rad_s = DEG / 3600.0;
    m.noise.rrw_rad_per_s_sqrt_s = 1.25 / 216_000.0 * DEG;
    m.turn_on = TurnOn {
        bias_rad_s: 10.0 / 3600.0 * DEG,
        scale_factor: 1e-3,
    };
    let dph = DEG / 3600.0;
    let per_k_min = 60.0; // 1 K/min = 1/60 K/s, so a coefficient per (K/min) is ×60 per (K/s)
    m.thermal = Some(Thermal {
        tau_warmup_s: 600.0,
        t_ref_k: 298.15,
        bias_t: [0.5 * dph, 0.08 * dph, -2e-3 * dph, 5e-5 * dph],
        bias_tdot: [0.0, 1.5 * dph * per_k_min],
        sf_t: [0.0, 50e-6, 0.2e-6, -0.01e-6],
        sf_tdot: [0.0, 20e-6 * per_k_min],
        calibrated_k: (233.15, 333.15),
    });
    m.output.saturate = true;
    m
}

/// Run `model` at rest for `n` samples at ambient `temp_k`, returning u in V.
pub fn run_static(model: &GyroModel, seed: u64, dt: f64, n: usize, temp_k: f64) -> Vec<f64> {
    let mut sim = sagnac_runtime::simulator::Simulator::new(model, seed, dt).unwrap();
    (0..n).map(|_| sim.step(0.0, temp_k).u_v).collect()
}
