//! The parallel evaluation of `γ` and `λ` over the rows of a design, shared by the Latin
//! hypercube study and the Saltelli design.
//!
//! Each row is computed alone with a per-thread workspace (no allocation per row after the
//! first), written into its own slot of the result, so the numbers do not depend on the
//! number of threads. The error reported is that of the **first** failing row in design
//! order, whatever the thread count: rows below the smallest failure found so far are
//! always evaluated, rows above it are skipped.

use std::ops::Range;
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use covib_system::{CouplingRunner, SystemError, SystemModel};

use crate::error::{Result, StudyError};
use crate::space::StudySpace;

/// `γ` and `λ` of every subsystem (row-major, `2·subsystems` per row: every `γ_i`, then
/// every `λ_i`) at the rows `rows` of a design.
///
/// `row(k, x)` writes design row `k` (global index) in the parameters' units into `x`
/// (one value per study variable); `fail(k, e)` turns the analysis error of row `k` into
/// the study's error; `progress(n)` is called with the number of rows done, from any
/// thread.
pub(crate) fn evaluate_rows<R, F>(
    model: &SystemModel,
    base: &[f64],
    space: &StudySpace,
    rows: Range<usize>,
    row: R,
    fail: F,
    progress: &(dyn Fn(usize) + Sync),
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
    y.par_chunks_mut(nr.max(1)).enumerate().for_each_init(
        || (CouplingRunner::new(), base.to_vec(), vec![0.0; d]),
        |(runner, values, x), (i, out)| {
            let k = first + i;
            if k > first_failure.load(Ordering::Relaxed) {
                return;
            }
            row(k, x);
            for (&p, &v) in space.index.iter().zip(x.iter()) {
                values[p] = v;
            }
            match runner.coefficients(model, values) {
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
            let n = done.fetch_add(1, Ordering::Relaxed) + 1;
            if n.is_multiple_of(64) || n == len {
                progress(n);
            }
        },
    );
    match failure.into_inner().unwrap_or_else(|p| p.into_inner()) {
        Some((_, e)) => Err(e),
        None => Ok(y),
    }
}
