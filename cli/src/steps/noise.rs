//! Noise identification of a rate recording in deg/s, and its tables in engineering units
//! (`sagnac identify`'s report, `sagnac allan --fit`'s table and JSON, the demo).

use std::fmt::Write as _;

use sagnac_runtime::analysis::{self, Kind, NoiseFit, NoiseSpec, ONE_SIGMA, TauSet, Term, Theta};

use crate::number::fmt4;

/// Factors from a fit on deg/s data to the engineering units, Q N B K R.
pub const FACTORS: [f64; 5] = [3600.0, 60.0, 3600.0, 216_000.0, 12_960_000.0];
/// Term names, Q N B K R.
pub const NAMES: [&str; 5] = ["Q", "N", "B", "K", "R"];
/// The units in ASCII (identify, demo: stable in any terminal).
pub const UNITS_ASCII: [&str; 5] = ["arcsec", "deg/sqrt(h)", "deg/h", "deg/h/sqrt(h)", "deg/h^2"];
/// The units as `sagnac allan` prints them.
pub const UNITS: [&str; 5] = ["arcsec", "deg/√h", "deg/h", "deg/h/√h", "deg/h²"];

/// The five terms of a fit, Q N B K R.
pub fn terms(f: &NoiseFit) -> [Term; 5] {
    [f.q, f.n, f.b, f.k, f.r]
}

/// (name, factor, unit, term) rows of a fit.
pub fn rows<'a>(
    f: &NoiseFit,
    units: &'a [&'a str; 5],
) -> impl Iterator<Item = (&'static str, f64, &'a str, Term)> {
    (0..5).map(move |i| (NAMES[i], FACTORS[i], units[i], terms(f)[i]))
}

/// The two-round identification: a first fit with EDFs from lag-1 noise identification,
/// then EDF weights from that fit's dominant noise types (OADEV, octave τ).
pub fn identify_theta(theta: &Theta, threads: usize) -> Result<NoiseFit, String> {
    // On a power-of-two normalised copy when the record's squares would leave f64 (exact).
    if let Some((scaled, e)) = analysis::normalized(theta).map_err(|e| e.to_string())? {
        let mut fit = identify_theta(&scaled, threads)?;
        analysis::unscale_fit(&mut fit, e);
        return Ok(fit);
    }
    let kind = Kind::Oadev;
    let n = theta.len_rate();
    let err = |e: analysis::AnalysisError| e.to_string();
    let ms = analysis::resolve_taus_for(&TauSet::Octave, theta, kind).map_err(err)?;
    let raw = analysis::deviations(theta, kind, &ms, threads).map_err(err)?;
    let auto = analysis::noise_alphas(theta, &raw, &NoiseSpec::Auto);
    let pts = analysis::finish_points(&raw, &auto, kind, theta, ONE_SIGMA, false).map_err(err)?;
    let first = analysis::identify(&analysis::fit_points(&pts, n), kind).map_err(err)?;
    let alphas = analysis::noise_alphas(theta, &raw, &NoiseSpec::Model(Box::new(first)));
    let pts = analysis::finish_points(&raw, &alphas, kind, theta, ONE_SIGMA, false).map_err(err)?;
    analysis::identify(&analysis::fit_points(&pts, n), kind).map_err(err)
}

/// `sagnac identify`'s fixed-precision table (stable for snapshots).
pub fn report(header: &str, f: &NoiseFit) -> String {
    let mut s = format!(
        "# {header}\n# noise fit: {} octave points, tau {} .. {} s, weighted NNLS, reduced chi2 {:.2}\n",
        f.points,
        fmt4(f.tau_range.0),
        fmt4(f.tau_range.1),
        f.chi2_red
    );
    let _ = writeln!(
        s,
        "{:<4} {:>11} {:>11} {:>11} {:>11}  {:<14} status",
        "term", "value", "std_err", "ci95_lo", "ci95_hi", "unit"
    );
    for (name, k, unit, t) in rows(f, &UNITS_ASCII) {
        let se = t.std_err.map_or_else(|| "-".to_string(), |v| fmt4(v * k));
        let status = if t.identified {
            "identified"
        } else {
            "not identified"
        };
        let _ = writeln!(
            s,
            "{name:<4} {:>11} {:>11} {:>11} {:>11}  {unit:<14} {status}",
            fmt4(t.value * k),
            se,
            fmt4(t.ci95.0 * k),
            fmt4(t.ci95.1 * k),
        );
    }
    let _ = writeln!(
        s,
        "curve minimum {} deg/h at tau {} s (B read as sigma_min/0.664: {} deg/h)",
        fmt4(f.min_dev * 3600.0),
        fmt4(f.min_tau),
        fmt4(f.b_from_min * 3600.0)
    );
    s
}

