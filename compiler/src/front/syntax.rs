//! The YAML layer: a spec file becomes a tree of spanned nodes.
//!
//! We deserialize into a generic tree (not into typed structs) so that the checker can walk it
//! itself: report every unknown key with a suggestion, every missing key and every wrong type in
//! one pass, each with a byte span. serde's derive would stop at the first problem.

use std::fmt;
use std::ops::Range;

use serde::de::{self, Deserialize, Deserializer, MapAccess, SeqAccess, Visitor};
use serde_saphyr::{Location, Spanned};

use crate::diag::Diagnostic;

/// One YAML node with the byte range it came from (for a scalar, its text incl. quotes).
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// Byte range in the source.
    pub span: Range<usize>,
    /// What the node holds.
    pub kind: Kind,
}

/// A YAML node's value.
#[derive(Debug, Clone, PartialEq)]
pub enum Kind {
    /// `null`, `~` or an empty value.
    Null,
    /// `true` or `false`.
    Bool(bool),
    /// An integer scalar (YAML core schema), kept wide enough for any u64 or i64.
    Int(i128),
    /// A float scalar.
    Float(f64),
    /// A string scalar.
    Str(String),
    /// A sequence, in file order.
    Seq(Vec<Node>),
    /// Entries in file order; keys are nodes too (so they carry spans).
    Map(Vec<(Node, Node)>),
}

impl Kind {
    /// What a user would call this kind of value, for "expected X, found Y" messages.
    pub fn describe(&self) -> &'static str {
        match self {
            Kind::Null => "nothing (null)",
            Kind::Bool(_) => "a boolean",
            Kind::Int(_) => "an integer",
            Kind::Float(_) => "a number",
            Kind::Str(_) => "a string",
            Kind::Seq(_) => "a list",
            Kind::Map(_) => "a mapping",
        }
    }
}

impl Node {
    /// The mapping entries, or `None` if this is not a mapping.
    pub fn as_map(&self) -> Option<&[(Node, Node)]> {
        match &self.kind {
            Kind::Map(m) => Some(m),
            _ => None,
        }
    }

    /// The key as text (keys in a spec are always strings; numbers are shown as written).
    pub fn key_text(&self) -> String {
        match &self.kind {
            Kind::Str(s) => s.clone(),
            Kind::Int(i) => i.to_string(),
            Kind::Float(f) => f.to_string(),
            Kind::Bool(b) => b.to_string(),
            Kind::Null => "~".into(),
            Kind::Seq(_) | Kind::Map(_) => "<complex key>".into(),
        }
    }
}

/// Raw tree as serde sees it, before byte offsets are resolved.
enum Raw {
    Null,
    Bool(bool),
    Int(i128),
    Float(f64),
    Str(String),
    Seq(Vec<Spanned<Raw>>),
    Map(Vec<(Spanned<Raw>, Spanned<Raw>)>),
}

impl<'de> Deserialize<'de> for Raw {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(RawVisitor)
    }
}

struct RawVisitor;

impl<'de> Visitor<'de> for RawVisitor {
    type Value = Raw;

    fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
        f.write_str("any YAML value")
    }
    fn visit_unit<E: de::Error>(self) -> Result<Raw, E> {
        Ok(Raw::Null)
    }
    fn visit_none<E: de::Error>(self) -> Result<Raw, E> {
        Ok(Raw::Null)
    }
    fn visit_some<D: Deserializer<'de>>(self, d: D) -> Result<Raw, D::Error> {
        Raw::deserialize(d)
    }
    fn visit_bool<E: de::Error>(self, v: bool) -> Result<Raw, E> {
        Ok(Raw::Bool(v))
    }
    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Raw, E> {
        Ok(Raw::Int(v.into()))
    }
    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Raw, E> {
        Ok(Raw::Int(v.into()))
    }
    fn visit_i128<E: de::Error>(self, v: i128) -> Result<Raw, E> {
        Ok(Raw::Int(v))
    }
    fn visit_u128<E: de::Error>(self, v: u128) -> Result<Raw, E> {
        i128::try_from(v)
            .map(Raw::Int)
            .map_err(|_| E::custom("integer too large"))
    }
    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Raw, E> {
        Ok(Raw::Float(v))
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Raw, E> {
        Ok(Raw::Str(v.to_owned()))
    }
    fn visit_string<E: de::Error>(self, v: String) -> Result<Raw, E> {
        Ok(Raw::Str(v))
    }
    fn visit_bytes<E: de::Error>(self, _: &[u8]) -> Result<Raw, E> {
        Err(E::custom(
            "binary values (`!!binary`) have no meaning in a spec; write the value as text",
        ))
    }
    fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Raw, A::Error> {
        let mut out = Vec::new();
        while let Some(x) = seq.next_element::<Spanned<Raw>>()? {
            out.push(x);
        }
        Ok(Raw::Seq(out))
    }
    fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<Raw, A::Error> {
        let mut out = Vec::new();
        while let Some((k, v)) = map.next_entry::<Spanned<Raw>, Spanned<Raw>>()? {
            out.push((k, v));
        }
        Ok(Raw::Map(out))
    }
}

