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

use std::fmt::Write as _;
use std::path::PathBuf;

use plotters::prelude::*;
use sagnac_runtime::analysis::{self, AllanPoint, Kind, NoiseSpec, TauSet, Theta};
use sagnac_runtime::model::{GyroModel, Scene};
use sagnac_runtime::scene::{Sample, SceneSim};

use crate::allan::recording::ColumnSel;
use crate::calibrate::{DEG_H, Failure, fmt4, load_columns, load_spec, not_an_input};

#[derive(clap::Args)]
#[command(after_help = "\
Recording: CSV or .npy with a time column and the gyro output in volts (as `sagnac sim` \
writes; --output picks the column). Both outputs are compared as rate, u/S0 in deg/h.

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
    /// Scene of the spec to simulate (default: the first scene with a static rate).
    #[arg(long)]
    scene: Option<String>,
    /// Seed of the simulation (default: the scene's seed + 1, so a recording simulated from
    /// the same scene is not compared with its own noise).
    #[arg(long)]
    seed: Option<u64>,
    /// Time column (s).
    #[arg(long, default_value = "t_s")]
    time: ColumnSel,
    /// Gyro output column (V).
    #[arg(long, default_value = "u_v")]
    output: ColumnSel,
    /// Two-sided level of the intervals and the verdict.
    #[arg(long, default_value_t = 0.95)]
    ci: f64,
}

pub fn run(args: Args) -> u8 {
    match run_inner(&args) {
        Ok(()) => 0,
        Err((code, msg)) => {
            if !msg.is_empty() {
                eprintln!("error: {msg}");
            }
            code
        }
    }
}

/// Averaging windows of the paper's Fig. 3.
pub(crate) const WINDOWS: [(f64, &str); 3] = [(1.0, "1 s"), (100.0, "100 s"), (900.0, "15 min")];

/// The result of a comparison, for the demo's summary.
pub(crate) struct Comparison {
    pub text: String,
    pub inside: usize,
    pub octaves: usize,
}

/// Simulate `model` over `scene` (seed given) for `n` samples; outputs in V.
pub(crate) fn simulate_output(
    model: &GyroModel,
    scene: &Scene,
    seed: u64,
    duration_s: f64,
) -> Result<Vec<f64>, String> {
    let mut sim = SceneSim::new(model, scene, Some(seed), Some(duration_s))
        .map_err(|e| format!("cannot simulate: {e}"))?;
    // Chunks keep the 48-byte samples out of memory: only the outputs are kept.
    let mut buf = vec![Sample::default(); 1 << 18];
    let mut out = Vec::with_capacity(sim.len() as usize);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    loop {
        let n = sim.fill_parallel(&mut buf, threads);
        if n == 0 {
            break;
        }
        out.extend(buf[..n].iter().map(|s| s.u_v));
    }
    Ok(out)
}

/// OADEV at octave τ (m ≤ N/4 as for identification) with intervals at `level`.
pub(crate) fn oadev(y: &[f64], dt: f64, level: f64) -> Result<Vec<AllanPoint>, String> {
    let theta = Theta::from_rate(y, dt).map_err(|e| e.to_string())?;
    let kind = Kind::Oadev;
    let n = theta.len_rate();
    let ms = analysis::resolve_taus(&TauSet::Octave, n, dt, kind).map_err(|e| e.to_string())?;
    let ms: Vec<usize> = ms.into_iter().filter(|&m| 4 * m <= n).collect();
    let raw = analysis::deviations(&theta, kind, &ms, 0).map_err(|e| e.to_string())?;
    let alphas = analysis::noise_alphas(&theta, &raw, &NoiseSpec::Auto);
    analysis::finish_points(&raw, &alphas, kind, n, level, false).map_err(|e| e.to_string())
}

/// Two-sided standard normal quantile: P(|Z| ≤ z) = level ⇔ P(χ²₁ ≤ z²) = level.
fn z_of_level(level: f64) -> f64 {
    analysis::chi2_quantile(1.0, level).sqrt()
}

