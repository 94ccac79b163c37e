//! spec/README.md stays true: every ```yaml block in it checks cleanly, and every key the
//! checker knows is documented there.

use std::path::{Path, PathBuf};

fn spec_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../spec")
}

fn readme() -> String {
    std::fs::read_to_string(spec_dir().join("README.md")).expect("spec/README.md")
}

/// The ```yaml blocks of a markdown text, with the line number of their opening fence.
fn yaml_blocks(md: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut open: Option<(usize, String)> = None;
    for (i, line) in md.lines().enumerate() {
        match (&mut open, line.trim_start()) {
            (None, "```yaml") => open = Some((i + 1, String::new())),
            (Some(_), "```") => out.extend(open.take()),
            (Some((_, text)), _) => {
                text.push_str(line);
                text.push('\n');
            }
            (None, _) => {}
        }
    }
    assert!(open.is_none(), "unclosed ```yaml block in spec/README.md");
    out
}

const HEADER: &str = "sagnac: 1\ngyro: README\n";
const DATASHEET: &str = "datasheet:\n  range: 150 deg/s\n  scale_factor: 7 mV/(deg/s)\n";
const MODEL: &str = "model:\n  noise:\n    arw: 0.04 deg/sqrt(h)\n";

/// A block is a whole spec (it starts with `sagnac:`) or top-level sections; fragments get
/// the header and a default datasheet/model for whichever they lack.
fn as_spec(block: &str) -> String {
    let body = block
        .lines()
        .find(|l| !l.trim().is_empty() && !l.trim_start().starts_with('#'))
        .unwrap_or("");
    if body.starts_with("sagnac:") {
        return block.to_owned();
    }
    let has = |key: &str| block.lines().any(|l| l.starts_with(&format!("{key}:")));
    let mut spec = HEADER.to_owned();
    if !has("datasheet") {
        spec.push_str(DATASHEET);
    }
    spec.push_str(block);
    if !has("model") {
        spec.push_str(MODEL);
    }
    spec
}

#[test]
fn every_yaml_block_checks_without_warnings() {
    let blocks = yaml_blocks(&readme());
    // The reference has one block per section and construct; fewer means the parse broke.
    assert!(
        blocks.len() >= 12,
        "only {} yaml blocks found",
        blocks.len()
    );
    for (line, block) in blocks {
        let name = format!("spec/README.md:{line}");
        let spec = as_spec(&block);
        match sagnac_compiler::compile_str(&name, &spec, &spec_dir()) {
            Ok(c) => assert!(
                c.warnings.is_empty(),
                "{name} draws warnings:\n{spec}\n{}",
                c.warnings.render_plain()
            ),
            Err(d) => panic!("{name} does not check:\n{spec}\n{}", d.render_plain()),
        }
    }
}

/// A spec with an unknown key `zz_unknown` in every mapping; the checker answers each with
/// the list of keys known there.
const EVERY_SECTION: &str = r#"sagnac: 1
gyro: KEYS
zz_unknown: 1
datasheet:
  {range: 150 deg/s, scale_factor: 7 mV/(deg/s), zz_unknown: 1,
   bias_instability: {floor: 1 deg/h, zz_unknown: 1}}
model:
  zz_unknown: 1
  noise:
    zz_unknown: 1
    bias_instability: {value: 1 deg/h, zz_unknown: 1}
    gauss_markov: [{sigma: 1 deg/h, correlation_time: 1 s, zz_unknown: 1}]
    std_err: {zz_unknown: 1}
  turn_on: {zz_unknown: 1}
  thermal:
    warmup_time_constant: 600 s
    reference: 25 degC
    calibrated_range: -40 degC .. 60 degC
    zz_unknown: 1
    std_err: {zz_unknown: 1}
  output: {zz_unknown: 1}
  spread: {zz_unknown: 1}
scenes:
  a:
    sample_rate: 1 Hz
    duration: 1 h
    zz_unknown: 1
    rate: {zz_unknown: 1}
    ambient: {zz_unknown: 1}
  b:
    sample_rate: 1 Hz
    duration: 1 h
    rate: {steps: {dwell: 1 s, rates: [0 deg/s], zz_unknown: 1}}
    ambient: {ramp: {from: 1 degC, to: 2 degC, over: 1 h, zz_unknown: 1}}
  c:
    sample_rate: 1 Hz
    duration: 1 h
    rate:
      sinusoid: {components: [{amplitude: 1 deg/s, frequency: 1 Hz, zz_unknown: 1}], zz_unknown: 1}
    ambient:
      soak_cycle: {low: 1 degC, high: 2 degC, soak: 1 h, ramps: [1 K/min, -1 K/min], zz_unknown: 1}
  d:
    sample_rate: 1 Hz
    duration: 1 h
    rate: {csv: {file: profiles/turntable.csv, unit: deg/s, zz_unknown: 1}}
imu:
  axes: [x, y, z]
  zz_unknown: 1
  gyro: {zz_unknown: 1}
  accel: {range: 10 g, zz_unknown: 1, noise: {zz_unknown: 1}, turn_on: {zz_unknown: 1}}
"#;

#[test]
fn every_known_key_is_documented() {
    let diags = match sagnac_compiler::compile_str("keys.yaml", EVERY_SECTION, &spec_dir()) {
        Ok(_) => panic!("a spec full of unknown keys checked"),
        Err(d) => d,
    };
    let mut keys: Vec<String> = diags
        .iter()
        .flat_map(|d| d.help.iter())
        .filter_map(|h| h.strip_prefix("known keys here: "))
        .flat_map(|list| list.split(", ").map(str::to_owned))
        .collect();
    keys.sort();
    keys.dedup();
    let unknown_reports = diags
        .iter()
        .filter(|d| d.message.starts_with("unknown key `zz_unknown`"))
        .count();
    // One report per `zz_unknown` above: every section was reached.
    assert_eq!(
        unknown_reports,
        EVERY_SECTION.matches("zz_unknown").count(),
        "{}",
        diags.render_plain()
    );
    assert!(keys.len() >= 40, "only {} keys: {keys:?}", keys.len());
    let md = readme();
    let missing: Vec<&String> = keys
        .iter()
        .filter(|k| !md.contains(&format!("{k}:")) && !md.contains(&format!("`{k}`")))
        .collect();
    assert!(
        missing.is_empty(),
        "keys not in spec/README.md: {missing:?}"
    );
}
