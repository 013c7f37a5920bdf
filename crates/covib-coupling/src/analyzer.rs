//! The fast path for design studies: `γ_i` and `λ_i` of an assembly with a reusable
//! workspace.
//!
//! `D_coupled` is built directly from the assembly (every block, so interactions between
//! sprung bodies too), and `λ_i` takes `‖H‖₂` of the whole `D_coupled − A_i`: the matrix
//! with the blocks `(S_i, B)` and `(B, S_i)` cleared. The fast Lyapunov path splits every
//! matrix into its exactly decoupled subsystems ([`crate::LyapunovWorkspace`]), so when
//! `S_i` interacts with the basis only, `D_coupled − A_i` falls apart into `S_i` and the
//! rest (and further, such as the roll and the bounce-pitch motions of a vehicle that is
//! symmetric left to right), each solved on its own, and `‖H‖₂` is the largest of their
//! norms; when `S_i` interacts with another sprung body, the blocks stay joined, as they
//! must. Each subsystem is solved by the squared Smith iteration ([`crate::lyapunov`]),
//! one at a time in [`Analyzer::analyze_into`] and four at a time in
//! [`Analyzer::analyze_batch`], with the same bits, and by the real Schur form where the
//! Smith solver hands it back (and everywhere in [`Analyzer::analyze_schur_into`]).

// Index loops mirror the textbook (LAPACK) formulation of these kernels.
#![allow(clippy::needless_range_loop)]

use covib_mount::Assembly;
use num_complex::Complex64;

use crate::error::{CouplingError, Result};
use crate::layout::{Slot, resolve, spd_inverse};
use crate::lyapunov::modal::SecondOrder;
use crate::lyapunov::{LyapunovWorkspace, default_iteration_cap};

/// Coupling and attenuation coefficients, one entry per sprung body in the order given.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Coefficients {
    /// `γ_i = ‖A_i‖_F / ‖D_coupled‖_F` (eq 26).
    pub gamma: Vec<f64>,
    /// `λ_i = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_i)‖₂` (eq 28, as written).
    pub lambda: Vec<f64>,
}

/// Reusable workspace for [`Analyzer::analyze`] and [`Analyzer::analyze_batch`]: after the
/// first call with a given system size (and batch size) it allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct Analyzer {
    /// The basis and the sprung bodies as state positions.
    slots: Vec<Slot>,
    /// `D_coupled`, column-major.
    pub(crate) d: Vec<f64>,
    /// `D_coupled − A_i` of the coupling in hand.
    pub(crate) d_removed: Vec<f64>,
    /// `M_r⁻¹` of the body in hand.
    minv: Vec<f64>,
    /// Cholesky factor for `minv`.
    work: Vec<f64>,
    /// `0..n_states`.
    pub(crate) idx_all: Vec<usize>,
    /// The Lyapunov solver's buffers.
    pub(crate) lyap: LyapunovWorkspace,
    /// The buffers of [`Analyzer::analyze_batch`].
    pub(crate) batch: crate::batch::BatchWorkspace,
    /// The eigenvalues of `D_coupled` from the Schur forms of the last
    /// [`Analyzer::analyze_schur_into`] (or modal solve) when they were all computed, else
    /// empty (a state matrix has at least one state; see [`Analyzer::eigenvalues`]).
    pub(crate) d_eigenvalues: Vec<Complex64>,
    /// The displacement part of the eigenvector of each of `d_eigenvalues` (the modal
    /// path's), when every block of `D_coupled` gave them; empty otherwise.
    pub(crate) d_shapes: Vec<Complex64>,
    /// The states' second-order layout and the mass matrix, for the modal solve.
    second_order: SecondOrder,
}

impl Analyzer {
    /// An empty analyzer.
    pub fn new() -> Self {
        Self::default()
    }

    /// `D_coupled` as last built by any analysis of one design, column-major with
    /// [`Analyzer::n_states`] rows (states in listed order, as in [`crate::StateSpace`]).
    pub fn d_coupled(&self) -> &[f64] {
        let n = self.n_states();
        &self.d[..n * n]
    }

    /// Number of states of the last analysed system.
    pub fn n_states(&self) -> usize {
        self.idx_all.len()
    }

