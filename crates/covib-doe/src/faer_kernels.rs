//! Every faer kernel the crate calls, behind one door: each entry runs the kernel
//! sequentially (`Par::Seq`, so the bits do not depend on the thread count) and then
//! clears the vector registers' upper halves ([`clear_upper_state`], see
//! `simd_state.rs` for why). No other module names `faer::linalg`, which the test
//! below checks on the crate's source, so a new faer call cannot miss the clearing.
//! faer's element-wise operations (`Mat` addition, `copy_from`, `from_fn`) are plain
//! loops compiled for the build target, without run-time dispatch to AVX-512, and need
//! no wrapper.

use crate::simd_state::clear_upper_state;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::linalg::matmul;
use faer::linalg::qr::no_pivoting::{factor, solve};
use faer::{Accum, Mat, MatMut, MatRef, Par};

/// Runs `f`, then clears the upper register state.
fn guarded<R>(f: impl FnOnce() -> R) -> R {
    let r = f();
    clear_upper_state();
    r
}

/// `dst (+)= lhs · rhs` (`accum` chooses replace or add).
pub(crate) fn matmul(
    dst: MatMut<'_, f64>,
    accum: Accum,
    lhs: MatRef<'_, f64>,
    rhs: MatRef<'_, f64>,
) {
    guarded(|| matmul::matmul(dst, accum, lhs, rhs, 1.0, Par::Seq));
}

/// Cholesky factor `L` of the symmetric positive definite `a` (lower half read), in
/// place, without regularization; `false` if a pivot is not positive.
pub(crate) fn cholesky_in_place(a: MatMut<'_, f64>) -> bool {
    let p = a.nrows();
    guarded(|| {
        let req = llt::factor::cholesky_in_place_scratch::<f64>(p, Par::Seq, Default::default());
        let mut mem = MemBuffer::new(req);
        let reg = llt::factor::LltRegularization {
            dynamic_regularization_delta: 0.0,
            dynamic_regularization_epsilon: 0.0,
        };
        llt::factor::cholesky_in_place(
            a,
            reg,
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        )
        .is_ok()
    })
}

/// Solves `L Lᵀ z = rhs` in place, `l` from [`cholesky_in_place`].
pub(crate) fn llt_solve_in_place(l: MatRef<'_, f64>, rhs: MatMut<'_, f64>) {
    let (p, k) = (l.nrows(), rhs.ncols());
    guarded(|| {
        let mut mem = MemBuffer::new(llt::solve::solve_in_place_scratch::<f64>(p, k, Par::Seq));
        llt::solve::solve_in_place(l, rhs, Par::Seq, MemStack::new(&mut mem));
    });
}

/// Householder QR of `a` (`m × p`, `m ≥ p`) in place: `R` in the upper triangle, the
/// reflectors below; returns their block coefficients for [`qr_lstsq_in_place`].
pub(crate) fn qr_in_place(a: MatMut<'_, f64>) -> Mat<f64> {
    let (m, p) = (a.nrows(), a.ncols());
    guarded(|| {
        let bs = factor::recommended_block_size::<f64>(m, p);
        let mut q_coeff = Mat::<f64>::zeros(bs, p.min(m));
        let req = factor::qr_in_place_scratch::<f64>(m, p, bs, Par::Seq, Default::default());
        let mut mem = MemBuffer::new(req);
        factor::qr_in_place(
            a,
            q_coeff.as_mut(),
            Par::Seq,
            MemStack::new(&mut mem),
            Default::default(),
        );
        q_coeff
    })
}

/// Least-squares solution from a QR of [`qr_in_place`]: `rhs ← Qᵀ rhs`, then `R` solved
/// in its first `p` rows.
pub(crate) fn qr_lstsq_in_place(
    qr: MatRef<'_, f64>,
    q_coeff: MatRef<'_, f64>,
    rhs: MatMut<'_, f64>,
) {
    let (m, p, k) = (qr.nrows(), qr.ncols(), rhs.ncols());
    guarded(|| {
        let req = solve::solve_lstsq_in_place_scratch::<f64>(m, p, q_coeff.nrows(), k, Par::Seq);
        let mut mem = MemBuffer::new(req);
        solve::solve_lstsq_in_place(qr, q_coeff, qr, rhs, Par::Seq, MemStack::new(&mut mem));
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No other source file of the crate calls faer's kernels directly.
    #[test]
    fn faer_kernels_are_only_called_from_here() {
        fn visit(dir: &std::path::Path, out: &mut Vec<std::path::PathBuf>) {
            for e in std::fs::read_dir(dir).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    visit(&p, out);
                } else if p.extension().is_some_and(|x| x == "rs") {
                    out.push(p);
                }
            }
        }
        let src = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
        let mut files = Vec::new();
        visit(&src, &mut files);
        assert!(files.len() > 10, "found the sources");
        for f in files {
            if f.ends_with("faer_kernels.rs") {
                continue;
            }
            let text = std::fs::read_to_string(&f).unwrap();
            for needle in [
                "faer::linalg",
                "linalg::matmul",
                "linalg::cholesky",
                "linalg::qr",
            ] {
                assert!(!text.contains(needle), "{} names {needle}", f.display());
            }
        }
    }

    /// The wrappers compute what they say: a least-squares fit by QR and by Cholesky of
    /// the normal equations agree on a small full-rank problem with a known solution.
    #[test]
    fn wrappers_solve_a_small_problem() {
        // A = [1 0; 1 1; 1 2], y = 1 + 2t exactly: b = (1, 2).
        let a = Mat::<f64>::from_fn(3, 2, |i, j| if j == 0 { 1.0 } else { i as f64 });
        let y = Mat::<f64>::from_fn(3, 1, |i, _| 1.0 + 2.0 * i as f64);
        let mut g = Mat::<f64>::zeros(2, 2);
        matmul(g.as_mut(), Accum::Replace, a.transpose(), a.as_ref());
        let mut rhs = Mat::<f64>::zeros(2, 1);
        matmul(rhs.as_mut(), Accum::Replace, a.transpose(), y.as_ref());
        assert!(cholesky_in_place(g.as_mut()));
        llt_solve_in_place(g.as_ref(), rhs.as_mut());
        assert!((rhs[(0, 0)] - 1.0).abs() < 1e-14 && (rhs[(1, 0)] - 2.0).abs() < 1e-14);
        let mut qr = a.clone();
        let qc = qr_in_place(qr.as_mut());
        let mut z = y.clone();
        qr_lstsq_in_place(qr.as_ref(), qc.as_ref(), z.as_mut());
        assert!((z[(0, 0)] - 1.0).abs() < 1e-14 && (z[(1, 0)] - 2.0).abs() < 1e-14);
        // Not positive definite.
        let mut bad = Mat::<f64>::from_fn(2, 2, |i, j| if i == j { -1.0 } else { 0.0 });
        assert!(!cholesky_in_place(bad.as_mut()));
    }
}
