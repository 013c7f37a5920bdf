//! Every validation rule has a test that checks its typed error and its message.

use covib_mount::{Assembly, Body, BodyBlock, Dof, End, Error, Mount, Orientation, System};
use nalgebra::{DMatrix, Matrix3};

const ZAB: [Dof; 3] = [Dof::Z, Dof::Alpha, Dof::Beta];

fn body(name: &str) -> Body {
    Body::with_principal_inertia(name, 10.0, [1.0, 2.0, 3.0], &ZAB).unwrap()
}

fn spring(name: &str, a: End, b: End) -> Mount {
    Mount::vertical(name, a, b, 1.0, 1.0).unwrap()
}

#[test]
fn empty_names() {
    let e = Body::with_principal_inertia("", 1.0, [1.0; 3], &ZAB).unwrap_err();
    assert_eq!(e, Error::EmptyName { what: "body" });
    assert_eq!(e.to_string(), "body name must not be empty");
    let e = Mount::vertical("", End::ground(), End::body("b", [0.0; 3]), 1.0, 1.0).unwrap_err();
    assert_eq!(e, Error::EmptyName { what: "mount" });
}

#[test]
fn invalid_mass() {
    for m in [0.0, -3.0, f64::NAN, f64::INFINITY] {
        let e = Body::with_principal_inertia("cab", m, [1.0; 3], &ZAB).unwrap_err();
        assert!(
            matches!(e, Error::InvalidMass { ref body, value } if body == "cab" && value.to_bits() == m.to_bits())
        );
    }
    let e = Body::with_principal_inertia("cab", -3.0, [1.0; 3], &ZAB).unwrap_err();
    assert_eq!(
        e.to_string(),
        "mass of body `cab` must be finite and > 0 kg, got -3"
    );
}

#[test]
fn non_finite_inertia() {
    let mut i = Matrix3::identity();
    i[(1, 2)] = f64::NAN;
    let e = Body::new("car", 1.0, i, &ZAB).unwrap_err();
    assert!(
        matches!(e, Error::NonFiniteInertia { ref body, row: 1, col: 2, value } if body == "car" && value.is_nan())
    );
    // Also checked on entries of rotations that are not kept.
    let e = Body::with_principal_inertia("car", 1.0, [1.0, 1.0, f64::INFINITY], &ZAB).unwrap_err();
    assert!(matches!(e, Error::NonFiniteInertia { row: 2, col: 2, .. }));
    assert!(
        e.to_string()
            .contains("inertia of body `car` must be finite, got inf")
    );
}

#[test]
fn asymmetric_inertia() {
    let i = Matrix3::new(10.0, 1.0, 0.0, 2.0, 10.0, 0.0, 0.0, 0.0, 10.0);
    let e = Body::new("cha", 1.0, i, &ZAB).unwrap_err();
    assert_eq!(
        e,
        Error::AsymmetricInertia {
            body: "cha".into(),
            row: 0,
            col: 1,
            upper: 1.0,
            lower: 2.0
        }
    );
    assert!(e.to_string().contains("must be symmetric"));
}

#[test]
fn inertia_not_positive_definite_on_kept_rotations() {
    let e = Body::with_principal_inertia("cab", 1.0, [314.0, -1.0, 5.0], &ZAB).unwrap_err();
    assert_eq!(
        e,
        Error::InertiaNotPositiveDefinite {
            body: "cab".into(),
            rotations: "alpha, beta".into(),
            min_eigenvalue: -1.0
        }
    );
    // Products of inertia too large: [1, 2; 2, 1] has eigenvalues 3 and −1.
    let i = Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 0.0);
    let e = Body::new("cab", 1.0, i, &ZAB).unwrap_err();
    match e {
        Error::InertiaNotPositiveDefinite { min_eigenvalue, .. } => {
            assert!((min_eigenvalue + 1.0).abs() < 1e-12)
        }
        other => panic!("unexpected {other:?}"),
    }
    // I_z = 0 is an error once γ is kept, but fine for (z, α, β).
    assert!(Body::with_principal_inertia("cab", 1.0, [1.0, 1.0, 0.0], &ZAB).is_ok());
    let e = Body::with_principal_inertia("cab", 1.0, [1.0, 1.0, 0.0], &[Dof::Gamma]).unwrap_err();
    assert!(
        matches!(e, Error::InertiaNotPositiveDefinite { ref rotations, min_eigenvalue, .. }
        if rotations == "gamma" && min_eigenvalue == 0.0)
    );
    // No rotation kept: the inertia is not checked for definiteness.
    assert!(Body::with_principal_inertia("m", 1.0, [0.0, 0.0, 0.0], &[Dof::Z]).is_ok());
    let msg = Body::with_principal_inertia("cab", 1.0, [1.0, 1.0, 0.0], &[Dof::Gamma])
        .unwrap_err()
        .to_string();
    assert!(msg.contains("(gamma) must be positive definite"), "{msg}");
}

