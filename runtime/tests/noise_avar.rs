//! Each noise generator's mean Allan variance over 20 seeds against its exact expected value
//! (math-reference §1). Tolerances: the mean of S independent estimates, each with EDF ν
//! (SP 1065 Table 5 for the noise type) and relative std √(2/ν), has relative std
//! √(2/(νS)); the bound is the two-sided 99.9 % z = 3.29 (see `sim_support::mean_tolerance`).
//! Where no closed-form EDF exists (a GM near dt), the bound is the Student-t 99.9 % interval
//! of the mean from the seeds' own scatter. Seeds are fixed, so each test is deterministic;
//! the 99.9 % level keeps the chance that a correct generator fails any one check below 0.1 %.

mod sim_support;

use sagnac_runtime::kasdin;
use sagnac_runtime::noise::{
    Arw, GmTerm, Quantization, Rrw, bi_correlation_times, bi_section_sigma, bias_instability,
};
use sagnac_runtime::stream::{Stream, TermId};
use sagnac_runtime::theory;
use sim_support::*;

const SEEDS: u64 = 20;
const N: usize = 1 << 18;
const DT: f64 = 0.01;

/// Mean over seeds of the OAVAR at each m, checked against `expected(m)` with the EDF bound.
fn check_edf(
    name: &str,
    kind: Kind,
    ms: &[usize],
    gen_run: impl Fn(u64) -> Vec<f64>,
    expected: impl Fn(usize) -> f64,
) {
    let mut sums = vec![0.0; ms.len()];
    for seed in 0..SEEDS {
        let y = gen_run(seed);
        let theta = angle(&y, DT);
        for (s, &m) in sums.iter_mut().zip(ms) {
            *s += oavar_theta(&theta, DT, m);
        }
    }
    for (s, &m) in sums.iter().zip(ms) {
        let ratio = s / SEEDS as f64 / expected(m);
        let tol = mean_tolerance(edf(kind, N + 1, m), SEEDS as usize);
        assert!(
            (ratio - 1.0).abs() <= tol,
            "{name}: m = {m}: mean/expected = {ratio:.6}, tolerance ±{tol:.2e}"
        );
    }
}

#[test]
fn quantization_is_3q2_over_tau2_at_every_m() {
    let q = 1e-5;
    check_edf(
        "Q",
        Kind::WhitePm,
        &octaves(4096),
        |seed| {
            let mut g = Quantization::new(seed, q, DT).unwrap();
            (0..N).map(|_| g.step()).collect()
        },
        |m| theory::quantization(q, m as f64 * DT),
    );
}

#[test]
fn arw_is_n2_over_tau_at_every_m() {
    let n = 1e-5;
    check_edf(
        "N",
        Kind::WhiteFm,
        &octaves(8192),
        |seed| {
            let mut g = Arw::new(seed, n, DT).unwrap();
            (0..N).map(|_| g.step()).collect()
        },
        |m| theory::arw(n, m as f64 * DT),
    );
}

/// The interval-averaged recipe is exact down to m = 1 (point sampling would be 1.5x there).
#[test]
fn rrw_interval_average_is_exact_at_small_m() {
    let k = 1e-6;
    check_edf(
        "K",
        Kind::RandomWalkFm,
        &octaves(1024),
        |seed| {
            let mut g = Rrw::new(seed, k, DT).unwrap();
            (0..N).map(|_| g.step()).collect()
        },
        |m| theory::rrw(k, m as f64 * DT),
    );
}

/// Kasdin flicker against the exact small-m table (ratio 1/ln2 at m = 1, not 0.664 B).
/// The table has 4-5 significant digits: 1e-4 is added to the statistical bound.
#[test]
fn kasdin_flicker_matches_small_m_table() {
    let b = 1e-5;
    let ms = [1usize, 2, 4, 8, 16, 64, 256];
    let floor = theory::bias_instability_floor(b);
    let mut sums = [0.0; 7];
    for seed in 0..SEEDS {
        let mut s = Stream::new(seed, TermId::User(0));
        let y = kasdin::flicker(&mut s, N, b).unwrap();
        let theta = angle(&y, DT);
        for (acc, &m) in sums.iter_mut().zip(&ms) {
            *acc += oavar_theta(&theta, DT, m);
        }
    }
    for (acc, &m) in sums.iter().zip(&ms) {
        let ratio = acc / SEEDS as f64 / floor / theory::kasdin_ratio(m as u64).unwrap();
        let tol = mean_tolerance(edf(Kind::FlickerFm, N + 1, m), SEEDS as usize) + 1e-4;
        assert!((ratio - 1.0).abs() <= tol, "m = {m}: {ratio:.5} ±{tol:.2e}");
    }
}

