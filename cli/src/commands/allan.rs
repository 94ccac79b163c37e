//! `sagnac allan`: Allan-type deviations of a recording with confidence intervals, an
//! optional noise fit (Q, N, B, K, R) and an SVG plot.

use std::fmt::Write as _;
use std::path::PathBuf;

use sagnac_runtime::analysis::{self, AllanPoint, Kind, NoiseFit, NoiseSpec, ONE_SIGMA, TauSet};
use serde::Serialize;

use crate::args::{SampledColumn, parse_level, parse_taus};
use crate::error::{Error, Result, writing};
use crate::io::recording::{Loaded, ReadOptions, load_theta};
use crate::io::{atomic, plot, stdout};
use crate::spec::file_name;
use crate::steps::noise::{self, fit_table};

/// `--kind`: the estimator.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum KindArg {
    /// Overlapping Allan deviation.
    Oadev,
    /// Allan deviation (non-overlapping).
    Adev,
    /// Modified Allan deviation.
    Mdev,
    /// Overlapping Hadamard deviation.
    Ohdev,
    /// Total deviation.
    Totdev,
}

impl From<KindArg> for Kind {
    fn from(k: KindArg) -> Kind {
        match k {
            KindArg::Oadev => Kind::Oadev,
            KindArg::Adev => Kind::Adev,
            KindArg::Mdev => Kind::Mdev,
            KindArg::Ohdev => Kind::Ohdev,
            KindArg::Totdev => Kind::Totdev,
        }
    }
}

/// `--format`: what goes to stdout.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// A fixed-width table with a header line.
    Table,
    /// `tau,m,n,dev,dev_lo,dev_hi`.
    Csv,
    /// One JSON object (points and fit).
    Json,
}

/// `sagnac allan`'s arguments.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Units: the deviations are in the input's units after --scale; the fit table assumes the \
input (after --scale) is a rate in deg/s and prints Q in arcsec, N in deg/√h, B in deg/h, \
K in deg/h/√h and R in deg/h². Convert a volt output with --scale 1/S0 (e.g. --scale 1/0.007 \
for 7 mV per deg/s).

Input: CSV with a header (a column named t_s gives the rate) or one number per line, `#` lines \
skipped; or .npy (1-D, or 2-D with one row per sample, column 0 taken as t_s when --rate is \
absent; f64, f32 or integer — integers take the exact i64 path). NaN and inf are errors naming \
the sample; a time gap is one too, unless --gaps skip analyses the segments between gaps:

  sagnac allan day.csv --gaps skip --format csv

Exit codes: 0 ok, 1 bad input, 2 usage, 3 I/O failure.")]
pub struct Args {
    /// Recording: .csv or .npy.
    file: PathBuf,
    #[command(flatten)]
    sampled: SampledColumn,
    /// Estimator.
    #[arg(long, value_enum, default_value_t = KindArg::Oadev)]
    kind: KindArg,
    /// τ set: octave, decade (1, 2, 4, 10, 20, 40 …), all, or a comma-separated list of τ in
    /// seconds (each rounded to a whole number of samples).
    #[arg(long, default_value = "octave", value_parser = parse_taus)]
    taus: TauSet,
    /// Output format on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    format: Format,
    /// Write a log-log SVG plot of the deviation with confidence bars (and the fit with --fit).
    #[arg(long, value_name = "FILE.svg")]
    plot: Option<PathBuf>,
    /// Unit of the input after --scale, for the plot's y axis (e.g. deg/h; a label only).
    #[arg(long, default_value = "input units")]
    unit: String,
    /// Identify the noise model (Q, N, B, K, R and Gauss–Markov terms, τ ≤ T/4; see
    /// `sagnac identify` and docs/identification.md) and use its dominant noise type for the
    /// confidence intervals.
    #[arg(long)]
    fit: bool,
    /// With --fit: fit only τ ≥ S seconds (the table and plot still show every τ).
    #[arg(long, value_name = "S", requires = "fit")]
    tau_min: Option<f64>,
    /// With --fit: fit only τ ≤ S seconds.
    #[arg(long, value_name = "S", requires = "fit")]
    tau_max: Option<f64>,
    /// Two-sided confidence level of the intervals (default 1σ = 0.6827).
    #[arg(long, default_value_t = ONE_SIGMA, value_parser = parse_level)]
    ci: f64,
    /// TOTDEV: apply the SP 1065 bias correction for the identified noise type.
    #[arg(long)]
    totdev_bias: bool,
    /// OADEV/OHDEV: evaluate the difference every m/S samples only (e.g. 8: ~5x faster on long
    /// records, EDF from Greenhall–Riley for the stride, ≥ 98 % of the full EDF).
    #[arg(long, value_name = "S")]
    stride: Option<usize>,
    /// Worker threads (0 = all cores); the results do not depend on it.
    #[arg(long, default_value_t = 0)]
    threads: usize,
    /// Run a τ set even when it is estimated to take more than a minute (refused otherwise).
    #[arg(long)]
    force: bool,
}

