//! `sagnac identify`: the noise model of a static recording (or of someone's Allan curve,
//! `--from-allan`): which terms the data support (stepwise BIC), their values with honest 95 %
//! intervals, a goodness-of-fit gate, per-axis tables or one pooled model, CSV and SVG output,
//! and the identified noise written into a spec (docs/identification.md).

use std::path::{Path, PathBuf};

use sagnac_compiler::emit;
use sagnac_compiler::writeback::from_analysis::{bi_is_map, spec_noise};
use sagnac_runtime::analysis::{self, AllanPoint, Component, FitPoint, Kind, NoiseFit};

use crate::args::{DEG, parse_level, parse_rate, parse_scale};
use crate::error::{Error, Result, writing};
use crate::io::curve::{CurveOptions, read_curve};
use crate::io::recording::{ColumnSel, Gaps, ReadOptions, load_theta};
use crate::io::{atomic, plot, stdout};
use crate::number::fmt4;
use crate::spec::{file_name, load_spec, not_an_input};
use crate::steps::noise::{FitWindow, identify_with_points, report};

/// `--format`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// The term tables.
    Table,
    /// `tau,dev,dev_lo,dev_hi,model` per τ (an `axis` column first with several axes).
    Csv,
}

/// `sagnac identify`'s arguments.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Examples:
  sagnac identify static.csv --rate 100 --column gyro_x
  sagnac identify static.csv --rate 100 --column gyro_x,gyro_y,gyro_z --pool
  sagnac identify --from-allan ln200_av_Gyro_X.csv --unit rad/s
  sagnac identify static.csv --column gyro_x --format csv > fit.csv
  sagnac identify static.csv --spec s.yaml --out s2.yaml --plot fit.svg

Input: the rate column in deg/s (after --scale), or the output in volts with --volts; CSV with \
a header or one number per line, or .npy. --from-allan reads a curve instead: columns tau_s and \
adev (or avar), optional dev_lo/dev_hi (or lci/uci) read as the source's ~95 % interval; \
without an interval give --samples or --duration for EDF weights, or the uncertainties are \
relative only.

Method: terms Q, N, B (flat floor over a fitted window), K, R, first-order Gauss-Markov \
terms and one narrow-band rate component (NB: a damped-cosine autocovariance, f0 and Tc \
fitted, for a resonance or aliased vibration line at the first octaves) enter by BIC on the log-domain chi2; a term is identified only when its 95 % interval \
excludes 0, otherwise an upper bound is given. A fit with p < 0.01 is reported as poor, its \
standard errors are inflated by sqrt(chi2_red), and --out refuses to write it without --force \
(the exit code stays 0).

With --spec and --out the fitted terms replace the spec's noise section, gauss_markov list \
included; comments and everything else are kept. NB has no spec term and is not written \
(a note says so).

Exit codes: 0 ok, 1 bad input, 2 usage, 3 I/O failure.")]
pub struct Args {
    /// Static recording: .csv or .npy (or use --from-allan).
    #[arg(required_unless_present = "from_allan", conflicts_with = "from_allan")]
    recording: Option<PathBuf>,
    /// Fit an Allan curve CSV instead of a recording.
    #[arg(long, value_name = "CURVE.csv")]
    from_allan: Option<PathBuf>,
    /// Column(s) to analyse, comma-separated: CSV header names or 0-based indices.
    #[arg(long, value_delimiter = ',')]
    column: Vec<ColumnSel>,
    /// Sample rate in Hz (default: from the t_s column).
    #[arg(long, value_parser = parse_rate)]
    rate: Option<f64>,
    /// Multiply every sample by X first (a number or a fraction such as 1/0.007).
    #[arg(long, default_value = "1", value_parser = parse_scale)]
    scale: f64,
    /// Time gaps: `refuse` names the first; `skip` computes every deviation over the
    /// contiguous segments (see `sagnac allan --help`).
    #[arg(long, value_enum, default_value_t = Gaps::Refuse, conflicts_with = "from_allan")]
    gaps: Gaps,
    /// The column is the gyro output in volts: divide by the spec's scale factor.
    #[arg(long, requires = "spec", conflicts_with = "from_allan")]
    volts: bool,
    /// Fit only τ ≥ S seconds.
    #[arg(long, value_name = "S")]
    tau_min: Option<f64>,
    /// Fit only τ ≤ S seconds.
    #[arg(long, value_name = "S")]
    tau_max: Option<f64>,
    /// Fit exactly these terms instead of selecting them: q,n,b,k,r,gm (repeatable),
    /// qf (Q low-passed), nb (narrow band).
    #[arg(long, value_delimiter = ',', value_parser = parse_term)]
    terms: Vec<Component>,
    /// --from-allan: τ column name.
    #[arg(long, requires = "from_allan")]
    tau_column: Option<ColumnSel>,
    /// --from-allan: deviation column (a name containing "var" is read as a variance).
    #[arg(long, requires = "from_allan")]
    dev_column: Option<ColumnSel>,
    /// --from-allan: samples of the recording (EDF weights; with --rate for its length).
    #[arg(long, requires = "from_allan", conflicts_with = "duration")]
    samples: Option<u64>,
    /// --from-allan: length of the recording in seconds (EDF weights).
    #[arg(long, requires = "from_allan")]
    duration: Option<f64>,
    /// --from-allan: unit of the curve's deviations (any rate unit of the spec language).
    #[arg(long, default_value = "deg/s", requires = "from_allan")]
    unit: String,
    /// Fit one model to all columns and test whether the axes differ.
    #[arg(long)]
    pool: bool,
    /// Output on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Confidence level of the CSV intervals of a recording (default 0.95).
    #[arg(long, default_value_t = 0.95, value_parser = parse_level)]
    ci: f64,
    /// Write an SVG plot: the curve with its interval bars, one line per term and the sum.
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Spec to write the identified noise into (with --out).
    #[arg(long)]
    spec: Option<PathBuf>,
    /// Write the spec with the identified noise here.
    #[arg(long, requires = "spec")]
    out: Option<PathBuf>,
    /// Write --out even when the fit is poor.
    #[arg(long)]
    force: bool,
    /// Worker threads (0 = all cores); results do not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
}

