//! `covib params`: every registered parameter.

use crate::output::{self, Format, Table};
use covib_vehicle::REGISTRY;

/// Arguments of `covib params`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// Output format.
    #[arg(long, value_parser = output::formats(&[Format::Table, Format::Json, Format::Csv]), default_value = "table")]
    format: Format,
}

/// Runs `covib params`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let text = match args.format {
        Format::Json => {
            let rows: Vec<serde_json::Value> = REGISTRY
                .iter()
                .map(|s| {
                    serde_json::json!({
                        "name": s.name,
                        "meaning": s.meaning,
                        "unit": s.unit,
                        "baseline": s.baseline,
                        "lower": s.lower(),
                        "upper": s.upper(),
                        "role": s.role.label(),
                        "table1": s.role == covib_vehicle::Role::Design,
                        "study": s.study,
                    })
                })
                .collect();
            output::json(&serde_json::json!({ "parameters": rows }))
        }
        Format::Csv => {
            let mut s = String::from("name,meaning,unit,baseline,lower,upper,role,study\n");
            for p in REGISTRY.iter() {
                s.push_str(&format!(
                    "{},{},{},{},{},{},{},{}\n",
                    p.name,
                    output::csv_field(p.meaning),
                    output::csv_field(p.unit),
                    p.baseline,
                    p.lower(),
                    p.upper(),
                    p.role.label(),
                    p.study
                ));
            }
            s
        }
        Format::Table => {
            let mut t = Table::new(
                &[
                    "name", "unit", "baseline", "lower", "upper", "role", "study", "meaning",
                ],
                &[false, false, true, true, true, false, false, false],
            );
            for p in REGISTRY.iter() {
                t.row(vec![
                    p.name.to_string(),
                    p.unit.to_string(),
                    output::num(p.baseline, 6),
                    output::num(p.lower(), 6),
                    output::num(p.upper(), 6),
                    p.role.label().to_string(),
                    if p.study { "yes" } else { "no" }.to_string(),
                    p.meaning.to_string(),
                ]);
            }
            format!(
                "covib parameters: {} in all; role `design` = the 52 Table 1 design variables, \
                 bounds = baseline ±10 %, study = one of the 55 study variables\n\n{}",
                REGISTRY.len(),
                t.render()
            )
        }
    };
    output::emit(&text)
}
