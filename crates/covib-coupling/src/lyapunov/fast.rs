//! The fast path for `‖H(D)‖₂`: a reusable workspace that splits `D` into its exactly
//! decoupled subsystems and, for each, balances, reduces to real Schur form with the crate's
//! own kernels, solves the quasi-triangular equation, checks its residual and takes the
//! largest eigenvalue of `H` (see [`LyapunovWorkspace::norm_of_submatrix`]).

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::hurwitz::HurwitzTracker;
use super::{RESIDUAL_FACTOR, check_residual, check_square, default_iteration_cap};
use crate::error::{CouplingError, Result};
use crate::linalg::balancing::balance_slice;
use crate::linalg::components::Components;
use crate::linalg::{bartels_stewart, dense, hessenberg, schur, symmetric};

/// Reusable buffers for the fast `‖H(D)‖₂`: decoupled components, balancing, own Schur
/// kernel, Bartels-Stewart on `T`, `H = S⁻¹ U X Uᵀ S⁻¹` and its largest eigenvalue (see
/// [`LyapunovWorkspace::inspection_norm`]). Matrices are column-major; the square buffers
/// hold `n²` entries, the vectors `n`, for the largest `n` asked for so far.
#[derive(Debug, Clone, Default)]
pub struct LyapunovWorkspace {
    /// Schur forms `T` of all components, packed one after the other.
    t: Vec<f64>,
    /// Schur vectors `U` of all components, packed as `t`.
    u: Vec<f64>,
    /// Scale factors `s` of the balancing of all components (in the components' order).
    s: Vec<f64>,
    /// `‖T‖_F` of each balanced component.
    t_norm: Vec<f64>,
    /// `Wᵀ = (S U)ᵀ`, whose product `−Wᵀ W` is the right-hand side; then `Tᵀ`, as the solve
    /// leaves it; then `V = S⁻¹ U`.
    factor: Vec<f64>,
    /// The right-hand side `C = −Uᵀ S² U`; then the product `V X`.
    rhs: Vec<f64>,
    /// The solution `X` of `Tᵀ X + X T = C`; then `H = V X Vᵀ`.
    x: Vec<f64>,
    /// `Tᵀ X`, for the residual.
    t_x: Vec<f64>,
    /// The Householder vector of the Hessenberg reduction and of the tridiagonalization.
    reflector: Vec<f64>,
    /// The product of a matrix with the Householder vector (both reductions).
    product: Vec<f64>,
    /// Diagonal of the tridiagonal form of `H`.
    diag: Vec<f64>,
    /// Subdiagonal of the tridiagonal form of `H`.
    offdiag: Vec<f64>,
    /// The decoupled subsystems of the last matrix.
    components: Components,
    /// `0..n`, the index set of a whole matrix.
    idx: Vec<usize>,
    /// The eigenvalues of the last matrix (every component's Schur form, in component
    /// order), complete when every Schur iteration converged.
    eigenvalues: Vec<Complex64>,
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
                &mut self.u,
                &mut self.x,
                &mut self.factor,
                &mut self.rhs,
                &mut self.t_x,
            ] {
                b.resize(n * n, 0.0);
            }
        }
        if self.reflector.len() < n {
            for b in [
                &mut self.reflector,
                &mut self.product,
                &mut self.diag,
                &mut self.offdiag,
                &mut self.s,
                &mut self.t_norm,
            ] {
                b.resize(n, 0.0);
            }
        }
    }

    /// `‖H(D)‖₂` for `D` the principal submatrix of the column-major `src` (leading
    /// dimension `ld`) on the rows and columns `idx`, through the fast path.
    ///
    /// The states first split into the connected components of the zero pattern of `D`
    /// (exactly decoupled subsystems, such as the roll and the bounce-pitch motions of a
    /// vehicle that is symmetric left to right): after reordering, `D` is block diagonal,
    /// so is `H`, and `‖H‖₂` is the largest of the blocks' norms. Each block is balanced
    /// (`D = S D' S⁻¹`, see [`crate::linalg::balancing`]) and brought to real Schur form
    /// by the own kernels, `D' = U T Uᵀ` with `U` accumulated; once the eigenvalues of all
    /// blocks passed the Hurwitz test (the margin taken over all of them, as for the whole
    /// matrix), each block solves `Tᵀ X + X T = −Uᵀ S² U` by Bartels-Stewart and forms
    /// `H = S⁻¹ U X Uᵀ S⁻¹`. The checks are those of [`super::inspection_matrix`], the
    /// residual being that of each quasi-triangular equation.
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
        self.components.split(src, ld, idx);
        let ncomp = self.components.len();
        // Schur forms of all components, and the Hurwitz test over all eigenvalues
        let mut tracker = HurwitzTracker::new();
        self.eigenvalues.clear();
        let mut off = 0;
        for c in 0..ncomp {
            let b0 = self.components.start(c);
            let members = self.components.members(c);
            let m = members.len();
            let t = &mut self.t[off..off + m * m];
            for (jj, &j) in members.iter().enumerate() {
                for (ii, &i) in members.iter().enumerate() {
                    t[jj * m + ii] = src[j * ld + i];
                }
            }
            balance_slice(t, m, &mut self.s[b0..b0 + m]);
            self.t_norm[c] = dense::frobenius(t);
            let u = &mut self.u[off..off + m * m];
            u.fill(0.0);
            for i in 0..m {
                u[i * m + i] = 1.0;
            }
            hessenberg::hessenberg(t, m, &mut self.reflector, &mut self.product, Some(&mut *u));
            if !schur::hqr(t, m, max_iter_per_deflation, Some(&mut *u)) {
                return Err(CouplingError::NoConvergence {
                    what: "real Schur form",
                    n: m,
                    max_iterations: max_iter_per_deflation,
                });
            }
            let eigenvalues = &mut self.eigenvalues;
            schur::for_each_eigenvalue(t, m, |s| {
                tracker.push(s);
                eigenvalues.push(s);
            });
            off += m * m;
        }
        tracker.check()?;
        let mut h_norm = 0.0_f64;
        let mut off = 0;
        for c in 0..ncomp {
            let m = self.components.members(c).len();
            let b0 = self.components.start(c);
            h_norm = h_norm.max(self.solve_component(off, m, b0, c)?);
            off += m * m;
        }
        Ok(h_norm)
    }

    /// The eigenvalues of the matrix of the last [`LyapunovWorkspace::norm_of_submatrix`]
    /// call, from its Schur forms: all of them when that call returned `‖H‖₂` or
    /// [`CouplingError::NotHurwitz`] or [`CouplingError::LyapunovResidual`] (the Schur forms
    /// were complete), some when a Schur iteration hit its cap.
    pub(crate) fn eigenvalues(&self) -> &[Complex64] {
        &self.eigenvalues
    }

    /// Bartels-Stewart and `‖H‖₂` for the component `c` of size `m`, whose Schur form starts
    /// at `off` in the packed buffers and whose scale factors start at `b0`.
    fn solve_component(&mut self, off: usize, m: usize, b0: usize, c: usize) -> Result<f64> {
        let mm = m * m;
        let (t, u, s) = (
            &self.t[off..off + mm],
            &self.u[off..off + mm],
            &self.s[b0..b0 + m],
        );
        // C = −(S U)ᵀ (S U) = −Wᵀ (Wᵀ)ᵀ with Wᵀ in `factor`
        let factor = &mut self.factor[..mm];
        for j in 0..m {
            for i in 0..m {
                factor[i * m + j] = s[i] * u[j * m + i];
            }
        }
        let rhs = &mut self.rhs[..mm];
        dense::gemm_nt(rhs, factor, factor, m, true);
        rhs.iter_mut().for_each(|v| *v = -*v);
        let x = &mut self.x[..mm];
        // Wᵀ is no longer needed: its storage holds Tᵀ during the solve
        bartels_stewart::solve_with_rhs(t, m, rhs, x, factor);
        // `factor` holds Tᵀ after the solve; the product Tᵀ X goes to t_x
        let residual = bartels_stewart::residual_tiled(factor, m, x, rhs, &mut self.t_x[..mm]);
        let bound = RESIDUAL_FACTOR
            * m as f64
            * f64::EPSILON
            * (self.t_norm[c] * dense::frobenius(x) + dense::frobenius(rhs));
        check_residual(residual, bound)?;
        // H = V X Vᵀ with V = S⁻¹ U (the scale factors are powers of two: 1/s is exact):
        // M = V Xᵀ (X is symmetric) into rhs, then the symmetric H = M Vᵀ into x
        for i in 0..m {
            let r = 1.0 / s[i];
            for j in 0..m {
                factor[j * m + i] = u[j * m + i] * r;
            }
        }
        dense::gemm_nt(rhs, factor, x, m, false);
        dense::gemm_nt(x, rhs, factor, m, true);
        Ok(symmetric::max_eigenvalue(
            x,
            m,
            &mut self.reflector,
            &mut self.product,
            &mut self.diag,
            &mut self.offdiag,
        ))
    }

    /// `‖H(D)‖₂` of a whole matrix through the fast path (own Schur kernel). Agrees with
    /// [`super::inspection_norm`] to about `1e-12` relative in the tests.
    ///
    /// # Errors
    /// As [`super::inspection_matrix`].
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

