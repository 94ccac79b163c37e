//! spec/imu_triad.yaml end to end: the spec lowers to the terms it states, a simulated
//! 12-position + rate-table run calibrates back to them, and six static attitudes show the
//! stated g-sensitivity.

use std::path::Path;

use sagnac_runtime::imu::ImuModel;
use sagnac_runtime::imu::calibrate::{self, Dwell, Options, TriadFit};
use sagnac_runtime::imu::run::ImuSceneSim;
use sagnac_runtime::imu::scene::ImuScene;
use sagnac_runtime::kernel::triad::{TriadInverse, TriadTerms, Vec3};

const G: f64 = 9.806_65;
const DEG_H: f64 = std::f64::consts::PI / 180.0 / 3600.0;
/// Blocks per dwell for the run's own standard error of a dwell mean.
const BLOCKS: usize = 10;

fn spec() -> sagnac_compiler::Ir {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../spec/imu_triad.yaml");
    let checked =
        sagnac_compiler::compile_file(&path).unwrap_or_else(|d| panic!("{}", d.render_plain()));
    assert!(
        checked.warnings.is_empty(),
        "{}",
        checked.warnings.render_plain()
    );
    checked.ir
}

fn model() -> ImuModel {
    spec().imu_model().expect("an imu: section")
}

fn scene(name: &str) -> ImuScene {
    spec().imu_scene(name).expect("the scene")
}

/// Each dwell's (segment's) mean indicated outputs (the single-axis compensators' outputs,
/// axis terms left in) and mean true inputs, and the standard error of the gyro means from
/// `BLOCKS` block means.
struct Run {
    dwells: Vec<Dwell>,
    gyro_se: Vec<Vec3>,
    turn_on: [(f64, f64); 6],
}

fn run(model: &ImuModel, scene: &ImuScene, seed: u64) -> Run {
    let sim = ImuSceneSim::new(model, scene, Some(seed)).unwrap();
    let turn_on = sim.turn_on();
    let mut ideal = model.clone();
    ideal.gyro.terms = TriadTerms::IDEAL;
    ideal.accel.as_mut().unwrap().terms = TriadTerms::IDEAL;
    let mut comp = ideal.compensator(sim.dt()).unwrap();
    // Per segment: compensated gyro samples, and sums of accel, true ω and true f.
    let n = scene.segments.len();
    let mut gyro: Vec<Vec<Vec3>> = vec![Vec::new(); n];
    let mut sums = vec![[[0.0; 3]; 3]; n];
    for s in sim {
        let a = s.output.accel.unwrap();
        let e = comp.compensate(
            &s.output.gyro.map(|x| x.u_v),
            &s.output.gyro.map(|x| x.temp_gyro_k),
            &a.map(|x| x.u_v),
            &a.map(|x| x.temp_gyro_k),
        );
        gyro[s.segment].push(e.rate_rad_s);
        let sum = &mut sums[s.segment];
        let add = [
            e.specific_force_m_s2,
            s.inputs.rate_rad_s,
            s.inputs.specific_force_m_s2,
        ];
        for (acc, v) in sum.iter_mut().zip(add) {
            acc.iter_mut().zip(v).for_each(|(a, x)| *a += x);
        }
    }
    let mut dwells = Vec::new();
    let mut gyro_se = Vec::new();
    for (g, sum) in gyro.iter().zip(&sums) {
        let len = g.len() as f64;
        let blocks: Vec<Vec3> = g
            .chunks(g.len() / BLOCKS)
            .take(BLOCKS)
            .map(|c| [0, 1, 2].map(|i| c.iter().map(|x| x[i]).sum::<f64>() / c.len() as f64))
            .collect();
        let mean = [0, 1, 2].map(|i| g.iter().map(|x| x[i]).sum::<f64>() / len);
        let bm = [0, 1, 2].map(|i| blocks.iter().map(|b| b[i]).sum::<f64>() / BLOCKS as f64);
        let se = [0, 1, 2].map(|i| {
            let ss: f64 = blocks.iter().map(|b| (b[i] - bm[i]).powi(2)).sum();
            (ss / (BLOCKS - 1) as f64 / BLOCKS as f64).sqrt()
        });
        dwells.push(Dwell {
            rate_rad_s: sum[1].map(|x| x / len),
            specific_force_m_s2: sum[2].map(|x| x / len),
            gyro: mean,
            accel: sum[0].map(|x| x / len),
        });
        gyro_se.push(se);
    }
    Run {
        dwells,
        gyro_se,
        turn_on,
    }
}

