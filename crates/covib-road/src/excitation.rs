//! The road under each input of a ride model, step by step: generated in blocks as the
//! integration advances ([`RoadInputs`]), or sampled once for a whole record
//! ([`SampledInputs`]).
//!
//! Input `j` at `x_j` sits at road position `s_j(t) = v t + (x_j − x_rear)`, so it sees the
//! front-most input's road delayed by `τ_j = (x_front − x_j)/v`, on its own track. Its
//! samples at `t_n = n h` are the harmonic sum itself on the grid `dx = v h` (no
//! interpolation), and `ẇ = v dw/dx` its exact derivative.

use crate::error::{Result, RoadError};
use crate::model::RideModel;
use crate::road::{Road, Sampler, Track};

/// Smallest block of steps generated at once (choice): blocks are
/// `max(K, MIN_BLOCK)` steps, so that the chirp-z transform's `O((B + K) log(B + K))`
/// costs at most about twice its `O(B log B)` optimum per sample.
pub const MIN_BLOCK: usize = 16_384;

/// A source of road heights `w_j(t_n)` and velocities `ẇ_j(t_n)` under the inputs of a
/// ride model, read block by block in increasing step order.
pub trait Excitation {
    /// Number of inputs `J`.
    fn inputs(&self) -> usize;

    /// Makes the samples of steps `start, start + 1, …` available and returns how many
    /// there are (at least one while `start` is within the record). Calls come with
    /// increasing `start`.
    ///
    /// Errors: `start` beyond the record.
    fn prepare(&mut self, start: usize) -> Result<usize>;

    /// `w_j` at step `start + i` of the last [`Excitation::prepare`], m.
    fn height(&self, j: usize, i: usize) -> f64;

    /// `ẇ_j` at step `start + i` of the last [`Excitation::prepare`], m/s (0 when the
    /// model has no input damping).
    fn velocity(&self, j: usize, i: usize) -> f64;
}

/// The road under every input, generated `block` steps at a time by the exact chirp-z
/// evaluation of the harmonic sum ([`crate::HarmonicPlan`]): the coefficients of block
/// `b` are the components' phases shifted to the block's first position
/// `x0 = x_j − x_rear + b·block·dx`. Memory: the road's `K` components and one plan of
/// length about `block + K`, whatever the duration.
pub struct RoadInputs<'a> {
    sampler: Sampler<'a>,
    /// Track and offset `x_j − x_rear` of every input.
    offsets: Vec<(Track, f64)>,
    dx: f64,
    v: f64,
    samples: usize,
    block: usize,
    velocity: bool,
    /// `w` of input `j` at block step `i`: `heights[j·block + i]`; likewise velocities.
    heights: Vec<f64>,
    velocities: Vec<f64>,
    start: Option<usize>,
}

impl<'a> RoadInputs<'a> {
    /// The road under `model`'s inputs at speed `v` for steps `0..=steps` of `dt`, in
    /// blocks of `max(K, MIN_BLOCK)` steps (at most the whole record).
    ///
    /// Errors: the model's size checks (see [`RideModel::validate`]), `v` or `dt` not
    /// finite and > 0.
    pub fn new(model: &RideModel, road: &'a Road, v: f64, dt: f64, steps: usize) -> Result<Self> {
        let block = road.component_count().max(MIN_BLOCK);
        Self::with_block(model, road, v, dt, steps, block)
    }

    /// As [`RoadInputs::new`] with a chosen block length (≥ 1).
    pub fn with_block(
        model: &RideModel,
        road: &'a Road,
        v: f64,
        dt: f64,
        steps: usize,
        block: usize,
    ) -> Result<Self> {
        model.validate()?;
        if !(v.is_finite() && v > 0.0) {
            return Err(RoadError::InvalidSpeed { value: v });
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(RoadError::InvalidTimeStep { value: dt });
        }
        let samples = steps.checked_add(1).ok_or(RoadError::TooManySamples {
            what: "the time history",
            value: usize::MAX,
            max: usize::MAX - 1,
        })?;
        let block = block.clamp(1, samples);
        let dx = v * dt;
        let sampler = road.sampler(dx, block)?;
        let x_rear = model.x_rear();
        let offsets: Vec<(Track, f64)> = model
            .inputs
            .iter()
            .map(|r| (r.track, r.x - x_rear))
            .collect();
        let velocity = model.has_input_damping();
        let j = offsets.len();
        Ok(RoadInputs {
            sampler,
            dx,
            v,
            samples,
            block,
            velocity,
            heights: vec![0.0; j * block],
            velocities: if velocity {
                vec![0.0; j * block]
            } else {
                Vec::new()
            },
            offsets,
            start: None,
        })
    }

