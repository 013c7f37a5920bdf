//! ISO 2631-1:1997 frequency weighting `W_k` (vertical whole-body vibration, Annex A).

use crate::error::{Result, RoadError};
use num_complex::Complex64;
use realfft::RealFftPlanner;
use std::f64::consts::TAU;

/// The parameters of an ISO 2631-1:1997 Annex A weighting: band limiting (high pass `f1`,
/// low pass `f2`, Butterworth `Q = 1/√2`), acceleration-velocity transition
/// `H_t = (1 + s/ω3)/(1 + s/(Q4 ω4) + s²/ω4²)` and upward step
/// `H_s = (s² + s ω5/Q5 + ω5²)/(s² + s ω6/Q6 + ω6²)`, all with `s = i2πf`, `ω = 2πf_i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Weighting {
    /// High-pass corner, Hz.
    pub f1: f64,
    /// Low-pass corner, Hz.
    pub f2: f64,
    /// a-v transition numerator corner, Hz.
    pub f3: f64,
    /// a-v transition denominator corner, Hz.
    pub f4: f64,
    /// a-v transition quality factor.
    pub q4: f64,
    /// Upward step numerator corner, Hz.
    pub f5: f64,
    /// Upward step numerator quality factor.
    pub q5: f64,
    /// Upward step denominator corner, Hz.
    pub f6: f64,
    /// Upward step denominator quality factor.
    pub q6: f64,
}

/// `W_k` of ISO 2631-1:1997 Table A.2: `f1 = 0.4, f2 = 100, f3 = f4 = 12.5 Hz, Q4 = 0.63,
/// f5 = 2.37 Hz, Q5 = 0.91, f6 = 3.35 Hz, Q6 = 0.91`.
pub const W_K: Weighting = Weighting {
    f1: 0.4,
    f2: 100.0,
    f3: 12.5,
    f4: 12.5,
    q4: 0.63,
    f5: 2.37,
    q5: 0.91,
    f6: 3.35,
    q6: 0.91,
};

impl Weighting {
    /// `2π f_i`, `i = 1..6`: the corner frequencies in rad/s.
    pub fn angular_frequencies(&self) -> [f64; 6] {
        [self.f1, self.f2, self.f3, self.f4, self.f5, self.f6].map(|f| TAU * f)
    }

    /// The complex response `H_h H_l H_t H_s` at `f` Hz.
    pub fn response(&self, f: f64) -> Complex64 {
        let s = Complex64::new(0.0, TAU * f);
        let q12 = std::f64::consts::FRAC_1_SQRT_2;
        let [w1, w2, w3, w4, w5, w6] = self.angular_frequencies();
        let hh = s * s / (s * s + s * (w1 / q12) + w1 * w1);
        let hl = w2 * w2 / (s * s + s * (w2 / q12) + w2 * w2);
        let ht = (1.0 + s / w3) / (1.0 + s / (self.q4 * w4) + s * s / (w4 * w4));
        let hs = (s * s + s * (w5 / self.q5) + w5 * w5) / (s * s + s * (w6 / self.q6) + w6 * w6);
        hh * hl * ht * hs
    }

    /// `|W(f)|`.
    pub fn magnitude(&self, f: f64) -> f64 {
        self.response(f).norm()
    }

    /// The weighted RMS of a sampled signal, the weighting applied in the frequency domain:
    /// `a_w² = (1/N²) Σ_k c_k |X_k|² |W(f_k)|²` over the real-FFT bins (`c_k = 2` except
    /// at DC and Nyquist), i.e. Parseval for the circularly filtered record.
    pub fn weighted_rms(&self, signal: &[f64], fs: f64) -> Result<f64> {
        if !(fs.is_finite() && fs > 0.0) {
            return Err(RoadError::InvalidSampleRate { value: fs });
        }
        let n = signal.len();
        if n < 2 {
            return Err(RoadError::SignalTooShort {
                what: "weighted RMS",
                got: n,
                needed: 2,
            });
        }
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(n);
        let mut input = signal.to_vec();
        let mut spec = fft.make_output_vec();
        fft.process(&mut input, &mut spec)
            .expect("buffer sizes come from the plan");
        let nbin = spec.len();
        let mut sum = 0.0;
        for (k, z) in spec.iter().enumerate() {
            let c = if k == 0 || (n.is_multiple_of(2) && k == nbin - 1) {
                1.0
            } else {
                2.0
            };
            let w = self.magnitude(k as f64 * fs / n as f64);
            sum += c * z.norm_sqr() * w * w;
        }
        Ok((sum / (n as f64 * n as f64)).sqrt())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wk_matches_iso2631_table3() {
        // ISO 2631-1:1997 Table 3, column W_k (factor × 1000), at one-third-octave
        // frequencies 0.1-100 Hz (parameters of Table A.2, repeated in ISO 8041 Table 3.1). The standard tabulates rounded values; agreement within 1 %
        // (or 0.5 units of the factor × 1000 where the value is small).
        let table = [
            (0.1, 31.2),
            (0.2, 121.0),
            (0.5, 418.0),
            (1.0, 482.0),
            (1.6, 494.0),
            (2.0, 531.0),
            (3.15, 804.0),
            (4.0, 967.0),
            (5.0, 1039.0),
            (6.3, 1054.0),
            (8.0, 1036.0),
            (10.0, 988.0),
            (16.0, 768.0),
            (31.5, 405.0),
            (63.0, 186.0),
            (100.0, 88.7),
        ];
        for (f, t) in table {
            let w = W_K.magnitude(f) * 1000.0;
            assert!(
                (w - t).abs() <= (0.01 * t).max(0.5),
                "f = {f}: {w} vs table {t}"
            );
        }
    }

    #[test]
    fn weighted_rms_of_a_sine() {
        // A sine on the FFT grid: a_w = A |W(f)| / √2 exactly.
        let fs = 1000.0;
        let n = 10_000;
        for f in [1.0, 4.0, 12.5] {
            let x: Vec<f64> = (0..n)
                .map(|i| 2.0 * (TAU * f * i as f64 / fs).sin())
                .collect();
            let r = W_K.weighted_rms(&x, fs).unwrap();
            let e = 2.0 * W_K.magnitude(f) / 2f64.sqrt();
            assert!((r / e - 1.0).abs() < 1e-10, "{f}: {r} vs {e}");
        }
    }

    #[test]
    fn bad_arguments_are_errors() {
        assert!(matches!(
            W_K.weighted_rms(&[1.0, 2.0], -1.0),
            Err(RoadError::InvalidSampleRate { .. })
        ));
        assert!(matches!(
            W_K.weighted_rms(&[1.0], 1.0),
            Err(RoadError::SignalTooShort { .. })
        ));
    }
}
