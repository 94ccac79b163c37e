//! Issue 15, the messages and the command line: what an adversary and a new user broke in
//! the CLI's messages, exit codes, pipes and plots, each test named after what it guards;
//! and a property test over the argument space of `allan`, `identify`, `compare` and
//! `compensate` (the short default run here; the long one is `#[ignore]`d, see
//! [`cli_argument_space_long`]).

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;

use sagnac_tests::{root, sagnac};

/// A fresh temporary folder (removed on drop).
fn tmp() -> tempfile::TempDir {
    tempfile::tempdir().expect("temporary folder")
}

/// Run `sagnac ARGS` in `dir`.
fn run_in(dir: &Path, args: &[&str]) -> Output {
    sagnac()
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run sagnac")
}

fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Exit code, stdout, stderr.
fn parts(o: &Output) -> (i32, String, String) {
    (
        o.status.code().unwrap_or(-1),
        text(&o.stdout),
        text(&o.stderr),
    )
}

fn spec(name: &str) -> String {
    root().join("spec").join(name).display().to_string()
}

/// vg910q.yaml without its Ṫ terms (b_Ṫ, ΔS_Ṫ), written into `dir`.
fn spec_without_tdot(dir: &Path) -> PathBuf {
    let src = std::fs::read_to_string(root().join("spec/vg910q.yaml")).unwrap();
    let kept: String = src
        .lines()
        .filter(|l| !l.contains("bias_tdot") && !l.contains("sf_tdot"))
        .map(|l| format!("{l}\n"))
        .collect();
    let p = dir.join("notdot.yaml");
    std::fs::write(&p, kept).unwrap();
    p
}

/// 300 s of vg910q's thermal chamber at 10 Hz (t_s, rate, temperatures, u_v), simulated
/// once per test process.
fn chamber() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    let d = DIR.get_or_init(|| {
        let d = tmp();
        let o = run_in(
            d.path(),
            &[
                "sim",
                &spec("vg910q.yaml"),
                "--scene",
                "thermal_chamber",
                "--duration",
                "300 s",
                "--out",
                "chamber.csv",
            ],
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        d
    });
    d.path()
}

// ---------------------------------------------------------------------------------------
// 24: a closed pipe

/// `sagnac ARGS` with stdout a pipe whose reading end is closed before the command starts
/// (so every write meets EPIPE, deterministically).
fn with_closed_stdout(dir: &Path, args: &[&str]) -> Output {
    let (reader, writer) = std::io::pipe().expect("pipe");
    drop(reader);
    sagnac()
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::from(writer))
        .stderr(Stdio::piped())
        .output()
        .expect("run sagnac")
}

#[test]
fn every_command_exits_quietly_on_a_closed_pipe() {
    let d = tmp();
    let rec = chamber().join("chamber.csv");
    let rec = rec.to_str().unwrap();
    let vg = spec("vg910q.yaml");
    let cases: Vec<Vec<&str>> = vec![
        vec!["compensate", &vg, rec, "--out", "c.csv"],
        vec!["check", &vg],
        vec!["check", &vg, "--ir"],
        vec!["plan", &vg, "--scene", "static_day"],
        vec!["allan", rec, "--column", "u_v"],
        vec!["allan", rec, "--column", "u_v", "--format", "json"],
        vec!["identify", rec, "--column", "u_v"],
        vec!["--help"],
    ];
    for args in cases {
        let o = with_closed_stdout(d.path(), &args);
        let (code, _, err) = parts(&o);
        assert_eq!(code, 0, "{args:?}: {err}");
        assert!(err.is_empty(), "{args:?} printed on stderr: {err}");
    }
}

// ---------------------------------------------------------------------------------------
// 25: TDOT_WARMUP without Ṫ terms

#[test]
fn compensate_flags_no_tdot_warmup_without_tdot_terms() {
    let d = tmp();
    let notdot = spec_without_tdot(d.path());
    let rec = chamber().join("chamber.csv");
    let o = run_in(
        d.path(),
        &[
            "compensate",
            notdot.to_str().unwrap(),
            rec.to_str().unwrap(),
            "--out",
            "c.csv",
        ],
    );
    let (code, out, err) = parts(&o);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains(", 0 Tdot warm-up"), "{out}");
    let csv = std::fs::read_to_string(d.path().join("c.csv")).unwrap();
    assert!(
        csv.lines().skip(1).all(|l| l.ends_with(",0")),
        "a sample is flagged"
    );
    // With the Ṫ terms the first --tdot-window seconds are flagged, as before.
    let o = run_in(
        d.path(),
        &[
            "compensate",
            &spec("vg910q.yaml"),
            rec.to_str().unwrap(),
            "--out",
            "c.csv",
        ],
    );
    let (code, out, err) = parts(&o);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains(", 1199 Tdot warm-up"), "{out}");
}

