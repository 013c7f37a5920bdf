//! The parallel evaluation of `γ` and `λ` over the rows of a design, shared by the Latin
//! hypercube study and the Saltelli design.
//!
//! The rows go in batches of 64 through the batched coupling path
//! (`CouplingRunner::coefficients_batch`: Lyapunov solves of several designs in the lanes of
//! one SIMD register), with per-thread workspaces; each row's numbers depend on that row
//! only (not on its batch-mates), and are written into its own slot of the result, so they
//! do not depend on the number of threads, on the batching, or on a shard's first row. The
//! error reported is that of the **first** failing row in design order, whatever the
//! thread count: rows below the smallest failure found so far are always evaluated, rows
//! above it are skipped.

use std::ops::Range;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use covib_system::{CouplingRunner, SystemError, SystemModel};

use crate::error::{Result, StudyError};
use crate::space::StudySpace;

/// Rows per call of the batched coupling path (`CouplingRunner::coefficients_batch`): a
/// design's numbers do not depend on the rows it is batched with, so neither does any file.
const BATCH: usize = 64;

/// `γ` and `λ` of every subsystem (row-major, `2·subsystems` per row: every `γ_i`, then
/// every `λ_i`) at the rows `rows` of a design.
///
/// What [`evaluate_rows`] reports while it runs, from any thread.
pub(crate) struct Hooks<'a> {
    /// Called with the number of rows done.
    pub(crate) progress: &'a (dyn Fn(usize) + Sync),
    /// Called with a run of consecutive rows (global indices) and their results as soon as
    /// they are done, for every run without a failing row (after a failure the result is
    /// the error, whatever was handed out). The runs are given to the threads in ascending
    /// order, so they finish nearly in order, and a consumer of the results in row order
    /// waits little.
    pub(crate) on_chunk: &'a (dyn Fn(Range<usize>, &[f64]) + Sync),
}

/// `row(k, x)` writes design row `k` (global index) in the parameters' units into `x`
/// (one value per study variable); `fail(k, e)` turns the analysis error of row `k` into
/// the study's error; `hooks` report the progress and the finished rows.
pub(crate) fn evaluate_rows<R, F>(
    model: &SystemModel,
    base: &[f64],
    space: &StudySpace,
    rows: Range<usize>,
    row: R,
    fail: F,
    hooks: Hooks<'_>,
) -> Result<Vec<f64>>
where
    R: Fn(usize, &mut [f64]) + Sync,
    F: Fn(usize, SystemError) -> StudyError + Sync,
{
    let d = space.dim();
    let nr = 2 * space.labels.len();
    let len = rows.len();
    let mut y = vec![0.0; len * nr];
    let first = rows.start;
    let done = AtomicUsize::new(0);
    let first_failure = AtomicUsize::new(usize::MAX);
    let failure: Mutex<Option<(usize, StudyError)>> = Mutex::new(None);
    // in ascending order to whichever thread is free (par_bridge), not split in halves
    y.chunks_mut(nr.max(1) * BATCH)
        .enumerate()
        .par_bridge()
        .for_each_init(
            || {
                (
                    CouplingRunner::new(),
                    vec![base.to_vec(); BATCH],
                    vec![0.0; d],
                    Vec::with_capacity(BATCH),
                )
            },
            |(runner, values, x, results), (c, out)| {
                let k0 = first + c * BATCH;
                if k0 > first_failure.load(Ordering::Relaxed) {
                    return;
                }
                let m = out.len() / nr.max(1);
                for (j, v) in values.iter_mut().take(m).enumerate() {
                    row(k0 + j, x);
                    for (&p, &xv) in space.index.iter().zip(x.iter()) {
                        v[p] = xv;
                    }
                }
                runner.coefficients_batch(
                    model,
                    values.iter().take(m).map(|v| v.as_slice()),
                    results,
                );
                for (j, (r, out)) in results.drain(..).zip(out.chunks_mut(nr.max(1))).enumerate() {
                    let k = k0 + j;
                    match r {
                        Ok(c) => {
                            let (g, l) = out.split_at_mut(nr / 2);
                            g.copy_from_slice(&c.gamma);
                            l.copy_from_slice(&c.lambda);
                        }
                        Err(e) => {
                            first_failure.fetch_min(k, Ordering::Relaxed);
                            let mut slot = failure.lock().unwrap_or_else(|p| p.into_inner());
                            if slot.as_ref().is_none_or(|(j, _)| k < *j) {
                                *slot = Some((k, fail(k, e)));
                            }
                            return;
                        }
                    }
                }
                (hooks.on_chunk)(k0..k0 + m, out);
                let n = done.fetch_add(m, Ordering::Relaxed) + m;
                if n / 64 != (n - m) / 64 || n == len {
                    (hooks.progress)(n);
                }
            },
        );
    match failure.into_inner().unwrap_or_else(|p| p.into_inner()) {
        Some((_, e)) => Err(e),
        None => Ok(y),
    }
}
