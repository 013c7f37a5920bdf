//! `covib optimize`: NSGA-II over the study parameters on any outputs (covib-study's
//! [`covib_study::optimize`]).

use anyhow::bail;
use covib_doe::Nsga2Config;
use covib_study::{
    Constraint, Goals, Objective, Optimum, OutputSet, Relation, Sense, StudyError, StudySpace,
};

use crate::outdir::{Committed, RunDir};
use crate::output::{self, Table};
use crate::progress::Progress;

/// The files `covib optimize` writes (besides `run.json`).
pub const OUTPUTS: &[&str] = &["pareto.csv", "pareto.json", "pareto.svg"];

/// The largest population and generation count.
const MAX_SIZE: usize = 100_000;

/// Arguments of `covib optimize`.
#[derive(Debug, clap::Args)]
#[command(
    after_long_help = "Outputs (OUT): gamma_LABEL and lambda_LABEL for every \
subsystem of the [coupling] set (the truck: gamma_cab, gamma_car, lambda_cab, lambda_car), \
and f1, f2, ..., the whole system's undamped normal-mode frequencies in ascending order, Hz. \
Writes DIR/pareto.csv (the non-dominated feasible designs: every study parameter, then every \
objective and constrained output), DIR/pareto.json (the same, with the settings and the \
hypervolume), DIR/pareto.svg (the front; pairwise panels for more than two objectives) and \
DIR/run.json. The hypervolume's reference point is each objective's worst value on the front, \
moved a tenth of the front's range further."
)]
pub struct Args {
    /// Outputs to minimize, comma-separated (OUT: gamma_LABEL, lambda_LABEL, f1, f2, ...).
    #[arg(long, value_name = "OUT[,OUT...]", value_delimiter = ',')]
    minimize: Vec<String>,
    /// Outputs to maximize, comma-separated.
    #[arg(long, value_name = "OUT[,OUT...]", value_delimiter = ',')]
    maximize: Vec<String>,
    /// A constraint on an output, "OUT <= V" or "OUT >= V" (V a number in the output's
    /// unit); repeat the flag for more.
    #[arg(long, value_name = "\"OUT <= V\"")]
    constraint: Vec<String>,
    /// Population size (even, from 4).
    #[arg(long, default_value_t = 100, value_parser = population)]
    population: usize,
    /// Generations after the initial population (from 1).
    #[arg(long, default_value_t = 100, value_parser = crate::args::count("generations", 1, Some(MAX_SIZE)))]
    generations: usize,
    /// Seed of the initial population, the selection and the variation.
    #[arg(long, default_value_t = covib_study::DEFAULT_SEED, value_parser = crate::args::seed)]
    seed: u64,
    #[command(flatten)]
    system: crate::system::SystemArgs,
    #[command(flatten)]
    out: crate::outdir::OutArgs,
}

fn population(text: &str) -> Result<usize, String> {
    let rule = format!("must be an even whole number of designs from 4 to {MAX_SIZE}");
    let n: usize = text.trim().parse().map_err(|_| rule.clone())?;
    if !(4..=MAX_SIZE).contains(&n) || !n.is_multiple_of(2) {
        return Err(rule);
    }
    Ok(n)
}

/// The goals of the command line, every error naming its flag and the text as typed.
fn goals(args: &Args, set: &OutputSet) -> anyhow::Result<Goals> {
    let mut objectives = Vec::new();
    for (flag, names, sense) in [
        ("--minimize", &args.minimize, Sense::Minimize),
        ("--maximize", &args.maximize, Sense::Maximize),
    ] {
        for name in names {
            let output = set
                .parse(name)
                .map_err(|e| anyhow::anyhow!("{flag} {}: {e}", names.join(",")))?;
            objectives.push(Objective { output, sense });
        }
    }
    let mut constraints = Vec::new();
    for text in &args.constraint {
        match Constraint::parse(text, set) {
            Ok(c) => constraints.push(c),
            Err(StudyError::Constraint { text, rule }) => bail!("--constraint \"{text}\": {rule}"),
            Err(e) => bail!("--constraint \"{text}\": {e}"),
        }
    }
    Ok(Goals::new(objectives, constraints, set)?)
}

/// Runs `covib optimize`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.system.load()?;
    let model = &loaded.model;
    let space = StudySpace::of(model)?;
    let set = OutputSet::of(model);
    let goals = goals(args, &set)?;
    let config = Nsga2Config {
        population: args.population,
        generations: args.generations,
        seed: args.seed,
        ..Nsga2Config::default()
    };
    let mut dir = RunDir::open(&args.out, "optimize", OUTPUTS)?;
    let bar = Progress::counter(
        &format!("NSGA-II, population {}", args.population),
        (args.generations + 1) as u64,
        "generations",
    );
    let p = args.population;
    let result = covib_study::optimize(model, &loaded.values, &goals, &config, &|n| {
        bar.set((n / p) as u64)
    })?;
    bar.finish();
    dir.write("pareto.csv", result.to_csv().as_bytes())?;
    dir.write(
        "pareto.json",
        output::json(&json(&result, &goals, &set, space.dim())).as_bytes(),
    )?;
    dir.write(
        "pareto.svg",
        covib_study::charts::pareto_svg(&result)?.as_bytes(),
    )?;
    let settings = serde_json::json!({
        "population": args.population,
        "generations": args.generations,
        "minimize": args.minimize,
        "maximize": args.maximize,
        "constraints": args.constraint,
    });
    let done = dir.commit(&crate::merge::identity(&loaded, args.seed, settings))?;
    output::emit(&summary(&result, &goals, &set, space.dim(), &done))
}

