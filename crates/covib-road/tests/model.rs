//! The generic ride model on small hand-built systems with closed-form references (a
//! quarter car, a pitch-plane bar on two supports), the road under each input, the
//! energy balance of the whole path, and the model's checks.

use covib_road::{
    Excitation, History, Observer, ResponsePoint, RideConfig, RideModel, RideSummary, RoadClass,
    RoadError, RoadInput, RoadInputs, RoadSpec, SampledInputs, Step, Track, frequency_domain_rms,
    integrate, point_response, simulate, simulate_observed,
};
use nalgebra::{DMatrix, DVector};
use num_complex::Complex64;
use std::f64::consts::TAU;

/// Quarter car: sprung mass `ms` on a suspension `ks, cs` over an unsprung mass `mu` on a
/// tyre `kt, ct` (DOFs `z_s, z_u`, up positive).
struct Quarter {
    ms: f64,
    mu: f64,
    ks: f64,
    cs: f64,
    kt: f64,
    ct: f64,
}

const QUARTER: Quarter = Quarter {
    ms: 400.0,
    mu: 45.0,
    ks: 22_000.0,
    cs: 1_500.0,
    kt: 190_000.0,
    ct: 120.0,
};

impl Quarter {
    fn model(&self) -> RideModel {
        let Quarter {
            ms,
            mu,
            ks,
            cs,
            kt,
            ct,
        } = *self;
        RideModel {
            m: DMatrix::from_row_slice(2, 2, &[ms, 0.0, 0.0, mu]),
            c: DMatrix::from_row_slice(2, 2, &[cs, -cs, -cs, cs + ct]),
            k: DMatrix::from_row_slice(2, 2, &[ks, -ks, -ks, ks + kt]),
            dof_names: vec!["body z".into(), "wheel z".into()],
            inputs: vec![RoadInput {
                name: "tyre".into(),
                track: Track::Left,
                x: 0.0,
                stiffness: DVector::from_vec(vec![0.0, kt]),
                damping: DVector::from_vec(vec![0.0, ct]),
            }],
            points: vec![
                ResponsePoint {
                    name: "body".into(),
                    row: DVector::from_vec(vec![1.0, 0.0]),
                },
                ResponsePoint {
                    name: "wheel".into(),
                    row: DVector::from_vec(vec![0.0, 1.0]),
                },
            ],
        }
    }

    /// Accelerations of body and wheel per unit road height, from the two equations of
    /// motion by hand: with `S = ks + iωcs`, `T = kt + iωct`,
    /// `Z_s/W = T S / D`, `Z_u/W = T (S − ω² ms) / D`,
    /// `D = (S − ω² ms)(S + T − ω² mu) − S²`; acceleration `−ω² Z`.
    fn closed_form(&self, f: f64) -> [Complex64; 2] {
        let w = TAU * f;
        let s = Complex64::new(self.ks, w * self.cs);
        let t = Complex64::new(self.kt, w * self.ct);
        let w2 = w * w;
        let d = (s - w2 * self.ms) * (s + t - w2 * self.mu) - s * s;
        [-w2 * t * s / d, -w2 * t * (s - w2 * self.ms) / d]
    }
}

#[test]
fn quarter_car_transfer_function_is_the_closed_form() {
    let model = QUARTER.model();
    for f in [0.05, 0.5, 1.2, 3.0, 9.7, 25.0, 80.0] {
        let h = point_response(&model, 12.0, f).unwrap();
        let e = QUARTER.closed_form(f);
        for p in 0..2 {
            assert!(
                (h[p][0] - e[p]).norm() <= 1e-12 * e[p].norm(),
                "point {p} at {f} Hz: {} vs {}",
                h[p][0],
                e[p]
            );
            // Nothing runs on the right track.
            assert_eq!(h[p][1], Complex64::new(0.0, 0.0));
        }
    }
}

