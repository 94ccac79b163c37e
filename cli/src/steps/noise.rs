//! Noise identification of a rate recording (or an Allan curve) in deg/s, and its tables in
//! engineering units (`sagnac identify`'s report, `sagnac allan --fit`'s table and JSON, the
//! demo).

use std::fmt::Write as _;

use sagnac_runtime::analysis::{
    self, AllanPoint, Alpha, FitPoint, IdentifyOptions, Kind, NoiseFit, NoiseSpec, ONE_SIGMA,
    RawPoint, Status, TauSet, Term, Theta,
};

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

/// What to fit: the τ window and a forced structure.
#[derive(Debug, Clone, Default)]
pub struct FitWindow {
    /// Smallest τ fitted, s.
    pub tau_min: Option<f64>,
    /// Largest τ fitted, s.
    pub tau_max: Option<f64>,
    /// Fit exactly these components instead of selecting them.
    pub forced: Option<Vec<analysis::Component>>,
}

impl FitWindow {
    /// Keep the points inside the window.
    pub fn keep(&self, pts: Vec<FitPoint>) -> Vec<FitPoint> {
        pts.into_iter()
            .filter(|p| {
                self.tau_min.is_none_or(|t| p.tau >= t * (1.0 - 1e-9))
                    && self.tau_max.is_none_or(|t| p.tau <= t * (1.0 + 1e-9))
            })
            .collect()
    }

    /// Identify `pts` (after the window) with these options; with the record's `samples`
    /// (and `dt`), the χ² uses the correlation between the points that `prior` (or a first
    /// selection) implies.
    pub fn identify(
        &self,
        pts: Vec<FitPoint>,
        kind: Kind,
        dt: Option<f64>,
        samples: Option<usize>,
    ) -> Result<NoiseFit, analysis::AnalysisError> {
        self.identify_after(pts, kind, dt, samples, None)
    }

    /// The two identification rounds on the deviations `raw` of `theta` (octave τ): round 1
    /// with EDFs from lag-1 noise identification and independent points, round 2 with EDFs from
    /// round 1's noise types and the points' correlation that model implies
    /// (docs/identification.md §2). `finish` gives the points their EDFs (the caller's
    /// interval level, stride …); `err` maps the analysis' errors.
    pub fn two_rounds<E>(
        &self,
        theta: &Theta,
        raw: &[RawPoint],
        kind: Kind,
        finish: impl Fn(&[RawPoint], &[Alpha]) -> Result<Vec<AllanPoint>, E>,
        err: impl Fn(analysis::AnalysisError) -> E,
    ) -> Result<NoiseFit, E> {
        let n = theta.len_rate();
        let dt = Some(theta.dt());
        let auto = analysis::noise_alphas(theta, raw, &NoiseSpec::Auto);
        let pts = finish(raw, &auto)?;
        let first = self
            .identify(analysis::fit_points(&pts, n), kind, dt, None)
            .map_err(&err)?;
        let model = NoiseSpec::Model(Box::new(first.clone()));
        let pts = finish(raw, &analysis::noise_alphas(theta, raw, &model))?;
        self.identify_after(
            analysis::fit_points(&pts, n),
            kind,
            dt,
            Some(n),
            Some(&first),
        )
        .map_err(err)
    }

    /// [`FitWindow::identify`] with the correlation of a previous fit's model.
    pub fn identify_after(
        &self,
        pts: Vec<FitPoint>,
        kind: Kind,
        dt: Option<f64>,
        samples: Option<usize>,
        prior: Option<&NoiseFit>,
    ) -> Result<NoiseFit, analysis::AnalysisError> {
        let opts = IdentifyOptions {
            kind,
            dt,
            forced: self.forced.clone(),
            samples,
            prior: prior.map(NoiseFit::components),
        };
        analysis::identify_with(&self.keep(pts), &opts)
    }
}

