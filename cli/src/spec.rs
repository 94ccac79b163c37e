//! Loading a spec for a command: the compiler's diagnostics on stderr, the right exit code,
//! and the guards every writing command shares (never overwrite an input).

use std::io::IsTerminal;
use std::path::Path;

use sagnac_compiler::{Checked, Diagnostics};

use crate::error::Error;

/// Colour diagnostics when stderr is a terminal and NO_COLOR is unset.
pub fn auto_color() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

/// "no scene `NAME` in SPEC": with "did you mean" when a scene's name is a plausible typo of
/// it, and the list of the scenes.
pub fn no_scene(name: &str, spec: &Path, ir: &sagnac_compiler::Ir) -> Error {
    let names: Vec<&str> = ir.scene_names().collect();
    let mut m = format!("no scene `{name}` in {}", spec.display());
    if let Some(s) = closest(name, &names) {
        m.push_str(&format!("; did you mean `{s}`?"));
    }
    if names.is_empty() {
        m.push_str(" (the spec has no scenes)");
    } else {
        m.push_str(&format!(" (scenes: {})", names.join(", ")));
    }
    Error::Input(m)
}

/// The name of `names` closest to `name` if it is a plausible typo: equal ignoring case, or
/// at most 1 edit away (2 for names of 6 characters or more).
pub fn closest<'a>(name: &str, names: &[&'a str]) -> Option<&'a str> {
    let lower = name.to_lowercase();
    if let Some(n) = names.iter().find(|n| n.to_lowercase() == lower) {
        return Some(n);
    }
    let limit = if name.chars().count() >= 6 { 2 } else { 1 };
    names
        .iter()
        .map(|n| (strsim::levenshtein(&lower, &n.to_lowercase()), *n))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, n)| n)
}

/// The failure for diagnostics already printed: exit 3 when the spec could not be read.
pub fn diagnosed(d: &Diagnostics) -> Error {
    let unreadable = d.len() == 1
        && d.iter()
            .all(|d| d.message.starts_with("cannot read the spec file"));
    Error::Diagnosed { unreadable }
}

/// Read and check a spec as every command does: its CSV profiles inside its folder unless
/// `--allow-outside-spec-dir`, and the spec and every file it read recorded as inputs (no
/// output may name them, [`crate::io::guard`]).
pub fn compile_file(path: &Path) -> Result<Checked, Diagnostics> {
    use sagnac_compiler::files::Scope;
    let scope = if crate::io::guard::outside_spec_dir() {
        Scope::Anywhere
    } else {
        Scope::SpecDir
    };
    crate::io::guard::input(path, "the spec");
    let checked = sagnac_compiler::compile_file_scoped(path, &path.display().to_string(), &scope)?;
    for f in &checked.ir.files_read {
        crate::io::guard::input(f, "a file the spec reads");
    }
    Ok(checked)
}

/// Check a spec, printing its errors or warnings (coloured when `color`).
pub fn compile(path: &Path, color: bool) -> Result<Checked, Error> {
    let checked = compile_file(path).map_err(|d| {
        eprint!("{}", d.render(color));
        diagnosed(&d)
    })?;
    if !checked.warnings.is_empty() {
        eprint!("{}", checked.warnings.render(color));
    }
    Ok(checked)
}

/// Check a spec for a loop command (errors exit 1, colour when stderr is a terminal);
/// returns it with its source text.
pub fn load_spec(path: &Path) -> Result<(Checked, String), Error> {
    let checked = compile(path, std::io::stderr().is_terminal())
        .map_err(|_| Error::Diagnosed { unreadable: false })?;
    let src = sagnac_compiler::files::read_regular(path, sagnac_compiler::files::MAX_SPEC_BYTES)
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .map_err(|e| Error::Io(format!("reading {}: {e}", path.display())))?;
    Ok((checked, src))
}

/// Whether two paths name the same existing file.
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (a.canonicalize(), b.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    }
}

/// Refuse outputs that name the same file as each other or as an input read so far (checked
/// up front; every write checks again, [`crate::io::guard`]).
pub fn distinct_outputs(outs: &[&Path]) -> Result<(), Error> {
    crate::io::guard::check_outputs(outs).map_err(|r| Error::Input(r.0))
}

/// Refuse an output path that is one of the inputs (which are recorded as inputs for every
/// later write, too).
pub fn not_an_input(out: &Path, inputs: &[&Path]) -> Result<(), Error> {
    for i in inputs {
        crate::io::guard::input(i, "an input");
    }
    match inputs.iter().find(|i| same_file(out, i)) {
        Some(_) => Err(Error::Input(format!(
            "{} is an input of this command; refusing to overwrite it",
            out.display()
        ))),
        None => Ok(()),
    }
}

/// The file name of `p` for messages and notes (the whole path when it has none).
pub fn file_name(p: &Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inputs_are_never_outputs() {
        let dir = tempfile::tempdir().unwrap();
        let spec = dir.path().join("a.yaml");
        std::fs::write(&spec, "x").unwrap();
        let e = not_an_input(&dir.path().join("./a.yaml"), &[&spec]).unwrap_err();
        assert_eq!(e.exit_code(), 1);
        assert!(not_an_input(&dir.path().join("b.yaml"), &[&spec]).is_ok());
        assert_eq!(file_name(&spec), "a.yaml");
    }

    #[test]
    fn unreadable_spec_exits_3() {
        let e = compile(Path::new("/nonexistent/spec.yaml"), false).unwrap_err();
        assert_eq!(e.exit_code(), 3);
    }
}
