//! The file as a tree of values with their source positions, the same for TOML and JSON.
//!
//! TOML is read by the `toml` crate's span-preserving parser, so every key and value knows
//! its line and column. JSON is read by `serde_json` into the same tree through a visitor
//! that keeps every key of an object (so that a key given twice is caught, where
//! `serde_json::Value` would silently keep the last); `serde_json` gives positions for
//! syntax errors only, so JSON entries are named by their path instead. `serde_json` reads
//! numbers with its `float_roundtrip` feature (set in the workspace), so that a JSON file
//! gives exactly the numbers of its TOML twin (a property test caught the default
//! parser rounding the last bit).

use std::borrow::Cow;
use std::fmt;
use std::ops::Range;

/// A value of the file.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Value<'s> {
    Table(Vec<(Key<'s>, Node<'s>)>),
    Array(Vec<Node<'s>>),
    Number(f64),
    /// Borrowed from the source where the format allows (a TOML string without escapes).
    Str(Cow<'s, str>),
    Bool(bool),
    /// A value of a kind the format has and ours does not use (a TOML date, JSON null).
    Other(&'static str),
}

/// A value with its byte range in the source, where the format gives one.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Node<'s> {
    pub value: Value<'s>,
    pub span: Option<Range<usize>>,
}

/// A table key with its byte range in the source.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Key<'s> {
    pub name: Cow<'s, str>,
    pub span: Option<Range<usize>>,
}

impl Value<'_> {
    /// The kind of value, for messages: "a number", "a string", ...
    pub fn kind(&self) -> &'static str {
        match self {
            Value::Table(_) => "a table",
            Value::Array(_) => "an array",
            Value::Number(_) => "a number",
            Value::Str(_) => "a string",
            Value::Bool(_) => "a boolean",
            Value::Other(k) => k,
        }
    }
}

/// A 1-based line and column (in characters).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub struct Position {
    /// Line, from 1.
    pub line: usize,
    /// Column, from 1, in characters.
    pub column: usize,
}

impl fmt::Display for Position {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}", self.line, self.column)
    }
}

/// The line and column of byte `offset` of `source`.
pub(crate) fn position(source: &str, offset: usize) -> Position {
    LineIndex::new(source).position(offset)
}

/// The byte offsets where the lines of a source text start, for positions of many spans
/// of one file (a binary search each, instead of a scan from the file's start).
#[derive(Debug, Clone)]
pub(crate) struct LineIndex<'s> {
    source: &'s str,
    starts: Vec<usize>,
}

impl<'s> LineIndex<'s> {
    /// The line starts of `source`.
    pub(crate) fn new(source: &'s str) -> Self {
        let starts = std::iter::once(0)
            .chain(source.match_indices('\n').map(|(i, _)| i + 1))
            .collect();
        LineIndex { source, starts }
    }

    /// The one-based line and column (in characters) of byte `offset`, moved back to a
    /// character boundary; an offset past the end is the end.
    pub(crate) fn position(&self, offset: usize) -> Position {
        let mut offset = offset.min(self.source.len());
        while !self.source.is_char_boundary(offset) {
            offset -= 1;
        }
        // the last line starting at or before offset
        let line = self.starts.partition_point(|&s| s <= offset);
        let start = self.starts[line - 1];
        let column = self.source[start..offset].chars().count() + 1;
        Position { line, column }
    }
}

/// The two formats, chosen by the file's extension.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// TOML (`.toml`).
    Toml,
    /// JSON (`.json`).
    Json,
}

/// A syntax error of the file, with its position where the parser gives one.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct SyntaxError {
    pub at: Option<Position>,
    pub message: String,
}

/// Parses `source` into a tree.
pub(crate) fn parse(source: &str, format: Format) -> Result<Node<'_>, SyntaxError> {
    match format {
        Format::Toml => parse_toml(source),
        Format::Json => parse_json(source),
    }
}