/// Block means of `y` over windows of `w` samples (partial last window dropped).
fn averages(y: &[f64], w: usize) -> Vec<f64> {
    y.chunks_exact(w.max(1))
        .map(|c| c.iter().sum::<f64>() / c.len() as f64)
        .collect()
}

fn mean_std(x: &[f64]) -> (f64, f64) {
    if x.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let s = if x.len() > 1 {
        (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
    } else {
        f64::NAN
    };
    (m, s)
}

/// Compare two rate records (same dt; deg/h) and write the plots.
pub(crate) fn compare_rates(
    rec: &[f64],
    sim: &[f64],
    dt: f64,
    level: f64,
    labels: (&str, &str),
    plot: Option<&std::path::Path>,
    series_plot: Option<&std::path::Path>,
) -> Result<Comparison, Failure> {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "averages of u/S0 [deg/h]   {:>26} | {:>26}",
        labels.0, labels.1
    );
    let _ = writeln!(
        s,
        "{:<8} {:>6} {:>12} {:>12} | {:>6} {:>12} {:>12}",
        "window", "count", "mean", "std", "count", "mean", "std"
    );
    let mut series = Vec::new();
    for (w_s, name) in WINDOWS {
        let w = ((w_s / dt).round() as usize).max(1);
        let a = averages(rec, w);
        let b = averages(sim, w);
        let (ma, sa) = mean_std(&a);
        let (mb, sb) = mean_std(&b);
        let _ = writeln!(
            s,
            "{name:<8} {:>6} {:>12} {:>12} | {:>6} {:>12} {:>12}",
            a.len(),
            fmt4(ma),
            fmt4(sa),
            b.len(),
            fmt4(mb),
            fmt4(sb)
        );
        series.push((name, w_s, a, b));
    }
    s.push_str("(the means differ by the run's turn-on bias, a random constant per run)\n");
    let pa = oadev(rec, dt, level).map_err(|e| (1, e))?;
    let pb = oadev(sim, dt, level).map_err(|e| (1, e))?;
    let z = z_of_level(level);
    let _ = writeln!(
        s,
        "OADEV [deg/h], {:.0} % intervals; verdict: ln(ratio of variances) within ±{:.2}·sqrt(2/nu1 + 2/nu2)",
        level * 100.0,
        z
    );
    let _ = writeln!(
        s,
        "{:>10} {:>11} {:>23} {:>11} {:>23}  verdict",
        "tau_s", labels.0, "interval", labels.1, "interval"
    );
    let mut inside = 0;
    let mut octaves = 0;
    for (a, b) in pa.iter().zip(&pb) {
        if a.m != b.m || !(a.var > 0.0 && b.var > 0.0) {
            continue;
        }
        octaves += 1;
        let lr = (a.var / b.var).ln();
        let bound = z * (2.0 / a.edf + 2.0 / b.edf).sqrt();
        let ok = lr.abs() <= bound;
        if ok {
            inside += 1;
        }
        let _ = writeln!(
            s,
            "{:>10} {:>11} {:>23} {:>11} {:>23}  {}",
            fmt4(a.tau),
            fmt4(a.dev),
            format!("[{}, {}]", fmt4(a.dev_lo), fmt4(a.dev_hi)),
            fmt4(b.dev),
            format!("[{}, {}]", fmt4(b.dev_lo), fmt4(b.dev_hi)),
            if ok { "inside" } else { "OUTSIDE" }
        );
    }
    let _ = writeln!(
        s,
        "{inside} of {octaves} octaves inside ({:.1} expected by chance at {:.0} %)",
        octaves as f64 * level,
        level * 100.0
    );
    if let Some(p) = plot {
        let svg = allan_pair_svg(&pa, &pb, labels).map_err(|e| (3, e))?;
        crate::atomic::write(p, svg.as_bytes())
            .map_err(|e| (3, format!("writing {}: {e}", p.display())))?;
    }
    if let Some(p) = series_plot {
        let svg = series_svg(&series, labels).map_err(|e| (3, e))?;
        crate::atomic::write(p, svg.as_bytes())
            .map_err(|e| (3, format!("writing {}: {e}", p.display())))?;
    }
    Ok(Comparison {
        text: s,
        inside,
        octaves,
    })
}

