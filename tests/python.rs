//! The Python package end to end: build the `sagnac` wheel with maturin, install it into a
//! venv, run its pytest suite (python/tests: every function, allan against allantools, the
//! Dask campaign against `sagnac mc`, the docs/python.md walk-through).
//!
//! The venv lives under the target dir, keyed on python/requirements-test.txt and the
//! interpreter's version, and is made once (pip needs the network the first time).
//!
//! The extension module: by default the test-profile build of `sagnac-python` (`cargo build
//! --profile test`, whose dependencies this test run already compiled), staged beside the
//! package's Python files and put on PYTHONPATH — a cold maturin build compiles the whole tree
//! again in another profile, minutes the CI budget does not have. `SAGNAC_PYTHON_WHEEL=1`
//! builds and installs the real wheel with maturin instead (profile `wheel-test`), which is what
//! `pip install ./python` does. Without `python3` (or when the venv cannot be made: pip needs
//! PyPI the first time) the test is skipped with a message — but it fails under `CI=true`,
//! where a skipped suite would hide breakage. `SAGNAC_PYTHON` names
//! another interpreter; `SAGNAC_PYTEST_ARGS` adds pytest arguments (e.g. `-k allan`).

use std::path::{Path, PathBuf};
use std::process::Command;

use sagnac_tests::{root, sagnac};

/// FNV-1a 64: a cache key, not a security hash.
fn fnv(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// `target/` of this test run: target/<profile>/deps/python-HASH → target.
fn target_dir() -> PathBuf {
    let exe = std::env::current_exe().expect("test executable path");
    exe.ancestors().nth(3).expect("target dir").to_path_buf()
}

fn run(what: &str, c: &mut Command) {
    let status = c
        .status()
        .unwrap_or_else(|e| panic!("{what}: cannot start: {e}"));
    assert!(status.success(), "{what} failed ({status})");
}

/// The interpreter and its version, or `None` when there is none.
fn python() -> Option<(String, String)> {
    let exe = std::env::var("SAGNAC_PYTHON").unwrap_or_else(|_| "python3".into());
    let out = Command::new(&exe)
        .args(["-c", "import sys; print('%d.%d' % sys.version_info[:2])"])
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| (exe, String::from_utf8_lossy(&out.stdout).trim().to_string()))
}

/// A venv with python/requirements-test.txt installed, made once per requirements file;
/// `Err` when it cannot be made (no `venv` module, no network for pip).
fn venv(python: &str, version: &str, target: &Path) -> Result<PathBuf, String> {
    let req = root().join("python/requirements-test.txt");
    let text = std::fs::read(&req).expect("python/requirements-test.txt");
    let dir = target.join(format!("python-venv-{version}-{:016x}", fnv(&text)));
    let ready = dir.join(".sagnac-ready");
    if ready.exists() {
        return Ok(dir);
    }
    let _ = std::fs::remove_dir_all(&dir);
    eprintln!(
        "python: making {} (once per requirements file)",
        dir.display()
    );
    let ok = |what: &str, c: &mut Command| match c.status() {
        Ok(s) if s.success() => Ok(()),
        Ok(s) => Err(format!("{what} failed ({s})")),
        Err(e) => Err(format!("{what}: cannot start: {e}")),
    };
    let made = ok(
        "python3 -m venv",
        Command::new(python).args(["-m", "venv"]).arg(&dir),
    )
    .and_then(|()| {
        ok(
            "pip install -r python/requirements-test.txt",
            Command::new(dir.join("bin/pip"))
                .args(["install", "--quiet", "--disable-pip-version-check", "-r"])
                .arg(&req),
        )
    });
    if let Err(e) = made {
        let _ = std::fs::remove_dir_all(&dir);
        return Err(e);
    }
    std::fs::write(&ready, b"").expect("write the venv stamp");
    Ok(dir)
}

