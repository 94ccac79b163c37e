//! Writing outputs without ever leaving a half-written file or clobbering an input: every
//! file goes through a temporary file in the target's folder and a rename
//! (`tempfile`'s `NamedTempFile::persist`).
//!
//! The target must be a new path or a regular file (a rename over a device node, FIFO or
//! symbolic link would replace it: refused, exit 3), must not be an input or another output of
//! the command ([`super::guard`], exit 1). The temporary file is `.NAME.tmp-PID-XXXXXX`: a
//! signal removes it ([`super::signals`]), and the next write of `NAME` removes those a dead
//! process left.

use std::fs::File;
use std::io::Write;
use std::path::Path;

use super::{guard, signals};

/// The folder `path` is in (`.` for a bare name).
fn dir_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// The prefix of `path`'s temporary files and of this process's: `.NAME.tmp-` and
/// `.NAME.tmp-PID-`.
fn temp_prefix(path: &Path) -> Option<String> {
    let name = path.file_name()?.to_str()?;
    (name.len() <= 200).then(|| format!(".{name}.tmp-"))
}

/// Refuse a target that exists and is not a regular file (exit 3).
fn replaceable(path: &Path) -> std::io::Result<()> {
    match std::fs::symlink_metadata(path) {
        Ok(m) if m.is_file() => Ok(()),
        Ok(m) => {
            let what = if m.file_type().is_symlink() {
                "a symbolic link"
            } else if m.is_dir() {
                "a directory"
            } else {
                "a device, FIFO or socket"
            };
            Err(std::io::Error::new(
                std::io::ErrorKind::InvalidInput,
                format!("it is {what}, not a regular file; refusing to replace it"),
            ))
        }
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => Ok(()),
        Err(e) => Err(e),
    }
}

/// Whether process `pid` is alive (unknown counts as alive: its files are kept).
fn alive(pid: u32) -> bool {
    #[cfg(unix)]
    {
        let Ok(p) = libc::pid_t::try_from(pid) else {
            return true;
        };
        // SAFETY: signal 0 only checks that the process exists.
        let r = unsafe { libc::kill(p, 0) };
        r == 0 || std::io::Error::last_os_error().raw_os_error() != Some(libc::ESRCH)
    }
    #[cfg(not(unix))]
    {
        let _ = pid;
        true
    }
}

/// Remove the temporary files of `path` that dead processes left behind.
fn sweep_stale(path: &Path) {
    let Some(prefix) = temp_prefix(path) else {
        return;
    };
    let Ok(entries) = std::fs::read_dir(dir_of(path)) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(rest) = name.to_str().and_then(|n| n.strip_prefix(&prefix)) else {
            continue;
        };
        let Some(pid) = rest.split('-').next().and_then(|p| p.parse::<u32>().ok()) else {
            continue;
        };
        let regular = e.file_type().is_ok_and(|t| t.is_file());
        if regular && pid != std::process::id() && !alive(pid) {
            let _ = std::fs::remove_file(e.path());
        }
    }
}

/// A temporary file beside `path` (whose folder is created if missing), readable like a file
/// made by `File::create` (tempfile's default is owner-only).
fn temp_beside(path: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    let dir = dir_of(path);
    std::fs::create_dir_all(dir)?;
    let prefix = match temp_prefix(path) {
        Some(p) => format!("{p}{}-", std::process::id()),
        None => ".sagnac-tmp-".to_owned(),
    };
    let mut b = tempfile::Builder::new();
    b.prefix(&prefix);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        b.permissions(std::fs::Permissions::from_mode(0o666));
    }
    b.tempfile_in(dir)
}

/// Stream into `path`: `fill` writes the contents into the temporary file, which replaces
/// `path` only when `fill` succeeded (the temporary file is removed otherwise).
pub fn write_with(
    path: &Path,
    fill: impl FnOnce(&mut File) -> std::io::Result<()>,
) -> std::io::Result<()> {
    guard::check_output(path).map_err(std::io::Error::other)?;
    replaceable(path)?;
    sweep_stale(path);
    let mut tmp = temp_beside(path)?;
    let tracked = signals::track(tmp.path());
    fill(tmp.as_file_mut())?;
    tmp.as_file().sync_all()?;
    replaceable(path)?;
    let result = tmp.persist(path).map(drop).map_err(|e| e.error);
    drop(tracked);
    result
}

/// Writes `bytes` to `path` atomically.
pub fn write(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_with(path, |f| f.write_all(bytes))
}

/// Like [`write`], but leaves the file (and its mtime) alone when it already holds `bytes`.
/// Returns whether it wrote.
pub fn write_if_changed(path: &Path, bytes: &[u8]) -> std::io::Result<bool> {
    let same = sagnac_compiler::files::read_regular(path, bytes.len() as u64)
        .is_ok_and(|old| old == bytes);
    if same {
        guard::check_output(path).map_err(std::io::Error::other)?;
        return Ok(false);
    }
    write(path, bytes)?;
    Ok(true)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn writes_replaces_and_cleans_up() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("sub/out.txt");
        write(&p, b"one").unwrap();
        assert_eq!(std::fs::read(&p).unwrap(), b"one");
        assert!(!write_if_changed(&p, b"one").unwrap());
        assert!(write_if_changed(&p, b"two").unwrap());
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let failed = write_with(&p, |_| Err(std::io::Error::other("boom")));
        assert!(failed.is_err());
        assert_eq!(std::fs::read(&p).unwrap(), b"two");
        let names: Vec<_> = std::fs::read_dir(p.parent().unwrap()).unwrap().collect();
        assert_eq!(names.len(), 1, "no temporary file left behind");
    }

    #[test]
    fn rename_never_replaces_a_device_or_link() {
        super::guard::begin(false);
        let e = write(Path::new("/dev/null"), b"x").unwrap_err();
        assert!(e.to_string().contains("not a regular file"), "{e}");
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("t.txt");
        std::fs::write(&target, "keep").unwrap();
        #[cfg(unix)]
        {
            let link = dir.path().join("l.txt");
            std::os::unix::fs::symlink(&target, &link).unwrap();
            assert!(write(&link, b"x").is_err());
            assert!(
                std::fs::symlink_metadata(&link)
                    .unwrap()
                    .file_type()
                    .is_symlink()
            );
        }
        assert_eq!(std::fs::read(&target).unwrap(), b"keep");
    }

    #[test]
    fn stale_temporaries_of_the_target_are_swept() {
        super::guard::begin(false);
        let dir = tempfile::tempdir().unwrap();
        let out = dir.path().join("rec.csv");
        // pid 2^22 + 1 is above Linux's pid_max default: never a live process.
        let stale = dir.path().join(".rec.csv.tmp-4194305-abcdef");
        let other = dir.path().join(".other.csv.tmp-4194305-abcdef");
        let live = dir
            .path()
            .join(format!(".rec.csv.tmp-{}-abcdef", std::process::id()));
        for p in [&stale, &other, &live] {
            std::fs::write(p, "x").unwrap();
        }
        write(&out, b"new").unwrap();
        assert!(!stale.exists(), "a dead process's temporary is removed");
        assert!(other.exists() && live.exists(), "others are left alone");
    }
}