#[test]
fn quarter_car_rms_is_the_closed_form_integral() {
    // a_rms² = ∫ |H(f)|² G_d(f/v)/v df over v n_lo..v n_hi, here by an independent
    // quadrature of the closed form: the trapezoid rule in ln f with 400 000 intervals
    // (error ~ h² f''/12 ≈ 1e-10 relative), against the crate's Simpson rule in ln f.
    let model = QUARTER.model();
    let cfg = RideConfig::new(RoadClass::C, 15.0);
    let fd = frequency_domain_rms(&model, &cfg).unwrap();
    let v = cfg.speed;
    let s = cfg.spectrum;
    let (a, b) = ((v * s.n_lo).ln(), (v * s.n_hi).ln());
    let n = 400_000;
    let h = (b - a) / n as f64;
    let mut acc = [0.0; 2];
    for i in 0..=n {
        let f = (a + i as f64 * h).exp();
        let g = s.g_d((f / v).clamp(s.n_lo, s.n_hi)) / v;
        let wgt = if i == 0 || i == n { 0.5 } else { 1.0 };
        let e = QUARTER.closed_form(f);
        for p in 0..2 {
            acc[p] += e[p].norm_sqr() * g * f * wgt * h;
        }
    }
    for p in 0..2 {
        let r = acc[p].sqrt();
        assert!(
            (fd[p].rms / r - 1.0).abs() < 1e-7,
            "point {p}: {} vs {r}",
            fd[p].rms
        );
    }
}

#[test]
fn quarter_car_time_domain_agrees_with_the_frequency_domain() {
    // 200 s at 15 m/s on a class C road (one track), statistics after 5 s: the window is
    // 97.5 % of the multisine's period, so the cross terms nearly cancel. Within 3 %,
    // unweighted and W_k-weighted.
    let model = QUARTER.model();
    let cfg = RideConfig {
        duration: 200.0,
        ..RideConfig::new(RoadClass::C, 15.0)
    };
    let stats = simulate(&model, &cfg).unwrap();
    let s = RideSummary::new(&model, &cfg, &stats).unwrap();
    for p in &s.points {
        let r = p.rms_m_s2 / p.rms_frequency_domain_m_s2 - 1.0;
        let w = p.wk_rms_m_s2 / p.wk_rms_frequency_domain_m_s2 - 1.0;
        eprintln!("{}: rms {r:+.4}, W_k {w:+.4}", p.name);
        assert!(r.abs() < 0.03 && w.abs() < 0.03, "{p:?}");
        assert!(p.peak_m_s2 > p.rms_m_s2);
    }
}

/// A rigid bar (mass `m`, pitch inertia `i`) on two vertical supports at `x1 > 0 > x2`
/// (DOFs `z`, pitch `β`; a point at `x` moves `z − x β`), both on the left track, or the
/// rear one on the right.
fn bar(rear_on_right: bool) -> (RideModel, [f64; 6]) {
    let (m, i, x1, x2, k1, k2, c1, c2) = (900.0, 1100.0, 1.3, -1.5, 4.0e4, 5.0e4, 900.0, 700.0);
    let g = |x: f64| DVector::from_vec(vec![1.0, -x]);
    let (g1, g2) = (g(x1), g(x2));
    let k = &g1 * g1.transpose() * k1 + &g2 * g2.transpose() * k2;
    let c = &g1 * g1.transpose() * c1 + &g2 * g2.transpose() * c2;
    let model = RideModel {
        m: DMatrix::from_row_slice(2, 2, &[m, 0.0, 0.0, i]),
        c,
        k,
        dof_names: vec!["z".into(), "pitch".into()],
        inputs: vec![
            RoadInput {
                name: "front".into(),
                track: Track::Left,
                x: x1,
                stiffness: &g1 * k1,
                damping: &g1 * c1,
            },
            RoadInput {
                name: "rear".into(),
                track: if rear_on_right {
                    Track::Right
                } else {
                    Track::Left
                },
                x: x2,
                stiffness: &g2 * k2,
                damping: &g2 * c2,
            },
        ],
        points: vec![ResponsePoint {
            name: "nose".into(),
            row: g(2.0),
        }],
    };
    (model, [x1, x2, k1, k2, c1, c2])
}