fn run_inner(args: &Args) -> Result<(), Failure> {
    for p in [&args.plot, &args.series_plot].into_iter().flatten() {
        not_an_input(p, &[&args.spec, &args.recording])?;
    }
    if !(args.ci > 0.0 && args.ci < 1.0) {
        return Err((2, format!("--ci {} must lie in (0, 1)", args.ci)));
    }
    let (checked, _) = load_spec(&args.spec)?;
    let ir = &checked.ir;
    let model = ir.model();
    let name = match &args.scene {
        Some(n) => n.clone(),
        None => ir
            .scenes
            .iter()
            .find(|s| matches!(s.rate, sagnac_compiler::ir::RateProfile::Static))
            .map(|s| s.name.clone())
            .ok_or_else(|| {
                (
                    1,
                    format!(
                        "{} has no static scene; choose one with --scene",
                        args.spec.display()
                    ),
                )
            })?,
    };
    let data = load_columns(&args.recording, &args.time, &[("output", &args.output)])?;
    let n = data.t.len();
    let duration = n as f64 * data.dt;
    let scene = ir
        .scene_with_duration(&name, duration)
        .ok_or_else(|| (1, format!("no scene `{name}` in {}", args.spec.display())))?
        .map_err(|e| (1, e))?;
    let fs = 1.0 / data.dt;
    if ((scene.sample_rate_hz - fs) / fs).abs() > 1e-6 {
        return Err((
            1,
            format!(
                "the recording is sampled at {} Hz, scene `{name}` at {} Hz; compare at the same rate",
                fmt4(fs),
                fmt4(scene.sample_rate_hz)
            ),
        ));
    }
    let seed = args.seed.unwrap_or(scene.seed.wrapping_add(1));
    let s0 = model.scale_factor_v_per_rad_s;
    let mut sim = simulate_output(&model, &scene, seed, duration).map_err(|e| (1, e))?;
    sim.truncate(n);
    if sim.len() < n {
        return Err((3, "the simulation is shorter than the recording".into()));
    }
    let to_rate = |u: &f64| u / s0 * DEG_H;
    let rec: Vec<f64> = data.cols[0].iter().map(to_rate).collect();
    let sim: Vec<f64> = sim.iter().map(to_rate).collect();
    println!(
        "# {} vs {} scene `{name}` (seed {seed}), {n} samples at {} Hz",
        args.recording.display(),
        args.spec.display(),
        fmt4(fs)
    );
    let c = compare_rates(
        &rec,
        &sim,
        data.dt,
        args.ci,
        ("recorded", "simulated"),
        args.plot.as_deref(),
        args.series_plot.as_deref(),
    )?;
    print!("{}", c.text);
    Ok(())
}

const BLUE: RGBColor = RGBColor(0x1f, 0x77, 0xb4);
const ORANGE: RGBColor = RGBColor(0xff, 0x7f, 0x0e);

