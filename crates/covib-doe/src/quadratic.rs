//! The full quadratic response surface ([`crate::basis`]) fitted by least squares:
//! the normal equations by Cholesky with iterative refinement on the residual
//! (corrected semi-normal equations), the regression matrix formed in row blocks and
//! never stored; Householder QR of the whole matrix only when those are numerically
//! singular or do not settle. Fit quality on the fitted and on held-out samples.

use crate::basis::{n_quadratic_terms, product_index, quadratic_features, scale_to_unit};
use crate::contribution;
use crate::error::{DoeError, Result, check_finite};
use crate::faer_kernels;
use crate::interval::{Interval, check_bounds};
use crate::split;
use faer::{Accum, Mat, MatRef};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Options of [`fit_quadratic`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct QuadraticOptions {
    /// Fraction of the samples held out of the fit, in `[0, 1)` (choice: 0.2).
    pub holdout_fraction: f64,
    /// Seed of the random (ChaCha8) permutation choosing the held-out samples.
    pub seed: u64,
}

impl Default for QuadraticOptions {
    fn default() -> Self {
        Self {
            holdout_fraction: 0.2,
            seed: 0,
        }
    }
}

impl QuadraticOptions {
    /// Fit every sample, none held out (e.g. for the contributions).
    pub const ALL_SAMPLES: Self = Self {
        holdout_fraction: 0.0,
        seed: 0,
    };

    /// Hold out a seeded random `fraction` of the samples (e.g. 0.2 for the held-out
    /// error of an 80 % fit).
    pub fn holdout(fraction: f64, seed: u64) -> Self {
        Self {
            holdout_fraction: fraction,
            seed,
        }
    }

    /// Indices of the samples these options hold out of a fit to `n` samples (the first
    /// `round(holdout_fraction · n)` of a seeded ChaCha8 permutation), in that order;
    /// the others are fitted. Empty if the fraction is not in `[0, 1)`.
    pub fn held_out_indices(&self, n: usize) -> Vec<usize> {
        let h = self.holdout_fraction;
        if !(h.is_finite() && (0.0..1.0).contains(&h)) {
            return Vec::new();
        }
        let mut perm = split::permutation(n, self.seed);
        perm.truncate(split::count(h, n));
        perm
    }
}

/// Fit quality on the samples not used in the fit.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct HeldOut {
    /// Number of held-out samples.
    pub n: usize,
    /// Root-mean-square prediction error, in response units.
    pub rmse: f64,
    /// `1 − SSE/SST` on the held-out samples (SST about their own mean).
    pub r_squared: f64,
}

/// A fitted full quadratic model `ŷ = b_0 + Σ b_i u_i + Σ b_ii u_i² + Σ_{i<j} b_ij u_i u_j`
/// on `u_i = 2 (x_i − lo_i)/(hi_i − lo_i) − 1`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct QuadraticSurface {
    bounds: Vec<Interval>,
    coefficients: Vec<f64>,
    n_train: usize,
    r_squared: f64,
    rmse: f64,
    held_out: Option<HeldOut>,
}

