//! First-order and total Sobol indices from the evaluations of a Saltelli design, with
//! seeded bootstrap confidence intervals.
//!
//! With `f(A)_j`, `f(B)_j`, `f(A_B^(i))_j` the model at the rows of
//! [`SaltelliDesign`](crate::SaltelliDesign) and `V` the variance of the `2N` values
//! `f(A)`, `f(B)` together (divisor `2N`):
//!
//! * first order (Saltelli et al. 2010, Table 2 (b)):
//!   `S1_i = (1/N) Σ_j f(B)_j (f(A_B^(i))_j − f(A)_j) / V`;
//! * total (Jansen 1999; Saltelli et al. 2010, Table 2 (f)):
//!   `ST_i = (1/2N) Σ_j (f(A)_j − f(A_B^(i))_j)² / V`.
//!
//! The values are first centred on the mean of `f(A)` and `f(B)`, as SALib does: `ST` and
//! `V` do not change, and `S1` keeps its expectation (the shift `c` adds
//! `c (1/N) Σ (f(A_B^(i)) − f(A))`, of mean zero) but no longer depends on the model's
//! offset.
//!
//! Confidence intervals (SALib's convention): `B` bootstrap resamples of the `N` base
//! points with replacement (each resample takes a base point's `d + 2` rows together);
//! `S1_conf = 1.96 σ*(S1)` and `ST_conf = 1.96 σ*(ST)`, `σ*` the standard deviation of
//! the resampled estimates (divisor `B − 1`), the half-width of a normal 95 % interval.
//! Resample `b` draws from its own ChaCha8 stream (seed, stream `b`) and the resamples
//! are gathered in order, so the intervals are the same for any number of threads.

use crate::error::{DoeError, Result, check_finite};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Options of [`sobol_indices`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct SobolOptions {
    /// Bootstrap resamples `B` (at least 2; default 1000, SALib's).
    pub resamples: usize,
    /// Seed of the resampling.
    pub seed: u64,
}

impl Default for SobolOptions {
    fn default() -> Self {
        Self {
            resamples: 1000,
            seed: 0,
        }
    }
}

/// Sobol indices of one output, one entry per parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SobolIndices {
    /// First-order indices `S1_i`.
    pub s1: Vec<f64>,
    /// Half-width of the 95 % bootstrap interval of `S1_i` (1.96 standard deviations).
    pub s1_conf: Vec<f64>,
    /// Total indices `ST_i`.
    pub st: Vec<f64>,
    /// Half-width of the 95 % bootstrap interval of `ST_i`.
    pub st_conf: Vec<f64>,
    /// `V`, the variance of the `f(A)` and `f(B)` values (divisor `2N`).
    pub variance: f64,
}

/// z of the two-sided 95 % normal interval (SALib's `norm.ppf(0.975)`, rounded as SALib's
/// documentation states it).
const Z95: f64 = 1.96;

/// Sobol indices of `d` parameters from `y`, the model's values at the rows of a
/// Saltelli design in its order (`N (d + 2)` values, see
/// [`SaltelliDesign`](crate::SaltelliDesign)).
///
/// # Errors
/// `d = 0`; a length that is not `N (d + 2)` with `N ≥ 2`; a non-finite value; a
/// constant output (`V = 0`); fewer than 2 resamples.
pub fn sobol_indices(d: usize, y: &[f64], opts: &SobolOptions) -> Result<SobolIndices> {
    if d == 0 {
        return Err(DoeError::ZeroSize {
            what: "number of parameters",
        });
    }
    let per = d + 2;
    if !y.len().is_multiple_of(per) || y.len() < 2 * per {
        return Err(DoeError::SizeMismatch {
            what: "number of model values (N (d + 2) with N ≥ 2, in design order)",
            expected: (y.len() / per).max(2) * per,
            got: y.len(),
        });
    }
    check_finite("y", y)?;
    if opts.resamples < 2 {
        return Err(DoeError::InvalidParameter {
            name: "resamples",
            value: opts.resamples as f64,
            allowed: "an integer ≥ 2",
        });
    }
    let n = y.len() / per;
    let mean = (0..n)
        .map(|j| y[j * per] + y[j * per + per - 1])
        .sum::<f64>()
        / (2 * n) as f64;
    let terms = Terms::new(y, d, mean);
    let mut sums = vec![0.0; terms.width];
    let point = terms.estimate(0..n, &mut sums);
    let variance = point.2;
    if variance <= 0.0 || variance.is_nan() {
        return Err(DoeError::ConstantColumn {
            what: "Sobol response",
            index: 0,
            value: y[0],
        });
    }
    let (s1, st) = (point.0, point.1);

    // Bootstrap: resample b takes N base points from stream b.
    let boots: Vec<(Vec<f64>, Vec<f64>, f64)> = (0..opts.resamples)
        .into_par_iter()
        .map_init(
            || (vec![0.0; terms.width], vec![0usize; n]),
            |(sums, idx), b| {
                let mut rng = ChaCha8Rng::seed_from_u64(opts.seed);
                rng.set_stream(b as u64);
                for k in idx.iter_mut() {
                    *k = rng.random_range(0..n);
                }
                terms.estimate(idx.iter().copied(), sums)
            },
        )
        .collect();
    // Column `which` (0: S1, 1: ST) of the resamples → 1.96 × their standard deviation.
    let conf = |which: usize| -> Vec<f64> {
        let pick =
            |r: &(Vec<f64>, Vec<f64>, f64), i: usize| if which == 0 { r.0[i] } else { r.1[i] };
        (0..d)
            .map(|i| {
                let m = boots.iter().map(|r| pick(r, i)).sum::<f64>() / boots.len() as f64;
                let ss: f64 = boots.iter().map(|r| (pick(r, i) - m).powi(2)).sum();
                Z95 * (ss / (boots.len() - 1) as f64).sqrt()
            })
            .collect()
    };
    let s1_conf = conf(0);
    let st_conf = conf(1);
    Ok(SobolIndices {
        s1,
        s1_conf,
        st,
        st_conf,
        variance,
    })
}

