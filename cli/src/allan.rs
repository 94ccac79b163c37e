//! `sagnac allan`: Allan-type deviations of a recording with confidence intervals, an
//! optional noise fit (Q, N, B, K, R) and an SVG plot.

#[path = "plot.rs"]
mod plot;
#[path = "recording.rs"]
pub mod recording;

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use sagnac_runtime::analysis::{
    self, AllanPoint, Kind, NoiseFit, NoiseSpec, ONE_SIGMA, TauSet, Term,
};

use recording::{ColumnSel, ReadOptions, load_theta};

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum KindArg {
    Oadev,
    Adev,
    Mdev,
    Ohdev,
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

#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    Table,
    Csv,
    Json,
}

#[derive(clap::Args)]
#[command(after_help = "\
Units: the deviations are in the input's units after --scale; the fit table assumes the \
input (after --scale) is a rate in deg/s and prints Q in arcsec, N in deg/√h, B in deg/h, \
K in deg/h/√h and R in deg/h². Convert a volt output with --scale 1/S0 (e.g. --scale 1/0.007 \
for 7 mV per deg/s).

Input: CSV with a header (a column named t_s gives the rate) or one number per line, `#` lines \
skipped; or .npy (1-D, or 2-D with one row per sample, column 0 taken as t_s when --rate is \
absent; f64, f32 or integer — integers take the exact i64 path). NaN, inf and time gaps are \
errors naming the sample.

Exit codes: 0 ok, 1 bad input, 2 usage, 3 I/O failure.")]
pub struct Args {
    /// Recording: .csv or .npy.
    file: PathBuf,
    /// Column to analyse: a CSV header name or a 0-based index (needed when there are several).
    #[arg(long)]
    column: Option<ColumnSel>,
    /// Sample rate in Hz (default: from the t_s column).
    #[arg(long)]
    rate: Option<f64>,
    /// Multiply every sample by X first (a number or a fraction such as 1/0.007).
    #[arg(long, default_value = "1", value_parser = parse_scale)]
    scale: f64,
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
    /// Identify Q, N, B, K, R (weighted NNLS on the Allan polynomial, τ ≤ T/4) and use the
    /// fitted model's dominant noise type for the confidence intervals.
    #[arg(long)]
    fit: bool,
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
}

fn parse_scale(s: &str) -> Result<f64, String> {
    let v = match s.split_once('/') {
        Some((a, b)) => {
            let a: f64 = a
                .trim()
                .parse()
                .map_err(|_| format!("`{s}` is not a number or a/b"))?;
            let b: f64 = b
                .trim()
                .parse()
                .map_err(|_| format!("`{s}` is not a number or a/b"))?;
            a / b
        }
        None => s
            .trim()
            .parse()
            .map_err(|_| format!("`{s}` is not a number or a/b"))?,
    };
    if v.is_finite() && v != 0.0 {
        Ok(v)
    } else {
        Err(format!("scale must be finite and non-zero, got {s}"))
    }
}

fn parse_taus(s: &str) -> Result<TauSet, String> {
    match s.trim() {
        "octave" => Ok(TauSet::Octave),
        "decade" => Ok(TauSet::Decade),
        "all" => Ok(TauSet::All),
        list => {
            let v: Result<Vec<f64>, String> = list
                .split(',')
                .map(|t| {
                    let t = t.trim();
                    match t.parse::<f64>() {
                        Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
                        _ => Err(format!(
                            "`{t}` is not a positive τ in seconds (use octave, decade, all or a list like 0.01,0.1,1)"
                        )),
                    }
                })
                .collect();
            v.map(TauSet::Seconds)
        }
    }
}

fn parse_level(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v < 1.0 => Ok(v),
        _ => Err(format!("`{s}` must be a probability in (0, 1), e.g. 0.95")),
    }
}

pub fn run(args: Args) -> u8 {
    match run_inner(&args) {
        Ok(()) => 0,
        Err((code, msg)) => {
            eprintln!("error: {msg}");
            code
        }
    }
}

type Failure = (u8, String);