#[test]
fn no_dofs() {
    let e = Body::with_principal_inertia("b", 1.0, [1.0; 3], &[]).unwrap_err();
    assert_eq!(e, Error::NoDofs { body: "b".into() });
    assert!(e.to_string().contains("at least one"));
}

#[test]
fn duplicate_dof() {
    let e = Body::with_principal_inertia("b", 1.0, [1.0; 3], &[Dof::Z, Dof::Alpha, Dof::Z])
        .unwrap_err();
    assert_eq!(
        e,
        Error::DuplicateDof {
            body: "b".into(),
            dof: Dof::Z
        }
    );
    assert_eq!(
        e.to_string(),
        "body `b` lists DOF z more than once; each DOF may appear at most once"
    );
}

#[test]
fn non_finite_position() {
    let e = body("b").at([0.0, f64::NAN, 0.0]).unwrap_err();
    assert!(
        matches!(e, Error::NonFinitePosition { ref body, value } if body == "b" && value[1].is_nan())
    );
    assert_eq!(body("b").at([1.0, 2.0, 3.0]).unwrap().position().y, 2.0);
}

#[test]
fn non_finite_angle() {
    let e = Orientation::euler(0.0, f64::NAN, 0.0).unwrap_err();
    assert!(matches!(e, Error::NonFiniteAngle { angle: "theta", value } if value.is_nan()));
    assert!(
        e.to_string()
            .starts_with("Euler angle theta must be finite")
    );
}

#[test]
fn invalid_stiffness() {
    let ends = || (End::body("b", [0.0; 3]), End::ground());
    for (axis, k) in [
        ('x', [-1.0, 0.0, 0.0]),
        ('y', [0.0, f64::NAN, 0.0]),
        ('z', [0.0, 0.0, f64::INFINITY]),
    ] {
        let (a, b) = ends();
        let e = Mount::new("m1", a, b, Orientation::identity(), k, [0.0; 3]).unwrap_err();
        assert!(
            matches!(e, Error::InvalidStiffness { ref mount, axis: ax, .. } if mount == "m1" && ax == axis)
        );
    }
    let (a, b) = ends();
    let e = Mount::vertical("m1", a, b, -5.0, 0.0).unwrap_err();
    assert_eq!(
        e.to_string(),
        "stiffness k_z of mount `m1` must be finite and >= 0 N/m, got -5"
    );
    // Zero is allowed.
    let (a, b) = ends();
    assert!(Mount::vertical("m1", a, b, 0.0, 0.0).is_ok());
}

#[test]
fn invalid_damping() {
    let ends = || (End::body("b", [0.0; 3]), End::ground());
    for (axis, c) in [
        ('x', [-1.0, 0.0, 0.0]),
        ('y', [0.0, f64::NAN, 0.0]),
        ('z', [0.0, 0.0, f64::INFINITY]),
    ] {
        let (a, b) = ends();
        let e = Mount::new("m2", a, b, Orientation::identity(), [1.0; 3], c).unwrap_err();
        assert!(
            matches!(e, Error::InvalidDamping { ref mount, axis: ax, .. } if mount == "m2" && ax == axis)
        );
    }
    let (a, b) = ends();
    let e = Mount::vertical("m2", a, b, 1.0, -0.5).unwrap_err();
    assert_eq!(
        e.to_string(),
        "damping c_z of mount `m2` must be finite and >= 0 N s/m, got -0.5"
    );
}

