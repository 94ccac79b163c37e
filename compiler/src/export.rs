//! `sagnac export --matlab`: a MATLAB script that builds the spec's IMU as an `imuSensor`
//! (Navigation/Sensor Fusion Toolbox) from `gyroparams` and `accelparams`, every number in
//! SI, and lists in comments what `imuSensor` cannot express.
//!
//! Term by term (MATLAB's documented units): `MeasurementRange` = range; `Resolution` = one
//! count of a rate register (1/S0); `ConstantBias` = the fixed bias b; `AxesMisalignment` =
//! the off-diagonal of K (misalignment + cross-axis) in %, as MATLAB's 3×3 form (row = the
//! sensor axis); `NoiseDensity` = N (ARW, or VRW
//! for the accelerometers: rad/s/√Hz = rad/√s); `RandomWalk` = K (RRW, rad/s·√Hz);
//! `BiasInstability` = B; `TemperatureBias` = the linear b_T coefficient, `TemperatureScaleFactor`
//! = the linear ΔS_T coefficient in %/°C; `AccelerationBias` = the diagonal of G.
//!
//! Spec text reaches the script only as a comment, stripped of line breaks and control
//! characters (docs/security.md): a comment cannot run code.

use std::fmt::Write as _;

use sagnac_runtime::imu::{ImuModel, Triad};
use sagnac_runtime::kernel::triad::TriadTerms;
use sagnac_runtime::model::{DigitalQuantity, GyroModel};

use crate::ir::Ir;

/// The MATLAB script for `ir` (an `imu:` spec, or one gyro used on all three axes).
pub fn matlab(ir: &Ir) -> String {
    let imu = ir.imu_model().unwrap_or_else(|| {
        let g = ir.model();
        ImuModel {
            name: ir.gyro.clone(),
            axes: ["x", "y", "z"].map(String::from),
            gyro: Triad {
                axes: [g.clone(), g.clone(), g],
                terms: TriadTerms::IDEAL,
            },
            accel: None,
        }
    });
    let fs = ir.scenes.first().map(|s| s.sample_rate.si);
    let mut s = String::new();
    let name = comment_text(&ir.gyro);
    let _ = writeln!(
        s,
        "% imuSensor for `{name}`, written by `sagnac export --matlab`."
    );
    let _ = writeln!(
        s,
        "% Every value in SI (rad, s, m, K). Needs the Navigation or Sensor Fusion Toolbox."
    );
    if ir.imu.is_none() {
        let _ = writeln!(
            s,
            "% A single-gyro spec: its gyro on all three axes, ideal accelerometers."
        );
    }
    s.push('\n');
    let mut lost = Vec::new();
    triad(&mut s, "gyro", "gyroparams", &imu.gyro, true, &mut lost);
    if let Some(a) = &imu.accel {
        triad(&mut s, "accel", "accelparams", a, false, &mut lost);
    }
    let fs_text = fs.map_or_else(|| "100".to_owned(), num);
    let _ = writeln!(
        s,
        "imu = imuSensor('accel-gyro', 'SampleRate', {fs_text}, 'Gyroscope', gyro{});",
        if imu.accel.is_some() {
            ", 'Accelerometer', accel"
        } else {
            ""
        }
    );
    if fs.is_none() {
        s.push_str("% (the spec has no scene: 100 Hz is a placeholder sample rate)\n");
    }
    s.push_str("\n% What imuSensor cannot express (simulate these with sagnac):\n");
    if lost.is_empty() {
        s.push_str("%   nothing: every term of this spec is above.\n");
    }
    let mut seen = Vec::new();
    for l in lost {
        if seen.contains(&l) {
            continue;
        }
        seen.push(l.clone());
        let _ = writeln!(s, "%   - {l}");
    }
    s
}

