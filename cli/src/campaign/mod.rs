//! The Monte-Carlo campaign engine (`sagnac mc`), a library so that other front-ends (the
//! CLI, a cluster runner, Python) drive the same code:
//!
//! ```text
//! Setup (models, scene, Identity) ─ run_shard(I/N) ─► ShardResult ─┐
//!                                                   … N shards … ──┴─ merge ─► Campaign ─► files
//! ```
//!
//! A campaign is `units × runs_per_unit` runs in a fixed order (run `k` of unit `u` is number
//! `u·R + k`); shard `I` of `N` is the contiguous slice `[I·T/N, (I+1)·T/N)` of it. Every run
//! draws only from streams named by (seed, u, k) (`sagnac_runtime::sim::fleet`), so rows do
//! not depend on threads, shards or finishing order, and a single process is simply the
//! merge of the one shard `0/1`: the same rows through the same code give the same files.

mod bands;
mod columns;
mod files;
mod run;
mod settings;
mod stats;

use rayon::prelude::*;
use sagnac_runtime::model::{GyroModel, Scene, Spread};
use serde::{Deserialize, Serialize};

pub use columns::{Value, columns, row_values};
pub use files::{CAMPAIGN_FILES, read_shard, shard_file_name, write_campaign, write_shard};
pub use run::{Row, run_one};
pub use settings::{Settings, files_hash, setup};
pub use stats::{Metric, Summary, summary};

/// Points of the θ(t) band grid (the SVG and the summary's bands).
pub const BAND_POINTS: usize = 64;

/// What makes two shards parts of the same campaign: everything that changes a row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Identity {
    /// The spec's file name (for reports; not compared).
    pub spec: String,
    /// FNV-1a 64 of the bytes of every file the spec read (spec and CSV profiles).
    pub spec_hash: String,
    /// Hash of the compensator's spec (`--compensate-with`); `None`: the nominal spec.
    pub compensator_hash: Option<String>,
    /// The scene's name.
    pub scene: String,
    /// Campaign seed.
    pub seed: u64,
    /// Units (draws of the spread).
    pub units: u64,
    /// Runs (power-ons) per unit.
    pub runs_per_unit: u64,
    /// Run duration, s.
    pub duration_s: f64,
    /// Times at which θ is recorded, s.
    pub at_s: Vec<f64>,
    /// OADEV τ, s.
    pub taus_s: Vec<f64>,
    /// Ṫ estimator window of the compensator, s.
    pub tdot_window_s: usize,
    /// The sagnac version that ran it (rows may change between versions).
    pub version: String,
}

impl Identity {
    /// Total runs.
    pub fn total_runs(&self) -> u64 {
        self.units * self.runs_per_unit
    }

    /// The first field in which `other` differs (`spec`, the file name, is not compared).
    pub fn differs(&self, other: &Identity) -> Option<&'static str> {
        let same = |a: &[f64], b: &[f64]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
        };
        [
            (self.spec_hash != other.spec_hash, "spec (its hash)"),
            (
                self.compensator_hash != other.compensator_hash,
                "compensator spec (--compensate-with)",
            ),
            (self.scene != other.scene, "scene"),
            (self.seed != other.seed, "seed"),
            (self.units != other.units, "units"),
            (self.runs_per_unit != other.runs_per_unit, "runs per unit"),
            (
                self.duration_s.to_bits() != other.duration_s.to_bits(),
                "duration",
            ),
            (!same(&self.at_s, &other.at_s), "--at times"),
            (!same(&self.taus_s, &other.taus_s), "--tau list"),
            (self.tdot_window_s != other.tdot_window_s, "Ṫ window"),
            (self.version != other.version, "sagnac version"),
        ]
        .into_iter()
        .find_map(|(d, what)| d.then_some(what))
    }
}

/// Slice `index` of `count` (0-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 0-based index, < count.
    pub index: u64,
    /// Number of shards, ≥ 1.
    pub count: u64,
}