/// The terms a one-run calibration sees: each axis's turn-on scale-factor draw multiplies
/// its row, its turn-on bias adds to its bias (u/S0 = (1 + δS)·y + b_on + n).
fn effective(t: &TriadTerms, turn_on: &[(f64, f64)]) -> TriadTerms {
    let mut e = *t;
    for (i, &(b_on, ds)) in turn_on.iter().enumerate() {
        let s = 1.0 + ds;
        e.bias[i] = s * t.bias[i] + b_on;
        for j in 0..3 {
            e.sensitivity[i][j] *= s;
            e.g[i][j] *= s;
            e.g2[i][j] *= s;
        }
    }
    e
}

/// The largest |estimate − truth| / SE over the misalignment, scale-factor and g-sensitivity
/// coefficients of a triad. Not the biases: one run's bias holds that run's bias-instability
/// drift (a 0.05 mg flicker floor against a 2 µg white-noise SE for the accelerometers),
/// common to every dwell, which the dwell scatter behind the SE cannot see.
fn worst_z(fit: &TriadFit, truth: &TriadTerms, with_g: bool) -> (f64, String) {
    let mut worst = (0.0, String::new());
    let mut see = |name: String, est: f64, se: f64, t: f64| {
        let z = (est - t).abs() / se;
        if z > worst.0 {
            worst = (z, name);
        }
    };
    for i in 0..3 {
        for j in 0..3 {
            let (k, ks) = (fit.terms.sensitivity[i][j], fit.std_err.sensitivity[i][j]);
            see(format!("K{i}{j}"), k, ks, truth.sensitivity[i][j]);
            if with_g {
                see(
                    format!("G{i}{j}"),
                    fit.terms.g[i][j],
                    fit.std_err.g[i][j],
                    truth.g[i][j],
                );
            }
        }
    }
    worst
}

#[test]
fn the_calibration_scene_is_the_standard_test() {
    // The built-in twelve_position profile: the runtime's standard dwells, in order, at the
    // scene's table rate, plus the Earth rate at its latitude.
    let s = scene("calibration");
    let want = calibrate::standard_dwells(G, 60f64.to_radians());
    assert_eq!(s.segments.len(), want.len());
    let lat = s.latitude_rad.unwrap();
    let mut rate = sagnac_runtime::model::profile::Rate::new(&s.scene.rate);
    for (k, (seg, (w, f))) in s.segments.iter().zip(&want).enumerate() {
        let inputs = s.inputs(k, seg.start_s, rate.at(seg.start_s));
        for i in 0..3 {
            assert!(
                (inputs.specific_force_m_s2[i] - f[i]).abs() < 1e-12,
                "dwell {k}"
            );
            // At a dwell's start the Earth rate is Ω·(sin L·up + cos L·north).
            let earth = sagnac_runtime::imu::scene::EARTH_RATE
                * (lat.sin() * seg.up[i] + lat.cos() * seg.north[i]);
            assert!(
                (inputs.rate_rad_s[i] - w[i] - earth).abs() < 1e-15,
                "dwell {k}"
            );
        }
    }
}

