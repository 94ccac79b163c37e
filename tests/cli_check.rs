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

// ---------------------------------------------------------------------------------------
// Issue 11, the datasheet's own words: one spec per row of the table, `sagnac check`
// on it pinned by a snapshot (the refused rows are in tests/bad, see bad_specs.rs).

/// `sagnac check` on a spec made of `datasheet` lines and `model` lines: exit 0 required;
/// the datasheet section, the `model` lines named in `show`, and stderr, for a snapshot.
fn notation_row(name: &str, datasheet: &str, model: &str, show: &[&str]) -> String {
    let spec = format!(
        "sagnac: 1\ngyro: ROW\ndatasheet:\n  scale_factor: 7 mV/(deg/s)\n{datasheet}\nmodel:\n{model}\n"
    );
    let p = scratch(&format!("notation_{name}.yaml"), &spec);
    let out = sagnac()
        .args(["check", "--color", "never"])
        .arg(&p)
        .output()
        .unwrap();
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert_eq!(out.status.code(), Some(0), "{spec}\n{stderr}");
    let lines: Vec<&str> = stdout.lines().collect();
    let start = lines.iter().position(|l| *l == "datasheet").unwrap();
    let end = lines.iter().position(|l| *l == "model").unwrap();
    let mut text = lines[start..end].join("\n");
    for l in &lines[end..] {
        if show.iter().any(|s| l.trim_start().starts_with(s)) {
            text.push('\n');
            text.push_str(l);
        }
    }
    format!(
        "{spec}---\n{text}\n---\n{}",
        stderr.replace(&p.display().to_string(), "SPEC")
    )
}

#[test]
fn notation_plus_minus_range() {
    let out = notation_row("pm", "  range: ±490 deg/s", "  noise: {arw: 1 deg/√h}", &[]);
    assert!(out.contains("±490 deg/s (8.5521e0 rad/s)"), "{out}");
    insta::assert_snapshot!(out);
}

#[test]
fn notation_root_sign() {
    // 2 deg/√h = 120 deg/h/√Hz: the two spellings agree, so no datasheet warning.
    let out = notation_row(
        "root",
        "  range: 150 deg/s\n  arw: 2 deg/√h",
        "  noise: {arw: 120 deg/h/√Hz, rrw: 0.1 deg/h/√h}",
        &["ARW N", "RRW K"],
    );
    insta::assert_snapshot!(out);
}

#[test]
fn notation_unit_group_after_the_number() {
    let out = notation_row(
        "group",
        "  range: 150 deg/s\n  arw: 0.05 (deg/s)/sqrt(Hz)",
        "  noise: {arw: 0.05 deg/s/sqrt(Hz)}",
        &["ARW N"],
    );
    insta::assert_snapshot!(out);
}

#[test]
fn notation_mems_units() {
    let out = notation_row(
        "mems",
        "  range: 300 dps\n  arw: 14 mdps/sqrt(Hz)",
        "  noise: {arw: 0.014 deg/s/rtHz, quantization: 0.5 mdeg}",
        &["ARW N", "quantization Q"],
    );
    insta::assert_snapshot!(out);
}

#[test]
fn notation_degc_in_coefficients() {
    let out = notation_row(
        "degc",
        "  range: 150 deg/s",
        "  thermal:\n    warmup_time_constant: 600 s\n    reference: 25 degC\n    calibrated_range: -40 degC .. 60 degC\n    bias_t: 0.01 deg/s/degC*dT\n    sf_t: 40 ppm/degC*dT\n    bias_tdot: 1 deg/h/(degC/min)*Tdot",
        &["bias b_", "SF ΔS_T", "c1·"],
    );
    insta::assert_snapshot!(out);
}

#[test]
fn notation_bias_instability_allan_minimum() {
    // B = 0.007 deg/s / 0.66428 = 37.936 deg/h: the model's 38 deg/h agrees, 25.2 would not
    // (tests/bad/warn_datasheet_bias_instability.yaml).
    let out = notation_row(
        "bi",
        "  range: 300 deg/s\n  bias_instability: {allan_minimum: 0.007 deg/s}",
        "  noise: {bias_instability: 38 deg/h}",
        &["bias instability B"],
    );
    assert!(out.contains("B = min/0.6643 = 37.9357 deg/h"), "{out}");
    insta::assert_snapshot!(out);
}

#[test]
fn notation_qualifiers() {
    let out = notation_row(
        "qualifiers",
        "  range: ±150 deg/s max\n  arw: 0.012 deg/sqrt(h) max\n  bias_drift: 2 deg/h 1sigma\n  sf_stability: 100 ppm typ",
        "  noise: {arw: 0.012 deg/sqrt(h)}\n  turn_on: {bias: 2 deg/h, scale_factor: 100 ppm}",
        &[],
    );
    assert!(out.contains("0.012 deg/√h (3.4907e-6 rad/√s) max"), "{out}");
    assert!(out.contains("2 deg/h (9.6963e-6 rad/s) 1σ"), "{out}");
    insta::assert_snapshot!(out);
}

#[test]
fn notation_datasheet_keys() {
    let out = notation_row(
        "keys",
        "  range: ±490 deg/s\n  bias_instability: {floor: 0.05 deg/h}\n  bias_repeatability: 0.5 deg/h 1σ\n  sf_nonlinearity: 100 ppm max\n  output_data_rate: 1 kHz\n  g_sensitivity: 1 deg/h/g",
        "  noise: {bias_instability: 0.05 deg/h}\n  turn_on: {bias: 0.5 deg/h}",
        &[],
    );
    insta::assert_snapshot!(out);
}

/// Issue 11's digital rows on the example specs, in the datasheets' notation: `±` ranges,
/// `20 LSB/(deg/s)` (counts per rate), `√`, qualifiers, the Allan-minimum convention, and no
/// aliasing warning for the KVH's 1 kHz output of a 1 kHz-bandwidth sensor sampled internally at
/// 5 kHz through its decimation filter.
#[test]
fn notation_digital_example_specs_check_clean() {
    for spec in ["spec/adis16405.yaml", "spec/kvh_dsp1750.yaml"] {
        let out = sagnac()
            .args(["check", "--color", "never", spec])
            .output()
            .unwrap();
        let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(0), "{spec}: {stderr}");
        assert!(
            stderr.is_empty(),
            "{spec}: no warning expected, got\n{stderr}"
        );
        insta::assert_snapshot!(spec.trim_start_matches("spec/").replace('.', "_"), stdout);
    }
}
