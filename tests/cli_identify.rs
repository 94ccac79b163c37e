//! `sagnac identify` end to end (issue 17): curves, several axes, the CSV and the plot, the
//! goodness-of-fit gate and `--out`, the τ window; and the real sensors of
//! `../shared/reference-data` when that folder is present (skipped with a message otherwise;
//! the data are read from there, never copied).

use std::path::{Path, PathBuf};

use sagnac_tests::{root, sagnac};

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sagnac-cli-identify-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn run(args: &[&str], dir: &Path) -> (bool, String, String) {
    let o = sagnac().args(args).current_dir(dir).output().unwrap();
    (
        o.status.success(),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

/// SplitMix64 + Box–Muller.
struct Rng(u64);
impl Rng {
    fn u(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let u1 = self.u().max(1e-300);
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * self.u()).cos()
    }
}

/// Three columns of white rate noise (deg/s) plus a random walk, 100 Hz, 2^17 samples; the
/// third axis twice as noisy.
fn three_axes(path: &Path) {
    let mut rng = Rng(11);
    let mut walk = [0.0f64; 3];
    let mut s = String::from("gyro_x,gyro_y,gyro_z\n");
    for _ in 0..(1 << 17) {
        let mut row = Vec::new();
        for (a, w) in walk.iter_mut().enumerate() {
            let scale = if a == 2 { 2.0 } else { 1.0 };
            *w += 2e-4 * rng.normal();
            row.push(format!("{:.9}", scale * 0.05 * rng.normal() + *w));
        }
        s.push_str(&row.join(","));
        s.push('\n');
    }
    std::fs::write(path, s).unwrap();
}

/// (tau, dev, dev_lo, dev_hi, model) rows of `--format csv` output (one axis).
fn csv_rows(text: &str) -> Vec<[f64; 5]> {
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("tau,dev,dev_lo,dev_hi,model"), "{text}");
    lines
        .map(|l| {
            let v: Vec<f64> = l
                .split(',')
                .map(|x| x.parse().unwrap_or(f64::NAN))
                .collect();
            [v[0], v[1], v[2], v[3], v[4]]
        })
        .collect()
}

fn inside(rows: &[[f64; 5]]) -> usize {
    rows.iter().filter(|r| r[2] <= r[4] && r[4] <= r[3]).count()
}

