//! The digital output chain (issue 11): rate quantization at the LSB (white rate error, not
//! Q), the Δθ register with its remainder carried (the angle never drifts; a white *angle*
//! error, IEEE 952's Q), the decimation filter's transfer function, and the compensator
//! reading counts.

mod sim_support;

use sagnac_runtime::compensator::Compensator;
use sagnac_runtime::digital::Fir;
use sagnac_runtime::model::{Decimation, Digital, DigitalQuantity, GyroModel};
use sagnac_runtime::simulator::Simulator;
use sim_support::*;

/// A digital gyro: rate LSB `lsb` (rad/s), so S0 = 1/lsb counts per rad/s.
fn digital_rate(lsb: f64) -> GyroModel {
    let mut m = bare_model();
    m.scale_factor_v_per_rad_s = 1.0 / lsb;
    m.range_rad_s = 300.0 * DEG;
    m.output.digital = Some(Digital {
        quantity: DigitalQuantity::Rate,
        register_bits: None,
        internal_rate_hz: None,
        decimation: None,
    });
    m
}

/// A Δθ gyro: angle LSB `lsb` (rad), S0 = 1/lsb counts per rad.
fn digital_dtheta(lsb: f64) -> GyroModel {
    let mut m = digital_rate(lsb);
    m.output.digital.as_mut().unwrap().quantity = DigitalQuantity::DeltaTheta;
    m
}

/// A noiseless constant rate: the rate register holds one count value, so its OADEV is
/// exactly 0 at every τ — the rate-quantization curve of a constant input (its error is a
/// constant, which every Allan difference cancels; rate rounding is not Q).
#[test]
fn rate_output_of_a_constant_rate_has_zero_allan_deviation() {
    let (dt, lsb) = (1e-3, 0.05 * DEG);
    let model = digital_rate(lsb);
    let mut sim = Simulator::new(&model, 1, dt).unwrap();
    let omega = 12.345_678 * DEG;
    let c: Vec<f64> = (0..20_000).map(|_| sim.step(omega, 293.15).u_v).collect();
    assert!(c.iter().all(|&x| x == (omega / lsb).round()));
    for m in octaves(4096) {
        assert_eq!(oavar(&c, dt, m), 0.0, "m = {m}");
    }
}

/// A busy signal (ARW ≫ LSB) in the rate register: the rounding error `e = counts − u` is
/// white with variance LSB²/12, so AVAR_e(τ)·τ/(dt/12) = 1 (counts) at every m: the
/// theoretical rate-quantization curve, slope −1/2. Tolerance: 99.9 % of the mean of 20
/// independent AVAR estimates with the white-FM EDF (SP 1065 Table 5).
#[test]
fn rate_quantization_of_a_busy_signal_is_white_rate_noise() {
    let (dt, n, seeds) = (1e-3, 1usize << 16, 20u64);
    let lsb = 0.05 * DEG;
    let mut q = digital_rate(lsb);
    q.noise.arw_rad_per_sqrt_s = 2.0 / 60.0 * DEG; // 2 deg/√h: 0.63 deg/s per sample ≈ 13 LSB
    let mut exact = q.clone();
    exact.output.digital = None; // the same u, unrounded, in counts
    let ms = octaves(1024);
    let mut sums = vec![0.0; ms.len()];
    for seed in 0..seeds {
        let a = run_static(&exact, seed, dt, n, 293.15);
        let b = run_static(&q, seed, dt, n, 293.15);
        let e: Vec<f64> = b.iter().zip(&a).map(|(b, a)| b - a).collect();
        assert!(e.iter().all(|x| x.abs() <= 0.5 + 1e-9));
        let theta = angle(&e, dt);
        for (s, &m) in sums.iter_mut().zip(&ms) {
            *s += oavar_theta(&theta, dt, m);
        }
    }
    for (s, &m) in sums.iter().zip(&ms) {
        let tau = m as f64 * dt;
        let r = s / seeds as f64 * tau / (dt / 12.0);
        let tol = mean_tolerance(edf(Kind::WhiteFm, n + 1, m), seeds as usize);
        assert!((r - 1.0).abs() <= tol, "m = {m}: {r} ± {tol}");
    }
}

