//! The ride model built from system files: the truck's file against the hand-written
//! 15-DOF assembly (M, C, K, inputs, points, RMS), a quarter car against its closed form,
//! the input forces against the assembly of a moving ground body, the bus, and the errors.

mod common;

use common::truck::{DOF_NAMES, TYRE_NAMES, TruckModel, ride_model};
use covib_road::{
    CAB_FLOOR, CARRIAGE_FLOOR, RideConfig, RideModel, RoadClass, RoadError, Track,
    frequency_domain_rms, point_response, simulate,
};
use covib_system::{Format, SystemModel, read};
use covib_vehicle::Params;
use nalgebra::DMatrix;
use num_complex::Complex64;
use proptest::prelude::*;
use std::f64::consts::TAU;

fn file(path: &str) -> SystemModel {
    let full = format!("{}/{path}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&full).unwrap();
    read(&text, Format::Toml, path).unwrap()
}

fn build(s: &SystemModel) -> RideModel {
    RideModel::from_system(s, &s.parameters.baseline()).unwrap()
}

fn from_text(text: &str) -> Result<RideModel, RoadError> {
    let s = read(text, Format::Toml, "test.toml").unwrap();
    RideModel::from_system(&s, &s.parameters.baseline())
}

fn rel(a: f64, b: f64, scale: f64) -> f64 {
    (a - b).abs() / scale
}

/// The file's DOF index of each hand-written DOF (`chassis roll` is `chassis.rx`, ...).
fn permutation(file: &RideModel) -> Vec<usize> {
    DOF_NAMES
        .iter()
        .map(|h| {
            let name = h
                .replace(" axle", "_axle")
                .replace(' ', ".")
                .replace("roll", "rx")
                .replace("pitch", "ry");
            file.dof_names
                .iter()
                .position(|f| *f == name)
                .unwrap_or_else(|| panic!("{h} ({name}) in {:?}", file.dof_names))
        })
        .collect()
}

#[test]
fn the_truck_file_is_the_hand_written_assembly() {
    // Issue 17 point 4: the file-built K and C against an independent assembly (the
    // crate's former hand-written truck, every element's row g written out, k gᵀg).
    let truck = covib_vehicle::model();
    let file = build(truck);
    let hand = ride_model(&TruckModel::from_params(&Params::baseline()));
    let p = permutation(&file);
    assert_eq!(file.ndof(), 15);
    let mut worst = 0.0f64;
    for (what, a, b) in [
        ("M", &file.m, &hand.m),
        ("C", &file.c, &hand.c),
        ("K", &file.k, &hand.k),
    ] {
        let scale = b.amax();
        for i in 0..15 {
            for j in 0..15 {
                let d = rel(a[(p[i], p[j])], b[(i, j)], scale);
                worst = worst.max(d);
                assert!(
                    d <= 1e-12,
                    "{what}[{i},{j}]: {} vs {}",
                    a[(p[i], p[j])],
                    b[(i, j)]
                );
            }
        }
    }
    eprintln!("largest M, C, K difference: {worst:e} of max |a|");
    assert_eq!(file.inputs.len(), 6);
    for (h, name) in hand.inputs.iter().zip(TYRE_NAMES) {
        let f = file.inputs.iter().find(|f| f.name == name).unwrap();
        assert_eq!(f.track, h.track, "{name}");
        assert!((f.x - h.x).abs() <= 1e-12 * h.x.abs().max(1.0), "{name}");
        let scale = h.stiffness.amax();
        for (i, &pi) in p.iter().enumerate() {
            assert!(
                rel(f.stiffness[pi], h.stiffness[i], scale) <= 1e-12,
                "{name} {i}"
            );
            assert_eq!(f.damping[pi], 0.0, "{name}: the paper's tyres are springs");
            assert_eq!(h.damping[i], 0.0);
        }
    }
    for name in [CARRIAGE_FLOOR, CAB_FLOOR] {
        let f = &file.points[file.point_index(name).unwrap()].row;
        let h = &hand.points[hand.point_index(name).unwrap()].row;
        for (i, &pi) in p.iter().enumerate() {
            assert!((f[pi] - h[i]).abs() <= 1e-15, "{name} {i}");
        }
    }
}

#[test]
fn the_truck_file_gives_the_hand_written_rms() {
    // The same road (seed, length from the same axle span), the same integrator: the RMS
    // in the time and in the frequency domain agree to 1e-12 relative; only the order of
    // the floating-point sums of the assembly differs.
    let file = build(covib_vehicle::model());
    let hand = ride_model(&TruckModel::from_params(&Params::baseline()));
    assert_eq!(
        file.x_front() - file.x_rear(),
        hand.x_front() - hand.x_rear()
    );
    let cfg = RideConfig {
        duration: 20.0,
        ..RideConfig::kmh(RoadClass::B, 60.0)
    };
    let (sf, sh) = (
        simulate(&file, &cfg).unwrap(),
        simulate(&hand, &cfg).unwrap(),
    );
    let (ff, fh) = (
        frequency_domain_rms(&file, &cfg).unwrap(),
        frequency_domain_rms(&hand, &cfg).unwrap(),
    );
    for name in [CARRIAGE_FLOOR, CAB_FLOOR] {
        let (a, b) = (sf.point(name).unwrap(), sh.point(name).unwrap());
        let (i, j) = (
            file.point_index(name).unwrap(),
            hand.point_index(name).unwrap(),
        );
        let d = [
            rel(a.rms, b.rms, b.rms),
            rel(a.wk_rms, b.wk_rms, b.wk_rms),
            rel(ff[i].rms, fh[j].rms, fh[j].rms),
            rel(ff[i].wk_rms, fh[j].wk_rms, fh[j].wk_rms),
        ];
        eprintln!("{name}: relative differences (rms, W_k rms, fd rms, fd W_k rms) {d:?}");
        assert!(d.iter().all(|&x| x <= 1e-12), "{name}: {d:?}");
        assert!(b.rms > 0.0 && fh[j].rms > 0.0);
    }
}

const QUARTER_CAR: (f64, f64, f64, f64, f64, f64) = (300.0, 40.0, 2.0e4, 1.5e3, 2.0e5, 100.0);

#[test]
fn the_quarter_car_file_is_its_closed_form() {
    // m_s z̈_s + c_s(ż_s − ż_u) + k_s(z_s − z_u) = 0,
    // m_u z̈_u + c_s(ż_u − ż_s) + k_s(z_u − z_s) + c_t ż_u + k_t z_u = c_t ẇ + k_t w.
    // With e^{iωt}: A_s = k_s + iωc_s − ω²m_s, B = k_s + iωc_s,
    // A_u = k_s + k_t + iω(c_s + c_t) − ω²m_u, T = k_t + iωc_t, and
    // Z_s/W = T B / (A_s A_u − B²), so the floor accelerates −ω² T B / (A_s A_u − B²) per
    // unit road height (e.g. Gillespie, Fundamentals of Vehicle Dynamics, §5).
    let (ms, mu, ks, cs, kt, ct) = QUARTER_CAR;
    let m = build(&file("tests/data/quarter_car.toml"));
    assert_eq!(m.dof_names, ["sprung.z", "unsprung.z"]);
    assert_eq!(m.m, DMatrix::from_row_slice(2, 2, &[ms, 0.0, 0.0, mu]));
    assert_eq!(m.k, DMatrix::from_row_slice(2, 2, &[ks, -ks, -ks, ks + kt]));
    assert_eq!(m.c, DMatrix::from_row_slice(2, 2, &[cs, -cs, -cs, cs + ct]));
    assert_eq!(m.inputs.len(), 1);
    let input = &m.inputs[0];
    assert_eq!(
        (input.name.as_str(), input.track, input.x),
        ("tyre", Track::Left, 0.0)
    );
    assert_eq!(input.stiffness.as_slice(), [0.0, kt]);
    assert_eq!(input.damping.as_slice(), [0.0, ct]);
    assert_eq!(m.points[0].row.as_slice(), [1.0, 0.0]);
    let v = 20.0;
    for f in [0.3, 1.0, 1.3, 4.0, 11.0, 25.0] {
        let w = TAU * f;
        let i = Complex64::i();
        let a_s = ks + i * w * cs - w * w * ms;
        let b = ks + i * w * cs;
        let a_u = ks + kt + i * w * (cs + ct) - w * w * mu;
        let t = kt + i * w * ct;
        let h = -w * w * t * b / (a_s * a_u - b * b);
        let got = point_response(&m, v, f).unwrap()[0];
        assert!(
            (got[0] - h).norm() <= 1e-12 * h.norm(),
            "{f} Hz: {} vs {h}",
            got[0]
        );
        assert_eq!(
            got[1],
            Complex64::new(0.0, 0.0),
            "nothing on the right track"
        );
    }
}

#[test]
fn the_bus_has_its_points_rows_and_its_tyres_positions() {
    // Points off the CoG: the driver's floor at (x_f + 1.5, 0.6) on a body with CoG at the
    // origin and DOFs (z, rx, ry) moves z + 0.6 rx − (x_f + 1.5) ry (eqs 5-6).
    let bus = file("../../examples/systems/bus.toml");
    let values = bus.parameters.baseline();
    let at = |n: &str| values[bus.parameters.index(n).unwrap()];
    let (x_f, x_r) = (at("x_f"), at("x_r"));
    let m = RideModel::from_system(&bus, &values).unwrap();
    assert_eq!(m.ndof(), 7);
    let driver = &m.points[m.point_index("driver_floor").unwrap()].row;
    assert_eq!(
        driver.as_slice(),
        [1.0, 0.6, -(x_f + 1.5), 0.0, 0.0, 0.0, 0.0]
    );
    let bench = &m.points[m.point_index("rear_bench_floor").unwrap()].row;
    assert_eq!(
        bench.as_slice(),
        [1.0, 0.0, -(x_r - 2.0), 0.0, 0.0, 0.0, 0.0]
    );
    assert_eq!(m.inputs.len(), 4);
    assert_eq!((m.x_front(), m.x_rear()), (x_f, x_r));
    assert!((m.delay(2, 10.0) - (x_f - x_r) / 10.0).abs() < 1e-15);
    // Its ride in the time and the frequency domain: 120 s against the spectral integral.
    let cfg = RideConfig {
        duration: 120.0,
        ..RideConfig::kmh(RoadClass::B, 60.0)
    };
    let s = simulate(&m, &cfg).unwrap();
    let fd = frequency_domain_rms(&m, &cfg).unwrap();
    for (p, f) in s.points.iter().zip(&fd) {
        let d = (p.rms / f.rms - 1.0).abs();
        eprintln!(
            "{}: time {} m/s², frequency domain {} m/s² ({d:.3})",
            p.name, p.rms, f.rms
        );
        assert!(d < 0.05, "{}: {} vs {}", p.name, p.rms, f.rms);
    }
}

#[test]
fn a_system_without_road_input_point_or_damping_is_an_error() {
    let base = std::fs::read_to_string(format!(
        "{}/tests/data/quarter_car.toml",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap();
    let no_input = base.replace("input = \"left\"", "");
    let e = from_text(&no_input).unwrap_err();
    assert_eq!(e, RoadError::NoRoadInput);
    let text = e.to_string();
    assert!(
        text.contains("no road input") && text.contains("input = \"left\""),
        "{text}"
    );
    let no_point = &base[..base.find("[[point]]").unwrap()];
    assert_eq!(from_text(no_point).unwrap_err(), RoadError::NoResponsePoint);
    let undamped = base
        .replace("damping = [0, 0, 1.5e3]", "damping = [0, 0, 0]")
        .replace("damping = [0, 0, 100]", "damping = [0, 0, 0]");
    let e = from_text(&undamped).unwrap_err();
    assert!(matches!(e, RoadError::Undamped { .. }), "{e}");
    assert!(e.to_string().contains("the ride needs damping"), "{e}");
    // A value that breaks a rule of the file names the entry and the rule.
    let truck = covib_vehicle::model();
    let mut values = truck.parameters.baseline();
    values[truck.parameters.index("m_cab").unwrap()] = -5.0;
    let e = RideModel::from_system(truck, &values).unwrap_err();
    assert!(matches!(e, RoadError::System(_)), "{e}");
    assert!(
        e.to_string().contains("body `cab`") && e.to_string().contains("> 0"),
        "{e}"
    );
    let e = RideModel::from_system(truck, &values[..3]).unwrap_err();
    assert!(matches!(e, RoadError::ModelSize { .. }), "{e}");
}

/// A body of six DOFs on an inclined road-input mount (and, with `lever`, a second body
/// sharing the ground end as a lever), written with the ground as `end` ("to" or "from")
/// or as a body `road` of one DOF `z`.
fn inclined(
    euler: [f64; 3],
    k: [f64; 3],
    c: [f64; 3],
    lever: bool,
    ground_first: bool,
    road: bool,
) -> String {
    let mut t = String::from(
        r#"
[[body]]
name = "box"
mass = 500
cg = [0.4, -0.2, 0.7]
inertia = [80, 120, 150]

[[body]]
name = "arm"
mass = 60
cg = [-0.5, 0.3, 0.4]
inertia = [5, 6, 7]
dofs = ["z", "rx", "ry"]

[[mount]]
name = "link"
from = "box"
to = "arm"
at = [0, 0.1, 0.5]
stiffness = [2e5, 3e5, 4e5]
damping = [300, 400, 500]

[[mount]]
name = "hold"
from = "box"
to = "ground"
at = [0.9, 0.5, 0.6]
stiffness = [1e5, 1e5, 1e5]
damping = [100, 100, 100]

[[point]]
name = "p"
body = "box"
at = [0.4, 0.1, 0.7]
"#,
    );
    if road {
        t += "\n[[body]]\nname = \"road\"\nmass = 1\ncg = [1.1, -0.4, 0]\ndofs = [\"z\"]\n";
    }
    let ground = if road { "\"road\"" } else { "\"ground\"" };
    let body = if lever {
        "{ bodies = [\"box\", \"arm\"], weights = [0.7, 0.3] }"
    } else {
        "\"box\""
    };
    let (from, to) = if ground_first {
        (ground, body)
    } else {
        (body, ground)
    };
    t += &format!(
        "\n[[mount]]\nname = \"tyre\"\nfrom = {from}\nto = {to}\nat = [1.1, -0.4, 0]\n\
         stiffness = [{}, {}, {}]\ndamping = [{}, {}, {}]\neuler_zxz_deg = [{}, {}, {}]\n",
        k[0], k[1], k[2], c[0], c[1], c[2], euler[0], euler[1], euler[2]
    );
    if !road {
        t += "input = \"right\"\n";
    }
    t
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The road input's force per unit road height is what the assembly couples to a
    /// ground point that moves: replace the ground by a body `road` of one DOF `z` at the
    /// same point; the assembly's block between the system and `road.z` is then
    /// `−σ Sᵀ K_g e_z` (eq 14's off-diagonal block `−E_sᵀ K_g E_b`), so
    /// `stiffness = −K[:, road.z]`, `damping = −C[:, road.z]` and the rest of `K`, `C` is
    /// the road model's. Any orientation, stiffness and damping, a plain or a lever end, the
    /// ground first or second.
    #[test]
    fn the_input_force_is_the_coupling_to_a_moving_ground(
        euler in prop::array::uniform3(-180.0..180.0f64),
        k in prop::array::uniform3(1e4..1e6f64),
        c in prop::array::uniform3(0.0..2e3f64),
        lever in any::<bool>(),
        ground_first in any::<bool>(),
    ) {
        let m = from_text(&inclined(euler, k, c, lever, ground_first, false)).unwrap();
        let s = read(&inclined(euler, k, c, lever, ground_first, true), Format::Toml, "r.toml").unwrap();
        let ev = s.evaluate(&[]).unwrap();
        let asm = s.mount_system(&ev).unwrap().assemble().unwrap();
        let n = m.ndof();
        prop_assert_eq!(asm.ndof(), n + 1);
        let (ks, cs) = (asm.k.amax(), asm.c.amax());
        for i in 0..n {
            prop_assert!((m.inputs[0].stiffness[i] + asm.k[(i, n)]).abs() <= 1e-12 * ks);
            prop_assert!((m.inputs[0].damping[i] + asm.c[(i, n)]).abs() <= 1e-12 * cs);
            for j in 0..n {
                prop_assert!((m.k[(i, j)] - asm.k[(i, j)]).abs() <= 1e-12 * ks);
                prop_assert!((m.c[(i, j)] - asm.c[(i, j)]).abs() <= 1e-12 * cs);
            }
        }
        prop_assert_eq!(m.inputs[0].track, Track::Right);
        prop_assert_eq!(m.inputs[0].x, 1.1);
    }
}
