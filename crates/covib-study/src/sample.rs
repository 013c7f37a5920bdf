//! Latin hypercube samples of `γ` and `λ`.

use std::ops::Range;

use covib_doe::latin_hypercube;
use covib_system::SystemModel;

use crate::error::{Result, StudyError};
use crate::evaluate::{Hooks, evaluate_rows};
use crate::space::StudySpace;

/// Settings of a study. The same settings give the same numbers on every machine and for
/// any number of threads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StudyConfig {
    /// Number of Latin hypercube samples (the paper: 10 000).
    pub samples: usize,
    /// Seed of everything random: the design, the hold-out and the network.
    pub seed: u64,
}

/// The sampled designs and their responses.
#[derive(Debug, Clone, PartialEq)]
pub struct StudySamples {
    /// The study variables' names, in column order.
    pub variables: Vec<String>,
    /// The response names, in column order: every `gamma_LABEL`, then every `lambda_LABEL`.
    pub responses: Vec<String>,
    /// The designs, row-major `n × variables.len()`, in original units.
    pub x: Vec<f64>,
    /// The responses, row-major `n × responses.len()`.
    pub y: Vec<f64>,
    /// The study space.
    pub space: StudySpace,
}

impl StudySamples {
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.y.len() / self.responses.len().max(1)
    }

    /// Whether there are no samples.
    pub fn is_empty(&self) -> bool {
        self.y.is_empty()
    }

    /// Number of subsystems (half the responses).
    pub fn subsystems(&self) -> usize {
        self.responses.len() / 2
    }

    /// Response `k` (column order) of every sample.
    pub fn response(&self, k: usize) -> Vec<f64> {
        let r = self.responses.len();
        self.y.iter().skip(k).step_by(r).copied().collect()
    }

    /// `samples.csv`: every study variable, then the responses; shortest round-trip float
    /// formatting, so the file is the same byte for byte for the same settings.
    pub fn to_csv(&self) -> String {
        use rayon::prelude::*;
        let d = self.variables.len();
        let r = self.responses.len();
        let mut s = csv_header(&self.variables, &self.responses);
        // rows formatted in parallel blocks, joined in row order: the same bytes for any
        // number of threads
        let blocks: Vec<String> = self
            .x
            .par_chunks(d.max(1) * CSV_BLOCK_ROWS)
            .zip(self.y.par_chunks(r.max(1) * CSV_BLOCK_ROWS))
            .map(|(x, y)| csv_rows(x, y, d, r))
            .collect();
        s.reserve(blocks.iter().map(String::len).sum());
        for b in &blocks {
            s.push_str(b);
        }
        s
    }
}

/// The header line of `samples.csv`: the study variables, then the responses.
pub fn csv_header(variables: &[String], responses: &[String]) -> String {
    let header: Vec<&str> = variables
        .iter()
        .chain(responses)
        .map(String::as_str)
        .collect();
    let mut s = header.join(",");
    s.push('\n');
    s
}

/// Lines of `samples.csv` for consecutive samples: `x` their designs (row-major, `d` per
/// sample), `y` their responses (`r` per sample). [`StudySamples::to_csv`] is the header
/// and these lines of all samples.
pub fn csv_rows(x: &[f64], y: &[f64], d: usize, r: usize) -> String {
    let rows = x.chunks(d.max(1)).zip(y.chunks(r.max(1)));
    let mut out = String::with_capacity(x.len().div_ceil(d.max(1)) * (d + r) * 20);
    for (xrow, yrow) in rows {
        csv_row(&mut out, xrow, yrow);
    }
    out
}

/// Rows per block of [`StudySamples::to_csv`]'s parallel formatting.
const CSV_BLOCK_ROWS: usize = 256;

/// One row of `samples.csv`: the design, then the responses, shortest round-trip floats
/// (the bytes of `{}`, by [`covib_format::shortest`]).
fn csv_row(out: &mut String, xrow: &[f64], yrow: &[f64]) {
    for (j, v) in xrow.iter().chain(yrow).enumerate() {
        if j > 0 {
            out.push(',');
        }
        covib_format::shortest(out, *v);
    }
    out.push('\n');
}

