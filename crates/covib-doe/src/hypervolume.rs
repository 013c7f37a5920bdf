//! Hypervolume of a set of points (all objectives minimized) with respect to a
//! reference point: the Lebesgue measure of the region that the points dominate and
//! that dominates the reference point, `λ(∪_p [p_1, r_1] × … × [p_m, r_m])` (Zitzler &
//! Thiele 1998, the "S metric"). The reference point is the caller's choice and must be
//! stated with any figure: a point that is not strictly better than `r` in every
//! objective adds nothing.
//!
//! Exact for any `m`: one objective is `r − min`; two are a sweep in `O(n log n)`; more
//! slice along the last objective (hypervolume by slicing objectives, While, Hingston,
//! Barone & Huband 2006, IEEE Trans. Evol. Comput. 10(1)), `O(n^{m−1})` after sorting,
//! meant for the small fronts of a design study.

use crate::error::{DoeError, Result, check_finite};

/// Hypervolume dominated by `points` (row-major, `m` objectives each, minimized) and
/// bounded by `reference`, `m = reference.len()`.
///
/// # Errors
/// `m = 0`, a length of `points` that is not a multiple of `m`, or a non-finite value.
pub fn hypervolume(points: &[f64], reference: &[f64]) -> Result<f64> {
    let m = reference.len();
    if m == 0 {
        return Err(DoeError::ZeroSize {
            what: "number of objectives (the reference point's length)",
        });
    }
    if !points.len().is_multiple_of(m) {
        return Err(DoeError::SizeMismatch {
            what: "length of the points (a multiple of the number of objectives)",
            expected: points.len() / m * m,
            got: points.len(),
        });
    }
    check_finite("points", points)?;
    check_finite("reference", reference)?;
    // Only points strictly better than the reference in every objective count.
    let pts: Vec<&[f64]> = points
        .chunks_exact(m)
        .filter(|p| p.iter().zip(reference).all(|(a, r)| a < r))
        .collect();
    Ok(slice(pts, reference))
}

/// Hypervolume of `pts` (each strictly below `r`) in `r.len()` objectives.
fn slice(mut pts: Vec<&[f64]>, r: &[f64]) -> f64 {
    let m = r.len();
    if pts.is_empty() {
        return 0.0;
    }
    match m {
        1 => r[0] - pts.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
        2 => {
            pts.sort_by(|a, b| a[0].total_cmp(&b[0]).then(a[1].total_cmp(&b[1])));
            let (mut hv, mut best) = (0.0, r[1]);
            for p in pts {
                if p[1] < best {
                    hv += (r[0] - p[0]) * (best - p[1]);
                    best = p[1];
                }
            }
            hv
        }
        _ => {
            // Slices between consecutive values of the last objective: the points with
            // last objective ≤ the slice's bottom, projected, times its depth.
            pts.sort_by(|a, b| a[m - 1].total_cmp(&b[m - 1]));
            let mut hv = 0.0;
            for k in 0..pts.len() {
                let top = if k + 1 < pts.len() {
                    pts[k + 1][m - 1]
                } else {
                    r[m - 1]
                };
                let depth = top - pts[k][m - 1];
                if depth > 0.0 {
                    let proj: Vec<&[f64]> = pts[..=k].iter().map(|p| &p[..m - 1]).collect();
                    hv += depth * slice(proj, &r[..m - 1]);
                }
            }
            hv
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Inclusion-exclusion over all non-empty subsets (an independent algorithm): the
    /// union's measure is `Σ_S (−1)^{|S|+1} λ(∩_{p∈S} box(p))`, the intersection of the
    /// boxes `[p, r]` being the box from the component-wise maximum.
    fn inclusion_exclusion(points: &[f64], r: &[f64]) -> f64 {
        let m = r.len();
        let n = points.len() / m;
        let mut hv = 0.0;
        for mask in 1u32..(1 << n) {
            let mut corner = vec![f64::NEG_INFINITY; m];
            for i in (0..n).filter(|i| mask >> i & 1 == 1) {
                for k in 0..m {
                    corner[k] = corner[k].max(points[i * m + k]);
                }
            }
            let vol: f64 = corner
                .iter()
                .zip(r)
                .map(|(c, rk)| (rk - c).max(0.0))
                .product();
            hv += if mask.count_ones() % 2 == 1 {
                vol
            } else {
                -vol
            };
        }
        hv
    }

    #[test]
    fn by_hand() {
        // 2-D staircase (1,3) (2,2) (3,1) to (4,4), by rows: y ∈ [3, 4) has x ∈ [1, 4),
        // area 3; y ∈ [2, 3) has x ∈ [2, 4), area 2; y ∈ [1, 2) has x ∈ [3, 4), area 1.
        let p = [1.0, 3.0, 2.0, 2.0, 3.0, 1.0];
        assert_eq!(hypervolume(&p, &[4.0, 4.0]).unwrap(), 6.0);
        // A dominated point and a point beyond the reference change nothing.
        let q = [1.0, 3.0, 2.0, 2.0, 3.0, 1.0, 3.0, 3.0, 0.0, 5.0];
        assert_eq!(hypervolume(&q, &[4.0, 4.0]).unwrap(), 6.0);
        // One objective; and a single 3-D box.
        assert_eq!(hypervolume(&[2.0, 1.5], &[3.0]).unwrap(), 1.5);
        assert_eq!(
            hypervolume(&[1.0, 2.0, 3.0], &[2.0, 4.0, 7.0]).unwrap(),
            8.0
        );
        assert_eq!(hypervolume(&[], &[1.0, 1.0]).unwrap(), 0.0);
    }

    #[test]
    fn errors() {
        assert!(matches!(
            hypervolume(&[1.0], &[]),
            Err(DoeError::ZeroSize { .. })
        ));
        assert!(matches!(
            hypervolume(&[1.0, 2.0, 3.0], &[4.0, 4.0]),
            Err(DoeError::SizeMismatch { got: 3, .. })
        ));
        assert!(matches!(
            hypervolume(&[1.0, f64::NAN], &[4.0, 4.0]),
            Err(DoeError::NonFinite { index: 1, .. })
        ));
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(96))]
        /// Slicing equals inclusion-exclusion for 1 to 4 objectives and up to 8 points.
        #[test]
        fn slicing_equals_inclusion_exclusion(
            m in 1usize..5,
            raw in proptest::collection::vec(0.0f64..1.2, 0..32),
        ) {
            let n = (raw.len() / m).min(8);
            let pts = &raw[..n * m];
            let r = vec![1.0; m];
            let a = hypervolume(pts, &r).unwrap();
            let b = inclusion_exclusion(pts, &r);
            prop_assert!((a - b).abs() <= 1e-12, "{} vs {}", a, b);
        }
    }
}