/// One triad's parameter object.
fn triad(s: &mut String, var: &str, ctor: &str, t: &Triad, gyro: bool, lost: &mut Vec<String>) {
    let a = &t.axes;
    let per_axis = |f: &dyn Fn(&GyroModel) -> f64| vec3([f(&a[0]), f(&a[1]), f(&a[2])]);
    let unit = if gyro { "rad/s" } else { "m/s^2" };
    let _ = writeln!(s, "{var} = {ctor}( ...");
    let mut props: Vec<(String, String)> = vec![
        ("MeasurementRange".into(), num(a[0].range_rad_s)),
        ("ConstantBias".into(), vec3(t.terms.bias)),
        ("AxesMisalignment".into(), misalignment_percent(&t.terms)),
        (
            "NoiseDensity".into(),
            per_axis(&|m| m.noise.arw_rad_per_sqrt_s),
        ),
        (
            "BiasInstability".into(),
            per_axis(&|m| m.noise.bias_instability_rad_s),
        ),
        (
            "RandomWalk".into(),
            per_axis(&|m| m.noise.rrw_rad_per_s_sqrt_s),
        ),
    ];
    if let Some(d) = &a[0].output.digital
        && d.quantity == DigitalQuantity::Rate
    {
        props.push((
            "Resolution".into(),
            num(1.0 / a[0].scale_factor_v_per_rad_s),
        ));
    } else if a[0].output.digital.is_some() {
        lost.push(format!(
            "{var}: the Δθ register (angle counts with the remainder carried)"
        ));
    }
    if a.iter().any(|m| m.thermal.is_some()) {
        let c = |m: &GyroModel, f: &dyn Fn(&sagnac_runtime::model::Thermal) -> f64| {
            m.thermal.as_ref().map_or(0.0, f)
        };
        let tb = [0, 1, 2].map(|i| c(&a[i], &|th| th.bias_t[1]));
        let ts = [0, 1, 2].map(|i| c(&a[i], &|th| 100.0 * th.sf_t[1]));
        props.push(("TemperatureBias".into(), vec3(tb)));
        props.push(("TemperatureScaleFactor".into(), vec3(ts)));
    }
    if gyro {
        let g = &t.terms.g;
        props.push(("AccelerationBias".into(), vec3([g[0][0], g[1][1], g[2][2]])));
        if (0..3).any(|i| (0..3).any(|j| i != j && g[i][j] != 0.0)) {
            lost.push(
                "gyro: off-diagonal g-sensitivity (MATLAB's AccelerationBias is per axis)".into(),
            );
        }
        if t.terms.g2.iter().flatten().any(|v| *v != 0.0) {
            lost.push("gyro: g²-sensitivity".into());
        }
    }
    let n = props.len();
    for (k, (p, v)) in props.iter().enumerate() {
        let sep = if k + 1 == n { ");" } else { ", ..." };
        let _ = writeln!(s, "    '{p}', {v}{sep}");
    }
    let _ = writeln!(
        s,
        "% {var}: units {unit}; NoiseDensity per √Hz, RandomWalk times √Hz.\n"
    );
    let sf = t.terms.sensitivity;
    if (0..3).any(|i| sf[i][i] != 1.0) {
        lost.push(format!(
            "{var}: fixed scale-factor errors [{}] (MATLAB has no constant scale-factor term)",
            [0, 1, 2]
                .map(|i| format!("{:.6e}", sf[i][i] - 1.0))
                .join(", ")
        ));
    }
    for m in a {
        lost_terms(var, m, lost);
    }
}

/// The single-axis terms `imuSensor` has no parameter for.
fn lost_terms(var: &str, m: &GyroModel, lost: &mut Vec<String>) {
    let n = &m.noise;
    let mut say = |cond: bool, what: &str| {
        if cond {
            lost.push(format!("{var}: {what}"));
        }
    };
    say(
        n.bias_instability_rad_s > 0.0,
        "the flat bias-instability floor (MATLAB filters white noise with BiasInstabilityCoefficients; its Allan curve is not flat)",
    );
    say(n.quantization_rad > 0.0, "angle quantization Q");
    say(n.rate_ramp_rad_s2 > 0.0, "rate ramp R");
    say(!n.gauss_markov.is_empty(), "Gauss-Markov terms");
    say(
        m.turn_on.bias_rad_s > 0.0 || m.turn_on.scale_factor > 0.0,
        "turn-on (run-to-run) bias and scale-factor draws",
    );
    if let Some(th) = &m.thermal {
        say(
            th.bias_t[2..]
                .iter()
                .chain(&th.sf_t[2..])
                .any(|c| *c != 0.0),
            "quadratic and cubic thermal terms",
        );
        say(
            th.bias_tdot[1] != 0.0 || th.sf_tdot[1] != 0.0,
            "temperature-rate (Ṫ) terms",
        );
        say(true, "the warm-up lag from ambient to sensor temperature");
        say(
            th.bias_t[0] != 0.0,
            "the constant b_T(0) term at the reference temperature",
        );
    }
    say(m.output.filter_hz.is_some(), "the output bandwidth filter");
    say(m.output.adc_lsb_v.is_some(), "the analog chain's ADC");
}

fn misalignment_percent(t: &TriadTerms) -> String {
    let k = &t.sensitivity;
    let row = |i: usize| {
        (0..3)
            .map(|j| {
                if i == j {
                    "0".into()
                } else {
                    num(100.0 * k[i][j])
                }
            })
            .collect::<Vec<_>>()
            .join(" ")
    };
    format!("[{}; {}; {}]", row(0), row(1), row(2))
}

fn vec3(v: [f64; 3]) -> String {
    format!("[{} {} {}]", num(v[0]), num(v[1]), num(v[2]))
}

/// A finite f64 as MATLAB reads it back exactly (shortest round trip).
fn num(v: f64) -> String {
    if v == 0.0 {
        "0".into()
    } else {
        format!("{v:e}")
    }
}

/// Spec text as one comment line: no line breaks or control characters.
fn comment_text(s: &str) -> String {
    let breaks = |c: char| c.is_control() || matches!(c, '\u{2028}' | '\u{2029}');
    s.chars().map(|c| if breaks(c) { ' ' } else { c }).collect()
}

#[cfg(test)]
mod tests {
    #[test]
    fn spec_text_cannot_leave_the_comment() {
        assert_eq!(
            super::comment_text("a\nsystem('rm')\r\u{2028}"),
            "a system('rm')  "
        );
    }
}