impl Shard {
    /// The whole campaign as one shard.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Parse `I/N` (0 ≤ I < N).
    pub fn parse(s: &str) -> Result<Shard, String> {
        let bad = || format!("--shard `{s}`: expected I/N with 0 ≤ I < N, e.g. `3/64`");
        let (i, n) = s.split_once('/').ok_or_else(bad)?;
        let index: u64 = i.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if count == 0 || index >= count {
            return Err(format!(
                "--shard {index}/{count}: the index must be below the count (shards are numbered 0 .. {})",
                count.saturating_sub(1)
            ));
        }
        Ok(Shard { index, count })
    }

    /// The runs `[first, end)` of this shard among `total` (u128: no overflow).
    pub fn runs(self, total: u64) -> (u64, u64) {
        let at = |i: u64| (u128::from(i) * u128::from(total) / u128::from(self.count)) as u64;
        (at(self.index), at(self.index + 1))
    }
}

/// Everything a campaign needs: the models, the scene, and its identity.
#[derive(Debug, Clone)]
pub struct Setup {
    /// The spec's nominal model (each unit is a draw around it).
    pub nominal: GyroModel,
    /// The unit-to-unit spread.
    pub spread: Spread,
    /// The model the compensator uses (the nominal, or a calibrated spec's).
    pub compensator: GyroModel,
    /// The scene every run simulates.
    pub scene: Scene,
    /// What identifies the campaign (settings, hashes).
    pub identity: Identity,
}

impl Setup {
    /// Check the settings against the scene; errors are the user's input (exit 1).
    pub fn new(
        nominal: GyroModel,
        spread: Spread,
        compensator: GyroModel,
        scene: Scene,
        identity: Identity,
    ) -> Result<Setup, String> {
        let id = &identity;
        if id.units == 0 {
            return Err("--units must be at least 1".into());
        }
        if id.runs_per_unit == 0 {
            return Err("--runs-per-unit must be at least 1".into());
        }
        if id.units.checked_mul(id.runs_per_unit).is_none() {
            return Err("--units × --runs-per-unit overflows".into());
        }
        if spread.has_thermal() && nominal.thermal.is_none() {
            return Err("the spread has thermal terms but the model has no thermal section".into());
        }
        let timing = sagnac_runtime::model::validate_scene(&nominal, &scene, Some(id.duration_s))
            .map_err(|e| format!("scene `{}`: {e}", scene.name))?;
        let end = timing.len as f64 * timing.dt;
        for &t in &id.at_s {
            let n = (t / timing.dt).round();
            if !(n >= 1.0 && n <= timing.len as f64) {
                return Err(format!(
                    "--at {t} s lies outside the run (one sample, {dt} s, .. {end} s); shorten it or set --duration",
                    dt = timing.dt
                ));
            }
        }
        let max_m = sagnac_runtime::analysis::max_m(
            sagnac_runtime::analysis::Kind::Oadev,
            timing.len as usize,
        );
        for &tau in &id.taus_s {
            let m = (tau / timing.dt).round();
            if !(m >= 1.0 && m <= max_m as f64) {
                return Err(format!(
                    "--tau {tau} s: OADEV needs 1 sample ≤ τ ≤ a third of the run ({} s here)",
                    max_m as f64 * timing.dt
                ));
            }
        }
        Ok(Setup {
            nominal,
            spread,
            compensator,
            scene,
            identity,
        })
    }

    /// Sample period, s.
    pub fn dt(&self) -> f64 {
        1.0 / self.scene.sample_rate_hz
    }

    /// Samples simulated before time `t` (θ at `t` sums that many).
    pub fn samples_at(&self, t: f64) -> usize {
        (t * self.scene.sample_rate_hz).round() as usize
    }

    /// The band grid: [`BAND_POINTS`] equally spaced times over the run, the last at its end.
    pub fn band_times(&self) -> Vec<f64> {
        let end = (self.identity.duration_s * self.scene.sample_rate_hz).round()
            / self.scene.sample_rate_hz;
        (1..=BAND_POINTS)
            .map(|j| end * j as f64 / BAND_POINTS as f64)
            .collect()
    }
}

/// One shard's rows, in run order, with what identifies them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShardResult {
    /// The campaign.
    pub identity: Identity,
    /// Which slice.
    pub shard: Shard,
    /// The band grid times, s.
    pub band_s: Vec<f64>,
    /// The rows of runs `shard.runs(total)`, in order.
    pub rows: Vec<Row>,
}

