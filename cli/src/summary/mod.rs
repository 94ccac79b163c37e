//! The human summary of a checked spec (`sagnac check`, and the header of a `sagnac gen`
//! crate): engineering units with the SI value beside each.

mod scene;

use std::fmt::Write as _;

use sagnac_compiler::expr::parse_unit;
use sagnac_compiler::ir::{Datasheet, Interval, Ir, Output, Poly, Quantity, Thermal};

use crate::number::{si5, sig6};

/// `value unit (si si_unit)`; `unit` is parseable, `shown` is how it is printed.
pub(super) fn eng(x: f64, unit: &str, shown: &str, si_unit: &str) -> String {
    let v = parse_unit(unit).map_or(x, |u| u.from_si(x));
    let si_part = if si_unit.is_empty() {
        si5(x)
    } else {
        format!("{} {si_unit}", si5(x))
    };
    format!("{} {shown} ({si_part})", sig6(v))
}

fn opt(q: &Option<Quantity>, f: impl Fn(f64) -> String) -> String {
    q.as_ref().map_or_else(|| "—".to_owned(), |q| f(q.si))
}

fn rate(x: f64) -> String {
    eng(x, "deg/h", "deg/h", "rad/s")
}
fn rel(x: f64) -> String {
    eng(x, "ppm", "ppm", "")
}
pub(super) fn temp(x: f64) -> String {
    eng(x, "degC", "degC", "K")
}
fn interval_temp(r: &Interval) -> String {
    let c = |k: f64| sig6(parse_unit("degC").map_or(k, |u| u.from_si(k)));
    format!(
        "{} .. {} degC ({} .. {} K)",
        c(r.lo),
        c(r.hi),
        sig6(r.lo),
        sig6(r.hi)
    )
}

/// A time in the largest unit that gives a value ≥ 1 (h, min, s, ms).
pub(super) fn time(x: f64) -> String {
    // Prefer the largest unit that gives a whole number; fall back to s (or ms below 1 s).
    let whole = |f: f64| x >= f && (x / f).fract() == 0.0;
    let (u, f) = if whole(3600.0) {
        ("h", 3600.0)
    } else if whole(60.0) {
        ("min", 60.0)
    } else if x >= 1.0 || x == 0.0 {
        ("s", 1.0)
    } else {
        ("ms", 1e-3)
    };
    format!("{} {u}", sig6(x / f))
}

pub(super) fn row(out: &mut String, indent: usize, label: &str, value: &str) {
    // Values line up in one column whatever the label's indent.
    let width = 28usize.saturating_sub(indent);
    let _ = writeln!(out, "{:indent$}{label:<width$} {value}", "");
}

fn poly_rows(out: &mut String, label: &str, var: &str, p: &Poly, units: &[Units]) {
    row(
        out,
        4,
        label,
        if p.text.is_empty() {
            "0 (absent)"
        } else {
            &p.text
        },
    );
    for (i, (c, (u, shown, si_u))) in p.coeffs.iter().zip(units).enumerate() {
        let power = match i {
            0 => String::new(),
            1 => format!("·{var}"),
            _ => format!("·{var}^{i}"),
        };
        row(out, 6, &format!("c{i}{power}"), &eng(*c, u, shown, si_u));
    }
}

/// The human summary printed by `sagnac check`.
pub fn summary(ir: &Ir) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{}: gyro {} (spec format {}) is valid",
        ir.file, ir.gyro, ir.format_version
    );
    if let Some(d) = &ir.description {
        let _ = writeln!(o, "  {d}");
    }
    datasheet(&mut o, &ir.datasheet);
    model(&mut o, ir);
    if ir.scenes.is_empty() {
        let _ = writeln!(o, "scenes                     — (none)");
    } else {
        let _ = writeln!(o, "scenes");
    }
    for s in &ir.scenes {
        scene::scene(&mut o, s);
    }
    o
}

fn datasheet(o: &mut String, d: &Datasheet) {
    let _ = writeln!(o, "datasheet");
    row(
        o,
        2,
        "range",
        &format!("±{}", eng(d.range.si, "deg/s", "deg/s", "rad/s")),
    );
    row(
        o,
        2,
        "scale factor S0",
        &eng(d.scale_factor.si, "mV/(deg/s)", "mV/(deg/s)", "V/(rad/s)"),
    );
    row(
        o,
        2,
        "bandwidth",
        &opt(&d.bandwidth, |x| format!("{} Hz", sig6(x))),
    );
    row(
        o,
        2,
        "ARW",
        &opt(&d.arw, |x| eng(x, "deg/sqrt(h)", "deg/√h", "rad/√s")),
    );
    row(o, 2, "bias drift (1σ)", &opt(&d.bias_drift, rate));
    row(o, 2, "SF stability (1σ)", &opt(&d.sf_stability, rel));
    row(
        o,
        2,
        "operating temperature",
        &d.operating_temperature
            .as_ref()
            .map_or("—".into(), interval_temp),
    );
}

