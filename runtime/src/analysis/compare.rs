//! Comparing two rate records of the same process (a recording and a simulation of its spec):
//! block averages, OADEV curves with intervals and a verdict per octave τ; and the block
//! statistics of an error signal that the compensation summary reports.
//!
//! Verdict: for the same process `ln(s_a²/s_b²)` has variance ≈ `2/ν_a + 2/ν_b` (χ² estimates
//! with the Greenhall EDFs ν); a τ is inside when the log ratio lies within
//! `±z·sqrt(2/ν_a + 2/ν_b)`, z the two-sided standard normal quantile of the level. With octave
//! τ the verdicts are nearly independent, so at 95 % about one in twenty falls outside by
//! chance.

use super::{
    AllanPoint, AnalysisError, Kind, NoiseSpec, TauSet, Theta, chi2_quantile, deviations,
    finish_points, noise_alphas, resolve_taus_for,
};

/// OADEV of the rate samples `y` at octave τ with `4·m ≤ N` (as for identification), with
/// two-sided intervals at `level` and EDFs from lag-1 noise identification.
pub fn oadev_octaves(y: &[f64], dt: f64, level: f64) -> Result<Vec<AllanPoint>, AnalysisError> {
    oadev_octaves_gapped(y, &[], dt, level)
}

/// [`oadev_octaves`] of a record with gaps before the samples `gaps` (see
/// [`Theta::with_gaps`]): no difference straddles a gap, τ as [`resolve_taus_for`] bounds it.
pub fn oadev_octaves_gapped(
    y: &[f64],
    gaps: &[usize],
    dt: f64,
    level: f64,
) -> Result<Vec<AllanPoint>, AnalysisError> {
    let mut theta = Theta::from_rate(y, dt)?.with_gaps(gaps.to_vec())?;
    let e = super::pow2::normalize(&mut theta)?; // exact; keeps the squares inside f64
    let kind = Kind::Oadev;
    let n = theta.len_rate();
    let ms = resolve_taus_for(&TauSet::Octave, &theta, kind)?;
    let ms: Vec<usize> = ms.into_iter().filter(|&m| 4 * m <= n).collect();
    let raw = deviations(&theta, kind, &ms, 0)?;
    let alphas = noise_alphas(&theta, &raw, &NoiseSpec::Auto);
    let mut points = finish_points(&raw, &alphas, kind, &theta, level, false)?;
    super::pow2::unscale_points(&mut points, e);
    Ok(points)
}

/// Two-sided standard normal quantile: `P(|Z| ≤ z) = level` ⇔ `P(χ²₁ ≤ z²) = level`.
pub fn z_of_level(level: f64) -> f64 {
    chi2_quantile(1.0, level).sqrt()
}

/// Block means of `y` over windows of `w` samples (the partial last window dropped; `w = 0`
/// is taken as 1).
pub fn averages(y: &[f64], w: usize) -> Vec<f64> {
    y.chunks_exact(w.max(1))
        .map(|c| c.iter().sum::<f64>() / c.len() as f64)
        .collect()
}

/// Mean and sample standard deviation (divisor n − 1) of `x`; NaN where undefined (no
/// values; one value for the deviation).
pub fn mean_std(x: &[f64]) -> (f64, f64) {
    if x.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let s = if x.len() > 1 {
        (x.iter().map(|v| (v - m) * (v - m)).sum::<f64>() / (x.len() - 1) as f64).sqrt()
    } else {
        f64::NAN
    };
    (m, s)
}

/// What [`block_stats`] measures of an error signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BlockStats {
    /// RMS of the block means (NaN without a complete block).
    pub rms: f64,
    /// Mean over every accepted sample (NaN without one).
    pub mean: f64,
    /// Number of complete blocks.
    pub blocks: usize,
}

/// RMS of the `block`-sample means of `x` over the samples where `ok` holds (flagged samples
/// are skipped, so a block gathers `block` accepted samples; a partial last block is
/// dropped), and the mean over all accepted samples.
pub fn block_stats(x: &[f64], ok: &[bool], block: usize) -> BlockStats {
    let (mut sum, mut k, mut sq, mut nb, mut all, mut nall) = (0.0, 0, 0.0, 0usize, 0.0, 0usize);
    for (v, &g) in x.iter().zip(ok) {
        if !g {
            continue;
        }
        all += v;
        nall += 1;
        sum += v;
        k += 1;
        if k == block {
            let m = sum / block as f64;
            sq += m * m;
            nb += 1;
            (sum, k) = (0.0, 0);
        }
    }
    BlockStats {
        rms: if nb > 0 {
            (sq / nb as f64).sqrt()
        } else {
            f64::NAN
        },
        mean: if nall > 0 {
            all / nall as f64
        } else {
            f64::NAN
        },
        blocks: nb,
    }
}

/// Both records averaged over one window.
#[derive(Debug, Clone, PartialEq)]
pub struct WindowAverages {
    /// The window, s.
    pub window_s: f64,
    /// Block means of the first record.
    pub a: Vec<f64>,
    /// Block means of the second record.
    pub b: Vec<f64>,
}

/// One octave τ present in both curves, with its verdict.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Verdict {
    /// The first record's point.
    pub a: AllanPoint,
    /// The second record's point.
    pub b: AllanPoint,
    /// The log variance ratio lies within the interval.
    pub inside: bool,
}

