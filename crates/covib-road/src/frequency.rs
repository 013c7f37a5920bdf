//! The ride response in the frequency domain (MODEL.md §4): transfer functions from each
//! track's road to each response point, and the RMS by quadrature of the PSD.

use crate::config::RideConfig;
use crate::error::{Result, RoadError};
use crate::model::RideModel;
use crate::road::Track;
use crate::weighting::W_K;
use nalgebra::DMatrix;
use num_complex::Complex64;
use std::f64::consts::TAU;

/// Number of intervals of the frequency-domain quadrature (composite Simpson in `ln f`).
pub const FD_INTERVALS: usize = 4096;

/// Response-point acceleration per unit road height on each track at `f` Hz:
///
/// ```text
/// H_p,track(f) = −ω² row_p (K − ω²M + iωC)⁻¹ Σ_{j on track} (s_j + iω d_j) e^{−iωτ_j}
/// ```
///
/// with `τ_j` the input's delay at speed `v`; `[left, right]` per response point (the
/// model's order). A track without inputs gives 0.
///
/// Errors: the model's checks; `v` not finite and > 0; a singular dynamic stiffness.
pub fn point_response(model: &RideModel, v: f64, f: f64) -> Result<Vec<[Complex64; 2]>> {
    model.validate()?;
    if !(v.is_finite() && v > 0.0) {
        return Err(RoadError::InvalidSpeed { value: v });
    }
    Receptance::new(model, v).at(f)
}

/// The per-frequency solve with its delays computed once.
struct Receptance<'a> {
    model: &'a RideModel,
    delays: Vec<f64>,
}

impl<'a> Receptance<'a> {
    fn new(model: &'a RideModel, v: f64) -> Self {
        let delays = (0..model.inputs.len()).map(|j| model.delay(j, v)).collect();
        Receptance { model, delays }
    }

    fn at(&self, f: f64) -> Result<Vec<[Complex64; 2]>> {
        let m = self.model;
        let n = m.ndof();
        let w = TAU * f;
        let a = DMatrix::from_fn(n, n, |i, j| {
            Complex64::new(m.k[(i, j)] - m.m[(i, j)] * (w * w), 0.0)
                + Complex64::new(m.c[(i, j)], 0.0) * Complex64::new(0.0, w)
        });
        let mut rhs = DMatrix::<Complex64>::zeros(n, 2);
        for (r, tau) in m.inputs.iter().zip(&self.delays) {
            let col = match r.track {
                Track::Left => 0,
                Track::Right => 1,
            };
            let e = Complex64::from_polar(1.0, -w * tau);
            for i in 0..n {
                rhs[(i, col)] += Complex64::new(r.stiffness[i], w * r.damping[i]) * e;
            }
        }
        let x = a.lu().solve(&rhs).ok_or(RoadError::Singular {
            what: "the dynamic stiffness K − ω²M + iωC",
        })?;
        Ok(m.points
            .iter()
            .map(|p| {
                let mut h = [Complex64::new(0.0, 0.0); 2];
                for (t, ht) in h.iter_mut().enumerate() {
                    let mut s = Complex64::new(0.0, 0.0);
                    for i in 0..n {
                        if p.row[i] != 0.0 {
                            s += x[(i, t)] * p.row[i];
                        }
                    }
                    *ht = s * (-w * w);
                }
                h
            })
            .collect())
    }
}

/// Frequency-domain statistics of one response point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyDomainRms {
    /// `sqrt(∫ S_a df)`, m/s².
    pub rms: f64,
    /// `sqrt(∫ S_a |W_k|² df)`, m/s².
    pub wk_rms: f64,
}

/// The RMS of every response point from the frequency domain (MODEL.md §4):
/// `S_a(f) = Σ_tracks |H_p,track(f)|² G_d(f/v)/v` (independent tracks), integrated over
/// `v·n_lo ≤ f ≤ v·n_hi` by composite Simpson in `ln f` with [`FD_INTERVALS`] intervals.
///
/// Errors: the model's checks; a bad band or speed; a singular dynamic stiffness.
pub fn frequency_domain_rms(
    model: &RideModel,
    cfg: &RideConfig,
) -> Result<Vec<FrequencyDomainRms>> {
    model.validate()?;
    cfg.spectrum.validate()?;
    if !(cfg.speed.is_finite() && cfg.speed > 0.0) {
        return Err(RoadError::InvalidSpeed { value: cfg.speed });
    }
    let v = cfg.speed;
    let rec = Receptance::new(model, v);
    let (a, b) = ((v * cfg.spectrum.n_lo).ln(), (v * cfg.spectrum.n_hi).ln());
    let h = (b - a) / FD_INTERVALS as f64;
    let mut acc = vec![[0.0; 2]; model.points.len()];
    for i in 0..=FD_INTERVALS {
        let f = if i == FD_INTERVALS {
            v * cfg.spectrum.n_hi
        } else {
            (a + i as f64 * h).exp()
        };
        let wgt = if i == 0 || i == FD_INTERVALS {
            1.0
        } else if i % 2 == 1 {
            4.0
        } else {
            2.0
        };
        let n = (f / v).clamp(cfg.spectrum.n_lo, cfg.spectrum.n_hi);
        let g = cfg.spectrum.g_d(n) / v;
        let resp = rec.at(f)?;
        let wk2 = W_K.magnitude(f).powi(2);
        for (acc, r) in acc.iter_mut().zip(&resp) {
            let s = (r[0].norm_sqr() + r[1].norm_sqr()) * g * f * wgt; // d f = f d(ln f)
            acc[0] += s;
            acc[1] += s * wk2;
        }
    }
    let fin = |x: f64| (x * h / 3.0).sqrt();
    Ok(acc
        .iter()
        .map(|a| FrequencyDomainRms {
            rms: fin(a[0]),
            wk_rms: fin(a[1]),
        })
        .collect())
}
