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
            delta_theta: false,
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

// ---------------------------------------------------------------------------------------
// The CLI commands (assert_cmd over the built `sagnac` binary).

mod cli {
    use std::path::{Path, PathBuf};

    use assert_cmd::prelude::*;
    use sagnac_tests::sagnac;

    /// A fresh scratch folder per test (removed first if a previous run left it).
    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("sagnac-cli-loop-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    fn spec() -> PathBuf {
        super::repo().join("spec/vg910q.yaml")
    }

    fn sim(dir: &Path, scene: &str, duration: &str, out: &str) -> PathBuf {
        let p = dir.join(out);
        sagnac()
            .args(["sim"])
            .arg(spec())
            .args(["--scene", scene, "--duration", duration, "--out"])
            .arg(&p)
            .assert()
            .success();
        p
    }

    fn stdout(out: &std::process::Output) -> String {
        String::from_utf8_lossy(&out.stdout).into_owned()
    }

    /// Replace the scratch folder in messages so snapshots do not depend on it.
    fn scrub(s: &str, dir: &Path) -> String {
        s.replace(&dir.display().to_string(), "<dir>")
    }

    #[test]
    fn calibrate_writes_a_spec_that_checks_and_recalibrates() {
        let dir = scratch("calibrate");
        let rec = sim(&dir, "thermal_chamber", "6 h", "chamber.csv");
        let out = dir.join("calibrated.yaml");
        let o = sagnac()
            .arg("calibrate")
            .arg(spec())
            .arg(&rec)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        insta::assert_snapshot!("calibrate_6h", scrub(&stdout(&o), &dir));
        // The written spec checks, and holds the fitted values with their standard errors.
        sagnac().arg("check").arg(&out).assert().success();
        let text = std::fs::read_to_string(&out).unwrap();
        assert!(text.contains("std_err:") && text.contains("fitted by sagnac calibrate"));
        // Never overwrites an input.
        sagnac()
            .arg("calibrate")
            .arg(spec())
            .arg(&rec)
            .arg("--out")
            .arg(&rec)
            .assert()
            .failure()
            .code(1);
        // Compensate with it: every sample gets a rate and flags.
        let rate = dir.join("rate.csv");
        sagnac()
            .arg("compensate")
            .arg(&out)
            .arg(&rec)
            .arg("--out")
            .arg(&rate)
            .args(["--rate-column", "rate_true_dps"])
            .assert()
            .success();
        let text = std::fs::read_to_string(&rate).unwrap();
        assert!(text.starts_with("t_s,rate_dps,flags\n"));
        assert_eq!(text.lines().count(), 6 * 3600 * 10 + 1);
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn identify_writes_the_noise_into_a_spec() {
        let dir = scratch("identify");
        let rec = sim(&dir, "static_day", "2 h", "static.npy");
        let out = dir.join("identified.yaml");
        let o = sagnac()
            .arg("identify")
            .arg(&rec)
            .args(["--column", "4", "--volts", "--spec"])
            .arg(spec())
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        insta::assert_snapshot!("identify_2h", scrub(&stdout(&o), &dir));
        sagnac().arg("check").arg(&out).assert().success();
        // compare: the recording against the spec it came from, another seed.
        let plot = dir.join("compare.svg");
        let o = sagnac()
            .arg("compare")
            .arg(spec())
            .arg(&rec)
            .args(["--time", "0", "--output", "4", "--plot"])
            .arg(&plot)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = stdout(&o);
        assert!(
            text.contains("15 min") && text.contains("octaves inside"),
            "{text}"
        );
        assert!(std::fs::read_to_string(&plot).unwrap().starts_with("<svg"));
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn bad_recordings_name_the_line_and_exit_1() {
        let dir = scratch("bad");
        let header = "t_s,rate_true_dps,temp_ambient_c,temp_gyro_c,u_v,saturated\n";
        let row = |t: f64| format!("{t},0,20,20,0.001,0\n");
        let good: String = (0..5).map(|i| row(i as f64 * 0.1)).collect();
        let cases: [(&str, String, &str); 7] = [
            ("empty", String::new(), "no data"),
            ("header_only", header.to_string(), "no data rows"),
            (
                "missing_column",
                "t_s,rate_true_dps,u_v\n0,0,0.1\n0.1,0,0.1\n".to_string(),
                "temp_gyro_c",
            ),
            (
                "nan",
                format!("{header}{good}0.5,0,20,nan,0.001,0\n"),
                ":7:",
            ),
            (
                "text",
                format!("{header}{good}0.5,0,20,hot,0.001,0\n"),
                ":7: `hot` is not a number",
            ),
            (
                "backwards",
                format!("{header}{good}0.3,0,20,20,0.001,0\n"),
                ":7: time 0.3 s is before",
            ),
            (
                "duplicate",
                format!("{header}{good}0.4,0,20,20,0.001,0\n"),
                ":7: time 0.4 s repeats",
            ),
        ];
        for (name, text, want) in cases {
            let p = dir.join(format!("{name}.csv"));
            std::fs::write(&p, text).unwrap();
            for cmd in ["calibrate", "compensate", "compare"] {
                let mut c = sagnac();
                c.arg(cmd).arg(spec()).arg(&p);
                if cmd == "compensate" {
                    c.arg("--out").arg(dir.join("out.csv"));
                }
                let o = c.output().unwrap();
                let err = String::from_utf8_lossy(&o.stderr);
                assert_eq!(o.status.code(), Some(1), "{cmd} {name}: {err}");
                // compare reads only time and output: the temperature cases pass its reader.
                if cmd == "compare" && (name == "nan" || name == "text" || name == "missing_column")
                {
                    continue;
                }
                assert!(err.contains(want), "{cmd} {name}: {err}");
                assert!(!err.contains("panicked"), "{cmd} {name}: {err}");
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    #[test]
    fn demo_runs_into_a_fresh_folder() {
        let dir = scratch("demo");
        let out = dir.join("demo-out");
        let o = sagnac()
            .args(["demo", "--static-hours", "3", "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = stdout(&o);
        assert!(
            text.contains("compensated mean") && text.contains("octaves inside"),
            "{text}"
        );
        for f in [
            "vg910q.true.yaml",
            "vg910q.recovered.yaml",
            "identify.txt",
            "calibrate.txt",
            "compare.txt",
            "summary.txt",
            "compare_allan.svg",
            "compare_series.svg",
        ] {
            assert!(out.join(f).is_file(), "{f} missing");
        }
        sagnac()
            .arg("check")
            .arg(out.join("vg910q.recovered.yaml"))
            .assert()
            .success();
        let _ = std::fs::remove_dir_all(&dir);
    }
}
