//! Hard numerical cases of math-reference §5 for the thermal lag and the GM kernel.

mod sim_support;

use sagnac_runtime::gm::GmSection;
use sagnac_runtime::lag::Lag;
use sagnac_runtime::noise::GmTerm;
use sagnac_runtime::stream::TermId;
use sim_support::*;

const RAMP: f64 = 1.0 / 60.0; // 1 K/min in K/s

/// dt ≫ τ (h/τ = 1e3, 1e6, 1e300): φ = 0 exactly, T follows T_e within r·τ, Ṫ = ΔT_e/h to
/// rounding, no NaN; the subnormal band 708 < h/τ < 745 gives φ = 0, not a subnormal.
#[test]
fn lag_and_gm_with_dt_much_greater_than_tau() {
    let h = 1.0;
    for x in [1e3, 1e6, 1e300, 708.5, 720.0, 744.9] {
        let tau = h / x;
        let mut lag = Lag::new(tau, h).unwrap();
        assert_eq!(lag.phi, 0.0);
        let g = GmSection::new(1.0, tau, h).unwrap();
        assert_eq!(g.phi, 0.0);
        assert_eq!(g.drive, 1.0);
        let mut prev = f64::NAN;
        for k in 0..100 {
            let te = 250.0 + RAMP * k as f64 * h;
            let (t, tdot) = lag.step(te);
            assert!(t.is_finite() && tdot.is_finite());
            assert!(
                (te - t).abs() <= RAMP * tau * (1.0 + 1e-12) + 1e-13,
                "x = {x}"
            );
            if k > 0 {
                // ΔT_e/h of the inputs as given (the difference of adjacent f64 is exact).
                assert!(
                    (tdot - (te - prev) / h).abs() < 1e-16,
                    "x = {x}, k = {k}: {tdot}"
                );
                assert!((tdot - RAMP).abs() < 1e-13);
            }
            prev = te;
        }
    }
}

/// dt ≫ Tc makes a GM white with variance s²: 20 seeds × 2^16 samples, sample variance within
/// the 99.9 % χ² bound of ν = 20·2^16 (normal approximation: relative std √(2/ν)).
#[test]
fn gm_with_dt_much_greater_than_tc_is_white_with_variance_s2() {
    let (s, n, seeds) = (3.0, 1usize << 16, 20u64);
    let mut acc = 0.0;
    for seed in 0..seeds {
        let mut g = GmTerm::new(seed, TermId::GaussMarkov(0), s, 1e-3, 1.0).unwrap();
        for _ in 0..n {
            let x = g.step();
            acc += x * x;
        }
    }
    let nu = (n as u64 * seeds) as f64;
    let r = acc / nu / (s * s);
    assert!((r - 1.0).abs() < Z999 * (2.0 / nu).sqrt(), "{r}");
}

/// dt ≪ τ (h/τ = 1e-8 … 1e-17): the lag's ramp response and Ṫ stay exact (the naive
/// `1 − φ²` would be 0 at 1e-17 and wrong by 2e-5 at 1e-12).
#[test]
fn lag_and_gm_with_dt_much_less_than_tau() {
    for x in [1e-8, 1e-10, 1e-12, 1e-14, 1e-17] {
        let h = 1.0;
        let tau = h / x;
        let mut lag = Lag::new(tau, h).unwrap();
        let mut last = (0.0, 0.0);
        for k in 0..1000 {
            last = lag.step(250.0 + RAMP * k as f64 * h);
        }
        let t = 999.0 * h;
        let e = -RAMP * tau * (-t / tau).exp_m1();
        assert!(
            (last.1 - e / tau).abs() <= 1e-12 * RAMP,
            "x = {x}: Tdot {}",
            last.1
        );
        assert!((250.0 + RAMP * t - last.0 - e).abs() < 1e-10, "x = {x}");
        let g = GmSection::new(2.0, tau, h).unwrap();
        assert!(
            (g.drive / (2.0 * (2.0 * x).sqrt()) - 1.0).abs() < 1e-7,
            "x = {x}"
        );
    }
}

/// The intensity-parameterised GM with Tc → ∞ is a point-sampled random walk:
/// E[AVAR] = q²τ/3·(1 + 1/(2m²)) (math-reference §1.1). 20 seeds × 2^16, RWFM EDF bound.
#[test]
fn gm_intensity_form_reproduces_random_walk_avar() {
    let (q, dt, n, seeds) = (1e-3, 0.01, 1usize << 16, 20u64);
    let ms = [1usize, 2, 4, 16, 64, 256];
    let mut sums = [0.0; 6];
    for seed in 0..seeds {
        let mut g = GmSection::from_intensity(q, 1e17 * dt, dt).unwrap();
        let mut s = sagnac_runtime::stream::Stream::new(seed, TermId::User(1));
        let y: Vec<f64> = (0..n).map(|_| g.step(s.normal())).collect();
        let theta = angle(&y, dt);
        for (a, &m) in sums.iter_mut().zip(&ms) {
            *a += oavar_theta(&theta, dt, m);
        }
    }
    for (a, &m) in sums.iter().zip(&ms) {
        let mf = m as f64;
        let e = q * q * mf * dt / 3.0 * (1.0 + 1.0 / (2.0 * mf * mf));
        let r = a / seeds as f64 / e;
        let tol = mean_tolerance(edf(Kind::RandomWalkFm, n + 1, m), seeds as usize);
        assert!((r - 1.0).abs() <= tol, "m = {m}: {r} ± {tol}");
    }
}

/// τ_w = 1e-12 s, ramp 1 K/min, h = 10 ms: the error-state Ṫ equals the exact slope of the
/// given inputs, ΔT_e/h, to 1e-14 K/s; the subtraction form `(T_e − T)/τ` is far off (it
/// divides a rounding residue of T ≈ 233 K, ulp 2.8e-14 K, by 1e-12 s).
#[test]
fn tdot_when_tau_w_tends_to_zero() {
    let (tau, h) = (1e-12, 0.01);
    let mut lag = Lag::new(tau, h).unwrap();
    let mut worst_sub: f64 = 0.0;
    let mut prev = f64::NAN;
    for k in 0..360_000u32 {
        let te = 233.15 + RAMP * (k as f64 * h);
        let (t, tdot) = lag.step(te);
        if k > 0 {
            let exact = (te - prev) / h;
            assert!((tdot - exact).abs() < 1e-14, "k = {k}: {tdot} vs {exact}");
            worst_sub = worst_sub.max(((te - t) / tau - exact).abs());
        }
        prev = te;
    }
    assert!(
        worst_sub > 1e-3 * RAMP,
        "subtraction form unexpectedly fine: {worst_sub}"
    );
}
