//! Test systems built directly as `Assembly` values (the independent Lyapunov solve is
//! covib-testkit's Kronecker form).
#![allow(dead_code)]

use covib_coupling::StateSpace;
use covib_mount::Assembly;
use covib_testkit::kronecker_norm;
pub use covib_testkit::systems::{add_mount, assembly};
use nalgebra::DMatrix;
use rand::Rng;
use rand_chacha::ChaCha8Rng;

/// Chassis `m1` on a ground spring-damper `(k1, c1)`, one sprung mass `m2` on `(k2, c2)`:
/// `M = diag(m1, m2)`, `K = [k1 + k2, -k2; -k2, k2]`, `C` alike.
pub fn two_mass(m1: f64, m2: f64, k1: f64, c1: f64, k2: f64, c2: f64) -> Assembly {
    assembly(
        &[("chassis", 1), ("sprung", 1)],
        DMatrix::from_row_slice(2, 2, &[m1, 0.0, 0.0, m2]),
        DMatrix::from_row_slice(2, 2, &[c1 + c2, -c2, -c2, c2]),
        DMatrix::from_row_slice(2, 2, &[k1 + k2, -k2, -k2, k2]),
    )
}

/// A random SPD mass block.
fn random_spd(rng: &mut ChaCha8Rng, n: usize, scale: f64) -> DMatrix<f64> {
    let g = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
    (&g * g.transpose() + DMatrix::identity(n, n) * (0.5 * n as f64)) * scale
}

fn random_row(rng: &mut ChaCha8Rng, n: usize) -> Vec<f64> {
    (0..n).map(|_| rng.random_range(-1.0..1.0)).collect()
}

/// A random basis with `sprung.len()` sprung bodies (DOF counts given), each joined to the
/// basis by `nb + ns` mounts with random rows, the basis on `nb + 1` ground mounts; damping
/// per mount a random multiple of its stiffness (non-proportional), so the system is
/// asymptotically stable.
pub fn random_layout(rng: &mut ChaCha8Rng, nb: usize, sprung: &[usize]) -> Assembly {
    let mut bodies = vec![("basis".to_string(), nb)];
    for (i, &n) in sprung.iter().enumerate() {
        bodies.push((format!("s{i}"), n));
    }
    let names: Vec<(&str, usize)> = bodies.iter().map(|(s, n)| (s.as_str(), *n)).collect();
    let ntot: usize = names.iter().map(|b| b.1).sum();
    let mut m = DMatrix::zeros(ntot, ntot);
    let mut off = 0;
    for &(_, n) in &names {
        let scale = rng.random_range(0.5..5.0);
        m.view_mut((off, off), (n, n))
            .copy_from(&random_spd(rng, n, scale));
        off += n;
    }
    let mut asm = assembly(
        &names,
        m,
        DMatrix::zeros(ntot, ntot),
        DMatrix::zeros(ntot, ntot),
    );
    for _ in 0..nb + 1 {
        let e = random_row(rng, nb);
        let k = rng.random_range(1.0..20.0);
        let c = k * rng.random_range(0.05..0.3);
        add_mount(&mut asm, 0, &e, None, k, c);
    }
    for (i, &n) in sprung.iter().enumerate() {
        for _ in 0..nb + n {
            let es = random_row(rng, n);
            let eb = random_row(rng, nb);
            let k = rng.random_range(1.0..20.0);
            let c = k * rng.random_range(0.05..0.3);
            add_mount(&mut asm, i + 1, &es, Some((0, &eb)), k, c);
        }
    }
    asm
}

/// The 18-state truck of docs/MODEL.md §3 at baseline: chassis (basis, on 4 ground suspensions),
/// cab (4 mounts), carriage (8 mounts), each with DOFs (z, α, β); all mounts vertical, a
/// spring at plan point (x, y) relative to a body's CoG has row (1, y, -x).
pub fn truck() -> Assembly {
    truck_with(0.977, 1.0)
}