/// Both OADEV curves with their interval bars on one log-log plot.
fn allan_pair_svg(
    a: &[AllanPoint],
    b: &[AllanPoint],
    labels: (&str, &str),
) -> Result<String, String> {
    let pos = |p: &&AllanPoint| p.dev > 0.0 && p.dev.is_finite();
    let all: Vec<&AllanPoint> = a.iter().chain(b).filter(pos).collect();
    if all.is_empty() {
        return Err("nothing to plot: every deviation is 0".into());
    }
    let (t0, t1) = all.iter().fold((f64::INFINITY, 0.0f64), |(l, h), p| {
        (l.min(p.tau), h.max(p.tau))
    });
    let lo = all
        .iter()
        .map(|p| if p.dev_lo > 0.0 { p.dev_lo } else { p.dev })
        .fold(f64::INFINITY, f64::min);
    let hi = all
        .iter()
        .map(|p| {
            if p.dev_hi.is_finite() {
                p.dev_hi
            } else {
                p.dev
            }
        })
        .fold(0.0f64, f64::max);
    let (x0, x1, y0, y1) = (t0 / 1.5, t1 * 1.5, lo / 1.5, hi * 1.5);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (960, 680)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| format!("plot: {e}");
        root.fill(&WHITE).map_err(e)?;
        let mut chart = ChartBuilder::on(&root)
            .caption("OADEV: recorded vs simulated", ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(84)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("τ [s]")
            .y_desc("Allan deviation [deg/h]")
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.1e}"))
            .draw()
            .map_err(e)?;
        for (pts, color, label, shift) in [(a, BLUE, labels.0, 0.97), (b, ORANGE, labels.1, 1.03)] {
            let pts: Vec<&AllanPoint> = pts.iter().filter(pos).collect();
            chart
                .draw_series(pts.iter().map(|p| {
                    let l = if p.dev_lo > 0.0 {
                        p.dev_lo.max(y0)
                    } else {
                        p.dev
                    };
                    let h = if p.dev_hi.is_finite() {
                        p.dev_hi.min(y1)
                    } else {
                        p.dev
                    };
                    let x = p.tau * shift;
                    PathElement::new(vec![(x, l), (x, h)], color.stroke_width(1))
                }))
                .map_err(e)?;
            chart
                .draw_series(LineSeries::new(
                    pts.iter().map(|p| (p.tau * shift, p.dev)),
                    color.stroke_width(2),
                ))
                .map_err(e)?
                .label(label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperRight)
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
        root.present().map_err(e)?;
    }
    Ok(svg)
}

type Series<'a> = (&'a str, f64, Vec<f64>, Vec<f64>);

/// Three stacked panels: averaged outputs over time, recorded and simulated.
fn series_svg(series: &[Series], labels: (&str, &str)) -> Result<String, String> {
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (960, 900)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| format!("plot: {e}");
        root.fill(&WHITE).map_err(e)?;
        let panels = root.split_evenly((series.len().max(1), 1));
        for ((name, w_s, a, b), area) in series.iter().zip(panels.iter()) {
            let vals = a.iter().chain(b).copied().filter(|v| v.is_finite());
            let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                (l.min(v), h.max(v))
            });
            if !(lo.is_finite() && hi.is_finite()) {
                continue;
            }
            let pad = ((hi - lo) * 0.05).max(1e-12);
            let t_end = a.len().max(b.len()) as f64 * w_s / 3600.0;
            let mut chart = ChartBuilder::on(area)
                .caption(format!("u/S0 averaged over {name}"), ("sans-serif", 16))
                .margin(10)
                .x_label_area_size(36)
                .y_label_area_size(84)
                .build_cartesian_2d(0.0..t_end.max(1e-9), (lo - pad)..(hi + pad))
                .map_err(e)?;
            chart
                .configure_mesh()
                .x_desc("t [h]")
                .y_desc("deg/h")
                .y_label_formatter(&|v| format!("{v:.2}"))
                .draw()
                .map_err(e)?;
            for (data, color, label) in [(a, BLUE, labels.0), (b, ORANGE, labels.1)] {
                // At most ~4000 points per curve keeps the SVG small.
                let step = (data.len() / 4000).max(1);
                chart
                    .draw_series(LineSeries::new(
                        data.iter()
                            .enumerate()
                            .step_by(step)
                            .map(|(i, v)| ((i as f64 + 0.5) * w_s / 3600.0, *v)),
                        color.stroke_width(1),
                    ))
                    .map_err(e)?
                    .label(label)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
            }
            chart
                .configure_series_labels()
                .position(SeriesLabelPosition::UpperRight)
                .background_style(WHITE.mix(0.85))
                .border_style(BLACK)
                .draw()
                .map_err(e)?;
        }
        root.present().map_err(e)?;
    }
    Ok(svg)
}
