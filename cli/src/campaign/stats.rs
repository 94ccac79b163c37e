//! The campaign's statistics: per metric the mean with its Monte-Carlo standard error and the
//! 5/50/95/99 % percentiles with distribution-free 95 % intervals; the θ(t) bands.

use serde::Serialize;

use super::columns::{Value, columns, row_values};
use super::{Campaign, Identity};

/// The percentiles reported, %.
pub const PERCENTILES: [f64; 4] = [5.0, 50.0, 95.0, 99.0];

/// z of a two-sided 95 % normal interval.
const Z95: f64 = 1.959_963_984_540_054;

/// One percentile with its 95 % interval from order statistics.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Percentile {
    /// The percentile, %.
    pub p: f64,
    /// Its estimate (linear interpolation between order statistics, Hyndman–Fan type 7).
    pub value: f64,
    /// A 95 % interval: the order statistics of ranks n·p ∓ 1.96·√(n·p·(1−p)) (the binomial
    /// count below the true percentile, normal approximation), clamped to the sample.
    pub ci95: [f64; 2],
}

/// The statistics of one column over all runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Metric {
    /// The column's name (as in runs.csv), or `abs_…` for |θ|.
    pub name: String,
    /// Runs.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Monte-Carlo standard error of the mean, sd/√n (`None` for one run).
    pub mean_se: Option<f64>,
    /// Sample standard deviation (n − 1); `None` for one run.
    pub sd: Option<f64>,
    /// Percentiles 5, 50, 95, 99.
    pub percentiles: Vec<Percentile>,
}

/// Percentile bands of θ(t) over the run (deg).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bands {
    /// Times, s.
    pub t_s: Vec<f64>,
    /// θ percentiles 5, 50, 95 and the 99th percentile of |θ|, deg, at each time.
    pub p5_deg: Vec<f64>,
    /// Median.
    pub p50_deg: Vec<f64>,
    /// 95th.
    pub p95_deg: Vec<f64>,
    /// 99th percentile of |θ|.
    pub abs_p99_deg: Vec<f64>,
}

/// `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// What was run.
    pub campaign: Identity,
    /// Runs.
    pub runs: usize,
    /// One entry per column of runs.csv (but unit/run/seed), then |θ| at each `--at`.
    pub metrics: Vec<Metric>,
    /// θ(t) bands.
    pub bands: Bands,
}

/// Type-7 percentile of sorted `s` (non-empty), `p` in %.
pub fn percentile(s: &[f64], p: f64) -> f64 {
    let h = (s.len() - 1) as f64 * p / 100.0;
    let lo = h.floor() as usize;
    let hi = (lo + 1).min(s.len() - 1);
    s[lo] + (h - lo as f64) * (s[hi] - s[lo])
}

fn percentile_ci(s: &[f64], p: f64) -> [f64; 2] {
    let n = s.len() as f64;
    let q = p / 100.0;
    let half = Z95 * (n * q * (1.0 - q)).sqrt();
    // Ranks are 1-based in the formula; index = rank − 1.
    let lo = ((n * q - half).floor() - 1.0).clamp(0.0, n - 1.0) as usize;
    let hi = ((n * q + half).ceil() - 1.0).clamp(0.0, n - 1.0) as usize;
    [s[lo], s[hi]]
}

/// The statistics of `values` (finite, non-empty).
pub fn metric(name: String, values: &[f64]) -> Metric {
    let n = values.len();
    let mean = values.iter().sum::<f64>() / n as f64;
    let sd = (n > 1).then(|| {
        let ss: f64 = values.iter().map(|v| (v - mean) * (v - mean)).sum();
        (ss / (n - 1) as f64).sqrt()
    });
    let mut s = values.to_vec();
    s.sort_by(f64::total_cmp);
    Metric {
        name,
        n,
        mean,
        mean_se: sd.map(|sd| sd / (n as f64).sqrt()),
        sd,
        percentiles: PERCENTILES
            .iter()
            .map(|&p| Percentile {
                p,
                value: percentile(&s, p),
                ci95: percentile_ci(&s, p),
            })
            .collect(),
    }
}

/// The summary of a campaign (a pure function of its rows: equal rows, equal summary).
pub fn summary(c: &Campaign) -> Summary {
    let cols = columns(&c.identity);
    let values: Vec<Vec<Value>> = c.rows.iter().map(row_values).collect();
    let mut metrics = Vec::new();
    // Columns 0..3 are unit, run, run_seed: labels, not statistics.
    for (j, col) in cols.iter().enumerate().skip(3) {
        let v: Vec<f64> = values.iter().map(|r| r[j].as_f64()).collect();
        metrics.push(metric(col.clone(), &v));
    }
    for (j, col) in cols.iter().enumerate() {
        if col.starts_with("theta_") {
            let v: Vec<f64> = values.iter().map(|r| r[j].as_f64().abs()).collect();
            metrics.push(metric(format!("abs_{col}"), &v));
        }
    }
    let deg = 180.0 / std::f64::consts::PI;
    let mut bands = Bands {
        t_s: c.band_s.clone(),
        p5_deg: Vec::new(),
        p50_deg: Vec::new(),
        p95_deg: Vec::new(),
        abs_p99_deg: Vec::new(),
    };
    for j in 0..c.band_s.len() {
        let mut v: Vec<f64> = c.rows.iter().map(|r| r.band[j] * deg).collect();
        v.sort_by(f64::total_cmp);
        bands.p5_deg.push(percentile(&v, 5.0));
        bands.p50_deg.push(percentile(&v, 50.0));
        bands.p95_deg.push(percentile(&v, 95.0));
        let mut a: Vec<f64> = v.iter().map(|x| x.abs()).collect();
        a.sort_by(f64::total_cmp);
        bands.abs_p99_deg.push(percentile(&a, 99.0));
    }
    Summary {
        campaign: c.identity.clone(),
        runs: c.rows.len(),
        metrics,
        bands,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_interpolate_order_statistics() {
        let s: Vec<f64> = (0..=100).map(f64::from).collect();
        assert_eq!(percentile(&s, 5.0), 5.0);
        assert_eq!(percentile(&s, 99.0), 99.0);
        assert_eq!(percentile(&[1.0, 3.0], 50.0), 2.0);
        assert_eq!(percentile(&[7.0], 95.0), 7.0);
        let ci = percentile_ci(&s, 50.0);
        assert!(ci[0] < 50.0 && ci[1] > 50.0, "{ci:?}");
    }

    #[test]
    fn the_mean_carries_its_standard_error() {
        let m = metric("x".into(), &[1.0, 2.0, 3.0, 4.0]);
        assert_eq!(m.mean, 2.5);
        let sd = (5.0f64 / 3.0).sqrt();
        assert!((m.sd.unwrap() - sd).abs() < 1e-15);
        assert!((m.mean_se.unwrap() - sd / 2.0).abs() < 1e-15);
        assert_eq!(metric("x".into(), &[1.0]).mean_se, None);
    }
}
