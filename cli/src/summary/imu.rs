//! The `imu:` section of `sagnac check`'s summary: each triad's coupling terms in
//! engineering units (rows in axis order), the accelerometers' own terms, the overridden axes.

use sagnac_compiler::expr::parse_unit;
use sagnac_compiler::ir::Model;
use sagnac_compiler::ir::imu::{AxisTerms, Imu, Mat3};

use super::format::{eng, row};
use crate::number::sig6;

/// `[a, b, c] unit` in `unit` (parseable).
fn vec_in(v: &[f64; 3], unit: &str) -> String {
    let u = parse_unit(unit).ok();
    let f = |x: f64| sig6(u.as_ref().map_or(x, |u| u.from_si(x)));
    format!("[{}, {}, {}] {unit}", f(v[0]), f(v[1]), f(v[2]))
}

fn matrix_rows(o: &mut String, label: &str, m: &Mat3, unit: &str, zero_diagonal: bool) {
    if m.iter().flatten().all(|v| *v == 0.0) {
        row(o, 4, label, "—");
        return;
    }
    for (i, r) in m.iter().enumerate() {
        let mut r = *r;
        if zero_diagonal {
            r[i] = 0.0;
        }
        row(o, 4, if i == 0 { label } else { "" }, &vec_in(&r, unit));
    }
}

fn terms(o: &mut String, t: &AxisTerms, bias_unit: &str, gyro: bool) {
    row(o, 4, "fixed bias", &vec_in(&t.bias, bias_unit));
    row(o, 4, "scale-factor error", &vec_in(&t.scale_factor, "ppm"));
    matrix_rows(o, "misalignment (rows)", &t.misalignment, "mrad", true);
    matrix_rows(o, "cross-axis (rows)", &t.cross_axis, "%", true);
    if gyro {
        matrix_rows(
            o,
            "g-sensitivity (rows)",
            &t.g_sensitivity,
            "deg/h/g",
            false,
        );
        matrix_rows(
            o,
            "g²-sensitivity (rows)",
            &t.g2_sensitivity,
            "deg/h/g^2",
            false,
        );
    }
}

fn overridden(axes: &[String; 3], models: &[Model; 3], shared: &Model) -> String {
    let names: Vec<&str> = (0..3)
        .filter(|&i| models[i] != *shared)
        .map(|i| axes[i].as_str())
        .collect();
    if names.is_empty() {
        "— (every axis as shared)".into()
    } else {
        names.join(", ")
    }
}

/// The summary lines of the `imu:` section.
pub fn imu(o: &mut String, imu: &Imu, shared: &Model) {
    row(o, 0, "imu", &format!("axes {}", imu.axes.join(", ")));
    row(
        o,
        2,
        "gyro triad",
        "the datasheet and model above, per axis",
    );
    row(
        o,
        4,
        "axes overridden",
        &overridden(&imu.axes, &imu.gyro.models, shared),
    );
    terms(o, &imu.gyro.terms, "deg/h", true);
    let Some(a) = &imu.accel else {
        row(o, 2, "accelerometer triad", "— (none)");
        return;
    };
    row(o, 2, "accelerometer triad", "its own terms, per axis");
    row(
        o,
        4,
        "range",
        &format!("±{}", eng(a.range.si, "g", "g", "m/s²")),
    );
    let s0 = if a.scale_factor.text.is_empty() {
        "— (output in m/s²)".to_owned()
    } else {
        eng(a.scale_factor.si, "V/(m/s^2)", "V/(m/s²)", "V/(m/s²)")
    };
    row(o, 4, "scale factor S0", &s0);
    let per = |f: &dyn Fn(&Model) -> f64| [0, 1, 2].map(|i| f(&a.models[i]));
    let q = |x: &Option<sagnac_compiler::ir::Quantity>| x.as_ref().map_or(0.0, |q| q.si);
    row(
        o,
        4,
        "VRW",
        &vec_in(&per(&|m| q(&m.noise.arw)), "mg/sqrt(Hz)"),
    );
    let bi = per(&|m| {
        m.noise
            .bias_instability
            .as_ref()
            .map_or(0.0, |b| b.value.si)
    });
    row(o, 4, "bias instability B", &vec_in(&bi, "mg"));
    row(
        o,
        4,
        "accel. random walk",
        &vec_in(&per(&|m| q(&m.noise.rrw)), "mg/sqrt(h)"),
    );
    row(
        o,
        4,
        "turn-on bias (1σ)",
        &vec_in(&per(&|m| q(&m.turn_on.bias)), "mg"),
    );
    row(
        o,
        4,
        "turn-on SF (1σ)",
        &vec_in(&per(&|m| q(&m.turn_on.scale_factor)), "ppm"),
    );
    terms(o, &a.terms, "mg", false);
}