fn parse_toml(source: &str) -> Result<Node<'_>, SyntaxError> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(source).map_err(|e| SyntaxError {
        at: e.span().map(|s| position(source, s.start)),
        message: e.message().trim().to_string(),
    })?;
    fn convert<'s>(source: &'s str, v: &toml::Spanned<DeValue<'s>>) -> Node<'s> {
        let span = v.span();
        let value = match v.get_ref() {
            DeValue::String(s) => Value::Str(s.clone()),
            // The parser keeps numbers as text: read the exact source text back.
            DeValue::Integer(_) | DeValue::Float(_) => toml_number(&source[span.clone()])
                .map_or(Value::Other("a number out of range"), Value::Number),
            DeValue::Boolean(b) => Value::Bool(*b),
            DeValue::Datetime(_) => Value::Other("a date"),
            DeValue::Array(a) => Value::Array(a.iter().map(|x| convert(source, x)).collect()),
            DeValue::Table(t) => Value::Table(table(source, t)),
        };
        Node {
            value,
            span: Some(span),
        }
    }
    fn table<'s>(source: &'s str, t: &DeTable<'s>) -> Vec<(Key<'s>, Node<'s>)> {
        t.iter()
            .map(|(k, v)| {
                (
                    Key {
                        name: k.get_ref().clone(),
                        span: Some(k.span()),
                    },
                    convert(source, v),
                )
            })
            .collect()
    }
    Ok(Node {
        value: Value::Table(table(source, doc.get_ref())),
        span: Some(doc.span()),
    })
}

/// A TOML integer or float from its source text (underscores, signs, `0x`/`0o`/`0b`,
/// `inf`, `nan`).
fn toml_number(text: &str) -> Option<f64> {
    let t: Cow<'_, str> = if text.contains('_') {
        text.chars()
            .filter(|&c| c != '_')
            .collect::<String>()
            .into()
    } else {
        text.into()
    };
    let t: &str = &t;
    let (sign, body) = match t.strip_prefix('-') {
        Some(b) => (-1.0, b),
        None => (1.0, t.strip_prefix('+').unwrap_or(t)),
    };
    for (prefix, radix) in [("0x", 16), ("0o", 8), ("0b", 2)] {
        if let Some(digits) = body.strip_prefix(prefix) {
            return i64::from_str_radix(digits, radix).ok().map(|v| v as f64);
        }
    }
    body.parse::<f64>().ok().map(|v| sign * v)
}

fn parse_json(source: &str) -> Result<Node<'_>, SyntaxError> {
    let mut de = serde_json::Deserializer::from_str(source);
    let node: JsonNode = serde::Deserialize::deserialize(&mut de).map_err(|e| json_error(&e))?;
    de.end().map_err(|e| json_error(&e))?;
    Ok(node.0)
}

fn json_error(e: &serde_json::Error) -> SyntaxError {
    let at = (e.line() > 0).then(|| Position {
        line: e.line(),
        column: e.column(),
    });
    // serde_json appends " at line L column C"; we give the position ourselves.
    let text = e.to_string();
    let message = match text.rfind(" at line ") {
        Some(i) => text[..i].to_string(),
        None => text,
    };
    SyntaxError { at, message }
}

/// A JSON value read into a [`Node`], keeping repeated keys.
struct JsonNode<'de>(Node<'de>);

impl<'de> serde::Deserialize<'de> for JsonNode<'de> {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        d.deserialize_any(JsonVisitor)
    }
}

struct JsonVisitor;

