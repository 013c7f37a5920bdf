//! `covib simulate`: the ride of any system with road inputs and response points (the
//! embedded truck by default) on an ISO 8608 road (MODEL.md §4): every point's RMS vertical
//! acceleration in the time and frequency domain and its ISO 2631-1 `W_k` RMS.

use crate::output::{self, Format, Table};
use crate::progress::Progress;
use crate::system::SystemArgs;
use covib_road::{History, Observer, PointSummary, RideConfig, RideModel, RideSummary, RoadClass};

/// The JSON keys of the run itself: a response point gets a top-level key of its own only
/// if its name is none of these (it is always under `points`).
const RUN_KEYS: [&str; 7] = [
    "road",
    "speed_kmh",
    "duration_s",
    "dt_s",
    "seed",
    "system",
    "points",
];

/// Standard gravity, m/s²: a point that accelerates beyond it means the tyres would leave
/// the road, which the linear model lets pull instead.
const G: f64 = 9.80665;

/// Steps of a run that gets a progress bar rather than a spinner (200 s at 1 ms).
const BAR_STEPS: usize = 200_000;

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
    #[arg(long, default_value_t = covib_study::DEFAULT_SEED, value_parser = crate::args::seed)]
    seed: u64,
    #[command(flatten)]
    system: SystemArgs,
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

/// The progress bar's observer, with the history when CSV output needs it.
struct Watch<'a> {
    bar: &'a Progress,
    steps: u64,
    history: Option<History>,
}

impl Observer for Watch<'_> {
    fn step(&mut self, step: &covib_road::Step<'_>) {
        if let Some(h) = &mut self.history {
            h.step(step);
        }
    }

    fn progress(&mut self, fraction: f64) {
        self.bar.set((fraction * self.steps as f64) as u64);
    }
}

/// Runs `covib simulate`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    let class: RoadClass = args.road.parse()?;
    crate::limits::check_simulate(args.speed_kmh, args.duration, args.dt)?;
    let loaded = args.system.load()?;
    let model = RideModel::from_system(&loaded.model, &loaded.values)?;
    let cfg = RideConfig {
        duration: args.duration,
        dt: args.dt,
        seed: args.seed,
        ..RideConfig::kmh(class, args.speed_kmh)
    };
    cfg.validate()?;
    let steps = cfg.steps();
    let what = format!("simulating {} DOFs", model.ndof());
    let bar = if steps >= BAR_STEPS {
        Progress::counter(&what, steps as u64, "steps")
    } else {
        Progress::stage(&what)
    };
    // The time history is kept only for CSV output; the statistics stream.
    let mut watch = Watch {
        bar: &bar,
        steps: steps as u64,
        history: (args.format == Format::Csv).then(History::new),
    };
    let stats = covib_road::simulate_observed(&model, &cfg, &mut watch)?;
    let history = watch.history.take();
    bar.finish();
    for p in &stats.points {
        if p.peak > G {
            output::warn(&format!(
                "point `{}` reaches {:.3} m/s² of vertical acceleration, beyond g = {G} m/s²: \
                 the tyres would leave the road, which the linear model assumes they never do \
                 (its results past g are not the vehicle's)",
                p.name, p.peak
            ));
        }
    }
    let text = match (args.format, history) {
        (Format::Csv, Some(history)) => {
            let n = history.points.first().map_or(0, Vec::len);
            let mut s = String::with_capacity(n * (12 + 24 * model.points.len()));
            s.push_str("t_s");
            for p in &model.points {
                s.push_str(&format!(",{}_m_s2", p.name));
            }
            s.push('\n');
            for i in 0..n {
                s.push_str(&(i as f64 * cfg.dt).to_string());
                for h in &history.points {
                    s.push(',');
                    s.push_str(&h[i].to_string());
                }
                s.push('\n');
            }
            s
        }
        (Format::Json, _) => {
            let sum = RideSummary::new(&model, &cfg, &stats)?;
            let mut o = serde_json::json!({
                "road": class.to_string(),
                "speed_kmh": args.speed_kmh,
                "duration_s": args.duration,
                "dt_s": args.dt,
                "seed": args.seed,
                "system": { "name": loaded.model.name, "file": loaded.model.origin },
            });
            let mut points = serde_json::Map::new();
            for p in &sum.points {
                points.insert(p.name.clone(), summary_json(p));
                if !RUN_KEYS.contains(&p.name.as_str()) {
                    o[p.name.as_str()] = summary_json(p);
                }
            }
            o["points"] = serde_json::Value::Object(points);
            output::json(&o)
        }
        _ => {
            let sum = RideSummary::new(&model, &cfg, &stats)?;
            let mut t = Table::new(
                &[
                    "point",
                    "RMS m/s²",
                    "RMS (frequency domain) m/s²",
                    "W_k RMS m/s²",
                    "W_k RMS (frequency domain) m/s²",
                ],
                &[false, true, true, true, true],
            );
            for o in &sum.points {
                t.row(vec![
                    o.name.clone(),
                    covib_format::sig(o.rms_m_s2, 4),
                    covib_format::sig(o.rms_frequency_domain_m_s2, 4),
                    covib_format::sig(o.wk_rms_m_s2, 4),
                    covib_format::sig(o.wk_rms_frequency_domain_m_s2, 4),
                ]);
            }
            format!(
                "{}: road class {class}, {} km/h, {} s at dt = {} s, seed {} (statistics after {} s)\n\n{}",
                loaded.source(),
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
