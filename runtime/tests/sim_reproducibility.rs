//! Reproducibility and the documented per-sample operation order of the generic model.

mod sim_support;

use sagnac_runtime::model::{
    AmbientProfile, Decimation, Digital, DigitalQuantity, GaussMarkov, GyroModel, RateProfile,
    Scene,
};
use sagnac_runtime::scene::{Sample, SceneSim};
use sagnac_runtime::simulator::{Output, Simulator, Terms};
use sim_support::*;

fn chamber_scene() -> Scene {
    Scene {
        name: "chamber".into(),
        sample_rate_hz: 10.0,
        duration_s: 3000.0,
        rate: RateProfile::Steps {
            start_s: vec![0.0, 600.0, 1200.0],
            rates_rad_s: vec![0.0, 10.0 * DEG, -150.0 * DEG],
        },
        ambient: AmbientProfile {
            t_s: vec![0.0, 300.0, 2700.0],
            temp_k: vec![298.15, 298.15, 218.15],
        },
        seed: 42,
    }
}

fn full_model() -> GyroModel {
    let mut m = vg910q();
    m.noise.rate_ramp_rad_s2 = 1e-9;
    m.noise.gauss_markov = vec![
        GaussMarkov {
            sigma_rad_s: 1e-5,
            tau_s: 30.0,
            update_every: 1,
        },
        GaussMarkov {
            sigma_rad_s: 2e-5,
            tau_s: 0.05,
            update_every: 1,
        },
    ];
    m.output.filter_hz = Some(4.0);
    m.output.adc_lsb_v = Some(1e-6);
    m
}

fn bits(s: &[Sample]) -> Vec<[u64; 6]> {
    s.iter()
        .map(|s| {
            [
                s.t_s,
                s.rate_true_rad_s,
                s.temp_ambient_k,
                s.temp_gyro_k,
                s.u_v,
                s.saturated as u8 as f64,
            ]
            .map(f64::to_bits)
        })
        .collect()
}

#[test]
fn chunk_size_does_not_change_samples() {
    let model = full_model();
    let scene = chamber_scene();
    let whole: Vec<Sample> = SceneSim::new(&model, &scene, None, None).unwrap().collect();
    assert_eq!(whole.len(), 30_000);
    for chunk in [1usize, 7, 1000, 65_536] {
        let mut sim = SceneSim::new(&model, &scene, None, None).unwrap();
        let mut got = Vec::new();
        let mut buf = vec![Sample::default(); chunk];
        loop {
            let n = sim.fill(&mut buf);
            if n == 0 {
                break;
            }
            got.extend_from_slice(&buf[..n]);
        }
        assert_eq!(bits(&got), bits(&whole), "chunk {chunk}");
    }
    // The parallel path, in uneven chunks, and the terms path yield the same samples too.
    let mut sim = SceneSim::new(&model, &scene, None, None).unwrap();
    let mut got = Vec::new();
    let mut buf = vec![Sample::default(); 20_001];
    loop {
        let n = sim.fill_parallel(&mut buf, 2);
        if n == 0 {
            break;
        }
        got.extend_from_slice(&buf[..n]);
    }
    assert_eq!(bits(&got), bits(&whole));
    let mut sim = SceneSim::new(&model, &scene, None, None).unwrap();
    let mut buf = vec![Sample::default(); 30_000];
    let mut terms = vec![Terms::default(); 30_000];
    assert_eq!(sim.fill_terms(&mut buf, &mut terms), 30_000);
    assert_eq!(bits(&buf), bits(&whole));
}

/// One pipeline over the whole run (several chunks, the shares re-split between them from
/// measured times) gives `fill`'s samples for any thread count; a sink's error stops it.
#[test]
fn one_pipeline_run_equals_fill_for_any_thread_count() {
    let model = full_model();
    let scene = chamber_scene();
    let dt = SceneSim::new(&model, &scene, None, None).unwrap().dt();
    let duration = Some(200_000.0 * dt);
    let whole: Vec<Sample> = SceneSim::new(&model, &scene, None, duration)
        .unwrap()
        .collect();
    assert_eq!(whole.len(), 200_000);
    for threads in [1, 2, 3] {
        let mut sim = SceneSim::new(&model, &scene, None, duration).unwrap();
        let mut got = Vec::new();
        let mut calls = 0;
        sim.run_parallel(threads, |chunk| {
            calls += 1;
            got.extend_from_slice(chunk);
            Ok::<(), ()>(())
        })
        .unwrap();
        assert!(calls > 2, "{calls} chunks");
        assert_eq!(bits(&got), bits(&whole), "{threads} threads");
    }
    let mut sim = SceneSim::new(&model, &scene, None, duration).unwrap();
    let mut calls = 0;
    let r = sim.run_parallel(2, |_| {
        calls += 1;
        if calls == 2 { Err("full") } else { Ok(()) }
    });
    assert_eq!((r, calls), (Err("full"), 2));
}

