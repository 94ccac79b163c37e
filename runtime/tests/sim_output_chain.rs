//! Output-chain hard cases (math-reference §1.1 notes, §5): ADC rounding is white rate noise
//! (slope −1/2, N_eq = D·√(dt/12)), not angle quantization; an LSB larger than the signal.

mod sim_support;

use sagnac_runtime::simulator::Simulator;
use sim_support::*;

/// A busy signal (ARW ≫ LSB) rounded to D: the rounding error e = u_adc − u is white with
/// variance D²/12, so AVAR_e(τ)·τ/(D²dt/12) = 1 at every m (slope −1/2; a Q-like slope −1
/// would make the ratio fall as 1/m). 20 seeds × 2^17, WFM EDF bound (conservative: uniform
/// errors have a smaller kurtosis than Gaussian ones, so their AVAR scatters less).
#[test]
fn adc_rounding_is_white_not_quantization() {
    let (dt, n, seeds) = (1e-3, 1usize << 17, 20u64);
    let mut model = bare_model();
    model.noise.arw_rad_per_sqrt_s = 0.04 / 60.0 * DEG;
    let lsb = 1e-5; // V; per-sample noise 0.148 mV ≈ 15 LSB
    let mut quantized = model.clone();
    quantized.output.adc_lsb_v = Some(lsb);
    let ms = octaves(1024);
    let mut sums = vec![0.0; ms.len()];
    for seed in 0..seeds {
        let a = run_static(&model, seed, dt, n, 293.15);
        let b = run_static(&quantized, seed, dt, n, 293.15);
        let e: Vec<f64> = b.iter().zip(&a).map(|(b, a)| b - a).collect();
        assert!(e.iter().all(|x| x.abs() <= 0.5 * lsb * (1.0 + 1e-9)));
        let theta = angle(&e, dt);
        for (s, &m) in sums.iter_mut().zip(&ms) {
            *s += oavar_theta(&theta, dt, m);
        }
    }
    for (s, &m) in sums.iter().zip(&ms) {
        let tau = m as f64 * dt;
        let r = s / seeds as f64 * tau / (lsb * lsb * dt / 12.0);
        let tol = mean_tolerance(edf(Kind::WhiteFm, n + 1, m), seeds as usize);
        assert!((r - 1.0).abs() <= tol, "m = {m}: {r} ± {tol}");
    }
}

/// Quantization step larger than the signal. A constant input gives one output level and an
/// Allan variance of exactly 0 (no NaN from 0/0 anywhere). A ±0.3 LSB sinusoid with 0.05 LSB
/// noise collapses to at most 3 levels and the short-τ ADEV is far below the input's.
#[test]
fn quantization_step_larger_than_signal() {
    let dt = 0.01;
    let lsb = 1e-3;
    let mut model = bare_model();
    model.output.adc_lsb_v = Some(lsb);
    let s0 = model.scale_factor_v_per_rad_s;
    let mut sim = Simulator::new(&model, 1, dt).unwrap();
    let constant = 0.2 * lsb / s0;
    let u: Vec<f64> = (0..10_000)
        .map(|_| sim.step(constant, 293.15).u_v)
        .collect();
    assert!(u.iter().all(|&x| x == 0.0));
    for m in octaves(2048) {
        assert_eq!(oavar(&u, dt, m), 0.0);
    }

    // 0.05 LSB rms per sample from ARW: N/√dt·S0 = 0.05 LSB.
    model.noise.arw_rad_per_sqrt_s = 0.05 * lsb / s0 * dt.sqrt();
    let mut clean = model.clone();
    clean.output.adc_lsb_v = None;
    let (mut a, mut b) = (
        Simulator::new(&model, 2, dt).unwrap(),
        Simulator::new(&clean, 2, dt).unwrap(),
    );
    let (mut q, mut c) = (Vec::new(), Vec::new());
    for k in 0..200_000 {
        let w = 0.3 * lsb / s0 * (std::f64::consts::TAU * (k as f64 * dt) / 500.0).sin();
        q.push(a.step(w, 293.15).u_v);
        c.push(b.step(w, 293.15).u_v);
    }
    let mut levels: Vec<i64> = q.iter().map(|x| (x / lsb).round() as i64).collect();
    levels.sort_unstable();
    levels.dedup();
    // Only ±1 LSB excursions at 4σ beyond the peaks: at most the levels −1, 0, +1.
    assert!(
        levels.iter().all(|l| l.abs() <= 1) && levels.contains(&0),
        "{levels:?}"
    );
    let (aq, ac) = (oavar(&q, dt, 1).sqrt(), oavar(&c, dt, 1).sqrt());
    assert!(aq < 0.2 * ac, "quantized ADEV {aq} vs input {ac}");
}