/// Each base point's share of the sums, centred values: `[f(A) + f(B), f(A)² + f(B)²,
/// f(B)(f(A_B^(i)) − f(A)) for every i, (f(A) − f(A_B^(i)))² for every i]`, so that an
/// estimate over any list of base points (a resample) is a sum of rows.
struct Terms {
    rows: Vec<f64>,
    width: usize,
    d: usize,
}

impl Terms {
    fn new(y: &[f64], d: usize, mean: f64) -> Self {
        let (per, width) = (d + 2, 2 * d + 2);
        let n = y.len() / per;
        let mut rows = vec![0.0; n * width];
        for (t, r) in rows.chunks_exact_mut(width).zip(y.chunks_exact(per)) {
            let (fa, fb) = (r[0] - mean, r[per - 1] - mean);
            t[0] = fa + fb;
            t[1] = fa * fa + fb * fb;
            let (first, total) = t[2..].split_at_mut(d);
            for ((f, s), &yab) in first.iter_mut().zip(total).zip(&r[1..=d]) {
                let fab = yab - mean;
                *f = fb * (fab - fa);
                *s = (fa - fab) * (fa - fab);
            }
        }
        Self { rows, width, d }
    }

    /// `(S1, ST, V)` over base points `js` (with repetition); `sums` is scratch.
    fn estimate(
        &self,
        js: impl Iterator<Item = usize>,
        sums: &mut [f64],
    ) -> (Vec<f64>, Vec<f64>, f64) {
        sums.fill(0.0);
        let mut n = 0usize;
        for j in js {
            let t = &self.rows[j * self.width..(j + 1) * self.width];
            for (s, v) in sums.iter_mut().zip(t) {
                *s += v;
            }
            n += 1;
        }
        let nf = n as f64;
        let m = sums[0] / (2.0 * nf);
        let v = sums[1] / (2.0 * nf) - m * m;
        let (first, total) = sums[2..].split_at(self.d);
        (
            first.iter().map(|f| f / nf / v).collect(),
            total.iter().map(|t| t / (2.0 * nf) / v).collect(),
            v,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_input_is_an_error() {
        let o = SobolOptions::default();
        assert!(matches!(
            sobol_indices(0, &[1.0; 8], &o),
            Err(DoeError::ZeroSize { .. })
        ));
        assert!(matches!(
            sobol_indices(2, &[1.0; 9], &o),
            Err(DoeError::SizeMismatch { got: 9, .. })
        ));
        assert!(matches!(
            sobol_indices(2, &[1.0; 4], &o),
            Err(DoeError::SizeMismatch { got: 4, .. })
        ));
        let mut y: Vec<f64> = (0..8).map(f64::from).collect();
        assert!(matches!(
            sobol_indices(2, &[3.0; 8], &o),
            Err(DoeError::ConstantColumn { .. })
        ));
        let one = SobolOptions {
            resamples: 1,
            seed: 0,
        };
        assert!(matches!(
            sobol_indices(2, &y, &one),
            Err(DoeError::InvalidParameter {
                name: "resamples",
                ..
            })
        ));
        y[3] = f64::NAN;
        assert!(matches!(
            sobol_indices(2, &y, &o),
            Err(DoeError::NonFinite { index: 3, .. })
        ));
    }

    /// By hand, N = 2, d = 1 (rows A, AB, B per base point):
    /// point 0: f(A) = 1, f(AB) = 3, f(B) = 2; point 1: f(A) = 5, f(AB) = 4, f(B) = 0.
    /// Mean of A and B values = 2; centred: A = (−1, 3), AB = (1, 2), B = (0, −2).
    /// V = (1 + 9 + 0 + 4)/4 − 0 = 3.5.
    /// S1 = ½ (0·(1 − (−1)) + (−2)(2 − 3)) / 3.5 = 1/3.5;
    /// ST = ¼ ((−1 − 1)² + (3 − 2)²) / 3.5 = 1.25/3.5.
    #[test]
    fn hand_computed_estimates() {
        let y = [1.0, 3.0, 2.0, 5.0, 4.0, 0.0];
        let s = sobol_indices(1, &y, &SobolOptions::default()).unwrap();
        assert!((s.variance - 3.5).abs() < 1e-15);
        assert!((s.s1[0] - 1.0 / 3.5).abs() < 1e-15);
        assert!((s.st[0] - 1.25 / 3.5).abs() < 1e-15);
    }
}