/// [`truck`] with the front cab mounts at `x = front_cab_x` from the cab's CoG (baseline
/// 0.977 m; the parameter `l11`) and every damping coefficient times `damping`.
pub fn truck_with(front_cab_x: f64, damping: f64) -> Assembly {
    let m = DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![
        3500.0, 800.0, 20000.0, 2280.0, 314.0, 478.0, 10000.0, 1257.0, 1519.0,
    ]));
    let mut asm = assembly(
        &[("chassis", 3), ("cab", 3), ("carriage", 3)],
        m,
        DMatrix::zeros(9, 9),
        DMatrix::zeros(9, 9),
    );
    let row = |x: f64, y: f64| [1.0, y, -x];
    let (l1, l2, l3, l4, l5, l6) = (3.2, 0.875, 0.9, 0.9, 2.704, 0.2);
    for (x, y, k, c) in [
        (l1, l3, 595390.0, 12000.0),
        (l1, -l3, 595390.0, 12000.0),
        (-l2, l4, 1552200.0, 24000.0),
        (-l2, -l4, 1552200.0, 24000.0),
    ] {
        add_mount(&mut asm, 0, &row(x, y), None, k, c * damping);
    }
    for (x, y, k, c) in [
        (front_cab_x, 0.8, 48000.0, 5300.0),
        (front_cab_x, -0.8, 48000.0, 5300.0),
        (-0.977, 0.8, 30000.0, 6100.0),
        (-0.977, -0.8, 30000.0, 6100.0),
    ] {
        add_mount(
            &mut asm,
            1,
            &row(x, y),
            Some((0, &row(l5 + x, y))),
            k,
            c * damping,
        );
    }
    for (x, y) in [
        (2.0, 1.0),
        (2.0, -1.0),
        (1.1, 1.0),
        (1.1, -1.0),
        (-1.1, 1.0),
        (-1.1, -1.0),
        (-2.0, 1.0),
        (-2.0, -1.0),
    ] {
        add_mount(
            &mut asm,
            2,
            &row(x, y),
            Some((0, &row(-l6 + x, y))),
            4.83e6,
            1300.0 * damping,
        );
    }
    asm
}

/// A random Hurwitz matrix: a Gaussian matrix shifted so that its spectral abscissa is
/// `-shift` (mixed real and complex eigenvalues, non-normal).
pub fn random_hurwitz(rng: &mut ChaCha8Rng, n: usize, shift: f64) -> DMatrix<f64> {
    let g = DMatrix::from_fn(n, n, |_, _| rng.random_range(-1.0..1.0));
    let schur = nalgebra::Schur::try_new(g.clone(), f64::EPSILON, 100_000).expect("Schur");
    let abscissa = schur
        .complex_eigenvalues()
        .iter()
        .fold(f64::NEG_INFINITY, |m, s| m.max(s.re));
    g - DMatrix::identity(n, n) * (abscissa + shift)
}

/// Relative difference `‖a - b‖_F / ‖b‖_F`.
pub fn rel(a: &DMatrix<f64>, b: &DMatrix<f64>) -> f64 {
    (a - b).norm() / b.norm()
}

/// `‖H‖₂` by the Kronecker solve for `D_coupled` and then each `D − A_i` of a design, each
/// with `κ = 2‖D‖_F ‖H(D)‖₂`, the Lyapunov operator's condition estimate.
pub struct KroneckerNorms {
    /// `(‖H‖₂, κ)`, `D_coupled` first.
    pub norms: Vec<(f64, f64)>,
}

impl KroneckerNorms {
    pub fn of(asm: &Assembly, basis: &str, sprung: &[&str]) -> Self {
        let ss = StateSpace::new(asm, basis, sprung).unwrap();
        let d = ss.d_coupled();
        let one = |m: &DMatrix<f64>| {
            let h = kronecker_norm(m);
            (h, 2.0 * m.norm() * h)
        };
        let norms = std::iter::once(one(d))
            .chain((0..ss.n_couplings()).map(|i| one(&(d - ss.a(i).unwrap()))))
            .collect();
        KroneckerNorms { norms }
    }

    /// `λ_i = ‖H(D)‖₂ / ‖H(D − A_i)‖₂` (eq 30).
    pub fn lambda(&self) -> Vec<f64> {
        let h = self.norms[0].0;
        self.norms[1..].iter().map(|(hi, _)| h / hi).collect()
    }

    /// The first-order bound on the relative error of `‖H‖₂` from a backward-stable solve,
    /// `ε κ`, the largest over the design's matrices.
    pub fn conditioning_tolerance(&self) -> f64 {
        f64::EPSILON * self.norms.iter().map(|n| n.1).fold(0.0, f64::max)
    }
}