// ---------------------------------------------------------------------------------------
// The property test over the argument space (issue 15, "Done means")

/// The binary the property test runs: `SAGNAC_BIN` if set (a copy, for a long run while the
/// tree is rebuilt), else the one [`sagnac`] builds.
fn fuzz_command() -> Command {
    match std::env::var_os("SAGNAC_BIN") {
        Some(b) => Command::new(b),
        None => sagnac(),
    }
}

/// The pristine inputs of the property test: small recordings of vg910q and minimal.yaml,
/// simulated once, and the specs.
fn fuzz_inputs() -> &'static Path {
    static DIR: OnceLock<tempfile::TempDir> = OnceLock::new();
    let d = DIR.get_or_init(|| {
        let d = tmp();
        let sims: [(&str, &str, &str, &str); 4] = [
            ("vg910q.yaml", "static_day", "20 s", "static.csv"),
            ("vg910q.yaml", "static_day", "20 s", "static.npy"),
            ("vg910q.yaml", "thermal_chamber", "60 s", "chamber.csv"),
            ("minimal.yaml", "rest", "10 s", "rest.csv"),
        ];
        for (s, scene, dur, out) in sims {
            let o = fuzz_command()
                .current_dir(d.path())
                .args([
                    "sim",
                    &spec(s),
                    "--scene",
                    scene,
                    "--duration",
                    dur,
                    "--out",
                    out,
                ])
                .output()
                .expect("run sagnac");
            assert!(o.status.success(), "{}", text(&o.stderr));
        }
        for s in ["vg910q.yaml", "minimal.yaml"] {
            std::fs::copy(root().join("spec").join(s), d.path().join(s)).unwrap();
        }
        std::fs::write(d.path().join("plain.txt"), "1\n2\n3\n2\n1\n0\n1\n2\n").unwrap();
        d
    });
    d.path()
}

/// Every file under `dir` (relative path → contents).
fn snapshot(dir: &Path) -> std::collections::BTreeMap<PathBuf, Vec<u8>> {
    let mut m = std::collections::BTreeMap::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                let rel = p.strip_prefix(dir).unwrap().to_path_buf();
                m.insert(rel, std::fs::read(&p).unwrap_or_default());
            }
        }
    }
    m
}

/// The flags an output path follows.
const OUTPUT_FLAGS: [&str; 3] = ["--out", "--plot", "--series-plot"];

