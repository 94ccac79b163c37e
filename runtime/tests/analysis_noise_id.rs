//! Lag-1 autocorrelation noise identification on the three noise types that are easy to
//! generate exactly: white angle (α = 2), white rate (α = 0), random-walk rate (α = −2).

use sagnac_runtime::analysis::{NoiseSpec, Theta, deviations, lag1_alpha, noise_alphas};

fn white(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    let mut u = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let (a, b) = (u().max(1e-300), u());
            (-2.0 * a.ln()).sqrt() * (2.0 * std::f64::consts::PI * b).cos()
        })
        .collect()
}

#[test]
fn identifies_power_law_types() {
    let n = 1 << 16;
    let w = white(n + 1, 11);
    // White angle: differenced white noise.
    let wpm: Vec<f64> = w.windows(2).map(|p| p[1] - p[0]).collect();
    let wfm = w[..n].to_vec();
    let mut b = 0.0;
    let rwfm: Vec<f64> = w[..n]
        .iter()
        .map(|v| {
            b += v;
            b
        })
        .collect();
    // With 2^16/m ≥ 512 points δ is estimated to ±0.05 (Riley: σ(r1) ≈ 1/√n), far from the
    // ±0.25 decision bounds, so each m must give the generating type.
    for (y, alpha) in [(wpm, 2), (wfm, 0), (rwfm, -2)] {
        let theta = Theta::from_rate(&y, 1.0).unwrap();
        for m in [1usize, 4, 32, 128] {
            assert_eq!(lag1_alpha(&theta, m), Some(alpha), "alpha {alpha} m {m}");
        }
        // Too few decimated points: no identification, and the Auto spec carries the last one.
        assert_eq!(lag1_alpha(&theta, n / 8), None);
        let raw = deviations(
            &theta,
            sagnac_runtime::analysis::Kind::Oadev,
            &[64, n / 8],
            1,
        )
        .unwrap();
        assert_eq!(
            noise_alphas(&theta, &raw, &NoiseSpec::Auto),
            vec![alpha, alpha]
        );
    }
    // Constant data has nothing to identify.
    let theta = Theta::from_rate(&vec![3.0; 1000], 1.0).unwrap();
    assert_eq!(lag1_alpha(&theta, 1), None);
}
