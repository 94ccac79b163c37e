//! Criterion benches of the compensator (ns per sample): f64 with the Ṫ estimator at several
//! regression windows, and without a thermal model. Residual errors and the generated f32
//! compensator are in BENCHMARKS.md §4 (`bash bench/run.sh`). Run: `CARGO_TARGET_DIR=...
//! cargo bench -p sagnac-runtime --bench compensator`.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sagnac_runtime::compensator::{Compensator, CompensatorParams};
use sagnac_runtime::tdot::TdotConfig;
use sagnac_runtime::thermal::ThermalCoeffs;

const N: usize = 1 << 16;
const DT: f64 = 0.01;

fn params(window_blocks: usize, thermal: bool) -> CompensatorParams {
    let deg_h = std::f64::consts::PI / 180.0 / 3600.0;
    let th = ThermalCoeffs::new(
        298.15,
        [0.5, 0.08, -2e-3, 5e-5].map(|c| c * deg_h),
        [0.0, 1.5 * deg_h * 60.0],
        [0.0, 50e-6, 0.2e-6, -0.01e-6],
        [0.0, 20e-6 * 60.0],
    );
    CompensatorParams {
        s0: 0.401,
        u_max: 1.05,
        delta_theta: false,
        thermal: thermal.then_some((th, (233.15, 333.15))),
        sf_guard: 0.05,
        tdot: TdotConfig {
            block_s: 1.0,
            window_blocks,
        },
    }
}

fn bench(c: &mut Criterion) {
    // A 1 K/min ramp with a small rate signal: every branch of the hot path is taken.
    let u: Vec<f64> = (0..N).map(|k| 0.1 * ((k as f64) * 1e-3).sin()).collect();
    let temp: Vec<f64> = (0..N).map(|k| 280.0 + k as f64 * DT / 60.0).collect();
    let mut g = c.benchmark_group("compensator");
    g.throughput(Throughput::Elements(N as u64));
    for (name, window, thermal) in [
        ("f64_no_thermal", 120, false),
        ("f64_tdot_window_30", 30, true),
        ("f64_tdot_window_120", 120, true),
        ("f64_tdot_window_240", 240, true),
    ] {
        let p = params(window, thermal);
        g.bench_function(name, |b| {
            b.iter(|| {
                let mut comp = Compensator::new(p, DT).unwrap();
                let mut acc = 0.0;
                for (&ui, &ti) in u.iter().zip(&temp) {
                    acc += comp.compensate(ui, ti).rate_rad_s;
                }
                black_box(acc)
            })
        });
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
