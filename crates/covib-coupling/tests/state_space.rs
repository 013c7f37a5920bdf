//! The state-space construction, γ and λ by hand, the first-order form, the transfer
//! functions, the modes, and the fast path against the reference path.

mod common;

use common::{add_mount, random_layout, rel, truck, two_mass};
use covib_coupling::{Analyzer, StateSpace, fast_coefficients};
use covib_testkit::{kronecker_lyapunov, kronecker_norm, max_eig};
use nalgebra::DMatrix;
use num_complex::Complex64;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// ‖H‖₂ of the 2-state oscillator `D = [-a, -b; 1, 0]` in closed form: solving
/// `DᵀH + HD + I = 0` by hand gives `h12 = 1/(2b)`, `h11 = (1 + b)/(2ab)`,
/// `h22 = a/(2b) + (1 + b)/(2a)`, and the largest eigenvalue of a symmetric 2x2 matrix is
/// `(h11 + h22)/2 + sqrt(((h11 - h22)/2)² + h12²)`.
fn oscillator_h_norm(a: f64, b: f64) -> f64 {
    let h12 = 1.0 / (2.0 * b);
    let h11 = (1.0 + b) / (2.0 * a * b);
    let h22 = a / (2.0 * b) + (1.0 + b) / (2.0 * a);
    0.5 * (h11 + h22) + (0.25 * (h11 - h22).powi(2) + h12 * h12).sqrt()
}

#[test]
fn two_mass_gamma_and_lambda_by_hand() {
    let (m1, m2, k1, c1, k2, c2) = (300.0, 50.0, 2.0e4, 900.0, 8.0e3, 150.0);
    let asm = two_mass(m1, m2, k1, c1, k2, c2);
    let ss = StateSpace::new(&asm, "chassis", &["sprung"]).unwrap();
    // States (ż1, z1, ż2, z2). D_coupled written out entry by entry (eqs 18-25):
    let d = DMatrix::from_row_slice(
        4,
        4,
        &[
            -(c1 + c2) / m1,
            -(k1 + k2) / m1,
            c2 / m1,
            k2 / m1,
            1.0,
            0.0,
            0.0,
            0.0,
            c2 / m2,
            k2 / m2,
            -c2 / m2,
            -k2 / m2,
            0.0,
            0.0,
            1.0,
            0.0,
        ],
    );
    assert!(rel(ss.d_coupled(), &d) < 1e-15);
    // γ = ‖A‖_F / ‖D‖_F with A = the four coupling entries c2/m1, k2/m1, c2/m2, k2/m2.
    let a2 = (c2 / m1).powi(2) + (k2 / m1).powi(2) + (c2 / m2).powi(2) + (k2 / m2).powi(2);
    let d2 = ((c1 + c2) / m1).powi(2)
        + ((k1 + k2) / m1).powi(2)
        + 2.0
        + (c2 / m1).powi(2)
        + (k2 / m1).powi(2)
        + (c2 / m2).powi(2)
        + (k2 / m2).powi(2)
        + (c2 / m2).powi(2)
        + (k2 / m2).powi(2);
    let gamma = (a2 / d2).sqrt();
    let g = ss.coupling_coefficients();
    assert!((g[0] - gamma).abs() < 1e-15 * gamma, "{} vs {gamma}", g[0]);
    // λ: numerator from the Kronecker solve of the 4-state D, denominator from the closed
    // form of the two decoupled oscillators (the mounts stay in their own blocks).
    let h_coupled = max_eig(&kronecker_lyapunov(&d));
    let h_decoupled =
        oscillator_h_norm((c1 + c2) / m1, (k1 + k2) / m1).max(oscillator_h_norm(c2 / m2, k2 / m2));
    let lambda = h_coupled / h_decoupled;
    let l_ref = ss.attenuation_coefficients().unwrap();
    let l_fast = fast_coefficients(&asm, "chassis", &["sprung"]).unwrap();
    assert!(
        (l_ref[0] - lambda).abs() < 1e-10 * lambda,
        "{} vs {lambda}",
        l_ref[0]
    );
    assert!((l_fast.lambda[0] - lambda).abs() < 1e-10 * lambda);
    assert!((l_fast.gamma[0] - gamma).abs() < 1e-14 * gamma);
}

