//! Opening the files a spec names — the spec itself and its CSV profiles — safely: only
//! regular files (a FIFO would block the reader forever, `/dev/zero` never ends), read with a
//! byte bound, and CSV profiles confined to a folder ([`Scope`]) unless the caller allows more.
//! The CLI opens recordings through the same functions.

use std::io::Read as _;
use std::path::{Path, PathBuf};

/// Largest spec file read (bytes).
pub const MAX_SPEC_BYTES: u64 = 16 << 20;
/// Largest CSV profile read (bytes); a profile table is small, this only guards memory.
pub const MAX_CSV_BYTES: u64 = 256 << 20;

/// Where the CSV profiles a spec names may be.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub enum Scope {
    /// Inside the spec's own folder (or below it), after resolving `..` and symbolic links.
    /// The default everywhere.
    #[default]
    SpecDir,
    /// Inside this folder (the proc macro: the crate's folder).
    Within(PathBuf),
    /// Anywhere the process may read (`--allow-outside-spec-dir`,
    /// `Builder::allow_outside_spec_dir`).
    Anywhere,
}

impl Scope {
    /// Whether `file` (as resolved against `base_dir`) may be read; the error says why not.
    pub fn admits(&self, base_dir: &Path, file: &Path) -> Result<(), String> {
        let root = match self {
            Scope::Anywhere => return Ok(()),
            Scope::SpecDir => base_dir,
            Scope::Within(d) => d.as_path(),
        };
        let root_dir = if root.as_os_str().is_empty() {
            Path::new(".")
        } else {
            root
        };
        let canon_root = root_dir
            .canonicalize()
            .map_err(|e| format!("cannot resolve the folder {}: {e}", root_dir.display()))?;
        // An existing file must resolve (through `..` and symbolic links) to a path inside the
        // root; a missing one by its folder (the read that follows reports it missing).
        let resolved = file
            .canonicalize()
            .or_else(|e| match (file.parent(), file.file_name()) {
                (Some(d), Some(n)) => d.canonicalize().map(|d| d.join(n)),
                _ => Err(e),
            });
        match resolved {
            Ok(c) if c.starts_with(&canon_root) => Ok(()),
            Ok(_) => Err(format!("it is outside {}", root_dir.display())),
            Err(_) => Ok(()),
        }
    }
}

/// Refuse anything that is not a regular file (following symbolic links), before opening it.
pub fn check_regular(path: &Path) -> std::io::Result<()> {
    let meta = std::fs::metadata(path)?;
    if meta.is_file() {
        return Ok(());
    }
    let what = if meta.is_dir() {
        "a directory"
    } else {
        special_kind(&meta)
    };
    Err(std::io::Error::new(
        std::io::ErrorKind::InvalidInput,
        format!("{what}, not a regular file"),
    ))
}

#[cfg(unix)]
fn special_kind(meta: &std::fs::Metadata) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    let t = meta.file_type();
    if t.is_fifo() {
        "a FIFO"
    } else if t.is_char_device() {
        "a character device"
    } else if t.is_block_device() {
        "a block device"
    } else if t.is_socket() {
        "a socket"
    } else {
        "a special file"
    }
}

#[cfg(not(unix))]
fn special_kind(_: &std::fs::Metadata) -> &'static str {
    "a special file"
}

/// Open a regular file for reading: checked before opening (a FIFO is never opened) and
/// again on the open handle (the path may have been swapped in between).
pub fn open_regular(path: &Path) -> std::io::Result<std::fs::File> {
    check_regular(path)?;
    let f = std::fs::File::open(path)?;
    if !f.metadata()?.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file",
        ));
    }
    Ok(f)
}

/// Read a regular file of at most `max` bytes. The bound is applied while reading, not only
/// from the metadata.
pub fn read_regular(path: &Path, max: u64) -> std::io::Result<Vec<u8>> {
    let f = open_regular(path)?;
    let mut bytes = Vec::new();
    f.take(max + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > max {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!("larger than {max} bytes"),
        ));
    }
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scope_keeps_profiles_inside_the_folder() {
        let dir = tempfile_dir();
        let sub = dir.join("profiles");
        std::fs::create_dir_all(&sub).unwrap();
        std::fs::write(sub.join("a.csv"), "t,x\n0,1\n").unwrap();
        let s = Scope::SpecDir;
        assert!(s.admits(&dir, &dir.join("profiles/a.csv")).is_ok());
        assert!(
            s.admits(&dir, &dir.join("profiles/../profiles/a.csv"))
                .is_ok()
        );
        assert!(s.admits(&sub, &sub.join("../profiles/a.csv")).is_ok());
        assert!(s.admits(&sub, Path::new("/etc/passwd")).is_err());
        assert!(s.admits(&sub, &sub.join("../../x.csv")).is_err());
        assert!(s.admits(&sub, &sub.join("../profiles/missing.csv")).is_ok());
        assert!(
            Scope::Anywhere
                .admits(&sub, Path::new("/etc/passwd"))
                .is_ok()
        );
        assert!(
            Scope::Within(dir.clone())
                .admits(&sub, &sub.join("../profiles/a.csv"))
                .is_ok()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn special_files_are_refused() {
        let e = read_regular(Path::new("/dev/zero"), 10).unwrap_err();
        assert!(e.to_string().contains("character device"), "{e}");
        assert!(read_regular(Path::new("/"), 10).is_err());
    }

    fn tempfile_dir() -> PathBuf {
        let d = std::env::temp_dir().join(format!(
            "sagnac-files-{}-{:?}",
            std::process::id(),
            std::thread::current().id()
        ));
        std::fs::create_dir_all(&d).unwrap();
        d
    }
}
