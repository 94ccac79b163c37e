//! The bad-spec corpus (tests/bad/*.yaml). For every file:
//! - its rendered diagnostics are pinned by an insta snapshot named after it
//!   (tests/snapshots/bad_specs__NAME.snap);
//! - `sagnac check` on it exits 1 (0 for the warning-only specs, never 101 = panic), prints
//!   exactly the library's rendering on stderr, and every diagnostic's `file:line:col` is the
//!   one in the table below (the position of the offending value).
//!
//! Review a changed snapshot by reading it: the caret must sit under the offending value.

use sagnac_tests::sagnac;
use std::path::{Path, PathBuf};

/// One corpus file: its name (without `.yaml`), the exit status `sagnac check` must give, and
/// the `line:col` of every diagnostic in rendering order. A location in another file (a CSV
/// profile) is written `FILE:line:col`, FILE relative to tests/bad.
struct Case {
    name: &'static str,
    exit: i32,
    at: &'static [&'static str],
}

const fn err(name: &'static str, at: &'static [&'static str]) -> Case {
    Case { name, exit: 1, at }
}

const fn warn(name: &'static str, at: &'static [&'static str]) -> Case {
    Case { name, exit: 0, at }
}

#[rustfmt::skip]
const CASES: &[Case] = &[
    // YAML syntax and structure
    err("yaml_unclosed_flow", &["12:13"]),      // the `[` never closed
    err("yaml_bad_indent", &["10:5"]),          // `arw` dedented below its sibling
    err("yaml_tab_indent", &["5:2"]),           // just after the tab (where saphyr stops)
    err("yaml_duplicate_key", &["10:5"]),       // second `arw`, first one labelled
    err("empty", &["1:1"]),
    err("only_comments", &["1:1"]),
    err("binary_garbage", &["2:7"]),            // first byte that is not UTF-8
    err("binary_elf", &["1:25"]),
    err("control_chars", &["2:7"]),
    // format version and required keys
    err("missing_version", &["1:1"]),
    err("wrong_version", &["2:9"]),             // the `2`
    err("missing_required", &["4:1"]),          // the `datasheet` key lacking scale_factor
    err("gm_missing_tau", &["11:9"]),           // the list item lacking correlation_time
    // wrong types
    err("wrong_type_section", &["4:12"]),
    err("wrong_type_bool", &["11:17"]),
    err("wrong_type_list", &["15:37"]),
    err("seed_negative", &["14:11"]),
    // unknown keys
    err("unknown_key_top", &["1:1", "4:1"]),    // datasheet missing; `datashet` unknown
    err("unknown_key_noise", &["9:5"]),
    err("unknown_key_no_match", &["7:3"]),
    err("unknown_key_scene", &["11:3", "12:5"]), // sample_rate missing; `sampel_rate` unknown
    // units and the expression language
    err("unknown_unit", &["9:24"]),             // `arcsek`
    err("unknown_unit_hour", &["7:22"]),        // `hour`
    err("bad_prefix", &["11:41"]),              // `kh`
    err("fahrenheit", &["7:30"]),               // the first `degF`
    err("decimal_comma", &["7:9"]),             // the `,`
    err("unbalanced_open", &["6:22"]),          // the unclosed `(`
    err("unbalanced_close", &["9:26"]),         // the extra `)`
    err("degc_arithmetic", &["11:16"]),         // the absolute `20 degC` in a sum
    err("plus_minus_degc", &["7:26"]),          // `±40 degC`
    err("plus_minus_signed", &["11:54"]),       // `±90 deg/s` as a signed rate
    err("qualifier_outside_datasheet", &["10:28"]), // `max` after a model value
    err("qualifier_3sigma", &["7:23"]),         // `3σ`
    err("bias_instability_plain", &["8:21"]),   // no allan_minimum/floor
    err("non_finite", &["7:15"]),               // `1e999`
    err("missing_multiply", &["12:20"]),        // `dT` after the coefficient
    // dimensions, signs, ranges
    err("arw_as_bias", &["9:10"]),
    err("scale_factor_per_angle", &["6:17"]),
    err("negative_bandwidth", &["7:14"]),
    err("zero_range", &["5:10"]),
    err("negative_noise", &["9:10"]),
    err("inverted_range", &["7:26"]),
    err("range_for_value", &["5:10"]),
    // polynomials
    err("poly_degree_too_high", &["12:13"]),
    err("poly_list_too_long", &["12:45"]),      // the first coefficient too many
    err("poly_wrong_variable", &["12:13"]),
    err("poly_not_polynomial", &["12:20"]),     // the `dT` divided by
    err("poly_coefficient_unit", &["12:13"]),
    err("sf_nonpositive", &["14:11"]),
    err("sf_excursion", &["14:11"]),
    // output and scenes
    err("filter_without_bandwidth", &["11:13"]),
    err("scene_too_short", &["9:18"]),
    err("ramp_wrong_way", &["12:48"]),
    err("soak_cycle_signs", &["16:26"]),        // the second ramp, which should fall
    err("profile_two_kinds", &["13:7"]),       // the second kind, the first labelled
    err("bad_csv", &["12:19", "bad_profile.csv:3:3", "bad_profile.csv:5:1"]),
    err("missing_csv", &["12:19"]),
    // unit-to-unit spread: dimension, nominal term, sign, thermal section
    err("spread_problems", &["11:10", "12:10", "13:13", "14:11"]),
    // IMU triads: axes, vector and matrix forms, dimensions, limits, per-axis overrides
    err("imu_axes", &["6:9"]),
    err("imu_problems", &["10:11", "11:34", "11:52", "12:44", "13:17", "15:7", "16:24",
        "20:35", "22:27", "22:48"]),
    // IMU scenes: attitude forms and limits, latitude, table axes, built-in profiles
    err("imu_scenes", &["10:58", "11:80", "12:58", "17:15", "21:58", "21:73", "22:41", "23:32",
        "24:81"]),
    err("attitude_single_gyro", &["11:5", "12:5"]),
    // IMU flights: a specific force's dimension, axes, sinusoid and limit; not with a profile
    err("imu_force", &["10:84", "11:47", "12:86", "13:84", "14:84", "15:112", "16:53"]),
    // several errors at once
    err("many_errors", &["7:14", "10:10", "11:5", "13:11", "16:18"]),
    // warnings only
    warn("warn_undersampled_filter", &["15:18"]),
    warn("warn_datasheet_arw", &["10:10"]),
    warn("warn_datasheet_bias_instability", &["11:23"]),
    warn("warn_output_data_rate", &["12:23"]),
    warn("warn_spread_large", &["11:10"]),
];

fn workspace() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ is inside the workspace")
        .to_path_buf()
}

fn case(name: &str) -> &'static Case {
    CASES
        .iter()
        .find(|c| c.name == name)
        .unwrap_or_else(|| panic!("`{name}` is not in CASES"))
}

