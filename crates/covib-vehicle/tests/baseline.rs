//! The baseline truck's γ and λ from their definitions, independently of `covib-coupling`'s
//! state-space construction and Lyapunov solvers, and the hand-typed truck of the coupling
//! crate's tests against the truck the file assembles.
//!
//! γ (eq 26) and λ (eq 28) are computed here on the first-order form
//! `D = [−M⁻¹C, −M⁻¹K; I, 0]` of the coupling set, built directly from the file's `M, C, K`:
//! the coupling `A_i` is the entries of `D` that link the base's coordinates with subsystem
//! `i`'s (both directions), `‖·‖_F` and `‖H‖₂` do not depend on the order of the states
//! (a permutation `P` maps `H(D)` to `P H Pᵀ`), and `H` comes from the Kronecker form
//! (covib-testkit). The library must agree to 1e-10 relative on both paths.

#[path = "../../covib-coupling/tests/common/mod.rs"]
mod hand;

use covib_mount::Assembly;
use covib_testkit::kronecker_norm;
use covib_vehicle::{Params, TruckAnalyzer, analyze, model};
use nalgebra::DMatrix;

fn coupling_set() -> Assembly {
    let m = model();
    let ev = m.evaluate(Params::baseline().values()).unwrap();
    m.coupling_assembly(&ev).unwrap().unwrap()
}

/// `D` of the coupling set (velocities first, then displacements) and the mask of `A_i`.
fn first_order(asm: &Assembly) -> DMatrix<f64> {
    let n = asm.ndof();
    let minv = asm.m.clone().try_inverse().unwrap();
    let (mc, mk) = (-&minv * &asm.c, -&minv * &asm.k);
    let mut d = DMatrix::zeros(2 * n, 2 * n);
    d.view_mut((0, 0), (n, n)).copy_from(&mc);
    d.view_mut((0, n), (n, n)).copy_from(&mk);
    d.view_mut((n, 0), (n, n)).fill_with_identity();
    d
}

/// `A_i` of subsystem `block`: the entries of `d` between coordinates of `base` and of
/// `block`, both directions.
fn coupling_part(asm: &Assembly, d: &DMatrix<f64>, base: usize, block: usize) -> DMatrix<f64> {
    let n = asm.ndof();
    let rows = |b: usize| {
        let r = asm.bodies[b].offset..asm.bodies[b].offset + asm.bodies[b].ndof;
        r.clone().chain(r.map(|i| i + n)).collect::<Vec<_>>()
    };
    let mut a = DMatrix::zeros(2 * n, 2 * n);
    for (from, to) in [(base, block), (block, base)] {
        for &i in &rows(from) {
            for &j in &rows(to) {
                a[(i, j)] = d[(i, j)];
            }
        }
    }
    a
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

#[test]
fn baseline_gamma_and_lambda_from_their_definitions() {
    let asm = coupling_set();
    let names: Vec<&str> = asm.bodies.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["chassis", "cab", "carriage"]);
    assert_eq!(asm.ndof(), 9);
    let d = first_order(&asm);
    let h = kronecker_norm(&d);
    let reference = analyze(&Params::baseline()).unwrap().coefficients;
    let fast = TruckAnalyzer::new()
        .coefficients(&Params::baseline())
        .unwrap();
    let ours = [
        (
            reference.gamma_cab,
            reference.lambda_cab,
            fast.gamma_cab,
            fast.lambda_cab,
        ),
        (
            reference.gamma_car,
            reference.lambda_car,
            fast.gamma_car,
            fast.lambda_car,
        ),
    ];
    for (i, (g_ref, l_ref, g_fast, l_fast)) in ours.into_iter().enumerate() {
        let a = coupling_part(&asm, &d, 0, i + 1);
        let gamma = a.norm() / d.norm();
        let lambda = h / kronecker_norm(&(&d - &a));
        for (what, got, want) in [
            ("γ reference", g_ref, gamma),
            ("γ fast", g_fast, gamma),
            ("λ reference", l_ref, lambda),
            ("λ fast", l_fast, lambda),
        ] {
            assert!(
                rel(got, want) < 1e-10,
                "{} {what}: {got} against {want} from the definition",
                names[i + 1]
            );
        }
    }
    // The paper's orders of magnitude (docs/CLAIMS.md C1): γ_car far above γ_cab.
    assert!(reference.gamma_car > 100.0 * reference.gamma_cab);
}

#[test]
fn the_coupling_tests_hand_typed_truck_is_the_assembled_baseline() {
    let file = coupling_set();
    let typed = hand::truck();
    for (what, a, b) in [
        ("M", &file.m, &typed.m),
        ("C", &file.c, &typed.c),
        ("K", &file.k, &typed.k),
    ] {
        let d = (a - b).norm() / a.norm();
        assert!(d < 1e-12, "{what}: relative difference {d:e}");
    }
}
