//! The 15-DOF truck: statics against a hand calculation, the time response against the
//! transfer function and the frequency-domain RMS, and the input checks.

use covib_road::{
    AXLE_Z, Output, RideConfig, RideSummary, RoadClass, RoadError, RoadSpec, TruckModel,
    TyreInputs, Vec15, frequency_domain_rms, integrate, simulate, track_response,
};
use covib_vehicle::Params;

#[test]
fn matrices_are_symmetric_and_positive_definite() {
    let t = TruckModel::baseline();
    for m in [&t.m, &t.c, &t.k] {
        assert!((m - m.transpose()).abs().max() <= 1e-9 * m.abs().max());
    }
    assert!(t.k.cholesky().is_some());
    assert!(t.m.cholesky().is_some());
}

#[test]
fn rigid_motions_deform_only_the_tyres() {
    // A rigid heave, roll or pitch of the whole truck about the chassis CoG leaves every
    // mount and suspension undeformed (x forward, y left, row (1, y, −x)), so
    // (K − K_tyres) u = 0.
    let p = Params::baseline();
    let t = TruckModel::from_params(&p);
    let mut k_tyres = t.k * 0.0;
    for ty in &t.tyres {
        k_tyres += ty.row() * ty.row().transpose() * ty.k;
    }
    let xs = [0.0, p["l5"], -p["l6"]];
    let axle_x = [p["l1"], -p["l2"] + p["b_tandem"], -p["l2"] - p["b_tandem"]];
    for (z, roll, pitch) in [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)] {
        let mut u = Vec15::zeros();
        for (b, x) in xs.iter().enumerate() {
            u[3 * b] = z - x * pitch;
            u[3 * b + 1] = roll;
            u[3 * b + 2] = pitch;
        }
        for (a, x) in axle_x.iter().enumerate() {
            u[AXLE_Z[a]] = z - x * pitch;
            u[AXLE_Z[a] + 1] = roll;
        }
        let r = (t.k - k_tyres) * u;
        assert!(
            r.abs().max() < 1e-6 * t.k.abs().max(),
            "{z} {roll} {pitch}: {r}"
        );
    }
}

#[test]
fn static_axle_loads_follow_the_lever_rule() {
    // Under gravity the balance beam splits its load equally between middle and rear
    // axle, so the truck is statically determinate on two supports, x = l1 and x = −l2:
    // F_front = (Σ m_i g x_i + W l2)/(l1 + l2), F_tandem = W − F_front (hand statics).
    let p = Params::baseline();
    let t = TruckModel::from_params(&p);
    let g = 9.81;
    let b = p["b_tandem"];
    let bodies = [
        (p["m_cha"], 0.0),
        (p["m_cab"], p["l5"]),
        (p["m_car"], -p["l6"]),
        (p["m_ax1"], p["l1"]),
        (p["m_ax2"], -p["l2"] + b),
        (p["m_ax3"], -p["l2"] - b),
    ];
    let w: f64 = bodies.iter().map(|(m, _)| m * g).sum();
    let moment: f64 = bodies.iter().map(|(m, x)| m * g * x).sum();
    let f_front = (moment + w * p["l2"]) / (p["l1"] + p["l2"]);
    let mut f = Vec15::zeros();
    for (i, dof) in [0, 3, 6, 9, 11, 13].into_iter().enumerate() {
        f[dof] = -bodies[i].0 * g;
    }
    let q = t.k.lu().solve(&f).unwrap();
    // Upward tyre force on the truck: −k g·q (road at 0).
    let load: Vec<f64> = t.tyres.iter().map(|ty| -ty.k * ty.row().dot(&q)).collect();
    assert!((load.iter().sum::<f64>() - w).abs() < 1e-9 * w);
    assert!(
        (load[0] + load[1] - f_front).abs() < 1e-9 * w,
        "{} vs {f_front}",
        load[0] + load[1]
    );
    assert!((load[2] + load[3] - (load[4] + load[5])).abs() < 1e-9 * w);
    assert!((load[0] - load[1]).abs() < 1e-9 * w, "left-right symmetric");
}

