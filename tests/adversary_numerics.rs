//! Issue 15, the checks-and-numerics items (7, 10, 11, 13, 14, 15, 16, 17): each test is named
//! after what it guards. No timed asserts: the linear-time tests use inputs that the old
//! quadratic code takes many minutes on, so a regression shows as a test that never ends.

use std::path::Path;

use sagnac_compiler::compile_str;
use sagnac_tests::sagnac;

/// A spec with `noise` lines under `model.noise`, an `output` section and one scene `s`.
fn spec(noise: &str, adc: &str, scene: &str) -> String {
    format!(
        "sagnac: 1\ngyro: g\ndatasheet: {{range: 150 deg/s, scale_factor: 7 mV/(deg/s)}}\n\
         model:\n  noise:\n{noise}\n  output:\n    adc_resolution: {adc}\n\
         scenes:\n  s:\n{scene}\n"
    )
}

const SCENE: &str =
    "    sample_rate: 1 kHz\n    duration: 0.01 s\n    rate: static\n    ambient: 25 degC";
const ARW: &str = "    arw: 0.02 deg/sqrt(h)";

/// The rendered errors of a spec that must not check.
fn errors(src: &str, dir: &Path) -> String {
    match compile_str("t.yaml", src, dir) {
        Ok(_) => panic!("the spec checked, expected an error:\n{src}"),
        Err(d) => d.render_plain(),
    }
}

// --- 7: CSV profiles checked in linear time

#[test]
fn csv_profile_check_is_linear_in_rows() {
    // 300k rows: seconds now; the quadratic line counting took ~10 min in a debug build.
    let dir = tempfile::tempdir().unwrap();
    let rows = 300_000;
    let mut csv = String::from("t_s, rate_dps\n");
    for i in 0..rows - 1 {
        csv.push_str(&format!("{}, {}\n", i as f64 * 1e-3, i % 7));
    }
    csv.push_str("299.999, oops\n");
    std::fs::write(dir.path().join("p.csv"), csv).unwrap();
    let src = spec(
        ARW,
        "0.1 mV",
        "    sample_rate: 1 kHz\n    duration: 10 s\n    rate:\n      csv: {file: p.csv, time: t_s, value: rate_dps, unit: deg/s}\n    ambient: 25 degC",
    );
    let e = errors(&src, dir.path());
    // The line number of the last row is still right (header is line 1).
    assert!(
        e.contains(&format!("line {}: the value field", rows + 1)),
        "{e}"
    );
}

// --- 10: gauss_markov setup linear, term count capped

#[test]
fn gauss_markov_term_count_is_capped() {
    let max = sagnac_runtime::model::MAX_GAUSS_MARKOV_TERMS;
    let terms = |n: usize| {
        let mut s = String::from("    gauss_markov:\n");
        for i in 0..n {
            s.push_str(&format!(
                "      - {{sigma: 0.1 deg/h, correlation_time: {} s}}\n",
                i + 1
            ));
        }
        s.pop();
        s
    };
    let e = errors(&spec(&terms(max + 1), "0.1 mV", SCENE), Path::new("."));
    assert!(
        e.contains(&format!(
            "has {} terms; a model may have at most {max}",
            max + 1
        )),
        "{e}"
    );
    assert!(e.contains("t.yaml:7:7"), "{e}");
    // At the cap the model checks and simulates.
    let ok = compile_str(
        "t.yaml",
        &spec(&terms(max), "0.1 mV", SCENE),
        Path::new("."),
    );
    assert!(ok.is_ok(), "{}", ok.err().unwrap());
}

#[test]
fn gauss_markov_streams_built_in_sequence_match_their_ids() {
    use sagnac_runtime::stream::{Stream, StreamSeq, TermId};
    let mut seq = StreamSeq::new(42, TermId::GaussMarkov(0));
    for i in [0u32, 3, 4, 999] {
        let a = seq.at(TermId::GaussMarkov(i)).normal();
        let b = Stream::new(42, TermId::GaussMarkov(i)).normal();
        assert_eq!(a.to_bits(), b.to_bits(), "term {i}");
    }
}

#[test]
fn gauss_markov_setup_is_linear_in_terms() {
    // 1000 terms + 10000 BI sections: quadratic stream derivation needed ~5e7 jumps (minutes in
    // debug); linear derivation is 11000.
    use sagnac_runtime::model::GyroModel;
    let ir = compile_str(
        "t.yaml",
        &spec(
            "    bias_instability: {value: 0.05 deg/h, window: 1e-6 s .. 1e6 s, sections_per_decade: 100}",
            "0.1 mV",
            SCENE,
        ),
        Path::new("."),
    )
    .unwrap()
    .ir;
    let mut model: GyroModel = ir.model();
    model.noise.gauss_markov = (0..1000)
        .map(|i| sagnac_runtime::model::GaussMarkov {
            sigma_rad_s: 1e-6,
            tau_s: 1.0 + i as f64,
            update_every: 1,
        })
        .collect();
    let mut sim = sagnac_runtime::simulator::Simulator::new(&model, 1, 1e-3).unwrap();
    assert!(sim.step(0.0, 298.15).u_v.is_finite());
}

