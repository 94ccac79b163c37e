//! `sagnac plan` end to end: the printed plan of the example scenes pinned by insta snapshots,
//! the scene budget field, and the error paths.

use std::path::PathBuf;

use sagnac_tests::{root, sagnac};

fn plan_out(spec: &str, scene: &str) -> String {
    let out = sagnac()
        .args(["plan", spec, "--scene", scene])
        .output()
        .expect("run sagnac");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8")
}

#[test]
fn example_plans() {
    for (spec, scene) in [
        ("spec/minimal.yaml", "rest"),
        ("spec/vg910q.yaml", "static_day"),
        ("spec/vg910q.yaml", "thermal_chamber"),
        ("spec/vg910q.yaml", "ins_flight"),
        ("spec/full.yaml", "at_rest"),
        ("spec/full.yaml", "manoeuvre"),
    ] {
        let name = format!(
            "{}__{scene}",
            spec.trim_start_matches("spec/").trim_end_matches(".yaml")
        );
        insta::assert_snapshot!(name, plan_out(spec, scene));
    }
}

fn scratch(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sagnac-plan-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

const BUDGETED: &str = "sagnac: 1
gyro: budgeted
datasheet: {range: 150 deg/s, scale_factor: 7 mV/(deg/s)}
model:
  noise:
    arw: 0.04 deg/sqrt(h)
    bias_instability: 0.5 deg/h
    gauss_markov:
      - {sigma: 2 deg/h, correlation_time: 0.1 ms}
scenes:
  loose:
    sample_rate: 100 Hz
    duration: 10 min
    budget: {adev: 5 %, bias: 0.1 deg/h}
  exact:
    sample_rate: 100 Hz
    duration: 10 min
    budget: {adev: 0 %, bias: 0 deg/h}
";

#[test]
fn the_scene_budget_is_used() {
    let p = scratch("budgeted.yaml", BUDGETED);
    let p = p.to_str().unwrap();
    let loose = plan_out(p, "loose");
    assert!(loose.contains("budget: ADEV within 5.00 %"), "{loose}");
    assert!(
        loose.contains("bias over the scene 0.100 deg/h at 3σ\n"),
        "{loose}"
    );
    let exact = plan_out(p, "exact");
    // A zero budget still allows the exact fold (a GM with Tc = dt/100 is white) and
    // nothing else.
    assert!(exact.contains("Gauss-Markov [0] (Tc 100 µs)"), "{exact}");
    assert!(exact.contains("0 dropped"), "{exact}");
    let loose_kept = loose.lines().filter(|l| l.contains(" kept ")).count();
    let exact_kept = exact.lines().filter(|l| l.contains(" kept ")).count();
    assert!(loose_kept < exact_kept, "{loose}\n{exact}");
    insta::assert_snapshot!("budgeted__loose", loose);
}

#[test]
fn errors_exit_1() {
    let out = sagnac()
        .args(["plan", "spec/vg910q.yaml", "--scene", "nope"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("no scene `nope`") && err.contains("static_day"),
        "{err}"
    );
    let bad = scratch(
        "bad_budget.yaml",
        &BUDGETED.replace("{adev: 5 %, bias: 0.1 deg/h}", "{adev: 5 deg/h, bais: 1}"),
    );
    let out = sagnac()
        .args(["plan", bad.to_str().unwrap(), "--scene", "loose"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("adev") && err.contains("bais"), "{err}");
    let out = sagnac()
        .args(["plan", "spec/missing.yaml", "--scene", "x"])
        .current_dir(root())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(3));
}

/// The code generator consumes a pruned model as it is: one GM term per kept slot, each with
/// its slot index (its stream id), none for the zeroed ones, and the folded ARW.
#[test]
fn pruned_models_generate_with_their_stream_slots() {
    use sagnac_compiler::codegen::{Docs, Options, format_file, generate_model};
    for (spec, scene) in [("vg910q.yaml", "ins_flight"), ("full.yaml", "manoeuvre")] {
        let c = sagnac_compiler::compile_file(&root().join("spec").join(spec))
            .unwrap_or_else(|d| panic!("{}", d.render_plain()));
        let p = sagnac_compiler::plan::plan_scene(&c.ir, scene)
            .unwrap()
            .unwrap();
        let rt_scene = c.ir.scene(scene).unwrap();
        let g = generate_model(
            &p.pruned,
            Some(&rt_scene),
            &Docs::default(),
            &Options::new(spec),
        )
        .unwrap_or_else(|d| panic!("{}", d.render_plain()));
        let src = format_file(&g, &Options::new(spec));
        for (i, gm) in p.pruned.noise.gauss_markov.iter().enumerate() {
            let doc = format!("Gauss–Markov term {i}:");
            assert_eq!(
                src.contains(&doc),
                gm.sigma_rad_s > 0.0,
                "{spec}/{scene}: slot {i} (σ {:e})",
                gm.sigma_rad_s
            );
        }
        assert!(
            p.pruned
                .noise
                .gauss_markov
                .iter()
                .any(|g| g.sigma_rad_s == 0.0)
        );
    }
}