/// A GM section with Tc = 3 dt (well inside the "near dt" regime where the continuous formula
/// is wrong) against the exact AR(1) formula; Student-t bound from the seeds' scatter.
#[test]
fn gm_near_dt_matches_exact_ar1_avar() {
    let (sigma, tc) = (2e-4, 3.0 * DT);
    let ms = [1usize, 2, 3, 5, 10, 30, 100, 1000];
    let mut per_m = vec![Vec::new(); ms.len()];
    for seed in 0..SEEDS {
        let mut g = GmTerm::new(seed, TermId::GaussMarkov(0), sigma, tc, DT).unwrap();
        let y: Vec<f64> = (0..N).map(|_| g.step()).collect();
        let theta = angle(&y, DT);
        for (v, &m) in per_m.iter_mut().zip(&ms) {
            v.push(oavar_theta(&theta, DT, m));
        }
    }
    for (v, &m) in per_m.iter().zip(&ms) {
        let e = theory::gm_discrete(sigma, DT / tc, m as u64);
        let half = T999_19 * sample_std(v) / (SEEDS as f64).sqrt();
        assert!(
            (mean(v) - e).abs() <= half,
            "m = {m}: mean {} expected {e} ± {half}",
            mean(v)
        );
        // The continuous formula is measurably different here (the reason the exact one exists).
        if m == 1 {
            let c = theory::gm_continuous(sigma, DT, tc);
            assert!((c - e).abs() > 3.0 * half);
        }
    }
}

/// Bias instability as a GM sum: mean AVAR equals the exact sum of the sections' AR(1)
/// AVARs (FFM EDF inside the flat window), and that exact sum is flat within 2 % of
/// 0.664 B over the declared window.
#[test]
fn bi_gm_sum_matches_exact_sum_and_is_flat() {
    let (b, lo, hi, per_dec) = (1e-5, 0.5, 100.0, 2.0);
    let tcs = bi_correlation_times(lo, hi, per_dec).unwrap();
    let s = bi_section_sigma(b, per_dec);
    let exact = |m: usize| {
        tcs.iter()
            .map(|&tc| theory::gm_discrete(s, DT / tc, m as u64))
            .sum::<f64>()
    };
    // Deterministic: the placement rule keeps the floor within 2 % (ADEV) over [lo, hi].
    let floor = theory::bias_instability_floor(b);
    let m_lo = (lo / DT).round() as usize;
    let m_hi = (hi / DT).round() as usize;
    let mut m = m_lo;
    while m <= m_hi {
        let r = (exact(m) / floor).sqrt();
        assert!(
            (r - 1.0).abs() < 0.02,
            "tau = {} s: ADEV ratio {r}",
            m as f64 * DT
        );
        m = (m as f64 * 1.25).ceil() as usize;
    }
    let ms: Vec<usize> = octaves(N / 8)
        .into_iter()
        .filter(|&m| m >= m_lo && m <= m_hi)
        .collect();
    check_edf(
        "BI",
        Kind::FlickerFm,
        &ms,
        |seed| {
            let mut g = bias_instability(seed, b, lo, hi, per_dec, DT).unwrap();
            (0..N).map(|_| g.step().unwrap()).collect()
        },
        exact,
    );
}

/// Turn-on draws: over 400 seeds the sample variance (known zero mean, ν = 400) lies in the
/// 99.9 % χ² interval (Wilson–Hilferty, accurate to < 1 % at ν = 400).
#[test]
fn turn_on_draws_have_their_sigma() {
    let mut model = bare_model();
    model.turn_on.bias_rad_s = 3e-5;
    model.turn_on.scale_factor = 1e-3;
    let seeds = 400usize;
    let (mut vb, mut vs) = (0.0, 0.0);
    for seed in 0..seeds as u64 {
        let sim = sagnac_runtime::simulator::Simulator::new(&model, seed, DT).unwrap();
        let (b, s) = sim.turn_on();
        vb += b * b;
        vs += s * s;
    }
    let nu = seeds as f64;
    let wh = |z: f64| (1.0 - 2.0 / (9.0 * nu) + z * (2.0 / (9.0 * nu)).sqrt()).powi(3);
    for (v, sigma) in [(vb / nu, 3e-5), (vs / nu, 1e-3)] {
        let r = v / (sigma * sigma);
        assert!(r > wh(-Z999) && r < wh(Z999), "variance ratio {r}");
    }
}

/// A deterministic ramp: AVAR = R²τ²/2 exactly (second difference of a quadratic), one run.
#[test]
fn ramp_avar_is_exact() {
    let mut model = bare_model();
    model.noise.rate_ramp_rad_s2 = 1e-6;
    let s0 = model.scale_factor_v_per_rad_s;
    let y: Vec<f64> = run_static(&model, 1, DT, 4096, 293.15)
        .iter()
        .map(|u| u / s0)
        .collect();
    for m in octaves(1024) {
        let r = oavar(&y, DT, m) / theory::ramp(1e-6, m as f64 * DT);
        assert!((r - 1.0).abs() < 1e-9, "m = {m}: {r}");
    }
}
