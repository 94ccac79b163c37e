//! Issue 15, the messages and the command line: what an adversary and a new user broke in
//! the CLI's messages, exit codes, pipes and plots, each test named after what it guards;
//! and a property test over the argument space of `allan`, `identify`, `compare` and
//! `compensate` (the short default run here; the long one is `#[ignore]`d, see
//! [`cli_argument_space_long`]).

use std::path::{Path, PathBuf};
use std::process::{Output, Stdio};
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
