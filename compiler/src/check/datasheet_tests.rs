//! The datasheet vocabulary (issue 11): the IR carries the stated figures, the B they imply
//! and how each value was written.

use std::path::Path;

use crate::diag::Diagnostics;
use crate::ir::{ALLAN_FLOOR_PER_B, BiasConvention, Ir, Qualifier, Written};

fn run(datasheet: &str, model: &str) -> (Option<Ir>, Diagnostics) {
    let src = format!(
        "sagnac: 1\ngyro: G\ndatasheet:\n  scale_factor: 7 mV/(deg/s)\n{datasheet}\nmodel:\n{model}\n"
    );
    super::check("t.yaml", &src, Path::new("."))
}

const DEG_H: f64 = std::f64::consts::PI / 180.0 / 3600.0;

#[test]
fn the_allan_floor_factor_is_sqrt_2ln2_over_pi() {
    let exact = (2.0 * std::f64::consts::LN_2 / std::f64::consts::PI).sqrt();
    assert_eq!(ALLAN_FLOOR_PER_B, exact);
}

#[test]
fn bias_instability_conventions_imply_b() {
    let (ir, d) = run(
        "  range: 300 deg/s\n  bias_instability: {allan_minimum: 0.007 deg/s typ}",
        "  noise: {bias_instability: 37.94 deg/h}",
    );
    assert!(d.is_empty(), "{}", d.render_plain());
    let bi = ir.unwrap().datasheet.bias_instability.unwrap();
    assert_eq!(bi.convention, BiasConvention::AllanMinimum);
    assert_eq!(bi.stated.si, 0.007 * 3600.0 * DEG_H);
    assert_eq!(bi.b, bi.stated.si / ALLAN_FLOOR_PER_B);
    assert!((bi.b / DEG_H - 37.9357).abs() < 1e-4, "{}", bi.b / DEG_H);

    let (ir, _) = run(
        "  range: 300 deg/s\n  bias_instability: {floor: 0.05 deg/h}",
        "  noise: {bias_instability: 0.05 deg/h}",
    );
    let bi = ir.unwrap().datasheet.bias_instability.unwrap();
    assert_eq!((bi.convention, bi.b), (BiasConvention::Floor, bi.stated.si));
}

#[test]
fn the_allan_minimum_entered_as_b_warns() {
    // The case: 0.007 deg/s = 25.2 deg/h taken as B leaves the floor 34 % low.
    let (ir, d) = run(
        "  range: 300 deg/s\n  bias_instability: {allan_minimum: 0.007 deg/s}",
        "  noise: {bias_instability: 25.2 deg/h}",
    );
    assert!(ir.is_some());
    let text = d.render_plain();
    assert!(
        text.contains("warning: the model's bias instability"),
        "{text}"
    );
    assert!(text.contains("= 37.9357 deg/h"), "{text}");
    // Absent from the model: also a warning (the datasheet says there is one).
    let (_, d) = run(
        "  range: 300 deg/s\n  bias_instability: {floor: 1 deg/h}",
        "  noise: {arw: 0.1 deg/√h}",
    );
    assert!(
        d.render_plain().contains("absent (0)"),
        "{}",
        d.render_plain()
    );
}

#[test]
fn bias_instability_needs_exactly_one_convention() {
    for (bi, want) in [
        ("0.007 deg/s", "must say which figure it is"),
        ("{}", "needs `allan_minimum` or `floor`"),
        ("{allan_minimum: 1 deg/h, floor: 1 deg/h}", "not both"),
        ("{minimum: 1 deg/h}", "unknown key `minimum`"),
        ("{floor: 1 deg/s/√h}", "expects angle/time"),
    ] {
        let (ir, d) = run(
            &format!("  range: 300 deg/s\n  bias_instability: {bi}"),
            "  noise: {arw: 0.1 deg/√h}",
        );
        assert!(ir.is_none(), "{bi}");
        assert!(
            d.render_plain().contains(want),
            "{bi}: {}",
            d.render_plain()
        );
    }
}

#[test]
fn new_keys_in_si_with_their_notation() {
    let (ir, d) = run(
        "  range: ±490 deg/s max\n  bias_repeatability: ±0.5 deg/h 1σ\n  sf_nonlinearity: 100 ppm typ\n  output_data_rate: 1 kHz\n  g_sensitivity: 1 deg/h/g",
        "  turn_on: {bias: 0.5 deg/h}",
    );
    assert!(d.is_empty(), "{}", d.render_plain());
    let ds = ir.unwrap().datasheet;
    assert_eq!(ds.range.si, 490.0_f64.to_radians());
    assert_eq!(ds.bias_repeatability.unwrap().si, 0.5 * DEG_H);
    assert_eq!(ds.sf_nonlinearity.unwrap().si, 100.0 * 1e-6);
    assert_eq!(ds.output_data_rate.unwrap().si, 1000.0);
    assert_eq!(ds.g_sensitivity.unwrap().si, DEG_H / 9.806_65);
    let w = |plus_minus, q| Written {
        plus_minus,
        qualifier: Some(q),
    };
    assert_eq!(
        ds.notation,
        vec![
            ("range".to_owned(), w(true, Qualifier::Max)),
            (
                "bias_repeatability".to_owned(),
                w(true, Qualifier::OneSigma)
            ),
            ("sf_nonlinearity".to_owned(), w(false, Qualifier::Typical)),
        ]
    );
}

#[test]
fn new_keys_are_checked_like_the_others() {
    for (line, want) in [
        ("  output_data_rate: 0 Hz", "must be positive"),
        (
            "  g_sensitivity: 1 deg/h",
            "expects (angle/time)/acceleration",
        ),
        ("  sf_nonlinearity: -1 %", "must not be negative"),
        ("  bias_repeatability: 1 deg/h 2σ", "a 2σ figure"),
    ] {
        let (ir, d) = run(
            &format!("  range: 300 deg/s\n{line}"),
            "  noise: {arw: 0.1 deg/√h}",
        );
        assert!(ir.is_none(), "{line}");
        assert!(
            d.render_plain().contains(want),
            "{line}: {}",
            d.render_plain()
        );
    }
}

#[test]
fn bias_repeatability_is_compared_with_the_turn_on_bias() {
    let (_, d) = run(
        "  range: 300 deg/s\n  bias_repeatability: 0.5 deg/h",
        "  turn_on: {bias: 1 deg/h}",
    );
    assert!(
        d.render_plain().contains("the model's turn-on bias"),
        "{}",
        d.render_plain()
    );
}
