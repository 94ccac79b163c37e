//! The calibration loop: round trip of `thermal_chamber` through the calibration, the value of
//! the Ṫ terms, and (below) the CLI commands calibrate / identify / compensate / compare / demo.

use std::path::{Path, PathBuf};

use sagnac_runtime::calibrate::{self, Calibration, Coef, Options, Recording};
use sagnac_runtime::compensator::{Compensator, CompensatorParams};
use sagnac_runtime::model::{GyroModel, Thermal};
use sagnac_runtime::scene::{Sample, SceneSim};
use sagnac_runtime::simulator::Terms;
use sagnac_runtime::tdot::TdotConfig;
use sagnac_runtime::thermal::ThermalCoeffs;

fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

struct Run {
    model: GyroModel,
    samples: Vec<Sample>,
    terms: Vec<Terms>,
    turn_on: (f64, f64),
    dt: f64,
}

fn simulate(scene: &str, seed: Option<u64>) -> Run {
    let checked = sagnac_compiler::compile_file(&repo().join("spec/vg910q.yaml"))
        .unwrap_or_else(|d| panic!("{}", d.render_plain()));
    let model = checked.ir.model();
    let scene = checked.ir.scene(scene).expect("scene");
    let mut sim = SceneSim::new(&model, &scene, seed, None).unwrap();
    let n = sim.len() as usize;
    let mut samples = vec![Sample::default(); n];
    let mut terms = vec![Terms::default(); n];
    assert_eq!(sim.fill_terms(&mut samples, &mut terms), n);
    let turn_on = sim.simulator().turn_on();
    let dt = sim.dt();
    Run {
        model,
        samples,
        terms,
        turn_on,
        dt,
    }
}

fn fit(run: &Run, tdot_terms: bool) -> Calibration {
    let col = |f: fn(&Sample) -> f64| run.samples.iter().map(f).collect::<Vec<f64>>();
    let (t, w, u, temp) = (
        col(|s| s.t_s),
        col(|s| s.rate_true_rad_s),
        col(|s| s.u_v),
        col(|s| s.temp_gyro_k),
    );
    let th = run.model.thermal.as_ref().unwrap();
    calibrate::calibrate(
        &Recording {
            t_s: &t,
            rate_rad_s: &w,
            u_v: &u,
            temp_k: &temp,
        },
        &Options {
            s0: run.model.scale_factor_v_per_rad_s,
            u_max: Some(run.model.scale_factor_v_per_rad_s * run.model.range_rad_s),
            t_ref_k: th.t_ref_k,
            half_width: None,
            tdot_terms,
            noise: Some(run.model.noise.clone()),
            settle_s: 0.0,
        },
    )
    .unwrap()
}

/// The run's true thermal model in the calibration's parameterisation: S0 nominal, the turn-on
/// draws folded into ΔS_T and b_T (they are what one run's calibration measures).
fn truth(run: &Run) -> Thermal {
    let mut th = *run.model.thermal.as_ref().unwrap();
    let (b_on, s_on) = run.turn_on;
    th.bias_t[0] += b_on;
    th.sf_t[0] = (1.0 + s_on) * (1.0 + th.sf_t[0]) - 1.0;
    for c in &mut th.sf_t[1..] {
        *c *= 1.0 + s_on;
    }
    th
}

fn z_scores(cal: &Calibration, truth: &Thermal) -> Vec<(String, f64)> {
    let mut out = Vec::new();
    let mut push = |name: String, c: &Coef, t: f64| {
        out.push((name, (c.value - t) / c.std_err));
    };
    for i in 0..4 {
        push(format!("bias_t[{i}]"), &cal.bias_t[i], truth.bias_t[i]);
        push(format!("sf_t[{i}]"), &cal.sf_t[i], truth.sf_t[i]);
    }
    push("bias_tdot[1]".into(), &cal.bias_tdot[1], truth.bias_tdot[1]);
    push("sf_tdot[1]".into(), &cal.sf_tdot[1], truth.sf_tdot[1]);
    out
}

/// Compensated-minus-true rate over the run, and the noise alone, as 100 s block means of the
/// samples the compensator did not flag (rad/s).
fn block_means(run: &Run, cal: &Calibration, block_s: f64) -> (Vec<f64>, Vec<f64>) {
    let s0 = run.model.scale_factor_v_per_rad_s;
    let th = cal.thermal(600.0);
    let mut comp = Compensator::new(
        CompensatorParams {
            s0,
            u_max: s0 * run.model.range_rad_s,
            thermal: Some((
                ThermalCoeffs::new(th.t_ref_k, th.bias_t, th.bias_tdot, th.sf_t, th.sf_tdot),
                th.calibrated_k,
            )),
            sf_guard: 0.05,
            tdot: TdotConfig::default(),
        },
        run.dt,
    )
    .unwrap();
    let per = (block_s / run.dt).round() as usize;
    let (mut resid, mut noise) = (Vec::new(), Vec::new());
    let (mut sr, mut sn, mut k) = (0.0, 0.0, 0usize);
    for (s, t) in run.samples.iter().zip(&run.terms) {
        let e = comp.compensate(s.u_v, s.temp_gyro_k);
        if !e.flags.is_empty() {
            continue;
        }
        sr += e.rate_rad_s - s.rate_true_rad_s;
        sn += t.quantization + t.arw + t.rrw + t.ramp + t.bias_instability + t.gauss_markov;
        k += 1;
        if k == per {
            resid.push(sr / per as f64);
            noise.push(sn / per as f64);
            (sr, sn, k) = (0.0, 0.0, 0);
        }
    }
    (resid, noise)
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|v| v * v).sum::<f64>() / x.len() as f64).sqrt()
}

