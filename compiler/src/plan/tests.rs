use super::*;
use sagnac_runtime::model::{
    AmbientProfile, BiGenerator, GaussMarkov, Noise, OutputChain, RateProfile, TurnOn,
};

fn scene(fs: f64, duration: f64) -> Scene {
    Scene {
        name: "s".into(),
        sample_rate_hz: fs,
        duration_s: duration,
        rate: RateProfile::Static,
        ambient: AmbientProfile {
            t_s: vec![0.0],
            temp_k: vec![293.15],
        },
        seed: 1,
    }
}

fn model(noise: Noise) -> GyroModel {
    GyroModel {
        name: "t".into(),
        range_rad_s: 1.0,
        scale_factor_v_per_rad_s: 1.0,
        noise,
        turn_on: TurnOn::default(),
        thermal: None,
        output: OutputChain::default(),
    }
}

fn noise(arw: f64, b: f64) -> Noise {
    Noise {
        quantization_rad: 0.0,
        arw_rad_per_sqrt_s: arw,
        bias_instability_rad_s: b,
        bias_instability_generator: BiGenerator {
            tau_lo_s: 0.1,
            tau_hi_s: 1e4,
            sections_per_decade: 2.0,
        },
        rrw_rad_per_s_sqrt_s: 0.0,
        rate_ramp_rad_s2: 0.0,
        gauss_markov: vec![],
    }
}

#[test]
fn tau_grid_is_increasing_and_ends_at_the_limit() {
    let g = tau_grid(1000);
    assert_eq!(g[0], 1);
    assert_eq!(*g.last().unwrap(), 1000);
    assert!(g.windows(2).all(|w| w[0] < w[1]));
    assert_eq!(tau_grid(1), vec![1]);
}

#[test]
fn bi_window_covers_the_scene_and_keeps_stream_slots() {
    let m = model(noise(1e-5, 1e-6));
    let p = plan(&m, &scene(100.0, 86_400.0), BudgetSpec::default()).unwrap();
    let bi = p.bi.as_ref().unwrap();
    assert_eq!(bi.window_s, (0.01, 86_400.0));
    // Full and pruned share the GM list layout (stream ids); pruned only zeroes σ.
    assert_eq!(
        p.full.noise.gauss_markov.len(),
        p.pruned.noise.gauss_markov.len()
    );
    for (f, q) in p
        .full
        .noise
        .gauss_markov
        .iter()
        .zip(&p.pruned.noise.gauss_markov)
    {
        assert_eq!(f.tau_s, q.tau_s);
        assert!(q.sigma_rad_s == f.sigma_rad_s || q.sigma_rad_s == 0.0);
    }
    assert_eq!(p.pruned.noise.bias_instability_rad_s, 0.0);
    let (e, _) = p.max_curve_err();
    assert!(e <= 0.01, "{e}");
}

#[test]
fn nothing_to_prune_means_an_identical_model() {
    let m = model(noise(1e-5, 0.0));
    let p = plan(&m, &scene(100.0, 60.0), BudgetSpec::default()).unwrap();
    assert_eq!(p.full, p.pruned);
    assert_eq!(p.max_curve_err().0, 0.0);
    assert_eq!(p.bias_3sigma(), 0.0);
}

#[test]
fn fast_sections_fold_into_arw_with_the_variance_kept() {
    // A GM with Tc = dt/100 is white (φ = 0): the fold is exact in the Allan domain.
    let mut n = noise(1e-5, 0.0);
    n.gauss_markov.push(GaussMarkov {
        sigma_rad_s: 1e-4,
        tau_s: 1e-4,
        update_every: 1,
    });
    let p = plan(&model(n), &scene(100.0, 60.0), BudgetSpec::default()).unwrap();
    let t = p.terms.iter().find(|t| t.slot == Slot::Gm(0)).unwrap();
    assert_eq!(t.fate, Fate::FoldedWhite);
    let want = (1e-10f64 + 1e-8 * 0.01).sqrt();
    assert!((p.pruned.noise.arw_rad_per_sqrt_s / want - 1.0).abs() < 1e-12);
    assert!(p.max_curve_err().0 < 1e-12);
}

#[test]
fn slow_sections_fold_into_the_turn_on_bias() {
    let mut n = noise(1e-5, 0.0);
    n.gauss_markov.push(GaussMarkov {
        sigma_rad_s: 1e-7,
        tau_s: 1e9,
        update_every: 1,
    });
    let p = plan(
        &model(n),
        &scene(100.0, 60.0),
        BudgetSpec::new(None, Some(1e-6)),
    )
    .unwrap();
    assert_eq!(p.terms[1].fate, Fate::FoldedTurnOn);
    assert!((p.pruned.turn_on.bias_rad_s - 1e-7).abs() < 1e-20);
    assert_eq!(p.pruned.noise.gauss_markov[0].sigma_rad_s, 0.0);
}

#[test]
fn a_zero_budget_keeps_every_noise_term() {
    let mut n = noise(1e-5, 1e-6);
    n.quantization_rad = 1e-9;
    let p = plan(
        &model(n),
        &scene(100.0, 600.0),
        BudgetSpec::new(Some(0.0), Some(0.0)),
    )
    .unwrap();
    for t in &p.terms {
        // Only exact folds survive a zero budget.
        assert!(
            t.fate == Fate::Kept || t.fate == Fate::FoldedWhite,
            "{}: {:?}",
            t.name,
            t.fate
        );
    }
    assert!(p.max_curve_err().0 <= 1e-12);
}

#[test]
fn bad_input_is_an_error() {
    let m = model(noise(1e-5, 0.0));
    assert!(plan(&m, &scene(100.0, 0.01), BudgetSpec::default()).is_err());
    assert!(plan(&m, &scene(f64::NAN, 10.0), BudgetSpec::default()).is_err());
    assert!(
        plan(
            &m,
            &scene(100.0, 10.0),
            BudgetSpec::new(Some(f64::NAN), None)
        )
        .is_err()
    );
}

/// Issue 16: the VG910Q's noise at rest, 24 h at 1 kHz. Multi-rate updates bring the draws
/// per sample to what the fast terms need (Q 1, N 1, K 2, a few short sections), with the
/// predicted ADEV change and bias error still inside the default budget.
#[test]
fn slow_sections_go_multirate_within_the_budget() {
    let deg = std::f64::consts::PI / 180.0;
    let mut nz = noise(0.04 * deg / 60.0, deg / 3600.0);
    nz.quantization_rad = 0.14 * deg / 3600.0;
    nz.rrw_rad_per_s_sqrt_s = 1.25 * deg / 3600.0 / 60.0;
    let p = plan(&model(nz), &scene(1000.0, 86_400.0), BudgetSpec::default()).unwrap();
    assert!(p.draws.0 >= 20.0, "full draws {}", p.draws.0);
    assert!(p.draws.1 <= 6.0, "pruned draws {}", p.draws.1);
    assert!(p.terms.iter().any(|t| t.every > 1));
    let (e, _) = p.max_curve_err();
    assert!(e <= p.budget.adev_rel, "{e}");
    assert!(p.bias_3sigma() <= p.budget.bias_rad_s);
    // Periods are powers of two and reach the pruned model's GM list.
    for t in p.terms.iter().filter(|t| t.every > 1) {
        assert!(t.every.is_power_of_two());
        let Slot::Gm(i) = t.slot else {
            panic!("{}: only GM units go multi-rate", t.name)
        };
        assert_eq!(p.pruned.noise.gauss_markov[i].update_every, t.every);
        assert_eq!(t.fate, Fate::Kept);
    }
}
