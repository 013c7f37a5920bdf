//! Latin hypercube sampling on `[0, 1)^d` with an optional maximin improvement.

use crate::error::{DoeError, Result};
use crate::interval::{Interval, check_bounds};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// An `n × d` design on `[0, 1)^d`, stored row-major (sample `i`, variable `j` at
/// `i·d + j`).
#[derive(Debug, Clone, PartialEq)]
pub struct Design {
    n: usize,
    d: usize,
    data: Vec<f64>,
}

/// What [`maximin_improve`] did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaximinReport {
    /// Minimum pairwise Euclidean distance before.
    pub initial_min_distance: f64,
    /// Minimum pairwise Euclidean distance after (never smaller than before).
    pub final_min_distance: f64,
    /// Swaps tried.
    pub tried: usize,
    /// Swaps kept.
    pub accepted: usize,
}

/// A Latin hypercube of `n` samples in `d` dimensions, seeded (ChaCha8, portable).
///
/// For every dimension `j` an independent uniformly random permutation `π_j` of
/// `0..n` is drawn, and sample `i` gets `x_ij = (π_j(i) + U_ij) / n` with
/// `U_ij ~ U[0, 1)`, so each stratum `[k/n, (k+1)/n)` of each dimension holds
/// exactly one sample (`⌊n·x_ij⌋ = π_j(i)`, guaranteed also in floating point).
/// Cost `O(n·d)`.
pub fn latin_hypercube(n: usize, d: usize, seed: u64) -> Result<Design> {
    if n == 0 {
        return Err(DoeError::ZeroSize {
            what: "number of samples",
        });
    }
    if d == 0 {
        return Err(DoeError::ZeroSize {
            what: "number of dimensions",
        });
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut data = vec![0.0; n * d];
    let mut perm: Vec<usize> = (0..n).collect();
    let nf = n as f64;
    for j in 0..d {
        perm.shuffle(&mut rng);
        for (i, &k) in perm.iter().enumerate() {
            let u: f64 = rng.random();
            data[i * d + j] = in_stratum((k as f64 + u) / nf, k, nf);
        }
    }
    Ok(Design { n, d, data })
}

/// Nudges `x` by ulps until `⌊n·x⌋ = k` (rounding of `(k + u)/n` can land on the
/// next stratum when `u` is within an ulp of 1). For a whole `k`, `⌊y⌋ > k` is `y ≥ k + 1`
/// and `⌊y⌋ < k` is `y < k`, so no `floor` is needed.
fn in_stratum(mut x: f64, k: usize, nf: f64) -> f64 {
    let kf = k as f64;
    while x * nf >= kf + 1.0 {
        x = x.next_down();
    }
    while x * nf < kf {
        x = x.next_up();
    }
    x
}

/// Squared Euclidean distance of rows `a` and `b`.
fn dist2(data: &[f64], d: usize, a: usize, b: usize) -> f64 {
    let (ra, rb) = (&data[a * d..(a + 1) * d], &data[b * d..(b + 1) * d]);
    ra.iter().zip(rb).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Nearest neighbour (squared distance, index) of row `i`.
fn nearest(data: &[f64], n: usize, d: usize, i: usize) -> (f64, usize) {
    let mut best = (f64::INFINITY, i);
    for k in (0..n).filter(|&k| k != i) {
        let dk = dist2(data, d, i, k);
        if dk < best.0 {
            best = (dk, k);
        }
    }
    best
}

/// Improves the minimum pairwise distance of `design` by at most `swaps` random
/// column swaps, seeded (ChaCha8).
///
/// Each try takes the row `p` of the closest pair, a random column `k` and a random
/// other row `r`, and swaps `x_pk ↔ x_rk`. A swap permutes the values within one
/// column, so every column keeps one value per stratum (the design stays a Latin
/// hypercube). The swap is kept only if every new distance involving `p` or `r` is
/// larger than the current minimum distance; all other distances are unchanged, so
/// the minimum pairwise distance never decreases.
///
/// Cost (bounded, documented): `O(n²·d)` once for the nearest-neighbour table, then
/// `O(n·d)` per try, plus `O(n·d)` for each row whose nearest neighbour was `p` or `r`
/// after a kept swap (usually a handful). Memory `O(n)` beyond the design.
pub fn maximin_improve(design: &mut Design, swaps: usize, seed: u64) -> MaximinReport {
    let (n, d) = (design.n, design.d);
    if n < 2 {
        return MaximinReport {
            initial_min_distance: f64::INFINITY,
            final_min_distance: f64::INFINITY,
            tried: 0,
            accepted: 0,
        };
    }
    let data = &mut design.data;
    let mut nn: Vec<(f64, usize)> = (0..n).map(|i| nearest(data, n, d, i)).collect();
    let global_min = |nn: &[(f64, usize)]| {
        nn.iter().enumerate().fold(
            (f64::INFINITY, 0),
            |acc, (i, &(v, _))| {
                if v < acc.0 { (v, i) } else { acc }
            },
        )
    };
    let initial = global_min(&nn).0;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut dp = vec![0.0; n];
    let mut dr = vec![0.0; n];
    let mut accepted = 0;
    for _ in 0..swaps {
        let (delta, p) = global_min(&nn);
        let k = rng.random_range(0..d);
        let mut r = rng.random_range(0..n - 1);
        if r >= p {
            r += 1;
        }
        data.swap(p * d + k, r * d + k);
        let mut new_min = f64::INFINITY;
        for i in 0..n {
            dp[i] = if i == p {
                f64::INFINITY
            } else {
                dist2(data, d, p, i)
            };
            dr[i] = if i == r {
                f64::INFINITY
            } else {
                dist2(data, d, r, i)
            };
            new_min = new_min.min(dp[i]).min(dr[i]);
        }
        if new_min <= delta {
            data.swap(p * d + k, r * d + k);
            continue;
        }
        accepted += 1;
        for i in 0..n {
            if i == p || i == r {
                continue;
            }
            if nn[i].1 == p || nn[i].1 == r {
                nn[i] = nearest(data, n, d, i);
            } else if dp[i] < nn[i].0 {
                nn[i] = (dp[i], p);
            } else if dr[i] < nn[i].0 {
                nn[i] = (dr[i], r);
            }
        }
        nn[p] = nearest(data, n, d, p);
        nn[r] = nearest(data, n, d, r);
    }
    MaximinReport {
        initial_min_distance: initial.sqrt(),
        final_min_distance: global_min(&nn).0.sqrt(),
        tried: swaps,
        accepted,
    }
}

impl Design {
    /// Number of samples `n`.
    pub fn n_samples(&self) -> usize {
        self.n
    }

    /// Number of variables `d`.
    pub fn n_vars(&self) -> usize {
        self.d
    }

    /// Sample `i` (length `d`). Panics if `i ≥ n`, like slice indexing.
    pub fn row(&self, i: usize) -> &[f64] {
        &self.data[i * self.d..(i + 1) * self.d]
    }

    /// All values, row-major.
    pub fn as_slice(&self) -> &[f64] {
        &self.data
    }

    /// Minimum pairwise Euclidean distance (`O(n²·d)`; infinite for `n < 2`).
    pub fn min_distance(&self) -> f64 {
        let mut m = f64::INFINITY;
        for a in 0..self.n {
            for b in a + 1..self.n {
                m = m.min(dist2(&self.data, self.d, a, b));
            }
        }
        m.sqrt()
    }

    /// The design in original units, row-major: `x_ij = lo_j + t_ij (hi_j − lo_j)`.
    ///
    /// # Errors
    /// Invalid bounds, or not one per design variable.
    pub fn map_to(&self, bounds: &[Interval]) -> Result<Vec<f64>> {
        self.clone().into_mapped(bounds)
    }

    /// As [`Design::map_to`], in the design's own buffer (no second `n·d` allocation: for
    /// the truck study's 10 000 × 55 design its first touch cost as much as the design).
    ///
    /// # Errors
    /// As [`Design::map_to`].
    pub fn into_mapped(mut self, bounds: &[Interval]) -> Result<Vec<f64>> {
        check_bounds(bounds)?;
        if bounds.len() != self.d {
            return Err(DoeError::SizeMismatch {
                what: "number of bounds (one per design variable)",
                expected: self.d,
                got: bounds.len(),
            });
        }
        for row in self.data.chunks_exact_mut(self.d) {
            for (t, b) in row.iter_mut().zip(bounds) {
                *t = b.from_fraction(*t);
            }
        }
        Ok(self.data)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Each stratum of each dimension holds exactly one sample.
    fn stratified(des: &Design) -> bool {
        let (n, d) = (des.n_samples(), des.n_vars());
        (0..d).all(|j| {
            let mut seen = vec![false; n];
            (0..n).all(|i| {
                let x = des.row(i)[j];
                let k = (x * n as f64).floor();
                if !(0.0..n as f64).contains(&k) || !(0.0..1.0).contains(&x) {
                    return false;
                }
                !std::mem::replace(&mut seen[k as usize], true)
            })
        })
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(48))]
        #[test]
        fn stratified_before_and_after_maximin(n in 1usize..60, d in 1usize..8, seed: u64) {
            let mut des = latin_hypercube(n, d, seed).unwrap();
            prop_assert!(stratified(&des));
            let before = des.min_distance();
            let rep = maximin_improve(&mut des, 200, seed ^ 1);
            prop_assert!(stratified(&des));
            let after = des.min_distance();
            prop_assert!(after >= before);
            if n >= 2 {
                prop_assert!((rep.initial_min_distance - before).abs() <= 1e-12);
                prop_assert!((rep.final_min_distance - after).abs() <= 1e-12);
            }
        }

        #[test]
        fn same_seed_same_design(n in 1usize..40, d in 1usize..6, seed: u64) {
            let a = latin_hypercube(n, d, seed).unwrap();
            let b = latin_hypercube(n, d, seed).unwrap();
            prop_assert_eq!(a.as_slice(), b.as_slice());
            let (mut a, mut b) = (a, b);
            maximin_improve(&mut a, 50, 7);
            maximin_improve(&mut b, 50, 7);
            prop_assert_eq!(a.as_slice(), b.as_slice());
        }
    }

    #[test]
    fn stratum_fix_handles_u_next_to_one() {
        // (1 + (1 − 2⁻⁵³)) rounds to 2.0 in f64 (tie to even): the unfixed value would
        // fall into stratum 2 instead of 1.
        let u = 1.0 - f64::EPSILON / 2.0;
        let n = 3.0;
        assert_eq!(((1.0 + u) / n * n).floor(), 2.0);
        let x = in_stratum((1.0 + u) / n, 1, n);
        assert_eq!((x * n).floor(), 1.0);
    }

    #[test]
    fn maximin_raises_min_distance_of_a_random_design() {
        let mut des = latin_hypercube(50, 3, 11).unwrap();
        let rep = maximin_improve(&mut des, 2000, 12);
        assert!(rep.accepted > 0);
        assert!(rep.final_min_distance > rep.initial_min_distance);
    }

    #[test]
    fn different_seeds_differ() {
        let a = latin_hypercube(20, 3, 1).unwrap();
        let b = latin_hypercube(20, 3, 2).unwrap();
        assert_ne!(a.as_slice(), b.as_slice());
    }

    #[test]
    fn mapping_to_bounds() {
        let des = latin_hypercube(10, 2, 3).unwrap();
        let b = [
            Interval::new(1.0, 2.0).unwrap(),
            Interval::new(-5.0, 5.0).unwrap(),
        ];
        let x = des.map_to(&b).unwrap();
        for i in 0..10 {
            assert_eq!(x[2 * i], 1.0 + des.row(i)[0]);
            assert_eq!(x[2 * i + 1], -5.0 + 10.0 * des.row(i)[1]);
        }
        assert!(matches!(
            des.map_to(&b[..1]),
            Err(DoeError::SizeMismatch {
                expected: 2,
                got: 1,
                ..
            })
        ));
        let zero = [b[0], Interval { lo: 3.0, hi: 3.0 }];
        assert!(matches!(
            des.map_to(&zero),
            Err(DoeError::InvalidBounds { index: 1, .. })
        ));
    }

    #[test]
    fn zero_sizes_are_errors() {
        assert!(matches!(
            latin_hypercube(0, 2, 0),
            Err(DoeError::ZeroSize { .. })
        ));
        assert!(matches!(
            latin_hypercube(2, 0, 0),
            Err(DoeError::ZeroSize { .. })
        ));
    }
}