#[test]
fn oscillator_closed_form_matches_kronecker() {
    // checks the hand-derived closed form itself against the independent Kronecker solve
    let d = DMatrix::from_row_slice(2, 2, &[-3.0, -50.0, 1.0, 0.0]);
    let h = max_eig(&kronecker_lyapunov(&d));
    assert!((oscillator_h_norm(3.0, 50.0) - h).abs() < 1e-13 * h);
}

/// `[-M⁻¹C, -M⁻¹K; I, 0]` of the assembled system with states `(q̇, q)` in assembly order,
/// and the permutation from the state-space order (per body `(q̇_b, q_b)`, listed order).
fn first_order_form(asm: &covib_mount::Assembly, ss: &StateSpace) -> (DMatrix<f64>, Vec<usize>) {
    let n = asm.m.nrows();
    let minv = asm.m.clone().try_inverse().unwrap();
    let mut f = DMatrix::zeros(2 * n, 2 * n);
    f.view_mut((0, 0), (n, n)).copy_from(&(-&minv * &asm.c));
    f.view_mut((0, n), (n, n)).copy_from(&(-&minv * &asm.k));
    f.view_mut((n, 0), (n, n)).fill_with_identity();
    let mut perm = vec![0; 2 * n];
    for b in ss.bodies() {
        for i in 0..b.ndof {
            perm[b.state_offset + i] = b.dof_offset + i; // velocity
            perm[b.state_offset + b.ndof + i] = n + b.dof_offset + i; // displacement
        }
    }
    (f, perm)
}

#[test]
fn d_coupled_is_the_first_order_form() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let mut cases = vec![
        (truck(), vec!["cab", "carriage"]),
        (truck(), vec!["carriage", "cab"]),
    ];
    cases.push((random_layout(&mut rng, 3, &[2, 4]), vec!["s0", "s1"]));
    cases.push((
        random_layout(&mut rng, 4, &[3, 1, 2]),
        vec!["s2", "s0", "s1"],
    ));
    for (asm, sprung) in cases {
        let basis = if asm.bodies[0].name == "chassis" {
            "chassis"
        } else {
            "basis"
        };
        let ss = StateSpace::new(&asm, basis, &sprung).unwrap();
        let (f, perm) = first_order_form(&asm, &ss);
        let ns = f.nrows();
        let reordered = DMatrix::from_fn(ns, ns, |i, j| f[(perm[i], perm[j])]);
        assert!(rel(ss.d_coupled(), &reordered) < 1e-14);
        // and D_coupled = D_uncoupled + Σ A_i (eq 23) with A_i zero outside its two blocks
        let mut sum = ss.d_uncoupled().clone();
        for i in 0..ss.n_couplings() {
            sum += ss.a(i).unwrap();
        }
        assert_eq!(&sum, ss.d_coupled());
        // B = blockdiag([M_b⁻¹; 0]): G(s)·(s M... ) check via the second-order form below
        let s = Complex64::new(-0.3, 2.1);
        let g = ss.transfer(s).unwrap();
        // displacement rows of G(s) = (s²M + sC + K)⁻¹ (inputs in listed order)
        let n = asm.m.nrows();
        let z = DMatrix::from_fn(n, n, |i, j| {
            s * s * asm.m[(i, j)] + s * asm.c[(i, j)] + Complex64::new(asm.k[(i, j)], 0.0)
        });
        let zinv = z.try_inverse().unwrap();
        for r in ss.bodies() {
            for c in ss.bodies() {
                for i in 0..r.ndof {
                    for j in 0..c.ndof {
                        let got = g[(r.state_offset + r.ndof + i, c.input_offset + j)];
                        let want = zinv[(r.dof_offset + i, c.dof_offset + j)];
                        assert!((got - want).norm() <= 1e-10 * zinv.norm());
                        // velocity rows are s times the displacement rows
                        let vel = g[(r.state_offset + i, c.input_offset + j)];
                        assert!((vel - s * want).norm() <= 1e-10 * zinv.norm() * s.norm());
                    }
                }
            }
        }
    }
}

