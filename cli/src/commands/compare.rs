//! `sagnac compare SPEC RECORDING --plot compare.svg`: the paper's Fig. 3 made quantitative.
//! The spec is simulated over a scene (same duration and rate as the recording, another seed);
//! recorded and simulated outputs (as rate, u/S0) are averaged over 1 s, 100 s and 15 min
//! and summarised side by side; both OADEV curves with confidence intervals go on one plot,
//! with a verdict per octave τ.
//!
//! Verdict: for the same process, `ln(s_rec²/s_sim²)` has variance ≈ `2/ν_rec + 2/ν_sim`
//! (χ² estimates with the Greenhall EDFs ν); a τ is "inside" when the ratio lies within the
//! two-sided interval at the requested level (95 % by default), "OUTSIDE" otherwise. With
//! octave τ the verdicts are nearly independent, so at 95 % about one in twenty is expected
//! outside by chance.

use std::path::PathBuf;

use crate::args::Gaps;
use crate::args::{DEG_H, OutputColumns};
use crate::error::{Error, Result};
use crate::io::columns::{load_columns_at_rate, load_columns_gapped};
use crate::io::stdout;
use crate::number::fmt4;
use crate::spec::{load_spec, not_an_input};
use crate::steps::comparison::{Plots, compare_rates, simulate_output};

/// `sagnac compare`'s arguments.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Recording: CSV or .npy with a time column (or --rate HZ) and the gyro output in volts (as \
`sagnac sim` writes; --output picks the column). Both outputs are compared as rate, u/S0 in deg/h.

Exit codes: 0 ok, 1 bad input, 2 usage, 3 I/O failure.")]
pub struct Args {
    /// The gyro spec to validate.
    spec: PathBuf,
    /// The recording (.csv or .npy).
    recording: PathBuf,
    /// Allan comparison plot (SVG).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Averaged outputs (1 s, 100 s, 15 min) of both, as the paper's Fig. 3 (SVG).
    #[arg(long)]
    series_plot: Option<PathBuf>,
    /// In the series plot, subtract each record's mean (the turn-on offset between two runs
    /// otherwise hides the shapes).
    #[arg(long)]
    remove_mean: bool,
    /// Scene of the spec to simulate (default: the first scene with a static rate).
    #[arg(long)]
    scene: Option<String>,
    /// Seed of the simulation (default: the scene's seed + 1, so a recording simulated from
    /// the same scene is not compared with its own noise).
    #[arg(long)]
    seed: Option<u64>,
    #[command(flatten)]
    columns: OutputColumns,
    /// Sample rate in Hz, for a recording without a time column (--time is then not read).
    #[arg(long, value_parser = crate::args::parse_rate)]
    rate: Option<f64>,
    /// Time gaps in the recording: `refuse` names the first; `skip` computes the recording's
    /// OADEV over the contiguous segments, leaving out the differences that straddle a gap.
    #[arg(long, value_enum, default_value_t = Gaps::Refuse)]
    gaps: Gaps,
    /// Two-sided level of the intervals and the verdict.
    #[arg(long, default_value_t = 0.95, value_parser = crate::args::parse_level)]
    ci: f64,
}

/// The scene to simulate: `--scene`, or the first with a static rate.
fn scene_name(args: &Args, ir: &sagnac_compiler::Ir) -> Result<String> {
    match &args.scene {
        Some(n) => Ok(n.clone()),
        None => ir
            .scenes
            .iter()
            .find(|s| matches!(s.rate, sagnac_compiler::ir::RateProfile::Static))
            .map(|s| s.name.clone())
            .ok_or_else(|| {
                Error::Input(format!(
                    "{} has no static scene; choose one with --scene",
                    args.spec.display()
                ))
            }),
    }
}

/// Simulate the spec like the recording and print the comparison; write the plots.
pub fn run(args: Args) -> Result<()> {
    let outs: Vec<&std::path::Path> = [&args.plot, &args.series_plot]
        .into_iter()
        .flatten()
        .map(|p| p.as_path())
        .collect();
    for p in &outs {
        not_an_input(p, &[&args.spec, &args.recording])?;
    }
    crate::spec::distinct_outputs(&outs)?;
    if !(args.ci > 0.0 && args.ci < 1.0) {
        return Err(Error::Usage(format!("--ci {} must lie in (0, 1)", args.ci)));
    }
    let (checked, _) = load_spec(&args.spec)?;
    let ir = &checked.ir;
    let model = ir.model();
    let name = scene_name(&args, ir)?;
    let wanted = [("output", &args.columns.output)];
    let data = match args.rate {
        Some(hz) => load_columns_at_rate(&args.recording, hz, &wanted)?,
        None => load_columns_gapped(&args.recording, &args.columns.time, &wanted, args.gaps)?,
    };
    let n = data.t.len();
    let duration = n as f64 * data.dt;
    let scene = ir
        .scene_with_duration(&name, duration)
        .ok_or_else(|| crate::spec::no_scene(&name, &args.spec, ir))?
        .map_err(Error::Input)?;
    let fs = 1.0 / data.dt;
    if ((scene.sample_rate_hz - fs) / fs).abs() > 1e-6 {
        return Err(Error::Input(format!(
            "the recording is sampled at {} Hz, scene `{name}` at {} Hz; compare at the same rate",
            fmt4(fs),
            fmt4(scene.sample_rate_hz)
        )));
    }
    let seed = args.seed.unwrap_or(scene.seed.wrapping_add(1));
    let s0 = model.scale_factor_v_per_rad_s;
    let mut sim = simulate_output(&model, &scene, seed, duration).map_err(Error::Input)?;
    sim.truncate(n);
    if sim.len() < n {
        return Err(Error::Io(
            "the simulation is shorter than the recording".into(),
        ));
    }
    let to_rate = |u: &f64| u / s0 * DEG_H;
    let rec: Vec<f64> = data.cols[0].iter().map(to_rate).collect();
    let sim: Vec<f64> = sim.iter().map(to_rate).collect();
    stdout::print(&format!(
        "# {} vs {} scene `{name}` (seed {seed}), {n} samples at {} Hz\n",
        args.recording.display(),
        args.spec.display(),
        fmt4(fs)
    ))?;
    let c = compare_rates(
        &rec,
        &data.gaps,
        &sim,
        data.dt,
        args.ci,
        ("recorded", "simulated"),
        Plots {
            allan: args.plot.as_deref(),
            series: args.series_plot.as_deref(),
            remove_mean: args.remove_mean,
        },
    )?;
    stdout::print(&c.text)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{parse, repo_spec, try_parse};

    #[test]
    fn the_default_scene_is_the_first_static_one() {
        let spec = repo_spec("vg910q.yaml");
        let checked = sagnac_compiler::compile_file(&spec).unwrap();
        let a = parse::<Args>(&["compare", "s.yaml", "r.csv", "--ci", "0.9"]);
        assert_eq!(a.ci, 0.9);
        assert_eq!(a.columns.output, crate::args::ColumnSel::Name("u_v".into()));
        assert_eq!(scene_name(&a, &checked.ir).unwrap(), "static_day");
        let b = parse::<Args>(&["compare", "s.yaml", "r.csv", "--scene", "x"]);
        assert_eq!(scene_name(&b, &checked.ir).unwrap(), "x");
    }

    #[test]
    fn levels_outside_0_1_are_usage_errors() {
        // Refused while the arguments are parsed (clap's usage error, exit 2), as `allan --ci`.
        let e = try_parse::<Args>(&["compare", "s.yaml", "r.csv", "--ci", "1.5"]).err();
        assert_eq!(e.map(|e| e.exit_code()), Some(2));
    }
}
