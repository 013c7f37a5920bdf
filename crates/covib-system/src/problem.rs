//! What is wrong with a file: every problem at once, each with its place.

use std::fmt;

use crate::tree::Position;

/// One problem of a system file or a configuration file.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Line and column in the file, where the format gives them (TOML always; JSON for
    /// syntax errors).
    pub at: Option<Position>,
    /// The entry it concerns, e.g. ``mount `cab_front_left` `` or `parameters`.
    pub entry: String,
    /// What is wrong and what is allowed, e.g. ``unknown key `stifness`; did you mean
    /// `stiffness`?``.
    pub message: String,
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.entry.is_empty() {
            f.write_str(&self.message)
        } else {
            write!(f, "{}: {}", self.entry, self.message)
        }
    }
}

/// Every problem of one file, sorted by position (then in the order found).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct Problems {
    /// The file's name as the user gave it (or a description, e.g. `the embedded truck`).
    pub origin: String,
    /// The problems.
    pub list: Vec<Problem>,
}

impl Problems {
    pub(crate) fn new(origin: &str, mut list: Vec<Problem>) -> Problems {
        // A stable sort keeps the order found among problems without a position.
        list.sort_by_key(|p| {
            p.at.map_or((usize::MAX, usize::MAX), |a| (a.line, a.column))
        });
        Problems {
            origin: origin.to_string(),
            list,
        }
    }
}

impl fmt::Display for Problems {
    /// One line per problem: `FILE:LINE:COL: entry: message`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, p) in self.list.iter().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            match p.at {
                Some(at) => write!(f, "{}:{at}: {p}", self.origin)?,
                None => write!(f, "{}: {p}", self.origin)?,
            }
        }
        Ok(())
    }
}

/// The closest of `candidates` to `name` (normalized Levenshtein similarity at least 0.5,
/// on lower case: at most one edit in two characters), for "did you mean" hints.
pub fn closest<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = name.to_ascii_lowercase();
    candidates
        .into_iter()
        .map(|c| {
            (
                c,
                strsim::normalized_levenshtein(&lower, &c.to_ascii_lowercase()),
            )
        })
        .filter(|&(_, score)| score >= SIMILAR)
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(c, _)| c)
}

/// The normalized Levenshtein similarity from which a name counts as close: at most one
/// edit in two characters (`kk` for `k`). Below, a guess misleads more than it helps: at
/// 0.3, `nosuch` was offered `c_sus4`, four edits in six.
pub(crate) const SIMILAR: f64 = 0.5;

/// How many valid names [`hint_or_names`] lists in full; beyond, it gives their number.
pub(crate) const LISTED: usize = 30;

/// What to say after an unknown `name` among the system's `kinds` (a plural, say
/// "parameters"): `"; did you mean `x`?"` for a close one, else the valid names when there
/// are at most [`LISTED`], else how many there are and that none is close.
pub(crate) fn hint_or_names<'a>(
    name: &str,
    kinds: &str,
    candidates: impl IntoIterator<Item = &'a str> + Clone,
) -> String {
    if let close @ Some(_) = closest(name, candidates.clone()) {
        return hint(close);
    }
    let all: Vec<&str> = candidates.into_iter().collect();
    match all.len() {
        0 => format!("; the system has no {kinds}"),
        n if n <= LISTED => {
            let quoted: Vec<String> = all.iter().map(|c| format!("`{c}`")).collect();
            format!("; the {kinds} are {}", quoted.join(", "))
        }
        n => format!("; none of the system's {n} {kinds} has a similar name"),
    }
}

/// `"; did you mean `x`?"` or nothing.
pub(crate) fn hint(suggestion: Option<&str>) -> String {
    suggestion.map_or(String::new(), |s| format!("; did you mean `{s}`?"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn problems_print_one_line_each_sorted_by_position() {
        let at = |line, column| Some(Position { line, column });
        let p = Problems::new(
            "bus.toml",
            vec![
                Problem {
                    at: at(9, 1),
                    entry: "mount `m`".into(),
                    message: "b".into(),
                },
                Problem {
                    at: None,
                    entry: String::new(),
                    message: "c".into(),
                },
                Problem {
                    at: at(3, 5),
                    entry: "body `x`".into(),
                    message: "a".into(),
                },
            ],
        );
        assert_eq!(
            p.to_string(),
            "bus.toml:3:5: body `x`: a\nbus.toml:9:1: mount `m`: b\nbus.toml: c"
        );
    }

    #[test]
    fn closest_suggests_a_near_name_only() {
        assert_eq!(
            closest("stifness", ["stiffness", "damping"]),
            Some("stiffness")
        );
        assert_eq!(closest("K_CAB1", ["k_cab1", "k_cab2x"]), Some("k_cab1"));
        assert_eq!(closest("zzzzzz", ["stiffness", "at"]), None);
        // four edits in six characters is not close
        assert_eq!(closest("nosuch", ["c_sus4", "k_cab1"]), None);
        assert_eq!(closest("m_bdy", ["m_body"]), Some("m_body"));
        assert_eq!(closest("kk", ["k", "c"]), Some("k"));
    }

    #[test]
    fn an_unknown_name_without_a_close_one_gets_the_valid_names_or_their_number() {
        assert_eq!(
            hint_or_names("m_bdy", "parameters", ["m_body", "k"]),
            "; did you mean `m_body`?"
        );
        assert_eq!(
            hint_or_names("nosuch", "parameters", ["m_body", "k"]),
            "; the parameters are `m_body`, `k`"
        );
        let many: Vec<String> = (0..=LISTED).map(|i| format!("k_{i}")).collect();
        assert_eq!(
            hint_or_names("nosuch", "parameters", many.iter().map(String::as_str)),
            format!(
                "; none of the system's {} parameters has a similar name",
                LISTED + 1
            )
        );
        assert_eq!(
            hint_or_names("nosuch", "parameters", []),
            "; the system has no parameters"
        );
    }
}