#[test]
fn single_harmonic_road_matches_the_transfer_function() {
    // One component per track: steady state z̈ = Re(a (H_L e^{iφL} + H_R e^{iφR}) e^{iωt})
    // (H from the frequency-domain solve, delays included). Newmark's phase error at
    // ωh ≈ 0.03 is ~(ωh)²/12 ≈ 1e-4; 20 s of settling kills the transient (e^{-20}).
    let t = TruckModel::baseline();
    let v = 15.0;
    for (lo, hi) in [(0.09, 0.11), (0.5, 0.52), (0.7, 0.72)] {
        let road = RoadSpec::new(RoadClass::C, 2000.0)
            .with_band(lo, hi)
            .with_components(1)
            .with_seed(9)
            .build()
            .unwrap();
        let n0 = road.frequency(0);
        let f = v * n0;
        let dt = 1e-3;
        let steps = 30_000;
        let inputs = TyreInputs::from_road(&t, &road, v, dt, steps).unwrap();
        let r = integrate(&t, &inputs, dt, 20.0, Default::default()).unwrap();
        let h = track_response(&t, v, f).unwrap();
        let a = road.amplitudes()[0];
        // The front tyre is at s = v t + span; the sum's phase there is φ + 2π n0 span.
        let span = t.x_front() - t.x_rear();
        for (oi, out) in Output::BOTH.iter().enumerate() {
            let zl = num_complex::Complex64::from_polar(
                a,
                road.phases(covib_road::Track::Left)[0] + std::f64::consts::TAU * n0 * span,
            );
            let zr = num_complex::Complex64::from_polar(
                a,
                road.phases(covib_road::Track::Right)[0] + std::f64::consts::TAU * n0 * span,
            );
            let amp = (h[oi][0] * zl + h[oi][1] * zr).norm();
            let peak = r.settled(*out).iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert!(
                (peak / amp - 1.0).abs() < 2e-3,
                "{out:?} at {f} Hz: {peak} vs {amp}"
            );
            let rms = r.rms(*out);
            assert!(
                (rms / (amp / 2f64.sqrt()) - 1.0).abs() < 2e-3,
                "{out:?} rms at {f} Hz"
            );
        }
    }
}

#[test]
fn time_and_frequency_domain_rms_agree() {
    // 120 s on a B road at 60 km/h: the Newmark RMS after 5 s settling and the
    // frequency-domain integral must agree within 3 % (MODEL.md §4 cross-check), for both
    // outputs, unweighted and W_k-weighted. The gap is statistical: the 115 s window is
    // ~96 % of the multisine's period L/v, so the cross terms between components do not
    // cancel exactly (seed 1 gives about 2 % low for both outputs).
    let t = TruckModel::baseline();
    let cfg = RideConfig {
        duration: 120.0,
        ..RideConfig::kmh(RoadClass::B, 60.0)
    };
    let r = simulate(&t, &cfg).unwrap();
    let s = RideSummary::new(&t, &cfg, &r).unwrap();
    for o in [s.carriage_floor, s.cab_floor] {
        assert!(
            (o.rms_m_s2 / o.rms_frequency_domain_m_s2 - 1.0).abs() < 0.03,
            "{o:?}"
        );
        assert!(
            (o.wk_rms_m_s2 / o.wk_rms_frequency_domain_m_s2 - 1.0).abs() < 0.03,
            "{o:?}"
        );
        assert!(o.wk_rms_m_s2 < o.rms_m_s2);
    }
    // The Welch PSD integrates to the variance of the settled record (within the
    // window's bias, a few percent).
    let psd = r.psd(Output::CarriageFloor, 8192).unwrap();
    let rms = r.rms(Output::CarriageFloor);
    assert!((psd.total_power().sqrt() / rms - 1.0).abs() < 0.03);
}

#[test]
fn rms_scales_with_the_road_class() {
    // Linear model: class C has 4x the PSD of class B, so twice the RMS, exactly, for the
    // same seed (same phases).
    let t = TruckModel::baseline();
    let b = RideConfig {
        duration: 10.0,
        ..RideConfig::kmh(RoadClass::B, 50.0)
    };
    let c = RideConfig {
        duration: 10.0,
        ..RideConfig::kmh(RoadClass::C, 50.0)
    };
    let (rb, rc) = (simulate(&t, &b).unwrap(), simulate(&t, &c).unwrap());
    assert!((rc.rms(Output::CabFloor) / rb.rms(Output::CabFloor) - 2.0).abs() < 1e-9);
    let (fb, fc) = (
        frequency_domain_rms(&t, &b).unwrap(),
        frequency_domain_rms(&t, &c).unwrap(),
    );
    assert!((fc[0].rms / fb[0].rms - 2.0).abs() < 1e-12);
}

