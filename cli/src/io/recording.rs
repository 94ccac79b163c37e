//! Reading gyro recordings: CSV (header or bare numbers, `#` comments) and NumPy `.npy`
//! (1-D, or 2-D one row per sample; f64, f32, i8–i64, u8–u32).
//!
//! Two ways in: [`read_table`] loads every column as f64 (small files, several columns), and
//! [`load_theta`] streams one column straight into the analysis angle θ in two passes (mean,
//! then cumulative sum), so a 24 h / 1 kHz `.npy` needs only θ in memory. Integer `.npy`
//! data take the exact i64 path.

use std::fs::File;
use std::io::BufReader;
use std::path::{Path, PathBuf};

use sagnac_runtime::analysis::{AnalysisError, RateMean, Theta, ThetaBuilder};

use crate::error::Error;

/// Column chosen by name (CSV header) or 0-based index.
#[derive(Debug, Clone, PartialEq)]
pub enum ColumnSel {
    Name(String),
    Index(usize),
}

impl std::str::FromStr for ColumnSel {
    type Err = std::convert::Infallible;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Ok(match s.parse::<usize>() {
            Ok(i) => ColumnSel::Index(i),
            Err(_) => ColumnSel::Name(s.to_string()),
        })
    }
}

/// Names accepted for a time column (seconds).
const TIME_NAMES: [&str; 4] = ["t_s", "time_s", "t", "time"];

/// A whole table in memory.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    /// Column names (`"0"`, `"1"`, … when the file has none).
    pub names: Vec<String>,
    /// The values, one vector per column.
    pub columns: Vec<Vec<f64>>,
    /// 1-based file line of each row (CSV), for error messages; empty for `.npy`.
    pub lines: Vec<usize>,
    /// True when the file had a header naming the columns.
    pub named: bool,
}

impl Table {
    /// Number of data rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }
    /// Index of `sel`, or an error listing what exists.
    pub fn find(&self, sel: &ColumnSel) -> Result<usize, Error> {
        let idx = match sel {
            ColumnSel::Index(i) => (*i < self.names.len()).then_some(*i),
            ColumnSel::Name(n) => self.names.iter().position(|c| c == n),
        };
        idx.ok_or_else(|| {
            Error::Input(format!(
                "no column {} (columns: {})",
                match sel {
                    ColumnSel::Index(i) => i.to_string(),
                    ColumnSel::Name(n) => format!("`{n}`"),
                },
                self.names.join(", ")
            ))
        })
    }
    /// The time column, if one is named like one.
    pub fn time_column(&self) -> Option<usize> {
        if !self.named {
            return None;
        }
        self.names
            .iter()
            .position(|n| TIME_NAMES.contains(&n.as_str()))
    }
}

fn is_npy(path: &Path) -> bool {
    path.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("npy"))
}

fn open(path: &Path) -> Result<File, Error> {
    File::open(path).map_err(|e| Error::Io(format!("{}: {e}", path.display())))
}

/// Read a CSV or `.npy` file completely.
pub fn read_table(path: &Path) -> Result<Table, Error> {
    if is_npy(path) {
        read_npy_table(path)
    } else {
        read_csv(path)
    }
}

/// A CSV reader as the recordings are written: numbers, no quoting, fields trimmed, rows of
/// any length (checked here, naming the line). `#` comments are skipped by [`fields_of`]: the
/// csv crate's own comment handling does not count comment lines in its positions.
fn csv_reader(bytes: &[u8]) -> csv::Reader<&[u8]> {
    csv::ReaderBuilder::new()
        .has_headers(false)
        .flexible(true)
        .trim(csv::Trim::All)
        .quoting(false)
        .from_reader(bytes)
}

/// 1-based file lines of the csv crate's records. Its own line numbers leave out blank lines,
/// and a record's byte offset is where the blank lines before it begin, so the line is counted
/// from the first byte after them.
struct LineIndex<'a> {
    bytes: &'a [u8],
    newlines: Vec<usize>,
}

