//! The human summary of a checked spec (`sagnac check`, and the header of a `sagnac gen`
//! crate): engineering units with the SI value beside each.

mod format;
mod imu;
mod scene;

use std::fmt::Write as _;

use sagnac_compiler::ir::{
    BiasConvention, Datasheet, DigitalOutput, DigitalQuantity, Ir, Output, Quantity, Thermal,
};

use crate::number::{si5, sig6};
use format::{Units, eng, interval_temp, opt, poly_rows, rate, rel, row, temp, time};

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
    datasheet(&mut o, &ir.datasheet, ir.model.output.digital.as_ref());
    model(&mut o, ir);
    if let Some(i) = &ir.imu {
        imu::imu(&mut o, i, &ir.model);
    }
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

fn datasheet(o: &mut String, d: &Datasheet, digital: Option<&DigitalOutput>) {
    let _ = writeln!(o, "datasheet");
    // How a value was written (`±`, `typ`, `max`, `min`, `1σ`) is shown around it.
    let w = |key: &str, value: String| written(d, key, value);
    row(
        o,
        2,
        "range",
        &written(
            d,
            "range",
            format!("±{}", eng(d.range.si, "deg/s", "deg/s", "rad/s")),
        )
        .replacen("±±", "±", 1),
    );
    row(
        o,
        2,
        "scale factor S0",
        &w(
            "scale_factor",
            match digital.map(|g| g.quantity) {
                None => eng(d.scale_factor.si, "mV/(deg/s)", "mV/(deg/s)", "V/(rad/s)"),
                // Counts per rate: per deg/s is counts · rad/deg.
                Some(DigitalQuantity::Rate) => format!(
                    "{} counts/(deg/s) ({} counts/(rad/s))",
                    sig6(d.scale_factor.si * std::f64::consts::PI / 180.0),
                    si5(d.scale_factor.si)
                ),
                Some(DigitalQuantity::DeltaTheta) => format!(
                    "{} counts/arcsec ({} counts/rad)",
                    sig6(d.scale_factor.si * std::f64::consts::PI / 648_000.0),
                    si5(d.scale_factor.si)
                ),
            },
        ),
    );
    let ow = |key: &str, q: &Option<_>, f: &dyn Fn(f64) -> String| match q {
        Some(_) => w(key, opt(q, f)),
        None => "—".to_owned(),
    };
    row(
        o,
        2,
        "bandwidth",
        &ow("bandwidth", &d.bandwidth, &|x| format!("{} Hz", sig6(x))),
    );
    row(
        o,
        2,
        "ARW",
        &ow("arw", &d.arw, &|x| {
            eng(x, "deg/sqrt(h)", "deg/√h", "rad/√s")
        }),
    );
    row(
        o,
        2,
        "bias drift (1σ)",
        &ow("bias_drift", &d.bias_drift, &rate),
    );
    row(
        o,
        2,
        "SF stability (1σ)",
        &ow("sf_stability", &d.sf_stability, &rel),
    );
    row(
        o,
        2,
        "operating temperature",
        &d.operating_temperature
            .as_ref()
            .map_or("—".into(), interval_temp),
    );
    // The datasheet vocabulary of digital and MEMS gyros: rows only when given.
    if let Some(b) = &d.bias_instability {
        let stated = w("bias_instability", rate(b.stated.si));
        let value = match b.convention {
            BiasConvention::AllanMinimum => format!(
                "Allan minimum {stated}, B = min/0.6643 = {} deg/h",
                sig6(b.b.to_degrees() * 3600.0)
            ),
            BiasConvention::Floor => format!("floor B = {stated}"),
        };
        row(o, 2, "bias instability", &value);
    }
    let given: [OptionalRow; 4] = [
        (
            "bias repeatability",
            "bias_repeatability",
            &d.bias_repeatability,
            &rate,
        ),
        (
            "SF nonlinearity",
            "sf_nonlinearity",
            &d.sf_nonlinearity,
            &rel,
        ),
        (
            "output data rate",
            "output_data_rate",
            &d.output_data_rate,
            &|x| format!("{} Hz", sig6(x)),
        ),
        ("g-sensitivity", "g_sensitivity", &d.g_sensitivity, &|x| {
            eng(x, "deg/h/g", "deg/h/g", "rad/s/(m/s²)")
        }),
    ];
    for (label, key, q, f) in given {
        if q.is_some() {
            row(o, 2, label, &ow(key, q, f));
        }
    }
}

/// A datasheet row shown only when given: label, key, value, how to print it.
type OptionalRow<'a> = (
    &'a str,
    &'a str,
    &'a Option<Quantity>,
    &'a dyn Fn(f64) -> String,
);

