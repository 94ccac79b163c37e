//! (4) Compensator: generic f64, generated f64 and f32, and the Ṫ estimator settings, as
//! ns/sample against the residual error on the thermal-chamber scene of spec/vg910q.yaml.
// The timed loops index the recording and the output in step, like firmware would.
#![allow(clippy::needless_range_loop)]

use std::hint::black_box;

use sagnac_runtime::compensator::{Compensator, CompensatorParams};
use sagnac_runtime::model::{GyroModel, Noise, Scene};
use sagnac_runtime::scene::SceneSim;
use sagnac_runtime::stream::{Stream, TermId};
use sagnac_runtime::tdot::TdotConfig;
use sagnac_runtime::thermal::ThermalCoeffs;

use crate::scenes::{comp_f32, comp_f64};
use crate::sim::load;
use crate::timing::{g3, machine_line, median_s};

const DEG_H: f64 = std::f64::consts::PI / 180.0 / 3600.0;
/// Temperature-sensor noise, K (1σ white per sample; math-reference §4.3's sensor).
const SENSOR_K: f64 = 0.01;
/// Passes over the scene per timed run (a run of ≥ 0.1 s keeps the CPU clock's tick
/// granularity below a few %).
const PASSES: usize = 8;

struct Rec {
    u: Vec<f64>,
    temp: Vec<f64>,
    rate: Vec<f64>,
}

/// The scene without noise and turn-on draws: the residual is then the compensator's own
/// error (Ṫ estimation, sensor noise, arithmetic), not the gyro's noise.
fn noiseless(m: &GyroModel) -> GyroModel {
    let mut m = m.clone();
    m.noise = Noise {
        quantization_rad: 0.0,
        arw_rad_per_sqrt_s: 0.0,
        bias_instability_rad_s: 0.0,
        rrw_rad_per_s_sqrt_s: 0.0,
        rate_ramp_rad_s2: 0.0,
        gauss_markov: vec![],
        ..m.noise
    };
    m.turn_on.bias_rad_s = 0.0;
    m.turn_on.scale_factor = 0.0;
    m
}

/// (rms, max) of |ω′ − ω| in deg/h over samples the compensator did not flag, and the
/// number of such samples.
fn residual(est: &[(f64, bool)], rate: &[f64]) -> (f64, f64, usize) {
    let (mut s2, mut mx, mut n) = (0.0, 0.0f64, 0usize);
    for (&(w, ok), &r) in est.iter().zip(rate) {
        if ok {
            let e = (w - r) / DEG_H;
            s2 += e * e;
            mx = mx.max(e.abs());
            n += 1;
        }
    }
    ((s2 / n.max(1) as f64).sqrt(), mx, n)
}

/// The noiseless chamber run, its temperature read through a noisy sensor; and its period.
fn recording(model: &GyroModel, scene: &Scene) -> Result<(Rec, f64), String> {
    let clean = noiseless(model);
    let sim = SceneSim::new(&clean, scene, None, None).map_err(|e| e.to_string())?;
    let dt = sim.dt();
    let mut noise = Stream::new(7, TermId::User(0));
    let mut rec = Rec {
        u: vec![],
        temp: vec![],
        rate: vec![],
    };
    for s in sim {
        rec.u.push(s.u_v);
        rec.temp.push(s.temp_gyro_k + SENSOR_K * noise.normal());
        rec.rate.push(s.rate_true_rad_s);
    }
    Ok((rec, dt))
}

/// The runtime compensator with several Ṫ windows, and without the Ṫ terms at all.
fn runtime_variants(model: &GyroModel) -> Result<Vec<(String, String, CompensatorParams)>, String> {
    let base = CompensatorParams::from_model(model, TdotConfig::default());
    let mut variants: Vec<(String, String, CompensatorParams)> = Vec::new();
    for (block, window) in [(1.0, 30), (1.0, 60), (1.0, 120), (1.0, 240), (2.0, 120)] {
        let mut p = base;
        p.tdot = TdotConfig {
            block_s: block,
            window_blocks: window,
        };
        let def = if (block, window) == (1.0, 120) {
            " (default)"
        } else {
            ""
        };
        variants.push((
            "runtime f64".into(),
            format!("{block} s blocks × {window}{def}"),
            p,
        ));
    }
    let mut no_tdot = base;
    if let Some((th, range)) = base.thermal {
        let t = model.thermal.as_ref().ok_or("vg910q has a thermal model")?;
        no_tdot.thermal = Some((
            ThermalCoeffs::new(th.t_ref_k, t.bias_t, [0.0; 2], t.sf_t, [0.0; 2]),
            range,
        ));
    }
    variants.push((
        "runtime f64".into(),
        "none (Ṫ terms ignored)".into(),
        no_tdot,
    ));
    Ok(variants)
}

