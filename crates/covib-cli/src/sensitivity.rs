//! `covib sensitivity`: variance-based (Sobol) indices of every `γ` and `λ` over the study
//! parameters (covib-study's [`covib_study::sensitivity`]).

use covib_doe::MAX_BASE_SAMPLES;
use covib_study::{Sensitivity, SensitivityConfig, StudySpace};

use crate::outdir::{Committed, RunDir};
use crate::output::{self, Table};
use crate::progress::Progress;

/// Arguments of `covib sensitivity`.
#[derive(Debug, clap::Args)]
#[command(
    after_long_help = "The design has N (d + 2) rows for d study parameters (the \
truck, d = 55: 57 N coupling analyses; N = 1024 is 58368). Writes DIR/indices.csv (header \
output,parameter,S1,S1_conf,ST,ST_conf), DIR/indices.json (the same data), one bar chart \
DIR/indices_OUTPUT.svg per output (the top 15 parameters by ST) and DIR/run.json. S1: \
Saltelli 2010; ST: Jansen 1999; _conf: half-width of the 95 % interval, 1.96 x the standard \
deviation over 1000 bootstrap resamples. With --shard K/N: DIR/rows.csv (the shard's rows), \
a copy of the system file and DIR/run.json; merge the N shard folders with `covib merge \
--out DIR SHARD_DIR...`."
)]
pub struct Args {
    /// Base size N of the Saltelli design: N (d + 2) coupling analyses for d study
    /// parameters, from 2 to 65536; a power of two keeps the balance of the Sobol' net.
    #[arg(long, value_name = "N", value_parser = crate::args::count("base samples", 2, Some(MAX_BASE_SAMPLES)))]
    samples: usize,
    /// Seed of the scrambled Sobol' sequence and of the bootstrap.
    #[arg(long, default_value_t = covib_study::DEFAULT_SEED, value_parser = crate::args::seed)]
    seed: u64,
    #[command(flatten)]
    system: crate::system::SystemArgs,
    #[command(flatten)]
    out: crate::outdir::OutArgs,
    /// Evaluate only shard K of N (1-based) of the same design: its rows of the Saltelli
    /// design into DIR; `covib merge` then writes the single run's files from all N shard
    /// folders.
    #[arg(long, value_name = "K/N", value_parser = crate::merge::shard_arg)]
    shard: Option<covib_study::Shard>,
}

/// The files of a run over `space` (besides `run.json`).
pub fn outputs(space: &StudySpace) -> Vec<String> {
    let mut v = vec!["indices.csv".to_string(), "indices.json".to_string()];
    v.extend(space.responses().iter().map(|o| format!("indices_{o}.svg")));
    v
}

/// Runs `covib sensitivity`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.system.load()?;
    let model = &loaded.model;
    let space = StudySpace::of(model)?;
    let config = SensitivityConfig::new(args.samples, args.seed);
    let design = covib_study::saltelli_design(&space, &config)?;
    if !args.samples.is_power_of_two() {
        output::warn(&format!(
            "--samples {} is not a power of two: the Sobol' net is balanced only for a power of \
             two (e.g. {})",
            crate::args::typed("samples", args.samples),
            args.samples.next_power_of_two()
        ));
    }
    let identity = crate::merge::identity(
        &loaded,
        args.seed,
        serde_json::json!({ "samples": args.samples, "resamples": config.resamples }),
    );
    let total = design.n_rows();
    let rows = match args.shard {
        Some(shard) => crate::merge::shard_rows(shard, total)?,
        None => 0..total,
    };
    let names = outputs(&space);
    let refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let dir = match args.shard {
        Some(_) => crate::merge::open_shard(&args.out, "sensitivity")?,
        None => RunDir::open(&args.out, "sensitivity", &refs)?,
    };
    let bar = Progress::counter(
        "γ and λ at every row of the Saltelli design",
        rows.len() as u64,
        "analyses",
    );
    let y = covib_study::evaluate_saltelli(
        model,
        &loaded.values,
        &space,
        &design,
        rows.clone(),
        &|n| bar.set(n as u64),
    )?;
    bar.finish();
    if let Some(shard) = args.shard {
        let d = space.dim();
        let mut x = vec![0.0; rows.len() * d];
        for (k, out) in rows.clone().zip(x.chunks_exact_mut(d)) {
            design.row(k, out)?;
        }
        let mut columns = space.names.clone();
        columns.extend(space.responses());
        let part = crate::merge::ShardRows {
            shard,
            rows: rows.clone(),
            total,
            design: "saltelli",
            csv: covib_study::rows_csv(&columns, rows, &x, d, &y),
        };
        let done = crate::merge::write_shard(dir, &loaded, identity, &part)?;
        return output::emit(&crate::merge::shard_summary(
            "sensitivity",
            &part,
            &format!(
                "the Saltelli design of base size {} over {} parameters, seed {}",
                args.samples,
                space.dim(),
                args.seed
            ),
            &done,
        ));
    }
    let mut dir = dir;
    let sens = finish(&mut dir, &space, &y, &config)?;
    let done = dir.commit(&identity)?;
    output::emit(&summary(&sens, &done))
}

