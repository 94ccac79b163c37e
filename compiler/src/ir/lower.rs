//! IR → the runtime's plain model (`sagnac_runtime::model`): drop spans, expand profiles.
//!
//! Rate steps are expanded over the scene's duration; every ambient profile becomes
//! piecewise-linear breakpoints (held at the ends), which the runtime's ramp-invariant thermal
//! lag integrates exactly.

use sagnac_runtime::model as rt;

use crate::ir::{AmbientProfile, Ir, Poly, Quantity, RateProfile, Scene};

fn q(x: &Option<crate::ir::Quantity>) -> f64 {
    x.as_ref().map_or(0.0, |q| q.si)
}

fn arr<const N: usize>(p: &Poly) -> [f64; N] {
    let mut out = [0.0; N];
    for (o, c) in out.iter_mut().zip(&p.coeffs) {
        *o = *c;
    }
    out
}

impl Ir {
    /// The unit-to-unit spread in SI (all zero without `model.spread`).
    pub fn spread(&self) -> rt::Spread {
        let Some(s) = &self.model.spread else {
            return rt::Spread::default();
        };
        let p4 = |p: &Option<Poly>| p.as_ref().map_or([0.0; 4], arr);
        let p2 = |p: &Option<Poly>| p.as_ref().map_or([0.0; 2], arr);
        rt::Spread {
            quantization_rad: q(&s.quantization),
            arw_rad_per_sqrt_s: q(&s.arw),
            bias_instability_rad_s: q(&s.bias_instability),
            rrw_rad_per_s_sqrt_s: q(&s.rrw),
            rate_ramp_rad_s2: q(&s.rate_ramp),
            bias_t: p4(&s.bias_t),
            bias_tdot: p2(&s.bias_tdot),
            sf_t: p4(&s.sf_t),
            sf_tdot: p2(&s.sf_tdot),
        }
    }

    /// The gyro model in SI, as the runtime's generic model and code generation consume it.
    pub fn model(&self) -> rt::GyroModel {
        let m = &self.model;
        let n = &m.noise;
        let (bi, generator) = match &n.bias_instability {
            Some(b) => (
                b.value.si,
                rt::BiGenerator {
                    tau_lo_s: b.window.lo,
                    tau_hi_s: b.window.hi,
                    sections_per_decade: b.sections_per_decade.si,
                },
            ),
            None => (
                0.0,
                rt::BiGenerator {
                    tau_lo_s: 0.1,
                    tau_hi_s: 1e4,
                    sections_per_decade: 2.0,
                },
            ),
        };
        rt::GyroModel {
            name: self.gyro.clone(),
            range_rad_s: self.datasheet.range.si,
            scale_factor_v_per_rad_s: self.datasheet.scale_factor.si,
            noise: rt::Noise {
                quantization_rad: q(&n.quantization),
                arw_rad_per_sqrt_s: q(&n.arw),
                bias_instability_rad_s: bi,
                bias_instability_generator: generator,
                rrw_rad_per_s_sqrt_s: q(&n.rrw),
                rate_ramp_rad_s2: q(&n.rate_ramp),
                gauss_markov: n
                    .gauss_markov
                    .iter()
                    .map(|g| rt::GaussMarkov {
                        sigma_rad_s: g.sigma.si,
                        tau_s: g.correlation_time.si,
                        update_every: 1,
                    })
                    .collect(),
            },
            turn_on: rt::TurnOn {
                bias_rad_s: q(&m.turn_on.bias),
                scale_factor: q(&m.turn_on.scale_factor),
            },
            thermal: m.thermal.as_ref().map(|t| rt::Thermal {
                tau_warmup_s: t.warmup_time_constant.si,
                t_ref_k: t.reference.si,
                bias_t: arr(&t.bias_t),
                bias_tdot: arr(&t.bias_tdot),
                sf_t: arr(&t.sf_t),
                sf_tdot: arr(&t.sf_tdot),
                calibrated_k: (t.calibrated_range.lo, t.calibrated_range.hi),
            }),
            output: rt::OutputChain {
                saturate: m.output.saturation,
                filter_hz: m.output.filter.as_ref().map(|f| f.si),
                adc_lsb_v: m.output.adc_resolution.as_ref().map(|a| a.si),
                digital: m.output.digital.as_ref().map(|d| rt::Digital {
                    quantity: match d.quantity {
                        super::DigitalQuantity::Rate => rt::DigitalQuantity::Rate,
                        super::DigitalQuantity::DeltaTheta => rt::DigitalQuantity::DeltaTheta,
                    },
                    register_bits: d.register_bits,
                    internal_rate_hz: d.internal_rate.as_ref().map(|q| q.si),
                    decimation: d.decimation.as_ref().map(|(f, _, _)| f.clone()),
                }),
            },
        }
    }

    /// The named scene, lowered; `None` if the spec has no such scene.
    pub fn scene(&self, name: &str) -> Option<rt::Scene> {
        self.scenes.iter().find(|s| s.name == name).map(lower_scene)
    }

