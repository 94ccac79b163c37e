//! The SVG plots, with plotters (SVG backend only: text is emitted as SVG `<text>`, so no
//! system fonts are needed; plotters' built-in size estimate lays out the labels).
//!
//! One Allan plot ([`allan_plot`] for one curve with its fit, [`allan_pair_plot`] for a
//! comparison share its drawing: capped interval bars, their level in the legend, decades
//! labelled 10ⁿ, the legend in the corner with the least data) and the averaged-series panels
//! of `sagnac compare` ([`series_plot`], optionally each record's mean removed).

use plotters::coord::CoordTranslate;
use plotters::prelude::*;
use sagnac_runtime::analysis::compare::WindowAverages;
use sagnac_runtime::analysis::{AllanPoint, NoiseFit};

use crate::number::{Sig, Style};

/// Legend label of a fitted component ("N" → "N (τ^-1/2)"; GM and NB terms by their kind).
fn term_label(name: &str) -> String {
    let slope = match name {
        "Q" => " (τ⁻¹)",
        "N" => " (τ^-1/2)",
        "B" => " (flat)",
        "K" => " (τ^1/2)",
        "R" => " (τ)",
        "NB" => " (narrow band)",
        _ => " (Gauss–Markov)",
    };
    format!("{name}{slope}")
}
/// Colours of the fitted components, in the order of `NoiseFit::contributions`; none equals
/// the curves' blue and orange.
const TERM_COLORS: [RGBColor; 8] = [
    RGBColor(0x17, 0xbe, 0xcf),
    RGBColor(0xbc, 0xbd, 0x22),
    RGBColor(0xe3, 0x77, 0xc2),
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0xd6, 0x27, 0x28),
    RGBColor(0x7f, 0x7f, 0x7f),
];
const BLUE: RGBColor = RGBColor(0x1f, 0x77, 0xb4);
const ORANGE: RGBColor = RGBColor(0xff, 0x7f, 0x0e);

fn plot_err(e: DrawingAreaErrorKind<std::io::Error>) -> String {
    format!("plot: {e}")
}

/// What an Allan plot states besides its points: the caption, the y axis, the curve's legend
/// entry and the level of its interval bars (stated in the legend when known).
#[derive(Debug, Clone, Copy)]
pub struct AllanLabels<'a> {
    /// Caption above the chart.
    pub title: &'a str,
    /// Y axis description, e.g. `OADEV [deg/h]`.
    pub y_label: &'a str,
    /// Legend entry of the curve.
    pub curve: &'a str,
    /// Two-sided level of the interval bars.
    pub level: Option<f64>,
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
    level: Option<f64>,
    /// Prefix of the fit's legend entries (whose curve was fitted), "" for a single curve.
    fit_of: &'a str,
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

/// `10ⁿ` for a power of ten, else "" (an unlabelled tick), or the plain number when the axis
/// spans less than a decade and would otherwise have no label at all.
fn decade_label(v: f64, spans_decade: bool) -> String {
    let e = v.log10().round();
    if (v.log10() - e).abs() < 1e-9 {
        const SUP: [char; 10] = ['⁰', '¹', '²', '³', '⁴', '⁵', '⁶', '⁷', '⁸', '⁹'];
        let digits = (e as i64).to_string();
        let sup: String = digits
            .chars()
            .map(|c| c.to_digit(10).map_or('⁻', |d| SUP[d as usize]))
            .collect();
        format!("10{sup}")
    } else if spans_decade {
        String::new()
    } else {
        format!("{v:.2e}")
    }
}

/// True when `[lo, hi]` contains a power of ten.
fn spans_decade((lo, hi): (f64, f64)) -> bool {
    hi.log10().floor() >= lo.log10().ceil()
}

