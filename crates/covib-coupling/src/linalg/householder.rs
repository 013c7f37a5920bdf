//! Householder reflectors `P = I − τ v vᵀ` with `v = (1, v₂, …, v_m)` (LAPACK's
//! convention): their construction, which maps `(α, x)` to `(β, 0)` (LAPACK's `dlarfg`), and
//! their application to column-major storage from the left and from the right, for the
//! Hessenberg reduction and the tridiagonalization; and the reflectors of order two and
//! three that chase the bulge of the Francis double-shift sweep.

/// `x` with the sign of `y` (Fortran `SIGN`).
#[inline(always)]
pub(crate) fn sign(x: f64, y: f64) -> f64 {
    if y >= 0.0 { x.abs() } else { -x.abs() }
}

/// `sqrt(α² + ‖x‖²)`, the norm of a Householder column `(α, x)`: the plain sum of squares,
/// unless it over- or underflows, then a scaled sum (as LAPACK's `dnrm2`). Returns the
/// norm and whether `x` is zero.
#[inline(always)]
pub(crate) fn column_norm(alpha: f64, x: &[f64]) -> (f64, bool) {
    let xx: f64 = x.iter().map(|v| v * v).sum();
    if xx == 0.0 && x.iter().all(|v| *v == 0.0) {
        return (alpha.abs(), true);
    }
    let ss = alpha * alpha + xx;
    if ss.is_finite() && ss > 1e-290 && xx > 1e-290 {
        return (ss.sqrt(), false);
    }
    let scale = x.iter().fold(alpha.abs(), |m, v| m.max(v.abs()));
    let sum: f64 = std::iter::once(alpha)
        .chain(x.iter().copied())
        .map(|v| (v / scale) * (v / scale))
        .sum();
    (scale * sum.sqrt(), false)
}

/// The reflector `P` with `P (α, x) = (β, 0)`, `β = −sign(α)·‖(α, x)‖`: writes
/// `v = (1, x / (α − β))` to `v[..1 + x.len()]` and returns `(β, τ)` with
/// `τ = (β − α) / β`; `None` when `x` is zero (then `P = I`, nothing to do).
#[inline(always)]
pub(crate) fn reflector(alpha: f64, x: &[f64], v: &mut [f64]) -> Option<(f64, f64)> {
    let (norm, x_is_zero) = column_norm(alpha, x);
    if x_is_zero {
        return None;
    }
    let beta = -sign(norm, alpha);
    let tau = (beta - alpha) / beta;
    let scal = 1.0 / (alpha - beta);
    let v = &mut v[..1 + x.len()];
    v[0] = 1.0;
    for (vi, xi) in v[1..].iter_mut().zip(x) {
        *vi = xi * scal;
    }
    Some((beta, tau))
}

/// `A ← P A` on the rows `r0..r0 + m` and the columns `cols` of the column-major `a`
/// (leading dimension `n`), `P = I − τ v vᵀ`, `m = v.len()`: each column loses
/// `τ (vᵀ a_j) v`.
#[inline(always)]
pub(crate) fn apply_left(
    a: &mut [f64],
    n: usize,
    r0: usize,
    cols: std::ops::Range<usize>,
    v: &[f64],
    tau: f64,
) {
    let m = v.len();
    for j in cols {
        let c = &mut a[j * n + r0..j * n + r0 + m];
        let s = tau * super::dense::dot(c, v);
        for (ci, vi) in c.iter_mut().zip(v.iter()) {
            *ci = (-s).mul_add(*vi, *ci);
        }
    }
}

/// `A ← A P` on all `n` rows and the columns `c0..c0 + m` of the column-major `a`
/// (leading dimension `n`), `P = I − τ v vᵀ`, `m = v.len()`: with `w = A v` (in `w`, `n`
/// entries), column `c0 + j` loses `τ v_j w`.
#[inline(always)]
pub(crate) fn apply_right(a: &mut [f64], n: usize, c0: usize, v: &[f64], tau: f64, w: &mut [f64]) {
    let w = &mut w[..n];
    w.fill(0.0);
    for (jj, vj) in v.iter().enumerate() {
        let c = &a[(c0 + jj) * n..(c0 + jj + 1) * n];
        for (wi, ci) in w.iter_mut().zip(c) {
            *wi = ci.mul_add(*vj, *wi);
        }
    }
    for (jj, vj) in v.iter().enumerate() {
        let f = tau * vj;
        let c = &mut a[(c0 + jj) * n..(c0 + jj + 1) * n];
        for (ci, wi) in c.iter_mut().zip(w.iter()) {
            *ci = (-f).mul_add(*wi, *ci);
        }
    }
}

