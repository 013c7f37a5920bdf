//! Assembly of the truck-sized system of docs/MODEL.md §3 at baseline: 3 bodies with
//! (z, α, β), 4 suspensions to ground, 4 cab and 8 carriage mounts (9 DOF, 16 mounts).
//! Deterministic inputs, no randomness needed.

use std::hint::black_box;

use covib_mount::{Body, Dof, End, Mount, System};
use criterion::{Criterion, criterion_group, criterion_main};

const ZAB: [Dof; 3] = [Dof::Z, Dof::Alpha, Dof::Beta];

fn truck() -> System {
    let mut sys = System::new();
    let body =
        |n: &str, m, ix, iy| Body::with_principal_inertia(n, m, [ix, iy, 0.0], &ZAB).unwrap();
    sys.add_body(body("chassis", 3500.0, 800.0, 20000.0))
        .unwrap();
    sys.add_body(body("cab", 2280.0, 314.0, 478.0)).unwrap();
    sys.add_body(body("carriage", 10000.0, 1257.0, 1519.0))
        .unwrap();
    let sus = [
        (3.2, 0.9, 595390.0, 12000.0),
        (-0.875, 0.9, 1552200.0, 24000.0),
    ];
    let mut i = 0;
    for (x, y, k, c) in sus {
        for s in [1.0, -1.0] {
            i += 1;
            let m = Mount::vertical(
                format!("sus{i}"),
                End::body("chassis", [x, s * y, 0.0]),
                End::ground(),
                k,
                c,
            );
            sys.add_mount(m.unwrap()).unwrap();
        }
    }
    let mut add = |prefix: &str, body: &str, cog_x: f64, pts: &[(f64, f64, f64, f64)]| {
        let mut i = 0;
        for &(x, y, k, c) in pts {
            for s in [1.0, -1.0] {
                i += 1;
                let m = Mount::vertical(
                    format!("{prefix}{i}"),
                    End::body(body, [x, s * y, 0.0]),
                    End::body("chassis", [cog_x + x, s * y, 0.0]),
                    k,
                    c,
                );
                sys.add_mount(m.unwrap()).unwrap();
            }
        }
    };
    add(
        "cab",
        "cab",
        2.704,
        &[
            (0.977, 0.8, 48000.0, 5300.0),
            (-0.977, 0.8, 30000.0, 6100.0),
        ],
    );
    let (k, c) = (4.83e6, 1300.0);
    add(
        "car",
        "carriage",
        -0.2,
        &[
            (2.0, 1.0, k, c),
            (1.1, 1.0, k, c),
            (-1.1, 1.0, k, c),
            (-2.0, 1.0, k, c),
        ],
    );
    sys
}

fn bench(cr: &mut Criterion) {
    let sys = truck();
    assert_eq!((sys.ndof(), sys.mounts().len()), (9, 16));
    cr.bench_function("assemble_truck_9dof_16mounts", |b| {
        b.iter(|| black_box(&sys).assemble().unwrap())
    });
    cr.bench_function("build_and_assemble_truck", |b| {
        b.iter(|| black_box(truck()).assemble().unwrap())
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