/// The corner of the plotting area with the fewest of `marks` (fractions of the axes, 0 = left
/// or bottom) under a legend of `rows` entries, so the legend does not hide the data.
fn emptiest_corner(marks: &[(f64, f64)], rows: usize) -> SeriesLabelPosition {
    // Legend size as a fraction of the plotting area (~830 × 560 px: 20 px a row, 230 px wide).
    let (w, h) = (0.3, (rows as f64 * 20.0 + 16.0) / 560.0);
    let corners = [
        (
            SeriesLabelPosition::UpperRight,
            (1.0 - w, 1.0),
            (1.0 - h, 1.0),
        ),
        (SeriesLabelPosition::LowerLeft, (0.0, w), (0.0, h)),
        (SeriesLabelPosition::UpperLeft, (0.0, w), (1.0 - h, 1.0)),
        (SeriesLabelPosition::LowerRight, (1.0 - w, 1.0), (0.0, h)),
    ];
    let under = |(x, y): (f64, f64), (x0, x1): (f64, f64), (y0, y1): (f64, f64)| {
        x >= x0 && x <= x1 && y >= y0 && y <= y1
    };
    let mut best = (usize::MAX, SeriesLabelPosition::UpperRight);
    for (pos, xs, ys) in corners {
        let n = marks.iter().filter(|&&m| under(m, xs, ys)).count();
        if n < best.0 {
            best = (n, pos);
        }
    }
    best.1
}

fn legend<'a, 'b: 'a, CT: CoordTranslate>(
    chart: &mut ChartContext<'a, SVGBackend<'b>, CT>,
    position: SeriesLabelPosition,
) -> Result<(), String> {
    chart
        .configure_series_labels()
        .position(position)
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()
        .map_err(plot_err)
}

/// The log-log axes of every deviation plot.
type LogChart = Cartesian2d<LogCoord<f64>, LogCoord<f64>>;

/// A legend entry, its colour and its points.
type Line = (String, RGBColor, Vec<(f64, f64)>);

/// Each fitted term's deviation line and their sum over `grid` (only where inside `y`).
fn fit_lines(fit: &NoiseFit, grid: &[f64], y: (f64, f64), prefix: &str) -> Vec<Line> {
    let inside = |&(_, d): &(f64, f64)| d >= y.0 && d <= y.1;
    let mut lines = Vec::new();
    for (j, (name, a)) in fit.contributions(1.0).into_iter().enumerate() {
        if a <= 0.0 {
            continue;
        }
        let line = grid
            .iter()
            .map(|&t| (t, fit.contributions(t)[j].1.max(0.0).sqrt()))
            .filter(inside)
            .collect();
        let label = format!("{prefix}{}", term_label(&name));
        lines.push((label, TERM_COLORS[j % TERM_COLORS.len()], line));
    }
    let sum = grid
        .iter()
        .map(|&t| (t, fit.avar(t).max(0.0).sqrt()))
        .filter(inside)
        .collect();
    lines.push((format!("{prefix}fit (sum)"), BLACK, sum));
    lines
}

/// Where the data lie, as fractions of the log axes, for the legend's corner.
fn data_marks(curves: &[Curve], lines: &[Line], frame: &Frame) -> Vec<(f64, f64)> {
    let ((x0, x1), (y0, y1)) = (frame.x, frame.y);
    let frac = |(x, y): (f64, f64)| {
        (
            (x / x0).ln() / (x1 / x0).ln(),
            (y / y0).ln() / (y1 / y0).ln(),
        )
    };
    let mut marks: Vec<(f64, f64)> = Vec::new();
    for c in curves {
        for w in c.points.windows(2) {
            for k in 0..=8 {
                let f = k as f64 / 8.0;
                let x = w[0].tau * (w[1].tau / w[0].tau).powf(f) * c.shift;
                let y = w[0].dev * (w[1].dev / w[0].dev).powf(f);
                marks.push(frac((x, y)));
            }
        }
        for p in &c.points {
            for y in [p.dev, p.dev_lo.max(y0), p.dev_hi.min(y1)] {
                marks.push(frac((p.tau * c.shift, y)));
            }
        }
    }
    marks.extend(lines.iter().flat_map(|l| l.2.iter().map(|&m| frac(m))));
    marks
}

