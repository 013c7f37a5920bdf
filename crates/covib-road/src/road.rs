//! Two-track road profiles by harmonic superposition (the paper's method, MODEL.md §4).

use crate::class::{RoadClass, RoadSpectrum};
use crate::error::{Result, RoadError};
use crate::harmonic::{HarmonicPlan, MAX_LEN, frac_prod};
use num_complex::Complex64;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;
use std::f64::consts::TAU;

/// Largest number of harmonic components per track.
pub const MAX_COMPONENTS: usize = 1 << 24;
/// Largest number of samples per track.
pub const MAX_SAMPLES: usize = MAX_LEN;

/// One of the two wheel tracks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Track {
    /// Left wheel track (`+y`).
    Left,
    /// Right wheel track (`−y`).
    Right,
}

impl Track {
    /// Both tracks, left first.
    pub const BOTH: [Track; 2] = [Track::Left, Track::Right];

    fn index(self) -> usize {
        match self {
            Track::Left => 0,
            Track::Right => 1,
        }
    }
}

/// What to generate: spectrum, length, number of components and seed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoadSpec {
    /// The displacement PSD and its band.
    pub spectrum: RoadSpectrum,
    /// Profile length `L`, m.
    pub length: f64,
    /// Number of components `K` per track; `None`: `ceil((n_hi − n_lo)·L)` (MODEL.md §4).
    pub components: Option<usize>,
    /// Seed of the phase generator (ChaCha20).
    pub seed: u64,
}

impl RoadSpec {
    /// An ISO 8608 class with `w = 2`, the default band, the default `K` and seed 1.
    pub fn new(class: RoadClass, length: f64) -> Self {
        RoadSpec {
            spectrum: RoadSpectrum::iso8608(class),
            length,
            components: None,
            seed: 1,
        }
    }

    /// Sets the band `[n_lo, n_hi]`, cycles/m.
    pub fn with_band(mut self, n_lo: f64, n_hi: f64) -> Self {
        self.spectrum.n_lo = n_lo;
        self.spectrum.n_hi = n_hi;
        self
    }

    /// Sets the waviness exponent `w`.
    pub fn with_waviness(mut self, w: f64) -> Self {
        self.spectrum.waviness = w;
        self
    }

    /// Sets the number of components `K` per track.
    pub fn with_components(mut self, k: usize) -> Self {
        self.components = Some(k);
        self
    }

    /// Sets the seed.
    pub fn with_seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// Draws the phases: the two tracks' components.
    pub fn build(&self) -> Result<Road> {
        Road::new(self)
    }
}

/// A generated two-track road: `K` components per track,
/// `w(x) = Σ_k a_k cos(2π n_k x + φ_k)`, `a_k = sqrt(2 G_d(n_k) Δn)`,
/// `n_k = n_lo + (k + ½)Δn`, `Δn = (n_hi − n_lo)/K`, `φ_k ~ U[0, 2π)`; independent
/// phases on the two tracks.
#[derive(Debug, Clone, PartialEq)]
pub struct Road {
    spectrum: RoadSpectrum,
    length: f64,
    dn: f64,
    amplitudes: Vec<f64>,
    phases: [Vec<f64>; 2],
}

impl Road {
    /// Validates `spec` and draws the phases: ChaCha20 seeded with `spec.seed`, `K` left
    /// phases, then `K` right phases, each `u·2π` with `u` uniform in `[0, 1)`.
    pub fn new(spec: &RoadSpec) -> Result<Self> {
        let s = spec.spectrum;
        s.validate()?;
        if !(spec.length.is_finite() && spec.length > 0.0) {
            return Err(RoadError::InvalidLength { value: spec.length });
        }
        let k = match spec.components {
            Some(k) => k,
            None => {
                let kf = ((s.n_hi - s.n_lo) * spec.length).ceil();
                if kf > MAX_COMPONENTS as f64 {
                    usize::MAX
                } else {
                    kf as usize
                }
            }
        };
        if k == 0 || k > MAX_COMPONENTS {
            return Err(RoadError::InvalidComponents {
                value: k,
                max: MAX_COMPONENTS,
            });
        }
        let dn = (s.n_hi - s.n_lo) / k as f64;
        let amplitudes = (0..k)
            .map(|i| (2.0 * s.g_d(s.n_lo + (i as f64 + 0.5) * dn) * dn).sqrt())
            .collect();
        let mut rng = ChaCha20Rng::seed_from_u64(spec.seed);
        let mut draw = || {
            (0..k)
                .map(|_| rng.random::<f64>() * TAU)
                .collect::<Vec<f64>>()
        };
        let left = draw();
        let right = draw();
        Ok(Road {
            spectrum: s,
            length: spec.length,
            dn,
            amplitudes,
            phases: [left, right],
        })
    }

    /// The spectrum the road was drawn from.
    pub fn spectrum(&self) -> &RoadSpectrum {
        &self.spectrum
    }

    /// The nominal length `L`, m.
    pub fn length(&self) -> f64 {
        self.length
    }

    /// Number of components `K` per track.
    pub fn component_count(&self) -> usize {
        self.amplitudes.len()
    }

    /// Component spacing `Δn`, cycles/m.
    pub fn spacing(&self) -> f64 {
        self.dn
    }

    /// Spatial frequency `n_k`, cycles/m.
    pub fn frequency(&self, k: usize) -> f64 {
        self.spectrum.n_lo + (k as f64 + 0.5) * self.dn
    }

    /// Amplitudes `a_k`, m (the same on both tracks).
    pub fn amplitudes(&self) -> &[f64] {
        &self.amplitudes
    }

    /// Phases `φ_k` of a track, rad.
    pub fn phases(&self, track: Track) -> &[f64] {
        &self.phases[track.index()]
    }

