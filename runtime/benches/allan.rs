//! Criterion benches of the Allan analysis (ns per sample-term): θ build, one OADEV pass,
//! the full octave set per estimator, EDF evaluation.
//! Run: `CARGO_TARGET_DIR=... cargo bench -p sagnac-runtime --bench allan`.

use std::hint::black_box;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sagnac_runtime::analysis::{Kind, TauSet, Theta, deviations, edf_greenhall, resolve_taus};

const N: usize = 1 << 20;

fn data() -> Vec<f64> {
    // splitmix64 uniforms: the estimators' cost does not depend on the distribution.
    let mut s = 1u64;
    (0..N)
        .map(|_| {
            s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
            ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 + 10.0
        })
        .collect()
}

fn benches(c: &mut Criterion) {
    let y = data();
    let theta = Theta::from_rate(&y, 1e-3).unwrap();
    let codes: Vec<i64> = y.iter().map(|v| (v * 1e6) as i64).collect();
    let theta_i = Theta::from_codes(&codes, 1e-3, 1e-6).unwrap();

    let mut g = c.benchmark_group("allan");
    g.throughput(Throughput::Elements(N as u64));
    g.bench_function("theta_f64_mean_removed", |b| {
        b.iter(|| Theta::from_rate(black_box(&y), 1e-3).unwrap())
    });
    for (name, th) in [("f64", &theta), ("i64", &theta_i)] {
        g.bench_function(format!("oadev_one_tau_m64_{name}_1thread"), |b| {
            b.iter(|| deviations(black_box(th), Kind::Oadev, &[64], 1).unwrap())
        });
    }
    g.bench_function("oadev_one_tau_m64_f64_2threads", |b| {
        b.iter(|| deviations(black_box(&theta), Kind::Oadev, &[64], 2).unwrap())
    });
    for kind in [
        Kind::Oadev,
        Kind::Adev,
        Kind::Mdev,
        Kind::Ohdev,
        Kind::Totdev,
    ] {
        let ms = resolve_taus(&TauSet::Octave, N, 1e-3, kind).unwrap();
        g.bench_function(format!("{}_octave_1thread", kind.name()), |b| {
            b.iter(|| deviations(black_box(&theta), kind, &ms, 1).unwrap())
        });
    }
    g.finish();

    c.bench_function("edf_greenhall_ohdev_octave", |b| {
        b.iter(|| {
            let mut s = 0.0;
            let mut m = 1;
            while 3 * m < N {
                s += edf_greenhall(black_box(-1), 3, m, m, m, N + 1);
                m *= 2;
            }
            s
        })
    });
}

criterion_group! {
    name = allan;
    config = Criterion::default().sample_size(10);
    targets = benches
}
criterion_main!(allan);
