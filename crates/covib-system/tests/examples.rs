//! Every shipped example reads, builds and gets every output; each against what can be
//! checked independently of the code under test.

use covib_system::{Format, GRAVITY, SystemModel, read};

/// Every shipped example.
const EXAMPLES: [&str; 4] = [
    "truck.toml",
    "powertrain.toml",
    "two_stage.toml",
    "bus.toml",
];

fn example(name: &str) -> SystemModel {
    let path = format!(
        "{}/../../examples/systems/{name}",
        env!("CARGO_MANIFEST_DIR")
    );
    let text = std::fs::read_to_string(&path).unwrap();
    read(&text, Format::Toml, name).unwrap_or_else(|e| panic!("{e}"))
}

/// Sum of the vertical mount forces on the ground must carry the total weight: the static
/// state is in equilibrium (Newton's first law on the whole system).
fn ground_reaction_balances_the_weight(m: &SystemModel) {
    let values = m.parameters.baseline();
    let ev = m.evaluate(&values).unwrap();
    let a = m.analyze_evaluated(&ev).unwrap();
    let mut reaction = 0.0;
    for (i, (def, load)) in m.mounts.iter().zip(&a.statics.mounts).enumerate() {
        if def.to == covib_system::EndDef::Ground {
            // The force along global z: T (K_M Δ_local), its z row.
            let t = ev.mounts[i].orientation.matrix();
            let f = t * nalgebra::Vector3::from(load.force_n);
            reaction += f.z;
        }
    }
    let weight: f64 = ev
        .bodies
        .iter()
        .zip(&m.bodies)
        .filter(|(_, d)| d.dofs.contains(&covib_mount::Dof::Z))
        .map(|(b, _)| b.mass * GRAVITY)
        .sum();
    // The springs to ground are compressed: their force is −weight in total.
    assert!(
        (reaction + weight).abs() <= 1e-9 * weight,
        "{reaction} vs {weight}"
    );
    for mode in &a.normal_modes {
        let sum: f64 = mode.energy_pct.iter().sum();
        assert!((sum - 100.0).abs() < 1e-9);
        assert!(mode.frequency_hz > 0.0);
    }
}

#[test]
fn every_example_reads_and_balances() {
    for name in EXAMPLES {
        let m = example(name);
        ground_reaction_balances_the_weight(&m);
        let a = m.analyze(&m.parameters.baseline()).unwrap();
        let c = a.coupling.expect("every example has a [coupling] section");
        assert!(
            c.gamma.iter().all(|g| *g > 0.0 && *g < 1.0),
            "{name}: {:?}",
            c.gamma
        );
        let lambda = c.lambda.expect("every example is stable");
        assert!(lambda.iter().all(|l| l.is_finite() && *l > 0.0), "{name}");
    }
}

#[test]
fn powertrain_is_twelve_dofs_with_coupled_modes() {
    let m = example("powertrain.toml");
    let a = m.analyze(&m.parameters.baseline()).unwrap();
    assert_eq!(a.coordinates.len(), 12);
    assert_eq!(a.normal_modes.len(), 12);
    // Passenger-car powertrain modes lie between about 5 and 20 Hz; the subframe's on its
    // stiff bushings well above.
    let pt: Vec<f64> = a
        .normal_modes
        .iter()
        .filter(|md| md.energy_pct[..6].iter().sum::<f64>() > 50.0)
        .map(|md| md.frequency_hz)
        .collect();
    assert_eq!(pt.len(), 6, "{pt:?}");
    assert!(pt.iter().all(|f| (3.0..25.0).contains(f)), "{pt:?}");
    // Inclined mounts and products of inertia couple the DOFs: no powertrain mode is a pure
    // single DOF.
    for md in a.normal_modes.iter().take(6) {
        let max = md.energy_pct.iter().copied().fold(0.0, f64::max);
        assert!(max < 99.9, "{:?}", md.energy_pct);
    }
}

