//! Assembly against stiffness matrices worked out by hand.
//!
//! Reference for the single-body cases: the potential energy of vertical springs under a
//! rigid plate, `V = ½ Σ_i k_i (z + y_i α − x_i β)²` (small rotations, right-hand rule:
//! a roll α about x lifts points with y > 0, a pitch β about y lowers points with x > 0),
//! whose Hessian gives `K_zz = Σk`, `K_zα = Σk y`, `K_zβ = −Σk x`, `K_αα = Σk y²`,
//! `K_ββ = Σk x²`, `K_αβ = −Σk x y` (e.g. Gillespie, *Fundamentals of Vehicle Dynamics*,
//! ch. 5, ride rates). The numbers below were summed by hand.

use approx::assert_relative_eq;
use covib_mount::{Body, Dof, End, Mount, Orientation, System};
use nalgebra::{DMatrix, Matrix3, SymmetricEigen, Vector3};

const ZAB: [Dof; 3] = [Dof::Z, Dof::Alpha, Dof::Beta];

fn plate() -> Body {
    Body::with_principal_inertia("plate", 100.0, [8.0, 20.0, 0.0], &ZAB).unwrap()
}

#[test]
fn asymmetric_four_spring_layout_by_hand() {
    // k (N/m) at (x, y) (m).
    let springs = [
        (1000.0, 1.0, 0.5),
        (2000.0, 1.0, -0.5),
        (3000.0, -2.0, 0.6),
        (4000.0, -2.0, -0.4),
    ];
    let mut sys = System::new();
    sys.add_body(plate()).unwrap();
    for (i, &(k, x, y)) in springs.iter().enumerate() {
        let m = Mount::vertical(
            format!("s{i}"),
            End::body("plate", [x, y, 0.0]),
            End::ground(),
            k,
            k / 100.0,
        );
        sys.add_mount(m.unwrap()).unwrap();
    }
    let asm = sys.assemble().unwrap();
    // Σk = 10000; Σky = 500 − 1000 + 1800 − 1600 = −300; Σkx = 1000 + 2000 − 6000 − 8000 =
    // −11000; Σky² = 250 + 500 + 1080 + 640 = 2470; Σkx² = 1000 + 2000 + 12000 + 16000 =
    // 31000; Σkxy = 500 − 1000 − 3600 + 3200 = −900.
    #[rustfmt::skip]
    let expect = DMatrix::from_row_slice(3, 3, &[
        10000.0,  -300.0, 11000.0,
         -300.0,  2470.0,   900.0,
        11000.0,   900.0, 31000.0,
    ]);
    assert_relative_eq!(asm.k, expect, max_relative = 1e-14, epsilon = 1e-9);
    // Damping c = k/100 in every spring: C = K/100.
    assert_relative_eq!(asm.c, expect / 100.0, max_relative = 1e-14, epsilon = 1e-11);
    assert_eq!(
        asm.m,
        DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![100.0, 8.0, 20.0]))
    );
    assert_eq!(asm.bodies.len(), 1);
    assert_eq!(asm.bodies[0].range(), 0..3);
}

/// Textbook two-mass chain (e.g. Rao, *Mechanical Vibrations*, §5.2): ground –k1– m1 –k2– m2
/// gives M = diag(m1, m2), K = [k1 + k2, −k2; −k2, k2]. The (s, s) block holds both springs
/// touching m1, and the coupling block of the paper, K_12 = k2, enters K with a minus sign.
#[test]
fn two_mass_chain() {
    let (m1, m2, k1, k2, c1, c2) = (3.0, 2.0, 500.0, 200.0, 7.0, 5.0);
    let mut sys = System::new();
    sys.add_body(Body::with_principal_inertia("m1", m1, [1.0; 3], &[Dof::Z]).unwrap())
        .unwrap();
    sys.add_body(Body::with_principal_inertia("m2", m2, [1.0; 3], &[Dof::Z]).unwrap())
        .unwrap();
    sys.add_mount(Mount::vertical("k1", End::body("m1", [0.0; 3]), End::ground(), k1, c1).unwrap())
        .unwrap();
    // Second end first: the order of the ends must not matter.
    sys.add_mount(
        Mount::vertical(
            "k2",
            End::body("m2", [0.3, 0.0, 0.0]),
            End::body("m1", [0.0; 3]),
            k2,
            c2,
        )
        .unwrap(),
    )
    .unwrap();
    let asm = sys.assemble().unwrap();
    assert_eq!(asm.m, DMatrix::from_row_slice(2, 2, &[m1, 0.0, 0.0, m2]));
    assert_eq!(
        asm.k,
        DMatrix::from_row_slice(2, 2, &[k1 + k2, -k2, -k2, k2])
    );
    assert_eq!(
        asm.c,
        DMatrix::from_row_slice(2, 2, &[c1 + c2, -c2, -c2, c2])
    );
    let (a, b) = (asm.body_index("m1").unwrap(), asm.body_index("m2").unwrap());
    assert_eq!(asm.stiffness_block(a, b).unwrap()[(0, 0)], k2);
    assert_eq!(asm.stiffness_block(a, a).unwrap()[(0, 0)], k1 + k2);
    assert_eq!(asm.damping_block(b, a).unwrap()[(0, 0)], c2);
    assert_eq!(asm.mass_block(b).unwrap()[(0, 0)], m2);
    assert_eq!(asm.body_index("nope"), None);
    assert_eq!(asm.ndof(), 2);
}