    /// Steps per block.
    pub fn block(&self) -> usize {
        self.block
    }
}

impl Excitation for RoadInputs<'_> {
    fn inputs(&self) -> usize {
        self.offsets.len()
    }

    fn prepare(&mut self, start: usize) -> Result<usize> {
        if start >= self.samples {
            return Err(RoadError::SignalTooShort {
                what: "the road under the inputs",
                got: self.samples,
                needed: start + 1,
            });
        }
        if self.start != Some(start) {
            let b = self.block;
            let x_start = start as f64 * self.dx;
            for (j, &(track, offset)) in self.offsets.iter().enumerate() {
                let x0 = offset + x_start;
                self.sampler
                    .heights(track, x0, &mut self.heights[j * b..(j + 1) * b])?;
                if self.velocity {
                    let out = &mut self.velocities[j * b..(j + 1) * b];
                    self.sampler.slopes(track, x0, out)?;
                    out.iter_mut().for_each(|s| *s *= self.v);
                }
            }
            self.start = Some(start);
        }
        Ok(self.block.min(self.samples - start))
    }

    #[inline(always)]
    fn height(&self, j: usize, i: usize) -> f64 {
        self.heights[j * self.block + i]
    }

    #[inline(always)]
    fn velocity(&self, j: usize, i: usize) -> f64 {
        if self.velocity {
            self.velocities[j * self.block + i]
        } else {
            0.0
        }
    }
}

/// Road heights and velocities under each input for a whole record, `t_n = n h`,
/// `n = 0..=steps`: the reference form (and the input of the integration bench).
#[derive(Debug, Clone, PartialEq)]
pub struct SampledInputs {
    height: Vec<Vec<f64>>,
    velocity: Vec<Vec<f64>>,
    start: usize,
}

impl SampledInputs {
    /// Given samples: `height[j][n]`, `velocity[j][n]` for input `j` at step `n`; no
    /// velocities at all (an empty `velocity`) reads as zero velocities.
    ///
    /// Errors: the two of different shapes, or inputs of different lengths.
    pub fn new(height: Vec<Vec<f64>>, velocity: Vec<Vec<f64>>) -> Result<Self> {
        let n = height.first().map_or(0, Vec::len);
        if !velocity.is_empty() {
            check_shape("the velocities (inputs)", height.len(), velocity.len())?;
        }
        for h in &height {
            check_shape("the heights (samples)", n, h.len())?;
        }
        for v in &velocity {
            check_shape("the velocities (samples)", n, v.len())?;
        }
        Ok(SampledInputs {
            height,
            velocity,
            start: 0,
        })
    }

    /// The whole record at once: one chirp-z evaluation of `steps + 1` samples per input.
    ///
    /// Errors: as [`RoadInputs::new`].
    pub fn from_road(
        model: &RideModel,
        road: &Road,
        v: f64,
        dt: f64,
        steps: usize,
    ) -> Result<Self> {
        let mut r = RoadInputs::with_block(model, road, v, dt, steps, usize::MAX)?;
        r.prepare(0)?;
        let b = r.block;
        let j = r.offsets.len();
        let split = |v: &[f64]| (0..j).map(|i| v[i * b..(i + 1) * b].to_vec()).collect();
        let height = split(&r.heights);
        let velocity = if r.velocity {
            split(&r.velocities)
        } else {
            Vec::new()
        };
        Self::new(height, velocity)
    }

    /// `w_j(t_n)`, m, per input (the model's input order).
    pub fn heights(&self) -> &[Vec<f64>] {
        &self.height
    }

    /// `ẇ_j(t_n)`, m/s, per input (empty when the model has no input damping).
    pub fn velocities(&self) -> &[Vec<f64>] {
        &self.velocity
    }
}

fn check_shape(what: &'static str, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(RoadError::DimensionMismatch {
            what,
            expected,
            got,
        })
    }
}

impl Excitation for SampledInputs {
    fn inputs(&self) -> usize {
        self.height.len()
    }

    fn prepare(&mut self, start: usize) -> Result<usize> {
        let n = self.height.first().map_or(0, Vec::len);
        if start >= n {
            return Err(RoadError::SignalTooShort {
                what: "the sampled road inputs",
                got: n,
                needed: start + 1,
            });
        }
        self.start = start;
        Ok(n - start)
    }

    #[inline(always)]
    fn height(&self, j: usize, i: usize) -> f64 {
        self.height[j][self.start + i]
    }

    #[inline(always)]
    fn velocity(&self, j: usize, i: usize) -> f64 {
        self.velocity.get(j).map_or(0.0, |v| v[self.start + i])
    }
}
