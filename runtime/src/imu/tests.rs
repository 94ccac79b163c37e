//! The triad's round trips: compensate(simulate(ω, f)) = ω.
// Rows and columns of 3-vectors and 3×3 matrices read clearer by index.
#![allow(clippy::needless_range_loop)]

use super::*;
use crate::kernel::triad::{Mat3, Vec3};
use crate::model::{BiGenerator, Noise, OutputChain, Thermal, TurnOn};
use proptest::prelude::*;

/// The compiler's limits (compiler/src/check/imu.rs), as the property ranges.
const MIS: f64 = 0.05; // rad
const CROSS: f64 = 0.1; // ratio
const SF: f64 = 0.1; // ratio
const G_SENS: f64 = 1.78e-3; // 1 deg/s/g in rad/s per m/s²
const G2_SENS: f64 = 1.81e-5; // 0.1 deg/s/g² in rad/s per (m/s²)²

pub(crate) fn axis_model(name: &str, noise: f64, thermal: bool) -> GyroModel {
    GyroModel {
        name: name.into(),
        range_rad_s: 1e3,
        scale_factor_v_per_rad_s: 0.4,
        noise: Noise {
            quantization_rad: 0.0,
            arw_rad_per_sqrt_s: noise,
            bias_instability_rad_s: 0.0,
            bias_instability_generator: BiGenerator {
                tau_lo_s: 0.1,
                tau_hi_s: 1e4,
                sections_per_decade: 2.0,
            },
            rrw_rad_per_s_sqrt_s: 0.0,
            rate_ramp_rad_s2: 0.0,
            gauss_markov: Vec::new(),
        },
        turn_on: TurnOn::default(),
        // T terms only: the compensator's causal Ṫ estimate is not the simulator's Ṫ.
        thermal: thermal.then_some(Thermal {
            tau_warmup_s: 60.0,
            t_ref_k: 298.15,
            bias_t: [1e-5, 2e-7, 0.0, 0.0],
            bias_tdot: [0.0; 2],
            sf_t: [1e-4, 3e-5, 0.0, 0.0],
            sf_tdot: [0.0; 2],
            calibrated_k: (233.15, 333.15),
        }),
        output: OutputChain::default(),
    }
}

fn vec3(r: f64) -> impl Strategy<Value = Vec3> {
    [-r..r, -r..r, -r..r]
}

fn mat3(r: f64, diagonal: bool) -> impl Strategy<Value = Mat3> {
    [vec3(r), vec3(r), vec3(r)].prop_map(move |mut m| {
        if !diagonal {
            for (i, row) in m.iter_mut().enumerate() {
                row[i] = 0.0;
            }
        }
        m
    })
}

fn terms(gyro: bool) -> impl Strategy<Value = TriadTerms> {
    let (g, g2) = if gyro { (G_SENS, G2_SENS) } else { (0.0, 0.0) };
    (
        vec3(if gyro { 0.01 } else { 0.5 }),
        vec3(SF),
        mat3(MIS, false),
        mat3(CROSS, false),
        mat3(g.max(f64::MIN_POSITIVE), true),
        mat3(g2.max(f64::MIN_POSITIVE), true),
    )
        .prop_map(move |(bias, sf, mis, cross, gm, g2m)| TriadTerms {
            bias,
            sensitivity: TriadTerms::sensitivity_from(sf, &mis, &cross),
            g: if gyro { gm } else { [[0.0; 3]; 3] },
            g2: if gyro { g2m } else { [[0.0; 3]; 3] },
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    /// The kernel alone: the axis terms of both triads, inverted.
    #[test]
    fn axis_terms_round_trip(
        gt in terms(true),
        at in terms(false),
        omega in vec3(10.0),
        f in vec3(10.0 * 9.80665),
    ) {
        let inv = ImuInverse {
            gyro: TriadInverse::new(gt).unwrap(),
            accel: TriadInverse::new(at).unwrap(),
        };
        let (w, f2) = inv.compensate(&gt.indicated(&omega, &f), &at.indicated(&f, &[0.0; 3]));
        for i in 0..3 {
            prop_assert!((w[i] - omega[i]).abs() < 1e-12, "ω[{}]: {} vs {}", i, w[i], omega[i]);
            prop_assert!((f2[i] - f[i]).abs() < 1e-10, "f[{}]: {} vs {}", i, f2[i], f[i]);
        }
    }

    /// Through the six single-axis simulators (thermal, output chain) and compensators.
    #[test]
    fn simulator_and_compensator_round_trip(
        gt in terms(true),
        at in terms(false),
        omega in vec3(10.0),
        f in vec3(10.0 * 9.80665),
        ambient in 263.15f64..323.15,
    ) {
        let axes = |p: &str| ["x", "y", "z"].map(|a| axis_model(&format!("{p}{a}"), 0.0, true));
        let model = ImuModel {
            name: "rt".into(),
            axes: ["x", "y", "z"].map(String::from),
            gyro: Triad { axes: axes("g"), terms: gt },
            accel: Some(Triad { axes: axes("a"), terms: at }),
        };
        let dt = 0.01;
        let mut sim = sim::ImuSimulator::new(&model, 1, dt).unwrap();
        let mut comp = model.compensator(dt).unwrap();
        for _ in 0..20 {
            let out = sim.step(&omega, &f, ambient);
            let acc = out.accel.unwrap();
            let est = comp.compensate(
                &out.gyro.map(|o| o.u_v),
                &out.gyro.map(|o| o.temp_gyro_k),
                &acc.map(|o| o.u_v),
                &acc.map(|o| o.temp_gyro_k),
            );
            for i in 0..3 {
                let e = (est.rate_rad_s[i] - omega[i]).abs();
                prop_assert!(e < 1e-12, "ω[{}] off by {:e}", i, e);
            }
        }
    }
}

#[test]
fn g_sensitivity_is_removed_with_the_compensated_specific_force() {
    // Without the accelerometers' inverse the g-sensitivity would stay: check it is there
    // in the raw indication and gone after compensation.
    let mut gt = TriadTerms::IDEAL;
    gt.g[2][2] = G_SENS;
    let mut at = TriadTerms::IDEAL;
    at.sensitivity[2][2] = 1.01;
    let f = [0.0, 0.0, -9.80665];
    let y = gt.indicated(&[0.0; 3], &f);
    assert!((y[2] + G_SENS * 9.80665).abs() < 1e-15);
    let inv = ImuInverse {
        gyro: TriadInverse::new(gt).unwrap(),
        accel: TriadInverse::new(at).unwrap(),
    };
    let (w, _) = inv.compensate(&y, &at.indicated(&f, &[0.0; 3]));
    assert!(w.iter().all(|v| v.abs() < 1e-18), "{w:?}");
}

#[test]
fn channels_have_independent_seeds() {
    let s: Vec<u64> = (0..6).map(|c| sim::channel_seed(7, c)).collect();
    for i in 0..6 {
        for j in 0..i {
            assert_ne!(s[i], s[j]);
        }
    }
    assert_eq!(sim::channel_seed(7, 2), s[2]);
}
