//! Each error class of the checker produces its message at the right span.

use std::path::Path;

use crate::diag::Diagnostics;
use crate::ir::Ir;

fn spec_dir() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../spec"))
}

fn run(src: &str) -> (Option<Ir>, Diagnostics) {
    super::check("t.yaml", src, spec_dir())
}

#[test]
fn vg910q_checks_clean() {
    let src = std::fs::read_to_string(spec_dir().join("vg910q.yaml")).unwrap();
    let (ir, d) = run(&src);
    eprintln!("{}", d.render_plain());
    let ir = ir.expect("vg910q must check");
    eprintln!("{ir}");
    assert!(d.is_empty());
}

/// A small valid spec that the tests below break one way at a time.
const BASE: &str = "\
sagnac: 1
gyro: G
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
  bandwidth: 450 Hz
  arw: 0.04 deg/sqrt(h)
  bias_drift: 10 deg/h
  sf_stability: 0.1 %
  operating_temperature: -40 degC .. 60 degC
model:
  noise:
    arw: 0.04 deg/sqrt(h)
  turn_on:
    bias: 10 deg/h
    scale_factor: 0.1 %
  thermal:
    warmup_time_constant: 600 s
    reference: 25 degC
    calibrated_range: -40 degC .. 60 degC
    sf_t: 50 ppm/K*dT
scenes:
  s:
    sample_rate: 1 kHz
    duration: 1 h
";

/// (severity, message, the source text under the primary span) of every diagnostic.
fn diags_of(src: &str) -> Vec<(crate::diag::Severity, String, String)> {
    let (_, d) = run(src);
    d.iter()
        .map(|x| {
            let under = src
                .get(x.span.clone())
                .unwrap_or("<out of range>")
                .to_owned();
            (x.severity, x.message.clone(), under)
        })
        .collect()
}

/// The single error of `src`, as (message, spanned text, rendered help/notes).
fn one_error(src: &str) -> (String, String, String) {
    let (ir, d) = run(src);
    assert!(ir.is_none());
    let errs: Vec<_> = d.iter().filter(|x| x.is_error()).collect();
    assert_eq!(errs.len(), 1, "{}", d.render_plain());
    let e = errs[0];
    let under = src
        .get(e.span.clone())
        .unwrap_or("<out of range>")
        .to_owned();
    let extra = [e.help.clone(), e.notes.clone()].concat().join(" | ");
    (e.message.clone(), under, extra)
}

fn with(old: &str, new: &str) -> String {
    assert!(BASE.contains(old), "BASE lacks {old:?}");
    BASE.replacen(old, new, 1)
}

#[test]
fn base_is_valid() {
    let (ir, d) = run(BASE);
    assert!(ir.is_some() && d.is_empty(), "{}", d.render_plain());
}

#[test]
fn yaml_syntax_error() {
    let (m, _, _) = one_error(&with("gyro: G\n", "gyro: [G\n"));
    assert!(m.starts_with("invalid YAML"), "{m}");
}

#[test]
fn empty_and_comment_only_files() {
    let (m, ..) = one_error("");
    assert_eq!(m, "the spec file is empty");
    let (m, ..) = one_error("# nothing\n");
    assert!(m.contains("no content"), "{m}");
    let (m, ..) = one_error("- a list\n");
    assert!(m.contains("must be a mapping"), "{m}");
}

#[test]
fn format_version_missing_or_unsupported() {
    let (m, ..) = one_error(&with("sagnac: 1\n", ""));
    assert!(m.contains("missing the format-version key"), "{m}");
    let (m, under, _) = one_error(&with("sagnac: 1", "sagnac: 2"));
    assert!(m.contains("unsupported spec format version 2"), "{m}");
    assert_eq!(under, "2");
}

#[test]
fn unknown_key_suggests_the_closest() {
    let (m, under, help) = one_error(&with("  noise:\n    arw:", "  noise:\n    arv:"));
    assert_eq!(m, "unknown key `arv` in `model.noise`");
    assert_eq!(under, "arv");
    assert!(help.contains("did you mean `arw`?"), "{help}");
    let (m, _, help) = one_error(&with("scenes:", "scense:"));
    assert!(m.contains("unknown key `scense` at the top level"), "{m}");
    assert!(help.contains("`scenes`"), "{help}");
}

