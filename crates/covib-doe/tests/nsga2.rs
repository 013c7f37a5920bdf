//! NSGA-II against problems with analytic Pareto fronts: ZDT1 and ZDT2 (Zitzler, Deb &
//! Thiele 2000, "Comparison of multiobjective evolutionary algorithms: empirical
//! results", Evol. Comput. 8(2)), Deb's constrained CONSTR (Deb 2001, "Multi-objective
//! optimization using evolutionary algorithms", §14), and a constrained single-objective
//! problem; determinism across thread counts; typed errors.

use covib_doe::{
    DoeError, Interval, Nsga2Config, Nsga2Error, ParetoFront, Problem, hypervolume, nsga2,
    nsga2_blocks,
};
use std::convert::Infallible;

/// ZDT's `g = 1 + 9 Σ_{i≥2} x_i / (n − 1)`.
fn zdt_g(x: &[f64]) -> f64 {
    1.0 + 9.0 * x[1..].iter().sum::<f64>() / (x.len() - 1) as f64
}

/// ZDT1: `f1 = x1`, `f2 = g (1 − √(f1/g))`, `x ∈ [0, 1]^30`. Pareto front: `g = 1`,
/// `f2 = 1 − √f1`, `f1 ∈ [0, 1]`.
fn zdt1(x: &[f64], f: &mut [f64], _: &mut [f64]) -> Result<(), Infallible> {
    let g = zdt_g(x);
    f[0] = x[0];
    f[1] = g * (1.0 - (x[0] / g).sqrt());
    Ok(())
}

/// ZDT2: `f2 = g (1 − (f1/g)²)`; front `f2 = 1 − f1²`.
fn zdt2(x: &[f64], f: &mut [f64], _: &mut [f64]) -> Result<(), Infallible> {
    let g = zdt_g(x);
    f[0] = x[0];
    f[1] = g * (1.0 - (x[0] / g).powi(2));
    Ok(())
}

fn zdt_problem() -> Problem {
    Problem {
        bounds: vec![Interval::new(0.0, 1.0).unwrap(); 30],
        n_objectives: 2,
        n_constraints: 0,
    }
}

/// Settings of the ZDT runs: population 200 and 250 generations (50 200 evaluations;
/// Deb et al. 2002 ran 250 generations).
///
/// Why 200 and not 100: a front of `P` points cannot reach the continuous front's
/// hypervolume; its staircase misses about `½ Σ Δf1 Δf2`. For points spaced evenly along
/// the true fronts, measured with this crate's [`hypervolume`] in
/// `front_discretization_bound`, 100 points reach 99.3 % (ZDT1) and 98.6 % (ZDT2) of the
/// continuous value, 200 points 99.65 % and 99.3 %: only 200 leave room for the 1 %
/// criterion on ZDT2.
fn zdt_config(seed: u64) -> Nsga2Config {
    Nsga2Config {
        population: 200,
        generations: 500,
        seed,
        ..Default::default()
    }
}

/// Hypervolume of the true fronts with reference `(1, 1)`: the area between the front
/// and the reference's lines, `∫_0^1 (1 − f2(f1)) df1`:
/// ZDT1 `∫_0^1 √f1 df1 = [⅔ f1^{3/2}]_0^1 = 2/3`; ZDT2 `∫_0^1 f1² df1 = 1/3`.
const HV_ZDT1: f64 = 2.0 / 3.0;
const HV_ZDT2: f64 = 1.0 / 3.0;

fn front_hv(front: &ParetoFront, r: &[f64]) -> f64 {
    hypervolume(front.objectives(), r).unwrap()
}

