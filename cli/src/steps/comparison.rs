//! A recording against a simulation of its spec (`sagnac compare`, the demo): the
//! simulation, the runtime's comparison ([`compare::compare_rates`]) as a table, the plots.

use std::fmt::Write as _;
use std::path::Path;

use sagnac_runtime::analysis;
use sagnac_runtime::analysis::compare::{self, RateComparison};
use sagnac_runtime::model::{GyroModel, Scene};
use sagnac_runtime::scene::{Sample, SceneSim};

use crate::error::{Error, writing};
use crate::io::{atomic, plot};
use crate::number::fmt4;

/// Averaging windows of the paper's Fig. 3.
pub const WINDOWS: [(f64, &str); 3] = [(1.0, "1 s"), (100.0, "100 s"), (900.0, "15 min")];

/// The result of a comparison: its table and the count of octaves inside.
#[derive(Debug, Clone, PartialEq)]
pub struct Comparison {
    /// The printed table.
    pub text: String,
    /// Octaves inside their interval.
    pub inside: usize,
    /// Octaves compared.
    pub octaves: usize,
}

/// Simulate `model` over `scene` (seed given) for `duration_s`; outputs in V.
pub fn simulate_output(
    model: &GyroModel,
    scene: &Scene,
    seed: u64,
    duration_s: f64,
) -> Result<Vec<f64>, String> {
    let mut sim = SceneSim::new(model, scene, Some(seed), Some(duration_s))
        .map_err(|e| format!("cannot simulate: {e}"))?;
    // Chunks keep the 48-byte samples out of memory: only the outputs are kept.
    let mut buf = vec![Sample::default(); 1 << 18];
    let mut out = Vec::with_capacity(sim.len() as usize);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    loop {
        let n = sim.fill_parallel(&mut buf, threads);
        if n == 0 {
            break;
        }
        out.extend(buf[..n].iter().map(|s| s.u_v));
    }
    Ok(out)
}

/// The comparison as a table (rates in deg/h).
pub fn table(c: &RateComparison, level: f64, labels: (&str, &str)) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "averages of u/S0 [deg/h]   {:>26} | {:>26}",
        labels.0, labels.1
    );
    let _ = writeln!(
        s,
        "{:<8} {:>6} {:>12} {:>12} | {:>6} {:>12} {:>12}",
        "window", "count", "mean", "std", "count", "mean", "std"
    );
    for (w, (_, name)) in c.windows.iter().zip(WINDOWS) {
        let (ma, sa) = compare::mean_std(&w.a);
        let (mb, sb) = compare::mean_std(&w.b);
        let _ = writeln!(
            s,
            "{name:<8} {:>6} {:>12} {:>12} | {:>6} {:>12} {:>12}",
            w.a.len(),
            fmt4(ma),
            fmt4(sa),
            w.b.len(),
            fmt4(mb),
            fmt4(sb)
        );
    }
    s.push_str("(the means differ by the run's turn-on bias, a random constant per run)\n");
    let _ = writeln!(
        s,
        "OADEV [deg/h], {:.0} % intervals; verdict: ln(ratio of variances) within ±{:.2}·sqrt(2/nu1 + 2/nu2)",
        level * 100.0,
        c.z
    );
    let _ = writeln!(
        s,
        "{:>10} {:>11} {:>23} {:>11} {:>23}  verdict",
        "tau_s", labels.0, "interval", labels.1, "interval"
    );
    for v in &c.verdicts {
        let (a, b) = (&v.a, &v.b);
        let _ = writeln!(
            s,
            "{:>10} {:>11} {:>23} {:>11} {:>23}  {}",
            fmt4(a.tau),
            fmt4(a.dev),
            format!("[{}, {}]", fmt4(a.dev_lo), fmt4(a.dev_hi)),
            fmt4(b.dev),
            format!("[{}, {}]", fmt4(b.dev_lo), fmt4(b.dev_hi)),
            if v.inside { "inside" } else { "OUTSIDE" }
        );
    }
    let octaves = c.verdicts.len();
    let _ = writeln!(
        s,
        "{} of {octaves} octaves inside ({:.1} expected by chance at {:.0} %)",
        c.inside(),
        octaves as f64 * level,
        level * 100.0
    );
    s
}

