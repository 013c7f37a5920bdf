//! Newmark-β against closed forms (single-DOF oscillator) and invariants (energy), on
//! dynamic-size matrices as the ride model uses them.

use covib_road::{Newmark, NewmarkParams, RoadError};
use nalgebra::{DMatrix, DVector, Dyn, Matrix1, SMatrix, SVector};
use proptest::prelude::*;

fn sdof(m: f64, c: f64, k: f64, h: f64, p: NewmarkParams) -> Newmark<Dyn> {
    let one = |x: f64| DMatrix::from_element(1, 1, x);
    Newmark::new(one(m), one(c), one(k), h, p).unwrap()
}

#[allow(non_snake_case)]
fn Vector1(x: f64) -> DVector<f64> {
    DVector::from_element(1, x)
}

#[test]
fn damped_free_vibration_matches_closed_form() {
    // q(t) = e^{-ζωt} (q0 cos ω_d t + (v0 + ζω q0)/ω_d sin ω_d t), ω_d = ω sqrt(1 - ζ²)
    // (any vibration text, e.g. Rao, Mechanical Vibrations, eq 2.72).
    let (m, k, zeta): (f64, f64, f64) = (2.0, 800.0, 0.05);
    let w = (k / m).sqrt();
    let c = 2.0 * zeta * m * w;
    let h = 0.005 / w; // ωh = 0.005: global error ~ (ωh)² ωt / 12 ≈ 1e-4 of the amplitude at ωt = 50
    let (q0, v0) = (0.01, -0.3);
    let mut nm = sdof(m, c, k, h, NewmarkParams::default());
    nm.set_state(0.0, &Vector1(q0), &Vector1(v0), &Vector1(0.0))
        .unwrap();
    let wd = w * (1.0 - zeta * zeta).sqrt();
    let amp = (q0 * q0 + ((v0 + zeta * w * q0) / wd).powi(2)).sqrt();
    let steps = (50.0 / (w * h)) as usize;
    for _ in 0..steps {
        nm.step(&Vector1(0.0)).unwrap();
        let t = nm.time();
        let exact = (-zeta * w * t).exp()
            * (q0 * (wd * t).cos() + (v0 + zeta * w * q0) / wd * (wd * t).sin());
        assert!((nm.displacement()[0] - exact).abs() < 2e-4 * amp, "t = {t}");
    }
}

#[test]
fn harmonic_steady_state_amplitude() {
    // X = F / sqrt((k − mΩ²)² + (cΩ)²) (steady state of the forced damped oscillator).
    let (m, c, k, f0) = (1.5, 30.0, 6000.0, 12.0);
    for omega in [20.0, 63.0, 150.0] {
        let h = 1e-4;
        let mut nm = sdof(m, c, k, h, NewmarkParams::default());
        // Transient decays as e^{-ζωt}, ζω = c/(2m) = 10/s: after 3 s it is e^{-30}.
        let n_settle = (3.0 / h) as usize;
        let period = std::f64::consts::TAU / omega;
        let n_meas = (2.0 * period / h) as usize;
        let mut peak: f64 = 0.0;
        for i in 0..n_settle + n_meas {
            let t = (i + 1) as f64 * h;
            nm.step(&Vector1(f0 * (omega * t).sin())).unwrap();
            if i >= n_settle {
                peak = peak.max(nm.displacement()[0].abs());
            }
        }
        let x = f0 / ((k - m * omega * omega).powi(2) + (c * omega).powi(2)).sqrt();
        // Sampling the peak at h: cos error ≤ (Ωh)²/8 ≈ 3e-5; integration error ~(Ωh)²/12.
        assert!((peak / x - 1.0).abs() < 1e-3, "Ω = {omega}: {peak} vs {x}");
    }
}

