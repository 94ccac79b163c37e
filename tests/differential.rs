//! Same arithmetic (issue 4, item 2): the generated simulators and compensators against the
//! runtime's generic model, bit for bit (`f64::to_bits`), for every example spec and each of
//! its scenes over at least 1e6 samples, and the scene-less API driven by the same inputs.
//! Also the f32 compensator's error against the f64 one, bounded from f32 rounding.
//!
//! The modules come from `sagnac::gyro!`, exactly as a downstream crate gets them.

sagnac::gyro!("../spec/minimal.yaml", name = minimal_free);
sagnac::gyro!("../spec/vg910q.yaml", name = vg910q_free);
sagnac::gyro!("../spec/full.yaml", name = full_free);
sagnac::gyro!("../spec/minimal.yaml", scene = "rest", name = minimal_rest);
sagnac::gyro!(
    "../spec/vg910q.yaml",
    scene = "static_day",
    name = vg910q_static_day
);
sagnac::gyro!(
    "../spec/vg910q.yaml",
    scene = "thermal_chamber",
    name = vg910q_thermal_chamber
);
sagnac::gyro!(
    "../spec/vg910q.yaml",
    scene = "ins_flight",
    name = vg910q_ins_flight
);
sagnac::gyro!("../spec/full.yaml", scene = "at_rest", name = full_at_rest);
sagnac::gyro!("../spec/full.yaml", scene = "spin", name = full_spin);
sagnac::gyro!(
    "../spec/full.yaml",
    scene = "spin_map",
    name = full_spin_map
);
sagnac::gyro!(
    "../spec/full.yaml",
    scene = "table_steps",
    name = full_table_steps
);
sagnac::gyro!(
    "../spec/full.yaml",
    scene = "manoeuvre",
    name = full_manoeuvre
);
sagnac::gyro!(
    "../spec/full.yaml",
    scene = "recorded",
    name = full_recorded
);
sagnac::gyro!("../spec/vg910q.yaml", name = vg910q_f32, float = f32);
// The digital gyros (issue 11): a decimated rate register and a Δθ register.
sagnac::gyro!("../spec/adis16405.yaml", name = adis16405_free);
sagnac::gyro!("../spec/kvh_dsp1750.yaml", name = dsp_1750_free);
sagnac::gyro!(
    "../spec/adis16405.yaml",
    scene = "rest",
    name = adis16405_rest
);
sagnac::gyro!(
    "../spec/adis16405.yaml",
    scene = "table",
    name = adis16405_table
);
sagnac::gyro!(
    "../spec/kvh_dsp1750.yaml",
    scene = "rest",
    name = dsp_1750_rest
);
sagnac::gyro!(
    "../spec/kvh_dsp1750.yaml",
    scene = "table",
    name = dsp_1750_table
);
sagnac::gyro!("../spec/adis16405.yaml", name = adis16405_f32, float = f32);
sagnac::gyro!("../spec/kvh_dsp1750.yaml", name = dsp_1750_f32, float = f32);

use sagnac_runtime::compensator::{Compensator, Flags};
use sagnac_runtime::model::{GyroModel, Scene};
use sagnac_runtime::scene::SceneSim;
use sagnac_runtime::simulator::Simulator;

/// Samples per differential case (the brief asks for at least 1e6).
const N: u64 = 1_000_000;

fn load(spec: &str) -> sagnac_compiler::Checked {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../spec")
        .join(spec);
    sagnac_compiler::compile_file(&path).unwrap_or_else(|d| panic!("{}", d.render_plain()))
}

fn model_scene(spec: &str, scene: &str) -> (GyroModel, Scene) {
    let c = load(spec);
    (c.ir.model(), c.ir.scene(scene).unwrap())
}

fn same(what: &str, k: u64, a: f64, b: f64) {
    assert!(
        a.to_bits() == b.to_bits(),
        "{what} differs at sample {k}: generic {a:e}, generated {b:e}"
    );
}

