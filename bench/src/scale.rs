//! (6) Scaling: simulate (1 kHz, VG910Q at rest), then all-octave OADEV with confidence
//! intervals and identification, streaming the simulator into θ so only θ (8 B/sample) is held.
//! `scale LABEL [pruned|gen|batch1|batch2] [REPS]` prints one Markdown row (bench/run.sh adds
//! peak memory and process CPU from `/usr/bin/time -v`). Each rep also times the floor — the
//! same number of samples' normals (one per sample) drawn once in a bare loop — right after the
//! run, so the ratio is taken side by side under the same load.

use std::time::Instant;

use sagnac_compiler::plan::{BudgetSpec, Plan, plan};
use sagnac_runtime::analysis::{
    AllanOptions, AllanPoint, Kind, NoiseFit, ThetaBuilder, allan, fit_points, identify,
};
use sagnac_runtime::model::{AmbientProfile, RateProfile, Scene};
use sagnac_runtime::scene::{Sample, SceneSim};

use std::hint::black_box;

use sagnac_runtime::stream::{Stream, TermId};

use crate::scenes::SCALE;
use crate::sim::load;
use crate::timing::{g3, median};

const CHUNK: usize = 1 << 16;

/// The scaling scene as build.rs generates it.
fn scene(label: &str, hours: f64) -> Scene {
    Scene {
        name: format!("scale_{label}"),
        sample_rate_hz: 1000.0,
        duration_s: hours * 3600.0,
        rate: RateProfile::Static,
        ambient: AmbientProfile {
            t_s: vec![0.0],
            temp_k: vec![293.15],
        },
        seed: 1,
    }
}

/// Wall time of drawing `n` unit normals once from one stream, summed (the floor).
fn floor_wall(n: u64) -> f64 {
    let mut s = Stream::new(1, TermId::User(0));
    let t0 = Instant::now();
    let mut acc = 0.0;
    for _ in 0..n {
        acc += s.normal();
    }
    black_box(acc);
    t0.elapsed().as_secs_f64()
}

/// `scale LABEL [pruned|gen|batch1|batch2] [REPS]`: median stage times of REPS runs (default 1).
pub fn run(args: &[String]) -> Result<(), String> {
    let label = args
        .first()
        .ok_or("usage: sagnac-bench scale LABEL [pruned|gen|batch1|batch2] [REPS]")?;
    let variant = args.get(1).map_or("pruned", String::as_str);
    let reps: usize = match args.get(2) {
        Some(r) => r.parse().map_err(|e| format!("REPS: {e}"))?,
        None => 1,
    };
    let mut times = [vec![], vec![], vec![], vec![], vec![], vec![]];
    let mut last = String::new();
    for _ in 0..reps.max(1) {
        let (t, n, row) = once(label, variant)?;
        let floor = floor_wall(n);
        let total: f64 = t.iter().sum();
        for (v, x) in times
            .iter_mut()
            .zip([t[0], t[1], t[2], total, floor, total / floor])
        {
            v.push(x);
        }
        last = row;
    }
    let [a, b, c, total, floor, ratio] = times.map(|mut v| median(&mut v));
    println!(
        "| {label} | {variant} | {last} | {} | {} | {} | {} | {} | {} | {} |",
        reps.max(1),
        g3(a),
        g3(b),
        g3(c),
        g3(total),
        g3(floor),
        g3(ratio)
    );
    Ok(())
}

/// Q [arcsec], N [deg/√h], B [deg/h], K [deg/h/√h] of a fit in rad-based SI.
fn identified(fit: &NoiseFit) -> String {
    let c = [fit.q.value, fit.n.value, fit.b.value, fit.k.value];
    let deg = 180.0 / std::f64::consts::PI;
    format!(
        "Q {} arcsec, N {} deg/√h, B {} deg/h, K {} deg/h/√h",
        g3(c[0] * deg * 3600.0),
        g3(c[1] * deg * 60.0),
        g3(c[2] * deg * 3600.0),
        g3(c[3] * deg * 3600.0 * 60.0)
    )
}

