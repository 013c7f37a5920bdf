//! Number and CSV formatting shared by the `covib` binary and `cargo xtask reproduce`.
//!
//! One rule for each job, so that a number reads the same in a terminal table, in a CSV
//! the binary writes and in the committed reproduction report:
//!
//! - [`sig`]: a number for people (tables, prose): `digits` significant digits in fixed
//!   notation, integer digits always kept, an exponent only below `1e-4` or from `1e10`;
//!   [`pct`] is the same with an explicit sign and `%`.
//! - [`stable`]: a number for committed files: rounded to 8 significant digits, then
//!   printed in Rust's shortest round-trip form, so round-off in the last bits
//!   (`0.1 + 0.2`) never shows and reruns write identical bytes.
//! - [`stable_sig`]: the same with fewer digits, for values whose last digits are noise.
//! - [`round_sig`]: the rounding itself, as a number.
//! - [`typed`]: a value quoted in a message, as a user would type it.
//! - [`csv`]: RFC 4180 quoting of a field and a small in-memory CSV builder.
//! - [`shortest()`]: the bytes of Rust's `{}` for an `f64` (shortest round trip), faster, for
//!   files with many numbers (`samples.csv`).
//!
//! ```
//! use covib_format::{sig, stable, pct};
//! assert_eq!(sig(30.812, 3), "30.8");
//! assert_eq!(stable(0.1 + 0.2), "0.3");
//! assert_eq!(pct(5.2, 2), "+5.2 %");
//! ```

pub mod csv;
mod shortest;

pub use shortest::shortest;

/// `x` rounded to `digits` significant digits (`digits ≥ 1`), as a number. Zero and
/// non-finite values come back unchanged.
pub fn round_sig(x: f64, digits: usize) -> f64 {
    if x == 0.0 || !x.is_finite() {
        return x;
    }
    format!("{:.*e}", digits.max(1) - 1, x).parse().unwrap_or(x)
}

/// `x` for committed files: [`round_sig`] to 8 digits, printed in the shortest form that
/// reads back to that value (`30.8`, `0.0012345`, `0.000000000001`). Zero, including
/// negative zero, prints as `0`.
pub fn stable(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    format!("{}", round_sig(x, 8))
}

/// [`stable`] of `x` first rounded to `digits ≤ 8` significant digits: for CSV columns
/// whose last digits could depend on the thread count of a parallel solver.
pub fn stable_sig(x: f64, digits: usize) -> String {
    stable(round_sig(x, digits.min(8)))
}

/// `x` as a user would type it, in messages that quote a value: Rust's shortest
/// round-trip form (`0.1`, `52000`, `1e-9`) while that is at most 16 characters long, else
/// the shortest round-trip scientific form (`1e300`, not three hundred digits).
pub fn typed(x: f64) -> String {
    let plain = format!("{x}");
    if plain.len() <= 16 {
        plain
    } else {
        format!("{x:e}")
    }
}

/// `x` with `digits` significant digits for people: fixed notation with the decimals
/// those digits need (`sig(30.812, 3) = "30.8"`, `sig(0.0001234, 2) = "0.00012"`), all
/// integer digits kept (`sig(1234.56, 2) = "1235"`), and `d.dde±x` notation below `1e-4`
/// and from `1e10`. Zero prints as `0`; NaN and infinities as Rust prints them.
pub fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let digits = digits.max(1);
    // The magnitude after rounding: 9.996 to 3 digits is 10.0, not 10.00.
    let mag = round_sig(x, digits).abs().log10().floor() as i32;
    if !(-4..=9).contains(&mag) {
        return format!("{:.*e}", digits - 1, x);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    format!("{x:.decimals$}")
}

/// A signed percentage with `digits` significant digits and an explicit sign: `+30.8 %`.
pub fn pct(x: f64, digits: usize) -> String {
    let s = sig(x, digits);
    if x > 0.0 {
        format!("+{s} %")
    } else {
        format!("{s} %")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stable_hides_round_off() {
        assert_eq!(stable(0.1 + 0.2), "0.3");
        assert_eq!(stable(-0.0), "0");
        assert_eq!(stable(30.8), "30.8");
        assert_eq!(stable(1.0e-12), "0.000000000001");
        // Eight digits survive, the ninth is rounded.
        assert_eq!(stable(1.234_567_849), "1.2345678");
        assert_eq!(stable(f64::INFINITY), "inf");
        assert_eq!(stable_sig(2.0 / 3.0, 5), "0.66667");
    }

    #[test]
    fn sig_rounds_to_significant_digits() {
        assert_eq!(sig(30.812, 3), "30.8");
        assert_eq!(sig(0.0001234, 2), "0.00012");
        assert_eq!(sig(-4.349, 2), "-4.3");
        assert_eq!(sig(1234.56, 2), "1235");
        assert_eq!(sig(-0.00001, 2), "-1.0e-5");
        assert_eq!(sig(2.5e10, 3), "2.50e10");
        assert_eq!(sig(0.0, 3), "0");
        assert_eq!(sig(-0.0, 3), "0");
        assert_eq!(sig(f64::NAN, 3), "NaN");
        // A rounding that carries into a new digit keeps the digits asked for.
        assert_eq!(sig(9.996, 3), "10.0");
    }

    #[test]
    fn typed_values_stay_short_and_exact() {
        assert_eq!(typed(52000.0), "52000");
        assert_eq!(typed(0.1), "0.1");
        assert_eq!(typed(1e300), "1e300");
        assert_eq!(typed(1e-9), "0.000000001");
        assert_eq!(typed(1.234567890123e-12), "1.234567890123e-12");
        assert_eq!(typed(-1.0 / 3.0), "-3.333333333333333e-1");
        for x in [1e300, 1.0 / 3.0, 6.02214076e23, -2.5e-300] {
            assert_eq!(typed(x).parse::<f64>().unwrap(), x);
        }
    }

    #[test]
    fn percentages_carry_their_sign() {
        assert_eq!(pct(5.2, 2), "+5.2 %");
        assert_eq!(pct(-0.004, 1), "-0.004 %");
        assert_eq!(pct(0.0, 2), "0 %");
    }

    #[test]
    fn round_sig_is_the_number_sig_prints() {
        // (Where `x` has more integer digits than `digits`, sig keeps them all.)
        for (x, d) in [
            (30.812, 3),
            (0.000123456, 4),
            (-9876.54321, 6),
            (1.5, 1),
            (9.996, 3),
        ] {
            let r = round_sig(x, d);
            assert_eq!(r, sig(x, d).parse::<f64>().unwrap(), "{x} {d}");
        }
    }
}
