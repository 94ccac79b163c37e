//! The scenes part of the summary.

use std::fmt::Write as _;

use sagnac_compiler::expr::parse_unit;
use sagnac_compiler::ir::{AmbientProfile, Quantity, RateProfile, Scene};

use super::format::{eng, row, temp, time};
use crate::number::{si5, sig6};

fn list(qs: &[Quantity], f: impl Fn(f64) -> f64, unit: &str) -> String {
    let v: Vec<String> = qs.iter().map(|q| sig6(f(q.si))).collect();
    format!("{} {unit}", v.join(", "))
}

pub(super) fn scene(o: &mut String, s: &Scene) {
    let _ = writeln!(o, "  {}", s.name);
    row(
        o,
        4,
        "sampling",
        &format!(
            "{} Hz for {} ({} s) = {} samples, seed {}",
            sig6(s.sample_rate.si),
            time(s.duration.si),
            si5(s.duration.si),
            s.samples(),
            s.seed
        ),
    );
    let dps = |x: f64| x.to_degrees();
    let rate = match &s.rate {
        RateProfile::Static => "static (ω = 0)".to_owned(),
        RateProfile::Constant(q) => format!("constant {}", eng(q.si, "deg/s", "deg/s", "rad/s")),
        RateProfile::Steps { dwell, rates } => format!(
            "steps of {} through [{}], repeating",
            time(dwell.si),
            list(rates, dps, "deg/s")
        ),
        RateProfile::Sinusoid { offset, components } => {
            let c: Vec<String> = components
                .iter()
                .map(|c| {
                    format!(
                        "{} deg/s at {} Hz, phase {} deg",
                        sig6(dps(c.amplitude.si)),
                        sig6(c.frequency.si),
                        sig6(c.phase.si.to_degrees())
                    )
                })
                .collect();
            format!(
                "sinusoid, offset {} deg/s + {}",
                sig6(dps(offset.si)),
                c.join(" + ")
            )
        }
        RateProfile::Table(t) => format!("CSV {} ({} points)", t.file, t.t_s.len()),
    };
    row(o, 4, "rate", &rate);
    let c = |k: f64| sig6(parse_unit("degC").map_or(k, |u| u.from_si(k)));
    let amb = match &s.ambient {
        AmbientProfile::Constant(q) => format!("constant {}", temp(q.si)),
        AmbientProfile::Ramp {
            from,
            to,
            start,
            over,
        } => format!(
            "ramp {} → {} degC over {} starting at {}",
            c(from.si),
            c(to.si),
            time(over.si),
            time(start.si)
        ),
        AmbientProfile::SoakCycle {
            low,
            high,
            soak,
            ramps,
        } => format!(
            "soak cycle {} .. {} degC, soaks of {}, ramps [{}]",
            c(low.si),
            c(high.si),
            time(soak.si),
            list(ramps, |x| x * 60.0, "K/min")
        ),
        AmbientProfile::Table(t) => format!("CSV {} ({} points)", t.file, t.t_s.len()),
    };
    row(o, 4, "ambient", &amb);
    if let Some(m) = &s.motion {
        motion(o, m);
    }
}

/// An IMU scene's attitude, Earth rate, table axes and a flight's specific force.
fn motion(o: &mut String, m: &sagnac_compiler::ir::imu::Motion) {
    let earth = m
        .latitude
        .as_ref()
        .map_or(String::from("no Earth rate"), |q| {
            format!("Earth rate at latitude {}", q.text)
        });
    if let Some(p) = &m.profile {
        let n = m.step_poses.len();
        row(
            o,
            4,
            "profile",
            &format!("{p}: {n} dwells, each axis up and down; {earth}"),
        );
    } else if m.step_poses.is_empty() {
        row(o, 4, "attitude", &format!("{}; {earth}", m.attitude.text));
    } else {
        let poses: Vec<&str> = m.step_poses.iter().map(|p| p.text.as_str()).collect();
        row(
            o,
            4,
            "table axis up",
            &format!("per step [{}]; {earth}", poses.join(", ")),
        );
    }
    if let Some(f) = &m.specific_force {
        let axis = |a: &sagnac_compiler::ir::imu::ForceAxis| {
            if a.amplitude.si == 0.0 {
                return a.mean.text.clone();
            }
            let (m, amp, fr) = (&a.mean.text, &a.amplitude.text, &a.frequency.text);
            // An unwritten mean is 0 (its text is empty).
            let m = if m.is_empty() { "0" } else { m };
            format!("{m} + {amp} sin(2π·{fr}·t)")
        };
        let axes: Vec<String> = f.iter().map(axis).collect();
        row(
            o,
            4,
            "specific force",
            &format!("[{}] (body frame)", axes.join(", ")),
        );
    }
}
