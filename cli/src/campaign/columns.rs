//! The columns of `runs.csv` / `runs.parquet`: names and each row's cells, in engineering
//! units (deg, deg/h, ppm); shared by the files and the statistics.

use super::{Identity, Row};

const DEG: f64 = 180.0 / std::f64::consts::PI;
const DEG_H: f64 = DEG * 3600.0;

/// One cell: an integer column or a float column.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// unit, run, run_seed, flag counts.
    Int(u64),
    /// Everything else, in engineering units.
    F(f64),
}

impl Value {
    /// As f64 (for the statistics).
    pub fn as_f64(self) -> f64 {
        match self {
            Value::Int(i) => i as f64,
            Value::F(x) => x,
        }
    }
}

/// `60` → `60s`, `0.5` → `0p5s` (column names without dots).
fn time_label(t: f64) -> String {
    format!("{t}s").replace('.', "p")
}

/// The column names, in order.
pub fn columns(id: &Identity) -> Vec<String> {
    let mut c: Vec<String> = [
        "unit",
        "run",
        "run_seed",
        "bias_turn_on_dph",
        "sf_turn_on_ppm",
    ]
    .map(String::from)
    .to_vec();
    c.extend(
        id.at_s
            .iter()
            .map(|&t| format!("theta_{}_deg", time_label(t))),
    );
    c.push("err_mean_dph".into());
    c.push("err_rms_dph".into());
    c.extend(
        id.taus_s
            .iter()
            .map(|&t| format!("oadev_{}_dph", time_label(t))),
    );
    c.extend(
        [
            "flags_out_of_range",
            "flags_saturated",
            "flags_sf_guard",
            "flags_tdot_warmup",
        ]
        .map(String::from),
    );
    c
}

/// A row's cells, in [`columns`] order.
pub fn row_values(r: &Row) -> Vec<Value> {
    let mut v = vec![
        Value::Int(r.unit),
        Value::Int(r.run),
        Value::Int(r.run_seed),
        Value::F(r.bias_turn_on * DEG_H),
        Value::F(r.sf_turn_on * 1e6),
    ];
    v.extend(r.theta.iter().map(|&x| Value::F(x * DEG)));
    v.push(Value::F(r.err_mean * DEG_H));
    v.push(Value::F(r.err_rms * DEG_H));
    v.extend(r.oadev.iter().map(|&x| Value::F(x * DEG_H)));
    v.extend(r.flags.iter().map(|&n| Value::Int(n)));
    v
}
