//! The in-place inverse of one quad matrix by Gauss-Jordan elimination with partial
//! pivoting (Golub & Van Loan, *Matrix Computations*, 4th ed., §3.2 and §3.4).

use super::{get, quads, set, splat};
use crate::linalg::lanes::{Lane, fma};

crate::simd::dispatch! {
    /// Inverts the `m x m` quad matrix `a` in place by Gauss-Jordan elimination with
    /// partial pivoting, one step at a time, every entry by the operations of one lane of
    /// `lanes::gauss_jordan_inverse` in the same order (the same bits). Returns `false`
    /// where a pivot was zero or not finite (`a` is then garbage). `piv` is workspace of `m`
    /// entries (the pivot rows), `f` of `⌈m/4⌉` quads.
    pub(crate) fn gauss_jordan_inverse(a: &mut [Lane], m: usize, piv: &mut [usize], f: &mut [Lane]) -> bool = gauss_jordan_inverse_impl;
}

/// The body of [`gauss_jordan_inverse`].
#[inline(always)]
fn gauss_jordan_inverse_impl(a: &mut [Lane], m: usize, piv: &mut [usize], f: &mut [Lane]) -> bool {
    let q = quads(m);
    let a = &mut a[..q * m];
    let f = &mut f[..q];
    let mut ok = true;
    for k in 0..m {
        // the row p ≥ k with the largest |a[p, k]| (the first on ties), swapped with row k
        let mut best = get(a, q, k, k).abs();
        let mut p = k;
        for i in k + 1..m {
            let x = get(a, q, i, k).abs();
            if x > best {
                best = x;
                p = i;
            }
        }
        piv[k] = p;
        if p != k {
            for j in 0..m {
                let (x, y) = (get(a, q, k, j), get(a, q, p, j));
                set(a, q, k, j, y);
                set(a, q, p, j, x);
            }
        }
        let pivot = get(a, q, k, k);
        ok &= pivot != 0.0 && pivot.is_finite();
        let inv = 1.0 / pivot;
        // f = column k: every other column j loses f r_j off row k, and row k becomes r_j
        f.copy_from_slice(&a[k * q..(k + 1) * q]);
        for (j, col) in a.chunks_exact_mut(q).enumerate() {
            if j == k {
                continue;
            }
            let r = get(col, q, k, 0) * inv;
            let neg_r = splat(-r);
            for (x, fi) in col.iter_mut().zip(f.iter()) {
                *x = fma(*fi, neg_r, *x);
            }
            set(col, q, k, 0, r);
        }
        // column k becomes −f/p (1/p at row k)
        for i in 0..m {
            let v = if i == k { inv } else { -get(a, q, i, k) * inv };
            set(a, q, i, k, v);
        }
    }
    // undo the row interchanges: A⁻¹ = (P A)⁻¹ P, the column swaps in reverse order
    for k in (0..m).rev() {
        let p = piv[k];
        if p != k {
            for i in 0..q {
                a.swap(k * q + i, p * q + i);
            }
        }
    }
    ok
}

#[cfg(test)]
mod tests {
    use super::super::{from_column_major, padding_is_zero, to_column_major};
    use super::*;
    use crate::linalg::lanes::{self, LANES};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// The inverse of one lane of `lanes::gauss_jordan_inverse`, bit for bit, on seeded
    /// random matrices (which pivot on most steps) and a diagonally dominant one (which
    /// never does), every size up to 13 and the systems' sizes; a singular matrix is
    /// refused.
    #[test]
    fn inverse_equals_one_lane_of_the_lane_kernel() {
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        for m in (1..=13).chain([18, 36, 60]) {
            for dominant in [false, true] {
                let a: Vec<f64> = (0..m * m)
                    .map(|k| {
                        let x: f64 = rng.random_range(-1.0..1.0);
                        if dominant && k % (m + 1) == 0 {
                            x + 2.0 * m as f64
                        } else {
                            x
                        }
                    })
                    .collect();
                let mut qa = from_column_major(&a, m);
                let mut piv = vec![0; m];
                let mut f = vec![[0.0; LANES]; quads(m)];
                assert!(
                    gauss_jordan_inverse(&mut qa, m, &mut piv, &mut f),
                    "m = {m}"
                );
                // lane 0 the matrix, the other lanes a different one (another pivot order)
                let mut la: Vec<Lane> = a
                    .iter()
                    .enumerate()
                    .map(|(k, &x)| [x, a[m * m - 1 - k], 1.0 + x, -x])
                    .collect();
                let mut lpiv = vec![[0; LANES]; m];
                let mut work = vec![[0.0; LANES]; 2 * m];
                let mut ok = [false; LANES];
                lanes::gauss_jordan_inverse(&mut la, m, &mut lpiv, &mut work, &mut ok);
                assert!(ok[0]);
                assert!(padding_is_zero(&qa, m), "m = {m}");
                for (g, w) in to_column_major(&qa, m).iter().zip(&la) {
                    assert_eq!(g.to_bits(), w[0].to_bits(), "m = {m}, dominant {dominant}");
                }
            }
        }
        // a zero column: refused
        let mut a = vec![1.0; 9];
        for v in &mut a[3..6] {
            *v = 0.0;
        }
        let mut qa = from_column_major(&a, 3);
        let mut f = vec![[0.0; LANES]; 1];
        assert!(!gauss_jordan_inverse(&mut qa, 3, &mut [0; 3], &mut f));
    }
}