/// The discretization bound quoted in [`zdt_config`]: `P` points evenly spaced in arc
/// length on the true front.
#[test]
fn front_discretization_bound() {
    let on_front = |front: &dyn Fn(f64) -> f64, p: usize| -> Vec<f64> {
        // Arc length by a fine polyline, then P points at equal arc-length steps.
        let k = 200_000;
        let mut s = vec![0.0];
        for i in 0..k {
            let (a, b) = (i as f64 / k as f64, (i + 1) as f64 / k as f64);
            s.push(s[i] + (b - a).hypot(front(b) - front(a)));
        }
        let mut out = Vec::new();
        let mut j = 0;
        for q in 0..p {
            let t = s[k] * q as f64 / (p - 1) as f64;
            while j < k && s[j] < t {
                j += 1;
            }
            let f1 = j as f64 / k as f64;
            out.extend([f1, front(f1)]);
        }
        out
    };
    let r = [1.0, 1.0];
    let z1 = |f: f64| 1.0 - f.sqrt();
    let z2 = |f: f64| 1.0 - f * f;
    let ratio = |f: &dyn Fn(f64) -> f64, p, t| hypervolume(&on_front(f, p), &r).unwrap() / t;
    let (a, b) = (ratio(&z1, 100, HV_ZDT1), ratio(&z2, 100, HV_ZDT2));
    let (c, e) = (ratio(&z1, 200, HV_ZDT1), ratio(&z2, 200, HV_ZDT2));
    eprintln!("even fronts: P=100 {a:.4} {b:.4}; P=200 {c:.4} {e:.4}");
    assert!((a - 0.993).abs() < 1e-3 && (b - 0.986).abs() < 1e-3);
    assert!((c - 0.9965).abs() < 1e-3 && (e - 0.993).abs() < 1e-3);
}

#[test]
fn zdt1_reaches_the_true_front() {
    let front = nsga2(&zdt_problem(), &zdt_config(1), zdt1).unwrap();
    let ratio = front_hv(&front, &[1.0, 1.0]) / HV_ZDT1;
    eprintln!("ZDT1: {} points, HV ratio {ratio:.5}", front.len());
    assert!((0.99..=1.0).contains(&ratio), "{ratio}");
    assert_eq!(front.evaluations(), 200 * 501);
    // Sorted by f1, and every point close to g = 1.
    let f = front.objectives();
    assert!(
        f.chunks_exact(2)
            .zip(f.chunks_exact(2).skip(1))
            .all(|(a, b)| a[0] <= b[0])
    );
    let g_max = (0..front.len())
        .map(|i| zdt_g(front.get(i).0))
        .fold(0.0, f64::max);
    eprintln!("ZDT1: largest g on the front {g_max}");
    assert!(g_max < 1.01, "g = {g_max}");
}

#[test]
fn zdt2_reaches_the_true_front() {
    let front = nsga2(&zdt_problem(), &zdt_config(2), zdt2).unwrap();
    let ratio = front_hv(&front, &[1.0, 1.0]) / HV_ZDT2;
    eprintln!("ZDT2: {} points, HV ratio {ratio:.5}", front.len());
    assert!((0.99..=1.0).contains(&ratio), "{ratio}");
}

/// CONSTR's bounds, two objectives and two constraints (see `constr_front_is_found`).
fn constr_problem() -> Problem {
    Problem {
        bounds: vec![
            Interval::new(0.1, 1.0).unwrap(),
            Interval::new(0.0, 5.0).unwrap(),
        ],
        n_objectives: 2,
        n_constraints: 2,
    }
}

/// CONSTR's objectives `f` and constraints `g ≤ 0` at `x`.
fn constr(x: &[f64], f: &mut [f64], g: &mut [f64]) {
    f[0] = x[0];
    f[1] = (1.0 + x[1]) / x[0];
    g[0] = 6.0 - (x[1] + 9.0 * x[0]);
    g[1] = 1.0 - (-x[1] + 9.0 * x[0]);
}