impl LineIndex<'_> {
    fn new(bytes: &[u8]) -> LineIndex<'_> {
        let newlines = bytes
            .iter()
            .enumerate()
            .filter(|(_, b)| **b == b'\n')
            .map(|(i, _)| i)
            .collect();
        LineIndex { bytes, newlines }
    }

    fn line(&self, pos: &csv::Position) -> usize {
        let start = usize::try_from(pos.byte()).unwrap_or(usize::MAX);
        let skip = self.bytes.get(start..).map_or(0, |rest| {
            rest.iter()
                .take_while(|b| matches!(b, b'\n' | b'\r'))
                .count()
        });
        self.newlines.partition_point(|&nl| nl < start + skip) + 1
    }
}

/// The record's fields as text, or None for a blank or comment line.
fn fields_of<'r>(
    rec: &'r csv::ByteRecord,
    shown: &impl std::fmt::Display,
    lineno: u64,
) -> Result<Option<Vec<&'r str>>, Error> {
    let fields = rec
        .iter()
        .map(std::str::from_utf8)
        .collect::<Result<Vec<&str>, _>>()
        .map_err(|_| Error::Input(format!("{shown}:{lineno}: not UTF-8 text")))?;
    let skip = match fields.as_slice() {
        [] | [""] => true,
        [first, ..] => first.starts_with('#'),
    };
    Ok((!skip).then_some(fields))
}

fn read_csv(path: &Path) -> Result<Table, Error> {
    let shown = path.display();
    let bytes = std::fs::read(path).map_err(|e| Error::Io(format!("{shown}: {e}")))?;
    let index = LineIndex::new(&bytes);
    let mut reader = csv_reader(&bytes);
    let mut names: Option<Vec<String>> = None;
    let mut named = false;
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut lines = Vec::new();
    let mut rec = csv::ByteRecord::new();
    loop {
        let more = reader.read_byte_record(&mut rec).map_err(|e| {
            let line = e.position().map_or(0, |p| index.line(p));
            match e.kind() {
                csv::ErrorKind::Io(io) if io.kind() == std::io::ErrorKind::InvalidData => {
                    Error::Input(format!("{shown}:{line}: not UTF-8 text"))
                }
                csv::ErrorKind::Io(io) => Error::Io(format!("{shown}:{line}: {io}")),
                _ => Error::Input(format!("{shown}:{line}: {e}")),
            }
        })?;
        if !more {
            break;
        }
        let lineno = rec.position().map_or(0, |p| index.line(p));
        let Some(fields) = fields_of(&rec, &shown, lineno as u64)? else {
            continue;
        };
        if names.is_none() {
            if fields.iter().any(|f| f.parse::<f64>().is_err()) {
                names = Some(fields.iter().map(|s| s.to_string()).collect());
                named = true;
                columns = vec![Vec::new(); fields.len()];
                continue;
            }
            names = Some((0..fields.len()).map(|c| c.to_string()).collect());
            columns = vec![Vec::new(); fields.len()];
        }
        if fields.len() != columns.len() {
            return Err(Error::Input(format!(
                "{shown}:{lineno}: {} fields, expected {}",
                fields.len(),
                columns.len()
            )));
        }
        for (c, f) in fields.iter().enumerate() {
            let v: f64 = f
                .parse()
                .map_err(|_| Error::Input(format!("{shown}:{lineno}: `{f}` is not a number")))?;
            columns[c].push(v);
        }
        lines.push(lineno);
    }
    let names = names.ok_or_else(|| Error::Input(format!("{shown}: no data")))?;
    Ok(Table {
        names,
        columns,
        lines,
        named,
    })
}

/// Element type of a `.npy` file, reduced to what the analysis distinguishes.
#[derive(Debug, Clone, Copy, PartialEq)]
enum NpyKind {
    F64,
    F32,
    I8,
    I16,
    I32,
    I64,
    U8,
    U16,
    U32,
}

struct NpyInfo {
    kind: NpyKind,
    rows: usize,
    cols: usize,
    fortran: bool,
}