#[test]
fn two_stage_bounce_frequencies_bracket_the_single_stage_ones() {
    // Two masses in series vertically (m1 on k1 on m2 on k2 to ground): the coupled bounce
    // frequencies straddle the uncoupled ones sqrt(k1/m1) and sqrt(k2/(m1+m2)) (a two-DOF
    // chain: the lower falls below the lower, the upper rises above the upper).
    let m = example("two_stage.toml");
    let p = &m.parameters;
    let v = |n: &str| p.get(n).unwrap().value;
    let (m1, m2) = (v("m_mach"), v("m_frame"));
    let (k1, k2) = (4.0 * v("k_up_v"), 4.0 * v("k_lo_v"));
    let a = m.analyze(&p.baseline()).unwrap();
    let z1 = a.coordinates.iter().position(|c| c == "machine.z").unwrap();
    let z2 = a.coordinates.iter().position(|c| c == "frame.z").unwrap();
    let bounce: Vec<f64> = a
        .normal_modes
        .iter()
        .filter(|md| md.energy_pct[z1] + md.energy_pct[z2] > 90.0)
        .map(|md| md.frequency_hz)
        .collect();
    assert_eq!(bounce.len(), 2, "{bounce:?}");
    // Exact for the vertical chain (the layout is symmetric, so bounce decouples).
    let (a2, b2, c2) = (m1 * m2, -(m1 * (k1 + k2) + m2 * k1), k1 * k2);
    let disc = (b2 * b2 - 4.0 * a2 * c2).sqrt();
    let f = |w2: f64| w2.sqrt() / std::f64::consts::TAU;
    let want = [f((-b2 - disc) / (2.0 * a2)), f((-b2 + disc) / (2.0 * a2))];
    for (g, w) in bounce.iter().zip(want) {
        assert!((g - w).abs() < 1e-9 * w, "{g} vs {w}");
    }
}

/// The batched coupling path against one design at a time, on the truck and the
/// powertrain, each over seeded designs inside the study bounds with one broken design in
/// the middle: γ to the bit, λ to 1e-11 relative, the broken design's own error.
#[test]
fn batched_coefficients_agree_with_one_design_at_a_time() {
    use rand::{Rng, SeedableRng};
    for name in ["truck.toml", "powertrain.toml"] {
        let m = example(name);
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let mut rows: Vec<Vec<f64>> = (0..9)
            .map(|_| {
                m.parameters
                    .list()
                    .iter()
                    .map(|p| p.lower() + rng.random::<f64>() * (p.upper() - p.lower()))
                    .collect()
            })
            .collect();
        // A negative mass where the file has a mass parameter, else a NaN value.
        let broken = m
            .parameters
            .list()
            .iter()
            .position(|p| p.quantity == Some(covib_system::Quantity::Mass))
            .unwrap_or(0);
        rows[4][broken] = -1.0;
        let mut single = covib_system::CouplingRunner::new();
        let mut batch = covib_system::CouplingRunner::new();
        let mut out = Vec::new();
        batch.coefficients_batch(&m, rows.iter().map(|r| r.as_slice()), &mut out);
        assert_eq!(out.len(), rows.len());
        for (k, (r, got)) in rows.iter().zip(&out).enumerate() {
            match single.coefficients(&m, r) {
                Ok(want) => {
                    let got = got.as_ref().unwrap();
                    assert_eq!(got.gamma, want.gamma, "{name} design {k}");
                    for (a, b) in got.lambda.iter().zip(&want.lambda) {
                        assert!((a / b - 1.0).abs() < 1e-11, "{name} design {k}: {a} vs {b}");
                    }
                }
                Err(e) => {
                    assert_eq!(k, 4, "{name}: only the broken design fails: {e}");
                    assert_eq!(got.as_ref().unwrap_err().to_string(), e.to_string());
                }
            }
        }
        assert!(out[4].is_err(), "{name}: the broken design");
    }
}

/// Every damped mode of every example (the truck's 15 DOFs with its stiff tyres and soft
/// cab mounts included) satisfies the second-order eigen equation
/// `(s²M + sC + K) φ = 0` to rounding, relative to `|s|²‖M‖ + |s|‖C‖ + ‖K‖` (measured: at
/// most 2.2e-15 with inverse iteration on the second-order `s²I − s D_vv − D_vq`; 1.6e-13
/// with the earlier inverse iteration on the first-order `D − sI`; shapes from the Schur
/// vectors by back substitution, once tried, gave up to 7e-12).
#[test]
fn damped_modes_satisfy_the_second_order_eigen_equation() {
    use nalgebra::DMatrix;
    use num_complex::Complex64;
    for name in EXAMPLES {
        let m = example(name);
        let ev = m.evaluate(&m.parameters.baseline()).unwrap();
        let asm = m.mount_system(&ev).unwrap().assemble().unwrap();
        let a = m.analyze_evaluated(&ev).unwrap();
        let cx = |x: &DMatrix<f64>| x.map(|v| Complex64::new(v, 0.0));
        let (mm, cc, kk) = (cx(&asm.m), cx(&asm.c), cx(&asm.k));
        for mode in &a.damped_modes {
            // no example is unstable: a damping ratio is never negative (an undamped mode's
            // is 0, not a round-off of either sign)
            assert!(mode.damping_ratio >= 0.0, "{name}: {mode:?}");
            let s = mode.eigenvalue;
            let r =
                (&mm * &mode.shape * (s * s) + &cc * &mode.shape * s + &kk * &mode.shape).norm();
            let scale = s.norm_sqr() * asm.m.norm() + s.norm() * asm.c.norm() + asm.k.norm();
            assert!(
                r <= 2e-14 * scale * mode.shape.norm(),
                "{name}: s = {s}, residual {:e}",
                r / scale
            );
        }
    }
}

