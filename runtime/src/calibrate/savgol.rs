//! Ṫ from a measured temperature: Savitzky–Golay derivative (quadratic, symmetric window of
//! `L = 2h+1` samples) and the window rule of math-reference §4.3.
//!
//! For a symmetric window the quadratic SG derivative equals the least-squares slope:
//! `Ṫ_k = Σ_{i=−h..h} i·T_{k+i} / (dt·Σ i²)`. Near the ends the window is the first (last) `L`
//! samples and the derivative of their least-squares quadratic is evaluated at the sample.
//! The window is non-causal: right for calibration, wrong for an on-line compensator.

use std::vec;
use std::vec::Vec;

/// Savitzky–Golay derivative of `temp` (uniform period `dt`) with half-width `h` (L = 2h+1).
/// Requires `temp.len() ≥ 2h+1` and `h ≥ 1`; returns `None` otherwise.
pub fn derivative(temp: &[f64], dt: f64, h: usize) -> Option<Vec<f64>> {
    let n = temp.len();
    let l = 2 * h + 1;
    if h == 0 || n < l || !(dt > 0.0 && dt.is_finite()) {
        return None;
    }
    // Work relative to the first sample: the window sums then carry kelvin offsets, not ~300 K.
    // (Computed where used, not held: the record may be 1e8 samples.)
    let t0 = temp[0];
    let x = |i: usize| temp[i] - t0;
    let hf = h as f64;
    let sum_i2 = hf * (hf + 1.0) * (2.0 * hf + 1.0) / 3.0;
    let mut out = vec![0.0; n];
    // Interior: running sums A = Σ T_{k+i}, B = Σ i·T_{k+i}, refreshed exactly every
    // `REFRESH` samples so rounding cannot accumulate along a long record.
    const REFRESH: usize = 1024;
    let direct = |k: usize| -> (f64, f64) {
        let mut a = 0.0;
        let mut b = 0.0;
        for (j, v) in (k - h..=k + h).map(x).enumerate() {
            a += v;
            b += (j as f64 - hf) * v;
        }
        (a, b)
    };
    let (mut a, mut b) = direct(h);
    for k in h..n - h {
        if (k - h).is_multiple_of(REFRESH) {
            (a, b) = direct(k);
        }
        out[k] = b / (sum_i2 * dt);
        if k + h + 1 < n {
            // B_{k+1} = B_k − A_k + (h+1)·T_{k−h} + h·T_{k+h+1}; A slides by one.
            let old = x(k - h);
            let new = x(k + h + 1);
            b = b - a + (hf + 1.0) * old + hf * new;
            a = a - old + new;
        }
    }
    // Ends: quadratic fit over the first / last L samples, derivative at each sample.
    let head = quadratic_fit(&(0..l).map(x).collect::<Vec<_>>());
    let tail = quadratic_fit(&(n - l..n).map(x).collect::<Vec<_>>());
    for k in 0..h {
        out[k] = slope_at(head, k as f64) / dt;
        let j = n - h + k;
        out[j] = slope_at(tail, (l - h + k) as f64) / dt;
    }
    Some(out)
}

/// Least-squares quadratic `c0 + c1·s + c2·s²` through `y` at `s = 0..len`, returned in the
/// centred variable `u = s − mid` as (c1, c2, mid): the derivative is `c1 + 2c2(s − mid)`.
fn quadratic_fit(y: &[f64]) -> (f64, f64, f64) {
    let n = y.len() as f64;
    let mid = (n - 1.0) / 2.0;
    // Centred u is symmetric, so odd moments vanish: the slope decouples from (c0, c2).
    let (mut su2, mut su4, mut sy, mut suy, mut su2y) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (i, &v) in y.iter().enumerate() {
        let u = i as f64 - mid;
        su2 += u * u;
        su4 += u * u * u * u;
        sy += v;
        suy += u * v;
        su2y += u * u * v;
    }
    let c1 = suy / su2;
    // [n su2; su2 su4]·[c0; c2] = [sy; su2y]
    let det = n * su4 - su2 * su2;
    let c2 = if det != 0.0 {
        (n * su2y - su2 * sy) / det
    } else {
        0.0
    };
    (c1, c2, mid)
}

fn slope_at((c1, c2, mid): (f64, f64, f64), s: f64) -> f64 {
    c1 + 2.0 * c2 * (s - mid)
}

/// What the window rule saw and chose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindowChoice {
    /// Half-width h (window L = 2h+1 samples).
    pub half_width: usize,
    /// Estimated white temperature noise (incl. quantization), K.
    pub sigma_t: f64,
    /// Estimated rms third derivative of the temperature, K/s³.
    pub t3_rms: f64,
}

/// Smallest half-width the rule will return: a 5-point window.
pub const MIN_HALF_WIDTH: usize = 2;

