//! Test helpers shared by the workspace's tests (a dev-dependency only, never published).
//!
//! - An oracle for the inspection matrix `H(D)` of eq 29, `Dᵀ H + H D + I = 0`, that shares
//!   nothing with the solvers under test: the equation in Kronecker form,
//!   `(I ⊗ Dᵀ + Dᵀ ⊗ I) vec H = −vec I` (`vec` stacks the columns;
//!   `vec(A X B) = (Bᵀ ⊗ A) vec X`), solved by dense LU with partial pivoting. It costs
//!   `O(n⁶)`, fine for the sizes of the tests (up to about 40 states).
//! - Seeded test matrices from a fixed linear congruential generator (the same matrices on
//!   every platform and with every version of the random-number crates).
//! - [`systems`]: seeded synthetic chains of rigid bodies on mounts, of any size.

use nalgebra::DMatrix;

pub mod systems;

/// `H` solving `Dᵀ H + H D + I = 0` through its Kronecker form (see the crate docs).
///
/// # Panics
/// If the Kronecker operator is singular: `D` has two eigenvalues `s_k + s_l = 0` (not
/// Hurwitz). A test helper: the panic is the test failing.
pub fn kronecker_lyapunov(d: &DMatrix<f64>) -> DMatrix<f64> {
    let n = d.nrows();
    kronecker_lyapunov_rhs(d, &(-DMatrix::<f64>::identity(n, n)))
}

/// `X` solving `Dᵀ X + X D = C` through its Kronecker form
/// `(I ⊗ Dᵀ + Dᵀ ⊗ I) vec X = vec C`, by dense LU.
///
/// # Panics
/// As [`kronecker_lyapunov`], and if `D` is not square or `C` not of its size.
pub fn kronecker_lyapunov_rhs(d: &DMatrix<f64>, c: &DMatrix<f64>) -> DMatrix<f64> {
    let n = d.nrows();
    assert_eq!(n, d.ncols(), "D must be square");
    assert_eq!(c.shape(), (n, n), "C must be the size of D");
    let i = DMatrix::<f64>::identity(n, n);
    let dt = d.transpose();
    let op = i.kronecker(&dt) + dt.kronecker(&i);
    let rhs = DMatrix::from_column_slice(n * n, 1, c.as_slice());
    let x = op
        .lu()
        .solve(&rhs)
        .expect("the Lyapunov operator of a Hurwitz D is nonsingular");
    DMatrix::from_column_slice(n, n, x.as_slice())
}

/// The largest eigenvalue of the symmetric part of `h` (nalgebra's symmetric eigen solver).
pub fn max_eig(h: &DMatrix<f64>) -> f64 {
    ((h + h.transpose()) * 0.5).symmetric_eigenvalues().max()
}

/// `‖H(D)‖₂` by the Kronecker oracle: [`max_eig`] of [`kronecker_lyapunov`].
pub fn kronecker_norm(d: &DMatrix<f64>) -> f64 {
    max_eig(&kronecker_lyapunov(d))
}

/// A 64-bit linear congruential generator (Knuth's MMIX constants): a fixed, seeded
/// stream for test matrices.
#[derive(Debug, Clone)]
pub struct Lcg(pub u64);

impl Lcg {
    /// The next value, uniform in `[−0.5, 0.5)` (the top 53 bits of the state).
    pub fn next_centered(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// A dense, non-normal Hurwitz matrix `3 (G − Gᵀ) − (Gᵀ G + I)`, `G` with entries uniform in
/// `[−0.5, 0.5)` from [`Lcg`] seeded with `seed`. Its symmetric part `−(GᵀG + I)` is
/// negative definite, so every eigenvalue has real part at most `−1` (for `x` a unit
/// eigenvector, `Re s = xᴴ (A + Aᵀ)/2 x`).
pub fn dense_hurwitz(n: usize, seed: u64) -> DMatrix<f64> {
    let mut rng = Lcg(seed);
    let g = DMatrix::from_fn(n, n, |_, _| rng.next_centered());
    let s = &g - g.transpose();
    s * 3.0 - (g.transpose() * &g + DMatrix::identity(n, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scalar equation `2 d h + 1 = 0`, and the 2-state oscillator `D = [−a, −b; 1, 0]`,
    /// whose `H` solved by hand is `h11 = (1 + b)/(2ab)`, `h12 = 1/(2b)`,
    /// `h22 = a/(2b) + (1 + b)/(2a)`.
    #[test]
    fn oracle_matches_closed_forms() {
        let h = kronecker_lyapunov(&DMatrix::from_element(1, 1, -4.0));
        assert!((h[(0, 0)] - 0.125).abs() < 1e-16);
        let (a, b) = (3.0, 50.0);
        let d = DMatrix::from_row_slice(2, 2, &[-a, -b, 1.0, 0.0]);
        let h = kronecker_lyapunov(&d);
        let want = DMatrix::from_row_slice(
            2,
            2,
            &[
                (1.0 + b) / (2.0 * a * b),
                1.0 / (2.0 * b),
                1.0 / (2.0 * b),
                a / (2.0 * b) + (1.0 + b) / (2.0 * a),
            ],
        );
        assert!((&h - &want).norm() < 1e-14 * want.norm());
    }

    /// On a dense non-normal matrix the oracle's `H` satisfies the equation and is symmetric
    /// positive definite.
    #[test]
    fn oracle_solves_the_equation() {
        for n in [3usize, 8] {
            let d = dense_hurwitz(n, 7);
            let h = kronecker_lyapunov(&d);
            let r = d.transpose() * &h + &h * &d + DMatrix::identity(n, n);
            assert!(r.norm() < 1e-13 * d.norm() * h.norm(), "n = {n}");
            assert!((&h - h.transpose()).norm() < 1e-13 * h.norm());
            assert!(h.clone().cholesky().is_some());
            let s = nalgebra::Schur::new(d).complex_eigenvalues();
            assert!(s.iter().all(|s| s.re <= -1.0 + 1e-12));
        }
    }
}
