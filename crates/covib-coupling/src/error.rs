//! The crate's error type, and how its messages print numbers: six significant digits
//! ([`sig`], [`sig_complex`]), so that an eigenvalue of `1e300` reads `1e300`, not three
//! hundred digits.

use num_complex::Complex64;

/// `x` with six significant digits, trailing zeros dropped: plain notation for
/// `1e-3 ≤ |x| < 1e6` (`-2.12857`, `16.5612`), scientific otherwise (`2.27057e13`,
/// `1e300`); `0`, `NaN`, `inf` and `-inf` as such.
pub(crate) fn sig(x: f64) -> String {
    if !x.is_finite() || x == 0.0 {
        return format!("{x}");
    }
    let exp = x.abs().log10().floor();
    if (-3.0..6.0).contains(&exp) {
        let decimals = (5.0 - exp) as usize;
        let s = format!("{x:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.5e}");
        let (mantissa, exponent) = s.split_once('e').expect("scientific notation");
        let mantissa = mantissa.trim_end_matches('0').trim_end_matches('.');
        format!("{mantissa}e{exponent}")
    }
}

/// `z` as `re + im i` (or `re − im i`), each part by [`sig`]; a real `z` as its real part.
pub(crate) fn sig_complex(z: &Complex64) -> String {
    if z.im == 0.0 {
        sig(z.re)
    } else if z.im < 0.0 {
        format!("{} - {}i", sig(z.re), sig(-z.im))
    } else {
        format!("{} + {}i", sig(z.re), sig(z.im))
    }
}

/// Everything that can go wrong in the coupling analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CouplingError {
    /// A global matrix of the assembly does not have the size implied by its bodies.
    #[error(
        "matrix {matrix} is {rows}x{cols}, but the bodies have {expected} DOFs in all, so it must be {expected}x{expected}"
    )]
    DimensionMismatch {
        /// Which matrix (`"M"`, `"C"` or `"K"`).
        matrix: &'static str,
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
        /// The total number of DOFs.
        expected: usize,
    },
    /// The body blocks do not tile `0..n` in order without gaps or overlaps, or a body has no DOF.
    #[error(
        "body '{body}' covers coordinates {start}..{end}, but it must start at {expected_start} and keep at least one DOF (body blocks tile the coordinate vector in order)"
    )]
    BodyLayout {
        /// The body at fault.
        body: String,
        /// First coordinate it claims.
        start: usize,
        /// One past its last coordinate.
        end: usize,
        /// Where it should start.
        expected_start: usize,
    },
    /// A matrix entry is NaN or infinite.
    #[error(
        "matrix {matrix} has a non-finite entry {} at ({row}, {col}); all entries must be finite",
        sig(*.value)
    )]
    NonFinite {
        /// Which matrix.
        matrix: &'static str,
        /// Row of the entry.
        row: usize,
        /// Column of the entry.
        col: usize,
        /// The value found.
        value: f64,
    },
    /// A body name is not in the assembly.
    #[error("unknown body '{name}'; the assembly has: {valid}")]
    UnknownBody {
        /// The name asked for.
        name: String,
        /// The names that exist, comma separated.
        valid: String,
    },
    /// A body is named twice among the basis and the sprung bodies.
    #[error(
        "body '{name}' is listed more than once; the basis and each sprung body must be distinct"
    )]
    DuplicateBody {
        /// The repeated name.
        name: String,
    },
    /// A body of the assembly is neither the basis nor a sprung body.
    #[error(
        "body '{name}' is neither the basis nor a sprung body; every body of the assembly must be listed"
    )]
    UnlistedBody {
        /// The body left out.
        name: String,
    },
    /// A body's mass block is not symmetric positive definite.
    #[error("mass block of body '{body}' is not symmetric positive definite; M_b must be")]
    MassNotPositiveDefinite {
        /// The body.
        body: String,
    },
    /// The mass matrix couples two bodies (an off-diagonal block is nonzero).
    #[error(
        "the mass matrix couples bodies '{a}' and '{b}' (largest entry {}); M must be block diagonal, bodies interact through C and K only",
        sig(*.magnitude)
    )]
    MassCoupling {
        /// First body.
        a: String,
        /// Second body.
        b: String,
        /// Largest absolute entry of the offending block.
        magnitude: f64,
    },
    /// A matrix handed to a Lyapunov solve is not square or is empty.
    #[error("matrix must be square and non-empty, got {rows}x{cols}")]
    NotSquare {
        /// Rows found.
        rows: usize,
        /// Columns found.
        cols: usize,
    },
    /// The state matrix is not Hurwitz, so `H` does not exist: an eigenvalue `s` has a
    /// damping ratio `−Re(s)/|s|` of at most `√ε` (see the crate docs, "Stability").
    #[error(
        "state matrix is not Hurwitz: eigenvalue {} has real part {}, but every eigenvalue s needs Re(s) < -√ε·|s| = {} (a damping ratio above √ε ≈ 1.5e-8; below that a mode cannot be told from an undamped one)",
        sig_complex(.eigenvalue),
        sig(.eigenvalue.re),
        sig(*.margin)
    )]
    NotHurwitz {
        /// The eigenvalue with the smallest damping ratio (an unstable one has a negative
        /// ratio; for a conjugate pair the member with `Im s > 0`).
        eigenvalue: Complex64,
        /// The bound `−√ε·|s|` its real part had to be below.
        margin: f64,
    },
    /// The real Schur (or symmetric eigen) iteration did not converge within its cap.
    #[error("{what} of a {n}x{n} matrix did not converge within {max_iterations} iterations")]
    NoConvergence {
        /// Which iteration (`"real Schur form"`, `"symmetric eigenvalues"`).
        what: &'static str,
        /// Matrix size.
        n: usize,
        /// The iteration cap.
        max_iterations: usize,
    },
    /// The Lyapunov solution does not satisfy its equation to working accuracy.
    #[error(
        "Lyapunov residual ‖DᵀH + HD + I‖_F = {} exceeds the bound {}",
        sig(*.residual),
        sig(*.bound)
    )]
    LyapunovResidual {
        /// The residual found.
        residual: f64,
        /// The bound `c·n·ε·‖D‖_F·‖H‖_F` it had to meet.
        bound: f64,
    },
    /// A complex frequency `s` or a frequency in Hz is NaN or infinite.
    #[error("frequency must be finite, got {}", sig_complex(.value))]
    NonFiniteFrequency {
        /// The value found (for a frequency in Hz the imaginary part is zero).
        value: Complex64,
    },
    /// `sI - D` is singular (to working precision) at the requested `s`.
    #[error(
        "sI - D is singular at s = {}: s is (numerically) an eigenvalue of the state matrix",
        sig_complex(.s)
    )]
    SingularAtS {
        /// The complex frequency.
        s: Complex64,
    },
}

