//! Least squares for the quadratic surface without storing the regression matrix: the
//! normal equations `AᵀA b = Aᵀy` by Cholesky with iterative refinement on the residual
//! (corrected semi-normal equations), `A` formed in row blocks; Householder QR of the
//! whole matrix, in place, when `AᵀA` is numerically singular or the corrections do not
//! settle.

use crate::basis::{n_quadratic_terms, quadratic_features, scale_to_unit};
use crate::error::{DoeError, Result};
use crate::faer_kernels;
use crate::interval::Interval;
use faer::{Accum, Mat, MatRef};
use rayon::prelude::*;

/// The regression rows of a subset of the samples.
pub(crate) struct Rows<'a> {
    pub(crate) x: &'a [f64],
    pub(crate) bounds: &'a [Interval],
    pub(crate) idx: &'a [usize],
}

impl Rows<'_> {
    /// Writes the regressors of rows `range` into `out` (row-major, `len × p`), in
    /// parallel over rows (each row is computed alone, so the values do not depend on
    /// the thread count).
    fn fill(&self, range: std::ops::Range<usize>, out: &mut [f64]) {
        let d = self.bounds.len();
        let p = n_quadratic_terms(d);
        out.par_chunks_mut(p).zip(&self.idx[range]).for_each_init(
            || vec![0.0; d],
            |u, (row, &i)| {
                scale_to_unit(&self.x[i * d..(i + 1) * d], self.bounds, u);
                quadratic_features(u, row);
            },
        );
    }
}

/// Rows per block of the regression matrix in [`solve_normal_refined`].
const ROW_BLOCK: usize = 1024;
/// Columns per parallel work item of the `AᵀA` product.
const COL_BLOCK: usize = 128;

/// `Aᵀv` accumulated block by block over rows (fixed blocks, fixed order).
fn at_times(rows: &Rows, v: &[f64], buf: &mut [f64], p: usize) -> Vec<f64> {
    let m = rows.idx.len();
    let mut out = Mat::<f64>::zeros(p, 1);
    for r0 in (0..m).step_by(ROW_BLOCK) {
        let r1 = (r0 + ROW_BLOCK).min(m);
        let blk = &mut buf[..(r1 - r0) * p];
        rows.fill(r0..r1, blk);
        let a = MatRef::from_row_major_slice(blk, r1 - r0, p);
        let vb = MatRef::from_column_major_slice(&v[r0..r1], r1 - r0, 1);
        faer_kernels::matmul(out.as_mut(), Accum::Add, a.transpose(), vb);
    }
    (0..p).map(|k| out[(k, 0)]).collect()
}

/// `y − A b` over the rows.
fn residual(rows: &Rows, y: &[f64], b: &[f64], buf: &mut [f64], p: usize) -> Vec<f64> {
    let m = rows.idx.len();
    let mut r = y.to_vec();
    for r0 in (0..m).step_by(ROW_BLOCK) {
        let r1 = (r0 + ROW_BLOCK).min(m);
        let blk = &mut buf[..(r1 - r0) * p];
        rows.fill(r0..r1, blk);
        for (ri, arow) in r[r0..r1].iter_mut().zip(blk.chunks_exact(p)) {
            *ri -= arow.iter().zip(b).map(|(a, c)| a * c).sum::<f64>();
        }
    }
    r
}

