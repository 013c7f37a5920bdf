//! Property tests: symmetry and definiteness of K and C, the energy identity, orthogonality
//! of T, zero stiffness under a common rigid motion, and left-right mirror symmetry.

use covib_mount::{Body, Dof, End, Mount, Orientation, System, displacement_transform};
use nalgebra::{DMatrix, DVector, SymmetricEigen, Vector3};
use proptest::prelude::*;

/// One random mount: ends `a`, `b` (0 = ground, i + 1 = body i), attachment points relative
/// to the CoGs, Euler angles, principal stiffness and damping.
#[derive(Debug, Clone)]
struct MountSpec {
    a: usize,
    b: usize,
    ra: [f64; 3],
    rb: [f64; 3],
    angles: [f64; 3],
    k: [f64; 3],
    c: [f64; 3],
}

#[derive(Debug, Clone)]
struct SystemSpec {
    /// Kept DOFs of each body as a bit mask over `Dof::ALL` (1..=63).
    masks: Vec<u8>,
    mounts: Vec<MountSpec>,
}

fn point() -> impl Strategy<Value = [f64; 3]> {
    prop::array::uniform3(-2.0..2.0f64)
}

/// A mount between two distinct ends among `n_ends` (ground included when `ground`).
fn mount_spec(nb: usize, ground: bool) -> impl Strategy<Value = MountSpec> {
    let n_ends = if ground { nb + 1 } else { nb };
    let first = if ground { 0 } else { 1 };
    (
        0..n_ends,
        1..n_ends,
        point(),
        point(),
        prop::array::uniform3(-4.0..4.0f64),
        prop::array::uniform3(0.0..1.0e4f64),
        prop::array::uniform3(0.0..1.0e2f64),
    )
        .prop_map(move |(a, d, ra, rb, angles, k, c)| MountSpec {
            a: a + first,
            b: (a + d) % n_ends + first,
            ra,
            rb,
            angles,
            k,
            c,
        })
}

fn system_spec() -> impl Strategy<Value = SystemSpec> {
    (1usize..=3).prop_flat_map(|nb| {
        (
            prop::collection::vec(1u8..=63, nb),
            prop::collection::vec(mount_spec(nb, true), 1..8),
        )
            .prop_map(|(masks, mounts)| SystemSpec { masks, mounts })
    })
}

fn dofs_of(mask: u8) -> Vec<Dof> {
    Dof::ALL
        .into_iter()
        .filter(|d| mask & (1 << d.index()) != 0)
        .collect()
}

fn end(i: usize, r: [f64; 3]) -> End {
    if i == 0 {
        End::ground()
    } else {
        End::body(format!("b{}", i - 1), r)
    }
}

fn build(spec: &SystemSpec) -> System {
    let mut sys = System::new();
    for (i, &mask) in spec.masks.iter().enumerate() {
        let b = Body::with_principal_inertia(
            format!("b{i}"),
            2.0 + i as f64,
            [1.0, 2.0, 3.0],
            &dofs_of(mask),
        );
        sys.add_body(b.unwrap()).unwrap();
    }
    for (j, m) in spec.mounts.iter().enumerate() {
        let o = Orientation::euler(m.angles[0], m.angles[1], m.angles[2]).unwrap();
        let mount =
            Mount::new(format!("m{j}"), end(m.a, m.ra), end(m.b, m.rb), o, m.k, m.c).unwrap();
        sys.add_mount(mount).unwrap();
    }
    sys
}

fn min_eigenvalue(a: &DMatrix<f64>) -> f64 {
    SymmetricEigen::new(a.clone()).eigenvalues.min()
}