#[test]
fn the_spec_lowers_to_the_terms_it_states() {
    let m = model();
    assert_eq!(m.axes, ["x", "y", "z"].map(String::from));
    let g = &m.gyro.terms;
    assert!((g.sensitivity[0][0] - (1.0 + 120e-6)).abs() < 1e-15);
    assert!((g.sensitivity[0][1] - 0.3e-3).abs() < 1e-15);
    assert!((g.g[0][0] - DEG_H / G).abs() < 1e-20);
    assert!((g.bias[1] + 0.8 * DEG_H).abs() < 1e-18);
    // per_axis: z has its own turn-on bias, x and y the shared one.
    assert!((m.gyro.axes[2].turn_on.bias_rad_s - 0.8 * DEG_H).abs() < 1e-18);
    assert!((m.gyro.axes[0].turn_on.bias_rad_s - 0.5 * DEG_H).abs() < 1e-18);
    let a = &m.accel.as_ref().unwrap().terms;
    // Accelerometer K: misalignment xy plus cross-axis yx, 1 g = 9.80665 m/s².
    assert!((a.sensitivity[0][1] - 0.5e-3).abs() < 1e-15);
    assert!((a.sensitivity[1][0] - 0.1e-2).abs() < 1e-15);
    assert!((a.bias[0] - 2e-3 * G).abs() < 1e-15);
    assert!(
        (m.accel.as_ref().unwrap().axes[0].noise.arw_rad_per_sqrt_s - 0.12e-3 * G).abs() < 1e-15
    );
}

#[test]
fn a_12_position_and_rate_table_run_calibrates_back_to_the_spec() {
    let m = model();
    let cal_scene = scene("calibration");
    let r = run(&m, &cal_scene, 1);
    let cal = calibrate::calibrate(&r.dwells, Options::default()).unwrap();
    // Each |error|/SE is about t(dof) distributed (dof = 24 − 7 for a gyro axis); 3 SE is the
    // issue's bound (two-sided coverage 99.2 % per coefficient at 17 dof).
    let gyro_truth = effective(&m.gyro.terms, &r.turn_on[..3]);
    let (z, name) = worst_z(&cal.gyro, &gyro_truth, true);
    eprintln!("gyro: worst {name} at {z:.2} SE");
    assert!(z < 3.0, "gyro {name}: {z:.2} SE from the truth");
    let accel_truth = effective(&m.accel.as_ref().unwrap().terms, &r.turn_on[3..]);
    let (z, name) = worst_z(&cal.accel, &accel_truth, false);
    eprintln!("accel: worst {name} at {z:.2} SE");
    assert!(z < 3.0, "accel {name}: {z:.2} SE from the truth");

    // Residual on an independent run, turn-on draws off (a one-run calibration cannot know
    // the next run's): compensated dwell means against the true rate, versus the noise floor
    // (the same run's dwell means against the true indicated values), both less their run
    // mean — the slow part of the bias instability (the GM sections of 10³…10⁴ s) moves a
    // run's bias by ~0.2 deg/h from run to run, which no calibration of another run can know.
    // For white noise the ratio is √(1 + p/n) ≈ 1.14 (p = 7 terms, n = 24 dwells); 2 is the
    // issue's bound.
    let mut quiet = m.clone();
    for a in quiet
        .gyro
        .axes
        .iter_mut()
        .chain(quiet.accel.as_mut().unwrap().axes.iter_mut())
    {
        a.turn_on = Default::default();
    }
    let fit = calibrate::calibrate(&run(&quiet, &cal_scene, 2).dwells, Options::default()).unwrap();
    let check = run(&quiet, &cal_scene, 3);
    let gyro = TriadInverse::new(fit.gyro.terms).unwrap();
    let accel = TriadInverse::new(fit.accel.terms).unwrap();
    let (mut resid, mut floor) = (Vec::new(), Vec::new());
    for d in &check.dwells {
        let f = accel.input(&d.accel, &[0.0; 3]);
        let w = gyro.input(&d.gyro, &f);
        let y = quiet
            .gyro
            .terms
            .indicated(&d.rate_rad_s, &d.specific_force_m_s2);
        resid.push([0, 1, 2].map(|i| w[i] - d.rate_rad_s[i]));
        floor.push([0, 1, 2].map(|i| d.gyro[i] - y[i]));
    }
    for i in 0..3 {
        let (r, f) = (spread(&resid, i), spread(&floor, i));
        eprintln!("axis {i}: residual / floor = {:.3}", r / f);
        assert!(
            r < 2.0 * f,
            "axis {i}: residual {:.4} deg/h, floor {:.4} deg/h",
            r / DEG_H,
            f / DEG_H
        );
    }
}

