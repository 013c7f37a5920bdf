//! Shared output plumbing: formats, error reporting, config loading, tables.

use anyhow::Context;
use std::io::Write;

/// Output formats. Each subcommand accepts its own subset (see [`formats`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// Aligned columns for people.
    Table,
    /// One JSON document.
    Json,
    /// Comma-separated values with a header line.
    Csv,
}

/// Prints every line of `e` (and its causes) as `error: ...` on stderr and exits with code 2.
/// A cause whose text the message already holds (an error that quotes its source) is not
/// repeated.
pub fn fail(e: &anyhow::Error) -> ! {
    fail_lines(&error_text(e))
}

/// The text of `e` and its causes, each cause once.
fn error_text(e: &anyhow::Error) -> String {
    let mut text = e.to_string();
    for cause in e.chain().skip(1) {
        let cause = cause.to_string();
        if !text.contains(&cause) {
            text.push_str(&format!(": {cause}"));
        }
    }
    text
}

/// Prints each non-empty line of `text` as `error: ...` on stderr and exits with code 2.
pub fn fail_lines(text: &str) -> ! {
    let stderr = std::io::stderr();
    let mut err = stderr.lock();
    for line in text.lines().map(str::trim_end).filter(|l| !l.is_empty()) {
        let line = line.strip_prefix("error: ").unwrap_or(line);
        let _ = writeln!(err, "error: {line}");
    }
    std::process::exit(2)
}

/// Prints each line of `text` as `warning: ...` on stderr.
pub fn warn(text: &str) {
    let stderr = std::io::stderr();
    let mut err = stderr.lock();
    for line in text.lines().map(str::trim_end).filter(|l| !l.is_empty()) {
        let _ = writeln!(err, "warning: {line}");
    }
}

/// The value parser of a subcommand's `--format`: exactly the formats it writes, so that
/// `--help` lists those and no others, and any other value is an error naming the allowed
/// ones.
pub fn formats(allowed: &'static [Format]) -> FormatParser {
    FormatParser(allowed)
}

/// See [`formats`].
#[derive(Debug, Clone, Copy)]
pub struct FormatParser(&'static [Format]);

impl clap::builder::TypedValueParser for FormatParser {
    type Value = Format;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<Format, clap::Error> {
        let text = value.to_string_lossy();
        if let Some(f) = self.0.iter().find(|f| name(**f) == text) {
            return Ok(*f);
        }
        let flag = arg
            .and_then(|a| a.get_long())
            .map_or_else(|| "--format".to_string(), |l| format!("--{l}"));
        let names: Vec<&str> = self.0.iter().map(|f| name(*f)).collect();
        let msg = format!(
            "invalid value '{text}' for '{flag}': `covib {}` writes {}; allowed: {}\n",
            cmd.get_name(),
            match names.split_last() {
                Some((last, rest)) if !rest.is_empty() => format!("{} or {last}", rest.join(", ")),
                _ => names.join(""),
            },
            names.join(", ")
        );
        Err(clap::Error::raw(clap::error::ErrorKind::InvalidValue, msg).with_cmd(cmd))
    }

    fn possible_values(
        &self,
    ) -> Option<Box<dyn Iterator<Item = clap::builder::PossibleValue> + '_>> {
        Some(Box::new(
            self.0
                .iter()
                .map(|f| clap::builder::PossibleValue::new(name(*f))),
        ))
    }
}

/// The name of a format as typed after `--format`.
pub fn name(f: Format) -> &'static str {
    match f {
        Format::Table => "table",
        Format::Json => "json",
        Format::Csv => "csv",
    }
}

/// Writes `text` to stdout in one go (the whole document is built first, so that an error
/// never leaves half a document on stdout).
pub fn emit(text: &str) -> anyhow::Result<()> {
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        // A closed pipe (`covib ... | head`) is not an error worth a message.
        Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => std::process::exit(0),
        Err(e) => Err(e).context("cannot write to stdout"),
    }
}

/// Pretty JSON with a trailing newline.
pub fn json(value: &serde_json::Value) -> String {
    let mut s = serde_json::to_string_pretty(value).expect("a JSON value always serializes");
    s.push('\n');
    s
}

/// A table for people: a heading, then columns aligned (text left, numbers right).
pub struct Table {
    header: Vec<String>,
    rows: Vec<Vec<String>>,
    numeric: Vec<bool>,
}

impl Table {
    /// A table with these column titles; `numeric[i]` right-aligns column `i`.
    pub fn new(header: &[&str], numeric: &[bool]) -> Self {
        Table {
            header: header.iter().map(|s| s.to_string()).collect(),
            rows: Vec::new(),
            numeric: numeric.to_vec(),
        }
    }

    /// Appends a row.
    pub fn row(&mut self, cells: Vec<String>) {
        self.rows.push(cells);
    }

    /// Renders the table.
    pub fn render(&self) -> String {
        let n = self.header.len();
        let mut width = vec![0usize; n];
        for r in std::iter::once(&self.header).chain(&self.rows) {
            for (w, c) in width.iter_mut().zip(r) {
                *w = (*w).max(c.chars().count());
            }
        }
        let line = |cells: &[String]| -> String {
            let mut s = String::new();
            for (i, c) in cells.iter().enumerate() {
                if i > 0 {
                    s.push_str("  ");
                }
                let pad = width[i].saturating_sub(c.chars().count());
                let last = i + 1 == cells.len();
                if self.numeric.get(i).copied().unwrap_or(false) {
                    s.push_str(&" ".repeat(pad));
                    s.push_str(c);
                } else {
                    s.push_str(c);
                    if !last {
                        s.push_str(&" ".repeat(pad));
                    }
                }
            }
            let mut s = s.trim_end().to_string();
            s.push('\n');
            s
        };
        let mut out = line(&self.header);
        let rule: Vec<String> = width.iter().map(|w| "-".repeat(*w)).collect();
        out.push_str(&line(&rule));
        for r in &self.rows {
            out.push_str(&line(r));
        }
        out
    }
}
