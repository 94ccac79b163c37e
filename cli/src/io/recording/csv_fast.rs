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

/// What the pass keeps of each data line.
pub(super) struct Want {
    /// Fields per line.
    pub ncols: usize,
    /// The analysed column.
    pub col: usize,
    /// The time column, if read.
    pub time: Option<usize>,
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

/// Bytes each thread reads at a time: its buffer stays in the core's L2.
const CHUNK_BYTES: usize = 1 << 20;

/// Below this many data bytes per thread the pass uses fewer threads (a spawn costs more).
pub(super) const MIN_BYTES_PER_THREAD: u64 = 4 << 20;

/// A failure inside a piece, located by the piece's own line count.
enum Fail {
    /// `file:line: text`, a bad line.
    At(usize, String),
    /// `file:line: text`, the read failed.
    Io(usize, String),
    /// The analysed value is not finite: its line and index in the piece.
    NonFinite(usize, usize, f64),
    /// The kept columns outgrew memory after this many rows of the piece.
    OutOfMemory(usize),
}

/// One piece parsed: the column, the time, the lines it owns.
#[derive(Default)]
struct Piece {
    values: Vec<f64>,
    times: Vec<f64>,
    lines: usize,
}

impl Piece {
    #[inline]
    fn push(&mut self, y: f64, t: Option<f64>) -> Result<(), Fail> {
        if !y.is_finite() {
            return Err(Fail::NonFinite(self.lines, self.values.len(), y));
        }
        if self.values.len() == self.values.capacity() {
            let more = self.values.len().max(1 << 16);
            self.values
                .try_reserve(more)
                .and_then(|()| match t {
                    Some(_) => self.times.try_reserve(more),
                    None => Ok(()),
                })
                .map_err(|_| Fail::OutOfMemory(self.values.len()))?;
        }
        self.values.push(y);
        if let Some(t) = t {
            self.times.push(t);
        }
        Ok(())
    }
}

/// Decimal `10^k` for the exact-division path (`10^22` is the largest power of ten an f64
/// holds exactly).
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The number at the start of `b` and its length, correctly rounded. A plain decimal of at
/// most 19 digits whose digits form an integer `m ≤ 2^53` with at most 22 after the point is
/// `m / 10^k`: both operands are exact f64, so the one IEEE division is the correctly rounded
/// value (Clinger's fast path, which a recording's short fixed-point fields always take).
/// Anything else goes to fast-float2.
#[inline]
fn number_at(b: &[u8]) -> Option<(f64, usize)> {
    let neg = b.first() == Some(&b'-');
    let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    let (mut m, mut digits, mut frac) = (0u64, 0usize, 0usize);
    while let Some(&d) = b.get(i).filter(|d| d.is_ascii_digit()) {
        m = m.wrapping_mul(10).wrapping_add(u64::from(d - b'0'));
        digits += 1;
        i += 1;
    }
    if b.get(i) == Some(&b'.') {
        i += 1;
        while let Some(&d) = b.get(i).filter(|d| d.is_ascii_digit()) {
            m = m.wrapping_mul(10).wrapping_add(u64::from(d - b'0'));
            digits += 1;
            frac += 1;
            i += 1;
        }
    }
    let exponent = matches!(b.get(i), Some(b'e' | b'E'));
    if (1..=19).contains(&digits) && m <= 1 << 53 && frac < POW10.len() && !exponent {
        #[allow(clippy::cast_precision_loss)] // m ≤ 2^53: exact
        let v = m as f64 / POW10[frac];
        return Some((if neg { -v } else { v }, i));
    }
    fast_float2::parse_partial::<f64, _>(b).ok()
}

/// The fast path of the data line starting at `b[i]`: every field an ASCII number with
/// optional blanks, exactly `want.ncols` of them, the line ended by `\n`, `\r\n` or the end
/// of `b`. Returns where the next line starts, the analysed value and the time; None sends
/// the line to the general path.
#[inline]
fn fast_line(b: &[u8], mut i: usize, want: &Want) -> Option<(usize, f64, f64)> {
    let (mut y, mut t) = (0.0, 0.0);
    let mut c = 0;
    loop {
        while matches!(b.get(i), Some(b' ' | b'\t')) {
            i += 1;
        }
        if c == want.col || Some(c) == want.time {
            let (v, n) = number_at(&b[i..])?;
            if c == want.col {
                y = v;
            } else {
                t = v;
            }
            i += n;
        } else {
            i += decimal_len(&b[i..])?;
        }
        while matches!(b.get(i), Some(b' ' | b'\t')) {
            i += 1;
        }
        c += 1;
        match b.get(i) {
            Some(b',') => i += 1,
            Some(b'\n') => break i += 1,
            Some(b'\r') if b.get(i + 1) == Some(&b'\n') => break i += 2,
            None => break,
            Some(_) => return None,
        }
    }
    (c == want.ncols).then_some((i, y, t))
}

/// The general path of the line starting at `b[i]` (messages as `super::csv`'s reader
/// gives them): where the next line starts and the kept values, None for a blank or
/// comment line.
#[allow(clippy::type_complexity)]
fn general_line(
    b: &[u8],
    i: usize,
    want: &Want,
    fields: &mut Vec<f64>,
) -> Result<(usize, Option<(f64, Option<f64>)>), String> {
    let (end, next) = match memchr::memchr(b'\n', &b[i..]) {
        Some(n) => (i + n, i + n + 1),
        None => (b.len(), b.len()),
    };
    let line = &b[i..end];
    if line.len() > MAX_LINE_BYTES {
        return Err(format!("line longer than {MAX_LINE_BYTES} bytes"));
    }
    let line = line.strip_suffix(b"\r").unwrap_or(line);
    if slow_line(line, fields)?.is_none() {
        return Ok((next, None));
    }
    if fields.len() != want.ncols {
        return Err(format!("{} fields, expected {}", fields.len(), want.ncols));
    }
    Ok((next, Some((fields[want.col], want.time.map(|t| fields[t])))))
}

/// The complete lines of `text` that start before `stop` (offsets in `text`) into `p`;
/// returns where parsing stopped.
fn parse_lines(text: &[u8], stop: usize, want: &Want, p: &mut Piece) -> Result<usize, Fail> {
    let mut fields = Vec::with_capacity(want.ncols);
    let mut i = 0;
    while i < text.len() && i < stop {
        p.lines += 1;
        if let Some((next, y, t)) = fast_line(text, i, want) {
            if next - i > MAX_LINE_BYTES + 1 {
                let m = format!("line longer than {MAX_LINE_BYTES} bytes");
                return Err(Fail::At(p.lines, m));
            }
            p.push(y, want.time.map(|_| t))?;
            i = next;
            continue;
        }
        let (next, kept) =
            general_line(text, i, want, &mut fields).map_err(|m| Fail::At(p.lines, m))?;
        if let Some((y, t)) = kept {
            p.push(y, t)?;
        }
        i = next;
    }
    Ok(i)
}

/// Append up to [`CHUNK_BYTES`] of `file` to `buf`; true at the end of the file.
fn fill(file: &mut std::fs::File, buf: &mut Vec<u8>) -> std::io::Result<bool> {
    let old = buf.len();
    buf.resize(old + CHUNK_BYTES, 0);
    let mut got = old;
    while got < buf.len() {
        match file.read(&mut buf[got..]) {
            Ok(0) => {
                buf.truncate(got);
                return Ok(true);
            }
            Ok(n) => got += n,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(false)
}

/// The lines that start in bytes `[from, to)` of the file (`from` is the data's start, or
/// the line after the one running through byte `from - 1`), read with this thread's own
/// handle a chunk at a time.
fn parse_range(
    mut file: std::fs::File,
    from: u64,
    to: u64,
    first: bool,
    want: &Want,
) -> Result<Piece, Fail> {
    use std::io::Seek as _;
    let mut p = Piece::default();
    let io = |e: std::io::Error, l: usize| Fail::Io(l + 1, e.to_string());
    let mut base = if first { from } else { from - 1 };
    file.seek(std::io::SeekFrom::Start(base))
        .map_err(|e| io(e, 0))?;
    let mut buf: Vec<u8> = Vec::with_capacity(CHUNK_BYTES + MAX_LINE_BYTES);
    let mut skipping = !first;
    loop {
        let eof = fill(&mut file, &mut buf).map_err(|e| io(e, p.lines))?;
        if skipping {
            // The line through `from - 1` belongs to the previous range.
            match memchr::memchr(b'\n', &buf) {
                Some(i) => {
                    buf.drain(..=i);
                    base += i as u64 + 1;
                    skipping = false;
                }
                None => {
                    base += buf.len() as u64;
                    buf.clear();
                }
            }
            if base >= to || (eof && skipping) {
                return Ok(p);
            }
            if skipping {
                continue;
            }
        }
        let end = if eof {
            buf.len()
        } else {
            match memchr::memrchr(b'\n', &buf) {
                Some(i) => i + 1,
                None if buf.len() > MAX_LINE_BYTES => {
                    let m = format!("line longer than {MAX_LINE_BYTES} bytes");
                    return Err(Fail::At(p.lines + 1, m));
                }
                None => continue,
            }
        };
        let stop = usize::try_from(to - base).unwrap_or(usize::MAX);
        let done = parse_lines(&buf[..end], stop, want, &mut p)?;
        if eof || done < end {
            return Ok(p);
        }
        buf.drain(..end);
        base += end as u64;
    }
}

/// The analysed column (and the time column) of every data line after byte `start` (which
/// is line `line0 + 1`): `(values, times)`. The bytes are split into one range per thread
/// (`threads`, each with at least `min_bytes` of the file), each read and parsed by its own
/// thread and joined in file order. `nonfinite(line, index, value)` is the error for a NaN or
/// infinite analysed value.
pub(super) fn data_pass(
    path: &Path,
    (start, line0): (u64, usize),
    want: &Want,
    (threads, min_bytes): (usize, u64),
    nonfinite: impl Fn(usize, usize, f64) -> Error,
) -> Result<(Vec<f64>, Vec<f64>), Error> {
    let shown = path.display();
    let len = open(path)?
        .metadata()
        .map_err(|e| Error::Io(format!("{shown}: {e}")))?
        .len();
    let parts = (threads as u64)
        .min(len.saturating_sub(start) / min_bytes.max(1))
        .max(1);
    let bytes = len.saturating_sub(start);
    let bounds: Vec<u64> = (0..=parts)
        .map(|k| match k {
            k if k == parts => u64::MAX,
            k => start + bytes * k / parts,
        })
        .collect();
    let files = (0..parts)
        .map(|_| open(path))
        .collect::<Result<Vec<_>, _>>()?;
    let mut pieces: Vec<Result<Piece, Fail>> = std::thread::scope(|s| {
        let mut files = files.into_iter();
        let head = files.next().map(|f| (f, bounds[0], bounds[1]));
        let hs: Vec<_> = files
            .zip(bounds.windows(2).skip(1))
            .map(|(f, w)| s.spawn(move || parse_range(f, w[0], w[1], false, want)))
            .collect();
        let first = head.map(|(f, a, b)| parse_range(f, a, b, true, want));
        first
            .into_iter()
            .chain(
                hs.into_iter()
                    .map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))),
            )
            .collect()
    });
    let (mut values, mut times) = (Vec::new(), Vec::new());
    let mut line = line0;
    for piece in pieces.drain(..) {
        let oom = |rows: usize| {
            Error::Io(format!(
                "{shown}: out of memory after {rows} rows; the recording is too large to load"
            ))
        };
        match piece {
            Ok(p) if values.is_empty() => {
                (values, times) = (p.values, p.times);
                line += p.lines;
            }
            Ok(p) => {
                values
                    .try_reserve(p.values.len())
                    .and_then(|()| times.try_reserve(p.times.len()))
                    .map_err(|_| oom(values.len()))?;
                values.extend_from_slice(&p.values);
                times.extend_from_slice(&p.times);
                line += p.lines;
            }
            Err(Fail::At(l, m)) => {
                return Err(Error::Input(format!("{shown}:{}: {m}", line + l)));
            }
            Err(Fail::Io(l, m)) => return Err(Error::Io(format!("{shown}:{}: {m}", line + l))),
            Err(Fail::NonFinite(l, i, v)) => return Err(nonfinite(line + l, values.len() + i, v)),
            Err(Fail::OutOfMemory(rows)) => return Err(oom(values.len() + rows)),
        }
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
        let mut b = Vec::new();
        for line in [
            "0.5, -1.25e-3 ,7",
            "1,2,3",
            " 1 ,\t2\t, 3 ",
            "1,inf,2",
            "1,,2",
            "1,2,3,",
            "1,2\r\n",
            "1,2,3\r\r\n",
            "-0,-0.0,1\n",
        ] {
            let fast = fast_line(line.as_bytes(), 0, &want);
            let slow = slow_line(line.trim_end_matches('\n').as_bytes(), &mut b);
            if let Some((next, y, t)) = fast {
                assert!(matches!(slow, Ok(Some(()))), "{line}");
                assert_eq!(next, line.len(), "{line}");
                assert_eq!((t.to_bits(), y.to_bits()), (b[0].to_bits(), b[1].to_bits()));
            }
        }
        assert!(fast_line(b"1,,2", 0, &want).is_none());
        let adis = Want {
            ncols: 6,
            col: 0,
            time: None,
        };
        let line = b"-0.05,-0.3,0.7,-0.00666,0,-1.01565\n0.35";
        assert_eq!(fast_line(line, 0, &adis).map(|r| r.0), Some(35));
        assert!(slow_line(b"1,,2", &mut b).is_err());
    }

