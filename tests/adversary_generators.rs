//! Issue 15, the generators: what a spec or a flag can put into the code and manifests that
//! `sagnac gen`, the `gyro!` macro and the build.rs API write (items 1, 3b, 22, 23, 26).

use std::path::{Path, PathBuf};
use std::process::Command;
use std::str::FromStr;

use proc_macro2::{TokenStream, TokenTree};
use sagnac_tests::{root, sagnac};

// Item 23: the same spec, planned for a constant-temperature scene and not planned.
sagnac::gyro!(
    "../spec/vg910q.yaml",
    scene = "static_day",
    plan = true,
    name = vg_planned
);
sagnac::gyro!("../spec/vg910q.yaml", name = vg_unplanned);

/// A fresh folder for one test (removed first; left behind for inspection on failure).
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sagnac-adv-gen-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// A spec whose gyro name, description and scene name each try to end the string, comment or
/// block they are pasted into and add a manifest key or an item.
const HOSTILE_SCENE: &str = "r\"\n}\npub fn evil_scene() {}\n//";
const HOSTILE_SPEC: &str = r#"sagnac: 1
gyro: "X\"\nbuild = \"evil.rs\"\n[lib]\npath = \"evil.rs\"\n#\n//! x\npub fn evil_gyro() {}\n"
description: "d\n*/ pub fn evil_description() {} /*"
datasheet:
  range: 150 deg/s
  scale_factor: 7 mV/(deg/s)
model:
  noise:
    arw: 0.04 deg/sqrt(h)
scenes:
  "r\"\n}\npub fn evil_scene() {}\n//":
    sample_rate: 100 Hz
    duration: 1 h
"#;

/// Every identifier of a Rust source (comments and doc comments are not identifiers).
fn idents(src: &str) -> Vec<String> {
    fn walk(ts: TokenStream, out: &mut Vec<String>) {
        for tt in ts {
            match tt {
                TokenTree::Ident(i) => out.push(i.to_string()),
                TokenTree::Group(g) => walk(g.stream(), out),
                _ => {}
            }
        }
    }
    let ts = TokenStream::from_str(src).unwrap_or_else(|e| panic!("does not lex: {e}\n{src}"));
    let mut out = Vec::new();
    walk(ts, &mut out);
    out
}

fn manifest(dir: &Path) -> toml::Table {
    let text = std::fs::read_to_string(dir.join("Cargo.toml")).unwrap();
    toml::from_str(&text).unwrap_or_else(|e| panic!("Cargo.toml does not parse: {e}\n{text}"))
}