/// Byte offset of a 1-based line/column (columns count characters) in `src`.
fn line_col_to_byte(src: &str, line: u64, col: u64) -> usize {
    let mut line_start = 0usize;
    if line > 1 {
        let mut seen = 1u64;
        for (i, b) in src.bytes().enumerate() {
            if b == b'\n' {
                seen += 1;
                if seen == line {
                    line_start = i + 1;
                    break;
                }
            }
        }
        if seen < line {
            return src.len();
        }
    }
    let rest = &src[line_start..];
    let line_end = rest.find('\n').unwrap_or(rest.len());
    rest[..line_end]
        .char_indices()
        .nth(col.saturating_sub(1) as usize)
        .map_or(line_start + line_end, |(i, _)| line_start + i)
}

/// Byte range of a location: the byte span if the parser gave one, else line/col → offset.
pub(crate) fn location_range(src: &str, loc: &Location) -> Range<usize> {
    let span = loc.span();
    let clamp = |x: u64| (x as usize).min(src.len());
    match (span.byte_offset(), span.byte_len()) {
        (Some(off), Some(len)) => {
            let (a, b) = (clamp(off), clamp(off.saturating_add(len)));
            a..b.max(a)
        }
        _ if loc.line() == 0 => 0..0,
        _ => {
            let a = line_col_to_byte(src, loc.line(), loc.column());
            a..a
        }
    }
}

fn resolve(src: &str, raw: Spanned<Raw>) -> Node {
    let mut span = location_range(src, &raw.referenced);
    let kind = match raw.value {
        Raw::Null => Kind::Null,
        Raw::Bool(b) => Kind::Bool(b),
        Raw::Int(i) => Kind::Int(i),
        Raw::Float(f) => Kind::Float(f),
        Raw::Str(s) => Kind::Str(s),
        Raw::Seq(items) => Kind::Seq(items.into_iter().map(|x| resolve(src, x)).collect()),
        Raw::Map(entries) => Kind::Map(
            entries
                .into_iter()
                .map(|(k, v)| (resolve(src, k), resolve(src, v)))
                .collect(),
        ),
    };
    // Collections: point at their first byte only; the whole block is too much to underline.
    if matches!(kind, Kind::Seq(_) | Kind::Map(_)) {
        span = span.start..span.start;
    }
    Node { span, kind }
}

/// Parse a whole spec file into a node tree, or a diagnostic at the YAML error's location.
pub fn parse(file: &str, src: &str) -> Result<Node, Box<Diagnostic>> {
    if src.trim().is_empty() {
        return Err(Box::new(
            Diagnostic::error(file, 0..0, "the spec file is empty").with_note(
                "a spec starts with `sagnac: 1` and a `gyro:` name; see spec/minimal.yaml",
            ),
        ));
    }
    // Duplicate keys reach the checker, which reports them with both positions.
    reject_tags(file, src)?;
    // YAML 1.2 core schema: only true/false are booleans (`yes`, `no`, `on`, `off` are strings);
    // tags the core schema does not define are refused, and so is `!!binary` (visit_bytes).
    let options = serde_saphyr::options! {
        duplicate_keys: serde_saphyr::DuplicateKeyPolicy::PassThrough,
        strict_booleans: true,
        reject_unsupported_tags: true,
    };
    let raw: Spanned<Raw> = match serde_saphyr::from_str_with_options(src, options) {
        Ok(r) => r,
        Err(e) => {
            let range = e.location().map_or(0..0, |loc| location_range(src, &loc));
            let msg = yaml_error_message(&e);
            return Err(Box::new(Diagnostic::error(
                file,
                range,
                format!("invalid YAML: {msg}"),
            )));
        }
    };
    Ok(resolve(src, raw))
}

/// A spec has no use for YAML tags, and serde would decode (`!!binary`) or drop (`!foo`)
/// them silently: the first tagged node is an error. serde-saphyr's parser gives the events;
/// a syntax error is left to the main parse, which reports it.
fn reject_tags(file: &str, src: &str) -> Result<(), Box<Diagnostic>> {
    use granit_parser::{Event, Parser};
    for ev in Parser::new_from_str(src) {
        let Ok((ev, span)) = ev else { return Ok(()) };
        let tag = match &ev {
            Event::Scalar(_, _, _, t)
            | Event::SequenceStart(_, _, t)
            | Event::MappingStart(_, _, t) => t,
            _ => continue,
        };
        if let Some(tag) = tag {
            let at = span.start.byte_offset().unwrap_or(0).min(src.len());
            return Err(Box::new(
                Diagnostic::error(
                    file,
                    at..at,
                    format!("YAML tag `{tag}` is not allowed in a spec"),
                )
                .with_note("a spec is plain YAML 1.2: write the value without a tag"),
            ));
        }
    }
    Ok(())
}