/// The crate's result type.
pub type Result<T> = std::result::Result<T, CouplingError>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn six_significant_digits() {
        assert_eq!(sig(-2.128562656566423), "-2.12856");
        assert_eq!(sig(16.561243785611754), "16.5612");
        assert_eq!(sig(338341.8185090706), "338342");
        assert_eq!(sig(2.2705740000001e13), "2.27057e13");
        assert_eq!(sig(1e300), "1e300");
        assert_eq!(sig(-4.2627047932719744e-6), "-4.2627e-6");
        assert_eq!(sig(0.001), "0.001");
        assert_eq!(sig(1.0), "1");
        assert_eq!(sig(0.0), "0");
        assert_eq!(sig(f64::NAN), "NaN");
        assert_eq!(sig(f64::NEG_INFINITY), "-inf");
        assert_eq!(sig(f64::MIN_POSITIVE), "2.22507e-308");
        // every finite value prints with at most six significant digits
        for x in [
            1.0 / 3.0,
            2.0 / 3.0 * 1e5,
            999_999.7,
            9.999_996e-4,
            -7.77e-300,
            1.7e308,
        ] {
            let s = sig(x);
            let digits = s
                .split('e')
                .next()
                .unwrap()
                .chars()
                .filter(char::is_ascii_digit)
                .collect::<String>();
            let significant = digits.trim_start_matches('0');
            assert!(significant.len() <= 7, "{x}: {s}");
            let back: f64 = s.parse().unwrap();
            assert!((back - x).abs() <= 5e-6 * x.abs(), "{x}: {s}");
        }
        assert_eq!(
            sig_complex(&Complex64::new(-2.128562656566423, 16.561243785611754)),
            "-2.12856 + 16.5612i"
        );
        assert_eq!(sig_complex(&Complex64::new(0.0, -2.0)), "0 - 2i");
        assert_eq!(sig_complex(&Complex64::new(1e300, 0.0)), "1e300");
    }

    #[test]
    fn messages_print_bounded_numbers() {
        let e = CouplingError::NotHurwitz {
            eigenvalue: Complex64::new(1e300, 1.0 / 3.0),
            margin: -f64::EPSILON.sqrt() * 1e300,
        };
        let msg = e.to_string();
        assert!(
            msg.contains("eigenvalue 1e300 + 0.333333i has real part 1e300"),
            "{msg}"
        );
        assert!(msg.contains("= -1.49012e292"), "{msg}");
        let e = CouplingError::LyapunovResidual {
            residual: 1.0 / 7.0,
            bound: 2.0e-13 / 3.0,
        };
        assert_eq!(
            e.to_string(),
            "Lyapunov residual ‖DᵀH + HD + I‖_F = 0.142857 exceeds the bound 6.66667e-14"
        );
        let e = CouplingError::SingularAtS {
            s: Complex64::new(0.0, 2.0 * std::f64::consts::PI),
        };
        assert!(e.to_string().contains("s = 0 + 6.28319i"), "{e}");
        let e = CouplingError::MassCoupling {
            a: "a".into(),
            b: "b".into(),
            magnitude: 0.1 + 0.2,
        };
        assert!(e.to_string().contains("(largest entry 0.3)"), "{e}");
        let e = CouplingError::NonFiniteFrequency {
            value: Complex64::new(f64::NAN, 1.0),
        };
        assert_eq!(e.to_string(), "frequency must be finite, got NaN + 1i");
    }
}
