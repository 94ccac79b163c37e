//! Closed loop of issue 3: spec/vg910q.yaml, scene `static_day` (24 h at 100 Hz) → generic
//! simulator → OADEV at octave τ → WNNLS identification → the spec's noise terms back.
//! N must come back within 2 %, Q, B and K inside their 95 % intervals.

use sagnac_runtime::analysis::{AllanOptions, Kind, Theta, allan, fit_points, identify};
use sagnac_runtime::scene::{Sample, SceneSim};
use sagnac_tests::root;

#[test]
fn static_day_identifies_the_spec_noise_terms() {
    let checked = sagnac_compiler::compile_file(&root().join("spec/vg910q.yaml")).unwrap();
    let model = checked.ir.model();
    let scene = checked.ir.scene("static_day").unwrap();
    let mut sim = SceneSim::new(&model, &scene, None, None).unwrap();
    let dt = sim.dt();
    let mut u = Vec::with_capacity(sim.len() as usize);
    let mut buf = vec![Sample::default(); 1 << 16];
    loop {
        let n = sim.fill(&mut buf);
        if n == 0 {
            break;
        }
        u.extend(buf[..n].iter().map(|s| s.u_v));
    }
    // Volts → rad/s through the nominal scale factor, as an engineer reads the recording.
    let theta = Theta::from_rate_scaled(&u, dt, 1.0 / model.scale_factor_v_per_rad_s).unwrap();
    let points = allan(&theta, &AllanOptions::default()).unwrap();
    let fit = identify(&fit_points(&points, u.len()), Kind::Oadev).unwrap();

    let noise = &model.noise;
    let report = format!(
        "Q {:.4e} [{:.4e}, {:.4e}] true {:.4e}\nN {:.6e} true {:.6e}\nB {:.4e} [{:.4e}, {:.4e}] true {:.4e}\nK {:.4e} [{:.4e}, {:.4e}] true {:.4e}\nR {:.4e}",
        fit.q.value,
        fit.q.ci95.0,
        fit.q.ci95.1,
        noise.quantization_rad,
        fit.n.value,
        noise.arw_rad_per_sqrt_s,
        fit.b.value,
        fit.b.ci95.0,
        fit.b.ci95.1,
        noise.bias_instability_rad_s,
        fit.k.value,
        fit.k.ci95.0,
        fit.k.ci95.1,
        noise.rrw_rad_per_s_sqrt_s,
        fit.r.value,
    );
    println!("{report}");
    let rel_n = fit.n.value / noise.arw_rad_per_sqrt_s - 1.0;
    assert!(
        rel_n.abs() < 0.02,
        "N off by {:.2} %\n{report}",
        rel_n * 100.0
    );
    for (name, term, truth) in [
        ("Q", &fit.q, noise.quantization_rad),
        ("B", &fit.b, noise.bias_instability_rad_s),
        ("K", &fit.k, noise.rrw_rad_per_s_sqrt_s),
    ] {
        assert!(
            term.ci95.0 <= truth && truth <= term.ci95.1,
            "{name} = {:.4e} outside its 95 % interval [{:.4e}, {:.4e}] around the truth {truth:.4e}\n{report}",
            term.value,
            term.ci95.0,
            term.ci95.1
        );
    }
}