    /// The exact-division path gives `str::parse`'s (correctly rounded) bits.
    #[test]
    fn number_at_is_correctly_rounded() {
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let mut cases: Vec<String> = [
            "0",
            "-0",
            "0.1",
            "-0.00666",
            "1.01565",
            "9007199254740992",
            "9007199254740993",
            "0.30000000000000004",
            "123456789012345678901",
            "1e22",
            "1.5E-300",
            "+.5",
            "5.",
            "0.0000000000000000000001",
            "4.35",
            "2.675",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for _ in 0..20_000 {
            let digits = (next() % 20 + 1) as usize;
            let m = next() % 10u64.pow(digits.min(19) as u32);
            let s = format!("{m:0digits$}");
            let point = (next() as usize) % (s.len() + 1);
            let sign = ["", "-", "+"][(next() % 3) as usize];
            cases.push(format!("{sign}{}.{}", &s[..point], &s[point..]));
        }
        for s in &cases {
            let (v, n) = number_at(s.as_bytes()).expect(s);
            assert_eq!(n, s.len(), "{s}");
            assert_eq!(v.to_bits(), s.parse::<f64>().unwrap().to_bits(), "{s}");
        }
    }

    /// Any split into ranges gives the one-range values, line numbers and errors.
    #[test]
    fn ranges_join_as_one_pass() {
        let dir = std::env::temp_dir().join(format!("sagnac-csv-ranges-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let want = Want {
            ncols: 2,
            col: 1,
            time: Some(0),
        };
        let mut text = String::from("t,y\n");
        for k in 0..3000 {
            match k % 97 {
                5 => text.push_str("# comment\n\n"),
                7 => text.push_str(&format!(" {k}.5 ,\t{}e-3\r\n", k * 7)),
                _ => text.push_str(&format!("{k}.25,{}\n", (k as f64 * 0.37).sin())),
            }
        }
        let good = dir.join("good.csv");
        std::fs::write(&good, &text).unwrap();
        let bad = dir.join("bad.csv");
        std::fs::write(&bad, format!("{text}1,2\n3,x\n4,nan\n")).unwrap();
        let nf = dir.join("nonfinite.csv");
        std::fs::write(&nf, format!("{text}1,2\n4,nan\n")).unwrap();
        let run = |path: &Path, parts: usize| {
            data_pass(path, (4, 1), &want, (parts, 1), |l, i, v| {
                Error::Input(format!("non-finite {v} at line {l}, index {i}"))
            })
            .map(|(v, t)| {
                let bits = |x: Vec<f64>| x.into_iter().map(f64::to_bits).collect::<Vec<_>>();
                (bits(v), bits(t))
            })
        };
        for path in [&good, &bad, &nf] {
            let one = run(path, 1);
            for parts in [2, 3, 7, 64] {
                assert_eq!(run(path, parts), one, "{} in {parts}", path.display());
            }
        }
        let lines = text.lines().count();
        let err = |p: &Path| run(p, 5).unwrap_err().to_string();
        assert!(err(&bad).contains(&format!(":{}: `x` is not a number", lines + 2)));
        assert!(err(&nf).contains(&format!("line {}, index", lines + 2)));
        let rows = (0..3000).filter(|k| k % 97 != 5).count();
        assert_eq!(run(&good, 1).unwrap().0.len(), rows);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