/// One curve: its capped interval bars, its line, and its markers.
fn draw_curve<'a, 'b: 'a>(
    chart: &mut ChartContext<'a, SVGBackend<'b>, LogChart>,
    c: &Curve,
    cap: f64,
    (y0, y1): (f64, f64),
) -> Result<(), String> {
    let (color, shift) = (c.color, c.shift);
    let bars = c.points.iter().flat_map(|p| {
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
        let style = color.stroke_width(1);
        [
            PathElement::new(vec![(x, lo), (x, hi)], style),
            PathElement::new(vec![(x / cap, lo), (x * cap, lo)], style),
            PathElement::new(vec![(x / cap, hi), (x * cap, hi)], style),
        ]
    });
    chart.draw_series(bars).map_err(plot_err)?;
    chart
        .draw_series(LineSeries::new(
            c.points.iter().map(|p| (p.tau * shift, p.dev)),
            color.stroke_width(2),
        ))
        .map_err(plot_err)?
        .label(c.label)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2)));
    if c.markers {
        chart
            .draw_series(
                c.points
                    .iter()
                    .map(|p| Circle::new((p.tau * shift, p.dev), 3, color.filled())),
            )
            .map_err(plot_err)?;
    }
    Ok(())
}

/// Log-log deviation plot: each curve with its capped interval bars, optionally each fitted
/// term and their sum; `empty_note` when nothing is drawable. The legend goes in the corner
/// with the least data and states the bars' level.
fn allan_chart(
    curves: &[Curve],
    fit: Option<&NoiseFit>,
    frame: &Frame,
    empty_note: bool,
) -> Result<String, String> {
    let ((x0, x1), (y0, y1)) = (frame.x, frame.y);
    let e = plot_err;
    let grid: Vec<f64> = (0..=200)
        .map(|i| x0 * (x1 / x0).powf(i as f64 / 200.0))
        .collect();
    let lines = fit
        .map(|f| fit_lines(f, &grid, frame.y, frame.fit_of))
        .unwrap_or_default();
    let marks = data_marks(curves, &lines, frame);
    let rows = curves.len() + lines.len() + usize::from(frame.level.is_some());
    let position = emptiest_corner(&marks, rows);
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
        let (xd, yd) = (spans_decade(frame.x), spans_decade(frame.y));
        chart
            .configure_mesh()
            .x_desc("τ [s]")
            .y_desc(frame.y_label)
            .x_label_formatter(&|v| decade_label(*v, xd))
            .y_label_formatter(&|v| decade_label(*v, yd))
            .label_style(("sans-serif", 15))
            // Plotters' minor lines on a log axis crowd into grey bands; the decades suffice.
            .light_line_style(TRANSPARENT)
            .draw()
            .map_err(e)?;
        // Bar caps: 1 % of the x axis (in log space) either side.
        let cap = (x1 / x0).powf(0.01);
        for c in curves {
            draw_curve(&mut chart, c, cap, frame.y)?;
        }
        if let Some(level) = frame.level {
            // A legend entry for the bars (an empty series): a capped bar glyph and the level.
            chart
                .draw_series(std::iter::empty::<PathElement<(f64, f64)>>())
                .map_err(e)?
                .label(format!("bars: {:.1} % χ² interval", level * 100.0))
                .legend(|(x, y)| {
                    let s = BLACK.stroke_width(1);
                    EmptyElement::at((x + 10, y))
                        + PathElement::new(vec![(0, -7), (0, 7)], s)
                        + PathElement::new(vec![(-4, -7), (4, -7)], s)
                        + PathElement::new(vec![(-4, 7), (4, 7)], s)
                });
        }
        for (name, color, line) in lines {
            let width = if color == BLACK { 2 } else { 1 };
            chart
                .draw_series(LineSeries::new(line, color.stroke_width(width)))
                .map_err(e)?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(width))
                });
        }
        if empty_note {
            root.draw(&Text::new(
                "all deviations are 0 (constant input)",
                (300, 340),
                ("sans-serif", 18),
            ))
            .map_err(e)?;
        }
        legend(&mut chart, position)?;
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
    let labels = AllanLabels {
        title,
        y_label,
        curve: kind_label,
        level: None,
    };
    allan_plot(points, fit, &labels)
}

