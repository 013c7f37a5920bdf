//! Saltelli's sampling design for Sobol indices, from an Owen-scrambled Sobol' sequence.
//!
//! For `d` parameters and base size `N`, one `2d`-dimensional scrambled Sobol' sequence
//! gives the matrices `A` (its first `d` coordinates) and `B` (the last `d`), `N × d`
//! each, and `A_B^(i)` is `A` with column `i` taken from `B` (Saltelli et al. 2010,
//! "Variance based sensitivity analysis of model output", Comput. Phys. Commun. 181,
//! §3). The `N (d + 2)` rows to evaluate are ordered base point by base point, as SALib
//! orders them:
//!
//! row `j (d + 2)` is `A_j`, rows `j (d + 2) + 1 + i` (`i = 0..d`) are `A_B^(i)_j`, and
//! row `j (d + 2) + d + 1` is `B_j`.
//!
//! Every row is a pure function of `(d, N, seed)` and its index: [`SaltelliDesign::rows`]
//! generates any range `[start, end)` in `O((end − start)·d)` without the others, so
//! shards evaluated on different machines merge by concatenation.
//!
//! The points are Burley's hash-based Owen scrambling with index shuffling
//! (`sobol_burley`, "Practical Hash-based Owen Scrambling", JCGT 9(4), 2020) of the
//! Joe-Kuo Sobol' sequence. Its limits carry over: at most `2^16` base points, `f32`
//! values (a resolution of `2^-23` of each range), 256 dimensions per seed; a design of
//! more than 128 parameters takes each further block of 256 dimensions from the same
//! sequence under another seed (Burley's padding: each block stays stratified in
//! itself and is independent of the others). A base size that is a power of two keeps
//! the balance of the net: every one-dimensional projection of `A` and of `B` then has
//! exactly one point in each interval `[k/N, (k+1)/N)`.

use crate::error::{DoeError, Result};
use crate::interval::{Interval, check_bounds};

/// Largest base size `N` (the sequence's `2^16` points).
pub const MAX_BASE_SAMPLES: usize = 1 << 16;

/// Dimensions of the Sobol' sequence per seed.
const DIMS_PER_SEED: usize = sobol_burley::NUM_DIMENSIONS as usize;

/// Which matrix a row of the Saltelli design comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RowKind {
    /// Row `j` of `A`.
    A {
        /// Base point `j`.
        j: usize,
    },
    /// Row `j` of `A_B^(i)`: `A_j` with coordinate `i` from `B_j`.
    AB {
        /// The parameter taken from `B`.
        i: usize,
        /// Base point `j`.
        j: usize,
    },
    /// Row `j` of `B`.
    B {
        /// Base point `j`.
        j: usize,
    },
}

/// The Saltelli design of `d` parameters within `bounds`, base size `N`, seeded.
#[derive(Debug, Clone, PartialEq)]
pub struct SaltelliDesign {
    bounds: Vec<Interval>,
    n: usize,
    seed: u64,
}

impl SaltelliDesign {
    /// The design for `bounds.len()` parameters (each uniform on its interval) and `n`
    /// base points (`2 ≤ n ≤ 2^16`; a power of two keeps the net's balance), seeded.
    pub fn new(bounds: &[Interval], n: usize, seed: u64) -> Result<Self> {
        check_bounds(bounds)?;
        if !(2..=MAX_BASE_SAMPLES).contains(&n) {
            return Err(DoeError::InvalidParameter {
                name: "base samples N",
                value: n as f64,
                allowed: "an integer in [2, 65536] (the scrambled sequence has 2^16 points)",
            });
        }
        Ok(Self {
            bounds: bounds.to_vec(),
            n,
            seed,
        })
    }

    /// Number of parameters `d`.
    pub fn n_params(&self) -> usize {
        self.bounds.len()
    }

    /// Base size `N`.
    pub fn n_base(&self) -> usize {
        self.n
    }

    /// The seed of the scramble.
    pub fn seed(&self) -> u64 {
        self.seed
    }

    /// The parameters' bounds.
    pub fn bounds(&self) -> &[Interval] {
        &self.bounds
    }

    /// Number of rows to evaluate, `N (d + 2)`.
    pub fn n_rows(&self) -> usize {
        self.n * (self.n_params() + 2)
    }

    /// Which matrix row `k` comes from (panics if `k ≥ n_rows`, like slice indexing).
    pub fn kind(&self, k: usize) -> RowKind {
        assert!(k < self.n_rows(), "row {k} of {}", self.n_rows());
        let per = self.n_params() + 2;
        let (j, m) = (k / per, k % per);
        match m {
            0 => RowKind::A { j },
            m if m == per - 1 => RowKind::B { j },
            m => RowKind::AB { i: m - 1, j },
        }
    }

    /// Coordinate `c` (`0..2d`) of scrambled Sobol' point `j`, in `[0, 1)`.
    fn coordinate(&self, j: usize, c: usize) -> f64 {
        let (block, dim) = (c / DIMS_PER_SEED, c % DIMS_PER_SEED);
        let seed = block_seed(self.seed, block);
        // j < 2^16 and dim < 256 by construction.
        f64::from(sobol_burley::sample(j as u32, dim as u32, seed))
    }

