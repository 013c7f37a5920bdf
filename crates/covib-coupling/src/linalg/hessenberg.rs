//! Orthogonal reduction to upper Hessenberg form, `A = Q H Qᵀ`, by Householder similarity
//! transforms (Golub & Van Loan, *Matrix Computations*, 4th ed., Algorithm 7.4.2; LAPACK's
//! unblocked `dgehd2`), with `Q` optionally accumulated: the first stage of the real Schur
//! form ([`super::schur`]).

use super::householder::{apply_left, apply_right, reflector};

crate::simd::dispatch! {
    /// Reduces the `n x n` column-major `a` in place to upper Hessenberg form by Householder
    /// similarity transforms (entries below the subdiagonal are set to zero). `v` and `w`
    /// are workspace of `n` entries each. With `q`, the reflectors are also applied to it
    /// from the right, `Q ← Q P_1 ⋯ P_{n−2}` (start from the identity to get `Q`).
    pub(crate) fn hessenberg(a: &mut [f64], n: usize, v: &mut [f64], w: &mut [f64], q: Option<&mut [f64]>) = hessenberg_impl;
}

/// The body of [`hessenberg`].
#[inline(always)]
fn hessenberg_impl(
    a: &mut [f64],
    n: usize,
    v: &mut [f64],
    w: &mut [f64],
    mut q: Option<&mut [f64]>,
) {
    if n < 3 {
        return;
    }
    for k in 0..n - 2 {
        // the reflector P_k that zeroes a[k+2.., k]
        let m = n - k - 1;
        let col = &a[k * n + k + 1..k * n + n];
        let Some((beta, tau)) = reflector(col[0], &col[1..], v) else {
            continue;
        };
        let v = &v[..m];
        a[k * n + k + 1] = beta;
        for i in k + 2..n {
            a[k * n + i] = 0.0;
        }
        // A ← P_k A on rows k+1.. (columns ≤ k of those rows are zero already, or column k)
        apply_left(a, n, k + 1, k + 1..n, v, tau);
        // A ← A P_k on columns k+1..
        apply_right(a, n, k + 1, v, tau, w);
        if let Some(q) = q.as_deref_mut() {
            apply_right(q, n, k + 1, v, tau, w);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// `Q` orthogonal, `H` upper Hessenberg, `Q H Qᵀ = A`, and the same `H` with and
    /// without accumulating `Q`; on seeded random matrices of several sizes and scales.
    #[test]
    fn similarity_is_orthogonal_and_reproduces_the_matrix() {
        let mut rng = ChaCha8Rng::seed_from_u64(74);
        for n in [1usize, 2, 3, 4, 7, 12, 18, 31] {
            for scale in [1e-3, 1.0, 1e5] {
                let a = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0) * scale);
                let mut h = a.as_slice().to_vec();
                let mut q = DMatrix::<f64>::identity(n, n);
                let (mut v, mut w) = (vec![0.0; n], vec![0.0; n]);
                hessenberg(&mut h, n, &mut v, &mut w, Some(q.as_mut_slice()));
                let h = DMatrix::from_column_slice(n, n, &h);
                for j in 0..n {
                    for i in j + 2..n {
                        assert_eq!(h[(i, j)], 0.0, "n = {n}: H[{i}, {j}]");
                    }
                }
                let eps = f64::EPSILON * n.max(1) as f64;
                let orth = (q.transpose() * &q - DMatrix::identity(n, n)).norm();
                assert!(orth < 4.0 * eps, "n = {n}: ‖QᵀQ − I‖ = {orth:e}");
                let back = (&q * &h * q.transpose() - &a).norm() / a.norm();
                assert!(back < 8.0 * eps, "n = {n}: ‖QHQᵀ − A‖/‖A‖ = {back:e}");
                let mut h2 = a.as_slice().to_vec();
                hessenberg(&mut h2, n, &mut v, &mut w, None);
                assert_eq!(h.as_slice(), &h2[..]);
            }
        }
    }

    /// A matrix already in Hessenberg form with a zero subdiagonal column needs no
    /// reflector there: the identity stays the identity.
    #[test]
    fn triangular_input_is_left_alone() {
        let n = 5;
        let a = DMatrix::from_fn(n, n, |i, j| if i <= j { (i + 2 * j) as f64 } else { 0.0 });
        let mut h = a.as_slice().to_vec();
        let mut q = DMatrix::<f64>::identity(n, n);
        let (mut v, mut w) = (vec![0.0; n], vec![0.0; n]);
        hessenberg(&mut h, n, &mut v, &mut w, Some(q.as_mut_slice()));
        assert_eq!(&h[..], a.as_slice());
        assert_eq!(q, DMatrix::identity(n, n));
    }
}
