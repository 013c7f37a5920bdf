//! `covib sweep`: one-at-a-time sweep of one or more parameters together.

use crate::output::{self, Format, Table};
use crate::system::SystemArgs;

/// Arguments of `covib sweep`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Parameter name(s) swept together, comma separated (`covib params` lists a system's
    /// names).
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
    #[command(flatten)]
    system: SystemArgs,
    /// Output format.
    #[arg(long, value_parser = output::formats(&[Format::Table, Format::Json, Format::Csv]), default_value = "table")]
    format: Format,
}

/// Runs `covib sweep`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = args.system.load()?;
    let model = &loaded.model;
    let names: Vec<&str> = args.param.iter().map(|s| s.trim()).collect();
    crate::limits::check_sweep_names(&names)?;
    for n in &names {
        if let Some(i) = model.parameters.index(n)
            && !model.coupling_reads(i)
        {
            output::warn(&format!(
                "parameter `{n}` does not enter the coupling analysis (it belongs to no body or \
                 mount of the [coupling] set: a ride-only value, say), so γ and λ do not move \
                 with it"
            ));
        }
    }
    let s = model.sweep(&loaded.values, &names, args.span, args.steps)?;
    let labels: Vec<String> = model
        .coupling
        .as_ref()
        .map(|c| c.subsystems.iter().map(|s| s.label.clone()).collect())
        .unwrap_or_default();
    let coef = |c: &covib_coupling::Coefficients| {
        let mut m = serde_json::Map::new();
        for (i, l) in labels.iter().enumerate() {
            m.insert(format!("gamma_{l}"), serde_json::json!(c.gamma[i]));
        }
        for (i, l) in labels.iter().enumerate() {
            m.insert(format!("lambda_{l}"), serde_json::json!(c.lambda[i]));
        }
        m
    };
    let text = match args.format {
        Format::Json => {
            let steps: Vec<serde_json::Value> = s
                .points
                .iter()
                .map(|p| {
                    let mut m = serde_json::Map::new();
                    m.insert("factor".into(), serde_json::json!(p.factor));
                    m.extend(coef(&p.coefficients));
                    for (i, l) in labels.iter().enumerate() {
                        m.insert(
                            format!("gamma_{l}_change_pct"),
                            serde_json::json!(p.gamma_change_pct[i]),
                        );
                    }
                    for (i, l) in labels.iter().enumerate() {
                        m.insert(
                            format!("lambda_{l}_change_pct"),
                            serde_json::json!(p.lambda_change_pct[i]),
                        );
                    }
                    serde_json::Value::Object(m)
                })
                .collect();
            output::json(&serde_json::json!({
                "params": s.names,
                "span": args.span,
                "reference": coef(&s.reference),
                "steps": steps,
            }))
        }
        Format::Csv => {
            let mut cols = vec!["factor".to_string()];
            cols.extend(labels.iter().map(|l| format!("gamma_{l}")));
            cols.extend(labels.iter().map(|l| format!("lambda_{l}")));
            cols.extend(labels.iter().map(|l| format!("gamma_{l}_change_pct")));
            cols.extend(labels.iter().map(|l| format!("lambda_{l}_change_pct")));
            let mut t = cols.join(",");
            t.push('\n');
            for p in &s.points {
                let mut row = vec![p.factor.to_string()];
                row.extend(p.coefficients.gamma.iter().map(f64::to_string));
                row.extend(p.coefficients.lambda.iter().map(f64::to_string));
                row.extend(p.gamma_change_pct.iter().map(f64::to_string));
                row.extend(p.lambda_change_pct.iter().map(f64::to_string));
                t.push_str(&row.join(","));
                t.push('\n');
            }
            t
        }
        Format::Table => {
            let mut head = vec!["factor".to_string()];
            head.extend(labels.iter().map(|l| format!("γ_{l}")));
            head.extend(labels.iter().map(|l| format!("λ_{l}")));
            head.extend(labels.iter().map(|l| format!("Δγ_{l} %")));
            head.extend(labels.iter().map(|l| format!("Δλ_{l} %")));
            let head_ref: Vec<&str> = head.iter().map(String::as_str).collect();
            let mut t = Table::new(&head_ref, &vec![true; head.len()]);
            for p in &s.points {
                let mut row = vec![format!("{:.4}", p.factor)];
                row.extend(
                    p.coefficients
                        .gamma
                        .iter()
                        .map(|g| covib_format::sig(*g, 6)),
                );
                row.extend(
                    p.coefficients
                        .lambda
                        .iter()
                        .map(|g| covib_format::sig(*g, 6)),
                );
                row.extend(p.gamma_change_pct.iter().map(|&d| change_pct(d)));
                row.extend(p.lambda_change_pct.iter().map(|&d| change_pct(d)));
                t.row(row);
            }
            format!(
                "covib sweep of {}: {}{}, factor {} to {} in {} steps; Δ = change from the \
                 unswept value\n\n{}",
                loaded.source(),
                s.names.join(", "),
                if s.names.len() > 1 { " together" } else { "" },
                1.0 - args.span,
                1.0 + args.span,
                args.steps,
                t.render()
            )
        }
    };
    output::emit(&text)
}

/// A change in percent for the table: three decimals, or, for a change too small for
/// them to show (below 0.0005 %, not zero), three significant digits, so that a tiny
/// change does not print as `+0.000` or `-0.000`.
fn change_pct(d: f64) -> String {
    if d == 0.0 || d.abs() >= 5e-4 || !d.is_finite() {
        format!("{d:+.3}")
    } else {
        let s = covib_format::sig(d, 3);
        if d > 0.0 { format!("+{s}") } else { s }
    }
}

#[cfg(test)]
mod tests {
    use super::change_pct;

    #[test]
    fn small_changes_keep_their_size_and_sign() {
        assert_eq!(change_pct(0.0), "+0.000");
        assert_eq!(change_pct(1.23456), "+1.235");
        assert_eq!(change_pct(-0.0123), "-0.012");
        assert_eq!(change_pct(2.98099e-4), "+0.000298");
        assert_eq!(change_pct(-2.2058e-4), "-0.000221");
        assert_eq!(change_pct(-3.1e-6), "-3.10e-6");
    }
}