fn parse_term(s: &str) -> std::result::Result<Component, String> {
    Ok(match s.trim().to_ascii_lowercase().as_str() {
        "q" => Component::Q,
        "qf" => Component::Qf(1.0),
        "n" => Component::N,
        "b" => Component::B(Some((1.0, 2.0))),
        "bflat" => Component::B(None),
        "k" => Component::K,
        "r" => Component::R,
        "gm" => Component::Gm(1.0),
        "nb" => Component::Nb(1.0, 1.0),
        o => {
            return Err(format!(
                "unknown term `{o}` (q, qf, n, b, bflat, k, r, gm, nb)"
            ));
        }
    })
}

/// One analysed axis: its points for display/CSV, the fit points, and the fit.
struct Axis {
    name: String,
    header: String,
    shown: Vec<AllanPoint>,
    fit_points: Vec<FitPoint>,
    dt: Option<f64>,
    fit: NoiseFit,
}

fn window(args: &Args) -> FitWindow {
    FitWindow {
        tau_min: args.tau_min,
        tau_max: args.tau_max,
        forced: (!args.terms.is_empty()).then(|| args.terms.clone()),
    }
}

/// The curve's deviation unit → deg/s, through the spec language's unit table.
fn unit_factor(unit: &str) -> Result<f64> {
    let u = sagnac_compiler::expr::parse_unit(unit)
        .map_err(|e| Error::Usage(format!("--unit {unit}: {e}")))?;
    let d = sagnac_compiler::expr::parse_unit("deg/s").map_err(|e| Error::Io(e.to_string()))?;
    if u.dim() != d.dim() {
        return Err(Error::Usage(format!(
            "--unit {unit} is not an angular rate"
        )));
    }
    Ok(u.to_si(1.0) / d.to_si(1.0))
}

fn curve_axis(args: &Args, path: &Path) -> Result<Vec<Axis>> {
    let shown = path.display().to_string();
    let duration = match (args.duration, args.samples) {
        (Some(d), _) => Some(d),
        (None, Some(n)) => args.rate.map(|r| n as f64 / r),
        _ => None,
    };
    if args.samples.is_some() && duration.is_none() {
        return Err(Error::Usage(
            "--samples needs --rate (or give --duration)".into(),
        ));
    }
    let c = read_curve(
        path,
        &CurveOptions {
            tau_column: args.tau_column.clone(),
            dev_column: args.dev_column.clone(),
            to_deg_s: args.scale * unit_factor(&args.unit)?,
            duration,
        },
    )?;
    let dt = args.rate.map(|r| 1.0 / r);
    // The points' correlation needs the record: its sample interval and length.
    let samples = duration
        .zip(args.rate)
        .map(|(d, r)| (d * r).round() as usize);
    let fit = window(args)
        .identify(c.fit.clone(), Kind::Oadev, dt, samples)
        .map_err(|e| Error::Input(format!("{shown}: {e}")))?;
    let shown_pts = c
        .points
        .iter()
        .zip(&c.fit)
        .map(|(p, f)| AllanPoint {
            tau: p.tau,
            m: 0,
            n: 0,
            var: p.dev * p.dev,
            dev: p.dev,
            dev_lo: p.interval.map_or(f64::NAN, |i| i.0),
            dev_hi: p.interval.map_or(f64::NAN, |i| i.1),
            edf: f.edf,
            alpha: 0,
        })
        .collect();
    let mut header = format!(
        "{shown} [{}], Allan curve of {} points, input taken as deg/s (after --unit {})",
        c.column,
        c.points.len(),
        args.unit
    );
    if c.relative_only {
        header.push_str("; no interval and no record length: equal relative weights, uncertainties relative only");
    }
    Ok(vec![Axis {
        name: c.column,
        header,
        shown: shown_pts,
        fit_points: c.fit,
        dt,
        fit,
    }])
}

