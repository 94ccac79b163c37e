//! (2)+(3) The whole simulator per example scene — generic model, generated, generated and
//! pruned — against the floor (the same number of normal draws in a bare loop), and the
//! plan's predicted errors against the errors measured on a full-vs-pruned run of one seed.

use std::hint::black_box;
use std::path::PathBuf;

use sagnac_compiler::plan::{BudgetSpec, Plan, draws, plan};
use sagnac_runtime::analysis::{Kind, Theta, deviations, max_m};
use sagnac_runtime::model::{GyroModel, Scene};
use sagnac_runtime::scene::SceneSim;
use sagnac_runtime::stream::{Stream, TermId};

use crate::scenes::SCENES;
use crate::timing::{g3, machine_line, median_s};

/// Samples per timed run (or the whole scene if shorter).
const N_TIME: usize = 2_000_000;
/// Samples of the measured-error runs (or the whole scene if shorter).
const N_ERR: usize = 8_640_000;
const DEG_H: f64 = std::f64::consts::PI / 180.0 / 3600.0;

pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

pub fn load(spec: &str, scene: &str) -> Result<(GyroModel, Scene), String> {
    let checked =
        sagnac_compiler::compile_file(&root().join(spec)).map_err(|d| d.render_plain())?;
    let sc = checked
        .ir
        .scene(scene)
        .ok_or_else(|| format!("{spec}: no scene {scene}"))?;
    Ok((checked.ir.model(), sc))
}

/// `u` of the first `out.len()` samples of the generic model over `scene`.
pub fn generic(model: &GyroModel, scene: &Scene, seed: u64, out: &mut [f64]) {
    let mut s = SceneSim::new(model, scene, Some(seed), None).expect("scene runs");
    for o in out.iter_mut() {
        *o = s.next().map_or(0.0, |x| x.u_v);
    }
}

/// Seconds for `n · d` unit normals from one stream, summed (the floor of a simulator that
/// draws `d` normals per sample).
pub fn floor_s(n: usize, d: f64) -> f64 {
    let mut s = Stream::new(1, TermId::User(0));
    let draws = (n as f64 * d).round() as usize;
    median_s(|| {
        let mut acc = 0.0;
        for _ in 0..draws {
            acc += s.normal();
        }
        black_box(acc);
    })
}

/// Measured same-seed errors of the pruned model: max over the plan's τ grid of
/// ADEV(full − pruned)/ADEV_full(theory). (The bias side is measured over many seeds in the
/// planner's own section of BENCHMARKS.md.)
fn measured(p: &Plan, scene: &Scene, adc: bool) -> Result<(f64, usize), String> {
    let n = (p.samples as usize).min(N_ERR);
    let mut full = vec![0.0; n];
    let mut pruned = vec![0.0; n];
    let (mut mf, mut mp) = (p.full.clone(), p.pruned.clone());
    if !adc {
        mf.output.adc_lsb_v = None;
        mp.output.adc_lsb_v = None;
    }
    generic(&mf, scene, scene.seed, &mut full);
    generic(&mp, scene, scene.seed, &mut pruned);
    let s0 = p.full.scale_factor_v_per_rad_s;
    let d: Vec<f64> = full
        .iter()
        .zip(&pruned)
        .map(|(a, b)| (a - b) / s0)
        .collect();
    let theta = Theta::from_rate(&d, p.dt).map_err(|e| e.to_string())?;
    let limit = max_m(Kind::Oadev, n);
    let (ms, th): (Vec<usize>, Vec<f64>) = p
        .taus_m
        .iter()
        .zip(&p.full_avar)
        .filter(|&(&m, &a)| (m as usize) <= limit && a > 0.0)
        .map(|(&m, &a)| (m as usize, a))
        .unzip();
    let raw = deviations(&theta, Kind::Oadev, &ms, 0).map_err(|e| e.to_string())?;
    let ratio = raw
        .iter()
        .zip(&th)
        .map(|(r, a)| (r.var.max(0.0) / a).sqrt())
        .fold(0.0, f64::max);
    Ok((ratio, n))
}