#[cfg(test)]
mod tests {
    use super::*;
    use covib_testkit::{dense_hurwitz, kronecker_norm};

    /// The AVX2/FMA entry point and the baseline build of the same kernels give the same
    /// bits (`mul_add` is one correctly rounded operation either way). On a CPU without
    /// AVX2 and FMA both calls take the baseline path.
    #[test]
    fn instruction_sets_agree_to_the_bit() {
        let mut ws = LyapunovWorkspace::new();
        for n in [1usize, 2, 5, 6, 12, 18, 25] {
            let d = dense_hurwitz(n, 12345);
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
        let d = dense_hurwitz(8, 12345);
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
        let a = super::super::inspection_norm(&d).unwrap();
        let b = LyapunovWorkspace::new().inspection_norm(&d).unwrap();
        assert!((a - b).abs() < 1e-12 * a);
    }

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

    #[test]
    fn lightly_damped_block_matches_the_kronecker_solve() {
        // Regression: with LAPACK-standardized 2x2 blocks the fast path was off by 1.2e-9.
        let d = carriage_block();
        let want = kronecker_norm(&d);
        let fast = LyapunovWorkspace::new().inspection_norm(&d).unwrap();
        let reference = super::super::inspection_norm(&d).unwrap();
        assert!((fast - want).abs() < 1e-10 * want, "{fast} vs {want}");
        assert!(
            (reference - want).abs() < 1e-10 * want,
            "{reference} vs {want}"
        );
    }
}
