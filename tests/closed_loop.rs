//! Closed loop of issue 3 and the coverage of issue 17: simulated records → OADEV at octave
//! τ → the CLI's identification (two rounds, the points' correlation in the χ²) → the truth
//! back inside the 95 % intervals.
//!
//! The coverage runs are long (≈ 10 min on 2 cores) and ignored by default:
//! `cargo test --release -p sagnac-tests --test closed_loop -- --ignored --nocapture`
//! (docs/identification.md §7 quotes its output).

use sagnac_cli::steps::noise::identify_theta;
use sagnac_runtime::analysis::{NoiseFit, Term, Theta};
use sagnac_runtime::scene::{Sample, SceneSim};
use sagnac_tests::root;

/// spec/vg910q.yaml at rest (`static_day`, optionally shortened) through the generic
/// simulator, read back in rad/s through the nominal scale factor as an engineer would.
fn vg910q_record(seed: Option<u64>, duration_s: Option<f64>) -> (Theta, [f64; 4]) {
    let checked = sagnac_compiler::compile_file(&root().join("spec/vg910q.yaml")).unwrap();
    let model = checked.ir.model();
    let scene = checked.ir.scene("static_day").unwrap();
    let mut sim = SceneSim::new(&model, &scene, seed, duration_s).unwrap();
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
    let theta = Theta::from_rate_scaled(&u, dt, 1.0 / model.scale_factor_v_per_rad_s).unwrap();
    let n = &model.noise;
    let truth = [
        n.quantization_rad,
        n.arw_rad_per_sqrt_s,
        n.bias_instability_rad_s,
        n.rrw_rad_per_s_sqrt_s,
    ];
    (theta, truth)
}

fn covers(t: &Term, truth: f64) -> bool {
    t.ci95.0 <= truth && truth <= t.ci95.1
}

fn report(fit: &NoiseFit, truth: &[f64; 4]) -> String {
    let terms = [fit.q, fit.n, fit.b, fit.k];
    let mut s = String::new();
    for ((name, t), want) in ["Q", "N", "B", "K"].iter().zip(terms).zip(truth) {
        s.push_str(&format!(
            "{name} {:.4e} [{:.4e}, {:.4e}] {:?} true {want:.4e}\n",
            t.value, t.ci95.0, t.ci95.1, t.status
        ));
    }
    for g in &fit.gm {
        s.push_str(&format!("GM σ {:.4e} Tc {:.4e}\n", g.sigma.value, g.tc));
    }
    s.push_str(&format!(
        "chi2_red {:.2} p {:.3}\n",
        fit.chi2_red, fit.p_value
    ));
    s
}

#[test]
fn static_day_identifies_the_spec_noise_terms() {
    let (theta, truth) = vg910q_record(None, None);
    let fit = identify_theta(&theta, 0).unwrap();
    let report = report(&fit, &truth);
    println!("{report}");
    let rel_n = fit.n.value / truth[1] - 1.0;
    // N is known to ≈ 0.3 % (1σ) from a day at 100 Hz: 2 % is > 6σ.
    assert!(
        rel_n.abs() < 0.02,
        "N off by {:.2} %\n{report}",
        rel_n * 100.0
    );
    for (name, term, want) in [
        ("Q", fit.q, truth[0]),
        ("B", fit.b, truth[2]),
        ("K", fit.k, truth[3]),
    ] {
        assert!(
            covers(&term, want),
            "{name} outside its 95 % interval\n{report}"
        );
    }
    assert!(fit.n.identified() && fit.b.identified());
}

/// Runs `f(seed)` for seeds 1..=count on both cores; results in seed order.
fn par_seeds<T: Send>(count: u64, f: impl Fn(u64) -> T + Sync) -> Vec<T> {
    let next = std::sync::atomic::AtomicU64::new(1);
    let out = std::sync::Mutex::new(Vec::new());
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| {
                loop {
                    let seed = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    if seed > count {
                        break;
                    }
                    let r = f(seed);
                    out.lock().unwrap().push((seed, r));
                }
            });
        }
    });
    let mut v = out.into_inner().unwrap();
    v.sort_by_key(|p| p.0);
    v.into_iter().map(|p| p.1).collect()
}