    /// The eigenvalues of `D_coupled` (in no particular order, a pair as both members), as
    /// the last [`Analyzer::analyze_schur_into`] or [`Analyzer::analyze_with_shapes_into`]
    /// found them on its way to `‖H(D_coupled)‖₂`: from the real Schur forms of
    /// `D_coupled`'s decoupled subsystems, each balanced. Also after that call failed
    /// because `D_coupled` is not asymptotically stable (or a residual check failed);
    /// `None` if no call got as far as the Schur forms, or an iteration hit its cap, and
    /// after [`Analyzer::analyze_into`] and [`Analyzer::analyze_batch`] (the Smith solver
    /// finds no eigenvalues). Hand them to [`crate::StateSpace::modes_from_eigenvalues`] of
    /// the same assembly to skip a second eigen-analysis.
    pub fn eigenvalues(&self) -> Option<&[Complex64]> {
        (!self.d_eigenvalues.is_empty()).then_some(self.d_eigenvalues.as_slice())
    }

    /// With [`Analyzer::eigenvalues`], the eigenvectors the last
    /// [`Analyzer::analyze_with_shapes_into`] found for them on its way to
    /// `‖H(D_coupled)‖₂`: for each eigenvalue in that order, the coordinates' part `φ` of its
    /// eigenvector, unit norm, `n_states / 2` entries in input order (the basis, then the
    /// sprung bodies). `None` after any other call, or when a block of `D_coupled` did not
    /// give them (it was not stable, or an inverse iteration broke down). Hand both to
    /// [`crate::StateSpace::modes_from_shapes`] of the same assembly to skip the mode
    /// shapes' second inverse iteration.
    pub fn eigenvector_shapes(&self) -> Option<&[Complex64]> {
        let nd = self.n_states() / 2;
        (nd > 0
            && !self.d_eigenvalues.is_empty()
            && self.d_shapes.len() == self.d_eigenvalues.len() * nd)
            .then_some(self.d_shapes.as_slice())
    }

    /// `γ_i` and `λ_i` of `asm` with basis `basis` and sprung bodies `sprung`.
    ///
    /// # Errors
    /// As [`crate::StateSpace::new`] and [`crate::inspection_matrix`].
    pub fn analyze(
        &mut self,
        asm: &Assembly,
        basis: &str,
        sprung: &[&str],
    ) -> Result<Coefficients> {
        let mut out = Coefficients::default();
        self.analyze_into(asm, basis, sprung, &mut out)?;
        Ok(out)
    }

    /// As [`Analyzer::analyze_into`], every `‖H‖₂` on the real Schur forms of the
    /// matrices' decoupled subsystems instead (the path [`Analyzer::analyze_into`] falls
    /// back to), which keeps the eigenvalues of `D_coupled` ([`Analyzer::eigenvalues`]).
    /// `λ_i` agree with [`Analyzer::analyze_into`]'s to within `κ(H)·ε` relative, not to
    /// the bit.
    ///
    /// # Errors
    /// As [`Analyzer::analyze`].
    pub fn analyze_schur_into(
        &mut self,
        asm: &Assembly,
        basis: &str,
        sprung: &[&str],
        out: &mut Coefficients,
    ) -> Result<()> {
        self.analyze_impl(asm, basis, sprung, out, false)
    }

    /// The body of [`Analyzer::analyze_schur_into`] and, `with_shapes`,
    /// [`Analyzer::analyze_with_shapes_into`].
    fn analyze_impl(
        &mut self,
        asm: &Assembly,
        basis: &str,
        sprung: &[&str],
        out: &mut Coefficients,
        with_shapes: bool,
    ) -> Result<()> {
        self.d_eigenvalues.clear();
        self.d_shapes.clear();
        self.prepare(asm, basis, sprung)?;
        if with_shapes {
            self.fill_second_order(asm);
        }
        self.gamma_into(&mut out.gamma);
        out.lambda.clear();
        let ns = self.n_states();
        let cap = default_iteration_cap(ns);
        let full = if with_shapes {
            self.lyap.norm_of_second_order(
                &self.d[..ns * ns],
                ns,
                &self.idx_all,
                &self.second_order,
                cap,
            )
        } else {
            self.lyap
                .norm_of_submatrix(&self.d[..ns * ns], ns, &self.idx_all, cap)
        };
        // every Schur form is complete once the solve got past them
        if matches!(
            full,
            Ok(_) | Err(CouplingError::NotHurwitz { .. } | CouplingError::LyapunovResidual { .. })
        ) {
            self.d_eigenvalues
                .extend_from_slice(self.lyap.eigenvalues());
            if let (true, Some(shapes)) = (with_shapes, self.lyap.shapes()) {
                self.d_shapes.extend_from_slice(shapes);
            }
        }
        let h_full = full?;
        for i in 0..self.n_couplings() {
            self.build_removed(i);
            let h =
                self.lyap
                    .norm_of_submatrix(&self.d_removed[..ns * ns], ns, &self.idx_all, cap)?;
            out.lambda.push(h_full / h);
        }
        Ok(())
    }