/// Fits the full quadratic model to `n = y.len()` samples `x` (row-major `n × d`,
/// `d = bounds.len()`, original units) by least squares.
///
/// A seeded random `round(holdout_fraction · n)` samples are held out; the rest (at
/// least as many as there are terms) are fitted. Solver: the normal equations by
/// faer's Cholesky with iterative refinement on the least-squares residual
/// (corrected semi-normal equations, Björck 1987), the regression matrix formed in
/// blocks and never stored (memory `8·p²` bytes for `AᵀA` plus one block), the
/// product parallel but independent of the thread count. If `AᵀA` is numerically
/// singular or the corrections do not settle, the fit falls back to Householder QR
/// of the whole `n_train × p` matrix, in place (`8·n_train·p` bytes), where a pivot
/// `|R_kk| ≤ max(n_train, p)·ε·max_j |R_jj|` is reported as rank deficiency.
pub fn fit_quadratic(
    x: &[f64],
    y: &[f64],
    bounds: &[Interval],
    opts: &QuadraticOptions,
) -> Result<QuadraticSurface> {
    check_bounds(bounds)?;
    let d = bounds.len();
    let n = y.len();
    if x.len() != n * d {
        return Err(DoeError::SizeMismatch {
            what: "length of x (samples × variables, with one sample per response)",
            expected: n * d,
            got: x.len(),
        });
    }
    check_finite("x", x)?;
    check_finite("y", y)?;
    let h = opts.holdout_fraction;
    if !(h.is_finite() && (0.0..1.0).contains(&h)) {
        return Err(DoeError::InvalidParameter {
            name: "holdout_fraction",
            value: h,
            allowed: "in [0, 1)",
        });
    }
    let p = n_quadratic_terms(d);
    let perm = split::permutation(n, opts.seed);
    let n_hold = split::count(h, n);
    let (hold, train) = perm.split_at(n_hold);
    let m = train.len();
    if m < p {
        return Err(DoeError::TooFewSamples {
            what: "the quadratic fit (training samples ≥ number of terms)",
            needed: p,
            got: m,
        });
    }
    let scale = |i: usize, u: &mut [f64]| scale_to_unit(&x[i * d..(i + 1) * d], bounds, u);

    let ytr: Vec<f64> = train.iter().map(|&i| y[i]).collect();
    let mean = ytr.iter().sum::<f64>() / m as f64;
    let sst: f64 = ytr.iter().map(|v| (v - mean) * (v - mean)).sum();
    if sst == 0.0 {
        return Err(DoeError::ConstantColumn {
            what: "response",
            index: 0,
            value: mean,
        });
    }
    let rows = Rows {
        x,
        bounds,
        idx: train,
    };
    let coefficients = match solve_normal_refined(&rows, &ytr) {
        Some(b) => b,
        None => solve_householder(&rows, &ytr)?,
    };

    let mut row = vec![0.0; d];
    let mut surface = QuadraticSurface {
        bounds: bounds.to_vec(),
        coefficients,
        n_train: m,
        r_squared: f64::NAN,
        rmse: f64::NAN,
        held_out: None,
    };
    // Residuals recomputed from the coefficients (no stored matrix needed).
    let mut feat = vec![0.0; p];
    let mut sse_of = |idx: &[usize]| {
        idx.iter()
            .map(|&i| {
                scale(i, &mut row);
                let e = y[i] - surface.eval_scaled(&row, &mut feat);
                e * e
            })
            .sum::<f64>()
    };
    let sse = sse_of(train);
    let held = if hold.is_empty() {
        None
    } else {
        let sse_h = sse_of(hold);
        let mh = hold.iter().map(|&i| y[i]).sum::<f64>() / hold.len() as f64;
        let sst_h: f64 = hold.iter().map(|&i| (y[i] - mh) * (y[i] - mh)).sum();
        Some(HeldOut {
            n: hold.len(),
            rmse: (sse_h / hold.len() as f64).sqrt(),
            r_squared: 1.0 - sse_h / sst_h,
        })
    };
    surface.r_squared = 1.0 - sse / sst;
    surface.rmse = (sse / m as f64).sqrt();
    surface.held_out = held;
    Ok(surface)
}

