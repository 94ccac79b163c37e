//! build.rs API of sagnac.
//!
//! In `build.rs`:
//! ```no_run
//! sagnac_build::Builder::new().spec("specs/vg910q.yaml").compile_or_exit();
//! ```
//! and in `src/lib.rs`: `include!(concat!(env!("OUT_DIR"), "/sagnac/vg910q.rs"));`
//!
//! Each spec becomes `$OUT_DIR/sagnac/<module>.rs`, written only when its contents change so
//! downstream crates are not rebuilt needlessly; `cargo::rerun-if-changed` is printed for every
//! file the compiler read (the spec and any CSV profile).

use std::fmt;
use std::path::{Path, PathBuf};

use sagnac_compiler::codegen::{self, Float};

/// One spec to compile.
#[derive(Debug, Clone)]
struct Job {
    spec: PathBuf,
    scene: Option<String>,
    name: Option<String>,
    plan: bool,
}

/// Configures and runs code generation from build.rs.
#[derive(Debug, Clone)]
pub struct Builder {
    jobs: Vec<Job>,
    out_dir: Option<PathBuf>,
    float: Float,
    runtime_path: String,
    simulator: bool,
    outside_spec_dir: bool,
}

impl Default for Builder {
    fn default() -> Self {
        Self::new()
    }
}

/// What went wrong: the rendered diagnostics of a spec, or an I/O failure.
#[derive(Debug)]
pub enum Error {
    /// The spec (or a file it names) has errors; the text is the rendered diagnostics.
    Spec { spec: PathBuf, rendered: String },
    /// `OUT_DIR` is not set and no `out_dir` was given.
    NoOutDir,
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::Spec { spec, rendered } => {
                write!(f, "{} has errors:\n{rendered}", spec.display())
            }
            Error::NoOutDir => write!(
                f,
                "OUT_DIR is not set (run from build.rs or call .out_dir())"
            ),
            Error::Io { path, source } => write!(f, "{}: {source}", path.display()),
        }
    }
}

impl std::error::Error for Error {}

impl Builder {
    pub fn new() -> Self {
        Builder {
            jobs: Vec::new(),
            out_dir: None,
            float: Float::F64,
            runtime_path: "::sagnac::runtime".into(),
            simulator: true,
            outside_spec_dir: false,
        }
    }

    /// Lets the specs' CSV profiles be read from anywhere, not only from inside each spec's
    /// folder (off by default: a spec cannot make the build read other files).
    pub fn allow_outside_spec_dir(mut self, allow: bool) -> Self {
        self.outside_spec_dir = allow;
        self
    }

    /// Adds a spec; the path is relative to the package root (`CARGO_MANIFEST_DIR`).
    pub fn spec(mut self, path: impl AsRef<Path>) -> Self {
        self.jobs.push(Job {
            spec: path.as_ref().to_path_buf(),
            scene: None,
            name: None,
            plan: false,
        });
        self
    }

    /// Builds the last added spec's scene into its simulator.
    pub fn scene(mut self, scene: impl Into<String>) -> Self {
        if let Some(job) = self.jobs.last_mut() {
            job.scene = Some(scene.into());
        }
        self
    }

    /// Generates the last added spec's scene as planned: only what the scene needs (see
    /// `sagnac plan`). Needs [`scene`](Self::scene).
    pub fn plan(mut self) -> Self {
        if let Some(job) = self.jobs.last_mut() {
            job.plan = true;
        }
        self
    }

    /// Overrides the module name of the last added spec (default: the gyro name in snake case).
    pub fn module_name(mut self, name: impl Into<String>) -> Self {
        if let Some(job) = self.jobs.last_mut() {
            job.name = Some(name.into());
        }
        self
    }

    /// Emits the compensator in f32 (for embedded targets); the simulator stays f64.
    pub fn float32(mut self) -> Self {
        self.float = Float::F32;
        self
    }

    /// Emits only the `no_std` compensator (for firmware that has no use for the simulator).
    pub fn compensator_only(mut self) -> Self {
        self.simulator = false;
        self
    }

    /// Path through which generated code reaches the runtime; default `::sagnac::runtime`
    /// (depend on the `sagnac` crate). Use `::sagnac_runtime` to depend on the runtime alone.
    pub fn runtime_path(mut self, path: impl Into<String>) -> Self {
        self.runtime_path = path.into();
        self
    }

    /// Writes into this folder instead of `$OUT_DIR/sagnac`.
    pub fn out_dir(mut self, dir: impl AsRef<Path>) -> Self {
        self.out_dir = Some(dir.as_ref().to_path_buf());
        self
    }