/// Generated scene simulator vs the runtime's scene driver over max(N, scene) samples.
macro_rules! scene_case {
    ($m:ident, $spec:expr, $scene:expr) => {{
        let (model, scene) = model_scene($spec, $scene);
        let seed = 0x5eed_u64;
        let full = SceneSim::new(&model, &scene, None, None).unwrap();
        assert_eq!($m::SAMPLES, full.len());
        assert_eq!($m::DT_S.to_bits(), full.dt().to_bits());
        // Past the scene's end both hold the profiles; run at least N samples.
        let n = N.max(full.len());
        let duration = n as f64 / scene.sample_rate_hz;
        let mut generic = SceneSim::new(&model, &scene, Some(seed), Some(duration)).unwrap();
        let n = generic.len();
        assert!(n >= N, "{n}");
        let mut generated = $m::Simulator::new(seed);
        for k in 0..n {
            let a = generic.next().unwrap();
            let b = generated.next_sample();
            same("t", k, a.t_s, b.t_s);
            same("rate", k, a.rate_true_rad_s, b.rate_true_rad_s);
            same("ambient", k, a.temp_ambient_k, b.temp_ambient_k);
            same("gyro temperature", k, a.temp_gyro_k, b.temp_gyro_k);
            same("u", k, a.u_v, b.u_v);
            assert_eq!(a.saturated, b.saturated, "saturation flag at {k}");
        }
        // The scene's own seed, through Default and the iterator.
        let generic = SceneSim::new(&model, &scene, None, None).unwrap();
        for (k, (a, b)) in generic.zip($m::Simulator::default()).take(1000).enumerate() {
            same("u (scene seed)", k as u64, a.u_v, b.u_v);
        }
        n
    }};
}

/// Inputs that exercise every branch: rate sweeps through ± the range (saturation), a
/// temperature that ramps and oscillates over and beyond the calibrated range.
fn inputs(k: u64, dt: f64, range: f64) -> (f64, f64) {
    let t = k as f64 * dt;
    let w = 1.2 * range * (2.0 * std::f64::consts::PI * 0.01 * t).sin();
    let te = 298.15 + 60.0 * (2.0 * std::f64::consts::PI * t / 500.0).sin() + 0.01 * t;
    (w, te)
}

/// Generated scene-less simulator and compensator vs the generic ones on the same inputs.
macro_rules! free_case {
    ($m:ident, $spec:expr, $dt:expr) => {{
        let model = load($spec).ir.model();
        let dt: f64 = $dt;
        let seed = 42;
        let mut generic = Simulator::new(&model, seed, dt).unwrap();
        let mut generated = $m::Simulator::new(seed, dt);
        let mut comp_g = Compensator::from_model(&model, dt).unwrap();
        let mut comp_c = $m::Compensator::new(dt);
        let th = model.thermal.as_ref();
        let has_tdot = th.is_some_and(|t| t.bias_tdot.iter().chain(&t.sf_tdot).any(|&c| c != 0.0));
        let mask = if has_tdot {
            0xff
        } else {
            !Flags::TDOT_WARMUP.0
        };
        assert_eq!(generated.turn_on(), generic.turn_on());
        // Half per sample, half in batches of uneven size.
        let half = N / 2;
        for k in 0..half {
            let (w, te) = inputs(k, dt, model.range_rad_s);
            let a = generic.step(w, te);
            let b = generated.step(w, te);
            same("u", k, a.u_v, b.u_v);
            same("T", k, a.temp_gyro_k, b.temp_gyro_k);
            same("Tdot", k, a.tdot_k_s, b.tdot_k_s);
            assert_eq!(a.saturated, b.saturated, "saturation at {k}");
            let ea = comp_g.compensate(a.u_v, a.temp_gyro_k);
            let eb = comp_c.compensate(b.u_v, b.temp_gyro_k);
            same("compensated rate", k, ea.rate_rad_s, eb.rate_rad_s);
            assert_eq!(ea.flags.0 & mask, eb.flags.0 & mask, "flags at {k}");
        }
        let mut k = half;
        let mut chunk = 1usize;
        while k < N {
            let len = chunk.min((N - k) as usize);
            let (ws, ts): (Vec<f64>, Vec<f64>) = (k..k + len as u64)
                .map(|j| inputs(j, dt, model.range_rad_s))
                .unzip();
            let mut out = vec![$m::Output::default(); len];
            generated.fill(&ws, &ts, &mut out).unwrap();
            for (i, o) in out.iter().enumerate() {
                let a = generic.step(ws[i], ts[i]);
                same("u (batch)", k + i as u64, a.u_v, o.u_v);
                same("T (batch)", k + i as u64, a.temp_gyro_k, o.temp_gyro_k);
                assert_eq!(a.saturated, o.saturated);
            }
            k += len as u64;
            chunk = chunk * 3 + 1;
        }
        assert!(generated.fill(&[0.0], &[], &mut []).is_err());
    }};
}

#[test]
fn minimal_free() {
    free_case!(minimal_free, "minimal.yaml", 1e-3);
}
#[test]
fn vg910q_free() {
    free_case!(vg910q_free, "vg910q.yaml", 1e-3);
}
#[test]
fn full_free() {
    free_case!(full_free, "full.yaml", 5e-4);
}