    /// The named scene lowered for another duration (e.g. `sagnac sim --duration`): steps and
    /// soak cycles are expanded over `duration_s` instead of the spec's duration. `Err` if
    /// the duration is not finite and positive or the expansion would be too large.
    pub fn scene_with_duration(
        &self,
        name: &str,
        duration_s: f64,
    ) -> Option<Result<rt::Scene, String>> {
        let s = self.scenes.iter().find(|s| s.name == name)?;
        Some(scene_for(s, duration_s))
    }

    /// Scene names in file order.
    pub fn scene_names(&self) -> impl Iterator<Item = &str> {
        self.scenes.iter().map(|s| s.name.as_str())
    }
}

/// Lower `s` over `duration_s`, refusing expansions the checker would have refused.
fn scene_for(s: &Scene, duration_s: f64) -> Result<rt::Scene, String> {
    if !(duration_s.is_finite() && duration_s > 0.0) {
        return Err(format!(
            "duration {duration_s} s must be finite and positive"
        ));
    }
    let max = crate::check::MAX_BREAKPOINTS;
    let pieces = match &s.rate {
        RateProfile::Steps { dwell, .. } => (duration_s / dwell.si).ceil(),
        _ => 0.0,
    };
    let cycles = match &s.ambient {
        AmbientProfile::SoakCycle {
            low,
            high,
            soak,
            ramps,
        } => soak_pieces(high.si - low.si, soak.si, ramps, duration_s),
        _ => 0.0,
    };
    if pieces > max || cycles > max {
        return Err(format!(
            "scene `{}` over {duration_s} s expands to more than {max:e} steps or breakpoints",
            s.name
        ));
    }
    let mut out = lower_scene(s);
    out.duration_s = duration_s;
    out.rate = lower_rate(&s.rate, duration_s);
    out.ambient = lower_ambient(&s.ambient, duration_s);
    Ok(out)
}

/// Lower one scene. The checker bounds the expansion (steps, breakpoints) so this is cheap.
pub fn lower_scene(s: &Scene) -> rt::Scene {
    rt::Scene {
        name: s.name.clone(),
        sample_rate_hz: s.sample_rate.si,
        duration_s: s.duration.si,
        rate: lower_rate(&s.rate, s.duration.si),
        ambient: lower_ambient(&s.ambient, s.duration.si),
        seed: s.seed,
    }
}

fn lower_rate(r: &RateProfile, duration: f64) -> rt::RateProfile {
    match r {
        RateProfile::Static => rt::RateProfile::Static,
        RateProfile::Constant(q) => rt::RateProfile::Constant(q.si),
        RateProfile::Steps { dwell, rates } => {
            // Step i starts at i·dwell (computed, not accumulated) and the list repeats.
            let n = ((duration / dwell.si).ceil() as usize).max(1);
            let start_s = (0..n).map(|i| i as f64 * dwell.si).collect();
            let rates_rad_s = (0..n).map(|i| rates[i % rates.len()].si).collect();
            rt::RateProfile::Steps {
                start_s,
                rates_rad_s,
            }
        }
        RateProfile::Sinusoid { offset, components } => rt::RateProfile::Sinusoid {
            offset_rad_s: offset.si,
            components: components
                .iter()
                .map(|c| rt::SineComponent {
                    amplitude_rad_s: c.amplitude.si,
                    frequency_hz: c.frequency.si,
                    phase_rad: c.phase.si,
                })
                .collect(),
        },
        RateProfile::Table(t) => rt::RateProfile::Table {
            t_s: t.t_s.clone(),
            rate_rad_s: t.values.clone(),
        },
    }
}

fn lower_ambient(a: &AmbientProfile, duration: f64) -> rt::AmbientProfile {
    let (t_s, temp_k) = match a {
        AmbientProfile::Constant(q) => (vec![0.0], vec![q.si]),
        AmbientProfile::Ramp {
            from,
            to,
            start,
            over,
        } => {
            let mut t = vec![0.0];
            let mut v = vec![from.si];
            if start.si > 0.0 {
                t.push(start.si);
                v.push(from.si);
            }
            t.push(start.si + over.si);
            v.push(to.si);
            (t, v)
        }
        AmbientProfile::SoakCycle {
            low,
            high,
            soak,
            ramps,
        } => soak_breakpoints(low.si, high.si, soak.si, ramps, duration),
        AmbientProfile::Table(t) => (t.t_s.clone(), t.values.clone()),
    };
    rt::AmbientProfile { t_s, temp_k }
}

/// The breakpoints a soak cycle puts into `duration_s`: a soak and a ramp per entry of `ramps`
/// per cycle.
fn soak_pieces(span_k: f64, soak_s: f64, ramps: &[Quantity], duration_s: f64) -> f64 {
    let cycle: f64 = ramps.iter().map(|r| soak_s + span_k / r.si.abs()).sum();
    (duration_s / cycle).ceil() * ramps.len() as f64 * 2.0
}

