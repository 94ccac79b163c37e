//! `sagnac compensate` on an IMU spec, end to end: `sagnac sim` writes a scene of
//! spec/imu_triad.yaml, `sagnac compensate` turns it into ω′ and f′ per axis, and those equal
//! the runtime's IMU compensator on the same samples and the scene's true ω and f within the
//! white noise the spec states.

use std::path::{Path, PathBuf};

use sagnac_runtime::imu::ImuModel;
use sagnac_runtime::imu::run::{ImuSample, ImuSceneSim};
use sagnac_runtime::imu::scene::ImuScene;
use sagnac_runtime::kernel::triad::Vec3;
use sagnac_runtime::model::GyroModel;

const DEG: f64 = 180.0 / std::f64::consts::PI;
const C0: f64 = 273.15;
/// Left out at the start of each dwell: the output chain's step response.
const SETTLE_S: f64 = 1.0;

/// spec/imu_triad.yaml without its turn-on draws and bias instability: what is left between
/// the compensated output and the truth is white noise (ARW, VRW) and the angle quantisation,
/// whose dwell mean is known from the spec. The turn-on draws are by definition unknown to a
/// compensator built from the spec.
fn white_noise_spec(dir: &Path) -> PathBuf {
    let text = std::fs::read_to_string(sagnac_tests::root().join("spec/imu_triad.yaml")).unwrap();
    let dropped = [
        "bias_instability: 0.0753",
        "turn_on:",
        "bias: 0.5 deg/h",
        "bias: 0.3 mg",
        "scale_factor: 100 ppm",
        "per_axis:",
        "z: {turn_on:",
    ];
    let kept: Vec<&str> = text
        .lines()
        .filter(|l| !dropped.iter().any(|d| l.trim_start().starts_with(d)))
        .collect();
    let path = dir.join("imu_white.yaml");
    std::fs::write(&path, kept.join("\n") + "\n").unwrap();
    path
}

fn read_csv(path: &Path) -> (String, Vec<Vec<f64>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().to_string();
    let rows = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    (header, rows)
}

fn cli(args: &[&std::ffi::OsStr]) -> (Option<i32>, String) {
    let out = sagnac_tests::sagnac().args(args).output().unwrap();
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (out.status.code(), text)
}

/// `sagnac sim --scene SCENE` of `spec` into `rec`, then `sagnac compensate` into `comp`: the
/// compensated rows and compensate's summary.
fn sim_and_compensate(
    spec: &Path,
    scene: &str,
    rec: &Path,
    comp: &Path,
) -> (Vec<Vec<f64>>, String) {
    let s = |p: &Path| p.as_os_str().to_owned();
    let (code, text) = cli(&[
        "sim".as_ref(),
        "--scene".as_ref(),
        scene.as_ref(),
        "--out".as_ref(),
        &s(rec),
        &s(spec),
    ]);
    assert_eq!(code, Some(0), "{text}");
    let (code, text) = cli(&[
        "compensate".as_ref(),
        "--out".as_ref(),
        &s(comp),
        &s(spec),
        &s(rec),
    ]);
    assert_eq!(code, Some(0), "{text}");
    let (header, got) = read_csv(comp);
    assert_eq!(
        header,
        "t_s,rate_x_dps,rate_y_dps,rate_z_dps,f_x_m_s2,f_y_m_s2,f_z_m_s2,flags"
    );
    (got, text)
}

fn model_and_scene(spec: &Path, scene: &str) -> (ImuModel, ImuScene) {
    let ir = sagnac_compiler::compile_file(spec)
        .unwrap_or_else(|d| panic!("{}", d.render_plain()))
        .ir;
    (ir.imu_model().unwrap(), ir.imu_scene(scene).unwrap())
}

/// Per dwell or block: samples, Σ(ω′ − ω), Σ(f′ − f).
type Errors = Vec<(usize, [Vec3; 2])>;

fn add_error(err: &mut (usize, [Vec3; 2]), row: &[f64], x: &ImuSample) {
    err.0 += 1;
    for i in 0..3 {
        err.1[0][i] += row[1 + i] / DEG - x.inputs.rate_rad_s[i];
        err.1[1][i] += row[4 + i] - x.inputs.specific_force_m_s2[i];
    }
}