/// Draws the Latin hypercube (seeded) over the study space of `model` and computes every
/// subsystem's `γ` and `λ` at every sample, in parallel, with the other parameters at
/// `base`.
///
/// `progress(k)` is called with the number of samples finished so far, from any thread, in
/// no particular order; results do not depend on the number of threads (each sample is
/// computed alone and results are collected in sample order).
///
/// # Errors
/// No study space, a zero sample count, or an analysis error at some sample (the first in
/// sample order, named by its index).
pub fn sample(
    model: &SystemModel,
    base: &[f64],
    config: &StudyConfig,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<StudySamples> {
    sample_rows(model, base, config, 0..config.samples, progress)
}

/// As [`sample`], for the samples `rows` of the same design only (a shard): the design is
/// drawn whole, as [`sample`] draws it, and only these rows are analysed. The result holds
/// those rows, in order; the samples of consecutive ranges, concatenated, are those of
/// [`sample`], bit for bit.
///
/// # Errors
/// As [`sample`]; a range that is not within `0..config.samples`.
pub fn sample_rows(
    model: &SystemModel,
    base: &[f64],
    config: &StudyConfig,
    rows: Range<usize>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<StudySamples> {
    sample_streaming(model, base, config, rows, progress, &|_, _, _| {})
}

/// A receiver of finished samples: `(first, x, y)`, see [`sample_streaming`].
pub type OnRows<'a> = dyn Fn(usize, &[f64], &[f64]) + Sync + 'a;

/// As [`sample_rows`], also handing out the samples as they are done:
/// `on_rows(first, x, y)` gets consecutive samples from `first` (an index of the design),
/// their designs `x` and responses `y` (row-major, as [`StudySamples`] holds them), from any
/// thread, nearly in ascending order. So a caller can format and digest `samples.csv`
/// ([`csv_rows`]) while the study runs. If the study fails, what was handed out is not a
/// result.
///
/// # Errors
/// As [`sample_rows`].
pub fn sample_streaming(
    model: &SystemModel,
    base: &[f64],
    config: &StudyConfig,
    rows: Range<usize>,
    progress: &(dyn Fn(usize) + Sync),
    on_rows: &OnRows<'_>,
) -> Result<StudySamples> {
    let space = StudySpace::of(model)?;
    let x = design(&space, config)?;
    if rows.start > rows.end || rows.end > config.samples {
        return Err(StudyError::Space(format!(
            "rows {}..{} are not within the {} samples of the design",
            rows.start, rows.end, config.samples
        )));
    }
    let d = space.dim();
    let y = evaluate_rows(
        model,
        base,
        &space,
        rows.clone(),
        |k, out| out.copy_from_slice(&x[k * d..(k + 1) * d]),
        |index, source| StudyError::Sample {
            index,
            row: index + 1,
            source,
        },
        Hooks {
            progress,
            on_chunk: &|done, y| on_rows(done.start, &x[done.start * d..done.end * d], y),
        },
    )?;
    // the rows' designs, in the design's own buffer (no second copy of a 10 000 x 55
    // design to allocate and fill after the last sample)
    let mut x = x;
    x.truncate(rows.end * d);
    x.drain(..rows.start * d);
    Ok(StudySamples {
        variables: space.names.clone(),
        responses: space.responses(),
        x,
        y,
        space,
    })
}

/// The Latin hypercube of `config` over `space`, in the parameters' units (row-major).
///
/// # Errors
/// A zero sample count.
pub fn design(space: &StudySpace, config: &StudyConfig) -> Result<Vec<f64>> {
    let design = latin_hypercube(config.samples, space.dim(), config.seed)?;
    Ok(design.into_mapped(&space.bounds)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn truck() -> &'static SystemModel {
        covib_vehicle::model()
    }

    fn run_with_threads(threads: usize, config: &StudyConfig) -> StudySamples {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| sample(truck(), &truck().parameters.baseline(), config, &|_| {}).unwrap())
    }

    /// The samples handed out while the study runs are each sample once, and joined in
    /// order after the header they are `samples.csv`, for one and two threads.
    #[test]
    fn streamed_rows_are_the_csv() {
        use std::sync::Mutex;
        let config = StudyConfig {
            samples: 300,
            seed: 3,
        };
        for threads in [1, 2] {
            let got: Mutex<Vec<(usize, String)>> = Mutex::new(Vec::new());
            let space = StudySpace::of(truck()).unwrap();
            let (d, r) = (space.dim(), space.responses().len());
            let samples = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| {
                    sample_streaming(
                        truck(),
                        &truck().parameters.baseline(),
                        &config,
                        0..config.samples,
                        &|_| {},
                        &|first, x, y| {
                            assert_eq!(x.len() / d, y.len() / r);
                            got.lock().unwrap().push((first, csv_rows(x, y, d, r)));
                        },
                    )
                })
                .unwrap();
            let mut got = got.into_inner().unwrap();
            got.sort_by_key(|(first, _)| *first);
            let mut text = csv_header(&space.names, &space.responses());
            let mut next = 0;
            for (first, lines) in &got {
                assert_eq!(*first, next, "{threads} threads: no gap, no overlap");
                next += lines.lines().count();
                text.push_str(lines);
            }
            assert_eq!(next, config.samples);
            assert_eq!(text, samples.to_csv(), "{threads} threads");
        }
    }

    #[test]
    fn samples_are_the_same_for_any_thread_count() {
        let config = StudyConfig {
            samples: 97,
            seed: 7,
        };
        let one = run_with_threads(1, &config);
        let two = run_with_threads(2, &config);
        assert_eq!(one.to_csv(), two.to_csv());
        assert_eq!(one.len(), 97);
        assert_eq!(one.variables.len(), 55);
    }

    #[test]
    fn samples_stay_in_bounds_and_match_a_direct_analysis() {
        let s = run_with_threads(
            2,
            &StudyConfig {
                samples: 20,
                seed: 3,
            },
        );
        let d = s.variables.len();
        let list = truck().parameters.list();
        for i in [0, 11, 19] {
            let mut p = truck().parameters.baseline();
            for (&k, &x) in s.space.index.iter().zip(&s.x[i * d..(i + 1) * d]) {
                assert!(
                    x >= list[k].lower() && x <= list[k].upper(),
                    "{} = {x}",
                    list[k].name
                );
                p[k] = x;
            }
            // The reference path (nalgebra's Schur form) against the study's fast path.
            let ev = truck().evaluate(&p).unwrap();
            let c = truck().coupling_analysis(&ev).unwrap().unwrap();
            let lambda = c.lambda.unwrap();
            let want = [c.gamma[0], c.gamma[1], lambda[0], lambda[1]];
            for (a, b) in want.iter().zip(&s.y[i * 4..i * 4 + 4]) {
                assert!((a - b).abs() <= 1e-9 * a.abs(), "{a} vs {b}");
            }
        }
    }

    #[test]
    fn csv_has_a_header_and_one_row_per_sample() {
        let s = run_with_threads(
            1,
            &StudyConfig {
                samples: 5,
                seed: 1,
            },
        );
        let csv = s.to_csv();
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 6);
        assert!(lines[0].starts_with("l1,l2,"));
        assert!(lines[0].ends_with(",gamma_cab,gamma_car,lambda_cab,lambda_car"));
        assert_eq!(lines[1].split(',').count(), 59);
    }

    /// The parallel blocks of `to_csv` join to the rows formatted one after the other, in
    /// order, for more rows than one block and any thread count.
    #[test]
    fn csv_blocks_join_in_row_order() {
        let n = 2 * CSV_BLOCK_ROWS + 17;
        let s = StudySamples {
            variables: vec!["a".into(), "b".into()],
            responses: vec!["gamma_x".into(), "lambda_x".into()],
            x: (0..2 * n).map(|k| k as f64 / 3.0).collect(),
            y: (0..2 * n).map(|k| 1e-7 * k as f64).collect(),
            space: crate::space::StudySpace::of(truck()).unwrap(),
        };
        let mut want = String::from("a,b,gamma_x,lambda_x\n");
        for i in 0..n {
            let (x, y) = (&s.x[2 * i..2 * i + 2], &s.y[2 * i..2 * i + 2]);
            want += &format!("{},{},{},{}\n", x[0], x[1], y[0], y[1]);
        }
        for threads in [1, 2, 3] {
            let got = rayon::ThreadPoolBuilder::new()
                .num_threads(threads)
                .build()
                .unwrap()
                .install(|| s.to_csv());
            assert_eq!(got, want, "{threads} threads");
        }
    }

    #[test]
    fn zero_samples_is_an_error() {
        let e = sample(
            truck(),
            &truck().parameters.baseline(),
            &StudyConfig {
                samples: 0,
                seed: 1,
            },
            &|_| {},
        )
        .unwrap_err();
        assert!(matches!(e, StudyError::Doe(_)), "{e}");
    }
}