/// Coverage bounds of issue 17: 92–98 % of 200 seeds (the binomial SE at 95 % is 1.5 %).
/// Prints every term's coverage first, then fails naming those outside.
fn assert_coverage(rows: &[Vec<bool>], names: &[&str], what: &str) {
    let mut bad = Vec::new();
    for (j, name) in names.iter().enumerate() {
        let hits = rows.iter().filter(|r| r[j]).count();
        let frac = hits as f64 / rows.len() as f64;
        println!(
            "{what} {name}: {hits}/{} = {:.1} %",
            rows.len(),
            100.0 * frac
        );
        if !(0.92..=0.98).contains(&frac) {
            bad.push(format!("{name} {:.1} %", 100.0 * frac));
        }
    }
    assert!(bad.is_empty(), "{what}: coverage outside 92–98 %: {bad:?}");
}

#[test]
#[ignore = "coverage over 200 seeds, ≈ 5 min: see the module doc"]
fn coverage_vg910q_at_rest() {
    const SEEDS: u64 = 200;
    let rows = par_seeds(SEEDS, |seed| {
        let (theta, truth) = vg910q_record(Some(seed), Some(4.0 * 3600.0));
        let fit = identify_theta(&theta, 1).unwrap();
        [fit.q, fit.n, fit.b, fit.k]
            .iter()
            .zip(&truth)
            .map(|(t, w)| covers(t, *w))
            .collect::<Vec<bool>>()
    });
    assert_coverage(&rows, &["Q", "N", "B", "K"], "vg910q");
}

/// A MEMS-like gyro: white rate noise N, two Gauss–Markov terms and a rate random walk,
/// sampled at 100 Hz for 3 h (exact AR(1) steps; the random walk sampled, not averaged).
struct Mems {
    n: f64,
    gm: [(f64, f64); 2],
    k: f64,
}

const MEMS: Mems = Mems {
    n: 0.3 / 60.0 * std::f64::consts::PI / 180.0,
    gm: [
        (20.0 / 3600.0 * std::f64::consts::PI / 180.0, 5.0),
        (8.0 / 3600.0 * std::f64::consts::PI / 180.0, 300.0),
    ],
    k: 5.0 / 3600.0 / 60.0 * std::f64::consts::PI / 180.0,
};

/// SplitMix64 uniforms and Box–Muller normals: enough for a test, no dependency.
struct Rng(u64);
impl Rng {
    fn u(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn normal(&mut self) -> f64 {
        let u1 = self.u().max(1e-300);
        (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * self.u()).cos()
    }
}

fn mems_record(seed: u64) -> Theta {
    let (dt, len) = (0.01, 1_080_000usize);
    let mut rng = Rng(seed.wrapping_mul(0x2545_F491_4F6C_DD1D));
    let mut z = || rng.normal();
    let phis: Vec<f64> = MEMS.gm.iter().map(|g| (-dt / g.1).exp()).collect();
    let mut g: Vec<f64> = MEMS.gm.iter().map(|g| g.0 * z()).collect();
    let mut b = 0.0;
    let y: Vec<f64> = (0..len)
        .map(|_| {
            let mut v = MEMS.n / dt.sqrt() * z() + b;
            for i in 0..2 {
                v += g[i];
                g[i] = phis[i] * g[i] + MEMS.gm[i].0 * (1.0 - phis[i] * phis[i]).sqrt() * z();
            }
            b += MEMS.k * dt.sqrt() * z();
            v
        })
        .collect();
    Theta::from_rate(&y, dt).unwrap()
}

#[test]
#[ignore = "coverage over 200 seeds, ≈ 5 min: see the module doc"]
fn coverage_mems_two_gauss_markov() {
    const SEEDS: u64 = 200;
    let rows = par_seeds(SEEDS, |seed| {
        let fit = identify_theta(&mems_record(seed), 1).unwrap();
        let mut hit = vec![covers(&fit.n, MEMS.n), covers(&fit.k, MEMS.k)];
        // Each true GM term against the fitted GM term of nearest Tc (when there is one).
        for &(sigma, tc) in &MEMS.gm {
            let near = fit
                .gm
                .iter()
                .min_by(|a, b| (a.tc / tc).ln().abs().total_cmp(&(b.tc / tc).ln().abs()));
            let (s_ok, t_ok) = near.map_or((false, false), |g| {
                (
                    covers(&g.sigma, sigma),
                    g.tc_ci95.0 <= tc && tc <= g.tc_ci95.1,
                )
            });
            hit.push(s_ok);
            hit.push(t_ok);
        }
        hit
    });
    assert_coverage(
        &rows,
        &["N", "K", "GM1 σ", "GM1 Tc", "GM2 σ", "GM2 Tc"],
        "mems",
    );
}