/// Where the coupling set holds every body (the powertrain on its subframe, the two-stage
/// isolator, the bus's body on its two axles), the damped modes are the modes of `D_coupled`, computed once and put in file
/// order: they agree with [`covib_system::damped_modes`] of the whole system's `M, C, K`
/// (another state order, so another rounding) to 1e-12 in frequency and damping, and their
/// shapes are the same vectors (`|φ₁ᴴφ₂| = 1` for unit shapes). Where it does not (the truck:
/// its axles are held), the damped modes are the whole system's.
#[test]
fn damped_modes_are_the_coupling_modes_when_the_set_is_the_whole_system() {
    let mut shared = 0;
    for name in EXAMPLES {
        let m = example(name);
        let ev = m.evaluate(&m.parameters.baseline()).unwrap();
        let asm = m.mount_system(&ev).unwrap().assemble().unwrap();
        let a = m.analyze_evaluated(&ev).unwrap();
        let direct = covib_system::damped_modes(&asm.m, &asm.c, &asm.k).unwrap();
        let c = a.coupling.as_ref().unwrap();
        let whole = c.coordinates.len() == a.coordinates.len();
        shared += usize::from(whole);
        assert_eq!(a.damped_modes.len(), direct.len(), "{name}");
        for (got, want) in a.damped_modes.iter().zip(&direct) {
            let f = want.frequency_hz;
            assert!((got.frequency_hz - f).abs() <= 1e-12 * f, "{name}: {f} Hz");
            assert!(
                (got.damping_ratio - want.damping_ratio).abs() <= 1e-12,
                "{name}"
            );
            assert_eq!(got.oscillatory, want.oscillatory, "{name}");
            let overlap = got.shape.dotc(&want.shape).norm();
            assert!(
                (overlap - 1.0).abs() <= 1e-10,
                "{name}: {f} Hz, |φᴴφ| = {overlap}"
            );
        }
        if whole {
            // the shapes in file order: coupling coordinate k is a.coordinates[map[k]]
            for (mode, cm) in a.damped_modes.iter().zip(&c.modes) {
                for (k, label) in c.coordinates.iter().enumerate() {
                    let i = a.coordinates.iter().position(|l| l == label).unwrap();
                    assert_eq!(mode.shape[i], cm.shape[k], "{name}: {label}");
                }
            }
        }
    }
    assert_eq!(
        shared, 3,
        "the powertrain, the two-stage isolator and the bus"
    );
}

/// `covib analyze`'s λ (`‖H(D_coupled)‖₂` by the modal solve, which also gives the mode
/// shapes) agrees with a study's per-design path (the Schur form with its vectors) to 1e-12
/// relative, and with the reference path (nalgebra's Schur form) to 1e-10.
#[test]
fn analyze_lambda_agrees_with_the_per_design_and_reference_paths() {
    use covib_coupling::StateSpace;
    for name in EXAMPLES {
        let m = example(name);
        let values = m.parameters.baseline();
        let ev = m.evaluate(&values).unwrap();
        let a = m.analyze_evaluated(&ev).unwrap();
        let lambda = a.coupling.as_ref().unwrap().lambda.clone().unwrap();
        let fast = covib_system::CouplingRunner::new()
            .coefficients(&m, &values)
            .unwrap()
            .clone();
        assert_eq!(lambda.len(), fast.lambda.len(), "{name}");
        for (l, f) in lambda.iter().zip(&fast.lambda) {
            assert!((l - f).abs() <= 1e-12 * f, "{name}: {l} vs {f}");
        }
        let c = m.coupling.as_ref().unwrap();
        let asm = m.coupling_assembly(&ev).unwrap().unwrap();
        let names: Vec<&str> = c.subsystems.iter().map(|s| s.name.as_str()).collect();
        let reference = StateSpace::new(&asm, &c.base_name, &names)
            .unwrap()
            .attenuation_coefficients()
            .unwrap();
        for (l, r) in lambda.iter().zip(&reference) {
            assert!((l - r).abs() <= 1e-10 * r, "{name}: {l} vs {r}");
        }
    }
}
