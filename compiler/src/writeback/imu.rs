//! Writing a triad calibration back into the `imu:` section: fixed biases, scale-factor
//! errors, misalignment (the fit's off-diagonal of K, which holds misalignment and cross-axis
//! together, so `cross_axis` is cleared) and g-sensitivity, each with its 1σ under `std_err:`.

use super::{Edit, Val, in_unit, num};

/// One triad's fitted coupling terms in SI, with 1σ standard errors of the same shape.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct TriadCal {
    /// Fixed bias per axis (rad/s or m/s²).
    pub bias: [f64; 3],
    /// Fixed scale-factor error per axis.
    pub scale_factor_error: [f64; 3],
    /// Off-diagonal of K (misalignment + cross-axis), rad; the diagonal is ignored.
    pub misalignment: [[f64; 3]; 3],
    /// g-sensitivity, rad/s per m/s² (gyros only).
    pub g_sensitivity: Option<[[f64; 3]; 3]>,
}

fn list(v: &[f64; 3], unit: &str) -> String {
    let item = |x: f64| {
        if x == 0.0 {
            "0".to_string()
        } else {
            format!("{} {unit}", num(in_unit(x, unit)))
        }
    };
    format!("[{}, {}, {}]", item(v[0]), item(v[1]), item(v[2]))
}

fn matrix(m: &[[f64; 3]; 3], unit: &str, zero_diagonal: bool) -> String {
    let rows: Vec<String> = (0..3)
        .map(|i| {
            let mut r = m[i];
            if zero_diagonal {
                r[i] = 0.0;
            }
            list(&r, unit)
        })
        .collect();
    format!("[{}]", rows.join(", "))
}

fn key_comment(path: Vec<String>, note: &str) -> Edit {
    Edit {
        path,
        value: Val::KeyComment,
        note: Some(note.into()),
    }
}

/// The edits for `imu.gyro` (rate units) or `imu.accel` (acceleration units).
pub fn triad_edits(section: &str, fit: &TriadCal, se: &TriadCal, note: &str) -> Vec<Edit> {
    let bias_unit = if section == "gyro" { "deg/h" } else { "mg" };
    let path = |k: &str| -> Vec<String> { vec!["imu".into(), section.into(), k.into()] };
    let at = |k: &str, text: String, note: &str| Edit {
        path: path(k),
        value: Val::Text(text),
        note: Some(note.into()),
    };
    let mut edits = vec![
        at("bias", list(&fit.bias, bias_unit), note),
        at(
            "scale_factor_error",
            list(&fit.scale_factor_error, "ppm"),
            note,
        ),
        at(
            "misalignment",
            matrix(&fit.misalignment, "mrad", true),
            note,
        ),
        at(
            "cross_axis",
            "{}".into(),
            "in misalignment: a calibration sees their sum",
        ),
    ];
    // A block value's key line keeps its own comment (e.g. "ILLUSTRATIVE"): replace it.
    edits.push(key_comment(path("misalignment"), note));
    let mut std_err = vec![
        ("bias".to_string(), Val::Text(list(&se.bias, bias_unit))),
        (
            "scale_factor_error".to_string(),
            Val::Text(list(&se.scale_factor_error, "ppm")),
        ),
        (
            "misalignment".to_string(),
            Val::Text(matrix(&se.misalignment, "mrad", true)),
        ),
    ];
    if let (Some(g), Some(gs)) = (&fit.g_sensitivity, &se.g_sensitivity) {
        edits.push(at("g_sensitivity", matrix(g, "deg/h/g", false), note));
        edits.push(key_comment(path("g_sensitivity"), note));
        std_err.push((
            "g_sensitivity".to_string(),
            Val::Text(matrix(gs, "deg/h/g", false)),
        ));
    }
    edits.push(Edit {
        path: path("std_err"),
        value: Val::Map(std_err),
        note: Some("1σ".into()),
    });
    edits
}

/// A runtime triad fit as values to write (feature `analysis`).
#[cfg(feature = "analysis")]
pub fn triad_cal(
    fit: &sagnac_runtime::imu::calibrate::TriadFit,
    gyro: bool,
) -> (TriadCal, TriadCal) {
    let conv = |t: &sagnac_runtime::kernel::triad::TriadTerms, se: bool| TriadCal {
        bias: t.bias,
        scale_factor_error: [0, 1, 2].map(|i| t.sensitivity[i][i] - if se { 0.0 } else { 1.0 }),
        misalignment: t.sensitivity,
        g_sensitivity: gyro.then_some(t.g),
    };
    (conv(&fit.terms, false), conv(&fit.std_err, true))
}
