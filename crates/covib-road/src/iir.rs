//! A recursive (IIR) realization of an ISO 2631-1 Annex A weighting, for streaming use.
//!
//! Each of the four analog sections of [`Weighting`] (band-limiting high pass and low
//! pass, a-v transition, upward step) is a ratio of quadratics in `s`,
//! `H_i(s) = (n2 s² + n1 s + n0)/(d2 s² + d1 s + d0)`, discretized by the bilinear
//! transform with pre-warping at the frequency `ω_w,i`:
//!
//! ```text
//! s = κ_i (1 − z⁻¹)/(1 + z⁻¹),   κ_i = ω_w,i / tan(ω_w,i h/2)
//! ```
//!
//! so that the digital section at `ω` equals the analog one at
//! `ω'_i = κ_i tan(ωh/2)`, exactly at `ω = ω_w,i`. Choice: `ω_w,i` is the section's own
//! corner (`f1`, `f2`, `f4`, `f6`), or `fs/10` if the corner is higher (the step rule of a
//! ride run, `h ≤ 1/(10·v·n_hi)`, keeps the road's excitation below `fs/10`; a corner
//! near or above Nyquist cannot be matched). For `ω, ω_w ≤ 2π·fs/10` the frequency
//! error is `|ω'/ω − 1| ≈ |(ωh)² − (ω_w h)²|/12 ≤ 3.3 %`, and at the default 1 ms step
//! under 0.1 % below 16 Hz. The sections run in series, each in direct form II
//! transposed; nothing is allocated per sample.

use crate::error::{Result, RoadError};
use crate::weighting::Weighting;
use num_complex::Complex64;
use std::f64::consts::{FRAC_1_SQRT_2, TAU};

/// One second-order section `y = (b0 + b1 z⁻¹ + b2 z⁻²)/(1 + a1 z⁻¹ + a2 z⁻²) x`, direct
/// form II transposed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Biquad {
    b: [f64; 3],
    a: [f64; 2],
    s: [f64; 2],
}

impl Biquad {
    /// The bilinear transform (pre-warped at `ww` rad/s, step `h`) of
    /// `(n[0] s² + n[1] s + n[2]) / (d[0] s² + d[1] s + d[2])`.
    fn bilinear(n: [f64; 3], d: [f64; 3], ww: f64, h: f64) -> Self {
        let k = ww / (0.5 * ww * h).tan();
        let k2 = k * k;
        let z = |c: [f64; 3]| {
            [
                c[0] * k2 + c[1] * k + c[2],
                2.0 * (c[2] - c[0] * k2),
                c[0] * k2 - c[1] * k + c[2],
            ]
        };
        let (bn, an) = (z(n), z(d));
        let a0 = an[0];
        Biquad {
            b: [bn[0] / a0, bn[1] / a0, bn[2] / a0],
            a: [an[1] / a0, an[2] / a0],
            s: [0.0; 2],
        }
    }

    #[inline(always)]
    fn process(&mut self, x: f64) -> f64 {
        let y = self.b[0] * x + self.s[0];
        self.s[0] = self.b[1] * x - self.a[0] * y + self.s[1];
        self.s[1] = self.b[2] * x - self.a[1] * y;
        y
    }

    /// The section's response at `e^{iωh}`.
    fn response(&self, wh: f64) -> Complex64 {
        let z1 = Complex64::from_polar(1.0, -wh);
        let z2 = z1 * z1;
        (self.b[0] + self.b[1] * z1 + self.b[2] * z2) / (1.0 + self.a[0] * z1 + self.a[1] * z2)
    }
}

/// A weighting filter running sample by sample at a fixed rate (see the module docs):
/// four biquads in series, starting at rest.
#[derive(Debug, Clone, PartialEq)]
pub struct DigitalWeighting {
    sections: [Biquad; 4],
    h: f64,
}

impl Weighting {
    /// The recursive realization of this weighting at sampling rate `fs` (bilinear
    /// transform, each section pre-warped at its corner or at `fs/10`, whichever is
    /// lower).
    ///
    /// Errors: `fs` not finite and > 0.
    pub fn digital(&self, fs: f64) -> Result<DigitalWeighting> {
        if !(fs.is_finite() && fs > 0.0) {
            return Err(RoadError::InvalidSampleRate { value: fs });
        }
        let h = 1.0 / fs;
        let warp = |f: f64| TAU * f.min(0.1 * fs);
        let q = FRAC_1_SQRT_2;
        let [w1, w2, w3, w4, w5, w6] = self.angular_frequencies();
        // High pass s²/(s² + s ω1/Q + ω1²); low pass ω2²/(s² + s ω2/Q + ω2²);
        // a-v transition (1 + s/ω3)/(1 + s/(Q4 ω4) + s²/ω4²), numerator and denominator
        // times ω4²; upward step (s² + s ω5/Q5 + ω5²)/(s² + s ω6/Q6 + ω6²).
        let sections = [
            Biquad::bilinear([1.0, 0.0, 0.0], [1.0, w1 / q, w1 * w1], warp(self.f1), h),
            Biquad::bilinear(
                [0.0, 0.0, w2 * w2],
                [1.0, w2 / q, w2 * w2],
                warp(self.f2),
                h,
            ),
            Biquad::bilinear(
                [0.0, w4 * w4 / w3, w4 * w4],
                [1.0, w4 / self.q4, w4 * w4],
                warp(self.f4),
                h,
            ),
            Biquad::bilinear(
                [1.0, w5 / self.q5, w5 * w5],
                [1.0, w6 / self.q6, w6 * w6],
                warp(self.f6),
                h,
            ),
        ];
        Ok(DigitalWeighting { sections, h })
    }
}

impl DigitalWeighting {
    /// Filters one sample.
    #[inline]
    pub fn filter(&mut self, x: f64) -> f64 {
        self.sections.iter_mut().fold(x, |y, s| s.process(y))
    }

    /// Returns the filter to rest (zero state).
    pub fn reset(&mut self) {
        for s in &mut self.sections {
            s.s = [0.0; 2];
        }
    }

    /// The sampling interval `h`, s.
    pub fn step(&self) -> f64 {
        self.h
    }

    /// The digital filter's frequency response at `f` Hz, `H(e^{i2πfh})`.
    pub fn response(&self, f: f64) -> Complex64 {
        let wh = TAU * f * self.h;
        self.sections
            .iter()
            .fold(Complex64::new(1.0, 0.0), |acc, s| acc * s.response(wh))
    }
}
