//! `covib simulate`: the 15-DOF time response on an ISO 8608 road (MODEL.md §4).

use std::path::PathBuf;

use crate::output::{self, Format, Table};
use covib_road::{
    CAB_FLOOR, CARRIAGE_FLOOR, History, PointSummary, RideConfig, RideModel, RideSummary,
    RoadClass, TruckModel,
};

/// Standard gravity, m/s²: a body that accelerates beyond it would lift off its road
/// contacts, which the linear model lets pull instead.
const G: f64 = 9.80665;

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

fn summary_json(o: &PointSummary) -> serde_json::Value {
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
    let model = RideModel::from(&TruckModel::from_params(&params));
    let cfg = RideConfig {
        duration: args.duration,
        dt: args.dt,
        seed: args.seed,
        ..RideConfig::kmh(class, args.speed_kmh)
    };
    cfg.validate()?;
    // The time history is kept only for CSV output; statistics stream.
    let mut history = History::new();
    let stage = crate::progress::Progress::stage("simulating the 15-DOF response");
    let stats = if args.format == Format::Csv {
        covib_road::simulate_observed(&model, &cfg, &mut history)?
    } else {
        covib_road::simulate(&model, &cfg)?
    };
    stage.finish();
    for p in &stats.points {
        if p.peak > G {
            eprintln!(
                "warning: {}: the vertical acceleration reaches {:.3} m/s², beyond g = {G} m/s²: \
                 the road contacts would have to pull (the linear model lets them)",
                p.name, p.peak
            );
        }
    }
    let point = |sum: &RideSummary, name: &str| -> anyhow::Result<PointSummary> {
        sum.point(name)
            .cloned()
            .ok_or_else(|| anyhow::anyhow!("the model has no response point `{name}`"))
    };
    let text = match args.format {
        Format::Csv => {
            let index = |name: &str| {
                model
                    .point_index(name)
                    .ok_or_else(|| anyhow::anyhow!("the model has no response point `{name}`"))
            };
            let (car, cab) = (
                &history.points[index(CARRIAGE_FLOOR)?],
                &history.points[index(CAB_FLOOR)?],
            );
            let n = car.len();
            let mut s = String::with_capacity(n * 48);
            s.push_str("t_s,carriage_floor_m_s2,cab_floor_m_s2\n");
            for i in 0..n {
                s.push_str(&format!("{},{},{}\n", i as f64 * cfg.dt, car[i], cab[i]));
            }
            s
        }
        Format::Json => {
            let sum = RideSummary::new(&model, &cfg, &stats)?;
            output::json(&serde_json::json!({
                "road": class.to_string(),
                "speed_kmh": args.speed_kmh,
                "duration_s": args.duration,
                "dt_s": args.dt,
                "seed": args.seed,
                "carriage_floor": summary_json(&point(&sum, CARRIAGE_FLOOR)?),
                "cab_floor": summary_json(&point(&sum, CAB_FLOOR)?),
            }))
        }
        Format::Table => {
            let sum = RideSummary::new(&model, &cfg, &stats)?;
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
                ("carriage floor", point(&sum, CARRIAGE_FLOOR)?),
                ("cab floor", point(&sum, CAB_FLOOR)?),
            ] {
                t.row(vec![
                    name.into(),
                    output::num(o.rms_m_s2, 4),
                    output::num(o.rms_frequency_domain_m_s2, 4),
                    output::num(o.wk_rms_m_s2, 4),
                    output::num(o.wk_rms_frequency_domain_m_s2, 4),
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
