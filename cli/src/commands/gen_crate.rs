//! `sagnac gen`: write a standalone crate with the specialised simulator and compensator.

use std::path::{Path, PathBuf};

use sagnac_compiler::codegen::{Float, Options};
use sagnac_compiler::standalone::{self, RuntimeDep};

use crate::error::{Error, Result};
use crate::io::atomic;

/// `sagnac gen`'s arguments.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  sagnac gen spec/vg910q.yaml --out generated/vg910q\n  \
sagnac gen spec/vg910q.yaml --out /tmp/vg_static --scene static_day\n\n\
The crate depends on sagnac-runtime by version, or by a path relative to --out when --out lies \
inside the sagnac workspace this sagnac was built from; --runtime-path overrides.\n\
Files are rewritten only when their contents change. An existing --out folder is only written \
into if it is empty or was written by `sagnac gen` before."
)]
pub struct Args {
    /// The gyro spec (YAML).
    pub spec: PathBuf,
    /// Folder of the crate to write.
    #[arg(long)]
    pub out: PathBuf,
    /// Build this scene's rate and temperature profiles into the simulator.
    #[arg(long)]
    pub scene: Option<String>,
    /// Module and package name (default: the gyro name in snake case).
    #[arg(long)]
    pub name: Option<String>,
    /// Precision of the compensator.
    #[arg(long, value_enum, default_value_t = Precision::F64)]
    pub float: Precision,
    /// With --scene: generate the scene's pruned model (see `sagnac plan`).
    #[arg(long, requires = "scene")]
    pub plan: bool,
    /// Path dependency on sagnac-runtime, relative to --out (written to Cargo.toml as a TOML
    /// string).
    #[arg(long)]
    pub runtime_path: Option<String>,
}

/// Precision of the generated compensator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Precision {
    /// f64.
    F64,
    /// f32 (for FPU-less or single-precision targets).
    F32,
}

/// Write the crate; only files whose contents changed are rewritten.
pub fn run(args: Args) -> Result<()> {
    // Plain diagnostics: the crate's header embeds the summary, not terminal colours.
    let diagnosed = |d: &sagnac_compiler::Diagnostics| {
        eprint!("{}", d.render_plain());
        Error::Diagnosed { unreadable: false }
    };
    // Names reach identifiers, file names and the manifest: refuse what cargo or rustc would.
    if let Some(name) = &args.name {
        sagnac_compiler::codegen::check_ident(name)
            .map_err(|m| Error::Input(format!("--name: {m}")))?;
    }
    if args
        .runtime_path
        .as_deref()
        .is_some_and(|p| p.trim().is_empty())
    {
        return Err(Error::Input("--runtime-path is empty".into()));
    }
    let checked = crate::spec::compile_file(&args.spec).map_err(|d| diagnosed(&d))?;
    if !checked.warnings.is_empty() {
        eprint!("{}", checked.warnings.render_plain());
    }
    if let Some(name) = &args.scene
        && !checked.ir.scene_names().any(|n| n == name)
    {
        return Err(crate::spec::no_scene(name, &args.spec, &checked.ir));
    }
    let opts = Options {
        runtime: quote_runtime(),
        module_name: args.name.clone(),
        scene: args.scene.clone(),
        float: match args.float {
            Precision::F64 => Float::F64,
            Precision::F32 => Float::F32,
        },
        spec_label: display_spec(&args.spec),
        simulator: true,
        plan: args.plan,
    };
    let runtime = match &args.runtime_path {
        Some(p) => RuntimeDep::Path(p.clone()),
        None => default_runtime_dep(&args.out),
    };
    let summary = crate::summary::summary(&checked.ir);
    let files = standalone::standalone_crate(&checked, &opts, &runtime, &summary)
        .map_err(|d| diagnosed(&d))?;
    check_out_dir(&args.out, &args.spec).map_err(Error::Input)?;
    let mut changed = 0;
    for f in &files {
        let path = args.out.join(&f.path);
        let wrote = atomic::write_if_changed(&path, f.contents.as_bytes())
            .map_err(|e| crate::error::writing(&path, e))?;
        changed += usize::from(wrote);
    }
    eprintln!(
        "wrote {} ({} of {} files changed)",
        args.out.display(),
        changed,
        files.len()
    );
    Ok(())
}