/// `sqrt(a² + b² + c²)`, without the cost of `hypot` unless over- or underflow threatens.
#[inline(always)]
fn norm3(a: f64, b: f64, c: f64) -> f64 {
    let m = a.abs().max(b.abs()).max(c.abs());
    if m > 1e-150 && m < 1e150 {
        (a * a + b * b + c * c).sqrt()
    } else {
        a.hypot(b).hypot(c)
    }
}

/// The reflector of order `nr` (2 or 3) of the double-shift sweep, in place: on entry `v`
/// holds `(α, x)` (with `v[2]` ignored for `nr = 2`), on exit `v = (β, v₂, v₃)`, the
/// reflector being `I − τ (1, v₂, v₃)(1, v₂, v₃)ᵀ`; returns `τ` (0 when `x` is zero and
/// `v` is left as it was). The same reflector as [`reflector`], with one division: with
/// `r = 1/(β(α − β))`, `τ = (β − α)/β = −(α − β)² r` and `1/(α − β) = β r` (this shortens
/// the sweep's serial dependency chain), unless `β(α − β)` or `(α − β)²` would over- or
/// underflow.
#[inline(always)]
pub(crate) fn reflector3(v: &mut [f64; 3], nr: usize) -> f64 {
    let alpha = v[0];
    let x2 = if nr == 3 { v[2] } else { 0.0 };
    if v[1] == 0.0 && x2 == 0.0 {
        return 0.0;
    }
    let beta = -sign(norm3(alpha, v[1], x2), alpha);
    let amb = alpha - beta;
    let (tau, sc) = if (beta * amb).is_normal() && (amb * amb).is_normal() {
        let r = 1.0 / (beta * amb);
        (-(amb * amb) * r, beta * r)
    } else {
        // |β| beyond about 1e±154: the products would over- or underflow
        ((beta - alpha) / beta, 1.0 / amb)
    };
    v[1] *= sc;
    if nr == 3 {
        v[2] *= sc;
    }
    v[0] = beta;
    tau
}

/// Applies the order-3 reflector `I − τ v vᵀ`, `v = (1, v2, v3)`, to `(a0, a1, a2)`, with
/// `(t1, t2, t3) = τ v`: the update of one row or column in the double-shift sweep.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn reflect3(
    a0: &mut f64,
    a1: &mut f64,
    a2: &mut f64,
    v2: f64,
    v3: f64,
    t1: f64,
    t2: f64,
    t3: f64,
) {
    let sum = v3.mul_add(*a2, v2.mul_add(*a1, *a0));
    *a0 = (-sum).mul_add(t1, *a0);
    *a1 = (-sum).mul_add(t2, *a1);
    *a2 = (-sum).mul_add(t3, *a2);
}