/// A whole campaign: every run's row, in run order.
#[derive(Debug, Clone, PartialEq)]
pub struct Campaign {
    /// The campaign.
    pub identity: Identity,
    /// The band grid times, s.
    pub band_s: Vec<f64>,
    /// All rows, run order.
    pub rows: Vec<Row>,
}

/// Run one shard on all cores (rayon); `progress` is called once per finished run.
pub fn run_shard(
    setup: &Setup,
    shard: Shard,
    progress: &(dyn Fn() + Sync),
) -> Result<ShardResult, String> {
    let id = &setup.identity;
    let (first, end) = shard.runs(id.total_runs());
    let r = id.runs_per_unit;
    // Order-preserving collect: the rows come back in run order whatever finishes first.
    let rows = (first..end)
        .into_par_iter()
        .map(|i| {
            let row = run_one(setup, i / r, i % r);
            progress();
            row
        })
        .collect::<Result<Vec<Row>, String>>()?;
    Ok(ShardResult {
        identity: id.clone(),
        shard,
        band_s: setup.band_times(),
        rows,
    })
}

/// Combine shards (any order) into the campaign; refuses shards of different campaigns, a
/// missing or repeated shard, or shards of different layouts.
pub fn merge(mut shards: Vec<ShardResult>) -> Result<Campaign, String> {
    let Some(first) = shards.first() else {
        return Err("no shard files to merge".into());
    };
    let (id, count) = (first.identity.clone(), first.shard.count);
    let (first_index, band_s) = (first.shard.index, first.band_s.clone());
    for s in &shards {
        if let Some(what) = id.differs(&s.identity) {
            return Err(format!(
                "shard {}/{} belongs to another campaign: its {what} differs from shard {}/{}'s; refusing to mix campaigns",
                s.shard.index, s.shard.count, first_index, count
            ));
        }
        if s.shard.count != count {
            return Err(format!(
                "shard {}/{} and shard {}/{} split the campaign differently; merge the shards of one layout",
                s.shard.index, s.shard.count, first_index, count
            ));
        }
    }
    shards.sort_by_key(|s| s.shard.index);
    if let Some(w) = shards
        .windows(2)
        .find(|w| w[0].shard.index == w[1].shard.index)
    {
        return Err(format!("shard {}/{count} is given twice", w[0].shard.index));
    }
    let have: std::collections::BTreeSet<u64> = shards.iter().map(|s| s.shard.index).collect();
    let missing: Vec<String> = (0..count)
        .filter(|i| !have.contains(i))
        .take(10)
        .map(|i| i.to_string())
        .collect();
    if !missing.is_empty() {
        return Err(format!(
            "shards missing of {count}: {}{}",
            missing.join(", "),
            if count - have.len() as u64 > 10 {
                ", …"
            } else {
                ""
            }
        ));
    }
    let total = id.total_runs();
    for s in &shards {
        let (a, b) = s.shard.runs(total);
        let expected = (a..b).map(|i| (i / id.runs_per_unit, i % id.runs_per_unit));
        if s.rows.len() as u64 != b - a || !s.rows.iter().map(|r| (r.unit, r.run)).eq(expected) {
            return Err(format!(
                "shard {}/{count} does not hold runs {a} .. {b} in order (a damaged shard file?)",
                s.shard.index
            ));
        }
    }
    let rows = shards.into_iter().flat_map(|s| s.rows).collect();
    Ok(Campaign {
        identity: id,
        band_s,
        rows,
    })
}

/// FNV-1a, 64 bit, of `parts` in order: an identity for equal inputs (not a security hash).
pub fn fnv1a(parts: &[&[u8]]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for p in parts {
        for &b in *p {
            h ^= u64::from(b);
            h = h.wrapping_mul(0x0000_0100_0000_01b3);
        }
        // Separate the parts, so ("ab", "c") and ("a", "bc") differ.
        h ^= 0xff;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    format!("{h:016x}")
}

#[cfg(test)]
mod tests;