/// The RMS about their mean of component `i` of `v`.
fn spread(v: &[Vec3], i: usize) -> f64 {
    let n = v.len() as f64;
    let mean = v.iter().map(|x| x[i]).sum::<f64>() / n;
    (v.iter().map(|x| (x[i] - mean).powi(2)).sum::<f64>() / n).sqrt()
}

#[test]
fn six_static_attitudes_show_the_stated_g_sensitivity() {
    let m = model();
    // The spec's own scene and seed: ±x, ±y, ±z up, at rest — the samples `sagnac sim`
    // writes for it (`the_cli_writes_the_six_attitude_samples`).
    let s = scene("six_attitudes");
    let r = run(&m, &s, s.scene.seed);
    let truth = effective(&m.gyro.terms, &r.turn_on[..3]);
    for k in 0..3 {
        let (up, down) = (2 * k, 2 * k + 1);
        for i in 0..3 {
            // (ȳ(+k) − ȳ(−k)) / 2g = (1 + δS)·G_ik; its SE from the run's own block means.
            let est = (r.dwells[up].gyro[i] - r.dwells[down].gyro[i]) / (2.0 * G);
            let se = (r.gyro_se[up][i].powi(2) + r.gyro_se[down][i].powi(2)).sqrt() / (2.0 * G);
            // 3 SE: t(9 dof per block estimate) two-sided coverage ≈ 98.5 %.
            let z = (est - truth.g[i][k]).abs() / se;
            assert!(
                z < 3.0,
                "G[{i}][{k}]: {:.3} vs {:.3} deg/h/g, {z:.2} SE",
                est * G / DEG_H,
                truth.g[i][k] * G / DEG_H
            );
        }
    }
    // The largest stated term (1 deg/h/g on x) stands out of the noise.
    let est = (r.dwells[0].gyro[0] - r.dwells[1].gyro[0]) / (2.0 * G);
    let se = (r.gyro_se[0][0].powi(2) + r.gyro_se[1][0].powi(2)).sqrt() / (2.0 * G);
    assert!(
        est / se > 3.0,
        "G_xx = {:.3} deg/h/g is not resolved",
        est * G / DEG_H
    );
}

#[test]
fn the_matlab_export_is_pinned() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../spec/imu_triad.yaml");
    let checked = sagnac_compiler::compile_file(&path).unwrap();
    let script = sagnac_compiler::export::matlab(&checked.ir);
    insta::assert_snapshot!("imu_triad_matlab", script);
    // The CLI prints the same script, and writes it atomically with --out.
    let out = sagnac_tests::sagnac()
        .args(["export", "--matlab"])
        .arg(&path)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    assert_eq!(String::from_utf8(out.stdout).unwrap(), script);
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("imu.m");
    let st = sagnac_tests::sagnac()
        .args(["export", "--matlab", "--out"])
        .arg(&file)
        .arg(&path)
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(0));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), script);
    // Never over an input.
    let st = sagnac_tests::sagnac()
        .args(["export", "--matlab", "--out"])
        .arg(&path)
        .arg(&path)
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(1));
}