/// What the analysis found: the displayed points and the fit (with `--fit`).
struct Analysis {
    points: Vec<AllanPoint>,
    fit: Option<NoiseFit>,
}

/// `--taus` as averaging factors, with the time estimate and its refusal for every τ set
/// (`--force` skips it; `all` under `--force` is every m up to the estimator's limit). τ is
/// bounded by the longest segment of a gapped record.
fn resolve(
    args: &Args,
    theta: &analysis::Theta,
    kind: Kind,
) -> Result<Vec<usize>, analysis::AnalysisError> {
    let n_rate = theta.len_rate();
    let longest = theta.longest_segment();
    let set = match (&args.taus, args.force) {
        (TauSet::All, true) => TauSet::Factors((1..=analysis::max_m(kind, longest)).collect()),
        (s, _) => s.clone(),
    };
    let ms = analysis::resolve_taus_for(&set, theta, kind)?;
    if !args.force {
        analysis::check_time(kind, n_rate, &ms)?;
    }
    Ok(ms)
}

/// The deviations at `--taus` with intervals; with `--fit`, the two-round fit on octave τ and
/// the intervals from the fitted model's noise types.
fn analyse(args: &Args, rec: &Loaded) -> Result<Analysis> {
    let shown = args.file.display().to_string();
    let input = |e: analysis::AnalysisError| match e {
        analysis::AnalysisError::TooSlow { .. } => {
            Error::Input(format!("{shown}: {e}, or --force to run it anyway"))
        }
        e => Error::Input(format!("{shown}: {e}")),
    };
    let kind: Kind = args.kind.into();
    let n_rate = rec.theta.len_rate();
    let ms = resolve(args, &rec.theta, kind).map_err(input)?;
    let compute = |ms: &[usize]| match args.stride {
        Some(s) => analysis::deviations_strided(&rec.theta, kind, ms, args.threads, s),
        None => analysis::deviations(&rec.theta, kind, ms, args.threads),
    };
    // EDF, interval and bias correction; with --stride the EDF of the strided estimator.
    let finish = |raw: &[analysis::RawPoint], alphas: &[i32], bias: bool| {
        let mut pts =
            analysis::finish_points(raw, alphas, kind, &rec.theta, args.ci, bias).map_err(input)?;
        if let Some(s) = args.stride {
            for p in &mut pts {
                p.edf = analysis::edf_strided(kind, p.alpha, p.m, n_rate, s);
                let (lo, hi) = analysis::ci_factors(p.edf, 1.0 - args.ci);
                p.dev_lo = p.dev * lo;
                p.dev_hi = p.dev * hi;
            }
        }
        Ok::<_, Error>(pts)
    };
    let raw = compute(&ms).map_err(input)?;
    let auto = analysis::noise_alphas(&rec.theta, &raw, &NoiseSpec::Auto);
    let points = finish(&raw, &auto, args.totdev_bias)?;
    if !args.fit {
        return Ok(Analysis { points, fit: None });
    }
    // Fit on octave-spaced points with m ≤ N/4, whatever τ set is displayed.
    let fit_ms = analysis::resolve_taus_for(&TauSet::Octave, &rec.theta, kind).map_err(input)?;
    let fit_raw = if fit_ms == ms {
        raw.clone()
    } else {
        compute(&fit_ms).map_err(input)?
    };
    let window = noise::FitWindow {
        tau_min: args.tau_min,
        tau_max: args.tau_max,
        forced: None,
    };
    let f = window.two_rounds(
        &rec.theta,
        &fit_raw,
        kind,
        |raw, alphas| finish(raw, alphas, false),
        input,
    )?;
    let alphas = analysis::noise_alphas(&rec.theta, &raw, &NoiseSpec::Model(Box::new(f.clone())));
    Ok(Analysis {
        points: finish(&raw, &alphas, args.totdev_bias)?,
        fit: Some(f),
    })
}