#[test]
fn block_forms_equal_the_direct_solve() {
    let mut rng = ChaCha8Rng::seed_from_u64(65);
    let cases = vec![
        (truck(), "chassis", vec!["cab", "carriage"]),
        (
            random_layout(&mut rng, 3, &[3, 2]),
            "basis",
            vec!["s0", "s1"],
        ),
    ];
    for (asm, basis, sprung) in cases {
        let ss = StateSpace::new(&asm, basis, &sprung).unwrap();
        for s in [
            Complex64::new(0.0, 2.0 * std::f64::consts::PI * 1.3),
            Complex64::new(0.0, 2.0 * std::f64::consts::PI * 11.0),
            Complex64::new(-1.0, 0.5),
        ] {
            let g = ss.transfer(s).unwrap();
            let blocks = ss.basis_transfer(s).unwrap();
            let b0 = &ss.bodies()[0];
            let cols = b0.inputs();
            let direct_bb = g.view((b0.state_offset, cols.start), (2 * b0.ndof, b0.ndof));
            let scale = direct_bb.norm();
            assert!(
                (&blocks.basis - direct_bb).norm() <= 1e-10 * scale,
                "eq 65 at s = {s}"
            );
            for (k, gs) in blocks.sprung.iter().enumerate() {
                let bk = &ss.bodies()[k + 1];
                let direct = g.view((bk.state_offset, cols.start), (2 * bk.ndof, b0.ndof));
                assert!(
                    (gs - direct).norm() <= 1e-10 * direct.norm(),
                    "eq 66/67 at s = {s}"
                );
            }
        }
    }
}

#[test]
fn frequency_response_is_transfer_on_the_imaginary_axis() {
    let ss = StateSpace::new(&truck(), "chassis", &["cab", "carriage"]).unwrap();
    let freqs = [0.0, 0.5, 2.0, 10.0];
    let fr = ss.frequency_response(&freqs).unwrap();
    for (f, g) in freqs.iter().zip(&fr) {
        let direct = ss
            .transfer(Complex64::new(0.0, 2.0 * std::f64::consts::PI * f))
            .unwrap();
        assert_eq!(g, &direct);
    }
    // static response: the displacement block at s = 0 is K⁻¹ (in listed order)
    let asm = truck();
    let kinv = asm.k.clone().try_inverse().unwrap();
    let g0 = &fr[0];
    for b in ss.bodies() {
        for c in ss.bodies() {
            for i in 0..3 {
                for j in 0..3 {
                    let got = g0[(b.state_offset + 3 + i, c.input_offset + j)];
                    let want = kinv[(b.dof_offset + i, c.dof_offset + j)];
                    assert!((got.re - want).abs() <= 1e-10 * kinv.norm() && got.im.abs() < 1e-20);
                }
            }
        }
    }
}

#[test]
fn modes_of_a_single_oscillator() {
    // one body, no sprung mass: s = -ζω ± iω√(1-ζ²) with ω = √(k/m), ζ = c/(2√(km))
    let (m, k, c) = (2.0, 800.0, 8.0);
    let asm = common::assembly(
        &[("b", 1)],
        DMatrix::from_element(1, 1, m),
        DMatrix::from_element(1, 1, c),
        DMatrix::from_element(1, 1, k),
    );
    let ss = StateSpace::new(&asm, "b", &[]).unwrap();
    let modes = ss.modes().unwrap();
    assert_eq!(modes.len(), 1);
    let w = (k / m).sqrt();
    let zeta = c / (2.0 * (k * m).sqrt());
    assert!(modes[0].oscillatory);
    assert!((modes[0].frequency_hz - w / (2.0 * std::f64::consts::PI)).abs() < 1e-12 * w);
    assert!((modes[0].damping_ratio - zeta).abs() < 1e-12);
    assert!((modes[0].eigenvalue.im - w * (1.0 - zeta * zeta).sqrt()).abs() < 1e-10 * w);
    assert_eq!(modes[0].time_constant, None);
    assert!((modes[0].shape[0] - Complex64::new(1.0, 0.0)).norm() < 1e-12);
    // overdamped: two real eigenvalues -ω(ζ ± √(ζ²-1)), time constants 1/|s|
    let c = 200.0; // ζ = 2.5
    let asm = common::assembly(
        &[("b", 1)],
        DMatrix::from_element(1, 1, m),
        DMatrix::from_element(1, 1, c),
        DMatrix::from_element(1, 1, k),
    );
    let modes = StateSpace::new(&asm, "b", &[]).unwrap().modes().unwrap();
    let zeta = c / (2.0 * (k * m).sqrt());
    let s_slow = w * (zeta - (zeta * zeta - 1.0).sqrt());
    let s_fast = w * (zeta + (zeta * zeta - 1.0).sqrt());
    assert_eq!(modes.len(), 2);
    for (mode, s) in modes.iter().zip([s_slow, s_fast]) {
        assert!(!mode.oscillatory);
        assert_eq!(mode.damping_ratio, 1.0);
        assert!((mode.time_constant.unwrap() - 1.0 / s).abs() < 1e-10 / s);
        assert!((mode.frequency_hz - s / (2.0 * std::f64::consts::PI)).abs() < 1e-10 * s);
    }
}

