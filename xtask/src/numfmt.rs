//! Stable number formatting for the committed files: the same value always prints the
//! same text, and round-off below ten significant digits never shows.

/// `x` rounded to 8 significant digits, printed in Rust's shortest round-trip form
/// (`30.8`, `0.0012345`, `1e-12`). Negative zero prints as `0`. Eight digits keep
/// round-off (and round-off-level changes of the numerical kernels) out of the files.
pub fn num(x: f64) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let r: f64 = format!("{x:.7e}").parse().unwrap_or(x);
    format!("{r}")
}

/// `x` rounded to `digits` significant digits, printed in the shortest round-trip form:
/// for CSV columns whose last digits could depend on the thread count of a parallel
/// solver.
pub fn sig_num(x: f64, digits: usize) -> String {
    if x == 0.0 || !x.is_finite() {
        return num(x);
    }
    let r: f64 = format!("{:.*e}", digits.saturating_sub(1), x)
        .parse()
        .unwrap_or(x);
    num(r)
}

/// `x` with `digits` significant digits for prose and Markdown tables
/// (`sig(30.812, 3) = "30.8"`, `sig(0.0001234, 2) = "0.00012"`).
pub fn sig(x: f64, digits: usize) -> String {
    if x == 0.0 {
        return "0".into();
    }
    if !x.is_finite() {
        return format!("{x}");
    }
    let mag = x.abs().log10().floor() as i32;
    if !(-4..6).contains(&mag) {
        return format!("{:.*e}", digits.saturating_sub(1), x);
    }
    let decimals = (digits as i32 - 1 - mag).max(0) as usize;
    let s = format!("{x:.decimals$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        return "0".into();
    }
    s
}

/// A signed percentage with `digits` significant digits and an explicit sign: `+30.8 %`.
pub fn pct(x: f64, digits: usize) -> String {
    let s = sig(x, digits);
    if x > 0.0 && s != "0" {
        format!("+{s} %")
    } else {
        format!("{s} %")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn num_hides_round_off() {
        assert_eq!(num(0.1 + 0.2), "0.3");
        assert_eq!(num(-0.0), "0");
        assert_eq!(num(30.8), "30.8");
        assert_eq!(num(1.0e-12), "0.000000000001");
    }

    #[test]
    fn sig_rounds_to_significant_digits() {
        assert_eq!(sig(30.812, 3), "30.8");
        assert_eq!(sig(0.0001234, 2), "0.00012");
        assert_eq!(sig(-4.349, 2), "-4.3");
        // Integer digits are always kept.
        assert_eq!(sig(1234.56, 2), "1235");
        assert_eq!(sig(-0.00001, 2), "-1.0e-5");
        assert_eq!(pct(5.2, 2), "+5.2 %");
        assert_eq!(pct(-0.004, 1), "-0.004 %");
    }
}