/// The plots of a comparison and how to draw them.
#[derive(Debug, Clone, Copy, Default)]
pub struct Plots<'a> {
    /// Both OADEV curves (SVG), with the first record's noise fit term by term.
    pub allan: Option<&'a Path>,
    /// The averaged outputs (SVG), as the paper's Fig. 3.
    pub series: Option<&'a Path>,
    /// Subtract each record's mean in the series plot (a turn-on offset hides the shapes).
    pub remove_mean: bool,
}

/// A record's first non-finite sample, named by its label (so an overflowing simulation is
/// not reported as a bad recording).
fn finite(v: &[f64], dt: f64, label: &str) -> Result<(), Error> {
    match v.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(i) => Err(Error::Input(format!(
            "the {label} rate is {} at sample {i} (t = {} s); nothing to compare",
            v[i],
            fmt4(i as f64 * dt)
        ))),
    }
}

/// Compare two rate records (same dt; deg/h; the first with gaps before the samples
/// `rec_gaps`), write the plots, return the table.
pub fn compare_rates(
    rec: &[f64],
    rec_gaps: &[usize],
    sim: &[f64],
    dt: f64,
    level: f64,
    labels: (&str, &str),
    plots: Plots,
) -> Result<Comparison, Error> {
    finite(rec, dt, labels.0)?;
    finite(sim, dt, labels.1)?;
    let windows = WINDOWS.map(|(w, _)| w);
    let c = compare::compare_rates_gapped(rec, rec_gaps, sim, dt, level, &windows)
        .map_err(|e| Error::Input(e.to_string()))?;
    if let Some(p) = plots.allan {
        // The first record's noise terms, as `allan --fit` draws them (none if it cannot be fitted).
        let n = rec.len();
        let fit = analysis::identify(&analysis::fit_points(&c.a, n), analysis::Kind::Oadev).ok();
        let svg = plot::allan_pair_plot(&c.a, &c.b, labels, fit.as_ref(), Some(level))
            .map_err(Error::Io)?;
        atomic::write(p, svg.as_bytes()).map_err(|e| writing(p, e))?;
    }
    if let Some(p) = plots.series {
        let series: Vec<(&str, _)> = WINDOWS.iter().map(|w| w.1).zip(&c.windows).collect();
        let svg = plot::series_plot(&series, labels, plots.remove_mean).map_err(Error::Io)?;
        atomic::write(p, svg.as_bytes()).map_err(|e| writing(p, e))?;
    }
    Ok(Comparison {
        text: table(&c, level, labels),
        inside: c.inside(),
        octaves: c.verdicts.len(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_infinite_simulation_is_blamed_not_the_recording() {
        let y = crate::testing::white(2_000, 3);
        let mut sim = y.clone();
        sim[1234] = f64::INFINITY;
        let e = compare_rates(
            &y,
            &[],
            &sim,
            0.1,
            0.95,
            ("recorded", "simulated"),
            Plots::default(),
        )
        .unwrap_err();
        let m = e.to_string();
        assert!(
            m.contains("the simulated rate is inf at sample 1234"),
            "{m}"
        );
        assert!(!m.contains("recorded"), "{m}");
    }

    #[test]
    fn table_of_a_record_against_itself() {
        let y = crate::testing::white(20_000, 3);
        let c = compare_rates(&y, &[], &y, 0.1, 0.95, ("a", "b"), Plots::default()).unwrap();
        assert_eq!(c.inside, c.octaves);
        assert!(c.text.starts_with("averages of u/S0 [deg/h]"));
        assert!(c.text.contains("1 s        2000 "), "{}", c.text);
        assert!(
            c.text
                .contains(&format!("{0} of {0} octaves inside", c.octaves))
        );
    }
}
