//! Every error path reachable through the public API (the iteration caps and the residual
//! check are tested inside the crate, where the caps can be lowered).

mod common;

use common::{assembly, random_layout, two_mass};
use covib_coupling::{
    Analyzer, CouplingError, LyapunovWorkspace, StateSpace, inspection_matrix, inspection_norm,
    spectral_norm_spd,
};
use nalgebra::DMatrix;
use num_complex::Complex64;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

fn both(asm: &covib_mount::Assembly, basis: &str, sprung: &[&str]) -> CouplingError {
    let e1 = StateSpace::new(asm, basis, sprung).unwrap_err();
    let e2 = Analyzer::new().analyze(asm, basis, sprung).unwrap_err();
    assert_eq!(e1.to_string(), e2.to_string());
    e1
}

#[test]
fn dimension_mismatch() {
    let mut asm = two_mass(1.0, 1.0, 1.0, 1.0, 1.0, 1.0);
    asm.k = DMatrix::zeros(3, 2);
    let e = both(&asm, "chassis", &["sprung"]);
    assert!(
        matches!(
            e,
            CouplingError::DimensionMismatch {
                matrix: "K",
                rows: 3,
                cols: 2,
                expected: 2
            }
        ),
        "{e}"
    );
    assert!(e.to_string().contains("must be 2x2"));
}

#[test]
fn body_layout() {
    let mut asm = two_mass(1.0, 1.0, 1.0, 1.0, 1.0, 1.0);
    asm.bodies[1].offset = 2;
    let e = both(&asm, "chassis", &["sprung"]);
    assert!(
        matches!(e, CouplingError::BodyLayout { ref body, start: 2, end: 3, expected_start: 1 } if body == "sprung"),
        "{e}"
    );
    let mut asm = two_mass(1.0, 1.0, 1.0, 1.0, 1.0, 1.0);
    asm.bodies.push(covib_mount::BodyBlock {
        name: "empty".into(),
        offset: 2,
        ndof: 0,
    });
    assert!(matches!(
        both(&asm, "chassis", &["sprung"]),
        CouplingError::BodyLayout { .. }
    ));
}

#[test]
fn non_finite() {
    let mut asm = two_mass(1.0, 1.0, 1.0, 1.0, 1.0, 1.0);
    asm.c[(1, 0)] = f64::NAN;
    let e = both(&asm, "chassis", &["sprung"]);
    assert!(
        matches!(
            e,
            CouplingError::NonFinite {
                matrix: "C",
                row: 1,
                col: 0,
                ..
            }
        ),
        "{e}"
    );
    let d = DMatrix::from_element(2, 2, f64::INFINITY);
    assert!(matches!(
        inspection_matrix(&d),
        Err(CouplingError::NonFinite { matrix: "D", .. })
    ));
}

#[test]
fn names() {
    let asm = two_mass(1.0, 1.0, 1.0, 1.0, 1.0, 1.0);
    let e = both(&asm, "frame", &["sprung"]);
    assert!(
        matches!(e, CouplingError::UnknownBody { ref name, ref valid } if name == "frame" && valid == "chassis, sprung"),
        "{e}"
    );
    let e = both(&asm, "chassis", &["sprung", "chassis"]);
    assert!(
        matches!(e, CouplingError::DuplicateBody { ref name } if name == "chassis"),
        "{e}"
    );
    let e = both(&asm, "chassis", &[]);
    assert!(
        matches!(e, CouplingError::UnlistedBody { ref name } if name == "sprung"),
        "{e}"
    );
}

#[test]
fn mass_errors() {
    let asm = two_mass(1.0, -2.0, 1.0, 1.0, 1.0, 1.0);
    let e = both(&asm, "chassis", &["sprung"]);
    assert!(
        matches!(e, CouplingError::MassNotPositiveDefinite { ref body } if body == "sprung"),
        "{e}"
    );
    let mut rng = ChaCha8Rng::seed_from_u64(3);
    let mut asm = random_layout(&mut rng, 2, &[2]);
    asm.m[(0, 1)] += 0.5; // a non-symmetric mass block
    assert!(matches!(
        both(&asm, "basis", &["s0"]),
        CouplingError::MassNotPositiveDefinite { .. }
    ));
    let mut asm = two_mass(1.0, 1.0, 1.0, 1.0, 1.0, 1.0);
    asm.m[(0, 1)] = 0.1;
    asm.m[(1, 0)] = 0.1;
    let e = both(&asm, "chassis", &["sprung"]);
    assert!(matches!(e, CouplingError::MassCoupling { .. }), "{e}");
}

#[test]
fn uncovered_interaction() {
    // a mount between the two sprung bodies: no coupling (basis, S_i) holds it
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    let mut asm = random_layout(&mut rng, 2, &[1, 1]);
    common::add_mount(&mut asm, 1, &[1.0], Some((2, &[1.0])), 10.0, 0.0);
    let e = both(&asm, "basis", &["s0", "s1"]);
    assert!(
        matches!(e, CouplingError::UncoveredInteraction { ref a, ref b, matrix: "K", .. } if a == "s0" && b == "s1"),
        "{e}"
    );
    // with the basis being a different body the same mounts are uncovered too
    let asm = random_layout(&mut rng, 2, &[1, 1]);
    let e = both(&asm, "s0", &["basis", "s1"]);
    assert!(
        matches!(e, CouplingError::UncoveredInteraction { matrix: "C", .. }),
        "{e}"
    );
}