/// A vertical mount between two (z, α, β) bodies: with e = (1, r_y, −r_x),
/// K_sb = k e_s e_bᵀ (docs/MODEL.md §1), here e_s = (1, 0.5, −1), e_b = (1, 0.5, −3.7), k = 2.
#[test]
fn body_to_body_coupling_block_by_hand() {
    let mut sys = System::new();
    sys.add_body(Body::with_principal_inertia("cab", 10.0, [1.0, 2.0, 0.0], &ZAB).unwrap())
        .unwrap();
    sys.add_body(Body::with_principal_inertia("cha", 30.0, [3.0, 4.0, 0.0], &ZAB).unwrap())
        .unwrap();
    let m = Mount::vertical(
        "m",
        End::body("cab", [1.0, 0.5, 0.0]),
        End::body("cha", [3.7, 0.5, 0.0]),
        2.0,
        0.0,
    );
    sys.add_mount(m.unwrap()).unwrap();
    let asm = sys.assemble().unwrap();
    #[rustfmt::skip]
    let k_sb = DMatrix::from_row_slice(3, 3, &[
         2.0,  1.0, -7.4,
         1.0,  0.5, -3.7,
        -2.0, -1.0,  7.4,
    ]);
    #[rustfmt::skip]
    let k_ss = DMatrix::from_row_slice(3, 3, &[
         2.0,  1.0, -2.0,
         1.0,  0.5, -1.0,
        -2.0, -1.0,  2.0,
    ]);
    // e_b e_bᵀ · 2: 3.7 · 2 = 7.4, 3.7² · 2 = 27.38.
    #[rustfmt::skip]
    let k_bb = DMatrix::from_row_slice(3, 3, &[
         2.0,  1.0,  -7.4,
         1.0,  0.5,  -3.7,
        -7.4, -3.7,  27.38,
    ]);
    assert_relative_eq!(asm.stiffness_block(0, 1).unwrap(), k_sb, epsilon = 1e-12);
    assert_relative_eq!(
        asm.stiffness_block(1, 0).unwrap(),
        k_sb.transpose(),
        epsilon = 1e-12
    );
    assert_relative_eq!(
        asm.k.view((0, 3), (3, 3)).into_owned(),
        -k_sb,
        epsilon = 1e-12
    );
    assert_relative_eq!(asm.stiffness_block(0, 0).unwrap(), k_ss, epsilon = 1e-12);
    assert_relative_eq!(asm.stiffness_block(1, 1).unwrap(), k_bb, epsilon = 1e-12);
    assert_eq!(asm.c, DMatrix::zeros(6, 6));
}

/// A horizontal spring k_x at height h above the CoG of a body keeping (x, β): the point
/// moves by u_x = x + h β, so K = k [1, h; h, h²].
#[test]
fn horizontal_spring_above_cog_couples_surge_and_pitch() {
    let (k, h) = (400.0, 0.25);
    let mut sys = System::new();
    sys.add_body(Body::with_principal_inertia("b", 1.0, [1.0; 3], &[Dof::Beta, Dof::X]).unwrap())
        .unwrap();
    let m = Mount::new(
        "h",
        End::ground(),
        End::body("b", [0.0, 0.0, h]),
        Orientation::identity(),
        [k, 0.0, 0.0],
        [0.0; 3],
    );
    sys.add_mount(m.unwrap()).unwrap();
    let asm = sys.assemble().unwrap();
    assert_eq!(
        asm.k,
        DMatrix::from_row_slice(2, 2, &[400.0, 100.0, 100.0, 25.0])
    );
}