/// An undamped two-mass system (`C = 0`): every eigenvalue is `±iω` exactly, so the
/// computed `Re s` is round-off and each damping ratio is reported as 0 (never a round-off of
/// either sign); the frequencies are the closed form's. A lightly but really damped one
/// (`C = βK`, `ζ_j = βω_j/2` about 1e-7) keeps its damping ratios.
#[test]
fn undamped_modes_have_zero_damping_and_light_damping_is_kept() {
    let (m1, m2, k1, k2): (f64, f64, f64, f64) = (300.0, 50.0, 2.0e4, 8.0e3);
    let (qa, qb, qc) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
    let disc = (qb * qb - 4.0 * qa * qc).sqrt();
    let w2 = [(-qb - disc) / (2.0 * qa), (-qb + disc) / (2.0 * qa)];
    let asm = two_mass(m1, m2, k1, 0.0, k2, 0.0);
    let modes = StateSpace::new(&asm, "chassis", &["sprung"])
        .unwrap()
        .modes()
        .unwrap();
    assert_eq!(modes.len(), 2);
    for (mode, w2) in modes.iter().zip(w2) {
        assert!(mode.oscillatory);
        assert_eq!(mode.damping_ratio, 0.0);
        let w = w2.sqrt();
        assert!((mode.frequency_hz * 2.0 * std::f64::consts::PI - w).abs() < 1e-12 * w);
    }
    let beta = 2e-9;
    let asm = two_mass(m1, m2, k1, beta * k1, k2, beta * k2);
    let modes = StateSpace::new(&asm, "chassis", &["sprung"])
        .unwrap()
        .modes()
        .unwrap();
    for (mode, w2) in modes.iter().zip(w2) {
        let zeta = beta * w2.sqrt() / 2.0;
        assert!(
            (mode.damping_ratio - zeta).abs() < 1e-6 * zeta,
            "{} vs {zeta}",
            mode.damping_ratio
        );
    }
}

