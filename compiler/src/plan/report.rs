//! The plan as text (`sagnac plan`): engineering units, three significant digits.

use std::fmt::{self, Write as _};

use super::theory::Stat;
use super::types::{Fate, Plan, Slot, Term};

/// Three significant digits, fixed notation for ordinary magnitudes.
pub fn g3(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let e = x.abs().log10().floor() as i32;
    if (-3..5).contains(&e) {
        format!("{:.*}", (2 - e).max(0) as usize, x)
    } else {
        format!("{x:.2e}")
    }
}

/// A duration in the unit an engineer would write.
pub fn secs(t: f64) -> String {
    let units = [
        (86_400.0, "d"),
        (3_600.0, "h"),
        (60.0, "min"),
        (1.0, "s"),
        (1e-3, "ms"),
        (1e-6, "µs"),
    ];
    for (f, u) in units {
        if t >= f {
            return format!("{} {u}", g3(t / f));
        }
    }
    format!("{} s", g3(t))
}

fn deg_h(x: f64) -> String {
    g3(in_unit(x, "deg/h"))
}

fn pct(x: f64) -> String {
    format!("{} %", g3(100.0 * x))
}

/// Worst share of the full AVAR a noise term holds, and the τ (s) where.
fn share(t: &Term, dt: f64, taus_m: &[u64], full: &[f64]) -> (f64, f64) {
    let Some(s) = t.stat else {
        return (0.0, dt);
    };
    taus_m
        .iter()
        .zip(full)
        .map(|(&m, &a)| {
            let r = if a > 0.0 { s.avar(m, dt) / a } else { 0.0 };
            (r, m as f64 * dt)
        })
        .fold((0.0, dt), |acc, x| if x.0 > acc.0 { x } else { acc })
}

/// Why a term got its fate, in one line.
pub(super) fn why(
    t: &Term,
    dt: f64,
    duration: f64,
    taus_m: &[u64],
    full: &[f64],
    constant_k: Option<f64>,
) -> String {
    let (sh, at) = share(t, dt, taus_m, full);
    let tc = match t.stat {
        Some(Stat::Gm { tc, .. }) => tc,
        _ => 0.0,
    };
    match (t.fate, t.stat) {
        (Fate::Kept, Some(_)) if t.slot == Slot::Arw => {
            format!("white-noise term ({} of AVAR at τ = {})", pct(sh), secs(at))
        }
        (Fate::Kept, Some(_)) => format!(
            "up to {} of AVAR (τ = {}): pruning it exceeds the budget",
            pct(sh),
            secs(at)
        ),
        (Fate::Dropped, Some(_)) => format!("at most {} of AVAR (τ = {})", pct(sh), secs(at)),
        (Fate::FoldedWhite, _) => format!(
            "Tc {} vs dt {}: white at this rate, variance moved into N",
            secs(tc),
            secs(dt)
        ),
        (Fate::FoldedTurnOn, _) => format!(
            "Tc {} vs duration {}: near-constant, variance moved into the turn-on bias",
            secs(tc),
            secs(duration)
        ),
        (Fate::FoldedConstant, _) => format!(
            "constant ambient {} degC: evaluated once (exact)",
            g3(in_unit(constant_k.unwrap_or(0.0), "degC"))
        ),
        (Fate::Kept, None) => format!("up to {} deg/h over the scene", deg_h(t.bias)),
        (Fate::Dropped, None) if t.bias == 0.0 => "no effect in this scene".into(),
        (Fate::Dropped, None) => format!("at most {} deg/h over the scene", deg_h(t.bias)),
    }
}

impl fmt::Display for Plan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let mut o = String::new();
        self.header(&mut o);
        self.term_table(&mut o);
        self.predictions(&mut o);
        f.write_str(&o)
    }
}