/// `value` with the `±` and qualifier the datasheet wrote around it.
fn written(d: &Datasheet, key: &str, value: String) -> String {
    match d.notation.iter().find(|(k, _)| k == key) {
        Some((_, w)) => {
            let pm = if w.plus_minus { "±" } else { "" };
            let q = w
                .qualifier
                .map_or(String::new(), |q| format!(" {}", q.text()));
            format!("{pm}{value}{q}")
        }
        None => value,
    }
}

fn model(o: &mut String, ir: &Ir) {
    let m = &ir.model;
    let n = &m.noise;
    let _ = writeln!(o, "model");
    let _ = writeln!(o, "  noise (IEEE 952)");
    let noise_row = |o: &mut String, label: &str, q: &Option<_>, (u, shown, si): Units| {
        row(o, 4, label, &opt(q, |x| eng(x, u, shown, si)));
    };
    noise_row(
        o,
        "quantization Q",
        &n.quantization,
        ("arcsec", "arcsec", "rad"),
    );
    noise_row(o, "ARW N", &n.arw, ("deg/sqrt(h)", "deg/√h", "rad/√s"));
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
    noise_row(
        o,
        "RRW K",
        &n.rrw,
        ("deg/h/sqrt(h)", "deg/h/√h", "rad/s/√s"),
    );
    noise_row(
        o,
        "rate ramp R",
        &n.rate_ramp,
        ("deg/h^2", "deg/h²", "rad/s²"),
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
    if let Some(sp) = &m.spread {
        let _ = writeln!(
            o,
            "  spread (1σ unit to unit, drawn once per unit by `sagnac mc`)"
        );
        let q = |o: &mut String, label: &str, x: &Option<_>, (u, shown, si): Units| {
            if x.is_some() {
                row(o, 4, label, &opt(x, |v| eng(v, u, shown, si)));
            }
        };
        q(
            o,
            "quantization Q",
            &sp.quantization,
            ("arcsec", "arcsec", "rad"),
        );
        q(o, "ARW N", &sp.arw, ("deg/sqrt(h)", "deg/√h", "rad/√s"));
        q(
            o,
            "bias instability B",
            &sp.bias_instability,
            ("deg/h", "deg/h", "rad/s"),
        );
        q(
            o,
            "RRW K",
            &sp.rrw,
            ("deg/h/sqrt(h)", "deg/h/√h", "rad/s/√s"),
        );
        q(
            o,
            "rate ramp R",
            &sp.rate_ramp,
            ("deg/h^2", "deg/h²", "rad/s²"),
        );
        let polys: [(&str, &str, &Option<sagnac_compiler::ir::Poly>, &[Units]); 4] = [
            ("bias b_T(dT)", "dT", &sp.bias_t, &BIAS_T),
            ("bias b_Ṫ(Tdot)", "Tdot", &sp.bias_tdot, &BIAS_TDOT),
            ("SF ΔS_T(dT)", "dT", &sp.sf_t, &SF_T),
            ("SF ΔS_Ṫ(Tdot)", "Tdot", &sp.sf_tdot, &SF_TDOT),
        ];
        for (label, var, p, units) in polys {
            if let Some(p) = p {
                poly_rows(o, label, var, p, units);
            }
        }
    }
}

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
    let (what, unit) = match out.digital.as_ref().map(|d| d.quantity) {
        None => ("volts", "V"),
        Some(DigitalQuantity::Rate) => ("counts", "counts"),
        Some(DigitalQuantity::DeltaTheta) => {
            ("counts per second, before the Δθ register", "counts/s")
        }
    };
    let _ = writeln!(o, "  output (u = S·ω + S0·(b + n), {what})");
    row(
        o,
        4,
        "saturation",
        &if out.saturation {
            format!("at ±{} {unit}", sig6(clamp))
        } else {
            "off".into()
        },
    );
    if let Some(d) = &out.digital {
        let (q, lsb) = match d.quantity {
            DigitalQuantity::Rate => ("rate", eng(d.lsb.si, "deg/s", "deg/s", "rad/s")),
            DigitalQuantity::DeltaTheta => (
                "Δθ, remainder carried",
                eng(d.lsb.si, "arcsec", "arcsec", "rad"),
            ),
        };
        row(o, 4, "digital register", &format!("{q}, LSB {lsb}"));
        if let Some(b) = d.register_bits {
            row(o, 4, "register width", &format!("{b} bits"));
        }
        row(
            o,
            4,
            "internal sampling",
            &opt(&d.internal_rate, |x| format!("{} Hz", sig6(x))),
        );
        if let Some((f, _, _)) = &d.decimation {
            row(o, 4, "decimation filter", &format!("{f:?}"));
        }
    }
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
