//! [`shortest`]: the bytes of Rust's `{}` for an `f64`, about twice as fast.
//!
//! Rust's `Display` for `f64` writes the shortest digits that read back to the same value,
//! the closest such digits to the exact value where several are that short, in fixed
//! notation (`0.0000001`, `1000000000000000000000`). `samples.csv` of a study holds hundreds
//! of thousands of such numbers, and their formatting was a tenth of `covib study`'s time.
//! The `zmij` crate (already in the build through `serde_json`) finds the same shortest
//! digits faster and writes them in its own notation (`1e-7`); this module takes its digits
//! and lays them out as `Display` does.
//!
//! The two differ in one case only: where the exact value lies exactly halfway between two
//! shortest candidates (`70370479569409.125` has `…409.12` and `…409.13`), `zmij` may take
//! the even one and `Display` takes the upper one. Such a tie means `2|x| = (2d + 1)·10^e`
//! exactly for the candidate `d·10^e`; with `|x| = m·2^q` and `m = o·2^t` (`o` odd) that is,
//! by unique factorization, `q + 1 + t = e` and `o = (2d + 1)·5^e` for `e ≥ 0`, or
//! `q + 1 + t = e` and `o·5^(−e) = 2d + 1` for `e < 0`: integer tests, exact. Where one
//! holds, the upper candidate `d + 1` is written. Most values cannot be a tie at all (the
//! first condition and the size of `5^|e|` bound `q + 1 + t`); those `zmij` writes in fixed
//! notation with a fraction, `Display`'s own form, are copied as they are. The tests compare every output with
//! `format!("{x}")` over random bit patterns, decimal-like values and constructed ties.

/// Appends `x` to `out` exactly as `write!(out, "{x}")` would (Rust's shortest round-trip
/// `Display`), for every `f64`.
pub fn shortest(out: &mut String, x: f64) {
    if !x.is_finite() || x == 0.0 {
        return display(out, x);
    }
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(x);
    // The common case: no tie is possible (see `tie_possible`) and `zmij` wrote fixed
    // notation with a fraction, which is `Display`'s form already.
    if !tie_possible(x) && !text.bytes().any(|b| b == b'e') && !text.ends_with(".0") {
        out.push_str(text);
        return;
    }
    let text = text.strip_prefix('-').unwrap_or(text);
    let Some((mut d, mut e)) = digits(text) else {
        return display(out, x);
    };
    if is_upper_tie(x.abs(), d, e) {
        d += 1;
        while d.is_multiple_of(10) {
            d /= 10;
            e += 1;
        }
    }
    if x < 0.0 {
        out.push('-');
    }
    layout(out, d, e);
}

/// `x` by `Display` itself: the cases [`shortest`] leaves to it (zero, non-finite values, and
/// a `zmij` text of a form it does not expect).
fn display(out: &mut String, x: f64) {
    use std::fmt::Write;
    let _ = write!(out, "{x}");
}

/// The decimal `d·10^e` of `zmij`'s text (`d` without trailing zeros), or `None` if the text
/// is not of the expected form (then the caller falls back to `Display`).
fn digits(text: &str) -> Option<(u64, i32)> {
    let (mantissa, exp) = match text.find(['e', 'E']) {
        Some(k) => (&text[..k], text[k + 1..].parse::<i32>().ok()?),
        None => (text, 0),
    };
    let mut d: u64 = 0;
    let mut count = 0usize;
    let mut after_point = 0i32;
    let mut seen_point = false;
    for b in mantissa.bytes() {
        match b {
            b'.' if !seen_point => seen_point = true,
            b'0'..=b'9' => {
                if d == 0 && b == b'0' {
                    // a leading zero: only the position after the point counts
                } else {
                    count += 1;
                    if count > 19 {
                        return None;
                    }
                    d = d * 10 + u64::from(b - b'0');
                }
                if seen_point {
                    after_point += 1;
                }
            }
            _ => return None,
        }
    }
    if d == 0 {
        return None;
    }
    let mut e = exp - after_point;
    while d.is_multiple_of(10) {
        d /= 10;
        e += 1;
    }
    Some((d, e))
}

/// `|v| = o·2^p` with `o` odd (`v` finite, not zero).
fn odd_and_power(v: f64) -> (u64, i32) {
    let bits = v.to_bits();
    let biased = ((bits >> 52) & 0x7ff) as i32;
    let fraction = bits & ((1u64 << 52) - 1);
    let (m, q) = if biased == 0 {
        (fraction, -1074)
    } else {
        (fraction | (1u64 << 52), biased - 1075)
    };
    let t = m.trailing_zeros() as i32;
    (m >> t, q + t)
}

