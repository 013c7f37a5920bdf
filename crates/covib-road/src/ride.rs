//! The ride response in the time domain: Newmark-β over the road under every input,
//! statistics accumulated as the integration runs, the time history kept only by an
//! observer that asks for it.

use crate::config::RideConfig;
use crate::error::{Result, RoadError};
use crate::excitation::{Excitation, RoadInputs};
use crate::model::RideModel;
use crate::newmark::Newmark;
use crate::road::Road;
use crate::stats::{PointAccumulator, RideStats};
use nalgebra::{DVector, Dyn};

/// The state after one step, as an [`Observer`] sees it.
#[derive(Debug, Clone, Copy)]
pub struct Step<'a> {
    /// Step index `n` (0 is the initial state).
    pub n: usize,
    /// Time `t_n = n h`, s.
    pub t: f64,
    /// Displacements `q`.
    pub displacement: &'a [f64],
    /// Velocities `q̇`.
    pub velocity: &'a [f64],
    /// Accelerations `q̈`.
    pub acceleration: &'a [f64],
    /// The road force `f = Σ_j (s_j w_j + d_j ẇ_j)` at `t_n`.
    pub force: &'a [f64],
    /// Vertical acceleration of every response point, `row_p · q̈`, m/s².
    pub points: &'a [f64],
}

/// Watches a ride integration: every step (with the whole state) and the fraction done.
/// Both methods do nothing by default; `()` is the observer that watches nothing.
pub trait Observer {
    /// Called at every step `n = 0..=steps`, the initial state first.
    fn step(&mut self, _step: &Step<'_>) {}

    /// Called with the fraction of steps done, in `[0, 1]`, about 200 times per run and
    /// once with `1.0` at the end.
    fn progress(&mut self, _fraction: f64) {}
}

impl Observer for () {}

/// An observer that keeps the acceleration history of every response point (for CSV
/// output and tests): memory grows with the duration.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct History {
    /// `a_p(t_n)` per point (the model's order), m/s².
    pub points: Vec<Vec<f64>>,
}

impl History {
    /// An empty history.
    pub fn new() -> Self {
        History::default()
    }

    /// The samples of point `p` from step `start` on (e.g. [`RideConfig::settling_step`]).
    pub fn settled(&self, p: usize, start: usize) -> &[f64] {
        let h = &self.points[p];
        &h[start.min(h.len())..]
    }
}

impl Observer for History {
    fn step(&mut self, s: &Step<'_>) {
        if self.points.len() != s.points.len() {
            self.points = vec![Vec::new(); s.points.len()];
        }
        for (h, a) in self.points.iter_mut().zip(s.points) {
            h.push(*a);
        }
    }
}

/// Nonzero entries of a set of vectors, for sparse dot products and updates.
struct Sparse {
    ptr: Vec<usize>,
    idx: Vec<usize>,
    val: Vec<f64>,
    /// A second value per entry (the damping of an input).
    val2: Vec<f64>,
}

impl Sparse {
    fn new<'a>(rows: impl Iterator<Item = (&'a DVector<f64>, Option<&'a DVector<f64>>)>) -> Self {
        let mut s = Sparse {
            ptr: vec![0],
            idx: Vec::new(),
            val: Vec::new(),
            val2: Vec::new(),
        };
        for (a, b) in rows {
            for i in 0..a.len() {
                let y = b.map_or(0.0, |b| b[i]);
                if a[i] != 0.0 || y != 0.0 {
                    s.idx.push(i);
                    s.val.push(a[i]);
                    s.val2.push(y);
                }
            }
            s.ptr.push(s.idx.len());
        }
        s
    }
}

