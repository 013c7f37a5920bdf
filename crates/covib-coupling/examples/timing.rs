//! Rough CPU-time per call of the fast path on the baseline truck, robust to a loaded
//! machine (reads the thread's on-CPU time from `/proc/thread-self/schedstat`, Linux only).
//! The criterion bench `benches/coupling.rs` is the reference measurement; this example is
//! for quick checks: `cargo run --release -p covib-coupling --example timing`.

use covib_coupling::{Analyzer, Coefficients, LyapunovWorkspace, StateSpace};
use covib_mount::{Assembly, BodyBlock};
use nalgebra::{DMatrix, DVector};

fn cpu_ns() -> Option<u64> {
    let s = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    s.split_whitespace().next()?.parse().ok()
}

fn add_mount(
    asm: &mut Assembly,
    s: usize,
    e_s: [f64; 3],
    b: Option<(usize, [f64; 3])>,
    k: f64,
    c: f64,
) {
    let mut e = [0.0; 9];
    for i in 0..3 {
        e[asm.bodies[s].offset + i] += e_s[i];
    }
    if let Some((b, e_b)) = b {
        for i in 0..3 {
            e[asm.bodies[b].offset + i] -= e_b[i];
        }
    }
    for i in 0..9 {
        for j in 0..9 {
            asm.k[(i, j)] += k * e[i] * e[j];
            asm.c[(i, j)] += c * e[i] * e[j];
        }
    }
}

fn truck() -> Assembly {
    let m = DMatrix::from_diagonal(&DVector::from_vec(vec![
        3500.0, 800.0, 20000.0, 2280.0, 314.0, 478.0, 10000.0, 1257.0, 1519.0,
    ]));
    let bodies = ["chassis", "cab", "carriage"]
        .iter()
        .enumerate()
        .map(|(i, n)| BodyBlock {
            name: n.to_string(),
            offset: 3 * i,
            ndof: 3,
        })
        .collect();
    let mut asm = Assembly {
        bodies,
        m,
        c: DMatrix::zeros(9, 9),
        k: DMatrix::zeros(9, 9),
    };
    let row = |x: f64, y: f64| [1.0, y, -x];
    for (x, y, k, c) in [
        (3.2, 0.9, 595390.0, 12000.0),
        (3.2, -0.9, 595390.0, 12000.0),
        (-0.875, 0.9, 1552200.0, 24000.0),
        (-0.875, -0.9, 1552200.0, 24000.0),
    ] {
        add_mount(&mut asm, 0, row(x, y), None, k, c);
    }
    for (x, y, k, c) in [
        (0.977, 0.8, 48000.0, 5300.0),
        (0.977, -0.8, 48000.0, 5300.0),
        (-0.977, 0.8, 30000.0, 6100.0),
        (-0.977, -0.8, 30000.0, 6100.0),
    ] {
        add_mount(&mut asm, 1, row(x, y), Some((0, row(2.704 + x, y))), k, c);
    }
    for (x, y) in [
        (2.0, 1.0),
        (2.0, -1.0),
        (1.1, 1.0),
        (1.1, -1.0),
        (-1.1, 1.0),
        (-1.1, -1.0),
        (-2.0, 1.0),
        (-2.0, -1.0),
    ] {
        add_mount(
            &mut asm,
            2,
            row(x, y),
            Some((0, row(-0.2 + x, y))),
            4.83e6,
            1300.0,
        );
    }
    asm
}

fn time(label: &str, n: usize, mut f: impl FnMut()) {
    for _ in 0..n / 10 {
        f();
    }
    let (t0, w0) = (cpu_ns(), std::time::Instant::now());
    for _ in 0..n {
        f();
    }
    let wall = w0.elapsed().as_nanos() as f64 / n as f64 / 1e3;
    match (t0, cpu_ns()) {
        (Some(a), Some(b)) => println!(
            "{label}: {:.2} µs CPU, {wall:.2} µs wall",
            (b - a) as f64 / n as f64 / 1e3
        ),
        _ => println!("{label}: {wall:.2} µs wall"),
    }
}

fn main() {
    let asm = truck();
    let sprung = ["cab", "carriage"];
    let mut an = Analyzer::new();
    let mut out = Coefficients::default();
    time("analyzer (γ, λ)", 20000, || {
        an.analyze_into(&asm, "chassis", &sprung, &mut out).unwrap()
    });
    println!("gamma {:?} lambda {:?}", out.gamma, out.lambda);
    let ss = StateSpace::new(&asm, "chassis", &sprung).unwrap();
    let d = ss.d_coupled().clone();
    let mut ws = LyapunovWorkspace::new();
    time("fast ‖H‖₂ 18", 20000, || {
        std::hint::black_box(ws.inspection_norm(&d).unwrap());
    });
    let d12 = d.view((0, 0), (12, 12)).into_owned();
    time("fast ‖H‖₂ 12", 20000, || {
        std::hint::black_box(ws.inspection_norm(&d12).unwrap());
    });
    time("reference ‖H‖₂ 18", 5000, || {
        std::hint::black_box(covib_coupling::inspection_norm(&d).unwrap());
    });
    time("nalgebra Schur 18", 5000, || {
        std::hint::black_box(nalgebra::Schur::try_new(d.clone(), f64::EPSILON, 100000).unwrap());
    });
}