#[test]
fn average_acceleration_period_is_exactly_elongated() {
    // Undamped SDOF, q0 = 1, v0 = 0: the trapezoidal rule gives exactly
    // q_n = cos(n ω̄ h), ω̄ h = 2 atan(ωh/2) (Hughes, The Finite Element Method, §9.3),
    // hence ΔT/T = ωh / (2 atan(ωh/2)) − 1 ≈ (ωh)²/12.
    for wh in [0.05, 0.3, 1.0, 2.5] {
        let (m, k) = (1.0, 4.0);
        let w = 2.0;
        let h = wh / w;
        let mut nm = sdof(m, 0.0, k, h, NewmarkParams::default());
        nm.set_state(0.0, &Vector1(1.0), &Vector1(0.0), &Vector1(0.0))
            .unwrap();
        let wbar_h = 2.0 * (wh / 2.0).atan();
        for n in 1..=2000 {
            nm.step(&Vector1(0.0)).unwrap();
            let e = (n as f64 * wbar_h).cos();
            assert!(
                (nm.displacement()[0] - e).abs() < 1e-11,
                "ωh = {wh}, n = {n}"
            );
        }
    }
    // The small-step expansion ΔT/T ≈ (ωh)²/12: the exact form differs by O((ωh)⁴).
    let wh: f64 = 0.1;
    let elong = wh / (2.0 * (wh / 2.0).atan()) - 1.0;
    assert!((elong / (wh * wh / 12.0) - 1.0).abs() < 0.01);
}

#[test]
fn energy_balance_with_damping() {
    // For the trapezoidal rule, exactly: E_N − E_0 = Σ Δqᵀ f̄ − Σ h v̄ᵀ C v̄
    // (input work = stored + dissipated), with f̄, v̄ the step averages.
    let m = DMatrix::from_row_slice(3, 3, &[2.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 3.0]);
    let k = DMatrix::from_row_slice(
        3,
        3,
        &[
            300.0, -100.0, 0.0, -100.0, 250.0, -150.0, 0.0, -150.0, 150.0,
        ],
    );
    let c = &k * 0.01 + &m * 0.5;
    let h = 1e-3;
    let mut nm = Newmark::new(m, c.clone(), k, h, NewmarkParams::default()).unwrap();
    let force = |t: f64| DVector::from_vec(vec![(7.0 * t).sin(), 0.0, 2.0 * (13.0 * t).cos()]);
    let z = DVector::zeros(3);
    nm.set_state(0.0, &z, &z, &force(0.0)).unwrap();
    let (mut work, mut dissipated) = (0.0, 0.0);
    let e0 = nm.energy();
    for n in 0..5000 {
        let (q0, v0) = (nm.displacement().clone(), nm.velocity().clone());
        let f0 = force(n as f64 * h);
        let f1 = force((n + 1) as f64 * h);
        nm.step(&f1).unwrap();
        let dq = nm.displacement() - q0;
        let vbar = (nm.velocity() + v0) * 0.5;
        work += dq.dot(&((f0 + &f1) * 0.5));
        dissipated += h * vbar.dot(&(&c * &vbar));
    }
    let stored = nm.energy() - e0;
    assert!(work > 0.0 && dissipated > 0.0 && stored > 0.0);
    assert!(
        (work - dissipated - stored).abs() < 1e-12 * work,
        "{work} {dissipated} {stored}"
    );
}

#[test]
fn fixed_and_dynamic_sizes_agree() {
    let m = SMatrix::<f64, 2, 2>::new(1.0, 0.2, 0.2, 2.0);
    let c = SMatrix::<f64, 2, 2>::new(0.3, -0.1, -0.1, 0.2);
    let k = SMatrix::<f64, 2, 2>::new(50.0, -20.0, -20.0, 40.0);
    let p = NewmarkParams {
        beta: 0.3,
        gamma: 0.6,
    };
    let mut a = Newmark::new(m, c, k, 0.01, p).unwrap();
    let dm = |x: &SMatrix<f64, 2, 2>| DMatrix::from_fn(2, 2, |i, j| x[(i, j)]);
    let mut b = Newmark::new(dm(&m), dm(&c), dm(&k), 0.01, p).unwrap();
    for n in 0..500 {
        let f = (n as f64 * 0.03).sin();
        a.step(&SVector::<f64, 2>::new(f, -f)).unwrap();
        b.step(&DVector::from_vec(vec![f, -f])).unwrap();
    }
    assert!((a.displacement()[0] - b.displacement()[0]).abs() < 1e-14);
    assert!((a.velocity()[1] - b.velocity()[1]).abs() < 1e-13);
}

