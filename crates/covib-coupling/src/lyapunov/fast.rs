//! The fast path for `‖H(D)‖₂`: a reusable workspace that splits `D` into its exactly
//! decoupled subsystems and, for each, balances, reduces to real Schur form with the crate's
//! own kernels, solves the quasi-triangular equation, checks its residual and takes the
//! largest eigenvalue of `H` (see [`LyapunovWorkspace::norm_of_submatrix`]).

use nalgebra::DMatrix;
use num_complex::Complex64;

use super::hurwitz::HurwitzTracker;
use super::modal::{ModalWorkspace, SecondOrder};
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
    /// Where each component's eigenvalues start in `eigenvalues` (the modal path).
    eig_bounds: Vec<usize>,
    /// Each balanced component, packed as `t` (the modal path's residual test, and the
    /// start of its Schur form when the modal solve is not accepted).
    balanced: Vec<f64>,
    /// The modal solve ([`super::modal`]).
    modal: ModalWorkspace,
    /// The eigenvector `φ` of each of `eigenvalues` in coordinate order (the modal path),
    /// and whether every block gave them.
    shapes: Vec<Complex64>,
    shapes_complete: bool,
    /// How many blocks the last [`Self::norm_of_second_order`] solved on the Schur form
    /// because the modal solve did not accept them.
    pub(crate) fallbacks: usize,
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
                &mut self.balanced,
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
        let ncomp = self.split(src, ld, idx)?;
        // Schur forms of all components, and the Hurwitz test over all eigenvalues
        let mut tracker = HurwitzTracker::new();
        let mut off = 0;
        for c in 0..ncomp {
            let m = self.load_balanced(src, ld, c, off);
            self.schur_with_vectors(m, off, max_iter_per_deflation)?;
            let t = &self.t[off..off + m * m];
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

    /// As [`Self::norm_of_submatrix`], for the state matrix of a second-order system laid
    /// out as `so` says: each decoupled block is solved from its modes
    /// ([`super::modal`]), its eigenvalues by the Schur iteration without vectors; a block
    /// the modal solve does not accept is solved on its Schur form as there. The same
    /// errors (the Hurwitz test over every block first). The eigenvectors found on the way
    /// are kept for [`Self::shapes`].
    pub(crate) fn norm_of_second_order(
        &mut self,
        src: &[f64],
        ld: usize,
        idx: &[usize],
        so: &SecondOrder,
        max_iter_per_deflation: usize,
    ) -> Result<f64> {
        self.shapes.clear();
        self.fallbacks = 0;
        let ncomp = self.split(src, ld, idx)?;
        let mut tracker = HurwitzTracker::new();
        self.eig_bounds.clear();
        let mut off = 0;
        for c in 0..ncomp {
            let m = self.load_balanced(src, ld, c, off);
            let t = &mut self.t[off..off + m * m];
            self.balanced[off..off + m * m].copy_from_slice(t);
            hessenberg::hessenberg(t, m, &mut self.reflector, &mut self.product, None);
            if !schur::hqr_eigenvalues(t, m, max_iter_per_deflation) {
                return Err(no_schur_form(m, max_iter_per_deflation));
            }
            self.eig_bounds.push(self.eigenvalues.len());
            let eigenvalues = &mut self.eigenvalues;
            schur::for_each_eigenvalue(t, m, |s| {
                tracker.push(s);
                eigenvalues.push(s);
            });
            off += m * m;
        }
        self.eig_bounds.push(self.eigenvalues.len());
        tracker.check()?;
        let nd = so.vel.len();
        self.shapes
            .resize(self.eigenvalues.len() * nd, Complex64::new(0.0, 0.0));
        // the shapes count only if every block gave them and no block ended the call
        let mut complete = true;
        let mut h_norm = 0.0_f64;
        let mut off = 0;
        for c in 0..ncomp {
            let members = self.components.members(c);
            let m = members.len();
            let b0 = self.components.start(c);
            let (e0, e1) = (self.eig_bounds[c], self.eig_bounds[c + 1]);
            let eigs = &self.eigenvalues[e0..e1];
            let shapes = &mut self.shapes[e0 * nd..e1 * nd];
            let modal = self.modal.norm(
                src,
                ld,
                members,
                so,
                eigs,
                &self.balanced[off..off + m * m],
                &self.s[b0..b0 + m],
                self.t_norm[c],
                [
                    &mut self.reflector[..m],
                    &mut self.product[..m],
                    &mut self.diag[..m],
                    &mut self.offdiag[..m],
                ],
                shapes,
            );
            complete &= self.modal.shapes_found();
            let h = match modal {
                Some(h) => h,
                None => {
                    self.fallbacks += 1;
                    // from the balanced block, kept
                    self.t[off..off + m * m].copy_from_slice(&self.balanced[off..off + m * m]);
                    self.schur_with_vectors(m, off, max_iter_per_deflation)?;
                    self.solve_component(off, m, b0, c)?
                }
            };
            h_norm = h_norm.max(h);
            off += m * m;
        }
        self.shapes_complete = complete;
        Ok(h_norm)
    }

    /// Grows the workspace for `src` on the states `idx` and splits it into its decoupled
    /// blocks (none yet solved: the eigenvalues and shapes are cleared); the number of
    /// blocks.
    fn split(&mut self, src: &[f64], ld: usize, idx: &[usize]) -> Result<usize> {
        let n = idx.len();
        if n == 0 {
            return Err(CouplingError::NotSquare { rows: 0, cols: 0 });
        }
        self.grow(n);
        self.components.split(src, ld, idx);
        self.eigenvalues.clear();
        self.shapes_complete = false;
        Ok(self.components.len())
    }

    /// Copies block `c` of the last split out of `src` (leading dimension `ld`) into `t`
    /// at `off`, balanced (its scales into `s`, `‖T‖_F` into `t_norm[c]`); its size.
    fn load_balanced(&mut self, src: &[f64], ld: usize, c: usize, off: usize) -> usize {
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
        m
    }

    /// The real Schur form with its vectors of the balanced `m x m` block in `t` at `off`,
    /// in place, the vectors into `u` at `off`.
    fn schur_with_vectors(
        &mut self,
        m: usize,
        off: usize,
        max_iter_per_deflation: usize,
    ) -> Result<()> {
        let t = &mut self.t[off..off + m * m];
        let u = &mut self.u[off..off + m * m];
        u.fill(0.0);
        for i in 0..m {
            u[i * m + i] = 1.0;
        }
        hessenberg::hessenberg(t, m, &mut self.reflector, &mut self.product, Some(&mut *u));
        if !schur::hqr(t, m, max_iter_per_deflation, Some(&mut *u)) {
            return Err(no_schur_form(m, max_iter_per_deflation));
        }
        Ok(())
    }

    /// The eigenvalues of the matrix of the last [`LyapunovWorkspace::norm_of_submatrix`]
    /// call, from its Schur forms: all of them when that call returned `‖H‖₂` or
    /// [`CouplingError::NotHurwitz`] or [`CouplingError::LyapunovResidual`] (the Schur forms
    /// were complete), some when a Schur iteration hit its cap.
    /// The eigenvector `φ` (coordinates only, unit norm) of each eigenvalue of the last
    /// [`Self::norm_of_second_order`], `so.vel.len()` entries each in
    /// the order of [`Self::eigenvalues`]; `None` unless every block gave them.
    pub(crate) fn shapes(&self) -> Option<&[Complex64]> {
        self.shapes_complete.then_some(self.shapes.as_slice())
    }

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

/// The error of a Schur iteration of an `m x m` block that hit its cap.
fn no_schur_form(m: usize, max_iterations: usize) -> CouplingError {
    CouplingError::NoConvergence {
        what: "real Schur form",
        n: m,
        max_iterations,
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

    /// The first-order form of `M q̈ + C q̇ + K q = 0` in the analyzer's layout (each
    /// coordinate's velocity, then its displacement), and that layout; `m` is the mass
    /// matrix (one body: any symmetric positive definite matrix).
    fn second_order_form(
        m: &DMatrix<f64>,
        c: &DMatrix<f64>,
        k: &DMatrix<f64>,
    ) -> (DMatrix<f64>, SecondOrder) {
        let n = m.nrows();
        let minv = m.clone().try_inverse().unwrap();
        let (mc, mk) = (&minv * c, &minv * k);
        let mut d = DMatrix::zeros(2 * n, 2 * n);
        let mut so = SecondOrder {
            coord: vec![0; 2 * n],
            mass: m.as_slice().to_vec(),
            ..SecondOrder::default()
        };
        for i in 0..n {
            for j in 0..n {
                d[(2 * i, 2 * j)] = -mc[(i, j)];
                d[(2 * i, 2 * j + 1)] = -mk[(i, j)];
            }
            d[(2 * i + 1, 2 * i)] = 1.0;
            so.vel.push(2 * i);
            so.disp.push(2 * i + 1);
            so.coord[2 * i] = i;
            so.coord[2 * i + 1] = i;
        }
        (d, so)
    }

    fn diag(v: &[f64]) -> DMatrix<f64> {
        DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(v))
    }

    /// `K` (or `C`) of a base on one mount of rate `base` and oscillators on mounts of rate
    /// `rates[i]` to it.
    fn star(base: f64, rates: &[f64]) -> DMatrix<f64> {
        let n = rates.len() + 1;
        let mut k = DMatrix::zeros(n, n);
        k[(0, 0)] = base;
        for (i, &r) in rates.iter().enumerate() {
            k[(0, 0)] += r;
            k[(i + 1, i + 1)] += r;
            k[(0, i + 1)] -= r;
            k[(i + 1, 0)] -= r;
        }
        k
    }

    #[test]
    fn the_modal_solve_is_taken_or_falls_back_and_agrees_with_kronecker() {
        let mut ws = LyapunovWorkspace::new();
        let idx: Vec<usize> = (0..8).collect();
        let layout = |rates: &[f64], damping: &[f64]| {
            second_order_form(
                &diag(&[10.0, 1.0, 2.0, 0.5]),
                &star(2.0, damping),
                &star(50.0, rates),
            )
        };
        // (matrix, layout, blocks expected on the Schur form)
        let cases = [
            // distinct oscillators: the modal solve is accepted
            (layout(&[20.0, 35.0, 12.0], &[0.4, 0.3, 0.2]), 0),
            // three identical oscillators (mass 1 each): a double eigenvalue, no basis of
            // eigenvectors
            {
                let (d, so) = second_order_form(
                    &diag(&[10.0, 1.0, 1.0, 1.0]),
                    &star(2.0, &[0.4, 0.4, 0.4]),
                    &star(50.0, &[20.0, 20.0, 20.0]),
                );
                ((d, so), 1)
            },
            // not of the second-order form at all (a dense Hurwitz matrix)
            ((dense_hurwitz(8, 7), layout(&[1.0; 3], &[0.1; 3]).1), 1),
        ];
        for ((d, so), fallbacks) in cases {
            let h = ws
                .norm_of_second_order(d.as_slice(), 8, &idx, &so, 300)
                .unwrap();
            assert_eq!(ws.fallbacks, fallbacks);
            let k = kronecker_norm(&d);
            assert!((h - k).abs() <= 1e-11 * k, "{h} vs {k}");
        }
        // the eigenvectors of the accepted case are kept
        let (d, so) = layout(&[20.0, 35.0, 12.0], &[0.4, 0.3, 0.2]);
        ws.norm_of_second_order(d.as_slice(), 8, &idx, &so, 300)
            .unwrap();
        assert!(ws.shapes().is_some());
    }

    proptest::proptest! {
        #![proptest_config(proptest::prelude::ProptestConfig::with_cases(48))]

        /// Random chains of masses on mounts (rates over three decades, damping ratios of
        /// a few per cent, a full mass matrix with off-diagonal terms): the modal solve is
        /// taken (no fallback) and agrees with the Kronecker solve.
        #[test]
        fn random_second_order_systems_take_the_modal_solve(seed in proptest::prelude::any::<u64>(), n in 1usize..8) {
            use rand::{Rng, SeedableRng};
            let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
            let a = DMatrix::from_fn(n, n, |_, _| rng.random_range(-0.3..0.3));
            let masses = DMatrix::from_fn(n, 1, |_, _| 10f64.powf(rng.random_range(-0.5..1.5)));
            let m = diag(masses.as_slice()) + &a * a.transpose();
            let (mut k, mut c) = (DMatrix::zeros(n, n), DMatrix::zeros(n, n));
            for i in 0..n {
                // a mount to the ground and one to the next mass
                for j in [None, (i + 1 < n).then_some(i + 1)] {
                    let rate = 10f64.powf(rng.random_range(1.0..4.0));
                    let damping = rate * rng.random_range(0.005..0.05);
                    let mut e = nalgebra::DVector::zeros(n);
                    e[i] = 1.0;
                    if let Some(j) = j {
                        e[j] = -rng.random_range(0.5..1.5);
                    }
                    k += &e * e.transpose() * rate;
                    c += &e * e.transpose() * damping;
                }
            }
            let (d, so) = second_order_form(&m, &c, &k);
            let idx: Vec<usize> = (0..2 * n).collect();
            let mut ws = LyapunovWorkspace::new();
            let h = ws.norm_of_second_order(d.as_slice(), 2 * n, &idx, &so, 300).unwrap();
            proptest::prop_assert_eq!(ws.fallbacks, 0);
            let kron = kronecker_norm(&d);
            // the first-order bound εκ of the Kronecker solve itself, or 1e-10
            let tol = (2.0 * f64::EPSILON * d.norm() * kron).max(1e-10);
            proptest::prop_assert!((h - kron).abs() <= tol * kron, "{} vs {}", h, kron);
        }
    }

    #[test]
    fn modal_instruction_sets_agree_to_the_bit() {
        let (d, so) = second_order_form(
            &diag(&[10.0, 1.0, 2.0, 0.5]),
            &star(2.0, &[0.4, 0.3, 0.2]),
            &star(50.0, &[20.0, 35.0, 12.0]),
        );
        let idx: Vec<usize> = (0..8).collect();
        let mut ws = LyapunovWorkspace::new();
        let dispatched = ws
            .norm_of_second_order(d.as_slice(), 8, &idx, &so, 300)
            .unwrap();
        let shapes = ws.shapes().unwrap().to_vec();
        crate::simd::FORCE_BASELINE.with(|f| f.set(true));
        let baseline = ws.norm_of_second_order(d.as_slice(), 8, &idx, &so, 300);
        crate::simd::FORCE_BASELINE.with(|f| f.set(false));
        assert_eq!(dispatched.to_bits(), baseline.unwrap().to_bits());
        assert_eq!(shapes, ws.shapes().unwrap());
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
