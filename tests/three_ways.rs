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
