//! The SVG plots, with plotters (SVG backend only: text is emitted as SVG `<text>`, so no
//! system fonts are needed; plotters' built-in size estimate lays out the labels).
//!
//! One Allan plot ([`allan_svg`] for one curve with its fit, [`allan_pair_svg`] for a
//! comparison share its drawing) and the averaged-series panels of `sagnac compare`.

use plotters::coord::CoordTranslate;
use plotters::prelude::*;
use sagnac_runtime::analysis::compare::WindowAverages;
use sagnac_runtime::analysis::{AllanPoint, NoiseFit};

/// Legend label of a fitted component ("N" → "N (τ^-1/2)"; GM terms as they come).
fn term_label(name: &str) -> String {
    let slope = match name {
        "Q" => " (τ⁻¹)",
        "N" => " (τ^-1/2)",
        "B" => " (flat)",
        "K" => " (τ^1/2)",
        "R" => " (τ)",
        _ => " (Gauss–Markov)",
    };
    format!("{name}{slope}")
}
const TERM_COLORS: [RGBColor; 8] = [
    RGBColor(0x17, 0xbe, 0xcf),
    RGBColor(0xbc, 0xbd, 0x22),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0xd6, 0x27, 0x28),
];
const BLUE: RGBColor = RGBColor(0x1f, 0x77, 0xb4);
const ORANGE: RGBColor = RGBColor(0xff, 0x7f, 0x0e);

fn plot_err(e: DrawingAreaErrorKind<std::io::Error>) -> String {
    format!("plot: {e}")
}

/// One deviation curve: points with interval bars, drawn at `tau · shift` (so two curves'
/// bars do not overlap).
struct Curve<'a> {
    points: Vec<&'a AllanPoint>,
    color: RGBColor,
    label: &'a str,
    shift: f64,
    markers: bool,
}

/// The axes of an Allan plot.
struct Frame<'a> {
    title: &'a str,
    y_label: &'a str,
    x: (f64, f64),
    y: (f64, f64),
}

fn drawable(p: &&AllanPoint) -> bool {
    p.dev > 0.0 && p.dev.is_finite()
}

/// Lowest interval bound and highest (dev where the bound is 0 or infinite).
fn dev_bounds(points: &[&AllanPoint]) -> (f64, f64) {
    let lo = points
        .iter()
        .map(|p| if p.dev_lo > 0.0 { p.dev_lo } else { p.dev })
        .fold(f64::INFINITY, f64::min);
    let hi = points
        .iter()
        .map(|p| {
            if p.dev_hi.is_finite() {
                p.dev_hi
            } else {
                p.dev
            }
        })
        .fold(0.0f64, f64::max);
    (lo, hi)
}

fn legend<'a, 'b: 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, SVGBackend<'b>, CT>,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(plot_err)
}

/// Log-log deviation plot: each curve with its interval bars, optionally each fitted term and
/// their sum; `empty_note` when nothing is drawable.
fn allan_chart(
    curves: &[Curve],
    fit: Option<&NoiseFit>,
    frame: &Frame,
    empty_note: bool,
) -> Result<String, String> {
    let ((x0, x1), (y0, y1)) = (frame.x, frame.y);
    let e = plot_err;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (960, 680)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(frame.title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(84)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("τ [s]")
            .y_desc(frame.y_label)
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.1e}"))
            .draw()
            .map_err(e)?;
        for c in curves {
            let (color, shift) = (c.color, c.shift);
            chart
                .draw_series(c.points.iter().map(|p| {
                    let lo = if p.dev_lo > 0.0 {
                        p.dev_lo.max(y0)
                    } else {
                        p.dev
                    };
                    let hi = if p.dev_hi.is_finite() {
                        p.dev_hi.min(y1)
                    } else {
                        p.dev
                    };
                    let x = p.tau * shift;
                    PathElement::new(vec![(x, lo), (x, hi)], color.stroke_width(1))
                }))
                .map_err(e)?;
            chart
                .draw_series(LineSeries::new(
                    c.points.iter().map(|p| (p.tau * shift, p.dev)),
                    color.stroke_width(2),
                ))
                .map_err(e)?
                .label(c.label)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            if c.markers {
                chart
                    .draw_series(
                        c.points
                            .iter()
                            .map(|p| Circle::new((p.tau * shift, p.dev), 3, color.filled())),
                    )
                    .map_err(e)?;
            }
        }
        if let Some(fit) = fit {
            let grid: Vec<f64> = (0..=200)
                .map(|i| x0 * (x1 / x0).powf(i as f64 / 200.0))
                .collect();
            // One line per fitted component (labels "N", "B", "GM1" …) and their sum.
            for (j, (name, _)) in fit.contributions(1.0).into_iter().enumerate() {
                let color = TERM_COLORS[j % TERM_COLORS.len()];
                let line: Vec<(f64, f64)> = grid
                    .iter()
                    .map(|&t| (t, fit.contributions(t)[j].1.max(0.0).sqrt()))
                    .filter(|&(_, d)| d >= y0 && d <= y1)
                    .collect();
                chart
                    .draw_series(LineSeries::new(line, color.stroke_width(1)))
                    .map_err(e)?
                    .label(term_label(&name))
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color));
            }
            let sum: Vec<(f64, f64)> = grid
                .iter()
                .map(|&t| (t, fit.avar(t).max(0.0).sqrt()))
                .filter(|&(_, d)| d >= y0 && d <= y1)
                .collect();
            chart
                .draw_series(LineSeries::new(sum, BLACK.stroke_width(1)))
                .map_err(e)?
                .label("fit (sum)")
                .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK));
        }
        if empty_note {
            root.draw(&Text::new(
                "all deviations are 0 (constant input)",
                (300, 340),
                ("sans-serif", 18),
            ))
            .map_err(e)?;
        }
        legend(&mut chart)?;
        root.present().map_err(e)?;
    }
    Ok(svg)
}

