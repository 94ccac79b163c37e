//! Tests of the spec writeback.

use super::*;

const RAD_SQRT_S_TO_DEG_SQRT_H: f64 = 180.0 / std::f64::consts::PI * 60.0;

const SPEC: &str = "sagnac: 1\ngyro: T\ndatasheet:\n  range: 100 deg/s\n  scale_factor: 10 mV/(deg/s)\nmodel:\n  noise:\n    arw: 0.1 deg/sqrt(h)   # old comment\n  thermal:\n    warmup_time_constant: 300 s\n    reference: 20 degC\n    calibrated_range: 0 degC .. 40 degC\n    bias_t: 1 deg/h + 0.1 deg/h/K*dT\n";

#[test]
fn inserts_into_flow_style_empty_and_null_noise_mappings() {
    let edits = vec![
        Edit::text(&["model", "noise", "arw"], "0.2 deg/sqrt(h)", Some("id")),
        Edit::text(&["model", "noise", "rrw"], "1 deg/h/sqrt(h)", Some("id")),
    ];
    let block = "    arw: 0.1 deg/sqrt(h)   # old comment\n";
    for (noise, want) in [
        (
            "  noise: {arw: 0.1 deg/sqrt(h)}\n",
            "  noise: {arw: 0.2 deg/sqrt(h), rrw: 1 deg/h/sqrt(h)}\n",
        ),
        (
            "  noise: {}\n",
            "  noise: {arw: 0.2 deg/sqrt(h), rrw: 1 deg/h/sqrt(h)}\n",
        ),
        (
            "  noise:\n",
            "  noise:\n    arw: 0.2 deg/sqrt(h)  # id\n    rrw: 1 deg/h/sqrt(h)  # id\n",
        ),
        (
            "  noise: ~\n",
            "  noise:\n    arw: 0.2 deg/sqrt(h)  # id\n    rrw: 1 deg/h/sqrt(h)  # id\n",
        ),
    ] {
        let src = SPEC.replace(&format!("  noise:\n{block}"), noise);
        let out = apply("t.yaml", &src, Path::new("."), &edits)
            .unwrap_or_else(|e| panic!("{noise:?}: {e}"));
        assert!(out.contains(want), "{noise:?}:\n{out}");
    }
}

#[test]
fn relative_csv_paths_are_rebased_to_where_the_spec_is_written() {
    let dir = std::env::temp_dir().join(format!("sagnac-rebase-{}", std::process::id()));
    let (a, b) = (dir.join("a"), dir.join("b").join("c"));
    std::fs::create_dir_all(&a).unwrap();
    std::fs::create_dir_all(&b).unwrap();
    let src = "x:\n  csv: {file: p.csv, time: t}\ny:\n  csv:\n    file: /abs/q.csv\n";
    let out = rebase_files("s.yaml", src, &a, &b).unwrap();
    assert_eq!(
        out,
        "x:\n  csv: {file: \"../../a/p.csv\", time: t}\ny:\n  csv:\n    file: /abs/q.csv\n"
    );
    assert_eq!(rebase_files("s.yaml", src, &a, &a).unwrap(), src);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn folded_and_literal_scalars_are_replaced_whole() {
    let edits = vec![Edit::text(
        &["model", "noise", "arw"],
        "0.2 deg/sqrt(h)",
        Some("id"),
    )];
    for folded in [
        "    arw: >\n      0.1 deg/sqrt(h)\n",
        "    arw: >-\n      0.1\n      deg/sqrt(h)\n",
        "    arw: |\n      0.1 deg/sqrt(h)\n",
    ] {
        let src = SPEC.replace("    arw: 0.1 deg/sqrt(h)   # old comment\n", folded);
        let out = apply("t.yaml", &src, Path::new("."), &edits)
            .unwrap_or_else(|e| panic!("{folded:?}: {e}"));
        assert!(
            out.contains("  noise:\n    arw: 0.2 deg/sqrt(h)  # id\n  thermal:"),
            "{folded:?}:\n{out}"
        );
    }
}

#[test]
fn a_crlf_spec_is_written_back_with_crlf_only() {
    let edits = vec![Edit::text(
        &["model", "noise", "rrw"],
        "1 deg/h/sqrt(h)",
        None,
    )];
    let src = SPEC.replace('\n', "\r\n");
    let out = apply("t.yaml", &src, Path::new("."), &edits).unwrap();
    assert!(out.contains("rrw: 1 deg/h/sqrt(h)\r\n"), "{out:?}");
    assert_eq!(out.matches('\n').count(), out.matches("\r\n").count());
}

#[test]
fn replaces_in_place_and_inserts_missing_keys() {
    let edits = vec![
        Edit::text(
            &["model", "noise", "arw"],
            "0.2 deg/sqrt(h)",
            Some("identified"),
        ),
        Edit::text(&["model", "noise", "rrw"], "1 deg/h/sqrt(h)", None),
        Edit::text(
            &["model", "thermal", "sf_tdot"],
            "[0, 20 ppm/(K/min)]",
            Some("fitted"),
        ),
    ];
    let out = apply("t.yaml", SPEC, Path::new("."), &edits).unwrap();
    assert!(
        out.contains("    arw: 0.2 deg/sqrt(h)  # identified\n    rrw: 1 deg/h/sqrt(h)\n"),
        "{out}"
    );
    assert!(!out.contains("old comment"));
    assert!(
        out.ends_with("    sf_tdot: [0, 20 ppm/(K/min)]  # fitted\n"),
        "{out}"
    );
    let edits = vec![Edit {
        path: vec!["model".into(), "thermal".into()],
        value: Val::KeyComment,
        note: Some("calibrated".into()),
    }];
    let src = SPEC.replace("  thermal:\n", "  thermal:   # ILLUSTRATIVE\n");
    let out2 = apply("t.yaml", &src, Path::new("."), &edits).unwrap();
    assert!(
        out2.contains("  thermal:  # calibrated\n    warmup"),
        "{out2}"
    );
    let ir = crate::compile_str("t.yaml", &out, Path::new("."))
        .unwrap()
        .ir;
    let m = ir.model();
    assert!((m.noise.arw_rad_per_sqrt_s * RAD_SQRT_S_TO_DEG_SQRT_H - 0.2).abs() < 1e-15);
    let th = m.thermal.unwrap();
    assert!((th.sf_tdot[1] - 20e-6 * 60.0).abs() < 1e-18);
}

#[test]
fn numbers_round_trip() {
    for x in [1.0, -2.5e-7, 123.456, 9.87654321e12, 3e-3, 0.0] {
        let s = num(x);
        assert_eq!(s.parse::<f64>().unwrap(), x, "{s}");
    }
}

#[test]
fn a_bad_patch_is_an_error_not_a_file() {
    let edits = vec![Edit::text(&["model", "noise", "arw"], "12 V", None)];
    assert!(apply("t.yaml", SPEC, Path::new("."), &edits).is_err());
    let edits = vec![Edit::text(&["gyro", "x"], "1", None)];
    assert!(apply("t.yaml", SPEC, Path::new("."), &edits).is_err());
}