#[test]
fn missing_required_key_points_at_its_section() {
    let (m, under, help) = one_error(&with("  scale_factor: 7 mV/(deg/s)\n", ""));
    assert_eq!(m, "missing required key `scale_factor` in `datasheet`");
    assert_eq!(under, "datasheet");
    assert!(help.contains("scale_factor: 7 mV/(deg/s)"), "{help}");
}

#[test]
fn wrong_yaml_types() {
    let (m, under, _) = one_error(&with(
        "arw: 0.04 deg/sqrt(h)\n  bias",
        "arw: [1, 2]\n  bias",
    ));
    assert!(
        m.contains("must be a quantity like `0.04 deg/sqrt(h)`, found a list"),
        "{m}"
    );
    assert_eq!(under, "");
    let (m, under, _) = one_error(&with("duration: 1 h", "duration: 1 h\n    seed: -3"));
    assert!(
        m.contains("`scenes.s.seed` must be from 0 to 2^64-1, found -3"),
        "{m}"
    );
    assert_eq!(under, "-3");
    let (m, ..) = one_error(&with(
        "  noise:\n",
        "  output: {saturation: yes please}\n  noise:\n",
    ));
    assert!(
        m.contains("`model.output.saturation` must be `true` or `false`"),
        "{m}"
    );
}

#[test]
fn dimension_mismatch_explains_what_was_written() {
    let (m, under, help) = one_error(&with("    arw: 0.04 deg/sqrt(h)", "    arw: 10 deg/h"));
    assert_eq!(
        m,
        "ARW `model.noise.arw` expects angle/√time, found angle/time: `10 deg/h` is an angular rate or a bias"
    );
    assert_eq!(under, "10 deg/h");
    assert!(
        help.contains("an ARW reads like `0.04 deg/sqrt(h)`"),
        "{help}"
    );
}

#[test]
fn bad_units_point_inside_the_value() {
    let (m, under, _) = one_error(&with(
        "    arw: 0.04 deg/sqrt(h)",
        "    arw: 0.04 deg/sqrt(hx)",
    ));
    assert!(m.starts_with("in `model.noise.arw`:"), "{m}");
    assert_eq!(under, "hx");
    // Quoted scalars: the span skips the quote.
    let (_, under, _) = one_error(&with(
        "    arw: 0.04 deg/sqrt(h)",
        "    arw: '0.04 deg/sqrt(hx)'",
    ));
    assert_eq!(under, "hx");
}

#[test]
fn unbalanced_parentheses() {
    let (m, under, _) = one_error(&with("7 mV/(deg/s)", "7 mV/(deg/s"));
    assert!(m.starts_with("in `datasheet.scale_factor`:"), "{m}");
    assert!(!under.is_empty() || m.contains(')'), "{m} / {under:?}");
}

#[test]
fn degc_inside_a_compound_unit() {
    let src = with(
        "duration: 1 h",
        "duration: 1 h\n    ambient: {ramp: {from: 20 degC, to: 30 degC, rate: 1 degC/min}}",
    );
    // A temperature difference inside a compound unit: degC/min is K/min (issue 11).
    let (ir, d) = run(&src);
    assert!(d.is_empty(), "{}", d.render_plain());
    let over = |ir: Ir| match &ir.scenes[0].ambient {
        crate::ir::AmbientProfile::Ramp { over, .. } => over.si,
        other => panic!("{other:?}"),
    };
    let k = run(&src.replace("1 degC/min", "1 K/min")).0.unwrap();
    // 10 K at 1 K/min: 600 s either way.
    assert_eq!(over(ir.unwrap()), over(k));
}

#[test]
fn signs_positive_and_non_negative() {
    let (m, under, _) = one_error(&with("bandwidth: 450 Hz", "bandwidth: -450 Hz"));
    assert_eq!(
        m,
        "bandwidth `datasheet.bandwidth` must be positive, found `-450 Hz`"
    );
    assert_eq!(under, "-450 Hz");
    let (m, _, help) = one_error(&with(
        "    arw: 0.04 deg/sqrt(h)",
        "    arw: 0.04 deg/sqrt(h)\n    rrw: -1 deg/h/sqrt(h)",
    ));
    assert!(m.contains("must not be negative"), "{m}");
    assert!(help.contains("0 means the term is absent"), "{help}");
    // Zero is fine for a noise intensity, not for a time constant.
    assert!(
        run(&with(
            "    arw: 0.04 deg/sqrt(h)",
            "    arw: 0.04 deg/sqrt(h)\n    rrw: 0 deg/h/sqrt(h)"
        ))
        .0
        .is_some()
    );
    let (m, ..) = one_error(&with(
        "warmup_time_constant: 600 s",
        "warmup_time_constant: 0 s",
    ));
    assert!(m.contains("must be positive"), "{m}");
}

