//! A built system given new numbers (`System::set_body_numbers`, `System::set_mount_numbers`)
//! assembles, bit for bit, to the system built with those numbers; rejected numbers leave it
//! unchanged; `System::assemble_into` reuses any earlier assembly.

use covib_mount::{Assembly, Body, Dof, End, Error, Mount, Orientation, System};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

/// One end: 0 the ground, `i + 1` body `i`, or a lever over two distinct bodies.
#[derive(Debug, Clone, Copy)]
enum EndSpec {
    Ground,
    Body(usize),
    Lever(usize, usize),
}

/// The numbers of one mount: a point and a weight per possible part, angles, rates.
#[derive(Debug, Clone)]
struct MountNumbers {
    points: [[f64; 3]; 2],
    weights: [f64; 2],
    angles: [f64; 3],
    k: [f64; 3],
    c: [f64; 3],
}

/// The numbers of one body.
#[derive(Debug, Clone)]
struct BodyNumbers {
    mass: f64,
    inertia: [f64; 3],
    product: f64,
    position: [f64; 3],
}

/// The numbers of a whole system.
#[derive(Debug, Clone)]
struct Numbers {
    bodies: Vec<BodyNumbers>,
    /// Per mount, per end.
    mounts: Vec<[MountNumbers; 2]>,
}

/// A structure (bodies' DOFs, mounts' ends) and two sets of numbers for it.
#[derive(Debug, Clone)]
struct Case {
    masks: Vec<u8>,
    ends: Vec<[EndSpec; 2]>,
    first: Numbers,
    second: Numbers,
}

fn end_spec(nb: usize) -> impl Strategy<Value = EndSpec> {
    (0..3usize, 0..nb, 1..nb.max(2)).prop_map(move |(kind, a, d)| match kind {
        0 => EndSpec::Ground,
        1 => EndSpec::Body(a),
        _ if nb >= 2 => EndSpec::Lever(a, (a + d) % nb),
        _ => EndSpec::Body(a),
    })
}

fn mount_numbers() -> impl Strategy<Value = MountNumbers> {
    (
        prop::array::uniform2(prop::array::uniform3(-2.0..2.0f64)),
        prop::array::uniform2(-1.0..2.0f64),
        prop::array::uniform3(-4.0..4.0f64),
        prop::array::uniform3(0.0..1.0e5f64),
        prop::array::uniform3(0.0..1.0e3f64),
    )
        .prop_map(|(points, weights, angles, k, c)| MountNumbers {
            points,
            weights,
            angles,
            k,
            c,
        })
}

fn body_numbers() -> impl Strategy<Value = BodyNumbers> {
    (
        1.0..500.0f64,
        prop::array::uniform3(1.0..50.0f64),
        -0.5..0.5f64,
        prop::array::uniform3(-3.0..3.0f64),
    )
        .prop_map(|(mass, inertia, product, position)| BodyNumbers {
            mass,
            inertia,
            product,
            position,
        })
}

fn numbers(nb: usize, nm: usize) -> impl Strategy<Value = Numbers> {
    (
        prop::collection::vec(body_numbers(), nb),
        prop::collection::vec(prop::array::uniform2(mount_numbers()), nm),
    )
        .prop_map(|(bodies, mounts)| Numbers { bodies, mounts })
}

fn case() -> impl Strategy<Value = Case> {
    (1usize..=3, 1usize..7).prop_flat_map(|(nb, nm)| {
        (
            prop::collection::vec(1u8..=63, nb),
            prop::collection::vec(prop::array::uniform2(end_spec(nb)), nm),
            numbers(nb, nm),
            numbers(nb, nm),
        )
            .prop_map(|(masks, ends, first, second)| Case {
                masks,
                ends,
                first,
                second,
            })
    })
}

fn dofs_of(mask: u8) -> Vec<Dof> {
    Dof::ALL
        .into_iter()
        .filter(|d| mask & (1 << d.index()) != 0)
        .collect()
}

fn inertia(b: &BodyNumbers) -> Matrix3<f64> {
    let [ix, iy, iz] = b.inertia;
    let p = b.product * ix.min(iy).min(iz);
    Matrix3::new(ix, -p, 0.0, -p, iy, 0.0, 0.0, 0.0, iz)
}

/// End `e` of a mount with the numbers `n`: a plain end at `n.points[0]`, a lever's two parts
/// at both points with both weights.
fn end(e: EndSpec, n: &MountNumbers) -> End {
    match e {
        EndSpec::Ground => End::ground(),
        EndSpec::Body(b) => End::body(format!("b{b}"), n.points[0]),
        EndSpec::Lever(a, b) => End::lever([
            (format!("b{a}"), n.weights[0], n.points[0]),
            (format!("b{b}"), n.weights[1], n.points[1]),
        ]),
    }
}