#[test]
fn modes_of_the_proportionally_damped_two_mass_system() {
    // C = βK: undamped modes from det(K - ω²M) = 0, i.e. for the two-mass system
    // m1 m2 ω⁴ - (m1 k2 + m2 (k1 + k2)) ω² + k1 k2 = 0, and ζ_j = β ω_j / 2
    // (Rayleigh damping, e.g. Chopra, Dynamics of Structures, §11.4).
    let (m1, m2, k1, k2, beta) = (300.0, 50.0, 2.0e4, 8.0e3, 2e-3);
    let asm = two_mass(m1, m2, k1, beta * k1, k2, beta * k2);
    let ss = StateSpace::new(&asm, "chassis", &["sprung"]).unwrap();
    let modes = ss.modes().unwrap();
    let (qa, qb, qc) = (m1 * m2, -(m1 * k2 + m2 * (k1 + k2)), k1 * k2);
    let disc = (qb * qb - 4.0 * qa * qc).sqrt();
    let w2 = [(-qb - disc) / (2.0 * qa), (-qb + disc) / (2.0 * qa)];
    assert_eq!(modes.len(), 2);
    for (mode, w2) in modes.iter().zip(w2) {
        let w = w2.sqrt();
        assert!(mode.oscillatory);
        assert!((mode.frequency_hz * 2.0 * std::f64::consts::PI - w).abs() < 1e-10 * w);
        assert!((mode.damping_ratio - beta * w / 2.0).abs() < 1e-10);
        // shape: (K - ω²M) φ = 0, first row gives φ2/φ1 = (k1 + k2 - ω² m1)/k2, real
        let ratio = (k1 + k2 - w2 * m1) / k2;
        let phi = nalgebra::DVector::from_vec(vec![1.0, ratio]).normalize();
        let sign = if phi[0].abs() >= phi[1].abs() {
            phi[0].signum()
        } else {
            phi[1].signum()
        };
        for i in 0..2 {
            assert!((mode.shape[i] - Complex64::new(sign * phi[i], 0.0)).norm() < 1e-8);
        }
    }
}

#[test]
fn truck_baseline_coefficients() {
    // docs/CLI.md's example (indicative only): γ_cab ≈ 0.005, γ_car ≈ 0.7, λ_cab ≈ 1.0,
    // λ_car ≈ 1.6; and docs/MODEL.md §2: 7 oscillatory pairs and 4 real eigenvalues.
    let asm = truck();
    let ss = StateSpace::new(&asm, "chassis", &["cab", "carriage"]).unwrap();
    let g = ss.coupling_coefficients();
    let l = ss.attenuation_coefficients().unwrap();
    assert!(g[1] > 50.0 * g[0], "{g:?}");
    assert!(
        (g[0] - 0.005).abs() < 0.002 && (g[1] - 0.7).abs() < 0.1,
        "{g:?}"
    );
    assert!(
        (l[0] - 1.0).abs() < 0.1 && (l[1] - 1.6).abs() < 0.2,
        "{l:?}"
    );
    let modes = ss.modes().unwrap();
    assert_eq!(modes.iter().filter(|m| m.oscillatory).count(), 7);
    assert_eq!(modes.iter().filter(|m| !m.oscillatory).count(), 4);
    assert!(
        modes
            .windows(2)
            .all(|w| w[0].frequency_hz <= w[1].frequency_hz)
    );
    // every mode shape is an eigenvector: (s²M + sC + K) φ ≈ 0 (listed order = q order here)
    for m in &modes {
        let s = m.eigenvalue;
        let z = DMatrix::from_fn(9, 9, |i, j| {
            s * s * asm.m[(i, j)] + s * asm.c[(i, j)] + Complex64::new(asm.k[(i, j)], 0.0)
        });
        let zn = z.norm();
        assert!(
            (z * &m.shape).norm() < 1e-9 * zn,
            "mode at {} Hz",
            m.frequency_hz
        );
    }
}

#[test]
fn fast_path_agrees_with_reference() {
    let mut rng = ChaCha8Rng::seed_from_u64(99);
    let mut analyzer = Analyzer::new();
    let mut cases = vec![(truck(), "chassis", vec!["cab", "carriage"])];
    for sizes in [vec![2], vec![3, 3], vec![2, 4, 1], vec![6, 6]] {
        let names: Vec<&str> = ["s0", "s1", "s2"][..sizes.len()].to_vec();
        cases.push((random_layout(&mut rng, 3, &sizes), "basis", names));
    }
    for (asm, basis, sprung) in cases {
        let ss = StateSpace::new(&asm, basis, &sprung).unwrap();
        let g = ss.coupling_coefficients();
        let l = ss.attenuation_coefficients().unwrap();
        let fast = analyzer.analyze(&asm, basis, &sprung).unwrap();
        let n = ss.n_states();
        assert_eq!(analyzer.n_states(), n);
        let fast_d = DMatrix::from_column_slice(n, n, analyzer.d_coupled());
        assert!(rel(&fast_d, ss.d_coupled()) < 1e-14);
        for i in 0..g.len() {
            assert!((fast.gamma[i] - g[i]).abs() <= 1e-13 * g[i]);
            assert!(
                (fast.lambda[i] - l[i]).abs() <= 1e-10 * l[i],
                "{} vs {}",
                fast.lambda[i],
                l[i]
            );
        }
    }
}

