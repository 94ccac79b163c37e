//! The calibration on simulated dwells of a hand-built IMU (the spec-level round trip is in
//! tests/imu_triad.rs).
// Rows and columns of 3-vectors and 3×3 matrices read clearer by index.
#![allow(clippy::needless_range_loop)]

use super::*;
use crate::imu::sim::ImuSimulator;
use crate::imu::tests::axis_model;
use crate::imu::{ImuModel, Triad};
use crate::kernel::triad::TriadTerms;

const G: f64 = 9.80665;

fn truth() -> (TriadTerms, TriadTerms) {
    let mis = [[0.0, 2e-4, -1e-4], [3e-4, 0.0, 1.5e-4], [-2e-4, 1e-4, 0.0]];
    let gyro = TriadTerms {
        bias: [1e-5, -2e-5, 5e-6],
        sensitivity: TriadTerms::sensitivity_from([1e-4, -2e-4, 3e-4], &mis, &[[0.0; 3]; 3]),
        g: [[5e-6, 1e-6, 0.0], [0.0, -4e-6, 2e-6], [1e-6, 0.0, 3e-6]],
        g2: [[0.0; 3]; 3],
    };
    let accel = TriadTerms {
        bias: [0.01, -0.02, 0.005],
        sensitivity: TriadTerms::sensitivity_from([5e-4, -3e-4, 2e-4], &mis, &[[0.0; 3]; 3]),
        ..TriadTerms::IDEAL
    };
    (gyro, accel)
}

/// Mean indicated outputs over each dwell, from the simulator and the single-axis
/// compensators (axis terms left in: the compensator is built with ideal ones).
fn dwells(model: &ImuModel, seed: u64, samples: usize) -> Vec<Dwell> {
    let dt = 0.01;
    let mut sim = ImuSimulator::new(model, seed, dt).unwrap();
    let mut ideal = model.clone();
    ideal.gyro.terms = TriadTerms::IDEAL;
    if let Some(a) = &mut ideal.accel {
        a.terms = TriadTerms::IDEAL;
    }
    let mut comp = ideal.compensator(dt).unwrap();
    standard_dwells(G, 1.0)
        .into_iter()
        .map(|(w, f)| {
            let (mut gs, mut acs) = ([0.0; 3], [0.0; 3]);
            for _ in 0..samples {
                let o = sim.step(&w, &f, 298.15);
                let a = o.accel.unwrap();
                let e = comp.compensate(
                    &o.gyro.map(|x| x.u_v),
                    &o.gyro.map(|x| x.temp_gyro_k),
                    &a.map(|x| x.u_v),
                    &a.map(|x| x.temp_gyro_k),
                );
                for i in 0..3 {
                    gs[i] += e.rate_rad_s[i] / samples as f64;
                    acs[i] += e.specific_force_m_s2[i] / samples as f64;
                }
            }
            Dwell {
                rate_rad_s: w,
                specific_force_m_s2: f,
                gyro: gs,
                accel: acs,
            }
        })
        .collect()
}

fn imu(noise: f64) -> ImuModel {
    let (gt, at) = truth();
    let axes = |p: &str| ["x", "y", "z"].map(|a| axis_model(&format!("{p}{a}"), noise, false));
    ImuModel {
        name: "cal".into(),
        axes: ["x", "y", "z"].map(String::from),
        gyro: Triad {
            axes: axes("g"),
            terms: gt,
        },
        accel: Some(Triad {
            axes: axes("a"),
            terms: at,
        }),
    }
}

#[test]
fn noise_free_dwells_give_the_terms_exactly() {
    let cal = calibrate(&dwells(&imu(0.0), 1, 2), Options::default()).unwrap();
    let (gt, at) = truth();
    for (fit, t) in [(&cal.gyro, &gt), (&cal.accel, &at)] {
        for i in 0..3 {
            assert!((fit.terms.bias[i] - t.bias[i]).abs() < 1e-12);
            for j in 0..3 {
                assert!((fit.terms.sensitivity[i][j] - t.sensitivity[i][j]).abs() < 1e-12);
                assert!((fit.terms.g[i][j] - t.g[i][j]).abs() < 1e-12);
            }
        }
    }
}

#[test]
fn noisy_dwells_land_within_three_standard_errors() {
    // White noise only, so dwell means are independent with equal variance and the t-based
    // SE is exact: each |error|/SE is t(dof = 24 − 7) distributed, P(|t| > 3) = 0.8 %.
    // Seed fixed for determinism; the ignored test below checks the coverage over many seeds.
    let cal = calibrate(&dwells(&imu(1e-4), 3, 200), Options::default()).unwrap();
    let (gt, at) = truth();
    assert_eq!(cal.gyro.dof, 17);
    let mut worst: f64 = 0.0;
    for (fit, t) in [(&cal.gyro, &gt), (&cal.accel, &at)] {
        for i in 0..3 {
            worst = worst.max((fit.terms.bias[i] - t.bias[i]).abs() / fit.std_err.bias[i]);
            for j in 0..3 {
                let k = (fit.terms.sensitivity[i][j] - t.sensitivity[i][j]).abs();
                worst = worst.max(k / fit.std_err.sensitivity[i][j]);
            }
        }
    }
    assert!(worst < 3.0, "worst |error|/SE = {worst}");
}

/// `cargo test -p sagnac-runtime --lib -- --ignored imu::calibrate::tests::coverage`
#[test]
#[ignore]
fn coverage_of_three_standard_errors_over_seeds() {
    let (gt, _) = truth();
    let (mut out, mut total) = (0, 0);
    for seed in 0..200 {
        let cal = calibrate(&dwells(&imu(1e-4), seed, 50), Options::default()).unwrap();
        for i in 0..3 {
            for j in 0..3 {
                let e = cal.gyro.terms.sensitivity[i][j] - gt.sensitivity[i][j];
                out += usize::from(e.abs() > 3.0 * cal.gyro.std_err.sensitivity[i][j]);
                total += 1;
            }
        }
    }
    // Expected rate 0.8 % (t, 17 dof); binomial 99 % bound on 1800 trials: < 1.6 %.
    let rate = out as f64 / total as f64;
    eprintln!(
        "{out} of {total} sensitivity coefficients outside 3 SE ({:.2} %)",
        100.0 * rate
    );
    assert!(rate < 0.016, "{out} of {total} outside 3 SE");
}

#[test]
fn refuses_inseparable_data() {
    let d = dwells(&imu(0.0), 1, 2);
    // G2 in a 1 g field is the bias.
    let e = calibrate(&d, Options { g2: true }).unwrap_err();
    assert!(e.to_string().contains("g²-sensitivity"), "{e}");
    // Static positions only: the scale factors are not determined.
    let e = calibrate(&d[..12], Options::default()).unwrap_err();
    assert!(e.to_string().contains("rotate the table"), "{e}");
    // Too few dwells.
    let e = calibrate(&d[..5], Options::default()).unwrap_err();
    assert!(e.to_string().contains("5 dwells"), "{e}");
}
