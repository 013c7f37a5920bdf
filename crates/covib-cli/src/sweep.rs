//! `covib sweep`: one-at-a-time sweep of one or more parameters together.

use std::path::PathBuf;

use crate::output::{self, Format, Table};

/// Arguments of `covib sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Parameter name(s) swept together, comma separated (e.g. k_cab1,k_cab2).
    #[arg(
        long,
        value_name = "NAME[,NAME...]",
        value_delimiter = ',',
        required = true
    )]
    param: Vec<String>,
    /// Relative half-range: factors run from 1 - span to 1 + span.
    #[arg(long, default_value_t = 0.1, value_parser = crate::limits::span())]
    span: f64,
    /// Number of steps, both ends included (at least 2).
    #[arg(long, default_value_t = 21, value_parser = crate::args::count("steps", 2, None))]
    steps: usize,
    /// JSON object of parameter overrides (name -> number) over the baseline.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_parser = output::formats(&[Format::Table, Format::Json, Format::Csv]), default_value = "table")]
    format: Format,
}

/// Runs `covib sweep`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let params = output::load_params(args.config.as_deref())?;
    let names: Vec<&str> = args.param.iter().map(|s| s.trim()).collect();
    crate::limits::check_sweep_names(&names)?;
    let s = covib_vehicle::sweep(&params, &names, args.span, args.steps)?;
    let text = match args.format {
        Format::Json => {
            let steps: Vec<serde_json::Value> = s
                .points
                .iter()
                .map(|p| {
                    serde_json::json!({
                        "factor": p.factor,
                        "gamma_cab": p.coefficients.gamma_cab,
                        "gamma_car": p.coefficients.gamma_car,
                        "lambda_cab": p.coefficients.lambda_cab,
                        "lambda_car": p.coefficients.lambda_car,
                        "gamma_cab_change_pct": p.gamma_cab_change_pct,
                        "gamma_car_change_pct": p.gamma_car_change_pct,
                    })
                })
                .collect();
            output::json(&serde_json::json!({
                "params": s.names,
                "span": args.span,
                "reference": {
                    "gamma_cab": s.reference.gamma_cab,
                    "gamma_car": s.reference.gamma_car,
                    "lambda_cab": s.reference.lambda_cab,
                    "lambda_car": s.reference.lambda_car,
                },
                "steps": steps,
            }))
        }
        Format::Csv => {
            let mut t = String::from(
                "factor,gamma_cab,gamma_car,lambda_cab,lambda_car,gamma_cab_change_pct,gamma_car_change_pct\n",
            );
            for p in &s.points {
                let c = p.coefficients;
                t.push_str(&format!(
                    "{},{},{},{},{},{},{}\n",
                    p.factor,
                    c.gamma_cab,
                    c.gamma_car,
                    c.lambda_cab,
                    c.lambda_car,
                    p.gamma_cab_change_pct,
                    p.gamma_car_change_pct
                ));
            }
            t
        }
        Format::Table => {
            let mut t = Table::new(
                &[
                    "factor",
                    "γ_cab",
                    "γ_car",
                    "λ_cab",
                    "λ_car",
                    "Δγ_cab %",
                    "Δγ_car %",
                ],
                &[true; 7],
            );
            for p in &s.points {
                let c = p.coefficients;
                t.row(vec![
                    format!("{:.4}", p.factor),
                    output::num(c.gamma_cab, 6),
                    output::num(c.gamma_car, 6),
                    output::num(c.lambda_cab, 6),
                    output::num(c.lambda_car, 6),
                    format!("{:+.3}", p.gamma_cab_change_pct),
                    format!("{:+.3}", p.gamma_car_change_pct),
                ]);
            }
            format!(
                "covib sweep: {} together, factor {} to {} in {} steps; Δ = change from the unswept value\n\n{}",
                s.names.join(", "),
                1.0 - args.span,
                1.0 + args.span,
                args.steps,
                t.render()
            )
        }
    };
    output::emit(&text)
}
