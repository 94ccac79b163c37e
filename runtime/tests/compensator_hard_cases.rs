//! Compensator hard cases (math-reference §4.3–4.4, §5) and closed-loop checks against the
//! generic simulator.

mod sim_support;

use sagnac_runtime::model::Thermal;
use sagnac_runtime::simulator::Simulator;
use sagnac_runtime::stream::{Stream, TermId};
use sagnac_runtime::tdot::{TdotConfig, TdotEstimator};
use sagnac_runtime::{Compensator, CompensatorParams, Flags};
use sim_support::*;

const C0: f64 = 273.15;

fn thermal_only() -> sagnac_runtime::model::GyroModel {
    let mut m = vg910q();
    m.noise = bare_model().noise;
    m.turn_on.bias_rad_s = 0.0;
    m.turn_on.scale_factor = 0.0;
    m
}

fn with_calibration(lo_c: f64, hi_c: f64) -> sagnac_runtime::model::GyroModel {
    let mut m = thermal_only();
    let th: &mut Thermal = m.thermal.as_mut().unwrap();
    th.calibrated_k = (C0 + lo_c, C0 + hi_c);
    m
}

/// T = 85, 100, 125 °C with a −40…70 °C calibration: flagged, T clamped to 70 °C (the result
/// equals the one at 70 °C exactly), never a silent cubic extrapolation.
#[test]
fn extreme_temperature_is_clamped_and_flagged() {
    let model = with_calibration(-40.0, 70.0);
    let cfg = TdotConfig {
        block_s: 1.0,
        window_blocks: 2,
    };
    let p = CompensatorParams::from_model(&model, cfg);
    let u = 0.3;
    let at = |temp_c: f64| {
        let mut c = Compensator::new(p, 1.0).unwrap();
        let mut e = c.compensate(u, C0 + temp_c);
        for _ in 0..3 {
            e = c.compensate(u, C0 + temp_c);
        }
        e
    };
    let edge = at(70.0);
    assert!(edge.flags.is_empty(), "{:?}", edge.flags);
    for t in [85.0, 100.0, 125.0] {
        let e = at(t);
        assert!(e.flags.contains(Flags::OUT_OF_RANGE));
        assert_eq!(e.rate_rad_s.to_bits(), edge.rate_rad_s.to_bits(), "{t} °C");
    }
    assert!(at(-60.0).flags.contains(Flags::OUT_OF_RANGE));
}

/// ΔS_T → −1 (corrupted coefficients, or a cubic extrapolated to where it crosses −1): the
/// compensator refuses to divide by ~0. S′/S0 is held in [0.95, 1.05], flagged; the result is
/// finite and keeps the sign of u.
#[test]
fn sf_tending_to_zero_trips_the_guard() {
    for c0 in [-1.0, -0.999_999, -0.2, 0.06, f64::NAN] {
        let mut model = thermal_only();
        let th = model.thermal.as_mut().unwrap();
        th.sf_t = [c0, 0.0, 0.0, 0.0];
        th.bias_t = [0.0; 4];
        th.bias_tdot = [0.0; 2];
        let p = CompensatorParams::from_model(&model, TdotConfig::default());
        let mut c = Compensator::new(p, 0.01).unwrap();
        for u in [0.5, -0.5] {
            let e = c.compensate(u, 298.15);
            assert!(e.flags.contains(Flags::SF_GUARD), "c0 = {c0}");
            assert!(
                e.rate_rad_s.is_finite() && e.rate_rad_s.signum() == u.signum(),
                "c0 = {c0}: {}",
                e.rate_rad_s
            );
            let s0 = model.scale_factor_v_per_rad_s;
            assert!((e.rate_rad_s * s0 / u).abs() >= 1.0 / 1.05 - 1e-12);
            assert!((e.rate_rad_s * s0 / u).abs() <= 1.0 / 0.95 + 1e-12);
        }
    }
}

