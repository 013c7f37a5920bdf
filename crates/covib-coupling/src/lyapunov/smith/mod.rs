//! The fast path's solver: `‖H(D)‖₂` of a balanced matrix by the squared Smith iteration
//! after a Cayley transform, every step a dense product whose control flow does not depend
//! on the data. [`SmithBatch`] ([`lanes`]) solves [`LANES`] matrices of one size at once,
//! one per lane of a SIMD register (a study's designs); [`SmithSingle`] ([`single`]) one
//! matrix, four of its rows to a register (one design at a time). Both do the same
//! operations in the same order on each matrix, so a matrix gets the same bits either way
//! (the tests hold them to it); the rules below are theirs in common.
//!
//! **Squared Smith iteration** (Smith 1968, "Matrix equation XA + BX = C", SIAM J. Appl.
//! Math. 16; Penzl 1999, "A cyclic low-rank Smith method for large sparse Lyapunov
//! equations", SIAM J. Sci. Comput. 21). With `D = S D' S⁻¹` balanced and `H' = S H S`,
//! `A X + X Aᵀ + Q = 0` for `A = D'ᵀ`, `Q = S²` is eq 29 for `X = H'`. For a shift `p > 0`
//! the Cayley transform `B = (pI − A)⁻¹ (pI + A) = 2p (pI − A)⁻¹ − I` turns it into the
//! Stein equation `X = B X Bᵀ + Q_p`, `Q_p = 2p (pI − A)⁻¹ Q (pI − A)⁻ᵀ` (expand
//! `(pI − A) X (pI − A)ᵀ − (pI + A) X (pI + A)ᵀ = −2p (A X + X Aᵀ) = 2p Q`). For a Hurwitz
//! `A` every eigenvalue `(p + μ)/(p − μ)` of `B` lies inside the unit circle, so
//! `X = Σ_k B^k Q_p (Bᵀ)^k`, and the squared iteration `X ← X + B X Bᵀ`, `B ← B²` sums
//! twice as many terms at every step: the term added at step `k` shrinks like
//! `ρ(B)^(2^k)`. The shift is `p = ‖D'‖_F/√m`, a typical eigenvalue modulus of the
//! balanced matrix. The iteration stops when the relative size `δ = ‖B X Bᵀ‖_F/‖X‖_F` of
//! the term just added satisfies `δ² ≤ 1e-3·ε` (the next term, about `δ²‖X‖`, would be
//! below round-off) or `δ ≤ 100ε`. One inverse (Gauss-Jordan, `n³` multiply-adds) starts
//! it; a step costs three products (`B X`, the symmetric `(B X) Bᵀ` and `B²`: `2.5 n³`).
//! Truck matrices take about 10 steps at 18 states. (The Newton iteration of the matrix
//! sign function, which this replaces, took 11 steps with an inverse in each.)
//!
//! **Checks**, per lane, on the original equation: with `P' = H' D'`, the residual
//! `R' = P' + P'ᵀ + S²` must meet `‖R'‖_F ≤ 64·n·ε·(‖D'‖_F ‖H'‖_F + ‖S²‖_F)` (the bound of
//! the Schur path), and the stability rule of [`super::hurwitz`] (every eigenvalue with a
//! damping ratio above `sin δ = √ε`) is *proved* from `H` itself, without eigenvalues:
//! rotating the spectrum by `δ`, `e^{iδ} D` is Hurwitz exactly when every eigenvalue of `D`
//! has a damping ratio above `sin δ`, and by Lyapunov's theorem it is Hurwitz if some
//! `P ≻ 0` makes `(e^{iδ}D)ᴴ P + P e^{iδ}D ≺ 0`. With `P = H` that matrix is
//! `cos δ (−I + R) + i sin δ K`, `R = DᵀH + HD + I` and `K = HD − DᵀH` skew, which is
//! negative definite when `sin δ ‖K‖₂ < cos δ (1 − ‖R‖₂)`; the check asks for
//! `√ε ‖K‖_F/√2 < (1 − ‖R‖_F)/2` (`‖K‖₂ ≤ ‖K‖_F/√2` for a skew `K`; the factor 2 covers
//! the rounding of `R` and `K`) and for `H ≻ 0` (no eigenvalue of its tridiagonal form
//! below `16·n·ε·‖H‖₂`). For a normal `D`, `‖K‖₂ ≈ 1/ζ_min`: the check fails only near
//! the rule's limit. A lane whose `pI − A` is singular, that does not converge within
//! [`MAX_STEPS`] (for a `D` that is not Hurwitz the terms do not shrink) or that fails a
//! check is reported as [`Outcome::Fallback`], and the caller solves it by the Schur path, which
//! gives the exact verdict of the rule (and the error).

