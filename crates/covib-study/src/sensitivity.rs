//! Variance-based global sensitivity of every `γ_i` and `λ_i` over the study space: Sobol
//! indices from covib-doe's Saltelli design and estimators.
//!
//! The study variables are independent and uniform on their bounds. For base size `N` the
//! Saltelli design has `N (d + 2)` rows (`A`, the `d` matrices `A_B^(i)`, `B`, base point by
//! base point); each row is one coupling analysis. With `V` the variance of the outputs at
//! `A` and `B`:
//!
//! - first order (Saltelli et al. 2010, Comput. Phys. Commun. 181, Table 2 (b)):
//!   `S1_i = (1/N) Σ_j f(B)_j (f(A_B^(i))_j − f(A)_j) / V`, the share of `V` that `x_i`
//!   explains alone;
//! - total (Jansen 1999, Comput. Phys. Commun. 117): `ST_i = (1/2N) Σ_j (f(A)_j −
//!   f(A_B^(i))_j)² / V`, the share that involves `x_i` at all, interactions included;
//! - 95 % intervals: `1.96 ×` the standard deviation of the estimates over seeded bootstrap
//!   resamples of the base points.
//!
//! `Σ S1_i ≤ 1` and `ST_i ≥ S1_i` hold for the true indices; the estimates obey them up to
//! their intervals.

use std::ops::Range;

use covib_doe::{RowKind, SaltelliDesign, SobolIndices, SobolOptions, sobol_indices};
use covib_system::SystemModel;

use crate::error::{Result, StudyError};
use crate::evaluate::{Hooks, evaluate_rows};
use crate::space::StudySpace;

/// Settings of a sensitivity study. The same settings give the same numbers on every
/// machine and for any number of threads.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensitivityConfig {
    /// The base size `N` (the design has `N (d + 2)` rows; a power of two keeps the
    /// balance of the Sobol' net).
    pub samples: usize,
    /// Seed of the scrambled Sobol' sequence and of the bootstrap.
    pub seed: u64,
    /// Bootstrap resamples for the intervals.
    pub resamples: usize,
}

impl SensitivityConfig {
    /// `samples` and `seed` with 1000 bootstrap resamples.
    pub fn new(samples: usize, seed: u64) -> Self {
        Self {
            samples,
            seed,
            resamples: SobolOptions::default().resamples,
        }
    }
}

/// The Sobol indices of every output.
#[derive(Debug, Clone, PartialEq)]
pub struct Sensitivity {
    /// The study variables, in file order.
    pub parameters: Vec<String>,
    /// The outputs: every `gamma_LABEL`, then every `lambda_LABEL`.
    pub outputs: Vec<String>,
    /// One set of indices per output, in `outputs` order.
    pub indices: Vec<SobolIndices>,
    /// The settings.
    pub config: SensitivityConfig,
}

impl Sensitivity {
    /// Number of model evaluations, `N (d + 2)`.
    pub fn evaluations(&self) -> usize {
        self.config.samples * (self.parameters.len() + 2)
    }

    /// The parameters of output `k` ordered by `ST`, largest first (ties by name).
    pub fn by_total(&self, k: usize) -> Vec<usize> {
        let st = &self.indices[k].st;
        let mut order: Vec<usize> = (0..self.parameters.len()).collect();
        order.sort_by(|&a, &b| {
            st[b]
                .total_cmp(&st[a])
                .then(self.parameters[a].cmp(&self.parameters[b]))
        });
        order
    }

    /// `indices.csv`: `output,parameter,S1,S1_conf,ST,ST_conf`, outputs in order, parameters
    /// in file order; shortest round-trip numbers.
    pub fn to_csv(&self) -> String {
        let mut s = String::from("output,parameter,S1,S1_conf,ST,ST_conf\n");
        for (o, ix) in self.outputs.iter().zip(&self.indices) {
            for (i, p) in self.parameters.iter().enumerate() {
                s.push_str(&format!(
                    "{o},{p},{},{},{},{}\n",
                    ix.s1[i], ix.s1_conf[i], ix.st[i], ix.st_conf[i]
                ));
            }
        }
        s
    }
}

/// The Saltelli design of `config` over `space`.
///
/// # Errors
/// A base size outside `2..=65536`.
pub fn saltelli_design(space: &StudySpace, config: &SensitivityConfig) -> Result<SaltelliDesign> {
    Ok(SaltelliDesign::new(
        &space.bounds,
        config.samples,
        config.seed,
    )?)
}