#[test]
fn adis16405_free() {
    free_case!(adis16405_free, "adis16405.yaml", 1.0 / 409.6);
}
#[test]
fn dsp_1750_free() {
    free_case!(dsp_1750_free, "kvh_dsp1750.yaml", 1e-3);
}
#[test]
fn adis16405_rest() {
    scene_case!(adis16405_rest, "adis16405.yaml", "rest");
}
#[test]
fn adis16405_table() {
    scene_case!(adis16405_table, "adis16405.yaml", "table");
}
#[test]
fn dsp_1750_rest() {
    scene_case!(dsp_1750_rest, "kvh_dsp1750.yaml", "rest");
}
#[test]
fn dsp_1750_table() {
    scene_case!(dsp_1750_table, "kvh_dsp1750.yaml", "table");
}

#[test]
fn minimal_rest() {
    scene_case!(minimal_rest, "minimal.yaml", "rest");
}
#[test]
fn vg910q_static_day() {
    scene_case!(vg910q_static_day, "vg910q.yaml", "static_day");
}
#[test]
fn vg910q_thermal_chamber() {
    scene_case!(vg910q_thermal_chamber, "vg910q.yaml", "thermal_chamber");
}
#[test]
fn vg910q_ins_flight() {
    scene_case!(vg910q_ins_flight, "vg910q.yaml", "ins_flight");
}
#[test]
fn full_at_rest() {
    scene_case!(full_at_rest, "full.yaml", "at_rest");
}
#[test]
fn full_spin() {
    scene_case!(full_spin, "full.yaml", "spin");
}
#[test]
fn full_spin_map() {
    scene_case!(full_spin_map, "full.yaml", "spin_map");
}
#[test]
fn full_table_steps() {
    scene_case!(full_table_steps, "full.yaml", "table_steps");
}
#[test]
fn full_manoeuvre() {
    scene_case!(full_manoeuvre, "full.yaml", "manoeuvre");
}
#[test]
fn full_recorded() {
    scene_case!(full_recorded, "full.yaml", "recorded");
}

/// Unit roundoff of f32.
const EPS32: f64 = f32::EPSILON as f64 / 2.0;

