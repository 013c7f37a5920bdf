//! Properties over random systems: `K` and `C` symmetric positive semi-definite, every
//! mode's energy distribution summing to 100 %, results independent of where the origin is
//! (shifting every position by one vector), and a file and its JSON form giving identical
//! results.

use covib_system::{Format, SystemModel, read};
use nalgebra::SymmetricEigen;
use proptest::prelude::*;
use serde_json::{Value, json};

/// A random system: body 0 on three 3D mounts to the ground at non-collinear points, bodies
/// 1..n each on three mounts to body 0, arbitrary orientations; optional lever mount from
/// body 1 to {body 0, ground-free lever over body 0 and 2}.
/// A mount: from body, to body (`None`: ground), point, stiffness, damping, angles.
type MountSpec = (usize, Option<usize>, [f64; 3], [f64; 3], [f64; 3], [f64; 3]);

#[derive(Debug, Clone)]
struct Spec {
    bodies: Vec<([f64; 3], f64, [f64; 6])>,
    mounts: Vec<MountSpec>,
    lever: Option<(f64, [f64; 3])>,
}

fn spec() -> impl Strategy<Value = Spec> {
    let body = (
        prop::array::uniform3(-1.0f64..1.0),
        1.0f64..100.0,
        prop::array::uniform6(0.0f64..1.0),
    );
    (
        2usize..=3,
        prop::collection::vec(body, 3),
        prop::collection::vec(
            (
                prop::array::uniform3(-1.0f64..1.0),
                prop::array::uniform3(1e3f64..1e5),
                prop::array::uniform3(1.0f64..100.0),
                prop::array::uniform3(-90.0f64..90.0),
            ),
            9,
        ),
        prop::option::of((0.1f64..0.9, prop::array::uniform3(-1.0f64..1.0))),
    )
        .prop_map(|(n, bodies, m, lever)| {
            let bodies: Vec<_> = bodies.into_iter().take(n).collect();
            let mut mounts = Vec::new();
            for b in 0..n {
                for j in 0..3 {
                    let (p, k, c, e) = m[3 * b + j];
                    // Non-collinear: spread the three points of each body in a triangle.
                    let base = [[0.5, 0.0, 0.0], [-0.5, 0.4, 0.0], [-0.5, -0.4, 0.2]][j];
                    let at = [
                        bodies[b].0[0] + base[0] + 0.1 * p[0],
                        bodies[b].0[1] + base[1] + 0.1 * p[1],
                        bodies[b].0[2] + base[2] + 0.1 * p[2],
                    ];
                    mounts.push((b, if b == 0 { None } else { Some(0) }, at, k, c, e));
                }
            }
            Spec {
                bodies,
                mounts,
                lever: if n == 3 { lever } else { None },
            }
        })
}

/// The system as a JSON value, every position shifted by `o`, the inertia through a
/// well-conditioned SPD tensor built from `r` (diagonal 1..2 plus small products).
fn to_json(s: &Spec, o: [f64; 3], with_coupling: bool) -> Value {
    let sh = |p: [f64; 3]| json!([p[0] + o[0], p[1] + o[1], p[2] + o[2]]);
    let bodies: Vec<Value> = s
        .bodies
        .iter()
        .enumerate()
        .map(|(i, (cg, m, r))| {
            let (ixx, iyy, izz) = (1.0 + r[0], 1.0 + r[1], 1.0 + r[2]);
            let (ixy, ixz, iyz) = (0.2 * (r[3] - 0.5), 0.2 * (r[4] - 0.5), 0.2 * (r[5] - 0.5));
            json!({
                "name": format!("b{i}"),
                "mass": m,
                "cg": sh(*cg),
                "inertia_tensor": [[ixx, -ixy, -ixz], [-ixy, iyy, -iyz], [-ixz, -iyz, izz]],
            })
        })
        .collect();
    let mut mounts: Vec<Value> = s
        .mounts
        .iter()
        .enumerate()
        .map(|(i, (from, to, at, k, c, e))| {
            json!({
                "name": format!("m{i}"),
                "from": format!("b{from}"),
                "to": to.map_or("ground".to_string(), |t| format!("b{t}")),
                "at": sh(*at),
                "stiffness": k,
                "damping": c,
                "euler_zxz_deg": e,
            })
        })
        .collect();
    // A lever joins two subsystems, which the coupling analysis does not cover yet.
    if let (Some((w, at)), false) = (s.lever, with_coupling) {
        mounts.push(json!({
            "name": "lever",
            "from": "b1",
            "to": { "bodies": ["b0", "b2"], "weights": [w, 1.0 - w] },
            "at": sh(at),
            "stiffness": [2e4, 3e4, 4e4],
            "damping": [10.0, 20.0, 30.0],
        }));
    }
    let mut v = json!({ "body": bodies, "mount": mounts });
    if with_coupling {
        let subs: serde_json::Map<String, Value> = (1..s.bodies.len())
            .map(|i| (format!("s{i}"), json!([format!("b{i}")])))
            .collect();
        v["coupling"] = json!({ "base": "b0", "subsystems": subs });
    }
    v
}

