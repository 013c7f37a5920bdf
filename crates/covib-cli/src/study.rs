//! `covib study`: the design study (paper §4.2-4.4, §4.8; MODEL.md §5).

use covib_study::{self as study, StudyConfig, StudySamples, StudySpace};

use crate::output;
use crate::progress::Progress;

/// The files `covib study` writes (besides `run.json`).
pub const OUTPUTS: &[&str] = &[
    "samples.csv",
    "contributions.csv",
    "contributions.json",
    "bpnn.json",
];

/// Arguments of `covib study`.
#[derive(Debug, clap::Args)]
#[command(after_long_help = "Writes DIR/samples.csv, DIR/contributions.csv, \
DIR/contributions.json, DIR/bpnn.json and DIR/run.json (with --skip-fit: samples.csv and \
run.json). With --shard K/N: DIR/rows.csv (the shard's rows), a copy of the system file and \
DIR/run.json; merge the N shard folders with `covib merge --out DIR SHARD_DIR...`.")]
pub struct Args {
    /// Number of Latin hypercube samples (the paper: 10000; at most 1000000).
    #[arg(long, value_name = "N", value_parser = crate::args::count("samples", 1, Some(crate::limits::MAX_STUDY_SAMPLES)))]
    samples: usize,
    /// Seed of the design, the hold-out split and the network.
    #[arg(long, default_value_t = covib_study::DEFAULT_SEED, value_parser = crate::args::seed)]
    seed: u64,
    #[command(flatten)]
    system: crate::system::SystemArgs,
    #[command(flatten)]
    out: crate::outdir::OutArgs,
    /// Stop after samples.csv (no regression, no network).
    #[arg(long)]
    skip_fit: bool,
    /// Evaluate only shard K of N (1-based) of the same design: its rows of the Latin
    /// hypercube into DIR (rows.csv, the system file, run.json); `covib merge` then writes
    /// the single run's files from all N shard folders.
    #[arg(long, value_name = "K/N", value_parser = crate::merge::shard_arg)]
    shard: Option<covib_study::Shard>,
}

/// Runs `covib study`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.system.load()?;
    let model = &loaded.model;
    let space = StudySpace::of(model)?;
    let d = space.dim();
    let min_fit = min_samples_for_fit(d);
    if !args.skip_fit && args.samples < min_fit {
        anyhow::bail!(
            "--samples {} is too few for the quadratic regression: its {} terms need at least {} \
             samples ({} fitted after holding out 20 %); use --samples {} or more, or --skip-fit",
            args.samples,
            covib_doe::n_quadratic_terms(d),
            min_fit,
            covib_doe::n_quadratic_terms(d),
            min_fit
        );
    }
    let config = StudyConfig {
        samples: args.samples,
        seed: args.seed,
    };
    let identity = crate::merge::identity(
        &loaded,
        args.seed,
        serde_json::json!({ "samples": args.samples, "skip_fit": args.skip_fit }),
    );
    if let Some(shard) = args.shard {
        let rows = crate::merge::shard_rows(shard, args.samples)?;
        let dir = crate::merge::open_shard(&args.out, "study")?;
        let bar = Progress::counter(
            "γ and λ of the shard's samples",
            rows.len() as u64,
            "samples",
        );
        let s = study::sample_rows(model, &loaded.values, &config, rows.clone(), &|n| {
            bar.set(n as u64)
        })?;
        bar.finish();
        let mut columns = s.variables.clone();
        columns.extend(s.responses.iter().cloned());
        let part = crate::merge::ShardRows {
            shard,
            rows: rows.clone(),
            total: args.samples,
            design: "latin hypercube",
            csv: covib_study::rows_csv(&columns, rows, &s.x, d, &s.y),
        };
        let done = crate::merge::write_shard(dir, &loaded, identity, &part)?;
        return output::emit(&crate::merge::shard_summary(
            "study",
            &part,
            &format!(
                "the {}-sample Latin hypercube, seed {}",
                args.samples, args.seed
            ),
            &done,
        ));
    }
    let mut dir = crate::outdir::RunDir::open(&args.out, "study", OUTPUTS)?;
    let samples = sample_with_progress(model, &loaded.values, &config, &mut dir)?;
    let fit = write_outputs(&mut dir, &samples, true, &config, args.skip_fit)?;
    let done = dir.commit(&identity)?;
    output::emit(&crate::summary::study(
        &samples,
        &config,
        fit.as_ref().map(|(c, n)| (c, n)),
        &done,
    ))
}