/// Whether `v` (finite, not zero) can be a tie at all: the test of [`is_upper_tie`] needs
/// `e = p + 1` with `5^|e|` at most `2d + 1 < 2·10^19` (`e < 0`) or at most `o < 2^53`
/// (`e ≥ 0`), so `−27 ≤ p + 1 ≤ 22`.
fn tie_possible(v: f64) -> bool {
    let (_, p) = odd_and_power(v);
    (-27..=22).contains(&(p + 1))
}

/// Whether `v > 0` lies exactly halfway between `d·10^e` and `(d + 1)·10^e`.
fn is_upper_tie(v: f64, d: u64, e: i32) -> bool {
    let (odd, p) = odd_and_power(v);
    let odd = u128::from(odd);
    if p + 1 != e {
        return false;
    }
    let twice_plus_one = 2 * u128::from(d) + 1;
    let Some(five) = 5u128.checked_pow(e.unsigned_abs()) else {
        return false;
    };
    if e >= 0 {
        twice_plus_one.checked_mul(five) == Some(odd)
    } else {
        odd.checked_mul(five) == Some(twice_plus_one)
    }
}

/// ASCII digits as text.
fn text(b: &[u8]) -> &str {
    std::str::from_utf8(b).expect("ASCII digits")
}

/// `d·10^e` (`d > 0`, no trailing zeros) in `Display`'s fixed notation.
fn layout(out: &mut String, d: u64, e: i32) {
    let mut buf = [0u8; 20];
    let mut k = buf.len();
    let mut rest = d;
    while rest > 0 {
        k -= 1;
        buf[k] = b'0' + (rest % 10) as u8;
        rest /= 10;
    }
    let digits = &buf[k..];
    let n = digits.len() as i32;
    // the decimal point sits after `point` digits (negative: zeros before the digits)
    let point = n + e;
    if e >= 0 {
        out.push_str(text(digits));
        out.extend(std::iter::repeat_n('0', e as usize));
    } else if point > 0 {
        let (int, frac) = digits.split_at(point as usize);
        out.push_str(text(int));
        out.push('.');
        out.push_str(text(frac));
    } else {
        out.push_str("0.");
        out.extend(std::iter::repeat_n('0', (-point) as usize));
        out.push_str(text(digits));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn check(x: f64) {
        let mut got = String::new();
        shortest(&mut got, x);
        assert_eq!(got, format!("{x}"), "bits {:#018x}", x.to_bits());
    }

    #[test]
    fn special_and_boundary_values() {
        for x in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            0.3,
            0.1 + 0.2,
            1e-7,
            1e21,
            1e22,
            123456789012345680.0,
            f64::MAX,
            f64::MIN,
            f64::MIN_POSITIVE,
            f64::MIN_POSITIVE / 3.0,
            5e-324,
            f64::EPSILON,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            // 70370479569409.125, a tie between …409.12 and …409.13
            562963836555273.0 / 8.0,
            9007199254740993.0,
            2.5,
            0.5,
            1e300,
            1.7976931348623157e308,
        ] {
            check(x);
        }
    }

    /// Random bit patterns (every exponent, subnormals), random values in the ranges a
    /// study writes, and values `a/2^j` with a large integer part, among which are many
    /// exact ties between two shortest candidates (the case `zmij` and `Display` settle
    /// differently).
    #[test]
    fn equals_display() {
        let mut rng = ChaCha8Rng::seed_from_u64(8608);
        let mut ties = 0;
        for _ in 0..200_000 {
            let x = f64::from_bits(rng.random());
            if x.is_finite() {
                check(x);
            }
            check(rng.random_range(-1e6..1e6));
            check(rng.random_range(0.0..1.0) * 10f64.powi(rng.random_range(-12..12)));
            let a: u64 = rng.random_range(1u64 << 44..1u64 << 53);
            let x = a as f64 / f64::from(1u32 << rng.random_range(1..6));
            let mut zmij_text = String::new();
            zmij_text.push_str(zmij::Buffer::new().format_finite(x));
            if let Some((d, e)) = digits(&zmij_text) {
                ties += usize::from(is_upper_tie(x, d, e));
            }
            check(x);
            check(-x);
        }
        // the tie rule was exercised, not only the common path
        assert!(ties > 100, "{ties} ties");
    }

    /// The same over many more values (`cargo test -p covib-format --release -- --ignored`).
    #[test]
    #[ignore]
    fn equals_display_at_scale() {
        let mut rng = ChaCha8Rng::seed_from_u64(2015);
        for _ in 0..20_000_000 {
            let x = f64::from_bits(rng.random());
            if x.is_finite() {
                check(x);
            }
            let a: u64 = rng.random_range(1u64 << 40..1u64 << 53);
            check(a as f64 / f64::from(1u32 << rng.random_range(1..12)));
        }
    }
}