/// The two-round identification: a first fit with EDFs from lag-1 noise identification,
/// then EDF weights from that fit's noise types (OADEV, octave τ, m ≤ N/4).
pub fn identify_theta(theta: &Theta, threads: usize) -> Result<NoiseFit, String> {
    identify_theta_in(theta, threads, &FitWindow::default())
}

/// [`identify_theta`] within a τ window / with a forced structure.
pub fn identify_theta_in(theta: &Theta, threads: usize, w: &FitWindow) -> Result<NoiseFit, String> {
    identify_with_points(theta, threads, w, ONE_SIGMA).map(|r| r.0)
}

/// [`identify_theta_in`], and the octave points with their intervals at level `ci` (EDFs
/// from the fitted model's noise types), from the same deviations: the record is read once.
pub fn identify_with_points(
    theta: &Theta,
    threads: usize,
    w: &FitWindow,
    ci: f64,
) -> Result<(NoiseFit, Vec<AllanPoint>), String> {
    // On a power-of-two normalised copy when the record's squares would leave f64 (exact).
    if let Some((scaled, e)) = analysis::normalized(theta).map_err(|e| e.to_string())? {
        let (mut fit, mut pts) = identify_with_points(&scaled, threads, w, ci)?;
        analysis::unscale_fit(&mut fit, e);
        analysis::unscale_points(&mut pts, e);
        return Ok((fit, pts));
    }
    let kind = Kind::Oadev;
    let err = |e: analysis::AnalysisError| e.to_string();
    let ms = analysis::resolve_taus_for(&TauSet::Octave, theta, kind).map_err(err)?;
    let raw = analysis::deviations(theta, kind, &ms, threads).map_err(err)?;
    let finish = |raw: &[RawPoint], alphas: &[Alpha]| {
        analysis::finish_points(raw, alphas, kind, theta, ONE_SIGMA, false).map_err(err)
    };
    let fit = w.two_rounds(theta, &raw, kind, finish, err)?;
    let alphas = analysis::noise_alphas(theta, &raw, &NoiseSpec::Model(Box::new(fit.clone())));
    let shown = analysis::finish_points(&raw, &alphas, kind, theta, ci, false).map_err(err)?;
    Ok((fit, shown))
}

fn status_text(t: &Term) -> &'static str {
    match t.status {
        Status::Identified => "identified",
        Status::UpperBound => "upper bound",
        Status::NotIdentified => "not identified",
    }
}

/// Largest share of the model variance a component has over the fitted τ, and where.
fn share(f: &NoiseFit, label: &str) -> Option<(f64, f64)> {
    let (lo, hi) = f.tau_range;
    let n = 64;
    (0..=n)
        .map(|i| lo * (hi / lo).powf(i as f64 / n as f64))
        .filter_map(|t| {
            let total = f.avar(t);
            let c = f.contributions(t).into_iter().find(|c| c.0 == label)?.1;
            (total > 0.0).then_some((c / total, t))
        })
        .max_by(|a, b| a.0.total_cmp(&b.0))
}

/// The goodness-of-fit lines shared by both tables.
fn gof_lines(s: &mut String, f: &NoiseFit) {
    let _ = writeln!(
        s,
        "# goodness of fit: chi2 {:.2} on {:.1} dof, reduced {:.2}, p = {:.3}; model chosen by BIC {:.1}",
        f.chi2, f.dof, f.chi2_red, f.p_value, f.bic
    );
    if let Some((a, b)) = f.poor_fit {
        let _ = writeln!(
            s,
            "# poor fit: residuals largest at tau {} .. {} s; standard errors inflated by sqrt(chi2_red) = {:.2}",
            fmt4(a),
            fmt4(b),
            f.se_inflation
        );
    }
}