fn npy_info(path: &Path) -> Result<NpyInfo, Error> {
    let shown = path.display();
    let f = npyz::NpyFile::new(BufReader::new(open(path)?))
        .map_err(|e| Error::Input(format!("{shown}: not a readable .npy file: {e}")))?;
    let npyz::DType::Plain(ts) = f.dtype() else {
        return Err(Error::Input(format!(
            "{shown}: structured .npy arrays are not supported; save a plain 1-D or 2-D array"
        )));
    };
    use npyz::TypeChar as T;
    let kind = match (ts.type_char(), ts.num_bytes()) {
        (T::Float, Some(8)) => NpyKind::F64,
        (T::Float, Some(4)) => NpyKind::F32,
        (T::Int, Some(1)) => NpyKind::I8,
        (T::Int, Some(2)) => NpyKind::I16,
        (T::Int, Some(4)) => NpyKind::I32,
        (T::Int, Some(8)) => NpyKind::I64,
        (T::Uint, Some(1)) => NpyKind::U8,
        (T::Uint, Some(2)) => NpyKind::U16,
        (T::Uint, Some(4)) => NpyKind::U32,
        _ => {
            return Err(Error::Input(format!(
                "{shown}: dtype {ts} not supported (f8, f4, i1–i8, u1–u4)"
            )));
        }
    };
    let (rows, cols) = match f.shape() {
        [n] => (*n, 1),
        [n, c] => (*n, *c),
        s => {
            return Err(Error::Input(format!(
                "{shown}: array of shape {s:?}; expected 1-D or 2-D (rows = samples)"
            )));
        }
    };
    let too_big = |_| Error::Input(format!("{shown}: array too large"));
    Ok(NpyInfo {
        kind,
        rows: usize::try_from(rows).map_err(too_big)?,
        cols: usize::try_from(cols).map_err(too_big)?,
        fortran: f.order() == npyz::Order::Fortran,
    })
}

/// A value from a `.npy` file: float or exact integer.
#[derive(Debug, Clone, Copy)]
enum Val {
    F(f64),
    I(i64),
}

impl Val {
    fn f64(self) -> f64 {
        match self {
            Val::F(v) => v,
            Val::I(v) => v as f64,
        }
    }
}

/// Stream every element as (row, col, value) in file order.
fn npy_scan(
    path: &Path,
    info: &NpyInfo,
    f: &mut dyn FnMut(usize, usize, Val) -> Result<(), Error>,
) -> Result<(), Error> {
    let shown = path.display();
    let file = npyz::NpyFile::new(BufReader::with_capacity(1 << 20, open(path)?))
        .map_err(|e| Error::Input(format!("{shown}: {e}")))?;
    let (rows, cols, fortran) = (info.rows, info.cols, info.fortran);
    let pos = move |i: usize| {
        if fortran {
            (i % rows.max(1), i / rows.max(1))
        } else {
            (i / cols.max(1), i % cols.max(1))
        }
    };
    let read_err = |e: std::io::Error| match e.kind() {
        std::io::ErrorKind::UnexpectedEof | std::io::ErrorKind::InvalidData => {
            Error::Input(format!("{shown}: truncated or corrupt data: {e}"))
        }
        _ => Error::Io(format!("{shown}: {e}")),
    };
    macro_rules! run {
        ($t:ty, $conv:expr) => {{
            let data = file
                .data::<$t>()
                .map_err(|e| Error::Input(format!("{shown}: {e}")))?;
            for (i, v) in data.enumerate() {
                let v = v.map_err(read_err)?;
                let (r, c) = pos(i);
                f(r, c, $conv(v))?;
            }
        }};
    }
    match info.kind {
        NpyKind::F64 => run!(f64, Val::F),
        NpyKind::F32 => run!(f32, |v: f32| Val::F(f64::from(v))),
        NpyKind::I8 => run!(i8, |v: i8| Val::I(i64::from(v))),
        NpyKind::I16 => run!(i16, |v: i16| Val::I(i64::from(v))),
        NpyKind::I32 => run!(i32, |v: i32| Val::I(i64::from(v))),
        NpyKind::I64 => run!(i64, Val::I),
        NpyKind::U8 => run!(u8, |v: u8| Val::I(i64::from(v))),
        NpyKind::U16 => run!(u16, |v: u16| Val::I(i64::from(v))),
        NpyKind::U32 => run!(u32, |v: u32| Val::I(i64::from(v))),
    }
    Ok(())
}

