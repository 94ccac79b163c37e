//! `sagnac demo [--out DIR]`: the paper's whole loop on the bundled VG910Q spec, no other input.
//!
//! check → simulate the thermal-chamber run and a static day → identify the noise (static) and
//! calibrate the thermal model (chamber, standard errors from the identified noise) → write the
//! recovered spec → compensate the chamber run with it → compare the static day with a
//! simulation of the recovered spec. Prints true vs recovered coefficients and the error before
//! and after compensation; writes the specs, reports and plots into DIR (default
//! `sagnac-demo/`). Files are written atomically; the demo only writes its own file names.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use sagnac_compiler::emit;
use sagnac_compiler::writeback::from_analysis::{bi_is_map, spec_noise, thermal_fit};
use sagnac_runtime::analysis::compare::oadev_octaves;
use sagnac_runtime::analysis::{NoiseFit, Theta};
use sagnac_runtime::calibrate::{self, Calibration, Options, Recording};
use sagnac_runtime::model::{GyroModel, Noise, Scene, Thermal};
use sagnac_runtime::scene::{Sample, SceneSim};

use crate::args::{C0, DEG, DEG_H};
use crate::error::{Error, Result, writing};
use crate::io::atomic;
use crate::number::fmt4;
use crate::spec::same_file;
use crate::steps::comparison::{Plots, compare_rates, simulate_output};
use crate::steps::compensation::{compensate_all, compensator, error_vs_truth};
use crate::steps::noise::{self, identify_theta, terms};
use crate::steps::thermal::{self, coefficient_rows};

/// The bundled spec (the paper's gyro), so the demo runs from any directory.
const SPEC: &str = include_str!("../../../spec/vg910q.yaml");
const SPEC_NAME: &str = "vg910q.yaml";

/// `sagnac demo`'s arguments.
#[derive(clap::Args, Debug)]
#[command(after_help = "\
Output folder contents: vg910q.true.yaml (the bundled spec), vg910q.recovered.yaml (identified \
noise + calibrated thermal model, with standard errors), identify.txt, calibrate.txt, \
compare.txt, summary.txt, compare_allan.svg, compare_series.svg.

Exit codes: 0 ok, 1 a step failed (the message says which), 2 usage, 3 I/O failure.")]
pub struct Args {
    /// Output folder (created if missing).
    #[arg(long, default_value = "sagnac-demo")]
    out: PathBuf,
    /// Length of the static run in hours (the spec's static_day is 24 h).
    #[arg(long, default_value_t = 24.0)]
    static_hours: f64,
}

/// A simulated run kept whole (the chamber run).
struct Sim {
    samples: Vec<Sample>,
    dt: f64,
    turn_on: (f64, f64),
}

fn simulate(model: &GyroModel, ir: &sagnac_compiler::Ir, scene: &str) -> Result<Sim> {
    let sc = ir
        .scene(scene)
        .ok_or_else(|| Error::Input(format!("the spec has no scene `{scene}`")))?;
    let mut sim = SceneSim::new(model, &sc, None, None)
        .map_err(|e| Error::Input(format!("simulating {scene}: {e}")))?;
    let mut samples = vec![Sample::default(); sim.len() as usize];
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let n = sim.fill_parallel(&mut samples, threads);
    samples.truncate(n);
    Ok(Sim {
        samples,
        dt: sim.dt(),
        turn_on: sim.simulator().turn_on(),
    })
}

/// This run's true thermal model in the calibration's parameterisation (S0 nominal, the
/// turn-on draws folded into ΔS_T and b_T: that is what one run's calibration measures).
fn run_truth(th: &Thermal, turn_on: (f64, f64)) -> Thermal {
    let mut t = *th;
    let (b_on, s_on) = turn_on;
    t.bias_t[0] += b_on;
    t.sf_t[0] = (1.0 + s_on) * (1.0 + t.sf_t[0]) - 1.0;
    for c in &mut t.sf_t[1..] {
        *c *= 1.0 + s_on;
    }
    t
}

/// The chamber run's columns in SI (rad/s, V, K).
struct Chamber {
    t: Vec<f64>,
    w: Vec<f64>,
    u: Vec<f64>,
    temp: Vec<f64>,
    dt: f64,
    turn_on: (f64, f64),
}

impl Chamber {
    fn of(sim: Sim) -> Chamber {
        let col = |f: fn(&Sample) -> f64| sim.samples.iter().map(f).collect::<Vec<f64>>();
        Chamber {
            t: col(|s| s.t_s),
            w: col(|s| s.rate_true_rad_s),
            u: col(|s| s.u_v),
            temp: col(|s| s.temp_gyro_k),
            dt: sim.dt,
            turn_on: sim.turn_on,
        }
    }
}