#[test]
fn two_supports_on_one_track_see_the_delayed_road() {
    // By hand, Cramer's rule on the 2×2 system A X = b, with
    // A = [[k1 + k2 − ω²m + iω(c1 + c2), −(k1 x1 + k2 x2) − iω(c1 x1 + c2 x2)], [same,
    //      k1 x1² + k2 x2² − ω² I + iω(c1 x1² + c2 x2²)]],
    // b = Σ_j (k_j + iωc_j) e^{−iωτ_j} (1, −x_j), τ_front = 0, τ_rear = (x1 − x2)/v,
    // and the nose (x = 2) accelerates −ω² (Z − 2 B).
    let v = 9.0;
    for rear_on_right in [false, true] {
        let (model, [x1, x2, k1, k2, c1, c2]) = bar(rear_on_right);
        let (m, i) = (model.m[(0, 0)], model.m[(1, 1)]);
        for f in [0.3, 1.1, 2.9, 7.0] {
            let w = TAU * f;
            let cx = |re: f64, im: f64| Complex64::new(re, im);
            let a11 = cx(k1 + k2 - w * w * m, w * (c1 + c2));
            let a12 = cx(-(k1 * x1 + k2 * x2), -w * (c1 * x1 + c2 * x2));
            let a22 = cx(
                k1 * x1 * x1 + k2 * x2 * x2 - w * w * i,
                w * (c1 * x1 * x1 + c2 * x2 * x2),
            );
            let det = a11 * a22 - a12 * a12;
            let input = |k: f64, c: f64, x: f64, tau: f64| {
                let s = cx(k, w * c) * Complex64::from_polar(1.0, -w * tau);
                [s, -s * x]
            };
            let solve = |b: [Complex64; 2]| {
                let z = (a22 * b[0] - a12 * b[1]) / det;
                let beta = (a11 * b[1] - a12 * b[0]) / det;
                -w * w * (z - 2.0 * beta)
            };
            let front = solve(input(k1, c1, x1, 0.0));
            let rear = solve(input(k2, c2, x2, (x1 - x2) / v));
            let expected = if rear_on_right {
                [front, rear]
            } else {
                [front + rear, Complex64::new(0.0, 0.0)]
            };
            let h = point_response(&model, v, f).unwrap();
            for t in 0..2 {
                assert!(
                    (h[0][t] - expected[t]).norm() <= 1e-12 * expected[0].norm(),
                    "right = {rear_on_right}, {f} Hz, track {t}: {} vs {}",
                    h[0][t],
                    expected[t]
                );
            }
        }
    }
}

#[test]
fn the_road_under_each_input_is_the_delayed_harmonic_sum() {
    // v = 10 m/s, h = 1 ms: dx = 1 cm, and the rear support (2.8 m behind) sees the
    // front one's road 280 steps later. Blocks of 97 steps against the direct O(K) sum.
    let (model, [x1, x2, ..]) = bar(false);
    let road = RoadSpec::new(RoadClass::D, 60.0)
        .with_seed(3)
        .build()
        .unwrap();
    let (v, dt, steps) = (10.0, 1e-3, 1000);
    let scale = road.amplitudes().iter().sum::<f64>();
    let mut r = RoadInputs::with_block(&model, &road, v, dt, steps, 97).unwrap();
    let whole = SampledInputs::from_road(&model, &road, v, dt, steps).unwrap();
    let lag = ((x1 - x2) / (v * dt)).round() as usize;
    assert_eq!(lag, 280);
    let mut n = 0;
    while n <= steps {
        let len = r.prepare(n).unwrap();
        assert!((1..=97).contains(&len));
        for i in 0..len {
            let step = n + i;
            for (j, inp) in model.inputs.iter().enumerate() {
                let x = v * step as f64 * dt + inp.x - x2;
                let e = road.height_direct(inp.track, x);
                assert!(
                    (r.height(j, i) - e).abs() < 1e-12 * scale,
                    "input {j} step {step}"
                );
                assert!((whole.heights()[j][step] - r.height(j, i)).abs() < 1e-12 * scale);
                let ed = v * road.slope_direct(inp.track, x);
                assert!((r.velocity(j, i) - ed).abs() < 1e-10 * v * scale);
            }
            if step >= lag {
                let back = whole.heights()[0][step - lag];
                assert!(
                    (r.height(1, i) - back).abs() < 1e-12 * scale,
                    "delay at {step}"
                );
            }
        }
        n += len;
    }
    assert!(r.prepare(steps + 1).is_err());
}

