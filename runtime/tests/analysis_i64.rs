//! Exact integer path vs mean-removed f64 path (math-reference §2.2, case S2: 24-bit ADC
//! codes at mid-scale 2^23 with ~1 LSB rms noise, offset/noise 8.4e6, non-dyadic volt scale).

use sagnac_runtime::analysis::{Kind, TauSet, Theta, deviations, resolve_taus};

fn codes(n: usize, seed: u64) -> Vec<i64> {
    // splitmix64; sum of 4 uniforms in [−0.5, 0.5)·LSB·√3 ≈ 1 LSB rms, rounded: integer codes.
    let mut s = seed;
    let mut next = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    };
    (0..n)
        .map(|_| {
            let u = (next() + next() + next() + next()) * 3f64.sqrt();
            (1i64 << 23) + u.round() as i64
        })
        .collect()
}

fn compare(n: usize) -> f64 {
    let c = codes(n, 42);
    let scale = 1.0 / 7.0e-3 / 8_388_608.0 * 2.5; // volts → deg/s, deliberately non-dyadic
    let exact = Theta::from_codes(&c, 1e-3, scale).unwrap();
    let y: Vec<f64> = c.iter().map(|&v| v as f64 * scale).collect();
    drop(c);
    let float = Theta::from_rate(&y, 1e-3).unwrap();
    drop(y);
    let ms = resolve_taus(&TauSet::Octave, n, 1e-3, Kind::Oadev).unwrap();
    let a = deviations(&exact, Kind::Oadev, &ms, 0).unwrap();
    let b = deviations(&float, Kind::Oadev, &ms, 0).unwrap();
    let mut worst = 0.0f64;
    for (a, b) in a.iter().zip(&b) {
        let rel = (b.var.sqrt() / a.var.sqrt() - 1.0).abs();
        assert!(rel <= 1e-9, "m {}: rel {rel:e}", a.m);
        worst = worst.max(rel);
    }
    worst
}

#[test]
fn i64_vs_f64_1e7() {
    let w = compare(10_000_000);
    eprintln!("worst relative OADEV difference at 1e7: {w:e}");
}

/// `cargo test -p sagnac-runtime --test analysis_i64 -- --ignored` (≈ 2.5 GB RAM).
#[test]
#[ignore]
fn i64_vs_f64_1e8() {
    let w = compare(100_000_000);
    eprintln!("worst relative OADEV difference at 1e8: {w:e}");
}