fn plain(value: Value<'_>) -> JsonNode<'_> {
    JsonNode(Node { value, span: None })
}

impl<'de> serde::de::Visitor<'de> for JsonVisitor {
    type Value = JsonNode<'de>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a JSON value")
    }
    fn visit_bool<E>(self, v: bool) -> Result<JsonNode<'de>, E> {
        Ok(plain(Value::Bool(v)))
    }
    fn visit_i64<E>(self, v: i64) -> Result<JsonNode<'de>, E> {
        Ok(plain(Value::Number(v as f64)))
    }
    fn visit_u64<E>(self, v: u64) -> Result<JsonNode<'de>, E> {
        Ok(plain(Value::Number(v as f64)))
    }
    fn visit_f64<E>(self, v: f64) -> Result<JsonNode<'de>, E> {
        Ok(plain(Value::Number(v)))
    }
    fn visit_borrowed_str<E>(self, v: &'de str) -> Result<JsonNode<'de>, E> {
        Ok(plain(Value::Str(Cow::Borrowed(v))))
    }
    fn visit_str<E>(self, v: &str) -> Result<JsonNode<'de>, E> {
        Ok(plain(Value::Str(Cow::Owned(v.to_string()))))
    }
    fn visit_string<E>(self, v: String) -> Result<JsonNode<'de>, E> {
        Ok(plain(Value::Str(Cow::Owned(v))))
    }
    fn visit_unit<E>(self) -> Result<JsonNode<'de>, E> {
        Ok(plain(Value::Other("null")))
    }
    fn visit_seq<A: serde::de::SeqAccess<'de>>(
        self,
        mut seq: A,
    ) -> Result<JsonNode<'de>, A::Error> {
        let mut items = Vec::new();
        while let Some(JsonNode(n)) = seq.next_element()? {
            items.push(n);
        }
        Ok(plain(Value::Array(items)))
    }
    fn visit_map<A: serde::de::MapAccess<'de>>(
        self,
        mut map: A,
    ) -> Result<JsonNode<'de>, A::Error> {
        let mut entries = Vec::new();
        while let Some((k, JsonNode(v))) = map.next_entry::<String, JsonNode<'de>>()? {
            entries.push((
                Key {
                    name: Cow::Owned(k),
                    span: None,
                },
                v,
            ));
        }
        Ok(plain(Value::Table(entries)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn toml_numbers_read_back_exactly() {
        assert_eq!(toml_number("48_000"), Some(48000.0));
        assert_eq!(toml_number("-0.977"), Some(-0.977));
        assert_eq!(toml_number("+1.2e6"), Some(1.2e6));
        assert_eq!(toml_number("0x10"), Some(16.0));
        assert_eq!(toml_number("0b101"), Some(5.0));
        assert_eq!(toml_number("inf"), Some(f64::INFINITY));
        assert!(toml_number("nan").unwrap().is_nan());
    }

    /// The line index gives what counting the newlines before each offset gives, at every
    /// byte of a text with multi-byte characters, empty lines and no final newline.
    #[test]
    fn line_index_matches_a_scan() {
        let s = "a = 1\n\nbé = \"ü\"\r\n  c = [1,\n2]";
        let index = LineIndex::new(s);
        for offset in 0..=s.len() + 2 {
            let mut o = offset.min(s.len());
            while !s.is_char_boundary(o) {
                o -= 1;
            }
            let before = &s[..o];
            let want = Position {
                line: before.matches('\n').count() + 1,
                column: before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1,
            };
            assert_eq!(index.position(offset), want, "offset {offset}");
        }
    }

    #[test]
    fn positions_are_one_based_characters() {
        let s = "a = 1\nbé = 2\n";
        assert_eq!(position(s, 0), Position { line: 1, column: 1 });
        let at = s.find('2').unwrap();
        assert_eq!(position(s, at), Position { line: 2, column: 6 });
    }

    #[test]
    fn toml_and_json_give_the_same_tree_without_spans() {
        fn strip<'s>(n: &Node<'s>) -> Node<'s> {
            let value = match &n.value {
                Value::Table(t) => Value::Table(
                    t.iter()
                        .map(|(k, v)| {
                            (
                                Key {
                                    name: k.name.clone(),
                                    span: None,
                                },
                                strip(v),
                            )
                        })
                        .collect(),
                ),
                Value::Array(a) => Value::Array(a.iter().map(strip).collect()),
                v => v.clone(),
            };
            Node { value, span: None }
        }
        let t = parse(
            "z = 1\na = [1.5, \"x + 1\", true]\n[b]\nc = -2\n",
            Format::Toml,
        )
        .unwrap();
        let j = parse(
            r#"{"z": 1, "a": [1.5, "x + 1", true], "b": {"c": -2}}"#,
            Format::Json,
        )
        .unwrap();
        assert_eq!(strip(&t), j);
    }

    #[test]
    fn repeated_json_keys_are_kept_and_syntax_errors_have_positions() {
        let j = parse(r#"{"a": 1, "a": 2}"#, Format::Json).unwrap();
        let Value::Table(t) = j.value else { panic!() };
        assert_eq!(t.len(), 2);
        let e = parse("{\n  \"a\": 1,\n}", Format::Json).unwrap_err();
        assert_eq!(e.at.map(|p| p.line), Some(3));
        assert!(!e.message.contains("at line"), "{}", e.message);
        let e = parse("a = 1\na = 2\n", Format::Toml).unwrap_err();
        assert_eq!(e.at.map(|p| p.line), Some(2), "{}", e.message);
    }
}
