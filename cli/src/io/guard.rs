//! The one rule every command's outputs obey: no output names an input (the spec, the
//! recording, any file the spec read) or another output of the same command. Inputs are
//! registered where they are read ([`input`]); every atomic write claims its target first
//! ([`claim_output`]). Paths are compared after canonicalisation, and by device and inode, so
//! `./x`, symbolic links and hard links are all caught.
//!
//! The state is per thread, started by [`begin`] at the start of every command
//! ([`crate::main_with`]); without it (a command's `run` called as a library function) nothing
//! is recorded or refused here.

use std::cell::RefCell;
use std::path::{Path, PathBuf};

#[derive(Debug, Clone, PartialEq, Eq)]
struct Key {
    path: PathBuf,
    inode: Option<(u64, u64)>,
}

impl Key {
    fn same(&self, other: &Key) -> bool {
        self.path == other.path || (self.inode.is_some() && self.inode == other.inode)
    }
}

#[derive(Default)]
struct State {
    active: bool,
    inputs: Vec<(Key, String)>,
    outputs: Vec<Key>,
    outside_spec_dir: bool,
}

thread_local! {
    static STATE: RefCell<State> = RefCell::new(State::default());
}

/// Start a command: no inputs or outputs yet; whether specs may read profiles outside their
/// folder (`--allow-outside-spec-dir`).
pub fn begin(allow_outside_spec_dir: bool) {
    STATE.with(|s| {
        *s.borrow_mut() = State {
            active: true,
            outside_spec_dir: allow_outside_spec_dir,
            ..State::default()
        }
    });
}

/// Whether `--allow-outside-spec-dir` was given.
pub fn outside_spec_dir() -> bool {
    STATE.with(|s| s.borrow().outside_spec_dir)
}

#[cfg(unix)]
fn inode(meta: &std::fs::Metadata) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    Some((meta.dev(), meta.ino()))
}

#[cfg(not(unix))]
fn inode(_: &std::fs::Metadata) -> Option<(u64, u64)> {
    None
}

/// The key of an existing file, or of a new path (its folder canonicalised).
fn key(path: &Path) -> Option<Key> {
    if let Ok(c) = path.canonicalize() {
        let inode = std::fs::metadata(&c).ok().as_ref().and_then(inode);
        return Some(Key { path: c, inode });
    }
    let name = path.file_name()?;
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    Some(Key {
        path: dir.canonicalize().ok()?.join(name),
        inode: None,
    })
}

/// Record that the command reads `path` (`what`: "the spec", "the recording", …).
pub fn input(path: &Path, what: &str) {
    if !STATE.with(|s| s.borrow().active) {
        return;
    }
    if let Some(k) = key(path) {
        STATE.with(|s| s.borrow_mut().inputs.push((k, what.to_owned())));
    }
}

/// Why an output was refused: it names an input or another output (exit 1).
#[derive(Debug)]
pub struct Refused(pub String);

impl std::fmt::Display for Refused {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for Refused {}

/// Whether `path` may be written now: not an input, not already written by this command.
/// Claims it on success.
pub fn check_output(path: &Path) -> Result<(), Refused> {
    if !STATE.with(|s| s.borrow().active) {
        return Ok(());
    }
    let Some(k) = key(path) else {
        return Ok(());
    };
    STATE.with(|s| {
        let mut s = s.borrow_mut();
        if let Some((_, what)) = s.inputs.iter().find(|(i, _)| i.same(&k)) {
            return Err(Refused(format!(
                "{} is {what}, an input of this command; refusing to overwrite it",
                path.display()
            )));
        }
        if s.outputs.iter().any(|o| o.same(&k)) {
            return Err(Refused(format!(
                "{} is named by two outputs of this command; give each output its own file",
                path.display()
            )));
        }
        s.outputs.push(k);
        Ok(())
    })
}

/// [`check_output`] for every output of a command before it starts working, so a clash is
/// refused before anything is computed or written. Nothing is claimed.
pub fn check_outputs(paths: &[&Path]) -> Result<(), Refused> {
    let saved = STATE.with(|s| s.borrow().outputs.clone());
    let result = paths.iter().try_for_each(|p| check_output(p));
    STATE.with(|s| s.borrow_mut().outputs = saved);
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn outputs_never_name_inputs_or_each_other() {
        let dir = tempfile::tempdir().unwrap();
        let rec = dir.path().join("rec.npy");
        std::fs::write(&rec, "x").unwrap();
        begin(false);
        input(&rec, "the recording");
        let e = check_output(&dir.path().join("./rec.npy")).unwrap_err();
        assert!(e.0.contains("the recording"), "{e}");
        let link = dir.path().join("hard.npy");
        std::fs::hard_link(&rec, &link).unwrap();
        assert!(check_output(&link).is_err(), "a hard link is the same file");
        let out = dir.path().join("a.svg");
        assert!(check_outputs(&[&out, &out]).is_err());
        check_output(&out).unwrap();
        assert!(check_output(&out).is_err(), "two outputs, one file");
        begin(false);
        check_output(&out).unwrap();
    }
}