/// CONSTR (Deb 2001): minimize `f1 = x1`, `f2 = (1 + x2)/x1` on `[0.1, 1] × [0, 5]`
/// subject to `x2 + 9 x1 ≥ 6` and `−x2 + 9 x1 ≥ 1`. For given `x1`, `f2` is smallest at
/// the smallest feasible `x2`: `x2 = 6 − 9 x1` while that is positive (`x1 < 2/3`;
/// the second constraint then needs `x1 ≥ 7/18`), else `x2 = 0`. So the front is
/// `f2 = (7 − 9 f1)/f1` on `[7/18, 2/3]` and `f2 = 1/f1` on `[2/3, 1]`, from `(7/18, 9)`
/// to `(1, 1)`, and its hypervolume with reference `(1, 9)` is
/// `∫_{7/18}^{2/3} (18 − 7/f1) df1 + ∫_{2/3}^1 (9 − 1/f1) df1
///  = 5 − 7 ln(12/7) + 3 − ln(3/2) = 3.821555…`.
#[test]
fn constr_front_is_found() {
    let problem = constr_problem();
    let eval = |x: &[f64], f: &mut [f64], g: &mut [f64]| -> Result<(), Infallible> {
        constr(x, f, g);
        Ok(())
    };
    let config = Nsga2Config {
        population: 100,
        generations: 500,
        seed: 3,
        ..Default::default()
    };
    let front = nsga2(&problem, &config, eval).unwrap();
    let truth = |f1: f64| {
        if f1 < 2.0 / 3.0 {
            (7.0 - 9.0 * f1) / f1
        } else {
            1.0 / f1
        }
    };
    // Closeness to the true front by the multiplicative ε-dominance of Laumanns, Thiele,
    // Deb & Zitzler 2002: the least ε such that f ≤ (1 + ε) q for some front point q.
    // The front decreasing, the best q has the least f1 allowed, max(f1/(1 + ε), 7/18),
    // so the test is f2 ≤ (1 + ε) truth(max(f1/(1 + ε), 7/18)); by bisection.
    let eps_of = |f: &[f64]| {
        let ok = |e: f64| f[1] <= (1.0 + e) * truth((f[0] / (1.0 + e)).max(7.0 / 18.0));
        let (mut lo, mut hi) = (0.0, 1.0);
        if ok(0.0) {
            return 0.0;
        }
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if ok(mid) { hi = mid } else { lo = mid }
        }
        hi
    };
    assert!(front.len() >= 50, "{}", front.len());
    let mut worst: f64 = 0.0;
    for i in 0..front.len() {
        let (_, f, g) = front.get(i);
        assert!(g.iter().all(|&v| v <= 0.0), "infeasible {g:?}");
        // Feasible points cannot be below the true front.
        assert!(
            f[0] >= 7.0 / 18.0 - 1e-12 && f[1] >= truth(f[0]) * (1.0 - 1e-12),
            "{f:?}"
        );
        worst = worst.max(eps_of(f));
    }
    eprintln!("CONSTR: largest ε to the true front {worst:.2e}");
    // Every point within 1 % of the true front in the ε sense.
    assert!(worst <= 0.01, "{worst}");
    let hv_true = 8.0 - 7.0 * (12.0f64 / 7.0).ln() - 1.5f64.ln();
    let ratio = front_hv(&front, &[1.0, 9.0]) / hv_true;
    eprintln!("CONSTR: {} points, HV ratio {ratio:.5}", front.len());
    assert!((0.99..=1.0).contains(&ratio), "{ratio}");
}