/// The library's plain rendering of a corpus file, paths relative to the workspace.
fn rendered(name: &str) -> (String, bool) {
    let root = workspace();
    let path = root.join("tests/bad").join(format!("{name}.yaml"));
    let (text, has_errors) = match sagnac_compiler::compile_file(&path) {
        Ok(c) => (c.warnings.render_plain(), false),
        Err(d) => (d.render_plain(), true),
    };
    (
        text.replace(&format!("{}/", root.display()), ""),
        has_errors,
    )
}

/// `sagnac check` on one corpus file: exit status, stderr equal to the library's rendering,
/// and the `-->` locations in order.
fn check_cli(c: &Case) {
    let rel = format!("tests/bad/{}.yaml", c.name);
    let out = sagnac()
        .args(["check", "--color", "never", "--quiet", &rel])
        .output()
        .expect("run sagnac");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(c.exit), "{rel}:\n{stderr}");
    assert_eq!(stderr, rendered(c.name).0, "{rel}: CLI and library differ");
    let found: Vec<&str> = stderr
        .lines()
        .filter_map(|l| l.trim_start().strip_prefix("--> "))
        .collect();
    let want: Vec<String> =
        c.at.iter()
            .map(|at| match at.split_once(':') {
                Some((f, _)) if f.contains('.') => format!("tests/bad/{at}"),
                _ => format!("{rel}:{at}"),
            })
            .collect();
    assert_eq!(found, want, "{rel}:\n{stderr}");
}

/// One test per corpus file: the snapshot (named after the file) and the CLI checks.
macro_rules! corpus {
    ($($name:ident),* $(,)?) => {
        $(
            #[test]
            fn $name() {
                let c = case(stringify!($name));
                let (text, has_errors) = rendered(c.name);
                assert_eq!(has_errors, c.exit == 1, "{}: {text}", c.name);
                insta::assert_snapshot!(c.name, text);
                check_cli(c);
            }
        )*

        /// The macro list, CASES and the files in tests/bad agree.
        #[test]
        fn corpus_is_complete() {
            let listed = [$(stringify!($name)),*];
            let mut files: Vec<String> = std::fs::read_dir(workspace().join("tests/bad"))
                .expect("tests/bad exists")
                .filter_map(|e| {
                    let name = e.ok()?.file_name().into_string().ok()?;
                    name.strip_suffix(".yaml").map(str::to_owned)
                })
                .collect();
            files.sort();
            let mut cases: Vec<&str> = CASES.iter().map(|c| c.name).collect();
            cases.sort();
            let mut listed_sorted = listed.to_vec();
            listed_sorted.sort();
            assert_eq!(files, cases, "tests/bad/*.yaml vs CASES");
            assert_eq!(listed_sorted, cases, "corpus! list vs CASES");
            assert!(files.len() >= 25, "the corpus needs at least 25 specs");
        }
    };
}

corpus!(
    yaml_unclosed_flow,
    yaml_bad_indent,
    yaml_tab_indent,
    yaml_duplicate_key,
    empty,
    only_comments,
    binary_garbage,
    binary_elf,
    control_chars,
    missing_version,
    wrong_version,
    missing_required,
    gm_missing_tau,
    wrong_type_section,
    wrong_type_bool,
    wrong_type_list,
    seed_negative,
    unknown_key_top,
    unknown_key_noise,
    unknown_key_no_match,
    unknown_key_scene,
    unknown_unit,
    unknown_unit_hour,
    bad_prefix,
    fahrenheit,
    decimal_comma,
    unbalanced_open,
    unbalanced_close,
    degc_arithmetic,
    plus_minus_degc,
    plus_minus_signed,
    qualifier_outside_datasheet,
    qualifier_3sigma,
    bias_instability_plain,
    non_finite,
    missing_multiply,
    arw_as_bias,
    scale_factor_per_angle,
    negative_bandwidth,
    zero_range,
    negative_noise,
    inverted_range,
    range_for_value,
    poly_degree_too_high,
    poly_list_too_long,
    poly_wrong_variable,
    poly_not_polynomial,
    poly_coefficient_unit,
    sf_nonpositive,
    sf_excursion,
    filter_without_bandwidth,
    scene_too_short,
    ramp_wrong_way,
    soak_cycle_signs,
    profile_two_kinds,
    bad_csv,
    missing_csv,
    spread_problems,
    imu_axes,
    imu_problems,
    imu_scenes,
    imu_force,
    attitude_single_gyro,
    many_errors,
    warn_undersampled_filter,
    warn_datasheet_arw,
    warn_datasheet_bias_instability,
    warn_output_data_rate,
    warn_spread_large,
);