fn recording_axes(args: &Args, path: &Path, s0: Option<f64>) -> Result<Vec<Axis>> {
    let shown = path.display().to_string();
    let scale = if args.volts {
        let s0 = s0.ok_or_else(|| Error::Usage("--volts needs --spec".into()))?;
        args.scale / (s0 * (1.0 / DEG))
    } else {
        args.scale
    };
    let cols: Vec<Option<ColumnSel>> = if args.column.is_empty() {
        vec![None]
    } else {
        args.column.iter().cloned().map(Some).collect()
    };
    let mut out = Vec::new();
    for col in cols {
        let rec = load_theta(
            path,
            &ReadOptions {
                column: col,
                rate: args.rate,
                scale,
                gaps: args.gaps,
            },
        )?;
        let input = |e: String| Error::Input(format!("{shown} [{}]: {e}", rec.column));
        let (fit, pts) = identify_with_points(&rec.theta, args.threads, &window(args), args.ci)
            .map_err(input)?;
        let n = rec.theta.len_rate();
        let fit_points = window(args).keep(analysis::fit_points(&pts, n));
        let shown_pts = pts.into_iter().filter(|p| 4 * p.m <= n).collect();
        out.push(Axis {
            header: format!(
                "{shown} [{}], {} samples at {} Hz, OADEV, input taken as deg/s",
                rec.column,
                rec.samples,
                fmt4(1.0 / rec.dt)
            ),
            name: rec.column,
            shown: shown_pts,
            fit_points,
            dt: Some(rec.dt),
            fit,
        });
    }
    Ok(out)
}

/// One model for all axes, and the likelihood-ratio test of "same model": χ²_pooled −
/// Σ χ²_axis (each axis refitted with the pooled structure) against χ² with (A−1)·p dof.
fn pooled(args: &Args, axes: &[Axis]) -> Result<(NoiseFit, String)> {
    let all: Vec<FitPoint> = axes.iter().flat_map(|a| a.fit_points.clone()).collect();
    let dt = axes[0].dt;
    let w = FitWindow {
        tau_min: None,
        tau_max: None,
        forced: window(args).forced,
    };
    let err = |e: analysis::AnalysisError| Error::Input(format!("pooled fit: {e}"));
    // Points of several records: their correlation within an axis is left out of the pooled χ².
    let pool = w.identify(all, Kind::Oadev, dt, None).map_err(err)?;
    let structure: Vec<Component> = pool.components().into_iter().map(|c| c.0).collect();
    let same = FitWindow {
        tau_min: None,
        tau_max: None,
        forced: Some(structure.clone()),
    };
    let mut sum = 0.0;
    for a in axes {
        sum += same
            .identify(a.fit_points.clone(), Kind::Oadev, dt, None)
            .map_err(err)?
            .chi2;
    }
    let p_count = pool.points as f64 - pool.dof;
    let dof = (axes.len() as f64 - 1.0) * p_count;
    let stat = (pool.chi2 - sum).max(0.0);
    let p = 1.0 - analysis::chi2_cdf(dof, stat);
    let verdict = if p < 0.05 {
        "the axes differ: fit them separately"
    } else {
        "the axes are consistent with one model"
    };
    Ok((
        pool,
        format!(
            "# pooled over {} axes: likelihood-ratio chi2 {:.2} on {} dof, p = {:.3}: {verdict}\n",
            axes.len(),
            stat,
            dof,
            p
        ),
    ))
}

fn csv(axes: &[Axis], pool: Option<&NoiseFit>) -> String {
    let many = axes.len() > 1;
    let mut s = String::from(if many { "axis," } else { "" });
    s.push_str("tau,dev,dev_lo,dev_hi,model\n");
    let num = |v: f64| {
        if v.is_finite() {
            format!("{v:e}")
        } else {
            String::new()
        }
    };
    for a in axes {
        let f = pool.unwrap_or(&a.fit);
        for p in &a.shown {
            if many {
                s.push_str(&a.name);
                s.push(',');
            }
            s.push_str(&format!(
                "{},{},{},{},{}\n",
                num(p.tau),
                num(p.dev),
                num(p.dev_lo),
                num(p.dev_hi),
                num(f.avar(p.tau).sqrt())
            ));
        }
    }
    s
}