/// The measured points against the full model's OADEV in theory: the largest |σ̂/σ_F − 1|
/// among the points whose 1σ interval is within ±2 % (longer τ scatter more than the
/// budget), the longest such τ, and how many of all points miss σ_F by more than their 1σ
/// interval.
fn against_theory(p: &Plan, pts: &[AllanPoint], dt: f64) -> (f64, f64, usize) {
    let theory = |m: usize| -> f64 {
        p.terms
            .iter()
            .filter_map(|t| t.stat)
            .map(|s| s.avar(m as u64, dt))
            .sum::<f64>()
            .sqrt()
    };
    let (mut worst, mut tau_max, mut outside) = (0.0f64, 0.0f64, 0);
    for q in pts {
        let sf = theory(q.m);
        if q.dev_hi < sf || q.dev_lo > sf {
            outside += 1;
        }
        if (q.dev_hi - q.dev_lo) / (2.0 * q.dev) <= 0.02 {
            worst = worst.max((q.dev / sf - 1.0).abs());
            tau_max = tau_max.max(q.tau);
        }
    }
    (worst, tau_max, outside)
}

/// One run: stage wall times (simulate+θ, OADEV with CIs, identify), samples, the row's middle.
fn once(label: &str, variant: &str) -> Result<([f64; 3], u64, String), String> {
    let sb = SCALE
        .iter()
        .find(|s| s.label == label)
        .ok_or_else(|| format!("no scaling scene {label}"))?;
    let (model, _) = load("spec/vg910q.yaml", "static_day")?;
    let sc = scene(sb.label, sb.hours);
    let p = plan(&model, &sc, BudgetSpec::default())?;
    let dt = 1e-3;
    let n = (sb.hours * 3600.0 * 1000.0).round() as u64;
    let s0 = model.scale_factor_v_per_rad_s;

    let t0 = Instant::now();
    let mut builder: Option<ThetaBuilder> = None;
    let mut fail = None;
    let mut sink = |chunk: &[f64]| {
        let b = builder.get_or_insert_with(|| {
            // Offset: the mean of the first chunk (any constant near the mean keeps θ small).
            let off = chunk.iter().sum::<f64>() / chunk.len() as f64;
            ThetaBuilder::f64(off, dt, 1.0 / s0, n as usize).expect("valid θ builder")
        });
        for &u in chunk {
            if let Err(e) = b.push(u) {
                fail.get_or_insert(e.to_string());
            }
        }
    };
    match variant {
        "pruned" => (sb.pruned)(sc.seed, n, &mut sink),
        "gen" => (sb.generated)(sc.seed, n, &mut sink),
        "batch1" | "batch2" => {
            let threads = if variant == "batch2" { 2 } else { 1 };
            let mut s = SceneSim::new(&p.pruned, &sc, None, None).map_err(|e| e.to_string())?;
            let mut buf = vec![Sample::default(); CHUNK];
            let mut u = vec![0.0; CHUNK];
            loop {
                let k = s.fill_parallel(&mut buf, threads);
                if k == 0 {
                    break;
                }
                for (o, x) in u.iter_mut().zip(&buf[..k]) {
                    *o = x.u_v;
                }
                sink(&u[..k]);
            }
        }
        v => return Err(format!("unknown variant {v}")),
    }
    if let Some(e) = fail {
        return Err(e);
    }
    let theta = builder
        .ok_or("no samples")?
        .finish()
        .map_err(|e| e.to_string())?;
    let t_sim = t0.elapsed().as_secs_f64();

    let t1 = Instant::now();
    let opts = AllanOptions {
        threads: 2,
        ..AllanOptions::default()
    };
    let pts = allan(&theta, &opts).map_err(|e| e.to_string())?;
    let t_allan = t1.elapsed().as_secs_f64();

    let t2 = Instant::now();
    let fit = identify(&fit_points(&pts, n as usize), Kind::Oadev).map_err(|e| e.to_string())?;
    let t_id = t2.elapsed().as_secs_f64();

    let ident = identified(&fit);
    let draws = match variant {
        "gen" => sagnac_compiler::plan::draws(&model),
        _ => p.draws.1,
    };
    let (worst, tau_max, outside) = against_theory(&p, &pts, dt);
    let change = match variant {
        "gen" => "—".to_string(),
        _ => format!("{} %", g3(100.0 * p.max_curve_err().0)),
    };
    Ok((
        [t_sim, t_allan, t_id],
        n,
        format!(
            "{n} | {} | {} | {ident} | {change} | {} % (τ ≤ {} s); {outside}/{} outside 1σ",
            g3(draws),
            pts.len(),
            g3(100.0 * worst),
            g3(tau_max),
            pts.len()
        ),
    ))
}