/// One random command line: a command, its positional inputs and a few flags with values
/// drawn from valid, boundary and hostile ones (never a path outside the case's folder).
fn command_line() -> impl proptest::strategy::Strategy<Value = Vec<String>> {
    use proptest::prelude::*;
    use proptest::sample::select;
    let rec = || {
        select(vec![
            "static.csv",
            "static.npy",
            "chamber.csv",
            "rest.csv",
            "plain.txt",
            "missing.csv",
            "vg910q.yaml",
            ".",
            "",
        ])
    };
    let specs = || {
        select(vec![
            "vg910q.yaml",
            "minimal.yaml",
            "missing.yaml",
            "static.csv",
            ".",
        ])
    };
    let num = || {
        select(vec![
            "0",
            "1",
            "-1",
            "100",
            "10",
            "2.5",
            "1e-300",
            "1e300",
            "1e999",
            "nan",
            "inf",
            "-inf",
            "abc",
            "",
            "1/0",
            "1/0.007",
            "0x10",
            "18446744073709551616",
            "9",
        ])
    };
    let outs = || {
        select(vec![
            "o.csv",
            "o.npy",
            "o.svg",
            "o.yaml",
            "o.txt",
            "sub/o.csv",
            "static.csv",
            "vg910q.yaml",
            "o.svg",
            ".",
        ])
    };
    let flag = |names: Vec<&'static str>| {
        (select(names), prop_oneof![num(), outs(), rec()]).prop_map(|(f, v)| (f, v))
    };
    let typed = prop_oneof![
        (
            select(vec!["--kind"]),
            select(vec!["oadev", "adev", "mdev", "ohdev", "totdev", "x"])
        ),
        (
            select(vec!["--taus"]),
            select(vec![
                "octave", "decade", "all", "0.1,1", "0.01", "-1", "1e9", "1,,2"
            ])
        ),
        (
            select(vec!["--format"]),
            select(vec!["table", "csv", "json", "yaml"])
        ),
        (
            select(vec!["--ci"]),
            select(vec![
                "0.95",
                "0.6827",
                "0",
                "1",
                "0.9999999999999999",
                "1e-300",
                "nan"
            ])
        ),
        (
            select(vec![
                "--column",
                "--output",
                "--time",
                "--temperature",
                "--rate-column"
            ]),
            select(vec![
                "u_v",
                "t_s",
                "0",
                "1",
                "5",
                "99",
                "temp_gyro_c",
                "rate_true_dps",
                "nope",
                ""
            ])
        ),
        (select(vec!["--temp-unit"]), select(vec!["degC", "k", "F"])),
        (
            select(vec!["--scene"]),
            select(vec![
                "static_day",
                "thermal_chamber",
                "rest",
                "statc_day",
                "ins_flight"
            ])
        ),
        (
            select(vec!["--seed"]),
            select(vec!["0", "1", "18446744073709551615", "-1"])
        ),
        (
            select(vec!["--tdot-window", "--stride", "--threads"]),
            select(vec!["0", "1", "3", "120", "256", "257", "99999999999"])
        ),
        (select(vec!["--out", "--plot", "--series-plot"]), outs()),
    ];
    let valueless = select(vec![
        "--fit",
        "--totdev-bias",
        "--volts",
        "--force",
        "--remove-mean",
        "-q",
        "--help",
    ]);
    let one = prop_oneof![
        4 => typed.prop_map(|(f, v)| vec![f.to_string(), v.to_string()]),
        2 => flag(vec!["--rate", "--scale", "--settle", "--window", "--unit"]).prop_map(|(f, v)| vec![f.to_string(), v.to_string()]),
        1 => valueless.prop_map(|f| vec![f.to_string()]),
    ];
    let cmd = select(vec!["allan", "identify", "compare", "compensate"]);
    (cmd, specs(), rec(), proptest::collection::vec(one, 0..6)).prop_map(|(c, s, r, flags)| {
        let mut v = vec![c.to_string()];
        match c {
            "allan" | "identify" => v.push(r.to_string()),
            _ => {
                v.push(s.to_string());
                v.push(r.to_string());
            }
        }
        if c == "identify"
            && flags
                .iter()
                .flatten()
                .any(|f| f == "--out" || f == "--volts")
        {
            v.extend(["--spec".to_string(), s.to_string()]);
        }
        if c == "compensate" && !flags.iter().flatten().any(|f| f == "--out") {
            v.extend(["--out".to_string(), "o.csv".to_string()]);
        }
        v.extend(flags.into_iter().flatten());
        v
    })
}

/// Run one command line in a fresh copy of the inputs; check the property.
fn check_case(args: &[String]) -> Result<(), String> {
    let d = tmp();
    for (rel, bytes) in snapshot(fuzz_inputs()) {
        std::fs::write(d.path().join(rel), bytes).unwrap();
    }
    std::fs::create_dir(d.path().join("sub")).unwrap();
    let before = snapshot(d.path());
    let mut child = fuzz_command()
        .current_dir(d.path())
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .map_err(|e| format!("spawn: {e}"))?;
    // A hang guard, not a timed assertion: a case still running after 120 s is a hang.
    let start = std::time::Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().unwrap() {
            break s;
        }
        if start.elapsed() > std::time::Duration::from_secs(120) {
            let _ = child.kill();
            return Err(format!("{args:?}: still running after 120 s"));
        }
        std::thread::sleep(std::time::Duration::from_millis(5));
    };
    let o = child.wait_with_output().unwrap();
    let err = text(&o.stderr);
    let code = status.code();
    if !matches!(code, Some(0..=3)) {
        return Err(format!(
            "{args:?}: exit {status} (signal or abort); stderr: {err}"
        ));
    }
    if err.contains("panicked") || err.contains("RUST_BACKTRACE") {
        return Err(format!("{args:?}: panic: {err}"));
    }
    let outputs: Vec<PathBuf> = args
        .windows(2)
        .filter(|w| OUTPUT_FLAGS.contains(&w[0].as_str()))
        .map(|w| PathBuf::from(&w[1]))
        .collect();
    let after = snapshot(d.path());
    for (p, bytes) in &after {
        let changed = before.get(p) != Some(bytes);
        if changed && !outputs.contains(p) {
            return Err(format!(
                "{args:?}: wrote {} (not an output path)",
                p.display()
            ));
        }
    }
    for p in before.keys() {
        if !after.contains_key(p) && !outputs.contains(p) {
            return Err(format!("{args:?}: removed {}", p.display()));
        }
    }
    Ok(())
}

