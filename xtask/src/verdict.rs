//! Claim rows and their verdicts (CLAIMS.md): *matches* (sign and magnitude within a
//! factor of 1.5), *sign only*, *differs*, or *not reproducible* (with the reason).

use std::fmt;

use covib_format::{pct, sig};

/// The factor within which a magnitude counts as matching.
pub const FACTOR: f64 = 1.5;

/// A row's verdict.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    /// Every stated direction holds and every stated magnitude is within a factor of 1.5.
    Matches,
    /// Every stated direction holds, some magnitude is off by more than a factor of 1.5.
    SignOnly,
    /// Some stated direction (or ordering) does not hold.
    Differs,
    /// The statement cannot be checked; the reason.
    NotReproducible(String),
    /// The computation this row needs is not yet in the project; what is missing.
    NotYetAvailable(String),
}

impl fmt::Display for Verdict {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Verdict::Matches => write!(f, "*matches*"),
            Verdict::SignOnly => write!(f, "*sign only*"),
            Verdict::Differs => write!(f, "*differs*"),
            Verdict::NotReproducible(why) => write!(f, "*not reproducible* ({why})"),
            Verdict::NotYetAvailable(what) => write!(f, "**not yet available** ({what})"),
        }
    }
}

impl Verdict {
    /// The verdict's short name, for counts: `matches`, `sign only`, ….
    pub fn short(&self) -> &'static str {
        match self {
            Verdict::Matches => "matches",
            Verdict::SignOnly => "sign only",
            Verdict::Differs => "differs",
            Verdict::NotReproducible(_) => "not reproducible",
            Verdict::NotYetAvailable(_) => "not yet available",
        }
    }
}

/// One checked part of a claim.
#[derive(Debug, Clone, PartialEq)]
pub struct Part {
    /// What was compared, with our value and the paper's.
    pub text: String,
    /// The stated direction (or ordering) holds, or none is stated.
    pub sign_ok: bool,
    /// The stated magnitude is within the factor, or none is stated.
    pub magnitude_ok: bool,
    /// A value without a sign (an error, a contribution): only its size is compared.
    pub unsigned: bool,
}

impl Part {
    fn mark(&self) -> &'static str {
        match (self.sign_ok, self.magnitude_ok) {
            (true, true) => "ok",
            _ if self.unsigned => "outside the factor",
            (true, false) => "magnitude off",
            _ => "direction wrong",
        }
    }

    /// A signed statement: the paper says `paper` % (sign included), we have `ours` %.
    pub fn signed(what: &str, paper: f64, ours: f64) -> Part {
        let sign_ok = ours != 0.0 && ours.signum() == paper.signum();
        Part {
            text: format!("{what} {} (paper {})", pct(ours, 3), pct(paper, 3)),
            sign_ok,
            magnitude_ok: sign_ok && within(paper.abs(), ours.abs()),
            unsigned: false,
        }
    }

    /// A magnitude without a stated sign: the paper says `|Δ| = paper` %.
    pub fn magnitude(what: &str, paper: f64, ours: f64) -> Part {
        Part {
            text: format!(
                "{what} {} (paper {} %, sign not stated)",
                pct(ours, 3),
                sig(paper, 3)
            ),
            sign_ok: true,
            magnitude_ok: within(paper, ours.abs()),
            unsigned: false,
        }
    }

    /// A positive value (an error, a contribution) with no sign to compare: outside the
    /// factor it *differs*.
    pub fn value(what: &str, paper: f64, ours: f64) -> Part {
        let ok = within(paper, ours);
        Part {
            text: format!("{what} {} (paper {})", sig(ours, 3), paper),
            sign_ok: ok,
            magnitude_ok: ok,
            unsigned: true,
        }
    }

    /// A bound `|Δ| < limit` %; up to `FACTOR · limit` counts as matching.
    pub fn bound(what: &str, limit: f64, ours: f64) -> Part {
        Part {
            text: format!(
                "{what} = {} % (paper < {} %)",
                sig(ours.abs(), 2),
                sig(limit, 2)
            ),
            sign_ok: true,
            magnitude_ok: ours.abs() <= FACTOR * limit,
            unsigned: false,
        }
    }

    /// A stated direction: `ours` should have the sign of `expected` (±1).
    pub fn direction(what: &str, expected: f64, ours: f64) -> Part {
        let word = if expected > 0.0 { "rises" } else { "falls" };
        Part {
            text: format!("{what} {} (paper: {word})", pct(ours, 3)),
            sign_ok: ours != 0.0 && ours.signum() == expected.signum(),
            magnitude_ok: true,
            unsigned: false,
        }
    }

    /// A qualitative statement that holds or not.
    pub fn holds(text: String, ok: bool) -> Part {
        Part {
            text,
            sign_ok: ok,
            magnitude_ok: true,
            unsigned: false,
        }
    }
}

/// Whether `ours` is within a factor [`FACTOR`] of `paper` (both magnitudes).
pub fn within(paper: f64, ours: f64) -> bool {
    paper > 0.0 && ours > 0.0 && (ours / paper).max(paper / ours) <= FACTOR
}

/// The verdict of a list of parts: *matches* if every part is fine, *sign only* if every
/// direction holds, *differs* otherwise.
pub fn combine(parts: &[Part]) -> Verdict {
    if parts.iter().all(|p| p.sign_ok && p.magnitude_ok) {
        Verdict::Matches
    } else if parts.iter().all(|p| p.sign_ok) {
        Verdict::SignOnly
    } else {
        Verdict::Differs
    }
}

/// One row of REPRODUCTION.md.
#[derive(Debug, Clone, PartialEq)]
pub struct Row {
    /// CLAIMS.md id: `C1`, `T2-cab-3`, `N1`, `T1`.
    pub id: String,
    /// The paper's figure or table.
    pub figure: String,
    /// The paper's statement or value.
    pub paper: String,
    /// Our figure(s).
    pub ours: String,
    /// The verdict.
    pub verdict: Verdict,
    /// Explanation (may be empty).
    pub note: String,
}

impl Row {
    /// A row whose verdict and `ours` come from `parts`.
    pub fn from_parts(id: &str, figure: &str, paper: &str, parts: &[Part], note: &str) -> Row {
        let ours = parts
            .iter()
            .map(|p| format!("{} [{}]", p.text, p.mark()))
            .collect::<Vec<_>>()
            .join("; ");
        Row {
            id: id.into(),
            figure: figure.into(),
            paper: paper.into(),
            ours,
            verdict: combine(parts),
            note: note.into(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factor_rule() {
        // 30.8 vs 21 is a factor 1.467: within; vs 20 a factor 1.54: not.
        assert!(Part::signed("x", 30.8, 21.0).magnitude_ok);
        assert!(!Part::signed("x", 30.8, 20.0).magnitude_ok);
        assert!(!Part::signed("x", 30.8, -30.8).sign_ok);
        assert!(Part::bound("x", 1.0, -1.4).magnitude_ok);
        assert!(!Part::bound("x", 1.0, 1.6).magnitude_ok);
    }

    #[test]
    fn combine_orders_verdicts() {
        let ok = Part::signed("a", 1.0, 1.0);
        let mag = Part::signed("b", 1.0, 5.0);
        let wrong = Part::signed("c", 1.0, -1.0);
        assert_eq!(combine(std::slice::from_ref(&ok)), Verdict::Matches);
        assert_eq!(combine(&[ok.clone(), mag.clone()]), Verdict::SignOnly);
        assert_eq!(combine(&[ok, mag, wrong]), Verdict::Differs);
    }
}