/// The result of [`compare_rates`].
#[derive(Debug, Clone, PartialEq)]
pub struct RateComparison {
    /// One entry per requested averaging window, in order.
    pub windows: Vec<WindowAverages>,
    /// OADEV of the first record (see [`oadev_octaves`]).
    pub a: Vec<AllanPoint>,
    /// OADEV of the second record.
    pub b: Vec<AllanPoint>,
    /// The normal quantile of the level ([`z_of_level`]).
    pub z: f64,
    /// The τ where both deviations are positive at the same averaging factor.
    pub verdicts: Vec<Verdict>,
}

impl RateComparison {
    /// How many octaves are inside their interval.
    pub fn inside(&self) -> usize {
        self.verdicts.iter().filter(|v| v.inside).count()
    }
}

/// Compare two rate records sampled at the same `dt`: their block means over `windows_s`
/// (seconds, each rounded to whole samples) and their OADEV with a verdict per octave at the
/// two-sided `level`.
pub fn compare_rates(
    a: &[f64],
    b: &[f64],
    dt: f64,
    level: f64,
    windows_s: &[f64],
) -> Result<RateComparison, AnalysisError> {
    compare_rates_gapped(a, &[], b, dt, level, windows_s)
}

/// [`compare_rates`] with gaps in the first record before the samples `a_gaps`: its OADEV
/// leaves out the differences that straddle a gap ([`oadev_octaves_gapped`]); the block means
/// are of the samples as they come.
pub fn compare_rates_gapped(
    a: &[f64],
    a_gaps: &[usize],
    b: &[f64],
    dt: f64,
    level: f64,
    windows_s: &[f64],
) -> Result<RateComparison, AnalysisError> {
    // Two octaves (m = 1, 2 with 4·m ≤ N) at least.
    const MIN_SAMPLES: usize = 8;
    if a.len().min(b.len()) < MIN_SAMPLES {
        return Err(AnalysisError::TooShort {
            n: a.len().min(b.len()),
            needed: MIN_SAMPLES,
        });
    }
    let windows = windows_s
        .iter()
        .map(|&w_s| {
            let w = ((w_s / dt).round() as usize).max(1);
            WindowAverages {
                window_s: w_s,
                a: averages(a, w),
                b: averages(b, w),
            }
        })
        .collect();
    let pa = oadev_octaves_gapped(a, a_gaps, dt, level)?;
    let pb = oadev_octaves(b, dt, level)?;
    let z = z_of_level(level);
    let verdicts = pa
        .iter()
        .zip(&pb)
        .filter(|(a, b)| a.m == b.m && a.var > 0.0 && b.var > 0.0)
        .map(|(a, b)| {
            let lr = (a.var / b.var).ln();
            let bound = z * (2.0 / a.edf + 2.0 / b.edf).sqrt();
            Verdict {
                a: *a,
                b: *b,
                inside: lr.abs() <= bound,
            }
        })
        .collect::<Vec<_>>();
    if verdicts.is_empty() {
        return Err(AnalysisError::BadOption(
            "nothing to compare: no octave τ has a positive deviation in both records (is one of them constant?)".into(),
        ));
    }
    Ok(RateComparison {
        windows,
        a: pa,
        b: pb,
        z,
        verdicts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn averages_drop_the_partial_window() {
        assert_eq!(averages(&[1.0, 3.0, 5.0, 7.0, 9.0], 2), vec![2.0, 6.0]);
        assert_eq!(averages(&[1.0, 2.0], 0), vec![1.0, 2.0]);
    }

    #[test]
    fn mean_and_sample_deviation() {
        let (m, s) = mean_std(&[1.0, 2.0, 3.0]);
        assert_eq!(m, 2.0);
        assert_eq!(s, 1.0);
        assert!(mean_std(&[]).0.is_nan());
        assert!(mean_std(&[4.0]).1.is_nan());
    }

    #[test]
    fn z_of_95_percent() {
        assert!((z_of_level(0.95) - 1.959_964).abs() < 1e-5);
    }

    #[test]
    fn block_stats_skip_flagged_samples() {
        let x = [1.0, 100.0, 3.0, -1.0, -3.0, 7.0];
        let ok = [true, false, true, true, true, true];
        let s = block_stats(&x, &ok, 2);
        // Blocks (1, 3) and (−1, −3); 7 is a partial block.
        assert_eq!(s.blocks, 2);
        assert_eq!(s.rms, 2.0);
        assert_eq!(s.mean, 7.0 / 5.0);
        let none = block_stats(&x, &[false; 6], 2);
        assert!(none.rms.is_nan() && none.mean.is_nan() && none.blocks == 0);
    }

    #[test]
    fn a_record_compared_with_itself_is_inside_everywhere() {
        // A deterministic pseudo-random white rate.
        let mut s = 1u64;
        let y: Vec<f64> = (0..4096)
            .map(|_| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                (s >> 11) as f64 / (1u64 << 53) as f64 - 0.5
            })
            .collect();
        let c = compare_rates(&y, &y, 0.01, 0.95, &[0.1, 1.0]).unwrap();
        assert_eq!(c.windows.len(), 2);
        assert_eq!(c.windows[0].a.len(), 409);
        assert!(!c.verdicts.is_empty());
        assert_eq!(c.inside(), c.verdicts.len());
        assert!(c.a.iter().all(|p| 4 * p.m <= y.len()));
    }
}