#[test]
fn invalid_inputs_are_errors() {
    let one = || Matrix1::new(1.0);
    for h in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let e = Newmark::new(one(), one(), one(), h, NewmarkParams::default()).unwrap_err();
        assert!(matches!(e, RoadError::InvalidTimeStep { .. }), "{e}");
    }
    for (beta, gamma) in [(0.0, 0.5), (-0.1, 0.5), (0.25, -0.5), (f64::NAN, 0.5)] {
        let e = Newmark::new(one(), one(), one(), 0.1, NewmarkParams { beta, gamma }).unwrap_err();
        assert!(matches!(e, RoadError::InvalidNewmark { .. }), "{e}");
    }
    let e = Newmark::new(
        Matrix1::new(0.0),
        one(),
        one(),
        0.1,
        NewmarkParams::default(),
    )
    .unwrap_err();
    assert!(matches!(e, RoadError::Singular { .. }), "{e}");
    let e = Newmark::new(
        DMatrix::identity(2, 2),
        DMatrix::identity(3, 3),
        DMatrix::identity(2, 2),
        0.1,
        NewmarkParams::default(),
    )
    .unwrap_err();
    assert!(matches!(e, RoadError::DimensionMismatch { .. }), "{e}");
    let mut nm = Newmark::new(
        DMatrix::identity(2, 2),
        DMatrix::identity(2, 2),
        DMatrix::identity(2, 2),
        0.1,
        NewmarkParams::default(),
    )
    .unwrap();
    let e = nm
        .set_state(
            0.0,
            &DVector::zeros(3),
            &DVector::zeros(2),
            &DVector::zeros(2),
        )
        .unwrap_err();
    assert!(matches!(e, RoadError::DimensionMismatch { .. }), "{e}");
}

fn spd(n: usize, vals: &[f64], shift: f64) -> DMatrix<f64> {
    let a = DMatrix::from_fn(n, n, |i, j| vals[i * n + j]);
    &a * a.transpose() + DMatrix::identity(n, n) * shift
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    /// Undamped, unforced, average acceleration: ½q̇ᵀMq̇ + ½qᵀKq is conserved to round-off,
    /// for random SPD M and K of random size and any step.
    #[test]
    fn undamped_energy_is_conserved(
        n in 1usize..7,
        mv in proptest::collection::vec(-1.0f64..1.0, 36),
        kv in proptest::collection::vec(-10.0f64..10.0, 36),
        q0 in proptest::collection::vec(-1.0f64..1.0, 6),
        h in 0.001f64..0.5,
    ) {
        let m = spd(n, &mv, 0.1);
        let k = spd(n, &kv, 0.5);
        let c = DMatrix::zeros(n, n);
        let mut nm = Newmark::new(m, c, k, h, NewmarkParams::default()).unwrap();
        let q = DVector::from_fn(n, |i, _| q0[i]);
        let z = DVector::zeros(n);
        nm.set_state(0.0, &q, &z, &z).unwrap();
        let e0 = nm.energy();
        for _ in 0..300 {
            nm.step(&z).unwrap();
        }
        // Round-off, accumulated over the steps: a step's update sums terms of size
        // (ω_max h)² q when the step is long and q / (ω_min h) when it is short, and the
        // energy weighs the errors by M and K. (A fixed 1e-11 was exceeded: 1.9e-11 by a
        // 4 x 4 case with cond K = 536, 1.6e-11 by a 1 x 1 case with ω h near 16 and 5.6e-12
        // relative to a tiny energy by one with ω h = 0.0012.)
        let (w2_min, w2_max) = omega_squared_range(nm.mass(), nm.stiffness());
        let scale = 1.0 + w2_max * h * h + 1.0 / (w2_min.sqrt() * h);
        let conditioning = cond(nm.mass()) + cond(nm.stiffness());
        let tol = 8.0 * f64::EPSILON * 300.0 * conditioning * scale;
        prop_assert!(
            (nm.energy() - e0).abs() <= tol * e0,
            "{} vs {} (tolerance {tol:e} relative)",
            nm.energy(),
            e0
        );
    }
}

/// The smallest and largest `ω²` of `K φ = ω² M φ` (`M = L Lᵀ`: the eigenvalues of
/// `L⁻¹ K L⁻ᵀ`).
fn omega_squared_range(m: &DMatrix<f64>, k: &DMatrix<f64>) -> (f64, f64) {
    let li = m.clone().cholesky().unwrap().l().try_inverse().unwrap();
    let w = nalgebra::SymmetricEigen::new(&li * k * li.transpose()).eigenvalues;
    (w.min(), w.max())
}

/// The 2-norm condition number of an SPD matrix.
fn cond(a: &DMatrix<f64>) -> f64 {
    let w = nalgebra::SymmetricEigen::new(a.clone()).eigenvalues;
    w.max() / w.min()
}
