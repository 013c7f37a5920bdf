//! Welch's averaged-periodogram estimate of a one-sided PSD.

use crate::error::{Result, RoadError};
use realfft::RealFftPlanner;
use std::f64::consts::PI;

/// A one-sided power spectral density on a uniform frequency grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Psd {
    /// Frequencies, `k·fs/nseg`, `k = 0..=nseg/2` (Hz, or cycles/m for profiles).
    pub frequency: Vec<f64>,
    /// One-sided density, signal unit² per frequency unit.
    pub density: Vec<f64>,
}

impl Psd {
    /// `∫ density` by the rectangle rule over the bins (≈ the variance).
    pub fn total_power(&self) -> f64 {
        if self.frequency.len() < 2 {
            return 0.0;
        }
        let df = self.frequency[1] - self.frequency[0];
        self.density.iter().sum::<f64>() * df
    }
}

/// Welch's method: segments of `nseg` samples with 50 % overlap, each with its mean
/// removed and a periodic Hann window `w_i = sin²(π i / nseg)`, averaged periodograms
/// scaled to a one-sided density `2|X_k|²/(fs Σ w_i²)` (`1×` at DC and Nyquist).
///
/// Errors: `fs` not finite and > 0; `nseg < 8` or `nseg` odd or longer than the signal.
pub fn welch(signal: &[f64], fs: f64, nseg: usize) -> Result<Psd> {
    if !(fs.is_finite() && fs > 0.0) {
        return Err(RoadError::InvalidSampleRate { value: fs });
    }
    let needed = nseg.max(8);
    if nseg < 8 || nseg % 2 == 1 || signal.len() < nseg {
        return Err(RoadError::SignalTooShort {
            what: "Welch PSD (segment length must be even and >= 8)",
            got: signal.len(),
            needed: needed + needed % 2,
        });
    }
    let window: Vec<f64> = (0..nseg)
        .map(|i| (PI * i as f64 / nseg as f64).sin().powi(2))
        .collect();
    let u: f64 = window.iter().map(|w| w * w).sum();
    let mut planner = RealFftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(nseg);
    let mut input = fft.make_input_vec();
    let mut spec = fft.make_output_vec();
    let mut scratch = fft.make_scratch_vec();
    let nbin = nseg / 2 + 1;
    let mut acc = vec![0.0; nbin];
    let step = nseg / 2;
    let mut count = 0usize;
    let mut start = 0;
    while start + nseg <= signal.len() {
        let seg = &signal[start..start + nseg];
        let mean = seg.iter().sum::<f64>() / nseg as f64;
        for ((x, s), w) in input.iter_mut().zip(seg).zip(&window) {
            *x = (s - mean) * w;
        }
        fft.process_with_scratch(&mut input, &mut spec, &mut scratch)
            .expect("buffer sizes come from the plan");
        for (a, z) in acc.iter_mut().zip(&spec) {
            *a += z.norm_sqr();
        }
        count += 1;
        start += step;
    }
    let scale = 1.0 / (fs * u * count as f64);
    let density = acc
        .iter()
        .enumerate()
        .map(|(k, a)| a * scale * if k == 0 || k == nbin - 1 { 1.0 } else { 2.0 })
        .collect();
    let frequency = (0..nbin).map(|k| k as f64 * fs / nseg as f64).collect();
    Ok(Psd { frequency, density })
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn white_noise_has_flat_density_and_right_power() {
        // Uniform noise on [-0.5, 0.5): variance 1/12, one-sided density 2σ²/fs.
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let fs = 100.0;
        let x: Vec<f64> = (0..200_000).map(|_| rng.random::<f64>() - 0.5).collect();
        let p = welch(&x, fs, 512).unwrap();
        let expected = 2.0 / 12.0 / fs;
        let interior = &p.density[5..250];
        let mean = interior.iter().sum::<f64>() / interior.len() as f64;
        assert!((mean / expected - 1.0).abs() < 0.02, "{mean} vs {expected}");
        // ~780 segments: each bin's relative std is about 1/sqrt(780 * 0.9) < 4 %.
        for d in interior {
            assert!((d / expected - 1.0).abs() < 0.2);
        }
        assert!((p.total_power() * 12.0 - 1.0).abs() < 0.02);
    }

    #[test]
    fn sine_power_lands_at_its_frequency() {
        let fs = 64.0;
        let f0 = 8.0; // on the bin grid for nseg = 256
        let x: Vec<f64> = (0..8192)
            .map(|i| 3.0 * (std::f64::consts::TAU * f0 * i as f64 / fs).sin())
            .collect();
        let p = welch(&x, fs, 256).unwrap();
        let k = (f0 / (fs / 256.0)) as usize;
        // Power A²/2 = 4.5, spread by the Hann window over bins k-1..k+1.
        let near: f64 = p.density[k - 1..=k + 1].iter().sum::<f64>() * fs / 256.0;
        assert!((near - 4.5).abs() < 1e-9, "{near}");
        assert!((p.total_power() - 4.5).abs() < 1e-9);
    }

    #[test]
    fn bad_arguments_are_errors() {
        let x = vec![0.0; 100];
        assert!(matches!(
            welch(&x, 0.0, 16),
            Err(RoadError::InvalidSampleRate { .. })
        ));
        assert!(matches!(
            welch(&x, f64::NAN, 16),
            Err(RoadError::InvalidSampleRate { .. })
        ));
        assert!(matches!(
            welch(&x, 1.0, 200),
            Err(RoadError::SignalTooShort { .. })
        ));
        assert!(matches!(
            welch(&x, 1.0, 15),
            Err(RoadError::SignalTooShort { .. })
        ));
        assert!(matches!(
            welch(&x, 1.0, 4),
            Err(RoadError::SignalTooShort { .. })
        ));
    }
}
