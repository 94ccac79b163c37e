//! (1) Bias-instability generator: GM sum at n sections/decade and the Kasdin FFT reference,
//! ns/sample against the largest ADEV error from 0.664·B over the declared τ window.

use std::hint::black_box;

use sagnac_runtime::kasdin::flicker;
use sagnac_runtime::noise::{bi_correlation_times, bi_section_sigma, bias_instability};
use sagnac_runtime::stream::{Stream, TermId};
use sagnac_runtime::theory::{bias_instability_floor, gm_discrete};

use crate::timing::{g3, machine_line, median_s};

/// spec/vg910q.yaml: B = 1 deg/h, flat over 0.1 … 1e4 s; 1 kHz.
const DT: f64 = 1e-3;
const TAU_LO: f64 = 0.1;
const TAU_HI: f64 = 1e4;
const B: f64 = std::f64::consts::PI / 180.0 / 3600.0;
/// Samples per timed run of the GM sum.
const N: usize = 1 << 22;

/// Largest |ADEV/(0.664 B) − 1| of the exact expected AVAR of the GM sum (point-sampled AR(1)
/// sections, math-reference §1.2) on a 50-per-decade τ grid over [τ_lo, τ_hi], and its τ.
pub fn gm_sum_error(per_decade: f64) -> (f64, f64) {
    gm_sum_error_over(per_decade, TAU_LO, TAU_HI)
}

/// As [`gm_sum_error`] over `[lo, hi]` (inside the window: the ripple alone).
pub fn gm_sum_error_over(per_decade: f64, lo: f64, hi: f64) -> (f64, f64) {
    let tcs = bi_correlation_times(TAU_LO, TAU_HI, per_decade).unwrap();
    let s = bi_section_sigma(B, per_decade);
    let floor = bias_instability_floor(B).sqrt();
    let decades = (hi / lo).log10();
    let steps = (50.0 * decades).round() as usize;
    let mut worst = (0.0, lo);
    for i in 0..=steps {
        let tau = lo * 10f64.powf(decades * i as f64 / steps as f64);
        let m = (tau / DT).round() as u64;
        let avar: f64 = tcs.iter().map(|&tc| gm_discrete(s, DT / tc, m)).sum();
        let e = (avar.sqrt() / floor - 1.0).abs();
        if e > worst.0 {
            worst = (e, m as f64 * DT);
        }
    }
    worst
}

pub fn run() -> Result<(), String> {
    println!("## 1. Bias-instability generator\n");
    println!("Machine: {}.", machine_line());
    println!(
        "Command: `sagnac-bench bi` (bench/src/bi.rs). B = 1 deg/h, declared window \
         {TAU_LO} s … {TAU_HI} s (spec/vg910q.yaml), dt = 1 ms. GM sum: `noise::bias_instability` \
         stepped {N} times (one normal per section per sample); thread CPU time, median of 5 runs. Error: the \
         largest |ADEV/(0.664·B) − 1| over the window, from the exact expected AVAR of the \
         point-sampled GM sum (math-reference §1.2 formula per section, summed; 50 τ per decade) \
         — an expected value, no Monte-Carlo noise.\n"
    );
    println!(
        "| generator | sections | ns/sample | ns/section | max ADEV error over the window | at τ | max error over 1 s … 1000 s |"
    );
    println!("|---|---|---|---|---|---|---|");
    for per_decade in [0.5, 1.0, 1.5, 2.0, 3.0] {
        let mut sum =
            bias_instability(1, B, TAU_LO, TAU_HI, per_decade, DT).map_err(|e| e.to_string())?;
        let sections = sum.terms.len();
        let t = median_s(|| {
            let mut acc = 0.0;
            for _ in 0..N {
                acc += sum.step().unwrap_or(0.0);
            }
            black_box(acc);
        });
        let ns = t / N as f64 * 1e9;
        let (err, tau) = gm_sum_error(per_decade);
        let (inner, _) = gm_sum_error_over(per_decade, 1.0, 1e3);
        let default = if per_decade == 2.0 { " (default)" } else { "" };
        println!(
            "| GM sum, {per_decade} /decade{default} | {sections} | {} | {} | {} % | {} s | {} % |",
            g3(ns),
            g3(ns / sections as f64),
            g3(err * 100.0),
            g3(tau),
            g3(inner * 100.0)
        );
    }
    for n in [1usize << 20, 1 << 22] {
        let mut stream = Stream::new(1, TermId::User(0));
        let t = median_s(|| {
            black_box(flicker(&mut stream, n, B).unwrap());
        });
        println!(
            "| Kasdin FFT, block of 2^{} | — | {} | — | ≤ 0.02 % (stationary table, m ≥ 64); needs a block ≥ 2·τ_hi/dt = 2e7 samples to reach τ_hi | — | ≤ 0.02 % |",
            n.trailing_zeros(),
            g3(t / n as f64 * 1e9)
        );
    }
    println!(
        "\nThe GM-sum errors are the §1.3c ripple plus the window edges (poles from τ_lo/19 to \
         6.3·τ_hi); the Kasdin error is math-reference §1.3a's exact table (impulse response \
         with 2^22 taps), which is ≤ 0.02 % for m ≥ 64 (τ ≥ 64 ms here). Kasdin's memory is \
         O(block): 2^22 samples of f64 with the padded FFT buffers are ≈ 200 MB, a 24 h record \
         at 1 kHz ≈ 4–8 GB. No multi-rate GM variant exists in the runtime, so none is measured.\n"
    );
    Ok(())
}
