//! Command-line parsing plumbing shared by every subcommand: negative numbers as values,
//! value parsers that check a flag's range (so that the error names the flag, the value as
//! typed, its unit and the allowed range), the values as typed for later cross-checks, and
//! clap's error text in our `error:` convention.

use std::ffi::OsString;
use std::sync::OnceLock;

use clap::{CommandFactory, FromArgMatches};

/// The values of the chosen subcommand's flags as the user typed them (flag id -> text).
static TYPED: OnceLock<Vec<(String, String)>> = OnceLock::new();

/// Parses the process arguments into `T`.
///
/// Every flag that takes a value accepts a negative number as that value (`--speed-kmh -5`
/// is the value -5, which the flag's own range check then rejects in the user's terms),
/// instead of clap's "unexpected argument '-5' found".
pub fn parse<T: CommandFactory + FromArgMatches>() -> Result<T, clap::Error> {
    parse_from::<T, _, _>(std::env::args_os())
}

/// As [`parse`], from the given arguments (the first is the program name).
pub fn parse_from<T, I, A>(args: I) -> Result<T, clap::Error>
where
    T: CommandFactory + FromArgMatches,
    I: IntoIterator<Item = A>,
    A: Into<OsString> + Clone,
{
    let mut cmd = T::command().mut_subcommands(|sub| {
        sub.mut_args(|a| {
            if a.get_action().takes_values() {
                a.allow_negative_numbers(true)
            } else {
                a
            }
        })
    });
    let matches = cmd.try_get_matches_from_mut(args)?;
    if let Some((_, sub)) = matches.subcommand() {
        let typed = sub
            .ids()
            .filter_map(|id| {
                let raw: Vec<String> = sub
                    .try_get_raw(id.as_str())
                    .ok()??
                    .map(|r| r.to_string_lossy().into_owned())
                    .collect();
                Some((id.as_str().to_string(), raw.join(",")))
            })
            .collect();
        let _ = TYPED.set(typed);
    }
    T::from_arg_matches(&matches).map_err(|e| e.format(&mut cmd))
}

/// The value of flag `id` (its field name) as typed, or `fallback` when it was not typed
/// (a default value).
pub fn typed(id: &str, fallback: impl std::fmt::Display) -> String {
    TYPED
        .get()
        .and_then(|t| t.iter().find(|(k, _)| k == id))
        .map_or_else(|| fallback.to_string(), |(_, v)| v.clone())
}

/// clap's error text in the covib convention: the lines of the message itself start with
/// `error:`; clap's tips, the usage line and the pointer to `--help` follow as they are.
pub fn clap_error_text(e: &clap::Error) -> String {
    let text = e.render().to_string();
    let mut out = String::new();
    let mut in_message = true;
    for line in text.lines() {
        let line = line.trim_end();
        if line.is_empty() {
            in_message = false;
        }
        if in_message {
            let line = line.strip_prefix("error: ").unwrap_or(line);
            out.push_str("error: ");
            out.push_str(line);
        } else {
            out.push_str(line);
        }
        out.push('\n');
    }
    out
}

/// One end of a flag's allowed range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Bound {
    /// No limit on this side (but the value must be finite).
    Unbounded,
    /// The end itself is allowed.
    Closed(f64),
    /// The end itself is not allowed.
    Open(f64),
}

/// The text of a range, e.g. `> 0 and <= 5.95e6 km/h`.
pub fn range_text(lo: Bound, hi: Bound, unit: &str) -> String {
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    let lo = match lo {
        Bound::Unbounded => None,
        Bound::Closed(x) => Some(format!(">= {x}")),
        Bound::Open(x) => Some(format!("> {x}")),
    };
    let hi = match hi {
        Bound::Unbounded => None,
        Bound::Closed(x) => Some(format!("<= {x}")),
        Bound::Open(x) => Some(format!("< {x}")),
    };
    match (lo, hi) {
        (Some(l), Some(h)) => format!("{l}{unit} and {h}{unit}"),
        (Some(b), None) | (None, Some(b)) => format!("{b}{unit}"),
        (None, None) => format!("finite{unit}"),
    }
}

/// A value parser for a real-valued flag in `unit` with the allowed range `lo .. hi`:
/// clap then reports `invalid value '<as typed>' for '--flag <UNIT>': must be ...`.
pub fn number(
    unit: &'static str,
    lo: Bound,
    hi: Bound,
) -> impl Fn(&str) -> Result<f64, String> + Clone + Send + Sync + 'static {
    move |text: &str| {
        let rule = format!("must be a number {}", range_text(lo, hi, unit));
        let x: f64 = text
            .trim()
            .parse()
            .map_err(|_| format!("not a number; {rule}"))?;
        let above = match lo {
            Bound::Unbounded => true,
            Bound::Closed(l) => x >= l,
            Bound::Open(l) => x > l,
        };
        let below = match hi {
            Bound::Unbounded => true,
            Bound::Closed(h) => x <= h,
            Bound::Open(h) => x < h,
        };
        if x.is_finite() && above && below {
            Ok(x)
        } else {
            Err(rule)
        }
    }
}

/// A value parser for a whole-number flag of at least `min` (and at most `max`, if given).
pub fn count(
    what: &'static str,
    min: usize,
    max: Option<usize>,
) -> impl Fn(&str) -> Result<usize, String> + Clone + Send + Sync + 'static {
    move |text: &str| {
        let rule = match max {
            Some(m) => format!("must be a whole number of {what} from {min} to {m}"),
            None => format!("must be a whole number of {what}, at least {min}"),
        };
        let n: usize = text.trim().parse().map_err(|_| rule.clone())?;
        if n < min || max.is_some_and(|m| n > m) {
            Err(rule)
        } else {
            Ok(n)
        }
    }
}

/// A value parser for a seed: a whole number from 0 to 2^64 - 1.
pub fn seed(text: &str) -> Result<u64, String> {
    text.trim()
        .parse()
        .map_err(|_| format!("a seed must be a whole number from 0 to {}", u64::MAX))
}

/// A value parser for an ISO 8608 road class: checks it, keeps the text.
pub fn road_class(text: &str) -> Result<String, String> {
    text.parse::<covib_road::RoadClass>()
        .map(|_| text.to_string())
        .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn number_checks_both_ends() {
        let p = number("m", Bound::Open(0.0), Bound::Closed(10.0));
        assert_eq!(p("10"), Ok(10.0));
        assert_eq!(p("1e-3"), Ok(1e-3));
        assert!(p("0").unwrap_err().contains("> 0 m and <= 10 m"));
        assert!(p("10.5").is_err());
        assert!(p("nan").is_err());
        assert!(p("inf").is_err());
        assert!(p("ten").unwrap_err().starts_with("not a number"));
    }

    #[test]
    fn count_and_seed() {
        let c = count("steps", 2, None);
        assert_eq!(c("2"), Ok(2));
        assert!(c("1").unwrap_err().contains("at least 2"));
        assert!(c("-3").is_err());
        assert_eq!(seed("18446744073709551615"), Ok(u64::MAX));
        assert!(seed("-1").is_err());
    }
}
