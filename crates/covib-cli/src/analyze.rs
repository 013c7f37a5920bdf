//! `covib analyze`: coupling and attenuation coefficients and modes.

use std::path::PathBuf;

use crate::output::{self, Format, Table};

/// Arguments of `covib analyze`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// JSON object of parameter overrides (name -> number) over the baseline.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_parser = output::formats(&[Format::Table, Format::Json]), default_value = "table")]
    format: Format,
}

/// Runs `covib analyze`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let params = output::load_params(args.config.as_deref())?;
    let a = covib_vehicle::analyze(&params)?;
    let c = a.coefficients;
    let text = if args.format == Format::Json {
        let modes: Vec<serde_json::Value> = a
            .modes
            .iter()
            .map(|m| {
                let mut v = serde_json::json!({
                    "frequency_hz": m.frequency_hz,
                    "damping_ratio": m.damping_ratio,
                    "oscillatory": m.oscillatory,
                    "eigenvalue": { "re": m.eigenvalue.re, "im": m.eigenvalue.im },
                });
                let ((body, dof), share) = covib_vehicle::analysis::dominant_motion(&params, m);
                v["dominant"] = serde_json::json!({ "body": body.name(), "motion": dof, "kinetic_energy_share": share });
                if let Some(tc) = m.time_constant {
                    v["time_constant_s"] = serde_json::json!(tc);
                }
                v
            })
            .collect();
        output::json(&serde_json::json!({
            "coupling": { "cab": c.gamma_cab, "carriage": c.gamma_car },
            "attenuation": { "cab": c.lambda_cab, "carriage": c.lambda_car },
            "modes": modes,
            "parameters": params.to_json(),
        }))
    } else {
        let mut coef = Table::new(
            &["subsystem", "coupling γ", "attenuation λ"],
            &[false, true, true],
        );
        coef.row(vec![
            "chassis-cab".into(),
            output::num(c.gamma_cab, 5),
            output::num(c.lambda_cab, 6),
        ]);
        coef.row(vec![
            "chassis-carriage".into(),
            output::num(c.gamma_car, 5),
            output::num(c.lambda_car, 6),
        ]);
        let mut modes = Table::new(
            &[
                "mode",
                "frequency Hz",
                "damping ratio",
                "kind",
                "time constant s",
                "dominant motion (kinetic energy share)",
            ],
            &[true, true, true, false, true, false],
        );
        for (i, m) in a.modes.iter().enumerate() {
            modes.row(vec![
                (i + 1).to_string(),
                output::num(m.frequency_hz, 4),
                output::num(m.damping_ratio, 3),
                if m.oscillatory {
                    "oscillatory"
                } else {
                    "overdamped (real)"
                }
                .into(),
                m.time_constant.map_or(String::new(), |t| output::num(t, 3)),
                {
                    let ((body, dof), share) = covib_vehicle::analysis::dominant_motion(&params, m);
                    format!("{} {dof} ({:.0} %)", body.name(), 100.0 * share)
                },
            ]);
        }
        let source = match &args.config {
            Some(p) => format!("config {}", p.display()),
            None => "baseline truck".to_string(),
        };
        format!(
            "covib analyze: {source}\n\
             γ = ‖A_i‖_F / ‖D_coupled‖_F (eq 26); λ = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_i)‖₂ (eq 28)\n\n\
             {}\nmodes of D_coupled ({} oscillatory pairs, {} real eigenvalues)\n\n{}",
            coef.render(),
            a.modes.iter().filter(|m| m.oscillatory).count(),
            a.modes.iter().filter(|m| !m.oscillatory).count(),
            modes.render()
        )
    };
    output::emit(&text)
}
