//! The files of compiler/src import each other without cycles: the graph of `use crate::…`,
//! `use super::…` and a parent's `use child::…` lines (tests and doc comments left out) is
//! acyclic, so every file can be read after the files it uses.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// Module path (e.g. `["front", "expr"]`) → file, for every non-test file under `src`.
fn modules(src: &Path) -> BTreeMap<Vec<String>, PathBuf> {
    let mut out = BTreeMap::new();
    let mut dirs = vec![src.to_path_buf()];
    while let Some(dir) = dirs.pop() {
        for entry in std::fs::read_dir(&dir).unwrap() {
            let path = entry.unwrap().path();
            if path.is_dir() {
                dirs.push(path);
                continue;
            }
            let rel = path.strip_prefix(src).unwrap().with_extension("");
            let mut segs: Vec<String> = rel.iter().map(|s| s.to_string_lossy().into()).collect();
            match segs.last().map(String::as_str) {
                Some("tests") => continue,
                Some("mod" | "lib") => {
                    segs.pop();
                }
                _ => {}
            }
            if path.extension().is_some_and(|e| e == "rs") {
                out.insert(segs, path);
            }
        }
    }
    out
}

/// The `use` lines of a file, without comments, test-only items and the inline test module.
fn use_paths(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut stmt = String::new();
    let mut lines = text.lines().map(str::trim);
    while let Some(line) = lines.next() {
        if line == "#[cfg(test)]" {
            match lines.next() {
                Some(next) if next.starts_with("mod tests {") => break,
                _ => continue,
            }
        }
        if line.starts_with("//") {
            continue;
        }
        let is_use =
            line.starts_with("use ") || (line.starts_with("pub") && line.contains(" use "));
        if stmt.is_empty() && !is_use {
            continue;
        }
        stmt.push_str(line);
        if line.ends_with(';') {
            let path = stmt
                .split("use ")
                .nth(1)
                .unwrap_or("")
                .trim_end_matches(';');
            out.push(path.to_string());
            stmt.clear();
        }
    }
    out
}

#[test]
fn no_import_cycle_between_files() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mods = modules(&src);
    // lib.rs re-exports these at the crate root.
    let alias: BTreeMap<&str, &[&str]> = [
        ("expr", &["front", "expr"][..]),
        ("units", &["front", "units"][..]),
        ("syntax", &["front", "syntax"][..]),
        ("convert", &["front", "convert"][..]),
        ("emit", &["writeback"][..]),
    ]
    .into();
    let mut edges: BTreeMap<&PathBuf, BTreeSet<&PathBuf>> = BTreeMap::new();
    for (me, file) in &mods {
        let is_dir_module = matches!(
            file.file_stem().and_then(|s| s.to_str()),
            Some("mod" | "lib")
        );
        let text = std::fs::read_to_string(file).unwrap();
        let targets = edges.entry(file).or_default();
        for path in use_paths(&text) {
            let segs: Vec<String> = path.split("::").map(|s| s.trim().to_string()).collect();
            let mut full: Vec<String> = match segs[0].as_str() {
                "crate" => {
                    let rest = &segs[1..];
                    match rest.first().and_then(|s| alias.get(s.as_str())) {
                        Some(a) => a
                            .iter()
                            .map(|s| s.to_string())
                            .chain(rest[1..].iter().cloned())
                            .collect(),
                        None => rest.to_vec(),
                    }
                }
                "super" => {
                    let parent = &me[..me.len().saturating_sub(1)];
                    parent
                        .iter()
                        .cloned()
                        .chain(segs[1..].iter().cloned())
                        .collect()
                }
                // `use child::…` in a directory module.
                first
                    if is_dir_module
                        && mods.contains_key(&[me.clone(), vec![first.to_string()]].concat()) =>
                {
                    me.iter().cloned().chain(segs.iter().cloned()).collect()
                }
                _ => continue,
            };
            while !full.is_empty() && !mods.contains_key(&full) {
                full.pop();
            }
            if let Some(target) = mods.get(&full).filter(|t| *t != file) {
                targets.insert(target);
            }
        }
    }
    // Depth-first search for a back edge.
    fn visit<'a>(
        f: &'a PathBuf,
        edges: &BTreeMap<&'a PathBuf, BTreeSet<&'a PathBuf>>,
        state: &mut BTreeMap<&'a PathBuf, bool>,
        stack: &mut Vec<&'a PathBuf>,
    ) -> Option<Vec<&'a PathBuf>> {
        state.insert(f, false);
        stack.push(f);
        for &t in edges.get(f).into_iter().flatten() {
            match state.get(t) {
                Some(false) => {
                    let at = stack.iter().position(|s| *s == t).unwrap();
                    return Some(stack[at..].to_vec());
                }
                Some(true) => {}
                None => {
                    if let Some(c) = visit(t, edges, state, stack) {
                        return Some(c);
                    }
                }
            }
        }
        stack.pop();
        state.insert(f, true);
        None
    }
    let mut state = BTreeMap::new();
    for f in edges.keys() {
        if !state.contains_key(f)
            && let Some(cycle) = visit(f, &edges, &mut state, &mut Vec::new())
        {
            panic!("import cycle: {cycle:?}");
        }
    }
    assert!(edges.len() > 30, "read only {} files", edges.len());
}