#[test]
fn a_calibration_is_written_back_with_standard_errors() {
    use sagnac_compiler::writeback::{self, imu::triad_cal, imu::triad_edits};
    let m = model();
    let r = run(&m, &scene("calibration"), 5);
    let cal = calibrate::calibrate(&r.dwells, Options::default()).unwrap();
    let (g, gs) = triad_cal(&cal.gyro, true);
    let (a, as_) = triad_cal(&cal.accel, false);
    let mut edits = triad_edits("gyro", &g, &gs, "calibrated");
    edits.extend(triad_edits("accel", &a, &as_, "calibrated"));
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../spec");
    let src = std::fs::read_to_string(dir.join("imu_triad.yaml")).unwrap();
    let out = writeback::apply("imu_triad.yaml", &src, &dir, &edits).unwrap();
    assert!(out.contains("std_err:"), "{out}");
    // The written spec reads back to the fitted terms (shortest round-trip digits).
    let back = sagnac_compiler::compile_str("imu_triad.yaml", &out, &dir)
        .unwrap()
        .ir
        .imu_model()
        .unwrap();
    for i in 0..3 {
        for j in 0..3 {
            let (w, f) = (
                back.gyro.terms.sensitivity[i][j],
                cal.gyro.terms.sensitivity[i][j],
            );
            assert!((w - f).abs() < 1e-15, "K[{i}][{j}]: {w} vs {f}");
            let (w, f) = (back.gyro.terms.g[i][j], cal.gyro.terms.g[i][j]);
            assert!(
                (w - f).abs() <= 1e-12 * f.abs().max(1e-12),
                "G[{i}][{j}]: {w} vs {f}"
            );
            let (w, f) = (
                back.accel.as_ref().unwrap().terms.sensitivity[i][j],
                cal.accel.terms.sensitivity[i][j],
            );
            assert!((w - f).abs() < 1e-15, "accel K[{i}][{j}]: {w} vs {f}");
        }
        let (w, f) = (back.gyro.terms.bias[i], cal.gyro.terms.bias[i]);
        assert!((w - f).abs() <= 1e-12 * f.abs(), "b[{i}]: {w} vs {f}");
    }
    // The comments and the rest of the file survive.
    assert!(out.contains("# \"Input rate (max) ±490 °/sec\""));
    // A replaced block value's key line no longer says ILLUSTRATIVE.
    assert!(!out.contains("ILLUSTRATIVE, axis toward axis"), "{out}");
}