/// `γ` and `λ` (row-major, as [`crate::StudySamples::y`]) at the rows `rows` of `design`, in
/// parallel, with the other parameters at `base`.
///
/// # Errors
/// The analysis of the first failing row (in design order), named by its index and its
/// place in the design; a coupling set that is not stable there names the eigenvalue.
pub fn evaluate_saltelli(
    model: &SystemModel,
    base: &[f64],
    space: &StudySpace,
    design: &SaltelliDesign,
    rows: Range<usize>,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<f64>> {
    if rows.start > rows.end || rows.end > design.n_rows() {
        return Err(StudyError::Space(format!(
            "rows {}..{} are not within the {} rows of the Saltelli design",
            rows.start,
            rows.end,
            design.n_rows()
        )));
    }
    evaluate_rows(
        model,
        base,
        space,
        rows,
        // In range and of length d by construction.
        |k, x| {
            let _ = design.row(k, x);
        },
        |index, source| StudyError::DesignRow {
            index,
            what: describe(design.kind(index), &space.names),
            source,
        },
        Hooks {
            progress,
            on_chunk: &|_, _| {},
        },
    )
}

/// Where row `kind` of the design comes from, for people.
fn describe(kind: RowKind, names: &[String]) -> String {
    match kind {
        RowKind::A { j } => format!("base point {j}, matrix A"),
        RowKind::B { j } => format!("base point {j}, matrix B"),
        RowKind::AB { i, j } => format!(
            "base point {j}, matrix A_B^({}): A with {} from B",
            i + 1,
            names[i]
        ),
    }
}

/// The Sobol indices of every output from `y`, the responses at every row of the design
/// in its order (`N (d + 2)` rows).
///
/// # Errors
/// A length that is not the design's, or an output that is constant over the design.
pub fn sobol(space: &StudySpace, y: &[f64], config: &SensitivityConfig) -> Result<Sensitivity> {
    let outputs = space.responses();
    let r = outputs.len();
    let opts = SobolOptions {
        resamples: config.resamples,
        seed: config.seed,
    };
    let mut column = Vec::with_capacity(y.len() / r.max(1));
    let mut indices = Vec::with_capacity(r);
    for (k, name) in outputs.iter().enumerate() {
        column.clear();
        column.extend(y.iter().skip(k).step_by(r));
        let ix =
            sobol_indices(space.dim(), &column, &opts).map_err(|source| StudyError::Indices {
                output: name.clone(),
                source,
            })?;
        indices.push(ix);
    }
    Ok(Sensitivity {
        parameters: space.names.clone(),
        outputs,
        indices,
        config: *config,
    })
}

/// The whole sensitivity study of `model` around `base`: the design, every row's `γ` and
/// `λ`, and the indices.
///
/// # Errors
/// As [`saltelli_design`], [`evaluate_saltelli`] and [`sobol`].
pub fn sensitivity(
    model: &SystemModel,
    base: &[f64],
    config: &SensitivityConfig,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Sensitivity> {
    let space = StudySpace::of(model)?;
    let design = saltelli_design(&space, config)?;
    let y = evaluate_saltelli(model, base, &space, &design, 0..design.n_rows(), progress)?;
    sobol(&space, &y, config)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn truck() -> &'static SystemModel {
        covib_vehicle::model()
    }

    /// Sharded evaluation is the single evaluation, bit for bit, and one thread gives what
    /// two give.
    #[test]
    fn shards_and_threads_do_not_change_a_bit() {
        let m = truck();
        let space = StudySpace::of(m).unwrap();
        let config = SensitivityConfig::new(4, 9);
        let design = saltelli_design(&space, &config).unwrap();
        let rows = design.n_rows();
        assert_eq!(rows, 4 * 57);
        let base = m.parameters.baseline();
        let pool = |t| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .unwrap()
        };
        let whole = pool(2)
            .install(|| evaluate_saltelli(m, &base, &space, &design, 0..rows, &|_| {}).unwrap());
        let mut parts = Vec::new();
        for r in [0..50, 50..51, 51..rows] {
            parts.extend(
                pool(1)
                    .install(|| evaluate_saltelli(m, &base, &space, &design, r, &|_| {}).unwrap()),
            );
        }
        assert!(
            whole
                .iter()
                .zip(&parts)
                .all(|(a, b)| a.to_bits() == b.to_bits())
        );
        assert_eq!(whole.len(), parts.len());
    }

    /// On a system whose coupling set is undamped, the first row fails, named with the
    /// eigenvalue.
    #[test]
    fn an_unstable_system_names_the_row_and_the_eigenvalue() {
        let text = r#"
[parameters]
k = { value = 1.0e5, bounds = [0.9e5, 1.1e5], study = true, quantity = "stiffness" }
[coupling]
base = "frame"
subsystems = { machine = ["machine"] }
[[body]]
name = "machine"
mass = 100
cg = [0, 0, 1]
dofs = ["z"]
[[body]]
name = "frame"
mass = 300
cg = [0, 0, 0.5]
dofs = ["z"]
[[mount]]
name = "upper"
from = "machine"
to = "frame"
at = [0, 0, 0.8]
stiffness = [0, 0, "k"]
[[mount]]
name = "lower"
from = "frame"
to = "ground"
at = [0, 0, 0]
stiffness = [0, 0, 3e5]
"#;
        let m = covib_system::read(text, covib_system::Format::Toml, "undamped.toml").unwrap();
        let e = sensitivity(
            &m,
            &m.parameters.baseline(),
            &SensitivityConfig::new(4, 1),
            &|_| {},
        )
        .unwrap_err();
        let msg = e.to_string();
        assert!(matches!(e, StudyError::DesignRow { index: 0, .. }), "{msg}");
        assert!(msg.contains("base point 0, matrix A"), "{msg}");
        assert!(msg.contains("eigenvalue"), "{msg}");
    }

    /// The indices of a constant output are an error naming the output.
    #[test]
    fn a_constant_output_is_named() {
        let space = StudySpace::of(truck()).unwrap();
        let config = SensitivityConfig::new(2, 0);
        let y = vec![1.0; 2 * 57 * 4];
        let e = sobol(&space, &y, &config).unwrap_err().to_string();
        assert!(e.starts_with("the Sobol indices of gamma_cab"), "{e}");
    }
}
