//! Every error path reachable through the public API (the iteration caps and the residual
//! check are tested inside the crate, where the caps can be lowered).

mod common;

use common::{KroneckerNorms, assembly, random_layout, truck_with, two_mass};
use covib_coupling::{
    Analyzer, Coefficients, CouplingError, LyapunovWorkspace, StateSpace, inspection_matrix,
    inspection_norm, spectral_norm_spd,
};
use covib_testkit::kronecker_norm;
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
    // the undamped truck, at baseline and with the front cab mounts 1000 km out (an
    // eigenvalue spread of six decades): both paths name an eigenvalue on the axis
    for front_cab_x in [0.977, 1e6] {
        let asm = truck_with(front_cab_x, 0.0);
        let ss = StateSpace::new(&asm, "chassis", &["cab", "carriage"]).unwrap();
        for e in [
            ss.attenuation_coefficients().unwrap_err(),
            Analyzer::new()
                .analyze(&asm, "chassis", &["cab", "carriage"])
                .unwrap_err(),
            inspection_matrix(ss.d_coupled()).unwrap_err(),
            LyapunovWorkspace::new()
                .inspection_norm(ss.d_coupled())
                .unwrap_err(),
        ] {
            assert!(
                matches!(e, CouplingError::NotHurwitz { eigenvalue, margin }
                    if eigenvalue.im > 1.0 && eigenvalue.re.abs() < 1e-12 * eigenvalue.im
                        && (margin + f64::EPSILON.sqrt() * eigenvalue.norm()).abs() <= 1e-15 * margin.abs()),
                "lever {front_cab_x}: {e}"
            );
        }
    }
    // an unstable matrix: the eigenvalue with the smallest damping ratio (here the one
    // with a positive real part) is named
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
    assert!(
        e.to_string()
            .contains("not Hurwitz: eigenvalue 0.5 has real part 0.5"),
        "{e}"
    );
    // the zero matrix (every eigenvalue 0) is not Hurwitz either
    assert!(matches!(
        inspection_matrix(&DMatrix::zeros(2, 2)),
        Err(CouplingError::NotHurwitz { .. })
    ));
}

/// Each eigenvalue is judged on its own scale: a lightly damped pair (−1e-3 ± i, damping
/// ratio 1e-3) beside a fast block (−2e9) is stable, though `Re(s) < −√ε·max|s|` (the rule
/// before) called it unstable; on both paths, whether or not they split the blocks, with the
/// Kronecker solve's `‖H‖₂`.
#[test]
fn stiff_but_stable_systems_pass() {
    let d = DMatrix::from_row_slice(3, 3, &[-1e-3, 0.0, 1.0, 0.0, -2e9, 0.0, -1.0, 0.0, -1e-3]);
    let want = kronecker_norm(&d);
    // the pair's H is (1/(2·1e-3))·I: ‖H‖₂ = 500
    assert!((want - 500.0).abs() < 1e-9);
    for got in [
        inspection_norm(&d).unwrap(),
        LyapunovWorkspace::new().inspection_norm(&d).unwrap(),
    ] {
        assert!((got - want).abs() <= 1e-12 * want, "{got} vs {want}");
    }
    // the truck with its front cab mounts 10 km out: an overdamped eigenvalue of about
    // −2e9 (old margin −34) beside modes with real parts near −2; H of D_coupled against
    // the Kronecker solve, and λ by both paths
    let asm = truck_with(1e4, 1.0);
    let ss = StateSpace::new(&asm, "chassis", &["cab", "carriage"]).unwrap();
    let want = kronecker_norm(ss.d_coupled());
    let fast = LyapunovWorkspace::new()
        .inspection_norm(ss.d_coupled())
        .unwrap();
    assert!((fast - want).abs() <= 1e-9 * want, "{fast} vs {want}");
    // λ against the Kronecker solve's: the Schur path within 6e-11, the Smith path (of
    // studies, and of `analyze`) within 4e-9, the reference path within 8e-9 (measured);
    // the spread of nine decades costs the Smith iteration digits, 1e-8 holds all three
    let sprung = ["cab", "carriage"];
    let kron = KroneckerNorms::of(&asm, "chassis", &sprung).lambda();
    let reference = ss.attenuation_coefficients().unwrap();
    let smith = Analyzer::new().analyze(&asm, "chassis", &sprung).unwrap();
    let mut schur = Coefficients::default();
    Analyzer::new()
        .analyze_schur_into(&asm, "chassis", &sprung, &mut schur)
        .unwrap();
    for lambda in [&reference, &smith.lambda, &schur.lambda] {
        for (f, k) in lambda.iter().zip(&kron) {
            assert!((f - k).abs() <= 1e-8 * k, "{f} vs {k}");
        }
    }
    // 1000 km out (an overdamped eigenvalue of −2.3e13, old margin −3.4e5, next to a mode
    // with real part −2.13): stable on both paths. The spread of thirteen decades costs
    // digits (the condition estimate ε·max|s|/min|Re s| is about 2e-3; the paths agree to
    // about 1e-6 in H and 1e-4 in λ), and the tolerances say so.
    let asm = truck_with(1e6, 1.0);
    let ss = StateSpace::new(&asm, "chassis", &["cab", "carriage"]).unwrap();
    let want = kronecker_norm(ss.d_coupled());
    let fast = LyapunovWorkspace::new()
        .inspection_norm(ss.d_coupled())
        .unwrap();
    assert!((fast - want).abs() <= 1e-5 * want, "{fast} vs {want}");
    let reference = ss.attenuation_coefficients().unwrap();
    let fast = Analyzer::new()
        .analyze(&asm, "chassis", &["cab", "carriage"])
        .unwrap();
    for (f, r) in fast.lambda.iter().zip(&reference) {
        assert!((f - r).abs() <= 1e-3 * r, "{f} vs {r}");
    }
}

#[test]
fn error_messages_print_six_significant_digits() {
    // a stiffness of 1e300 in the cab mounts of the two-mass system: whatever fails, no
    // number in the message has more than six significant digits
    let asm = two_mass(300.0, 50.0, 2.0e4, 900.0, 1e300, 150.0);
    let e = Analyzer::new()
        .analyze(&asm, "chassis", &["sprung"])
        .unwrap_err();
    let msg = e.to_string();
    for word in msg.split(|c: char| c.is_whitespace() || c == ',' || c == '(' || c == ')') {
        let digits: String = word
            .trim_start_matches(['-', '+'])
            .split('e')
            .next()
            .unwrap()
            .chars()
            .filter(char::is_ascii_digit)
            .collect();
        assert!(
            digits.trim_start_matches('0').len() <= 6,
            "{word:?} in {msg}"
        );
    }
    assert!(msg.len() < 300, "{msg}");
    // an unstable eigenvalue of 1e300 prints as such
    let d = DMatrix::from_row_slice(2, 2, &[1e300, 0.0, 0.0, -1.0]);
    let e = inspection_matrix(&d).unwrap_err();
    assert!(
        e.to_string()
            .contains("eigenvalue 1e300 has real part 1e300"),
        "{e}"
    );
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