// The report's three parts, in print order.
impl Plan {
    fn header(&self, o: &mut String) {
        let duration = self.samples as f64 * self.dt;
        let _ = writeln!(
            o,
            "plan for {}, scene `{}`: {} Hz for {} ({} samples)",
            self.gyro,
            self.scene,
            g3(1.0 / self.dt),
            secs(duration),
            self.samples
        );
        let b = &self.budget;
        let m_max = *self.taus_m.last().unwrap_or(&1);
        let _ = writeln!(
            o,
            "budget: ADEV within {} over τ = {} .. {}{}; bias over the scene {} deg/h at 3σ{}",
            pct(b.adev_rel),
            secs(self.dt),
            secs(m_max as f64 * self.dt),
            if b.default_adev { " (default)" } else { "" },
            deg_h(b.bias_rad_s),
            if b.default_bias {
                format!(
                    " (default: 1 % of the noise model's bias spread {} deg/h)",
                    deg_h(self.bias_spread)
                )
            } else {
                String::new()
            },
        );
        if let Some(p) = &self.bi {
            let _ = writeln!(
                o,
                "bias instability {} deg/h: spec window {} .. {}, scene window {} .. {} -> {} sections over {} .. {} ({} per decade)",
                deg_h(p.b_rad_s),
                secs(p.spec_window_s.0),
                secs(p.spec_window_s.1),
                secs(p.scene_window_s.0),
                secs(p.scene_window_s.1),
                p.slots.len(),
                secs(p.window_s.0),
                secs(p.window_s.1),
                g3(p.per_decade)
            );
        }
    }

    fn term_table(&self, o: &mut String) {
        let _ = writeln!(o);
        let mut head = format!("{:<34}", "term");
        for &m in &self.char_m {
            head.push_str(&format!(
                " {:>11}",
                format!("τ={}", secs(m as f64 * self.dt))
            ));
        }
        let _ = writeln!(o, "{head} {:>11}  {:<15} why", "bias", "fate");
        let mut unit = format!("{:<34}", "");
        for _ in &self.char_m {
            unit.push_str(&format!(" {:>11}", "ADEV deg/h"));
        }
        let _ = writeln!(o, "{unit} {:>11}", "1σ deg/h");
        for t in &self.terms {
            let mut line = format!("{:<34}", t.name);
            if t.adev.is_empty() {
                for _ in &self.char_m {
                    line.push_str(&format!(" {:>11}", "-"));
                }
            } else {
                for a in &t.adev {
                    line.push_str(&format!(" {:>11}", deg_h(*a)));
                }
            }
            let _ = writeln!(
                o,
                "{line} {:>11}  {:<15} {}",
                deg_h(t.bias),
                t.fate.label(),
                t.why
            );
        }
    }

    fn predictions(&self, o: &mut String) {
        let b = &self.budget;
        let _ = writeln!(o);
        let (ce, ce_at) = self.max_curve_err();
        let (dr, dr_at) = self.max_diff_ratio();
        let _ = writeln!(
            o,
            "predicted: ADEV error at most {} (τ = {}; budget {})",
            pct(ce),
            secs(ce_at),
            pct(b.adev_rel)
        );
        let _ = writeln!(
            o,
            "           bias error over the scene {} deg/h at 3σ (budget {} deg/h)",
            deg_h(self.bias_3sigma()),
            deg_h(b.bias_rad_s)
        );
        let _ = writeln!(
            o,
            "           same seed: ADEV(full − pruned) at most {} of ADEV(full) (τ = {}); scene-mean difference {} deg/h 1σ; rate difference {} deg/h rms",
            pct(dr),
            secs(dr_at),
            deg_h(self.seed_bias_rms),
            deg_h(self.rate_rms)
        );
        let count = |f: Fate| self.with_fate(f).count();
        let folded =
            count(Fate::FoldedWhite) + count(Fate::FoldedTurnOn) + count(Fate::FoldedConstant);
        let _ = writeln!(
            o,
            "cost: {} -> {} normal draws per sample; {} terms: {} kept ({} multi-rate), {} folded, {} dropped",
            g3(self.draws.0),
            g3(self.draws.1),
            self.terms.len(),
            count(Fate::Kept),
            self.terms.iter().filter(|t| t.every > 1).count(),
            folded,
            count(Fate::Dropped)
        );
        let (fa, pa) = (
            self.full.noise.arw_rad_per_sqrt_s,
            self.pruned.noise.arw_rad_per_sqrt_s,
        );
        if fa != pa {
            let _ = writeln!(
                o,
                "pruned model: ARW {} -> {} deg/√h",
                g3(fa.to_degrees() * 60.0),
                g3(pa.to_degrees() * 60.0)
            );
        }
        let (fb, pb) = (self.full.turn_on.bias_rad_s, self.pruned.turn_on.bias_rad_s);
        if fb != pb {
            let _ = writeln!(
                o,
                "pruned model: turn-on bias {} -> {} deg/h (1σ)",
                deg_h(fb),
                deg_h(pb)
            );
        }
    }
}

/// `si` expressed in `unit`, through the unit table.
fn in_unit(si: f64, unit: &str) -> f64 {
    crate::front::expr::parse_unit(unit)
        .expect("report units are in the unit table")
        .from_si(si)
}