/// Writes the study's files from its samples: `samples.csv` (unless `csv_written`: the
/// study wrote it while it ran), and unless `skip_fit` the contributions and the
/// network (the single run and `covib merge` both end here).
///
/// # Errors
/// A failed fit or training, or a file that cannot be written.
pub fn write_outputs(
    dir: &mut crate::outdir::RunDir,
    samples: &StudySamples,
    csv_written: bool,
    config: &StudyConfig,
    skip_fit: bool,
) -> anyhow::Result<Option<(study::ContributionStudy, covib_doe::TrainedNet)>> {
    let space = &samples.space;
    let d = space.dim();
    if !csv_written {
        dir.write("samples.csv", samples.to_csv().as_bytes())?;
    }
    if skip_fit {
        return Ok(None);
    }
    let gammas: Vec<String> = space.labels.iter().map(|l| format!("γ_{l}")).collect();
    let lambdas: Vec<String> = space.labels.iter().map(|l| format!("λ_{l}")).collect();
    let stage = Progress::stage(&format!(
        "fitting the quadratic surfaces of {} ({} terms)",
        gammas.join(" and "),
        covib_doe::n_quadratic_terms(d)
    ));
    let c = study::contribution_study(samples, config.seed)?;
    stage.finish();
    dir.write("contributions.csv", contributions_csv(&c).as_bytes())?;
    dir.write(
        "contributions.json",
        output::json(&contributions_json(&c, config)).as_bytes(),
    )?;
    let n = space.labels.len();
    let stage = Progress::stage(&format!(
        "training the {n}-10-{n} network ({}) -> ({})",
        gammas.join(", "),
        lambdas.join(", ")
    ));
    let net = study::attenuation_network(samples, config.seed)?;
    stage.finish();
    dir.write(
        "bpnn.json",
        output::json(&bpnn_json(&net, samples, config)?).as_bytes(),
    )?;
    Ok(Some((c, net)))
}

/// The smallest sample count whose 80 % training part covers every quadratic term.
fn min_samples_for_fit(d: usize) -> usize {
    let p = covib_doe::n_quadratic_terms(d);
    // round(0.2 n) held out; n - round(0.2 n) >= p.
    (p..)
        .find(|&n| n - (0.2 * n as f64).round() as usize >= p)
        .unwrap_or(p)
}

fn sample_with_progress(
    model: &covib_system::SystemModel,
    values: &[f64],
    config: &StudyConfig,
    dir: &mut crate::outdir::RunDir,
) -> anyhow::Result<StudySamples> {
    let space = StudySpace::of(model)?;
    let responses = space.responses();
    let (d, r) = (space.dim(), responses.len());
    let bar = Progress::counter("γ and λ of every sample", config.samples as u64, "samples");
    // The workers format their samples' lines as they finish them; this thread writes the
    // lines to `samples.csv` in sample order and digests them meanwhile, so that the file
    // is written, and digested, when the last sample is done.
    let (tx, rx) = std::sync::mpsc::channel::<(usize, usize, String)>();
    let mut csv = dir.stream("samples.csv")?;
    csv.write(study::csv_header(&space.names, &responses).as_bytes());
    let mut next = 0;
    let samples = std::thread::scope(|scope| {
        let bar = &bar;
        let worker = scope.spawn(move || {
            let send = |first: usize, x: &[f64], y: &[f64]| {
                // the receiver outlives the study; a failed send only means it stopped
                let _ = tx.send((first, y.len() / r.max(1), study::csv_rows(x, y, d, r)));
            };
            study::sample_streaming(
                model,
                values,
                config,
                0..config.samples,
                &|n| bar.set(n as u64),
                &send,
            )
        });
        let mut pending = std::collections::BTreeMap::new();
        for (first, count, lines) in rx {
            pending.insert(first, (count, lines));
            while let Some((count, lines)) = pending.remove(&next) {
                csv.write(lines.as_bytes());
                next += count;
            }
        }
        worker
            .join()
            .map_err(|_| anyhow::anyhow!("internal error: the study's thread failed"))
    })??;
    bar.finish();
    if next != samples.len() {
        anyhow::bail!(
            "internal error: {next} of the {} samples reached samples.csv",
            samples.len()
        );
    }
    dir.finish(csv)?;
    Ok(samples)
}