#[test]
fn non_finite_point() {
    let e = Mount::vertical(
        "m",
        End::ground(),
        End::body("cab", [f64::INFINITY, 0.0, 0.0]),
        1.0,
        1.0,
    )
    .unwrap_err();
    assert_eq!(
        e,
        Error::NonFinitePoint {
            mount: "m".into(),
            body: "cab".into(),
            value: [f64::INFINITY, 0.0, 0.0]
        }
    );
    assert!(e.to_string().contains("on body `cab` must be finite"));
}

#[test]
fn same_ends() {
    let e = Mount::vertical("g", End::ground(), End::ground(), 1.0, 1.0).unwrap_err();
    assert_eq!(
        e,
        Error::SameEnds {
            mount: "g".into(),
            end: "the ground".into()
        }
    );
    assert_eq!(
        e.to_string(),
        "mount `g` must join two distinct ends, but both ends are the ground"
    );
    // Same body, even at different points.
    let e = Mount::vertical(
        "s",
        End::body("cab", [1.0, 0.0, 0.0]),
        End::body("cab", [0.0; 3]),
        1.0,
        1.0,
    )
    .unwrap_err();
    assert_eq!(
        e,
        Error::SameEnds {
            mount: "s".into(),
            end: "body `cab`".into()
        }
    );
}

#[test]
fn duplicate_body() {
    let mut sys = System::new();
    sys.add_body(body("cab")).unwrap();
    let e = sys.add_body(body("cab")).unwrap_err();
    assert_eq!(e, Error::DuplicateBody { name: "cab".into() });
    assert!(e.to_string().contains("must be unique"));
    assert_eq!(sys.bodies().len(), 1);
}

#[test]
fn duplicate_mount() {
    let mut sys = System::new();
    sys.add_body(body("cab")).unwrap();
    sys.add_mount(spring("m", End::body("cab", [0.0; 3]), End::ground()))
        .unwrap();
    let e = sys
        .add_mount(spring(
            "m",
            End::body("cab", [1.0, 0.0, 0.0]),
            End::ground(),
        ))
        .unwrap_err();
    assert_eq!(e, Error::DuplicateMount { name: "m".into() });
    assert_eq!(sys.mounts().len(), 1);
}

#[test]
fn unknown_body() {
    let mut sys = System::new();
    sys.add_body(body("cha")).unwrap();
    sys.add_body(body("cab")).unwrap();
    let e = sys
        .add_mount(spring(
            "m",
            End::body("cha", [0.0; 3]),
            End::body("car", [0.0; 3]),
        ))
        .unwrap_err();
    assert_eq!(
        e,
        Error::UnknownBody {
            mount: "m".into(),
            body: "car".into(),
            known: "cha, cab".into()
        }
    );
    assert!(e.to_string().contains("known bodies: [cha, cab]"));
    assert!(sys.mounts().is_empty());
}

#[test]
fn empty_system() {
    assert_eq!(System::new().assemble().unwrap_err(), Error::EmptySystem);
}

#[test]
fn body_index_out_of_range() {
    let mut sys = System::new();
    sys.add_body(body("cab")).unwrap();
    let asm = sys.assemble().unwrap();
    assert_eq!(
        asm.mass_block(1).unwrap_err(),
        Error::BodyIndexOutOfRange { index: 1, count: 1 }
    );
    assert_eq!(
        asm.stiffness_block(0, 3).unwrap_err(),
        Error::BodyIndexOutOfRange { index: 3, count: 1 }
    );
    assert!(asm.damping_block(2, 0).is_err());
}

#[test]
fn inconsistent_assembly() {
    // The fields are public, so a hand-built assembly can be inconsistent.
    let asm = Assembly {
        bodies: vec![BodyBlock {
            name: "cab".into(),
            offset: 1,
            ndof: 3,
        }],
        m: DMatrix::zeros(3, 3),
        c: DMatrix::zeros(3, 3),
        k: DMatrix::zeros(3, 3),
    };
    let e = asm.stiffness_block(0, 0).unwrap_err();
    assert_eq!(
        e,
        Error::InconsistentAssembly {
            body: "cab".into(),
            end: 4,
            size: 3
        }
    );
    assert!(e.to_string().contains("inconsistent"));
}