#[test]
fn streamed_and_whole_record_runs_agree() {
    // The same road generated in blocks of 16 384 steps or all at once: the same
    // statistics up to round-off. The whole-record evaluation carries the phase
    // 2π n_k x to x = L = 800 m through the rounded chirp θ = Δn·dx, an error of about
    // ε n_hi L = 2.5e-13 cycles (1.6e-12 rad) at the end; the blocks restart it at each
    // block's start. Tolerance 1e-10.
    let model = QUARTER.model();
    let cfg = RideConfig {
        duration: 40.0,
        psd_segment: Some(4096),
        ..RideConfig::new(RoadClass::B, 20.0)
    };
    let road = cfg.road_spec(0.0).unwrap().build().unwrap();
    let mut blocks = RoadInputs::new(&model, &road, cfg.speed, cfg.dt, cfg.steps()).unwrap();
    assert!(blocks.block() < cfg.steps());
    let a = integrate(&model, &mut blocks, &cfg, &mut ()).unwrap();
    let mut whole =
        SampledInputs::from_road(&model, &road, cfg.speed, cfg.dt, cfg.steps()).unwrap();
    let b = integrate(&model, &mut whole, &cfg, &mut ()).unwrap();
    let c = simulate(&model, &cfg).unwrap();
    for ((p, q), r) in a.points.iter().zip(&b.points).zip(&c.points) {
        for (x, y) in [(p.rms, q.rms), (p.wk_rms, q.wk_rms), (p.peak, q.peak)] {
            assert!((x / y - 1.0).abs() < 1e-10, "{}: {x} vs {y}", p.name);
        }
        assert_eq!(p, r, "simulate is the block-wise integration");
    }
}

#[test]
fn energy_balance_of_the_whole_path() {
    // For the trapezoidal rule, exactly: E_N − E_0 = Σ Δqᵀ f̄ − Σ h q̇̄ᵀ C q̇̄ (road work =
    // stored + dissipated), with f̄, q̇̄ the step averages, E = ½q̇ᵀMq̇ + ½qᵀKq; the road
    // force includes the tyre damper's ct ẇ.
    struct Energy {
        m: DMatrix<f64>,
        k: DMatrix<f64>,
        c: DMatrix<f64>,
        h: f64,
        prev: Option<(DVector<f64>, DVector<f64>, DVector<f64>)>,
        work: f64,
        dissipated: f64,
        e: Vec<f64>,
    }
    impl Observer for Energy {
        fn step(&mut self, s: &Step<'_>) {
            let q = DVector::from_column_slice(s.displacement);
            let v = DVector::from_column_slice(s.velocity);
            let f = DVector::from_column_slice(s.force);
            self.e
                .push(0.5 * v.dot(&(&self.m * &v)) + 0.5 * q.dot(&(&self.k * &q)));
            if let Some((q0, v0, f0)) = &self.prev {
                let vbar = (&v + v0) * 0.5;
                self.work += (&q - q0).dot(&((&f + f0) * 0.5));
                self.dissipated += self.h * vbar.dot(&(&self.c * &vbar));
            }
            self.prev = Some((q, v, f));
        }
    }
    let model = QUARTER.model();
    let cfg = RideConfig {
        duration: 12.0,
        ..RideConfig::new(RoadClass::D, 20.0)
    };
    let mut e = Energy {
        m: model.m.clone(),
        k: model.k.clone(),
        c: model.c.clone(),
        h: cfg.dt,
        prev: None,
        work: 0.0,
        dissipated: 0.0,
        e: Vec::new(),
    };
    simulate_observed(&model, &cfg, &mut e).unwrap();
    let stored = e.e.last().unwrap() - e.e[0];
    assert_eq!(e.e.len(), cfg.steps() + 1);
    assert!(e.dissipated > 0.0);
    let scale = e.work.abs().max(e.dissipated);
    assert!(
        (e.work - e.dissipated - stored).abs() < 1e-9 * scale,
        "{} {} {stored}",
        e.work,
        e.dissipated
    );
}

