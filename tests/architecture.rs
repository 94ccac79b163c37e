//! ARCHITECTURE.md's invariants, checked over the source: the `use` graph between files of each
//! crate (no cycles, no forbidden edges) and the crate graph (who may depend on whom).
//!
//! The parser is deliberately small: it reads `use` statements and inline `crate::`/`super::`
//! paths, which is all that names another file of the same crate. Re-exports (`pub use`) are
//! not edges: they are how a folder's `mod.rs` presents its children, not a dependency of it.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Every `.rs` file below `src`, keyed by its module path (`front::expr::parse`; `` for lib.rs).
fn modules(src: &Path) -> BTreeMap<String, PathBuf> {
    let mut out = BTreeMap::new();
    let mut stack = vec![src.to_path_buf()];
    while let Some(dir) = stack.pop() {
        for e in fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                let rel = p.strip_prefix(src).unwrap().with_extension("");
                let mut parts: Vec<String> = rel
                    .iter()
                    .map(|c| c.to_string_lossy().into_owned())
                    .collect();
                if matches!(
                    parts.last().map(String::as_str),
                    Some("mod" | "lib" | "main")
                ) {
                    parts.pop();
                }
                // Test modules and binaries are outside the invariants.
                if parts.last().is_some_and(|l| l == "tests") || rel == Path::new("main") {
                    continue;
                }
                out.insert(parts.join("::"), p);
            }
        }
    }
    out
}

/// The file's code without comments, string literals, re-exports and `#[cfg(test)]` modules.
fn code_of(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let b = text.as_bytes();
    let mut i = 0;
    while i < b.len() {
        if b[i..].starts_with(b"//") {
            while i < b.len() && b[i] != b'\n' {
                i += 1;
            }
        } else if b[i..].starts_with(b"/*") {
            i += 2;
            while i + 1 < b.len() && !b[i..].starts_with(b"*/") {
                i += 1;
            }
            i += 2;
        } else if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                i += if b[i] == b'\\' { 2 } else { 1 };
            }
            i += 1;
        } else if b[i..].starts_with(b"r#\"") {
            let end = text[i + 3..].find("\"#").map_or(b.len(), |e| i + 3 + e + 2);
            i = end;
        } else if b[i] == b'\'' && i + 2 < b.len() && (b[i + 2] == b'\'' || b[i + 1] == b'\\') {
            // a char literal such as '"' or '\n' (lifetimes have no closing quote)
            let close = text[i + 1..].find('\'').map_or(b.len(), |e| i + 1 + e + 1);
            i = close;
        } else {
            out.push(b[i] as char);
            i += 1;
        }
    }
    // Drop `pub use …;` and `pub(crate) use …;` statements: re-exports are not edges.
    let mut kept = String::with_capacity(out.len());
    let mut rest = out.as_str();
    while let Some(pos) = rest.find("pub") {
        let after = &rest[pos..];
        let is_reexport = ["pub use ", "pub(crate) use ", "pub(super) use "]
            .iter()
            .any(|p| after.starts_with(p));
        if is_reexport {
            kept.push_str(&rest[..pos]);
            rest = after.find(';').map_or("", |e| &after[e + 1..]);
        } else {
            kept.push_str(&rest[..pos + 3]);
            rest = &rest[pos + 3..];
        }
    }
    kept.push_str(rest);
    without_test_modules(&kept)
}

/// `code` without its `#[cfg(test)] mod … { … }` blocks (strings and comments are gone by
/// now, so counting braces is exact).
fn without_test_modules(code: &str) -> String {
    let mut out = String::with_capacity(code.len());
    let mut rest = code;
    while let Some(pos) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..pos]);
        let after = &rest[pos + "#[cfg(test)]".len()..];
        let is_module = after.trim_start().starts_with("mod ");
        match after.find(['{', ';']) {
            Some(open) if is_module && after.as_bytes()[open] == b'{' => {
                let mut depth = 0usize;
                let mut end = after.len();
                for (i, c) in after[open..].char_indices() {
                    match c {
                        '{' => depth += 1,
                        '}' => {
                            depth -= 1;
                            if depth == 0 {
                                end = open + i + 1;
                                break;
                            }
                        }
                        _ => {}
                    }
                }
                rest = &after[end..];
            }
            _ => rest = after,
        }
    }
    out.push_str(rest);
    out
}

