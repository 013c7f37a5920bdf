//! `covib simulate`: the 15-DOF time response on an ISO 8608 road (MODEL.md §4).

use std::path::PathBuf;

use crate::output::{self, Format, Table};
use covib_road::{OutputSummary, RideConfig, RideSummary, RoadClass, TruckModel};

/// Arguments of `covib simulate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// ISO 8608 road class, A (best) to H.
    #[arg(long, value_name = "A..H", default_value = "B", value_parser = crate::args::road_class)]
    road: String,
    /// Vehicle speed, km/h (the paper's Fig 4: 40, 60 and 80).
    #[arg(long = "speed-kmh", value_name = "KM/H", default_value_t = 60.0, value_parser = crate::limits::speed_kmh())]
    speed_kmh: f64,
    /// Simulated duration, s (statistics skip the first 5 s).
    #[arg(long, value_name = "S", default_value_t = 60.0, value_parser = crate::limits::duration())]
    duration: f64,
    /// Newmark time step, s (at most 1/(10·v·n_hi)).
    #[arg(long, value_name = "S", default_value_t = 0.001, value_parser = crate::limits::time_step())]
    dt: f64,
    /// Seed of the road's random phases (ChaCha20).
    #[arg(long, default_value_t = 1, value_parser = crate::args::seed)]
    seed: u64,
    /// JSON object of parameter overrides (name -> number) over the truck's values.
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Output format (csv: the time history).
    #[arg(long, value_parser = output::formats(&[Format::Table, Format::Json, Format::Csv]), default_value = "table")]
    format: Format,
}

fn summary_json(o: &OutputSummary) -> serde_json::Value {
    serde_json::json!({
        "rms_m_s2": o.rms_m_s2,
        "rms_frequency_domain_m_s2": o.rms_frequency_domain_m_s2,
        "wk_rms_m_s2": o.wk_rms_m_s2,
    })
}

/// Runs `covib simulate`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let class: RoadClass = args.road.parse()?;
    crate::limits::check_simulate(args.speed_kmh, args.duration, args.dt)?;
    let loaded = crate::system::SystemArgs {
        system: None,
        config: args.config.clone(),
    }
    .load()?;
    let params = covib_vehicle::Params::from_values(loaded.values);
    let model = TruckModel::from_params(&params);
    let cfg = RideConfig {
        duration: args.duration,
        dt: args.dt,
        seed: args.seed,
        ..RideConfig::kmh(class, args.speed_kmh)
    };
    cfg.validate()?;
    let stage = crate::progress::Progress::stage("simulating the 15-DOF response");
    let response = covib_road::simulate(&model, &cfg)?;
    stage.finish();
    let text = match args.format {
        Format::Csv => {
            let n = response.carriage_floor.len();
            let mut s = String::with_capacity(n * 48);
            s.push_str("t_s,carriage_floor_m_s2,cab_floor_m_s2\n");
            for i in 0..n {
                s.push_str(&format!(
                    "{},{},{}\n",
                    i as f64 * cfg.dt,
                    response.carriage_floor[i],
                    response.cab_floor[i]
                ));
            }
            s
        }
        Format::Json => {
            let sum = RideSummary::new(&model, &cfg, &response)?;
            output::json(&serde_json::json!({
                "road": class.to_string(),
                "speed_kmh": args.speed_kmh,
                "duration_s": args.duration,
                "dt_s": args.dt,
                "seed": args.seed,
                "carriage_floor": summary_json(&sum.carriage_floor),
                "cab_floor": summary_json(&sum.cab_floor),
            }))
        }
        Format::Table => {
            let sum = RideSummary::new(&model, &cfg, &response)?;
            let mut t = Table::new(
                &[
                    "output",
                    "RMS m/s²",
                    "RMS (frequency domain) m/s²",
                    "W_k RMS m/s²",
                    "W_k RMS (frequency domain) m/s²",
                ],
                &[false, true, true, true, true],
            );
            for (name, o) in [
                ("carriage floor", &sum.carriage_floor),
                ("cab floor", &sum.cab_floor),
            ] {
                t.row(vec![
                    name.into(),
                    covib_format::sig(o.rms_m_s2, 4),
                    covib_format::sig(o.rms_frequency_domain_m_s2, 4),
                    covib_format::sig(o.wk_rms_m_s2, 4),
                    covib_format::sig(o.wk_rms_frequency_domain_m_s2, 4),
                ]);
            }
            format!(
                "road class {class}, {} km/h, {} s at dt = {} s, seed {} (statistics after {} s)\n\n{}",
                args.speed_kmh,
                args.duration,
                args.dt,
                args.seed,
                cfg.settling,
                t.render()
            )
        }
    };
    output::emit(&text)
}