fn read_npy_table(path: &Path) -> Result<Table, Error> {
    let info = npy_info(path)?;
    let mut columns = vec![Vec::with_capacity(info.rows); info.cols];
    npy_scan(path, &info, &mut |_, c, v| {
        columns[c].push(v.f64());
        Ok(())
    })?;
    Ok(Table {
        names: (0..info.cols).map(|c| c.to_string()).collect(),
        columns,
        lines: Vec::new(),
        named: false,
    })
}

/// What [`load_theta`] should read.
#[derive(Debug, Clone)]
pub struct ReadOptions {
    /// The column to analyse (None: the only data column).
    pub column: Option<ColumnSel>,
    /// Sample rate in Hz; None: from the time column.
    pub rate: Option<f64>,
    /// Multiplies every sample (after reading, before analysis).
    pub scale: f64,
}

/// A recording as the analysis sees it.
pub struct Loaded {
    /// The integrated angle of the column.
    pub theta: Theta,
    /// Sample period, s.
    pub dt: f64,
    /// Description of the analysed column, for reports.
    pub column: String,
    /// Number of samples read.
    pub samples: usize,
    /// The file read.
    pub path: PathBuf,
}

fn analysis_err(shown: &str, e: AnalysisError, line_of: impl Fn(usize) -> Option<usize>) -> Error {
    match e {
        AnalysisError::NonFinite { index, value } => match line_of(index) {
            Some(l) => Error::Input(format!(
                "{shown}:{l}: sample {index} is {value} (NaN/inf and gaps are not allowed)"
            )),
            None => Error::Input(format!(
                "{shown}: sample {index} is {value} (NaN/inf and gaps are not allowed)"
            )),
        },
        AnalysisError::IntegerOverflow { index } => match line_of(index) {
            Some(l) => Error::Input(format!("{shown}:{l}: {e}")),
            None => Error::Input(format!(
                "{shown}: {}",
                AnalysisError::IntegerOverflow { index }
            )),
        },
        other => Error::Input(format!("{shown}: {other}")),
    }
}

fn rate_dt(rate: f64) -> Result<f64, Error> {
    if rate.is_finite() && rate > 0.0 {
        Ok(1.0 / rate)
    } else {
        Err(Error::Input(format!(
            "--rate must be a positive number of Hz, got {rate}"
        )))
    }
}

/// Sample period from a time column; rejects non-increasing time and gaps (a step more than
/// 1.5× or less than 0.5× the mean step), naming the sample.
fn dt_from_time(t: &[f64], where_: impl Fn(usize) -> String) -> Result<f64, Error> {
    if t.len() < 2 {
        return Err(Error::Input(format!(
            "{}: need at least 2 samples",
            where_(0)
        )));
    }
    let n = t.len();
    let dt = (t[n - 1] - t[0]) / (n - 1) as f64;
    if !(dt.is_finite() && dt > 0.0) {
        return Err(Error::Input(format!(
            "{}: time column does not increase",
            where_(0)
        )));
    }
    for i in 1..n {
        let step = t[i] - t[i - 1];
        if !(step > 0.5 * dt && step < 1.5 * dt) {
            return Err(Error::Input(format!(
                "{}: time step {step} s before sample {i}, expected {dt} s (gap or disorder; split the record)",
                where_(i)
            )));
        }
    }
    Ok(dt)
}

/// Load one column of a recording into θ (mean removed; integer `.npy` exactly).
pub fn load_theta(path: &Path, opts: &ReadOptions) -> Result<Loaded, Error> {
    if !(opts.scale.is_finite() && opts.scale != 0.0) {
        return Err(Error::Input(format!(
            "--scale must be finite and non-zero, got {}",
            opts.scale
        )));
    }
    if is_npy(path) {
        load_npy(path, opts)
    } else {
        load_csv(path, opts)
    }
}

