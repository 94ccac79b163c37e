//! Criterion benches of the generic simulator (ns per sample) and of the bare normal-draw
//! floor. Run: `CARGO_TARGET_DIR=... cargo bench -p sagnac-runtime --bench sim`.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sagnac_runtime::model::{BiGenerator, GyroModel, Noise, OutputChain, Thermal, TurnOn};
use sagnac_runtime::simulator::{Output, Simulator};
use sagnac_runtime::stream::{Stream, TermId};

const N: usize = 1 << 16;

fn vg910q_like(bi: bool) -> GyroModel {
    let deg = std::f64::consts::PI / 180.0;
    GyroModel {
        name: "bench".into(),
        range_rad_s: 150.0 * deg,
        scale_factor_v_per_rad_s: 7e-3 / deg,
        noise: Noise {
            quantization_rad: 0.14 / 3600.0 * deg,
            arw_rad_per_sqrt_s: 0.04 / 60.0 * deg,
            bias_instability_rad_s: if bi { deg / 3600.0 } else { 0.0 },
            bias_instability_generator: BiGenerator {
                tau_lo_s: 0.1,
                tau_hi_s: 1e4,
                sections_per_decade: 2.0,
            },
            rrw_rad_per_s_sqrt_s: 1.25 / 216000.0 * deg,
            rate_ramp_rad_s2: 0.0,
            gauss_markov: vec![],
        },
        turn_on: TurnOn {
            bias_rad_s: 10.0 / 3600.0 * deg,
            scale_factor: 1e-3,
        },
        thermal: Some(Thermal {
            tau_warmup_s: 600.0,
            t_ref_k: 298.15,
            bias_t: [0.5, 0.08, -2e-3, 5e-5].map(|c| c / 3600.0 * deg),
            bias_tdot: [0.0, 1.5 / 3600.0 * deg * 60.0],
            sf_t: [0.0, 50e-6, 0.2e-6, -0.01e-6],
            sf_tdot: [0.0, 20e-6 * 60.0],
            calibrated_k: (233.15, 333.15),
        }),
        output: OutputChain {
            saturate: true,
            filter_hz: None,
            adc_lsb_v: None,
            digital: None,
        },
    }
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("sim");
    g.throughput(Throughput::Elements(N as u64));
    let mut buf = vec![0.0; N];
    g.bench_function("normal_floor", |b| {
        let mut s = Stream::new(1, TermId::User(0));
        b.iter(|| {
            s.fill_normal(&mut buf);
            black_box(&buf);
        })
    });
    // Denormal hard case: a GM with 708 < h/Tc < 745 would have a subnormal φ without the
    // clamp (19x slower per step); with it, both steps must cost the same.
    for (name, x) in [("gm_step_x0.01", 0.01), ("gm_step_x720_clamped", 720.0)] {
        let mut sec = sagnac_runtime::gm::GmSection::new(1.0, 1.0 / x, 1.0).unwrap();
        let w: Vec<f64> = {
            let mut s = Stream::new(2, TermId::User(0));
            (0..N).map(|_| s.normal()).collect()
        };
        g.bench_function(name, |b| {
            b.iter(|| {
                for &wi in &w {
                    black_box(sec.step(wi));
                }
            })
        });
    }
    let rate = vec![0.0; N];
    let temp = vec![293.15; N];
    let mut out = vec![Output::default(); N];
    for (name, bi) in [("q_n_k_thermal", false), ("q_n_k_bi16_thermal", true)] {
        let model = vg910q_like(bi);
        g.bench_function(name, |b| {
            let mut sim = Simulator::new(&model, 1, 0.01).unwrap();
            b.iter(|| {
                sim.fill(&rate, &temp, &mut out).unwrap();
                black_box(&out);
            })
        });
    }
    let model = vg910q_like(true);
    g.bench_function("q_n_k_bi16_thermal_2_threads", |b| {
        let mut sim = Simulator::new(&model, 1, 0.01).unwrap();
        b.iter(|| {
            sim.fill_parallel(&rate, &temp, &mut out, 2).unwrap();
            black_box(&out);
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