/// One row of a rate-σ term with shape parameters (GM, NB), in deg/h.
fn rate_line(s: &mut String, f: &NoiseFit, label: &str, t: &Term, tail: &str) {
    let sh = share(f, label).map_or_else(
        || "-".to_string(),
        |(p, tau)| format!("{:.0} % at {} s", 100.0 * p, fmt4(tau)),
    );
    let _ = writeln!(
        s,
        "{label:<4} {:>11} {:>11} {:>11} {:>11}  {:<14} {:<15} {sh}; {tail}",
        fmt4(t.value * 3600.0),
        t.std_err
            .map_or_else(|| "-".to_string(), |v| fmt4(v * 3600.0)),
        fmt4(t.ci95.0 * 3600.0),
        fmt4(t.ci95.1 * 3600.0),
        "deg/h",
        status_text(t),
    );
}

/// `sagnac identify`'s fixed-precision table (stable for snapshots).
pub fn report(header: &str, f: &NoiseFit) -> String {
    let mut s = format!(
        "# {header}\n# noise fit: {} points, tau {} .. {} s, log-domain fit, reduced chi2 {:.2}\n",
        f.points,
        fmt4(f.tau_range.0),
        fmt4(f.tau_range.1),
        f.chi2_red
    );
    gof_lines(&mut s, f);
    let _ = writeln!(
        s,
        "{:<4} {:>11} {:>11} {:>11} {:>11}  {:<14} {:<15} share",
        "term", "value", "std_err", "ci95_lo", "ci95_hi", "unit", "status"
    );
    for (name, k, unit, t) in rows(f, &UNITS_ASCII) {
        let se = t.std_err.map_or_else(|| "-".to_string(), |v| fmt4(v * k));
        let sh = share(f, name).map_or_else(
            || "-".to_string(),
            |(p, tau)| format!("{:.0} % at {} s", 100.0 * p, fmt4(tau)),
        );
        let _ = writeln!(
            s,
            "{name:<4} {:>11} {:>11} {:>11} {:>11}  {unit:<14} {:<15} {sh}",
            fmt4(t.value * k),
            se,
            fmt4(t.ci95.0 * k),
            fmt4(t.ci95.1 * k),
            status_text(&t),
        );
    }
    for (i, g) in f.gm.iter().enumerate() {
        let tail = format!(
            "Tc {} s [{}, {}]",
            fmt4(g.tc),
            fmt4(g.tc_ci95.0),
            fmt4(g.tc_ci95.1)
        );
        rate_line(&mut s, f, &format!("GM{}", i + 1), &g.sigma, &tail);
    }
    if let Some(b) = &f.nb {
        let tail = format!(
            "f0 {} Hz [{}, {}], Tc {} s [{}, {}]",
            fmt4(b.f0),
            fmt4(b.f0_ci95.0),
            fmt4(b.f0_ci95.1),
            fmt4(b.tc),
            fmt4(b.tc_ci95.0),
            fmt4(b.tc_ci95.1)
        );
        rate_line(&mut s, f, "NB", &b.sigma, &tail);
        let _ = writeln!(
            s,
            "NB is a narrow-band rate component: autocovariance sigma^2 exp(-|h|/Tc) cos(2 pi f0 h), a line {} Hz wide (as sampled; the spec language has no such term)",
            fmt4(1.0 / (std::f64::consts::PI * b.tc))
        );
    }
    for (i, g) in f.gm.iter().enumerate() {
        // White rate noise through a first-order low-pass of time constant Tc is exactly a
        // GM term with σ² = N²/(2 Tc): below the first fitted τ that is what the term is.
        if g.tc < f.tau_range.0 {
            let n = g.sigma.value * (2.0 * g.tc).sqrt();
            let _ = writeln!(
                s,
                "GM{} is white rate noise through the output filter: N = sigma*sqrt(2 Tc) = {} deg/sqrt(h), first-order low-pass at {} Hz",
                i + 1,
                fmt4(n * 60.0),
                fmt4(1.0 / (2.0 * std::f64::consts::PI * g.tc))
            );
        }
    }
    if let Some((a, b)) = f.b_window {
        let _ = writeln!(s, "B floor window: {} .. {} s", fmt4(a), fmt4(b));
    }
    if let Some(tc) = f.q_filter {
        let _ = writeln!(
            s,
            "Q fitted as low-passed angle noise (output filter), Tc {} s",
            fmt4(tc)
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
        "# noise fit ({} points, τ {} … {} s, log-domain fit, reduced χ² {:.2}); input taken as deg/s\n",
        f.points, f.tau_range.0, f.tau_range.1, f.chi2_red
    );
    gof_lines(&mut s, f);
    let _ = writeln!(
        s,
        "{:<5} {:>13} {:>13} {:>13} {:>13}  {:<10} status",
        "term", "value", "std_err", "ci95_lo", "ci95_hi", "unit"
    );
    let mut line = |name: &str, k: f64, unit: &str, t: &Term, extra: String| {
        let se = t
            .std_err
            .map_or_else(|| "-".to_string(), |v| format!("{:.6e}", v * k));
        let _ = writeln!(
            s,
            "{:<5} {:>13.6e} {:>13} {:>13.6e} {:>13.6e}  {:<10} {}{extra}",
            name,
            t.value * k,
            se,
            t.ci95.0 * k,
            t.ci95.1 * k,
            unit,
            status_text(t),
        );
    };
    for (name, k, unit, t) in rows(f, &UNITS) {
        line(name, k, unit, &t, String::new());
    }
    for (i, g) in f.gm.iter().enumerate() {
        line(
            &format!("GM{}", i + 1),
            3600.0,
            "deg/h",
            &g.sigma,
            format!(" (Tc {} s)", fmt4(g.tc)),
        );
    }
    if let Some(b) = &f.nb {
        let extra = format!(" (narrow band f0 {} Hz, Tc {} s)", fmt4(b.f0), fmt4(b.tc));
        line("NB", 3600.0, "deg/h", &b.sigma, extra);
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

    /// A fit of white noise N = 1e-3 deg/√s on a 12-point curve.
    pub(crate) fn fit() -> NoiseFit {
        let pts: Vec<FitPoint> = (0..12)
            .map(|j| {
                let tau = 0.01 * 2f64.powi(j);
                FitPoint {
                    tau,
                    var: 1e-6 / tau,
                    edf: 1e4 / 2f64.powi(j),
                }
            })
            .collect();
        analysis::identify(&pts, Kind::Oadev).unwrap()
    }

    #[test]
    fn identify_table_in_engineering_units() {
        let r = report("h", &fit());
        assert!(
            r.starts_with("# h\n# noise fit: 12 points, tau 0.01000 .. 20.48 s"),
            "{r}"
        );
        let line = |name: &str| -> Vec<String> {
            let l = r.lines().find(|l| l.starts_with(name)).unwrap();
            l.split_whitespace().map(String::from).collect()
        };
        // N = 1e-3 deg/√s = 0.06 deg/√h, up to the solver tolerance.
        assert!((line("N ")[1].parse::<f64>().unwrap() / 0.06 - 1.0).abs() < 1e-3);
        assert_eq!(line("N ")[6], "identified");
        assert_eq!(line("Q ")[1..3], ["0", "-"]);
        assert!(r.contains("(B read as sigma_min/0.664:"), "{r}");
    }

    #[test]
    fn allan_fit_table_statuses() {
        let t = fit_table(&fit());
        assert!(t.contains("τ 0.01 … 20.48 s"), "{t}");
        assert!(t.contains("upper bound"), "{t}");
        assert!(t.contains("deg/√h"));
    }

    #[test]
    fn identifies_white_noise() {
        let y = crate::testing::white(20_000, 7);
        let theta = Theta::from_rate(&y, 0.01).unwrap();
        let f = identify_theta(&theta, 1).unwrap();
        assert!(f.n.identified(), "{f:?}");
    }
}
