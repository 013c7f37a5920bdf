//! Exact fast evaluation of a harmonic sum on a uniform grid (chirp-z transform).
//!
//! The sum `y_m = Re[ e^{i2π b m} Σ_{k<K} c_k e^{i2π θ k m} ]`, `m < N`, is a chirp-z
//! transform. With Bluestein's identity `k m = (k² + m² − (m − k)²)/2` it becomes
//!
//! ```text
//! y_m = Re[ e^{i2π(b m + θ m²/2)} Σ_k (c_k e^{iπθk²}) e^{−iπθ(m−k)²} ]
//! ```
//!
//! a linear convolution, evaluated exactly (not approximated) by zero-padded FFTs of a
//! length `L ≥ N + K − 1`: `O((N + K) log(N + K))` instead of `O(N K)`. The only errors
//! are floating-point round-off. The chirp phases `θ j²/2` are reduced modulo 1 with an
//! error-free product (`fma`), so that large `j` loses no accuracy.

use crate::error::{Result, RoadError};
use num_complex::Complex64;
use rustfft::{Fft, FftPlanner};
use std::f64::consts::TAU;
use std::sync::Arc;

/// Largest `N` or `K` the plan accepts (so that `j²` is exact in `f64`).
pub const MAX_LEN: usize = 1 << 26;

/// The fractional part (in `[-0.5, 0.5]`, up to round-off) of the exact product `a·b`.
pub(crate) fn frac_prod(a: f64, b: f64) -> f64 {
    let hi = a * b;
    let lo = a.mul_add(b, -hi);
    (hi - hi.round()) + lo
}

/// `e^{i2π c}` for `c` in cycles.
fn cis_cycles(c: f64) -> Complex64 {
    let r = c - c.round();
    let (s, co) = (TAU * r).sin_cos();
    Complex64::new(co, s)
}

/// A reusable plan for sums with fixed `N`, `K`, `θ` and `b`.
pub struct HarmonicPlan {
    n_out: usize,
    n_coef: usize,
    len: usize,
    /// `e^{-iπθ j²}`, `j < max(N, K)`.
    chirp: Vec<Complex64>,
    /// `e^{i2π(b m + θ m²/2)} / L`, `m < N` (the FFT normalisation folded in).
    twiddle: Vec<Complex64>,
    /// FFT of the circularly wrapped kernel `e^{-iπθ j²}`.
    kernel: Vec<Complex64>,
    fft: Arc<dyn Fft<f64>>,
    /// The FFT's in-place scratch length.
    scratch: usize,
}

/// The smallest `2^a 3^b 5^c ≥ n`.
fn fast_len(n: usize) -> usize {
    let mut best = n.next_power_of_two();
    let mut p5 = 1usize;
    while p5 < best {
        let mut p35 = p5;
        while p35 < best {
            let mut v = p35;
            while v < n {
                v *= 2;
            }
            best = best.min(v);
            p35 *= 3;
        }
        p5 *= 5;
    }
    best
}

impl HarmonicPlan {
    /// A plan for `N = n_out` outputs and `K = n_coef` coefficients, with `θ` (cycles per
    /// output step per coefficient index) and `b` (cycles per output step).
    ///
    /// Errors: `n_out` or `n_coef` zero or above [`crate::MAX_SAMPLES`]; `θ` or `b` not
    /// finite.
    pub fn new(n_out: usize, n_coef: usize, theta: f64, b: f64) -> Result<Self> {
        if n_out == 0 || n_out > MAX_LEN {
            return Err(RoadError::TooManySamples {
                what: "the harmonic sum's output",
                value: n_out,
                max: MAX_LEN,
            });
        }
        if n_coef == 0 || n_coef > MAX_LEN {
            return Err(RoadError::InvalidComponents {
                value: n_coef,
                max: MAX_LEN,
            });
        }
        if !(theta.is_finite() && b.is_finite()) {
            return Err(RoadError::InvalidSpacing {
                value: if theta.is_finite() { b } else { theta },
            });
        }
        let len = fast_len(n_out + n_coef - 1);
        let half = 0.5 * theta;
        let chirp: Vec<Complex64> = (0..n_out.max(n_coef))
            .map(|j| {
                let j2 = (j as f64) * (j as f64);
                cis_cycles(-frac_prod(half, j2))
            })
            .collect();
        let inv_len = 1.0 / len as f64;
        let twiddle = (0..n_out)
            .map(|m| {
                let mf = m as f64;
                cis_cycles(frac_prod(b, mf) + frac_prod(half, mf * mf)) * inv_len
            })
            .collect();
        let mut planner = FftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(len);
        let mut kernel = vec![Complex64::new(0.0, 0.0); len];
        kernel[..n_out].copy_from_slice(&chirp[..n_out]);
        for j in 1..n_coef {
            kernel[len - j] = chirp[j];
        }
        fft.process(&mut kernel);
        let scratch = fft.get_inplace_scratch_len();
        Ok(HarmonicPlan {
            n_out,
            n_coef,
            len,
            chirp,
            twiddle,
            kernel,
            fft,
            scratch,
        })
    }

    /// Number of outputs `N`.
    pub fn n_out(&self) -> usize {
        self.n_out
    }

    /// Number of coefficients `K`.
    pub fn n_coef(&self) -> usize {
        self.n_coef
    }

