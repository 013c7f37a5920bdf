//! The inspection matrix `H(D)` (paper eqs 27, 29): `Dᵀ H + H D + I = 0`, solved by
//! Bartels-Stewart on the real Schur form.
//!
//! Both paths first balance `D` by a diagonal power-of-two similarity, `D = S D' S⁻¹`
//! ([`balance`]); then `H' = S H S` solves `D'ᵀ H' + H' D' = −S²`, and with the real Schur
//! form `D' = U T Uᵀ`, `X = Uᵀ H' U` solves `Tᵀ X + X T = −Uᵀ S² U`, and
//! `H = S⁻¹ U X Uᵀ S⁻¹`. Balancing matters: state matrices in SI units are badly scaled
//! (velocity rows of size `k/m` ~ 1e4, identity rows of size 1), and without it the error of
//! `‖H‖₂` against an independent Kronecker solve reached 8e-8 on truck matrices inside the
//! study bounds; with it, 1e-13. The two paths share the quasi-triangular back
//! substitution of [`crate::bartels_stewart`]:
//! - the reference path [`inspection_matrix`] / [`inspection_norm`]: nalgebra's
//!   `Schur::try_new` (with an iteration cap), residual checked on `D` itself, `‖H‖₂` from
//!   nalgebra's capped symmetric eigen solver;
//! - the fast path [`LyapunovWorkspace`]: the matrix split into its exactly decoupled
//!   subsystems (connected components of the zero pattern; `H` is block diagonal in the
//!   same reordering, so `‖H‖₂` is the largest block norm), then for each block the crate's
//!   own small-matrix Schur kernel
//!   ([`crate::schur`], `U` accumulated), residual checked on the quasi-triangular
//!   equation, `‖H‖₂` by tridiagonalization and Laguerre's method; no allocation once
//!   the workspace has grown.

use nalgebra::{DMatrix, Schur, SymmetricEigen};
use num_complex::Complex64;

use crate::bartels_stewart;
use crate::dense;
use crate::error::{CouplingError, Result};
use crate::layout::check_finite;
use crate::schur;
use crate::symmetric;

/// Residual bound factor: a solve is accepted when
/// `‖Dᵀ H + H D + I‖_F ≤ RESIDUAL_FACTOR · n · ε · ‖D‖_F · ‖H‖_F`.
pub const RESIDUAL_FACTOR: f64 = 64.0;

/// The Hurwitz test of MODEL.md §2: every eigenvalue `s` must satisfy
/// `Re(s) < -√ε · max|s|`. Returns the offending eigenvalue (largest real part) otherwise.
pub(crate) fn check_hurwitz(eigs: impl Iterator<Item = Complex64>) -> Result<()> {
    let mut tracker = HurwitzTracker::new();
    eigs.for_each(|s| tracker.push(s));
    tracker.check()
}

/// Running maximum of `Re(s)` and `|s|` over the eigenvalues.
pub(crate) struct HurwitzTracker {
    worst: Complex64,
    max_abs: f64,
}

impl HurwitzTracker {
    pub(crate) fn new() -> Self {
        Self {
            worst: Complex64::new(f64::NEG_INFINITY, 0.0),
            max_abs: 0.0,
        }
    }

    pub(crate) fn push(&mut self, s: Complex64) {
        self.max_abs = self.max_abs.max(s.norm());
        if s.re.is_nan() || s.re > self.worst.re || (s.re == self.worst.re && s.im > self.worst.im)
        {
            self.worst = s;
        }
    }

    pub(crate) fn check(&self) -> Result<()> {
        let (worst, max_abs) = (self.worst, self.max_abs);
        let margin = -f64::EPSILON.sqrt() * max_abs;
        if worst.re.is_nan() || worst.re >= margin {
            return Err(CouplingError::NotHurwitz {
                eigenvalue: worst,
                margin,
            });
        }
        Ok(())
    }
}

/// Iteration cap handed to nalgebra's Schur and symmetric eigen solvers for an `n x n` matrix.
pub(crate) fn reference_iteration_cap(n: usize) -> usize {
    30 * n.max(10) * n.max(1)
}

fn check_square(d: &DMatrix<f64>) -> Result<usize> {
    if d.nrows() != d.ncols() || d.nrows() == 0 {
        return Err(CouplingError::NotSquare {
            rows: d.nrows(),
            cols: d.ncols(),
        });
    }
    check_finite("D", d)?;
    Ok(d.nrows())
}