/// `sagnac allan --fit`'s table.
pub fn fit_table(f: &NoiseFit) -> String {
    let mut s = format!(
        "# noise fit ({} points, τ {} … {} s, WNNLS, reduced χ² {:.2}); input taken as deg/s\n",
        f.points, f.tau_range.0, f.tau_range.1, f.chi2_red
    );
    let _ = writeln!(
        s,
        "{:<5} {:>13} {:>13} {:>13} {:>13}  {:<10} status",
        "term", "value", "std_err", "ci95_lo", "ci95_hi", "unit"
    );
    for (name, k, unit, t) in rows(f, &UNITS) {
        let se = t
            .std_err
            .map_or_else(|| "-".to_string(), |v| format!("{:.6e}", v * k));
        let status = if t.identified {
            "identified"
        } else if t.value > 0.0 {
            "not identified (< 30 % of σ² everywhere)"
        } else {
            "not identified (0 at the bound)"
        };
        let _ = writeln!(
            s,
            "{:<5} {:>13.6e} {:>13} {:>13.6e} {:>13.6e}  {:<10} {status}",
            name,
            t.value * k,
            se,
            t.ci95.0 * k,
            t.ci95.1 * k,
            unit
        );
    }
    let _ = writeln!(
        s,
        "curve minimum: σ_min = {:.6e} deg/h at τ = {} s; bias instability read as σ_min/0.664 = {:.6e} deg/h",
        f.min_dev * 3600.0,
        f.min_tau,
        f.b_from_min * 3600.0
    );
    s
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn fit() -> NoiseFit {
        let t = |value: f64, identified: bool| Term {
            value,
            std_err: identified.then_some(value / 10.0),
            ci95: (value / 2.0, value * 2.0),
            identified,
            a: value * value,
            a_std_err: None,
        };
        NoiseFit {
            kind: Kind::Oadev,
            q: t(0.0, false),
            n: t(1e-3, true),
            b: t(2e-6, true),
            k: t(0.0, false),
            r: t(0.0, false),
            min_dev: 2e-6,
            min_tau: 100.0,
            b_from_min: 3e-6,
            points: 12,
            tau_range: (0.01, 512.0),
            chi2_red: 1.04,
        }
    }

    #[test]
    fn identify_table_in_engineering_units() {
        let r = report("h", &fit());
        assert!(r.starts_with("# h\n# noise fit: 12 octave points, tau 0.01000 .. 512.0 s"));
        let line = |name: &str| -> Vec<String> {
            let l = r.lines().find(|l| l.starts_with(name)).unwrap();
            l.split_whitespace().map(String::from).collect()
        };
        assert_eq!(line("N ")[1..3], ["0.06000", "0.006000"]);
        assert_eq!(line("N ")[6], "identified");
        assert_eq!(line("Q ")[1..3], ["0", "-"]);
        assert!(
            r.ends_with("(B read as sigma_min/0.664: 0.01080 deg/h)\n"),
            "{r}"
        );
    }

    #[test]
    fn allan_fit_table_statuses() {
        let t = fit_table(&fit());
        assert!(t.contains("τ 0.01 … 512 s"), "{t}");
        assert!(t.contains("not identified (0 at the bound)"));
        assert!(t.contains("deg/√h"));
    }

    #[test]
    fn identifies_white_noise() {
        let y = crate::testing::white(20_000, 7);
        let theta = Theta::from_rate(&y, 0.01).unwrap();
        let f = identify_theta(&theta, 1).unwrap();
        assert!(f.n.identified, "{f:?}");
    }
}
