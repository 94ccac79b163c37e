//! The firmware compensator is `no_std`: the `#![no_std]` example crate builds (it is a
//! workspace member), and apart from proc macros its dependency tree holds only crates that
//! are themselves `no_std` without their default features.

use std::collections::BTreeSet;
use std::process::Command;

use sagnac_tests::root;

#[test]
fn nostd_compensator_depends_on_no_std_crates_only() {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = Command::new(cargo)
        .args([
            "tree",
            "-p",
            "sagnac-example-nostd",
            "-e",
            "normal,no-proc-macro",
        ])
        .args(["--prefix", "none", "--format", "{p}"])
        .current_dir(root())
        .output()
        .expect("run cargo tree");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let crates: BTreeSet<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().next().map(str::to_owned))
        .collect();
    let allowed: BTreeSet<String> = ["sagnac-example-nostd", "sagnac", "sagnac-runtime", "libm"]
        .into_iter()
        .map(str::to_owned)
        .collect();
    assert_eq!(
        crates, allowed,
        "unexpected crates in the no_std compensator's tree"
    );
}