fn write_spec(spec: &Path, src: &str, fit: &NoiseFit, out: &Path, source: &str) -> Result<()> {
    let note = format!("identified by sagnac identify from {source}");
    let edits = emit::noise_edits(&spec_noise(fit), bi_is_map(src), &note);
    let base = spec.parent().unwrap_or(Path::new(""));
    let shown = spec.display().to_string();
    let text = emit::apply(&shown, src, base, &edits).map_err(Error::Io)?;
    // Relative CSV paths must still find their files from where the spec is written.
    let out_dir = out.parent().unwrap_or(Path::new(""));
    let text = emit::rebase_files(&shown, &text, base, out_dir).map_err(Error::Io)?;
    atomic::write(out, text.as_bytes()).map_err(|e| writing(out, e))
}

/// Identify; print the tables or the CSV; plot; write the spec with `--out`.
pub fn run(args: Args) -> Result<()> {
    let input_path = args
        .recording
        .clone()
        .or_else(|| args.from_allan.clone())
        .ok_or_else(|| Error::Usage("give a recording or --from-allan CURVE.csv".into()))?;
    if let Some(out) = &args.out {
        let mut inputs: Vec<&Path> = vec![&input_path];
        if let Some(s) = &args.spec {
            inputs.push(s);
        }
        not_an_input(out, &inputs)?;
    }
    for (name, v) in [("--tau-min", args.tau_min), ("--tau-max", args.tau_max)] {
        if v.is_some_and(|t| !(t > 0.0 && t.is_finite())) {
            return Err(Error::Usage(format!(
                "{name} must be a positive number of seconds"
            )));
        }
    }
    let spec = match &args.spec {
        Some(p) => Some(load_spec(p)?),
        None => None,
    };
    let s0 = spec
        .as_ref()
        .map(|(c, _)| c.ir.model().scale_factor_v_per_rad_s);
    let axes = if args.from_allan.is_some() {
        curve_axis(&args, &input_path)?
    } else {
        recording_axes(&args, &input_path, s0)?
    };
    if args.out.is_some() && axes.len() > 1 && !args.pool {
        return Err(Error::Usage(
            "--out with several columns needs --pool (one model)".into(),
        ));
    }
    let pool = if args.pool && axes.len() > 1 {
        Some(pooled(&args, &axes)?)
    } else {
        None
    };
    let mut text = String::new();
    match args.format {
        Format::Csv => text = csv(&axes, pool.as_ref().map(|p| &p.0)),
        Format::Table => {
            for a in &axes {
                text.push_str(&report(&a.header, &a.fit));
                text.push('\n');
            }
            if let Some((f, line)) = &pool {
                text.push_str(&report("pooled model", f));
                text.push_str(line);
            }
        }
    }
    stdout::print(&text)?;
    let chosen = pool.as_ref().map_or(&axes[0].fit, |p| &p.0);
    if let Some(path) = &args.plot {
        let svg = plot::allan_svg(
            &axes[0].shown,
            Some(chosen),
            &format!("noise identification: {}", axes[0].name),
            "Allan deviation [input units]",
            "OADEV",
        )
        .map_err(Error::Io)?;
        atomic::write(path, svg.as_bytes()).map_err(|e| writing(path, e))?;
    }
    if let (Some(out), Some((_, src)), Some(spec_path)) = (&args.out, &spec, &args.spec) {
        if chosen.poor_fit.is_some() && !args.force {
            eprintln!(
                "not writing {}: the fit is poor (p = {:.3}); --force writes it anyway",
                out.display(),
                chosen.p_value
            );
            return Ok(());
        }
        write_spec(spec_path, src, chosen, out, &file_name(&input_path))?;
        stdout::print(&format!("wrote {}\n", out.display()))?;
        if let Some(b) = &chosen.nb {
            eprintln!(
                "note: the narrow-band component (f0 {:.4} Hz) is not in {}: the spec language has no narrow-band noise term",
                b.f0,
                out.display()
            );
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{parse, try_parse};

    #[test]
    fn arguments() {
        let a = parse::<Args>(&["identify", "r.csv", "--rate", "100", "--column", "x,y"]);
        assert_eq!(a.column.len(), 2);
        assert!(try_parse::<Args>(&["identify", "r.csv", "--volts"]).is_err());
        assert!(try_parse::<Args>(&["identify"]).is_err());
        let c = parse::<Args>(&["identify", "--from-allan", "c.csv", "--terms", "n,gm,gm"]);
        assert_eq!(c.terms.len(), 3);
        assert!(try_parse::<Args>(&["identify", "r.csv", "--terms", "x"]).is_err());
        assert!((unit_factor("deg/h").unwrap() - 1.0 / 3600.0).abs() < 1e-15);
        assert_eq!(unit_factor("V").unwrap_err().exit_code(), 2);
    }
}