/// The deformation Δ = E_s q_s − E_b q_b of mount `m` (eq 7), computed end by end from the
/// public displacement transform, independently of the assembly.
fn deformation(sys: &System, spec: &MountSpec, q: &DVector<f64>) -> Vector3<f64> {
    let mut offsets = vec![0];
    for b in sys.bodies() {
        offsets.push(offsets.last().unwrap() + b.ndof());
    }
    let disp = |i: usize, r: [f64; 3]| -> Vector3<f64> {
        if i == 0 {
            return Vector3::zeros();
        }
        let body = &sys.bodies()[i - 1];
        let dofs: Vec<Dof> = body.dofs().iter().collect();
        let e = displacement_transform(&Vector3::from(r), &dofs);
        e * q.rows(offsets[i - 1], body.ndof())
    };
    disp(spec.a, spec.ra) - disp(spec.b, spec.rb)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// K and C are exactly symmetric and positive semi-definite.
    #[test]
    fn k_and_c_symmetric_psd(spec in system_spec()) {
        let asm = build(&spec).assemble().unwrap();
        for a in [&asm.k, &asm.c] {
            prop_assert_eq!(a, &a.transpose());
            let tol = 1e-12 * a.norm() * a.nrows() as f64;
            prop_assert!(min_eigenvalue(a) >= -tol, "min eigenvalue {} < -{}", min_eigenvalue(a), tol);
        }
        prop_assert!(min_eigenvalue(&asm.m) > 0.0);
    }

    /// Energy identity: qᵀ K q = Σ_mounts Δᵀ K_g Δ and likewise for C (eqs 7, 12-15).
    #[test]
    fn quadratic_form_is_sum_of_mount_energies(
        spec in system_spec(),
        raw in prop::collection::vec(-1.0..1.0f64, 18),
    ) {
        let sys = build(&spec);
        let asm = sys.assemble().unwrap();
        let q = DVector::from_iterator(asm.ndof(), raw.into_iter().take(asm.ndof()));
        let (mut ek, mut ec, mut scale) = (0.0, 0.0, 0.0);
        for (m, ms) in sys.mounts().iter().zip(&spec.mounts) {
            let d = deformation(&sys, ms, &q);
            ek += (d.transpose() * m.global_stiffness() * d)[0];
            ec += (d.transpose() * m.global_damping() * d)[0];
            scale += d.norm_squared() * m.stiffness().amax();
        }
        let qkq = (q.transpose() * &asm.k * &q)[0];
        let qcq = (q.transpose() * &asm.c * &q)[0];
        prop_assert!((qkq - ek).abs() <= 1e-10 * (scale + 1e-300), "{} vs {}", qkq, ek);
        prop_assert!((qcq - ec).abs() <= 1e-10 * (scale + 1e-300), "{} vs {}", qcq, ec);
    }

    /// T is a rotation: TᵀT = I and det T = 1; K_g has the principal stiffnesses as
    /// eigenvalues (trace and determinant preserved).
    #[test]
    fn t_is_a_rotation(angles in prop::array::uniform3(-10.0..10.0f64), k in prop::array::uniform3(0.0..1.0e4f64)) {
        let o = Orientation::euler(angles[0], angles[1], angles[2]).unwrap();
        let t = o.matrix();
        prop_assert!((t.transpose() * t - nalgebra::Matrix3::identity()).amax() < 1e-14);
        prop_assert!((t.determinant() - 1.0).abs() < 1e-14);
        let kg = o.to_global(&Vector3::from(k));
        let mut eig: Vec<f64> = SymmetricEigen::new(kg).eigenvalues.iter().copied().collect();
        eig.sort_by(f64::total_cmp);
        let mut kk = k;
        kk.sort_by(f64::total_cmp);
        for (a, b) in eig.iter().zip(kk) {
            prop_assert!((a - b).abs() < 1e-11 * 1.0e4);
        }
    }

    /// Moving every body by one common rigid motion deforms no mount (no ground mounts, all
    /// six DOFs kept): K q = 0 and C q = 0. Mount points are drawn globally and expressed
    /// relative to each body's CoG, r = X − p_b.
    #[test]
    fn common_rigid_motion_is_a_zero_mode(
        positions in prop::collection::vec(point(), 3),
        mounts in prop::collection::vec((0usize..3, 1usize..3, point(), prop::array::uniform3(-4.0..4.0f64),
            prop::array::uniform3(0.0..1.0e4f64)), 1..10),
        t in prop::array::uniform3(-0.1..0.1f64),
        theta in prop::array::uniform3(-0.1..0.1f64),
    ) {
        let mut sys = System::new();
        for (i, p) in positions.iter().enumerate() {
            let b = Body::with_principal_inertia(format!("b{i}"), 1.0, [1.0; 3], &Dof::ALL).unwrap();
            sys.add_body(b.at(*p).unwrap()).unwrap();
        }
        for (j, (a, d, x, angles, k)) in mounts.iter().enumerate() {
            let (a, b) = (*a, (a + d) % 3);
            let x = Vector3::from(*x);
            let ra = x - Vector3::from(positions[a]);
            let rb = x - Vector3::from(positions[b]);
            let o = Orientation::euler(angles[0], angles[1], angles[2]).unwrap();
            let m = Mount::new(format!("m{j}"), End::body(format!("b{a}"), ra), End::body(format!("b{b}"), rb), o, *k, *k);
            sys.add_mount(m.unwrap()).unwrap();
        }
        let asm = sys.assemble().unwrap();
        let q = sys.rigid_motion(&Vector3::from(t), &Vector3::from(theta));
        for a in [&asm.k, &asm.c] {
            let r = a * &q;
            prop_assert!(r.norm() <= 1e-12 * a.norm() * q.norm(), "|Kq| = {}", r.norm());
        }
        // Not vacuous: moving one body alone does deform its mounts.
        let mut q1 = DVector::zeros(asm.ndof());
        q1.rows_mut(0, 6).copy_from(&q.rows(0, 6));
        let touches_b0 = mounts.iter().any(|(a, d, _, _, k)| (*a == 0 || (a + d) % 3 == 0) && k.iter().any(|&v| v > 1.0));
        if touches_b0 && (t.iter().chain(&theta)).any(|v| v.abs() > 1e-3) {
            prop_assert!((q1.transpose() * &asm.k * &q1)[0] > 0.0);
        }
    }

    /// The vehicle case: bodies keeping (z, α, β) with CoGs in the plane z = 0 and vertical
    /// mounts between them: a common heave, roll and pitch deforms nothing.
    #[test]
    fn common_bounce_roll_pitch_is_a_zero_mode(
        positions in prop::collection::vec(prop::array::uniform2(-3.0..3.0f64), 3),
        mounts in prop::collection::vec((0usize..3, 1usize..3, prop::array::uniform2(-3.0..3.0f64), 1.0..1.0e6f64), 1..10),
        tz in -0.1..0.1f64,
        th in prop::array::uniform2(-0.1..0.1f64),
    ) {
        let mut sys = System::new();
        for (i, p) in positions.iter().enumerate() {
            let b = Body::with_principal_inertia(format!("b{i}"), 1.0, [1.0, 1.0, 0.0], &[Dof::Z, Dof::Alpha, Dof::Beta]).unwrap();
            sys.add_body(b.at([p[0], p[1], 0.0]).unwrap()).unwrap();
        }
        for (j, (a, d, x, k)) in mounts.iter().enumerate() {
            let (a, b) = (*a, (a + d) % 3);
            let ra = [x[0] - positions[a][0], x[1] - positions[a][1], 0.0];
            let rb = [x[0] - positions[b][0], x[1] - positions[b][1], 0.0];
            let m = Mount::vertical(format!("m{j}"), End::body(format!("b{a}"), ra), End::body(format!("b{b}"), rb), *k, 1.0);
            sys.add_mount(m.unwrap()).unwrap();
        }
        let asm = sys.assemble().unwrap();
        let q = sys.rigid_motion(&Vector3::new(0.0, 0.0, tz), &Vector3::new(th[0], th[1], 0.0));
        let r = &asm.k * &q;
        prop_assert!(r.norm() <= 1e-12 * asm.k.norm() * q.norm(), "|Kq| = {}", r.norm());
    }

    /// Mirroring the layout left-right (y → −y: points mirrored, Euler angles negated, since
    /// P T P = R_z(−ψ) R_x(−θ) R_z(−φ) for P = diag(1, −1, 1)) leaves bounce and pitch
    /// stiffness unchanged; in full, K' = S K S with S = −1 on y, α, γ and +1 on x, z, β.
    #[test]
    fn mirror_left_right(spec in system_spec()) {
        let mut mirrored = spec.clone();
        for m in &mut mirrored.mounts {
            m.ra[1] = -m.ra[1];
            m.rb[1] = -m.rb[1];
            m.angles = [-m.angles[0], -m.angles[1], -m.angles[2]];
        }
        let sys = build(&spec);
        let a = sys.assemble().unwrap();
        let b = build(&mirrored).assemble().unwrap();
        let mut s = Vec::new();
        for body in sys.bodies() {
            for d in body.dofs().iter() {
                s.push(if matches!(d, Dof::Y | Dof::Alpha | Dof::Gamma) { -1.0 } else { 1.0 });
            }
        }
        let s = DMatrix::from_diagonal(&DVector::from_vec(s));
        for (x, y) in [(&a.k, &b.k), (&a.c, &b.c)] {
            let tol = 1e-12 * (x.norm() + 1.0);
            prop_assert!((&s * x * &s - y).amax() <= tol);
            for body in sys.bodies() {
                let i = sys.body_index(body.name()).unwrap();
                let off = a.bodies[i].offset;
                for d in [Dof::Z, Dof::Beta] {
                    if let Some(p) = body.dofs().position(d) {
                        prop_assert!((x[(off + p, off + p)] - y[(off + p, off + p)]).abs() <= tol);
                    }
                }
            }
        }
    }
}
