//! Records with gaps (issue 17 item 8): every estimator sums only the differences that lie
//! inside one contiguous segment. Checked against a direct computation over the kept samples
//! and their original indices, and against the same record without gaps.

use sagnac_runtime::analysis::{
    AllanOptions, Kind, NoiseSpec, TauSet, Theta, allan, deviations, resolve_taus,
};

/// splitmix64 stream.
struct Mix(u64);
impl Mix {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let u1 = self.unit().max(1e-300);
        let u2 = self.unit();
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
    }
}

/// The original indices of the samples kept after cutting `gaps` gaps that drop `frac` of
/// the `n` samples (gap lengths uniform in 1..2·mean, positions uniform).
fn kept_indices(n: usize, gaps: usize, frac: f64, rng: &mut Mix) -> Vec<usize> {
    let mean = (frac * n as f64 / gaps as f64).max(1.0);
    let mut drop = vec![false; n];
    for _ in 0..gaps {
        let len = 1 + (rng.unit() * (2.0 * mean - 1.0)) as usize;
        let at = 1 + (rng.unit() * (n - len - 2) as f64) as usize;
        drop[at..at + len].iter_mut().for_each(|d| *d = true);
    }
    (0..n).filter(|&i| !drop[i]).collect()
}

/// Where a segment starts in the kept samples: a jump of the original index.
fn breaks(orig: &[usize]) -> Vec<usize> {
    (1..orig.len())
        .filter(|&k| orig[k] != orig[k - 1] + 1)
        .collect()
}

/// Σ of the kept samples k..k+len (i128, exact).
fn block(y: &[i64], k: usize, len: usize) -> i128 {
    y[k..k + len].iter().map(|&v| i128::from(v)).sum()
}

/// Direct estimate over every window of the kept samples whose original indices are
/// contiguous: (count, variance). The definitions of NIST SP 1065 on block sums S of m
/// samples: OADEV (S₂ − S₁)²/(2m²), OHDEV (S₃ − 2S₂ + S₁)²/(6m²), MDEV the m-average of the
/// second differences squared, /(2m⁴).
fn direct(kind: Kind, y: &[i64], orig: &[usize], m: usize) -> (usize, f64) {
    let span = match kind {
        Kind::Oadev => 2 * m,
        Kind::Ohdev => 3 * m,
        Kind::Mdev => 3 * m - 1,
        _ => unreachable!(),
    };
    let (mut n, mut sum) = (0usize, 0i128);
    for k in 0..(y.len() + 1).saturating_sub(span) {
        if orig[k + span - 1] - orig[k] != span - 1 {
            continue; // straddles a gap
        }
        let d = match kind {
            Kind::Oadev => block(y, k + m, m) - block(y, k, m),
            Kind::Ohdev => block(y, k + 2 * m, m) - 2 * block(y, k + m, m) + block(y, k, m),
            _ => (0..m)
                .map(|i| block(y, k + i + m, m) - block(y, k + i, m))
                .sum(),
        };
        n += 1;
        sum += d * d;
    }
    let mf = m as f64;
    let c = match kind {
        Kind::Oadev => 2.0 * mf * mf,
        Kind::Ohdev => 6.0 * mf * mf,
        _ => 2.0 * mf.powi(4),
    };
    (n, sum as f64 / (c * n as f64))
}

/// Counts equal the number of differences that straddle no gap, variances equal the direct
/// sums (exactly on the i64 path up to the final f64 rounding; 1e-9 on the f64 path, whose
/// θ carries the rounding of a running sum).
#[test]
fn counts_and_values_match_a_direct_computation() {
    let mut rng = Mix(17);
    let n = 20_000;
    let orig = kept_indices(n, 20, 0.01, &mut rng);
    let codes: Vec<i64> = (0..orig.len())
        .map(|_| (rng.normal() * 1000.0).round() as i64 + 40_000)
        .collect();
    let br = breaks(&orig);
    assert!(br.len() >= 15, "{} segments", br.len() + 1);
    let exact = Theta::from_codes(&codes, 0.01, 1.0)
        .unwrap()
        .with_gaps(br.clone())
        .unwrap();
    let floats: Vec<f64> = codes.iter().map(|&c| c as f64).collect();
    let float = Theta::from_rate(&floats, 0.01)
        .unwrap()
        .with_gaps(br)
        .unwrap();
    for kind in [Kind::Oadev, Kind::Ohdev, Kind::Mdev] {
        let mut ms = resolve_taus(&TauSet::Octave, exact.longest_segment(), 0.01, kind).unwrap();
        if kind == Kind::Mdev {
            ms.retain(|&m| m <= 64); // the direct MDEV costs N·m² here
        }
        for (theta, tol) in [(&exact, 1e-12), (&float, 1e-9)] {
            let raw = deviations(theta, kind, &ms, 2).unwrap();
            for p in raw {
                let (n, var) = direct(kind, &codes, &orig, p.m);
                assert_eq!(p.n, n, "{kind:?} m={}", p.m);
                assert!(
                    (p.var - var).abs() <= tol * var,
                    "{kind:?} m={}: {} vs {var}",
                    p.m,
                    p.var
                );
            }
        }
    }
}