#[test]
fn inverted_range() {
    let (m, under, _) = one_error(&with(
        "calibrated_range: -40 degC .. 60 degC",
        "calibrated_range: 60 degC .. -40 degC",
    ));
    assert_eq!(
        m,
        "inverted range in `model.thermal.calibrated_range`: `60 degC .. -40 degC` has lo ≥ hi"
    );
    assert_eq!(under, "60 degC .. -40 degC");
}

#[test]
fn polynomial_degree_and_variable() {
    let (m, under, _) = one_error(&with(
        "sf_t: 50 ppm/K*dT",
        "sf_t: 50 ppm/K*dT + 1e-9 K^-4*dT^4",
    ));
    assert!(
        m.contains("has degree 4 in dT; the model allows degree 3 at most"),
        "{m}"
    );
    assert_eq!(under, "50 ppm/K*dT + 1e-9 K^-4*dT^4");
    let (m, ..) = one_error(&with(
        "sf_t: 50 ppm/K*dT",
        "sf_t: 50 ppm/K*dT\n    sf_tdot: 1 ppm/(K/s)^2*Tdot^2",
    ));
    assert!(
        m.contains("has degree 2 in Tdot; the model allows degree 1"),
        "{m}"
    );
    let (m, _, help) = one_error(&with("sf_t: 50 ppm/K*dT", "sf_t: 20 ppm/(K/min)*Tdot"));
    assert!(
        m.contains("is a polynomial in `dT`, but it uses `Tdot`"),
        "{m}"
    );
    assert!(help.contains("_tdot"), "{help}");
    let (m, under, _) = one_error(&with(
        "sf_t: 50 ppm/K*dT",
        "sf_t: [0, 50 ppm/K, 0, 0, 1e-12 K^-4]",
    ));
    assert!(m.contains("has 5 coefficients"), "{m}");
    assert_eq!(under, "1e-12 K^-4");
    let (m, under, _) = one_error(&with("sf_t: 50 ppm/K*dT", "sf_t: [0, 50 ppm]"));
    assert!(
        m.contains("expects 1/temperature, found dimensionless"),
        "{m}"
    );
    assert_eq!(under, "50 ppm");
    let (m, ..) = one_error(&with("sf_t: 50 ppm/K*dT", "sf_t: 50 deg/h/K*dT"));
    assert!(
        m.contains("must be dimensionless in value, found angle/time"),
        "{m}"
    );
}

#[test]
fn list_and_expression_forms_agree() {
    let a = run(&with(
        "sf_t: 50 ppm/K*dT",
        "sf_t: 1 ppm + 50 ppm/K*dT - 0.01 ppm/K^3*dT^3",
    ))
    .0
    .unwrap();
    let b = run(&with(
        "sf_t: 50 ppm/K*dT",
        "sf_t: [1 ppm, 50 ppm/K, 0, -0.01 ppm/K^3]",
    ))
    .0
    .unwrap();
    let (pa, pb) = (
        &a.model.thermal.as_ref().unwrap().sf_t,
        &b.model.thermal.as_ref().unwrap().sf_t,
    );
    for (x, y) in pa.coeffs.iter().zip(&pb.coeffs) {
        assert!(
            (x - y).abs() <= 1e-15 * x.abs().max(1e-30),
            "{:?} vs {:?}",
            pa.coeffs,
            pb.coeffs
        );
    }
}

