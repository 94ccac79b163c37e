//! sagnac-compiler: the gyro spec language (YAML + a pest expression language), its checks,
//! the IR in SI units, and diagnostics. Front-ends (CLI, proc macro, build.rs) are thin over it.
//!
//! ```no_run
//! let checked = sagnac_compiler::compile_file("spec/vg910q.yaml".as_ref())
//!     .map_err(|d| eprint!("{}", d.render_plain()))
//!     .unwrap();
//! let model = checked.ir.model();
//! ```

#![warn(missing_docs)]

// The pipeline, in order: front (text → values) → check (→ IR) → ir (→ runtime model) →
// plan → codegen; writeback edits spec text. Only what the front-ends use is public.
mod check;
mod front;

pub mod codegen;
pub mod diag;
pub mod export;
pub mod ir;
pub mod plan;
#[cfg(feature = "format")]
pub mod standalone;
pub mod writeback;

// Stable paths for the CLI, the tests and the benches (`sagnac_compiler::expr::parse_unit`, ...).
pub use front::{convert, expr, files, syntax, units};
/// Spec write-back under its older name; the CLI's `calibrate`, `identify` and `demo` use it.
pub use writeback as emit;

use std::path::Path;

pub use diag::{Diagnostic, Diagnostics, Severity};
pub use ir::Ir;

/// A spec that passed every check: its IR and the warnings it drew (possibly none).
#[derive(Debug, Clone)]
pub struct Checked {
    /// The checked IR.
    pub ir: Ir,
    /// Warnings (the spec is usable regardless).
    pub warnings: Diagnostics,
}

/// Read and check a spec file. CSV paths in it are relative to its directory. The file is
/// named in messages as `path` is written.
pub fn compile_file(path: &Path) -> Result<Checked, Diagnostics> {
    compile_file_named(path, &path.display().to_string())
}

/// Like [`compile_file`], but messages name the file `name` (the proc macro shows the path as
/// the user wrote it, relative to their crate, not the absolute path it read).
pub fn compile_file_named(path: &Path, name: &str) -> Result<Checked, Diagnostics> {
    compile_file_scoped(path, name, &files::Scope::SpecDir)
}

/// Like [`compile_file_named`], with the folder the spec's CSV profiles must stay inside
/// (`scope`; [`files::Scope::SpecDir`] everywhere by default). Only a regular file of at most
/// [`files::MAX_SPEC_BYTES`] is read.
pub fn compile_file_scoped(
    path: &Path,
    name: &str,
    scope: &files::Scope,
) -> Result<Checked, Diagnostics> {
    let name = name.to_string();
    let bytes = match files::read_regular(path, files::MAX_SPEC_BYTES) {
        Ok(b) => b,
        Err(e) => {
            let mut d = Diagnostics::new();
            d.push(Diagnostic::error(
                name,
                0..0,
                format!("cannot read the spec file: {e}"),
            ));
            return Err(d);
        }
    };
    let base = path.parent().unwrap_or(Path::new(""));
    match String::from_utf8(bytes) {
        Ok(src) => compile_str_scoped(&name, &src, base, scope),
        Err(e) => {
            let at = e.utf8_error().valid_up_to();
            let lossy = String::from_utf8_lossy(e.as_bytes()).into_owned();
            let mut d = Diagnostics::new();
            d.add_source(name.clone(), lossy);
            d.push(
                Diagnostic::error(name, at..at, "the spec file is not valid UTF-8")
                    .with_note("spec files are UTF-8 text (YAML)"),
            );
            Err(d)
        }
    }
}

/// Check a spec given as text. `file_name` names it in messages; CSV paths are relative to
/// `base_dir`.
pub fn compile_str(file_name: &str, src: &str, base_dir: &Path) -> Result<Checked, Diagnostics> {
    compile_str_scoped(file_name, src, base_dir, &files::Scope::SpecDir)
}

/// Like [`compile_str`], with the folder the CSV profiles must stay inside.
pub fn compile_str_scoped(
    file_name: &str,
    src: &str,
    base_dir: &Path,
    scope: &files::Scope,
) -> Result<Checked, Diagnostics> {
    match check::check_scoped(file_name, src, base_dir, scope) {
        (Some(ir), warnings) => Ok(Checked { ir, warnings }),
        (None, diags) => Err(diags),
    }
}