/// The property over `cases` random command lines (`SAGNAC_FUZZ_SEED` fixes the seed).
fn argument_space(cases: u32) {
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let seed: u64 = std::env::var("SAGNAC_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(15);
    let mut bytes = [0u8; 32];
    bytes[..8].copy_from_slice(&seed.to_le_bytes());
    let mut runner = TestRunner::new_with_rng(
        Config {
            cases,
            failure_persistence: None,
            max_shrink_iters: 64,
            ..Config::default()
        },
        TestRng::from_seed(RngAlgorithm::ChaCha, &bytes),
    );
    fuzz_inputs();
    let log = std::env::var_os("SAGNAC_FUZZ_LOG");
    let result = runner.run(&command_line(), |args| {
        if let Some(l) = &log {
            use std::io::Write as _;
            let mut f = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(l)
                .unwrap();
            let _ = writeln!(f, "{args:?}");
        }
        check_case(&args).map_err(proptest::test_runner::TestCaseError::fail)
    });
    if let Err(e) = result {
        panic!("{e}");
    }
}

/// The short run of the property in the suite.
#[test]
fn cli_argument_space_short() {
    argument_space(24);
}

/// The long run (issue 15 asks ≥ 10 minutes in all):
/// `SAGNAC_FUZZ_CASES=3000 cargo test -p sagnac-tests --test adversary_cli -- --ignored cli_argument_space_long`
/// (optionally `SAGNAC_FUZZ_SEED=N`, `SAGNAC_FUZZ_LOG=FILE` to log every command line, and
/// `SAGNAC_BIN=PATH` to run a copy of the binary).
#[test]
#[ignore]
fn cli_argument_space_long() {
    let cases = std::env::var("SAGNAC_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000);
    argument_space(cases);
}

// ---------------------------------------------------------------------------------------
// 8: the time estimate for every τ set

/// A 1-D little-endian f64 `.npy` of `n` samples of white noise-like values.
fn write_npy(path: &Path, n: usize) {
    let header = format!("{{'descr': '<f8', 'fortran_order': False, 'shape': ({n},), }}");
    let total = 10 + header.len() + 1;
    let pad = (64 - total % 64) % 64;
    let mut h = header.into_bytes();
    h.extend(std::iter::repeat_n(b' ', pad));
    h.push(b'\n');
    let mut bytes = b"\x93NUMPY\x01\x00".to_vec();
    bytes.extend((h.len() as u16).to_le_bytes());
    bytes.extend(h);
    let mut x: u64 = 0x9E37_79B9_7F4A_7C15;
    for _ in 0..n {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        bytes.extend(((x >> 11) as f64 / (1u64 << 53) as f64 - 0.5).to_le_bytes());
    }
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn an_explicit_tau_list_gets_the_time_estimate_and_the_refusal() {
    let d = tmp();
    write_npy(&d.path().join("long.npy"), 3_000_000);
    // 20,000 τ of 1 … 20000 s at 1 Hz by MDEV: Σ 2(N − 3m) ≈ 1.2e11 terms, about 550 s
    // estimated (OADEV's 6e10 terms would be ≈ 27 s since its all-τ kernel, so accepted; a
    // longer list would pass the kernel's 128 KiB limit on one argument).
    let list: Vec<String> = (1..=20_000).map(|i| i.to_string()).collect();
    let list = list.join(",");
    let o = run_in(
        d.path(),
        &[
            "allan", "long.npy", "--rate", "1", "--kind", "mdev", "--taus", &list,
        ],
    );
    let (code, out, err) = parts(&o);
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        err.contains("refused: this tau set would take about"),
        "{err}"
    );
    assert!(err.contains("--force"), "{err}");
    assert!(out.is_empty(), "{out}");
}

#[test]
fn force_runs_a_refused_tau_set_and_all_under_force_is_every_m() {
    let d = tmp();
    write_npy(&d.path().join("short.npy"), 200);
    let o = run_in(
        d.path(),
        &[
            "allan",
            "short.npy",
            "--rate",
            "1",
            "--taus",
            "all",
            "--force",
            "--format",
            "csv",
        ],
    );
    let (code, out, err) = parts(&o);
    assert_eq!(code, 0, "{err}");
    // m = 1 … (N − 1)/2 = 99, one line each after the header.
    assert_eq!(out.lines().count(), 1 + 99, "{out}");
}

// ---------------------------------------------------------------------------------------
// 21: the same mistake, the same exit code

#[test]
fn rate_zero_and_scale_zero_are_the_same_usage_error() {
    let d = tmp();
    write_npy(&d.path().join("short.npy"), 200);
    for args in [
        ["allan", "short.npy", "--rate", "0"],
        ["allan", "short.npy", "--scale", "0"],
        ["identify", "short.npy", "--rate", "0"],
        ["identify", "short.npy", "--scale", "0"],
        ["allan", "short.npy", "--rate", "-inf"],
    ] {
        let (code, _, err) = parts(&run_in(d.path(), &args));
        assert_eq!(code, 2, "{args:?}: {err}");
    }
}

// ---------------------------------------------------------------------------------------
// 28: what a new user needed

/// Keep only the columns `keep` (by header name) of a CSV.
fn csv_columns(src: &Path, dst: &Path, keep: &[&str]) {
    let text = std::fs::read_to_string(src).unwrap();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let idx: Vec<usize> = keep
        .iter()
        .map(|k| header.iter().position(|h| h == k).unwrap())
        .collect();
    let mut out = format!("{}\n", keep.join(","));
    for l in lines {
        let f: Vec<&str> = l.split(',').collect();
        let row: Vec<&str> = idx.iter().map(|&i| f[i]).collect();
        out.push_str(&row.join(","));
        out.push('\n');
    }
    std::fs::write(dst, out).unwrap();
}

#[test]
fn compare_takes_rate_when_there_is_no_time_column() {
    let d = tmp();
    let o = run_in(
        d.path(),
        &[
            "sim",
            &spec("vg910q.yaml"),
            "--scene",
            "static_day",
            "--duration",
            "60 s",
            "--out",
            "s.csv",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    csv_columns(&d.path().join("s.csv"), &d.path().join("u.csv"), &["u_v"]);
    let (code, _, err) = parts(&run_in(
        d.path(),
        &["compare", &spec("vg910q.yaml"), "u.csv"],
    ));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("time column"), "{err}");
    let (code, out, err) = parts(&run_in(
        d.path(),
        &["compare", &spec("vg910q.yaml"), "u.csv", "--rate", "100"],
    ));
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("6000 samples at 100.0 Hz"), "{out}");
}

#[test]
fn compensate_needs_no_temperature_without_a_thermal_model() {
    let d = tmp();
    let o = run_in(
        d.path(),
        &[
            "sim",
            &spec("minimal.yaml"),
            "--scene",
            "rest",
            "--duration",
            "10 s",
            "--out",
            "r.csv",
        ],
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    csv_columns(
        &d.path().join("r.csv"),
        &d.path().join("tu.csv"),
        &["t_s", "u_v"],
    );
    let (code, out, err) = parts(&run_in(
        d.path(),
        &[
            "compensate",
            &spec("minimal.yaml"),
            "tu.csv",
            "--out",
            "c.csv",
        ],
    ));
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("the spec has no thermal model"), "{out}");
    // A spec with a thermal model still needs the column.
    let (code, _, err) = parts(&run_in(
        d.path(),
        &[
            "compensate",
            &spec("vg910q.yaml"),
            "tu.csv",
            "--out",
            "c.csv",
        ],
    ));
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("temperature column"), "{err}");
}

#[test]
fn a_misspelled_scene_gets_did_you_mean() {
    let d = tmp();
    let vg = spec("vg910q.yaml");
    for args in [
        vec!["sim", &vg, "--scene", "statc_day", "--out", "x.csv"],
        vec!["plan", &vg, "--scene", "Static_Day"],
        vec!["compare", &vg, "x.csv", "--scene", "thermal_chamer"],
        vec!["gen", &vg, "--out", "g", "--scene", "statc_day"],
    ] {
        if args[0] == "compare" {
            std::fs::write(d.path().join("x.csv"), "t_s,u_v\n0,0\n0.01,0\n0.02,0\n").unwrap();
        }
        let (code, _, err) = parts(&run_in(d.path(), &args));
        assert_eq!(code, 1, "{args:?}: {err}");
        assert!(
            !d.path().join("g").exists(),
            "gen wrote a crate for no scene"
        );
        let want = if args.last() == Some(&"thermal_chamer") {
            "thermal_chamber"
        } else {
            "static_day"
        };
        assert!(
            err.contains(&format!("did you mean `{want}`?")),
            "{args:?}: {err}"
        );
        assert!(
            err.contains("(scenes: static_day, thermal_chamber"),
            "{err}"
        );
    }
    // Nothing close: no suggestion, the list.
    let (_, _, err) = parts(&run_in(
        d.path(),
        &["sim", &vg, "--scene", "zzz", "--out", "x.csv"],
    ));
    assert!(!err.contains("did you mean"), "{err}");
}

// ---------------------------------------------------------------------------------------
// 21: messages in the user's words

/// `sagnac check` on `src` written as `name` in a fresh folder: (exit code, stderr).
fn check_text(name: &str, src: &str) -> (i32, String) {
    let d = tmp();
    std::fs::write(d.path().join(name), src).unwrap();
    let (code, _, err) = parts(&run_in(d.path(), &["check", name]));
    (code, err)
}

fn minimal_with(from: &str, to: &str) -> String {
    let src = std::fs::read_to_string(root().join("spec/minimal.yaml")).unwrap();
    assert!(src.contains(from));
    src.replace(from, to)
}

#[test]
fn huge_numbers_print_in_exponent_form_not_300_digits() {
    let d = tmp();
    let rec: String = (0..64).map(|i| format!("{}\n", (i * 37) % 11)).collect();
    std::fs::write(d.path().join("r.csv"), rec).unwrap();
    let (code, out, err) = parts(&run_in(d.path(), &["allan", "r.csv", "--rate", "1e300"]));
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("samples at 1e300 Hz"), "{out}");
    std::fs::write(d.path().join("t.csv"), "t_s,r\n0,1\n1,2\n2,3\n1e300,4\n").unwrap();
    let (code, _, gap) = parts(&run_in(d.path(), &["allan", "t.csv"]));
    assert_eq!(code, 1, "{gap}");
    assert!(gap.contains("t.csv:5: time step 1e300 s"), "{gap}");
    for s in [&out, &gap] {
        assert!(!s.contains(&"0".repeat(20)), "{s}");
    }
}

