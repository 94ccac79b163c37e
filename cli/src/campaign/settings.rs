//! A campaign's [`Setup`] from checked specs and settings: what `sagnac mc` and the Python
//! package (`sagnac.mc`, `sagnac.dask.campaign`) both build, so the same arguments give the
//! same identity and rows whichever front-end ran them.

use std::path::{Path, PathBuf};

use sagnac_compiler::Checked;

use super::{Identity, Setup, fnv1a};
use crate::error::{Error, Result};

/// The settings of a campaign, parsed (defaults: `None`).
#[derive(Debug, Clone)]
pub struct Settings {
    /// The scene every run simulates.
    pub scene: String,
    /// Units (draws of the spread), ≥ 1.
    pub units: u64,
    /// Runs per unit, ≥ 1.
    pub runs_per_unit: u64,
    /// Times at which θ is recorded, s (default: the end of the run).
    pub at_s: Option<Vec<f64>>,
    /// OADEV τ, s (default: those of 1 s and 100 s that fit the run).
    pub taus_s: Option<Vec<f64>>,
    /// Run duration, s (default: the scene's).
    pub duration_s: Option<f64>,
    /// Campaign seed (default: the scene's).
    pub seed: Option<u64>,
    /// The compensator's causal Ṫ window, s.
    pub tdot_window_s: usize,
}

/// Hash of every file a checked spec read, in order.
pub fn files_hash(files: &[PathBuf]) -> Result<String> {
    let bytes: Vec<Vec<u8>> = files
        .iter()
        .map(|f| std::fs::read(f).map_err(|e| Error::Io(format!("reading {}: {e}", f.display()))))
        .collect::<Result<_>>()?;
    let parts: Vec<&[u8]> = bytes.iter().map(Vec::as_slice).collect();
    Ok(fnv1a(&parts))
}

/// The campaign of `spec` (read from `spec_path`) under `s`; `compensator`: the calibrated
/// spec the compensator uses instead of the nominal one.
pub fn setup(
    spec_path: &Path,
    spec: &Checked,
    compensator: Option<&Checked>,
    s: &Settings,
) -> Result<Setup> {
    let ir = &spec.ir;
    let scene = ir
        .scene(&s.scene)
        .ok_or_else(|| crate::spec::no_scene(&s.scene, spec_path, ir))?;
    let (compensator, compensator_hash) = match compensator {
        Some(c) => (c.ir.model(), Some(files_hash(&c.ir.files_read)?)),
        None => (ir.model(), None),
    };
    let duration_s = s.duration_s.unwrap_or(scene.duration_s);
    let dt = 1.0 / scene.sample_rate_hz;
    let end = (duration_s / dt).round() * dt;
    let at_s = s.at_s.clone().unwrap_or_else(|| vec![end]);
    let taus_s = s.taus_s.clone().unwrap_or_else(|| {
        // OADEV needs τ ≤ a third of the run.
        [1.0, 100.0]
            .into_iter()
            .filter(|&t| t >= dt && 3.0 * t <= end)
            .collect()
    });
    let identity = Identity {
        spec: crate::spec::file_name(spec_path),
        spec_hash: files_hash(&ir.files_read)?,
        compensator_hash,
        scene: s.scene.clone(),
        seed: s.seed.unwrap_or(scene.seed),
        units: s.units,
        runs_per_unit: s.runs_per_unit,
        duration_s,
        at_s,
        taus_s,
        tdot_window_s: s.tdot_window_s,
        version: env!("CARGO_PKG_VERSION").into(),
    };
    Setup::new(ir.model(), ir.spread(), compensator, scene, identity).map_err(Error::Input)
}