/// Expands `a::{b, c::{d, e}}` into `a::b`, `a::c::d`, `a::c::e`.
fn expand(path: &str, out: &mut Vec<String>) {
    let path: String = path.split_whitespace().collect();
    let Some(open) = path.find('{') else {
        out.push(path);
        return;
    };
    let prefix = &path[..open];
    let inner = &path[open + 1..path.rfind('}').unwrap_or(path.len())];
    let mut depth = 0;
    let mut start = 0;
    for (i, c) in inner.char_indices() {
        match c {
            '{' => depth += 1,
            '}' => depth -= 1,
            ',' if depth == 0 => {
                expand(&format!("{prefix}{}", &inner[start..i]), out);
                start = i + 1;
            }
            _ => {}
        }
    }
    if start < inner.len() {
        expand(&format!("{prefix}{}", &inner[start..]), out);
    }
}

/// The paths a file's code names: every `use` statement expanded, and inline `crate::…` /
/// `super::…` paths.
fn paths_named(code: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut rest = code;
    while let Some(pos) = rest.find("use ") {
        let boundary = pos == 0 || !rest.as_bytes()[pos - 1].is_ascii_alphanumeric();
        let after = &rest[pos + 4..];
        if boundary && let Some(end) = after.find(';') {
            expand(&after[..end], &mut out);
            rest = &after[end..];
        } else {
            rest = after;
        }
    }
    for anchor in ["crate::", "super::"] {
        let mut rest = code;
        while let Some(pos) = rest.find(anchor) {
            let boundary = pos == 0 || !rest.as_bytes()[pos - 1].is_ascii_alphanumeric();
            let tail = &rest[pos..];
            let end = tail
                .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == ':'))
                .unwrap_or(tail.len());
            if boundary {
                out.push(tail[..end].to_string());
            }
            rest = &rest[pos + anchor.len()..];
        }
    }
    out
}

/// The module a path names, resolved against `here` (the naming file's module) and the crate's
/// modules: the longest prefix that is a file. Paths into other crates name nothing.
fn resolve(path: &str, here: &str, mods: &BTreeMap<String, PathBuf>) -> Option<String> {
    let mut segs: Vec<&str> = path.split("::").filter(|s| !s.is_empty()).collect();
    let mut base: Vec<&str> = here.split("::").filter(|s| !s.is_empty()).collect();
    match segs.first().copied()? {
        "crate" => {
            segs.remove(0);
            base.clear();
        }
        "self" => {
            segs.remove(0);
        }
        "super" => {
            while segs.first() == Some(&"super") {
                segs.remove(0);
                base.pop();
            }
        }
        // A relative path into a child module (edition 2018 `use child::Item`).
        first => {
            let child = if here.is_empty() {
                first.to_string()
            } else {
                format!("{here}::{first}")
            };
            if !mods.contains_key(&child) {
                return None;
            }
        }
    }
    base.extend(segs);
    (0..=base.len())
        .rev()
        .map(|n| base[..n].join("::"))
        .find(|k| mods.contains_key(k))
}

/// The file-level `use` graph of one crate: module → the modules it names.
fn graph(src: &Path) -> BTreeMap<String, BTreeSet<String>> {
    let mods = modules(src);
    let mut g = BTreeMap::new();
    for (m, file) in &mods {
        let code = code_of(&fs::read_to_string(file).unwrap());
        let mut to = BTreeSet::new();
        for p in paths_named(&code) {
            if let Some(t) = resolve(&p, m, &mods)
                && &t != m
            {
                to.insert(t);
            }
        }
        g.insert(m.clone(), to);
    }
    g
}

