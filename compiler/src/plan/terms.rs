//! Stage 1: the scene's full model (bias instability as explicit sections) and its units,
//! each with its statistics over the scene.

use sagnac_runtime::lag::Lag;
use sagnac_runtime::model::{GaussMarkov, GyroModel, RateProfile, Scene, Thermal};
use sagnac_runtime::model::{bi_correlation_times, bi_section_sigma};
use sagnac_runtime::poly::{horner, trimmed};
use sagnac_runtime::profile::Ambient;

use super::theory::Stat;
use super::types::*;

/// 8 cluster sizes per decade, `1 ..= m_max`, deduplicated, always ending at `m_max`.
pub(super) fn tau_grid(m_max: u64) -> Vec<u64> {
    let mut out = Vec::new();
    let mut i = 0i32;
    loop {
        let m = 10f64.powf(i as f64 / 8.0).round() as u64;
        if m >= m_max {
            break;
        }
        if out.last() != Some(&m) {
            out.push(m);
        }
        i += 1;
    }
    out.push(m_max);
    out
}

/// The spec's model with bias instability as explicit GM sections over the union window.
pub(super) fn full_model(
    model: &GyroModel,
    dt: f64,
    duration: f64,
) -> Result<(GyroModel, Option<BiPlacement>), String> {
    let mut full = model.clone();
    let b = model.noise.bias_instability_rad_s;
    if !(b > 0.0) {
        return Ok((full, None));
    }
    let g = model.noise.bias_instability_generator;
    let window = (g.tau_lo_s.min(dt), g.tau_hi_s.max(duration));
    let tcs = bi_correlation_times(window.0, window.1, g.sections_per_decade)
        .map_err(|e| e.to_string())?;
    let sigma = bi_section_sigma(b, g.sections_per_decade);
    let first = full.noise.gauss_markov.len();
    full.noise
        .gauss_markov
        .extend(tcs.iter().map(|&tc| GaussMarkov {
            sigma_rad_s: sigma,
            tau_s: tc,
            update_every: 1,
        }));
    full.noise.bias_instability_rad_s = 0.0;
    Ok((
        full,
        Some(BiPlacement {
            b_rad_s: b,
            spec_window_s: (g.tau_lo_s, g.tau_hi_s),
            scene_window_s: (dt, duration),
            window_s: window,
            per_decade: g.sections_per_decade,
            slots: first..first + tcs.len(),
        }),
    ))
}

pub(super) fn noise_terms(
    full: &GyroModel,
    bi: Option<&BiPlacement>,
    dt: f64,
    char_m: &[u64],
    n: u64,
) -> Vec<Term> {
    let nz = &full.noise;
    let mut out = Vec::new();
    let mut push = |name: String, slot: Slot, stat: Stat| {
        out.push(Term {
            name,
            slot,
            stat: Some(stat),
            fate: Fate::Kept,
            every: 1,
            why: String::new(),
            adev: char_m.iter().map(|&m| stat.avar(m, dt).sqrt()).collect(),
            bias: stat.mean_var(n, dt).sqrt(),
        })
    };
    if nz.quantization_rad > 0.0 {
        push(
            "quantization Q".into(),
            Slot::Quantization,
            Stat::Quantization(nz.quantization_rad),
        );
    }
    if nz.arw_rad_per_sqrt_s > 0.0 {
        let s2 = nz.arw_rad_per_sqrt_s.powi(2) / dt;
        push("angle random walk N".into(), Slot::Arw, Stat::White(s2));
    }
    if nz.rrw_rad_per_s_sqrt_s > 0.0 {
        push(
            "rate random walk K".into(),
            Slot::Rrw,
            Stat::Rrw(nz.rrw_rad_per_s_sqrt_s),
        );
    }
    if nz.rate_ramp_rad_s2 != 0.0 {
        push(
            "rate ramp R".into(),
            Slot::Ramp,
            Stat::Ramp(nz.rate_ramp_rad_s2),
        );
    }
    for (i, g) in nz.gauss_markov.iter().enumerate() {
        if !(g.sigma_rad_s > 0.0) {
            continue;
        }
        let name = match bi {
            Some(p) if p.slots.contains(&i) => {
                format!(
                    "BI section {} (Tc {})",
                    i - p.slots.start,
                    super::report::secs(g.tau_s)
                )
            }
            _ => format!("Gauss-Markov [{i}] (Tc {})", super::report::secs(g.tau_s)),
        };
        push(
            name,
            Slot::Gm(i),
            Stat::Gm {
                sigma: g.sigma_rad_s,
                tc: g.tau_s,
            },
        );
    }
    out
}