fn gen_into(dir: &Path, spec: &Path, extra: &[&str]) -> std::process::Output {
    sagnac()
        .arg("gen")
        .arg(spec)
        .arg("--out")
        .arg(dir)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn gen_spec_names_cannot_inject_toml_or_code() {
    let dir = scratch("inject");
    let spec = dir.join("hostile.yaml");
    std::fs::write(&spec, HOSTILE_SPEC).unwrap();
    let out_dir = dir.join("out");
    let out = gen_into(&out_dir, &spec, &["--scene", HOSTILE_SCENE]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );

    // Cargo.toml: exactly the keys sagnac writes; the name is in the description, verbatim.
    let m = manifest(&out_dir);
    let mut top: Vec<&str> = m.keys().map(String::as_str).collect();
    top.sort();
    assert_eq!(top, ["dependencies", "package"]);
    let package = m["package"].as_table().unwrap();
    let mut keys: Vec<&str> = package.keys().map(String::as_str).collect();
    keys.sort();
    assert_eq!(
        keys,
        ["description", "edition", "name", "publish", "version"]
    );
    let description = package["description"].as_str().unwrap();
    assert!(
        description.starts_with("X\"\nbuild = \"evil.rs\"\n[lib]"),
        "{description:?}"
    );
    let deps = m["dependencies"].as_table().unwrap();
    assert_eq!(deps.keys().collect::<Vec<_>>(), ["sagnac-runtime"]);

    // The Rust files: the hostile texts are in string literals and doc comments only.
    for file in ["src/lib.rs", "examples/simulate.rs"] {
        let src = std::fs::read_to_string(out_dir.join(file)).unwrap();
        let ids = idents(&src);
        for evil in ["evil_gyro", "evil_description", "evil_scene"] {
            assert!(!ids.iter().any(|i| i == evil), "{file} defines `{evil}`");
        }
        // Every doc comment and `//` comment stays on its line: no line starts code the
        // generator did not write.
        assert!(
            !src.lines()
                .any(|l| l.trim_start().starts_with("pub fn evil")),
            "{file}:\n{src}"
        );
        syn::parse_file(&src).unwrap_or_else(|e| panic!("{file} does not parse: {e}"));
    }
}

/// The same through the library the `gyro!` macro and the build.rs API call: every doc
/// attribute of the generated tokens is one line, the names stay in literals.
#[test]
fn macro_and_build_codegen_keep_spec_text_in_literals() {
    use sagnac_compiler::codegen::{Options, format_file, generate};
    let dir = scratch("inject-lib");
    let spec = dir.join("hostile.yaml");
    std::fs::write(&spec, HOSTILE_SPEC).unwrap();
    let checked =
        sagnac_compiler::compile_file(&spec).unwrap_or_else(|d| panic!("{}", d.render_plain()));
    for plan in [false, true] {
        let mut opts = Options::new("hostile\n pub fn evil_label() {}\n.yaml");
        opts.scene = Some(HOSTILE_SCENE.into());
        opts.plan = plan;
        let g = generate(&checked, &opts).unwrap_or_else(|d| panic!("{}", d.render_plain()));
        // What rustc gets from the macro: no doc attribute holds a line break.
        let tokens = g.tokens.to_string();
        let file: syn::File = syn::parse2(g.tokens.clone()).unwrap();
        let mut docs = Vec::new();
        collect_docs(&file, &mut docs);
        assert!(!docs.is_empty());
        for d in &docs {
            assert!(!d.contains(['\n', '\r']), "doc with a line break: {d:?}");
        }
        // What build.rs writes: formatted, the header label escaped.
        let text = format_file(&g, &opts);
        let ids = idents(&text);
        for evil in ["evil_gyro", "evil_description", "evil_scene", "evil_label"] {
            assert!(
                !ids.iter().any(|i| i == evil),
                "`{evil}` defined:\n{tokens}"
            );
        }
    }
}

fn collect_docs(file: &syn::File, out: &mut Vec<String>) {
    use syn::visit::Visit;
    struct V<'a>(&'a mut Vec<String>);
    impl<'ast> Visit<'ast> for V<'_> {
        fn visit_attribute(&mut self, a: &'ast syn::Attribute) {
            if a.path().is_ident("doc")
                && let syn::Meta::NameValue(nv) = &a.meta
                && let syn::Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Str(s),
                    ..
                }) = &nv.value
            {
                self.0.push(s.value());
            }
        }
    }
    V(out).visit_file(file);
}

#[test]
fn gen_name_must_be_a_package_and_module_name() {
    let dir = scratch("names");
    for bad in [
        "ünï",
        "r#type",
        "type",
        "a\"\nbuild = \"x",
        "9lives",
        "test",
        "",
    ] {
        let out_dir = dir.join("out");
        let out = gen_into(
            &out_dir,
            &root().join("spec/minimal.yaml"),
            &["--name", bad],
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "--name {bad:?}: {err}");
        assert!(err.contains("--name"), "--name {bad:?}: {err}");
        assert!(
            !out_dir.exists(),
            "--name {bad:?} wrote {}",
            out_dir.display()
        );
    }
    // The proc macro's `name = r#type` reaches the same check.
    let checked = sagnac_compiler::compile_file(&root().join("spec/minimal.yaml")).unwrap();
    let mut opts = sagnac_compiler::codegen::Options::new("minimal.yaml");
    opts.module_name = Some("r#type".into());
    assert!(sagnac_compiler::codegen::generate(&checked, &opts).is_err());
}

