//! Standard errors that respect correlated gyro noise: the sandwich
//! `Cov(θ̂) = (JᵀJ)⁻¹ · JᵀΣJ · (JᵀJ)⁻¹` with Σ the covariance of the model's noise terms.
//!
//! A white-residual formula `s²(JᵀJ)⁻¹` is badly optimistic here: bias instability and rate
//! random walk wander over hours, exactly the time scale of a thermal profile. Σ is never
//! formed; `JᵀΣJ` is accumulated in one pass per term from each generator's exact structure
//! (math-reference §1):
//!
//! * white rate (ARW), `σ² = N²/dt`: `σ²·JᵀJ`;
//! * quantization, `y = (Q/dt)(e_{k+1} − e_k)`: `(Q/dt)²·Σ_j d_j d_jᵀ`, `d_j = x_{j−1} − x_j`;
//! * RRW (interval-averaged, `b_0 = 0`): `K²dt·Σ_i l_i l_iᵀ + (K²dt/12)·JᵀJ`,
//!   `l_i = x_i/2 + Σ_{k>i} x_k`;
//! * GM section (σ, φ = e^{−dt/Tc}, stationary start): `σ²·[JᵀJ + Σ_i (x_i g_iᵀ + g_i x_iᵀ)]`,
//!   `g_i = φ(g_{i−1} + x_{i−1})` — bias instability is its sum of sections;
//! * rate ramp as a random slope of σ R: `R²·(Σ t_i x_i)(Σ t_i x_i)ᵀ`.
//!
//! `x_i` is row i of J (zero for excluded samples, which removes them from every sum).

use std::vec;
use std::vec::Vec;

use crate::model::Noise;
use crate::model::{bi_correlation_times, bi_section_sigma};

/// Accumulate `JᵀΣJ` for `noise` over the columns `cols` (equal length, period `dt`).
/// Returns `None` if the bias-instability generator settings are unusable.
pub fn jt_sigma_j(noise: &Noise, cols: &[Vec<f64>], dt: f64) -> Option<Vec<Vec<f64>>> {
    let n = cols.first().map_or(0, Vec::len);
    jt_sigma_j_rows(noise, n, cols.len(), dt, |i, x| {
        for (j, c) in cols.iter().enumerate() {
            x[j] = c[i];
        }
    })
}

/// [`jt_sigma_j`] of the `n × p` matrix whose row i `row(i, x)` writes into `x`: no matrix is
/// held (bounded memory); rows are asked for once forward, and once backward with RRW.
pub fn jt_sigma_j_rows(
    noise: &Noise,
    n: usize,
    p: usize,
    dt: f64,
    mut row: impl FnMut(usize, &mut [f64]),
) -> Option<Vec<Vec<f64>>> {
    let mut m = vec![vec![0.0; p]; p];
    let mut x = vec![0.0; p];
    let add_outer = |m: &mut [Vec<f64>], w: f64, a: &[f64], b: &[f64]| {
        for i in 0..p {
            let wa = w * a[i];
            if wa != 0.0 {
                for j in 0..p {
                    m[i][j] += wa * b[j];
                }
            }
        }
    };

    // Stationary GM sections: bias instability plus the extra GM terms.
    let mut sections: Vec<(f64, f64)> = Vec::new();
    if noise.bias_instability_rad_s > 0.0 {
        let g = &noise.bias_instability_generator;
        let s = bi_section_sigma(noise.bias_instability_rad_s, g.sections_per_decade);
        for tc in bi_correlation_times(g.tau_lo_s, g.tau_hi_s, g.sections_per_decade).ok()? {
            sections.push((s, tc));
        }
    }
    for g in &noise.gauss_markov {
        if g.sigma_rad_s > 0.0 && g.tau_s > 0.0 {
            sections.push((g.sigma_rad_s, g.tau_s));
        }
    }
    let k2dt = noise.rrw_rad_per_s_sqrt_s.powi(2) * dt;
    let white = noise.arw_rad_per_sqrt_s.powi(2) / dt
        + k2dt / 12.0
        + sections.iter().map(|(s, _)| s * s).sum::<f64>();

    // One forward pass: JᵀJ (white part), quantization differences, GM cross terms, ramp.
    let phis: Vec<f64> = sections
        .iter()
        .map(|&(_, tc)| crate::kernel::gm::decay(dt / tc))
        .collect();
    let s2: Vec<f64> = sections.iter().map(|&(s, _)| s * s).collect();
    let mut g = vec![vec![0.0; p]; sections.len()];
    let mut gtot = vec![0.0; p];
    let mut prev = vec![0.0; p];
    let mut d = vec![0.0; p];
    let mut tsum = vec![0.0; p];
    let q2 = (noise.quantization_rad / dt).powi(2);
    let mut cross = vec![vec![0.0; p]; p];
    for i in 0..n {
        row(i, &mut x);
        if white > 0.0 {
            add_outer(&mut m, white, &x, &x);
        }
        if q2 > 0.0 {
            for j in 0..p {
                d[j] = prev[j] - x[j];
            }
            add_outer(&mut m, q2, &d, &d);
        }
        if !sections.is_empty() {
            gtot.iter_mut().for_each(|v| *v = 0.0);
            for (s, gs) in g.iter_mut().enumerate() {
                let phi = phis[s];
                for j in 0..p {
                    gs[j] = phi * (gs[j] + prev[j]);
                    gtot[j] += s2[s] * gs[j];
                }
            }
            add_outer(&mut cross, 1.0, &x, &gtot);
        }
        if noise.rate_ramp_rad_s2 != 0.0 {
            let t = i as f64 * dt;
            for j in 0..p {
                tsum[j] += t * x[j];
            }
        }
        prev.copy_from_slice(&x);
    }
    if q2 > 0.0 {
        // Last difference d_N = x_{N−1} − 0.
        add_outer(&mut m, q2, &prev, &prev);
    }
    for i in 0..p {
        for j in 0..p {
            m[i][j] += cross[i][j] + cross[j][i];
        }
    }
    if noise.rate_ramp_rad_s2 != 0.0 {
        add_outer(&mut m, noise.rate_ramp_rad_s2.powi(2), &tsum, &tsum);
    }
    // RRW: backward pass with tail sums.
    if k2dt > 0.0 {
        let mut tail = vec![0.0; p];
        let mut l = vec![0.0; p];
        for i in (0..n).rev() {
            row(i, &mut x);
            for j in 0..p {
                l[j] = 0.5 * x[j] + tail[j];
                tail[j] += x[j];
            }
            add_outer(&mut m, k2dt, &l, &l);
        }
    }
    Some(m)
}

/// Per-sample standard deviation of the stationary part of the noise (ARW, quantization,
/// GM sections), rad/s: what the fit residual RMS should be near if the model is right and
/// the random walks are small.
pub fn stationary_sigma(noise: &Noise, dt: f64) -> f64 {
    let mut v = noise.arw_rad_per_sqrt_s.powi(2) / dt + 2.0 * (noise.quantization_rad / dt).powi(2);
    if noise.bias_instability_rad_s > 0.0 {
        let g = &noise.bias_instability_generator;
        if let Ok(tcs) = bi_correlation_times(g.tau_lo_s, g.tau_hi_s, g.sections_per_decade) {
            v += tcs.len() as f64
                * bi_section_sigma(noise.bias_instability_rad_s, g.sections_per_decade).powi(2);
        }
    }
    v += noise
        .gauss_markov
        .iter()
        .map(|g| g.sigma_rad_s.powi(2))
        .sum::<f64>();
    v.sqrt()
}