/// Δθ with the remainder carried: over 1e7 samples of a constant rate with a white rate noise
/// on it, the summed counts times the LSB stay within one LSB of the true angle (the sum of
/// the increments, accumulated exactly in i128 fixed point).
#[test]
fn delta_theta_angle_never_drifts_from_rounding() {
    let (dt, lsb) = (1e-3, 0.02 / 3600.0 * DEG); // 0.02 arcsec
    let mut model = digital_dtheta(lsb);
    let mut exact = model.clone();
    exact.output.digital = None;
    model.noise.arw_rad_per_sqrt_s = 0.012 / 60.0 * DEG;
    exact.noise.arw_rad_per_sqrt_s = model.noise.arw_rad_per_sqrt_s;
    let (mut q, mut e) = (
        Simulator::new(&model, 3, dt).unwrap(),
        Simulator::new(&exact, 3, dt).unwrap(),
    );
    let omega = 1.234_567 * DEG;
    // Exact angle in units of 2^-60 count (every f64 increment here is a multiple of it to
    // within 2^-60, far below the 1-LSB bound).
    let scale = 2f64.powi(60);
    let (mut counts, mut truth, mut worst) = (0i64, 0i128, 0.0f64);
    for _ in 0..10_000_000u32 {
        counts += q.step(omega, 293.15).u_v as i64;
        let inc = e.step(omega, 293.15).u_v * dt; // counts of this sample, unrounded
        truth += (inc * scale).round() as i128;
        let err = (counts as i128 * (1i128 << 60) - truth) as f64 / scale;
        worst = worst.max(err.abs());
    }
    assert!(worst <= 1.0, "angle error reached {worst} LSB");
    assert!(
        worst > 0.1,
        "the test never exercised the rounding ({worst})"
    );
}

/// Δθ of a busy signal: the angle error (the negated remainder) is white and uniform,
/// variance LSB²/12, so the rate error has AVAR = 3·Q²/τ² with Q = LSB/√12 — the slope −1
/// quantization term of IEEE 952. AVAR·τ²/(3/12) = 1 (counts) at every m; white-PM EDF,
/// 99.9 % of the mean of 20 estimates.
#[test]
fn delta_theta_rounding_is_angle_quantization() {
    let (dt, n, seeds) = (1e-3, 1usize << 16, 20u64);
    let lsb = 0.02 / 3600.0 * DEG;
    let mut q = digital_dtheta(lsb);
    q.noise.arw_rad_per_sqrt_s = 0.012 / 60.0 * DEG; // 1.2e-5 rad/s per sample ≈ 120 LSB/s·dt
    let mut exact = q.clone();
    exact.output.digital = None;
    let ms = octaves(1024);
    let mut sums = vec![0.0; ms.len()];
    for seed in 0..seeds {
        let a = run_static(&exact, seed, dt, n, 293.15);
        let b = run_static(&q, seed, dt, n, 293.15);
        // rate error in counts per second: counts/dt − unrounded u
        let e: Vec<f64> = b.iter().zip(&a).map(|(b, a)| b / dt - a).collect();
        let theta = angle(&e, dt);
        for (s, &m) in sums.iter_mut().zip(&ms) {
            *s += oavar_theta(&theta, dt, m);
        }
    }
    for (s, &m) in sums.iter().zip(&ms) {
        let tau = m as f64 * dt;
        let r = s / seeds as f64 * tau * tau / (3.0 / 12.0);
        let tol = mean_tolerance(edf(Kind::WhitePm, n + 1, m), seeds as usize);
        assert!((r - 1.0).abs() <= tol, "m = {m}: {r} ± {tol}");
    }
}

/// The decimation filter as simulated (the kernel's ring and dot product on the model's
/// taps) against its formula, at 20 frequencies up to Nyquist of the internal rate: a
/// steady-state cosine in, the decimated output against Re(H(f)·e^{iωn}), within 1e-9.
#[test]
fn decimation_transfer_function_matches_its_formula() {
    let ma = |w: f64, l: f64| {
        // H_MA(ω) = e^{−iω(L−1)/2} · sin(Lω/2) / (L sin(ω/2))
        let mag = if w == 0.0 {
            1.0
        } else {
            (l * w / 2.0).sin() / (l * (w / 2.0).sin())
        };
        (mag, -w * (l - 1.0) / 2.0)
    };
    type Formula = Box<dyn Fn(f64) -> (f64, f64)>;
    let cases: Vec<(Decimation, Formula)> = vec![
        (
            Decimation::MovingAverage { length: 5 },
            Box::new(move |w| ma(w, 5.0)),
        ),
        (
            Decimation::Cic {
                order: 3,
                length: 8,
            },
            Box::new(move |w| {
                let (m, p) = ma(w, 8.0);
                (m * m * m, 3.0 * p)
            }),
        ),
        (
            Decimation::Fir {
                taps: vec![0.25, 0.5, 0.25],
            },
            Box::new(|w: f64| (0.5 + 0.5 * w.cos(), -w)),
        ),
    ];
    let (r, fs) = (4usize, 4000.0);
    for (dec, formula) in cases {
        let taps = dec.taps();
        for i in 0..20 {
            let f = fs / 2.0 * i as f64 / 19.0;
            let w = std::f64::consts::TAU * f / fs;
            let (mag, phase) = formula(w);
            let mut fir = Fir::new(vec![0.0; taps.len()]).unwrap();
            let mut worst: f64 = 0.0;
            for n in 0..400 * r {
                fir.push((w * n as f64).cos());
                if (n + 1) % r == 0 && n >= taps.len() {
                    let want = mag * (w * n as f64 + phase).cos();
                    worst = worst.max((fir.output(&taps) - want).abs());
                }
            }
            assert!(worst <= 1e-9, "{dec:?} at {f} Hz: {worst}");
        }
    }
}

