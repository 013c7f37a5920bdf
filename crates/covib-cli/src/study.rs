//! `covib study`: the design study (paper §4.2-4.4, §4.8; MODEL.md §5).

use covib_doe::study::{self, StudyConfig, StudySamples};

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
pub struct Args {
    /// Number of Latin hypercube samples (the paper: 10000; at most 1000000).
    #[arg(long, value_name = "N", value_parser = crate::args::count("samples", 1, Some(crate::limits::MAX_STUDY_SAMPLES)))]
    samples: usize,
    /// Seed of the design, the hold-out split and the network.
    #[arg(long, default_value_t = 1, value_parser = crate::args::seed)]
    seed: u64,
    #[command(flatten)]
    out: crate::outdir::OutArgs,
    /// Stop after samples.csv (no regression, no network).
    #[arg(long)]
    skip_fit: bool,
}

/// Runs `covib study`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let min_fit = min_samples_for_fit();
    if !args.skip_fit && args.samples < min_fit {
        anyhow::bail!(
            "--samples {} is too few for the quadratic regression: its {} terms need at least {} \
             samples ({} fitted after holding out 20 %); use --samples {} or more, or --skip-fit",
            args.samples,
            covib_doe::n_quadratic_terms(55),
            min_fit,
            covib_doe::n_quadratic_terms(55),
            min_fit
        );
    }
    let mut dir = crate::outdir::RunDir::open(&args.out, "study", OUTPUTS)?;
    let config = StudyConfig {
        samples: args.samples,
        seed: args.seed,
    };
    let samples = sample_with_progress(&config)?;
    dir.write("samples.csv", samples.to_csv().as_bytes())?;
    let mut fit = None;
    if !args.skip_fit {
        let stage = Progress::stage(&format!(
            "fitting the quadratic surfaces of γ_cab and γ_car ({} terms)",
            covib_doe::n_quadratic_terms(55)
        ));
        let c = study::contribution_study(&samples, args.seed)?;
        stage.finish();
        dir.write("contributions.csv", contributions_csv(&c).as_bytes())?;
        dir.write(
            "contributions.json",
            output::json(&contributions_json(&c, &config)).as_bytes(),
        )?;
        let stage = Progress::stage("training the 2-10-2 network (γ_cab, γ_car) -> (λ_cab, λ_car)");
        let net = study::attenuation_network(&samples, args.seed)?;
        stage.finish();
        dir.write(
            "bpnn.json",
            output::json(&bpnn_json(&net, &config)?).as_bytes(),
        )?;
        fit = Some((c, net));
    }
    let done = dir.commit(&serde_json::json!({
        "seed": args.seed,
        "settings": { "samples": args.samples, "skip_fit": args.skip_fit },
        "parameters": covib_vehicle::Params::baseline().to_json(),
    }))?;
    output::emit(&crate::summary::study(
        &samples,
        &config,
        fit.as_ref().map(|(c, n)| (c, n)),
        &done,
    ))
}

/// The smallest sample count whose 80 % training part covers every quadratic term.
fn min_samples_for_fit() -> usize {
    let p = covib_doe::n_quadratic_terms(55);
    // round(0.2 n) held out; n - round(0.2 n) >= p.
    (p..)
        .find(|&n| n - (0.2 * n as f64).round() as usize >= p)
        .unwrap_or(p)
}

fn sample_with_progress(config: &StudyConfig) -> anyhow::Result<StudySamples> {
    let bar = Progress::counter("γ and λ of every sample", config.samples as u64, "samples");
    let samples = study::sample(config, &|n| bar.set(n as u64))?;
    bar.finish();
    Ok(samples)
}

fn contributions_csv(c: &study::ContributionStudy) -> String {
    let mut s = String::from("variable,gamma_cab_pct,gamma_car_pct,rank_cab,rank_car\n");
    for r in &c.rows {
        s.push_str(&format!(
            "{},{},{},{},{}\n",
            r.name, r.cab, r.car, r.rank_cab, r.rank_car
        ));
    }
    s
}

fn fit_json(surface: &covib_doe::QuadraticSurface) -> serde_json::Value {
    let held = surface
        .held_out()
        .map(|h| serde_json::json!({ "samples": h.n, "rmse": h.rmse, "r_squared": h.r_squared }));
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
            serde_json::json!({
                "variable": r.name,
                "gamma_cab_pct": r.cab,
                "gamma_car_pct": r.car,
                "rank_cab": r.rank_cab,
                "rank_car": r.rank_car,
            })
        })
        .collect();
    serde_json::json!({
        "samples": config.samples,
        "seed": config.seed,
        "measure": "C_i = (|b_i| + |b_ii| + 1/2 sum_j |b_ij|) / sum |b| x 100 % on variables scaled to [-1, 1] (MODEL.md §5)",
        "fit": { "gamma_cab": fit_json(&c.surface_cab), "gamma_car": fit_json(&c.surface_car) },
        "variables": rows,
    })
}

fn bpnn_json(
    net: &covib_doe::TrainedNet,
    config: &StudyConfig,
) -> anyhow::Result<serde_json::Value> {
    let network: serde_json::Value = serde_json::from_str(&net.to_json()?)?;
    let mse = net.test_mse().unwrap_or(&[]);
    let (n_train, n_val, n_test) = net.split_sizes();
    Ok(serde_json::json!({
        "samples": config.samples,
        "seed": config.seed,
        "inputs": ["gamma_cab", "gamma_car"],
        "outputs": ["lambda_cab", "lambda_car"],
        "test_mse": {
            "scale": "[0, 1] min-max scale of each output (a quarter of the MSE on [-1, 1])",
            "lambda_cab": mse.first(),
            "lambda_car": mse.get(1),
        },
        "split": { "train": n_train, "validation": n_val, "test": n_test },
        "network": network,
    }))
}