/// The static day: only the output is kept (8.64e6 samples at 24 h: 69 MB instead of 415).
struct StaticDay {
    scene: Scene,
    u: Vec<f64>,
    dt: f64,
    duration_s: f64,
}

/// The demo's output folder and its running summary (printed and written as summary.txt).
struct Demo {
    dir: PathBuf,
    summary: String,
    start: Instant,
}

impl Demo {
    fn say(&mut self, line: String) {
        // The demo's product is its folder: a closed stdout only silences the log.
        let _ = crate::io::stdout::print(&format!("{line}\n"));
        self.summary.push_str(&line);
        self.summary.push('\n');
    }

    fn write(&self, name: &str, bytes: &[u8]) -> Result<PathBuf> {
        let p = self.dir.join(name);
        atomic::write(&p, bytes).map_err(|e| writing(&p, e))?;
        Ok(p)
    }

    fn elapsed_s(&self) -> f64 {
        self.start.elapsed().as_secs_f64()
    }
}

/// The output folder, checked and created.
fn prepare(args: &Args) -> Result<Demo> {
    if !(args.static_hours > 0.0 && args.static_hours <= 240.0) {
        return Err(Error::Usage("--static-hours must lie in (0, 240]".into()));
    }
    let start = Instant::now();
    let dir = &args.out;
    // The demo writes only its own names; never onto the repository's spec.
    for name in ["vg910q.true.yaml", "vg910q.recovered.yaml"] {
        let p = dir.join(name);
        if same_file(&p, Path::new("spec/vg910q.yaml")) {
            return Err(Error::Input(format!(
                "{} is the repository's spec; choose another --out",
                p.display()
            )));
        }
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| Error::Io(format!("creating {}: {e}", dir.display())))?;
    Ok(Demo {
        dir: dir.clone(),
        summary: String::new(),
        start,
    })
}

fn simulate_static(ir: &sagnac_compiler::Ir, model: &GyroModel, hours: f64) -> Result<StaticDay> {
    let duration_s = hours * 3600.0;
    let scene = ir
        .scene_with_duration("static_day", duration_s)
        .ok_or_else(|| Error::Input("the spec has no scene `static_day`".to_string()))?
        .map_err(Error::Input)?;
    let u = simulate_output(model, &scene, scene.seed, duration_s).map_err(Error::Input)?;
    let dt = 1.0 / scene.sample_rate_hz;
    Ok(StaticDay {
        scene,
        u,
        dt,
        duration_s,
    })
}

/// Identify the static day's noise (as rate in deg/s); the bundled spec with it, and the
/// noise model the calibration's standard errors take.
fn identify_static(demo: &Demo, day: &StaticDay, s0: f64) -> Result<(NoiseFit, String, Noise)> {
    let rate_dps: Vec<f64> = day.u.iter().map(|u| u / s0 * DEG).collect();
    let theta = Theta::from_rate(&rate_dps, day.dt)
        .map_err(|e| Error::Input(format!("static run: {e}")))?;
    drop(rate_dps);
    let fit = identify_theta(&theta, 0).map_err(|e| Error::Input(format!("identify: {e}")))?;
    let text = noise::report("static_day (simulated), u/S0 in deg/s", &fit);
    demo.write("identify.txt", text.as_bytes())?;
    let edits = emit::noise_edits(
        &spec_noise(&fit),
        bi_is_map(SPEC),
        "identified by sagnac demo from static_day",
    );
    let with_noise = emit::apply(SPEC_NAME, SPEC, Path::new("."), &edits).map_err(Error::Io)?;
    let noise_model = compile_bundled(&with_noise)?.noise;
    Ok((fit, with_noise, noise_model))
}

fn compile_bundled(src: &str) -> Result<GyroModel> {
    Ok(sagnac_compiler::compile_str(SPEC_NAME, src, Path::new("."))
        .map_err(|d| Error::Io(d.render_plain()))?
        .ir
        .model())
}

fn calibrate_chamber(
    demo: &Demo,
    c: &Chamber,
    truth: &GyroModel,
    t_ref_k: f64,
    noise: Noise,
) -> Result<Calibration> {
    let s0 = truth.scale_factor_v_per_rad_s;
    let cal = calibrate::calibrate(
        &Recording {
            t_s: &c.t,
            rate_rad_s: &c.w,
            u_v: &c.u,
            temp_k: &c.temp,
        },
        &Options {
            s0,
            u_max: Some(s0.abs() * truth.range_rad_s),
            t_ref_k,
            half_width: None,
            tdot_terms: true,
            noise: Some(noise),
            settle_s: 0.0,
        },
    )
    .map_err(|e| Error::Input(format!("calibrate: {e}")))?;
    let text = thermal::report("thermal_chamber (simulated)", &cal);
    demo.write("calibrate.txt", text.as_bytes())?;
    Ok(cal)
}