/// As [`allan_svg`], with the interval level stated on the chart.
pub fn allan_plot(
    points: &[AllanPoint],
    fit: Option<&NoiseFit>,
    labels: &AllanLabels,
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
        label: labels.curve,
        shift: 1.0,
        markers: true,
    };
    let frame = Frame {
        title: labels.title,
        y_label: labels.y_label,
        x: (tmin / 1.5, tmax * 1.5),
        y: (ymin / 2.0, ymax * 2.0),
        level: labels.level,
        fit_of: "",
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
    allan_pair_plot(a, b, labels, None, None)
}

/// As [`allan_pair_svg`], with the intervals' level stated and a noise fit of the first
/// curve drawn term by term (as `allan --fit` draws it).
pub fn allan_pair_plot(
    a: &[AllanPoint],
    b: &[AllanPoint],
    labels: (&str, &str),
    fit: Option<&NoiseFit>,
    level: Option<f64>,
) -> Result<String, String> {
    let all: Vec<&AllanPoint> = a.iter().chain(b).filter(drawable).collect();
    if all.is_empty() {
        return Err("nothing to plot: every deviation is 0".into());
    }
    let (t0, t1) = all.iter().fold((f64::INFINITY, 0.0f64), |(l, h), p| {
        (l.min(p.tau), h.max(p.tau))
    });
    let (lo, hi) = dev_bounds(&all);
    let title = format!("OADEV: {} vs {}", labels.0, labels.1);
    let fit_of = format!("{} fit: ", labels.0);
    let frame = Frame {
        title: &title,
        y_label: "OADEV [deg/h]",
        x: (t0 / 1.5, t1 * 1.5),
        y: (lo / 1.5, hi * 1.5),
        level,
        fit_of: &fit_of,
    };
    let curves = [
        pair_curve(a, BLUE, labels.0, 0.97),
        pair_curve(b, ORANGE, labels.1, 1.03),
    ];
    allan_chart(&curves, fit, &frame, false)
}

/// Stacked panels, one per window: both records' averages over time.
pub fn series_svg(
    series: &[(&str, &WindowAverages)],
    labels: (&str, &str),
) -> Result<String, String> {
    series_plot(series, labels, false)
}

/// The finite values of `v`, less their mean when `remove_mean` (so a turn-on offset between
/// the records does not hide the shapes).
fn centred(v: &[f64], remove_mean: bool) -> Vec<f64> {
    let finite = v.iter().copied().filter(|x| x.is_finite());
    let n = finite.clone().count();
    let mean = if remove_mean && n > 0 {
        finite.sum::<f64>() / n as f64
    } else {
        0.0
    };
    v.iter().map(|x| x - mean).collect()
}

