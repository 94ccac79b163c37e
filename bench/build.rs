//! Generates the simulators and compensators the report measures, from the example specs:
//! per scene the spec's model ("gen") and the planner's pruned model ("pruned"), the 1 kHz
//! static scaling scenes, and the f64/f32 compensators of spec/vg910q.yaml.
//! Everything lands in `$OUT_DIR`; `registry.rs` lists it for `src/scenes.rs`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use sagnac_compiler::codegen::{self, Docs, Float, Options};
use sagnac_compiler::plan::{BudgetSpec, plan};
use sagnac_runtime::model::{AmbientProfile, GyroModel, RateProfile, Scene};

/// The example specs (workspace-relative) and the short names used in module names.
const SPECS: [(&str, &str); 3] = [
    ("vg910q", "spec/vg910q.yaml"),
    ("minimal", "spec/minimal.yaml"),
    ("full", "spec/full.yaml"),
];

/// Durations of the 1 kHz static scaling scenes of spec/vg910q.yaml.
pub const SCALE_HOURS: [(&str, f64); 3] = [("1h", 1.0), ("24h", 24.0), ("7d", 168.0)];

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap())
        .parent()
        .unwrap()
        .to_path_buf();
    let out = PathBuf::from(std::env::var("OUT_DIR").unwrap());
    let mut reg = String::new();
    let mut table = String::from("pub const SCENES: &[SceneBench] = &[\n");
    for (short, rel) in SPECS {
        let path = root.join(rel);
        println!("cargo::rerun-if-changed={}", path.display());
        let checked = sagnac_compiler::compile_file(&path)
            .unwrap_or_else(|d| panic!("{rel}: {}", d.render_plain()));
        let ir = &checked.ir;
        let model = ir.model();
        let names: Vec<String> = ir.scene_names().map(str::to_owned).collect();
        for name in names {
            let scene = ir.scene(&name).unwrap();
            let base = format!("{short}_{name}");
            emit_pair(&out, &mut reg, rel, &model, &scene, &base);
            writeln!(
                table,
                "    SceneBench {{ spec: {rel:?}, scene: {name:?}, generated: {base}_gen_run, pruned: {base}_pruned_run }},"
            )
            .unwrap();
        }
    }
    table.push_str("];\n");

    // Scaling: the VG910Q at rest, 1 kHz, constant 20 °C, for each duration.
    let vg = sagnac_compiler::compile_file(&root.join("spec/vg910q.yaml")).unwrap();
    let model = vg.ir.model();
    table.push_str("pub const SCALE: &[ScaleBench] = &[\n");
    for (label, hours) in SCALE_HOURS {
        let scene = Scene {
            name: format!("scale_{label}"),
            sample_rate_hz: 1000.0,
            duration_s: hours * 3600.0,
            rate: RateProfile::Static,
            ambient: AmbientProfile {
                t_s: vec![0.0],
                temp_k: vec![293.15],
            },
            seed: 1,
        };
        let base = format!("scale_{label}");
        emit_pair(&out, &mut reg, "spec/vg910q.yaml", &model, &scene, &base);
        writeln!(
            table,
            "    ScaleBench {{ label: {label:?}, hours: {hours:?}, generated: {base}_gen_stream, pruned: {base}_pruned_stream }},"
        )
        .unwrap();
    }
    table.push_str("];\n");

    // Compensators of the VG910Q: f64 and f32 (firmware build, compensator only).
    for (module, float) in [("comp_f64", Float::F64), ("comp_f32", Float::F32)] {
        let mut o = Options::new("spec/vg910q.yaml");
        o.module_name = Some(module.into());
        o.float = float;
        o.simulator = false;
        let g = codegen::generate(&vg, &o).unwrap_or_else(|d| panic!("{}", d.render_plain()));
        write_module(&out, &mut reg, module, &codegen::format_file(&g, &o));
    }

    reg.push_str(&table);
    std::fs::write(out.join("registry.rs"), reg).unwrap();
}

/// Generated simulators of `model` and of its plan's pruned model for `scene`, and a
/// `<base>_{gen,pruned}_run` wrapper each that writes `u` of the next samples into a slice.
fn emit_pair(
    out: &Path,
    reg: &mut String,
    label: &str,
    model: &GyroModel,
    scene: &Scene,
    base: &str,
) {
    let p = plan(model, scene, BudgetSpec::default())
        .unwrap_or_else(|e| panic!("{label} scene {}: {e}", scene.name));
    for (kind, m) in [("gen", model), ("pruned", &p.pruned)] {
        let module = format!("{base}_{kind}");
        let mut o = Options::new(label);
        o.module_name = Some(module.clone());
        let g = codegen::generate_model(m, Some(scene), &Docs::default(), &o)
            .unwrap_or_else(|d| panic!("{}", d.render_plain()));
        write_module(out, reg, &module, &codegen::format_file(&g, &o));
        writeln!(
            reg,
            "#[inline(never)]\nfn {module}_run(seed: u64, out: &mut [f64]) {{\n    \
             let mut s = {module}::Simulator::new(seed);\n    \
             for o in out.iter_mut() {{ *o = s.next_sample().u_v; }}\n}}\n\
             #[inline(never)]\nfn {module}_stream(seed: u64, n: u64, sink: &mut dyn FnMut(&[f64])) {{\n    \
             let mut s = {module}::Simulator::new(seed);\n    \
             let mut buf = vec![0.0; 1 << 16];\n    \
             let mut left = n;\n    \
             while left > 0 {{\n        \
             let k = (left as usize).min(buf.len());\n        \
             for o in &mut buf[..k] {{ *o = s.next_sample().u_v; }}\n        \
             sink(&buf[..k]);\n        \
             left -= k as u64;\n    }}\n}}"
        )
        .unwrap();
    }
}

fn write_module(out: &Path, reg: &mut String, module: &str, text: &str) {
    let file = out.join(format!("{module}.rs"));
    if std::fs::read_to_string(&file).ok().as_deref() != Some(text) {
        std::fs::write(&file, text).unwrap();
    }
    writeln!(
        reg,
        "include!(concat!(env!(\"OUT_DIR\"), \"/{module}.rs\"));"
    )
    .unwrap();
}
