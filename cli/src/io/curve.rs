//! An Allan curve from a CSV (`sagnac identify --from-allan`): τ, the deviation (or the
//! variance), optionally the source's interval, turned into fit points with EDFs.
//!
//! EDF, in order of preference: from the source's interval (read as ±2 standard errors of the
//! deviation, as avar and most tools print it: ν = 1/(2 r²), r = (hi − lo)/(4·dev)); from the
//! record length T (`--samples`/`--duration`: ν = T/τ − 1, the simple rule, conservative for
//! overlapping estimators); otherwise equal relative weights (ν = 100 everywhere), whose
//! uncertainties are relative only.

use std::path::Path;

use sagnac_runtime::analysis::FitPoint;

use crate::error::Error;
use crate::io::recording::{ColumnSel, read_table};

/// How to read the curve.
#[derive(Debug, Clone)]
pub struct CurveOptions {
    /// τ column (default `tau_s`, then `tau`).
    pub tau_column: Option<ColumnSel>,
    /// Deviation or variance column (default `adev`, then `avar`/`allan_variance`); a name
    /// containing `var` is read as a variance.
    pub dev_column: Option<ColumnSel>,
    /// Multiply every deviation by this (the `--unit` to deg/s).
    pub to_deg_s: f64,
    /// Record length, s, for EDFs when the file has no interval.
    pub duration: Option<f64>,
}

/// One point of the curve as read (deviation in deg/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CurvePoint {
    /// τ, s.
    pub tau: f64,
    /// Deviation.
    pub dev: f64,
    /// The source's interval, if the file has one.
    pub interval: Option<(f64, f64)>,
}

/// The curve, its fit points, and whether the weights are relative only.
#[derive(Debug, Clone)]
pub struct Curve {
    /// The points as read.
    pub points: Vec<CurvePoint>,
    /// Fit points (variance, EDF).
    pub fit: Vec<FitPoint>,
    /// True when no interval and no record length were given (equal relative weights).
    pub relative_only: bool,
    /// The deviation column's name.
    pub column: String,
}

fn find(t: &crate::io::recording::Table, names: &[&str]) -> Option<usize> {
    names
        .iter()
        .find_map(|n| t.names.iter().position(|c| c.eq_ignore_ascii_case(n)))
}

/// Read `path` as an Allan curve.
pub fn read_curve(path: &Path, o: &CurveOptions) -> Result<Curve, Error> {
    let shown = path.display();
    let t = read_table(path)?;
    if !t.named {
        return Err(Error::Input(format!(
            "{shown}: an Allan curve needs a header (tau_s and adev or avar columns)"
        )));
    }
    let tau_i = match &o.tau_column {
        Some(c) => t.find(c)?,
        None => find(&t, &["tau_s", "tau"]).ok_or_else(|| {
            Error::Input(format!(
                "{shown}: no tau_s column; name it with --tau-column"
            ))
        })?,
    };
    let dev_i = match &o.dev_column {
        Some(c) => t.find(c)?,
        None => find(&t, &["adev", "dev", "avar", "allan_variance"]).ok_or_else(|| {
            Error::Input(format!(
                "{shown}: no adev or avar column; name it with --dev-column"
            ))
        })?,
    };
    let column = t.names[dev_i].clone();
    let is_var = column.to_ascii_lowercase().contains("var");
    let lo_i = find(&t, &["dev_lo", "lci"]);
    let hi_i = find(&t, &["dev_hi", "uci"]);
    let mut points = Vec::new();
    for r in 0..t.rows() {
        let line = t.lines.get(r).copied().unwrap_or(r + 1);
        let tau = t.columns[tau_i][r];
        let raw = t.columns[dev_i][r];
        if !(tau > 0.0 && tau.is_finite() && raw >= 0.0 && raw.is_finite()) {
            return Err(Error::Input(format!(
                "{shown}:{line}: tau {tau} and deviation {raw} must be positive and finite"
            )));
        }
        let dev = if is_var { raw.sqrt() } else { raw } * o.to_deg_s;
        let interval = match (lo_i, hi_i) {
            (Some(a), Some(b)) => {
                Some((t.columns[a][r] * o.to_deg_s, t.columns[b][r] * o.to_deg_s))
            }
            _ => None,
        };
        points.push(CurvePoint { tau, dev, interval });
    }
    if points.windows(2).any(|w| w[1].tau <= w[0].tau) {
        return Err(Error::Input(format!(
            "{shown}: tau must increase down the file"
        )));
    }
    let relative_only = points.iter().all(|p| p.interval.is_none()) && o.duration.is_none();
    let fit = points
        .iter()
        .map(|p| {
            let nu = match (p.interval, o.duration) {
                (Some((lo, hi)), _) if hi > lo && p.dev > 0.0 => {
                    let r = (hi - lo) / (4.0 * p.dev);
                    1.0 / (2.0 * r * r)
                }
                (_, Some(d)) => (d / p.tau - 1.0).max(1.0),
                _ => 100.0,
            };
            FitPoint {
                tau: p.tau,
                var: p.dev * p.dev,
                edf: nu,
            }
        })
        .collect();
    Ok(Curve {
        points,
        fit,
        relative_only,
        column,
    })
}