/// Analyse the recording; print the result, write the plot.
pub fn run(args: Args) -> Result<()> {
    let mut rec = load_theta(
        &args.file,
        &ReadOptions {
            column: args.sampled.column.clone(),
            rate: args.sampled.rate,
            scale: args.sampled.scale,
            gaps: args.sampled.gaps,
        },
    )?;
    let kind: Kind = args.kind.into();
    // The estimators work on a power-of-two normalised record (exact); results come back in
    // the input's units, so rates near the f64 limits neither overflow nor underflow.
    let shown = args.file.display();
    let e =
        analysis::normalize(&mut rec.theta).map_err(|e| Error::Input(format!("{shown}: {e}")))?;
    let Analysis {
        mut points,
        mut fit,
    } = analyse(&args, &rec)?;
    analysis::unscale_points(&mut points, e);
    if let Some(f) = &mut fit {
        analysis::unscale_fit(f, e);
    }
    let header = format!(
        "{} [{}], {} samples at {} Hz, {}, {:.1} % confidence{}",
        args.file.display(),
        rec.column,
        rec.samples,
        crate::number::sig6(1.0 / rec.dt),
        kind.name(),
        args.ci * 100.0,
        if rec.theta.is_exact() {
            ", exact integer path"
        } else {
            ""
        }
    );
    let out = match args.format {
        Format::Table => {
            let mut s = table(&header, &points);
            if let Some(f) = &fit {
                s.push('\n');
                s.push_str(&fit_table(f));
            }
            s
        }
        Format::Csv => {
            if let Some(f) = &fit {
                eprint!("{}", fit_table(f));
            }
            csv(&points)
        }
        Format::Json => json(&header, kind, &points, fit.as_ref()),
    };
    if let Some(path) = &args.plot {
        let title = format!(
            "{} of {}",
            kind.name().to_uppercase(),
            file_name(&args.file)
        );
        let y_label = format!("{} [{}]", kind.name().to_uppercase(), args.unit);
        let labels = plot::AllanLabels {
            title: &title,
            y_label: &y_label,
            curve: &kind.name().to_uppercase(),
            level: Some(args.ci),
        };
        let svg = plot::allan_plot(&points, fit.as_ref(), &labels).map_err(Error::Io)?;
        atomic::write(path, svg.as_bytes()).map_err(|e| writing(path, e))?;
    }
    stdout::print(&out)
}

fn noise_name(alpha: i32) -> &'static str {
    match alpha {
        2 => "WPM/Q",
        1 => "FPM",
        0 => "WFM/ARW",
        -1 => "FFM/BI",
        _ => "RWFM/RRW",
    }
}

fn table(header: &str, points: &[AllanPoint]) -> String {
    let mut s = format!("# {header}\n");
    let _ = writeln!(
        s,
        "{:>12} {:>10} {:>10} {:>13} {:>13} {:>13} {:>10}  noise",
        "tau_s", "m", "n", "dev", "dev_lo", "dev_hi", "edf"
    );
    for p in points {
        let _ = writeln!(
            s,
            "{:>12.6e} {:>10} {:>10} {:>13.6e} {:>13.6e} {:>13.6e} {:>10.4}  {}",
            p.tau,
            p.m,
            p.n,
            p.dev,
            p.dev_lo,
            p.dev_hi,
            p.edf,
            noise_name(p.alpha)
        );
    }
    s
}

fn csv(points: &[AllanPoint]) -> String {
    let mut s = String::from("tau,m,n,dev,dev_lo,dev_hi\n");
    for p in points {
        let _ = writeln!(
            s,
            "{:e},{},{},{:e},{:e},{:e}",
            p.tau, p.m, p.n, p.dev, p.dev_lo, p.dev_hi
        );
    }
    s
}

/// The `--format json` document (non-finite numbers are `null`).
#[derive(Serialize)]
struct Json<'a> {
    source: &'a str,
    kind: &'a str,
    points: Vec<JsonPoint>,
    #[serde(skip_serializing_if = "Option::is_none")]
    fit: Option<JsonFit<'a>>,
}

#[derive(Serialize)]
struct JsonPoint {
    tau: f64,
    m: usize,
    n: usize,
    dev: f64,
    dev_lo: f64,
    dev_hi: f64,
    edf: f64,
    alpha: i32,
}

#[derive(Serialize)]
#[allow(non_snake_case)]
struct JsonTerms<'a> {
    Q: JsonTerm<'a>,
    N: JsonTerm<'a>,
    B: JsonTerm<'a>,
    K: JsonTerm<'a>,
    R: JsonTerm<'a>,
}

#[derive(Serialize)]
struct JsonTerm<'a> {
    value: f64,
    std_err: Option<f64>,
    ci95: [f64; 2],
    unit: &'a str,
    identified: bool,
}

#[derive(Serialize)]
struct JsonFit<'a> {
    units: &'a str,
    terms: JsonTerms<'a>,
    min_dev_deg_h: f64,
    min_tau_s: f64,
    b_from_min_deg_h: f64,
    chi2_red: f64,
    p_value: f64,
    poor_fit: bool,
    gauss_markov: Vec<JsonGm>,
    /// The narrow-band rate component, when one entered (no spec term holds it).
    #[serde(skip_serializing_if = "Option::is_none")]
    narrow_band: Option<JsonNb>,
}