/// The largest |mean error| in units of its white-noise σ/√n, and where. One sample's white
/// noise is N/√dt (ARW in rad/√s, VRW in m/s/√s, the same field of each axis's model).
fn worst_z(err: &Errors, model: &ImuModel, dt: f64) -> (f64, String) {
    let sigma = |axes: &[GyroModel; 3]| -> Vec3 {
        axes.each_ref()
            .map(|m| m.noise.arw_rad_per_sqrt_s / dt.sqrt())
    };
    let sig = [
        sigma(&model.gyro.axes),
        sigma(&model.accel.as_ref().unwrap().axes),
    ];
    let mut worst = (0.0f64, String::new());
    for (k, (n, sums)) in err.iter().enumerate() {
        assert!(*n > 400, "block {k}: {n} samples");
        for (c, kind) in ["rate", "f"].iter().enumerate() {
            for i in 0..3 {
                let z = (sums[c][i] / *n as f64).abs() / (sig[c][i] / (*n as f64).sqrt());
                if z > worst.0 {
                    worst = (z, format!("block {k} {kind}[{i}]"));
                }
            }
        }
    }
    worst
}

#[test]
fn sim_then_compensate_through_the_cli_gives_the_true_rate_and_force() {
    let dir = tempfile::tempdir().unwrap();
    let spec = white_noise_spec(dir.path());
    let rec = dir.path().join("cal.csv");
    let (got, text) = sim_and_compensate(&spec, "calibration", &rec, &dir.path().join("c.csv"));
    assert!(
        text.contains("samples flagged per channel: gyro_x 0"),
        "{text}"
    );
    let (_, recording) = read_csv(&rec);
    let (model, scene) = model_and_scene(&spec, "calibration");
    let sim = ImuSceneSim::new(&model, &scene, None).unwrap();
    assert!(sim.turn_on().iter().all(|&d| d == (0.0, 0.0)));
    let dt = sim.dt();
    let mut reference = model.compensator(dt).unwrap();
    assert_eq!(got.len() as u64, sim.len());

    // Per dwell, samples after the settle.
    let mut err: Errors = vec![(0, [[0.0; 3]; 2]); scene.segments.len()];
    for ((x, row), rec) in sim.zip(&got).zip(&recording) {
        // The runtime's compensator on the samples as written: bit for bit.
        let temp = [rec[7] + C0; 3];
        let e = reference.compensate(
            &[rec[1], rec[2], rec[3]],
            &temp,
            &[rec[4], rec[5], rec[6]],
            &temp,
        );
        let w = e.rate_rad_s.map(|v| v * DEG);
        let want = [x.t_s, w[0], w[1], w[2]];
        assert_eq!(row[..4], want, "t = {} s", x.t_s);
        assert_eq!(row[4..7], e.specific_force_m_s2, "t = {} s", x.t_s);
        assert_eq!(row[7], 0.0, "t = {} s: flags", x.t_s);
        if x.t_s >= scene.segments[x.segment].start_s + SETTLE_S {
            add_error(&mut err[x.segment], row, &x);
        }
    }
    // 24 dwells × 6 channels at 4.5 σ: P(any beyond) ≈ 1e-3 for Gaussian means.
    let (z, at) = worst_z(&err, &model, dt);
    eprintln!("worst dwell mean: {at} at {z:.2} σ");
    assert!(z < 4.5, "{at}: {z:.2} σ from the truth");
}