#[test]
fn gen_runtime_path_is_serialised_not_pasted() {
    let dir = scratch("runtime-path");
    let hostile = "../rt\", features = [] }\n[build-dependencies]\nevil = { path = \"/tmp";
    let out_dir = dir.join("out");
    let out = gen_into(
        &out_dir,
        &root().join("spec/minimal.yaml"),
        &["--runtime-path", hostile],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let m = manifest(&out_dir);
    assert!(m.get("build-dependencies").is_none());
    let rt = m["dependencies"]["sagnac-runtime"].as_table().unwrap();
    assert_eq!(rt["path"].as_str(), Some(hostile));
    assert!(rt.get("version").is_none());

    let out = gen_into(
        &dir.join("out2"),
        &root().join("spec/minimal.yaml"),
        &["--runtime-path", " "],
    );
    assert_eq!(out.status.code(), Some(1));
}

#[test]
fn build_rs_refuses_line_breaks_and_non_paths() {
    let dir = scratch("build-rs");
    let csv = "rate\ncargo::rustc-link-arg=-evil.csv";
    std::fs::write(dir.join(csv), "t_s,rate_dps\n0,0\n1,0\n").unwrap();
    let spec = format!(
        "sagnac: 1\ngyro: G\ndatasheet:\n  range: 150 deg/s\n  scale_factor: 7 mV/(deg/s)\n\
         model:\n  noise:\n    arw: 0.04 deg/sqrt(h)\nscenes:\n  s:\n    sample_rate: 100 Hz\n    \
         duration: 1 s\n    rate:\n      csv: {{file: {csv:?}, time: t_s, value: rate_dps, unit: deg/s}}\n    \
         ambient: 20 degC\n"
    );
    std::fs::write(dir.join("g.yaml"), spec).unwrap();
    let r = sagnac_build::Builder::new()
        .spec(dir.join("g.yaml"))
        .out_dir(dir.join("out"))
        .compile();
    let e = r.expect_err("a profile path with a line break must be refused");
    assert!(e.to_string().contains("line break"), "{e}");

    let r = sagnac_build::Builder::new()
        .spec(root().join("spec/minimal.yaml"))
        .runtime_path("::sagnac::runtime as rt; pub fn evil() {} use ::core")
        .out_dir(dir.join("out"))
        .compile();
    assert!(
        r.expect_err("not a path")
            .to_string()
            .contains("invalid runtime path")
    );
}

#[test]
fn gen_outside_the_workspace_depends_on_the_runtime_by_version() {
    let dir = scratch("by-version");
    let out = gen_into(&dir.join("vg"), &root().join("spec/vg910q.yaml"), &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let m = manifest(&dir.join("vg"));
    let rt = m["dependencies"]["sagnac-runtime"].as_table().unwrap();
    assert!(rt.get("path").is_none(), "{rt:?}");
    assert_eq!(rt["version"].as_str(), Some(env!("CARGO_PKG_VERSION")));

    // Inside the workspace: a relative path to this runtime, which resolves from --out.
    let inside = root()
        .join("target")
        .join(format!("adv-gen-inside-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&inside);
    let out = gen_into(&inside, &root().join("spec/vg910q.yaml"), &[]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let m = manifest(&inside);
    let path = m["dependencies"]["sagnac-runtime"]["path"]
        .as_str()
        .unwrap()
        .to_owned();
    assert!(!Path::new(&path).is_absolute(), "{path}");
    assert_eq!(
        inside.join(&path).canonicalize().unwrap(),
        root().join("runtime").canonicalize().unwrap()
    );
    let _ = std::fs::remove_dir_all(&inside);
}

#[test]
fn generated_crate_reexports_the_module_at_its_root() {
    let dir = scratch("reexport");
    let out = gen_into(&dir.join("vg"), &root().join("spec/vg910q.yaml"), &[]);
    assert!(out.status.success());
    let lib = std::fs::read_to_string(dir.join("vg/src/lib.rs")).unwrap();
    assert!(lib.contains("\npub use self::vg910q::*;\n"), "{lib}");
    let example = std::fs::read_to_string(dir.join("vg/examples/simulate.rs")).unwrap();
    assert!(
        example.contains("use vg910q::{Compensator, GYRO, Simulator};"),
        "{example}"
    );
    // The committed crate is used that way too.
    let _: fn(f64) -> vg910q::Compensator = vg910q::Compensator::new;
}

/// Item 23: a plan for a constant-temperature scene prunes the simulator's thermal terms, not
/// the compensator's: on the same inputs, over a temperature sweep, the planned and unplanned
/// compensators give bit-identical estimates, and those follow the temperature.
#[test]
fn planned_compensator_keeps_the_spec_thermal_model() {
    let dt = vg_planned::DT_S;
    let mut planned = vg_planned::Compensator::new(dt);
    let mut full = vg_unplanned::Compensator::new(dt);
    let mut first = None;
    let mut moved = false;
    for k in 0..20_000 {
        let temp_k = 253.15 + 80.0 * (k as f64 / 20_000.0);
        let u_v = 1e-3 * ((k % 7) as f64 - 3.0);
        let a = planned.compensate(u_v, temp_k).rate_rad_s;
        let b = full.compensate(u_v, temp_k).rate_rad_s;
        assert_eq!(a.to_bits(), b.to_bits(), "sample {k} at {temp_k} K");
        if k % 7 == 3 {
            let f = *first.get_or_insert(a);
            moved |= (a - f).abs() > 1e-9;
        }
    }
    assert!(moved, "the planned compensator ignores the temperature");
}

/// Item 22: every variant `sagnac gen` writes builds as a crate under `-D warnings`, lib and
/// example: the variants of two specs in one temporary cargo workspace, the repository's
/// Cargo.lock copied in, one `cargo check --offline` with its own target dir.
#[test]
fn every_generated_variant_builds_under_deny_warnings() {
    let ws = scratch("variants");
    let runtime = root().join("runtime").canonicalize().unwrap();
    let runtime = runtime.to_str().unwrap();
    let variants: &[(&str, &str, &[&str])] = &[
        ("spec/vg910q.yaml", "vg910q", &[]),
        ("spec/vg910q.yaml", "vg_scene", &["--scene", "static_day"]),
        (
            "spec/vg910q.yaml",
            "vg_plan",
            &["--scene", "static_day", "--plan"],
        ),
        (
            "spec/vg910q.yaml",
            "vg_flight_plan",
            &["--scene", "ins_flight", "--plan"],
        ),
        ("spec/vg910q.yaml", "vg_f32", &["--float", "f32"]),
        (
            "spec/vg910q.yaml",
            "vg_scene_f32",
            &["--scene", "thermal_chamber", "--float", "f32"],
        ),
        ("spec/full.yaml", "fog_full", &[]),
        ("spec/full.yaml", "full_scene", &["--scene", "recorded"]),
        (
            "spec/full.yaml",
            "full_plan",
            &["--scene", "at_rest", "--plan"],
        ),
        (
            "spec/full.yaml",
            "full_manoeuvre_plan",
            &["--scene", "manoeuvre", "--plan"],
        ),
        ("spec/full.yaml", "full_f32", &["--float", "f32"]),
        (
            "spec/full.yaml",
            "full_plan_f32",
            &["--scene", "table_steps", "--plan", "--float", "f32"],
        ),
    ];
    let mut members = Vec::new();
    for (spec, name, extra) in variants {
        let dir = ws.join(name);
        let mut args = extra.to_vec();
        let default_name = matches!(*name, "vg910q" | "fog_full");
        if !default_name {
            args.extend(["--name", name]);
        }
        args.extend(["--runtime-path", runtime]);
        let out = gen_into(&dir, &root().join(spec), &args);
        assert!(
            out.status.success(),
            "gen {spec} {args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(manifest(&dir)["package"]["name"].as_str(), Some(*name));
        members.push(format!("{name:?}"));
    }
    std::fs::write(
        ws.join("Cargo.toml"),
        format!(
            "[workspace]\nresolver = \"3\"\nmembers = [{}]\n",
            members.join(", ")
        ),
    )
    .unwrap();
    std::fs::copy(root().join("Cargo.lock"), ws.join("Cargo.lock")).unwrap();
    let target = root().join("target").join("adversary-generators");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "check",
            "--workspace",
            "--all-targets",
            "--offline",
            "--quiet",
            "--keep-going",
        ])
        .current_dir(&ws)
        .env("CARGO_TARGET_DIR", &target)
        .env("RUSTFLAGS", "-Dwarnings")
        .env_remove("CARGO_ENCODED_RUSTFLAGS")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "the generated crates do not build under -D warnings:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&ws);
}
