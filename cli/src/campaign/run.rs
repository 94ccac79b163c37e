//! One run of a campaign: simulate unit `u`'s power-on `k`, compensate it, reduce it to a
//! [`Row`]. Serial inside (the campaign is parallel across runs).

use sagnac_runtime::analysis::{Kind, Theta, deviations_strided};
use sagnac_runtime::compensator::Flags;
use sagnac_runtime::scene::{Sample, SceneSim};
use sagnac_runtime::sim::fleet::{draw_unit, run_seed};

use super::Setup;

/// Samples simulated per chunk (bounded memory whatever the duration).
const CHUNK: usize = 4096;

/// Overlapping-ADEV samples per τ (math-reference §2.3: ≥ 98.5 % of the full EDF).
const OADEV_PER_TAU: usize = 8;

/// One run's numbers, SI (rad, rad/s, relative). Every value is finite.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Row {
    /// Unit index, 0-based.
    pub unit: u64,
    /// Run (power-on) index within the unit, 0-based.
    pub run: u64,
    /// The run's seed, `fleet::run_seed(seed, unit, run)`: replays the run alone.
    pub run_seed: u64,
    /// The turn-on bias drawn, rad/s.
    pub bias_turn_on: f64,
    /// The turn-on scale-factor error drawn, relative.
    pub sf_turn_on: f64,
    /// θ(t) = ∫(ω′ − ω) dt at each `at` time, rad.
    pub theta: Vec<f64>,
    /// Mean of the compensated rate error over the run, rad/s.
    pub err_mean: f64,
    /// RMS of the compensated rate error, rad/s.
    pub err_rms: f64,
    /// OADEV of the compensated rate error at each τ, rad/s.
    pub oadev: Vec<f64>,
    /// Samples flagged: out of range, saturated, S′ guard, Ṫ warm-up.
    pub flags: [u64; 4],
    /// θ on the band grid ([`super::Setup::band_times`]), rad (for the percentile bands).
    pub band: Vec<f64>,
}

/// Where a θ mark goes.
#[derive(Clone, Copy)]
enum Slot {
    At(usize),
    Band(usize),
}

const FLAG_BITS: [Flags; 4] = [
    Flags::OUT_OF_RANGE,
    Flags::SATURATED,
    Flags::SF_GUARD,
    Flags::TDOT_WARMUP,
];

/// Run `run` of unit `unit`.
pub fn run_one(setup: &Setup, unit: u64, run: u64) -> Result<Row, String> {
    let id = &setup.identity;
    let model = draw_unit(&setup.nominal, &setup.spread, id.seed, unit);
    let seed = run_seed(id.seed, unit, run);
    let mut sim = SceneSim::new(&model, &setup.scene, Some(seed), Some(id.duration_s))
        .map_err(|e| format!("unit {unit} run {run}: {e}"))?;
    let dt = sim.dt();
    let mut comp =
        crate::steps::compensation::compensator(&setup.compensator, dt, id.tdot_window_s)?;
    let len = sim.len() as usize;
    let (bias_turn_on, sf_turn_on) = sim.simulator().turn_on();

    // Where θ is read: θ after n samples is Σ_{k<n} e_k·dt, at t = n·dt. Marks sorted by n,
    // each naming its slot (an `at` time or a band point), consumed in order.
    let at = id.at_s.iter().map(|&t| setup.samples_at(t));
    let band = setup.band_times().into_iter().map(|t| setup.samples_at(t));
    let mut marks: Vec<(usize, Slot)> = at
        .enumerate()
        .map(|(j, n)| (n, Slot::At(j)))
        .chain(band.enumerate().map(|(j, n)| (n, Slot::Band(j))))
        .collect();
    marks.sort_by_key(|m| m.0);
    let mut theta = vec![0.0; id.at_s.len()];
    let mut band = vec![0.0; super::BAND_POINTS];
    let mut next = 0;
    let mut record = |n: usize, acc: f64, next: &mut usize| {
        while let Some(&(k, slot)) = marks.get(*next).filter(|m| m.0 == n) {
            debug_assert_eq!(k, n);
            match slot {
                Slot::At(j) => theta[j] = acc,
                Slot::Band(j) => band[j] = acc,
            }
            *next += 1;
        }
    };
    let mut err = Vec::with_capacity(if id.taus_s.is_empty() { 0 } else { len });
    let (mut sum, mut sum2, mut acc) = (0.0f64, 0.0f64, 0.0f64);
    let mut flags = [0u64; 4];
    let mut buf = vec![Sample::default(); CHUNK];
    let mut n = 0usize;
    record(0, 0.0, &mut next);
    loop {
        let got = sim.fill(&mut buf);
        if got == 0 {
            break;
        }
        for s in &buf[..got] {
            let est = comp.compensate(s.u_v, s.temp_gyro_k);
            for (c, f) in flags.iter_mut().zip(FLAG_BITS) {
                *c += u64::from(est.flags.contains(f));
            }
            let e = est.rate_rad_s - s.rate_true_rad_s;
            sum += e;
            sum2 += e * e;
            acc += e * dt;
            n += 1;
            record(n, acc, &mut next);
            if !id.taus_s.is_empty() {
                err.push(e);
            }
        }
    }
    let nf = n as f64;
    let oadev = if id.taus_s.is_empty() {
        Vec::new()
    } else {
        let th = Theta::from_rate(&err, dt).map_err(|e| format!("unit {unit} run {run}: {e}"))?;
        let ms: Vec<usize> = id
            .taus_s
            .iter()
            .map(|&t| (t / dt).round() as usize)
            .collect();
        deviations_strided(&th, Kind::Oadev, &ms, 1, OADEV_PER_TAU)
            .map_err(|e| format!("unit {unit} run {run}: {e}"))?
            .iter()
            .map(|p| p.var.sqrt())
            .collect()
    };
    let row = Row {
        unit,
        run,
        run_seed: seed,
        bias_turn_on,
        sf_turn_on,
        theta,
        err_mean: sum / nf,
        err_rms: (sum2 / nf).sqrt(),
        oadev,
        flags,
        band,
    };
    let finite = [row.err_mean, row.err_rms, bias_turn_on, sf_turn_on]
        .iter()
        .chain(&row.theta)
        .chain(&row.oadev)
        .chain(&row.band)
        .all(|v| v.is_finite());
    if !finite {
        return Err(format!(
            "unit {unit} run {run}: the compensated error is not finite (a saturated or diverging run)"
        ));
    }
    Ok(row)
}