fn std_dev(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
}

const DEG_H: f64 = 180.0 / std::f64::consts::PI * 3600.0;

#[test]
fn thermal_chamber_round_trip_recovers_every_coefficient() {
    let run = simulate("thermal_chamber", None);
    let cal = fit(&run, true);
    let truth = truth(&run);
    let z = z_scores(&cal, &truth);
    eprintln!(
        "cond {:.2}, window {} samples, GN steps {}, residual {:.4} deg/h (predicted {:.4}), used {}/{}",
        cal.condition,
        2 * cal.window.half_width + 1,
        cal.gauss_newton_steps,
        cal.residual_rms_rad_s * DEG_H,
        cal.predicted_rms_rad_s.unwrap() * DEG_H,
        cal.used,
        cal.samples
    );
    for (name, zi) in &z {
        eprintln!("{name:>13}: z = {zi:+.3}");
    }
    // 3 standard errors: each coefficient's estimate is (to first order) normal with the
    // sandwich SE, so |z| ≤ 3 holds with probability 0.9973 per coefficient.
    for (name, zi) in &z {
        assert!(
            zi.abs() <= 3.0,
            "{name}: {zi:+.2} standard errors from the truth"
        );
    }

    // Compensated residual vs the noise floor of 100 s averages.
    let (resid, noise) = block_means(&run, &cal, 100.0);
    let floor = std_dev(&noise);
    eprintln!(
        "100 s means: compensated residual rms {:.4} deg/h, mean {:.4} deg/h; noise std {:.4} deg/h",
        rms(&resid) * DEG_H,
        resid.iter().sum::<f64>() / resid.len() as f64 * DEG_H,
        floor * DEG_H
    );
    let mean = resid.iter().sum::<f64>() / resid.len() as f64;
    assert!(mean.abs() < 2.0 * floor);
    assert!(rms(&resid) < 2.0 * floor);
}

#[test]
fn tdot_terms_matter() {
    let run = simulate("thermal_chamber", None);
    let with = fit(&run, true);
    let without = fit(&run, false);
    let (r_with, noise) = block_means(&run, &with, 100.0);
    let (r_without, _) = block_means(&run, &without, 100.0);
    eprintln!(
        "fit residual rms: with Ṫ {:.4} deg/h, without {:.4} deg/h; 100 s means: with {:.4}, without {:.4}, noise {:.4} deg/h",
        with.residual_rms_rad_s * DEG_H,
        without.residual_rms_rad_s * DEG_H,
        rms(&r_with) * DEG_H,
        rms(&r_without) * DEG_H,
        std_dev(&noise) * DEG_H
    );
    assert!(rms(&r_without) > 3.0 * rms(&r_with));
}

/// Coverage of the standard errors over many seeds (slow: ~1 s per seed in release).
/// `cargo test -p sagnac-tests --test cli_loop -- --ignored --nocapture standard_error_coverage`
/// With correct SEs each z is ~N(0, 1): over 40 seeds × 10 coefficients the fraction with
/// |z| < 1 should be 0.683 ± 0.023 (binomial σ for 400 draws, ignoring their correlation)
/// and the mean z² 1.00 ± 0.07.
#[test]
#[ignore]
fn standard_error_coverage() {
    let seeds = 40u64;
    let mut zs = Vec::new();
    for seed in 100..100 + seeds {
        let run = simulate("thermal_chamber", Some(seed));
        let cal = fit(&run, true);
        let z = z_scores(&cal, &truth(&run));
        eprintln!(
            "seed {seed}: {}",
            z.iter()
                .map(|(_, v)| format!("{v:+.2}"))
                .collect::<Vec<_>>()
                .join(" ")
        );
        zs.extend(z.into_iter().map(|(_, v)| v));
    }
    let inside = zs.iter().filter(|z| z.abs() < 1.0).count() as f64 / zs.len() as f64;
    let mean_z2 = zs.iter().map(|z| z * z).sum::<f64>() / zs.len() as f64;
    eprintln!("fraction |z| < 1: {inside:.3}; mean z²: {mean_z2:.3}");
    assert!((inside - 0.683).abs() < 0.08, "{inside}");
    assert!((mean_z2 - 1.0).abs() < 0.3, "{mean_z2}");
}