    /// `w(x)` by the direct `O(K)` sum (reference for tests).
    pub fn height_direct(&self, track: Track, x: f64) -> f64 {
        let ph = self.phases(track);
        (0..self.component_count())
            .map(|k| self.amplitudes[k] * (TAU * self.frequency(k) * x + ph[k]).cos())
            .sum()
    }

    /// `dw/dx` by the direct `O(K)` sum (reference for tests).
    pub fn slope_direct(&self, track: Track, x: f64) -> f64 {
        let ph = self.phases(track);
        (0..self.component_count())
            .map(|k| {
                let n = self.frequency(k);
                -self.amplitudes[k] * TAU * n * (TAU * n * x + ph[k]).sin()
            })
            .sum()
    }

    /// A sampler for `n` points spaced `dx` (no spacing rule: see [`Road::profile`]).
    pub fn sampler(&self, dx: f64, n: usize) -> Result<Sampler<'_>> {
        if !(dx.is_finite() && dx > 0.0) {
            return Err(RoadError::InvalidSpacing { value: dx });
        }
        if n == 0 || n > MAX_SAMPLES {
            return Err(RoadError::TooManySamples {
                what: "the profile",
                value: n,
                max: MAX_SAMPLES,
            });
        }
        let theta = self.dn * dx;
        let b = (self.spectrum.n_lo + 0.5 * self.dn) * dx;
        let plan = HarmonicPlan::new(n, self.component_count(), theta, b)?;
        Ok(Sampler {
            road: self,
            dx,
            plan,
            coef: Vec::new(),
            buf: Vec::new(),
        })
    }

    /// Samples both tracks at `x_m = m·dx`, `0 ≤ x_m ≤ L`, exactly (the harmonic sum
    /// itself, evaluated by FFT). Rule (choice): `dx ≤ 1/(4 n_hi)`, at least four samples
    /// per shortest wavelength.
    pub fn profile(&self, dx: f64) -> Result<Profile> {
        if !(dx.is_finite() && dx > 0.0) {
            return Err(RoadError::InvalidSpacing { value: dx });
        }
        let limit = 1.0 / (4.0 * self.spectrum.n_hi);
        if dx > limit {
            return Err(RoadError::SpacingTooCoarse {
                dx,
                n_hi: self.spectrum.n_hi,
                limit,
            });
        }
        let nf = (self.length / dx + 1e-9).floor() + 1.0;
        if nf > MAX_SAMPLES as f64 {
            return Err(RoadError::TooManySamples {
                what: "the profile",
                value: if nf > usize::MAX as f64 {
                    usize::MAX
                } else {
                    nf as usize
                },
                max: MAX_SAMPLES,
            });
        }
        let n = nf as usize;
        let mut s = self.sampler(dx, n)?;
        let mut left = vec![0.0; n];
        let mut right = vec![0.0; n];
        s.heights(Track::Left, 0.0, &mut left)?;
        s.heights(Track::Right, 0.0, &mut right)?;
        Ok(Profile { dx, left, right })
    }
}

/// Evaluates a road's tracks on a grid `x0 + m·dx`, `m < n`, by the exact FFT method of
/// [`crate::HarmonicPlan`]. Reuse it for several tracks and offsets.
pub struct Sampler<'a> {
    road: &'a Road,
    dx: f64,
    plan: HarmonicPlan,
    coef: Vec<Complex64>,
    buf: Vec<Complex64>,
}

impl Sampler<'_> {
    /// Grid spacing, m.
    pub fn dx(&self) -> f64 {
        self.dx
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.plan.n_out()
    }

    /// Whether the grid is empty (never: samplers have at least one point).
    pub fn is_empty(&self) -> bool {
        self.plan.n_out() == 0
    }

    fn fill(&mut self, track: Track, x0: f64, derivative: bool) {
        let r = self.road;
        let ph = r.phases(track);
        self.coef.clear();
        self.coef.extend((0..r.component_count()).map(|k| {
            let n = r.frequency(k);
            // Phase at the grid start: φ_k + 2π n_k x0 (reduced modulo one cycle, from
            // the error-free product: far down a long road n_k x0 is many cycles).
            let c = frac_prod(n, x0);
            let z = Complex64::from_polar(r.amplitudes[k], ph[k] + TAU * c);
            if derivative {
                z * Complex64::new(0.0, TAU * n)
            } else {
                z
            }
        }));
    }

    /// `w(x0 + m·dx)` into `out` (length [`Sampler::len`]).
    ///
    /// Errors: `out` not of length [`Sampler::len`].
    pub fn heights(&mut self, track: Track, x0: f64, out: &mut [f64]) -> Result<()> {
        self.fill(track, x0, false);
        self.plan.eval(&self.coef, out, &mut self.buf)
    }

    /// `dw/dx (x0 + m·dx)` (the exact derivative of the sum) into `out`.
    ///
    /// Errors: `out` not of length [`Sampler::len`].
    pub fn slopes(&mut self, track: Track, x0: f64, out: &mut [f64]) -> Result<()> {
        self.fill(track, x0, true);
        self.plan.eval(&self.coef, out, &mut self.buf)
    }
}

/// A sampled two-track profile, `x_m = m·dx`.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// Spacing, m.
    pub dx: f64,
    /// Left track heights, m.
    pub left: Vec<f64>,
    /// Right track heights, m.
    pub right: Vec<f64>,
}

impl Profile {
    /// Number of samples per track.
    pub fn len(&self) -> usize {
        self.left.len()
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.left.is_empty()
    }

    /// Position of sample `m`, m.
    pub fn x(&self, m: usize) -> f64 {
        m as f64 * self.dx
    }
}
