//! Criterion benches of the bias-instability generators (ns per sample): the GM sum at 0.5, 1,
//! 1.5, 2 and 3 sections per decade over spec/vg910q.yaml's window (0.1 s … 1e4 s at 1 kHz),
//! and the Kasdin FFT reference per block. Their ADEV errors are in BENCHMARKS.md §1
//! (`bash bench/run.sh`). Run: `CARGO_TARGET_DIR=... cargo bench -p sagnac-runtime --bench
//! bias_instability`.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sagnac_runtime::kasdin::flicker;
use sagnac_runtime::noise::bias_instability;
use sagnac_runtime::stream::{Stream, TermId};

const N: usize = 1 << 16;
const B: f64 = std::f64::consts::PI / 180.0 / 3600.0;

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("bias_instability");
    g.throughput(Throughput::Elements(N as u64));
    for per_decade in [0.5, 1.0, 1.5, 2.0, 3.0] {
        let mut sum = bias_instability(1, B, 0.1, 1e4, per_decade, 1e-3).unwrap();
        g.bench_function(format!("gm_sum_{per_decade}_per_decade"), |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for _ in 0..N {
                    acc += sum.step().unwrap_or(0.0);
                }
                black_box(acc)
            })
        });
    }
    let mut stream = Stream::new(1, TermId::User(0));
    g.bench_function("kasdin_fft_block", |b| {
        b.iter(|| black_box(flicker(&mut stream, N, B).unwrap()))
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