/// The gyro temperature over the scene (coarse lag run) and the rate's bound.
pub(super) struct ThermalScene {
    /// Ambient constant over the whole scene: T ≡ T_e, Ṫ ≡ 0 exactly.
    pub(super) constant_k: Option<f64>,
    /// (dT, Ṫ) at each coarse step.
    pub(super) traj: Vec<(f64, f64)>,
    pub(super) omega_max: f64,
    /// The model's thermal polynomials (trimmed), by slot.
    pub(super) polys: Vec<(Slot, Vec<f64>)>,
}

impl ThermalScene {
    pub(super) fn new(th: &Thermal, scene: &Scene, dt: f64, n: u64) -> Result<Self, String> {
        let amb = &scene.ambient;
        if amb.t_s.is_empty() || amb.t_s.len() != amb.temp_k.len() {
            return Err("ambient profile needs matching, non-empty lists".into());
        }
        let constant_k = amb
            .temp_k
            .iter()
            .all(|&t| t == amb.temp_k[0])
            .then_some(amb.temp_k[0]);
        let steps = n.min(THERMAL_STEPS);
        let h = n as f64 * dt / steps as f64;
        let mut lag = Lag::new(th.tau_warmup_s, h).map_err(|e| e.to_string())?;
        let mut ambient = Ambient::new(amb);
        let traj = (0..steps)
            .map(|k| {
                let (t, tdot) = lag.step(ambient.at(k as f64 * h));
                (t - th.t_ref_k, tdot)
            })
            .collect();
        Ok(ThermalScene {
            constant_k,
            traj,
            omega_max: omega_max(&scene.rate),
            polys: [
                (Slot::BiasT, &th.bias_t[..]),
                (Slot::BiasTdot, &th.bias_tdot[..]),
                (Slot::SfT, &th.sf_t[..]),
                (Slot::SfTdot, &th.sf_tdot[..]),
            ]
            .into_iter()
            .map(|(s, c)| (s, trimmed(c).to_vec()))
            .collect(),
        })
    }

    /// (max |c|, scene mean of c) for a contribution c(dT, Ṫ).
    pub(super) fn effect(&self, c: impl Fn(f64, f64) -> f64) -> (f64, f64) {
        let (mut max, mut sum) = (0.0f64, 0.0);
        for &(d, r) in &self.traj {
            let v = c(d, r);
            max = max.max(v.abs());
            sum += v;
        }
        (max, sum / self.traj.len() as f64)
    }
}

pub(super) fn omega_max(r: &RateProfile) -> f64 {
    let amax = |v: &[f64]| v.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    match r {
        RateProfile::Static => 0.0,
        RateProfile::Constant(w) => w.abs(),
        RateProfile::Steps { rates_rad_s, .. } => amax(rates_rad_s),
        RateProfile::Sinusoid {
            offset_rad_s,
            components,
        } => {
            offset_rad_s.abs()
                + components
                    .iter()
                    .map(|c| c.amplitude_rad_s.abs())
                    .sum::<f64>()
        }
        RateProfile::Table { rate_rad_s, .. } => amax(rate_rad_s),
    }
}

pub(super) fn thermal_terms(th: &Thermal, ts: &ThermalScene) -> Vec<Term> {
    let w = ts.omega_max;
    let polys: [(&str, Slot, &[f64], bool); 4] = [
        ("thermal bias b_T(dT)", Slot::BiasT, &th.bias_t, true),
        (
            "thermal bias b_Tdot(Tdot)",
            Slot::BiasTdot,
            &th.bias_tdot,
            true,
        ),
        ("thermal SF dS_T(dT)", Slot::SfT, &th.sf_t, false),
        ("thermal SF dS_Tdot(Tdot)", Slot::SfTdot, &th.sf_tdot, false),
    ];
    let mut out = Vec::new();
    for (name, slot, c, is_bias) in polys {
        let c = trimmed(c);
        if c.is_empty() {
            continue;
        }
        let on_t = matches!(slot, Slot::BiasT | Slot::SfT);
        let scale = if is_bias { 1.0 } else { w };
        let (max, _) = ts.effect(|d, r| scale * horner(c, if on_t { d } else { r }));
        out.push(Term {
            name: name.into(),
            slot,
            stat: None,
            fate: Fate::Kept,
            every: 1,
            why: String::new(),
            adev: Vec::new(),
            bias: max,
        });
    }
    out
}