#[test]
fn a_too_large_integer_exponent_is_called_too_large() {
    let (code, err) = check_text(
        "s.yaml",
        &minimal_with("deg/sqrt(h)", "deg/h^99999999999999999999"),
    );
    assert_eq!(code, 1, "{err}");
    assert!(err.contains("exponent too large"), "{err}");
    assert!(!err.contains("integer or a ratio"), "{err}");
}

#[test]
fn an_empty_file_name_is_called_an_empty_string() {
    let (code, err) = check_text(
        "s.yaml",
        &minimal_with(
            "    duration: 1 h\n",
            "    duration: 1 h\n    rate:\n      csv: {file: \"\", time: t_s, value: r, unit: deg/s}\n",
        ),
    );
    assert_eq!(code, 1, "{err}");
    assert!(
        err.contains("must be a non-empty string, found an empty string"),
        "{err}"
    );
    assert!(!err.contains("found a string"), "{err}");
}

#[test]
fn yaml_errors_carry_no_rust_api_or_debug_text() {
    let (code, err) = check_text("two.yaml", "sagnac: 1\n---\ngyro: x\n");
    assert_eq!(code, 1, "{err}");
    assert!(!err.contains("from_str"), "{err}");
    assert!(err.contains("single YAML document"), "{err}");
    let big = format!("sagnac: 1\nl: [{}]\n", vec!["1"; 250_005].join(","));
    let (code, err) = check_text("big.yaml", &big);
    assert_eq!(code, 1, "{err}");
    assert!(!err.contains("Nodes {"), "{err}");
    assert!(err.contains("too large for a spec"), "{err}");
}