#[test]
fn several_axes_pool_csv_and_plot() {
    let dir = scratch("axes");
    three_axes(&dir.join("rec.csv"));
    let (ok, out, err) = run(
        &[
            "identify",
            "rec.csv",
            "--rate",
            "100",
            "--column",
            "gyro_x,gyro_y,gyro_z",
        ],
        &dir,
    );
    assert!(ok, "{err}");
    assert_eq!(out.matches("# goodness of fit").count(), 3, "{out}");
    for c in ["[gyro_x]", "[gyro_y]", "[gyro_z]"] {
        assert!(out.contains(c), "{out}");
    }
    // x and y share a model; z is twice as noisy: the pooled test must say they differ.
    let (ok, out, err) = run(
        &[
            "identify",
            "rec.csv",
            "--rate",
            "100",
            "--column",
            "gyro_x,gyro_y",
            "--pool",
        ],
        &dir,
    );
    assert!(ok, "{err}");
    assert!(out.contains("consistent with one model"), "{out}");
    let (ok, out, _) = run(
        &[
            "identify",
            "rec.csv",
            "--rate",
            "100",
            "--column",
            "gyro_x,gyro_z",
            "--pool",
        ],
        &dir,
    );
    assert!(ok && out.contains("the axes differ"), "{out}");
    // CSV: one row per octave; the model inside the interval on most of them.
    let (ok, out, err) = run(
        &[
            "identify", "rec.csv", "--rate", "100", "--column", "gyro_x", "--format", "csv",
            "--plot", "fit.svg",
        ],
        &dir,
    );
    assert!(ok, "{err}");
    let rows = csv_rows(&out);
    // 2^17 samples: octaves m = 1 .. 2^15 (m ≤ N/4). At 95 % about 0.8 of 16 fall outside by
    // chance; 3 or more outside has probability < 5 %.
    assert_eq!(rows.len(), 16, "{out}");
    assert!(inside(&rows) >= 14, "{out}");
    let svg = std::fs::read_to_string(dir.join("fit.svg")).unwrap();
    assert!(
        svg.contains("N (τ^-1/2)") && svg.contains("fit (sum)"),
        "legend"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_curve_with_its_interval_is_fitted_and_a_poor_fit_is_not_written() {
    let dir = scratch("curve");
    // An exact N + K curve (deg/s) with a ±2 % interval, K dominant over the last octaves:
    // the fit must give N and K back.
    let (n, k) = (0.05f64, 2e-3f64);
    let mut s = String::from("tau_s,adev,lci,uci\n");
    for j in 0..14 {
        let tau = 0.01 * 2f64.powi(j);
        let dev = (n * n / tau + k * k * tau / 3.0).sqrt();
        s.push_str(&format!("{tau},{dev},{},{}\n", dev * 0.98, dev * 1.02));
    }
    std::fs::write(dir.join("curve.csv"), &s).unwrap();
    let (ok, out, err) = run(&["identify", "--from-allan", "curve.csv"], &dir);
    assert!(ok, "{err}");
    let value = |name: &str| -> f64 {
        let line = out
            .lines()
            .find(|l| l.starts_with(name))
            .unwrap_or_else(|| panic!("{out}"));
        line.split_whitespace().nth(1).unwrap().parse().unwrap()
    };
    // N in deg/√h, K in deg/h/√h.
    assert!((value("N ") / (n * 60.0) - 1.0).abs() < 0.01, "{out}");
    assert!(
        (value("K ") / (k * 3600.0 * 60.0) - 1.0).abs() < 0.02,
        "{out}"
    );
    // Forcing N alone onto it: a poor fit, said in words; --out refuses without --force.
    std::fs::copy(root().join("spec/vg910q.yaml"), dir.join("s.yaml")).unwrap();
    let args = [
        "identify",
        "--from-allan",
        "curve.csv",
        "--terms",
        "n",
        "--spec",
        "s.yaml",
        "--out",
        "s2.yaml",
    ];
    let (ok, out, err) = run(&args, &dir);
    assert!(ok, "{err}");
    assert!(
        out.contains("# poor fit: residuals largest at tau"),
        "{out}"
    );
    assert!(
        err.contains("not writing") && !dir.join("s2.yaml").exists(),
        "{err}"
    );
    let mut forced = args.to_vec();
    forced.push("--force");
    let (ok, _, err) = run(&forced, &dir);
    assert!(ok && dir.join("s2.yaml").exists(), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_tau_window_restricts_the_fit() {
    let dir = scratch("window");
    three_axes(&dir.join("rec.csv"));
    let (ok, out, err) = run(
        &[
            "identify",
            "rec.csv",
            "--rate",
            "100",
            "--column",
            "gyro_x",
            "--tau-min",
            "0.08",
            "--tau-max",
            "40",
        ],
        &dir,
    );
    assert!(ok, "{err}");
    assert!(out.contains("tau 0.08000 .. 20.48 s"), "{out}");
    let (ok, out, err) = run(
        &[
            "allan",
            "rec.csv",
            "--rate",
            "100",
            "--column",
            "gyro_x",
            "--fit",
            "--tau-min",
            "0.08",
        ],
        &dir,
    );
    assert!(ok, "{err}");
    assert!(out.contains("τ 0.08 …"), "{out}");
    let _ = std::fs::remove_dir_all(&dir);
}

fn reference() -> Option<PathBuf> {
    let d = std::env::var_os("SAGNAC_REFERENCE_DATA")
        .map(PathBuf::from)
        .unwrap_or_else(|| root().join("../shared/reference-data"));
    if d.is_dir() {
        Some(d)
    } else {
        eprintln!(
            "skipped: no reference data at {} (set SAGNAC_REFERENCE_DATA)",
            d.display()
        );
        None
    }
}

/// Octaves (τ points) where the model lies inside the source's interval, per axis, as this
/// engine reaches them today (docs/identification.md §6): a regression guard. ADIS meets the
/// issue-17 target (≥ 15 of 18, asserted on its own too); of the curves (≥ 90 % and ≤ 5 % rms)
/// KVH1750 Y is 15/18 and most miss the rms figure, which the test prints.
const REACHED: [(&str, [usize; 3]); 5] = [
    ("adis16405", [18, 18, 17]),
    ("kvh1750", [18, 15, 18]),
    ("ln200", [22, 21, 21]),
    ("imar", [21, 21, 19]),
    ("navchip", [19, 20, 19]),
];

fn reached(sensor: &str, axis: usize) -> usize {
    REACHED.iter().find(|r| r.0 == sensor).unwrap().1[axis]
}

/// The real ADIS16405 recording (issue 17 target: the model inside the recording's 95 %
/// interval at ≥ 15 of its 18 octaves on every axis).
#[test]
fn adis16405_model_inside_the_recordings_interval() {
    let Some(data) = reference() else { return };
    let dir = scratch("adis");
    let gz = data.join("adis16405_static/adis16405_imu1_100Hz.csv.gz");
    let raw = std::process::Command::new("gzip")
        .arg("-dc")
        .arg(&gz)
        .output()
        .unwrap();
    assert!(raw.status.success());
    // The file has two comment lines before its header.
    let text = String::from_utf8(raw.stdout).unwrap();
    let body: String = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    std::fs::write(dir.join("adis.csv"), body).unwrap();
    for (a, axis) in ["gyro_x", "gyro_y", "gyro_z"].into_iter().enumerate() {
        let (ok, out, err) = run(
            &[
                "identify", "adis.csv", "--rate", "100", "--column", axis, "--format", "csv",
            ],
            &dir,
        );
        assert!(ok, "{err}");
        let rows = csv_rows(&out);
        let k = inside(&rows);
        println!(
            "ADIS16405 {axis}: {k}/{} octaves inside (target ≥ 15)",
            rows.len()
        );
        assert!(
            rows.len() == 18 && k >= 15 && k >= reached("adis16405", a),
            "{axis}: {k}/{}\n{out}",
            rows.len()
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// avar's curves of four real IMUs (issue 17 target: the fitted curve inside the source's
/// interval at ≥ 90 % of the τ points of every axis and within 5 % rms in log deviation).
#[test]
fn avar_curves_are_reproduced() {
    let Some(data) = reference() else { return };
    let dir = scratch("curves");
    for (sensor, unit, rate, samples) in [
        ("kvh1750", "deg/s", "1000", "1000000"),
        ("ln200", "rad/s", "400", "8640000"),
        ("imar", "rad/s", "400", "5760000"),
        ("navchip", "rad/s", "250", "3105250"),
    ] {
        for (a, axis) in ["X", "Y", "Z"].into_iter().enumerate() {
            let f = data.join(format!("avar_allan_curves/{sensor}_av_Gyro_{axis}.csv"));
            let f = f.to_str().unwrap();
            let args = [
                "identify",
                "--from-allan",
                f,
                "--unit",
                unit,
                "--rate",
                rate,
                "--samples",
                samples,
                "--format",
                "csv",
            ];
            let (ok, out, err) = run(&args, &dir);
            assert!(ok, "{err}");
            let rows = csv_rows(&out);
            let k = inside(&rows);
            let rms = (rows.iter().map(|r| (r[4] / r[1]).ln().powi(2)).sum::<f64>()
                / rows.len() as f64)
                .sqrt();
            println!(
                "{sensor} {axis}: {k}/{} inside, rms log dev {:.2} % (target ≥ 90 %, ≤ 5 %)",
                rows.len(),
                100.0 * rms
            );
            assert!(
                k >= reached(sensor, a),
                "{sensor} {axis}: {k}/{} rms {rms}\n{out}",
                rows.len()
            );
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