#[test]
fn accessors_follow_the_paper_blocks() {
    // chassis (1 DOF) and sprung mass (1 DOF): D_b and A_rs written out (eqs 18-21)
    let (m1, m2, k1, c1, k2, c2) = (300.0, 50.0, 2.0e4, 900.0, 8.0e3, 150.0);
    let ss = StateSpace::new(&two_mass(m1, m2, k1, c1, k2, c2), "chassis", &["sprung"]).unwrap();
    let d_b = DMatrix::from_row_slice(2, 2, &[-(c1 + c2) / m1, -(k1 + k2) / m1, 1.0, 0.0]);
    let d_s = DMatrix::from_row_slice(2, 2, &[-c2 / m2, -k2 / m2, 1.0, 0.0]);
    let a_sb = DMatrix::from_row_slice(2, 2, &[c2 / m2, k2 / m2, 0.0, 0.0]);
    let a_bs = DMatrix::from_row_slice(2, 2, &[c2 / m1, k2 / m1, 0.0, 0.0]);
    assert!(rel(&ss.state_matrix(0).unwrap(), &d_b) < 1e-15);
    assert!(rel(&ss.state_matrix(1).unwrap(), &d_s) < 1e-15);
    assert!(rel(&ss.interaction_matrix(1, 0).unwrap(), &a_sb) < 1e-15);
    assert!(rel(&ss.interaction_matrix(0, 1).unwrap(), &a_bs) < 1e-15);
    assert!(ss.state_matrix(2).is_none());
    assert!(ss.interaction_matrix(0, 0).is_none() && ss.interaction_matrix(0, 5).is_none());
    assert!(ss.a(1).is_none());
    assert_eq!(ss.n_couplings(), 1);
    assert_eq!(ss.n_states(), 4);
    assert!((ss.mass_inverse(1).unwrap()[(0, 0)] - 1.0 / m2).abs() < 1e-18);
    assert!(ss.mass_inverse(2).is_none());
    // B = blockdiag([1/m1; 0], [1/m2; 0])
    let b = DMatrix::from_row_slice(4, 2, &[1.0 / m1, 0.0, 0.0, 0.0, 0.0, 1.0 / m2, 0.0, 0.0]);
    assert!(rel(ss.b(), &b) < 1e-15);
    // D_uncoupled = blockdiag(D_B, D_S)
    let mut du = DMatrix::zeros(4, 4);
    du.view_mut((0, 0), (2, 2)).copy_from(&d_b);
    du.view_mut((2, 2), (2, 2)).copy_from(&d_s);
    assert!(rel(ss.d_uncoupled(), &du) < 1e-15);
    let body = &ss.bodies()[1];
    assert_eq!(
        (
            body.states(),
            body.velocity_states(),
            body.displacement_states(),
            body.inputs()
        ),
        (2..4, 2..3, 3..4, 1..2)
    );
}

/// A basis with three sprung bodies, of which `s0` and `s1` are joined by three mounts of
/// their own (random rows, stiffness and damping as `random_layout`'s).
fn interacting_layout(seed: u64) -> covib_mount::Assembly {
    use rand::Rng;
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut asm = random_layout(&mut rng, 3, &[2, 3, 2]);
    for _ in 0..3 {
        let e0: Vec<f64> = (0..2).map(|_| rng.random_range(-1.0..1.0)).collect();
        let e1: Vec<f64> = (0..3).map(|_| rng.random_range(-1.0..1.0)).collect();
        let k = rng.random_range(1.0..20.0);
        let c = k * rng.random_range(0.05..0.3);
        add_mount(&mut asm, 1, &e0, Some((2, &e1)), k, c);
    }
    asm
}

