//! The engine against closed forms, and the shard/merge contract.

use sagnac_runtime::analysis::chi2_quantile;
use sagnac_runtime::model::{
    AmbientProfile, BiGenerator, GyroModel, Noise, OutputChain, RateProfile, Scene, Spread, TurnOn,
};

use super::*;

fn model(arw: f64, bias_on: f64) -> GyroModel {
    GyroModel {
        name: "t".into(),
        range_rad_s: 2.0,
        scale_factor_v_per_rad_s: 0.4,
        noise: Noise {
            quantization_rad: 0.0,
            arw_rad_per_sqrt_s: arw,
            bias_instability_rad_s: 0.0,
            bias_instability_generator: BiGenerator {
                tau_lo_s: 0.1,
                tau_hi_s: 1e4,
                sections_per_decade: 2.0,
            },
            rrw_rad_per_s_sqrt_s: 0.0,
            rate_ramp_rad_s2: 0.0,
            gauss_markov: Vec::new(),
        },
        turn_on: TurnOn {
            bias_rad_s: bias_on,
            scale_factor: 0.0,
        },
        thermal: None,
        output: OutputChain {
            saturate: true,
            filter_hz: None,
            ..OutputChain::default()
        },
    }
}

fn scene(rate_hz: f64, duration_s: f64) -> Scene {
    Scene {
        name: "rest".into(),
        sample_rate_hz: rate_hz,
        duration_s,
        rate: RateProfile::Static,
        ambient: AmbientProfile {
            t_s: vec![0.0],
            temp_k: vec![298.15],
        },
        seed: 0,
    }
}

fn identity(units: u64, runs: u64, duration_s: f64, at_s: Vec<f64>) -> Identity {
    Identity {
        spec: "t.yaml".into(),
        spec_hash: "0".into(),
        compensator_hash: None,
        scene: "rest".into(),
        seed: 9,
        units,
        runs_per_unit: runs,
        duration_s,
        at_s,
        taus_s: vec![1.0],
        tdot_window_s: 120,
        version: "test".into(),
    }
}

fn setup(m: GyroModel, units: u64, runs: u64, at_s: Vec<f64>) -> Setup {
    Setup::new(
        m.clone(),
        Spread::default(),
        m,
        scene(10.0, 100.0),
        identity(units, runs, 100.0, at_s),
    )
    .unwrap()
}

/// Sample standard deviation of θ at `at` index `j`, with n.
fn theta_sd(c: &Campaign, j: usize) -> (f64, usize) {
    let v: Vec<f64> = c.rows.iter().map(|r| r.theta[j]).collect();
    let m = stats::metric("θ".into(), &v);
    (m.sd.unwrap(), m.n)
}

/// A 99.9 % two-sided χ² interval for σ from a sample sd of n values: (n−1)s²/σ² ~ χ²(n−1).
fn sigma_interval(sd: f64, n: usize) -> (f64, f64) {
    let k = (n - 1) as f64;
    let lo = (k * sd * sd / chi2_quantile(k, 0.9995)).sqrt();
    let hi = (k * sd * sd / chi2_quantile(k, 0.0005)).sqrt();
    (lo, hi)
}

#[test]
fn angle_random_walk_spreads_theta_as_n_sqrt_t() {
    let n = 1e-4; // rad/√s
    let s = setup(model(n, 0.0), 20, 20, vec![10.0, 100.0]);
    let c = merge(vec![run_shard(&s, Shard::WHOLE, &|| {}).unwrap()]).unwrap();
    for (j, t) in [10.0f64, 100.0].into_iter().enumerate() {
        let (sd, count) = theta_sd(&c, j);
        let (lo, hi) = sigma_interval(sd, count);
        let expect = n * t.sqrt();
        assert!(
            lo <= expect && expect <= hi,
            "t {t}: N√t {expect} outside [{lo}, {hi}]"
        );
    }
    // The summary's mean carries its Monte-Carlo standard error: 0 within 3.29 SE (99.9 %).
    let sum = summary(&c);
    let m = sum
        .metrics
        .iter()
        .find(|m| m.name == "theta_100s_deg")
        .unwrap();
    assert!(m.mean.abs() <= 3.29 * m.mean_se.unwrap(), "{m:?}");
}

#[test]
fn a_turn_on_bias_alone_integrates_to_b_t() {
    let sigma_b = 5e-5; // rad/s
    let s = setup(model(0.0, sigma_b), 10, 40, vec![10.0, 100.0]);
    let c = merge(vec![run_shard(&s, Shard::WHOLE, &|| {}).unwrap()]).unwrap();
    for r in &c.rows {
        for (j, t) in [10.0, 100.0].into_iter().enumerate() {
            // θ(t) = b·t, up to the rounding of u = S0·b and of b·dt summed t/dt times.
            let want = r.bias_turn_on * t;
            assert!(
                (r.theta[j] - want).abs() <= 1e-12 * want.abs().max(1e-12),
                "{} vs {want}",
                r.theta[j]
            );
        }
        assert!((r.err_mean - r.bias_turn_on).abs() <= 1e-15);
    }
    // And the fleet's b is N(0, σ_b): the θ(100 s) spread is σ_b·t within its interval.
    let (sd, count) = theta_sd(&c, 1);
    let (lo, hi) = sigma_interval(sd, count);
    let expect = sigma_b * 100.0;
    assert!(
        lo <= expect && expect <= hi,
        "σ_b·t {expect} outside [{lo}, {hi}]"
    );
}

