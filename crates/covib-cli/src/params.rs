//! `covib params`: every parameter of the system, as its file gives it.

use std::path::PathBuf;

use covib_system::Role;

use crate::output::{self, Format, Table};
use crate::system::SystemArgs;

/// Arguments of `covib params`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A system description file (.toml or .json). Default: the embedded truck.
    #[arg(long, value_name = "FILE")]
    system: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_parser = output::formats(&[Format::Table, Format::Json, Format::Csv]), default_value = "table")]
    format: Format,
}

fn role(r: Option<Role>) -> &'static str {
    r.map_or("", Role::label)
}

/// Runs `covib params`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let loaded = SystemArgs {
        system: args.system.clone(),
        config: None,
    }
    .load()?;
    let list = loaded.model.parameters.list();
    let text = match args.format {
        Format::Json => {
            let rows: Vec<serde_json::Value> = list
                .iter()
                .map(|s| {
                    serde_json::json!({
                        "name": s.name,
                        "meaning": s.meaning,
                        "unit": s.unit,
                        "baseline": s.value,
                        "lower": s.lower(),
                        "upper": s.upper(),
                        "bounds": s.bounds,
                        "quantity": s.quantity,
                        "role": role(s.role),
                        "table1": s.role == Some(Role::Design),
                        "study": s.study,
                        "coupling_reads": loaded.model.coupling_reads(loaded.model.parameters.index(&s.name).unwrap_or(0)),
                    })
                })
                .collect();
            output::json(&serde_json::json!({ "parameters": rows }))
        }
        Format::Csv => {
            let mut s = String::from("name,meaning,unit,baseline,lower,upper,role,study\n");
            for p in list {
                s.push_str(&format!(
                    "{},{},{},{},{},{},{},{}\n",
                    p.name,
                    covib_format::csv::field(&p.meaning),
                    covib_format::csv::field(&p.unit),
                    p.value,
                    p.lower(),
                    p.upper(),
                    role(p.role),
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
            for p in list {
                t.row(vec![
                    p.name.clone(),
                    p.unit.clone(),
                    covib_format::sig(p.value, 6),
                    covib_format::sig(p.lower(), 6),
                    covib_format::sig(p.upper(), 6),
                    role(p.role).to_string(),
                    if p.study { "yes" } else { "no" }.to_string(),
                    p.meaning.clone(),
                ]);
            }
            format!(
                "covib parameters of {}: {} in all, {} study variables (study = yes: varied by \
                 `covib study` within lower..upper)\n\n{}",
                loaded.source(),
                list.len(),
                list.iter().filter(|p| p.study).count(),
                t.render()
            )
        }
    };
    output::emit(&text)
}