/// Soak at the starting extreme, ramp at `ramps[i]` to the other, soak, ... until the curve
/// covers `duration` (the last breakpoint may lie beyond it).
fn soak_breakpoints(
    low: f64,
    high: f64,
    soak: f64,
    ramps: &[crate::ir::Quantity],
    duration: f64,
) -> (Vec<f64>, Vec<f64>) {
    let mut at = if ramps[0].si > 0.0 { low } else { high };
    let mut t = vec![0.0];
    let mut v = vec![at];
    let mut now = 0.0;
    let mut i = 0usize;
    while now < duration {
        now += soak;
        t.push(now);
        v.push(at);
        if now >= duration {
            break;
        }
        let r = ramps[i % ramps.len()].si;
        at = if r > 0.0 { high } else { low };
        now += (high - low) / r.abs();
        t.push(now);
        v.push(at);
        i += 1;
    }
    (t, v)
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    fn vg910q() -> Ir {
        let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../spec"));
        let src = std::fs::read_to_string(dir.join("vg910q.yaml")).unwrap();
        crate::compile_str("vg910q.yaml", &src, dir).unwrap().ir
    }

    #[test]
    fn model_is_si() {
        let m = vg910q().model();
        assert_eq!(m.name, "VG910Q");
        // 0.04 deg/√h = 0.04/60 deg/√s.
        assert!((m.noise.arw_rad_per_sqrt_s - (0.04f64 / 60.0).to_radians()).abs() < 1e-18);
        assert!((m.scale_factor_v_per_rad_s - 7e-3 / 1f64.to_radians()).abs() < 1e-15);
        let th = m.thermal.unwrap();
        assert_eq!(th.t_ref_k, 298.15);
        // 1.5 deg/h per K/min = 1.5/3600 deg/s per K/60 s.
        let want = (1.5f64 / 3600.0).to_radians() * 60.0;
        assert!(
            (th.bias_tdot[1] - want).abs() < 1e-18,
            "{}",
            th.bias_tdot[1]
        );
        assert_eq!(th.calibrated_k, (233.15, 333.15));
        assert!(m.output.saturate && m.output.filter_hz.is_none());
    }

    #[test]
    fn steps_expand_over_the_duration() {
        let s = vg910q().scene("thermal_chamber").unwrap();
        let rt::RateProfile::Steps {
            start_s,
            rates_rad_s,
        } = s.rate
        else {
            panic!("steps expected");
        };
        // 12 h of 10-min dwells: 72 steps cycling through the 9 rates.
        assert_eq!(start_s.len(), 72);
        assert_eq!(start_s[71], 71.0 * 600.0);
        assert_eq!(rates_rad_s[9], rates_rad_s[0]);
        assert_eq!(rates_rad_s[8], (-150f64).to_radians());
    }

    #[test]
    fn soak_cycle_becomes_breakpoints() {
        let s = vg910q().scene("thermal_chamber").unwrap();
        let a = s.ambient;
        assert!(a.t_s.windows(2).all(|w| w[0] < w[1]), "{:?}", a.t_s);
        assert!(*a.t_s.last().unwrap() >= s.duration_s);
        // low soak 1 h, +1 K/min for 100 min, high soak, -1 K/min, low soak, +2 K/min (50 min)…
        let t = [0.0, 3600.0, 9600.0, 13200.0, 19200.0, 22800.0, 25800.0];
        let k = [233.15, 233.15, 333.15, 333.15, 233.15, 233.15, 333.15];
        for i in 0..t.len() {
            assert!((a.t_s[i] - t[i]).abs() < 1e-9, "{i}: {:?}", a.t_s);
            assert!((a.temp_k[i] - k[i]).abs() < 1e-9, "{i}: {:?}", a.temp_k);
        }
    }

    #[test]
    fn ramp_and_constant_ambient() {
        let ir = vg910q();
        let a = ir.scene("ins_flight").unwrap().ambient;
        assert_eq!(a.t_s, [0.0, 7200.0]);
        assert_eq!(a.temp_k, [288.15, 308.15]);
        let a = ir.scene("static_day").unwrap().ambient;
        assert_eq!((a.t_s, a.temp_k), (vec![0.0], vec![293.15]));
        assert!(ir.scene("nope").is_none());
    }

    #[test]
    fn longer_duration_keeps_steps_repeating() {
        let ir = vg910q();
        let s = ir
            .scene_with_duration("thermal_chamber", 24.0 * 3600.0)
            .unwrap()
            .unwrap();
        let rt::RateProfile::Steps { start_s, .. } = &s.rate else {
            panic!("steps expected");
        };
        assert_eq!(start_s.len(), 144);
        assert!(*s.ambient.t_s.last().unwrap() >= 24.0 * 3600.0);
        assert!(
            ir.scene_with_duration("thermal_chamber", 1e12)
                .unwrap()
                .is_err()
        );
        assert!(
            ir.scene_with_duration("thermal_chamber", f64::NAN)
                .unwrap()
                .is_err()
        );
    }
}