/// Both ends the ground, or one body twice: `Mount::new` rejects it, so no such mount.
fn valid(ends: &[EndSpec; 2]) -> bool {
    let bodies = |e: EndSpec| match e {
        EndSpec::Ground => vec![],
        EndSpec::Body(b) => vec![b],
        EndSpec::Lever(a, b) => vec![a, b],
    };
    let mut all = bodies(ends[0]);
    all.extend(bodies(ends[1]));
    let n = all.len();
    all.sort_unstable();
    all.dedup();
    n > 0 && all.len() == n
}

fn build(case: &Case, n: &Numbers) -> System {
    let mut sys = System::new();
    for (i, (&mask, b)) in case.masks.iter().zip(&n.bodies).enumerate() {
        let body = Body::new(format!("b{i}"), b.mass, inertia(b), &dofs_of(mask))
            .and_then(|body| body.at(b.position))
            .unwrap();
        sys.add_body(body).unwrap();
    }
    for (j, (ends, m)) in case.ends.iter().zip(&n.mounts).enumerate() {
        if !valid(ends) {
            continue;
        }
        let [a, b] = &m;
        let o = Orientation::euler(a.angles[0], a.angles[1], a.angles[2]).unwrap();
        let mount = Mount::new(
            format!("m{j}"),
            end(ends[0], a),
            end(ends[1], b),
            o,
            a.k,
            a.c,
        );
        sys.add_mount(mount.unwrap()).unwrap();
    }
    sys
}

