//! `sagnac check SPEC`: the diagnostics, or a summary of the checked model in engineering
//! units with the SI value beside each.

use std::fmt::Write as _;
use std::io::IsTerminal as _;
use std::path::PathBuf;

use sagnac_compiler::expr::parse_unit;
use sagnac_compiler::ir::{AmbientProfile, Interval, Ir, Poly, Quantity, RateProfile, Scene};

#[derive(Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Color {
    /// Colour when stderr is a terminal and NO_COLOR is unset.
    Auto,
    Always,
    Never,
}

const AFTER_HELP: &str = "\
What is checked: YAML structure and key names (with suggestions), units and dimensions,
signs, ranges, polynomial degrees (b_T, ΔS_T cubic in dT; b_Ṫ, ΔS_Ṫ linear in Tdot), the
scale-factor envelope (S > 0 and within ±10 % over the operating range and |Tdot| ≤ 10 K/min),
datasheet against model (warnings beyond 10 %), and every scene, CSV files included.

All problems are reported at once as file:line:col with the source line and a caret.

Exit status: 0 the spec is valid (warnings, if any, go to stderr); 1 it has errors;
3 it cannot be read.

On success the checked model is summarised on stdout in engineering units, each value
followed by its SI value: `ARW N  0.04 deg/√h (1.1636e-5 rad/√s)`.

Examples:
  sagnac check spec/vg910q.yaml
  sagnac check --ir spec/full.yaml     # the IR as the compiler sees it (all SI)
  sagnac check -q spec/minimal.yaml    # diagnostics only";

#[derive(clap::Args)]
#[command(after_help = AFTER_HELP)]
pub struct Args {
    /// The spec file (YAML), e.g. spec/vg910q.yaml. CSV paths inside it are relative to it.
    pub spec: PathBuf,
    /// Print the checked IR (every value in SI with its source text) instead of the summary.
    #[arg(long)]
    pub ir: bool,
    /// Print only the diagnostics, no summary.
    #[arg(long, short)]
    pub quiet: bool,
    /// Colour the diagnostics.
    #[arg(long, value_enum, default_value_t = Color::Auto)]
    pub color: Color,
}

pub fn run(args: Args) -> u8 {
    let color = match args.color {
        Color::Always => true,
        Color::Never => false,
        Color::Auto => std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none(),
    };
    match sagnac_compiler::compile_file(&args.spec) {
        Ok(checked) => {
            if !checked.warnings.is_empty() {
                eprint!("{}", checked.warnings.render(color));
            }
            if args.ir {
                print!("{}", checked.ir);
            } else if !args.quiet {
                print!("{}", summary(&checked.ir));
            }
            0
        }
        Err(diags) => {
            eprint!("{}", diags.render(color));
            // A spec that cannot even be read is an I/O failure, not a spec error.
            let unreadable = diags.len() == 1
                && diags
                    .iter()
                    .all(|d| d.message.starts_with("cannot read the spec file"));
            if unreadable { 3 } else { 1 }
        }
    }
}

/// `x` rounded to 6 significant digits, printed in its shortest form.
fn sig(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    let rounded: f64 = format!("{x:.5e}").parse().unwrap_or(x);
    let a = rounded.abs();
    if (1e-4..1e7).contains(&a) {
        format!("{rounded}")
    } else {
        format!("{rounded:e}")
    }
}

