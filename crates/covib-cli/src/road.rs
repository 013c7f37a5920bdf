//! `covib road`: an ISO 8608 two-track road profile (harmonic superposition, MODEL.md §4).

use crate::output::{self, Format};
use covib_road::{RoadClass, RoadSpec};

/// Arguments of `covib road`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// ISO 8608 road class, A (best) to H.
    #[arg(long, value_name = "A..H", value_parser = crate::args::road_class)]
    class: String,
    /// Profile length, m.
    #[arg(long, value_name = "M", default_value_t = 1000.0, value_parser = crate::limits::road_length())]
    length: f64,
    /// Sample spacing, m (at most 1/(4·n_hi) = 0.088 m for the default band).
    #[arg(long, value_name = "M", default_value_t = 0.05, value_parser = crate::limits::road_dx())]
    dx: f64,
    /// Seed of the random phases (ChaCha20).
    #[arg(long, default_value_t = covib_study::DEFAULT_SEED, value_parser = crate::args::seed)]
    seed: u64,
    /// Output format: csv (header x_m,left_m,right_m) or json.
    #[arg(long, value_parser = output::formats(&[Format::Csv, Format::Json]), default_value = "csv")]
    format: Format,
}

/// Runs `covib road`.
pub fn run(args: &Args) -> anyhow::Result<()> {
    crate::limits::check_road(args.length, args.dx)?;
    let class: RoadClass = args.class.parse()?;
    let road = RoadSpec::new(class, args.length)
        .with_seed(args.seed)
        .build()?;
    let p = road.profile(args.dx)?;
    let text = if args.format == Format::Json {
        let x: Vec<f64> = (0..p.len()).map(|m| p.x(m)).collect();
        let s = road.spectrum();
        output::json(&serde_json::json!({
            "class": class.to_string(),
            "length_m": args.length,
            "dx_m": args.dx,
            "seed": args.seed,
            "g_d_n0_m3": s.g_d_n0,
            "n0_cycles_per_m": covib_road::N0,
            "waviness": s.waviness,
            "n_lo_cycles_per_m": s.n_lo,
            "n_hi_cycles_per_m": s.n_hi,
            "components": road.component_count(),
            "x_m": x,
            "left_m": p.left,
            "right_m": p.right,
        }))
    } else {
        let mut s = String::with_capacity(p.len() * 48);
        s.push_str("x_m,left_m,right_m\n");
        for m in 0..p.len() {
            s.push_str(&format!("{},{},{}\n", p.x(m), p.left[m], p.right[m]));
        }
        s
    };
    output::emit(&text)
}