    /// Row `k` on the unit cube `[0, 1)^d` into `out` (length `d`).
    pub fn unit_row(&self, k: usize, out: &mut [f64]) -> Result<()> {
        let d = self.n_params();
        self.check_out(out.len())?;
        if k >= self.n_rows() {
            return Err(DoeError::SizeMismatch {
                what: "row index of the Saltelli design (must be below N (d + 2))",
                expected: self.n_rows(),
                got: k,
            });
        }
        let (j, from_b) = match self.kind(k) {
            RowKind::A { j } => (j, None),
            RowKind::AB { i, j } => (j, Some(i)),
            RowKind::B { j } => (j, Some(usize::MAX)),
        };
        for (c, o) in out.iter_mut().enumerate() {
            let use_b = from_b == Some(usize::MAX) || from_b == Some(c);
            *o = self.coordinate(j, if use_b { d + c } else { c });
        }
        Ok(())
    }

    /// Row `k` in the parameters' units, `x_c = lo_c + t_c (hi_c − lo_c)`, into `out`.
    pub fn row(&self, k: usize, out: &mut [f64]) -> Result<()> {
        self.unit_row(k, out)?;
        for (x, b) in out.iter_mut().zip(&self.bounds) {
            *x = b.from_fraction(*x);
        }
        Ok(())
    }

    /// Rows `range` in the parameters' units, row-major `(end − start) × d`; the same
    /// values as [`SaltelliDesign::row`] gives for each, whatever the range. The `2d`
    /// coordinates of each base point are computed once for its `d + 2` rows.
    pub fn rows(&self, range: std::ops::Range<usize>) -> Result<Vec<f64>> {
        if range.start > range.end || range.end > self.n_rows() {
            return Err(DoeError::InvalidParameter {
                name: "row range end",
                value: range.end as f64,
                allowed: "start ≤ end ≤ N (d + 2)",
            });
        }
        let d = self.n_params();
        let per = d + 2;
        let mut x = vec![0.0; range.len() * d];
        let mut point = vec![0.0; 2 * d];
        let mut cached = None;
        for (row, k) in x.chunks_exact_mut(d).zip(range) {
            let (j, m) = (k / per, k % per);
            if cached != Some(j) {
                for (c, v) in point.iter_mut().enumerate() {
                    *v = self.coordinate(j, c);
                }
                cached = Some(j);
            }
            // m = 0: A_j; m = d + 1: B_j; else A_B^(m−1)_j.
            row.copy_from_slice(&point[if m == d + 1 { d..2 * d } else { 0..d }]);
            if (1..=d).contains(&m) {
                row[m - 1] = point[d + m - 1];
            }
            for (v, b) in row.iter_mut().zip(&self.bounds) {
                *v = b.from_fraction(*v);
            }
        }
        Ok(x)
    }

    fn check_out(&self, len: usize) -> Result<()> {
        if len != self.n_params() {
            return Err(DoeError::SizeMismatch {
                what: "length of the output row (one value per parameter)",
                expected: self.n_params(),
                got: len,
            });
        }
        Ok(())
    }
}

