//! `model.output.digital`: the example specs check clean; the aliasing rule reads the
//! internal rate; conflicting or incomplete digital outputs are refused with a hint.

use std::path::Path;

use crate::diag::Diagnostics;
use crate::ir::{DigitalQuantity, Ir};

fn run(src: &str) -> (Option<Ir>, Diagnostics) {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../spec"));
    super::check("t.yaml", src, dir)
}

fn spec(output: &str, rate: &str) -> String {
    format!(
        "sagnac: 1\ngyro: D\ndatasheet:\n  range: 490 deg/s\n  bandwidth: 1 kHz\nmodel:\n  noise: {{arw: 0.012 deg/sqrt(h)}}\n  output:\n{output}scenes:\n  s: {{sample_rate: {rate}, duration: 1 s}}\n"
    )
}

#[test]
fn example_specs_check_clean() {
    for (f, q) in [
        ("adis16405.yaml", DigitalQuantity::Rate),
        ("kvh_dsp1750.yaml", DigitalQuantity::DeltaTheta),
    ] {
        let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../spec"));
        let (ir, d) = run(&std::fs::read_to_string(dir.join(f)).unwrap());
        assert!(d.is_empty(), "{f}: {}", d.render_plain());
        let ir = ir.unwrap();
        let dg = ir.model.output.digital.as_ref().unwrap();
        assert_eq!(dg.quantity, q);
        assert!((ir.datasheet.scale_factor.si * dg.lsb.si - 1.0).abs() < 1e-12);
    }
}

/// A 1 kHz output of a 1 kHz-bandwidth gyro: an aliasing warning for the analog chain, none
/// when the gyro samples at 5 kHz internally and decimates through its filter.
#[test]
fn aliasing_rule_reads_the_internal_rate() {
    let analog = spec(
        "    filter: datasheet\n    digital: {lsb: 0.05 deg/s}\n",
        "1 kHz",
    );
    let (_, d) = run(&analog);
    assert!(
        d.render_plain().contains("below twice"),
        "{}",
        d.render_plain()
    );
    let digital = spec(
        "    filter: datasheet\n    digital:\n      quantity: delta_theta\n      lsb: 0.02 arcsec\n      internal_rate: 5 kHz\n      decimation: {moving_average: 5}\n",
        "1 kHz",
    );
    let (ir, d) = run(&digital);
    assert!(ir.is_some() && d.is_empty(), "{}", d.render_plain());
    // Decimating without a filter aliases: a warning that names the fix.
    let point = spec(
        "    digital: {lsb: 0.05 deg/s, internal_rate: 5 kHz}\n",
        "1 kHz",
    );
    let (_, d) = run(&point);
    assert!(
        d.render_plain().contains("decimation"),
        "{}",
        d.render_plain()
    );
}

#[test]
fn bad_digital_outputs_are_refused_with_a_hint() {
    let cases = [
        (
            "    adc_resolution: 0.1 mV\n    digital: {lsb: 0.05 deg/s}\n",
            "1 kHz",
            "has no ADC",
        ),
        (
            "    digital: {lsb: 0.05 deg/s, decimation: {moving_average: 4}}\n",
            "1 kHz",
            "needs `internal_rate`",
        ),
        (
            "    digital: {lsb: 0.05 deg/s, internal_rate: 5 kHz, decimation: {moving_average: 5}}\n",
            "3 kHz",
            "whole number",
        ),
        (
            "    digital: {lsb: 0.05 deg/s, internal_rate: 5 kHz, decimation: {fir: [0.5, 0.6]}}\n",
            "1 kHz",
            "unit DC gain",
        ),
        ("    digital: {lsb: 0.02 arcsec}\n", "1 kHz", "rate LSB"),
        (
            "    digital: {quantity: angle, lsb: 1 deg/s}\n",
            "1 kHz",
            "`rate` or `delta_theta`",
        ),
        (
            "    digital: {lsb: 0.05 deg/s, register_bits: 99}\n",
            "1 kHz",
            "2 ..= 53",
        ),
        (
            "    digital: {lsb: 0.05 deg/s, internal_rate: 5 kHz, decimation: {moving_average: 5, fir: [1]}}\n",
            "1 kHz",
            "exactly one filter",
        ),
    ];
    for (out, rate, want) in cases {
        let (ir, d) = run(&spec(out, rate));
        let text = d.render_plain();
        assert!(ir.is_none() && text.contains(want), "{out}: {text}");
    }
    // A datasheet scale factor that is not 1/lsb.
    let src = spec("    digital: {lsb: 0.05 deg/s}\n", "1 kHz")
        .replace("  bandwidth: 1 kHz\n", "  scale_factor: 10 s/deg\n");
    let (ir, d) = run(&src);
    assert!(
        ir.is_none() && d.render_plain().contains("not 1/LSB"),
        "{}",
        d.render_plain()
    );
}
