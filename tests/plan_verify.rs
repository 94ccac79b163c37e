//! Verification of the scene planner (issue 5, item 5): for every example scene and three hard
//! scenes, simulate the full and the pruned model from the same seed with the generic model and
//! measure what the plan changed, against the budget and against the plan's own predictions.
//!
//! Signals (per sample, from `Simulator::step_terms`): the rate noise `n`, the sum of the
//! Q, N, K, R, BI and GM terms (the Allan-domain quantities are defined on it), and the rate
//! error before the output chain `e = u_ideal/S0 − ω` (bias and SF included). The output chain is the same in both
//! models; its nonlinearity (ADC rounding, clamp) is left out so a one-LSB flip caused by a
//! 1e-12 difference does not count as a modelling error.
//!
//! Checks, at every τ of the plan's grid:
//! * Budget: the measured curve error `|σ̂_P/σ̂_F − 1|` stays within the budget plus 4σ of its
//!   sampling noise. Derivation of that σ: with D = F − P (same seed), `Â_F = Â_P + Â_D + 2Ĉ`
//!   where Ĉ is the cross Allan estimate of P and D; for independent units Var(Ĉ) ≈ A_P·A_D/ν
//!   with ν the EDF, so the ratio error has σ ≈ √(A_P A_D/ν)/A_F ≤ √(Â_D/Â_F)/√ν. ν is taken
//!   as `N/m − 1` (the simple rule; the overlapping estimator's EDF is larger, so this errs
//!   wide) and the test also requires the measured value within 4σ of the prediction.
//! * Prediction: the same-seed ratio `ADEV(D)/ADEV(F)` within a factor 2 of the predicted one
//!   wherever ν ≥ 100 (relative σ of a deviation ≈ 1/√(2ν) ≤ 7 %, so a factor 2 is > 9σ).
//! * Bias over the scene: the scene mean of `e_F − e_P`, minus the per-run constants the folds
//!   re-draw (turn-on draw difference, start values of the sections folded into it), within
//!   4σ (+ the deterministic part) of the same-seed prediction; within the bias budget with
//!   the multi-rate units made exact again (their held path is another realization).
//! * Rate error in time: rms of `e_F − e_P` about its mean within a factor 2 of the prediction
//!   (with N ≥ 1e5 samples its relative σ is ≲ 1 % when white parts dominate).
//!
//! Long scenes are shortened to at most `MAX_SAMPLES` (the plan is made for the shortened
//! scene). Full length: `cargo test -p sagnac-tests --test plan_verify -- --ignored`.

use sagnac_compiler::plan::{BudgetSpec, Fate, Plan, Slot, plan};
use sagnac_runtime::analysis::{Kind, Theta, deviations};
use sagnac_runtime::model::{AmbientProfile, GyroModel, RateProfile, Scene};
use sagnac_runtime::noise::GmTerm;
use sagnac_runtime::profile::{Ambient, Rate};
use sagnac_runtime::simulator::Simulator;
use sagnac_runtime::stream::TermId;

const MAX_SAMPLES: f64 = 2.0e6;

fn load(spec: &str) -> sagnac_compiler::Checked {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../spec")
        .join(spec);
    sagnac_compiler::compile_file(&path).unwrap_or_else(|d| panic!("{}", d.render_plain()))
}

/// (noise n, rate error e) of one run.
fn run(model: &GyroModel, scene: &Scene) -> (Vec<f64>, Vec<f64>, (f64, f64)) {
    let dt = 1.0 / scene.sample_rate_hz;
    let n = (scene.duration_s * scene.sample_rate_hz).round() as usize;
    let mut sim = Simulator::new(model, scene.seed, dt).expect("simulator");
    let (mut rate, mut amb) = (Rate::new(&scene.rate), Ambient::new(&scene.ambient));
    let s0 = model.scale_factor_v_per_rad_s;
    let (mut noise, mut err) = (Vec::with_capacity(n), Vec::with_capacity(n));
    for k in 0..n {
        let t = k as f64 * dt;
        let w = rate.at(t);
        let (_, tm) = sim.step_terms(w, amb.at(t));
        noise.push(
            tm.quantization + tm.arw + tm.rrw + tm.ramp + tm.bias_instability + tm.gauss_markov,
        );
        err.push(tm.u_ideal_v / s0 - w);
    }
    (noise, err, sim.turn_on())
}