// --- 11: Allan deviations of rates near the f64 limits (the squares used to overflow)

/// `sagnac allan --format csv` on `y` (1 kHz, one number per line) with extra flags:
/// (dev, dev_lo, dev_hi) per τ.
fn allan_csv(y: &[f64], extra: &[&str]) -> Vec<[f64; 3]> {
    let dir = tempfile::tempdir().unwrap();
    let r = dir.path().join("r.csv");
    let mut csv = String::new();
    for x in y {
        csv.push_str(&format!("{x:e}\n")); // shortest round-trip form: the same f64 back
    }
    std::fs::write(&r, csv).unwrap();
    let out = sagnac()
        .arg("allan")
        .arg(&r)
        .args(["--rate", "1000", "--format", "csv"])
        .args(extra)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    text.lines()
        .skip(1)
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|v| v.parse().unwrap()).collect();
            [f[3], f[4], f[5]]
        })
        .collect()
}

#[test]
fn allan_deviations_scale_past_the_f64_square_range() {
    let y: Vec<f64> = (0..4096u64)
        .map(|i| ((i * 2_654_435_761) % 1_000_003) as f64 / 1e6 - 0.5)
        .collect();
    let base = allan_csv(&y, &[]);
    assert!(base.len() >= 8 && base.iter().all(|d| d[0] > 0.0 && d[0].is_finite()));
    // Samples times 2^±600 (beyond 1e180 and below 1e-180): every θ difference, sum and square
    // is the unscaled one times a power of two, so the deviations must be too, to the bit
    // (not a statistical tolerance: power-of-two scaling is exact in f64).
    for k in [600, -600] {
        let f = 2f64.powi(k);
        let big: Vec<f64> = y.iter().map(|v| v * f).collect();
        let got = allan_csv(&big, &[]);
        assert_eq!(got.len(), base.len());
        for (g, b) in got.iter().zip(&base) {
            assert_eq!(*g, b.map(|v| v * f), "samples scaled by 2^{k}");
        }
    }
    // --scale at the f64 limits: the deviations are the unscaled ones times the scale, to
    // rounding (a few ulp of the product, plus half a subnormal step for --scale 1e-320).
    for s in ["1e308", "1e-320"] {
        let f: f64 = s.parse().unwrap();
        let got = allan_csv(&y, &["--scale", s]);
        for (g, b) in got.iter().zip(&base) {
            for (gv, bv) in g.iter().zip(b) {
                let want = bv * f;
                let tol = 1e-14 * want.abs() + 1e-323;
                assert!(want.is_finite() && want != 0.0, "--scale {s}: {want}");
                assert!((gv - want).abs() <= tol, "--scale {s}: {gv} vs {want}");
            }
        }
    }
}

// --- 13: values whose simulation overflows, underflowing literals

#[test]
fn check_rejects_an_adc_lsb_whose_quantization_overflows() {
    let e = errors(&spec(ARW, "5e-324 V", SCENE), Path::new("."));
    assert!(e.contains("ADC LSB 5e-324 V is finer than 2^-53"), "{e}");
}

#[test]
fn check_rejects_an_ambient_the_simulation_overflows_on() {
    let scene = SCENE.replace("25 degC", "1e300 K");
    let e = errors(&spec(ARW, "0.1 mV", &scene), Path::new("."));
    assert!(
        e.contains("scene `s` cannot be simulated: ambient temperature 1e300 K is outside"),
        "{e}"
    );
}

#[test]
fn nonzero_literal_that_underflows_is_an_error() {
    let e = errors(
        &spec("    arw: 1e-400 deg/sqrt(h)", "0.1 mV", SCENE),
        Path::new("."),
    );
    assert!(e.contains("underflows to 0"), "{e}");
    // Representable as f64 but 0 once converted to SI.
    let e = errors(
        &spec("    bias_instability: 1e-320 deg/h", "0.1 mV", SCENE),
        Path::new("."),
    );
    assert!(e.contains("underflows to 0 in SI units"), "{e}");
    // An honest zero is still a zero.
    assert!(
        compile_str(
            "t.yaml",
            &spec(
                "    arw: 0.0e-400 deg/sqrt(h)\n    rrw: 1 deg/h/sqrt(h)",
                "0.1 mV",
                SCENE
            ),
            Path::new(".")
        )
        .is_ok()
    );
}

// --- 14: check refuses everything later stages refuse