/// A rotated mount to the ground at the CoG of a body keeping (x, y, z): K equals K_g,
/// whose eigenvalues are the principal stiffnesses and whose eigenvectors are the columns
/// of T (the local axes in global coordinates).
#[test]
fn rotated_mount_eigenpairs_are_principal_axes() {
    let o = Orientation::euler(0.4, 0.9, -1.3).unwrap();
    let kp = Vector3::new(1.0e3, 2.0e3, 5.0e3);
    let cp = Vector3::new(3.0, 1.0, 2.0);
    let mut sys = System::new();
    sys.add_body(
        Body::with_principal_inertia("b", 1.0, [1.0; 3], &[Dof::X, Dof::Y, Dof::Z]).unwrap(),
    )
    .unwrap();
    sys.add_mount(Mount::new("r", End::body("b", [0.0; 3]), End::ground(), o, kp, cp).unwrap())
        .unwrap();
    let asm = sys.assemble().unwrap();
    let t = o.matrix();
    let k3 = Matrix3::from_iterator(asm.k.iter().copied());
    let c3 = Matrix3::from_iterator(asm.c.iter().copied());
    for i in 0..3 {
        let ti = t.column(i).into_owned();
        assert_relative_eq!(k3 * ti, kp[i] * ti, epsilon = 1e-9);
        assert_relative_eq!(c3 * ti, cp[i] * ti, epsilon = 1e-12);
    }
    // Independent check with a symmetric eigensolver: sorted eigenvalues = sorted k, and each
    // eigenvector is ± the matching column of T.
    let eig = SymmetricEigen::new(k3);
    let mut pairs: Vec<(f64, Vector3<f64>)> = (0..3)
        .map(|i| (eig.eigenvalues[i], eig.eigenvectors.column(i).into_owned()))
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (i, (lambda, v)) in pairs.iter().enumerate() {
        assert_relative_eq!(*lambda, kp[i], max_relative = 1e-12);
        assert_relative_eq!(v.dot(&t.column(i)).abs(), 1.0, epsilon = 1e-12);
    }
}

/// Products of inertia between kept rotations enter M_b (docs/MODEL.md §1: I restricted to the
/// kept DOFs), and translations and rotations do not couple at the CoG.
#[test]
fn mass_block_with_products_of_inertia() {
    let i = Matrix3::new(10.0, -1.0, -2.0, -1.0, 20.0, -3.0, -2.0, -3.0, 30.0);
    let mut sys = System::new();
    sys.add_body(Body::new("b", 5.0, i, &Dof::ALL).unwrap())
        .unwrap();
    let asm = sys.assemble().unwrap();
    #[rustfmt::skip]
    let expect = DMatrix::from_row_slice(6, 6, &[
        5.0, 0.0, 0.0,  0.0,  0.0,  0.0,
        0.0, 5.0, 0.0,  0.0,  0.0,  0.0,
        0.0, 0.0, 5.0,  0.0,  0.0,  0.0,
        0.0, 0.0, 0.0, 10.0, -1.0, -2.0,
        0.0, 0.0, 0.0, -1.0, 20.0, -3.0,
        0.0, 0.0, 0.0, -2.0, -3.0, 30.0,
    ]);
    assert_eq!(asm.mass_block(0).unwrap(), expect);
    // No mounts: K and C are zero.
    assert_eq!(asm.k, DMatrix::zeros(6, 6));
}

/// docs/MODEL.md §1, eq 37: the chassis block holds the suspensions and both mounts to the cab.
#[test]
fn diagonal_block_holds_every_mount_touching_the_body() {
    let mut sys = System::new();
    sys.add_body(Body::with_principal_inertia("cha", 1.0, [1.0; 3], &[Dof::Z]).unwrap())
        .unwrap();
    sys.add_body(Body::with_principal_inertia("cab", 1.0, [1.0; 3], &[Dof::Z]).unwrap())
        .unwrap();
    sys.add_body(Body::with_principal_inertia("car", 1.0, [1.0; 3], &[Dof::Z]).unwrap())
        .unwrap();
    let o = [0.0; 3];
    sys.add_mount(Mount::vertical("sus", End::body("cha", o), End::ground(), 100.0, 0.0).unwrap())
        .unwrap();
    sys.add_mount(
        Mount::vertical("cab", End::body("cab", o), End::body("cha", o), 10.0, 0.0).unwrap(),
    )
    .unwrap();
    sys.add_mount(
        Mount::vertical("car", End::body("car", o), End::body("cha", o), 1.0, 0.0).unwrap(),
    )
    .unwrap();
    let asm = sys.assemble().unwrap();
    #[rustfmt::skip]
    let expect = DMatrix::from_row_slice(3, 3, &[
        111.0, -10.0, -1.0,
        -10.0,  10.0,  0.0,
         -1.0,   0.0,  1.0,
    ]);
    assert_eq!(asm.k, expect);
    // Cab and carriage are not joined: their coupling block is zero.
    assert_eq!(asm.stiffness_block(1, 2).unwrap()[(0, 0)], 0.0);
}

