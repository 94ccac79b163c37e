//! Thermal calibration on hand-built chamber runs: exact recovery without noise, white-noise
//! standard errors, and refusal (with advice) of designs that cannot separate T from Ṫ, the
//! scale factor from the bias, or a cubic from a too-narrow temperature range.

use sagnac_runtime::calibrate::{self, CalibError, Calibration, Options, Recording, StdErrMethod};
use sagnac_runtime::model::{
    AmbientProfile, BiGenerator, GyroModel, Noise, OutputChain, RateProfile, Scene, Thermal, TurnOn,
};
use sagnac_runtime::scene::{Sample, SceneSim};

const DEG: f64 = std::f64::consts::PI / 180.0;
const DEG_H: f64 = DEG / 3600.0;
const C0: f64 = 273.15;
const S0: f64 = 7e-3 / DEG;

fn thermal() -> Thermal {
    Thermal {
        tau_warmup_s: 600.0,
        t_ref_k: 25.0 + C0,
        bias_t: [0.5 * DEG_H, 0.08 * DEG_H, -2e-3 * DEG_H, 5e-5 * DEG_H],
        bias_tdot: [0.0, 1.5 * DEG_H * 60.0],
        sf_t: [0.0, 50e-6, 0.2e-6, -0.01e-6],
        sf_tdot: [0.0, 20e-6 * 60.0],
        calibrated_k: (-40.0 + C0, 60.0 + C0),
    }
}