#[test]
fn inputs_are_the_road_under_each_tyre() {
    let t = TruckModel::baseline();
    let road = RoadSpec::new(RoadClass::B, 100.0).build().unwrap();
    let (v, dt) = (12.0, 2e-3);
    let inputs = TyreInputs::from_road(&t, &road, v, dt, 100).unwrap();
    let x_rear = t.x_rear();
    let scale = road.amplitudes().iter().sum::<f64>();
    for (j, ty) in t.tyres.iter().enumerate() {
        for n in [0, 37, 100] {
            let x = v * n as f64 * dt + ty.x - x_rear;
            assert!((inputs.height[j][n] - road.height_direct(ty.track, x)).abs() < 1e-12 * scale);
        }
    }
    // With tyre damping the velocity input v·dw/dx is filled in.
    let mut p = Params::baseline();
    p.set("c_tyre1", 500.0).unwrap();
    let td = TruckModel::from_params(&p);
    let inputs = TyreInputs::from_road(&td, &road, v, dt, 10).unwrap();
    let x = v * 3.0 * dt + td.tyres[1].x - td.x_rear();
    let e = v * road.slope_direct(td.tyres[1].track, x);
    assert!((inputs.velocity[1][3] - e).abs() < 1e-10 * e.abs().max(1e-3));
}

#[test]
fn invalid_ride_inputs_are_typed_errors() {
    let t = TruckModel::baseline();
    let ok = RideConfig::kmh(RoadClass::B, 60.0);
    let check = |cfg: RideConfig, want: fn(&RoadError) -> bool| {
        let e = simulate(&t, &cfg).unwrap_err();
        assert!(want(&e), "{e}");
        e
    };
    for v in [0.0, -3.0, f64::NAN] {
        check(RideConfig { speed: v, ..ok }, |e| {
            matches!(e, RoadError::InvalidSpeed { .. })
        });
        assert!(matches!(
            frequency_domain_rms(&t, &RideConfig { speed: v, ..ok }),
            Err(RoadError::InvalidSpeed { .. })
        ));
    }
    for d in [0.0, -1.0, f64::INFINITY] {
        check(RideConfig { duration: d, ..ok }, |e| {
            matches!(e, RoadError::InvalidDuration { .. })
        });
    }
    for dt in [0.0, -1e-3, f64::NAN] {
        check(RideConfig { dt, ..ok }, |e| {
            matches!(e, RoadError::InvalidTimeStep { .. })
        });
    }
    // 60 km/h, n_hi = 2.83: v·n_hi = 47.2 Hz, so dt ≤ 1/(10·47.2) = 2.12 ms.
    let e = check(RideConfig { dt: 0.005, ..ok }, |e| {
        matches!(e, RoadError::TimeStepTooCoarse { .. })
    });
    let msg = e.to_string();
    assert!(
        msg.contains("0.005") && msg.contains("47.1") && msg.contains("1/(10·v·n_hi)"),
        "{msg}"
    );
    check(
        RideConfig {
            duration: 4.0,
            ..ok
        },
        |e| matches!(e, RoadError::DurationShorterThanSettling { .. }),
    );
    check(
        RideConfig {
            settling: -1.0,
            ..ok
        },
        |e| matches!(e, RoadError::InvalidSettling { .. }),
    );
    check(
        RideConfig {
            spectrum: ok.spectrum.with_band_for_test(3.0, 1.0),
            ..ok
        },
        |e| matches!(e, RoadError::InvalidBand { .. }),
    );
    check(
        RideConfig {
            duration: 1e6,
            dt: 1e-5,
            ..ok
        },
        |e| matches!(e, RoadError::TooManySamples { .. }),
    );
    check(
        RideConfig {
            duration: 5.005,
            ..ok
        },
        |e| matches!(e, RoadError::SignalTooShort { .. }),
    );
    assert!(matches!(
        "K".parse::<RoadClass>(),
        Err(RoadError::UnknownClass { .. })
    ));
}

trait BandForTest {
    fn with_band_for_test(self, lo: f64, hi: f64) -> Self;
}

impl BandForTest for covib_road::RoadSpectrum {
    fn with_band_for_test(mut self, lo: f64, hi: f64) -> Self {
        self.n_lo = lo;
        self.n_hi = hi;
        self
    }
}