pub fn run() -> Result<(), String> {
    println!("## 2–3. The whole simulator per example scene, and the floor\n");
    println!("Machine: {}.", machine_line());
    println!(
        "Command: `sagnac-bench sim` (bench/src/sim.rs). Per scene: {N_TIME} samples of `u` (short scenes: \
         repeated runs of the whole scene), thread CPU time, median of 5 runs, single thread. *generic*: the runtime's \
         `SceneSim` over the spec's model; *gen*: the code generator's scene simulator of the \
         same model (bit-identical — checked here on every run); *pruned*: the generated \
         simulator of the planner's pruned model (default budget; its values are in the next table). \
         *floor*: the same number of normal draws per sample (Xoshiro256++ + ziggurat, one \
         stream) in a bare summing loop; the ratio is simulator ÷ floor of its own draw count.\n"
    );
    println!(
        "| spec | scene | draws full→pruned | generic ns | gen ns | pruned ns | floor ns (full / pruned draws) | gen ÷ floor | pruned ÷ floor | bit-identical |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    let mut errs = Vec::new();
    for sb in SCENES {
        let (model, scene) = load(sb.spec, sb.scene)?;
        let p = plan(&model, &scene, BudgetSpec::default())?;
        let n = (p.samples as usize).min(N_TIME);
        // Short scenes are run several times so every timed run has ≥ N_TIME samples.
        let passes = N_TIME.div_ceil(n);
        let mut a = vec![0.0; n];
        let mut b = vec![0.0; n];
        let t_generic = median_s(|| {
            for _ in 0..passes {
                generic(&model, &scene, scene.seed, &mut a)
            }
        });
        let t_gen = median_s(|| {
            for _ in 0..passes {
                (sb.generated)(scene.seed, &mut b)
            }
        });
        let same = a.iter().zip(&b).all(|(x, y)| x.to_bits() == y.to_bits());
        let t_pruned = median_s(|| {
            for _ in 0..passes {
                (sb.pruned)(scene.seed, &mut b)
            }
        });
        let d_full = draws(&model);
        let d_pruned = p.draws.1;
        let f_full = floor_s(n * passes, d_full);
        let f_pruned = floor_s(n * passes, d_pruned);
        let ns = |t: f64| t / (n * passes) as f64 * 1e9;
        let ratio = |t: f64, f: f64| if f > 0.0 { g3(t / f) } else { "—".into() };
        println!(
            "| {} | {} | {}→{} | {} | {} | {} | {} / {} | {} | {} | {} |",
            sb.spec,
            sb.scene,
            g3(d_full),
            g3(d_pruned),
            g3(ns(t_generic)),
            g3(ns(t_gen)),
            g3(ns(t_pruned)),
            g3(ns(f_full)),
            g3(ns(f_pruned)),
            ratio(t_gen, f_full),
            ratio(t_pruned, f_pruned),
            if same { "yes" } else { "**NO**" }
        );
        errs.push((sb.spec, sb.scene, p, scene));
    }
    println!(
        "\n### Pruning: predicted against measured error\n\n\
         Predicted: the plan's expected max |σ_P/σ_F − 1| (the budgeted ADEV quantity), its \
         one-seed max ADEV(full − pruned)/ADEV(full), and its 3σ bias error over the scene. \
         Measured: one run of the plan's full and pruned models with the scene's seed \
         (generic model, up to {N_ERR} samples): max over the plan's τ grid of \
         ADEV(full − pruned) / ADEV(full, theory). One seed: the measured ratio scatters \
         around the prediction by its own χ² spread (largest at the longest τ). The \
         *ADC rounding off* column repeats the run with the output chain's ADC removed from \
         both models: rounding two slightly different signals to the LSB adds a difference \
         the plan does not model.\n"
    );
    println!(
        "| spec | scene | samples | budget ADEV / 3σ bias [deg/h] | predicted max ADEV change | predicted diff/ADEV | measured diff/ADEV | measured, ADC rounding off | predicted 3σ bias [deg/h] |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (spec, name, p, scene) in &errs {
        let (ratio, n) = measured(p, scene, true)?;
        let no_adc = if p.full.output.adc_lsb_v.is_some() {
            format!("{} %", g3(measured(p, scene, false)?.0 * 100.0))
        } else {
            "(no ADC)".to_owned()
        };
        println!(
            "| {spec} | {name} | {n} | {} % / {} | {} % | {} % | {} % | {no_adc} | {} |",
            g3(p.budget.adev_rel * 100.0),
            g3(p.budget.bias_rad_s / DEG_H),
            g3(p.max_curve_err().0 * 100.0),
            g3(p.max_diff_ratio().0 * 100.0),
            g3(ratio * 100.0),
            g3(p.bias_3sigma() / DEG_H)
        );
    }
    println!();
    Ok(())
}