#[test]
fn batch_equals_step() {
    let model = full_model();
    let n = 5000;
    let rate: Vec<f64> = (0..n).map(|k| (k as f64 * 1e-3).sin()).collect();
    let temp: Vec<f64> = (0..n).map(|k| 280.0 + k as f64 * 1e-3).collect();
    let mut a = Simulator::new(&model, 9, 0.01).unwrap();
    let mut b = a.clone();
    let stepped: Vec<Output> = rate
        .iter()
        .zip(&temp)
        .map(|(&w, &t)| a.step(w, t))
        .collect();
    let mut batched = vec![Output::default(); n];
    b.fill(&rate[..1234], &temp[..1234], &mut batched[..1234])
        .unwrap();
    b.fill(&rate[1234..], &temp[1234..], &mut batched[1234..])
        .unwrap();
    assert_eq!(stepped, batched);
    assert!(b.fill(&rate[..3], &temp[..2], &mut batched[..3]).is_err());
}

/// The parallel batch path gives the serial bits for 1, 2 and 3 threads, across chunk
/// boundaries of its internal buffers (40 000 samples = 2.4 internal chunks).
#[test]
fn thread_count_does_not_change_samples() {
    for model in [full_model(), multirate_model(), digital_model()] {
        thread_count_case(&model);
    }
}

/// The full model with multi-rate GM terms between exact ones (periods 1, 7, 64, 1), so the
/// batch path's held runs cross its chunk boundaries at odd offsets.
fn multirate_model() -> GyroModel {
    let mut m = full_model();
    for (tc, every) in [(300.0, 7), (3000.0, 64), (2.0, 1)] {
        m.noise.gauss_markov.push(GaussMarkov {
            sigma_rad_s: 3e-5,
            tau_s: tc,
            update_every: every,
        });
    }
    m.noise.gauss_markov[0].update_every = 3;
    m
}

/// The multi-rate model behind a digital Δθ output at 3 internal samples per output sample
/// (a CIC decimator, a 12-bit register): the batch path's chunks (16383 internal samples on
/// one thread) hold whole output samples, and the internal draws keep their order.
fn digital_model() -> GyroModel {
    let mut m = multirate_model();
    m.output.adc_lsb_v = None;
    // 2e-7 rad per count: the 0.1 rad/s peak is 5000 counts per 10 ms sample, so the
    // register (±2047) clamps around the peaks and the saturation flags are compared too.
    m.scale_factor_v_per_rad_s = 1.0 / 2e-7;
    m.output.digital = Some(Digital {
        quantity: DigitalQuantity::DeltaTheta,
        register_bits: Some(12),
        internal_rate_hz: Some(300.0),
        decimation: Some(Decimation::Cic {
            order: 2,
            length: 3,
        }),
    });
    m
}

fn thread_count_case(model: &GyroModel) {
    let n = 40_000;
    let rate: Vec<f64> = (0..n).map(|k| 0.1 * (k as f64 * 1e-3).sin()).collect();
    let temp: Vec<f64> = (0..n).map(|k| 280.0 + k as f64 * 1e-4).collect();
    let mut serial = vec![Output::default(); n];
    Simulator::new(model, 4, 0.01)
        .unwrap()
        .fill(&rate, &temp, &mut serial)
        .unwrap();
    for threads in [1, 2, 3] {
        let mut sim = Simulator::new(model, 4, 0.01).unwrap();
        let mut par = vec![Output::default(); n];
        // Two calls: the split point must not matter either.
        sim.fill_parallel(&rate[..777], &temp[..777], &mut par[..777], threads)
            .unwrap();
        sim.fill_parallel(&rate[777..], &temp[777..], &mut par[777..], threads)
            .unwrap();
        let same = serial.iter().zip(&par).all(|(a, b)| {
            a.u_v.to_bits() == b.u_v.to_bits()
                && a.temp_gyro_k.to_bits() == b.temp_gyro_k.to_bits()
                && a.saturated == b.saturated
        });
        assert!(same, "{threads} threads");
    }
}

#[test]
fn same_seed_same_run_other_seed_other_run() {
    let model = full_model();
    let scene = chamber_scene();
    let a: Vec<Sample> = SceneSim::new(&model, &scene, Some(5), Some(100.0))
        .unwrap()
        .collect();
    let b: Vec<Sample> = SceneSim::new(&model, &scene, Some(5), Some(100.0))
        .unwrap()
        .collect();
    let c: Vec<Sample> = SceneSim::new(&model, &scene, Some(6), Some(100.0))
        .unwrap()
        .collect();
    assert_eq!(bits(&a), bits(&b));
    assert_ne!(bits(&a), bits(&c));
    // Runs on two threads at once give the same bits as the sequential run.
    let runs: Vec<Vec<Sample>> = std::thread::scope(|s| {
        let h: Vec<_> = (0..2)
            .map(|_| {
                s.spawn(|| {
                    SceneSim::new(&model, &scene, Some(5), Some(100.0))
                        .unwrap()
                        .collect::<Vec<_>>()
                })
            })
            .collect();
        h.into_iter().map(|h| h.join().unwrap()).collect()
    });
    for r in runs {
        assert_eq!(bits(&r), bits(&a));
    }
}

