//! The data pass of a CSV recording at memory speed: the file in 8 MiB blocks, each split at a
//! line end into one piece per core, the pieces parsed in parallel and joined in file order.
//! A line whose fields are plain ASCII numbers is parsed in place by fast-float2 (no UTF-8
//! pass, no field slices); any other line takes the general path of `super::csv`, so the
//! messages (with their file line) are exactly those of the line-by-line reader.

use std::io::Read as _;
use std::path::Path;

use super::open;
use crate::error::Error;

/// Longest CSV line read (bytes): a bound on what one line may cost.
pub(super) const MAX_LINE_BYTES: usize = 1 << 20;

/// Parse one field as f64 (fast-float2: the correctly rounded value, as `str::parse`).
pub(super) fn number(f: &str) -> Option<f64> {
    fast_float2::parse::<f64, _>(f.as_bytes()).ok()
}

/// Bytes read per block (split between the threads).
const BLOCK_BYTES: usize = 8 << 20;

/// What the pass keeps of each data line.
pub(super) struct Want {
    /// Fields per line.
    pub ncols: usize,
    /// The analysed column.
    pub col: usize,
    /// The time column, if read.
    pub time: Option<usize>,
}

/// A failure inside a piece, located by the piece's own line count.
enum Fail {
    /// `file:line: text`.
    At(usize, String),
    /// The analysed value is not finite: its line and index in the piece.
    NonFinite(usize, usize, f64),
}

/// One piece parsed: the column, the time, the newlines seen.
#[derive(Default)]
struct Piece {
    values: Vec<f64>,
    times: Vec<f64>,
    lines: usize,
}

/// The general path of one line (`None`: blank or comment), as `csv::csv_lines`
/// splits and parses it.
fn slow_line(line: &[u8], out: &mut Vec<f64>) -> Result<Option<()>, String> {
    let text = std::str::from_utf8(line).map_err(|_| "not UTF-8 text".to_string())?;
    let fields: Vec<&str> = text.split(',').map(str::trim).collect();
    if matches!(fields.as_slice(), [""]) || fields[0].starts_with('#') {
        return Ok(None);
    }
    out.clear();
    for f in fields {
        out.push(number(f).ok_or_else(|| format!("`{f}` is not a number"))?);
    }
    Ok(Some(()))
}

/// Length of the decimal number at the start of `b` (`[sign] digits [. digits] [e [sign]
/// digits]`, at least one mantissa digit: the grammar `str::parse::<f64>` accepts for
/// decimals), or None. Checks a field the analysis does not use without converting it.
#[inline]
fn decimal_len(b: &[u8]) -> Option<usize> {
    let digits = |i: usize| {
        b[i.min(b.len())..]
            .iter()
            .take_while(|c| c.is_ascii_digit())
            .count()
    };
    let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    let int = digits(i);
    i += int;
    let mut frac = 0;
    if b.get(i) == Some(&b'.') {
        frac = digits(i + 1);
        i += 1 + frac;
    }
    if int + frac == 0 {
        return None;
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        let j = i + 1 + usize::from(matches!(b.get(i + 1), Some(b'+' | b'-')));
        let e = digits(j);
        if e == 0 {
            return None;
        }
        i = j + e;
    }
    Some(i)
}

/// The fast path: every field an ASCII number with optional blanks, else None. The fields
/// the analysis keeps are converted by fast-float2; the others only checked.
#[inline]
fn fast_line(line: &[u8], want: &Want, out: &mut Vec<f64>) -> Option<()> {
    out.clear();
    let blank = |b: u8| b == b' ' || b == b'\t';
    let mut i = 0;
    loop {
        while i < line.len() && blank(line[i]) {
            i += 1;
        }
        let c = out.len();
        if c == want.col || Some(c) == want.time {
            let (v, n) = fast_float2::parse_partial::<f64, _>(&line[i..]).ok()?;
            out.push(v);
            i += n;
        } else {
            i += decimal_len(&line[i..])?;
            out.push(0.0);
        }
        while i < line.len() && blank(line[i]) {
            i += 1;
        }
        match line.get(i) {
            None => return Some(()),
            Some(b',') => i += 1,
            Some(_) => return None,
        }
    }
}

fn parse_piece(text: &[u8], want: &Want) -> Result<Piece, Fail> {
    let mut p = Piece::default();
    let mut fields = Vec::with_capacity(want.ncols);
    let mut rest = text;
    while !rest.is_empty() {
        let (line, next) = match memchr::memchr(b'\n', rest) {
            Some(i) => (&rest[..i], i + 1),
            None => (rest, rest.len()),
        };
        rest = &rest[next..];
        p.lines += 1;
        if line.len() > MAX_LINE_BYTES {
            let m = format!("line longer than {} bytes", MAX_LINE_BYTES);
            return Err(Fail::At(p.lines, m));
        }
        let line = line.strip_suffix(b"\r").unwrap_or(line);
        let first = line.iter().position(|&b| b != b' ' && b != b'\t');
        match first {
            None => continue,
            Some(i) if line[i] == b'#' => continue,
            _ => {}
        }
        if fast_line(line, want, &mut fields).is_none() {
            match slow_line(line, &mut fields) {
                Ok(None) => continue,
                Ok(Some(())) => {}
                Err(m) => return Err(Fail::At(p.lines, m)),
            }
        }
        if fields.len() != want.ncols {
            return Err(Fail::At(
                p.lines,
                format!("{} fields, expected {}", fields.len(), want.ncols),
            ));
        }
        let y = fields[want.col];
        if !y.is_finite() {
            return Err(Fail::NonFinite(p.lines, p.values.len(), y));
        }
        p.values.push(y);
        if let Some(t) = want.time {
            p.times.push(fields[t]);
        }
    }
    Ok(p)
}