/// The f32 compensator against the f64 one over the VG910Q thermal-chamber scene (rates to
/// ±150 deg/s, −40 … 60 °C soaks and ±1, ±2 K/min ramps, 12 h at 10 Hz).
///
/// Bound (deterministic, from f32 rounding; compared against the f64 compensator fed with the
/// same f32-rounded inputs, so only the arithmetic differs). ω′ = (u − S0·b)/S with b, S cubic
/// Horner polynomials: Horner of degree 3 errs by ≤ 6ε·Σ|c_i||x|^i, the product S of three
/// factors by ≤ 5ε, the subtraction, product S0·b and the division by ≤ 3ε, rounding the
/// constants by ≤ ε each: ≈ 15ε relative in |ω| + |b|; we allow 32ε. dT = T − T_ref in f32
/// carries an absolute error ≤ 2ε·T (T_ref rounded, then the subtraction), which moves b by
/// |db/dT|·2ε·T_max (the SF moves by 50 ppm/K · 4e-5 K ≈ 2e-9 relative, inside 32ε).
#[test]
fn f32_compensator_error_is_within_rounding_bound() {
    let model = load("vg910q.yaml").ir.model();
    let th = model.thermal.as_ref().unwrap();
    let (lo, hi) = th.calibrated_k;
    let poly = |c: &[f64], x: f64| c.iter().rev().fold(0.0, |a, &ci| a * x + ci);
    let dpoly = |c: &[f64], x: f64| (c[1] + 2.0 * c[2] * x + 3.0 * c[3] * x * x).abs();
    // |b| and |db/dT| over the calibrated range (a cubic: a fine grid is its maximum to 1e-6),
    // with |Ṫ| ≤ 0.1 K/s (the scene ramps at 2 K/min = 0.033 K/s at most).
    let grid = (0..=10_000).map(|i| lo + (hi - lo) * i as f64 / 10_000.0 - th.t_ref_k);
    let (b_max, dbdt_max) = grid.fold((0.0f64, 0.0f64), |(b, d), x| {
        (
            b.max(poly(&th.bias_t, x).abs()),
            d.max(dpoly(&th.bias_t, x)),
        )
    });
    let b_max = b_max + th.bias_tdot[1].abs() * 0.1;
    let t_max = hi;

    let dt = vg910q_thermal_chamber::DT_S;
    let mut exact = vg910q_free::Compensator::new(dt);
    let mut rounded = vg910q_free::Compensator::new(dt);
    let mut single = vg910q_f32::Compensator::new(dt);
    let (mut max_arith, mut max_total, mut sum2_total, mut n) = (0.0f64, 0.0f64, 0.0f64, 0u64);
    let mut flag_mismatch = 0u64;
    for s in vg910q_thermal_chamber::Simulator::new(7) {
        let (u, t) = (s.u_v as f32, s.temp_gyro_k as f32);
        let e = exact.compensate(s.u_v, s.temp_gyro_k);
        let r = rounded.compensate(f64::from(u), f64::from(t));
        let f = single.compensate(u, t);
        let arith = (f64::from(f.rate_rad_s) - r.rate_rad_s).abs();
        let tol = 32.0 * EPS32 * (r.rate_rad_s.abs() + b_max) + 2.0 * EPS32 * t_max * dbdt_max;
        assert!(
            arith <= tol,
            "f32 error {arith:e} rad/s > bound {tol:e} at t = {} s",
            s.t_s
        );
        // Flags agree except where T or |u| sits within f32 rounding of a limit (a clamped
        // sample is exactly at ±U_MAX_V).
        if f.flags != r.flags {
            let diff = sagnac::runtime::Flags(f.flags.0 ^ r.flags.0);
            let edge_t = (f64::from(t) - lo).abs().min((f64::from(t) - hi).abs());
            let edge_u = (f64::from(u).abs() - vg910q_free::U_MAX_V).abs();
            let near =
                |flag, gap: f64, limit: f64| !diff.contains(flag) || gap <= 2.0 * EPS32 * limit;
            assert!(
                near(sagnac::runtime::Flags::OUT_OF_RANGE, edge_t, hi)
                    && near(
                        sagnac::runtime::Flags::SATURATED,
                        edge_u,
                        vg910q_free::U_MAX_V
                    )
                    && !diff.contains(sagnac::runtime::Flags::SF_GUARD)
                    && !diff.contains(sagnac::runtime::Flags::TDOT_WARMUP),
                "flags {:?} vs {:?} at T = {t}, u = {u}",
                f.flags,
                r.flags
            );
            flag_mismatch += 1;
        }
        let total = (f64::from(f.rate_rad_s) - e.rate_rad_s).abs();
        max_arith = max_arith.max(arith);
        max_total = max_total.max(total);
        sum2_total += total * total;
        n += 1;
    }
    assert_eq!(n, vg910q_thermal_chamber::SAMPLES);
    let dph = 180.0 / std::f64::consts::PI * 3600.0;
    eprintln!(
        "f32 vs f64 compensator over {n} samples: arithmetic max {:.3e} deg/h; with input \
         rounding max {:.3e} deg/h, rms {:.3e} deg/h; flag mismatches at range edges {flag_mismatch}",
        max_arith * dph,
        max_total * dph,
        (sum2_total / n as f64).sqrt() * dph
    );
}

/// The f32 compensators of the digital gyros against their f64 ones. The counts are whole
/// numbers below 2^24 (exact in f32); ω′ = c/S0 (rate) or (c/dt)/S0 (Δθ) rounds S0 and dt
/// once each and each operation once: ≤ 4ε relative (ε the f32 unit roundoff), flags equal.
#[test]
fn f32_digital_compensators_are_within_rounding() {
    macro_rules! case {
        ($f64:ident, $f32:ident, $spec:expr, $dt:expr) => {{
            let model = load($spec).ir.model();
            let dt: f64 = $dt;
            let mut sim = Simulator::new(&model, 3, dt).unwrap();
            let (mut a, mut b) = ($f64::Compensator::new(dt), $f32::Compensator::new(dt));
            for k in 0..200_000u64 {
                let (w, _) = inputs(k, dt, model.range_rad_s);
                let c = sim.step(w, 298.15).u_v;
                assert!(c.abs() < 16_777_216.0 && c == (c as f32) as f64);
                let (ea, eb) = (a.compensate(c, 298.15), b.compensate(c as f32, 298.15));
                let err = (f64::from(eb.rate_rad_s) - ea.rate_rad_s).abs();
                assert!(
                    err <= 4.0 * EPS32 * ea.rate_rad_s.abs(),
                    "{} at {k}: {err:e}",
                    $spec
                );
                assert_eq!(ea.flags, eb.flags, "{} flags at {k}", $spec);
            }
        }};
    }
    case!(adis16405_free, adis16405_f32, "adis16405.yaml", 1.0 / 409.6);
    case!(dsp_1750_free, dsp_1750_f32, "kvh_dsp1750.yaml", 1e-3);
}