#[test]
fn check_summarises_the_triads() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let out = sagnac_tests::sagnac()
        .current_dir(&root)
        .args(["check", "spec/imu_triad.yaml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(0));
    insta::assert_snapshot!("imu_triad_check", String::from_utf8(out.stdout).unwrap());
}

/// The `std_err:` blocks of a spec `sagnac calibrate` wrote, gyro then accelerometer, as
/// triad terms in SI (sensitivity: the scale-factor SEs on the diagonal, the misalignment
/// SEs off it).
fn written_std_err(text: &str) -> Vec<TriadTerms> {
    let numbers = |line: &str| -> Vec<f64> {
        let value = line.split('#').next().unwrap().split_once(':').unwrap().1;
        value
            .split(['[', ']', ','])
            .filter_map(|t| {
                let mut w = t.split_whitespace();
                let v: f64 = w.next()?.parse().ok()?;
                let k = match w.next() {
                    None => 1.0,
                    Some("mrad") => 1e-3,
                    Some("ppm") => 1e-6,
                    Some("deg/h") => DEG_H,
                    Some("mg") => 1e-3 * G,
                    Some("deg/h/g") => DEG_H / G,
                    Some(u) => panic!("unit {u} in {line}"),
                };
                Some(v * k)
            })
            .collect()
    };
    let mut out: Vec<TriadTerms> = Vec::new();
    let mut inside = false;
    for line in text.lines() {
        let indent = line.len() - line.trim_start().len();
        if line.trim() == "std_err:" {
            out.push(TriadTerms::IDEAL);
            out.last_mut().unwrap().sensitivity = [[0.0; 3]; 3];
            inside = true;
            continue;
        }
        if !inside || indent <= 4 {
            inside = false;
            continue;
        }
        let t = out.last_mut().unwrap();
        let v = numbers(line);
        match line.trim().split(':').next().unwrap() {
            "bias" => t.bias.copy_from_slice(&v),
            "scale_factor_error" => (0..3).for_each(|i| t.sensitivity[i][i] = v[i]),
            "misalignment" => (0..9)
                .filter(|k| k / 3 != k % 3)
                .for_each(|k| t.sensitivity[k / 3][k % 3] = v[k]),
            "g_sensitivity" => (0..9).for_each(|k| t.g[k / 3][k % 3] = v[k]),
            other => panic!("std_err.{other}"),
        }
    }
    out
}

#[test]
fn sim_then_calibrate_through_the_cli_recovers_the_triads() {
    // `sagnac sim` writes the spec's calibration scene, `sagnac calibrate` fits it and writes
    // the spec back; every misalignment, scale-factor and g-sensitivity coefficient of the
    // written spec lies within 3 of its written SEs of the truth that run saw (t(17 dof):
    // two-sided coverage 99.2 % per coefficient).
    let root = sagnac_tests::root();
    let spec_path = root.join("spec/imu_triad.yaml");
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("cal.csv");
    let out = dir.path().join("calibrated.yaml");
    let st = sagnac_tests::sagnac()
        .args(["sim", "--scene", "calibration", "--out"])
        .arg(&rec)
        .arg(&spec_path)
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(0));
    let header = std::fs::read_to_string(&rec).unwrap();
    assert!(
        header.starts_with("t_s,gyro_x,gyro_y,gyro_z,accel_x,accel_y,accel_z,temp_c\n"),
        "{}",
        &header[..80]
    );
    let run = sagnac_tests::sagnac()
        .args(["calibrate", "--out"])
        .arg(&out)
        .arg(&spec_path)
        .arg(&rec)
        .output()
        .unwrap();
    let stdout = String::from_utf8(run.stdout).unwrap();
    assert_eq!(
        run.status.code(),
        Some(0),
        "{stdout}{}",
        String::from_utf8_lossy(&run.stderr)
    );
    assert!(stdout.contains("g-sensitivity"), "{stdout}");
    let text = std::fs::read_to_string(&out).unwrap();
    let written = sagnac_compiler::compile_file(&out)
        .unwrap_or_else(|d| panic!("{}", d.render_plain()))
        .ir
        .imu_model()
        .unwrap();
    let se = written_std_err(&text);
    assert_eq!(se.len(), 2, "{text}");
    // The run's turn-on draws: the same model, scene and seed in process.
    let m = model();
    let s = scene("calibration");
    let turn_on = ImuSceneSim::new(&m, &s, None).unwrap().turn_on();
    let fit = |terms: TriadTerms, std_err: TriadTerms| TriadFit {
        terms,
        std_err,
        residual_rms: [0.0; 3],
        dof: 17,
    };
    let gyro = fit(written.gyro.terms, se[0]);
    let (z, name) = worst_z(&gyro, &effective(&m.gyro.terms, &turn_on[..3]), true);
    eprintln!("CLI gyro: worst {name} at {z:.2} SE");
    assert!(z < 3.0, "gyro {name}: {z:.2} SE from the truth");
    let accel = fit(written.accel.as_ref().unwrap().terms, se[1]);
    let truth = effective(&m.accel.as_ref().unwrap().terms, &turn_on[3..]);
    let (z, name) = worst_z(&accel, &truth, false);
    eprintln!("CLI accel: worst {name} at {z:.2} SE");
    assert!(z < 3.0, "accel {name}: {z:.2} SE from the truth");
}

#[test]
fn the_cli_refuses_data_that_cannot_separate_the_terms() {
    // Twelve static faces and no rotation: the gyros' scale factors and misalignments have
    // no input at all, and calibrate says what to record instead of fitting.
    let root = sagnac_tests::root();
    let faces =
        "{+x: 0 deg/s}, {-x: 0 deg/s}, {+y: 0 deg/s}, {-y: 0 deg/s}, {+z: 0 deg/s}, {-z: 0 deg/s}";
    let spec = std::fs::read_to_string(root.join("spec/imu_triad.yaml")).unwrap()
        + "  static_only:\n    sample_rate: 10 Hz\n    duration: 120 s\n"
        + &format!("    rate: {{steps: {{dwell: 10 s, rates: [{faces}, {faces}]}}}}\n");
    let dir = tempfile::tempdir().unwrap();
    let spec_path = dir.path().join("imu.yaml");
    std::fs::write(&spec_path, spec).unwrap();
    let rec = dir.path().join("static.npy");
    let st = sagnac_tests::sagnac()
        .args(["sim", "--scene", "static_only", "--out"])
        .arg(&rec)
        .arg(&spec_path)
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(0));
    let run = sagnac_tests::sagnac()
        .args(["calibrate", "--scene", "static_only"])
        .arg(&spec_path)
        .arg(&rec)
        .output()
        .unwrap();
    let err = String::from_utf8(run.stderr).unwrap();
    assert_eq!(run.status.code(), Some(1), "{err}");
    assert!(err.contains("calibration refused"), "{err}");
    assert!(err.contains("rotate the table about each axis"), "{err}");
    // Never over an input.
    let run = sagnac_tests::sagnac()
        .args(["calibrate", "--scene", "static_only", "--out"])
        .arg(&rec)
        .arg(&spec_path)
        .arg(&rec)
        .output()
        .unwrap();
    assert_eq!(run.status.code(), Some(1));
}

