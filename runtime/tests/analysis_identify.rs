//! Noise identification (WNNLS on the Allan polynomial) on exact curves, on curves with
//! χ²-distributed scatter consistent with their EDF, and on simulated white + random-walk data.

use sagnac_runtime::analysis::{
    AllanOptions, FitPoint, IdentifyOptions, Kind, NoiseSpec, Theta, allan, edf, fit_points,
    identify, identify_with,
};
use sagnac_runtime::math::special::digamma;

struct Rng(u64);
impl Rng {
    fn u(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let u1 = self.u().max(1e-300);
        let u2 = self.u();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

const FLICKER: f64 = 2.0 * std::f64::consts::LN_2 / std::f64::consts::PI;

/// Placeholder noise set of math-reference §3 in deg and s: Q = 3.9e-5 deg, N = 0.04 deg/√h,
/// B = 3 deg/h, K = 3e-5 deg/s/√s.
const Q: f64 = 3.9e-5;
const N: f64 = 0.04 / 60.0;
const B: f64 = 3.0 / 3600.0;
const K: f64 = 3e-5;

fn avar(tau: f64) -> f64 {
    3.0 * Q * Q / (tau * tau) + N * N / tau + FLICKER * B * B + K * K * tau / 3.0
}

/// Octave points of a 6 h record at 1 kHz with m ≤ N/4 and their WFM/FFM-type EDFs.
fn octave_points(n_rate: usize, dt: f64) -> Vec<(f64, f64)> {
    let mut v = Vec::new();
    let mut m = 1usize;
    while 4 * m <= n_rate {
        let tau = m as f64 * dt;
        // EDF from the noise type that dominates there (as the CLI does with --fit).
        let c = [
            3.0 * Q * Q / (tau * tau),
            N * N / tau,
            FLICKER * B * B,
            K * K * tau / 3.0,
        ];
        let j = (0..4).max_by(|&a, &b| c[a].total_cmp(&c[b])).unwrap();
        let alpha = [2, 0, -1, -2][j];
        v.push((tau, edf(Kind::Oadev, alpha, m, n_rate)));
        m *= 2;
    }
    v
}

#[test]
fn exact_curve_recovered() {
    // The fit's estimand is E[ln σ̂²] = ln σ² + ψ(ν/2) + ln(2/ν) (a χ²_ν/ν estimate's log
    // bias): the exact curve is that, so the de-biased fit must return σ² itself.
    let pts: Vec<FitPoint> = octave_points(21_600_000, 1e-3)
        .into_iter()
        .map(|(tau, edf)| FitPoint {
            tau,
            var: avar(tau) * (digamma(edf / 2.0) + (2.0 / edf).ln()).exp(),
            edf,
        })
        .collect();
    let opts = IdentifyOptions {
        kind: Kind::Oadev,
        dt: Some(1e-3),
        forced: None,
        samples: Some(21_600_000),
        prior: None,
    };
    let fit = identify_with(&pts, &opts).unwrap();
    for (got, want, name) in [
        (fit.q.value, Q, "Q"),
        (fit.n.value, N, "N"),
        (fit.b.value, B, "B"),
        (fit.k.value, K, "K"),
    ] {
        // Exact curve: the solver's tolerance and B possibly carried by the windowed generator
        // (its floor ripples by < 0.1 % at 2 sections per decade, math-reference §1.3c).
        assert!((got / want - 1.0).abs() < 1e-3, "{name}: {got} vs {want}");
    }
    assert!(fit.r.value < 1e-6 * K, "spurious R {}", fit.r.value);
    for (t, name) in [(fit.q, "Q"), (fit.n, "N"), (fit.b, "B")] {
        assert!(t.identified(), "{name} {t:?}");
    }
    // K rests on the last few, strongly correlated octaves of a 6 h record: with the
    // correlation in the χ² its interval is wide (≈ ±50 % on K²); it must hold the truth.
    assert!(fit.k.ci95.0 <= K && K <= fit.k.ci95.1, "K {:?}", fit.k);
    assert!(!fit.r.identified());
    // Curve minimum and the maker's reading B = σ_min/0.664 ≥ true B (the other terms add).
    assert!(fit.b_from_min > B && fit.b_from_min < 1.5 * B);
}

#[test]
fn noisy_curve_within_confidence_interval() {
    // Each σ̂² = σ² χ²_ν/ν (Wilson–Hilferty draw), independent across τ (so the diagonal fit
    // is the right one). Each coefficient's 95 % interval — the upper-bound interval [0, b]
    // when the BIC leaves the term out — must cover the truth: over 20 seeds × 4 terms the
    // misses are Binomial(80, 0.05), mean 4, sd 1.95; more than 4 + 3·1.95 ≈ 10 misses
    // means the intervals are too narrow or biased. The seeds are fixed: deterministic.
    let base = octave_points(21_600_000, 1e-3);
    let mut misses = 0;
    let mut total = 0;
    for seed in 1..=20u64 {
        let mut rng = Rng(seed);
        let pts: Vec<FitPoint> = base
            .iter()
            .map(|&(tau, nu)| {
                let k = 2.0 / (9.0 * nu);
                let chi = nu * (1.0 - k + rng.normal() * k.sqrt()).max(0.0).powi(3);
                FitPoint {
                    tau,
                    var: avar(tau) * chi / nu,
                    edf: nu,
                }
            })
            .collect();
        let fit = identify(&pts, Kind::Oadev).unwrap();
        for (t, want) in [(fit.q, Q), (fit.n, N), (fit.b, B), (fit.k, K)] {
            total += 1;
            if !(t.ci95.0 <= want && want <= t.ci95.1) {
                misses += 1;
            }
        }
        assert!(fit.chi2_red.is_finite());
    }
    assert!(
        misses <= 10,
        "{misses} of {total} outside the 95 % intervals"
    );
}

/// Identify a simulated rate record as the CLI does: a first fit, then the intervals
/// recomputed with the noise types of that model, and the fit again.
fn two_rounds(y: &[f64], dt: f64) -> sagnac_runtime::analysis::NoiseFit {
    let len = y.len();
    let theta = Theta::from_rate(y, dt).unwrap();
    let opts = IdentifyOptions {
        kind: Kind::Oadev,
        dt: Some(dt),
        forced: None,
        samples: Some(len),
        prior: None,
    };
    let pts = allan(&theta, &AllanOptions::default()).unwrap();
    let fit = identify_with(&fit_points(&pts, len), &opts).unwrap();
    let model = AllanOptions {
        noise: NoiseSpec::Model(Box::new(fit)),
        ..Default::default()
    };
    let pts = allan(&theta, &model).unwrap();
    identify_with(&fit_points(&pts, len), &opts).unwrap()
}

#[test]
fn simulated_white_plus_random_walk() {
    // ARW N + exact interval-averaged RRW K + quantization Q (math-reference §1.1 recipes),
    // dt = 1 s, 2^21 samples. The fitted N and K must fall within their 95 % intervals,
    // and B and R must not be reported as identified (they are absent).
    let (q, n, k, dt): (f64, f64, f64, f64) = (1.0, 1.0, 0.003, 1.0);
    let len = 1usize << 21;
    let mut rng = Rng(7);
    let mut bias = 0.0;
    let mut e_prev = q * rng.normal();
    let y: Vec<f64> = (0..len)
        .map(|_| {
            let b0 = bias;
            bias += k * dt.sqrt() * rng.normal();
            let e = q * rng.normal();
            let v = n / dt.sqrt() * rng.normal()
                + 0.5 * (b0 + bias)
                + k * (dt / 12.0).sqrt() * rng.normal()
                + (e - e_prev) / dt;
            e_prev = e;
            v
        })
        .collect();
    let fit = two_rounds(&y, dt);
    for (t, want, name) in [(fit.q, q, "Q"), (fit.n, n, "N"), (fit.k, k, "K")] {
        assert!(t.identified(), "{name} not identified");
        assert!(
            t.ci95.0 <= want && want <= t.ci95.1,
            "{name}: {} CI {:?} true {want}",
            t.value,
            t.ci95
        );
    }
    assert!(!fit.b.identified(), "B {:?}", fit.b);
    assert!(!fit.r.identified(), "R {:?}", fit.r);
}

#[test]
fn constant_and_zero_curves_do_not_crash() {
    let theta = Theta::from_rate(&vec![1.5; 4096], 0.01).unwrap();
    let pts = allan(&theta, &AllanOptions::default()).unwrap();
    let fit = identify(&fit_points(&pts, 4096), Kind::Oadev).unwrap();
    for t in [fit.q, fit.n, fit.b, fit.k, fit.r] {
        assert_eq!(t.value, 0.0);
        assert!(!t.identified());
    }
    assert_eq!(fit.min_dev, 0.0);
    // A curve with some zero points (quantised, partly constant) fits without NaN.
    let pts: Vec<FitPoint> = (0..8)
        .map(|i| {
            let tau = 2f64.powi(i);
            FitPoint {
                tau,
                var: if i < 2 { 0.0 } else { 1.0 / tau },
                edf: 100.0,
            }
        })
        .collect();
    let fit = identify(&pts, Kind::Oadev).unwrap();
    for t in [fit.q, fit.n, fit.b, fit.k, fit.r] {
        assert!(t.value.is_finite());
    }
    assert!(identify(&[], Kind::Oadev).is_err());
    assert!(identify(&pts, Kind::Mdev).is_err());
}

/// The model-implied correlation of the log variances between octaves against the one
/// observed over many simulated records: white rate noise (N) plus a random walk (K), 2^13
/// samples, 600 seeds. The sample correlation of 600 pairs has SE ≈ (1 − ρ²)/√600 ≤ 0.041;
/// the tolerance 0.13 is > 3 SE (plus the small log-vs-linear difference of the delta method).
#[test]
fn correlation_between_octaves_matches_simulation() {
    let (n, k, dt, len, seeds) = (1.0, 0.02, 1.0, 1usize << 13, 600);
    let taus: Vec<f64> = (0..9).map(|i| 2f64.powi(i)).collect();
    let model = [
        (sagnac_runtime::analysis::Component::N, n * n),
        (sagnac_runtime::analysis::Component::K, k * k),
    ];
    let r = sagnac_runtime::analysis::variance_correlation(Kind::Oadev, &model, &taus, len, dt)
        .unwrap();
    let mut logs: Vec<Vec<f64>> = vec![Vec::new(); taus.len()];
    for seed in 0..seeds {
        let mut rng = Rng(1000 + seed);
        let mut bias = 0.0;
        let y: Vec<f64> = (0..len)
            .map(|_| {
                bias += k * rng.normal();
                n * rng.normal() + bias
            })
            .collect();
        let theta = Theta::from_rate(&y, dt).unwrap();
        let opts = AllanOptions {
            taus: sagnac_runtime::analysis::TauSet::Octave,
            ..Default::default()
        };
        let pts = allan(&theta, &opts).unwrap();
        for (i, &t) in taus.iter().enumerate() {
            let p = pts.iter().find(|p| (p.tau - t).abs() < 1e-9).unwrap();
            logs[i].push(p.var.ln());
        }
    }
    let corr = |a: &[f64], b: &[f64]| {
        let (ma, mb) = (
            a.iter().sum::<f64>() / a.len() as f64,
            b.iter().sum::<f64>() / b.len() as f64,
        );
        let cov: f64 = a.iter().zip(b).map(|(x, y)| (x - ma) * (y - mb)).sum();
        let va: f64 = a.iter().map(|x| (x - ma).powi(2)).sum();
        let vb: f64 = b.iter().map(|y| (y - mb).powi(2)).sum();
        cov / (va * vb).sqrt()
    };
    for i in 0..taus.len() {
        for j in i + 1..(i + 3).min(taus.len()) {
            let seen = corr(&logs[i], &logs[j]);
            assert!(
                (seen - r[i][j]).abs() < 0.13,
                "tau {} vs {}: model {} seen {seen}",
                taus[i],
                taus[j],
                r[i][j]
            );
        }
    }
}

#[test]
fn a_narrow_band_line_is_found_beside_white_noise() {
    // White rate noise N plus a narrow-band rate at 25 Hz (Re of a complex AR(1) with pole
    // e^(−dt/Tc + i2πf0dt): autocovariance σ²e^(−|h|/Tc)cos(2πf0h)), 100 Hz, 2^20 samples
    // (the ADIS16405 z-axis signature: flat ADEV at 0.01–0.02 s, then a fall steeper than
    // τ^-1/2). NB must enter, with f0 inside its 95 % interval, and N stay identified.
    let (n, sigma, f0, tc, dt): (f64, f64, f64, f64, f64) = (0.05, 0.3, 25.0, 0.5, 0.01);
    let len = 1usize << 20;
    let mut rng = Rng(11);
    let (rho, w) = ((-dt / tc).exp(), 2.0 * std::f64::consts::PI * f0 * dt);
    let (zr, zi, g) = (rho * w.cos(), rho * w.sin(), (1.0 - rho * rho).sqrt());
    let (mut a, mut b) = (rng.normal(), rng.normal());
    let y: Vec<f64> = (0..len)
        .map(|_| {
            let (e1, e2) = (rng.normal(), rng.normal());
            (a, b) = (zr * a - zi * b + g * e1, zi * a + zr * b + g * e2);
            n / dt.sqrt() * rng.normal() + sigma * a
        })
        .collect();
    let fit = two_rounds(&y, dt);
    let nb = fit.nb.expect("no narrow-band term");
    assert!(
        nb.f0_ci95.0 <= f0 && f0 <= nb.f0_ci95.1,
        "f0 {} CI {:?}",
        nb.f0,
        nb.f0_ci95
    );
    assert!(
        fit.n.identified() && fit.n.ci95.0 <= n && n <= fit.n.ci95.1,
        "N {:?}",
        fit.n
    );
    assert!(fit.poor_fit.is_none(), "chi2_red {}", fit.chi2_red);
}