fn model(arw_deg_sqrt_h: f64) -> GyroModel {
    GyroModel {
        name: "test".into(),
        range_rad_s: 150.0 * DEG,
        scale_factor_v_per_rad_s: S0,
        noise: Noise {
            quantization_rad: 0.0,
            arw_rad_per_sqrt_s: arw_deg_sqrt_h * DEG / 60.0,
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
        thermal: Some(thermal()),
        output: OutputChain {
            saturate: true,
            filter_hz: None,
            adc_lsb_v: None,
            digital: None,
        },
    }
}

/// Ambient breakpoints from (duration s, target °C) legs starting at `start` °C.
fn ambient(start: f64, legs: &[(f64, f64)]) -> AmbientProfile {
    let (mut t, mut ts, mut temps) = (0.0, vec![0.0], vec![start + C0]);
    for &(d, target) in legs {
        t += d;
        ts.push(t);
        temps.push(target + C0);
    }
    AmbientProfile {
        t_s: ts,
        temp_k: temps,
    }
}

fn rate_cycle(duration: f64, dwell: f64, rates_dps: &[f64]) -> RateProfile {
    let n = (duration / dwell).ceil() as usize;
    RateProfile::Steps {
        start_s: (0..n).map(|i| i as f64 * dwell).collect(),
        rates_rad_s: (0..n)
            .map(|i| rates_dps[i % rates_dps.len()] * DEG)
            .collect(),
    }
}

const RATES: [f64; 7] = [0.0, 10.0, -10.0, 50.0, -50.0, 100.0, -100.0];

/// Soaks at −40/60 °C, ramps at +1, −1, +2, −2 K/min (like the VG910Q chamber scene), 1 Hz.
fn good_ambient() -> AmbientProfile {
    ambient(
        -40.0,
        &[
            (3600.0, -40.0),
            (6000.0, 60.0),
            (3600.0, 60.0),
            (6000.0, -40.0),
            (3600.0, -40.0),
            (3000.0, 60.0),
            (3600.0, 60.0),
            (3000.0, -40.0),
            (3600.0, -40.0),
        ],
    )
}

fn run(amb: AmbientProfile, rate: RateProfile, arw: f64, seed: u64) -> Vec<Sample> {
    let duration = *amb.t_s.last().unwrap();
    let scene = Scene {
        name: "chamber".into(),
        sample_rate_hz: 1.0,
        duration_s: duration,
        rate,
        ambient: amb,
        seed,
    };
    SceneSim::new(&model(arw), &scene, None, None)
        .unwrap()
        .collect()
}

fn fit(samples: &[Sample], tdot: bool, noise: Option<Noise>) -> Result<Calibration, CalibError> {
    let col = |f: fn(&Sample) -> f64| samples.iter().map(f).collect::<Vec<f64>>();
    let (t, w, u, temp) = (
        col(|s| s.t_s),
        col(|s| s.rate_true_rad_s),
        col(|s| s.u_v),
        col(|s| s.temp_gyro_k),
    );
    calibrate::calibrate(
        &Recording {
            t_s: &t,
            rate_rad_s: &w,
            u_v: &u,
            temp_k: &temp,
        },
        &Options {
            s0: S0,
            u_max: Some(S0 * 150.0 * DEG),
            t_ref_k: 25.0 + C0,
            half_width: None,
            tdot_terms: tdot,
            noise,
            settle_s: 0.0,
        },
    )
}

#[test]
fn noiseless_run_is_recovered_to_rounding() {
    let s = run(good_ambient(), rate_cycle(42_000.0, 600.0, &RATES), 0.0, 1);
    let cal = fit(&s, true, None).unwrap();
    let th = thermal();
    eprintln!(
        "cond {:.2}, Ṫ independence {:.3}",
        cal.condition, cal.tdot_independence
    );
    assert!(cal.condition < 50.0, "{}", cal.condition);
    // Without noise only the SG Ṫ error remains: a 5-point window on the lag output is
    // accurate to ~T'''dt²/5; these bounds are 1e-6 of each term's largest contribution.
    for i in 0..4 {
        let span = 65f64.powi(i as i32);
        assert!(
            (cal.bias_t[i].value - th.bias_t[i]).abs() * span < 1e-6 * 30.0 * DEG_H,
            "bias_t[{i}] {} vs {}",
            cal.bias_t[i].value,
            th.bias_t[i]
        );
        assert!(
            (cal.sf_t[i].value - th.sf_t[i]).abs() * span < 1e-6 * 5e-3,
            "sf_t[{i}] {} vs {}",
            cal.sf_t[i].value,
            th.sf_t[i]
        );
    }
    let tdot_max = 2.0 / 60.0;
    assert!((cal.bias_tdot[1].value - th.bias_tdot[1]).abs() * tdot_max < 1e-6 * 3.0 * DEG_H);
    assert!((cal.sf_tdot[1].value - th.sf_tdot[1]).abs() * tdot_max < 1e-6 * 40e-6);
    assert_eq!(cal.std_err, StdErrMethod::WhiteResidual);
}

#[test]
fn white_noise_standard_errors_cover_the_truth() {
    // ARW only: the white-residual SE and the noise-model SE must agree (both valid), and
    // every coefficient lies within 3 SE (probability 0.9973 each under normality).
    let s = run(good_ambient(), rate_cycle(42_000.0, 600.0, &RATES), 0.5, 7);
    let white = fit(&s, true, None).unwrap();
    let noise = model(0.5).noise;
    let modelled = fit(&s, true, Some(noise)).unwrap();
    assert_eq!(modelled.std_err, StdErrMethod::NoiseModel);
    let th = thermal();
    for i in 0..4 {
        for (a, b, truth) in [
            (&white.bias_t[i], &modelled.bias_t[i], th.bias_t[i]),
            (&white.sf_t[i], &modelled.sf_t[i], th.sf_t[i]),
        ] {
            // Same estimate; SEs differ only by s² vs σ², whose ratio for ~4e4 residuals is
            // 1 ± 0.7 % (1σ) — 5 % is far outside that.
            assert_eq!(a.value, b.value);
            assert!((a.std_err / b.std_err - 1.0).abs() < 0.05, "{a:?} {b:?}");
            assert!(
                (a.value - truth).abs() <= 3.0 * b.std_err,
                "{a:?} vs {truth}"
            );
        }
    }
    // A model with no noise term at all falls back to the residual (never SE = 0).
    let empty = fit(&s, true, Some(model(0.0).noise)).unwrap();
    assert_eq!(empty.std_err, StdErrMethod::WhiteResidual);
    assert_eq!(empty.bias_t, white.bias_t);
    let pred = modelled.predicted_rms_rad_s.unwrap();
    assert!((modelled.residual_rms_rad_s / pred - 1.0).abs() < 0.05);
}

fn refused(r: Result<Calibration, CalibError>) -> String {
    match r {
        Err(CalibError::Inseparable { message, .. }) => message,
        Err(e) => panic!("wrong error: {e}"),
        Ok(c) => panic!("accepted with condition number {}", c.condition),
    }
}

#[test]
fn a_single_warm_up_ramp_is_refused_with_advice() {
    // One ramp, one direction: along it Ṫ is a function of T.
    let amb = ambient(-40.0, &[(3600.0, -40.0), (6000.0, 60.0), (7200.0, 60.0)]);
    let s = run(amb, rate_cycle(16_800.0, 600.0, &RATES), 0.04, 3);
    let msg = refused(fit(&s, true, None));
    eprintln!("{msg}");
    assert!(msg.contains("two or more different rates"), "{msg}");
    // Without the Ṫ terms the same data are fine.
    let c = fit(&s, false, None).unwrap();
    eprintln!("single ramp: Ṫ independence {:.3}", c.tdot_independence);
    // One rate, up and down: separable.
    let amb = ambient(
        -40.0,
        &[
            (3600.0, -40.0),
            (6000.0, 60.0),
            (3600.0, 60.0),
            (6000.0, -40.0),
            (3600.0, -40.0),
        ],
    );
    let s = run(amb, rate_cycle(22_800.0, 600.0, &RATES), 0.04, 3);
    let c = fit(&s, true, None).unwrap();
    eprintln!(
        "one rate up and down: Ṫ independence {:.3}, cond {:.1}",
        c.tdot_independence, c.condition
    );
}

#[test]
fn a_constant_table_rate_is_refused_with_advice() {
    let s = run(good_ambient(), RateProfile::Constant(50.0 * DEG), 0.04, 4);
    let msg = refused(fit(&s, true, None));
    eprintln!("{msg}");
    assert!(msg.contains("rate table"), "{msg}");
}

#[test]
fn a_constant_temperature_is_refused_with_advice() {
    let amb = ambient(20.0, &[(20_000.0, 20.0)]);
    let s = run(amb, rate_cycle(20_000.0, 600.0, &RATES), 0.04, 5);
    let msg = refused(fit(&s, true, None));
    assert!(msg.contains("soaks at both ends"), "{msg}");
}

#[test]
fn bad_recordings_are_input_errors_not_panics() {
    let s = run(good_ambient(), rate_cycle(42_000.0, 600.0, &RATES), 0.04, 6);
    let mut t: Vec<f64> = s.iter().map(|x| x.t_s).collect();
    let w: Vec<f64> = s.iter().map(|x| x.rate_true_rad_s).collect();
    let mut u: Vec<f64> = s.iter().map(|x| x.u_v).collect();
    let temp: Vec<f64> = s.iter().map(|x| x.temp_gyro_k).collect();
    let opts = Options {
        s0: S0,
        u_max: None,
        t_ref_k: 25.0 + C0,
        half_width: None,
        tdot_terms: true,
        noise: None,
        settle_s: 0.0,
    };
    let go = |t: &[f64], u: &[f64], w: &[f64]| {
        calibrate::calibrate(
            &Recording {
                t_s: t,
                rate_rad_s: w,
                u_v: u,
                temp_k: &temp,
            },
            &opts,
        )
    };
    u[100] = f64::NAN;
    assert!(matches!(go(&t, &u, &w), Err(CalibError::Input(m)) if m.contains("sample 100")));
    u[100] = 0.0;
    t[200] = t[199];
    assert!(matches!(go(&t, &u, &w), Err(CalibError::Input(m)) if m.contains("sample 200")));
    assert!(matches!(
        go(&t[..10], &u[..10], &w[..10]),
        Err(CalibError::Input(_))
    ));
    assert!(matches!(go(&t, &u, &w[..5]), Err(CalibError::Input(_))));
}
