//! The truck's Pareto front of `λ_cab` against `λ_car`, both minimized over the 55 study
//! variables within their bounds (covib-study's NSGA-II, the same as `covib optimize
//! --minimize lambda_cab,lambda_car`), drawn as `fig15_pareto.svg` with its CSV, and the
//! answer it gives to claim N4 (no design is best for both: a trade-off).

use anyhow::Result;
use covib_doe::Nsga2Config;
use covib_format::csv::{Cell, Csv};
use covib_format::sig;
use covib_study::{Goals, Objective, Optimum, Output, OutputSet, Sense, optimize};

use crate::Settings;
use crate::verdict::{Row, Verdict};

/// The front, its files and its summary.
pub struct ParetoOut {
    /// `fig15_pareto.svg` and `fig15_pareto.csv`.
    pub files: Vec<(String, String)>,
    /// The front.
    pub front: Optimum,
}

/// Runs NSGA-II on the truck (population `s.population`, `s.generations` generations,
/// seed `s.seed`).
pub fn run(s: &Settings) -> Result<ParetoOut> {
    let truck = covib_vehicle::model();
    let set = OutputSet::of(truck);
    let minimize = |output| Objective {
        output,
        sense: Sense::Minimize,
    };
    let goals = Goals::new(
        vec![minimize(Output::Lambda(0)), minimize(Output::Lambda(1))],
        vec![],
        &set,
    )?;
    let config = Nsga2Config {
        population: s.population,
        generations: s.generations,
        seed: s.seed,
        ..Nsga2Config::default()
    };
    let front = optimize(
        truck,
        &truck.parameters.baseline(),
        &goals,
        &config,
        &|_| {},
    )?;
    let svg = covib_study::charts::pareto_svg(&front)?;
    Ok(ParetoOut {
        files: vec![
            ("fig15_pareto.svg".into(), svg),
            ("fig15_pareto.csv".into(), csv(&front)),
        ],
        front,
    })
}

/// The front's designs ordered by `λ_cab`: both objectives, then every study variable
/// (eight significant digits).
fn csv(o: &Optimum) -> String {
    let mut head: Vec<&str> = o.columns.iter().map(String::as_str).collect();
    head.extend(o.variables.iter().map(String::as_str));
    let mut c = Csv::new(&head);
    let d = o.variables.len();
    for i in order(o) {
        let row: Vec<Cell> = (0..o.columns.len())
            .map(|k| o.value(i, k))
            .chain(o.x[i * d..(i + 1) * d].iter().copied())
            .map(Cell::Num)
            .collect();
        c.row(&row);
    }
    c.finish()
}

/// The front's designs by increasing first objective.
fn order(o: &Optimum) -> Vec<usize> {
    let mut idx: Vec<usize> = (0..o.len()).collect();
    idx.sort_by(|&a, &b| o.value(a, 0).total_cmp(&o.value(b, 0)));
    idx
}

/// Adds the front's answer to row N4: a trade-off holds when the front has at least two
/// designs and, ordered by `λ_cab`, `λ_car` never rises (each gain in one is paid in the
/// other). A front of one design, one best for both, makes the row *differs*.
pub fn answer_n4(rows: &mut [Row], p: &ParetoOut) {
    let o = &p.front;
    let idx = order(o);
    let falls = idx.windows(2).all(|w| o.value(w[1], 1) <= o.value(w[0], 1));
    let ok = idx.len() >= 2 && falls;
    let (first, last) = (idx[0], idx[idx.len() - 1]);
    let text = format!(
        "NSGA-II front of (λ_cab, λ_car), both minimized over the 55 study variables: {} \
         non-dominated designs, λ_cab {}-{} while λ_car {}-{} [{}]",
        o.len(),
        sig(o.value(first, 0), 4),
        sig(o.value(last, 0), 4),
        sig(o.value(first, 1), 4),
        sig(o.value(last, 1), 4),
        if ok { "ok" } else { "direction wrong" }
    );
    let note = format!(
        " The front: [fig15_pareto.svg](figures/fig15_pareto.svg) \
         ([fig15_pareto.csv](figures/fig15_pareto.csv)); population {}, {} generations, seed \
         {}, hypervolume {} against ({}, {}), each objective's worst value on the front \
         moved a tenth of its range further. A trade-off is read as a front of two or more \
         designs.",
        o.config.population,
        o.config.generations,
        o.config.seed,
        sig(o.hypervolume, 3),
        sig(o.reference[0], 5),
        sig(o.reference[1], 5),
    );
    if let Some(r) = rows.iter_mut().find(|r| r.id == "N4") {
        r.ours = format!("{}; {text}", r.ours);
        r.note.push_str(&note);
        if !ok {
            r.verdict = Verdict::Differs;
        }
    }
}
