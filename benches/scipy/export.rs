//! Writes the truck study's first designs as state-space matrices, for the independent
//! SciPy loop beside it (`benches/scipy/scipy_loop.py`), which times the same analysis.
//!
//! `cargo run --release -p covib-benches --example scipy_export -- N OUT.json`
//!
//! For each of `N` designs of a seeded Latin hypercube (seed 1) over the truck's study
//! variables: `D_coupled` and every `A_i` (column-major), the states of each subsystem, and
//! covib's own γ and λ of the design (the batched path of `covib study`), so the loop can
//! check that it computes the same numbers.

use covib_coupling::StateSpace;
use covib_system::CouplingRunner;

fn main() {
    let mut args = std::env::args().skip(1);
    let (Some(n), Some(out)) = (args.next(), args.next()) else {
        eprintln!("usage: scipy_export N OUT.json");
        std::process::exit(2);
    };
    let n: usize = n.parse().expect("N: a whole number of designs");
    let model = covib_vehicle::model();
    let space = covib_study::StudySpace::of(model).expect("the truck has a study space");
    let d = space.dim();
    let x = covib_doe::latin_hypercube(n, d, 1)
        .expect("a Latin hypercube")
        .map_to(&space.bounds)
        .expect("within the bounds");
    let c = model
        .coupling
        .as_ref()
        .expect("the truck has a [coupling] section");
    let names: Vec<&str> = c.subsystems.iter().map(|s| s.name.as_str()).collect();
    let mut values = model.parameters.baseline();
    let mut rows = Vec::with_capacity(n);
    let mut designs = Vec::with_capacity(n);
    for row in x.chunks(d) {
        for (&k, &v) in space.index.iter().zip(row) {
            values[k] = v;
        }
        rows.push(values.clone());
    }
    let mut runner = CouplingRunner::new();
    let mut coefficients = Vec::new();
    runner.coefficients_batch(model, rows.iter().map(|r| r.as_slice()), &mut coefficients);
    for (values, coef) in rows.iter().zip(coefficients) {
        let ev = model.evaluate(values).expect("a valid design");
        let asm = model
            .coupling_assembly(&ev)
            .expect("assembled")
            .expect("a coupling set");
        let ss = StateSpace::new(&asm, &c.base_name, &names).expect("a state space");
        let coef = coef.expect("γ and λ");
        let a: Vec<&[f64]> = (0..names.len())
            .map(|i| ss.a(i).expect("coupling i").as_slice())
            .collect();
        let subsystems: Vec<Vec<usize>> = ss.bodies()[1..]
            .iter()
            .map(|b| b.states().collect())
            .collect();
        designs.push(serde_json::json!({
            "n": ss.n_states(),
            "d": ss.d_coupled().as_slice(),
            "a": a,
            "subsystem_states": subsystems,
            "gamma": coef.gamma,
            "lambda": coef.lambda,
        }));
    }
    let text = serde_json::to_string(&designs).expect("JSON");
    std::fs::write(&out, text).unwrap_or_else(|e| panic!("cannot write {out}: {e}"));
}