/// Interactions between two sprung bodies belong to `D_coupled` and stay in every
/// `D_coupled − A_i`: the first-order form, eq 23 with the interaction blocks, `γ` and `λ`
/// by both paths against Kronecker solves of the whole `D_coupled − A_i`, and the block
/// forms of the transfer functions against the direct solve.
#[test]
fn interacting_sprung_bodies() {
    let sprung = ["s0", "s1", "s2"];
    let mut analyzer = Analyzer::new();
    for seed in 0..4 {
        let asm = interacting_layout(seed);
        let ss = StateSpace::new(&asm, "basis", &sprung).unwrap();
        let (f, perm) = first_order_form(&asm, &ss);
        let ns = f.nrows();
        let reordered = DMatrix::from_fn(ns, ns, |i, j| f[(perm[i], perm[j])]);
        assert!(rel(ss.d_coupled(), &reordered) < 1e-14);
        // D_coupled = D_uncoupled + Σ A_i + A_{s0,s1} + A_{s1,s0}, the last two nonzero
        let mut sum = ss.d_uncoupled().clone();
        for i in 0..ss.n_couplings() {
            sum += ss.a(i).unwrap();
        }
        for (r, c) in [(1, 2), (2, 1)] {
            let block = ss.interaction_matrix(r, c).unwrap();
            assert!(block.norm() > 0.0);
            let (br, bc) = (&ss.bodies()[r], &ss.bodies()[c]);
            sum.view_mut((br.state_offset, bc.state_offset), block.shape())
                .copy_from(&block);
        }
        assert_eq!(&sum, ss.d_coupled());
        assert_eq!(ss.interaction_matrix(1, 3).unwrap().norm(), 0.0);
        // γ and λ: both paths against Kronecker solves of D_coupled and D_coupled − A_i
        let gamma = ss.coupling_coefficients();
        let lambda = ss.attenuation_coefficients().unwrap();
        let fast = analyzer.analyze(&asm, "basis", &sprung).unwrap();
        let d = ss.d_coupled();
        let h = kronecker_norm(d);
        for i in 0..3 {
            let removed = d - ss.a(i).unwrap();
            let want = h / kronecker_norm(&removed);
            assert!(
                (lambda[i] - want).abs() <= 1e-10 * want,
                "seed {seed}, λ_{i}"
            );
            assert!(
                (fast.lambda[i] - want).abs() <= 1e-10 * want,
                "seed {seed}, λ_{i}"
            );
            assert!((fast.gamma[i] - gamma[i]).abs() <= 1e-13 * gamma[i]);
            let want_gamma = ss.a(i).unwrap().norm() / d.norm();
            assert!((gamma[i] - want_gamma).abs() <= 1e-15 * want_gamma);
        }
        // for s0 (and s1), D_coupled − A_i does not split into S_i and the rest: the norm
        // of the split blocks would be a different number
        let b = &ss.bodies()[1];
        let states: Vec<usize> = b.states().collect();
        let rest: Vec<usize> = (0..ns).filter(|i| !states.contains(i)).collect();
        let removed = d - ss.a(0).unwrap();
        let split = kronecker_norm(&removed.select_rows(&states).select_columns(&states)).max(
            kronecker_norm(&removed.select_rows(&rest).select_columns(&rest)),
        );
        let whole = kronecker_norm(&removed);
        assert!((split - whole).abs() > 1e-6 * whole, "seed {seed}");
        // the block forms of the transfer functions, s0 and s1 taken together
        for s in [Complex64::new(0.0, 2.3), Complex64::new(-0.4, 1.1)] {
            let g = ss.transfer(s).unwrap();
            let blocks = ss.basis_transfer(s).unwrap();
            let b0 = &ss.bodies()[0];
            let cols = b0.inputs();
            let direct = g.view((b0.state_offset, cols.start), (2 * b0.ndof, b0.ndof));
            assert!((&blocks.basis - direct).norm() <= 1e-10 * direct.norm());
            for (k, gs) in blocks.sprung.iter().enumerate() {
                let bk = &ss.bodies()[k + 1];
                let direct = g.view((bk.state_offset, cols.start), (2 * bk.ndof, b0.ndof));
                assert!(
                    (gs - direct).norm() <= 1e-10 * direct.norm(),
                    "body {k} at {s}"
                );
            }
        }
    }
}
