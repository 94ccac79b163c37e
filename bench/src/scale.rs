//! (6) Scaling: simulate (1 kHz, VG910Q at rest), then all-octave OADEV with confidence
//! intervals and identification, streaming the simulator into θ so only θ (8 B/sample) is held.
//! `scale LABEL [gen|generic2]` prints one Markdown row (bench/run.sh adds wall time and peak
//! memory from `/usr/bin/time -v`).

use std::time::Instant;

use sagnac_compiler::plan::{BudgetSpec, plan};
use sagnac_runtime::analysis::{AllanOptions, Kind, ThetaBuilder, allan, fit_points, identify};
use sagnac_runtime::model::{AmbientProfile, RateProfile, Scene};
use sagnac_runtime::scene::{Sample, SceneSim};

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

/// `scale LABEL [pruned|gen|generic2] [REPS]`: median stage times of REPS runs (default 1).
pub fn run(args: &[String]) -> Result<(), String> {
    let label = args
        .first()
        .ok_or("usage: sagnac-bench scale LABEL [pruned|gen|generic2] [REPS]")?;
    let variant = args.get(1).map_or("pruned", String::as_str);
    let reps: usize = match args.get(2) {
        Some(r) => r.parse().map_err(|e| format!("REPS: {e}"))?,
        None => 1,
    };
    let mut times = [vec![], vec![], vec![]];
    let mut last = String::new();
    for _ in 0..reps.max(1) {
        let (t, row) = once(label, variant)?;
        for (v, x) in times.iter_mut().zip(t) {
            v.push(x);
        }
        last = row;
    }
    let [a, b, c] = times.map(|mut v| median(&mut v));
    println!(
        "| {label} | {variant} | {last} | {} | {} | {} | {} | {} |",
        reps.max(1),
        g3(a),
        g3(b),
        g3(c),
        g3(a + b + c)
    );
    Ok(())
}

/// One run: stage wall times (simulate+θ, OADEV with CIs, identify) and the row's middle.
fn once(label: &str, variant: &str) -> Result<([f64; 3], String), String> {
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
        "generic2" => {
            let mut s = SceneSim::new(&p.pruned, &sc, None, None).map_err(|e| e.to_string())?;
            let mut buf = vec![Sample::default(); CHUNK];
            let mut u = vec![0.0; CHUNK];
            loop {
                let k = s.fill_parallel(&mut buf, 2);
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

    let c = [fit.q.value, fit.n.value, fit.b.value, fit.k.value];
    // Q [arcsec], N [deg/√h], B [deg/h], K [deg/h/√h] from rad-based SI.
    let deg = 180.0 / std::f64::consts::PI;
    let ident = format!(
        "Q {} arcsec, N {} deg/√h, B {} deg/h, K {} deg/h/√h",
        g3(c[0] * deg * 3600.0),
        g3(c[1] * deg * 60.0),
        g3(c[2] * deg * 3600.0),
        g3(c[3] * deg * 3600.0 * 60.0)
    );
    let draws = match variant {
        "gen" => sagnac_compiler::plan::draws(&model),
        _ => p.draws.1,
    };
    Ok((
        [t_sim, t_allan, t_id],
        format!("{n} | {draws} | {} | {ident}", pts.len()),
    ))
}