fn run_inner(args: &Args) -> Result<(), Failure> {
    let rec = load_theta(
        &args.file,
        &ReadOptions {
            column: args.column.clone(),
            rate: args.rate,
            scale: args.scale,
        },
    )
    .map_err(|e| (e.exit_code(), e.to_string()))?;
    let shown = args.file.display().to_string();
    let input = |e: analysis::AnalysisError| (1u8, format!("{shown}: {e}"));
    let kind: Kind = args.kind.into();
    let n_rate = rec.theta.len_rate();
    let ms = analysis::resolve_taus(&args.taus, n_rate, rec.dt, kind).map_err(input)?;
    let compute = |ms: &[usize]| match args.stride {
        Some(s) => analysis::deviations_strided(&rec.theta, kind, ms, args.threads, s),
        None => analysis::deviations(&rec.theta, kind, ms, args.threads),
    };
    // EDF, interval and bias correction; with --stride the EDF of the strided estimator.
    let finish = |raw: &[analysis::RawPoint], alphas: &[i32], bias: bool| {
        let mut pts =
            analysis::finish_points(raw, alphas, kind, n_rate, args.ci, bias).map_err(input)?;
        if let Some(s) = args.stride {
            for p in &mut pts {
                p.edf = analysis::edf_strided(kind, p.alpha, p.m, n_rate, s);
                let (lo, hi) = analysis::ci_factors(p.edf, 1.0 - args.ci);
                p.dev_lo = p.dev * lo;
                p.dev_hi = p.dev * hi;
            }
        }
        Ok::<_, Failure>(pts)
    };
    let raw = compute(&ms).map_err(input)?;
    let auto = analysis::noise_alphas(&rec.theta, &raw, &NoiseSpec::Auto);
    let mut points = finish(&raw, &auto, args.totdev_bias)?;

    let mut fit = None;
    if args.fit {
        // Fit on octave-spaced points with m ≤ N/4, whatever τ set is displayed.
        let fit_ms =
            analysis::resolve_taus(&TauSet::Octave, n_rate, rec.dt, kind).map_err(input)?;
        let fit_raw = if fit_ms == ms {
            raw.clone()
        } else {
            compute(&fit_ms).map_err(input)?
        };
        let fit_auto = analysis::noise_alphas(&rec.theta, &fit_raw, &NoiseSpec::Auto);
        let fit_pts = finish(&fit_raw, &fit_auto, false)?;
        let first =
            analysis::identify(&analysis::fit_points(&fit_pts, n_rate), kind).map_err(input)?;
        // Second round: EDFs (weights) from the fitted model's noise types.
        let spec = NoiseSpec::Model(Box::new(first));
        let model_alphas = analysis::noise_alphas(&rec.theta, &fit_raw, &spec);
        let fit_pts = finish(&fit_raw, &model_alphas, false)?;
        let f = analysis::identify(&analysis::fit_points(&fit_pts, n_rate), kind).map_err(input)?;
        let alphas =
            analysis::noise_alphas(&rec.theta, &raw, &NoiseSpec::Model(Box::new(f.clone())));
        points = finish(&raw, &alphas, args.totdev_bias)?;
        fit = Some(f);
    }

    let header = format!(
        "{shown} [{}], {} samples at {} Hz, {}, {:.1} % confidence{}",
        rec.column,
        rec.samples,
        fmt_g(1.0 / rec.dt),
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
        let svg = plot::allan_svg(
            &points,
            fit.as_ref(),
            &title,
            "deviation [input units]",
            kind.name(),
        )
        .map_err(|e| (3, e))?;
        write_atomic(path, svg.as_bytes())
            .map_err(|e| (3, format!("writing {}: {e}", path.display())))?;
    }
    let mut stdout = std::io::stdout().lock();
    stdout
        .write_all(out.as_bytes())
        .and_then(|_| stdout.flush())
        .map_err(|e| (3, format!("writing stdout: {e}")))?;
    Ok(())
}

fn file_name(p: &Path) -> String {
    p.file_name().map_or_else(
        || p.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}

/// Write through a temporary file in the same folder and a rename, so a reader never sees a
/// half-written plot.
fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let tmp = dir.join(format!(".{}.tmp-{}", file_name(path), std::process::id()));
    let r = std::fs::write(&tmp, bytes).and_then(|_| std::fs::rename(&tmp, path));
    if r.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    r
}

