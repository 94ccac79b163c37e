//! The thermal calibration's report (`sagnac calibrate`, the demo): coefficients in
//! engineering units with their standard errors.

use std::fmt::Write as _;

use sagnac_runtime::calibrate::{Calibration, Coef, StdErrMethod};

use crate::args::{C0, DEG, DEG_H};
use crate::number::fmt4;

/// Engineering-unit rows: (name, SI coefficient, factor to the unit, unit).
pub fn coefficient_rows(cal: &Calibration) -> Vec<(String, Coef, f64, &'static str)> {
    let mut rows = Vec::new();
    let bias_units = ["deg/h", "deg/h/K", "deg/h/K^2", "deg/h/K^3"];
    let sf_units = ["ppm", "ppm/K", "ppm/K^2", "ppm/K^3"];
    for (i, (c, unit)) in cal.bias_t.iter().zip(bias_units).enumerate() {
        rows.push((format!("b_T[{i}]"), *c, DEG_H, unit));
    }
    rows.push((
        "b_Tdot[1]".into(),
        cal.bias_tdot[1],
        DEG_H / 60.0,
        "deg/h/(K/min)",
    ));
    for (i, (c, unit)) in cal.sf_t.iter().zip(sf_units).enumerate() {
        rows.push((format!("dS_T[{i}]"), *c, 1e6, unit));
    }
    rows.push((
        "dS_Tdot[1]".into(),
        cal.sf_tdot[1],
        1e6 / 60.0,
        "ppm/(K/min)",
    ));
    rows
}

/// The header lines: samples, range, Ṫ window, design quality, standard-error method.
fn design(s: &mut String, shown: &str, cal: &Calibration) {
    let _ = writeln!(
        s,
        "# thermal calibration of {shown}: {} samples at {} Hz, {} fitted ({} at the output range, {} settling)",
        cal.samples,
        fmt4(1.0 / cal.dt),
        cal.used,
        cal.excluded_saturated,
        cal.excluded_settling
    );
    let _ = writeln!(
        s,
        "calibrated range: {:.2} degC .. {:.2} degC (reference {:.2} degC); |Tdot| up to {} K/min",
        cal.calibrated_k.0 - C0,
        cal.calibrated_k.1 - C0,
        cal.t_ref_k - C0,
        fmt4(cal.tdot_max_k_s * 60.0)
    );
    let win = 2 * cal.window.half_width + 1;
    if cal.window_given {
        let _ = writeln!(
            s,
            "Tdot: Savitzky-Golay, window {win} samples ({} s), given",
            fmt4(win as f64 * cal.dt)
        );
    } else {
        let _ = writeln!(
            s,
            "Tdot: Savitzky-Golay, window {win} samples ({} s) by the MSE rule (sigma_T {} K, rms T''' {} K/s^3)",
            fmt4(win as f64 * cal.dt),
            fmt4(cal.window.sigma_t),
            fmt4(cal.window.t3_rms)
        );
    }
    let _ = writeln!(
        s,
        "design: equilibrated condition number {}, Tdot independent of T {:.1} %, {} Gauss-Newton steps",
        fmt4(cal.condition),
        100.0 * cal.tdot_independence,
        cal.gauss_newton_steps
    );
    let _ = writeln!(
        s,
        "standard errors: {}",
        match cal.std_err {
            StdErrMethod::NoiseModel => "from the spec's noise model (correlated noise included)",
            StdErrMethod::WhiteResidual => "white residual (optimistic if the noise is correlated)",
        }
    );
}

/// Fixed-precision report (stable for snapshots: 4 significant digits).
pub fn report(shown: &str, cal: &Calibration) -> String {
    let mut s = String::new();
    design(&mut s, shown, cal);
    let _ = writeln!(s, "{:<11} {:>13} {:>11}  unit", "term", "value", "std_err");
    let _ = writeln!(
        s,
        "{:<11} {:>13} {:>11}  mV/(deg/s)",
        "S0",
        fmt4(cal.scale_factor.value * 1e3 / DEG),
        fmt4(cal.scale_factor.std_err * 1e3 / DEG)
    );
    for (name, c, k, unit) in coefficient_rows(cal) {
        if name.contains("Tdot") && c.value == 0.0 && c.std_err == 0.0 {
            let _ = writeln!(s, "{name:<11} {:>13} {:>11}  {unit}", "not fitted", "-");
            continue;
        }
        let _ = writeln!(
            s,
            "{name:<11} {:>13} {:>11}  {unit}",
            fmt4(c.value * k),
            fmt4(c.std_err * k)
        );
    }
    let _ = write!(
        s,
        "residual rms {} deg/h",
        fmt4(cal.residual_rms_rad_s * DEG_H)
    );
    if let Some(p) = cal.predicted_rms_rad_s {
        let _ = write!(s, " (noise model predicts {} deg/h", fmt4(p * DEG_H));
        let ratio = cal.residual_rms_rad_s / p;
        if !(0.8..=1.25).contains(&ratio) {
            let _ = write!(
                s,
                "; the ratio {ratio:.2} says the noise section or the model does not match this gyro"
            );
        }
        s.push(')');
    }
    s.push('\n');
    s
}
