//! Arguments several commands share, declared once and flattened into each command
//! (`#[command(flatten)]`), so their names and help texts cannot drift apart.

use sagnac_runtime::analysis::TauSet;

pub use crate::io::recording::{ColumnSel, Gaps};

/// 180/π: degrees per radian.
pub const DEG: f64 = 180.0 / std::f64::consts::PI;
/// (deg/h) per (rad/s).
pub const DEG_H: f64 = DEG * 3600.0;
/// 0 °C in K.
pub const C0: f64 = 273.15;

/// The one column an analysis reads (allan, identify).
#[derive(clap::Args, Debug, Clone)]
pub struct SampledColumn {
    /// Column to analyse: a CSV header name or a 0-based index (needed when there are several).
    #[arg(long)]
    pub column: Option<ColumnSel>,
    /// Sample rate in Hz (default: from the t_s column).
    #[arg(long, value_parser = parse_rate)]
    pub rate: Option<f64>,
    /// Multiply every sample by X first (a number or a fraction such as 1/0.007).
    #[arg(long, default_value = "1", value_parser = parse_scale)]
    pub scale: f64,
    /// Time gaps (steps of several periods in the time column): `refuse` names the first;
    /// `skip` computes every deviation over the contiguous segments, leaving out the
    /// differences that straddle a gap (counts, EDF and intervals follow).
    #[arg(long, value_enum, default_value_t = Gaps::Refuse)]
    pub gaps: Gaps,
}

/// Time and output columns of a loop recording (calibrate, compensate, compare).
#[derive(clap::Args, Debug, Clone)]
pub struct OutputColumns {
    /// Time column (s).
    #[arg(long, default_value = "t_s")]
    pub time: ColumnSel,
    /// Gyro output column (V).
    #[arg(long, default_value = "u_v")]
    pub output: ColumnSel,
}

/// The gyro temperature column and its unit (calibrate, compensate).
#[derive(clap::Args, Debug, Clone)]
pub struct TemperatureColumn {
    /// Gyro temperature column.
    #[arg(long, default_value = "temp_gyro_c")]
    pub temperature: ColumnSel,
    /// Unit of the temperature column.
    #[arg(long, value_enum, default_value_t = TempUnit::DegC)]
    pub temp_unit: TempUnit,
}

/// Unit of a rate column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum RateUnit {
    /// deg/s.
    #[value(name = "deg/s")]
    DegS,
    /// rad/s.
    #[value(name = "rad/s")]
    RadS,
}

impl RateUnit {
    /// The factor to rad/s.
    pub fn to_rad_s(self) -> f64 {
        match self {
            RateUnit::DegS => 1.0 / DEG,
            RateUnit::RadS => 1.0,
        }
    }
}

/// Unit of a temperature column.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum TempUnit {
    /// °C.
    #[value(name = "degC")]
    DegC,
    /// K.
    K,
}

impl TempUnit {
    /// `v` in K.
    pub fn to_k(self, v: f64) -> f64 {
        match self {
            TempUnit::DegC => v + C0,
            TempUnit::K => v,
        }
    }
}

/// `--scale`: a number or a fraction `a/b`, finite and non-zero.
pub fn parse_scale(s: &str) -> Result<f64, String> {
    let num = |t: &str| {
        t.trim()
            .parse::<f64>()
            .map_err(|_| format!("`{s}` is not a number or a/b"))
    };
    let v = match s.split_once('/') {
        Some((a, b)) => num(a)? / num(b)?,
        None => num(s)?,
    };
    if v.is_finite() && v != 0.0 {
        Ok(v)
    } else {
        Err(format!("scale must be finite and non-zero, got {s}"))
    }
}

/// `--rate`: a sample rate in Hz, finite and > 0. A value parser like `--scale`'s, so the
/// same mistake (`--rate 0`, `--scale 0`) is the same usage error (exit 2).
pub fn parse_rate(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v > 0.0 => Ok(v),
        Ok(_) => Err(format!(
            "the sample rate must be finite and > 0 Hz, got {s}"
        )),
        Err(_) => Err(format!("`{s}` is not a sample rate in Hz")),
    }
}