    /// As [`Analyzer::analyze_into`], and the mode shapes of `D_coupled` too
    /// ([`Analyzer::eigenvector_shapes`]): `‖H(D_coupled)‖₂` comes from the modal solve
    /// (the crate docs, "The modal solve"), which finds the eigenvectors on its way, in
    /// place of the Schur form with its vectors (whose cost it about equals); a block it
    /// does not accept is solved on its Schur form as there. `λ` agrees with
    /// [`Analyzer::analyze_into`]'s to rounding (about `1e-13` relative on the examples),
    /// not to the bit. For one analysis that reports its modes, as `covib analyze` does.
    ///
    /// # Errors
    /// As [`Analyzer::analyze_into`].
    pub fn analyze_with_shapes_into(
        &mut self,
        asm: &Assembly,
        basis: &str,
        sprung: &[&str],
        out: &mut Coefficients,
    ) -> Result<()> {
        self.analyze_impl(asm, basis, sprung, out, true)
    }

    /// Checks the assembly, resolves the bodies and builds `D_coupled`.
    pub(crate) fn prepare(&mut self, asm: &Assembly, basis: &str, sprung: &[&str]) -> Result<()> {
        resolve(asm, basis, sprung, &mut self.slots)?;
        self.build_d(asm)
    }

    /// The layout of the modal solve: the coordinates in slot order (each slot's
    /// velocities, then its displacements), the slots' masses.
    fn fill_second_order(&mut self, asm: &Assembly) {
        let ns = self.n_states();
        let ndof = ns / 2;
        let so = &mut self.second_order;
        so.vel.clear();
        so.disp.clear();
        so.coord.clear();
        so.coord.resize(ns, 0);
        so.mass.clear();
        so.mass.resize(ndof * ndof, 0.0);
        let mut a0 = 0;
        for r in &self.slots {
            for ii in 0..r.ndof {
                let (v, q) = (r.state_offset + ii, r.state_offset + r.ndof + ii);
                so.coord[v] = a0 + ii;
                so.coord[q] = a0 + ii;
                so.vel.push(v);
                so.disp.push(q);
                for jj in 0..r.ndof {
                    so.mass[(a0 + jj) * ndof + a0 + ii] =
                        asm.m[(r.dof_offset + ii, r.dof_offset + jj)];
                }
            }
            a0 += r.ndof;
        }
    }

    /// Number of couplings of the prepared system.
    pub(crate) fn n_couplings(&self) -> usize {
        self.slots.len() - 1
    }

    /// `γ_i = ‖A_i‖_F / ‖D_coupled‖_F` of the prepared system into `gamma` (eq 26).
    pub(crate) fn gamma_into(&self, gamma: &mut Vec<f64>) {
        let ns = self.n_states();
        let d = &self.d[..ns * ns];
        let d_norm2: f64 = d.iter().map(|v| v * v).sum();
        gamma.clear();
        let basis_slot = self.slots[0];
        for s in &self.slots[1..] {
            // A_i holds the blocks (S_i, B) and (B, S_i) of D_coupled (eq 25)
            let mut a2 = 0.0;
            for (r, c) in [(s, &basis_slot), (&basis_slot, s)] {
                for j in c.state_offset..c.state_offset + 2 * c.ndof {
                    for i in r.state_offset..r.state_offset + r.ndof {
                        a2 += d[j * ns + i] * d[j * ns + i];
                    }
                }
            }
            gamma.push((a2 / d_norm2).sqrt());
        }
    }