#[test]
fn scale_factor_envelope() {
    // 0.5 %/K over dT in -65..35 K moves S by 32 %.
    let (m, under, notes) = one_error(&with("sf_t: 50 ppm/K*dT", "sf_t: 0.5 %/K*dT"));
    assert!(m.contains("move S by more than 10 %"), "{m}");
    assert_eq!(under, "0.5 %/K*dT");
    assert!(
        notes.contains("S/S0 ranges over 0.6750 .. 1.1750"),
        "{notes}"
    );
    // 2 %/K makes S negative at the cold end.
    let (m, ..) = one_error(&with("sf_t: 50 ppm/K*dT", "sf_t: 2 %/K*dT"));
    assert!(m.contains("make S ≤ 0"), "{m}");
    // The Tdot term over ±10 K/min: 1 %/(K/min) → ±10 %, just over with the dT term.
    let (m, under, _) = one_error(&with(
        "sf_t: 50 ppm/K*dT",
        "sf_t: 50 ppm/K*dT\n    sf_tdot: 1 %/(K/min)*Tdot",
    ));
    assert!(m.contains("more than 10 %"), "{m}");
    assert_eq!(under, "1 %/(K/min)*Tdot");
    // An interior extreme counts, not just the ends: -6e-5·(dT + 65)(dT - 35) is 0 at both
    // ends of dT ∈ [-65, 35] K and +15 % at dT = -15 K.
    let (m, _, notes) = one_error(&with(
        "sf_t: 50 ppm/K*dT",
        "sf_t: 0.1365 - 1.8e-3 K^-1*dT - 6e-5 K^-2*dT^2",
    ));
    assert!(m.contains("more than 10 %"), "{m}");
    assert!(notes.contains(".. 1.1500"), "{notes}");
}

#[test]
fn datasheet_vs_model_warnings() {
    let src = with(
        "    arw: 0.04 deg/sqrt(h)\n  turn_on:\n    bias: 10 deg/h\n    scale_factor: 0.1 %",
        "    arw: 0.05 deg/sqrt(h)\n  turn_on:\n    bias: 12 deg/h\n    scale_factor: 0.2 %",
    );
    let d = diags_of(&src);
    assert_eq!(d.len(), 3, "{d:?}");
    assert!(d.iter().all(|x| x.0 == crate::diag::Severity::Warning));
    assert!(
        d[0].1.contains("the model's ARW") && d[0].2 == "0.05 deg/sqrt(h)",
        "{d:?}"
    );
    assert!(
        d[1].1.contains("turn-on bias") && d[1].2 == "12 deg/h",
        "{d:?}"
    );
    assert!(
        d[2].1.contains("turn-on scale-factor error") && d[2].2 == "0.2 %",
        "{d:?}"
    );
    // Within 10 %: silent.
    assert!(
        diags_of(&with(
            "    arw: 0.04 deg/sqrt(h)\n  turn_on",
            "    arw: 0.042 deg/sqrt(h)\n  turn_on"
        ))
        .is_empty()
    );
}

#[test]
fn sampling_below_twice_the_filter_bandwidth_warns() {
    let src = with("  noise:\n", "  output: {filter: datasheet}\n  noise:\n");
    // 450 Hz filter: 900 Hz is enough, 800 Hz is not.
    assert!(diags_of(&src.replace("1 kHz", "900 Hz")).is_empty());
    let d = diags_of(&src.replace("1 kHz", "800 Hz"));
    assert_eq!(d.len(), 1, "{d:?}");
    assert!(
        d[0].1.contains("below twice the output filter's bandwidth"),
        "{d:?}"
    );
    assert_eq!(d[0].2, "800 Hz");
    let (m, ..) = one_error(
        &with("  noise:\n", "  output: {filter: datasheet}\n  noise:\n")
            .replace("  bandwidth: 450 Hz\n", ""),
    );
    assert!(
        m.contains("`filter: datasheet` needs `datasheet.bandwidth`"),
        "{m}"
    );
}

#[test]
fn too_few_samples() {
    let (m, under, _) = one_error(&with("duration: 1 h", "duration: 1.4 ms"));
    assert!(
        m.contains("gives 1 sample(s); a scene needs at least 2"),
        "{m}"
    );
    assert_eq!(under, "1 kHz");
}

