//! Unit tests of the generator on models built in code (the integration tests in
//! tests/codegen.rs and tests/differential.rs cover the example specs end to end).

use sagnac_runtime::model::{
    AmbientProfile, BiGenerator, GaussMarkov, GyroModel, Noise, OutputChain, RateProfile, Scene,
    Thermal, TurnOn,
};

use super::*;

fn bare() -> GyroModel {
    GyroModel {
        name: "Test Gyro".into(),
        range_rad_s: 2.0,
        scale_factor_v_per_rad_s: 0.5,
        noise: Noise {
            quantization_rad: 0.0,
            arw_rad_per_sqrt_s: 1e-5,
            bias_instability_rad_s: 0.0,
            bias_instability_generator: BiGenerator {
                tau_lo_s: 0.1,
                tau_hi_s: 1e4,
                sections_per_decade: 2.0,
            },
            rrw_rad_per_s_sqrt_s: 0.0,
            rate_ramp_rad_s2: 0.0,
            gauss_markov: vec![],
        },
        turn_on: TurnOn::default(),
        thermal: None,
        output: OutputChain::default(),
    }
}

fn text(model: &GyroModel, scene: Option<&Scene>, opts: &Options) -> String {
    let g = generate_model(model, scene, &Docs::default(), opts).unwrap();
    format_file(&g, opts)
}

#[test]
fn absent_terms_have_no_code() {
    let opts = Options::new("test.yaml");
    let code = text(&bare(), None, &opts);
    assert!(code.contains("pub mod test_gyro"), "{code}");
    assert!(code.contains("arw_stream"));
    for absent in [
        "q_stream",
        "rrw_",
        "bi_",
        "gm_",
        "lag_",
        "bias_on",
        "s_on",
        "output::saturate(",
        "output::adc(",
        "filter_y",
        "dtk",
    ] {
        assert!(!code.contains(absent), "`{absent}` in:\n{code}");
    }
}

#[test]
fn gm_sections_are_unrolled_and_terms_keep_their_stream_ids() {
    let mut m = bare();
    m.noise.gauss_markov = vec![
        GaussMarkov {
            sigma_rad_s: 1e-6,
            tau_s: 10.0,
            update_every: 1,
        },
        // σ = 0 is absent, but the next term keeps its spec index (its stream id).
        GaussMarkov {
            sigma_rad_s: 0.0,
            tau_s: 10.0,
            update_every: 1,
        },
        GaussMarkov {
            sigma_rad_s: 2e-6,
            tau_s: 100.0,
            update_every: 1,
        },
    ];
    let code = text(&m, None, &Options::new("t"));
    assert!(code.contains("TermId::GaussMarkov(0)") && code.contains("TermId::GaussMarkov(2)"));
    assert!(!code.contains("TermId::GaussMarkov(1)"));
    assert!(code.contains("self.gm_x[1] ="), "{code}");
    let step = &code[code.find("pub fn step(").unwrap()..code.find("pub fn fill(").unwrap()];
    assert!(
        !step.contains("for "),
        "the GM loop must be unrolled:\n{step}"
    );
}

#[test]
fn polynomials_are_horner_over_trimmed_coefficients() {
    let x = quote::quote!(x);
    let h = parts::horner(&[1.0, 0.0, -2.0], &x, false).to_string();
    assert_eq!(h, "(- 2e0_f64 * x + 0.0_f64) * x + 1e0_f64");
    let h = parts::horner(&[-0.5, 3.0], &x, true).to_string();
    assert_eq!(h, "3e0_f32 * x - 5e-1_f32");
}

#[test]
fn a_scene_folds_dt_and_its_profiles() {
    let mut m = bare();
    m.thermal = Some(Thermal {
        tau_warmup_s: 100.0,
        t_ref_k: 300.0,
        bias_t: [1e-6, 0.0, 0.0, 0.0],
        bias_tdot: [0.0; 2],
        sf_t: [0.0; 4],
        sf_tdot: [0.0; 2],
        calibrated_k: (250.0, 350.0),
    });
    let scene = Scene {
        name: "s".into(),
        sample_rate_hz: 50.0,
        duration_s: 10.0,
        rate: RateProfile::Constant(0.25),
        ambient: AmbientProfile {
            t_s: vec![0.0],
            temp_k: vec![290.0],
        },
        seed: 9,
    };
    let mut opts = Options::new("t");
    opts.scene = Some("s".into());
    let code = text(&m, Some(&scene), &opts);
    assert!(code.contains("pub const DT_S: f64 = 2e-2_f64;"), "{code}");
    assert!(code.contains("pub const SAMPLES: u64 = 500"), "{code}");
    assert!(code.contains("let rate_true_rad_s = 2.5e-1_f64;"), "{code}");
    assert!(code.contains("let temp_ambient_k = 2.9e2_f64;"), "{code}");
    assert!(
        !code.contains("Coeffs"),
        "dt is known: nothing computed at run time\n{code}"
    );
    // Ṫ is in no polynomial and a scene's Sample does not report it.
    assert!(!code.contains("tdot_k_s"), "{code}");
}

#[test]
fn non_finite_or_rejected_models_are_diagnostics_not_panics() {
    let mut m = bare();
    m.noise.arw_rad_per_sqrt_s = f64::NAN;
    let err = generate_model(&m, None, &Docs::default(), &Options::new("t")).unwrap_err();
    assert!(err.render_plain().contains("cannot generate code"), "{err}");
    let mut m = bare();
    m.noise.gauss_markov = vec![GaussMarkov {
        sigma_rad_s: 1.0,
        tau_s: 0.0,
        update_every: 1,
    }];
    assert!(generate_model(&m, None, &Docs::default(), &Options::new("t")).is_err());
}

#[test]
fn stubs_parse_for_every_option_combination() {
    for float in [Float::F64, Float::F32] {
        for simulator in [false, true] {
            for scene in [None, Some("s".to_owned())] {
                let opts = Options {
                    float,
                    simulator,
                    scene,
                    ..Options::new("t")
                };
                let stub = stub_module("vg910q", &opts);
                syn::parse2::<syn::File>(stub).expect("stub must be valid Rust");
                let g = generate_model(&bare(), None, &Docs::default(), &opts);
                // A scene name without a scene model is generated scene-less by generate_model.
                assert!(g.is_ok());
            }
        }
    }
}