/// Shortest round-trip formatting for rates/taus in headers.
fn fmt_g(v: f64) -> String {
    format!("{v}")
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

/// Engineering units for an input in deg/s: (name, factor, unit).
const ENG: [(&str, f64, &str); 5] = [
    ("Q", 3600.0, "arcsec"),
    ("N", 60.0, "deg/√h"),
    ("B", 3600.0, "deg/h"),
    ("K", 216_000.0, "deg/h/√h"),
    ("R", 12_960_000.0, "deg/h²"),
];

fn terms(f: &NoiseFit) -> [Term; 5] {
    [f.q, f.n, f.b, f.k, f.r]
}

fn fit_table(f: &NoiseFit) -> String {
    let mut s = format!(
        "# noise fit ({} points, τ {} … {} s, WNNLS, reduced χ² {:.2}); input taken as deg/s\n",
        f.points,
        fmt_g(f.tau_range.0),
        fmt_g(f.tau_range.1),
        f.chi2_red
    );
    let _ = writeln!(
        s,
        "{:<5} {:>13} {:>13} {:>13} {:>13}  {:<10} status",
        "term", "value", "std_err", "ci95_lo", "ci95_hi", "unit"
    );
    for ((name, k, unit), t) in ENG.iter().zip(terms(f)) {
        let se = t
            .std_err
            .map_or_else(|| "-".to_string(), |v| format!("{:.6e}", v * k));
        let status = if t.identified {
            "identified"
        } else if t.value > 0.0 {
            "not identified (< 30 % of σ² everywhere)"
        } else {
            "not identified (0 at the bound)"
        };
        let _ = writeln!(
            s,
            "{:<5} {:>13.6e} {:>13} {:>13.6e} {:>13.6e}  {:<10} {status}",
            name,
            t.value * k,
            se,
            t.ci95.0 * k,
            t.ci95.1 * k,
            unit
        );
    }
    let _ = writeln!(
        s,
        "curve minimum: σ_min = {:.6e} deg/h at τ = {} s; bias instability read as σ_min/0.664 = {:.6e} deg/h",
        f.min_dev * 3600.0,
        fmt_g(f.min_tau),
        f.b_from_min * 3600.0
    );
    s
}

fn jnum(v: f64) -> String {
    if v.is_finite() {
        format!("{v:e}")
    } else {
        "null".into()
    }
}

fn jstr(s: &str) -> String {
    let mut o = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => o.push_str("\\\""),
            '\\' => o.push_str("\\\\"),
            c if (c as u32) < 0x20 => {
                let _ = write!(o, "\\u{:04x}", c as u32);
            }
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

fn json(header: &str, kind: Kind, points: &[AllanPoint], fit: Option<&NoiseFit>) -> String {
    let mut s = format!(
        "{{\"source\":{},\"kind\":\"{}\",\"points\":[",
        jstr(header),
        kind.name()
    );
    for (i, p) in points.iter().enumerate() {
        if i > 0 {
            s.push(',');
        }
        let _ = write!(
            s,
            "{{\"tau\":{},\"m\":{},\"n\":{},\"dev\":{},\"dev_lo\":{},\"dev_hi\":{},\"edf\":{},\"alpha\":{}}}",
            jnum(p.tau),
            p.m,
            p.n,
            jnum(p.dev),
            jnum(p.dev_lo),
            jnum(p.dev_hi),
            jnum(p.edf),
            p.alpha
        );
    }
    s.push(']');
    if let Some(f) = fit {
        s.push_str(",\"fit\":{\"units\":\"input deg/s\",\"terms\":{");
        for (i, ((name, k, unit), t)) in ENG.iter().zip(terms(f)).enumerate() {
            if i > 0 {
                s.push(',');
            }
            let _ = write!(
                s,
                "\"{name}\":{{\"value\":{},\"std_err\":{},\"ci95\":[{},{}],\"unit\":{},\"identified\":{}}}",
                jnum(t.value * k),
                t.std_err.map_or("null".into(), |v| jnum(v * k)),
                jnum(t.ci95.0 * k),
                jnum(t.ci95.1 * k),
                jstr(unit),
                t.identified
            );
        }
        let _ = write!(
            s,
            "}},\"min_dev_deg_h\":{},\"min_tau_s\":{},\"b_from_min_deg_h\":{},\"chi2_red\":{}}}",
            jnum(f.min_dev * 3600.0),
            jnum(f.min_tau),
            jnum(f.b_from_min * 3600.0),
            jnum(f.chi2_red)
        );
    }
    s.push_str("}\n");
    s
}