/// Where to split `block` into `parts` pieces: just after a line end near each share.
fn cuts(block: &[u8], parts: usize) -> Vec<usize> {
    let mut c = vec![0];
    for k in 1..parts {
        let at = (block.len() * k / parts).max(*c.last().unwrap_or(&0));
        match memchr::memchr(b'\n', &block[at..]) {
            Some(i) => c.push(at + i + 1),
            None => break,
        }
    }
    c.push(block.len());
    c.dedup();
    c
}

/// The analysed column (and the time column) of every data line after byte `start` (which
/// is line `line0 + 1`): `(values, times)`, split over `threads`. `nonfinite(line, index,
/// value)` is the error for a NaN or infinite analysed value.
pub(super) fn data_pass(
    path: &Path,
    start: u64,
    line0: usize,
    want: &Want,
    threads: usize,
    nonfinite: impl Fn(usize, usize, f64) -> Error,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    use std::io::Seek as _;
    let shown = path.display();
    let mut file = open(path)?;
    file.seek(std::io::SeekFrom::Start(start))
        .map_err(|e| Error::Io(format!("{shown}: {e}")))?;
    let (mut values, mut times) = (Vec::new(), Vec::new());
    let mut line = line0;
    let mut buf: Vec<u8> = Vec::new();
    let mut eof = false;
    while !eof {
        // Fill a block; cut it after its last line end (the rest starts the next block).
        let old = buf.len();
        buf.resize(old + BLOCK_BYTES, 0);
        let mut got = old;
        while got < buf.len() {
            let n = file
                .read(&mut buf[got..])
                .map_err(|e| Error::Io(format!("{shown}:{}: {e}", line + 1)))?;
            if n == 0 {
                eof = true;
                break;
            }
            got += n;
        }
        buf.truncate(got);
        let end = if eof {
            buf.len()
        } else {
            match memchr::memrchr(b'\n', &buf) {
                Some(i) => i + 1,
                None if buf.len() > MAX_LINE_BYTES => {
                    return Err(Error::Input(format!(
                        "{shown}:{}: line longer than {} bytes",
                        line + 1,
                        MAX_LINE_BYTES
                    )));
                }
                None => continue,
            }
        };
        let block = &buf[..end];
        let c = cuts(block, threads.max(1));
        let pieces: Vec<Result<Piece, Fail>> = if c.len() <= 2 {
            vec![parse_piece(block, want)]
        } else {
            std::thread::scope(|s| {
                let hs: Vec<_> = c
                    .windows(2)
                    .map(|w| {
                        let text = &block[w[0]..w[1]];
                        s.spawn(move || parse_piece(text, want))
                    })
                    .collect();
                hs.into_iter()
                    .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                    .collect()
            })
        };
        for piece in pieces {
            match piece {
                Ok(p) => {
                    values
                        .try_reserve(p.values.len())
                        .and_then(|()| times.try_reserve(p.times.len()))
                        .map_err(|_| {
                            Error::Io(format!(
                                "{shown}: out of memory after {} rows; the recording is too \
                                 large to load",
                                values.len()
                            ))
                        })?;
                    values.extend_from_slice(&p.values);
                    times.extend_from_slice(&p.times);
                    line += p.lines;
                }
                Err(Fail::At(l, m)) => {
                    return Err(Error::Input(format!("{shown}:{}: {m}", line + l)));
                }
                Err(Fail::NonFinite(l, i, v)) => {
                    return Err(nonfinite(line + l, values.len() + i, v));
                }
            }
        }
        buf.drain(..end);
    }
    Ok((values, times))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The checked-only fields follow `str::parse`'s decimal grammar exactly.
    #[test]
    fn decimal_grammar_is_that_of_str_parse() {
        for s in [
            "1", "-1", "+1", "1.", ".5", "-.5", "1.5e3", "1E+05", "2e-7", "0", "00.00", ".", "+",
            "-", "e5", "1e", "1e+", ".e1", "1.2.3", "--1", "1x", "",
        ] {
            let ours = decimal_len(s.as_bytes()) == Some(s.len());
            assert_eq!(ours, s.parse::<f64>().is_ok(), "`{s}`");
        }
    }

    /// Fast and general paths agree on what they accept and on the kept values.
    #[test]
    fn fast_and_general_paths_agree() {
        let want = Want {
            ncols: 3,
            col: 1,
            time: Some(0),
        };
        let (mut a, mut b) = (Vec::new(), Vec::new());
        for line in [
            "0.5, -1.25e-3 ,7",
            "1,2,3",
            " 1 ,\t2\t, 3 ",
            "1,inf,2",
            "1,,2",
            "1,2,3,",
        ] {
            let fast = fast_line(line.as_bytes(), &want, &mut a);
            let slow = slow_line(line.as_bytes(), &mut b);
            if fast.is_some() {
                assert!(matches!(slow, Ok(Some(()))), "{line}");
                assert_eq!((a[0], a[1]), (b[0], b[1]), "{line}");
            }
        }
        assert!(fast_line(b"1,,2", &want, &mut a).is_none());
        assert!(slow_line(b"1,,2", &mut b).is_err());
    }
}