/// MSE-optimal window (math-reference §4.3): with `L = 2h+1`,
/// noise variance `σ_T²·12/(L(L²−1)dt²)` and bias `T'''dt²(3h²+3h−1)/30`; minimising their sum
/// over h gives `h ≈ (112.5·σ_T²/(T'''²dt⁶))^(1/7)`; we evaluate the exact sum on the integers
/// around it. `σ_T` comes from third differences (`Var Δ³T = 20σ²` for white noise) and `T'''`
/// from third differences of block means (≈ 30 s blocks) with their noise share removed.
/// The result is clamped to `[MIN_HALF_WIDTH, (n−1)/4]`.
pub fn choose_window(temp: &[f64], dt: f64) -> Option<WindowChoice> {
    let n = temp.len();
    if n < 4 * MIN_HALF_WIDTH + 1 || !(dt > 0.0 && dt.is_finite()) {
        return None;
    }
    let max_h = ((n - 1) / 4).max(MIN_HALF_WIDTH);
    let d3 = |x: &[f64], i: usize| x[i + 3] - 3.0 * x[i + 2] + 3.0 * x[i + 1] - x[i];
    let sigma2 = (0..n - 3).map(|i| d3(temp, i).powi(2)).sum::<f64>() / ((n - 3) as f64 * 20.0);
    let block = ((30.0 / dt).round() as usize).clamp(1, (n / 8).max(1));
    let means: Vec<f64> = temp
        .chunks_exact(block)
        .map(|c| c.iter().sum::<f64>() / block as f64)
        .collect();
    let t3_rms = if means.len() >= 4 {
        let bd = block as f64 * dt;
        let ms = (0..means.len() - 3)
            .map(|i| d3(&means, i).powi(2))
            .sum::<f64>()
            / (means.len() - 3) as f64;
        let noise = 20.0 * sigma2 / block as f64;
        ((ms - noise).max(0.0)).sqrt() / (bd * bd * bd)
    } else {
        0.0
    };
    let mse = |h: usize| {
        let hf = h as f64;
        let l = 2.0 * hf + 1.0;
        let noise = sigma2 * 12.0 / (l * (l * l - 1.0) * dt * dt);
        let bias = t3_rms * dt * dt * (3.0 * hf * hf + 3.0 * hf - 1.0) / 30.0;
        noise + bias * bias
    };
    let half_width = if t3_rms == 0.0 {
        // No measurable curvature: the widest window has the least noise and no bias.
        if sigma2 == 0.0 { MIN_HALF_WIDTH } else { max_h }
    } else if sigma2 == 0.0 {
        MIN_HALF_WIDTH
    } else {
        let guess = (112.5 * sigma2 / (t3_rms * t3_rms * dt.powi(6))).powf(1.0 / 7.0);
        let g = if guess.is_finite() {
            guess.round().clamp(MIN_HALF_WIDTH as f64, max_h as f64) as usize
        } else {
            max_h
        };
        let lo = (g / 2).max(MIN_HALF_WIDTH);
        let hi = (g * 2).min(max_h);
        (lo..=hi)
            .min_by(|&a, &b| mse(a).total_cmp(&mse(b)))
            .unwrap_or(g)
    };
    Some(WindowChoice {
        half_width,
        sigma_t: sigma2.sqrt(),
        t3_rms,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_quadratics_everywhere() {
        let dt = 0.5;
        let temp: Vec<f64> = (0..200)
            .map(|k| {
                let t = k as f64 * dt;
                290.0 + 0.01 * t - 2e-4 * t * t
            })
            .collect();
        let d = derivative(&temp, dt, 7).unwrap();
        for (k, v) in d.iter().enumerate() {
            let t = k as f64 * dt;
            let want = 0.01 - 4e-4 * t;
            assert!((v - want).abs() < 1e-11, "k={k}: {v} vs {want}");
        }
    }

    #[test]
    fn running_sums_match_the_direct_sum_on_a_long_record() {
        let dt = 0.1;
        let temp: Vec<f64> = (0..50_000)
            .map(|k| 300.0 + (k as f64 * 1e-3).sin() * 20.0)
            .collect();
        let h = 40;
        let d = derivative(&temp, dt, h).unwrap();
        let sum_i2: f64 = (1..=h).map(|i| 2.0 * (i * i) as f64).sum();
        for k in [h, 1000, 33_333, 50_000 - h - 1] {
            let b: f64 = (0..=2 * h)
                .map(|j| (j as f64 - h as f64) * (temp[k - h + j] - temp[0]))
                .sum();
            assert!((d[k] - b / (sum_i2 * dt)).abs() < 1e-9, "k={k}");
        }
    }

    #[test]
    fn too_short_or_bad_inputs_are_none() {
        assert!(derivative(&[1.0, 2.0, 3.0], 1.0, 2).is_none());
        assert!(derivative(&[1.0; 10], 0.0, 2).is_none());
        assert!(derivative(&[1.0; 10], 1.0, 0).is_none());
        assert!(choose_window(&[1.0; 5], 1.0).is_none());
    }
}