#[test]
fn not_square() {
    for d in [DMatrix::<f64>::zeros(2, 3), DMatrix::<f64>::zeros(0, 0)] {
        let (r, c) = d.shape();
        assert_eq!(
            inspection_matrix(&d),
            Err(CouplingError::NotSquare { rows: r, cols: c })
        );
        assert_eq!(
            inspection_norm(&d),
            Err(CouplingError::NotSquare { rows: r, cols: c })
        );
        assert_eq!(
            spectral_norm_spd(&d),
            Err(CouplingError::NotSquare { rows: r, cols: c })
        );
        assert_eq!(
            LyapunovWorkspace::new().inspection_norm(&d),
            Err(CouplingError::NotSquare { rows: r, cols: c })
        );
    }
}

#[test]
fn not_hurwitz() {
    // undamped two-mass system: eigenvalues ±iω up to round-off, always an error
    let asm = two_mass(300.0, 50.0, 2.0e4, 0.0, 8.0e3, 0.0);
    let ss = StateSpace::new(&asm, "chassis", &["sprung"]).unwrap();
    let e = ss.attenuation_coefficients().unwrap_err();
    let CouplingError::NotHurwitz { eigenvalue, margin } = e else {
        panic!("{e}")
    };
    assert!(eigenvalue.im.abs() > 1.0 && margin < 0.0 && eigenvalue.re >= margin);
    let e = Analyzer::new()
        .analyze(&asm, "chassis", &["sprung"])
        .unwrap_err();
    assert!(matches!(e, CouplingError::NotHurwitz { .. }), "{e}");
    // an unstable matrix: the eigenvalue with the largest real part is named
    let d = DMatrix::from_row_slice(3, 3, &[-1.0, 0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, -3.0]);
    let e = inspection_matrix(&d).unwrap_err();
    assert!(
        matches!(e, CouplingError::NotHurwitz { eigenvalue, .. } if (eigenvalue - Complex64::new(0.5, 0.0)).norm() < 1e-15),
        "{e}"
    );
    let e = LyapunovWorkspace::new().inspection_norm(&d).unwrap_err();
    assert!(
        matches!(e, CouplingError::NotHurwitz { eigenvalue, .. } if (eigenvalue - Complex64::new(0.5, 0.0)).norm() < 1e-15),
        "{e}"
    );
    assert!(e.to_string().contains("not Hurwitz"));
    // decoupled subsystems share one margin, -√ε·max|s| over all eigenvalues: a lightly
    // damped pair (-1e-3 ± i) beside a fast block (-2e9) is not Hurwitz for the whole
    // matrix, though it would pass on its own; the fast path, which solves the blocks
    // separately, must say so like the reference path
    let d = DMatrix::from_row_slice(3, 3, &[-1e-3, 0.0, 1.0, 0.0, -2e9, 0.0, -1.0, 0.0, -1e-3]);
    for e in [
        inspection_matrix(&d).unwrap_err(),
        LyapunovWorkspace::new().inspection_norm(&d).unwrap_err(),
    ] {
        assert!(
            matches!(e, CouplingError::NotHurwitz { eigenvalue, margin }
                if (eigenvalue.re + 1e-3).abs() < 1e-12 && margin < -20.0),
            "{e}"
        );
    }
    let pair = DMatrix::from_row_slice(2, 2, &[-1e-3, 1.0, -1.0, -1e-3]);
    assert!(LyapunovWorkspace::new().inspection_norm(&pair).is_ok());
    // the zero matrix (max|s| = 0, margin 0) is not Hurwitz either
    assert!(matches!(
        inspection_matrix(&DMatrix::zeros(2, 2)),
        Err(CouplingError::NotHurwitz { .. })
    ));
}

#[test]
fn frequency_errors() {
    // undamped oscillator m = 1, k = 4: eigenvalues exactly ±2i
    let asm = assembly(
        &[("b", 1)],
        DMatrix::from_element(1, 1, 1.0),
        DMatrix::zeros(1, 1),
        DMatrix::from_element(1, 1, 4.0),
    );
    let ss = StateSpace::new(&asm, "b", &[]).unwrap();
    let s = Complex64::new(0.0, 2.0);
    assert_eq!(ss.transfer(s), Err(CouplingError::SingularAtS { s }));
    assert_eq!(ss.basis_transfer(s), Err(CouplingError::SingularAtS { s }));
    let f = 1.0 / std::f64::consts::PI; // 2π f = 2
    assert!(matches!(
        ss.frequency_response(&[0.1, f]),
        Err(CouplingError::SingularAtS { .. })
    ));
    let bad = Complex64::new(f64::NAN, 1.0);
    assert!(matches!(
        ss.transfer(bad),
        Err(CouplingError::NonFiniteFrequency { .. })
    ));
    assert!(matches!(
        ss.basis_transfer(bad),
        Err(CouplingError::NonFiniteFrequency { .. })
    ));
    assert_eq!(
        ss.frequency_response(&[f64::INFINITY]),
        Err(CouplingError::NonFiniteFrequency {
            value: Complex64::new(f64::INFINITY, 0.0)
        })
    );
}
