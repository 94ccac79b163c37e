//! `theta_bands.svg`: the 5–95 % band of θ(t) across runs, its median, and ±the 99th
//! percentile of |θ| (plotters' SVG backend, as the other plots).

use plotters::prelude::*;

use super::stats::Summary;

const BAND: RGBColor = RGBColor(0x9e, 0xc5, 0xe6);
const BLUE: RGBColor = RGBColor(0x1f, 0x77, 0xb4);
const RED: RGBColor = RGBColor(0xd6, 0x27, 0x28);

fn plot_err(e: DrawingAreaErrorKind<std::io::Error>) -> String {
    format!("plot: {e}")
}

/// The SVG text of the bands in `s`.
pub fn svg(s: &Summary) -> Result<String, String> {
    let b = &s.bands;
    let e = plot_err;
    // Minutes up to two hours, else hours.
    let end = b.t_s.last().copied().unwrap_or(1.0);
    let (scale, unit) = if end <= 7200.0 {
        (60.0, "min")
    } else {
        (3600.0, "h")
    };
    let mut t: Vec<f64> = vec![0.0];
    t.extend(b.t_s.iter().map(|x| x / scale));
    let with0 = |v: &[f64]| {
        std::iter::once(0.0)
            .chain(v.iter().copied())
            .collect::<Vec<_>>()
    };
    let (p5, p50, p95, a99) = (
        with0(&b.p5_deg),
        with0(&b.p50_deg),
        with0(&b.p95_deg),
        with0(&b.abs_p99_deg),
    );
    let hi = a99.iter().chain(&p95).copied().fold(0.0f64, f64::max);
    let lo = p5
        .iter()
        .map(|v| -v.abs())
        .chain(a99.iter().map(|v| -v))
        .fold(0.0f64, f64::min);
    let pad = ((hi - lo) * 0.05).max(1e-12);
    // Enough decimals to tell ticks apart (about ten over the span).
    let decimals = (1.0 - (hi - lo).max(1e-12).log10()).ceil().clamp(0.0, 9.0) as usize;
    let id = &s.campaign;
    let title = format!(
        "θ(t) of {} × {} runs, {} `{}`",
        id.units, id.runs_per_unit, id.spec, id.scene
    );
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(e)?;
        let mut chart = ChartBuilder::on(&root)
            .caption(title, ("sans-serif", 18))
            .margin(12)
            .x_label_area_size(40)
            .y_label_area_size(80)
            .build_cartesian_2d(0.0..(end / scale), (lo - pad)..(hi + pad))
            .map_err(e)?;
        chart
            .configure_mesh()
            .x_desc(format!("t [{unit}]"))
            .y_desc("θ = ∫(ω′ − ω) dt [deg]")
            .y_label_formatter(&|v| format!("{:.1$}", v, decimals))
            .draw()
            .map_err(e)?;
        let poly: Vec<(f64, f64)> = t
            .iter()
            .zip(&p5)
            .map(|(&x, &y)| (x, y))
            .chain(t.iter().zip(&p95).rev().map(|(&x, &y)| (x, y)))
            .collect();
        chart
            .draw_series(std::iter::once(Polygon::new(poly, BAND.filled())))
            .map_err(e)?
            .label("θ 5–95 %")
            .legend(|(x, y)| Rectangle::new([(x, y - 5), (x + 20, y + 5)], BAND.filled()));
        chart
            .draw_series(LineSeries::new(
                t.iter().zip(&p50).map(|(&x, &y)| (x, y)),
                BLUE.stroke_width(2),
            ))
            .map_err(e)?
            .label("θ median")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLUE.stroke_width(2)));
        for sign in [1.0, -1.0] {
            let series = chart
                .draw_series(LineSeries::new(
                    t.iter().zip(&a99).map(|(&x, &y)| (x, sign * y)),
                    RED.stroke_width(1),
                ))
                .map_err(e)?;
            if sign > 0.0 {
                series
                    .label("± 99 % of |θ|")
                    .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
            }
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
        root.present().map_err(e)?;
    }
    Ok(out)
}
