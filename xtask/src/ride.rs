//! Paper Fig 4 and row T1 (§4.1): the vertical acceleration at the carriage floor centre
//! on an ISO 8608 class B road at 40-80 km/h, from the Newmark-β time history of the
//! 15-DOF ride model and from the frequency-domain formula (MODEL.md §4).

use anyhow::{Context, Result};
use covib_road::{
    Output, RideConfig, RideSummary, RoadClass, TruckModel, simulate, track_response,
};
use covib_vehicle::Params;
use rayon::prelude::*;

use crate::Settings;
use crate::plot::{self, Marker, Panel, Scale, Series};
use crate::verdict::{Part, Row};
use covib_format::csv::{Cell, Csv};
use covib_format::{sig, stable_sig};

/// Fig 4's files, row T1 and a summary paragraph for the report.
pub struct RideOut {
    /// Generated files.
    pub files: Vec<(String, String)>,
    /// Row T1.
    pub row: Row,
    /// What was run.
    pub summary: String,
}

/// The paper's speeds, km/h.
pub const SPEEDS_KMH: [f64; 5] = [40.0, 50.0, 60.0, 70.0, 80.0];
/// Relative agreement of the time- and frequency-domain RMS that counts as agreeing.
pub const AGREEMENT: f64 = 0.10;
/// Welch segment length (samples): 8.192 s at 1 ms, 0.12 Hz resolution.
const NSEG: usize = 8192;
/// Frequency range of the PSD plot and CSV, Hz.
const F_PLOT: (f64, f64) = (0.3, 40.0);

struct SpeedResult {
    kmh: f64,
    summary: RideSummary,
    /// Welch PSD of the carriage floor `(f, S)` within [`F_PLOT`] and the excited band.
    welch: Vec<(f64, f64)>,
    /// Frequency-domain `S_a(f)` of the carriage floor within the excited band.
    model: Vec<(f64, f64)>,
}

fn one_speed(model: &TruckModel, kmh: f64, s: &Settings) -> Result<SpeedResult> {
    let mut cfg = RideConfig::kmh(RoadClass::B, kmh);
    cfg.seed = s.road_seed;
    cfg.duration = cfg.settling + s.ride_duration_s;
    let resp = simulate(model, &cfg).with_context(|| format!("ride at {kmh} km/h"))?;
    let summary = RideSummary::new(model, &cfg, &resp)?;
    let psd = resp.psd(Output::CarriageFloor, NSEG)?;
    // The road excites v·n_lo ≤ f ≤ v·n_hi only; outside, the estimate is leakage.
    let v = cfg.speed;
    let (lo, hi) = (
        (v * cfg.spectrum.n_lo).max(F_PLOT.0),
        (v * cfg.spectrum.n_hi).min(F_PLOT.1),
    );
    let welch = psd
        .frequency
        .iter()
        .zip(&psd.density)
        .filter(|(f, _)| (lo..=hi).contains(*f))
        .map(|(&f, &d)| (f, d))
        .collect();
    // S_a(f) = Σ_tracks |H_track(f)|² G_d(f/v)/v (MODEL.md §4), on a log grid.
    let n = 200;
    let mut curve = Vec::with_capacity(n + 1);
    for i in 0..=n {
        let f = lo * (hi / lo).powf(i as f64 / n as f64);
        let h = track_response(model, v, f)?;
        let g = cfg.spectrum.g_d(f / v) / v;
        curve.push((f, (h[0][0].norm_sqr() + h[0][1].norm_sqr()) * g));
    }
    Ok(SpeedResult {
        kmh,
        summary,
        welch,
        model: curve,
    })
}

