//! Studies in shards: shard `K` of `N` of a design is a contiguous range of its rows, a
//! pure function of `K`, `N` and the design's row count, and its rows file `rows.csv`
//! (the row index, the design row, the responses) is what the merge reads back.
//!
//! Shard `K` (1-based) of `N` over `R` rows holds rows `⌊(K − 1) R / N⌋ .. ⌊K R / N⌋`:
//! consecutive shards meet without gap or overlap, shard sizes differ by at most one, and
//! together the `N` shards hold every row once. Values are written in the shortest form
//! that reads back to the same `f64` (Rust's `Display`), so a merged run computes from
//! exactly the numbers the single run had.

use std::fmt::Write;
use std::ops::Range;
use std::str::FromStr;

use crate::error::{Result, StudyError};

/// Shard `index` (1-based) of `count`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// `K`, from 1 to `count`.
    pub index: usize,
    /// `N`, at least 1.
    pub count: usize,
}

impl FromStr for Shard {
    type Err = StudyError;

    /// `K/N` with whole numbers `1 ≤ K ≤ N`.
    fn from_str(text: &str) -> Result<Shard> {
        let bad = |rule: &str| StudyError::Shard {
            text: text.to_string(),
            rule: rule.to_string(),
        };
        let (k, n) = text
            .split_once('/')
            .ok_or_else(|| bad("must be K/N, shard K (1-based) of N, e.g. 2/8"))?;
        let whole = |s: &str| s.trim().parse::<usize>().ok();
        let (Some(index), Some(count)) = (whole(k), whole(n)) else {
            return Err(bad(
                "K and N must be whole numbers: K/N is shard K (1-based) of N, e.g. 2/8",
            ));
        };
        if count == 0 {
            return Err(bad("N must be at least 1"));
        }
        if index == 0 || index > count {
            return Err(bad(&format!(
                "K must be from 1 to N = {count} (shards are numbered from 1)"
            )));
        }
        Ok(Shard { index, count })
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

impl Shard {
    /// The rows of this shard of a design of `total` rows.
    ///
    /// # Errors
    /// More shards than rows (a shard would be empty).
    pub fn rows(&self, total: usize) -> Result<Range<usize>> {
        if self.count > total {
            return Err(StudyError::Shard {
                text: self.to_string(),
                rule: format!(
                    "N = {} shards is more than the {total} rows of the design: every shard \
                     needs at least one row",
                    self.count
                ),
            });
        }
        Ok(shard_range(self.index, self.count, total))
    }
}

/// Rows `⌊(k − 1) total / n⌋ .. ⌊k total / n⌋` (1-based `k`), computed without overflow.
pub fn shard_range(k: usize, n: usize, total: usize) -> Range<usize> {
    let at = |i: usize| (i as u128 * total as u128 / n.max(1) as u128) as usize;
    at(k.saturating_sub(1))..at(k)
}

/// The header of a rows file: `row`, then the columns.
pub fn rows_header(columns: &[String]) -> String {
    let mut h = String::from("row");
    for c in columns {
        h.push(',');
        h.push_str(c);
    }
    h
}

/// A shard's `rows.csv`: the header ([`rows_header`]), then one line per row: its index in
/// the design (0-based), its `d` design values and its `r` responses.
pub fn rows_csv(columns: &[String], rows: Range<usize>, x: &[f64], d: usize, y: &[f64]) -> String {
    let r = y.len() / rows.len().max(1);
    let mut s = String::with_capacity(rows.len() * (d + r + 1) * 20);
    s.push_str(&rows_header(columns));
    s.push('\n');
    for (i, k) in rows.enumerate() {
        let _ = write!(s, "{k}");
        for v in x[i * d..(i + 1) * d].iter().chain(&y[i * r..(i + 1) * r]) {
            let _ = write!(s, ",{v}");
        }
        s.push('\n');
    }
    s
}

/// The design values and responses of a rows file that must hold exactly `rows`, in order,
/// under `columns` (`d` design values, then the responses).
///
/// # Errors
/// A wrong header, a missing, extra or out-of-order row, a cell that is not a number.
pub fn parse_rows_csv(
    file: &str,
    text: &str,
    columns: &[String],
    d: usize,
    rows: Range<usize>,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let bad = |line: usize, rule: String| StudyError::ShardRows {
        file: file.to_string(),
        line,
        rule,
    };
    let mut lines = text.lines();
    let header = rows_header(columns);
    match lines.next() {
        Some(h) if h == header => {}
        Some(h) => {
            return Err(bad(
                1,
                format!("the header is `{}`, expected `{}`", clip(h), clip(&header)),
            ));
        }
        None => return Err(bad(1, "the file is empty".into())),
    }
    let r = columns.len() - d;
    let mut x = Vec::with_capacity(rows.len() * d);
    let mut y = Vec::with_capacity(rows.len() * r);
    let mut expect = rows.start;
    for (i, l) in lines.enumerate() {
        let line = i + 2;
        if expect == rows.end {
            return Err(bad(
                line,
                format!(
                    "more rows than the shard's {} (rows {}..{})",
                    rows.len(),
                    rows.start,
                    rows.end
                ),
            ));
        }
        let mut cells = l.split(',');
        let k: Option<usize> = cells.next().and_then(|c| c.parse().ok());
        if k != Some(expect) {
            return Err(bad(
                line,
                format!(
                    "expected row {expect} of the design, found `{}`",
                    clip(l.split(',').next().unwrap_or(""))
                ),
            ));
        }
        let mut n = 0;
        for c in cells {
            let v: f64 = c
                .parse()
                .ok()
                .filter(|v: &f64| v.is_finite())
                .ok_or_else(|| bad(line, format!("`{}` is not a finite number", clip(c))))?;
            if n < d {
                x.push(v);
            } else {
                y.push(v);
            }
            n += 1;
        }
        if n != columns.len() {
            return Err(bad(
                line,
                format!("{} values, expected {}", n, columns.len()),
            ));
        }
        expect += 1;
    }
    if expect != rows.end {
        return Err(bad(
            rows.len() + 1,
            format!(
                "the file ends after row {} of the design; the shard holds rows {}..{}",
                expect as i64 - 1,
                rows.start,
                rows.end
            ),
        ));
    }
    Ok((x, y))
}

/// At most 60 characters of `s`, for messages.
fn clip(s: &str) -> String {
    let mut out: String = s.chars().take(60).collect();
    if s.chars().count() > 60 {
        out.push('…');
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn parses_k_of_n_and_names_every_rule() {
        assert_eq!(
            "2/3".parse::<Shard>().unwrap(),
            Shard { index: 2, count: 3 }
        );
        for (text, rule) in [
            ("0/3", "K must be from 1 to N = 3"),
            ("4/3", "K must be from 1 to N = 3"),
            ("1/0", "N must be at least 1"),
            ("3", "must be K/N"),
            ("a/3", "whole numbers"),
            ("-1/3", "whole numbers"),
        ] {
            let e = text.parse::<Shard>().unwrap_err().to_string();
            assert!(e.contains(text) && e.contains(rule), "{text}: {e}");
        }
        let e = Shard { index: 1, count: 5 }
            .rows(4)
            .unwrap_err()
            .to_string();
        assert!(e.contains("more than the 4 rows"), "{e}");
    }

    proptest! {
        /// The shards of any design tile its rows: contiguous, in order, none empty, sizes
        /// within one of each other.
        #[test]
        fn shards_tile_the_rows(total in 1usize..100_000, n in 1usize..64) {
            prop_assume!(n <= total);
            let mut next = 0;
            let (mut small, mut big) = (usize::MAX, 0);
            for k in 1..=n {
                let r = Shard { index: k, count: n }.rows(total).unwrap();
                prop_assert_eq!(r.start, next);
                prop_assert!(!r.is_empty());
                small = small.min(r.len());
                big = big.max(r.len());
                next = r.end;
            }
            prop_assert_eq!(next, total);
            prop_assert!(big - small <= 1);
        }
    }

    #[test]
    fn rows_files_read_back_bit_for_bit_and_check_their_rows() {
        let cols: Vec<String> = ["a", "b", "y"].iter().map(|s| s.to_string()).collect();
        let x = [0.1, 1.0 / 3.0, -2.5e-300, f64::MAX];
        let y = [std::f64::consts::PI, 1e-17];
        let text = rows_csv(&cols, 7..9, &x, 2, &y);
        assert!(text.starts_with("row,a,b,y\n7,"));
        let (px, py) = parse_rows_csv("rows.csv", &text, &cols, 2, 7..9).unwrap();
        assert_eq!(
            px.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            x.map(f64::to_bits)
        );
        assert_eq!(
            py.iter().map(|v| v.to_bits()).collect::<Vec<_>>(),
            y.map(f64::to_bits)
        );
        let err = |t: &str, rows: Range<usize>| {
            parse_rows_csv("s/rows.csv", t, &cols, 2, rows)
                .unwrap_err()
                .to_string()
        };
        assert!(err(&text, 7..10).contains("ends after row 8"));
        assert!(err(&text, 7..8).contains("line 3: more rows"));
        assert!(err(&text, 6..8).contains("expected row 6"));
        assert!(err("row,a,y\n", 0..0).contains("line 1: the header"));
        assert!(err("row,a,b,y\n7,1,2\n", 7..8).contains("2 values, expected 3"));
        assert!(err("row,a,b,y\n7,1,x,2\n", 7..8).contains("`x` is not a finite number"));
        assert!(err("row,a,b,y\n7,1,NaN,2\n", 7..8).contains("s/rows.csv, line 2"));
    }
}