fn run_terms(model: &GyroModel, n: usize) -> Vec<Terms> {
    let mut sim = Simulator::new(model, 11, 0.01).unwrap();
    (0..n)
        .map(|k| sim.step_terms(0.3, 290.0 + k as f64 * 1e-3).1)
        .collect()
}

#[test]
fn switching_a_term_off_leaves_the_others_unchanged() {
    let full = full_model();
    let n = 2000;
    let base = run_terms(&full, n);
    let mut no_arw = full.clone();
    no_arw.noise.arw_rad_per_sqrt_s = 0.0;
    let mut no_q_bi = full.clone();
    no_q_bi.noise.quantization_rad = 0.0;
    no_q_bi.noise.bias_instability_rad_s = 0.0;
    no_q_bi.turn_on.bias_rad_s = 0.0;
    let mut first_gm_off = full.clone();
    first_gm_off.noise.gauss_markov[0].sigma_rad_s = 0.0;
    for (name, model) in [
        ("ARW off", &no_arw),
        ("Q, BI, turn-on bias off", &no_q_bi),
        ("GM 0 off", &first_gm_off),
    ] {
        let t = run_terms(model, n);
        for (a, b) in base.iter().zip(&t) {
            if model.noise.quantization_rad > 0.0 {
                assert_eq!(a.quantization.to_bits(), b.quantization.to_bits(), "{name}");
            }
            if model.noise.arw_rad_per_sqrt_s > 0.0 {
                assert_eq!(a.arw.to_bits(), b.arw.to_bits(), "{name}");
            }
            assert_eq!(a.rrw.to_bits(), b.rrw.to_bits(), "{name}");
            if model.noise.bias_instability_rad_s > 0.0 {
                assert_eq!(
                    a.bias_instability.to_bits(),
                    b.bias_instability.to_bits(),
                    "{name}"
                );
            }
            assert_eq!(
                a.scale_v_per_rad_s.to_bits(),
                b.scale_v_per_rad_s.to_bits(),
                "{name}"
            );
            assert_eq!(a.bias_t.to_bits(), b.bias_t.to_bits(), "{name}");
        }
    }
    // Removing GM 0 leaves GM 1's samples: the sum is then GM 1 alone.
    let t = run_terms(&first_gm_off, n);
    let mut only_second = full.clone();
    only_second.noise.gauss_markov[0].sigma_rad_s = 0.0;
    let mut sim = Simulator::new(&only_second, 11, 0.01).unwrap();
    for tk in &t {
        assert_eq!(
            sim.step_terms(0.3, 290.0).1.gauss_markov.to_bits(),
            tk.gauss_markov.to_bits()
        );
    }
}

/// The documented order of the simulator's doc comment, recomputed from the reported terms,
/// gives bit-identical `u` before the output chain.
#[test]
fn documented_operation_order_is_the_implemented_one() {
    let mut model = full_model();
    model.output.filter_hz = None;
    model.output.adc_lsb_v = None;
    let s0 = model.scale_factor_v_per_rad_s;
    let mut sim = Simulator::new(&model, 3, 0.01).unwrap();
    for k in 0..3000 {
        let omega = 0.2 * (k as f64 * 0.01).cos();
        let (out, t) = sim.step_terms(omega, 300.0 + k as f64 * 0.01);
        let n =
            ((((t.quantization + t.arw) + t.rrw) + t.ramp) + t.bias_instability) + t.gauss_markov;
        let b = (t.bias_turn_on + t.bias_t) + t.bias_tdot;
        let u = t.scale_v_per_rad_s * omega + s0 * (b + n);
        assert_eq!(u.to_bits(), t.u_ideal_v.to_bits(), "k = {k}");
        assert_eq!(out.u_v.to_bits(), u.to_bits());
    }
}

/// Time is `k as f64 * dt`, never an accumulated `t += dt`: after 2e7 samples it is exact,
/// where an f32 running sum would be off by far more than a sample.
#[test]
fn time_comes_from_the_index() {
    let model = bare_model();
    let scene = Scene {
        name: "long".into(),
        sample_rate_hz: 100.0,
        duration_s: 2e5,
        rate: RateProfile::Static,
        ambient: AmbientProfile {
            t_s: vec![0.0],
            temp_k: vec![293.15],
        },
        seed: 1,
    };
    let mut sim = SceneSim::new(&model, &scene, None, None).unwrap();
    assert_eq!(sim.len(), 20_000_000);
    let dt = sim.dt();
    let mut buf = vec![Sample::default(); 1 << 16];
    let mut k = 0u64;
    let mut t32 = 0f32;
    loop {
        let n = sim.fill(&mut buf);
        if n == 0 {
            break;
        }
        for s in &buf[..n] {
            assert_eq!(s.t_s.to_bits(), (k as f64 * dt).to_bits());
            k += 1;
            t32 += dt as f32;
        }
    }
    assert_eq!(k, 20_000_000);
    let last = (k - 1) as f64 * dt;
    assert!((last - 199_999.99).abs() < 1e-9);
    assert!(
        (t32 as f64 - last).abs() > 1000.0,
        "f32 accumulation drifts: {t32}"
    );
}