    /// Generates every spec. Returns the paths written (or left unchanged).
    pub fn compile(&self) -> Result<Vec<PathBuf>, Error> {
        let out_dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => {
                PathBuf::from(std::env::var_os("OUT_DIR").ok_or(Error::NoOutDir)?).join("sagnac")
            }
        };
        let root = std::env::var_os("CARGO_MANIFEST_DIR")
            .map(PathBuf::from)
            .unwrap_or_default();
        // A path such as `::sagnac::runtime`, nothing more: the string reaches generated code.
        let runtime = syn::parse_str::<syn::Path>(&self.runtime_path)
            .map(|p| quote::ToTokens::to_token_stream(&p))
            .map_err(|_| Error::Spec {
                spec: PathBuf::new(),
                rendered: format!(
                    "invalid runtime path `{}` (expected a Rust path such as `::sagnac::runtime`)",
                    self.runtime_path.escape_debug()
                ),
            })?;
        let mut written = Vec::new();
        for job in &self.jobs {
            let path = root.join(&job.spec);
            // Print rerun-if-changed for the spec itself first, so a broken spec still reruns.
            rerun_if_changed(&path)?;
            let scope = if self.outside_spec_dir {
                sagnac_compiler::files::Scope::Anywhere
            } else {
                sagnac_compiler::files::Scope::SpecDir
            };
            let name = path.display().to_string();
            let checked =
                sagnac_compiler::compile_file_scoped(&path, &name, &scope).map_err(|d| {
                    Error::Spec {
                        spec: job.spec.clone(),
                        rendered: d.render_plain(),
                    }
                })?;
            for file in &checked.ir.files_read {
                rerun_if_changed(file)?;
            }
            let opts = codegen::Options {
                runtime: runtime.clone(),
                module_name: job.name.clone(),
                scene: job.scene.clone(),
                float: self.float,
                spec_label: job.spec.display().to_string(),
                simulator: self.simulator,
                plan: job.plan,
            };
            let generated = codegen::generate(&checked, &opts).map_err(|d| Error::Spec {
                spec: job.spec.clone(),
                rendered: d.render_plain(),
            })?;
            let text = codegen::format_file(&generated, &opts);
            let target = out_dir.join(format!("{}.rs", generated.module_name));
            write_if_changed(&target, &text)?;
            written.push(target);
        }
        Ok(written)
    }

    /// Like [`compile`](Self::compile), but on error prints the diagnostics and fails the
    /// build with one clear line.
    pub fn compile_or_exit(&self) -> Vec<PathBuf> {
        match self.compile() {
            Ok(paths) => paths,
            Err(e) => {
                // Cargo shows a failed build script's stderr: the one line first, then detail.
                eprintln!("error: sagnac: {}\n\n{e}", first_line(&e));
                std::process::exit(1);
            }
        }
    }
}

/// `cargo::rerun-if-changed=PATH`. Cargo reads build-script output line by line: a path with a
/// newline (a CSV `file:` named in a spec) would add directives of its own, so it is refused.
fn rerun_if_changed(path: &Path) -> Result<(), Error> {
    let shown = path.display().to_string();
    if shown.contains(['\n', '\r']) {
        return Err(Error::Spec {
            spec: path.to_path_buf(),
            rendered: format!(
                "the path {:?} contains a line break, which cargo's build-script protocol cannot carry",
                shown
            ),
        });
    }
    println!("cargo::rerun-if-changed={shown}");
    Ok(())
}

fn first_line(e: &Error) -> String {
    match e {
        Error::Spec { spec, rendered } => {
            let head = rendered.lines().next().unwrap_or("error");
            format!("{}: {head}", spec.display())
        }
        other => other.to_string(),
    }
}

/// Writes `text` to `path` unless the file already holds exactly that (keeps mtimes stable),
/// via a temporary file in the same directory and a rename (`NamedTempFile::persist`) so a
/// reader never sees half a file.
pub fn write_if_changed(path: &Path, text: &str) -> Result<bool, Error> {
    use std::io::Write as _;
    if sagnac_compiler::files::read_regular(path, text.len() as u64)
        .is_ok_and(|old| old == text.as_bytes())
    {
        return Ok(false);
    }
    let io = |source| Error::Io {
        path: path.to_path_buf(),
        source,
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    std::fs::create_dir_all(dir).map_err(io)?;
    let mut tmp = tempfile::NamedTempFile::new_in(dir).map_err(io)?;
    tmp.write_all(text.as_bytes()).map_err(io)?;
    tmp.persist(path).map_err(|e| io(e.error))?;
    Ok(true)
}