/// Sign convention check against physics: with `K q = F` (statics of `M q̈ + C q̇ + K q = F`),
/// a force F on the top mass of the chain ground –k1– m1 –k2– m2 deflects m1 by F/k1 and m2
/// by F/k1 + F/k2 (springs in series).
#[test]
fn static_deflection_of_series_springs() {
    let (k1, k2, f) = (400.0, 100.0, 20.0);
    let mut sys = System::new();
    sys.add_body(Body::with_principal_inertia("m1", 1.0, [1.0; 3], &[Dof::Z]).unwrap())
        .unwrap();
    sys.add_body(Body::with_principal_inertia("m2", 1.0, [1.0; 3], &[Dof::Z]).unwrap())
        .unwrap();
    sys.add_mount(
        Mount::vertical("k1", End::ground(), End::body("m1", [0.0; 3]), k1, 0.0).unwrap(),
    )
    .unwrap();
    sys.add_mount(
        Mount::vertical(
            "k2",
            End::body("m1", [0.0; 3]),
            End::body("m2", [0.0; 3]),
            k2,
            0.0,
        )
        .unwrap(),
    )
    .unwrap();
    let asm = sys.assemble().unwrap();
    let q = asm
        .k
        .clone()
        .lu()
        .solve(&nalgebra::DVector::from_vec(vec![0.0, f]))
        .unwrap();
    assert_relative_eq!(q[0], 0.05, max_relative = 1e-14);
    assert_relative_eq!(q[1], 0.25, max_relative = 1e-14);
}

#[test]
fn balance_beam_lever_by_hand() {
    // A chassis (z, α, β) on a vertical spring k at (−1, 0.8) from its CoG to a massless
    // balance beam whose pivot moves with the mean of two axles (z, α) at that point. With
    // the rows written out by hand, Δ = g·q, g = (1, 0.8, 1 | −½, −½·0.8 | −½, −½·0.8)
    // (chassis z, α, β | axle 1 z, α | axle 2 z, α), so K = k gᵀg and C = c gᵀg.
    let (k, c, x, y) = (1.5e6, 2.4e4, -1.0, 0.8);
    let mut sys = System::new();
    sys.add_body(Body::with_principal_inertia("chassis", 3500.0, [800.0, 2e4, 0.0], &ZAB).unwrap())
        .unwrap();
    for name in ["axle1", "axle2"] {
        let b = Body::with_principal_inertia(name, 900.0, [370.0, 0.0, 0.0], &[Dof::Z, Dof::Alpha])
            .unwrap();
        sys.add_body(b).unwrap();
    }
    // The axles' CoGs are 0.6 m ahead of and behind the pivot: their own points differ in x
    // only, which (z, α) bodies do not see.
    let lever = End::lever([
        ("axle1", 0.5, [0.6, y, 0.0]),
        ("axle2", 0.5, [-0.6, y, 0.0]),
    ]);
    sys.add_mount(Mount::vertical("beam", End::body("chassis", [x, y, 0.0]), lever, k, c).unwrap())
        .unwrap();
    let asm = sys.assemble().unwrap();
    let g = nalgebra::DVector::from_vec(vec![1.0, y, -x, -0.5, -0.5 * y, -0.5, -0.5 * y]);
    let expect_k = &g * g.transpose() * k;
    let expect_c = &g * g.transpose() * c;
    assert_relative_eq!(asm.k, expect_k, epsilon = 1e-9 * k);
    assert_relative_eq!(asm.c, expect_c, epsilon = 1e-9 * c);
    assert_eq!(asm.k, asm.k.transpose());
}

#[test]
fn lever_errors_name_the_mount() {
    let empty = End::Lever { parts: vec![] };
    let e = Mount::vertical("m", End::body("a", [0.0; 3]), empty, 1.0, 0.0).unwrap_err();
    assert!(e.to_string().contains("lever end with no bodies"), "{e}");
    let bad = End::lever([("b", f64::NAN, [0.0; 3])]);
    let e = Mount::vertical("m", End::body("a", [0.0; 3]), bad, 1.0, 0.0).unwrap_err();
    assert!(e.to_string().contains("lever weight of body `b`"), "{e}");
    let twice = End::lever([("a", 0.5, [0.0; 3]), ("b", 0.5, [0.0; 3])]);
    let e = Mount::vertical("m", End::body("a", [0.0; 3]), twice, 1.0, 0.0).unwrap_err();
    assert!(e.to_string().contains("appears more than once"), "{e}");
}
