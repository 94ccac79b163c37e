//! `sagnac check` end to end: the bundled specs pass with the documented summary, bad specs
//! exit 1 with `file:line:col`, an unreadable file exits 3.

use sagnac_tests::sagnac;
use std::path::{Path, PathBuf};

#[test]
fn vg910q_passes_and_shows_arw_in_both_units() {
    let out = sagnac()
        .args(["check", "spec/vg910q.yaml"])
        .output()
        .unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{stdout}\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        stdout.contains("0.04 deg/√h (1.1636e-5 rad/√s)"),
        "{stdout}"
    );
    // Engineering units with the SI value beside each, polynomials coefficient by coefficient.
    for want in [
        "10 deg/h (4.8481e-5 rad/s)",
        "7 mV/(deg/s) (4.0107e-1 V/(rad/s))",
        "1000 ppm (1e-3)",
        "25 degC (2.9815e2 K)",
        "0.08 deg/h/K (3.8785e-7 rad/s/K)",
        "1.5 deg/h/(K/min) (4.3633e-4 rad/s/(K/s))",
        "-0.01 ppm/K³ (-1e-8 1/K³)",
        "100 Hz for 24 h (8.64e4 s) = 8640000 samples, seed 1",
        "soak cycle -40 .. 60 degC, soaks of 1 h, ramps [1, -1, 2, -2 K/min]",
    ] {
        assert!(stdout.contains(want), "missing {want:?} in\n{stdout}");
    }
    assert!(
        out.stderr.is_empty(),
        "no warnings expected for the paper's spec"
    );
}

#[test]
fn minimal_and_full_pass() {
    for spec in ["spec/minimal.yaml", "spec/full.yaml"] {
        let out = sagnac().args(["check", spec]).output().unwrap();
        assert_eq!(
            out.status.code(),
            Some(0),
            "{spec}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(String::from_utf8_lossy(&out.stdout).contains("is valid"));
    }
}

/// Write a spec into this test target's scratch directory.
fn scratch(name: &str, text: &str) -> PathBuf {
    let p = Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn bad_spec_exits_1_with_file_line_col_of_the_value() {
    let spec = "sagnac: 1\ngyro: X\ndatasheet:\n  range: 150 deg/s\n  scale_factor: 7 mV/(deg/s)\nmodel:\n  noise:\n    arw: 10 deg/h\n";
    let p = scratch("bad_arw.yaml", spec);
    let out = sagnac().arg("check").arg(&p).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    // Line 8, column 10 is where `10 deg/h` starts.
    assert!(
        stderr.contains(&format!("{}:8:10", p.display())),
        "{stderr}"
    );
    assert!(
        stderr.contains("ARW `model.noise.arw` expects angle/√time, found angle/time"),
        "{stderr}"
    );
    assert!(out.stdout.is_empty(), "no summary for a bad spec");
}

#[test]
fn warnings_print_to_stderr_and_exit_0() {
    let spec = "sagnac: 1\ngyro: X\ndatasheet:\n  range: 150 deg/s\n  scale_factor: 7 mV/(deg/s)\n  arw: 0.04 deg/sqrt(h)\nmodel:\n  noise:\n    arw: 0.05 deg/sqrt(h)\n";
    let p = scratch("warn_arw.yaml", spec);
    let out = sagnac().arg("check").arg(&p).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{stderr}");
    assert!(stderr.contains("warning: the model's ARW"), "{stderr}");
    assert!(
        stderr.contains(&format!("{}:9:10", p.display())),
        "{stderr}"
    );
}

#[test]
fn missing_file_exits_3_and_garbage_exits_1() {
    let out = sagnac()
        .args(["check", "spec/no_such_spec.yaml"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
    let p = Path::new(env!("CARGO_TARGET_TMPDIR")).join("garbage.yaml");
    std::fs::write(&p, [0xff_u8, 0xfe, 0x00, b':', b'[', 0x80]).unwrap();
    let out = sagnac().arg("check").arg(&p).output().unwrap();
    assert_eq!(
        out.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stderr).contains("not valid UTF-8"));
}

#[test]
fn help_teaches() {
    let out = sagnac().args(["check", "--help"]).output().unwrap();
    let s = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    assert!(s.contains("sagnac check spec/vg910q.yaml"), "{s}");
    assert!(s.contains("Exit status"), "{s}");
}