    /// Evaluates `y_m` for the coefficients `c_k` into `out` (length `N`); `buf` is a
    /// work buffer (the FFT length plus the FFTs' scratch) resized as needed: reuse it
    /// across calls to avoid allocation.
    ///
    /// Errors: `coef.len() != K` or `out.len() != N`.
    pub fn eval(
        &self,
        coef: &[Complex64],
        out: &mut [f64],
        buf: &mut Vec<Complex64>,
    ) -> Result<()> {
        if coef.len() != self.n_coef {
            return Err(RoadError::DimensionMismatch {
                what: "the coefficients",
                expected: self.n_coef,
                got: coef.len(),
            });
        }
        if out.len() != self.n_out {
            return Err(RoadError::DimensionMismatch {
                what: "the output buffer",
                expected: self.n_out,
                got: out.len(),
            });
        }
        let zero = Complex64::new(0.0, 0.0);
        buf.resize(self.len + self.scratch, zero);
        let (buf, scratch) = buf.split_at_mut(self.len);
        for ((b, c), w) in buf.iter_mut().zip(coef).zip(&self.chirp) {
            *b = c * w.conj();
        }
        buf[self.n_coef..].fill(zero);
        self.fft.process_with_scratch(buf, scratch);
        // The inverse FFT as conj(FFT(conj(·))), one plan for both directions (its
        // twiddles are the largest part of a plan's memory): conjugation is exact, so
        // these are the inverse plan's operations.
        for (b, k) in buf.iter_mut().zip(&self.kernel) {
            *b = (*b * k).conj();
        }
        self.fft.process_with_scratch(buf, scratch);
        for ((o, b), t) in out.iter_mut().zip(buf.iter()).zip(&self.twiddle) {
            *o = (b.conj() * t).re;
        }
        Ok(())
    }
}

/// The direct `O(N K)` evaluation of the same sum, for tests: `b` and `θ` as in
/// [`HarmonicPlan::new`].
pub fn eval_direct(coef: &[Complex64], theta: f64, b: f64, out: &mut [f64]) {
    for (m, o) in out.iter_mut().enumerate() {
        let mf = m as f64;
        let mut s = Complex64::new(0.0, 0.0);
        for (k, c) in coef.iter().enumerate() {
            s += c * cis_cycles(frac_prod(theta * k as f64, mf));
        }
        *o = (s * cis_cycles(frac_prod(b, mf))).re;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn fast_len_is_smooth_and_minimal() {
        for n in [1, 2, 7, 17, 1000, 30001, 65537] {
            let l = fast_len(n);
            assert!(l >= n);
            let mut r = l;
            for p in [2, 3, 5] {
                while r.is_multiple_of(p) {
                    r /= p;
                }
            }
            assert_eq!(r, 1, "{l}");
            // Brute force: no smaller 5-smooth number in [n, l).
            for m in n..l {
                let mut r = m;
                for p in [2, 3, 5] {
                    while r.is_multiple_of(p) {
                        r /= p;
                    }
                }
                assert_ne!(r, 1, "{m} < {l} is smooth");
            }
        }
    }

    #[test]
    fn bad_sizes_are_errors() {
        assert!(matches!(
            HarmonicPlan::new(0, 3, 0.1, 0.0),
            Err(RoadError::TooManySamples { .. })
        ));
        assert!(matches!(
            HarmonicPlan::new(3, 0, 0.1, 0.0),
            Err(RoadError::InvalidComponents { .. })
        ));
        assert!(matches!(
            HarmonicPlan::new(3, 3, f64::NAN, 0.0),
            Err(RoadError::InvalidSpacing { .. })
        ));
        let plan = HarmonicPlan::new(4, 2, 0.1, 0.0).unwrap();
        let c = [Complex64::new(1.0, 0.0); 2];
        let mut buf = Vec::new();
        assert!(matches!(
            plan.eval(&c, &mut [0.0; 3], &mut buf),
            Err(RoadError::DimensionMismatch { .. })
        ));
        assert!(matches!(
            plan.eval(&c[..1], &mut [0.0; 4], &mut buf),
            Err(RoadError::DimensionMismatch { .. })
        ));
    }

    #[test]
    fn chirp_z_equals_direct_sum() {
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for &(n, k, theta, b) in &[
            (1usize, 1usize, 0.3, 0.1),
            (257, 40, 0.0123456, 0.031),
            (1000, 333, 1.0 / 997.0, 0.4),
            (50, 600, 0.00071, 0.2),
            (3001, 141, 0.000_5 * 0.05 / 0.05, 0.0123),
        ] {
            let coef: Vec<Complex64> = (0..k)
                .map(|_| Complex64::new(rng.random::<f64>() - 0.5, rng.random::<f64>() - 0.5))
                .collect();
            let plan = HarmonicPlan::new(n, k, theta, b).unwrap();
            let mut fast = vec![0.0; n];
            let mut buf = Vec::new();
            plan.eval(&coef, &mut fast, &mut buf).unwrap();
            let mut slow = vec![0.0; n];
            eval_direct(&coef, theta, b, &mut slow);
            let scale = coef.iter().map(|c| c.norm()).sum::<f64>();
            let err = fast
                .iter()
                .zip(&slow)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(
                err <= 1e-13 * scale,
                "n={n} k={k}: err {err:e}, scale {scale}"
            );
        }
    }
}
