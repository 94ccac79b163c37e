//! CSV recordings: read in large blocks, split into lines and fields without allocating,
//! numbers parsed by fast-float2 (correctly rounded, the same values as `str::parse`), line
//! numbers kept for every error. One pass: the analysed column (and the time column) are
//! kept as f64, then fed to θ exactly as a `.npy` of the same values.

use std::io::Read as _;
use std::path::Path;

use sagnac_runtime::analysis::{AnalysisError, BYTES_PER_SAMPLE, RateMean, ThetaBuilder};

use super::csv_fast::{MAX_LINE_BYTES, MIN_BYTES_PER_THREAD, number};
use super::{
    Loaded, ReadOptions, StepCheck, Table, TimeSpan, analysis_err, open, push_checked, rate_dt,
};
use crate::error::Error;

/// Bytes read at a time.
const READ_BYTES: usize = 1 << 20;

/// The trimmed fields of one line (ranges into it: no allocation per line).
pub(super) struct Fields<'a> {
    text: &'a str,
    ranges: &'a [(usize, usize)],
}

impl<'a> Fields<'a> {
    pub(super) fn len(&self) -> usize {
        self.ranges.len()
    }
    pub(super) fn get(&self, i: usize) -> &'a str {
        let (a, b) = self.ranges[i];
        &self.text[a..b]
    }
    pub(super) fn iter(&self) -> impl Iterator<Item = &'a str> + '_ {
        (0..self.len()).map(|i| self.get(i))
    }
}