/// True (this run) vs recovered coefficients, and true vs identified noise.
fn truth_table(cal: &Calibration, truth: &Thermal, noise_true: &Noise, fit: &NoiseFit) -> String {
    let mut table = String::new();
    let _ = writeln!(
        table,
        "{:<11} {:>12} {:>12} {:>11} {:>7}  unit",
        "thermal", "true (run)", "recovered", "std_err", "z"
    );
    let true_vals = [
        truth.bias_t[0],
        truth.bias_t[1],
        truth.bias_t[2],
        truth.bias_t[3],
        truth.bias_tdot[1],
        truth.sf_t[0],
        truth.sf_t[1],
        truth.sf_t[2],
        truth.sf_t[3],
        truth.sf_tdot[1],
    ];
    for ((name, c, k, unit), tv) in coefficient_rows(cal).into_iter().zip(true_vals) {
        let _ = writeln!(
            table,
            "{name:<11} {:>12} {:>12} {:>11} {:>+7.2}  {unit}",
            fmt4(tv * k),
            fmt4(c.value * k),
            fmt4(c.std_err * k),
            (c.value - tv) / c.std_err
        );
    }
    let eng = [
        ("Q", noise_true.quantization_rad, 3600.0 * DEG, "arcsec"),
        (
            "N",
            noise_true.arw_rad_per_sqrt_s,
            60.0 * DEG,
            "deg/sqrt(h)",
        ),
        ("B", noise_true.bias_instability_rad_s, DEG_H, "deg/h"),
        (
            "K",
            noise_true.rrw_rad_per_s_sqrt_s,
            216_000.0 * DEG,
            "deg/h/sqrt(h)",
        ),
        (
            "R",
            noise_true.rate_ramp_rad_s2,
            12_960_000.0 * DEG,
            "deg/h^2",
        ),
    ];
    let _ = writeln!(
        table,
        "{:<11} {:>12} {:>12} {:>11} {:>7}  unit",
        "noise", "true", "identified", "std_err", ""
    );
    for ((name, tv, k, unit), term) in eng.iter().zip(terms(fit)) {
        // The fit ran on deg/s: its values × (k/DEG) are in the unit.
        let kk = k / DEG;
        let _ = writeln!(
            table,
            "{name:<11} {:>12} {:>12} {:>11} {:>7}  {unit}{}",
            fmt4(tv * k),
            fmt4(term.value * kk),
            term.std_err.map_or("-".into(), |e| fmt4(e * kk)),
            "",
            if term.identified {
                ""
            } else {
                " (not identified)"
            }
        );
    }
    table.trim_end().to_string()
}

/// Compensate the chamber run with the recovered model: the error before and after.
fn compensate_chamber(
    c: &Chamber,
    rec_model: &GyroModel,
    s0: f64,
    static_rate: &[f64],
    static_dt: f64,
) -> Result<String> {
    let mut comp = compensator(rec_model, c.dt, 120).map_err(Error::Input)?;
    let (rate, flags) = compensate_all(&mut comp, &c.u, &c.temp);
    let (raw, comped) = error_vs_truth(&c.u, &rate, &flags, &c.w, s0, c.dt);
    let floor = oadev_octaves(static_rate, static_dt, 0.95)
        .ok()
        .and_then(|p| {
            p.into_iter()
                .min_by(|a, b| (a.tau - 102.4).abs().total_cmp(&(b.tau - 102.4).abs()))
        })
        .map(|p| (p.tau, p.dev));
    Ok(format!(
        "chamber error vs the table rate ({} unflagged 100 s means): uncompensated u/S0 mean {} rms {} deg/h → compensated mean {} rms {} deg/h{}",
        raw.blocks,
        fmt4(raw.mean * DEG_H),
        fmt4(raw.rms * DEG_H),
        fmt4(comped.mean * DEG_H),
        fmt4(comped.rms * DEG_H),
        floor.map_or(String::new(), |(tau, d)| format!(
            " (static OADEV at {} s: {} deg/h)",
            fmt4(tau),
            fmt4(d)
        ))
    ))
}

/// Compare the static day with a simulation of the recovered spec (same scene, another
/// seed: the recovered model's own noise).
fn compare_static(
    demo: &mut Demo,
    day: &StaticDay,
    rec_rate: &[f64],
    rec_model: &GyroModel,
    s0: f64,
) -> Result<()> {
    let rec_static = simulate_output(
        rec_model,
        &day.scene,
        day.scene.seed.wrapping_add(1),
        day.duration_s,
    )
    .map_err(Error::Input)?;
    let sim_rate: Vec<f64> = rec_static
        .iter()
        .take(rec_rate.len())
        .map(|u| u / s0 * DEG_H)
        .collect();
    drop(rec_static);
    let c = compare_rates(
        rec_rate,
        &[],
        &sim_rate,
        day.dt,
        0.95,
        ("true spec", "recovered"),
        Plots {
            allan: Some(&demo.dir.join("compare_allan.svg")),
            series: Some(&demo.dir.join("compare_series.svg")),
            remove_mean: false,
        },
    )?;
    demo.write("compare.txt", c.text.as_bytes())?;
    demo.say(format!(
        "compare (static day, true-spec run vs recovered-spec simulation): {} of {} octaves inside the 95 % interval",
        c.inside, c.octaves
    ));
    Ok(())
}