#[test]
fn shards_merge_into_the_single_process_campaign() {
    let s = setup(model(1e-4, 1e-5), 3, 5, vec![50.0]);
    let whole = merge(vec![run_shard(&s, Shard::WHOLE, &|| {}).unwrap()]).unwrap();
    // Shards in any order, each through its file's JSON form.
    let dir = tempfile::tempdir().unwrap();
    let mut parts = Vec::new();
    for i in [3, 0, 2, 1] {
        let r = run_shard(&s, Shard { index: i, count: 4 }, &|| {}).unwrap();
        parts.push(read_shard(&write_shard(dir.path(), &r).unwrap()).unwrap());
    }
    let merged = merge(parts.clone()).unwrap();
    assert_eq!(merged, whole);

    // Refusals: a missing shard, a repeated one, another campaign.
    let e = merge(parts[..3].to_vec()).unwrap_err();
    assert!(e.contains("missing") && e.contains('1'), "{e}");
    let mut twice = parts.clone();
    twice.push(parts[0].clone());
    assert!(merge(twice).unwrap_err().contains("twice"));
    let mut other = parts.clone();
    other[1].identity.seed += 1;
    let e = merge(other).unwrap_err();
    assert!(e.contains("seed") && e.contains("another campaign"), "{e}");
    let mut spec = parts;
    spec[2].identity.spec_hash = "ff".into();
    assert!(merge(spec).unwrap_err().contains("spec"));
}

#[test]
fn shard_slices_partition_the_runs() {
    for (total, count) in [(1u64, 1u64), (10, 3), (7, 7), (3, 5), (1000, 64)] {
        let mut next = 0;
        for index in 0..count {
            let (a, b) = Shard { index, count }.runs(total);
            assert_eq!(a, next);
            next = b;
        }
        assert_eq!(next, total);
    }
    assert!(Shard::parse("5/4").unwrap_err().contains("below the count"));
    assert!(Shard::parse("0/0").is_err());
    assert!(Shard::parse("x").unwrap_err().contains("I/N"));
    assert_eq!(
        Shard::parse("3/64").unwrap(),
        Shard {
            index: 3,
            count: 64
        }
    );
}

#[test]
fn bad_settings_are_refused() {
    let m = model(1e-4, 0.0);
    let mk = |units, at: Vec<f64>| {
        Setup::new(
            m.clone(),
            Spread::default(),
            m.clone(),
            scene(10.0, 100.0),
            identity(units, 1, 100.0, at),
        )
    };
    assert!(mk(0, vec![10.0]).unwrap_err().contains("--units"));
    assert!(mk(1, vec![200.0]).unwrap_err().contains("--at"));
}

#[test]
fn the_parquet_file_holds_the_csv_rows() {
    use parquet::file::reader::{FileReader, SerializedFileReader};
    let s = setup(model(1e-4, 1e-5), 2, 3, vec![50.0]);
    let c = merge(vec![run_shard(&s, Shard::WHOLE, &|| {}).unwrap()]).unwrap();
    let dir = tempfile::tempdir().unwrap();
    write_campaign(dir.path(), &c).unwrap();
    let f = std::fs::File::open(dir.path().join("runs.parquet")).unwrap();
    let r = SerializedFileReader::new(f).unwrap();
    assert_eq!(r.metadata().file_metadata().num_rows(), 6);
    let schema = r.metadata().file_metadata().schema_descr();
    let names: Vec<String> = (0..schema.num_columns())
        .map(|i| schema.column(i).name().to_owned())
        .collect();
    let csv = std::fs::read_to_string(dir.path().join("runs.csv")).unwrap();
    assert_eq!(csv.lines().next().unwrap(), names.join(","));
    // Values: the CSV's cells, row by row (Display of f64 round-trips).
    let rows: Vec<String> = r
        .get_row_iter(None)
        .unwrap()
        .map(|row| {
            let row = row.unwrap();
            row.get_column_iter()
                .map(|(_, f)| f.to_string())
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    assert_eq!(rows.len(), 6);
    for (p, c) in rows.iter().zip(csv.lines().skip(1)) {
        let pc: Vec<f64> = p.split(',').map(|x| x.parse().unwrap()).collect();
        let cc: Vec<f64> = c.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(pc.len(), cc.len());
        for (a, b) in pc.iter().zip(&cc) {
            assert!(a == b || (a - b).abs() <= 1e-15 * b.abs(), "{p} vs {c}");
        }
    }
}