/// The indices from the responses at every row of the design, and their files (the single
/// run and `covib merge` both end here).
///
/// # Errors
/// A constant output, or a file that cannot be written.
pub fn finish(
    dir: &mut RunDir,
    space: &StudySpace,
    y: &[f64],
    config: &SensitivityConfig,
) -> anyhow::Result<Sensitivity> {
    let stage = Progress::stage(&format!(
        "Sobol indices and {} bootstrap resamples of {} outputs",
        config.resamples,
        space.responses().len()
    ));
    let sens = covib_study::sobol(space, y, config)?;
    stage.finish();
    dir.write("indices.csv", sens.to_csv().as_bytes())?;
    dir.write("indices.json", output::json(&json(&sens)).as_bytes())?;
    for (k, o) in sens.outputs.iter().enumerate() {
        let svg = covib_study::charts::indices_svg(&sens, k)?;
        dir.write(&format!("indices_{o}.svg"), svg.as_bytes())?;
    }
    Ok(sens)
}

fn json(s: &Sensitivity) -> serde_json::Value {
    let mut rows = Vec::new();
    for (o, ix) in s.outputs.iter().zip(&s.indices) {
        for (i, p) in s.parameters.iter().enumerate() {
            rows.push(serde_json::json!({
                "output": o,
                "parameter": p,
                "S1": ix.s1[i],
                "S1_conf": ix.s1_conf[i],
                "ST": ix.st[i],
                "ST_conf": ix.st_conf[i],
            }));
        }
    }
    let variance: serde_json::Map<String, serde_json::Value> = s
        .outputs
        .iter()
        .zip(&s.indices)
        .map(|(o, ix)| (o.clone(), serde_json::json!(ix.variance)))
        .collect();
    serde_json::json!({
        "samples": s.config.samples,
        "seed": s.config.seed,
        "parameters": s.parameters.len(),
        "evaluations": s.evaluations(),
        "design": "Saltelli 2010 on an Owen-scrambled Sobol' sequence: N (d + 2) rows, each \
                   parameter uniform on its bounds",
        "estimators": {
            "S1": "Saltelli et al. 2010, Table 2 (b)",
            "ST": "Jansen 1999 (Saltelli et al. 2010, Table 2 (f))",
        },
        "confidence": {
            "level": 0.95,
            "bootstrap_resamples": s.config.resamples,
            "half_width": "1.96 x the standard deviation of the bootstrap estimates",
        },
        "variance": variance,
        "indices": rows,
    })
}

/// The summary of a run: the top five parameters of every output by `ST`.
pub fn summary(s: &Sensitivity, done: &Committed) -> String {
    let mut out = format!(
        "covib sensitivity: Sobol indices of {} outputs over the {} study variables; base size \
         N = {}, {} coupling analyses, seed {}\n",
        s.outputs.len(),
        s.parameters.len(),
        s.config.samples,
        s.evaluations(),
        s.config.seed
    );
    for (k, o) in s.outputs.iter().enumerate() {
        let ix = &s.indices[k];
        let sum_s1: f64 = ix.s1.iter().sum();
        out.push_str(&format!(
            "\n{o}: top five by ST (± the 95 % interval); ΣS1 = {}\n",
            covib_format::sig(sum_s1, 3)
        ));
        let mut t = Table::new(
            &["rank", "parameter", "ST", "±", "S1", "±"],
            &[true, false, true, true, true, true],
        );
        for (r, &i) in s.by_total(k).iter().take(5).enumerate() {
            t.row(vec![
                (r + 1).to_string(),
                s.parameters[i].clone(),
                format!("{:.4}", ix.st[i]),
                format!("{:.4}", ix.st_conf[i]),
                format!("{:.4}", ix.s1[i]),
                format!("{:.4}", ix.s1_conf[i]),
            ]);
        }
        out.push_str(&t.render());
    }
    out.push('\n');
    out.push_str(&crate::summary::files(done));
    out
}