/// Applies the order-2 reflector `I − τ v vᵀ`, `v = (1, v2)`, to `(a0, a1)`, with
/// `(t1, t2) = τ v`.
#[inline(always)]
pub(crate) fn reflect2(a0: &mut f64, a1: &mut f64, v2: f64, t1: f64, t2: f64) {
    let sum = v2.mul_add(*a1, *a0);
    *a0 = (-sum).mul_add(t1, *a0);
    *a1 = (-sum).mul_add(t2, *a1);
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, DVector};

    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }

    /// `I − τ v vᵀ` as a matrix.
    fn matrix(v: &[f64], tau: f64) -> DMatrix<f64> {
        let v = DVector::from_column_slice(v);
        DMatrix::identity(v.len(), v.len()) - &v * v.transpose() * tau
    }

    #[test]
    fn reflector_maps_the_column_to_beta_e1_and_is_orthogonal() {
        let mut s = 5u64;
        for m in 2..=9 {
            for scale in [1e-200, 1.0, 1e200] {
                let col: Vec<f64> = (0..m).map(|_| lcg(&mut s) * scale).collect();
                let mut v = vec![0.0; m];
                let (beta, tau) = reflector(col[0], &col[1..], &mut v).unwrap();
                let p = matrix(&v, tau);
                // orthogonal and symmetric: Pᵀ P = I
                let err = (p.transpose() * &p - DMatrix::identity(m, m)).norm();
                assert!(err < 1e-15 * m as f64, "m = {m}: ‖PᵀP − I‖ = {err:e}");
                // P (α, x) = (β, 0), |β| = ‖(α, x)‖ (relative to the column's size)
                // (the norm computed on the unscaled column: its squares would underflow)
                let y = &p * DVector::from_column_slice(&col);
                let norm = DVector::from_iterator(m, col.iter().map(|v| v / scale)).norm() * scale;
                let tol = 4.0 * m as f64 * f64::EPSILON * norm;
                assert!((y[0] - beta).abs() <= tol, "m = {m}: {} vs {beta}", y[0]);
                assert!((y.rows(1, m - 1) / scale).norm() * scale <= tol);
                assert!((beta.abs() - norm).abs() <= tol);
                // the order-3 form gives the same reflector
                if m <= 3 {
                    let mut v3 = [col[0], col[1], if m == 3 { col[2] } else { 0.0 }];
                    let tau3 = reflector3(&mut v3, m);
                    // (the same up to rounding: the norms and τ are formed differently)
                    let close = |a: f64, b: f64| (a - b).abs() <= 16.0 * f64::EPSILON * b.abs();
                    assert!(close(tau3, tau), "m = {m}: τ {tau3} vs {tau}");
                    assert!(close(v3[0], beta), "m = {m}: β {} vs {beta}", v3[0]);
                    for i in 1..m {
                        assert!(close(v3[i], v[i]), "m = {m}: v {} vs {}", v3[i], v[i]);
                    }
                }
            }
        }
        // a zero x is no reflection at all
        assert_eq!(reflector(3.0, &[0.0, 0.0], &mut [0.0; 3]), None);
        assert_eq!(reflector3(&mut [3.0, 0.0, 0.0], 3), 0.0);
    }

    #[test]
    fn applications_match_the_matrix_products() {
        let mut s = 17u64;
        let n = 7;
        let a = DMatrix::from_fn(n, n, |_, _| lcg(&mut s));
        let col: Vec<f64> = (0..4).map(|_| lcg(&mut s)).collect();
        let mut v = vec![0.0; 4];
        let (_, tau) = reflector(col[0], &col[1..], &mut v).unwrap();
        // embed P in rows/columns 2..6
        let mut p = DMatrix::identity(n, n);
        p.view_mut((2, 2), (4, 4)).copy_from(&matrix(&v, tau));
        let mut left = a.clone();
        apply_left(left.as_mut_slice(), n, 2, 0..n, &v, tau);
        assert!((&left - &p * &a).norm() < 1e-15 * a.norm());
        let mut right = a.clone();
        let mut w = vec![0.0; n];
        apply_right(right.as_mut_slice(), n, 2, &v, tau, &mut w);
        assert!((&right - &a * &p).norm() < 1e-15 * a.norm());
        // the order-3 and order-2 updates
        let mut v3 = [col[0], col[1], col[2]];
        let tau3 = reflector3(&mut v3, 3);
        let p3 = matrix(&[1.0, v3[1], v3[2]], tau3);
        let x = [0.3, -1.2, 2.5];
        let (mut a0, mut a1, mut a2) = (x[0], x[1], x[2]);
        reflect3(
            &mut a0,
            &mut a1,
            &mut a2,
            v3[1],
            v3[2],
            tau3,
            tau3 * v3[1],
            tau3 * v3[2],
        );
        let want = &p3 * DVector::from_column_slice(&x);
        assert!((DVector::from_vec(vec![a0, a1, a2]) - want).norm() < 1e-15 * 3.0);
        let mut v2 = [col[0], col[1], 0.0];
        let tau2 = reflector3(&mut v2, 2);
        let p2 = matrix(&[1.0, v2[1]], tau2);
        let (mut a0, mut a1) = (x[0], x[1]);
        reflect2(&mut a0, &mut a1, v2[1], tau2, tau2 * v2[1]);
        let want = &p2 * DVector::from_column_slice(&x[..2]);
        assert!((DVector::from_vec(vec![a0, a1]) - want).norm() < 1e-15 * 3.0);
    }
}
