//! The macro, the build.rs API and the committed `sagnac gen` crate are three routes to the same
//! code: for the same seed and inputs their simulators and compensators agree bit for bit.

// A test binary uses only part of each generated module's public API.
#![allow(dead_code)]

sagnac::gyro!("../spec/vg910q.yaml", name = vg910q_macro);

mod from_build {
    include!(concat!(env!("OUT_DIR"), "/sagnac/vg910q_build.rs"));
}

use from_build::vg910q_build;
use vg910q::vg910q as vg910q_gen;

// The digital gyros of issue 11: a rate register (ADIS16405) and a Δθ register (DSP-1750).
sagnac::gyro!("../spec/adis16405.yaml", name = adis16405_macro);
sagnac::gyro!("../spec/kvh_dsp1750.yaml", name = dsp_1750_macro);
mod from_build_digital {
    include!(concat!(env!("OUT_DIR"), "/sagnac/adis16405_build.rs"));
    include!(concat!(env!("OUT_DIR"), "/sagnac/dsp_1750_build.rs"));
}

/// Macro, build.rs, generated/ crate and the runtime's generic model on the same inputs: a
/// rate sweep beyond the range (saturation) at dt `$dt`, compared bit for bit.
macro_rules! four_ways {
    ($spec:expr, $a:path, $b:path, $c:path, $dt:expr) => {{
        use $a as a_mod;
        use $b as b_mod;
        use $c as c_mod;
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join($spec);
        let model = sagnac_compiler::compile_file(&path)
            .unwrap_or_else(|d| panic!("{}", d.render_plain()))
            .ir
            .model();
        let dt: f64 = $dt;
        let mut g = sagnac_runtime::simulator::Simulator::new(&model, 7, dt).unwrap();
        let mut gc = sagnac_runtime::compensator::Compensator::from_model(&model, dt).unwrap();
        let (mut a, mut b, mut c) = (
            a_mod::Simulator::new(7, dt),
            b_mod::Simulator::new(7, dt),
            c_mod::Simulator::new(7, dt),
        );
        let (mut ca, mut cb, mut cc) = (
            a_mod::Compensator::new(dt),
            b_mod::Compensator::new(dt),
            c_mod::Compensator::new(dt),
        );
        let mut saturated = 0u32;
        for k in 0..100_000u32 {
            let t = f64::from(k) * dt;
            let rate = 1.2 * model.range_rad_s * (0.37 * t).sin();
            let o = g.step(rate, 298.15);
            let (xa, xb, xc) = (
                a.step(rate, 298.15),
                b.step(rate, 298.15),
                c.step(rate, 298.15),
            );
            for (name, u, sat) in [
                ("macro", xa.u_v, xa.saturated),
                ("build.rs", xb.u_v, xb.saturated),
                ("generated/", xc.u_v, xc.saturated),
            ] {
                assert_eq!(o.u_v.to_bits(), u.to_bits(), "counts, {name}, sample {k}");
                assert_eq!(o.saturated, sat, "saturation, {name}, sample {k}");
            }
            saturated += u32::from(o.saturated);
            let e = gc.compensate(o.u_v, 298.15);
            let (ea, eb, ec) = (
                ca.compensate(o.u_v, 298.15),
                cb.compensate(o.u_v, 298.15),
                cc.compensate(o.u_v, 298.15),
            );
            for (name, w, flags) in [
                ("macro", ea.rate_rad_s, ea.flags.0),
                ("build.rs", eb.rate_rad_s, eb.flags.0),
                ("generated/", ec.rate_rad_s, ec.flags.0),
            ] {
                assert_eq!(
                    e.rate_rad_s.to_bits(),
                    w.to_bits(),
                    "ω′, {name}, sample {k}"
                );
                assert_eq!(e.flags.0, flags, "flags, {name}, sample {k}");
            }
        }
        assert!(saturated > 0, "the sweep never reached the range");
    }};
}

#[test]
fn digital_rate_gyro_agrees_four_ways() {
    four_ways!(
        "../spec/adis16405.yaml",
        adis16405_macro,
        from_build_digital::adis16405_build,
        adis16405::adis16405,
        1.0 / 409.6
    );
}

#[test]
fn digital_delta_theta_gyro_agrees_four_ways() {
    four_ways!(
        "../spec/kvh_dsp1750.yaml",
        dsp_1750_macro,
        from_build_digital::dsp_1750_build,
        dsp_1750::dsp_1750,
        1e-3
    );
}

#[test]
fn macro_build_rs_and_generated_crate_agree_bit_for_bit() {
    let dt = 1e-3;
    let mut a = vg910q_macro::Simulator::new(7, dt);
    let mut b = vg910q_build::Simulator::new(7, dt);
    let mut c = vg910q_gen::Simulator::new(7, dt);
    let mut ca = vg910q_macro::Compensator::new(dt);
    let mut cb = vg910q_build::Compensator::new(dt);
    let mut cc = vg910q_gen::Compensator::new(dt);
    // A rate sweep through saturation and an ambient ramp, so every term and flag is exercised.
    for k in 0..200_000u32 {
        let t = f64::from(k) * dt;
        let rate = 3.0 * (0.37 * t).sin();
        let ambient = 263.15 + 0.5 * t;
        let (oa, ob, oc) = (
            a.step(rate, ambient),
            b.step(rate, ambient),
            c.step(rate, ambient),
        );
        assert_eq!(
            oa.u_v.to_bits(),
            ob.u_v.to_bits(),
            "u_v, macro vs build.rs, sample {k}"
        );
        assert_eq!(
            oa.u_v.to_bits(),
            oc.u_v.to_bits(),
            "u_v, macro vs generated/, sample {k}"
        );
        assert_eq!(
            oa.temp_gyro_k.to_bits(),
            oc.temp_gyro_k.to_bits(),
            "T, sample {k}"
        );
        assert_eq!(oa.saturated, ob.saturated);
        assert_eq!(oa.saturated, oc.saturated);
        let (ea, eb, ec) = (
            ca.compensate(oa.u_v, oa.temp_gyro_k),
            cb.compensate(ob.u_v, ob.temp_gyro_k),
            cc.compensate(oc.u_v, oc.temp_gyro_k),
        );
        assert_eq!(
            ea.rate_rad_s.to_bits(),
            eb.rate_rad_s.to_bits(),
            "ω′ build.rs, sample {k}"
        );
        assert_eq!(
            ea.rate_rad_s.to_bits(),
            ec.rate_rad_s.to_bits(),
            "ω′ generated/, sample {k}"
        );
        assert_eq!(ea.flags, eb.flags);
        assert_eq!(ea.flags, ec.flags);
    }
}