/// Stream the data lines of a CSV: `f(line, fields)` for each line that is not blank or a `#`
/// comment, fields split at commas and trimmed (no quoting: recordings are numbers). A UTF-8
/// byte-order mark is dropped; lines are bounded by [`MAX_LINE_BYTES`].
pub(super) fn csv_lines(
    path: &Path,
    mut f: impl FnMut(usize, &Fields<'_>) -> Result<(), Error>,
) -> Result<(), Error> {
    let shown = path.display();
    let mut file = open(path)?;
    let mut buf: Vec<u8> = Vec::with_capacity(READ_BYTES + MAX_LINE_BYTES);
    let mut ranges: Vec<(usize, usize)> = Vec::new();
    let mut lineno = 0usize;
    let mut eof = false;
    let mut start = 0usize; // first unprocessed byte of buf
    loop {
        // Refill: keep the partial line, read another block.
        if !eof {
            buf.drain(..start);
            start = 0;
            let old = buf.len();
            buf.resize(old + READ_BYTES, 0);
            let n = file
                .read(&mut buf[old..])
                .map_err(|e| Error::Io(format!("{shown}:{}: {e}", lineno + 1)))?;
            buf.truncate(old + n);
            eof = n == 0;
        }
        let mut rest = &buf[start..];
        loop {
            let (line, next) = match rest.iter().position(|&b| b == b'\n') {
                Some(i) => (&rest[..i], i + 1),
                None if eof && !rest.is_empty() => (rest, rest.len()),
                None => break,
            };
            lineno += 1;
            if line.len() > MAX_LINE_BYTES {
                return Err(Error::Input(format!(
                    "{shown}:{lineno}: line longer than {MAX_LINE_BYTES} bytes"
                )));
            }
            let mut bytes = line.strip_suffix(b"\r").unwrap_or(line);
            if lineno == 1 {
                bytes = bytes.strip_prefix(b"\xef\xbb\xbf").unwrap_or(bytes);
            }
            let text = std::str::from_utf8(bytes)
                .map_err(|_| Error::Input(format!("{shown}:{lineno}: not UTF-8 text")))?;
            ranges.clear();
            let base = text.as_ptr() as usize;
            for piece in text.split(',') {
                let t = piece.trim();
                let a = t.as_ptr() as usize - base;
                ranges.push((a, a + t.len()));
            }
            let fields = Fields {
                text,
                ranges: &ranges,
            };
            let skip =
                fields.len() == 1 && fields.get(0).is_empty() || fields.get(0).starts_with('#');
            if !skip {
                f(lineno, &fields)?;
            }
            start += next;
            rest = &rest[next..];
        }
        if eof {
            return Ok(());
        }
        if buf.len() - start > MAX_LINE_BYTES {
            return Err(Error::Input(format!(
                "{shown}:{}: line longer than {MAX_LINE_BYTES} bytes",
                lineno + 1
            )));
        }
    }
}

/// The header's names when a line is one (some field is no number), refusing repeats.
fn header_names(
    shown: &str,
    lineno: usize,
    fields: &Fields<'_>,
) -> Result<Option<Vec<String>>, Error> {
    if fields.iter().all(|f| f.parse::<f64>().is_ok()) {
        return Ok(None);
    }
    let names: Vec<String> = fields.iter().map(str::to_string).collect();
    if let Some((i, n)) = names
        .iter()
        .enumerate()
        .find(|(i, n)| names[..*i].contains(n))
    {
        return Err(Error::Input(format!(
            "{shown}:{lineno}: column {} repeats the name `{n}`",
            i + 1
        )));
    }
    Ok(Some(names))
}

pub(super) fn read_csv(path: &Path) -> Result<Table, Error> {
    let shown = path.display().to_string();
    let mut names: Option<Vec<String>> = None;
    let mut named = false;
    let mut columns: Vec<Vec<f64>> = Vec::new();
    let mut lines = Vec::new();
    csv_lines(path, |lineno, fields| {
        if names.is_none() {
            if let Some(h) = header_names(&shown, lineno, fields)? {
                columns = vec![Vec::new(); h.len()];
                names = Some(h);
                named = true;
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
            let v = number(f)
                .ok_or_else(|| Error::Input(format!("{shown}:{lineno}: `{f}` is not a number")))?;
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

/// The header of a CSV recording (None: bare numbers) and the number of its columns, from
/// its first data line.
fn csv_header(path: &Path) -> Result<(Option<Vec<String>>, usize, usize), Error> {
    let shown = path.display().to_string();
    let mut first: Option<(Option<Vec<String>>, usize, usize)> = None;
    let stop = Error::Io(String::new());
    let r = csv_lines(path, |lineno, fields| {
        first = Some((header_names(&shown, lineno, fields)?, fields.len(), lineno));
        Err(stop.clone())
    });
    match r {
        Err(e) if e != stop => Err(e),
        _ => first.ok_or_else(|| Error::Input(format!("{shown}: no data"))),
    }
}

/// The byte offset just after line `lineno` (1-based).
fn offset_after_line(path: &Path, lineno: usize) -> Result<u64, Error> {
    let shown = path.display();
    let mut f = std::io::BufReader::new(open(path)?);
    let mut buf = Vec::new();
    let mut off = 0u64;
    for _ in 0..lineno {
        buf.clear();
        let n = std::io::BufRead::read_until(&mut f, b'\n', &mut buf)
            .map_err(|e| Error::Io(format!("{shown}: {e}")))?;
        off += n as u64;
    }
    Ok(off)
}

/// 3 when the file starts with a UTF-8 byte-order mark, else 0.
fn bom_len(path: &Path) -> Result<u64, Error> {
    let mut b = [0u8; 3];
    let n = open(path)?
        .read(&mut b)
        .map_err(|e| Error::Io(format!("{}: {e}", path.display())))?;
    Ok(if n == 3 && b == *b"\xef\xbb\xbf" {
        3
    } else {
        0
    })
}

/// The file line of data row `row` (0-based, header excluded): found again only for a
/// message, so the fast path keeps no line numbers.
fn line_of_row(path: &Path, header: bool, row: usize) -> Option<usize> {
    let mut seen = 0usize;
    let mut skip = header;
    let mut found = None;
    let stop = Error::Io(String::new());
    let _ = csv_lines(path, |lineno, _| {
        if skip {
            skip = false;
            return Ok(());
        }
        if seen == row {
            found = Some(lineno);
            return Err(stop.clone());
        }
        seen += 1;
        Ok(())
    });
    found
}

/// One column of a CSV recording into θ in one pass over the file (the column, and the time
/// column if used, are held as f64 while reading), then fed to θ exactly as a `.npy` of the
/// same values would be — the same θ, bit for bit.
pub(super) fn load_csv(path: &Path, opts: &ReadOptions) -> Result<Loaded, Error> {
    let shown = path.display().to_string();
    let (header, ncols, header_line) = csv_header(path)?;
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
    // The one pass (parallel): every field parses, the column is finite; keep it and the time.
    let (start, line0) = if header.is_some() {
        (offset_after_line(path, header_line)?, header_line)
    } else {
        (bom_len(path)?, 0)
    };
    let want = super::csv_fast::Want { ncols, col, time };
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
    let nonfinite = |line: usize, index: usize, value: f64| {
        analysis_err(&shown, AnalysisError::NonFinite { index, value }, |_| {
            Some(line)
        })
    };
    let (values, times) = super::csv_fast::data_pass(
        path,
        (start, line0),
        &want,
        (threads, MIN_BYTES_PER_THREAD),
        nonfinite,
    )?;
    let count = values.len();
    if count < 2 {
        return Err(Error::Input(format!(
            "{shown}: {count} samples; need at least 2"
        )));
    }
    let mut gaps = Vec::new();
    let dt = match opts.rate {
        Some(r) => rate_dt(r)?,
        None => {
            let mut span = TimeSpan::default();
            times.iter().for_each(|&t| span.push(t));
            let base = span.base_dt(opts.gaps);
            if !(base.is_finite() && base > 0.0) {
                return Err(Error::Input(format!(
                    "{shown}:{}: time column does not increase",
                    line_of_row(path, header.is_some(), 0).unwrap_or(line0 + 1)
                )));
            }
            let mut steps = StepCheck::new(base, opts.gaps);
            for (r, &t) in times.iter().enumerate() {
                let at = || match line_of_row(path, header.is_some(), r) {
                    Some(l) => format!("{shown}:{l}"),
                    None => format!("{shown}: row {r}"),
                };
                if steps.step(t, at)? {
                    gaps.push(r);
                }
            }
            steps.period(&span)
        }
    };
    drop(times);
    crate::io::memory::ensure(&shown, "analysing", count as u64, BYTES_PER_SAMPLE)?;
    let mut mean = RateMean::new();
    mean.push_slice(&values)
        .map_err(|e| analysis_err(&shown, e, |_| None))?;
    let mut builder = ThetaBuilder::f64(mean.mean(), dt, opts.scale, count)
        .map_err(|e| analysis_err(&shown, e, |_| None))?;
    let mut lo = 0;
    for g in gaps.into_iter().chain(std::iter::once(count)) {
        builder
            .extend_f64(&values[lo..g])
            .map_err(|e| analysis_err(&shown, e, |_| None))?;
        if g < count {
            builder.gap();
        }
        lo = g;
    }
    super::loaded(&shown, builder.finish(), dt, names[col].clone(), path)
}