fn load_csv(path: &Path, opts: &ReadOptions) -> Result<Loaded, Error> {
    let shown = path.display().to_string();
    let table = read_csv(path)?;
    let time = table.time_column();
    let col = match &opts.column {
        Some(sel) => table.find(sel)?,
        None => {
            let data: Vec<usize> = (0..table.names.len())
                .filter(|&c| Some(c) != time)
                .collect();
            match data.as_slice() {
                [c] => *c,
                _ => {
                    return Err(Error::Input(format!(
                        "{shown}: several data columns; choose one with --column (columns: {})",
                        table.names.join(", ")
                    )));
                }
            }
        }
    };
    let line_of = |i: usize| table.lines.get(i).copied();
    let dt = match (opts.rate, time) {
        (Some(r), _) => rate_dt(r)?,
        (None, Some(tc)) => dt_from_time(&table.columns[tc], |i| {
            format!("{shown}:{}", line_of(i).unwrap_or(0))
        })?,
        (None, None) => {
            return Err(Error::Input(format!(
                "{shown}: no time column (t_s); give the sample rate with --rate HZ"
            )));
        }
    };
    let y = &table.columns[col];
    let theta =
        Theta::from_rate_scaled(y, dt, opts.scale).map_err(|e| analysis_err(&shown, e, line_of))?;
    Ok(Loaded {
        theta,
        dt,
        column: table.names[col].clone(),
        samples: y.len(),
        path: path.to_path_buf(),
    })
}

/// The analysed column of a `.npy` file and its time column (without --rate, a 2-D array's
/// column 0 is taken as t_s: the layout `sagnac sim` writes).
fn npy_column(
    shown: &str,
    info: &NpyInfo,
    opts: &ReadOptions,
) -> Result<(usize, Option<usize>), Error> {
    let time = (opts.rate.is_none() && info.cols >= 2).then_some(0usize);
    let col = match &opts.column {
        Some(ColumnSel::Index(i)) if *i < info.cols => *i,
        Some(ColumnSel::Index(i)) => {
            return Err(Error::Input(format!(
                "{shown}: no column {i} ({} columns)",
                info.cols
            )));
        }
        Some(ColumnSel::Name(n)) => {
            return Err(Error::Input(format!(
                "{shown}: .npy files have no column names; give --column as an index (not `{n}`)"
            )));
        }
        None if info.cols == 1 => 0,
        None if info.cols == 2 && time == Some(0) => 1,
        None => {
            return Err(Error::Input(format!(
                "{shown}: {} columns; choose one with --column N (0-based)",
                info.cols
            )));
        }
    };
    if opts.rate.is_none() && time.is_none() {
        return Err(Error::Input(format!(
            "{shown}: a 1-D .npy has no time column; give the sample rate with --rate HZ"
        )));
    }
    if time == Some(col) {
        return Err(Error::Input(format!(
            "{shown}: column {col} is the time column"
        )));
    }
    Ok((col, time))
}