use super::RESIDUAL_FACTOR;
use crate::linalg::lanes::{
    LANES, Lane, counts_below_tridiagonal, max_eigenvalues_tridiagonal, tridiagonalize,
};

mod lanes;
mod single;

pub(crate) use lanes::SmithBatch;
pub(crate) use single::SmithSingle;

/// The iteration cap per matrix.
pub(crate) const MAX_STEPS: usize = 64;

/// Partial sums of the step's two norms: entry `k` (column-major, `m²` entries) goes to sum
/// `k mod SUMS`, so that the multiply-adds of consecutive entries do not wait for each
/// other (one chain through all `m²` entries made the step a tenth of the solver's time).
pub(crate) const SUMS: usize = 4;

/// What became of one matrix.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Outcome {
    /// `‖H(D)‖₂`, every check passed.
    Norm(f64),
    /// Not converged, or a check failed: solve this one by the Schur path.
    Fallback,
    /// An unused lane.
    Empty,
}

/// Where a matrix's iteration stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Progress {
    /// Terms still above round-off.
    Running,
    /// `X` holds `H'`.
    Converged,
    /// A singular `pI − A` or a non-finite term.
    Failed,
}

/// The stopping rule after a step that added a term of squared norm `diff2` to an `X` of
/// squared norm `norm2`: `δ = ‖B X Bᵀ‖_F/‖X‖_F` with `δ² ≤ 1e-3·ε` or `δ ≤ 100ε`.
#[inline]
pub(crate) fn progress(diff2: f64, norm2: f64) -> Progress {
    let delta = (diff2 / norm2).sqrt();
    if !delta.is_finite() {
        Progress::Failed
    } else if delta * delta <= 1e-3 * f64::EPSILON || delta <= 100.0 * f64::EPSILON {
        Progress::Converged
    } else {
        Progress::Running
    }
}

/// The squared Frobenius norms the checks take, from `P' = H' D'`: the residual
/// `R' = P' + P'ᵀ + S²` balanced (`r2_bal`) and in the original coordinates (`r2`),
/// `K = P' − P'ᵀ` in the original coordinates (`k2`), `H'` (`h2`), `D'` (`d2`) and `S²`
/// (`s4`).
#[derive(Debug, Clone, Copy, Default)]
pub(crate) struct CheckSums {
    pub(crate) r2_bal: f64,
    pub(crate) r2: f64,
    pub(crate) k2: f64,
    pub(crate) h2: f64,
    pub(crate) d2: f64,
    pub(crate) s4: f64,
}

impl CheckSums {
    /// Adds entry `(i, j)`: `p_ij`, `p_ji` of `P'`, `h` of `H'`, `d` of `D'ᵀ`, the scale
    /// factor `s_i` and the reciprocals `1/s_i`, `1/s_j` (the sums run over `j`, then `i`,
    /// in ascending order).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn add(
        &mut self,
        diagonal: bool,
        p_ij: f64,
        p_ji: f64,
        h: f64,
        d: f64,
        s_i: f64,
        inv_s_i: f64,
        inv_s_j: f64,
    ) {
        let s2 = if diagonal { s_i * s_i } else { 0.0 };
        let r = p_ij + p_ji + s2;
        let k = p_ij - p_ji;
        // to the original coordinates: entry (i, j) over s_i s_j (exact)
        let w = inv_s_i * inv_s_j;
        self.r2_bal += r * r;
        self.r2 += (r * w) * (r * w);
        self.k2 += (k * w) * (k * w);
        self.h2 += h * h;
        self.d2 += d * d;
        self.s4 += s2 * s2;
    }

    /// The residual within the bound of the Schur path, `‖R'‖_F ≤ 64·m·ε·(‖D'‖_F ‖H'‖_F +
    /// ‖S²‖_F)`, and the stability certificate `√ε ‖K‖_F/√2 < (1 − ‖R‖_F)/2` (module docs).
    pub(crate) fn pass(&self, m: usize) -> bool {
        let bound = RESIDUAL_FACTOR
            * m as f64
            * f64::EPSILON
            * (self.d2.sqrt() * self.h2.sqrt() + self.s4.sqrt());
        let residual_ok = self.r2_bal.sqrt() <= bound;
        let certified = f64::EPSILON.sqrt() * (self.k2 * 0.5).sqrt() < 0.5 * (1.0 - self.r2.sqrt());
        residual_ok && certified
    }
}

/// The floor below which an eigenvalue of `H` counts as not positive, for `‖H‖₂ = top`.
#[inline]
pub(crate) fn definiteness_floor(m: usize, top: f64) -> f64 {
    16.0 * m as f64 * f64::EPSILON * top
}