#[test]
fn the_cli_writes_the_six_attitude_samples() {
    // `sagnac sim --scene six_attitudes` writes, bit for bit, the samples the six-attitude
    // test analyses (same model, scene and seed).
    let root = sagnac_tests::root();
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("six.csv");
    let st = sagnac_tests::sagnac()
        .args(["sim", "--scene", "six_attitudes", "--out"])
        .arg(&rec)
        .arg(root.join("spec/imu_triad.yaml"))
        .status()
        .unwrap();
    assert_eq!(st.code(), Some(0));
    let text = std::fs::read_to_string(&rec).unwrap();
    let (m, s) = (model(), scene("six_attitudes"));
    let sim = ImuSceneSim::new(&m, &s, None).unwrap();
    let mut lines = text.lines().skip(1);
    let mut rows = 0;
    for x in sim {
        let a = x.output.accel.unwrap();
        let want = [
            x.t_s,
            x.output.gyro[0].u_v,
            x.output.gyro[1].u_v,
            x.output.gyro[2].u_v,
            a[0].u_v,
            a[1].u_v,
            a[2].u_v,
            x.output.gyro[0].temp_gyro_k - 273.15,
        ];
        let line = lines.next().expect("as many rows as samples");
        let got: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(got, want, "row {rows}");
        rows += 1;
    }
    assert!(lines.next().is_none());
    assert_eq!(rows, 60_000);
}

#[test]
fn attitudes_and_the_earth_rate_in_the_body_frame() {
    let root = sagnac_tests::root().join("spec");
    let src = std::fs::read_to_string(root.join("imu_triad.yaml")).unwrap()
        + "  nose_up:\n    sample_rate: 100 Hz\n    duration: 10 s\n    \
           attitude: {roll: 0 deg, pitch: 90 deg}\n  \
           turning:\n    sample_rate: 100 Hz\n    duration: 10 s\n    attitude: -y up\n    \
           latitude: 30 deg\n    rate: 36 deg/s\n";
    let ir = sagnac_compiler::compile_str("imu.yaml", &src, &root)
        .unwrap_or_else(|d| panic!("{}", d.render_plain()))
        .ir;
    // Pitched nose up 90°: the body's -x points up (f = g·(−sin θ, …)).
    let s = ir.imu_scene("nose_up").unwrap();
    let f = s.inputs(0, 0.0, 0.0).specific_force_m_s2;
    assert!(
        (f[0] + G).abs() < 1e-12 && f[1].abs() < 1e-12 && f[2].abs() < 1e-9,
        "{f:?}"
    );
    // -y up, turning at 36 deg/s for one full turn at 30° N: the table rate along -y plus
    // Ω·sin L up; the horizontal Earth rate turns with the table, its magnitude Ω·cos L.
    let s = ir.imu_scene("turning").unwrap();
    let omega = sagnac_runtime::imu::scene::EARTH_RATE;
    let w = 36f64.to_radians();
    for k in 0..1000 {
        let t = k as f64 * 0.01;
        let r = s.inputs(0, t, w).rate_rad_s;
        assert!((r[1] + w + omega * 0.5).abs() < 1e-15, "t = {t}: {r:?}");
        let horizontal = (r[0] * r[0] + r[2] * r[2]).sqrt();
        assert!((horizontal - omega * 30f64.to_radians().cos()).abs() < 1e-18);
    }
    // North starts along the axis after y (z) and turns the other way in the body frame.
    let r = s.inputs(0, 2.5, w).rate_rad_s; // a quarter turn
    assert!(r[2].abs() < 1e-18, "{r:?}");
}