fn load_npy(path: &Path, opts: &ReadOptions) -> Result<Loaded, Error> {
    let shown = path.display().to_string();
    let info = npy_info(path)?;
    let (col, time) = npy_column(&shown, &info, opts)?;
    let integer = !matches!(info.kind, NpyKind::F64 | NpyKind::F32);
    // Pass 1: mean (exact for integers), non-finite check, time span.
    let mut mean = RateMean::new();
    let mut isum: i128 = 0;
    let mut count = 0usize;
    let (mut t0, mut t_last) = (f64::NAN, f64::NAN);
    npy_scan(path, &info, &mut |r, c, v| {
        if c == col {
            match v {
                Val::I(i) => isum += i128::from(i),
                Val::F(x) => mean
                    .push(x)
                    .map_err(|e| analysis_err(&shown, e, |_| None))?,
            }
            count += 1;
        }
        if Some(c) == time {
            let t = v.f64();
            if r == 0 {
                t0 = t;
            }
            t_last = t;
        }
        Ok(())
    })?;
    if count < 2 {
        return Err(Error::Input(format!(
            "{shown}: {count} samples; need at least 2"
        )));
    }
    let dt = match opts.rate {
        Some(r) => rate_dt(r)?,
        None => {
            let dt = (t_last - t0) / (count - 1) as f64;
            if !(dt.is_finite() && dt > 0.0) {
                return Err(Error::Input(format!(
                    "{shown}: column 0 is not an increasing time; give --rate HZ"
                )));
            }
            dt
        }
    };
    // Pass 2: θ, and the time-step check now that dt is known.
    let mut builder = if integer {
        let n = count as i128;
        let off = (2 * isum + isum.signum() * n) / (2 * n);
        ThetaBuilder::i64(off as i64, dt, opts.scale, count)
    } else {
        ThetaBuilder::f64(mean.mean(), dt, opts.scale, count)
    }
    .map_err(|e| analysis_err(&shown, e, |_| None))?;
    let mut t_prev = f64::NAN;
    npy_scan(path, &info, &mut |r, c, v| {
        if c == col {
            match v {
                Val::I(i) => builder.push_i64(i),
                Val::F(x) => builder.push(x),
            }
            .map_err(|e| analysis_err(&shown, e, |_| None))?;
        }
        if Some(c) == time {
            let t = v.f64();
            if r > 0 {
                let step = t - t_prev;
                if !(step > 0.5 * dt && step < 1.5 * dt) {
                    return Err(Error::Input(format!(
                        "{shown}: time step {step} s before sample {r}, expected {dt} s (gap or disorder; split the record, or give --rate)"
                    )));
                }
            }
            t_prev = t;
        }
        Ok(())
    })?;
    let theta = builder
        .finish()
        .map_err(|e| analysis_err(&shown, e, |_| None))?;
    Ok(Loaded {
        theta,
        dt,
        column: format!("column {col}"),
        samples: count,
        path: path.to_path_buf(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csv_file(text: &str) -> (tempfile::TempDir, PathBuf) {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.csv");
        std::fs::write(&p, text).unwrap();
        (dir, p)
    }

    #[test]
    fn header_comments_and_line_numbers() {
        let (_d, p) = csv_file("# a comment\nt_s, rate\n\n0, 1.5\n  # indented\n0.5,2\n");
        let t = read_table(&p).unwrap();
        assert!(t.named);
        assert_eq!(t.names, ["t_s", "rate"]);
        assert_eq!(t.columns, [vec![0.0, 0.5], vec![1.5, 2.0]]);
        assert_eq!(t.lines, [4, 6]);
        assert_eq!(t.time_column(), Some(0));
        assert_eq!(t.find(&ColumnSel::Name("rate".into())).unwrap(), 1);
        let e = t.find(&ColumnSel::Index(5)).unwrap_err();
        assert_eq!(e.message().unwrap(), "no column 5 (columns: t_s, rate)");
    }

    #[test]
    fn errors_name_the_line() {
        let (_d, p) = csv_file("1\n2\n\nx\n");
        let e = read_table(&p).unwrap_err();
        assert_eq!(
            e.message().unwrap(),
            format!("{}:4: `x` is not a number", p.display())
        );
        let (_d, p) = csv_file("1,2\n3\n");
        let e = read_table(&p).unwrap_err();
        assert_eq!(
            e.message().unwrap(),
            format!("{}:2: 1 fields, expected 2", p.display())
        );
        let (_d, p) = csv_file("1\n\u{0}\n");
        assert_eq!(read_table(&p).unwrap_err().exit_code(), 1);
        let (_d, p) = csv_file("# nothing\n");
        assert!(
            read_table(&p)
                .unwrap_err()
                .message()
                .unwrap()
                .ends_with(": no data")
        );
    }

    #[test]
    fn not_utf8() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.csv");
        std::fs::write(&p, b"1\n\xff\xfe\n").unwrap();
        let e = read_table(&p).unwrap_err();
        assert_eq!(
            e.message().unwrap(),
            format!("{}:2: not UTF-8 text", p.display())
        );
    }

    #[test]
    fn theta_from_a_bare_column() {
        let (_d, p) = csv_file("1\n2\n3\n4\n");
        let opts = ReadOptions {
            column: None,
            rate: Some(10.0),
            scale: 2.0,
        };
        let l = load_theta(&p, &opts).unwrap();
        assert_eq!((l.samples, l.dt, l.column.as_str()), (4, 0.1, "0"));
        let no_rate = ReadOptions { rate: None, ..opts };
        let e = load_theta(&p, &no_rate).err().unwrap();
        assert!(
            e.message()
                .unwrap()
                .ends_with("give the sample rate with --rate HZ")
        );
    }
}