/// `--taus`: octave, decade, all, or a comma-separated list of positive τ in seconds.
pub fn parse_taus(s: &str) -> Result<TauSet, String> {
    match s.trim() {
        "octave" => Ok(TauSet::Octave),
        "decade" => Ok(TauSet::Decade),
        "all" => Ok(TauSet::All),
        list => list
            .split(',')
            .map(|t| {
                let t = t.trim();
                match t.parse::<f64>() {
                    Ok(x) if x.is_finite() && x > 0.0 => Ok(x),
                    _ => Err(format!(
                        "`{t}` is not a positive τ in seconds (use octave, decade, all or a list like 0.01,0.1,1)"
                    )),
                }
            })
            .collect::<Result<Vec<f64>, String>>()
            .map(TauSet::Seconds),
    }
}

/// `--ci`: a probability in (0, 1) whose interval the χ² inverse resolves: both tail
/// probabilities `p/2` and `1 − p/2` (p = 1 − level) distinct from 0 and 1 in f64, and
/// finite, positive interval factors from 1 to 10⁹ degrees of freedom.
pub fn parse_level(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(v) if v > 0.0 && v < 1.0 => {
            let p = 1.0 - v;
            let resolved = p / 2.0 > 0.0
                && 1.0 - p / 2.0 < 1.0
                && [1.0, 2.0, 10.0, 1e3, 1e6, 1e9].iter().all(|&nu| {
                    let (lo, hi) = sagnac_runtime::analysis::ci_factors(nu, p);
                    lo.is_finite() && hi.is_finite() && lo > 0.0 && hi >= lo
                });
            if resolved {
                Ok(v)
            } else {
                Err(format!(
                    "`{s}` is too close to 1: the χ² inverse cannot resolve its interval (use at most 0.999999)"
                ))
            }
        }
        _ => Err(format!("`{s}` must be a probability in (0, 1), e.g. 0.95")),
    }
}

/// Parse a time in the spec language (`2h`, `10 min`, `7200 s`) for option `flag`; it must
/// be positive and finite.
pub fn parse_time(flag: &str, src: &str) -> Result<f64, String> {
    let value =
        sagnac_compiler::expr::parse_value(src).map_err(|e| format!("{flag} `{src}`: {e}"))?;
    let q = value.as_quantity().ok_or_else(|| {
        format!(
            "{flag} `{src}`: expected a time such as `2 h`, found {}",
            value.kind()
        )
    })?;
    let time = sagnac_compiler::expr::dim_of("s").map_err(|e| e.to_string())?;
    if q.dim != time {
        return Err(format!(
            "{flag} `{src}`: expected a time such as `2 h` or `7200 s`, found dimension {}",
            q.dim
        ));
    }
    if !(q.value > 0.0 && q.value.is_finite()) {
        return Err(format!("{flag} `{src}`: must be positive"));
    }
    Ok(q.value)
}

/// A comma-separated list of times (`60s,10min,1h`), each as [`parse_time`].
pub fn parse_times(flag: &str, src: &str) -> Result<Vec<f64>, String> {
    src.split(',').map(|t| parse_time(flag, t.trim())).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn scales() {
        assert_eq!(parse_scale("2").unwrap(), 2.0);
        assert_eq!(parse_scale("1/4").unwrap(), 0.25);
        assert!(parse_scale("0").is_err());
        assert!(parse_scale("a/b").unwrap_err().contains("not a number"));
        assert_eq!(parse_rate("100").unwrap(), 100.0);
        for bad in ["0", "-1", "inf", "nan", "x"] {
            assert!(parse_rate(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn tau_sets_and_levels() {
        assert_eq!(parse_taus("decade").unwrap(), TauSet::Decade);
        assert_eq!(
            parse_taus("0.1, 1").unwrap(),
            TauSet::Seconds(vec![0.1, 1.0])
        );
        assert!(parse_taus("1,-2").unwrap_err().starts_with("`-2`"));
        assert_eq!(parse_level("0.95").unwrap(), 0.95);
        assert!(parse_level("1").is_err());
        assert!(parse_level("0.999999").is_ok());
        let e = parse_level("0.9999999999999999").unwrap_err();
        assert!(e.contains("cannot resolve"), "{e}");
    }

    #[test]
    fn units() {
        assert_eq!(TempUnit::DegC.to_k(25.0), 298.15);
        assert_eq!(TempUnit::K.to_k(300.0), 300.0);
        assert_eq!(RateUnit::RadS.to_rad_s(), 1.0);
    }
}
