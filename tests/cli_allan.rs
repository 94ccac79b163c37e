//! `sagnac allan` end to end: CSV and .npy inputs agree with each other and with the library,
//! bad CSV lines and NaN samples are reported with their line, the plot is written.

use assert_cmd::assert::OutputAssertExt;
use sagnac_tests::sagnac;
use std::path::{Path, PathBuf};

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sagnac-cli-allan-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d.join(name)
}

/// Integer-valued noisy samples (so f64, i16, i32 and CSV hold exactly the same numbers).
fn samples(n: usize) -> Vec<i64> {
    let mut s = 12345u64;
    let mut acc = 0i64;
    (0..n)
        .map(|_| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let step = ((s >> 33) % 201) as i64 - 100;
            acc += step / 20; // a little random walk on top of white noise
            1000 + step + acc / 50
        })
        .collect()
}

/// Minimal .npy (v1.0) writer for the tests: `descr` like "<f8", shape (rows[, cols]).
fn write_npy(path: &Path, descr: &str, shape: &[usize], data: &[u8]) {
    let shape_s = match shape {
        [n] => format!("({n},)"),
        [n, c] => format!("({n}, {c})"),
        _ => unreachable!(),
    };
    let mut header =
        format!("{{'descr': '{descr}', 'fortran_order': False, 'shape': {shape_s}, }}");
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend_from_slice(&(header.len() as u16).to_le_bytes());
    bytes.extend_from_slice(header.as_bytes());
    bytes.extend_from_slice(data);
    std::fs::write(path, bytes).unwrap();
}

/// Parse `tau,m,n,dev,dev_lo,dev_hi` output.
fn parse_csv(out: &[u8]) -> Vec<[f64; 6]> {
    let s = std::str::from_utf8(out).unwrap();
    let mut lines = s.lines();
    assert_eq!(lines.next(), Some("tau,m,n,dev,dev_lo,dev_hi"));
    lines
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|f| f.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3], v[4], v[5]]
        })
        .collect()
}