/// Module cycles (each as the list of its modules), by Tarjan's strongly connected components.
fn cycles(g: &BTreeMap<String, BTreeSet<String>>) -> Vec<Vec<String>> {
    struct T<'a> {
        g: &'a BTreeMap<String, BTreeSet<String>>,
        index: BTreeMap<&'a str, usize>,
        low: BTreeMap<&'a str, usize>,
        stack: Vec<&'a str>,
        on: BTreeSet<&'a str>,
        out: Vec<Vec<String>>,
    }
    fn visit<'a>(t: &mut T<'a>, v: &'a str) {
        let i = t.index.len();
        t.index.insert(v, i);
        t.low.insert(v, i);
        t.stack.push(v);
        t.on.insert(v);
        for w in t.g.get(v).into_iter().flatten() {
            let w = w.as_str();
            if !t.g.contains_key(w) {
                continue;
            }
            if !t.index.contains_key(w) {
                visit(t, w);
                let lw = t.low[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(lw);
            } else if t.on.contains(w) {
                let iw = t.index[w];
                let lv = t.low.get_mut(v).unwrap();
                *lv = (*lv).min(iw);
            }
        }
        if t.low[v] == t.index[v] {
            let mut comp = Vec::new();
            while let Some(w) = t.stack.pop() {
                t.on.remove(w);
                comp.push(w.to_string());
                if w == v {
                    break;
                }
            }
            if comp.len() > 1 {
                comp.sort();
                t.out.push(comp);
            }
        }
    }
    let mut t = T {
        g,
        index: BTreeMap::new(),
        low: BTreeMap::new(),
        stack: Vec::new(),
        on: BTreeSet::new(),
        out: Vec::new(),
    };
    for v in g.keys() {
        if !t.index.contains_key(v.as_str()) {
            visit(&mut t, v);
        }
    }
    t.out
}

/// `prefix` matches a module and everything below it (`front` matches `front::expr::parse`).
fn under(module: &str, prefix: &str) -> bool {
    module == prefix || module.starts_with(&format!("{prefix}::"))
}

/// Every edge from a module under `from` to a module under one of `never`, as `a -> b` lines.
fn edges_into(krate: &str, from: &str, never: &[&str]) -> Vec<String> {
    let g = graph(&root().join(krate).join("src"));
    let mut bad = Vec::new();
    for (m, to) in &g {
        if !under(m, from) {
            continue;
        }
        for t in to {
            if never.iter().any(|n| under(t, n)) {
                bad.push(format!("{krate}/src: {m} -> {t}"));
            }
        }
    }
    bad
}

fn assert_none(what: &str, bad: Vec<String>) {
    assert!(bad.is_empty(), "{what}:\n{}", bad.join("\n"));
}

#[test]
fn no_import_cycle_between_files() {
    for krate in ["compiler", "runtime", "cli"] {
        let c = cycles(&graph(&root().join(krate).join("src")));
        assert!(c.is_empty(), "{krate}/src has import cycles: {c:?}");
    }
}

#[test]
fn the_checker_sees_a_cycle() {
    let mut g = BTreeMap::new();
    g.insert("a".to_string(), BTreeSet::from(["b".to_string()]));
    g.insert("b".to_string(), BTreeSet::from(["a".to_string()]));
    g.insert("c".to_string(), BTreeSet::from(["a".to_string()]));
    assert_eq!(cycles(&g), vec![vec!["a".to_string(), "b".to_string()]]);
    let mut names = Vec::new();
    expand("crate::a::{b, c::{d, e}}", &mut names);
    assert_eq!(names, ["crate::a::b", "crate::a::c::d", "crate::a::c::e"]);
}

#[test]
fn front_never_imports_a_later_stage() {
    let later = ["check", "ir", "plan", "codegen", "writeback", "standalone"];
    assert_none(
        "front imports a later stage",
        edges_into("compiler", "front", &later),
    );
}

#[test]
fn check_never_imports_plan_codegen_or_writeback() {
    let later = ["plan", "codegen", "writeback", "standalone"];
    assert_none(
        "check imports a later stage",
        edges_into("compiler", "check", &later),
    );
}

#[test]
fn ir_and_plan_never_import_codegen_or_writeback() {
    let later = ["codegen", "writeback", "standalone"];
    assert_none(
        "ir imports a later stage",
        edges_into("compiler", "ir", &later),
    );
    let plan = ["check", "codegen", "writeback", "standalone"];
    assert_none(
        "plan imports check or a later stage",
        edges_into("compiler", "plan", &plan),
    );
}

#[test]
fn codegen_never_imports_check_front_or_writeback() {
    let never = ["check", "front", "writeback"];
    assert_none(
        "codegen reads more than the IR",
        edges_into("compiler", "codegen", &never),
    );
}

#[test]
fn writeback_never_imports_check_plan_or_codegen() {
    let never = ["check", "plan", "codegen"];
    assert_none(
        "writeback imports a checking or generating stage",
        edges_into("compiler", "writeback", &never),
    );
}

#[test]
fn kernel_imports_only_kernel() {
    let std_parts = ["model", "sim", "math", "analysis", "calibrate"];
    assert_none(
        "the no_std kernel imports a std part",
        edges_into("runtime", "kernel", &std_parts),
    );
}