#[test]
fn the_run_starts_at_static_equilibrium() {
    // K q_0 = f_0 (the road force at t = 0), q̇_0 = 0: the first step's state.
    struct First(Option<(Vec<f64>, Vec<f64>, Vec<f64>)>);
    impl Observer for First {
        fn step(&mut self, s: &Step<'_>) {
            if s.n == 0 {
                self.0 = Some((
                    s.displacement.to_vec(),
                    s.velocity.to_vec(),
                    s.force.to_vec(),
                ));
            }
        }
    }
    let model = QUARTER.model();
    let cfg = RideConfig {
        duration: 6.0,
        ..RideConfig::new(RoadClass::E, 10.0)
    };
    let mut first = First(None);
    simulate_observed(&model, &cfg, &mut first).unwrap();
    let (q, v, f) = first.0.unwrap();
    let r = &model.k * DVector::from_vec(q) - DVector::from_vec(f.clone());
    assert!(r.amax() < 1e-9 * f.iter().fold(0.0f64, |m, x| m.max(x.abs())));
    assert!(v.iter().all(|&x| x == 0.0));
}

#[test]
fn history_holds_every_step_of_every_point() {
    let model = QUARTER.model();
    let cfg = RideConfig {
        duration: 6.0,
        ..RideConfig::new(RoadClass::A, 10.0)
    };
    let mut h = History::new();
    let s = simulate_observed(&model, &cfg, &mut h).unwrap();
    assert_eq!(h.points.len(), 2);
    assert!(h.points.iter().all(|p| p.len() == cfg.steps() + 1));
    assert_eq!(s.points[0].samples, cfg.settled_samples());
    assert_eq!(
        h.settled(0, cfg.settling_step()).len(),
        cfg.settled_samples()
    );
}

#[test]
fn bad_models_are_typed_errors_naming_the_culprit() {
    let good = QUARTER.model();
    let cfg = RideConfig::new(RoadClass::B, 10.0);
    let err = |m: RideModel| {
        let e = m.validate().unwrap_err();
        // Every ride function refuses the same model with the same error.
        assert_eq!(simulate(&m, &cfg).unwrap_err(), e);
        assert_eq!(frequency_domain_rms(&m, &cfg).unwrap_err(), e);
        assert_eq!(point_response(&m, 10.0, 1.0).unwrap_err(), e);
        e
    };
    let mut m = good.clone();
    m.inputs.clear();
    let e = err(m);
    assert_eq!(e, RoadError::NoRoadInput);
    assert!(e.to_string().contains("input = \"left\""), "{e}");
    let mut m = good.clone();
    m.points.clear();
    assert_eq!(err(m), RoadError::NoResponsePoint);
    let mut m = good.clone();
    m.k[(0, 1)] += 1.0;
    let e = err(m);
    assert!(
        matches!(e, RoadError::NotSymmetric { what: "K", .. }),
        "{e}"
    );
    let mut m = good.clone();
    m.c[(1, 1)] = f64::NAN;
    assert!(err(m).to_string().contains("matrix C"));
    let mut m = good.clone();
    m.m[(0, 0)] = -1.0;
    assert!(matches!(err(m), RoadError::NotPositiveDefinite { .. }));
    let mut m = good.clone();
    m.inputs[0].stiffness = DVector::zeros(3);
    let e = err(m);
    assert!(
        matches!(&e, RoadError::ModelSize { what, expected: 2, got: 3 } if what.contains("tyre")),
        "{e}"
    );
    let mut m = good.clone();
    m.inputs[0].x = f64::INFINITY;
    assert!(err(m).to_string().contains("`tyre`"));
    let mut m = good.clone();
    m.points[1].row = DVector::zeros(1);
    assert!(err(m).to_string().contains("`wheel`"));
    let mut m = good.clone();
    m.points[1].name = "body".into();
    let e = err(m);
    assert!(matches!(e, RoadError::DuplicateName { .. }), "{e}");
    let mut m = good.clone();
    m.dof_names.pop();
    assert!(matches!(err(m), RoadError::ModelSize { .. }));
    let mut m = good;
    m.k = DMatrix::zeros(3, 3);
    assert!(matches!(err(m), RoadError::ModelSize { .. }));
}