/// serde-saphyr's message without its own snippet and location suffix (we render those),
/// and in the spec's words where serde-saphyr speaks to a Rust caller (its API names, the
/// Debug form of its budget limits).
fn yaml_error_message(e: &serde_saphyr::Error) -> String {
    let text = e.without_snippet().to_string();
    let first = text.lines().next().unwrap_or("").trim();
    // Drop a trailing " at line X, column Y" if present: our renderer shows the position.
    let cut = first.find(" at line ").map_or(first, |i| &first[..i]);
    user_words(cut)
}

/// A serde-saphyr message for a Rust caller rewritten for the author of a spec.
fn user_words(msg: &str) -> String {
    if msg.starts_with("multiple YAML documents detected") {
        return "a spec is a single YAML document; this file has another after a `---` line"
            .to_owned();
    }
    if let Some(debug) = msg.strip_prefix("budget breached: ") {
        // `Nodes { nodes: 250001 }` → "nodes (250001)".
        let name = debug
            .split([' ', '{', '('])
            .next()
            .unwrap_or("")
            .to_lowercase();
        let count: String = debug
            .chars()
            .skip_while(|c| !c.is_ascii_digit())
            .take_while(char::is_ascii_digit)
            .collect();
        let what = match name.as_str() {
            "" => "size".to_owned(),
            n => n.replace('_', " "),
        };
        return if count.is_empty() {
            format!(
                "the file is too large for a spec: it exceeds the YAML reader's limit on {what}"
            )
        } else {
            format!(
                "the file is too large for a spec: {count} {what} exceed the YAML reader's limit"
            )
        };
    }
    msg.to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn p(src: &str) -> Node {
        parse("t.yaml", src).unwrap()
    }

    #[test]
    fn scalars_carry_byte_spans() {
        let src = "a: 0.04 deg/sqrt(h)\nb: 'quoted x'\nc: 12\nd:\n  - 1\n  - x: true\n";
        let n = p(src);
        let m = n.as_map().unwrap();
        assert_eq!(m.len(), 4);
        let (ka, va) = &m[0];
        assert_eq!(&src[ka.span.clone()], "a");
        assert_eq!(&src[va.span.clone()], "0.04 deg/sqrt(h)");
        let (_, vb) = &m[1];
        assert_eq!(vb.kind, Kind::Str("quoted x".into()));
        // The span of a quoted scalar includes its quotes; the checker skips them.
        assert_eq!(&src[vb.span.clone()], "'quoted x'");
        let (_, vc) = &m[2];
        assert_eq!(vc.kind, Kind::Int(12));
        assert_eq!(&src[vc.span.clone()], "12");
    }

    #[test]
    fn syntax_error_has_location() {
        let src = "a: [1, 2\nb: c\n";
        let d = parse("t.yaml", src).unwrap_err();
        assert!(d.message.starts_with("invalid YAML"), "{d:?}");
        assert!(d.span.start > 0 && d.span.start <= src.len(), "{d:?}");
    }

    #[test]
    fn yaml_errors_carry_no_rust_api_or_debug_text() {
        let d = parse("t.yaml", "sagnac: 1\n---\ngyro: x\n").unwrap_err();
        assert!(!d.message.contains("from_str"), "{}", d.message);
        assert!(d.message.contains("single YAML document"), "{}", d.message);
        let big = format!("l: [{}]\n", vec!["1"; 250_005].join(","));
        let d = parse("t.yaml", &big).unwrap_err();
        assert!(!d.message.contains('{'), "{}", d.message);
        assert!(d.message.contains("250001 nodes exceed"), "{}", d.message);
    }

    #[test]
    fn empty_and_garbage_do_not_panic() {
        assert!(parse("t.yaml", "").is_err());
        let only_comment = parse("t.yaml", "   \n# only a comment\n").unwrap();
        assert_eq!(only_comment.kind, Kind::Null);
        let _ = parse("t.yaml", "\u{0}\u{1}\u{2}:::\t- [");
        let _ = parse("t.yaml", "- a\n- b\n");
        let _ = parse("t.yaml", "&a [*a]");
    }

    #[test]
    fn yes_and_no_are_strings_as_in_yaml_1_2() {
        let n = p("a: yes\nno: off\nc: true\n");
        let m = n.as_map().unwrap();
        assert_eq!(m[0].1.kind, Kind::Str("yes".into()));
        assert_eq!(m[1].0.kind, Kind::Str("no".into()));
        assert_eq!(m[1].1.kind, Kind::Str("off".into()));
        assert_eq!(m[2].1.kind, Kind::Bool(true));
    }

    #[test]
    fn binary_and_unknown_tags_are_refused() {
        for src in [
            "a: !!binary aGVsbG8=\n",
            "a: !mytag 3\n",
            "a: !!python/object x\n",
        ] {
            let d = parse("t.yaml", src).expect_err(src);
            assert!(
                d.message.contains("is not allowed in a spec"),
                "{src}: {d:?}"
            );
            assert!(
                d.span.start >= 3 && d.span.start < src.len(),
                "{src}: {d:?}"
            );
        }
    }
}