fn model(v: &Value, format: Format) -> SystemModel {
    let text = match format {
        Format::Json => serde_json::to_string_pretty(v).unwrap(),
        Format::Toml => toml::to_string(v).unwrap(),
    };
    read(&text, format, "random").unwrap_or_else(|e| panic!("{e}\n{text}"))
}

fn min_eig(m: &nalgebra::DMatrix<f64>) -> f64 {
    SymmetricEigen::new(m.clone()).eigenvalues.min()
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn k_and_c_are_symmetric_psd_and_energy_sums_to_100(s in spec()) {
        let m = model(&to_json(&s, [0.0; 3], false), Format::Json);
        let ev = m.evaluate(&m.parameters.baseline()).unwrap();
        let asm = m.mount_system(&ev).unwrap().assemble().unwrap();
        prop_assert_eq!(&asm.k, &asm.k.transpose());
        prop_assert_eq!(&asm.c, &asm.c.transpose());
        prop_assert!(min_eig(&asm.k) >= -1e-9 * asm.k.amax());
        prop_assert!(min_eig(&asm.c) >= -1e-9 * asm.c.amax());
        let a = m.analyze(&m.parameters.baseline()).unwrap();
        for mode in &a.normal_modes {
            let sum: f64 = mode.energy_pct.iter().sum();
            prop_assert!((sum - 100.0).abs() < 1e-9, "{}", sum);
        }
    }

    #[test]
    fn shifting_every_position_changes_nothing(s in spec(), o in prop::array::uniform3(-5.0f64..5.0)) {
        let a = model(&to_json(&s, [0.0; 3], true), Format::Json);
        let b = model(&to_json(&s, o, true), Format::Json);
        let ra = a.analyze(&a.parameters.baseline()).unwrap();
        let rb = b.analyze(&b.parameters.baseline()).unwrap();
        for (x, y) in ra.normal_modes.iter().zip(&rb.normal_modes) {
            prop_assert!((x.frequency_hz - y.frequency_hz).abs() <= 1e-9 * x.frequency_hz);
        }
        let (ca, cb) = (ra.coupling.unwrap(), rb.coupling.unwrap());
        for (x, y) in ca.gamma.iter().zip(&cb.gamma) {
            prop_assert!((x - y).abs() <= 1e-9 * x.abs(), "γ {} vs {}", x, y);
        }
        for (x, y) in ca.lambda.unwrap().iter().zip(&cb.lambda.unwrap()) {
            prop_assert!((x - y).abs() <= 1e-8 * x.abs(), "λ {} vs {}", x, y);
        }
    }

    #[test]
    fn toml_and_json_forms_give_identical_results(s in spec()) {
        let v = to_json(&s, [0.0; 3], true);
        let a = model(&v, Format::Json);
        let b = model(&v, Format::Toml);
        let ra = a.analyze(&a.parameters.baseline()).unwrap();
        let rb = b.analyze(&b.parameters.baseline()).unwrap();
        prop_assert_eq!(ra, rb);
    }
}