/// Log-log deviation plot with CI bars, optionally each fitted term and their sum.
/// Returns the SVG text. Points with dev = 0 (constant input) are not drawn (log axis).
pub fn allan_svg(
    points: &[AllanPoint],
    fit: Option<&NoiseFit>,
    title: &str,
    y_label: &str,
    kind_label: &str,
) -> Result<String, String> {
    let pos: Vec<&AllanPoint> = points.iter().filter(drawable).collect();
    let taus = points.iter().map(|p| p.tau).filter(|t| *t > 0.0);
    let (tmin, tmax) = taus.fold((f64::INFINITY, 0.0f64), |(a, b), t| (a.min(t), b.max(t)));
    let (tmin, tmax) = if tmin.is_finite() && tmax > 0.0 {
        (tmin, tmax)
    } else {
        (1.0, 10.0)
    };
    let (mut ymin, mut ymax) = dev_bounds(&pos);
    if !(ymin.is_finite() && ymax > 0.0) {
        ymin = 1e-3;
        ymax = 1.0;
    }
    let empty = pos.is_empty();
    let curve = Curve {
        points: pos,
        color: BLUE,
        label: kind_label,
        shift: 1.0,
        markers: true,
    };
    let frame = Frame {
        title,
        y_label,
        x: (tmin / 1.5, tmax * 1.5),
        y: (ymin / 2.0, ymax * 2.0),
    };
    allan_chart(&[curve], fit, &frame, empty)
}

fn pair_curve<'a>(pts: &'a [AllanPoint], color: RGBColor, label: &'a str, shift: f64) -> Curve<'a> {
    Curve {
        points: pts.iter().filter(drawable).collect(),
        color,
        label,
        shift,
        markers: false,
    }
}

/// Both OADEV curves of a comparison with their interval bars on one log-log plot.
pub fn allan_pair_svg(
    a: &[AllanPoint],
    b: &[AllanPoint],
    labels: (&str, &str),
) -> Result<String, String> {
    let all: Vec<&AllanPoint> = a.iter().chain(b).filter(drawable).collect();
    if all.is_empty() {
        return Err("nothing to plot: every deviation is 0".into());
    }
    let (t0, t1) = all.iter().fold((f64::INFINITY, 0.0f64), |(l, h), p| {
        (l.min(p.tau), h.max(p.tau))
    });
    let (lo, hi) = dev_bounds(&all);
    let frame = Frame {
        title: "OADEV: recorded vs simulated",
        y_label: "Allan deviation [deg/h]",
        x: (t0 / 1.5, t1 * 1.5),
        y: (lo / 1.5, hi * 1.5),
    };
    let curves = [
        pair_curve(a, BLUE, labels.0, 0.97),
        pair_curve(b, ORANGE, labels.1, 1.03),
    ];
    allan_chart(&curves, None, &frame, false)
}

/// Stacked panels, one per window: both records' averages over time.
pub fn series_svg(
    series: &[(&str, &WindowAverages)],
    labels: (&str, &str),
) -> Result<String, String> {
    let e = plot_err;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (960, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let panels = root.split_evenly((series.len().max(1), 1));
        for ((name, w), area) in series.iter().zip(panels.iter()) {
            let (w_s, a, b) = (w.window_s, &w.a, &w.b);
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
            legend(&mut chart)?;
        }
        root.present().map_err(e)?;
    }
    Ok(svg)
}