#[test]
fn a_duration_range_is_found_a_range_not_a_a_range() {
    let d = tmp();
    let (code, _, err) = parts(&run_in(
        d.path(),
        &[
            "sim",
            &spec("minimal.yaml"),
            "--scene",
            "rest",
            "--duration",
            "1 s .. 2 s",
            "--out",
            "x.csv",
        ],
    ));
    assert_ne!(code, 0, "{err}");
    assert!(err.contains("found a range"), "{err}");
    assert!(!err.contains("a a "), "{err}");
}

#[test]
fn the_caret_of_an_out_of_range_ambient_is_on_the_bound_that_is_out() {
    let src = std::fs::read_to_string(root().join("spec/vg910q.yaml")).unwrap();
    // The chamber's soak cycle with `high` beyond the calibrated range (-40 … 60 degC).
    let src = src.replace("        high: 60 degC\n", "        high: 90 degC\n");
    let line = src
        .lines()
        .position(|l| l.contains("high: 90 degC"))
        .unwrap()
        + 1;
    let (code, err) = check_text("s.yaml", &src);
    assert_eq!(code, 0, "{err}");
    assert!(err.contains("leaves the calibrated range"), "{err}");
    assert!(
        err.contains(&format!("s.yaml:{line}:15")),
        "line {line}: {err}"
    );
}

