//! Welch's averaged-periodogram estimate of a one-sided PSD.

use crate::error::{Result, RoadError};
use realfft::num_complex::Complex;
use realfft::{RealFftPlanner, RealToComplex};
use std::f64::consts::PI;
use std::sync::Arc;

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
    check(fs, nseg, signal.len())?;
    let mut core = Core::new(nseg);
    let step = nseg / 2;
    let mut start = 0;
    while start + nseg <= signal.len() {
        core.segment(&signal[start..start + nseg]);
        start += step;
    }
    Ok(core.density(fs))
}

fn check(fs: f64, nseg: usize, len: usize) -> Result<()> {
    if !(fs.is_finite() && fs > 0.0) {
        return Err(RoadError::InvalidSampleRate { value: fs });
    }
    let needed = nseg.max(8);
    if nseg < 8 || nseg % 2 == 1 || len < nseg {
        return Err(RoadError::SignalTooShort {
            what: "Welch PSD (segment length must be even and >= 8)",
            got: len,
            needed: needed + needed % 2,
        });
    }
    Ok(())
}

/// The shared part of [`welch`] and [`Welch`]: one segment's periodogram into the sum.
struct Core {
    window: Vec<f64>,
    fft: Arc<dyn RealToComplex<f64>>,
    input: Vec<f64>,
    spec: Vec<Complex<f64>>,
    scratch: Vec<Complex<f64>>,
    acc: Vec<f64>,
    count: usize,
}

impl Core {
    fn new(nseg: usize) -> Self {
        let window: Vec<f64> = (0..nseg)
            .map(|i| (PI * i as f64 / nseg as f64).sin().powi(2))
            .collect();
        let mut planner = RealFftPlanner::<f64>::new();
        let fft = planner.plan_fft_forward(nseg);
        let input = fft.make_input_vec();
        let spec = fft.make_output_vec();
        let scratch = fft.make_scratch_vec();
        Core {
            window,
            fft,
            input,
            spec,
            scratch,
            acc: vec![0.0; nseg / 2 + 1],
            count: 0,
        }
    }

    /// Adds the periodogram `|FFT(w·(x − mean x))|²` of one segment (`nseg` samples).
    fn segment(&mut self, seg: &[f64]) {
        let nseg = self.window.len();
        let mean = seg.iter().sum::<f64>() / nseg as f64;
        for ((x, s), w) in self.input.iter_mut().zip(seg).zip(&self.window) {
            *x = (s - mean) * w;
        }
        self.fft
            .process_with_scratch(&mut self.input, &mut self.spec, &mut self.scratch)
            .expect("buffer sizes come from the plan");
        for (a, z) in self.acc.iter_mut().zip(&self.spec) {
            *a += z.norm_sqr();
        }
        self.count += 1;
    }

    /// The averaged one-sided density (at least one segment).
    fn density(&self, fs: f64) -> Psd {
        let nseg = self.window.len();
        let u: f64 = self.window.iter().map(|w| w * w).sum();
        let nbin = self.acc.len();
        let scale = 1.0 / (fs * u * self.count as f64);
        let density = self
            .acc
            .iter()
            .enumerate()
            .map(|(k, a)| a * scale * if k == 0 || k == nbin - 1 { 1.0 } else { 2.0 })
            .collect();
        let frequency = (0..nbin).map(|k| k as f64 * fs / nseg as f64).collect();
        Psd { frequency, density }
    }
}

/// Welch's estimate accumulated sample by sample ([`welch`]'s method, the same segments
/// and the same sums in the same order, so the same bits): memory `O(nseg)` whatever the
/// signal's length, nothing allocated per sample.
pub struct Welch {
    fs: f64,
    core: Core,
    buf: Vec<f64>,
    fill: usize,
    samples: usize,
}

impl std::fmt::Debug for Welch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Welch")
            .field("fs", &self.fs)
            .field("nseg", &self.buf.len())
            .field("samples", &self.samples)
            .field("segments", &self.core.count)
            .finish()
    }
}

impl Welch {
    /// An empty accumulator for segments of `nseg` samples at `fs`.
    ///
    /// Errors: `fs` not finite and > 0; `nseg < 8` or odd.
    pub fn new(fs: f64, nseg: usize) -> Result<Self> {
        check(fs, nseg, nseg)?;
        Ok(Welch {
            fs,
            core: Core::new(nseg),
            buf: vec![0.0; nseg],
            fill: 0,
            samples: 0,
        })
    }

    /// Adds one sample; a segment is transformed whenever `nseg/2` new samples complete
    /// one.
    #[inline]
    pub fn push(&mut self, x: f64) {
        self.buf[self.fill] = x;
        self.fill += 1;
        self.samples += 1;
        if self.fill == self.buf.len() {
            self.core.segment(&self.buf);
            let half = self.buf.len() / 2;
            self.buf.copy_within(half.., 0);
            self.fill = half;
        }
    }

    /// Samples pushed so far.
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Segments averaged so far.
    pub fn segments(&self) -> usize {
        self.core.count
    }

    /// The PSD of the samples so far (a trailing partial segment is left out, as in
    /// [`welch`]).
    ///
    /// Errors: fewer than `nseg` samples.
    pub fn psd(&self) -> Result<Psd> {
        check(self.fs, self.buf.len(), self.samples)?;
        Ok(self.core.density(self.fs))
    }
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