/// One objective: minimize `x1² + x2²` on `[−2, 2]²` subject to `x1 + x2 ≥ 1`. The
/// optimum is the point of the line `x1 + x2 = 1` nearest the origin, `(½, ½)`, `f = ½`.
#[test]
fn constrained_single_objective_optimum() {
    let problem = Problem {
        bounds: vec![Interval::new(-2.0, 2.0).unwrap(); 2],
        n_objectives: 1,
        n_constraints: 1,
    };
    let config = Nsga2Config {
        population: 100,
        generations: 200,
        seed: 11,
        ..Default::default()
    };
    let front = nsga2(&problem, &config, |x, f, g| -> Result<(), Infallible> {
        f[0] = x[0] * x[0] + x[1] * x[1];
        g[0] = 1.0 - x[0] - x[1];
        Ok(())
    })
    .unwrap();
    assert!(!front.is_empty());
    let (x, f, g) = front.get(0);
    eprintln!("single objective: x = {x:?}, f = {f:?}, g = {g:?}");
    // f − ½ = (x1 − ½)² + (x2 − ½)² + (x1 + x2 − 1) ≥ 0 on the feasible side: a
    // tolerance of 1e-3 on f bounds the distance to (½, ½) by 0.032.
    assert!(g[0] <= 0.0);
    assert!(f[0] >= 0.5 && f[0] - 0.5 < 1e-3, "{f:?}");
    assert!(
        (x[0] - 0.5).abs() < 0.032 && (x[1] - 0.5).abs() < 0.032,
        "{x:?}"
    );
}

#[test]
fn same_bits_for_one_and_two_threads() {
    let config = Nsga2Config {
        population: 40,
        generations: 30,
        seed: 5,
        ..Default::default()
    };
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| nsga2(&zdt_problem(), &config, zdt1).unwrap())
    };
    let (a, b) = (run(1), run(2));
    let bits = |p: &ParetoFront| {
        p.x()
            .iter()
            .chain(p.objectives())
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&a), bits(&b));
    let c = nsga2(&zdt_problem(), &Nsga2Config { seed: 6, ..config }, zdt1).unwrap();
    assert_ne!(bits(&a), bits(&c));
}

#[derive(Debug, thiserror::Error)]
#[error("x1 = {0} is out of the model's range")]
struct OutOfRange(f64);

#[test]
fn evaluation_errors_name_the_design() {
    let config = Nsga2Config {
        population: 40,
        generations: 5,
        seed: 1,
        ..Default::default()
    };
    let eval = |x: &[f64], f: &mut [f64], _: &mut [f64]| {
        if x[0] > 0.9 {
            return Err(OutOfRange(x[0]));
        }
        f[0] = x[0];
        f[1] = 1.0 - x[0];
        Ok(())
    };
    let run = |threads| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| nsga2(&zdt_problem(), &config, eval).unwrap_err())
    };
    let (e1, e2) = (run(1), run(2));
    match (&e1, &e2) {
        (
            Nsga2Error::Evaluation {
                generation,
                index,
                x,
                source,
            },
            Nsga2Error::Evaluation { index: i2, .. },
        ) => {
            assert_eq!(*generation, 0);
            assert_eq!(index, i2, "the first failure in population order");
            assert!(x[0] > 0.9 && source.0 == x[0]);
            let msg = e1.to_string();
            assert!(
                msg.contains(&format!("design {index} of generation 0")),
                "{msg}"
            );
        }
        other => panic!("{other:?}"),
    }
    let nan = nsga2(
        &zdt_problem(),
        &config,
        |x, f, _| -> Result<(), Infallible> {
            f[0] = x[0];
            f[1] = if x[1] > 0.5 { f64::NAN } else { 0.0 };
            Ok(())
        },
    );
    assert!(matches!(
        nan,
        Err(Nsga2Error::NonFinite {
            what: "objective",
            which: 1,
            ..
        })
    ));
}