/// Outside CI, a missing prerequisite skips the suite with a message; under `CI=true` it fails.
fn skip_or_fail(why: &str) {
    assert!(
        std::env::var("CI").as_deref() != Ok("true"),
        "{why}: CI must run the Python tests"
    );
    eprintln!("SKIPPED: {why}; the Python tests did not run");
}

/// The package with the test-profile extension module, in `target/python-stage/sagnac`.
fn stage(target: &Path) -> PathBuf {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    run(
        "cargo build -p sagnac-python",
        Command::new(cargo)
            .args([
                "build",
                "--quiet",
                "--profile",
                "test",
                "-p",
                "sagnac-python",
            ])
            .current_dir(root()),
    );
    let lib = target.join("debug").join(format!(
        "{}_sagnac{}",
        std::env::consts::DLL_PREFIX,
        std::env::consts::DLL_SUFFIX
    ));
    let stage = target.join("python-stage");
    let pkg = stage.join("sagnac");
    let _ = std::fs::remove_dir_all(&stage);
    std::fs::create_dir_all(&pkg).expect("make the stage folder");
    for e in std::fs::read_dir(root().join("python/sagnac")).expect("python/sagnac") {
        let p = e.expect("a package file").path();
        if p.is_file() {
            std::fs::copy(&p, pkg.join(p.file_name().expect("a file name"))).expect("stage a file");
        }
    }
    // The name CPython looks for: a stable-ABI extension module.
    std::fs::copy(&lib, pkg.join("_sagnac.abi3.so"))
        .unwrap_or_else(|e| panic!("staging {}: {e}", lib.display()));
    stage
}

/// Build the wheel with maturin and install it into the venv.
fn install_wheel(venv: &Path, target: &Path) {
    let wheels = target.join("python-wheels");
    let _ = std::fs::remove_dir_all(&wheels);
    run(
        "maturin build",
        Command::new(venv.join("bin/maturin"))
            .args(["build", "--quiet", "--profile", "wheel-test", "-m"])
            .arg(root().join("python/Cargo.toml"))
            .arg("--out")
            .arg(&wheels)
            .env("CARGO_TARGET_DIR", target)
            .current_dir(root()),
    );
    let wheel = std::fs::read_dir(&wheels)
        .expect("the wheel folder")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .find(|p| p.extension().is_some_and(|x| x == "whl"))
        .expect("maturin wrote a wheel");
    run(
        "pip install the wheel",
        Command::new(venv.join("bin/pip"))
            .args([
                "install",
                "--quiet",
                "--disable-pip-version-check",
                "--no-deps",
                "--force-reinstall",
            ])
            .arg(&wheel),
    );
}

#[test]
fn the_python_package_passes_its_tests() {
    let Some((python, version)) = python() else {
        skip_or_fail("no python3 on PATH (install python3 ≥ 3.9 with venv, or set SAGNAC_PYTHON)");
        return;
    };
    let target = target_dir();
    let venv = match venv(&python, &version, &target) {
        Ok(v) => v,
        Err(e) => {
            skip_or_fail(&format!(
                "cannot make the test venv ({e}; pip needs PyPI once)"
            ));
            return;
        }
    };
    let pythonpath = if std::env::var_os("SAGNAC_PYTHON_WHEEL").is_some() {
        install_wheel(&venv, &target);
        None
    } else {
        Some(stage(&target))
    };
    let bin = sagnac().get_program().to_owned();
    let extra = std::env::var("SAGNAC_PYTEST_ARGS").unwrap_or_default();
    run(
        "pytest python/tests",
        Command::new(venv.join("bin/python"))
            .args([
                "-m",
                "pytest",
                "-q",
                "-p",
                "no:cacheprovider",
                "python/tests",
            ])
            .args(extra.split_whitespace())
            .env("SAGNAC_BIN", bin)
            .envs(pythonpath.map(|p| ("PYTHONPATH", p)))
            .current_dir(root()),
    );
}
