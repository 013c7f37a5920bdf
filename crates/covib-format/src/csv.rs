//! CSV: RFC 4180 quoting and a small in-memory builder.

use crate::stable;

/// `s` as one CSV field: quoted (with inner quotes doubled) when it holds a comma, a
/// quote or a line break, as RFC 4180 §2 requires; otherwise as it is.
pub fn field(s: &str) -> String {
    if s.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

/// A CSV file being built in memory: a header, then rows.
#[derive(Debug, Clone, Default)]
pub struct Csv {
    text: String,
}

/// One CSV cell.
#[derive(Debug, Clone, Copy)]
pub enum Cell<'a> {
    /// Text, quoted by [`field`] where needed.
    Text(&'a str),
    /// A number, formatted by [`stable`].
    Num(f64),
}

impl Csv {
    /// A CSV with this header.
    pub fn new(header: &[&str]) -> Self {
        let mut text = header
            .iter()
            .map(|h| field(h))
            .collect::<Vec<_>>()
            .join(",");
        text.push('\n');
        Csv { text }
    }

    /// Appends a row.
    pub fn row(&mut self, cells: &[Cell<'_>]) {
        for (i, c) in cells.iter().enumerate() {
            if i > 0 {
                self.text.push(',');
            }
            match c {
                Cell::Text(s) => self.text.push_str(&field(s)),
                Cell::Num(x) => self.text.push_str(&stable(*x)),
            }
        }
        self.text.push('\n');
    }

    /// The file's text.
    pub fn finish(self) -> String {
        self.text
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quotes_only_when_needed() {
        let mut c = Csv::new(&["a", "b,c"]);
        c.row(&[Cell::Text("k_cab1,2 (front)"), Cell::Num(0.5)]);
        c.row(&[Cell::Text("say \"hi\""), Cell::Num(-0.0)]);
        c.row(&[Cell::Text("two\nlines"), Cell::Num(0.1 + 0.2)]);
        assert_eq!(
            c.finish(),
            "a,\"b,c\"\n\"k_cab1,2 (front)\",0.5\n\"say \"\"hi\"\"\",0\n\"two\nlines\",0.3\n"
        );
        assert_eq!(field("plain"), "plain");
    }
}