#[test]
fn model_and_math_import_no_simulator_or_analysis() {
    let later = ["sim", "analysis", "calibrate"];
    assert_none(
        "model imports sim or analysis",
        edges_into("runtime", "model", &later),
    );
    let math = ["kernel", "model", "sim", "analysis", "calibrate"];
    assert_none(
        "math imports another part",
        edges_into("runtime", "math", &math),
    );
}

#[test]
fn simulator_and_analysis_stay_apart() {
    assert_none(
        "sim imports analysis",
        edges_into("runtime", "sim", &["analysis", "calibrate", "math"]),
    );
    assert_none(
        "analysis imports sim",
        edges_into("runtime", "analysis", &["sim", "calibrate"]),
    );
    assert_none(
        "calibrate imports sim",
        edges_into("runtime", "calibrate", &["sim"]),
    );
}

#[test]
fn imu_simulator_and_imu_calibration_stay_apart() {
    assert_none(
        "imu::sim imports analysis",
        edges_into(
            "runtime",
            "imu::sim",
            &["analysis", "calibrate", "math", "imu::calibrate"],
        ),
    );
    assert_none(
        "imu::calibrate imports sim",
        edges_into("runtime", "imu::calibrate", &["sim", "imu::sim"]),
    );
}

#[test]
fn cli_commands_never_import_each_other() {
    let g = graph(&root().join("cli/src"));
    let mut bad = Vec::new();
    for (m, to) in &g {
        if under(m, "commands") && m != "commands" {
            bad.extend(
                to.iter()
                    .filter(|t| under(t, "commands"))
                    .map(|t| format!("{m} -> {t}")),
            );
        }
    }
    assert_none("a command imports another command", bad);
    for shared in [
        "io", "steps", "summary", "args", "error", "number", "spec", "campaign",
    ] {
        assert_none(
            "a shared part imports a command",
            edges_into("cli", shared, &["commands"]),
        );
    }
}

/// The `[dependencies]` names of a crate's manifest (not dev- or build-dependencies).
fn dependencies(manifest: &str) -> Vec<String> {
    let text = fs::read_to_string(root().join(manifest)).unwrap();
    let mut in_deps = false;
    let mut out = Vec::new();
    for line in text.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            in_deps = line == "[dependencies]";
        } else if in_deps
            && let Some((name, _)) = line.split_once(['=', '.'])
            && !name.trim().is_empty()
            && !name.starts_with('#')
        {
            out.push(name.trim().to_string());
        }
    }
    out
}

#[test]
fn the_crate_graph_flows_one_way() {
    let rt = dependencies("runtime/Cargo.toml");
    assert!(
        !rt.iter().any(|d| d.starts_with("sagnac")),
        "the runtime depends on {rt:?}"
    );
    let compiler = dependencies("compiler/Cargo.toml");
    assert!(
        !compiler
            .iter()
            .any(|d| d == "sagnac-cli" || d == "sagnac-macros" || d == "sagnac"),
        "the compiler depends on a front-end: {compiler:?}"
    );
    let facade = dependencies("facade/Cargo.toml");
    assert!(
        !facade.iter().any(|d| d == "sagnac-cli"),
        "the facade depends on the CLI"
    );
}

#[test]
fn the_proc_macro_builds_no_simulator_and_no_formatter() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = std::process::Command::new(cargo)
        .args([
            "tree",
            "-p",
            "sagnac-macros",
            "-e",
            "normal",
            "--prefix",
            "none",
            "--offline",
        ])
        .current_dir(root())
        .output()
        .expect("run cargo tree");
    assert!(
        out.status.success(),
        "cargo tree: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let tree = String::from_utf8_lossy(&out.stdout);
    for krate in ["rand ", "rand_distr ", "realfft ", "prettyplease "] {
        assert!(
            !tree.lines().any(|l| l.starts_with(krate)),
            "the proc macro builds {krate}:\n{tree}"
        );
    }
}

#[test]
fn no_source_file_over_800_lines() {
    let mut long = Vec::new();
    for krate in ["compiler", "runtime", "cli"] {
        for (m, file) in modules(&root().join(krate).join("src")) {
            let n = fs::read_to_string(&file).unwrap().lines().count();
            if n > 800 {
                long.push(format!("{krate}/src {m}: {n} lines"));
            }
        }
    }
    assert_none("files over 800 lines", long);
}