/// Integrates `model` over the road samples of `excitation` for `cfg.steps()` steps of
/// `cfg.dt`, starting at static equilibrium on the road at `t = 0` (`K q_0 = f_0`,
/// `q̇_0 = 0`), and accumulates every response point's statistics from
/// [`RideConfig::settling_step`] on. `cfg.speed` and the road fields are not used here
/// (the excitation is given). Allocates nothing per step beyond what `observer` does.
///
/// Errors: the model's checks; `excitation` with another number of inputs or too few
/// samples; a singular `K`, `M` or effective stiffness; a bad PSD segment.
pub fn integrate<E: Excitation, O: Observer>(
    model: &RideModel,
    excitation: &mut E,
    cfg: &RideConfig,
    observer: &mut O,
) -> Result<RideStats> {
    model.validate()?;
    if excitation.inputs() != model.inputs.len() {
        return Err(RoadError::DimensionMismatch {
            what: "the excitation's inputs",
            expected: model.inputs.len(),
            got: excitation.inputs(),
        });
    }
    let (n, dt) = (model.ndof(), cfg.dt);
    let steps = cfg.steps();
    let start = cfg.settling_step();
    let mut nm = Newmark::<Dyn>::new(
        model.m.clone(),
        model.c.clone(),
        model.k.clone(),
        dt,
        cfg.newmark,
    )?;
    let inputs = Sparse::new(
        model
            .inputs
            .iter()
            .map(|r| (&r.stiffness, Some(&r.damping))),
    );
    let rows = Sparse::new(model.points.iter().map(|p| (&p.row, None)));
    let mut acc = model
        .points
        .iter()
        .map(|_| PointAccumulator::new(1.0 / dt, cfg.psd_segment))
        .collect::<Result<Vec<_>>>()?;
    let mut f = DVector::<f64>::zeros(n);
    let mut a_pts = vec![0.0; model.points.len()];
    let damped = model.has_input_damping();
    let force = |ex: &E, i: usize, f: &mut DVector<f64>| {
        f.fill(0.0);
        let f = f.as_mut_slice();
        for j in 0..inputs.ptr.len() - 1 {
            let w = ex.height(j, i);
            let range = inputs.ptr[j]..inputs.ptr[j + 1];
            let (idx, s) = (&inputs.idx[range.clone()], &inputs.val[range.clone()]);
            if damped {
                let wd = ex.velocity(j, i);
                for ((&k, s), d) in idx.iter().zip(s).zip(&inputs.val2[range]) {
                    f[k] += s * w + d * wd;
                }
            } else {
                for (&k, s) in idx.iter().zip(s) {
                    f[k] += s * w;
                }
            }
        }
    };
    let points = |qdd: &[f64], out: &mut [f64]| {
        for (p, o) in out.iter_mut().enumerate() {
            let mut s = 0.0;
            for e in rows.ptr[p]..rows.ptr[p + 1] {
                s += rows.val[e] * qdd[rows.idx[e]];
            }
            *o = s;
        }
    };
    let mut block_end = excitation.prepare(0)?;
    let mut block_start = 0;
    force(excitation, 0, &mut f);
    let q0 = model.k.clone().lu().solve(&f).ok_or(RoadError::Singular {
        what: "the stiffness matrix K",
    })?;
    nm.set_state(0.0, &q0, &DVector::zeros(n), &f)?;
    let every = (steps / 200).max(1);
    let mut countdown = every;
    for step in 0..=steps {
        if step > 0 {
            if step >= block_end {
                block_start = step;
                block_end = step + excitation.prepare(step)?;
            }
            force(excitation, step - block_start, &mut f);
            nm.step(&f)?;
        }
        points(nm.acceleration().as_slice(), &mut a_pts);
        let settled = step >= start;
        for (ac, &a) in acc.iter_mut().zip(&a_pts) {
            ac.push(a, settled);
        }
        observer.step(&Step {
            n: step,
            t: step as f64 * dt,
            displacement: nm.displacement().as_slice(),
            velocity: nm.velocity().as_slice(),
            acceleration: nm.acceleration().as_slice(),
            force: f.as_slice(),
            points: &a_pts,
        });
        countdown -= 1;
        if countdown == 0 {
            countdown = every;
            observer.progress(step as f64 / steps.max(1) as f64);
        }
    }
    observer.progress(1.0);
    let points = acc
        .iter()
        .zip(&model.points)
        .map(|(a, p)| a.finish(&p.name))
        .collect::<Result<Vec<_>>>()?;
    Ok(RideStats {
        dt,
        settling: cfg.settling,
        steps,
        points,
    })
}

/// Generates the road of `cfg` for `model` ([`RideConfig::road_spec`] with the inputs'
/// span) and integrates over it, the road under the inputs generated block by block
/// ([`RoadInputs`]): statistics only, memory independent of the duration but for the
/// road's `K` components.
///
/// Errors: the config's and the model's checks, then as [`integrate`].
pub fn simulate(model: &RideModel, cfg: &RideConfig) -> Result<RideStats> {
    simulate_observed(model, cfg, &mut ())
}

/// [`simulate`] with an observer (a [`History`] for the time history, a progress bar).
pub fn simulate_observed<O: Observer>(
    model: &RideModel,
    cfg: &RideConfig,
    observer: &mut O,
) -> Result<RideStats> {
    cfg.validate()?;
    model.validate()?;
    let road = Road::new(&cfg.road_spec(model.x_front() - model.x_rear())?)?;
    let mut inputs = RoadInputs::new(model, &road, cfg.speed, cfg.dt, cfg.steps())?;
    integrate(model, &mut inputs, cfg, observer)
}