fn run_ok(args: &[&str]) -> Vec<u8> {
    let out = sagnac().args(args).output().unwrap();
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

#[test]
fn csv_and_npy_inputs_agree() {
    let y = samples(5000);
    let rate = 200.0;
    // CSV with a time column: the rate comes from t_s.
    let csv = tmp("rec.csv");
    let mut s = String::from("# recorded on a test bench\nt_s,rate_dps,temp_c\n");
    for (k, v) in y.iter().enumerate() {
        s.push_str(&format!("{},{v},25.0\n", k as f64 / rate));
    }
    std::fs::write(&csv, s).unwrap();
    let a = parse_csv(&run_ok(&[
        "allan",
        csv.to_str().unwrap(),
        "--column",
        "rate_dps",
        "--format",
        "csv",
    ]));
    // One number per line, comments skipped, --rate.
    let bare = tmp("bare.txt");
    let s: String = std::iter::once("# bare\n".to_string())
        .chain(y.iter().map(|v| format!("{v}\n")))
        .collect();
    std::fs::write(&bare, s).unwrap();
    let b = parse_csv(&run_ok(&[
        "allan",
        bare.to_str().unwrap(),
        "--rate",
        "200",
        "--format",
        "csv",
    ]));
    // .npy f64 1-D and i16 1-D (exact integer path) and 2-D f64 with t_s in column 0.
    let f8 = tmp("rec_f8.npy");
    let data: Vec<u8> = y.iter().flat_map(|&v| (v as f64).to_le_bytes()).collect();
    write_npy(&f8, "<f8", &[y.len()], &data);
    let c = parse_csv(&run_ok(&[
        "allan",
        f8.to_str().unwrap(),
        "--rate",
        "200",
        "--format",
        "csv",
    ]));
    let f4 = tmp("rec_f4.npy");
    let data: Vec<u8> = y.iter().flat_map(|&v| (v as f32).to_le_bytes()).collect();
    write_npy(&f4, "<f4", &[y.len()], &data);
    let g = parse_csv(&run_ok(&[
        "allan",
        f4.to_str().unwrap(),
        "--rate",
        "200",
        "--format",
        "csv",
    ]));
    let i2 = tmp("rec_i2.npy");
    let data: Vec<u8> = y.iter().flat_map(|&v| (v as i16).to_le_bytes()).collect();
    write_npy(&i2, "<i2", &[y.len()], &data);
    let d = parse_csv(&run_ok(&[
        "allan",
        i2.to_str().unwrap(),
        "--rate",
        "200",
        "--format",
        "csv",
    ]));
    let two = tmp("rec_2d.npy");
    let data: Vec<u8> = y
        .iter()
        .enumerate()
        .flat_map(|(k, &v)| [k as f64 / rate, v as f64])
        .flat_map(f64::to_le_bytes)
        .collect();
    write_npy(&two, "<f8", &[y.len(), 2], &data);
    let e = parse_csv(&run_ok(&[
        "allan",
        two.to_str().unwrap(),
        "--format",
        "csv",
    ]));

    // Library reference on the same numbers.
    let yf: Vec<f64> = y.iter().map(|&v| v as f64).collect();
    let theta = sagnac_runtime::analysis::Theta::from_rate(&yf, 1.0 / rate).unwrap();
    let opts = sagnac_runtime::analysis::AllanOptions::default();
    let lib = sagnac_runtime::analysis::allan(&theta, &opts).unwrap();
    assert_eq!(a.len(), lib.len());
    for (k, p) in lib.iter().enumerate() {
        // CSV prints shortest round-trip floats: the f64 paths are bit-equal; the integer
        // path differs only by f64 rounding of θ (≤ 1e-12 relative here, N = 5000).
        for r in [&a, &b, &c, &e, &g] {
            assert_eq!(r[k][1] as usize, p.m);
            assert_eq!(r[k][2] as usize, p.n);
            assert!((r[k][0] / p.tau - 1.0).abs() < 1e-15);
            assert!((r[k][3] / p.dev - 1.0).abs() < 1e-14, "m {}", p.m);
        }
        assert!((d[k][3] / p.dev - 1.0).abs() < 1e-12, "i16 m {}", p.m);
        assert!(a[k][4] < a[k][3] && a[k][3] < a[k][5]);
    }
}

#[test]
fn bad_csv_line_is_reported() {
    let f = tmp("bad.csv");
    std::fs::write(&f, "t_s,rate\n0,1\n0.1,2\n# comment\n0.2,abc\n0.3,4\n").unwrap();
    let out = sagnac()
        .args(["allan", f.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.csv:5:") && err.contains("abc"), "{err}");

    // NaN: line and sample index.
    let f = tmp("nan.csv");
    let mut s = String::from("t_s,rate\n");
    for k in 0..20 {
        s.push_str(&format!(
            "{},{}\n",
            k as f64 * 0.5,
            if k == 7 { "NaN".into() } else { k.to_string() }
        ));
    }
    std::fs::write(&f, s).unwrap();
    let out = sagnac()
        .args(["allan", f.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("nan.csv:9:") && err.contains("sample 7"),
        "{err}"
    );

    // A time gap names its own line, not a correct step before it (issue 15 item 12: one
    // jitter rule for every command, against the median step).
    let f = tmp("gap.csv");
    std::fs::write(&f, "t_s,rate\n0,1\n1,2\n2,3\n4,4\n5,5\n6,6\n").unwrap();
    let out = sagnac()
        .args(["allan", f.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(
        String::from_utf8_lossy(&out.stderr)
            .contains("gap.csv:5: time step 2 s, the median step is 1 s")
    );
}

#[test]
fn plot_and_fit_written() {
    let y = samples(20000);
    let f = tmp("plot_in.txt");
    std::fs::write(&f, y.iter().map(|v| format!("{v}\n")).collect::<String>()).unwrap();
    let svg = tmp("out.svg");
    let _ = std::fs::remove_file(&svg);
    let out = run_ok(&[
        "allan",
        f.to_str().unwrap(),
        "--rate",
        "100",
        "--fit",
        "--plot",
        svg.to_str().unwrap(),
        "--format",
        "json",
    ]);
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.trim_end().ends_with("</svg>"));
    assert!(text.contains("<text") && text.contains("fit (sum)"));
    let json = String::from_utf8(out).unwrap();
    assert!(
        json.contains("\"fit\":{") && json.contains("\"N\":{\"value\":"),
        "{json}"
    );
    // Table format prints the fit table in engineering units.
    let t = String::from_utf8(run_ok(&[
        "allan",
        f.to_str().unwrap(),
        "--rate",
        "100",
        "--fit",
    ]))
    .unwrap();
    assert!(t.contains("deg/√h") && t.contains("curve minimum"));
}

#[test]
fn usage_input_and_io_exit_codes() {
    let f = tmp("codes.txt");
    std::fs::write(
        &f,
        (0..100).map(|v| format!("{}\n", v % 7)).collect::<String>(),
    )
    .unwrap();
    let p = f.to_str().unwrap();
    // Usage (clap): 2.
    sagnac()
        .args(["allan", p, "--kind", "xdev"])
        .assert()
        .code(2);
    sagnac()
        .args(["allan", p, "--taus", "1,-2"])
        .assert()
        .code(2);
    // Input: 1 (no rate; τ beyond the record).
    sagnac().args(["allan", p]).assert().code(1);
    sagnac()
        .args(["allan", p, "--rate", "1", "--taus", "1000"])
        .assert()
        .code(1);
    // I/O: 3.
    sagnac()
        .args(["allan", "/nonexistent/x.csv", "--rate", "1"])
        .assert()
        .code(3);
    // --stride: same τ set; at m ≤ S the strided estimator is the full one.
    let full = parse_csv(&run_ok(&["allan", p, "--rate", "1", "--format", "csv"]));
    let st = parse_csv(&run_ok(&[
        "allan", p, "--rate", "1", "--format", "csv", "--stride", "8",
    ]));
    assert_eq!(full.len(), st.len());
    for (f, s) in full.iter().zip(&st) {
        assert_eq!(f[1], s[1]);
        if f[1] <= 8.0 {
            assert_eq!(f[3], s[3]);
        }
    }
    // Every estimator runs on a short record, and explicit τ lists round to samples.
    for k in ["oadev", "adev", "mdev", "ohdev", "totdev"] {
        let out = run_ok(&[
            "allan",
            p,
            "--rate",
            "10",
            "--kind",
            k,
            "--taus",
            "0.1,0.21,1",
            "--format",
            "csv",
        ]);
        let m: Vec<usize> = parse_csv(&out).iter().map(|r| r[1] as usize).collect();
        assert_eq!(m, vec![1, 2, 10], "{k}");
    }
}

/// Writes the 24 h @ 1 kHz benchmark record (8.64e7 f64 samples, 691 MB) for the
/// bounded-memory measurement; not part of the suite:
/// `cargo test -p sagnac-tests --test cli_allan -- --ignored make_24h_npy`, then
/// `/usr/bin/time -v target/release/sagnac allan /tmp/sagnac_24h.npy --rate 1000 --fit`.
#[test]
#[ignore]
fn make_24h_npy() {
    use std::io::Write;
    let n = 86_400_000usize;
    let path = std::env::temp_dir().join("sagnac_24h.npy");
    let mut header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({n},), }}");
    while (10 + header.len() + 1) % 64 != 0 {
        header.push(' ');
    }
    header.push('\n');
    let mut w = std::io::BufWriter::with_capacity(1 << 22, std::fs::File::create(&path).unwrap());
    w.write_all(b"\x93NUMPY\x01\x00").unwrap();
    w.write_all(&(header.len() as u16).to_le_bytes()).unwrap();
    w.write_all(header.as_bytes()).unwrap();
    // ARW 0.04 deg/√h (σ = 0.0211 deg/s per sample at 1 kHz), RRW 3e-5 deg/s/√s, 10 deg/s offset.
    let (sigma, k) = (0.04 / 60.0 / 1e-3f64.sqrt(), 3e-5 * 1e-3f64.sqrt());
    let mut s = 99u64;
    let mut u = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut normal = move || {
        let u1: f64 = u().max(1e-300);
        let u2: f64 = u();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    };
    let mut b = 0.0;
    for _ in 0..n {
        b += k * normal();
        let y = 10.0 + sigma * normal() + b;
        w.write_all(&y.to_le_bytes()).unwrap();
    }
    w.flush().unwrap();
}

/// `--gaps skip` (issue 17 item 8): a CSV whose t_s column jumps over dropped samples is
/// analysed over its segments — the counts are those of the differences that straddle no gap
/// (counted directly from the time stamps) — and gives the same as the same rows in a 2-D
/// .npy; without the flag the first gap is refused with its line and the way out.
#[test]
fn gaps_are_skipped_on_request() {
    let y = samples(3000);
    // Drop rows 500..520, 1400..1401 and 2200..2290 (times keep their original stamps).
    let kept: Vec<usize> = (0..3000)
        .filter(|i| !(500..520).contains(i) && *i != 1400 && !(2200..2290).contains(i))
        .collect();
    let mut text = String::from("t_s,rate\n");
    let mut rows = Vec::new();
    for &i in &kept {
        let t = i as f64 * 0.01;
        text.push_str(&format!("{t},{}\n", y[i]));
        rows.extend_from_slice(&t.to_le_bytes());
        rows.extend_from_slice(&(y[i] as f64).to_le_bytes());
    }
    let csv = tmp("gaps.csv");
    std::fs::write(&csv, &text).unwrap();
    let npy = tmp("gaps.npy");
    write_npy(&npy, "<f8", &[kept.len(), 2], &rows);
    let refused = sagnac()
        .args(["allan", csv.to_str().unwrap(), "--format", "csv"])
        .output()
        .unwrap();
    assert_eq!(refused.status.code(), Some(1));
    let msg = String::from_utf8_lossy(&refused.stderr);
    // Row 500 (the first after the gap) is file line 502 (header, 1-based).
    assert!(
        msg.contains("gaps.csv:502:") && msg.contains("--gaps skip"),
        "{msg}"
    );
    let a = parse_csv(&run_ok(&[
        "allan",
        csv.to_str().unwrap(),
        "--gaps",
        "skip",
        "--format",
        "csv",
    ]));
    let b = parse_csv(&run_ok(&[
        "allan",
        npy.to_str().unwrap(),
        "--gaps",
        "skip",
        "--format",
        "csv",
    ]));
    assert_eq!(a, b);
    assert!(a.len() >= 6);
    for p in &a {
        let m = p[1] as usize;
        assert!(
            (p[0] - m as f64 * 0.01).abs() < 1e-12,
            "τ = m·dt with dt 0.01"
        );
        // OADEV at m: windows of 2m consecutive kept rows whose stamps are consecutive.
        let direct = (0..kept.len().saturating_sub(2 * m - 1))
            .filter(|&k| kept[k + 2 * m - 1] - kept[k] == 2 * m - 1)
            .count();
        assert_eq!(p[2] as usize, direct, "m = {m}");
    }
    let id = sagnac()
        .args(["identify", csv.to_str().unwrap(), "--gaps", "skip"])
        .output()
        .unwrap();
    assert!(
        id.status.success(),
        "{}",
        String::from_utf8_lossy(&id.stderr)
    );
}
