//! `sagnac mc SPEC --scene NAME --units U --runs-per-unit R --out DIR`: a Monte-Carlo campaign
//! over units (draws of `model.spread`) and runs (power-ons), on all cores; `--shard I/N` runs
//! one slice of it, and `sagnac mc merge DIR... --out DIR` combines the slices into exactly the
//! campaign one process writes. The engine is [`crate::campaign`]; this is its front-end.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use crate::args::{parse_time, parse_times};
use crate::campaign::{self, Settings, Setup, Shard};
use crate::error::{Error, Result};
use crate::spec;

/// `sagnac mc`'s arguments (a campaign), or `sagnac mc merge`.
#[derive(clap::Args, Debug)]
#[command(
    args_conflicts_with_subcommands = true,
    subcommand_negates_reqs = true,
    after_help = "\
Examples:
  sagnac mc spec/vg910q.yaml --scene static_day --duration 1h --units 100 --runs-per-unit 10 \\
      --at 60s,10min,1h --out mc/nominal
  sagnac mc spec/vg910q.yaml --scene static_day --duration 1h --units 100 --runs-per-unit 10 \\
      --compensate-with cal.yaml --out mc/calibrated
  # on a cluster: 64 independent processes, then one merge
  sagnac mc spec/vg910q.yaml --scene static_day --units 1000 --shard $SLURM_ARRAY_TASK_ID/64 --out shards/
  sagnac mc merge shards/ --out mc/

Writes DIR/runs.csv and DIR/runs.parquet (one row per run), DIR/summary.json (percentiles \
5/50/95/99 with 95 % intervals, means with Monte-Carlo standard errors, θ(t) bands) and \
DIR/theta_bands.svg; with --shard only DIR/shard-IIIII-of-NNNNN.json. Results depend only on \
the spec, the settings and --seed: not on threads (RAYON_NUM_THREADS), shards or timing.

Exit codes: 0 ok, 1 bad input (spec, settings, shards of different campaigns), 2 usage, 3 I/O."
)]
pub struct Args {
    /// `merge`: combine shard files.
    #[command(subcommand)]
    merge: Option<Sub>,
    /// The gyro spec (YAML); its `model.spread` states the unit-to-unit spread.
    #[arg(required = true)]
    spec: Option<PathBuf>,
    /// Scene every run simulates (one of the spec's `scenes`).
    #[arg(long, required = true)]
    scene: Option<String>,
    /// Units: independent draws of the spread (≥ 1).
    #[arg(long, required = true)]
    units: Option<u64>,
    /// Runs (power-ons: turn-on draws and noise) per unit (≥ 1).
    #[arg(long, default_value_t = 1)]
    runs_per_unit: u64,
    /// Output folder.
    #[arg(long, required = true)]
    out: Option<PathBuf>,
    /// Compensate with this (calibrated) spec instead of the nominal one: the realistic case,
    /// where the compensator does not know the unit.
    #[arg(long)]
    compensate_with: Option<PathBuf>,
    /// Times at which θ is recorded, e.g. `60s,10min,1h` (default: the end of the run).
    #[arg(long)]
    at: Option<String>,
    /// OADEV τ of the compensated rate error, e.g. `1s,100s` (default: those of 1 s and
    /// 100 s that fit the run).
    #[arg(long)]
    tau: Option<String>,
    /// Run duration, e.g. `1h` (default: the scene's).
    #[arg(long)]
    duration: Option<String>,
    /// Campaign seed (default: the scene's); run k of unit u draws from streams named
    /// (seed, u, k).
    #[arg(long)]
    seed: Option<u64>,
    /// Run only slice I of N (0 ≤ I < N) and write its shard file.
    #[arg(long)]
    shard: Option<String>,
    /// Length of the compensator's causal Ṫ window, s.
    #[arg(long, default_value_t = 120)]
    tdot_window: usize,
}

/// `sagnac mc merge`.
#[derive(clap::Subcommand, Debug)]
enum Sub {
    /// Combine shard files (folders or files) into the campaign's files.
    Merge(MergeArgs),
}

#[derive(clap::Args, Debug)]
struct MergeArgs {
    /// Folders holding `shard-*.json` files, or shard files.
    #[arg(required = true)]
    shards: Vec<PathBuf>,
    /// Output folder.
    #[arg(long)]
    out: PathBuf,
}