/// Least squares by the normal equations `AᵀA b = Aᵀy` (Cholesky) with iterative
/// refinement on the least-squares residual, `b ← b + (AᵀA)⁻¹ Aᵀ(y − A b)`, the
/// corrected semi-normal equations of Björck ("Stability analysis of the method of
/// seminormal equations", Linear Algebra Appl. 88/89, 1987): with a few corrections
/// the accuracy is that of a QR solution unless `A` is ill-conditioned. `A` is never
/// stored: it is formed in blocks of [`ROW_BLOCK`] rows, and `AᵀA` (lower half) is
/// accumulated with the blocks in a fixed order, parallel over fixed column blocks,
/// so the result does not depend on the thread count. Returns `None` (the caller then
/// uses Householder QR) if a Cholesky pivot is below `max(m, p)·ε·max_j (AᵀA)_jj`
/// (`cond(A)` beyond about `1/√(mε)`) or the corrections do not settle below
/// [`SETTLED`] in [`MAX_CORRECTIONS`] steps.
pub(crate) fn solve_normal_refined(rows: &Rows, y: &[f64]) -> Option<Vec<f64>> {
    let p = n_quadratic_terms(rows.bounds.len());
    let m = rows.idx.len();
    let mut buf = vec![0.0; ROW_BLOCK.min(m) * p];
    // Lower half of AᵀA by column blocks: block c holds rows c0.. of columns c0..c1.
    let starts: Vec<usize> = (0..p).step_by(COL_BLOCK).collect();
    let mut gblocks: Vec<Mat<f64>> = starts
        .iter()
        .map(|&c0| Mat::zeros(p - c0, (c0 + COL_BLOCK).min(p) - c0))
        .collect();
    for r0 in (0..m).step_by(ROW_BLOCK) {
        let r1 = (r0 + ROW_BLOCK).min(m);
        let blk = &mut buf[..(r1 - r0) * p];
        rows.fill(r0..r1, blk);
        let a = MatRef::from_row_major_slice(blk, r1 - r0, p);
        gblocks.par_iter_mut().zip(&starts).for_each(|(g, &c0)| {
            let c1 = c0 + g.ncols();
            faer_kernels::matmul(
                g.as_mut(),
                Accum::Add,
                a.get(.., c0..).transpose(),
                a.get(.., c0..c1),
            );
        });
    }
    let mut l = Mat::<f64>::zeros(p, p);
    for (g, &c0) in gblocks.iter().zip(&starts) {
        l.as_mut()
            .get_mut(c0.., c0..c0 + g.ncols())
            .copy_from(g.as_ref());
    }
    drop(gblocks);
    let dmax = (0..p).map(|k| l[(k, k)]).fold(0.0, f64::max);
    let tol = (m.max(p) as f64) * f64::EPSILON * dmax;
    if !faer_kernels::cholesky_in_place(l.as_mut()) {
        return None;
    }
    if (0..p).any(|k| {
        let l2 = l[(k, k)] * l[(k, k)];
        l2 <= tol || l2.is_nan()
    }) {
        return None;
    }
    let solve = |rhs: Vec<f64>| {
        let mut r = Mat::<f64>::from_fn(p, 1, |k, _| rhs[k]);
        faer_kernels::llt_solve_in_place(l.as_ref(), r.as_mut());
        (0..p).map(|k| r[(k, 0)]).collect::<Vec<f64>>()
    };
    let mut b = solve(at_times(rows, y, &mut buf, p));
    // Corrections shrink by about cond(A)²·ε per step until they reach the rounding
    // floor of the residual; stop there (or at ε) and give up only if they stay large.
    let mut prev = f64::INFINITY;
    for _ in 0..MAX_CORRECTIONS {
        let r = residual(rows, y, &b, &mut buf, p);
        let delta = solve(at_times(rows, &r, &mut buf, p));
        let bmax = b.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        let dmax = delta.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        if !dmax.is_finite() {
            return None;
        }
        b.iter_mut().zip(&delta).for_each(|(bi, di)| *bi += di);
        let settled = dmax <= 8.0 * f64::EPSILON * bmax || dmax > 0.5 * prev;
        if settled && dmax <= SETTLED * bmax {
            return Some(b);
        }
        prev = dmax;
    }
    None
}

/// Most corrections tried before falling back to Householder QR.
const MAX_CORRECTIONS: usize = 5;
/// Largest accepted final correction, relative to the largest coefficient.
const SETTLED: f64 = 1e-10;

/// Least squares by Householder QR of the whole `m × p` regression matrix, in place
/// (`8·m·p` bytes), then `Qᵀy` and back substitution. A pivot
/// `|R_kk| ≤ max(m, p)·ε·max_j |R_jj|` is reported as rank deficiency.
pub(crate) fn solve_householder(rows: &Rows, y: &[f64]) -> Result<Vec<f64>> {
    let p = n_quadratic_terms(rows.bounds.len());
    let m = rows.idx.len();
    // Column-major regression matrix, filled block by block through a row-major buffer.
    let mut a = Mat::<f64>::zeros(m, p);
    let mut buf = vec![0.0; ROW_BLOCK.min(m) * p];
    for r0 in (0..m).step_by(ROW_BLOCK) {
        let r1 = (r0 + ROW_BLOCK).min(m);
        let blk = &mut buf[..(r1 - r0) * p];
        rows.fill(r0..r1, blk);
        a.as_mut()
            .get_mut(r0..r1, ..)
            .copy_from(MatRef::from_row_major_slice(blk, r1 - r0, p));
    }
    drop(buf);
    // Sequential on purpose (as every faer call here): faer's parallel QR splits its
    // reductions by thread count, so with `Par::rayon(0)` the coefficients (and the
    // study's contributions.csv) would change in the last bits between machines with
    // different core counts.
    let mut rhs = Mat::<f64>::from_fn(m, 1, |i, _| y[i]);
    let q_coeff = faer_kernels::qr_in_place(a.as_mut());
    let rmax = (0..p).map(|k| a[(k, k)].abs()).fold(0.0, f64::max);
    let tol = (m.max(p) as f64) * f64::EPSILON * rmax;
    if let Some(k) = (0..p).find(|&k| a[(k, k)].abs() <= tol || a[(k, k)].is_nan()) {
        return Err(DoeError::RankDeficient {
            column: k,
            pivot: a[(k, k)].abs(),
            tolerance: tol,
            terms: p,
        });
    }
    faer_kernels::qr_lstsq_in_place(a.as_ref(), q_coeff.as_ref(), rhs.as_mut());
    Ok((0..p).map(|k| rhs[(k, 0)]).collect())
}
