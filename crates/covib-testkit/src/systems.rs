//! Seeded synthetic systems of rigid bodies on mounts, built directly as
//! [`covib_mount::Assembly`] values (no covib-mount geometry): for the tests and the benches
//! of the coupling analysis at sizes other than the truck's.
//!
//! A mount of stiffness `k` and damping `c` with row `e` (deformation `Δ = e q`) adds
//! `k eᵀ e` to `K` and `c eᵀ e` to `C` (docs/MODEL.md §1). A vertical mount at plan point
//! `(x, y)` from a body's centre of gravity has the row `(1, y, −x)` on that body's
//! `(z, α, β)`.

use covib_mount::{Assembly, BodyBlock};
use nalgebra::{DMatrix, DVector};

use crate::Lcg;

/// An assembly from bodies `(name, ndof)` (in `q` order) and global matrices.
pub fn assembly(
    bodies: &[(&str, usize)],
    m: DMatrix<f64>,
    c: DMatrix<f64>,
    k: DMatrix<f64>,
) -> Assembly {
    let mut offset = 0;
    let bodies = bodies
        .iter()
        .map(|&(name, ndof)| {
            let b = BodyBlock {
                name: name.to_string(),
                offset,
                ndof,
            };
            offset += ndof;
            b
        })
        .collect();
    Assembly { bodies, m, c, k }
}

/// Adds a mount of stiffness `k` and damping `c` with rows `e_s` on body `s` and `e_b` on
/// body `b` (`None` = ground): deformation `Δ = e_s q_s − e_b q_b`.
pub fn add_mount(
    asm: &mut Assembly,
    s: usize,
    e_s: &[f64],
    b: Option<(usize, &[f64])>,
    k: f64,
    c: f64,
) {
    let n = asm.m.nrows();
    let mut e = vec![0.0; n];
    let os = asm.bodies[s].offset;
    for (i, v) in e_s.iter().enumerate() {
        e[os + i] += v;
    }
    if let Some((b, e_b)) = b {
        let ob = asm.bodies[b].offset;
        for (i, v) in e_b.iter().enumerate() {
            e[ob + i] -= v;
        }
    }
    for i in 0..n {
        for j in 0..n {
            asm.k[(i, j)] += k * e[i] * e[j];
            asm.c[(i, j)] += c * e[i] * e[j];
        }
    }
}

impl Lcg {
    /// The next value, uniform in `[lo, hi)`.
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * (self.next_centered() + 0.5)
    }

    /// The next value, log-uniform in `[lo, hi)`.
    pub fn log_uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.uniform(lo.ln(), hi.ln()).exp()
    }
}

/// A seeded chain of `bodies` rigid bodies with three DOFs `(z, α, β)` each, `6·bodies`
/// states: body `b0` (the basis) on four ground mounts, every other body `b1, b2, …` on
/// four mounts to the basis and, from `b2` on, two more to the body before it (so the
/// sprung bodies interact). Every plan position, mass, inertia, stiffness (log-uniform
/// 3·10⁴..5·10⁶ N/m) and damping ratio of a mount (`c = k·τ`, `τ` log-uniform
/// 3·10⁻⁴..3·10⁻² s) is drawn from [`Lcg`] seeded with `seed`: no symmetry, so nothing
/// decouples, and the damping, positive on mounts at four independent points per body,
/// makes the system asymptotically stable.
///
/// # Panics
/// If `bodies` is 0.
pub fn body_chain(bodies: usize, seed: u64) -> Assembly {
    assert!(bodies > 0, "a chain has a basis");
    let mut rng = Lcg(seed);
    let names: Vec<String> = (0..bodies).map(|i| format!("b{i}")).collect();
    let blocks: Vec<(&str, usize)> = names.iter().map(|n| (n.as_str(), 3)).collect();
    let n = 3 * bodies;
    let mut diag = Vec::with_capacity(n);
    for _ in 0..bodies {
        let mass = rng.log_uniform(300.0, 20_000.0);
        diag.push(mass);
        diag.push(mass * rng.uniform(0.1, 0.6));
        diag.push(mass * rng.uniform(0.3, 2.0));
    }
    let mut asm = assembly(
        &blocks,
        DMatrix::from_diagonal(&DVector::from_vec(diag)),
        DMatrix::zeros(n, n),
        DMatrix::zeros(n, n),
    );
    let mount = |rng: &mut Lcg, asm: &mut Assembly, s: usize, b: Option<usize>| {
        let (x, y) = (rng.uniform(-2.5, 2.5), rng.uniform(-1.2, 1.2));
        let e_s = [1.0, y, -x];
        let (bx, by) = (x + rng.uniform(-3.0, 3.0), y + rng.uniform(-0.3, 0.3));
        let e_b = [1.0, by, -bx];
        let k = rng.log_uniform(3e4, 5e6);
        let c = k * rng.log_uniform(3e-4, 3e-2);
        add_mount(asm, s, &e_s, b.map(|b| (b, &e_b[..])), k, c);
    };
    for _ in 0..4 {
        mount(&mut rng, &mut asm, 0, None);
    }
    for s in 1..bodies {
        for _ in 0..4 {
            mount(&mut rng, &mut asm, s, Some(0));
        }
        if s >= 2 {
            for _ in 0..2 {
                mount(&mut rng, &mut asm, s, Some(s - 1));
            }
        }
    }
    asm
}

/// The names of [`body_chain`]'s bodies: the basis `"b0"` and the sprung `"b1"`, `"b2"`, ….
pub fn chain_names(bodies: usize) -> (String, Vec<String>) {
    (
        "b0".to_string(),
        (1..bodies).map(|i| format!("b{i}")).collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `K` and `C` are symmetric (to round-off: `k e_i e_j` rounds in another order than `k e_j e_i`), `K` positive definite (four independent mounts per body),
    /// the same seed gives the same bits and another seed other values.
    #[test]
    fn chain_is_symmetric_definite_and_seeded() {
        for bodies in [1usize, 2, 6] {
            let a = body_chain(bodies, 5);
            assert_eq!(a.m.nrows(), 3 * bodies);
            assert!((&a.k - a.k.transpose()).norm() <= 1e-15 * a.k.norm());
            assert!((&a.c - a.c.transpose()).norm() <= 1e-15 * a.c.norm());
            assert!(a.k.clone().cholesky().is_some(), "{bodies} bodies");
            assert_eq!(a.k, body_chain(bodies, 5).k);
            assert_ne!(a.k, body_chain(bodies, 6).k);
        }
    }
}
