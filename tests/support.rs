//! Shared helpers for the integration tests.

use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;

/// The workspace root.
pub fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// The `sagnac` binary, run from the workspace root. This crate cannot depend on a binary, so
/// it is built once per test process with the cargo that runs the tests, in the test profile
/// (its libraries are already built for these tests, so only the CLI crate compiles; cargo
/// releases its lock while tests run).
pub fn sagnac() -> Command {
    static BIN: OnceLock<PathBuf> = OnceLock::new();
    let bin = BIN.get_or_init(|| {
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let status = Command::new(cargo)
            .args([
                "build",
                "--quiet",
                "--profile",
                "test",
                "-p",
                "sagnac-cli",
                "--bin",
                "sagnac",
            ])
            .current_dir(root())
            .status()
            .expect("run cargo build");
        assert!(status.success(), "building the sagnac binary failed");
        let exe = std::env::current_exe().expect("test executable path");
        // target/<profile>/deps/TEST-HASH → target/<profile>/sagnac
        let dir = exe.parent().and_then(Path::parent).expect("target dir");
        dir.join(format!("sagnac{}", std::env::consts::EXE_SUFFIX))
    });
    let mut c = Command::new(bin);
    c.current_dir(root());
    c
}