fn quote_runtime() -> sagnac_compiler::codegen::TokenStream {
    "::sagnac_runtime".parse().expect("a valid path")
}

/// The spec path as the header shows it: relative to the current folder when possible.
fn display_spec(spec: &Path) -> String {
    let s = spec.to_string_lossy().replace('\\', "/");
    s.strip_prefix("./").unwrap_or(&s).to_string()
}

/// The runtime by version, or by a path relative to `out` when `out` lies inside the sagnac
/// workspace this binary was built from (so the crate keeps working when moved elsewhere).
fn default_runtime_dep(out: &Path) -> RuntimeDep {
    let workspace = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
    let version = || RuntimeDep::Version(env!("CARGO_PKG_VERSION").to_string());
    let (Ok(ws), Some(out)) = (workspace.canonicalize(), absolute(out)) else {
        return version();
    };
    let runtime = ws.join("runtime");
    if !out.starts_with(&ws) || !runtime.join("Cargo.toml").is_file() {
        return version();
    }
    match relative_path(&out, &runtime) {
        Some(rel) => RuntimeDep::Path(rel),
        None => version(),
    }
}

fn absolute(p: &Path) -> Option<PathBuf> {
    let abs = if p.is_absolute() {
        p.to_path_buf()
    } else {
        std::env::current_dir().ok()?.join(p)
    };
    // The folder may not exist yet: canonicalize its deepest existing ancestor.
    let mut existing = abs.as_path();
    let mut tail = Vec::new();
    while !existing.exists() {
        tail.push(existing.file_name()?.to_owned());
        existing = existing.parent()?;
    }
    let mut out = existing.canonicalize().ok()?;
    for part in tail.iter().rev() {
        out.push(part);
    }
    Some(out)
}

/// `to` relative to `from` (both absolute, canonical), with `/` separators.
fn relative_path(from: &Path, to: &Path) -> Option<String> {
    let from: Vec<_> = from.components().collect();
    let to: Vec<_> = to.components().collect();
    let common = from.iter().zip(&to).take_while(|(a, b)| a == b).count();
    if common == 0 {
        return None;
    }
    let mut parts: Vec<String> =
        std::iter::repeat_n("..".to_string(), from.len() - common).collect();
    parts.extend(
        to[common..]
            .iter()
            .map(|c| c.as_os_str().to_string_lossy().into_owned()),
    );
    Some(parts.join("/"))
}

/// Never write over something the user made: the folder must be new, empty, or ours.
fn check_out_dir(out: &Path, spec: &Path) -> Result<(), String> {
    if let (Ok(o), Ok(s)) = (out.canonicalize(), spec.canonicalize())
        && s.starts_with(&o)
        && !o.join("Cargo.toml").exists()
    {
        return Err(format!(
            "--out {} contains the spec; choose another folder",
            out.display()
        ));
    }
    let Ok(mut entries) = std::fs::read_dir(out) else {
        return Ok(());
    };
    if entries.next().is_none() {
        return Ok(());
    }
    let manifest = std::fs::read_to_string(out.join("Cargo.toml")).unwrap_or_default();
    if manifest.starts_with("# @generated by sagnac") {
        Ok(())
    } else {
        Err(format!(
            "{} exists and was not written by `sagnac gen`; refusing to write into it",
            out.display()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_paths() {
        let rel = relative_path(Path::new("/a/b/out"), Path::new("/a/runtime"));
        assert_eq!(rel.as_deref(), Some("../../runtime"));
        assert_eq!(display_spec(Path::new("./spec/x.yaml")), "spec/x.yaml");
    }

    #[test]
    fn refuses_foreign_folders() {
        let dir = tempfile::tempdir().unwrap();
        let spec = dir.path().join("s.yaml");
        assert!(check_out_dir(&dir.path().join("new"), &spec).is_ok());
        std::fs::write(dir.path().join("mine.txt"), "x").unwrap();
        let e = check_out_dir(dir.path(), &spec).unwrap_err();
        assert!(e.contains("was not written by `sagnac gen`"), "{e}");
    }
}
