//! Issue 5: the generated code honours the scene plan. `gyro!(..., scene = ..., plan = true)`
//! generates the planner's pruned model; it must match the generic model run on the same pruned
//! model bit for bit, over ≥ 1e6 samples per scene, and the plan must actually prune something.

#![allow(dead_code)]

use sagnac_compiler::plan::plan_scene;
use sagnac_runtime::scene::{Sample, SceneSim};
use sagnac_tests::root;

sagnac::gyro!(
    "../spec/vg910q.yaml",
    scene = "static_day",
    plan = true,
    name = vg_static
);
sagnac::gyro!(
    "../spec/vg910q.yaml",
    scene = "ins_flight",
    plan = true,
    name = vg_flight
);
sagnac::gyro!(
    "../spec/full.yaml",
    scene = "at_rest",
    plan = true,
    name = full_rest
);

const SAMPLES: usize = 1_000_000;

fn generic(spec: &str, scene: &str) -> Vec<Sample> {
    let checked = sagnac_compiler::compile_file(&root().join(spec)).unwrap();
    let plan = plan_scene(&checked.ir, scene).unwrap().unwrap();
    assert_ne!(
        plan.pruned, plan.full,
        "{spec} {scene}: the plan pruned nothing"
    );
    let scene = checked.ir.scene(scene).unwrap();
    let mut sim = SceneSim::new(
        &plan.pruned,
        &scene,
        None,
        Some(SAMPLES as f64 / scene.sample_rate_hz),
    )
    .unwrap();
    let mut out = vec![Sample::default(); SAMPLES];
    let mut filled = 0;
    while filled < SAMPLES {
        let n = sim.fill(&mut out[filled..]);
        assert!(n > 0, "generic scene ended early");
        filled += n;
    }
    out
}

macro_rules! check {
    ($module:ident, $spec:expr, $scene:expr) => {{
        let want = generic($spec, $scene);
        let mut sim = $module::Simulator::default();
        for (k, w) in want.iter().enumerate() {
            let s = sim.next_sample();
            assert_eq!(s.t_s.to_bits(), w.t_s.to_bits(), "t, sample {k}");
            assert_eq!(
                s.temp_gyro_k.to_bits(),
                w.temp_gyro_k.to_bits(),
                "T, sample {k}"
            );
            assert_eq!(s.u_v.to_bits(), w.u_v.to_bits(), "u, sample {k}");
            assert_eq!(s.saturated, w.saturated, "saturated, sample {k}");
        }
    }};
}

#[test]
fn pruned_static_day_is_bit_identical() {
    check!(vg_static, "spec/vg910q.yaml", "static_day");
}

#[test]
fn pruned_ins_flight_is_bit_identical() {
    check!(vg_flight, "spec/vg910q.yaml", "ins_flight");
}

#[test]
fn pruned_full_at_rest_is_bit_identical() {
    check!(full_rest, "spec/full.yaml", "at_rest");
}