/// 20 gaps dropping 1 % of a white-noise record: every OADEV point of the gapped analysis
/// lies inside the 95 % interval (SP 1065 Table 5 EDF, white FM) of the same record without
/// the gaps. The two share most differences, so their difference is far below the interval
/// width at short τ; the octave set of a gapped record stops where fewer than half of the
/// differences survive (`resolve_taus_for`), so the last point shares at least half. The
/// ignored test runs 200 seeds (`cargo test -p sagnac-runtime --release --test analysis_gaps
/// -- --ignored`); a seed fails when any of its ~9 points is outside, allowed in ≤ 5 % of the
/// seeds (the 95 % level of one point, the others being nested in it).
#[test]
fn gapped_oadev_lies_inside_the_interval_of_the_whole_record() {
    assert_eq!(inside_whole(1, 1 << 17), None);
}

#[test]
#[ignore = "200 seeds, ~20 s"]
fn gapped_oadev_inside_over_seeds() {
    let bad: Vec<_> = (0..200).filter_map(|s| inside_whole(s, 1 << 17)).collect();
    assert!(bad.len() <= 10, "{} of 200 seeds: {bad:?}", bad.len());
}

/// None when every gapped point is inside the whole record's interval; else (seed, m).
fn inside_whole(seed: u64, n: usize) -> Option<(u64, usize)> {
    let mut rng = Mix(seed);
    let y: Vec<f64> = (0..n).map(|_| rng.normal()).collect();
    let orig = kept_indices(n, 20, 0.01, &mut rng);
    let kept: Vec<f64> = orig.iter().map(|&i| y[i]).collect();
    let opts = AllanOptions {
        kind: Kind::Oadev,
        taus: TauSet::Octave,
        ci_level: 0.95,
        noise: NoiseSpec::Fixed(0),
        ..AllanOptions::default()
    };
    let whole = allan(&Theta::from_rate(&y, 0.01).unwrap(), &opts).unwrap();
    let gapped_theta = Theta::from_rate(&kept, 0.01)
        .unwrap()
        .with_gaps(breaks(&orig))
        .unwrap();
    let gapped = allan(&gapped_theta, &opts).unwrap();
    assert!(gapped.len() >= whole.len() - 5 && gapped.len() >= 8);
    for g in &gapped {
        let w = whole.iter().find(|w| w.m == g.m).unwrap();
        assert!(
            g.n < w.n && g.edf < w.edf,
            "m={}: fewer terms, less EDF",
            g.m
        );
        if !(w.dev_lo <= g.dev && g.dev <= w.dev_hi) {
            return Some((seed, g.m));
        }
    }
    None
}

/// Gaps leave a gap-free record unchanged, refuse TOTDEV, and bound τ by the longest segment.
#[test]
fn edges() {
    let y: Vec<f64> = {
        let mut r = Mix(3);
        (0..1000).map(|_| r.normal()).collect()
    };
    let plain = Theta::from_rate(&y, 1.0).unwrap();
    let ms = [1, 2, 4, 8];
    let none = plain.clone().with_gaps(vec![]).unwrap();
    assert_eq!(
        deviations(&plain, Kind::Oadev, &ms, 1).unwrap(),
        deviations(&none, Kind::Oadev, &ms, 1).unwrap()
    );
    let g = plain.with_gaps(vec![300]).unwrap();
    assert_eq!(g.longest_segment(), 700);
    assert!(deviations(&g, Kind::Totdev, &ms, 1).is_err());
    assert!(deviations(&g, Kind::Oadev, &[349], 1).is_ok());
    assert!(deviations(&g, Kind::Oadev, &[350], 1).is_err());
    assert!(
        Theta::from_rate(&y, 1.0)
            .unwrap()
            .with_gaps(vec![1000])
            .is_err()
    );
}