// ---------------------------------------------------------------------------------------
// 20: a unit mistake in calibrate

/// vg910q's 12 h thermal chamber, every 10th sample (1 Hz), with `edit` applied to the
/// value of column `col` of every row, written as `name` in `dir`.
fn chamber_edited(dir: &Path, name: &str, col: &str, edit: fn(f64) -> f64) {
    static FULL: OnceLock<tempfile::TempDir> = OnceLock::new();
    let full = FULL.get_or_init(|| {
        let d = tmp();
        let o = run_in(
            d.path(),
            &[
                "sim",
                &spec("vg910q.yaml"),
                "--scene",
                "thermal_chamber",
                "--out",
                "c.csv",
            ],
        );
        assert!(o.status.success(), "{}", text(&o.stderr));
        d
    });
    let src = std::fs::read_to_string(full.path().join("c.csv")).unwrap();
    let mut lines = src.lines();
    let header = lines.next().unwrap();
    let i = header.split(',').position(|h| h == col).unwrap();
    let mut out = format!("{header}\n");
    for l in lines.step_by(10) {
        let mut f: Vec<String> = l.split(',').map(str::to_string).collect();
        f[i] = format!("{:?}", edit(f[i].parse().unwrap()));
        out.push_str(&f.join(","));
        out.push('\n');
    }
    std::fs::write(dir.join(name), out).unwrap();
}

#[test]
fn calibrate_with_a_unit_mistake_is_an_input_error_that_names_the_unit_flags() {
    let d = tmp();
    chamber_edited(d.path(), "rad.csv", "rate_true_dps", f64::to_radians);
    chamber_edited(d.path(), "kelvin.csv", "temp_gyro_c", |c| c + 273.15);
    chamber_edited(d.path(), "flipped.csv", "u_v", |u| -u);
    let vg = spec("vg910q.yaml");
    for (rec, flag) in [
        ("rad.csv", "--rate-unit rad/s"),
        ("kelvin.csv", "--temp-unit k"),
        ("flipped.csv", "opposite sign"),
    ] {
        let (code, _, err) = parts(&run_in(
            d.path(),
            &["calibrate", &vg, rec, "--out", "o.yaml"],
        ));
        assert_eq!(code, 1, "{rec}: {err}");
        assert!(!err.contains("internal error"), "{rec}: {err}");
        assert!(err.contains(flag), "{rec}: {err}");
        assert!(!d.path().join("o.yaml").exists(), "{rec}: wrote o.yaml");
    }
    // With the right flag the same rad/s recording calibrates.
    let (code, _, err) = parts(&run_in(
        d.path(),
        &[
            "calibrate",
            &vg,
            "rad.csv",
            "--rate-unit",
            "rad/s",
            "--out",
            "o.yaml",
        ],
    ));
    assert_eq!(code, 0, "{err}");
}
