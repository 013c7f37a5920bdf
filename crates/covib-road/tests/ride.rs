//! The ride model on the truck: the generic model built from the 15-DOF truck reproduces
//! the truck-specific integration it replaced, the time response agrees with the
//! transfer function and the frequency-domain RMS, and the inputs are checked.

mod common;

use common::truck::{AXLE_Z, Mat15, NDOF, TruckModel, Vec15, ride_model};
use covib_road::{
    CAB_FLOOR, CARRIAGE_FLOOR, History, Newmark, RideConfig, RideModel, RideSummary, Road,
    RoadClass, RoadError, RoadInputs, RoadSpec, SampledInputs, Track, W_K, frequency_domain_rms,
    integrate, point_response, simulate, simulate_observed,
};
use covib_vehicle::Params;
use nalgebra::SMatrix;
use num_complex::Complex64;
use std::f64::consts::TAU;

fn truck() -> (TruckModel, RideModel) {
    let t = TruckModel::baseline();
    let m = ride_model(&t);
    (t, m)
}

#[test]
fn matrices_are_symmetric_and_positive_definite() {
    let t = TruckModel::baseline();
    for m in [&t.m, &t.c, &t.k] {
        assert!((m - m.transpose()).abs().max() <= 1e-9 * m.abs().max());
    }
    assert!(t.k.cholesky().is_some());
    assert!(t.m.cholesky().is_some());
    ride_model(&t).validate().unwrap();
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

/// The truck-specific integration the generic path replaced, kept here as the reference:
/// stack (`Const<15>`) Newmark, the road under each tyre sampled for the whole record, the
/// tyre force `p = k w + c ẇ` added as `p` on the axle bounce and `y p` on the axle roll,
/// the outputs read off the carriage and cab bounce DOFs. Returns the RMS after settling
/// of `[carriage, cab]` and both histories.
fn truck_reference(t: &TruckModel, road: &Road, v: f64, cfg: &RideConfig) -> [Vec<f64>; 2] {
    let steps = cfg.steps();
    let mut sampler = road.sampler(v * cfg.dt, steps + 1).unwrap();
    let x_rear = t.x_rear();
    let mut height = vec![vec![0.0; steps + 1]; 6];
    for (j, ty) in t.tyres.iter().enumerate() {
        sampler
            .heights(ty.track, ty.x - x_rear, &mut height[j])
            .unwrap();
        assert_eq!(ty.c, 0.0, "the reference leaves out the velocity input");
    }
    let mut nm = Newmark::new(t.m, t.c, t.k, cfg.dt, cfg.newmark).unwrap();
    let force = |i: usize, f: &mut Vec15| {
        f.fill(0.0);
        for (j, ty) in t.tyres.iter().enumerate() {
            let d = AXLE_Z[ty.axle];
            let p = ty.k * height[j][i] + ty.c * 0.0;
            f[d] += p;
            f[d + 1] += ty.y * p;
        }
    };
    let mut f = Vec15::zeros();
    force(0, &mut f);
    let q0 = t.k.lu().solve(&f).unwrap();
    nm.set_state(0.0, &q0, &Vec15::zeros(), &f).unwrap();
    let mut out = [vec![nm.acceleration()[6]], vec![nm.acceleration()[3]]];
    for i in 1..=steps {
        force(i, &mut f);
        nm.step(&f).unwrap();
        out[0].push(nm.acceleration()[6]);
        out[1].push(nm.acceleration()[3]);
    }
    out
}

fn rms(x: &[f64]) -> f64 {
    (x.iter().map(|a| a * a).sum::<f64>() / x.len() as f64).sqrt()
}

#[test]
fn the_generic_model_reproduces_the_truck_integration() {
    // The adapter ride_model(&TruckModel) on the road the truck-specific code used,
    // sampled the same way: the same histories up to the round-off of the force rows
    // (the generic row entry k·y times w against y times k·w) and of dynamic-size
    // products, amplified by nothing (the integration is stable): measured ≤ 1e-14.
    let (t, model) = truck();
    for (class, kmh, seed) in [(RoadClass::B, 60.0, 1), (RoadClass::C, 80.0, 7)] {
        let cfg = RideConfig {
            duration: 30.0,
            seed,
            ..RideConfig::kmh(class, kmh)
        };
        let v = cfg.speed;
        let road = Road::new(&cfg.road_spec(t.x_front() - t.x_rear()).unwrap()).unwrap();
        let reference = truck_reference(&t, &road, v, &cfg);
        let start = cfg.settling_step();
        let mut inputs = SampledInputs::from_road(&model, &road, v, cfg.dt, cfg.steps()).unwrap();
        let mut hist = History::new();
        let whole = integrate(&model, &mut inputs, &cfg, &mut hist).unwrap();
        let streamed = simulate(&model, &cfg).unwrap();
        let mut worst: f64 = 0.0;
        for (k, name) in [CARRIAGE_FLOOR, CAB_FLOOR].into_iter().enumerate() {
            let p = model.point_index(name).unwrap();
            let r = rms(&reference[k][start..]);
            // The generic history, sample by sample.
            let scale = reference[k].iter().fold(0.0f64, |m, a| m.max(a.abs()));
            let dev = reference[k]
                .iter()
                .zip(&hist.points[p])
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            assert!(dev <= 1e-12 * scale, "{name}: history differs by {dev:e}");
            for (what, s) in [("whole-record", &whole), ("streamed", &streamed)] {
                let g = s.point(name).unwrap().rms;
                let rel = (g / r - 1.0).abs();
                worst = worst.max(rel);
                assert!(rel <= 1e-12, "{what} {name}: {g} vs {r} ({rel:e})");
            }
        }
        eprintln!("{class} {kmh} km/h: largest relative RMS difference {worst:e}");
    }
}

/// The truck-specific frequency response the generic one replaced: stack matrices, rows
/// `g_j` of the tyres, outputs on the carriage and cab bounce DOFs.
fn truck_track_response(t: &TruckModel, v: f64, f: f64) -> [[Complex64; 2]; 2] {
    let w = TAU * f;
    let to_c = |m: &Mat15| m.map(|x| Complex64::new(x, 0.0));
    let a: SMatrix<Complex64, NDOF, NDOF> =
        to_c(&(t.k - t.m * (w * w))) + to_c(&t.c) * Complex64::new(0.0, w);
    let lu = a.lu();
    let mut out = [[Complex64::new(0.0, 0.0); 2]; 2];
    for (ti, track) in Track::BOTH.iter().enumerate() {
        let mut rhs = SMatrix::<Complex64, NDOF, 1>::zeros();
        for ty in t.tyres.iter().filter(|ty| ty.track == *track) {
            let s =
                Complex64::new(ty.k, w * ty.c) * Complex64::from_polar(1.0, -w * t.delay(ty, v));
            rhs += ty.row().map(|x| Complex64::new(x, 0.0)) * s;
        }
        let x = lu.solve(&rhs).unwrap();
        out[0][ti] = x[6] * (-w * w);
        out[1][ti] = x[3] * (-w * w);
    }
    out
}

#[test]
fn the_generic_frequency_response_is_the_trucks() {
    let mut p = Params::baseline();
    p.set("c_tyre2", 800.0).unwrap();
    let t = TruckModel::from_params(&p);
    let model = ride_model(&t);
    let v = 50.0 / 3.6;
    let mut worst: f64 = 0.0;
    for f in [0.2, 1.0, 1.7, 3.3, 9.0, 27.0] {
        let old = truck_track_response(&t, v, f);
        let new = point_response(&model, v, f).unwrap();
        for (k, name) in [CARRIAGE_FLOOR, CAB_FLOOR].into_iter().enumerate() {
            let p = model.point_index(name).unwrap();
            for tr in 0..2 {
                let d = (old[k][tr] - new[p][tr]).norm() / old[k][tr].norm();
                worst = worst.max(d);
                assert!(
                    d < 1e-13,
                    "{name} at {f} Hz: {} vs {}",
                    old[k][tr],
                    new[p][tr]
                );
            }
        }
    }
    eprintln!("largest relative difference of H: {worst:e}");
}

#[test]
fn single_harmonic_road_matches_the_transfer_function() {
    // One component per track: steady state z̈ = Re(a (H_L e^{iφL} + H_R e^{iφR}) e^{iωt})
    // (H from the frequency-domain solve, delays included). Newmark's phase error at
    // ωh ≈ 0.03 is ~(ωh)²/12 ≈ 1e-4; 20 s of settling kills the transient (e^{-20}).
    let (t, model) = truck();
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
        let cfg = RideConfig {
            duration: 30.0,
            settling: 20.0,
            ..RideConfig::new(RoadClass::C, v)
        };
        let mut inputs = RoadInputs::new(&model, &road, v, cfg.dt, cfg.steps()).unwrap();
        let mut hist = History::new();
        let stats = integrate(&model, &mut inputs, &cfg, &mut hist).unwrap();
        let h = point_response(&model, v, f).unwrap();
        let a = road.amplitudes()[0];
        // The front tyre is at s = v t + span; the sum's phase there is φ + 2π n0 span.
        let span = t.x_front() - t.x_rear();
        for (p, name) in [CARRIAGE_FLOOR, CAB_FLOOR].into_iter().enumerate() {
            let zl = Complex64::from_polar(a, road.phases(Track::Left)[0] + TAU * n0 * span);
            let zr = Complex64::from_polar(a, road.phases(Track::Right)[0] + TAU * n0 * span);
            let amp = (h[p][0] * zl + h[p][1] * zr).norm();
            let s = stats.point(name).unwrap();
            let settled = hist.settled(p, cfg.settling_step());
            let peak = settled.iter().fold(0.0f64, |m, x| m.max(x.abs()));
            assert_eq!(peak, s.peak, "{name}: the streamed peak");
            assert!(
                (peak / amp - 1.0).abs() < 2e-3,
                "{name} at {f} Hz: {peak} vs {amp}"
            );
            assert!(
                (s.rms / (amp / 2f64.sqrt()) - 1.0).abs() < 2e-3,
                "{name} rms at {f} Hz"
            );
            // The streamed W_k of a sinusoid: |W_k(f)| times the RMS, within the
            // bilinear warping at f <= 2.2 Hz and 1 ms ((ωh)²/12 < 2e-5) and the 2e-3 of
            // the RMS itself.
            let wk = W_K.magnitude(f);
            assert!(
                (s.wk_rms / (wk * s.rms) - 1.0).abs() < 2e-3,
                "{name} W_k rms at {f} Hz: {} vs {}",
                s.wk_rms,
                wk * s.rms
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
    let (_, model) = truck();
    let cfg = RideConfig {
        duration: 120.0,
        psd_segment: Some(8192),
        ..RideConfig::kmh(RoadClass::B, 60.0)
    };
    let mut hist = History::new();
    let r = simulate_observed(&model, &cfg, &mut hist).unwrap();
    let s = RideSummary::new(&model, &cfg, &r).unwrap();
    for o in &s.points {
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
    let start = cfg.settling_step();
    for (p, point) in r.points.iter().enumerate() {
        let settled = hist.settled(p, start);
        // The streamed RMS and peak are those of the kept history, to the bit.
        assert_eq!(point.samples, settled.len());
        assert_eq!(point.rms, rms(settled), "{}", point.name);
        let peak = settled.iter().fold(0.0f64, |m, a| m.max(a.abs()));
        assert_eq!(point.peak, peak);
        // The streamed (causal, recursive) W_k against the previous weighting, applied in
        // the frequency domain over the settled record (circular): the same within the
        // bilinear warping (the response is mostly below 20 Hz, (ωh)²/12 < 1.4e-3) and
        // the circular wrap of a 115 s record (the filter's memory is a few seconds).
        let fft_wk = W_K.weighted_rms(settled, 1.0 / cfg.dt).unwrap();
        let rel = point.wk_rms / fft_wk - 1.0;
        eprintln!("{}: W_k streamed vs FFT {rel:e}", point.name);
        assert!(
            rel.abs() < 5e-3,
            "{}: {} vs {fft_wk}",
            point.name,
            point.wk_rms
        );
        // The streamed Welch PSD is the batch one over the same samples, to the bit, and
        // integrates to the variance of the settled record (within the window's bias).
        let psd = point.psd.as_ref().unwrap();
        assert_eq!(
            psd,
            &covib_road::welch(settled, 1.0 / cfg.dt, 8192).unwrap()
        );
        assert!((psd.total_power().sqrt() / point.rms - 1.0).abs() < 0.03);
    }
}

#[test]
fn rms_scales_with_the_road_class() {
    // Linear model: class C has 4x the PSD of class B, so twice the RMS, exactly, for the
    // same seed (same phases).
    let (_, model) = truck();
    let b = RideConfig {
        duration: 10.0,
        ..RideConfig::kmh(RoadClass::B, 50.0)
    };
    let c = RideConfig {
        duration: 10.0,
        ..RideConfig::kmh(RoadClass::C, 50.0)
    };
    let (rb, rc) = (simulate(&model, &b).unwrap(), simulate(&model, &c).unwrap());
    for (pb, pc) in rb.points.iter().zip(&rc.points) {
        assert!((pc.rms / pb.rms - 2.0).abs() < 1e-9);
        assert!((pc.wk_rms / pb.wk_rms - 2.0).abs() < 1e-9);
        assert!((pc.peak / pb.peak - 2.0).abs() < 1e-9);
    }
    let (fb, fc) = (
        frequency_domain_rms(&model, &b).unwrap(),
        frequency_domain_rms(&model, &c).unwrap(),
    );
    assert!((fc[0].rms / fb[0].rms - 2.0).abs() < 1e-12);
}

#[test]
fn progress_runs_from_zero_to_one() {
    struct P(Vec<f64>);
    impl covib_road::Observer for P {
        fn progress(&mut self, f: f64) {
            self.0.push(f);
        }
    }
    let (_, model) = truck();
    let cfg = RideConfig {
        duration: 6.0,
        ..RideConfig::kmh(RoadClass::A, 30.0)
    };
    let mut p = P(Vec::new());
    simulate_observed(&model, &cfg, &mut p).unwrap();
    assert!(p.0.windows(2).all(|w| w[0] <= w[1]), "monotone");
    assert!(p.0.iter().all(|f| (0.0..=1.0).contains(f)));
    assert_eq!(p.0.last(), Some(&1.0));
    assert!((200..=202).contains(&p.0.len()), "{}", p.0.len());
}

#[test]
fn invalid_ride_inputs_are_typed_errors() {
    let (_, t) = truck();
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
    let mut bad_band = ok.spectrum;
    (bad_band.n_lo, bad_band.n_hi) = (3.0, 1.0);
    check(
        RideConfig {
            spectrum: bad_band,
            ..ok
        },
        |e| matches!(e, RoadError::InvalidBand { .. }),
    );
    // 1e6 s at 60 km/h is a road of 1.67e7 m: K = 4.7e7 components > 2^24.
    let e = check(
        RideConfig {
            duration: 1e6,
            ..ok
        },
        |e| matches!(e, RoadError::RoadTooLong { .. }),
    );
    assert!(e.to_string().contains("shorten the duration"), "{e}");
    check(
        RideConfig {
            duration: 5.005,
            ..ok
        },
        |e| matches!(e, RoadError::SignalTooShort { .. }),
    );
    for nseg in [0, 7, 9, 1 << 20] {
        check(
            RideConfig {
                duration: 20.0,
                psd_segment: Some(nseg),
                ..ok
            },
            |e| matches!(e, RoadError::SignalTooShort { .. }),
        );
    }
    assert!(matches!(
        "K".parse::<RoadClass>(),
        Err(RoadError::UnknownClass { .. })
    ));
}

#[test]
fn a_one_hour_run_at_120_kmh_is_within_the_limits() {
    // 3600 s at 33.3 m/s: a road of 120 000 m plus the axles' span l1 + l2 + b_tandem =
    // 4.75 m, K = ceil(2.819 × 120 004.75) = 338 294 components (below MAX_COMPONENTS =
    // 2^24), 3.6e6 steps of 1 ms (allowed: 2.9 ms). The run itself is tests/memory.rs.
    let cfg = RideConfig {
        duration: 3600.0,
        ..RideConfig::kmh(RoadClass::C, 120.0)
    };
    cfg.validate().unwrap();
    let (t, _) = truck();
    let spec = cfg.road_spec(t.x_front() - t.x_rear()).unwrap();
    let road = spec.build().unwrap();
    assert!((spec.length - 120_004.75).abs() < 1e-6);
    assert_eq!(road.component_count(), 338_294);
}
