//! The join from the runtime's analysis results to the spec writer: a thermal calibration or
//! a noise identification turned into the values [`super`] writes into a spec, so a
//! library user can close the loop (measure → spec) without the CLI.
//!
//! Needs the `analysis` feature (the runtime's calibration and identification types).

use sagnac_runtime::analysis::{NoiseFit, Term};
use sagnac_runtime::calibrate::{Calibration, Coef};

use super::{NoiseFit as SpecNoise, ThermalFit};
use crate::front::syntax::{self, Node};

/// The calibrated thermal model as the spec writer takes it: values and standard errors of
/// b_T, b_Ṫ, ΔS_T, ΔS_Ṫ (the Ṫ polynomials' constant terms are 0 by construction), the
/// calibrated range and reference, and `tau_warmup_s` for a spec that has no thermal section.
pub fn thermal_fit(cal: &Calibration, tau_warmup_s: f64) -> ThermalFit {
    let v4 = |c: &[Coef; 4]| [c[0].value, c[1].value, c[2].value, c[3].value];
    let s4 = |c: &[Coef; 4]| [c[0].std_err, c[1].std_err, c[2].std_err, c[3].std_err];
    ThermalFit {
        bias_t: v4(&cal.bias_t),
        bias_tdot: [0.0, cal.bias_tdot[1].value],
        sf_t: v4(&cal.sf_t),
        sf_tdot: [0.0, cal.sf_tdot[1].value],
        bias_t_se: s4(&cal.bias_t),
        bias_tdot_se: [0.0, cal.bias_tdot[1].std_err],
        sf_t_se: s4(&cal.sf_t),
        sf_tdot_se: [0.0, cal.sf_tdot[1].std_err],
        calibrated_k: cal.calibrated_k,
        t_ref_k: cal.t_ref_k,
        tau_warmup_s,
    }
}

/// A noise fit made on deg/s data as SI values for the spec: the fitted model's terms with
/// their standard error (an upper bound is written as 0), its Gauss–Markov terms replacing the
/// spec's list, and the bias-instability window. (Q fitted as low-passed angle noise is written
/// as its long-τ Q: the spec's `output.filter` carries the filter.)
pub fn spec_noise(f: &NoiseFit) -> SpecNoise {
    // The identification runs on deg/s data: one degree in SI, from the unit table.
    let si = super::si_of(1.0, "deg");
    let v = |t: Term| {
        if t.identified() {
            Some((t.value * si, t.std_err.map(|e| e * si)))
        } else {
            Some((0.0, None))
        }
    };
    let gauss_markov =
        f.gm.iter()
            .filter(|g| g.sigma.identified())
            .map(|g| (g.sigma.value * si, g.tc))
            .collect();
    SpecNoise {
        quantization_rad: v(f.q),
        arw_rad_per_sqrt_s: v(f.n),
        bias_instability_rad_s: v(f.b),
        rrw_rad_per_s_sqrt_s: v(f.k),
        rate_ramp_rad_s2: v(f.r),
        bias_instability_window_s: f.b_window.filter(|_| f.b.identified()),
        gauss_markov: Some(gauss_markov),
    }
}

/// Is `model.noise.bias_instability` written as a mapping (`value:`, `window:` …) in `src`?
/// [`super::noise_edits`] then replaces only its `value`. False when `src` does not
/// parse.
pub fn bi_is_map(src: &str) -> bool {
    let Ok(root) = syntax::parse("spec", src) else {
        return false;
    };
    let get = |n: &Node, key: &str| {
        n.as_map()
            .and_then(|m| m.iter().find(|(k, _)| k.key_text() == key))
            .map(|(_, v)| v.clone())
    };
    get(&root, "model")
        .and_then(|m| get(&m, "noise"))
        .and_then(|n| get(&n, "bias_instability"))
        .is_some_and(|b| b.as_map().is_some())
}

#[cfg(test)]
mod tests {
    use super::*;
    use sagnac_runtime::analysis::{FitPoint, Kind, identify};

    #[test]
    fn bias_instability_as_mapping_or_value() {
        let map = "model:\n  noise:\n    bias_instability:\n      value: 0.01 deg/h\n";
        assert!(bi_is_map(map));
        assert!(!bi_is_map(
            "model:\n  noise:\n    bias_instability: 0.01 deg/h\n"
        ));
        assert!(!bi_is_map("model: [unclosed"));
    }

    #[test]
    fn white_noise_fit_writes_n_and_clears_the_rest() {
        // Exact white-noise curve N = 1 deg/√s (as the fit's estimand E[ln σ̂²], which carries
        // the log bias ψ(ν/2) + ln(2/ν)): N identified, others bounds → 0, GM list empty.
        let pts: Vec<FitPoint> = (0..12)
            .map(|j| {
                let tau = 0.01 * 2f64.powi(j);
                let edf = 1e4 / 2f64.powi(j);
                let bias = sagnac_runtime::math::special::digamma(edf / 2.0) + (2.0 / edf).ln();
                FitPoint {
                    tau,
                    var: bias.exp() / tau,
                    edf,
                }
            })
            .collect();
        let fit = identify(&pts, Kind::Oadev).unwrap();
        let s = spec_noise(&fit);
        assert_eq!(s.quantization_rad, Some((0.0, None)));
        let (v, se) = s.arw_rad_per_sqrt_s.unwrap();
        let deg = crate::writeback::si_of(1.0, "deg");
        assert!(
            (v / deg - 1.0).abs() < 1e-6 && se.unwrap() > 0.0,
            "{v} {se:?}"
        );
        assert_eq!(s.gauss_markov, Some(vec![]));
    }
}