/// Internal sampling with a moving average over the output interval: white rate noise at the
/// internal rate averages to exactly N/√dt per output sample, so the output's AVAR is N²/τ at
/// every m (the decimation is exact, nothing aliases). 20 seeds, white-FM EDF, 99.9 %.
#[test]
fn moving_average_decimation_keeps_the_arw() {
    let (dt, n, seeds) = (1e-3, 1usize << 15, 20u64);
    let mut model = bare_model();
    model.noise.arw_rad_per_sqrt_s = 0.04 / 60.0 * DEG;
    model.output.digital = Some(Digital {
        quantity: DigitalQuantity::Rate,
        register_bits: None,
        internal_rate_hz: Some(5000.0),
        decimation: Some(Decimation::MovingAverage { length: 5 }),
    });
    model.scale_factor_v_per_rad_s = 1e9; // counts per rad/s: rounding far below the noise
    let nn = model.noise.arw_rad_per_sqrt_s * 1e9;
    let ms = octaves(512);
    let mut sums = vec![0.0; ms.len()];
    for seed in 0..seeds {
        let mut sim = Simulator::new(&model, seed, dt).unwrap();
        assert_eq!(sim.decimation(), 5);
        let y: Vec<f64> = (0..n).map(|_| sim.step(0.0, 293.15).u_v).collect();
        for (s, &m) in sums.iter_mut().zip(&ms) {
            *s += oavar(&y, dt, m);
        }
    }
    for (s, &m) in sums.iter().zip(&ms) {
        let tau = m as f64 * dt;
        let r = s / seeds as f64 * tau / (nn * nn);
        let tol = mean_tolerance(edf(Kind::WhiteFm, n + 1, m), seeds as usize);
        assert!((r - 1.0).abs() <= tol, "m = {m}: {r} ± {tol}");
    }
}

/// Counts in, rate out: the compensator of a rate register returns counts/S0, of a Δθ
/// register counts/(S0·dt); a register at its limit is flagged saturated.
#[test]
fn compensator_reads_counts() {
    let dt = 1e-3;
    let lsb = 0.05 * DEG;
    let mut model = digital_rate(lsb);
    model.output.saturate = true;
    model.output.digital.as_mut().unwrap().register_bits = Some(14);
    let mut sim = Simulator::new(&model, 0, dt).unwrap();
    let mut comp = Compensator::from_model(&model, dt).unwrap();
    let omega = 100.0 * DEG;
    let est = comp.compensate(sim.step(omega, 293.15).u_v, 293.15);
    assert!((est.rate_rad_s - omega).abs() <= 0.5 * lsb);
    assert!(est.flags.is_empty());
    // 300 deg/s = 6000 counts saturates at the range (below the 14-bit register's 8191).
    let out = sim.step(400.0 * DEG, 293.15);
    assert!(out.saturated && out.u_v == 6000.0);
    assert!(!comp.compensate(out.u_v, 293.15).flags.is_empty());

    let alsb = 0.02 / 3600.0 * DEG;
    let dm = digital_dtheta(alsb);
    let mut sim = Simulator::new(&dm, 0, dt).unwrap();
    let mut comp = Compensator::from_model(&dm, dt).unwrap();
    let sum: f64 = (0..1000)
        .map(|_| {
            comp.compensate(sim.step(omega, 293.15).u_v, 293.15)
                .rate_rad_s
                * dt
        })
        .sum();
    assert!((sum - omega * 1000.0 * dt).abs() <= alsb, "{sum}");
}
