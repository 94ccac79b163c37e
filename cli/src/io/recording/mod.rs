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

use sagnac_runtime::analysis::{AnalysisError, BYTES_PER_SAMPLE, RateMean, Theta, ThetaBuilder};

use crate::error::Error;
use crate::io::sampling::FirstSteps;
use crate::number::sig6;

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

/// Open a recording: a regular file only (a FIFO would block, `/dev/zero` never ends),
/// recorded as an input (no output of the command may name it).
fn open(path: &Path) -> Result<File, Error> {
    crate::io::guard::input(path, "the recording");
    sagnac_compiler::files::open_regular(path)
        .map_err(|e| Error::Io(format!("{}: {e}", path.display())))
}

/// Longest CSV line read (bytes): a bound on what one line may cost.
const MAX_LINE_BYTES: u64 = 1 << 20;

/// Steps of a time column may differ from the median step ([`crate::io::sampling`]) by at most
/// this fraction, in every command (`allan`, `identify`, `calibrate`, `compensate`, `compare`).
pub const MAX_JITTER: f64 = 0.01;

/// Whether a time step `step` is regular sampling at period `dt` ([`MAX_JITTER`]).
pub fn regular_step(step: f64, dt: f64) -> bool {
    (step - dt).abs() <= MAX_JITTER * dt
}

/// The message for the first irregular step (`at` names the file and line).
pub fn irregular(at: &str, step: f64, dt: f64) -> Error {
    Error::Input(format!(
        "{at}: time step {} s, the median step is {} s: gaps and jitter over 1 % are not \
         supported (split the recording at the gap, or resample it)",
        sig6(step),
        sig6(dt)
    ))
}

/// Stream the data lines of a CSV: `f(line, fields)` for each line that is not blank or a `#`
/// comment, fields split at commas and trimmed (no quoting: recordings are numbers). A UTF-8
/// byte-order mark is dropped; lines are bounded by [`MAX_LINE_BYTES`].
fn csv_lines(
    path: &Path,
    mut f: impl FnMut(usize, &[&str]) -> Result<(), Error>,
) -> Result<(), Error> {
    use std::io::{BufRead as _, Read as _};
    let shown = path.display();
    let mut reader = BufReader::with_capacity(1 << 16, open(path)?);
    let mut buf = Vec::new();
    let mut lineno = 0usize;
    loop {
        buf.clear();
        let n = (&mut reader)
            .take(MAX_LINE_BYTES + 1)
            .read_until(b'\n', &mut buf)
            .map_err(|e| Error::Io(format!("{shown}:{}: {e}", lineno + 1)))?;
        if n == 0 {
            return Ok(());
        }
        lineno += 1;
        if buf.last() == Some(&b'\n') {
            buf.pop();
        } else if n as u64 > MAX_LINE_BYTES {
            return Err(Error::Input(format!(
                "{shown}:{lineno}: line longer than {MAX_LINE_BYTES} bytes"
            )));
        }
        if buf.last() == Some(&b'\r') {
            buf.pop();
        }
        let mut bytes = buf.as_slice();
        if lineno == 1 {
            bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
        }
        let text = std::str::from_utf8(bytes)
            .map_err(|_| Error::Input(format!("{shown}:{lineno}: not UTF-8 text")))?;
        let fields: Vec<&str> = text.split(',').map(str::trim).collect();
        let skip = match fields.as_slice() {
            [] | [""] => true,
            [first, ..] => first.starts_with('#'),
        };
        if !skip {
            f(lineno, &fields)?;
        }
    }
}

/// Push onto a growing column, failing cleanly (not aborting) when memory runs out.
fn push_checked(v: &mut Vec<f64>, x: f64, shown: &impl std::fmt::Display) -> Result<(), Error> {
    v.try_reserve(1).map_err(|_| {
        Error::Io(format!(
            "{shown}: out of memory after {} rows; the recording is too large to load",
            v.len()
        ))
    })?;
    v.push(x);
    Ok(())
}

/// Read a CSV or `.npy` file completely.
pub fn read_table(path: &Path) -> Result<Table, Error> {
    if is_npy(path) {
        read_npy_table(path)
    } else {
        read_csv(path)
    }
}

