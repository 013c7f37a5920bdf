//! The quadratic-regression contributions of the study variables to every `γ` (paper
//! §4.4, Table 2).

use covib_doe::{QuadraticOptions, QuadraticSurface, contributions, fit_quadratic, ranks};

use crate::error::Result;
use crate::sample::StudySamples;

/// One study variable's contribution to every `γ_i`.
#[derive(Debug, Clone, PartialEq)]
pub struct ContributionRow {
    /// The variable.
    pub name: String,
    /// Contribution to each `γ_i` (subsystem order), %.
    pub pct: Vec<f64>,
    /// Rank for each `γ_i` (1 = largest).
    pub rank: Vec<usize>,
}

/// The contribution analysis: the surfaces and every variable's share.
#[derive(Debug, Clone, PartialEq)]
pub struct ContributionStudy {
    /// The subsystems' labels, in column order.
    pub labels: Vec<String>,
    /// One row per study variable, in file order.
    pub rows: Vec<ContributionRow>,
    /// Per `γ_i`: the surface fitted on all samples (its coefficients give the
    /// contributions, as the paper's).
    pub surfaces: Vec<QuadraticSurface>,
    /// Per `γ_i`: a separate fit on 80 % of the samples, for the error on the held-out 20 %.
    pub holdout: Vec<QuadraticSurface>,
}

/// Fits the full quadratic model of every `γ_i` over the scaled study variables and derives
/// each variable's contribution; a second fit per output on 80 % of the samples (seeded
/// split) gives the held-out error.
///
/// # Errors
/// Too few samples for the quadratic terms, or a rank-deficient fit.
pub fn contribution_study(s: &StudySamples, seed: u64) -> Result<ContributionStudy> {
    let d = s.variables.len();
    let bounds = &s.space.bounds;
    let all = QuadraticOptions {
        holdout_fraction: 0.0,
        seed,
    };
    let split = QuadraticOptions {
        holdout_fraction: 0.2,
        seed,
    };
    let n = s.subsystems();
    let mut surfaces = Vec::with_capacity(n);
    let mut holdout = Vec::with_capacity(n);
    let mut pct = Vec::with_capacity(n);
    for k in 0..n {
        let y = s.response(k);
        let surface = fit_quadratic(&s.x, &y, bounds, &all)?;
        pct.push(contributions(d, surface.coefficients())?);
        surfaces.push(surface);
        holdout.push(fit_quadratic(&s.x, &y, bounds, &split)?);
    }
    let rank: Vec<Vec<usize>> = pct.iter().map(|c| ranks(c)).collect();
    let rows = (0..d)
        .map(|i| ContributionRow {
            name: s.variables[i].clone(),
            pct: pct.iter().map(|c| c[i]).collect(),
            rank: rank.iter().map(|r| r[i]).collect(),
        })
        .collect();
    Ok(ContributionStudy {
        labels: s.space.labels.clone(),
        rows,
        surfaces,
        holdout,
    })
}