fn model(o: &mut String, ir: &Ir) {
    let m = &ir.model;
    let n = &m.noise;
    let _ = writeln!(o, "model");
    let _ = writeln!(o, "  noise (IEEE 952)");
    row(
        o,
        4,
        "quantization Q",
        &opt(&n.quantization, |x| eng(x, "arcsec", "arcsec", "rad")),
    );
    row(
        o,
        4,
        "ARW N",
        &opt(&n.arw, |x| eng(x, "deg/sqrt(h)", "deg/√h", "rad/√s")),
    );
    match &n.bias_instability {
        Some(b) => {
            row(o, 4, "bias instability B", &rate(b.value.si));
            let flat = format!(
                "{} .. {} s, {} GM sections/decade",
                sig6(b.window.lo),
                sig6(b.window.hi),
                sig6(b.sections_per_decade.si)
            );
            row(o, 6, "flat over τ", &flat);
        }
        None => row(o, 4, "bias instability B", "—"),
    }
    row(
        o,
        4,
        "RRW K",
        &opt(&n.rrw, |x| eng(x, "deg/h/sqrt(h)", "deg/h/√h", "rad/s/√s")),
    );
    row(
        o,
        4,
        "rate ramp R",
        &opt(&n.rate_ramp, |x| eng(x, "deg/h^2", "deg/h²", "rad/s²")),
    );
    for (i, g) in n.gauss_markov.iter().enumerate() {
        row(
            o,
            4,
            &format!("Gauss-Markov [{i}]"),
            &format!(
                "σ {}, Tc {} ({} s)",
                rate(g.sigma.si),
                time(g.correlation_time.si),
                si5(g.correlation_time.si)
            ),
        );
    }
    let _ = writeln!(o, "  turn-on (1σ per run)");
    row(o, 4, "bias", &opt(&m.turn_on.bias, rate));
    row(o, 4, "scale factor", &opt(&m.turn_on.scale_factor, rel));
    match &m.thermal {
        Some(t) => thermal(o, t),
        None => {
            let _ = writeln!(
                o,
                "  thermal                  — (no temperature dependence)"
            );
        }
    }
    output(
        o,
        &m.output,
        ir.datasheet.range.si * ir.datasheet.scale_factor.si,
    );
}

/// Units of a polynomial's coefficients: (parseable, printed, SI).
type Units = (&'static str, &'static str, &'static str);
const BIAS_T: [Units; 4] = [
    ("deg/h", "deg/h", "rad/s"),
    ("deg/h/K", "deg/h/K", "rad/s/K"),
    ("deg/h/K^2", "deg/h/K²", "rad/s/K²"),
    ("deg/h/K^3", "deg/h/K³", "rad/s/K³"),
];
const BIAS_TDOT: [Units; 2] = [
    ("deg/h", "deg/h", "rad/s"),
    ("deg/h/(K/min)", "deg/h/(K/min)", "rad/s/(K/s)"),
];
const SF_T: [Units; 4] = [
    ("ppm", "ppm", ""),
    ("ppm/K", "ppm/K", "1/K"),
    ("ppm/K^2", "ppm/K²", "1/K²"),
    ("ppm/K^3", "ppm/K³", "1/K³"),
];
const SF_TDOT: [Units; 2] = [
    ("ppm", "ppm", ""),
    ("ppm/(K/min)", "ppm/(K/min)", "1/(K/s)"),
];

fn thermal(o: &mut String, t: &Thermal) {
    let _ = writeln!(o, "  thermal (eq. 7-8; dT = T − T_ref in K, Tdot in K/s)");
    row(
        o,
        4,
        "warm-up time constant",
        &format!(
            "{} ({} s)",
            time(t.warmup_time_constant.si),
            si5(t.warmup_time_constant.si)
        ),
    );
    row(o, 4, "reference T_ref", &temp(t.reference.si));
    row(
        o,
        4,
        "calibrated range",
        &interval_temp(&t.calibrated_range),
    );
    poly_rows(o, "bias b_T(dT)", "dT", &t.bias_t, &BIAS_T);
    poly_rows(o, "bias b_Ṫ(Tdot)", "Tdot", &t.bias_tdot, &BIAS_TDOT);
    poly_rows(o, "SF ΔS_T(dT)", "dT", &t.sf_t, &SF_T);
    poly_rows(o, "SF ΔS_Ṫ(Tdot)", "Tdot", &t.sf_tdot, &SF_TDOT);
}

fn output(o: &mut String, out: &Output, clamp: f64) {
    let _ = writeln!(o, "  output (u = S·ω + S0·(b + n), volts)");
    row(
        o,
        4,
        "saturation",
        &if out.saturation {
            format!("at ±{} V", sig6(clamp))
        } else {
            "off".into()
        },
    );
    row(
        o,
        4,
        "ADC resolution",
        &opt(&out.adc_resolution, |x| eng(x, "mV", "mV", "V")),
    );
    row(
        o,
        4,
        "bandwidth filter",
        &opt(&out.filter, |x| format!("first order, {} Hz", sig6(x))),
    );
}