#[test]
fn a_flight_s_specific_force_is_simulated_and_compensated_back() {
    // A flight: the table turns at a constant 5 deg/s about +z while the body sees 0.2 g on x
    // and 1 g ± 0.5 g at 0.2 Hz on z. sim → compensate gives that f (and ω) back: each 5 s
    // block mean within 4.5 σ/√n of the truth (a 1 % error of the sinusoid would be ~70 σ).
    let dir = tempfile::tempdir().unwrap();
    let spec = white_noise_spec(dir.path());
    let flight = "  flight:\n    sample_rate: 100 Hz\n    duration: 60 s\n    rate: 5 deg/s\n    \
        specific_force: {x: 0.2 g, y: 0 g, z: {mean: 1 g, amplitude: 0.5 g, frequency: 0.2 Hz}}\n";
    let text = std::fs::read_to_string(&spec).unwrap() + flight;
    std::fs::write(&spec, text).unwrap();
    let (rec, comp) = (dir.path().join("flight.npy"), dir.path().join("comp.csv"));
    let (got, _) = sim_and_compensate(&spec, "flight", &rec, &comp);
    let (model, scene) = model_and_scene(&spec, "flight");
    let g = 9.806_65;
    // Lowered as written: at a quarter period the z force peaks at 1.5 g.
    let f = scene.inputs(0, 1.25, 0.0).specific_force_m_s2;
    assert!((f[0] - 0.2 * g).abs() < 1e-12 && f[1] == 0.0, "{f:?}");
    assert!((f[2] - 1.5 * g).abs() < 1e-12, "{f:?}");
    let sim = ImuSceneSim::new(&model, &scene, None).unwrap();
    let dt = sim.dt();
    assert_eq!(got.len() as u64, sim.len());
    let block = 500;
    let mut err: Errors = vec![(0, [[0.0; 3]; 2]); got.len().div_ceil(block)];
    for (k, (x, row)) in sim.zip(&got).enumerate() {
        add_error(&mut err[k / block], row, &x);
    }
    let (z, at) = worst_z(&err, &model, dt);
    eprintln!("worst block mean: {at} at {z:.2} σ");
    assert!(z < 4.5, "{at}: {z:.2} σ from the truth");
}

#[test]
fn compensate_on_an_imu_refuses_single_gyro_options_and_its_inputs() {
    let root = sagnac_tests::root();
    let spec = root.join("spec/imu_triad.yaml");
    let dir = tempfile::tempdir().unwrap();
    let rec = dir.path().join("rest.npy");
    let s = |p: &Path| p.as_os_str().to_owned();
    let (code, text) = cli(&[
        "sim".as_ref(),
        "--scene".as_ref(),
        "six_attitudes".as_ref(),
        "--out".as_ref(),
        &s(&rec),
        &s(&spec),
    ]);
    assert_eq!(code, Some(0), "{text}");
    let out = dir.path().join("comp.npy");
    let (code, text) = cli(&[
        "compensate".as_ref(),
        "--out".as_ref(),
        &s(&out),
        &s(&spec),
        &s(&rec),
    ]);
    assert_eq!(code, Some(0), "{text}");
    assert!(std::fs::read(&out).unwrap().starts_with(b"\x93NUMPY"));
    let (code, text) = cli(&[
        "compensate".as_ref(),
        "--rate-column".as_ref(),
        "rate_true_dps".as_ref(),
        "--out".as_ref(),
        &s(&out),
        &s(&spec),
        &s(&rec),
    ]);
    assert_eq!(code, Some(2), "{text}");
    assert!(
        text.contains("--rate-column is for a single gyro"),
        "{text}"
    );
    let before = std::fs::read(&rec).unwrap();
    let (code, _) = cli(&[
        "compensate".as_ref(),
        "--out".as_ref(),
        &s(&rec),
        &s(&spec),
        &s(&rec),
    ]);
    assert_eq!(code, Some(1));
    assert_eq!(
        std::fs::read(&rec).unwrap(),
        before,
        "the input is never overwritten"
    );
    // A single-gyro recording has none of the IMU's columns.
    let csv = dir.path().join("single.csv");
    std::fs::write(&csv, "t_s,output_v,temp_c\n0,0,25\n0.01,0,25\n").unwrap();
    let (code, text) = cli(&[
        "compensate".as_ref(),
        "--out".as_ref(),
        &s(&out),
        &s(&spec),
        &s(&csv),
    ]);
    assert_eq!(code, Some(1), "{text}");
    assert!(text.contains("gyro_x"), "{text}");
}