#[test]
fn bad_settings_are_typed_errors() {
    let ok = Nsga2Config::default();
    let p = zdt_problem();
    let setup = |problem: &Problem, c: &Nsga2Config| match nsga2(problem, c, zdt1) {
        Err(Nsga2Error::Setup(e)) => e,
        other => panic!("{other:?}"),
    };
    let empty = Problem {
        bounds: vec![],
        ..p.clone()
    };
    assert!(matches!(setup(&empty, &ok), DoeError::ZeroSize { .. }));
    let mut reversed = p.clone();
    reversed.bounds[3] = Interval { lo: 1.0, hi: 0.0 };
    assert!(matches!(
        setup(&reversed, &ok),
        DoeError::InvalidBounds { index: 3, .. }
    ));
    let no_obj = Problem {
        n_objectives: 0,
        ..p.clone()
    };
    assert!(matches!(setup(&no_obj, &ok), DoeError::ZeroSize { .. }));
    for population in [0, 2, 3, 101] {
        let c = Nsga2Config { population, ..ok };
        assert!(matches!(
            setup(&p, &c),
            DoeError::InvalidParameter {
                name: "population",
                ..
            }
        ));
    }
    let c = Nsga2Config {
        generations: 0,
        ..ok
    };
    assert!(matches!(setup(&p, &c), DoeError::ZeroSize { .. }));
    let c = Nsga2Config {
        crossover_probability: 1.5,
        ..ok
    };
    assert!(matches!(
        setup(&p, &c),
        DoeError::InvalidParameter {
            name: "crossover_probability",
            ..
        }
    ));
    let c = Nsga2Config {
        mutation_probability: Some(-0.1),
        ..ok
    };
    assert!(matches!(
        setup(&p, &c),
        DoeError::InvalidParameter {
            name: "mutation_probability",
            ..
        }
    ));
    let c = Nsga2Config {
        eta_mutation: f64::NAN,
        ..ok
    };
    assert!(matches!(
        setup(&p, &c),
        DoeError::InvalidParameter {
            name: "eta_mutation",
            ..
        }
    ));
}

/// Designs handed over in blocks (of 1, 7 and 64, with constraints, on two threads) give
/// the front of the row-by-row function to the bit, and a failure in a block names the
/// same design as row by row.
#[test]
fn blocks_give_the_row_by_row_result() {
    let problem = constr_problem();
    let config = Nsga2Config {
        population: 40,
        generations: 20,
        seed: 9,
        ..Default::default()
    };
    let bits = |p: &ParetoFront| {
        p.x()
            .iter()
            .chain(p.objectives())
            .map(|v| v.to_bits())
            .collect::<Vec<_>>()
    };
    let rows = nsga2(&problem, &config, |x, f, g| -> Result<(), Infallible> {
        constr(x, f, g);
        Ok(())
    })
    .unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    for block in [1, 7, 64] {
        let got = pool
            .install(|| {
                nsga2_blocks(&problem, &config, block, |xs, fs, gs| {
                    assert!(xs.len() <= 2 * block && xs.len() % 2 == 0);
                    for ((x, f), g) in xs.chunks(2).zip(fs.chunks_mut(2)).zip(gs.chunks_mut(2)) {
                        constr(x, f, g);
                    }
                    Ok::<(), (usize, Infallible)>(())
                })
            })
            .unwrap();
        assert_eq!(bits(&got), bits(&rows), "block {block}");
    }
    // failures: x1 > 0.9 fails; the row-by-row error against blocks of 7
    let fails = |x: &[f64]| x[0] > 0.9;
    let want = match nsga2(&problem, &config, |x, f, g| {
        if fails(x) {
            return Err(OutOfRange(x[0]));
        }
        constr(x, f, g);
        Ok(())
    }) {
        Err(Nsga2Error::Evaluation { index, x, .. }) => (index, x),
        other => panic!("{other:?}"),
    };
    let got = pool.install(|| {
        nsga2_blocks(&problem, &config, 7, |xs, fs, gs| {
            for (j, ((x, f), g)) in xs
                .chunks(2)
                .zip(fs.chunks_mut(2))
                .zip(gs.chunks_mut(2))
                .enumerate()
            {
                if fails(x) {
                    return Err((j, OutOfRange(x[0])));
                }
                constr(x, f, g);
            }
            Ok(())
        })
    });
    match got {
        Err(Nsga2Error::Evaluation { index, x, .. }) => assert_eq!((index, x), want),
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        nsga2_blocks(
            &problem,
            &config,
            0,
            |_, _, _| Ok::<(), (usize, Infallible)>(())
        ),
        Err(Nsga2Error::Setup(_))
    ));
}
