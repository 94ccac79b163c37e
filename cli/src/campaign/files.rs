//! The campaign's files: `runs.csv` and `runs.parquet` (one row per run, the same columns),
//! `summary.json`, `theta_bands.svg`; and the shard files (`shard-I-of-N.json`) that `sagnac mc
//! merge` reads. Every file is written atomically.
//!
//! Shard files are JSON: serde_json writes each f64 as its shortest round-trip decimal and,
//! with `float_roundtrip`, reads it back to the same bits, so a merged campaign equals the
//! single-process one bit for bit.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

use parquet::basic::Compression;
use parquet::data_type::{DoubleType, Int64Type};
use parquet::file::properties::WriterProperties;
use parquet::file::writer::SerializedFileWriter;
use parquet::schema::parser::parse_message_type;

use super::columns::{Value, columns, row_values};
use super::{Campaign, ShardResult, stats};
use crate::io::atomic;

/// What a shard file says it is (checked before its rows are trusted).
const SHARD_FORMAT: &str = "sagnac-mc-shard/1";

/// The files of a campaign, as [`write_campaign`] writes them.
pub const CAMPAIGN_FILES: [&str; 4] = [
    "runs.csv",
    "runs.parquet",
    "summary.json",
    "theta_bands.svg",
];

fn csv_bytes(c: &Campaign) -> Vec<u8> {
    let mut out = Vec::new();
    let _ = writeln!(out, "{}", columns(&c.identity).join(","));
    for r in &c.rows {
        let cells: Vec<String> = row_values(r)
            .iter()
            .map(|v| match v {
                Value::Int(i) => i.to_string(),
                Value::F(x) => x.to_string(),
            })
            .collect();
        let _ = writeln!(out, "{}", cells.join(","));
    }
    out
}

/// The Parquet file: one row group, plain encoding, uncompressed (no codec is compiled in;
/// a campaign's rows are small next to its compute).
fn write_parquet(
    file: &mut std::fs::File,
    c: &Campaign,
) -> Result<(), parquet::errors::ParquetError> {
    let cols = columns(&c.identity);
    let values: Vec<Vec<Value>> = c.rows.iter().map(row_values).collect();
    let proto: Vec<Value> = match values.first() {
        Some(v) => v.clone(),
        None => return Err(parquet::errors::ParquetError::General("no rows".into())),
    };
    let fields: Vec<String> = cols
        .iter()
        .zip(&proto)
        .map(|(name, v)| match v {
            Value::Int(_) => format!("required int64 {name} (INTEGER(64,false));"),
            Value::F(_) => format!("required double {name};"),
        })
        .collect();
    let schema = Arc::new(parse_message_type(&format!(
        "message sagnac_mc_runs {{ {} }}",
        fields.join(" ")
    ))?);
    let props = Arc::new(
        WriterProperties::builder()
            .set_compression(Compression::UNCOMPRESSED)
            .set_created_by(format!("sagnac {}", env!("CARGO_PKG_VERSION")))
            .build(),
    );
    let mut w = SerializedFileWriter::new(file, schema, props)?;
    let mut rg = w.next_row_group()?;
    let mut j = 0;
    while let Some(mut col) = rg.next_column()? {
        match proto[j] {
            Value::Int(_) => {
                // u64 in an INT64 column marked unsigned: the bits, reinterpreted.
                let v: Vec<i64> = values
                    .iter()
                    .map(|r| match r[j] {
                        Value::Int(i) => i as i64,
                        Value::F(x) => x as i64,
                    })
                    .collect();
                col.typed::<Int64Type>().write_batch(&v, None, None)?;
            }
            Value::F(_) => {
                let v: Vec<f64> = values.iter().map(|r| r[j].as_f64()).collect();
                col.typed::<DoubleType>().write_batch(&v, None, None)?;
            }
        }
        col.close()?;
        j += 1;
    }
    rg.close()?;
    w.close()?;
    Ok(())
}

/// Write the campaign's four files into `dir` (created if missing); returns their paths.
pub fn write_campaign(dir: &Path, c: &Campaign) -> Result<Vec<PathBuf>, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    let summary = stats::summary(c);
    let json = serde_json::to_string_pretty(&summary).map_err(|e| e.to_string())? + "\n";
    let svg = super::bands::svg(&summary)?;
    let paths: Vec<PathBuf> = CAMPAIGN_FILES.iter().map(|f| dir.join(f)).collect();
    let io = |p: &Path, e: std::io::Error| format!("writing {}: {e}", p.display());
    atomic::write(&paths[0], &csv_bytes(c)).map_err(|e| io(&paths[0], e))?;
    atomic::write_with(&paths[1], |f| {
        write_parquet(f, c).map_err(std::io::Error::other)
    })
    .map_err(|e| io(&paths[1], e))?;
    atomic::write(&paths[2], json.as_bytes()).map_err(|e| io(&paths[2], e))?;
    atomic::write(&paths[3], svg.as_bytes()).map_err(|e| io(&paths[3], e))?;
    Ok(paths)
}

/// `shard-00003-of-00064.json`: sorts by index in a listing.
pub fn shard_file_name(s: super::Shard) -> String {
    format!("shard-{:05}-of-{:05}.json", s.index, s.count)
}

#[derive(serde::Serialize, serde::Deserialize)]
struct ShardFile {
    format: String,
    result: ShardResult,
}

/// Write a shard's file into `dir`; returns its path.
pub fn write_shard(dir: &Path, s: &ShardResult) -> Result<PathBuf, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("creating {}: {e}", dir.display()))?;
    let path = dir.join(shard_file_name(s.shard));
    let file = ShardFile {
        format: SHARD_FORMAT.into(),
        result: s.clone(),
    };
    let json = serde_json::to_vec(&file).map_err(|e| e.to_string())?;
    atomic::write(&path, &json).map_err(|e| format!("writing {}: {e}", path.display()))?;
    Ok(path)
}

/// Read a shard file. `Err` is the user's input (not a shard, or damaged).
pub fn read_shard(path: &Path) -> Result<ShardResult, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("reading {}: {e}", path.display()))?;
    let v: serde_json::Value = serde_json::from_slice(&bytes)
        .map_err(|e| format!("{}: not a shard file ({e})", path.display()))?;
    if v.get("format").and_then(|f| f.as_str()) != Some(SHARD_FORMAT) {
        return Err(format!(
            "{}: not a sagnac mc shard file (expected \"format\": \"{SHARD_FORMAT}\")",
            path.display()
        ));
    }
    // Parse from the bytes (not the Value) so floats go through the exact reader once.
    let f: ShardFile = serde_json::from_slice(&bytes)
        .map_err(|e| format!("{}: damaged shard file ({e})", path.display()))?;
    Ok(f.result)
}