/// Run the campaign, a shard, or a merge.
pub fn run(args: Args) -> Result<()> {
    if let Some(Sub::Merge(m)) = args.merge {
        return merge(m);
    }
    let need = |what: &str| Error::Usage(format!("sagnac mc needs {what}"));
    let spec_path = args.spec.clone().ok_or_else(|| need("SPEC"))?;
    let out = args.out.clone().ok_or_else(|| need("--out"))?;
    let shard = match &args.shard {
        Some(s) => Shard::parse(s).map_err(Error::Input)?,
        None => Shard::WHOLE,
    };
    let mut inputs: Vec<&Path> = vec![&spec_path];
    inputs.extend(args.compensate_with.as_deref());
    let outputs: Vec<PathBuf> = if args.shard.is_some() {
        vec![out.join(campaign::shard_file_name(shard))]
    } else {
        campaign::CAMPAIGN_FILES
            .iter()
            .map(|f| out.join(f))
            .collect()
    };
    for o in &outputs {
        spec::not_an_input(o, &inputs)?;
    }
    let setup = setup(&args, &spec_path)?;
    let (first, end) = shard.runs(setup.identity.total_runs());
    let bar = progress(end - first);
    let result = campaign::run_shard(&setup, shard, &|| bar.inc(1)).map_err(Error::Input)?;
    bar.finish_and_clear();
    if args.shard.is_some() {
        let path = campaign::write_shard(&out, &result).map_err(Error::Io)?;
        println!(
            "shard {}/{}: runs {first} .. {end} of {} → {}",
            shard.index,
            shard.count,
            setup.identity.total_runs(),
            path.display()
        );
        return Ok(());
    }
    let c = campaign::merge(vec![result]).map_err(Error::Input)?;
    finish(&out, &c)
}

fn progress(n: u64) -> indicatif::ProgressBar {
    if std::io::stderr().is_terminal() {
        indicatif::ProgressBar::new(n)
    } else {
        indicatif::ProgressBar::hidden()
    }
}

fn setup(args: &Args, spec_path: &Path) -> Result<Setup> {
    let (checked, _) = spec::load_spec(spec_path)?;
    let compensator = match &args.compensate_with {
        Some(cal) => Some(spec::load_spec(cal)?.0),
        None => None,
    };
    let times = |flag: &str, v: &Option<String>| {
        v.as_deref()
            .map(|t| parse_times(flag, t))
            .transpose()
            .map_err(Error::Input)
    };
    let settings = Settings {
        scene: args.scene.clone().unwrap_or_default(),
        units: args.units.unwrap_or(0),
        runs_per_unit: args.runs_per_unit,
        at_s: times("--at", &args.at)?,
        taus_s: times("--tau", &args.tau)?,
        duration_s: args
            .duration
            .as_deref()
            .map(|d| parse_time("--duration", d))
            .transpose()
            .map_err(Error::Input)?,
        seed: args.seed,
        tdot_window_s: args.tdot_window,
    };
    campaign::setup(spec_path, &checked, compensator.as_ref(), &settings)
}

/// The shard files named by `paths` (folders: their `shard-*.json`, sorted).
fn shard_files(paths: &[PathBuf]) -> Result<Vec<PathBuf>> {
    let mut out = Vec::new();
    for p in paths {
        if p.is_dir() {
            let rd = std::fs::read_dir(p)
                .map_err(|e| Error::Io(format!("reading {}: {e}", p.display())))?;
            let mut found: Vec<PathBuf> = rd
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| {
                    let n = spec::file_name(f);
                    n.starts_with("shard-") && n.ends_with(".json")
                })
                .collect();
            if found.is_empty() {
                return Err(Error::Input(format!(
                    "{}: no shard files (shard-*.json) in this folder",
                    p.display()
                )));
            }
            found.sort();
            out.extend(found);
        } else {
            out.push(p.clone());
        }
    }
    Ok(out)
}

fn merge(m: MergeArgs) -> Result<()> {
    let files = shard_files(&m.shards)?;
    let shards = files
        .iter()
        .map(|f| campaign::read_shard(f).map_err(Error::Input))
        .collect::<Result<Vec<_>>>()?;
    let c = campaign::merge(shards).map_err(Error::Input)?;
    finish(&m.out, &c)
}

/// Write the campaign's files and print the headline: |θ| percentiles at each `--at`.
fn finish(out: &Path, c: &campaign::Campaign) -> Result<()> {
    let paths = campaign::write_campaign(out, c).map_err(Error::Io)?;
    let s = campaign::summary(c);
    println!(
        "{} runs ({} units × {}) of `{}` in {}:",
        s.runs, c.identity.units, c.identity.runs_per_unit, c.identity.scene, c.identity.spec
    );
    for m in s
        .metrics
        .iter()
        .filter(|m| m.name.starts_with("abs_theta_"))
    {
        let p: Vec<String> = m
            .percentiles
            .iter()
            .map(|p| format!("p{} {}", p.p, crate::number::fmt4(p.value)))
            .collect();
        println!(
            "  |θ| at {}: {} deg",
            &m.name["abs_theta_".len()..m.name.len() - 4],
            p.join(", ")
        );
    }
    for p in paths {
        println!("  wrote {}", p.display());
    }
    Ok(())
}
