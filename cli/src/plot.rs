//! SVG plots with plotters (SVG backend only: text is emitted as SVG `<text>`, so no system
//! fonts are needed; plotters' built-in size estimate lays out the labels).

use plotters::prelude::*;
use sagnac_runtime::analysis::{AllanPoint, NoiseFit};

/// Labels of the five Allan-polynomial terms, in the order of `NoiseFit::contributions`.
const TERM_NAMES: [&str; 5] = ["Q (τ⁻¹)", "N (τ^-1/2)", "B (flat)", "K (τ^1/2)", "R (τ)"];
const TERM_COLORS: [RGBColor; 5] = [
    RGBColor(0x8c, 0x56, 0x4b),
    RGBColor(0x2c, 0xa0, 0x2c),
    RGBColor(0x94, 0x67, 0xbd),
    RGBColor(0xff, 0x7f, 0x0e),
    RGBColor(0xd6, 0x27, 0x28),
];

/// Log-log deviation plot with CI bars, optionally each fitted term and their sum.
/// Returns the SVG text. Points with dev = 0 (constant input) are not drawn (log axis).
pub fn allan_svg(
    points: &[AllanPoint],
    fit: Option<&NoiseFit>,
    title: &str,
    y_label: &str,
    kind_label: &str,
) -> Result<String, String> {
    let pos: Vec<&AllanPoint> = points
        .iter()
        .filter(|p| p.dev > 0.0 && p.dev.is_finite())
        .collect();
    let taus = points.iter().map(|p| p.tau).filter(|t| *t > 0.0);
    let (tmin, tmax) = taus.fold((f64::INFINITY, 0.0f64), |(a, b), t| (a.min(t), b.max(t)));
    let (tmin, tmax) = if tmin.is_finite() && tmax > 0.0 {
        (tmin, tmax)
    } else {
        (1.0, 10.0)
    };
    let x0 = tmin / 1.5;
    let x1 = tmax * 1.5;
    let lows = pos
        .iter()
        .map(|p| if p.dev_lo > 0.0 { p.dev_lo } else { p.dev });
    let highs = pos.iter().map(|p| {
        if p.dev_hi.is_finite() {
            p.dev_hi
        } else {
            p.dev
        }
    });
    let mut ymin = lows.fold(f64::INFINITY, f64::min);
    let mut ymax = highs.fold(0.0f64, f64::max);
    if !(ymin.is_finite() && ymax > 0.0) {
        ymin = 1e-3;
        ymax = 1.0;
    }
    let (y0, y1) = (ymin / 2.0, ymax * 2.0);

    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (960, 680)).into_drawing_area();
        let e = |e: DrawingAreaErrorKind<_>| format!("plot: {e}");
        root.fill(&WHITE).map_err(e)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 20))
            .margin(16)
            .x_label_area_size(48)
            .y_label_area_size(84)
            .build_cartesian_2d((x0..x1).log_scale(), (y0..y1).log_scale())
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc("τ [s]")
            .y_desc(y_label)
            .x_label_formatter(&|v| format!("{v:.0e}"))
            .y_label_formatter(&|v| format!("{v:.1e}"))
            .draw()
            .map_err(e)?;
        let blue = RGBColor(0x1f, 0x77, 0xb4);
        chart
            .draw_series(pos.iter().map(|p| {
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
                PathElement::new(vec![(p.tau, lo), (p.tau, hi)], blue.stroke_width(1))
            }))
            .map_err(e)?;
        chart
            .draw_series(LineSeries::new(
                pos.iter().map(|p| (p.tau, p.dev)),
                blue.stroke_width(2),
            ))
            .map_err(e)?
            .label(kind_label)
            .legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], blue.stroke_width(2))
            });
        chart
            .draw_series(
                pos.iter()
                    .map(|p| Circle::new((p.tau, p.dev), 3, blue.filled())),
            )
            .map_err(e)?;
        if let Some(fit) = fit {
            let grid: Vec<f64> = (0..=200)
                .map(|i| x0 * (x1 / x0).powf(i as f64 / 200.0))
                .collect();
            for (j, name) in TERM_NAMES.iter().enumerate() {
                if fit.contributions(1.0)[j] <= 0.0 {
                    continue;
                }
                let color = TERM_COLORS[j];
                let line: Vec<(f64, f64)> = grid
                    .iter()
                    .map(|&t| (t, fit.contributions(t)[j].sqrt()))
                    .filter(|&(_, d)| d >= y0 && d <= y1)
                    .collect();
                chart
                    .draw_series(LineSeries::new(line, color.stroke_width(1)))
                    .map_err(e)?
                    .label(*name)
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
        if pos.is_empty() {
            root.draw(&Text::new(
                "all deviations are 0 (constant input)",
                (300, 340),
                ("sans-serif", 18),
            ))
            .map_err(e)?;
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