pub fn run() -> Result<(), String> {
    let (model, scene) = load("spec/vg910q.yaml", "thermal_chamber")?;
    let (rec, dt) = recording(&model, &scene)?;
    let n = rec.u.len();
    println!("## 4. Compensator: f64 against f32, and the Ṫ estimator\n");
    println!("Machine: {}.", machine_line());
    println!(
        "Command: `sagnac-bench comp` (bench/src/comp.rs). Input: spec/vg910q.yaml scene \
         `thermal_chamber` ({n} samples at {} Hz, rate steps to ±150 deg/s, soaks and ramps of \
         ±1 and ±2 K/min) simulated **without noise and turn-on draws**, gyro temperature \
         read through a sensor with {SENSOR_K} K white noise; the compensator knows the true \
         thermal polynomials. Residual = ω′ − ω over the samples it did not flag (saturated, \
         Ṫ warm-up, out of range), so it is the compensator's own error. Time: all samples \
         through `compensate`, median of 5 runs.\n",
        1.0 / dt
    );
    println!(
        "| compensator | Ṫ estimator | ns/sample | rms residual [deg/h] | max residual [deg/h] | samples used |"
    );
    println!("|---|---|---|---|---|---|");
    let row = |name: &str, tdot: &str, t: f64, est: &[(f64, bool)]| {
        let (rms, mx, used) = residual(est, &rec.rate);
        println!(
            "| {name} | {tdot} | {} | {} | {} | {used} |",
            g3(t / (PASSES * n) as f64 * 1e9),
            g3(rms),
            g3(mx)
        );
    };
    let mut est = vec![(0.0, false); n];

    for (name, tdot, p) in runtime_variants(&model)? {
        let mut run = || {
            for _ in 0..PASSES {
                let mut c = Compensator::new(p, dt).expect("valid compensator");
                for i in 0..n {
                    let e = c.compensate(rec.u[i], rec.temp[i]);
                    est[i] = (e.rate_rad_s, e.flags.is_empty());
                }
                black_box(&est);
            }
        };
        let t = median_s(&mut run);
        row(&name, &tdot, t, &est);
    }

    let t = median_s(|| {
        for _ in 0..PASSES {
            let mut c = comp_f64::Compensator::new(dt);
            for i in 0..n {
                let e = c.compensate(rec.u[i], rec.temp[i]);
                est[i] = (e.rate_rad_s, e.flags.is_empty());
            }
            black_box(&est);
        }
    });
    row("generated f64", "1 s blocks × 120 (default)", t, &est);
    let f64_est = est.clone();

    let t = median_s(|| {
        for _ in 0..PASSES {
            let mut c = comp_f32::Compensator::new(dt);
            for i in 0..n {
                let e = c.compensate(rec.u[i] as f32, rec.temp[i] as f32);
                est[i] = (f64::from(e.rate_rad_s), e.flags.is_empty());
            }
            black_box(&est);
        }
    });
    row("generated f32", "1 s blocks × 120 (default)", t, &est);
    let diff = est
        .iter()
        .zip(&f64_est)
        .filter(|(a, b)| a.1 && b.1)
        .map(|(a, b)| ((a.0 - b.0) / DEG_H).abs())
        .fold(0.0, f64::max);
    println!(
        "\nf32 against f64 (same input, both unflagged): max |ω′_f32 − ω′_f64| = {} deg/h. f32 \
         carries 2^-24 relative precision: at 150 deg/s one ulp of ω′ is ≈ 0.032 deg/h, and u, \
         T (one ulp ≈ 3e-5 K at 300 K) and the polynomial arithmetic each add rounding.\n",
        g3(diff)
    );
    Ok(())
}