pub(crate) fn residual_bound(n: usize, d_norm: f64, h_norm: f64) -> f64 {
    RESIDUAL_FACTOR * n as f64 * f64::EPSILON * d_norm * h_norm
}

/// Diagonal balancing `D' = S⁻¹ D S` with `S = diag(s)`, `s_i` powers of two (so exact),
/// equalizing row and column norms (the EISPACK `balanc` / LAPACK `dgebal` scaling loop,
/// without permutations). State matrices in SI units are badly balanced (velocity rows of
/// size `k/m`, identity rows of size 1); balancing keeps the Schur form's rounding errors
/// relative to each entry's scale.
pub(crate) fn balance(d: &mut DMatrix<f64>) -> Vec<f64> {
    let n = d.nrows();
    let mut s = vec![1.0; n];
    balance_slice(d.as_mut_slice(), n, &mut s);
    s
}

crate::simd::dispatch! {
    /// [`balance`] on a column-major `n x n` slice; the scale factors go to `s`.
    pub(crate) fn balance_slice(d: &mut [f64], n: usize, s: &mut [f64]) = balance_slice_impl;
}

/// The body of [`balance_slice`].
#[inline(always)]
fn balance_slice_impl(d: &mut [f64], n: usize, s: &mut [f64]) {
    const RADIX: f64 = 2.0;
    s[..n].fill(1.0);
    for _ in 0..100 {
        let mut changed = false;
        for i in 0..n {
            let (mut c, mut r) = (0.0, 0.0);
            for j in 0..n {
                if j != i {
                    c += d[i * n + j].abs();
                    r += d[j * n + i].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let total = c + r;
            let mut f = 1.0;
            let mut g = r / RADIX;
            while c < g {
                f *= RADIX;
                c *= RADIX * RADIX;
            }
            g = r * RADIX;
            while c >= g {
                f /= RADIX;
                c /= RADIX * RADIX;
            }
            if (c + r) / f < 0.95 * total {
                changed = true;
                s[i] *= f;
                for j in 0..n {
                    d[j * n + i] /= f;
                    d[i * n + j] *= f;
                }
            }
        }
        if !changed {
            break;
        }
    }
}

pub(crate) fn inspection_matrix_capped(d: &DMatrix<f64>, max_niter: usize) -> Result<DMatrix<f64>> {
    let n = check_square(d)?;
    // D = S D' S⁻¹ with D' balanced; then H' = S H S solves D'ᵀH' + H'D' = -S², and with
    // D' = U T Uᵀ, X = Uᵀ H' U solves Tᵀ X + X T = -Uᵀ S² U.
    let mut db = d.clone();
    let s = balance(&mut db);
    let schur =
        Schur::try_new(db, f64::EPSILON, max_niter).ok_or(CouplingError::NoConvergence {
            what: "real Schur form",
            n,
            max_iterations: max_niter,
        })?;
    let (u, mut t) = schur.unpack();
    // nalgebra leaves round-off below the subdiagonal untouched in places: clear it.
    for j in 0..n {
        for i in j + 2..n {
            t[(i, j)] = 0.0;
        }
    }
    if !bartels_stewart::is_quasi_triangular(t.as_slice(), n) {
        return Err(CouplingError::NoConvergence {
            what: "real Schur form",
            n,
            max_iterations: max_niter,
        });
    }
    let mut eigs = Vec::with_capacity(n);
    bartels_stewart::for_each_eigenvalue(t.as_slice(), n, |s| eigs.push(s));
    check_hurwitz(eigs.into_iter())?;
    let minus_s2 = nalgebra::DVector::from_iterator(n, s.iter().map(|v| -v * v));
    let c = u.transpose() * DMatrix::from_diagonal(&minus_s2) * &u;
    let c = (&c + c.transpose()) * 0.5;
    let mut x = DMatrix::<f64>::zeros(n, n);
    let mut tt = vec![0.0; n * n];
    bartels_stewart::solve_with_rhs(t.as_slice(), n, c.as_slice(), x.as_mut_slice(), &mut tt);
    let hp = &u * x * u.transpose();
    let mut h = DMatrix::from_fn(n, n, |i, j| hp[(i, j)] / (s[i] * s[j]));
    let ht = h.transpose();
    h = (h + ht) * 0.5;
    let mut r = d.transpose() * &h + &h * d;
    for i in 0..n {
        r[(i, i)] += 1.0;
    }
    let residual = r.norm();
    let bound = residual_bound(n, d.norm(), h.norm());
    check_residual(residual, bound)?;
    Ok(h)
}

pub(crate) fn check_residual(residual: f64, bound: f64) -> Result<()> {
    if residual.is_nan() || residual > bound {
        return Err(CouplingError::LyapunovResidual { residual, bound });
    }
    Ok(())
}

/// The inspection matrix `H(D) = ∫₀^∞ exp(Dᵀt) exp(Dt) dt` (eq 27), the symmetric positive
/// definite solution of `Dᵀ H + H D + I = 0` (eq 29), by Bartels-Stewart on nalgebra's real
/// Schur form. This is the reference path.
///
/// # Errors
/// [`CouplingError::NotSquare`] for a non-square or empty `d`, [`CouplingError::NonFinite`],
/// [`CouplingError::NoConvergence`] if the Schur iteration hits its cap,
/// [`CouplingError::NotHurwitz`] (naming the eigenvalue with the largest real part) unless
/// `max Re(s) < -√ε·max|s|`, and [`CouplingError::LyapunovResidual`] if
/// `‖DᵀH + HD + I‖_F > 64·n·ε·‖D‖_F·‖H‖_F`.
pub fn inspection_matrix(d: &DMatrix<f64>) -> Result<DMatrix<f64>> {
    inspection_matrix_capped(d, reference_iteration_cap(d.nrows()))
}

/// `‖H‖₂`, the largest eigenvalue of the SPD matrix `h` (nalgebra's symmetric eigen solver,
/// capped). `h` must be square and non-empty.
///
/// # Errors
/// [`CouplingError::NotSquare`], [`CouplingError::NonFinite`], or
/// [`CouplingError::NoConvergence`].
pub fn spectral_norm_spd(h: &DMatrix<f64>) -> Result<f64> {
    let n = check_square(h)?;
    let cap = reference_iteration_cap(n);
    let eig = SymmetricEigen::try_new(h.clone(), f64::EPSILON, cap).ok_or(
        CouplingError::NoConvergence {
            what: "symmetric eigenvalues",
            n,
            max_iterations: cap,
        },
    )?;
    Ok(eig
        .eigenvalues
        .iter()
        .fold(f64::NEG_INFINITY, |m, &v| m.max(v)))
}

/// `‖H(D)‖₂` by the reference path: [`inspection_matrix`] then [`spectral_norm_spd`].
///
/// # Errors
/// As [`inspection_matrix`].
pub fn inspection_norm(d: &DMatrix<f64>) -> Result<f64> {
    spectral_norm_spd(&inspection_matrix(d)?)
}

/// Reusable buffers for the fast `‖H(D)‖₂`: decoupled components, balancing, own Schur
/// kernel, Bartels-Stewart on `T`, `H = S⁻¹ U X Uᵀ S⁻¹` and its largest eigenvalue (see the
/// module docs).
#[derive(Debug, Clone, Default)]
pub struct LyapunovWorkspace {
    /// Schur forms `T` of all components, packed one after the other.
    t: Vec<f64>,
    /// Schur vectors `U` of all components, packed as `t`.
    q: Vec<f64>,
    /// Scale factors of all components (in `order`).
    s: Vec<f64>,
    x: Vec<f64>,
    wm: Vec<f64>,
    g: Vec<f64>,
    v: Vec<f64>,
    w: Vec<f64>,
    d: Vec<f64>,
    e: Vec<f64>,
    /// Union-find parents over the positions of the index set.
    parent: Vec<usize>,
    /// Members of the components (indices into the source matrix), component after component.
    order: Vec<usize>,
    /// Start of each component in `order`, and the end of the last.
    bounds: Vec<usize>,
    /// `‖T‖_F` of each balanced component.
    t_norm: Vec<f64>,
    /// `Tᵀ X` for the residual.
    p: Vec<f64>,
    idx: Vec<usize>,
}

/// Root of `i` in the union-find forest `parent`, halving the path on the way.
fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

impl LyapunovWorkspace {
    /// An empty workspace; it grows to the largest size asked for and then stays.
    pub fn new() -> Self {
        Self::default()
    }

    fn grow(&mut self, n: usize) {
        if self.t.len() < n * n {
            for b in [
                &mut self.t,
                &mut self.q,
                &mut self.x,
                &mut self.wm,
                &mut self.g,
                &mut self.p,
            ] {
                b.resize(n * n, 0.0);
            }
        }
        if self.v.len() < n {
            for b in [
                &mut self.v,
                &mut self.w,
                &mut self.d,
                &mut self.e,
                &mut self.s,
                &mut self.t_norm,
            ] {
                b.resize(n, 0.0);
            }
        }
    }

    /// Splits the index set `idx` into the connected components of the zero pattern of the
    /// principal submatrix (states `i`, `j` are joined when `D[i, j] ≠ 0` or `D[j, i] ≠ 0`):
    /// members to `order` (ascending within a component, components by their first
    /// member), component starts to `bounds`.
    fn split(&mut self, src: &[f64], ld: usize, idx: &[usize]) {
        let n = idx.len();
        let parent = &mut self.parent;
        parent.clear();
        parent.extend(0..n);
        for (jj, &j) in idx.iter().enumerate() {
            for (ii, &i) in idx.iter().enumerate().skip(jj + 1) {
                if src[j * ld + i] != 0.0 || src[i * ld + j] != 0.0 {
                    let (a, b) = (find(parent, ii), find(parent, jj));
                    // the smaller position becomes the root: roots are first members
                    if a != b {
                        parent[a.max(b)] = a.min(b);
                    }
                }
            }
        }
        self.order.clear();
        self.bounds.clear();
        for root in 0..n {
            if find(parent, root) != root {
                continue;
            }
            self.bounds.push(self.order.len());
            for (ii, &i) in idx.iter().enumerate().skip(root) {
                if find(parent, ii) == root {
                    self.order.push(i);
                }
            }
        }
        self.bounds.push(self.order.len());
    }

    /// `‖H(D)‖₂` for `D` the principal submatrix of the column-major `src` (leading
    /// dimension `ld`) on the rows and columns `idx`, through the fast path.
    ///
    /// The states first split into the connected components of the zero pattern of `D`
    /// (exactly decoupled subsystems, such as the roll and the bounce-pitch motions of a
    /// vehicle that is symmetric left to right): after reordering, `D` is block diagonal,
    /// so is `H`, and `‖H‖₂` is the largest of the blocks' norms. Each block is balanced
    /// (`D = S D' S⁻¹`, see [`balance_slice`]) and brought to real Schur form by the own
    /// kernel, `D' = U T Uᵀ` with `U` accumulated; once the eigenvalues of all blocks
    /// passed the Hurwitz test (the margin taken over all of them, as for the whole
    /// matrix), each block solves `Tᵀ X + X T = −Uᵀ S² U` by Bartels-Stewart and forms
    /// `H = S⁻¹ U X Uᵀ S⁻¹`. The checks are those of [`inspection_matrix`], the residual
    /// being that of each quasi-triangular equation.
    ///
    /// The kernels run with AVX2 and FMA where the CPU has them, with the same results
    /// (see [`crate::simd`]).
    pub(crate) fn norm_of_submatrix(
        &mut self,
        src: &[f64],
        ld: usize,
        idx: &[usize],
        max_iter_per_deflation: usize,
    ) -> Result<f64> {
        let n = idx.len();
        if n == 0 {
            return Err(CouplingError::NotSquare { rows: 0, cols: 0 });
        }
        self.grow(n);
        self.split(src, ld, idx);
        let ncomp = self.bounds.len() - 1;
        // Schur forms of all components, and the Hurwitz test over all eigenvalues
        let mut tracker = HurwitzTracker::new();
        let mut off = 0;
        for c in 0..ncomp {
            let (b0, b1) = (self.bounds[c], self.bounds[c + 1]);
            let m = b1 - b0;
            let members = &self.order[b0..b1];
            let t = &mut self.t[off..off + m * m];
            for (jj, &j) in members.iter().enumerate() {
                for (ii, &i) in members.iter().enumerate() {
                    t[jj * m + ii] = src[j * ld + i];
                }
            }
            balance_slice(t, m, &mut self.s[b0..b1]);
            self.t_norm[c] = bartels_stewart::frobenius(t);
            let u = &mut self.q[off..off + m * m];
            u.fill(0.0);
            for i in 0..m {
                u[i * m + i] = 1.0;
            }
            schur::hessenberg(t, m, &mut self.v, &mut self.w, Some(&mut *u));
            if !schur::hqr(t, m, max_iter_per_deflation, Some(&mut *u)) {
                return Err(CouplingError::NoConvergence {
                    what: "real Schur form",
                    n: m,
                    max_iterations: max_iter_per_deflation,
                });
            }
            bartels_stewart::for_each_eigenvalue(t, m, |s| tracker.push(s));
            off += m * m;
        }
        tracker.check()?;
        let mut h_norm = 0.0_f64;
        let mut off = 0;
        for c in 0..ncomp {
            let (b0, b1) = (self.bounds[c], self.bounds[c + 1]);
            let m = b1 - b0;
            let mm = m * m;
            h_norm = h_norm.max(self.solve_component(off, m, b0, c)?);
            off += mm;
        }
        Ok(h_norm)
    }

    /// Bartels-Stewart and `‖H‖₂` for the component `c` of size `m`, whose Schur form starts
    /// at `off` in the packed buffers and whose scale factors start at `b0`.
    fn solve_component(&mut self, off: usize, m: usize, b0: usize, c: usize) -> Result<f64> {
        let mm = m * m;
        let (t, u, s) = (
            &self.t[off..off + mm],
            &self.q[off..off + mm],
            &self.s[b0..b0 + m],
        );
        // C = −(S U)ᵀ (S U) = −Wᵀ (Wᵀ)ᵀ with Wᵀ in wm
        let wm = &mut self.wm[..mm];
        for j in 0..m {
            for i in 0..m {
                wm[i * m + j] = s[i] * u[j * m + i];
            }
        }
        let g = &mut self.g[..mm];
        dense::gemm_nt(g, wm, wm, m, true);
        g.iter_mut().for_each(|v| *v = -*v);
        let x = &mut self.x[..mm];
        // Wᵀ is no longer needed: its storage holds Tᵀ during the solve
        bartels_stewart::solve_with_rhs(t, m, g, x, wm);
        // wm holds Tᵀ after the solve; the product Tᵀ X goes to p
        let residual = bartels_stewart::residual_tiled(wm, m, x, g, &mut self.p[..mm]);
        let bound = RESIDUAL_FACTOR
            * m as f64
            * f64::EPSILON
            * (self.t_norm[c] * bartels_stewart::frobenius(x) + bartels_stewart::frobenius(g));
        check_residual(residual, bound)?;
        // H = V X Vᵀ with V = S⁻¹ U (the scale factors are powers of two: 1/s is exact):
        // M = V Xᵀ (X is symmetric) into g, then the symmetric H = M Vᵀ into x
        for i in 0..m {
            let r = 1.0 / s[i];
            for j in 0..m {
                wm[j * m + i] = u[j * m + i] * r;
            }
        }
        dense::gemm_nt(g, wm, x, m, false);
        dense::gemm_nt(x, g, wm, m, true);
        Ok(symmetric::max_eigenvalue(
            x,
            m,
            &mut self.v,
            &mut self.w,
            &mut self.d,
            &mut self.e,
        ))
    }

    /// `‖H(D)‖₂` of a whole matrix through the fast path (own Schur kernel). Agrees with
    /// [`inspection_norm`] to about `1e-12` relative in the tests.
    ///
    /// # Errors
    /// As [`inspection_matrix`].
    pub fn inspection_norm(&mut self, d: &DMatrix<f64>) -> Result<f64> {
        let n = check_square(d)?;
        let mut idx = std::mem::take(&mut self.idx);
        idx.clear();
        idx.extend(0..n);
        let result = self.norm_of_submatrix(d.as_slice(), n, &idx, default_iteration_cap(n));
        self.idx = idx;
        result
    }
}

/// LAPACK's iteration cap per deflation, `30·max(10, n)`.
pub(crate) fn default_iteration_cap(n: usize) -> usize {
    30 * n.max(10)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `−I` (`n x n`, column-major): the right-hand side `C` of `TᵀX + XT = C` for eq 29.
    pub(super) fn minus_identity(n: usize) -> Vec<f64> {
        let mut c = vec![0.0; n * n];
        (0..n).for_each(|i| c[i * n + i] = -1.0);
        c
    }

    fn rotation_like() -> DMatrix<f64> {
        // a Hurwitz, non-normal 4x4 matrix with two complex pairs
        DMatrix::from_row_slice(
            4,
            4,
            &[
                -0.3, 5.0, 1.0, 0.2, -5.0, -0.3, 0.0, 1.0, 0.0, 0.0, -0.1, 2.0, 0.0, 0.0, -2.0,
                -0.1,
            ],
        )
    }

    /// A dense Hurwitz matrix: `S - (GᵀG + I)` with `S` skew, whose symmetric part is
    /// negative definite.
    fn dense_hurwitz(n: usize) -> DMatrix<f64> {
        let mut state = 12345u64;
        let g = DMatrix::from_fn(n, n, |_, _| {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 - 0.5
        });
        let s = &g - g.transpose();
        s * 3.0 - (g.transpose() * &g + DMatrix::identity(n, n))
    }

    /// The AVX2/FMA entry point and the baseline build of the same kernels give the same
    /// bits (`mul_add` is one correctly rounded operation either way). On a CPU without
    /// AVX2 and FMA both calls take the baseline path.
    #[test]
    fn instruction_sets_agree_to_the_bit() {
        let mut ws = LyapunovWorkspace::new();
        for n in [1usize, 2, 5, 6, 12, 18, 25] {
            let d = dense_hurwitz(n);
            let idx: Vec<usize> = (0..n).collect();
            let cap = default_iteration_cap(n);
            let dispatched = ws.norm_of_submatrix(d.as_slice(), n, &idx, cap).unwrap();
            crate::simd::FORCE_BASELINE.with(|f| f.set(true));
            let baseline = ws.norm_of_submatrix(d.as_slice(), n, &idx, cap);
            crate::simd::FORCE_BASELINE.with(|f| f.set(false));
            let baseline = baseline.unwrap();
            assert_eq!(dispatched.to_bits(), baseline.to_bits(), "n = {n}");
        }
    }

    #[test]
    fn schur_iteration_cap_is_an_error() {
        let d = dense_hurwitz(8);
        assert_eq!(
            inspection_matrix_capped(&d, 1),
            Err(CouplingError::NoConvergence {
                what: "real Schur form",
                n: 8,
                max_iterations: 1
            })
        );
        let idx: Vec<usize> = (0..8).collect();
        let e = LyapunovWorkspace::new()
            .norm_of_submatrix(d.as_slice(), 8, &idx, 0)
            .unwrap_err();
        assert!(
            matches!(
                e,
                CouplingError::NoConvergence {
                    n: 8,
                    max_iterations: 0,
                    ..
                }
            ),
            "{e}"
        );
        // with the default caps both paths converge and agree
        let a = inspection_norm(&d).unwrap();
        let b = LyapunovWorkspace::new().inspection_norm(&d).unwrap();
        assert!((a - b).abs() < 1e-12 * a);
    }

    #[test]
    fn residual_check_rejects_a_wrong_solution() {
        let d = rotation_like();
        let h = inspection_matrix(&d).unwrap();
        let n = 4;
        let bound = residual_bound(n, d.norm(), h.norm());
        let residual_of = |h: &DMatrix<f64>| {
            let mut r = d.transpose() * h + h * &d;
            for i in 0..n {
                r[(i, i)] += 1.0;
            }
            r.norm()
        };
        assert!(check_residual(residual_of(&h), bound).is_ok());
        let mut wrong = h.clone();
        wrong[(0, 0)] *= 1.0 + 1e-6;
        let e = check_residual(residual_of(&wrong), bound).unwrap_err();
        assert!(
            matches!(e, CouplingError::LyapunovResidual { residual, bound: b } if residual > b)
        );
        assert!(check_residual(f64::NAN, bound).is_err());
        // the quasi-triangular residual of the fast path detects a wrong X as well
        let mut t = d.as_slice().to_vec();
        let (mut v, mut w) = (vec![0.0; n], vec![0.0; n]);
        schur::hessenberg(&mut t, n, &mut v, &mut w, None);
        assert!(schur::hqr(&mut t, n, default_iteration_cap(n), None));
        let mut x = vec![0.0; n * n];
        assert!(bartels_stewart::solve(&t, n, &mut x));
        let minus_i = minus_identity(n);
        let ok = bartels_stewart::residual_with_rhs(&t, n, &x, &minus_i);
        x[0] *= 1.0 + 1e-6;
        let bad = bartels_stewart::residual_with_rhs(&t, n, &x, &minus_i);
        let bound = residual_bound(
            n,
            bartels_stewart::frobenius(&t),
            bartels_stewart::frobenius(&x),
        );
        assert!(ok <= bound && bad > bound, "{ok:e} {bad:e} {bound:e}");
        // the tiled residual of the fast path agrees with the dot-product form
        let mut tt = vec![0.0; n * n];
        let mut p = vec![0.0; n * n];
        for j in 0..n {
            for i in 0..n {
                tt[i * n + j] = t[j * n + i];
            }
        }
        let bad_tiled = bartels_stewart::residual_tiled(&tt, n, &x, &minus_i, &mut p);
        x[0] /= 1.0 + 1e-6;
        let ok_tiled = bartels_stewart::residual_tiled(&tt, n, &x, &minus_i, &mut p);
        assert!(
            (bad_tiled - bad).abs() <= 1e-9 * bad,
            "{bad_tiled:e} vs {bad:e}"
        );
        assert!(ok_tiled <= bound && bad_tiled > bound);
    }

    #[test]
    fn fast_schur_eigenvalues_match_nalgebra() {
        let d = rotation_like();
        let n = 4;
        let mut t = d.as_slice().to_vec();
        let (mut v, mut w) = (vec![0.0; n], vec![0.0; n]);
        schur::hessenberg(&mut t, n, &mut v, &mut w, None);
        assert!(schur::hqr(&mut t, n, default_iteration_cap(n), None));
        assert!(bartels_stewart::is_quasi_triangular(&t, n));
        let mut ours = Vec::new();
        bartels_stewart::for_each_eigenvalue(&t, n, |s| ours.push(s));
        let theirs = Schur::try_new(d, f64::EPSILON, 1000)
            .unwrap()
            .complex_eigenvalues();
        for s in theirs.iter() {
            assert!(
                ours.iter().any(|o| (o - s).norm() < 1e-12),
                "{s} not in {ours:?}"
            );
        }
        // trace is preserved by the similarity
        let tr: f64 = (0..n).map(|i| t[i * n + i]).sum();
        assert!((tr + 0.8).abs() < 1e-13);
    }
}

/// Timing of the fast-path stages on truck-like state matrices of 18, 12 and 6 states, for
/// tuning only: `cargo test --release -p covib-coupling --lib -- --ignored --nocapture
/// kernel_timing` (the criterion bench `coupling` is the measurement of record).
#[cfg(test)]
mod timing {
    use super::*;
    use std::time::Instant;

    /// Minimum over twenty rounds of the mean wall time per call.
    fn time(label: &str, reps: usize, mut f: impl FnMut()) {
        let mut best = f64::INFINITY;
        for _ in 0..20 {
            let t0 = Instant::now();
            for _ in 0..reps {
                f();
            }
            best = best.min(t0.elapsed().as_secs_f64() / reps as f64 * 1e6);
        }
        println!("{label}: {best:.2} µs");
    }

    /// A second-order state matrix `[-M⁻¹C, -M⁻¹K; I, 0]` with scales like the truck's.
    fn state_matrix(n: usize) -> DMatrix<f64> {
        let mut state = 777u64;
        let mut rnd = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64
        };
        let g = DMatrix::from_fn(n, n, |_, _| rnd() - 0.5);
        let k = (&g * g.transpose() + DMatrix::identity(n, n)) * 2000.0;
        let h = DMatrix::from_fn(n, n, |_, _| rnd() - 0.5);
        let c = (&h * h.transpose() + DMatrix::identity(n, n)) * 5.0;
        let mut d = DMatrix::zeros(2 * n, 2 * n);
        d.view_mut((0, 0), (n, n)).copy_from(&(-c));
        d.view_mut((0, n), (n, n)).copy_from(&(-k));
        d.view_mut((n, 0), (n, n)).fill_with_identity();
        d
    }

    #[test]
    #[ignore]
    fn kernel_timing() {
        for n in [18usize, 12, 6] {
            let src = state_matrix(n / 2).as_slice().to_vec();
            let mut t = src.clone();
            let mut s = vec![0.0; n];
            let (mut v, mut w) = (vec![0.0; n], vec![0.0; n]);
            time(&format!("{n}: balance"), 2000, || {
                t.copy_from_slice(&src);
                balance_slice(&mut t, n, &mut s);
            });
            let balanced = t.clone();
            let mut u = vec![0.0; n * n];
            time(&format!("{n}: hessenberg with Q"), 2000, || {
                t.copy_from_slice(&balanced);
                u.fill(0.0);
                (0..n).for_each(|i| u[i * n + i] = 1.0);
                schur::hessenberg(&mut t, n, &mut v, &mut w, Some(&mut u));
            });
            let (hess, uh) = (t.clone(), u.clone());
            time(&format!("{n}: hqr"), 2000, || {
                t.copy_from_slice(&hess);
                schur::hqr(&mut t, n, 300, None);
            });
            time(&format!("{n}: hqr with Z"), 2000, || {
                t.copy_from_slice(&hess);
                u.copy_from_slice(&uh);
                schur::hqr(&mut t, n, 300, Some(&mut u));
            });
            let (mut x, mut tt) = (vec![0.0; n * n], vec![0.0; n * n]);
            let c = super::tests::minus_identity(n);
            time(&format!("{n}: Bartels-Stewart"), 2000, || {
                bartels_stewart::solve_with_rhs(&t, n, &c, &mut x, &mut tt);
            });
            time(&format!("{n}: residual"), 2000, || {
                std::hint::black_box(bartels_stewart::residual_with_rhs(&t, n, &x, &c));
            });
            let (mut xx, mut dd, mut e) = (x.clone(), vec![0.0; n], vec![0.0; n]);
            time(&format!("{n}: max eigenvalue"), 2000, || {
                xx.copy_from_slice(&x);
                std::hint::black_box(symmetric::max_eigenvalue(
                    &mut xx, n, &mut v, &mut w, &mut dd, &mut e,
                ));
            });
            let idx: Vec<usize> = (0..n).collect();
            let mut ws = LyapunovWorkspace::new();
            time(&format!("{n}: whole"), 2000, || {
                std::hint::black_box(ws.norm_of_submatrix(&src, n, &idx, 300).unwrap());
            });
        }
    }
}

#[cfg(test)]
mod lightly_damped {
    use super::*;

    /// The carriage block `D_car` of a truck configuration inside the study bounds (8 stiff
    /// mounts, damping ratio below 1 %): strongly unbalanced and lightly damped.
    fn carriage_block() -> DMatrix<f64> {
        DMatrix::from_column_slice(
            6,
            6,
            &[
                -0.9896091297762297,
                0.05798127895227882,
                0.39259374423134524,
                1.0,
                0.0,
                0.0,
                0.006221283426890025,
                -8.43021985722823,
                0.4177378907401189,
                0.0,
                1.0,
                0.0,
                0.05090472172317572,
                0.5048081591362297,
                -20.646149009651282,
                0.0,
                0.0,
                1.0,
                -3604.8600041229834,
                837.9383088271879,
                -1665.309470847684,
                0.0,
                0.0,
                0.0,
                89.90922255705009,
                -30602.181791620416,
                330.0773842844895,
                0.0,
                0.0,
                0.0,
                -215.92833926186145,
                398.8763299348763,
                -75510.81127153207,
                0.0,
                0.0,
                0.0,
            ],
        )
    }

    /// `H` by the Kronecker form `(I⊗Dᵀ + Dᵀ⊗I) vec(H) = -vec(I)` (dense LU).
    fn kronecker(d: &DMatrix<f64>) -> DMatrix<f64> {
        let n = d.nrows();
        let i = DMatrix::<f64>::identity(n, n);
        let dt = d.transpose();
        let op = i.kronecker(&dt) + dt.kronecker(&i);
        let rhs = DMatrix::from_fn(n * n, 1, |k, _| if k % (n + 1) == 0 { -1.0 } else { 0.0 });
        DMatrix::from_column_slice(n, n, op.lu().solve(&rhs).unwrap().as_slice())
    }

    #[test]
    fn both_paths_match_the_kronecker_solve() {
        // Regression: with LAPACK-standardized 2x2 blocks the fast path was off by 1.2e-9.
        let d = carriage_block();
        let want = kronecker(&d).symmetric_eigenvalues().max();
        let fast = LyapunovWorkspace::new().inspection_norm(&d).unwrap();
        let reference = inspection_norm(&d).unwrap();
        assert!((fast - want).abs() < 1e-10 * want, "{fast} vs {want}");
        assert!(
            (reference - want).abs() < 1e-10 * want,
            "{reference} vs {want}"
        );
    }
}