#[test]
fn profiles() {
    let scene = |extra: &str| with("duration: 1 h", &format!("duration: 1 h\n{extra}"));
    let ok = run(&scene(
        "    rate: {steps: {dwell: 10 min, rates: [0 deg/s, 10 deg/s]}}\n    ambient: {soak_cycle: {low: -40 degC, high: 60 degC, soak: 1 h, ramps: [1 K/min, -1 K/min]}}",
    ));
    assert!(ok.0.is_some(), "{}", ok.1.render_plain());
    let (m, under, _) = one_error(&scene(
        "    ambient: {soak_cycle: {low: -40 degC, high: 60 degC, soak: 1 h, ramps: [1 K/min, 1 K/min]}}",
    ));
    assert!(m.contains("ramps[1]` must be negative"), "{m}");
    assert_eq!(under, "1 K/min");
    let (m, ..) = one_error(&scene("    ambient: {ramp: {from: 20 degC, to: 30 degC}}"));
    assert!(m.contains("needs `rate`"), "{m}");
    let (m, ..) = one_error(&scene(
        "    ambient: {ramp: {from: 20 degC, to: 30 degC, rate: -1 K/min}}",
    ));
    assert!(m.contains("goes the wrong way"), "{m}");
    let (m, ..) = one_error(&scene("    rate: {constant: 1 deg/s, static: {}}"));
    assert!(m.contains("exactly one profile kind, found 2"), "{m}");
    let (m, under, _) = one_error(&scene("    rate: {stepz: {}}"));
    assert!(m.contains("unknown key `stepz`"), "{m}");
    assert_eq!(under, "stepz");
    let (m, under, _) = one_error(&scene(
        "    rate: {steps: {dwell: 0.1 ms, rates: [0 deg/s]}}",
    ));
    assert!(m.contains("too many"), "{m}");
    assert_eq!(under, "0.1 ms");
}

#[test]
fn rate_beyond_range_warns() {
    let src = with("duration: 1 h", "duration: 1 h\n    rate: 200 deg/s");
    let d = diags_of(&src);
    assert_eq!(d.len(), 1, "{d:?}");
    assert!(d[0].1.contains("beyond the datasheet range"), "{d:?}");
    assert_eq!(d[0].2, "200 deg/s");
}