/// `sys`, built for `case` at other numbers, given the numbers `n`.
fn refill(sys: &mut System, case: &Case, n: &Numbers) {
    for (i, b) in n.bodies.iter().enumerate() {
        sys.set_body_numbers(i, b.mass, inertia(b), b.position.into())
            .unwrap();
    }
    let mut index = 0;
    for (ends, m) in case.ends.iter().zip(&n.mounts) {
        if !valid(ends) {
            continue;
        }
        let (mut points, mut weights) = (Vec::new(), Vec::new());
        for (e, n) in ends.iter().zip(m) {
            match e {
                EndSpec::Ground => {}
                EndSpec::Body(_) => points.push(n.points[0].into()),
                EndSpec::Lever(..) => {
                    points.extend(n.points.map(Vector3::from));
                    weights.extend(n.weights);
                }
            }
        }
        let a = &m[0];
        let o = Orientation::euler(a.angles[0], a.angles[1], a.angles[2]).unwrap();
        sys.set_mount_numbers(index, o, a.k.into(), a.c.into(), &points, &weights)
            .unwrap();
        index += 1;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Refilled with the second numbers, the system built at the first assembles exactly to
    /// the one built at the second, into a fresh assembly or into the first's.
    #[test]
    fn refilled_system_assembles_as_built(case in case()) {
        let want = build(&case, &case.second).assemble().unwrap();
        let mut sys = build(&case, &case.first);
        let mut reused = sys.assemble().unwrap();
        refill(&mut sys, &case, &case.second);
        sys.assemble_into(&mut reused).unwrap();
        prop_assert_eq!(&reused, &want);
        prop_assert_eq!(&sys.assemble().unwrap(), &want);
        for (b, n) in sys.bodies().iter().zip(&case.second.bodies) {
            prop_assert_eq!(b.mass(), n.mass);
            prop_assert_eq!(b.position(), &Vector3::from(n.position));
        }
    }
}

/// A two-body system with a lever: body `a` and `b`, a mount from `a` to the ground and a
/// lever mount over both to the ground.
fn two_bodies() -> System {
    let mut sys = System::new();
    for name in ["a", "b"] {
        let body = Body::with_principal_inertia(name, 10.0, [1.0, 2.0, 3.0], &Dof::ALL).unwrap();
        sys.add_body(body).unwrap();
    }
    let k = [1.0e4, 2.0e4, 3.0e4];
    let c = [10.0, 20.0, 30.0];
    let plain = Mount::new(
        "plain",
        End::body("a", [0.1, 0.2, 0.3]),
        End::ground(),
        Orientation::identity(),
        k,
        c,
    );
    sys.add_mount(plain.unwrap()).unwrap();
    let lever = End::lever([("a", 0.5, [0.0, 0.0, 0.1]), ("b", 0.5, [0.0, 0.0, -0.1])]);
    let beam = Mount::new("beam", lever, End::ground(), Orientation::identity(), k, c);
    sys.add_mount(beam.unwrap()).unwrap();
    sys
}

/// Every rejected number: the error of `Body::new`, `Body::at` or `Mount::new` for it (or a
/// count that does not fit), and the system as it was.
#[test]
fn rejected_numbers_leave_the_system_unchanged() {
    let mut sys = two_bodies();
    let before = sys.assemble().unwrap();
    let i = Matrix3::from_diagonal(&Vector3::new(1.0, 2.0, 3.0));
    let p = Vector3::zeros();
    let asymmetric = Matrix3::new(1.0, 0.5, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 3.0);
    let not_definite = Matrix3::from_diagonal(&Vector3::new(1.0, -2.0, 3.0));
    let cases = [
        sys.set_body_numbers(0, -1.0, i, p),
        sys.set_body_numbers(0, 10.0, asymmetric, p),
        sys.set_body_numbers(1, 10.0, not_definite, p),
        sys.set_body_numbers(0, 10.0, i, Vector3::new(f64::NAN, 0.0, 0.0)),
        sys.set_body_numbers(2, 10.0, i, p),
    ];
    let expect = [
        "mass of body `a` must be finite and > 0 kg, got -1",
        "body `a`",
        "body `b`",
        "global position of body `a` must be finite",
        "body index 2 of the system: expected 2, got 3",
    ];
    for (got, want) in cases.into_iter().zip(expect) {
        let e = got.unwrap_err().to_string();
        assert!(e.contains(want), "{e} lacks {want}");
    }
    let o = Orientation::identity();
    let k = Vector3::new(1.0e4, 2.0e4, 3.0e4);
    let c = Vector3::new(10.0, 20.0, 30.0);
    let two = [Vector3::zeros(), Vector3::zeros()];
    let nan = Vector3::new(0.0, f64::NAN, 0.0);
    let mut attempts: Vec<(Result<(), Error>, &str)> = vec![
        (
            sys.set_mount_numbers(0, o, -k, c, &two[..1], &[]),
            "stiffness k_x of mount `plain`",
        ),
        (
            sys.set_mount_numbers(0, o, k, -c, &two[..1], &[]),
            "damping c_x of mount `plain`",
        ),
        (
            sys.set_mount_numbers(0, o, k, c, &two, &[]),
            "attachment points of mount `plain`: expected 1, got 2",
        ),
        (
            sys.set_mount_numbers(1, o, k, c, &two, &[0.5]),
            "lever weights of mount `beam`: expected 2, got 1",
        ),
        (
            sys.set_mount_numbers(1, o, k, c, &two, &[0.5, f64::INFINITY]),
            "lever weight of body `b` in mount `beam` must be finite",
        ),
        (
            sys.set_mount_numbers(1, o, k, c, &[two[0], nan], &[0.5, 0.5]),
            "attachment point of mount `beam` on body `b` must be finite",
        ),
        (
            sys.set_mount_numbers(2, o, k, c, &[], &[]),
            "mount index 2 of the system: expected 2, got 3",
        ),
    ];
    for (got, want) in attempts.drain(..) {
        let e = got.unwrap_err().to_string();
        assert!(e.contains(want), "{e} lacks {want}");
    }
    let mut after = Assembly::empty();
    sys.assemble_into(&mut after).unwrap();
    assert_eq!(after, before);
}

/// `assemble_into` an assembly of another shape, or of the same shape with other numbers,
/// gives what `assemble` gives; an empty system leaves the target as it was.
#[test]
fn assemble_into_reuses_any_assembly() {
    let small = {
        let mut sys = System::new();
        let body = Body::with_principal_inertia("x", 1.0, [1.0; 3], &[Dof::Z]).unwrap();
        sys.add_body(body).unwrap();
        let m = Mount::vertical("s", End::body("x", [0.0; 3]), End::ground(), 5.0, 1.0);
        sys.add_mount(m.unwrap()).unwrap();
        sys
    };
    let big = two_bodies();
    let mut out = small.assemble().unwrap();
    big.assemble_into(&mut out).unwrap();
    assert_eq!(out, big.assemble().unwrap());
    small.assemble_into(&mut out).unwrap();
    assert_eq!(out, small.assemble().unwrap());
    let kept = out.clone();
    assert_eq!(
        System::new().assemble_into(&mut out),
        Err(Error::EmptySystem)
    );
    assert_eq!(out, kept);
}