/// The sequence's 32-bit seed for dimension block `block`: the 64-bit seed folded, and
/// each further block offset by the golden-ratio constant (the crate hashes its seed, so
/// consecutive values give independent scrambles).
fn block_seed(seed: u64, block: usize) -> u32 {
    let folded = (seed ^ (seed >> 32)) as u32;
    folded.wrapping_add((block as u32).wrapping_mul(0x9e37_79b9))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn bounds(d: usize) -> Vec<Interval> {
        (0..d)
            .map(|i| Interval::new(-1.0 - i as f64, 2.0 * i as f64 + 1.0).unwrap())
            .collect()
    }

    #[test]
    fn row_layout_follows_the_documented_order() {
        let des = SaltelliDesign::new(&bounds(3), 8, 5).unwrap();
        assert_eq!(des.n_rows(), 40);
        assert_eq!(des.kind(0), RowKind::A { j: 0 });
        assert_eq!(des.kind(1), RowKind::AB { i: 0, j: 0 });
        assert_eq!(des.kind(3), RowKind::AB { i: 2, j: 0 });
        assert_eq!(des.kind(4), RowKind::B { j: 0 });
        assert_eq!(des.kind(5), RowKind::A { j: 1 });
        let (mut a, mut b, mut ab) = (vec![0.0; 3], vec![0.0; 3], vec![0.0; 3]);
        for j in 0..8 {
            des.unit_row(5 * j, &mut a).unwrap();
            des.unit_row(5 * j + 4, &mut b).unwrap();
            // A and B come from different coordinates of the same point.
            assert!(a.iter().zip(&b).all(|(x, y)| x != y));
            for i in 0..3 {
                des.unit_row(5 * j + 1 + i, &mut ab).unwrap();
                for c in 0..3 {
                    let want = if c == i { b[c] } else { a[c] };
                    assert_eq!(ab[c].to_bits(), want.to_bits());
                }
            }
        }
    }

    /// The crate's points in our order: coordinate `c` of point `j` is
    /// `sobol_burley::sample(j, c, seed)` (one block of dimensions).
    #[test]
    fn points_are_the_crates_scrambled_sobol_points() {
        let des = SaltelliDesign::new(&bounds(2), 16, 0).unwrap();
        let mut a = vec![0.0; 2];
        for j in 0..16 {
            des.unit_row(4 * j + 3, &mut a).unwrap(); // B_j: coordinates 2, 3
            assert_eq!(a[0], f64::from(sobol_burley::sample(j as u32, 2, 0)));
            assert_eq!(a[1], f64::from(sobol_burley::sample(j as u32, 3, 0)));
        }
    }

    /// A power-of-two base size keeps the net's balance: every one-dimensional
    /// projection of A and of B has one point per interval [k/N, (k+1)/N). This holds
    /// for the Sobol' net and survives nested (Owen) scrambling; it checks that the
    /// index shuffle picks an aligned block of points, and it holds across the padding
    /// into a second block of 256 dimensions (d = 130 → 260 coordinates).
    #[test]
    fn power_of_two_base_is_stratified_in_every_coordinate() {
        for (d, n, seed) in [(3, 64, 1), (55, 1024, 7), (130, 256, 3)] {
            let des = SaltelliDesign::new(&bounds(d), n, seed).unwrap();
            let mut seen_a = vec![vec![false; n]; d];
            let mut seen_b = vec![vec![false; n]; d];
            let mut row = vec![0.0; d];
            for j in 0..n {
                for (k, seen) in [
                    (j * (d + 2), &mut seen_a),
                    (j * (d + 2) + d + 1, &mut seen_b),
                ] {
                    des.unit_row(k, &mut row).unwrap();
                    for (c, &t) in row.iter().enumerate() {
                        assert!((0.0..1.0).contains(&t));
                        let cell = (t * n as f64).floor() as usize;
                        assert!(!std::mem::replace(&mut seen[c][cell], true), "d={d} c={c}");
                    }
                }
            }
        }
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(32))]
        /// Any range of rows is the same as that slice of the whole design (sharding).
        #[test]
        fn row_ranges_are_slices_of_the_whole(d in 1usize..6, n in 2usize..40, seed: u64,
                                              a in 0usize..1000, b in 0usize..1000) {
            let des = SaltelliDesign::new(&bounds(d), n, seed).unwrap();
            let rows = des.n_rows();
            let (s, e) = ((a % (rows + 1)).min(b % (rows + 1)), (a % (rows + 1)).max(b % (rows + 1)));
            let all = des.rows(0..rows).unwrap();
            let part = des.rows(s..e).unwrap();
            prop_assert_eq!(&all[s * d..e * d], &part[..]);
            // The one-row path (only the coordinates that row needs) agrees.
            let mut one = vec![0.0; d];
            for k in s..e {
                des.row(k, &mut one).unwrap();
                prop_assert_eq!(&one[..], &part[(k - s) * d..(k - s + 1) * d]);
            }
            for (x, bd) in all.chunks_exact(d).flat_map(|r| r.iter().zip(des.bounds())) {
                prop_assert!(*x >= bd.lo && *x < bd.hi);
            }
        }
    }

    #[test]
    fn seeds_change_the_design() {
        let b = bounds(2);
        let x0 = SaltelliDesign::new(&b, 8, 0).unwrap().rows(0..32).unwrap();
        let x1 = SaltelliDesign::new(&b, 8, 1).unwrap().rows(0..32).unwrap();
        let x0b = SaltelliDesign::new(&b, 8, 0).unwrap().rows(0..32).unwrap();
        assert_ne!(x0, x1);
        assert_eq!(x0, x0b);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(matches!(
            SaltelliDesign::new(&[], 8, 0),
            Err(DoeError::ZeroSize { .. })
        ));
        let bad = [Interval { lo: 2.0, hi: 1.0 }];
        assert!(matches!(
            SaltelliDesign::new(&bad, 8, 0),
            Err(DoeError::InvalidBounds { index: 0, .. })
        ));
        for n in [0, 1, MAX_BASE_SAMPLES + 1] {
            assert!(matches!(
                SaltelliDesign::new(&bounds(2), n, 0),
                Err(DoeError::InvalidParameter { .. })
            ));
        }
        let des = SaltelliDesign::new(&bounds(2), 4, 0).unwrap();
        let mut row = vec![0.0; 2];
        assert!(matches!(
            des.unit_row(16, &mut row),
            Err(DoeError::SizeMismatch { .. })
        ));
        assert!(matches!(
            des.row(0, &mut [0.0; 3]),
            Err(DoeError::SizeMismatch { .. })
        ));
        assert!(matches!(
            des.rows(0..17),
            Err(DoeError::InvalidParameter { .. })
        ));
    }
}