/// As [`series_svg`]; with `remove_mean` each record's mean is subtracted in every panel.
pub fn series_plot(
    series: &[(&str, &WindowAverages)],
    labels: (&str, &str),
    remove_mean: bool,
) -> Result<String, String> {
    let e = plot_err;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (960, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let panels = root.split_evenly((series.len().max(1), 1));
        for ((name, w), area) in series.iter().zip(panels.iter()) {
            let w_s = w.window_s;
            let (a, b) = (centred(&w.a, remove_mean), centred(&w.b, remove_mean));
            let vals = a.iter().chain(&b).copied().filter(|v| v.is_finite());
            let (lo, hi) = vals.fold((f64::INFINITY, f64::NEG_INFINITY), |(l, h), v| {
                (l.min(v), h.max(v))
            });
            if !(lo.is_finite() && hi.is_finite()) {
                continue;
            }
            // Headroom above the data for the legend.
            let pad = ((hi - lo) * 0.05).max(1e-12);
            let (y0, y1) = (lo - pad, hi + (hi - lo) * 0.35 + pad);
            let t_end = a.len().max(b.len()) as f64 * w_s / 3600.0;
            let caption = if remove_mean {
                format!("u/S0 averaged over {name}, each record's mean removed")
            } else {
                format!("u/S0 averaged over {name}")
            };
            let mut chart = ChartBuilder::on(area)
                .caption(caption, ("sans-serif", 16))
                .margin(10)
                .x_label_area_size(36)
                .y_label_area_size(84)
                .build_cartesian_2d(0.0..t_end.max(1e-9), y0..y1)
                .map_err(e)?;
            chart
                .configure_mesh()
                .x_desc("t [h]")
                .y_desc(if remove_mean {
                    "deg/h − mean"
                } else {
                    "deg/h"
                })
                .y_label_formatter(&|v| Sig::new(3, Style::Shortest).fmt(*v))
                .draw()
                .map_err(e)?;
            for (data, color, label) in [(&a, BLUE, labels.0), (&b, ORANGE, labels.1)] {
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
            legend(&mut chart, SeriesLabelPosition::UpperRight)?;
        }
        root.present().map_err(e)?;
    }
    Ok(svg)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn falling() -> Vec<AllanPoint> {
        (0..8)
            .map(|i| {
                let tau = 0.01 * 2f64.powi(i);
                let dev = 1.0 / tau.sqrt();
                AllanPoint {
                    tau,
                    m: 1 << i,
                    n: 100,
                    var: dev * dev,
                    dev,
                    dev_lo: 0.9 * dev,
                    dev_hi: 1.1 * dev,
                    edf: 10.0,
                    alpha: 0,
                }
            })
            .collect()
    }

    #[test]
    fn allan_plot_states_the_level_caps_the_bars_and_labels_decades() {
        let labels = AllanLabels {
            title: "OADEV of r.csv",
            y_label: "OADEV [deg/h]",
            curve: "OADEV",
            level: Some(0.95),
        };
        let svg = allan_plot(&falling(), None, &labels).unwrap();
        assert!(svg.contains("bars: 95.0 % χ² interval"), "no level");
        assert!(svg.contains("OADEV [deg/h]") && svg.contains("OADEV of r.csv"));
        assert!(
            svg.contains("\n10⁻¹\n") && svg.contains("\n10⁰\n"),
            "no 10ⁿ labels"
        );
        // A bar and its two caps per point, plus the legend's bar glyph.
        assert!(svg.matches("<polyline").count() >= 3 * 8, "bars not capped");
    }

    #[test]
    fn decades_are_labelled_10_to_the_n_and_others_left_blank() {
        assert_eq!(decade_label(1e-3, true), "10⁻³");
        assert_eq!(decade_label(100.0, true), "10²");
        assert_eq!(decade_label(2e-3, true), "");
        assert_eq!(decade_label(2e-3, false), "2.00e-3");
    }

    #[test]
    fn components_are_labelled_by_their_kind() {
        assert_eq!(term_label("N"), "N (τ^-1/2)");
        assert_eq!(term_label("GM2"), "GM2 (Gauss–Markov)");
        assert_eq!(term_label("NB"), "NB (narrow band)");
    }

    #[test]
    fn the_legend_goes_where_the_data_are_not() {
        let diagonal = |up: bool| -> Vec<(f64, f64)> {
            (0..=50)
                .map(|i| {
                    let x = i as f64 / 50.0;
                    (x, if up { x } else { 1.0 - x })
                })
                .collect()
        };
        // A falling curve leaves the upper right free; a rising one covers it.
        let down = emptiest_corner(&diagonal(false), 3);
        assert!(matches!(down, SeriesLabelPosition::UpperRight));
        let up = emptiest_corner(&diagonal(true), 3);
        assert!(matches!(
            up,
            SeriesLabelPosition::UpperLeft | SeriesLabelPosition::LowerRight
        ));
    }

    #[test]
    fn the_series_plot_can_remove_each_records_mean() {
        assert_eq!(centred(&[1.0, 2.0, 3.0], true), [-1.0, 0.0, 1.0]);
        assert_eq!(centred(&[1.0, f64::NAN, 3.0], true)[2], 1.0);
        assert_eq!(centred(&[1.0, 2.0], false), [1.0, 2.0]);
    }
}
