//! `sagnac mc` end to end: one process and four shard processes + merge write identical files;
//! bad settings and mixed campaigns exit 1 with a clear message.

use std::path::Path;

use sagnac_tests::sagnac;

const FILES: [&str; 4] = [
    "runs.csv",
    "runs.parquet",
    "summary.json",
    "theta_bands.svg",
];

/// A small campaign of the fleet spec (3 units × 2 runs of 30 s).
fn mc(extra: &[&str]) -> std::process::Output {
    let mut c = sagnac();
    c.args([
        "mc",
        "spec/vg910q_fleet.yaml",
        "--scene",
        "static_hour",
        "--duration",
        "30s",
        "--units",
        "3",
        "--runs-per-unit",
        "2",
        "--at",
        "10s,30s",
        "--tau",
        "1s",
    ]);
    c.args(extra).output().unwrap()
}

fn ok(out: &std::process::Output) {
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

#[test]
fn four_shard_processes_merge_into_the_single_process_files() {
    let dir = tempfile::tempdir().unwrap();
    let (one, shards, merged) = (
        dir.path().join("one"),
        dir.path().join("shards"),
        dir.path().join("merged"),
    );
    ok(&mc(&["--out", s(&one)]));
    // Four separate processes, started together.
    let children: Vec<_> = (0..4)
        .map(|i| {
            let shard = format!("{i}/4");
            std::thread::spawn({
                let shards = shards.clone();
                move || mc(&["--shard", &shard, "--out", s(&shards)])
            })
        })
        .collect();
    for c in children {
        ok(&c.join().unwrap());
    }
    let out = sagnac()
        .args(["mc", "merge", s(&shards), "--out", s(&merged)])
        .output()
        .unwrap();
    ok(&out);
    for f in FILES {
        let a = std::fs::read(one.join(f)).unwrap();
        let b = std::fs::read(merged.join(f)).unwrap();
        assert!(
            a == b,
            "{f} differs between one process and the merged shards"
        );
    }
    let csv = std::fs::read_to_string(one.join("runs.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 6);
    assert!(csv.starts_with(
        "unit,run,run_seed,bias_turn_on_dph,sf_turn_on_ppm,theta_10s_deg,theta_30s_deg,"
    ));
    let summary = std::fs::read_to_string(one.join("summary.json")).unwrap();
    assert!(summary.contains("\"mean_se\"") && summary.contains("\"abs_theta_30s_deg\""));
}

#[test]
fn bad_settings_exit_1_with_a_message() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("x");
    for (units, shard, at, want) in [
        ("3", "5/4", "10s", "below the count"),
        ("0", "0/1", "10s", "--units must be at least 1"),
        ("3", "0/1", "2h", "outside the run"),
        ("3", "0/1", "3 V", "expected a time"),
    ] {
        let out = sagnac()
            .args([
                "mc",
                "spec/vg910q_fleet.yaml",
                "--scene",
                "static_hour",
                "--duration",
                "30s",
                "--units",
                units,
                "--shard",
                shard,
                "--at",
                at,
                "--out",
                s(&out_dir),
            ])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{units} {shard} {at}: {err}");
        assert!(err.contains(want), "{units} {shard} {at}: {err}");
    }
}

#[test]
fn shards_of_different_campaigns_are_not_merged() {
    let dir = tempfile::tempdir().unwrap();
    let (a, b) = (dir.path().join("a"), dir.path().join("b"));
    ok(&mc(&["--shard", "0/2", "--out", s(&a)]));
    ok(&mc(&["--shard", "1/2", "--seed", "8", "--out", s(&b)]));
    let out = sagnac()
        .args([
            "mc",
            "merge",
            s(&a),
            s(&b),
            "--out",
            s(&dir.path().join("m")),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(
        err.contains("another campaign") && err.contains("seed"),
        "{err}"
    );

    // Another spec: the same settings on spec/vg910q.yaml's static_day.
    let c = dir.path().join("c");
    let out = sagnac()
        .args([
            "mc",
            "spec/vg910q.yaml",
            "--scene",
            "static_day",
            "--duration",
            "30s",
            "--units",
            "3",
            "--runs-per-unit",
            "2",
            "--at",
            "10s,30s",
            "--tau",
            "1s",
            "--shard",
            "1/2",
            "--out",
            s(&c),
        ])
        .output()
        .unwrap();
    ok(&out);
    let out = sagnac()
        .args([
            "mc",
            "merge",
            s(&a),
            s(&c),
            "--out",
            s(&dir.path().join("m")),
        ])
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("spec (its hash)"), "{err}");
    // A lone shard is a missing shard.
    let out = sagnac()
        .args(["mc", "merge", s(&a), "--out", s(&dir.path().join("m"))])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("missing"));
}