fn read_csv(path: &Path) -> Result<Table, Error> {
    let shown = path.display();
    let mut names: Option<Vec<String>> = None;
    let mut named = false;
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut lines = Vec::new();
    csv_lines(path, |lineno, fields| {
        if names.is_none() {
            if fields.iter().any(|f| f.parse::<f64>().is_err()) {
                if let Some((i, n)) = fields
                    .iter()
                    .enumerate()
                    .find(|(i, n)| fields[..*i].contains(n))
                {
                    return Err(Error::Input(format!(
                        "{shown}:{lineno}: column {} repeats the name `{n}`",
                        i + 1
                    )));
                }
                names = Some(fields.iter().map(|s| s.to_string()).collect());
                named = true;
                columns = vec![Vec::new(); fields.len()];
                return Ok(());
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
            push_checked(&mut columns[c], v, &shown)?;
        }
        lines.try_reserve(1).map_err(|_| {
            Error::Io(format!(
                "{shown}: out of memory; the recording is too large to load"
            ))
        })?;
        lines.push(lineno);
        Ok(())
    })?;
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

/// The number of rows of a `.npy` file, from its header.
pub fn npy_rows(path: &Path) -> Result<u64, Error> {
    Ok(npy_info(path)?.rows as u64)
}

fn read_npy_table(path: &Path) -> Result<Table, Error> {
    let info = npy_info(path)?;
    crate::io::memory::ensure(
        &path.display().to_string(),
        "loading",
        info.rows as u64,
        8 * info.cols.max(1) as u64,
    )?;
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
            "--rate must be a positive number of Hz, got {}",
            sig6(rate)
        )))
    }
}

/// Load one column of a recording into θ (mean removed; integer `.npy` exactly).
pub fn load_theta(path: &Path, opts: &ReadOptions) -> Result<Loaded, Error> {
    if !(opts.scale.is_finite() && opts.scale != 0.0) {
        return Err(Error::Input(format!(
            "--scale must be finite and non-zero, got {}",
            sig6(opts.scale)
        )));
    }
    if is_npy(path) {
        load_npy(path, opts)
    } else {
        load_csv(path, opts)
    }
}

/// The header of a CSV recording (None: bare numbers) and the number of its columns, from
/// its first data line.
fn csv_header(path: &Path) -> Result<(Option<Vec<String>>, usize), Error> {
    let shown = path.display();
    let mut first: Option<(Option<Vec<String>>, usize)> = None;
    let stop = Error::Io(String::new());
    let r = csv_lines(path, |lineno, fields| {
        if fields.iter().any(|f| f.parse::<f64>().is_err()) {
            if let Some((i, n)) = fields
                .iter()
                .enumerate()
                .find(|(i, n)| fields[..*i].contains(n))
            {
                return Err(Error::Input(format!(
                    "{shown}:{lineno}: column {} repeats the name `{n}`",
                    i + 1
                )));
            }
            first = Some((
                Some(fields.iter().map(|s| s.to_string()).collect()),
                fields.len(),
            ));
        } else {
            first = Some((None, fields.len()));
        }
        Err(stop.clone())
    });
    match r {
        Err(e) if e != stop => Err(e),
        _ => first.ok_or_else(|| Error::Input(format!("{shown}: no data"))),
    }
}

