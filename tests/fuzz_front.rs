//! Fuzzing the whole front end (YAML layer, expression language, checks, CSV reading, IR,
//! lowering, rendering) with proptest: random bytes and mutations of the bundled specs and of
//! the bad-spec corpus. No input may panic; a rejected spec carries at least one error whose
//! span lies in its file; an accepted one has a finite IR.
//!
//! Ignored in the normal suite (it is slow by design). Run it with a case count:
//!
//! ```sh
//! SAGNAC_FUZZ_CASES=20000 nice -n 19 cargo test --profile test -p sagnac-tests \
//!     --test fuzz_front -- --ignored --nocapture
//! ```
//!
//! `SAGNAC_FUZZ_SEED=N` varies the (otherwise fixed) RNG seed between runs.

use std::path::{Path, PathBuf};
use std::sync::LazyLock;

use proptest::prelude::*;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// Seeds: the bundled specs and every corpus file (text ones; binary ones as lossy text).
static SEEDS: LazyLock<Vec<String>> = LazyLock::new(|| {
    let mut out = Vec::new();
    for dir in ["spec", "tests/bad"] {
        let mut paths: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
            .expect("seed dir")
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
            .collect();
        paths.sort();
        for p in paths {
            let bytes = std::fs::read(&p).expect("seed file");
            out.push(String::from_utf8_lossy(&bytes).into_owned());
        }
    }
    assert!(out.len() > 20, "seed corpus too small");
    out
});

/// Fragments that exercise the grammar's corners when spliced into a spec.
const TOKENS: &[&str] = &[
    ":",
    ": ",
    "\n",
    "\n  ",
    "\t",
    " ",
    "-",
    "- ",
    "[",
    "]",
    "{",
    "}",
    ",",
    "#",
    "&a ",
    "*a",
    "!!str ",
    "!!binary ",
    "'",
    "\"",
    "|\n",
    ">\n",
    "---\n",
    "...\n",
    "? ",
    "~",
    "null",
    "true",
    "0",
    "-0",
    "1e999",
    "-1e999",
    "1e-400",
    "NaN",
    ".inf",
    "18446744073709551616",
    "-9223372036854775809",
    "..",
    " .. ",
    "^",
    "^(1/2)",
    "^(-3/2)",
    "^0.5",
    "^1000",
    "^(1/0)",
    "(",
    ")",
    "sqrt(",
    "*",
    "/",
    "+",
    "·",
    "dT",
    "Tdot",
    "dT^4",
    "Tdot^2",
    "degC",
    "°C",
    "°",
    "K",
    "K/min",
    "deg/h",
    "deg/sqrt(h)",
    "mV/(deg/s)",
    "ppm",
    "%",
    "µ",
    "u",
    "Hz",
    "kHz",
    "arcsec",
    "mrad",
    "1/s",
    "1/K",
    "0,04",
    "degF",
    // issue 11's datasheet notations
    "±",
    "+/-",
    "√",
    "√(",
    "rtHz",
    "mdps",
    "LSB",
    "/g",
    " (deg/s)",
    "ppm/degC",
    " typ",
    " max",
    " min",
    " 1σ",
    " 3sigma",
    "bias_instability: {allan_minimum: 0.007 deg/s}",
    "output_data_rate: ",
    "\u{0}",
    "\u{feff}",
    "\u{1b}[31m",
    "é",
    "csv: {file: profiles/turntable.csv, unit: deg/s}",
    "ramp: {from: 1 degC, to: 2 degC}",
    "soak_cycle: ",
    "steps: ",
    "sinusoid: ",
    "gauss_markov: ",
    "std_err: ",
    "sagnac: 2",
];

#[derive(Debug, Clone)]
enum Edit {
    /// Delete `len` bytes at a relative position (0..1 of the text).
    Delete(f64, usize),
    /// Insert a token at a relative position.
    Insert(f64, usize),
    /// Insert random text at a relative position.
    InsertText(f64, String),
    /// Duplicate the line at a relative position.
    DupLine(f64),
    /// Swap two lines.
    SwapLines(f64, f64),
    /// Replace the first number at or after a relative position with a token.
    Renumber(f64, usize),
}

fn edit() -> impl Strategy<Value = Edit> {
    let at = 0.0..1.0f64;
    prop_oneof![
        (at.clone(), 1..12usize).prop_map(|(a, n)| Edit::Delete(a, n)),
        (at.clone(), 0..TOKENS.len()).prop_map(|(a, t)| Edit::Insert(a, t)),
        (at.clone(), ".{0,8}").prop_map(|(a, s)| Edit::InsertText(a, s)),
        at.clone().prop_map(Edit::DupLine),
        (at.clone(), at.clone()).prop_map(|(a, b)| Edit::SwapLines(a, b)),
        (at, 0..TOKENS.len()).prop_map(|(a, t)| Edit::Renumber(a, t)),
    ]
}

/// Byte index at relative position `a`, moved back to a char boundary.
fn index(s: &str, a: f64) -> usize {
    let mut i = ((s.len() as f64) * a) as usize;
    i = i.min(s.len());
    while !s.is_char_boundary(i) {
        i -= 1;
    }
    i
}