#[test]
fn check_refuses_bias_instability_generators_the_simulator_refuses() {
    for (generator, want) in [
        (
            "window: 0.01 s .. 1e5 s, sections_per_decade: 1e9",
            "sections per decade must lie in (0, 100]",
        ),
        (
            "window: 1e-300 s .. 1e300 s",
            "needs more than 10000 sections",
        ),
    ] {
        let noise = format!("    bias_instability: {{value: 0.05 deg/h, {generator}}}");
        let e = errors(&spec(&noise, "0.1 mV", SCENE), Path::new("."));
        assert!(
            e.contains("the model cannot be simulated") && e.contains(want),
            "{generator}: {e}"
        );
    }
}

// --- 15: sim refuses runs the scene check refuses; both count samples alike

#[test]
fn sim_refuses_a_duration_of_fewer_than_two_samples() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.yaml");
    std::fs::write(&p, spec(ARW, "0.1 mV", SCENE)).unwrap();
    let out_csv = dir.path().join("o.csv");
    let out = sagnac()
        .args(["sim"])
        .arg(&p)
        .args(["--scene", "s", "--duration", "0.001 s", "--out"])
        .arg(&out_csv)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("gives 1 sample(s)"), "{err}");
    assert!(!out_csv.exists());
}

#[test]
fn check_and_sim_agree_on_the_sample_count() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.yaml");
    let scene = SCENE
        .replace("1 kHz", "100 Hz")
        .replace("0.01 s", "0.015 s");
    std::fs::write(&p, spec(ARW, "0.1 mV", &scene)).unwrap();
    let ir = sagnac_compiler::compile_file(&p).unwrap().ir;
    assert_eq!(ir.scenes[0].samples(), 2);
    let out_csv = dir.path().join("o.csv");
    let out = sagnac()
        .args(["sim"])
        .arg(&p)
        .args(["--scene", "s", "--out"])
        .arg(&out_csv)
        .output()
        .unwrap();
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let rows = std::fs::read_to_string(&out_csv).unwrap().lines().count() - 1;
    assert_eq!(rows, 2);
}

// --- 17: YAML 1.2 core schema

#[test]
fn yaml_yes_and_no_are_strings_not_booleans() {
    // A scene named `no` stays `no` (YAML 1.1 made it `false`).
    let src = spec(ARW, "0.1 mV", SCENE).replace("\n  s:\n", "\n  no:\n");
    let ir = compile_str("t.yaml", &src, Path::new(".")).unwrap().ir;
    assert_eq!(ir.scenes[0].name, "no");
}

#[test]
fn yaml_cr_only_line_endings_give_the_right_line() {
    let src = spec("    arw: 0.02 deg/sqrt(hh)", "0.1 mV", SCENE).replace('\n', "\r");
    let e = errors(&src, Path::new("."));
    assert!(e.contains("t.yaml:6:"), "{e}");
}

#[test]
fn yaml_tags_are_refused() {
    for tagged in [
        "!!binary MC4wMiBkZWcvc3FydChoKQ==",
        "!unit 0.02 deg/sqrt(h)",
    ] {
        let src = spec(&format!("    arw: {tagged}"), "0.1 mV", SCENE);
        let e = errors(&src, Path::new("."));
        assert!(
            e.contains("is not allowed in a spec") && e.contains("t.yaml:6:"),
            "{e}"
        );
    }
}

// --- 16: compare refuses what cannot be compared; unresolvable CI levels are errors

/// Run `sagnac compare` on a recording with `u_v` samples `u` at 1 kHz; (exit code, stderr).
fn compare(u: &[f64], extra: &[&str]) -> (Option<i32>, String) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("s.yaml");
    std::fs::write(&p, spec(ARW, "0.1 mV", SCENE)).unwrap();
    let mut csv = String::from("t_s,u_v\n");
    for (i, x) in u.iter().enumerate() {
        csv.push_str(&format!("{},{x}\n", i as f64 * 1e-3));
    }
    let r = dir.path().join("r.csv");
    std::fs::write(&r, csv).unwrap();
    let out = sagnac()
        .arg("compare")
        .arg(&p)
        .arg(&r)
        .args(["--scene", "s"])
        .args(extra)
        .output()
        .unwrap();
    (
        out.status.code(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

#[test]
fn compare_refuses_a_recording_too_short_to_compare() {
    let (code, err) = compare(&[0.1, 0.2, 0.3], &[]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("at least 8"), "{err}");
}

#[test]
fn compare_refuses_a_constant_recording() {
    let (code, err) = compare(&[0.5; 1000], &[]);
    assert_eq!(code, Some(1), "{err}");
    assert!(err.contains("nothing to compare"), "{err}");
}

#[test]
fn ci_levels_the_chi2_inverse_cannot_resolve_are_errors() {
    let noise: Vec<f64> = (0..1000)
        .map(|i| ((i * 7919) % 1000) as f64 * 1e-7)
        .collect();
    let (code, err) = compare(&noise, &["--ci", "0.9999999999999999"]);
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("cannot resolve"), "{err}");
    let out = sagnac()
        .args(["allan", "r.csv", "--ci", "0.9999999999999999"])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("cannot resolve"), "{err}");
}