/// The regression rows of a subset of the samples.
struct Rows<'a> {
    x: &'a [f64],
    bounds: &'a [Interval],
    idx: &'a [usize],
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
fn solve_normal_refined(rows: &Rows, y: &[f64]) -> Option<Vec<f64>> {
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
fn solve_householder(rows: &Rows, y: &[f64]) -> Result<Vec<f64>> {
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

impl QuadraticSurface {
    /// Number of variables `d`.
    pub fn n_vars(&self) -> usize {
        self.bounds.len()
    }

    /// The bounds used for scaling.
    pub fn bounds(&self) -> &[Interval] {
        &self.bounds
    }

    /// All coefficients, in the order of [`quadratic_features`].
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients
    }

    /// Intercept `b_0`.
    pub fn intercept(&self) -> f64 {
        self.coefficients[0]
    }

    /// Linear coefficient `b_i` (panics if `i ≥ d`).
    pub fn linear(&self, i: usize) -> f64 {
        assert!(i < self.n_vars(), "variable index {i} out of range");
        self.coefficients[1 + i]
    }

    /// Square coefficient `b_ii` (panics if `i ≥ d`).
    pub fn square(&self, i: usize) -> f64 {
        assert!(i < self.n_vars(), "variable index {i} out of range");
        self.coefficients[1 + self.n_vars() + i]
    }

    /// Product coefficient `b_ij`, symmetric in `i, j` (panics unless `i ≠ j < d`).
    pub fn product(&self, i: usize, j: usize) -> f64 {
        let d = self.n_vars();
        assert!(
            i != j && i < d && j < d,
            "product ({i}, {j}) needs i ≠ j < {d}"
        );
        self.coefficients[product_index(d, i, j)]
    }

    /// Number of samples fitted.
    pub fn n_train(&self) -> usize {
        self.n_train
    }

    /// Coefficient of determination `R² = 1 − SSE/SST` on the fitted samples.
    pub fn r_squared(&self) -> f64 {
        self.r_squared
    }

    /// Root-mean-square residual on the fitted samples.
    pub fn rmse(&self) -> f64 {
        self.rmse
    }

    /// Fit quality on the held-out samples (`None` if `holdout_fraction` rounded to 0).
    pub fn held_out(&self) -> Option<HeldOut> {
        self.held_out
    }

    /// Contributions `C_i` in percent (see [`contributions`](crate::contributions)).
    pub fn contributions(&self) -> Result<Vec<f64>> {
        contribution::contributions(self.n_vars(), &self.coefficients)
    }

    /// Ranks of the contributions (1 = largest).
    pub fn contribution_ranks(&self) -> Result<Vec<usize>> {
        Ok(contribution::ranks(&self.contributions()?))
    }

    /// Fit quality on any samples `x` (row-major `n × d`, original units) with responses
    /// `y`: RMSE and `R² = 1 − SSE/SST` (SST about their own mean). With the held-out
    /// samples of the fit ([`QuadraticOptions::held_out_indices`]) this is
    /// [`QuadraticSurface::held_out`]; with other data, e.g. the samples of another
    /// run, it is a validation of the surface there.
    pub fn score(&self, x: &[f64], y: &[f64]) -> Result<HeldOut> {
        let d = self.n_vars();
        if y.is_empty() || x.len() != y.len() * d {
            return Err(DoeError::SizeMismatch {
                what: "length of x (samples × variables, one sample per response, at least one)",
                expected: y.len().max(1) * d,
                got: x.len(),
            });
        }
        check_finite("x", x)?;
        check_finite("y", y)?;
        let (mut u, mut feat) = (vec![0.0; d], vec![0.0; self.coefficients.len()]);
        let sse: f64 = x
            .chunks_exact(d)
            .zip(y)
            .map(|(xi, &yi)| {
                scale_to_unit(xi, &self.bounds, &mut u);
                let e = yi - self.eval_scaled(&u, &mut feat);
                e * e
            })
            .sum();
        let n = y.len();
        let mean = y.iter().sum::<f64>() / n as f64;
        let sst: f64 = y.iter().map(|v| (v - mean) * (v - mean)).sum();
        Ok(HeldOut {
            n,
            rmse: (sse / n as f64).sqrt(),
            r_squared: 1.0 - sse / sst,
        })
    }

    /// Prediction at `x` in original units.
    pub fn predict(&self, x: &[f64]) -> Result<f64> {
        if x.len() != self.n_vars() {
            return Err(DoeError::SizeMismatch {
                what: "length of the point to predict at",
                expected: self.n_vars(),
                got: x.len(),
            });
        }
        check_finite("x", x)?;
        let mut u = vec![0.0; x.len()];
        scale_to_unit(x, &self.bounds, &mut u);
        let mut feat = vec![0.0; self.coefficients.len()];
        Ok(self.eval_scaled(&u, &mut feat))
    }

    fn eval_scaled(&self, u: &[f64], feat: &mut [f64]) -> f64 {
        quadratic_features(u, feat);
        feat.iter()
            .zip(&self.coefficients)
            .map(|(f, b)| f * b)
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lhs::latin_hypercube;
    use approx::assert_relative_eq;

    fn unit_bounds(d: usize) -> Vec<Interval> {
        (0..d)
            .map(|i| Interval::new(-1.0 - i as f64, 2.0 + 0.5 * i as f64).unwrap())
            .collect()
    }

    #[test]
    fn product_index_matches_feature_layout() {
        let d = 5;
        let p = n_quadratic_terms(d);
        let s = QuadraticSurface {
            bounds: unit_bounds(d),
            coefficients: (0..p).map(|k| k as f64).collect(),
            n_train: 0,
            r_squared: 0.0,
            rmse: 0.0,
            held_out: None,
        };
        let mut k = 1 + 2 * d;
        for i in 0..d {
            for j in i + 1..d {
                assert_eq!(s.product(i, j), k as f64);
                assert_eq!(s.product(j, i), k as f64);
                k += 1;
            }
        }
    }

    /// A noise-free quadratic in `u` is recovered to round-off, and the fit is exact
    /// on the held-out samples too.
    #[test]
    fn recovers_noise_free_quadratic() {
        let d = 6;
        let p = n_quadratic_terms(d);
        let truth: Vec<f64> = (0..p).map(|k| ((k * 7919) % 13) as f64 - 6.0).collect();
        let bounds = unit_bounds(d);
        let n = 200;
        let x = latin_hypercube(n, d, 5).unwrap().map_to(&bounds).unwrap();
        let mut feat = vec![0.0; p];
        let y: Vec<f64> = x
            .chunks_exact(d)
            .map(|xi| {
                let u: Vec<f64> = xi.iter().zip(&bounds).map(|(&v, b)| b.to_unit(v)).collect();
                quadratic_features(&u, &mut feat);
                feat.iter().zip(&truth).map(|(f, b)| f * b).sum()
            })
            .collect();
        let s = fit_quadratic(&x, &y, &bounds, &QuadraticOptions::default()).unwrap();
        assert_eq!(s.n_train(), 160);
        for (b, t) in s.coefficients().iter().zip(&truth) {
            assert!((b - t).abs() < 1e-10, "{b} vs {t}");
        }
        assert_relative_eq!(s.r_squared(), 1.0, epsilon = 1e-12);
        let h = s.held_out().unwrap();
        assert_eq!(h.n, 40);
        assert!(h.rmse < 1e-10);
        assert_relative_eq!(h.r_squared, 1.0, epsilon = 1e-12);
        // Prediction in original units reproduces the generating function.
        let x0: Vec<f64> = bounds.iter().map(|b| b.from_fraction(0.3)).collect();
        let u0 = vec![-0.4; d];
        quadratic_features(&u0, &mut feat);
        let y0: f64 = feat.iter().zip(&truth).map(|(f, b)| f * b).sum();
        assert_relative_eq!(s.predict(&x0).unwrap(), y0, epsilon = 1e-10);
    }

    /// Contributions of a designed function, by hand: in u-variables
    /// f = 1 + 3u1 + 3u2² + 4u1u3 − 2u2u3 (d = 3), so Σ|b| = 3+3+4+2 = 12 and
    /// C1 = (3 + ½·4)/12 = 5/12, C2 = (3 + ½·2)/12 = 4/12, C3 = ½(4 + 2)/12 = 3/12.
    #[test]
    fn contributions_of_designed_function() {
        let bounds = vec![
            Interval::new(0.0, 2.0).unwrap(),
            Interval::new(10.0, 30.0).unwrap(),
            Interval::new(-1.0, 1.0).unwrap(),
        ];
        let x = latin_hypercube(60, 3, 9).unwrap().map_to(&bounds).unwrap();
        let y: Vec<f64> = x
            .chunks_exact(3)
            .map(|r| {
                let (u1, u2, u3) = (r[0] - 1.0, (r[1] - 20.0) / 10.0, r[2]);
                1.0 + 3.0 * u1 + 3.0 * u2 * u2 + 4.0 * u1 * u3 - 2.0 * u2 * u3
            })
            .collect();
        let s = fit_quadratic(&x, &y, &bounds, &QuadraticOptions::default()).unwrap();
        let c = s.contributions().unwrap();
        assert_relative_eq!(c[0], 500.0 / 12.0, epsilon = 1e-9);
        assert_relative_eq!(c[1], 400.0 / 12.0, epsilon = 1e-9);
        assert_relative_eq!(c[2], 300.0 / 12.0, epsilon = 1e-9);
        assert_eq!(s.contribution_ranks().unwrap(), vec![1, 2, 3]);
        assert_relative_eq!(s.linear(0), 3.0, epsilon = 1e-10);
        assert_relative_eq!(s.square(1), 3.0, epsilon = 1e-10);
        assert_relative_eq!(s.product(2, 0), 4.0, epsilon = 1e-10);
        assert_relative_eq!(s.intercept(), 1.0, epsilon = 1e-10);
    }

    /// The refined normal equations and Householder QR (an independent algorithm) give
    /// the same coefficients on a noisy, non-quadratic response; and the fit is
    /// bit-identical with 1 and 3 threads.
    #[test]
    fn normal_equations_agree_with_householder_and_threads() {
        let d = 7;
        let bounds = unit_bounds(d);
        let n = 2300; // several row blocks
        let x = latin_hypercube(n, d, 21).unwrap().map_to(&bounds).unwrap();
        let y: Vec<f64> = x
            .chunks_exact(d)
            .enumerate()
            .map(|(k, r)| {
                r.iter().map(|v| v.sin()).sum::<f64>() * r[0].exp() + ((k * 37) % 11) as f64 * 1e-3
            })
            .collect();
        let idx: Vec<usize> = (0..n).collect();
        let rows = Rows {
            x: &x,
            bounds: &bounds,
            idx: &idx,
        };
        let bn = solve_normal_refined(&rows, &y).expect("well conditioned");
        let bq = solve_householder(&rows, &y).unwrap();
        let scale = bq.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        for (a, b) in bn.iter().zip(&bq) {
            assert!((a - b).abs() <= 1e-11 * scale, "{a} vs {b}");
        }
        let opts = QuadraticOptions::default();
        let run = |threads| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| fit_quadratic(&x, &y, &bounds, &opts).unwrap())
        };
        let (s1, s3) = (run(1), run(3));
        let bits = |s: &QuadraticSurface| {
            s.coefficients()
                .iter()
                .map(|v| v.to_bits())
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&s1), bits(&s3));
    }

    /// The study's two fits: all samples (for the contributions) and 80 % (for the
    /// held-out error). The held-out samples are named by the options, and scoring the
    /// 80 % fit on them reproduces its held-out figures bit for bit.
    #[test]
    fn fit_on_all_samples_and_on_eighty_percent() {
        let d = 3;
        let bounds = unit_bounds(d);
        let n = 250;
        let x = latin_hypercube(n, d, 8).unwrap().map_to(&bounds).unwrap();
        let y: Vec<f64> = x
            .chunks_exact(d)
            .map(|r| r[0].sin() * r[1] + r[2].exp())
            .collect();
        let all = fit_quadratic(&x, &y, &bounds, &QuadraticOptions::ALL_SAMPLES).unwrap();
        assert_eq!(all.n_train(), n);
        assert!(all.held_out().is_none());
        let opts = QuadraticOptions::holdout(0.2, 7);
        let part = fit_quadratic(&x, &y, &bounds, &opts).unwrap();
        assert_eq!(part.n_train(), 200);
        let idx = opts.held_out_indices(n);
        assert_eq!(idx.len(), 50);
        let xs: Vec<f64> = idx
            .iter()
            .flat_map(|&i| x[i * d..(i + 1) * d].to_vec())
            .collect();
        let ys: Vec<f64> = idx.iter().map(|&i| y[i]).collect();
        assert_eq!(part.score(&xs, &ys).unwrap(), part.held_out().unwrap());
        // Refitting exactly the other 200 samples gives the 80 % fit's coefficients
        // (up to rounding: the rows come in another order).
        let rest: Vec<usize> = (0..n).filter(|i| !idx.contains(i)).collect();
        let xr: Vec<f64> = rest
            .iter()
            .flat_map(|&i| x[i * d..(i + 1) * d].to_vec())
            .collect();
        let yr: Vec<f64> = rest.iter().map(|&i| y[i]).collect();
        let again = fit_quadratic(&xr, &yr, &bounds, &QuadraticOptions::ALL_SAMPLES).unwrap();
        for (a, b) in again.coefficients().iter().zip(part.coefficients()) {
            assert!((a - b).abs() < 1e-10 * (1.0 + b.abs()), "{a} vs {b}");
        }
        // Scoring the all-samples fit on its own data is its in-sample R².
        let own = all.score(&x, &y).unwrap();
        assert!((own.r_squared - all.r_squared()).abs() < 1e-12);
        assert!(matches!(
            all.score(&x[..5], &y),
            Err(DoeError::SizeMismatch { .. })
        ));
        assert!(
            QuadraticOptions::holdout(1.0, 0)
                .held_out_indices(n)
                .is_empty()
        );
    }

    #[test]
    fn noisy_fit_reports_imperfect_r_squared() {
        use rand::{Rng, SeedableRng};
        let d = 2;
        let bounds = unit_bounds(d);
        let x = latin_hypercube(300, d, 1).unwrap().map_to(&bounds).unwrap();
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(3);
        // Non-quadratic response: R² < 1 on both parts, but the fit is good.
        let y: Vec<f64> = x
            .chunks_exact(d)
            .map(|r| (r[0]).sin() + r[1] + 0.01 * (rng.random::<f64>() - 0.5))
            .collect();
        let s = fit_quadratic(&x, &y, &bounds, &QuadraticOptions::default()).unwrap();
        assert!(s.r_squared() < 1.0 && s.r_squared() > 0.9);
        let h = s.held_out().unwrap();
        assert!(h.r_squared < 1.0 && h.r_squared > 0.9);
        assert!(h.rmse > 0.0);
        let no_hold = QuadraticOptions {
            holdout_fraction: 0.0,
            seed: 0,
        };
        let s0 = fit_quadratic(&x, &y, &bounds, &no_hold).unwrap();
        assert_eq!(s0.n_train(), 300);
        assert!(s0.held_out().is_none());
    }

    #[test]
    fn errors() {
        let bounds = unit_bounds(2); // 6 terms
        let x = latin_hypercube(10, 2, 0).unwrap().map_to(&bounds).unwrap();
        let y: Vec<f64> = x.chunks_exact(2).map(|r| r[0] * r[1] + r[0]).collect();
        let opts = QuadraticOptions::default();
        // 10 samples, 2 held out → 8 ≥ 6 is fine; 7 samples → 6 − 1 = ... too few.
        assert!(fit_quadratic(&x, &y, &bounds, &opts).is_ok());
        assert!(matches!(
            fit_quadratic(&x[..10], &y[..5], &bounds, &opts),
            Err(DoeError::TooFewSamples {
                needed: 6,
                got: 4,
                ..
            })
        ));
        assert!(matches!(
            fit_quadratic(&x[..9], &y, &bounds, &opts),
            Err(DoeError::SizeMismatch {
                expected: 20,
                got: 9,
                ..
            })
        ));
        let mut xb = x.clone();
        xb[3] = f64::NAN;
        assert!(matches!(
            fit_quadratic(&xb, &y, &bounds, &opts),
            Err(DoeError::NonFinite {
                what: "x",
                index: 3,
                ..
            })
        ));
        let mut yb = y.clone();
        yb[1] = f64::INFINITY;
        assert!(matches!(
            fit_quadratic(&x, &yb, &bounds, &opts),
            Err(DoeError::NonFinite {
                what: "y",
                index: 1,
                ..
            })
        ));
        let zero = [bounds[0], Interval { lo: 1.0, hi: 1.0 }];
        assert!(matches!(
            fit_quadratic(&x, &y, &zero, &opts),
            Err(DoeError::InvalidBounds { index: 1, .. })
        ));
        let bad = QuadraticOptions {
            holdout_fraction: 1.0,
            seed: 0,
        };
        assert!(matches!(
            fit_quadratic(&x, &y, &bounds, &bad),
            Err(DoeError::InvalidParameter {
                name: "holdout_fraction",
                ..
            })
        ));
        assert!(matches!(
            fit_quadratic(&x, &[2.0; 10], &bounds, &opts),
            Err(DoeError::ConstantColumn {
                what: "response",
                ..
            })
        ));
        // Duplicated samples: 8 rows but only 4 distinct points → rank deficient.
        let xd: Vec<f64> = x[..8].iter().chain(&x[..8]).copied().collect();
        let yd: Vec<f64> = y[..4].iter().chain(&y[..4]).copied().collect();
        let all = QuadraticOptions {
            holdout_fraction: 0.0,
            seed: 0,
        };
        assert!(matches!(
            fit_quadratic(&xd, &yd, &bounds, &all),
            Err(DoeError::RankDeficient { terms: 6, .. })
        ));
        let s = fit_quadratic(&x, &y, &bounds, &opts).unwrap();
        assert!(matches!(
            s.predict(&[0.0]),
            Err(DoeError::SizeMismatch { .. })
        ));
        assert!(matches!(
            s.predict(&[0.0, f64::NAN]),
            Err(DoeError::NonFinite { .. })
        ));
    }
}