fn apply(s: &mut String, e: &Edit) {
    match e {
        Edit::Delete(a, n) => {
            let i = index(s, *a);
            let mut j = (i + n).min(s.len());
            while !s.is_char_boundary(j) {
                j += 1;
            }
            s.replace_range(i..j, "");
        }
        Edit::Insert(a, t) => {
            let i = index(s, *a);
            s.insert_str(i, TOKENS[*t]);
        }
        Edit::InsertText(a, t) => {
            let i = index(s, *a);
            s.insert_str(i, t);
        }
        Edit::DupLine(a) | Edit::SwapLines(a, _) => {
            let mut lines: Vec<String> = s.split('\n').map(str::to_owned).collect();
            let n = lines.len();
            let i = ((n as f64 * a) as usize).min(n - 1);
            match e {
                Edit::SwapLines(_, b) => lines.swap(i, ((n as f64 * b) as usize).min(n - 1)),
                _ => {
                    let l = lines[i].clone();
                    lines.insert(i, l);
                }
            }
            *s = lines.join("\n");
        }
        Edit::Renumber(a, t) => {
            let i = index(s, *a);
            if let Some(off) = s[i..].find(|c: char| c.is_ascii_digit()) {
                let start = i + off;
                let len = s[start..]
                    .find(|c: char| !(c.is_ascii_digit() || c == '.' || c == 'e'))
                    .unwrap_or(s.len() - start);
                s.replace_range(start..start + len, TOKENS[*t]);
            }
        }
    }
}

/// The front end on one text: must not panic; errors must be well-formed; an accepted spec
/// must lower to a finite model.
fn front_end(src: &str) -> Result<(), TestCaseError> {
    let spec_dir = root().join("spec");
    match sagnac_compiler::compile_str("fuzz.yaml", src, &spec_dir) {
        Ok(checked) => {
            prop_assert!(!checked.warnings.has_errors());
            let _ = checked.warnings.render_plain();
            let _ = checked.ir.to_string();
            // Debug prints a non-finite f64 as `NaN`/`inf`; blank the names, which are free text.
            let mut model = checked.ir.model();
            model.name.clear();
            let model = format!("{model:?}");
            prop_assert!(
                !model.contains("NaN") && !model.contains("inf"),
                "non-finite model: {model}"
            );
            for name in checked.ir.scene_names() {
                let mut scene = checked.ir.scene(name);
                if let Some(s) = scene.as_mut() {
                    s.name.clear();
                }
                let scene = format!("{scene:?}");
                prop_assert!(
                    !scene.contains("NaN") && !scene.contains("inf"),
                    "non-finite scene {name}"
                );
            }
        }
        Err(diags) => {
            prop_assert!(diags.has_errors(), "rejected without an error");
            for d in diags.iter() {
                let text = diags.source(&d.file);
                prop_assert!(
                    text.is_some(),
                    "diagnostic in an unregistered file {}",
                    d.file
                );
                let text = text.unwrap_or_default();
                prop_assert!(
                    d.span.start <= d.span.end && d.span.end <= text.len(),
                    "span {:?} outside {} ({} bytes): {}",
                    d.span,
                    d.file,
                    text.len(),
                    d.message
                );
                prop_assert!(diags.line_col(d).is_some());
            }
            let _ = diags.render_plain();
        }
    }
    Ok(())
}

fn cases() -> u32 {
    std::env::var("SAGNAC_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(2000)
}

fn runner(salt: u64) -> TestRunner {
    let seed: u64 = std::env::var("SAGNAC_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0);
    let mut key = [0u8; 32];
    key[..8].copy_from_slice(&seed.to_le_bytes());
    key[8..16].copy_from_slice(&salt.to_le_bytes());
    let config = Config {
        cases: cases(),
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(config, TestRng::from_seed(RngAlgorithm::ChaCha, &key))
}

#[test]
#[ignore = "fuzzing: run with SAGNAC_FUZZ_CASES=N ... -- --ignored"]
fn mutated_specs_never_panic() {
    let strategy = (0..SEEDS.len(), prop::collection::vec(edit(), 1..8));
    runner(1)
        .run(&strategy, |(seed, edits)| {
            let mut s = SEEDS[seed].clone();
            for e in &edits {
                apply(&mut s, e);
            }
            front_end(&s)
        })
        .unwrap();
}

#[test]
#[ignore = "fuzzing: run with SAGNAC_FUZZ_CASES=N ... -- --ignored"]
fn random_text_never_panics() {
    // Printable-heavy text with YAML structure characters, plus arbitrary unicode.
    let strategy = prop_oneof![
        "[a-zA-Z0-9_:.\\-+*/^() \\[\\]{},#'\"\n\t°µ]{0,300}",
        any::<String>(),
    ];
    runner(2).run(&strategy, |s| front_end(&s)).unwrap();
}

#[test]
#[ignore = "fuzzing: run with SAGNAC_FUZZ_CASES=N ... -- --ignored"]
fn random_bytes_through_compile_file_never_panic() {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("fuzz_front");
    std::fs::create_dir_all(&dir).expect("scratch dir");
    let path = dir.join("bytes.yaml");
    let strategy = prop::collection::vec(any::<u8>(), 0..400);
    runner(3)
        .run(&strategy, |bytes| {
            std::fs::write(&path, &bytes).expect("write scratch spec");
            match sagnac_compiler::compile_file(&path) {
                Ok(_) => {}
                Err(d) => {
                    prop_assert!(d.has_errors());
                    let _ = d.render_plain();
                }
            }
            Ok(())
        })
        .unwrap();
}

/// A few hundred cases run in the normal suite, so the harness itself cannot rot.
#[test]
fn smoke() {
    let mut r = TestRunner::new_with_rng(
        Config {
            cases: 200,
            failure_persistence: None,
            ..Config::default()
        },
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    );
    let strategy = (0..SEEDS.len(), prop::collection::vec(edit(), 1..4));
    r.run(&strategy, |(seed, edits)| {
        let mut s = SEEDS[seed].clone();
        for e in &edits {
            apply(&mut s, e);
        }
        front_end(&s)
    })
    .unwrap();
}
