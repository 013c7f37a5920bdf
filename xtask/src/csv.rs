//! A tiny CSV writer (RFC 4180 quoting) that builds the file in memory.

use crate::numfmt::num;

/// A CSV file being built: a header, then rows.
#[derive(Debug, Clone, Default)]
pub struct Csv {
    text: String,
}

/// One CSV cell.
pub enum Cell<'a> {
    /// Text, quoted if it holds a comma, quote or newline.
    Text(&'a str),
    /// A number, formatted by [`num`].
    Num(f64),
}

fn quote(s: &str) -> String {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl Csv {
    /// A CSV with this header.
    pub fn new(header: &[&str]) -> Self {
        let mut text = header
            .iter()
            .map(|h| quote(h))
            .collect::<Vec<_>>()
            .join(",");
        text.push('\n');
        Csv { text }
    }

    /// Appends a row.
    pub fn row(&mut self, cells: &[Cell<'_>]) {
        let line = cells
            .iter()
            .map(|c| match c {
                Cell::Text(s) => quote(s),
                Cell::Num(x) => num(*x),
            })
            .collect::<Vec<_>>()
            .join(",");
        self.text.push_str(&line);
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
        assert_eq!(
            c.finish(),
            "a,\"b,c\"\n\"k_cab1,2 (front)\",0.5\n\"say \"\"hi\"\"\",0\n"
        );
    }
}