#[derive(Serialize)]
struct JsonNb {
    sigma_deg_h: f64,
    f0_hz: f64,
    tc_s: f64,
    identified: bool,
}

#[derive(Serialize)]
struct JsonGm {
    sigma_deg_h: f64,
    tc_s: f64,
    identified: bool,
}

fn json_fit(f: &NoiseFit) -> JsonFit<'static> {
    let [q, n, b, k, r] = noise::rows(f, &noise::UNITS)
        .map(|(_, k, unit, t)| JsonTerm {
            value: t.value * k,
            std_err: t.std_err.map(|v| v * k),
            ci95: [t.ci95.0 * k, t.ci95.1 * k],
            unit,
            identified: t.identified(),
        })
        .collect::<Vec<_>>()
        .try_into()
        .unwrap_or_else(|_| unreachable!("five terms"));
    JsonFit {
        units: "input deg/s",
        terms: JsonTerms {
            Q: q,
            N: n,
            B: b,
            K: k,
            R: r,
        },
        min_dev_deg_h: f.min_dev * 3600.0,
        min_tau_s: f.min_tau,
        b_from_min_deg_h: f.b_from_min * 3600.0,
        chi2_red: f.chi2_red,
        p_value: f.p_value,
        poor_fit: f.poor_fit.is_some(),
        gauss_markov: f
            .gm
            .iter()
            .map(|g| JsonGm {
                sigma_deg_h: g.sigma.value * 3600.0,
                tc_s: g.tc,
                identified: g.sigma.identified(),
            })
            .collect(),
        narrow_band: f.nb.as_ref().map(|b| JsonNb {
            sigma_deg_h: b.sigma.value * 3600.0,
            f0_hz: b.f0,
            tc_s: b.tc,
            identified: b.sigma.identified(),
        }),
    }
}

fn json(header: &str, kind: Kind, points: &[AllanPoint], fit: Option<&NoiseFit>) -> String {
    let doc = Json {
        source: header,
        kind: kind.name(),
        points: points
            .iter()
            .map(|p| JsonPoint {
                tau: p.tau,
                m: p.m,
                n: p.n,
                dev: p.dev,
                dev_lo: p.dev_lo,
                dev_hi: p.dev_hi,
                edf: p.edf,
                alpha: p.alpha,
            })
            .collect(),
        fit: fit.map(json_fit),
    };
    let mut s = serde_json::to_string(&doc).unwrap_or_else(|e| unreachable!("plain data: {e}"));
    s.push('\n');
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::{parse, try_parse};

    fn point(tau: f64, dev: f64) -> AllanPoint {
        AllanPoint {
            tau,
            m: 1,
            n: 10,
            var: dev * dev,
            dev,
            dev_lo: dev / 2.0,
            dev_hi: f64::INFINITY,
            edf: 9.0,
            alpha: 0,
        }
    }

    #[test]
    fn arguments() {
        let a = parse::<Args>(&[
            "allan", "r.csv", "--kind", "mdev", "--taus", "1,2", "--scale", "1/4", "--fit",
        ]);
        assert_eq!(a.kind, KindArg::Mdev);
        assert_eq!(a.taus, TauSet::Seconds(vec![1.0, 2.0]));
        assert_eq!(a.sampled.scale, 0.25);
        assert!(a.fit && a.ci == ONE_SIGMA);
        assert!(try_parse::<Args>(&["allan", "r.csv", "--ci", "2"]).is_err());
    }

    #[test]
    fn formats() {
        let pts = [point(0.5, 2.0)];
        let t = table("h", &pts);
        assert!(t.starts_with("# h\n") && t.contains("WFM/ARW"), "{t}");
        assert_eq!(
            csv(&pts),
            "tau,m,n,dev,dev_lo,dev_hi\n5e-1,1,10,2e0,1e0,inf\n"
        );
        let j = json(
            "a \"b\"",
            Kind::Oadev,
            &pts,
            Some(&crate::steps::noise::tests::fit()),
        );
        let v: serde_json::Value = serde_json::from_str(&j).unwrap();
        assert_eq!(v["source"], "a \"b\"");
        assert_eq!(v["points"][0]["dev_hi"], serde_json::Value::Null);
        // The fixture fits N = 0.06 deg/√h exactly up to the solver tolerance.
        assert!((v["fit"]["terms"]["N"]["value"].as_f64().unwrap() / 0.06 - 1.0).abs() < 1e-3);
        assert!(j.contains("\"fit\":{") && j.contains("\"N\":{\"value\":"));
    }
}