/// `model` with every Gauss–Markov unit updated every sample.
fn exact_rate(model: &GyroModel) -> GyroModel {
    let mut m = model.clone();
    for g in &mut m.noise.gauss_markov {
        g.update_every = 1;
    }
    m
}

fn avars(y: &[f64], dt: f64, ms: &[usize]) -> Vec<f64> {
    let th = Theta::from_rate(y, dt).expect("theta");
    deviations(&th, Kind::Oadev, ms, 1)
        .expect("oadev")
        .into_iter()
        .map(|p| p.var)
        .collect()
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// What one verification measured.
struct Measured {
    plan: Plan,
    /// Worst measured curve error over the τs with ν ≥ 100.
    curve: f64,
    /// Measured bias error over the scene (multi-rate units exact), rad/s.
    bias: f64,
    summary: String,
}

/// Simulate, measure, check; returns a one-line summary for the log.
fn verify(label: &str, model: &GyroModel, scene: &Scene, budget: BudgetSpec) -> String {
    measure(label, model, scene, budget).summary
}

fn measure(label: &str, model: &GyroModel, scene: &Scene, budget: BudgetSpec) -> Measured {
    let p: Plan = plan(model, scene, budget).unwrap_or_else(|e| panic!("{label}: {e}"));
    let dt = p.dt;
    let (nf, ef, ton_f) = run(&p.full, scene);
    let (np, ep, ton_p) = run(&p.pruned, scene);
    let n = nf.len();
    let d: Vec<f64> = nf.iter().zip(&np).map(|(a, b)| a - b).collect();
    let ms: Vec<usize> = p.taus_m.iter().map(|&m| m as usize).collect();
    let (af, ap, ad) = (avars(&nf, dt, &ms), avars(&np, dt, &ms), avars(&d, dt, &ms));

    let mut worst_curve = 0.0f64;
    let mut worst_ratio: (f64, f64) = (1.0, 1.0);
    for i in 0..ms.len() {
        let nu = (n as f64 / ms[i] as f64 - 1.0).max(1.0);
        if af[i] == 0.0 {
            assert_eq!(ad[i], 0.0, "{label}: m = {}", ms[i]);
            continue;
        }
        let meas = ((ap[i] / af[i]).sqrt() - 1.0).abs();
        let sigma = (ad[i] / af[i]).sqrt() / nu.sqrt();
        if nu >= 100.0 {
            worst_curve = worst_curve.max(meas);
        }
        assert!(
            meas <= p.budget.adev_rel + 4.0 * sigma,
            "{label}: m = {}: curve error {meas:e} > budget {} + 4σ ({sigma:e})",
            ms[i],
            p.budget.adev_rel
        );
        assert!(
            (meas - p.curve_err[i]).abs() <= 4.0 * sigma + 1e-9,
            "{label}: m = {}: curve error {meas:e} vs predicted {:e} (σ {sigma:e})",
            ms[i],
            p.curve_err[i]
        );
        let (pred, got) = (p.diff_ratio[i], (ad[i] / af[i]).sqrt());
        if pred == 0.0 {
            assert!(
                got < 1e-12,
                "{label}: m = {}: nothing pruned yet ratio {got:e}",
                ms[i]
            );
        } else if nu >= 100.0 {
            let r = got / pred;
            worst_ratio = (worst_ratio.0.min(r), worst_ratio.1.max(r));
            assert!(
                (0.5..=2.0).contains(&r),
                "{label}: m = {}: ADEV(D)/ADEV(F) {got:e} vs predicted {pred:e}",
                ms[i]
            );
        }
    }

    // Bias over the scene: take out the per-run constants the folds re-draw.
    let diff_e: Vec<f64> = ef.iter().zip(&ep).map(|(a, b)| a - b).collect();
    let mut constants = ton_f.0 - ton_p.0;
    for t in p.with_fate(Fate::FoldedTurnOn) {
        let Slot::Gm(i) = t.slot else { continue };
        let g = p.full.noise.gauss_markov[i];
        let start = GmTerm::new(
            scene.seed,
            TermId::GaussMarkov(i as u32),
            g.sigma_rad_s,
            g.tau_s,
            dt,
        )
        .expect("gm");
        constants += start.section.x;
    }
    let bias = mean(&diff_e) - constants;
    // Multi-rate units draw their innovations at another pace, so their same-seed path is
    // another realization: no systematic bias (the budgeted change of the scene mean's
    // variance is `theory::gm_held_mean_var`'s), but a large same-seed difference, which the
    // plan predicts in `seed_bias_rms` (checked below). The budget is checked on what folding
    // and dropping change: against the pruned model with those units exact again (the same
    // draws as the full model's).
    let exact = exact_rate(&p.pruned);
    let bias_exact = if exact == p.pruned {
        bias
    } else {
        let (_, ex, _) = run(&exact, scene);
        ef.iter().zip(&ex).map(|(a, b)| a - b).sum::<f64>() / n as f64 - constants
    };
    assert!(
        bias_exact.abs() <= p.budget.bias_rad_s.max(1e-300),
        "{label}: bias error {bias_exact:e} rad/s > budget {:e}",
        p.budget.bias_rad_s
    );
    assert!(
        bias.abs() <= 4.0 * p.seed_bias_rms + p.bias_det + 1e-15,
        "{label}: bias error {bias:e} vs predicted 1σ {:e} + det {:e}",
        p.seed_bias_rms,
        p.bias_det
    );
    let m = mean(&diff_e);
    let rms = (diff_e.iter().map(|x| (x - m).powi(2)).sum::<f64>() / n as f64).sqrt();
    if p.rate_rms > 0.0 {
        let r = rms / p.rate_rms;
        assert!(
            (0.5..=2.0).contains(&r),
            "{label}: rate rms {rms:e} vs predicted {:e}",
            p.rate_rms
        );
    } else {
        assert!(rms < 1e-12, "{label}: nothing pruned yet rate rms {rms:e}");
    }
    let deg_h = 180.0 / std::f64::consts::PI * 3600.0;
    let summary = format!(
        "{label}: kept {}/{} terms, draws {}->{}; curve err (ν ≥ 100) {:.3e} (pred {:.3e}, budget {}); D/F ratio {:.2}..{:.2} x pred; bias {:.2e} deg/h (budget {:.2e})",
        p.with_fate(Fate::Kept).count(),
        p.terms.len(),
        p.draws.0,
        p.draws.1,
        worst_curve,
        p.max_curve_err().0,
        p.budget.adev_rel,
        worst_ratio.0,
        worst_ratio.1,
        bias_exact * deg_h,
        p.budget.bias_rad_s * deg_h
    );
    Measured {
        plan: p,
        curve: worst_curve,
        bias: bias_exact,
        summary,
    }
}

fn example_scenes(max_samples: f64) {
    for spec in ["minimal.yaml", "vg910q.yaml", "full.yaml"] {
        let c = load(spec);
        let model = c.ir.model();
        let names: Vec<String> = c.ir.scene_names().map(str::to_owned).collect();
        for name in names {
            let s = c.ir.scene(&name).unwrap();
            let n = s.duration_s * s.sample_rate_hz;
            let scene = if n > max_samples {
                let d = max_samples / s.sample_rate_hz;
                c.ir.scene_with_duration(&name, d).unwrap().unwrap()
            } else {
                s
            };
            let b =
                c.ir.scenes
                    .iter()
                    .find(|x| x.name == name)
                    .unwrap()
                    .budget
                    .as_ref();
            let budget = BudgetSpec::new(
                b.and_then(|b| b.adev.as_ref()).map(|q| q.si),
                b.and_then(|b| b.bias.as_ref()).map(|q| q.si),
            );
            eprintln!(
                "{}",
                verify(&format!("{spec}/{name}"), &model, &scene, budget)
            );
        }
    }
}

#[test]
fn every_example_scene() {
    example_scenes(MAX_SAMPLES);
}

#[test]
#[ignore = "full-length example scenes (static_day is 8.6e6 samples); minutes"]
fn every_example_scene_full_length() {
    example_scenes(f64::INFINITY);
}

fn hard_scene(
    name: &str,
    fs: f64,
    duration: f64,
    rate: RateProfile,
    ambient: AmbientProfile,
) -> Scene {
    Scene {
        name: name.into(),
        sample_rate_hz: fs,
        duration_s: duration,
        rate,
        ambient,
        seed: 11,
    }
}

fn constant(k: f64) -> AmbientProfile {
    AmbientProfile {
        t_s: vec![0.0],
        temp_k: vec![k],
    }
}

#[test]
fn hard_scenes() {
    let vg = load("vg910q.yaml").ir.model();
    let full = load("full.yaml").ir.model();
    // 10 kHz for 10 s: Q dominates the short τs, most BI sections are far slower than 10 s.
    let fast = hard_scene(
        "10kHz_10s",
        1e4,
        10.0,
        RateProfile::Static,
        constant(298.15),
    );
    eprintln!(
        "{}",
        verify("full/10kHz_10s", &full, &fast, BudgetSpec::default())
    );
    eprintln!(
        "{}",
        verify("vg910q/10kHz_10s", &vg, &fast, BudgetSpec::default())
    );
    // 1 Hz for 30 days: the BI window must reach 30 d; fast sections fold into ARW.
    let slow = hard_scene(
        "1Hz_30d",
        1.0,
        30.0 * 86_400.0,
        RateProfile::Static,
        constant(293.15),
    );
    eprintln!(
        "{}",
        verify("vg910q/1Hz_30d", &vg, &slow, BudgetSpec::default())
    );
    // Thermal shock: 20 → 60 degC in 10 s at t = 10 min, on a rate table at 50 deg/s; a tight
    // user budget (0.5 % ADEV, 0.005 deg/h).
    let shock = hard_scene(
        "shock",
        200.0,
        3600.0,
        RateProfile::Constant(50f64.to_radians()),
        AmbientProfile {
            t_s: vec![0.0, 600.0, 610.0],
            temp_k: vec![293.15, 293.15, 333.15],
        },
    );
    let tight = BudgetSpec::new(
        Some(0.005),
        Some(0.005 * std::f64::consts::PI / 180.0 / 3600.0),
    );
    eprintln!("{}", verify("vg910q/shock", &vg, &shock, tight));
    eprintln!("{}", verify("full/shock", &full, &shock, tight));
}

/// Wall time per sample of `Simulator::fill` for each model (median of `runs`, runs of the
/// models interleaved so both see the same machine load; one untimed warm-up run each, so
/// page faults of the output buffer are not counted), ns.
fn ns_per_sample(models: [&GyroModel; 2], scene: &Scene, len: usize, runs: usize) -> [f64; 2] {
    let dt = 1.0 / scene.sample_rate_hz;
    let (mut rate, mut amb) = (Rate::new(&scene.rate), Ambient::new(&scene.ambient));
    let w: Vec<f64> = (0..len).map(|k| rate.at(k as f64 * dt)).collect();
    let te: Vec<f64> = (0..len).map(|k| amb.at(k as f64 * dt)).collect();
    let mut out = vec![Default::default(); len];
    let mut times = [Vec::new(), Vec::new()];
    for run in 0..=runs {
        for (i, model) in models.iter().enumerate() {
            let mut sim = Simulator::new(model, scene.seed, dt).expect("simulator");
            let t0 = std::time::Instant::now();
            sim.fill(&w, &te, &mut out).expect("fill");
            std::hint::black_box(&out);
            if run > 0 {
                times[i].push(t0.elapsed().as_secs_f64() * 1e9 / len as f64);
            }
        }
    }
    times.map(|mut t| {
        t.sort_by(f64::total_cmp);
        t[t.len() / 2]
    })
}

/// The BENCHMARKS.md table "Scenes: full vs pruned" (generic model, 1 thread).
/// `cargo test -p sagnac-tests --test plan_verify -- --ignored --nocapture bench_full_vs_pruned`
#[test]
#[ignore = "benchmark: prints the BENCHMARKS.md table; about a minute"]
fn bench_full_vs_pruned() {
    let deg_h = 180.0 / std::f64::consts::PI * 3600.0;
    let mut cases: Vec<(String, GyroModel, Scene, BudgetSpec)> = Vec::new();
    for spec in ["minimal.yaml", "vg910q.yaml", "full.yaml"] {
        let c = load(spec);
        for name in c.ir.scene_names().map(str::to_owned).collect::<Vec<_>>() {
            let s = c.ir.scene(&name).unwrap();
            let n = s.duration_s * s.sample_rate_hz;
            let scene = if n > MAX_SAMPLES {
                c.ir.scene_with_duration(&name, MAX_SAMPLES / s.sample_rate_hz)
                    .unwrap()
                    .unwrap()
            } else {
                s
            };
            cases.push((
                format!("{spec}/{name}"),
                c.ir.model(),
                scene,
                BudgetSpec::default(),
            ));
        }
    }
    let vg = load("vg910q.yaml").ir.model();
    let full = load("full.yaml").ir.model();
    let fast = hard_scene(
        "10kHz_10s",
        1e4,
        10.0,
        RateProfile::Static,
        constant(298.15),
    );
    let slow = hard_scene(
        "1Hz_30d",
        1.0,
        30.0 * 86_400.0,
        RateProfile::Static,
        constant(293.15),
    );
    cases.push((
        "full.yaml/10kHz_10s".into(),
        full.clone(),
        fast.clone(),
        BudgetSpec::default(),
    ));
    cases.push((
        "vg910q.yaml/10kHz_10s".into(),
        vg.clone(),
        fast,
        BudgetSpec::default(),
    ));
    cases.push((
        "vg910q.yaml/1Hz_30d".into(),
        vg,
        slow,
        BudgetSpec::default(),
    ));
    println!(
        "| scene | samples | terms kept / total | normals per sample full → pruned | ns/sample full | ns/sample pruned | speed-up | ADEV error measured (budget) | bias error measured, deg/h (budget, 3σ) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for (label, model, scene, budget) in cases {
        let m = measure(&label, &model, &scene, budget);
        let p = &m.plan;
        let len = (p.samples as usize).min(1_000_000);
        let [tf, tp] = ns_per_sample([&p.full, &p.pruned], &scene, len, 5);
        println!(
            "| {label} | {} | {} / {} | {} → {} | {tf:.1} | {tp:.1} | {:.2}x | {:.2} % ({:.1} %) | {:.1e} ({:.1e}) |",
            p.samples,
            p.with_fate(Fate::Kept).count(),
            p.terms.len(),
            p.draws.0,
            p.draws.1,
            tf / tp,
            100.0 * m.curve,
            100.0 * p.budget.adev_rel,
            m.bias.abs() * deg_h,
            p.budget.bias_rad_s * deg_h,
        );
    }
}