fn contributions_csv(c: &study::ContributionStudy) -> String {
    let mut cols = vec!["variable".to_string()];
    cols.extend(c.labels.iter().map(|l| format!("gamma_{l}_pct")));
    cols.extend(c.labels.iter().map(|l| format!("rank_{l}")));
    let mut s = cols.join(",");
    s.push('\n');
    for r in &c.rows {
        let mut row = vec![r.name.clone()];
        row.extend(r.pct.iter().map(f64::to_string));
        row.extend(r.rank.iter().map(usize::to_string));
        s.push_str(&row.join(","));
        s.push('\n');
    }
    s
}

fn fit_json(
    surface: &covib_doe::QuadraticSurface,
    holdout: &covib_doe::QuadraticSurface,
) -> serde_json::Value {
    let held = holdout.held_out().map(|h| {
        serde_json::json!({
            "samples": h.n,
            "fitted_samples": holdout.n_train(),
            "rmse": h.rmse,
            "r_squared": h.r_squared,
        })
    });
    serde_json::json!({
        "terms": surface.coefficients().len(),
        "fitted_samples": surface.n_train(),
        "r_squared": surface.r_squared(),
        "rmse": surface.rmse(),
        "held_out": held,
    })
}

fn contributions_json(c: &study::ContributionStudy, config: &StudyConfig) -> serde_json::Value {
    let rows: Vec<serde_json::Value> = c
        .rows
        .iter()
        .map(|r| {
            let mut m = serde_json::Map::new();
            m.insert("variable".into(), serde_json::json!(r.name));
            for (i, l) in c.labels.iter().enumerate() {
                m.insert(format!("gamma_{l}_pct"), serde_json::json!(r.pct[i]));
            }
            for (i, l) in c.labels.iter().enumerate() {
                m.insert(format!("rank_{l}"), serde_json::json!(r.rank[i]));
            }
            serde_json::Value::Object(m)
        })
        .collect();
    let fits: serde_json::Map<String, serde_json::Value> = c
        .labels
        .iter()
        .enumerate()
        .map(|(i, l)| {
            (
                format!("gamma_{l}"),
                fit_json(&c.surfaces[i], &c.holdout[i]),
            )
        })
        .collect();
    serde_json::json!({
        "samples": config.samples,
        "seed": config.seed,
        "measure": "C_i = (|b_i| + |b_ii| + 1/2 sum_j |b_ij|) / sum |b| x 100 % on variables scaled to [-1, 1] (docs/MODEL.md §5), from the fit on all samples; held_out: a separate fit on 80 % of them, its error on the other 20 %",
        "fit": fits,
        "variables": rows,
    })
}

fn bpnn_json(
    net: &covib_doe::TrainedNet,
    samples: &StudySamples,
    config: &StudyConfig,
) -> anyhow::Result<serde_json::Value> {
    let network: serde_json::Value = serde_json::from_str(&net.to_json()?)?;
    let mse = net.test_mse().unwrap_or(&[]);
    let (n_train, n_val, n_test) = net.split_sizes();
    let n = samples.subsystems();
    let (inputs, outputs) = samples.responses.split_at(n);
    let test: serde_json::Map<String, serde_json::Value> = outputs
        .iter()
        .enumerate()
        .map(|(i, o)| (o.clone(), serde_json::json!(mse.get(i))))
        .collect();
    let mut test_mse = serde_json::json!({
        "scale": "[0, 1] min-max scale of each output (a quarter of the MSE on [-1, 1])",
    });
    if let Some(obj) = test_mse.as_object_mut() {
        obj.extend(test);
    }
    Ok(serde_json::json!({
        "samples": config.samples,
        "seed": config.seed,
        "inputs": inputs,
        "outputs": outputs,
        "test_mse": test_mse,
        "split": { "train": n_train, "validation": n_val, "test": n_test },
        "network": network,
    }))
}
