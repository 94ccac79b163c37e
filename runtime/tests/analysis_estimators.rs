//! Estimator identities, τ-limit edge cases, NaN handling, χ² intervals at small ν.

use sagnac_runtime::analysis::{
    AllanOptions, AnalysisError, Kind, NoiseSpec, TauSet, Theta, allan, ci_factors, deviations,
    max_m, resolve_taus,
};

const KINDS: [Kind; 5] = [
    Kind::Oadev,
    Kind::Adev,
    Kind::Mdev,
    Kind::Ohdev,
    Kind::Totdev,
];

/// Deterministic white noise (splitmix64 + Box–Muller), enough for identities.
fn white(n: usize, seed: u64) -> Vec<f64> {
    let mut s = seed;
    let mut next = move || {
        s = s.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = s;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    };
    (0..n)
        .map(|_| {
            let u1 = next().max(1e-300);
            let u2 = next();
            (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
        })
        .collect()
}

#[test]
fn constant_input_gives_zero_everywhere() {
    let y = vec![7.25; 1000];
    let theta = Theta::from_rate(&y, 0.01).unwrap();
    for kind in KINDS {
        let opts = AllanOptions {
            kind,
            ..Default::default()
        };
        for p in allan(&theta, &opts).unwrap() {
            assert_eq!(p.dev, 0.0, "{kind:?} m {}", p.m);
            assert_eq!((p.dev_lo, p.dev_hi), (0.0, 0.0));
        }
    }
    // Integer constant: the exact path gives exact zeros too.
    let theta = Theta::from_codes(&[123_456; 999], 1.0, 1.0).unwrap();
    for kind in KINDS {
        let opts = AllanOptions {
            kind,
            ..Default::default()
        };
        assert!(allan(&theta, &opts).unwrap().iter().all(|p| p.dev == 0.0));
    }
}

#[test]
fn linear_rate_ramp() {
    // y = R·t: θ is quadratic, so every second difference is R τ² exactly and OAVAR = R²τ²/2;
    // the third difference vanishes: OHDEV = 0 (exact on the integer path).
    let r = 3.0;
    let codes: Vec<i64> = (0..4000).map(|k| 3 * k).collect();
    let theta = Theta::from_codes(&codes, 1.0, 1.0).unwrap();
    let ms = [1, 7, 64, 1000];
    for p in deviations(&theta, Kind::Oadev, &ms, 1).unwrap() {
        let expect = r * p.tau / 2f64.sqrt();
        assert!((p.var.sqrt() / expect - 1.0).abs() < 1e-12, "m {}", p.m);
    }
    for p in deviations(&theta, Kind::Ohdev, &ms, 1).unwrap() {
        assert_eq!(p.var, 0.0, "m {}", p.m);
    }
    // f64 path: zero up to rounding. With the mean removed |θ| ≤ R N²/8; a third difference
    // of four rounded values errs by at most ~8 ulp of that, and OHDEV ≤ max|d3|/(√6 m).
    let y: Vec<f64> = codes.iter().map(|&c| c as f64 * 0.1).collect();
    let theta = Theta::from_rate(&y, 1.0).unwrap();
    let theta_max = 0.3 * 4000f64.powi(2) / 8.0;
    for h in deviations(&theta, Kind::Ohdev, &ms, 1).unwrap() {
        let bound = 8.0 * f64::EPSILON * theta_max / (6f64.sqrt() * h.m as f64);
        assert!(
            h.var.sqrt() <= bound,
            "m {}: {} > {bound}",
            h.m,
            h.var.sqrt()
        );
    }
}

#[test]
fn white_noise_identities() {
    // At m = 1 OADEV = ADEV = MDEV = TOTDEV (all are the same first-difference sum up to
    // the end terms for TOTDEV), and equal to sqrt(mean(Δy²)/2).
    let y = white(5000, 1);
    let theta = Theta::from_rate(&y, 1.0).unwrap();
    let direct = (y.windows(2).map(|w| (w[1] - w[0]).powi(2)).sum::<f64>()
        / (2.0 * (y.len() - 1) as f64))
        .sqrt();
    for kind in [Kind::Oadev, Kind::Adev, Kind::Mdev] {
        let p = deviations(&theta, kind, &[1], 1).unwrap()[0];
        assert!((p.var.sqrt() / direct - 1.0).abs() < 1e-12, "{kind:?}");
    }
}

#[test]
fn threads_do_not_change_results() {
    let y = white(1 << 20, 2);
    let theta = Theta::from_rate(&y, 1.0).unwrap();
    let ms = [1, 3, 1000];
    for kind in [Kind::Oadev, Kind::Ohdev] {
        let a = deviations(&theta, kind, &ms, 1).unwrap();
        let b = deviations(&theta, kind, &ms, 2).unwrap();
        let c = deviations(&theta, kind, &ms, 7).unwrap();
        assert_eq!(a, b);
        assert_eq!(a, c);
    }
}

#[test]
fn tau_limits() {
    for n in [1000usize, 1001] {
        let y = white(n, 3);
        let theta = Theta::from_rate(&y, 1.0).unwrap();
        let lim = (n - 1) / 2;
        assert_eq!(max_m(Kind::Oadev, n), lim);
        for kind in [Kind::Oadev, Kind::Totdev] {
            let p = deviations(&theta, kind, &[lim], 1).unwrap()[0];
            assert!(p.var.is_finite() && p.var > 0.0);
            if kind == Kind::Oadev {
                // N+1−2m terms: 2 (N odd) or 3 (N even).
                assert_eq!(p.n, n + 1 - 2 * lim);
                assert!(p.n == 2 || p.n == 3);
            }
            for bad in [lim + 1, n, 0, usize::MAX] {
                assert!(
                    matches!(
                        deviations(&theta, kind, &[bad], 1),
                        Err(AnalysisError::TauOutOfRange { .. })
                    ),
                    "{kind:?} m {bad}"
                );
            }
        }
        // Non-overlapping with one difference works at m = N/2.
        let p = deviations(&theta, Kind::Adev, &[n / 2], 1).unwrap()[0];
        assert_eq!(p.n, 1);
        assert!(p.var.is_finite());
        assert!(deviations(&theta, Kind::Adev, &[n / 2 + 1], 1).is_err());
        for kind in [Kind::Mdev, Kind::Ohdev] {
            let lim = max_m(kind, n);
            assert!(deviations(&theta, kind, &[lim], 1).unwrap()[0].n >= 2);
            assert!(deviations(&theta, kind, &[lim + 1], 1).is_err());
        }
        // Octave sets stop at the limit.
        let ms = resolve_taus(&TauSet::Octave, n, 1.0, Kind::Oadev).unwrap();
        assert_eq!(*ms.last().unwrap(), 256);
        // Explicit τ beyond the record: error, not panic.
        assert!(resolve_taus(&TauSet::Seconds(vec![1e9]), n, 1.0, Kind::Oadev).is_err());
        assert!(resolve_taus(&TauSet::Seconds(vec![f64::NAN]), n, 1.0, Kind::Oadev).is_err());
    }
}

#[test]
fn small_nu_intervals() {
    // Published 1σ multipliers (math-reference §2.4; χ² quantiles at 0.1587/0.8413).
    let p = 1.0 - sagnac_runtime::analysis::ONE_SIGMA;
    for (nu, lo, hi) in [(1.0, 0.709, 5.00), (2.0, 0.737, 2.41), (3.0, 0.761, 1.90)] {
        let (l, h) = ci_factors(nu, p);
        assert!(
            (l - lo).abs() < 5e-4 && (h / hi - 1.0).abs() < 2e-3,
            "nu {nu}: {l} {h}"
        );
    }
    // At the end of the record the interval is that wide: ν between 1 and 3.
    let n = 1001;
    let theta = Theta::from_rate(&white(n, 4), 1.0).unwrap();
    for alpha in [2, 0, -1, -2] {
        let opts = AllanOptions {
            taus: TauSet::Factors(vec![500]),
            noise: NoiseSpec::Fixed(alpha),
            ..Default::default()
        };
        let pt = allan(&theta, &opts).unwrap()[0];
        assert!(
            pt.edf > 0.5 && pt.edf < 3.5,
            "alpha {alpha}: edf {}",
            pt.edf
        );
        assert!(pt.dev_hi / pt.dev > 1.8, "alpha {alpha}");
    }
}

#[test]
fn nan_is_an_error_naming_the_index() {
    let mut y = white(100, 5);
    y[37] = f64::NAN;
    match Theta::from_rate(&y, 1.0) {
        Err(AnalysisError::NonFinite { index, .. }) => assert_eq!(index, 37),
        other => panic!("{other:?}"),
    }
    y[37] = f64::INFINITY;
    assert!(matches!(
        Theta::from_rate(&y, 1.0),
        Err(AnalysisError::NonFinite { index: 37, .. })
    ));
    let f: Vec<f32> = (0..10)
        .map(|i| if i == 4 { f32::NAN } else { 1.0 })
        .collect();
    assert!(matches!(
        Theta::from_rate_f32(&f, 1.0, 1.0),
        Err(AnalysisError::NonFinite { index: 4, .. })
    ));
    assert!(Theta::from_rate(&[1.0], 1.0).is_err());
    assert!(Theta::from_rate(&[1.0, 2.0, 3.0], 0.0).is_err());
}

#[test]
fn all_taus_refused_with_estimate() {
    match resolve_taus(&TauSet::All, 10_000_000, 1e-3, Kind::Oadev) {
        Err(AnalysisError::TooSlow { estimated_s, .. }) => {
            // Σ(N−2m) ≈ N²/4 = 2.5e13 terms × 0.45 ns ≈ 1.1e4 s, plus 12 µs for each of the
            // 5e6 τ (taus.rs's OADEV cost model).
            assert!(estimated_s > 1.0e4 && estimated_s < 1.3e4, "{estimated_s}");
        }
        other => panic!("{other:?}"),
    }
    let ms = resolve_taus(&TauSet::All, 1001, 1.0, Kind::Oadev).unwrap();
    assert_eq!(ms.len(), 500);
    let d = resolve_taus(&TauSet::Decade, 1001, 1.0, Kind::Oadev).unwrap();
    assert_eq!(d, vec![1, 2, 4, 10, 20, 40, 100, 200, 400]);
    let s = resolve_taus(
        &TauSet::Seconds(vec![0.1, 0.0104, 0.1]),
        1001,
        0.001,
        Kind::Oadev,
    )
    .unwrap();
    assert_eq!(s, vec![10, 100]);
}

/// Integer test record: white noise plus a random walk, as i64 codes.
fn int_codes(n: usize, seed: u64) -> Vec<i64> {
    let w = white(n, seed);
    let mut b = 0.0;
    w.iter()
        .map(|v| {
            b += 0.05 * v;
            (1000.0 + 30.0 * v + b).round() as i64
        })
        .collect()
}

#[test]
fn mdev_and_totdev_match_their_definitions() {
    // Direct evaluation of SP 1065's definitions in exact integer arithmetic (θ from raw
    // codes, no mean removal: constants cancel), against both stored paths.
    let n = 3001;
    let c = int_codes(n, 9);
    let mut theta = vec![0i128];
    for &v in &c {
        theta.push(theta.last().unwrap() + i128::from(v));
    }
    let nx = theta.len();
    let exact = Theta::from_codes(&c, 1.0, 1.0).unwrap();
    let float = Theta::from_rate(&c.iter().map(|&v| v as f64).collect::<Vec<_>>(), 1.0).unwrap();
    for m in [1usize, 2, 7, 64, 333, 1000] {
        // MDEV: v_j = W_{j+2m} − 2 W_{j+m} + W_j, W_i = Σ_{l=i}^{i+m−1} θ_l.
        let w = |i: usize| theta[i..i + m].iter().sum::<i128>();
        let terms = nx - 3 * m + 1;
        let s: f64 = (0..terms)
            .map(|j| ((w(j + 2 * m) - 2 * w(j + m) + w(j)) as f64).powi(2))
            .sum();
        let mvar = s / (2.0 * (m as f64).powi(4) * terms as f64);
        for th in [&exact, &float] {
            let p = deviations(th, Kind::Mdev, &[m], 1).unwrap()[0];
            assert_eq!(p.n, terms);
            assert!(
                (p.var / mvar - 1.0).abs() < 1e-10,
                "MDEV m {m}: {} vs {mvar}",
                p.var
            );
        }
        if m > max_m(Kind::Totdev, n) {
            continue;
        }
        // TOTDEV on the explicitly reflected sequence (1-based i = 2..Nx−1).
        let at = |i: isize| -> i128 {
            let last = nx as isize - 1;
            if i < 0 {
                2 * theta[0] - theta[(-i) as usize]
            } else if i > last {
                2 * theta[last as usize] - theta[(2 * last - i) as usize]
            } else {
                theta[i as usize]
            }
        };
        let s: f64 = (1..nx - 1)
            .map(|k| {
                let k = k as isize;
                ((at(k - m as isize) - 2 * at(k) + at(k + m as isize)) as f64).powi(2)
            })
            .sum();
        let tvar = s / (2.0 * (m as f64).powi(2) * (nx - 2) as f64);
        for th in [&exact, &float] {
            let p = deviations(th, Kind::Totdev, &[m], 1).unwrap()[0];
            assert!(
                (p.var / tvar - 1.0).abs() < 1e-10,
                "TOTDEV m {m}: {} vs {tvar}",
                p.var
            );
        }
    }
}

#[test]
fn strided_estimates() {
    use sagnac_runtime::analysis::{deviations_strided, edf_strided};
    let n = 200_000;
    let theta = Theta::from_rate(&white(n, 21), 1.0).unwrap();
    // Stride 1 (m ≤ 8 with divisor 8) is the full estimator, bit for bit.
    for kind in [Kind::Oadev, Kind::Ohdev] {
        let full = deviations(&theta, kind, &[1, 4, 8], 1).unwrap();
        assert_eq!(
            deviations_strided(&theta, kind, &[1, 4, 8], 1, 8).unwrap(),
            full
        );
    }
    // m = 256, stride 32: terms ⌈(N+1−2m)/32⌉, and the estimate lies inside the full
    // estimate's 99 % interval (both estimate the same σ², the strided one with ν ≥ 98 % of
    // the full one's, so their difference is far smaller than that interval).
    let m = 256;
    let full = deviations(&theta, Kind::Oadev, &[m], 1).unwrap()[0];
    let st = deviations_strided(&theta, Kind::Oadev, &[m], 1, 8).unwrap()[0];
    assert_eq!(st.n, (n + 1 - 2 * m).div_ceil(32));
    let nu = edf_strided(Kind::Oadev, 0, m, n, 8);
    let (lo, hi) = ci_factors(nu, 0.01);
    let r = (st.var / full.var).sqrt();
    assert!(r > lo && r < hi, "ratio {r} outside [{lo}, {hi}]");
    assert!(nu > 0.9 * edf_strided(Kind::Oadev, 0, m, n, m));
    assert!(deviations_strided(&theta, Kind::Oadev, &[m], 1, 0).is_err());
}