/// A rate table at +150 deg/s with a positive bias (+100 deg/h) saturates: clamped to
/// exactly +u_max and flagged by the simulator and the compensator. At −150 deg/s the same
/// bias moves the output away from −u_max: the threshold in ω is (u_max − S0·b)/S.
#[test]
fn saturation_at_150_dps_plus_positive_bias() {
    let mut model = thermal_only();
    model.thermal.as_mut().unwrap().bias_t[0] = 100.0 * DEG / 3600.0;
    let dt = 0.01;
    let mut sim = Simulator::new(&model, 1, dt).unwrap();
    let mut comp = Compensator::from_model(&model, dt).unwrap();
    let u_max = sim.u_max();
    assert!((u_max - 1.05).abs() < 1e-12);
    let mut hit = 0;
    for k in 0..1000 {
        let (omega, temp) = (if k % 2 == 0 { 150.0 } else { -150.0 } * DEG, 298.15);
        let o = sim.step(omega, temp);
        let e = comp.compensate(o.u_v, o.temp_gyro_k);
        if omega > 0.0 {
            assert!(o.saturated && o.u_v == u_max);
            assert!(e.flags.contains(Flags::SATURATED));
            hit += 1;
        } else {
            assert!(!o.saturated && o.u_v > -u_max);
            assert!(!e.flags.contains(Flags::SATURATED));
            assert!((e.rate_rad_s - omega).abs() < 1e-9 * DEG);
        }
    }
    assert_eq!(hit, 500);
}

/// Closed loop on a chamber ramp, no noise: after the lag and the estimator have settled on
/// a steady 0.25 K/min ramp (−30 → +30 °C in 4 h), the compensated rate matches the true rate within 0.01 deg/h
/// (the estimator sees a straight line), while the uncompensated error is ~ deg/h.
#[test]
fn compensator_removes_the_thermal_model_on_a_ramp() {
    let model = thermal_only();
    let dt = 0.1;
    let mut sim = Simulator::new(&model, 1, dt).unwrap();
    let mut comp = Compensator::from_model(&model, dt).unwrap();
    let s0 = model.scale_factor_v_per_rad_s;
    let omega = 10.0 * DEG;
    let (mut worst, mut raw_worst): (f64, f64) = (0.0, 0.0);
    for k in 0..(4 * 3600 * 10) {
        let t = k as f64 * dt;
        let te = C0 - 30.0 + (0.25 / 60.0) * t;
        let o = sim.step(omega, te);
        let e = comp.compensate(o.u_v, o.temp_gyro_k);
        if t > 3.0 * 3600.0 {
            assert!(e.flags.is_empty(), "{:?}", e.flags);
            worst = worst.max((e.rate_rad_s - omega).abs());
            raw_worst = raw_worst.max((o.u_v / s0 - omega).abs());
        }
    }
    let dph = DEG / 3600.0;
    assert!(worst < 0.01 * dph, "residual {} deg/h", worst / dph);
    assert!(
        raw_worst > 10.0 * dph,
        "uncompensated {} deg/h",
        raw_worst / dph
    );
}

/// The estimator's noise matches σ_Ṫ = (σ_T/√M)·√(12/(L(L²−1)))/Δ: 400 independent runs, one
/// estimate each when the window first fills; the variance about the true 0 (ν = 400) must lie
/// in the 99.9 % χ² interval (Wilson–Hilferty).
#[test]
fn tdot_estimator_noise_matches_formula() {
    let (dt, sigma_t, runs) = (0.01, 0.01, 400usize);
    let cfg = TdotConfig {
        block_s: 1.0,
        window_blocks: 120,
    };
    let m: f64 = 100.0;
    let l: f64 = 120.0;
    let predicted = sigma_t / m.sqrt() * (12.0 / (l * (l * l - 1.0))).sqrt(); // Δ = 1 s
    let mut acc = 0.0;
    for run in 0..runs {
        let mut s = Stream::new(run as u64, TermId::User(7));
        let mut est = TdotEstimator::new(cfg, dt).unwrap();
        let mut last = 0.0;
        while !est.ready() {
            last = est.push(300.0 + sigma_t * s.normal());
        }
        acc += last * last;
    }
    let nu = runs as f64;
    let r = acc / nu / (predicted * predicted);
    let wh = |z: f64| (1.0 - 2.0 / (9.0 * nu) + z * (2.0 / (9.0 * nu)).sqrt()).powi(3);
    assert!(r > wh(-Z999) && r < wh(Z999), "variance ratio {r}");
}