#[test]
fn csv_errors_carry_the_csv_line() {
    let dir = std::env::temp_dir().join(format!("sagnac-check-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("r.csv"), "t,rate\n0,1\n1,x\n").unwrap();
    let src = with(
        "duration: 1 h",
        "duration: 1 h\n    rate: {csv: {file: r.csv, unit: deg/s}}",
    );
    let (ir, d) = super::check("t.yaml", &src, &dir);
    assert!(ir.is_none());
    let csv_name = dir.join("r.csv").display().to_string();
    let e: Vec<_> = d.iter().collect();
    assert_eq!(e.len(), 2, "{}", d.render_plain());
    // Sorted: the spec file first (read first), then the CSV.
    assert_eq!(e[0].file, "t.yaml");
    // `file:line:col`, and the CSV's text is not quoted (issue 15, item 2).
    assert_eq!(e[1].file, csv_name);
    assert_eq!(d.line_col(e[1]), Some((3, 3)));
    assert!(
        e[1].message.starts_with("line 3: the value field is not"),
        "{}",
        e[1].message
    );
    assert!(!d.render_plain().contains(",x"), "{}", d.render_plain());
    let (m, under, _) = one_error(&with(
        "duration: 1 h",
        "duration: 1 h\n    rate: {csv: {file: nope.csv, unit: deg/s}}",
    ));
    assert!(m.contains("cannot read CSV file"), "{m}");
    assert_eq!(under, "nope.csv");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn non_finite_numbers_are_rejected() {
    let d = diags_of(&with("bias_drift: 10 deg/h", "bias_drift: 1e400 deg/h"));
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(d[0].0, crate::diag::Severity::Error);
}

#[test]
fn every_error_is_reported_at_once_in_order() {
    let src = with("bandwidth: 450 Hz", "bandwidth: -450 Hz")
        .replace(
            "    arw: 0.04 deg/sqrt(h)\n  turn_on",
            "    arw: 10 deg/h\n  turn_on",
        )
        .replace("warmup_time_constant", "warmup_time_constnt")
        .replace("duration: 1 h", "duration: 1 ms");
    let d = diags_of(&src);
    let msgs: Vec<&str> = d.iter().map(|x| x.1.as_str()).collect();
    assert_eq!(d.len(), 5, "{msgs:#?}");
    assert!(msgs[0].contains("bandwidth"));
    assert!(msgs[1].contains("ARW"));
    // The missing key is reported at its section's key (`thermal:`), before the typo.
    assert!(msgs[2].contains("missing required key `warmup_time_constant`"));
    assert!(msgs[3].contains("unknown key `warmup_time_constnt`"));
    assert!(msgs[4].contains("at least 2"));
}

#[test]
fn internal_unit_tables_parse() {
    // `dim_of` panics on a bad internal unit string; make sure none is.
    let units = [
        "rad",
        "rad/s",
        "rad/sqrt(s)",
        "rad/s/sqrt(s)",
        "rad/s/s",
        "s",
        "Hz",
        "K",
        "K/s",
        "V",
        "V/(rad/s)",
        "1",
        "rad/s/K",
        "rad/s/K^2",
        "rad/s/K^3",
        "rad/s/(K/s)",
        "1/K",
        "1/K^2",
        "1/K^3",
        "1/(K/s)",
    ];
    for u in units {
        let _ = super::value::dim_of(u);
    }
}

#[test]
fn hostile_yaml_does_not_panic() {
    let deep = "[".repeat(100_000);
    let _ = run(&deep);
    let deep_map = "a: ".repeat(10_000) + "1";
    let _ = run(&deep_map);
    let laughs = "a: &a [x, x, x, x, x, x, x, x, x, x]\nb: &b [*a, *a, *a, *a, *a, *a, *a, *a, *a, *a]\nc: &c [*b, *b, *b, *b, *b, *b, *b, *b, *b, *b]\nd: &d [*c, *c, *c, *c, *c, *c, *c, *c, *c, *c]\ne: &e [*d, *d, *d, *d, *d, *d, *d, *d, *d, *d]\nf: [*e, *e, *e, *e, *e, *e, *e, *e, *e, *e]\n";
    let _ = run(laughs);
    let _ = run(
        "sagnac: 1\ngyro: G\ndatasheet: {range: 1e308 deg/s, scale_factor: 1e308 V/(deg/s)}\nmodel: {}\nscenes: {s: {sample_rate: 1e308 Hz, duration: 1e308 s}}\n",
    );
    let _ = run(
        "sagnac: 1\ngyro: G\ndatasheet: {range: 150 deg/s, scale_factor: 7 mV/(deg/s)}\nmodel: {}\nscenes: {s: {sample_rate: 1 Hz, duration: 1e300 s, ambient: {soak_cycle: {low: 1 K, high: 2 K, soak: 1e-300 s, ramps: [1e300 K/s, -1e300 K/s]}}}}\n",
    );
}

mod props {
    use proptest::prelude::*;

    const VG: &str = include_str!("../../../spec/vg910q.yaml");

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

        /// Random bytes never panic the front end (through the same UTF-8 path as files).
        #[test]
        fn random_text(s in "\\PC{0,200}") {
            let _ = super::run(&s);
        }

        /// Splicing random text into the real spec never panics, and an error always has a
        /// span inside the file.
        #[test]
        fn mutated_spec(at in 0usize..VG.len(), cut in 0usize..40, insert in "[ -~\\n]{0,20}") {
            let mut at = at;
            while !VG.is_char_boundary(at) { at -= 1; }
            let mut end = (at + cut).min(VG.len());
            while !VG.is_char_boundary(end) { end -= 1; }
            let src = format!("{}{}{}", &VG[..at], insert, &VG[end..]);
            let (_, d) = super::run(&src);
            for x in d.iter().filter(|x| x.file == "t.yaml") {
                prop_assert!(x.span.end <= src.len() && x.span.start <= x.span.end, "{:?}", x);
            }
            let _ = d.render_plain();
        }
    }
}

#[test]
fn ambient_outside_the_calibrated_range_warns() {
    let scene = |amb: &str| {
        with(
            "duration: 1 h",
            &format!("duration: 1 h\n    ambient: {amb}"),
        )
    };
    let d = diags_of(&scene("70 degC"));
    assert_eq!(d.len(), 1, "{d:?}");
    assert!(d[0].1.contains("leaves the calibrated range"), "{d:?}");
    assert_eq!(d[0].2, "70 degC");
    let d = diags_of(&scene("{ramp: {from: 20 degC, to: 80 degC, over: 1 h}}"));
    assert_eq!(d.len(), 1, "{d:?}");
    assert!(diags_of(&scene("{ramp: {from: -40 degC, to: 60 degC, over: 1 h}}")).is_empty());
}

#[test]
fn duplicate_keys_point_at_both() {
    let (ir, d) = run(&with("gyro: G\n", "gyro: G\ngyro: H\n"));
    assert!(ir.is_none());
    let e: Vec<_> = d.iter().collect();
    assert_eq!(e.len(), 1, "{}", d.render_plain());
    assert_eq!(e[0].message, "duplicate key `gyro` at the top level");
    assert_eq!(e[0].labels[0].1, "first defined here");
    let (m, ..) = one_error(&with(
        "scenes:\n",
        "scenes:\n  s: {sample_rate: 1 Hz, duration: 1 h}\n",
    ));
    assert_eq!(m, "duplicate scene `s`");
}