/// SI value with 5 significant digits: `1.1636e-5`.
fn si(x: f64) -> String {
    if x == 0.0 {
        "0".into()
    } else {
        let s = format!("{x:.4e}");
        // 1.0000e0 → 1e0: drop trailing zeros of the mantissa.
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

/// `value unit (si si_unit)`; `unit` is parseable, `shown` is how it is printed.
fn eng(x: f64, unit: &str, shown: &str, si_unit: &str) -> String {
    let v = parse_unit(unit).map_or(x, |u| u.from_si(x));
    let si_part = if si_unit.is_empty() {
        si(x)
    } else {
        format!("{} {si_unit}", si(x))
    };
    format!("{} {shown} ({si_part})", sig(v))
}

fn opt(q: &Option<Quantity>, f: impl Fn(f64) -> String) -> String {
    q.as_ref().map_or_else(|| "—".to_owned(), |q| f(q.si))
}

fn rate(x: f64) -> String {
    eng(x, "deg/h", "deg/h", "rad/s")
}
fn rel(x: f64) -> String {
    eng(x, "ppm", "ppm", "")
}
fn temp(x: f64) -> String {
    eng(x, "degC", "degC", "K")
}
fn interval_temp(r: &Interval) -> String {
    let c = |k: f64| sig(parse_unit("degC").map_or(k, |u| u.from_si(k)));
    format!(
        "{} .. {} degC ({} .. {} K)",
        c(r.lo),
        c(r.hi),
        sig(r.lo),
        sig(r.hi)
    )
}

/// A time in the largest unit that gives a value ≥ 1 (h, min, s, ms).
fn time(x: f64) -> String {
    // Prefer the largest unit that gives a whole number; fall back to s (or ms below 1 s).
    let whole = |f: f64| x >= f && (x / f).fract() == 0.0;
    let (u, f) = if whole(3600.0) {
        ("h", 3600.0)
    } else if whole(60.0) {
        ("min", 60.0)
    } else if x >= 1.0 || x == 0.0 {
        ("s", 1.0)
    } else {
        ("ms", 1e-3)
    };
    format!("{} {u}", sig(x / f))
}

fn row(out: &mut String, indent: usize, label: &str, value: &str) {
    // Values line up in one column whatever the label's indent.
    let width = 28usize.saturating_sub(indent);
    let _ = writeln!(out, "{:indent$}{label:<width$} {value}", "");
}

fn poly_rows(out: &mut String, label: &str, var: &str, p: &Poly, units: &[(&str, &str, &str)]) {
    row(
        out,
        4,
        label,
        if p.text.is_empty() {
            "0 (absent)"
        } else {
            &p.text
        },
    );
    for (i, (c, (u, shown, si_u))) in p.coeffs.iter().zip(units).enumerate() {
        let power = match i {
            0 => String::new(),
            1 => format!("·{var}"),
            _ => format!("·{var}^{i}"),
        };
        row(out, 6, &format!("c{i}{power}"), &eng(*c, u, shown, si_u));
    }
}

/// The human summary printed by `sagnac check`.
pub fn summary(ir: &Ir) -> String {
    let mut o = String::new();
    let _ = writeln!(
        o,
        "{}: gyro {} (spec format {}) is valid",
        ir.file, ir.gyro, ir.format_version
    );
    if let Some(d) = &ir.description {
        let _ = writeln!(o, "  {d}");
    }
    let d = &ir.datasheet;
    let _ = writeln!(o, "datasheet");
    row(
        &mut o,
        2,
        "range",
        &format!("±{}", eng(d.range.si, "deg/s", "deg/s", "rad/s")),
    );
    row(
        &mut o,
        2,
        "scale factor S0",
        &eng(d.scale_factor.si, "mV/(deg/s)", "mV/(deg/s)", "V/(rad/s)"),
    );
    row(
        &mut o,
        2,
        "bandwidth",
        &opt(&d.bandwidth, |x| format!("{} Hz", sig(x))),
    );
    row(
        &mut o,
        2,
        "ARW",
        &opt(&d.arw, |x| eng(x, "deg/sqrt(h)", "deg/√h", "rad/√s")),
    );
    row(&mut o, 2, "bias drift (1σ)", &opt(&d.bias_drift, rate));
    row(&mut o, 2, "SF stability (1σ)", &opt(&d.sf_stability, rel));
    row(
        &mut o,
        2,
        "operating temperature",
        &d.operating_temperature
            .as_ref()
            .map_or("—".into(), interval_temp),
    );

    let m = &ir.model;
    let n = &m.noise;
    let _ = writeln!(o, "model");
    let _ = writeln!(o, "  noise (IEEE 952)");
    row(
        &mut o,
        4,
        "quantization Q",
        &opt(&n.quantization, |x| eng(x, "arcsec", "arcsec", "rad")),
    );
    row(
        &mut o,
        4,
        "ARW N",
        &opt(&n.arw, |x| eng(x, "deg/sqrt(h)", "deg/√h", "rad/√s")),
    );
    match &n.bias_instability {
        Some(b) => {
            row(&mut o, 4, "bias instability B", &rate(b.value.si));
            row(
                &mut o,
                6,
                "flat over τ",
                &format!(
                    "{} .. {} s, {} GM sections/decade",
                    sig(b.window.lo),
                    sig(b.window.hi),
                    sig(b.sections_per_decade.si)
                ),
            );
        }
        None => row(&mut o, 4, "bias instability B", "—"),
    }
    row(
        &mut o,
        4,
        "RRW K",
        &opt(&n.rrw, |x| eng(x, "deg/h/sqrt(h)", "deg/h/√h", "rad/s/√s")),
    );
    row(
        &mut o,
        4,
        "rate ramp R",
        &opt(&n.rate_ramp, |x| eng(x, "deg/h^2", "deg/h²", "rad/s²")),
    );
    for (i, g) in n.gauss_markov.iter().enumerate() {
        row(
            &mut o,
            4,
            &format!("Gauss-Markov [{i}]"),
            &format!(
                "σ {}, Tc {} ({} s)",
                rate(g.sigma.si),
                time(g.correlation_time.si),
                si(g.correlation_time.si)
            ),
        );
    }
    let _ = writeln!(o, "  turn-on (1σ per run)");
    row(&mut o, 4, "bias", &opt(&m.turn_on.bias, rate));
    row(
        &mut o,
        4,
        "scale factor",
        &opt(&m.turn_on.scale_factor, rel),
    );
    match &m.thermal {
        Some(t) => {
            let _ = writeln!(o, "  thermal (eq. 7-8; dT = T − T_ref in K, Tdot in K/s)");
            row(
                &mut o,
                4,
                "warm-up time constant",
                &format!(
                    "{} ({} s)",
                    time(t.warmup_time_constant.si),
                    si(t.warmup_time_constant.si)
                ),
            );
            row(&mut o, 4, "reference T_ref", &temp(t.reference.si));
            row(
                &mut o,
                4,
                "calibrated range",
                &interval_temp(&t.calibrated_range),
            );
            let b = [
                ("deg/h", "deg/h", "rad/s"),
                ("deg/h/K", "deg/h/K", "rad/s/K"),
                ("deg/h/K^2", "deg/h/K²", "rad/s/K²"),
                ("deg/h/K^3", "deg/h/K³", "rad/s/K³"),
            ];
            poly_rows(&mut o, "bias b_T(dT)", "dT", &t.bias_t, &b);
            let bd = [
                ("deg/h", "deg/h", "rad/s"),
                ("deg/h/(K/min)", "deg/h/(K/min)", "rad/s/(K/s)"),
            ];
            poly_rows(&mut o, "bias b_Ṫ(Tdot)", "Tdot", &t.bias_tdot, &bd);
            let s = [
                ("ppm", "ppm", ""),
                ("ppm/K", "ppm/K", "1/K"),
                ("ppm/K^2", "ppm/K²", "1/K²"),
                ("ppm/K^3", "ppm/K³", "1/K³"),
            ];
            poly_rows(&mut o, "SF ΔS_T(dT)", "dT", &t.sf_t, &s);
            let sd = [
                ("ppm", "ppm", ""),
                ("ppm/(K/min)", "ppm/(K/min)", "1/(K/s)"),
            ];
            poly_rows(&mut o, "SF ΔS_Ṫ(Tdot)", "Tdot", &t.sf_tdot, &sd);
        }
        None => {
            let _ = writeln!(
                o,
                "  thermal                  — (no temperature dependence)"
            );
        }
    }
    let out = &m.output;
    let _ = writeln!(o, "  output (u = S·ω + S0·(b + n), volts)");
    let clamp = d.range.si * d.scale_factor.si;
    row(
        &mut o,
        4,
        "saturation",
        &if out.saturation {
            format!("at ±{} V", sig(clamp))
        } else {
            "off".into()
        },
    );
    row(
        &mut o,
        4,
        "ADC resolution",
        &opt(&out.adc_resolution, |x| eng(x, "mV", "mV", "V")),
    );
    row(
        &mut o,
        4,
        "bandwidth filter",
        &opt(&out.filter, |x| format!("first order, {} Hz", sig(x))),
    );

    if ir.scenes.is_empty() {
        let _ = writeln!(o, "scenes                     — (none)");
    } else {
        let _ = writeln!(o, "scenes");
    }
    for s in &ir.scenes {
        scene(&mut o, s);
    }
    o
}

fn list(qs: &[Quantity], f: impl Fn(f64) -> f64, unit: &str) -> String {
    let v: Vec<String> = qs.iter().map(|q| sig(f(q.si))).collect();
    format!("{} {unit}", v.join(", "))
}

fn scene(o: &mut String, s: &Scene) {
    let _ = writeln!(o, "  {}", s.name);
    row(
        o,
        4,
        "sampling",
        &format!(
            "{} Hz for {} ({} s) = {} samples, seed {}",
            sig(s.sample_rate.si),
            time(s.duration.si),
            si(s.duration.si),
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
                        sig(dps(c.amplitude.si)),
                        sig(c.frequency.si),
                        sig(c.phase.si.to_degrees())
                    )
                })
                .collect();
            format!(
                "sinusoid, offset {} deg/s + {}",
                sig(dps(offset.si)),
                c.join(" + ")
            )
        }
        RateProfile::Table(t) => format!("CSV {} ({} points)", t.file, t.t_s.len()),
    };
    row(o, 4, "rate", &rate);
    let c = |k: f64| sig(parse_unit("degC").map_or(k, |u| u.from_si(k)));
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
}