fn sense_name(s: Sense) -> &'static str {
    match s {
        Sense::Minimize => "minimize",
        Sense::Maximize => "maximize",
    }
}

fn relation_text(r: Relation) -> &'static str {
    match r {
        Relation::AtMost => "<=",
        Relation::AtLeast => ">=",
    }
}

const REFERENCE_RULE: &str = "each objective's worst value on the front, moved a tenth of \
the front's range further (a tenth of its magnitude if the front has one value)";

fn json(o: &Optimum, g: &Goals, set: &OutputSet, d: usize) -> serde_json::Value {
    let objectives: Vec<serde_json::Value> = g
        .objectives
        .iter()
        .map(|ob| serde_json::json!({ "output": set.name(ob.output), "sense": sense_name(ob.sense) }))
        .collect();
    let constraints: Vec<serde_json::Value> = g
        .constraints
        .iter()
        .map(|c| {
            serde_json::json!({
                "constraint": c.text,
                "output": set.name(c.output),
                "relation": relation_text(c.relation),
                "value": c.value,
            })
        })
        .collect();
    let reference: serde_json::Map<String, serde_json::Value> = o
        .columns
        .iter()
        .zip(&o.reference)
        .map(|(c, r)| (c.clone(), serde_json::json!(r)))
        .collect();
    let front: Vec<serde_json::Value> = (0..o.len())
        .map(|i| {
            let vars: serde_json::Map<String, serde_json::Value> = o
                .variables
                .iter()
                .zip(&o.x[i * d..(i + 1) * d])
                .map(|(n, v)| (n.clone(), serde_json::json!(v)))
                .collect();
            let outs: serde_json::Map<String, serde_json::Value> = o
                .columns
                .iter()
                .enumerate()
                .map(|(c, n)| (n.clone(), serde_json::json!(o.value(i, c))))
                .collect();
            serde_json::json!({ "variables": vars, "outputs": outs })
        })
        .collect();
    serde_json::json!({
        "seed": o.config.seed,
        "population": o.config.population,
        "generations": o.config.generations,
        "evaluations": o.evaluations,
        "algorithm": "NSGA-II (Deb et al. 2002): SBX crossover p_c = 0.9, eta_c = 20; \
                      polynomial mutation p_m = 1/d, eta_m = 20; constrained domination",
        "objectives": objectives,
        "constraints": constraints,
        "variables": o.variables,
        "columns": o.columns,
        "hypervolume": { "value": o.hypervolume, "reference": reference, "rule": REFERENCE_RULE },
        "front": front,
    })
}

fn summary(o: &Optimum, g: &Goals, set: &OutputSet, d: usize, done: &Committed) -> String {
    let obj: Vec<String> = g
        .objectives
        .iter()
        .map(|ob| format!("{} {}", sense_name(ob.sense), set.name(ob.output)))
        .collect();
    let mut s = format!(
        "covib optimize: NSGA-II over the {d} study variables, population {}, {} generations \
         ({} designs evaluated), seed {}\nobjectives: {}",
        o.config.population,
        o.config.generations,
        o.evaluations,
        o.config.seed,
        obj.join(", ")
    );
    if !g.constraints.is_empty() {
        let c: Vec<&str> = g.constraints.iter().map(|c| c.text.as_str()).collect();
        s.push_str(&format!("; constraints: {}", c.join(", ")));
    }
    s.push_str(&format!(
        "\n\nfront: {} non-dominated feasible designs (rows of pareto.csv); the extreme design \
         of each objective:\n",
        o.len()
    ));
    let mut head = vec!["best in".to_string(), "row".to_string()];
    head.extend(o.columns.iter().cloned());
    let head_ref: Vec<&str> = head.iter().map(String::as_str).collect();
    let mut numeric = vec![false];
    numeric.extend(std::iter::repeat_n(true, o.columns.len() + 1));
    let mut t = Table::new(&head_ref, &numeric);
    for k in 0..o.senses.len() {
        let i = o.extreme(k);
        let mut row = vec![o.columns[k].clone(), (i + 1).to_string()];
        row.extend((0..o.columns.len()).map(|c| covib_format::sig(o.value(i, c), 6)));
        t.row(row);
    }
    s.push_str(&t.render());
    let r: Vec<String> = o
        .columns
        .iter()
        .zip(&o.reference)
        .map(|(c, v)| format!("{c} = {}", covib_format::sig(*v, 6)))
        .collect();
    s.push_str(&format!(
        "\nhypervolume {} against the reference point ({}): {REFERENCE_RULE}\n\n",
        covib_format::sig(o.hypervolume, 6),
        r.join(", ")
    ));
    s.push_str(&crate::summary::files(done));
    s
}