/// The outcome of a matrix that passed the checks, from the largest eigenvalue `top` of
/// `H` and the number `below` of its eigenvalues below [`definiteness_floor`].
#[inline]
pub(crate) fn accepted(top: f64, below: usize) -> Outcome {
    if top.is_finite() && top > 0.0 && below == 0 {
        Outcome::Norm(top)
    } else {
        Outcome::Fallback
    }
}

/// The matrices of the iteration, in either solver's layout ([`LANES`] matrices of `m²`
/// lane entries, or one matrix of `⌈m/4⌉·m` quads). Reusable (no allocation once grown).
#[derive(Debug, Clone, Default)]
pub(crate) struct Iterates {
    /// `D'ᵀ` at first; then `B_k = B^(2^k)`.
    pub(crate) a: Vec<Lane>,
    /// `D'ᵀ`, for the residual.
    pub(crate) a0: Vec<Lane>,
    /// `pI − A`, inverted in place.
    pub(crate) inv: Vec<Lane>,
    /// `X_k`, starting from `Q_p`; at convergence `H'` (one matrix).
    pub(crate) q: Vec<Lane>,
    /// `(pI − A)⁻¹ S`, then `B_k X_k` and `B_k²`.
    pub(crate) w: Vec<Lane>,
    /// `B_k X_k B_kᵀ`; later `P' = H' D'`.
    pub(crate) qn: Vec<Lane>,
}

impl Iterates {
    /// Grows every matrix to `len` entries.
    pub(crate) fn grow(&mut self, len: usize) {
        if self.a.len() < len {
            for b in [
                &mut self.a,
                &mut self.a0,
                &mut self.inv,
                &mut self.q,
                &mut self.w,
                &mut self.qn,
            ] {
                b.resize(len, [0.0; LANES]);
            }
        }
    }
}

/// The checks' last part, shared by both solvers: from the `H` of up to [`LANES`] matrices
/// that passed the residual and the certificate, one per lane, their tridiagonal forms,
/// largest eigenvalues and inertia side by side ([`crate::linalg::lanes`]), and so their
/// outcomes. Reusable buffers (no allocation once grown).
#[derive(Debug, Clone, Default)]
pub(crate) struct NormsOfH {
    /// Householder vectors and products of the tridiagonalization.
    v: Vec<Lane>,
    /// See `v`.
    p: Vec<Lane>,
    /// Scalar workspace of the tridiagonalization (`m² + 4m`).
    x: Vec<f64>,
    /// The tridiagonal forms, for their largest eigenvalues side by side.
    diag: Vec<Lane>,
    /// See `diag`.
    offdiag: Vec<Lane>,
}

impl NormsOfH {
    /// The outcome of each lane `l` with `passed[l]` into `out[l]` (the others untouched),
    /// from the `m x m` column-major lane matrix `h` of their `H` (destroyed): `‖H‖₂`, or
    /// [`Outcome::Fallback`] where `H` is not positive definite ([`accepted`]).
    pub(crate) fn outcomes(
        &mut self,
        h: &mut [Lane],
        m: usize,
        passed: [bool; LANES],
        out: &mut [Outcome; LANES],
    ) {
        if self.v.len() < m {
            for b in [&mut self.v, &mut self.p, &mut self.diag, &mut self.offdiag] {
                b.resize(m, [0.0; LANES]);
            }
            self.x.resize(m * m + 4 * m, 0.0);
        }
        let (diag, offdiag) = (&mut self.diag[..m], &mut self.offdiag[..m]);
        tridiagonalize(
            h,
            m,
            passed,
            &mut self.v,
            &mut self.p,
            &mut self.x,
            diag,
            offdiag,
        );
        // the largest eigenvalues of all lanes at once, then H ≻ 0
        let tops = max_eigenvalues_tridiagonal(diag, offdiag, passed);
        let floor: Lane = std::array::from_fn(|l| definiteness_floor(m, tops[l]));
        let below = counts_below_tridiagonal(diag, offdiag, floor, passed);
        for l in 0..LANES {
            if passed[l] {
                out[l] = accepted(tops[l], below[l]);
            }
        }
    }
}

/// Packs `D'` and `s` for the solvers from an unbalanced matrix (tests only).
#[cfg(test)]
pub(crate) fn balanced(d: &nalgebra::DMatrix<f64>) -> (Vec<f64>, Vec<f64>) {
    let mut db = d.clone();
    let s = crate::linalg::balancing::balance(&mut db);
    (db.as_slice().to_vec(), s)
}