    /// `D_coupled − A_i` of the prepared system into `d_removed`: the blocks `(S_i, B)` and
    /// `(B, S_i)` cleared (eq 25).
    pub(crate) fn build_removed(&mut self, i: usize) {
        let ns = self.n_states();
        let (basis_slot, s) = (self.slots[0], self.slots[i + 1]);
        let removed = &mut self.d_removed[..ns * ns];
        removed.copy_from_slice(&self.d[..ns * ns]);
        for (r, c) in [(&s, &basis_slot), (&basis_slot, &s)] {
            for j in c.state_offset..c.state_offset + 2 * c.ndof {
                removed[j * ns + r.state_offset..j * ns + r.state_offset + r.ndof].fill(0.0);
            }
        }
    }

    /// Matrix `t` of the prepared system: `D_coupled` for `t = 0`, else `D_coupled − A_t`
    /// (built by [`Analyzer::build_removed`]).
    pub(crate) fn matrix(&self, t: usize) -> &[f64] {
        let ns = self.n_states();
        if t == 0 {
            &self.d[..ns * ns]
        } else {
            &self.d_removed[..ns * ns]
        }
    }

    /// Builds `D_coupled` directly: block `(r, s)` of the velocity rows is
    /// `-M_r⁻¹ [C_global(r, s), K_global(r, s)]`, which is `D_r` on the diagonal (eqs 18-19)
    /// and `A_rs` off it (eqs 20-21); an off-diagonal block whose `C` and `K` blocks are zero
    /// is skipped (it stays zero).
    fn build_d(&mut self, asm: &Assembly) -> Result<()> {
        let ndof_total = asm.m.nrows();
        let ndof: usize = self.slots.iter().map(|s| s.ndof).sum();
        let ns = 2 * ndof;
        self.idx_all.clear();
        self.idx_all.extend(0..ns);
        if self.d.len() < ns * ns {
            self.d.resize(ns * ns, 0.0);
            self.d_removed.resize(ns * ns, 0.0);
        }
        let nmax = self.slots.iter().map(|s| s.ndof).max().unwrap_or(0);
        if self.minv.len() < nmax * nmax {
            self.minv.resize(nmax * nmax, 0.0);
            self.work.resize(nmax * nmax, 0.0);
        }
        let d = &mut self.d[..ns * ns];
        d.fill(0.0);
        let (c, k) = (asm.c.as_slice(), asm.k.as_slice());
        for (ri, r) in self.slots.iter().enumerate() {
            let nr = r.ndof;
            let minv = &mut self.minv[..nr * nr];
            if !spd_inverse(
                asm.m.as_slice(),
                ndof_total,
                r.dof_offset,
                nr,
                minv,
                &mut self.work,
            ) {
                return Err(CouplingError::MassNotPositiveDefinite {
                    body: asm.bodies[r.body].name.clone(),
                });
            }
            for (si, s) in self.slots.iter().enumerate() {
                let zero = |g: &[f64]| {
                    (0..s.ndof).all(|jj| {
                        let col = (s.dof_offset + jj) * ndof_total + r.dof_offset;
                        g[col..col + nr].iter().all(|v| *v == 0.0)
                    })
                };
                if ri != si && zero(c) && zero(k) {
                    continue;
                }
                for jj in 0..s.ndof {
                    let gj = s.dof_offset + jj;
                    let col_v = s.state_offset + jj;
                    let col_q = s.state_offset + s.ndof + jj;
                    for ii in 0..nr {
                        let (mut vc, mut vk) = (0.0, 0.0);
                        for kk in 0..nr {
                            let m = minv[kk * nr + ii];
                            let g = gj * ndof_total + r.dof_offset + kk;
                            vc += m * c[g];
                            vk += m * k[g];
                        }
                        d[col_v * ns + r.state_offset + ii] = -vc;
                        d[col_q * ns + r.state_offset + ii] = -vk;
                    }
                }
            }
            for ii in 0..nr {
                d[(r.state_offset + ii) * ns + r.state_offset + nr + ii] = 1.0;
            }
        }
        Ok(())
    }
}

/// `γ_i` and `λ_i` by the fast path in one call (a fresh [`Analyzer`]; reuse one in a loop
/// instead). The reference path is [`crate::StateSpace::coupling_coefficients`] and
/// [`crate::StateSpace::attenuation_coefficients`].
///
/// # Errors
/// As [`Analyzer::analyze`].
pub fn fast_coefficients(asm: &Assembly, basis: &str, sprung: &[&str]) -> Result<Coefficients> {
    Analyzer::new().analyze(asm, basis, sprung)
}