/// Runs the five speeds (in parallel, collected in speed order).
pub fn run(base: &Params, s: &Settings) -> Result<RideOut> {
    let model = TruckModel::from_params(base);
    let results = SPEEDS_KMH
        .par_iter()
        .map(|&kmh| one_speed(&model, kmh, s))
        .collect::<Result<Vec<_>>>()?;

    let mut rms = Csv::new(&[
        "speed_kmh",
        "rms_time_domain_m_s2",
        "rms_frequency_domain_m_s2",
        "wk_rms_time_domain_m_s2",
        "wk_rms_frequency_domain_m_s2",
        "cab_rms_time_domain_m_s2",
        "cab_rms_frequency_domain_m_s2",
    ]);
    let mut psd = Csv::new(&["speed_kmh", "method", "frequency_hz", "psd_m2_s4_per_hz"]);
    let mut a = Panel::new(
        "(a) RMS acceleration, carriage floor centre",
        "speed (km/h)",
        "RMS vertical acceleration (m/s²)",
    );
    let mut b = Panel::new(
        "(b) PSD of the carriage floor acceleration",
        "frequency (Hz)",
        "PSD ((m/s²)²/Hz)",
    );
    b.x_scale = Scale::Log;
    b.y_scale = Scale::Log;
    a.x_range = Some((37.0, 83.0));
    let mut parts = Vec::new();
    let mut series = [vec![], vec![], vec![], vec![]];
    for (i, r) in results.iter().enumerate() {
        let c = r.summary.carriage_floor;
        let cab = r.summary.cab_floor;
        rms.row(&[
            Cell::Num(r.kmh),
            Cell::Text(&stable_sig(c.rms_m_s2, 8)),
            Cell::Text(&stable_sig(c.rms_frequency_domain_m_s2, 8)),
            Cell::Text(&stable_sig(c.wk_rms_m_s2, 8)),
            Cell::Text(&stable_sig(c.wk_rms_frequency_domain_m_s2, 8)),
            Cell::Text(&stable_sig(cab.rms_m_s2, 8)),
            Cell::Text(&stable_sig(cab.rms_frequency_domain_m_s2, 8)),
        ]);
        for &(f, d) in &r.welch {
            psd.row(&[
                Cell::Num(r.kmh),
                Cell::Text("welch_newmark"),
                Cell::Num(f),
                Cell::Text(&stable_sig(d, 8)),
            ]);
        }
        for &(f, d) in &r.model {
            psd.row(&[
                Cell::Num(r.kmh),
                Cell::Text("frequency_domain"),
                Cell::Text(&stable_sig(f, 8)),
                Cell::Text(&stable_sig(d, 8)),
            ]);
        }
        series[0].push((r.kmh, c.rms_m_s2));
        series[1].push((r.kmh, c.rms_frequency_domain_m_s2));
        series[2].push((r.kmh, c.wk_rms_m_s2));
        series[3].push((r.kmh, c.wk_rms_frequency_domain_m_s2));
        let rel = c.rms_m_s2 / c.rms_frequency_domain_m_s2 - 1.0;
        parts.push(Part::holds(
            format!(
                "{} km/h: {} m/s² (Newmark) vs {} m/s² (frequency domain), {}",
                r.kmh,
                sig(c.rms_m_s2, 3),
                sig(c.rms_frequency_domain_m_s2, 3),
                covib_format::pct(100.0 * rel, 2)
            ),
            rel.abs() <= AGREEMENT,
        ));
        let mut w = Series::line(format!("{} km/h", r.kmh), r.welch.clone(), i);
        w.marker = Marker::None;
        w.faint = true;
        b.series.push(w);
    }
    // The smooth frequency-domain curves on top of the noisy Welch estimates.
    for (i, r) in results.iter().enumerate() {
        let mut m = Series::line("", r.model.clone(), i);
        m.marker = Marker::None;
        m.dashed = true;
        b.series.push(m);
    }
    let labels = [
        "RMS, Newmark time history",
        "RMS, frequency domain",
        "W_k-weighted RMS, Newmark",
        "W_k-weighted RMS, frequency domain",
    ];
    for (k, (label, pts)) in labels.iter().zip(series).enumerate() {
        let mut sr = Series::line(*label, pts, [5, 7][k % 2]);
        sr.marker = if k % 2 == 0 {
            Marker::Circle
        } else {
            Marker::Cross
        };
        sr.dashed = k >= 2;
        a.series.push(sr);
    }
    // A legend key for the dashed frequency-domain PSD lines.
    let mut key = Series::line("dashed: frequency-domain S_a(f)", vec![], 5);
    key.marker = Marker::None;
    key.dashed = true;
    b.series.push(key);
    let svg = plot::line_figure(
        "Paper Fig 4: carriage floor acceleration on an ISO 8608 class B road",
        &[a, b],
        1,
        2,
    )?;

    let row = Row::from_parts(
        "T1",
        "4",
        "carriage floor centre vertical acceleration, B-class road, 40-80 km/h, Newmark-β over \
         an ISO 8608 harmonic-superposition road, agrees with a road test",
        &parts,
        &format!(
            "Agreement read as time- and frequency-domain RMS within {} % at every speed; the \
             verdict covers that and the computed curve only. The comparison with the road \
             test is *not reproducible*: the measurements are not published. The ride \
             model's axle, tyre and tandem values are assumed (MODEL.md §4).",
            100.0 * AGREEMENT
        ),
    );
    let summary = format!(
        "Fig 4: the 15-DOF ride model (covib-road) on an ISO 8608 class B road (G_d(n0) = 64e-6 \
         m³, 0.011-2.83 cycles/m, independent left and right tracks, road seed {}), Newmark-β \
         (β = 1/4, γ = 1/2, 1 ms steps), {} s after 5 s settling at each speed; PSD by Welch \
         (Hann, {} samples per segment, 50 % overlap) against the frequency-domain S_a(f). \
         Files: [fig04.svg](figures/fig04.svg), [fig04.csv](figures/fig04.csv), \
         [fig04_psd.csv](figures/fig04_psd.csv).\n\n",
        s.road_seed, s.ride_duration_s, NSEG
    );
    Ok(RideOut {
        files: vec![
            ("fig04.csv".into(), rms.finish()),
            ("fig04_psd.csv".into(), psd.finish()),
            ("fig04.svg".into(), svg),
        ],
        row,
        summary,
    })
}
