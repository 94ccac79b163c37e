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
use sagnac_runtime::analysis::Theta;
use sagnac_runtime::calibrate::{self, Options, Recording};
use sagnac_runtime::model::{GyroModel, Thermal};
use sagnac_runtime::scene::{Sample, SceneSim};

use crate::calibrate::{C0, DEG, DEG_H, Failure, coefficient_rows, fmt4, same_file, thermal_fit};
use crate::compare::compare_rates;
use crate::compensate::{block_stats, compensate_all, compensator};
use crate::identify::{identify_theta, spec_noise, terms};

/// The bundled spec (the paper's gyro), so the demo runs from any directory.
const SPEC: &str = include_str!("../../spec/vg910q.yaml");
const SPEC_NAME: &str = "vg910q.yaml";

#[derive(clap::Args)]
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

pub fn run(args: Args) -> u8 {
    match run_inner(&args) {
        Ok(()) => 0,
        Err((code, msg)) => {
            if !msg.is_empty() {
                eprintln!("error: {msg}");
            }
            code
        }
    }
}

struct Sim {
    samples: Vec<Sample>,
    dt: f64,
    turn_on: (f64, f64),
}

fn simulate(model: &GyroModel, ir: &sagnac_compiler::Ir, scene: &str) -> Result<Sim, Failure> {
    let sc = ir
        .scene(scene)
        .ok_or_else(|| (1, format!("the spec has no scene `{scene}`")))?;
    let mut sim = SceneSim::new(model, &sc, None, None)
        .map_err(|e| (1, format!("simulating {scene}: {e}")))?;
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

fn write(dir: &Path, name: &str, bytes: &[u8]) -> Result<PathBuf, Failure> {
    let p = dir.join(name);
    crate::atomic::write(&p, bytes).map_err(|e| (3, format!("writing {}: {e}", p.display())))?;
    Ok(p)
}

fn run_inner(args: &Args) -> Result<(), Failure> {
    if !(args.static_hours > 0.0 && args.static_hours <= 240.0) {
        return Err((2, "--static-hours must lie in (0, 240]".into()));
    }
    let start = Instant::now();
    let dir = &args.out;
    // The demo writes only its own names; never onto the repository's spec.
    for name in ["vg910q.true.yaml", "vg910q.recovered.yaml"] {
        let p = dir.join(name);
        if same_file(&p, Path::new("spec/vg910q.yaml")) {
            return Err((
                1,
                format!(
                    "{} is the repository's spec; choose another --out",
                    p.display()
                ),
            ));
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| (3, format!("creating {}: {e}", dir.display())))?;
    let mut summary = String::new();
    let say = |s: &mut String, line: String| {
        println!("{line}");
        s.push_str(&line);
        s.push('\n');
    };

    // 1. check
    let checked = sagnac_compiler::compile_str(SPEC_NAME, SPEC, Path::new(".")).map_err(|d| {
        (
            1,
            format!("the bundled spec does not check:\n{}", d.render_plain()),
        )
    })?;
    let ir = &checked.ir;
    let truth_model = ir.model();
    let Some(true_thermal) = truth_model.thermal else {
        return Err((1, "the bundled spec has no thermal model".into()));
    };
    write(dir, "vg910q.true.yaml", SPEC.as_bytes())?;
    say(
        &mut summary,
        format!(
            "sagnac demo: {} ({} warnings) → {}",
            ir.gyro,
            checked.warnings.warning_count(),
            dir.display()
        ),
    );

    // 2. simulate
    let chamber = simulate(&truth_model, ir, "thermal_chamber")?;
    // The static day keeps only the output (8.64e6 samples at 24 h: 69 MB instead of 415).
    let static_s = args.static_hours * 3600.0;
    let static_scene = ir
        .scene_with_duration("static_day", static_s)
        .ok_or_else(|| (1, "the spec has no scene `static_day`".to_string()))?
        .map_err(|e| (1, e))?;
    let static_u =
        crate::compare::simulate_output(&truth_model, &static_scene, static_scene.seed, static_s)
            .map_err(|e| (1, e))?;
    let static_dt = 1.0 / static_scene.sample_rate_hz;
    say(
        &mut summary,
        format!(
            "simulated thermal_chamber ({} samples) and static_day ({} samples, {} h) in {:.1} s",
            chamber.samples.len(),
            static_u.len(),
            fmt4(static_u.len() as f64 * static_dt / 3600.0),
            start.elapsed().as_secs_f64()
        ),
    );

    // 3a. identify (static, as rate in deg/s)
    let s0 = truth_model.scale_factor_v_per_rad_s;
    let rate_dps: Vec<f64> = static_u.iter().map(|u| u / s0 * DEG).collect();
    let theta =
        Theta::from_rate(&rate_dps, static_dt).map_err(|e| (1, format!("static run: {e}")))?;
    let noise_fit = identify_theta(&theta, 0).map_err(|e| (1, format!("identify: {e}")))?;
    let id_text = crate::identify::report("static_day (simulated), u/S0 in deg/s", &noise_fit);
    write(dir, "identify.txt", id_text.as_bytes())?;

    // Recovered noise → model for the calibration's standard errors.
    let noise_edits = emit::noise_edits(
        &spec_noise(&noise_fit),
        crate::identify::bi_is_map(SPEC),
        "identified by sagnac demo from static_day",
    );
    let with_noise =
        emit::apply(SPEC_NAME, SPEC, Path::new("."), &noise_edits).map_err(|e| (3, e))?;
    let noise_model = sagnac_compiler::compile_str(SPEC_NAME, &with_noise, Path::new("."))
        .map_err(|d| (3, d.render_plain()))?
        .ir
        .model()
        .noise;

    // 3b. calibrate (chamber)
    let col = |f: fn(&Sample) -> f64| chamber.samples.iter().map(f).collect::<Vec<f64>>();
    let (t, w, u, temp) = (
        col(|s| s.t_s),
        col(|s| s.rate_true_rad_s),
        col(|s| s.u_v),
        col(|s| s.temp_gyro_k),
    );
    let cal = calibrate::calibrate(
        &Recording {
            t_s: &t,
            rate_rad_s: &w,
            u_v: &u,
            temp_k: &temp,
        },
        &Options {
            s0,
            u_max: Some(s0.abs() * truth_model.range_rad_s),
            t_ref_k: true_thermal.t_ref_k,
            half_width: None,
            tdot_terms: true,
            noise: Some(noise_model),
            settle_s: 0.0,
        },
    )
    .map_err(|e| (1, format!("calibrate: {e}")))?;
    let cal_text = crate::calibrate::report("thermal_chamber (simulated)", &cal, s0);
    write(dir, "calibrate.txt", cal_text.as_bytes())?;

    // 4. the recovered spec
    let note = "fitted by sagnac demo from thermal_chamber";
    let edits = emit::thermal_edits(&thermal_fit(&cal, true_thermal.tau_warmup_s), true, note);
    let recovered =
        emit::apply(SPEC_NAME, &with_noise, Path::new("."), &edits).map_err(|e| (3, e))?;
    let rec_path = write(dir, "vg910q.recovered.yaml", recovered.as_bytes())?;
    let rec_model = sagnac_compiler::compile_str(SPEC_NAME, &recovered, Path::new("."))
        .map_err(|d| (3, d.render_plain()))?
        .ir
        .model();

    // Table: true vs recovered.
    let truth = run_truth(&true_thermal, chamber.turn_on);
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
    for ((name, c, k, unit), tv) in coefficient_rows(&cal).into_iter().zip(true_vals) {
        let _ = writeln!(
            table,
            "{name:<11} {:>12} {:>12} {:>11} {:>+7.2}  {unit}",
            fmt4(tv * k),
            fmt4(c.value * k),
            fmt4(c.std_err * k),
            (c.value - tv) / c.std_err
        );
    }
    let n_true = &truth_model.noise;
    let eng = [
        ("Q", n_true.quantization_rad, 3600.0 * DEG, "arcsec"),
        ("N", n_true.arw_rad_per_sqrt_s, 60.0 * DEG, "deg/sqrt(h)"),
        ("B", n_true.bias_instability_rad_s, DEG_H, "deg/h"),
        (
            "K",
            n_true.rrw_rad_per_s_sqrt_s,
            216_000.0 * DEG,
            "deg/h/sqrt(h)",
        ),
        ("R", n_true.rate_ramp_rad_s2, 12_960_000.0 * DEG, "deg/h^2"),
    ];
    let _ = writeln!(
        table,
        "{:<11} {:>12} {:>12} {:>11} {:>7}  unit",
        "noise", "true", "identified", "std_err", ""
    );
    for ((name, tv, k, unit), term) in eng.iter().zip(terms(&noise_fit)) {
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
    say(&mut summary, table.trim_end().to_string());

    // 5. compensate the chamber run with the recovered spec
    let mut comp = compensator(&rec_model, chamber.dt, 120).map_err(|e| (1, e))?;
    let (rate, flags) = compensate_all(&mut comp, &u, &temp);
    let ok: Vec<bool> = flags.iter().map(|f| f.is_empty()).collect();
    let block = (100.0 / chamber.dt).round() as usize;
    let raw_err: Vec<f64> = u.iter().zip(&w).map(|(u, w)| u / s0 - w).collect();
    let comp_err: Vec<f64> = rate.iter().zip(&w).map(|(r, w)| r - w).collect();
    let (r_raw, m_raw, nb) = block_stats(&raw_err, &ok, block);
    let (r_comp, m_comp, _) = block_stats(&comp_err, &ok, block);
    drop(rate_dps);
    let rec_rate: Vec<f64> = static_u.iter().map(|u| u / s0 * DEG_H).collect();
    drop(static_u);
    let floor = crate::compare::oadev(&rec_rate, static_dt, 0.95)
        .ok()
        .and_then(|p| {
            p.into_iter()
                .min_by(|a, b| (a.tau - 102.4).abs().total_cmp(&(b.tau - 102.4).abs()))
        })
        .map(|p| (p.tau, p.dev));
    say(
        &mut summary,
        format!(
            "chamber error vs the table rate ({nb} unflagged 100 s means): uncompensated u/S0 mean {} rms {} deg/h → compensated mean {} rms {} deg/h{}",
            fmt4(m_raw * DEG_H),
            fmt4(r_raw * DEG_H),
            fmt4(m_comp * DEG_H),
            fmt4(r_comp * DEG_H),
            floor.map_or(String::new(), |(tau, d)| format!(
                " (static OADEV at {} s: {} deg/h)",
                fmt4(tau),
                fmt4(d)
            ))
        ),
    );
    say(
        &mut summary,
        format!(
            "calibrated range {:.2} .. {:.2} degC; fit residual rms {} deg/h; Tdot window {} samples",
            cal.calibrated_k.0 - C0,
            cal.calibrated_k.1 - C0,
            fmt4(cal.residual_rms_rad_s * DEG_H),
            2 * cal.window.half_width + 1
        ),
    );

    // 6. compare the static day with a simulation of the recovered spec
    // Same scene, another seed: the recovered model's own noise.
    let rec_static = crate::compare::simulate_output(
        &rec_model,
        &static_scene,
        static_scene.seed.wrapping_add(1),
        static_s,
    )
    .map_err(|e| (1, e))?;
    let sim_rate: Vec<f64> = rec_static
        .iter()
        .take(rec_rate.len())
        .map(|u| u / s0 * DEG_H)
        .collect();
    drop(rec_static);
    let c = compare_rates(
        &rec_rate,
        &sim_rate,
        static_dt,
        0.95,
        ("true spec", "recovered"),
        Some(&dir.join("compare_allan.svg")),
        Some(&dir.join("compare_series.svg")),
    )?;
    write(dir, "compare.txt", c.text.as_bytes())?;
    say(
        &mut summary,
        format!(
            "compare (static day, true-spec run vs recovered-spec simulation): {} of {} octaves inside the 95 % interval",
            c.inside, c.octaves
        ),
    );
    say(
        &mut summary,
        format!(
            "wrote {} and reports/plots in {} ({:.1} s)",
            rec_path.display(),
            dir.display(),
            start.elapsed().as_secs_f64()
        ),
    );
    write(dir, "summary.txt", summary.as_bytes())?;
    Ok(())
}