/// One column of a CSV recording into θ, streamed in two passes like a `.npy` (pass 1: the
/// mean and the time span; pass 2: θ and the time-step check), so only θ is in memory and a
/// CSV and a `.npy` of the same values give the same θ, bit for bit.
fn load_csv(path: &Path, opts: &ReadOptions) -> Result<Loaded, Error> {
    let shown = path.display().to_string();
    let (header, ncols) = csv_header(path)?;
    let names: Vec<String> = header
        .clone()
        .unwrap_or_else(|| (0..ncols).map(|c| c.to_string()).collect());
    let table = Table {
        names: names.clone(),
        columns: vec![Vec::new(); ncols],
        lines: Vec::new(),
        named: header.is_some(),
    };
    let time = table.time_column();
    let col = match &opts.column {
        Some(sel) => table.find(sel)?,
        None => {
            let data: Vec<usize> = (0..names.len()).filter(|&c| Some(c) != time).collect();
            match data.as_slice() {
                [c] => *c,
                _ => {
                    return Err(Error::Input(format!(
                        "{shown}: several data columns; choose one with --column (columns: {})",
                        names.join(", ")
                    )));
                }
            }
        }
    };
    let time = if opts.rate.is_some() { None } else { time };
    if opts.rate.is_none() && time.is_none() {
        return Err(Error::Input(format!(
            "{shown}: no time column (t_s); give the sample rate with --rate HZ"
        )));
    }
    // Pass 1: values parse, the mean, the count, the time span.
    let mut mean = RateMean::new();
    let mut count = 0usize;
    let (mut t0, mut t_last) = (f64::NAN, f64::NAN);
    let mut first_steps = FirstSteps::new();
    let mut seen_header = header.is_none();
    let mut line_of_first = 0usize;
    let parse = |lineno: usize, fields: &[&str], c: usize| -> Result<f64, Error> {
        if fields.len() != ncols {
            return Err(Error::Input(format!(
                "{shown}:{lineno}: {} fields, expected {ncols}",
                fields.len()
            )));
        }
        fields[c]
            .parse::<f64>()
            .map_err(|_| Error::Input(format!("{shown}:{lineno}: `{}` is not a number", fields[c])))
    };
    csv_lines(path, |lineno, fields| {
        if !seen_header {
            seen_header = true;
            return Ok(());
        }
        for c in 0..ncols {
            parse(lineno, fields, c)?;
        }
        let y = parse(lineno, fields, col)?;
        mean.push(y)
            .map_err(|e| analysis_err(&shown, e, |_| Some(lineno)))?;
        if let Some(tc) = time {
            let t = parse(lineno, fields, tc)?;
            if count == 0 {
                t0 = t;
                line_of_first = lineno;
            }
            t_last = t;
            first_steps.push(t);
        }
        count += 1;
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
                    "{shown}:{line_of_first}: time column does not increase"
                )));
            }
            dt
        }
    };
    crate::io::memory::ensure(&shown, "analysing", count as u64, BYTES_PER_SAMPLE)?;
    // Pass 2: θ, and every time step against the median step.
    let period = first_steps.median();
    let mut builder = ThetaBuilder::f64(mean.mean(), dt, opts.scale, count)
        .map_err(|e| analysis_err(&shown, e, |_| None))?;
    let mut t_prev = f64::NAN;
    let mut seen_header = header.is_none();
    csv_lines(path, |lineno, fields| {
        if !seen_header {
            seen_header = true;
            return Ok(());
        }
        let y = parse(lineno, fields, col)?;
        builder
            .push(y)
            .map_err(|e| analysis_err(&shown, e, |_| Some(lineno)))?;
        if let Some(tc) = time {
            let t = parse(lineno, fields, tc)?;
            if !t_prev.is_nan() && !regular_step(t - t_prev, period) {
                return Err(irregular(&format!("{shown}:{lineno}"), t - t_prev, period));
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
        column: names[col].clone(),
        samples: count,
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
    let mut first_steps = FirstSteps::new();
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
            first_steps.push(t);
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
    crate::io::memory::ensure(&shown, "analysing", count as u64, BYTES_PER_SAMPLE)?;
    // Pass 2: θ, and the time-step check now that dt is known.
    let mut builder = if integer {
        let n = count as i128;
        let off = (2 * isum + isum.signum() * n) / (2 * n);
        ThetaBuilder::i64(off as i64, dt, opts.scale, count)
    } else {
        ThetaBuilder::f64(mean.mean(), dt, opts.scale, count)
    }
    .map_err(|e| analysis_err(&shown, e, |_| None))?;
    let period = first_steps.median();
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
            if r > 0 && !regular_step(t - t_prev, period) {
                return Err(irregular(&format!("{shown}: row {r}"), t - t_prev, period));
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

/// An upper bound on the number of data rows of a recording, without loading it: the header
/// of a `.npy`, the line count of a CSV (streamed).
pub fn rows_at_most(path: &Path) -> Result<u64, Error> {
    use std::io::Read as _;
    if path
        .extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("npy"))
    {
        return npy_rows(path);
    }
    crate::io::guard::input(path, "the recording");
    let mut f = sagnac_compiler::files::open_regular(path)
        .map_err(|e| Error::Io(format!("{}: {e}", path.display())))?;
    let mut buf = vec![0u8; 1 << 16];
    let mut lines = 1u64;
    loop {
        let n = f
            .read(&mut buf)
            .map_err(|e| Error::Io(format!("{}: {e}", path.display())))?;
        if n == 0 {
            return Ok(lines);
        }
        lines += buf[..n].iter().filter(|b| **b == b'\n').count() as u64;
    }
}

#[cfg(test)]
mod tests;
