//! Fig 15's response surface: the trained network's λ outputs over the normalized
//! (γ_cab, γ_car) plane, with the study's samples normalized the same way.

use anyhow::Result;
use covib_doe::TrainedNet;
use covib_vehicle::TruckCoefficients;

/// Grid points per axis of the Fig 15 surfaces.
const GRID: usize = 31;

/// Every `SAMPLE_STEP`-th sample is overlaid on Fig 15.
pub const SAMPLE_STEP: usize = 20;

/// Normalized grid and network outputs for Fig 15.
pub struct Surface {
    /// `(t_cab, t_car, λ_cab scaled, λ_car scaled)` per grid point, row-major in `t_car`.
    pub grid: Vec<[f64; 4]>,
    /// Overlaid samples (every [`SAMPLE_STEP`]-th), normalized:
    /// `(t_cab, t_car, λ_cab, λ_car)`.
    pub samples: Vec<[f64; 4]>,
    /// Every sample, normalized likewise.
    pub all: Vec<[f64; 4]>,
    /// Grid maxima `(t_cab, t_car)` of the two outputs.
    pub peak: [(f64, f64); 2],
}

/// The smallest and largest of `v`.
pub fn minmax(v: impl Iterator<Item = f64>) -> (f64, f64) {
    v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    })
}

/// The network's surface on a `GRID × GRID` grid over the samples' γ ranges, every output
/// scaled to `[0, 1]` by the samples' range, and the samples themselves.
pub fn surface(y: &[TruckCoefficients], net: &TrainedNet) -> Result<Surface> {
    let gc = minmax(y.iter().map(|c| c.gamma_cab));
    let gr = minmax(y.iter().map(|c| c.gamma_car));
    let lc = minmax(y.iter().map(|c| c.lambda_cab));
    let lr = minmax(y.iter().map(|c| c.lambda_car));
    let n = |v: f64, r: (f64, f64)| (v - r.0) / (r.1 - r.0);
    let mut grid = Vec::with_capacity(GRID * GRID);
    let mut best = [(f64::NEG_INFINITY, 0.0, 0.0); 2];
    for j in 0..GRID {
        for i in 0..GRID {
            let (tc, tr) = (i as f64 / (GRID - 1) as f64, j as f64 / (GRID - 1) as f64);
            let p = net.predict(&[gc.0 + tc * (gc.1 - gc.0), gr.0 + tr * (gr.1 - gr.0)])?;
            let (a, b) = (n(p[0], lc), n(p[1], lr));
            for (k, v) in [a, b].into_iter().enumerate() {
                if v > best[k].0 {
                    best[k] = (v, tc, tr);
                }
            }
            grid.push([tc, tr, a, b]);
        }
    }
    let all: Vec<[f64; 4]> = y
        .iter()
        .map(|c| {
            [
                n(c.gamma_cab, gc),
                n(c.gamma_car, gr),
                n(c.lambda_cab, lc),
                n(c.lambda_car, lr),
            ]
        })
        .collect();
    let samples = all.iter().step_by(SAMPLE_STEP).copied().collect();
    Ok(Surface {
        grid,
        samples,
        all,
        peak: [(best[0].1, best[0].2), (best[1].1, best[1].2)],
    })
}