/// Run the whole loop.
pub fn run(args: Args) -> Result<()> {
    let mut demo = prepare(&args)?;

    // 1. check
    let checked = sagnac_compiler::compile_str(SPEC_NAME, SPEC, Path::new(".")).map_err(|d| {
        Error::Input(format!(
            "the bundled spec does not check:\n{}",
            d.render_plain()
        ))
    })?;
    let ir = &checked.ir;
    let truth_model = ir.model();
    let Some(true_thermal) = truth_model.thermal else {
        return Err(Error::Input("the bundled spec has no thermal model".into()));
    };
    demo.write("vg910q.true.yaml", SPEC.as_bytes())?;
    demo.say(format!(
        "sagnac demo: {} ({} warnings) → {}",
        ir.gyro,
        checked.warnings.warning_count(),
        demo.dir.display()
    ));

    // 2. simulate
    let chamber = Chamber::of(simulate(&truth_model, ir, "thermal_chamber")?);
    let mut day = simulate_static(ir, &truth_model, args.static_hours)?;
    demo.say(format!(
        "simulated thermal_chamber ({} samples) and static_day ({} samples, {} h) in {:.1} s",
        chamber.t.len(),
        day.u.len(),
        fmt4(day.u.len() as f64 * day.dt / 3600.0),
        demo.elapsed_s()
    ));

    // 3. identify (static) and calibrate (chamber, standard errors from the identified noise)
    let s0 = truth_model.scale_factor_v_per_rad_s;
    let (noise_fit, with_noise, noise_model) = identify_static(&demo, &day, s0)?;
    let cal = calibrate_chamber(
        &demo,
        &chamber,
        &truth_model,
        true_thermal.t_ref_k,
        noise_model,
    )?;

    // 4. the recovered spec
    let note = "fitted by sagnac demo from thermal_chamber";
    let edits = emit::thermal_edits(&thermal_fit(&cal, true_thermal.tau_warmup_s), true, note);
    let recovered =
        emit::apply(SPEC_NAME, &with_noise, Path::new("."), &edits).map_err(Error::Io)?;
    let rec_path = demo.write("vg910q.recovered.yaml", recovered.as_bytes())?;
    let rec_model = compile_bundled(&recovered)?;
    let truth = run_truth(&true_thermal, chamber.turn_on);
    demo.say(truth_table(&cal, &truth, &truth_model.noise, &noise_fit));

    // 5. compensate the chamber run with the recovered spec
    let rec_rate: Vec<f64> = day.u.iter().map(|u| u / s0 * DEG_H).collect();
    drop(std::mem::take(&mut day.u));
    let line = compensate_chamber(&chamber, &rec_model, s0, &rec_rate, day.dt)?;
    demo.say(line);
    demo.say(format!(
        "calibrated range {:.2} .. {:.2} degC; fit residual rms {} deg/h; Tdot window {} samples",
        cal.calibrated_k.0 - C0,
        cal.calibrated_k.1 - C0,
        fmt4(cal.residual_rms_rad_s * DEG_H),
        2 * cal.window.half_width + 1
    ));

    // 6. compare the static day with a simulation of the recovered spec
    compare_static(&mut demo, &day, &rec_rate, &rec_model, s0)?;
    demo.say(format!(
        "wrote {} and reports/plots in {} ({:.1} s)",
        rec_path.display(),
        demo.dir.display(),
        demo.elapsed_s()
    ));
    demo.write("summary.txt", demo.summary.as_bytes())?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn run_truth_folds_the_turn_on_draws() {
        let model = compile_bundled(SPEC).unwrap();
        let th = model.thermal.unwrap();
        let t = run_truth(&th, (1e-6, 1e-3));
        assert_eq!(t.bias_t[0], th.bias_t[0] + 1e-6);
        assert_eq!(t.sf_t[1], th.sf_t[1] * (1.0 + 1e-3));
        assert_eq!(t.bias_t[1..], th.bias_t[1..]);
    }

    #[test]
    fn static_hours_are_checked() {
        let args = Args {
            out: PathBuf::from("unused"),
            static_hours: 0.0,
        };
        assert_eq!(prepare(&args).err().unwrap().exit_code(), 2);
    }
}
