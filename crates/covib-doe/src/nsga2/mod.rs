//! NSGA-II: multi-objective minimization over box bounds with inequality constraints
//! (Deb, Pratap, Agarwal & Meyarivan 2002, "A fast and elitist multiobjective genetic
//! algorithm: NSGA-II", IEEE Trans. Evol. Comput. 6(2), 182-197).
//!
//! The main loop (§III-C): a random initial population `P_0` of `N` designs, uniform in
//! the bounds; each generation makes `N` offspring `Q_t` by binary tournaments with the
//! crowded-comparison operator ([`selection`]), simulated binary crossover and
//! polynomial mutation ([`variation`]), evaluates them, and keeps the best `N` of
//! `P_t ∪ Q_t` by the fast non-dominated sort ([`dominance`]) and the crowding distance
//! ([`crowding`]). Constraints `g_k(x) ≤ 0` enter through constrained domination (§VI;
//! Deb 2000, "An efficient constraint handling method for genetic algorithms", Comput.
//! Methods Appl. Mech. Eng. 186): feasible before infeasible, infeasible designs by
//! their overall violation `Σ_k max(0, g_k)`.
//!
//! Evaluation: the caller's pure function is called for a whole generation at once, in
//! parallel (rayon), and the results are gathered in population order; the random
//! numbers are all drawn on one thread from one ChaCha8 stream, in a fixed order. The
//! result is therefore the same, bit for bit, for any number of threads.

mod crowding;
mod dominance;
mod selection;
mod variation;

use crate::error::DoeError;
use crate::interval::{Interval, check_bounds};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rayon::prelude::*;
use selection::{Ranking, survivors};
use serde::{Deserialize, Serialize};

/// Settings of [`nsga2`]. Defaults are those of Deb et al. 2002, §V, except the sizes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Nsga2Config {
    /// Population size `N` (even, at least 4; default 100).
    pub population: usize,
    /// Generations after the initial population (at least 1; default 100). The function
    /// is evaluated `N (generations + 1)` times.
    pub generations: usize,
    /// Probability that a pair of parents is crossed (default 0.9).
    pub crossover_probability: f64,
    /// Distribution index `η_c` of simulated binary crossover (default 20).
    pub eta_crossover: f64,
    /// Probability that a variable is mutated; `None` means `1/n` for `n` variables
    /// (the default).
    pub mutation_probability: Option<f64>,
    /// Distribution index `η_m` of polynomial mutation (default 20).
    pub eta_mutation: f64,
    /// Seed of everything random.
    pub seed: u64,
}

impl Default for Nsga2Config {
    fn default() -> Self {
        Self {
            population: 100,
            generations: 100,
            crossover_probability: 0.9,
            eta_crossover: 20.0,
            mutation_probability: None,
            eta_mutation: 20.0,
            seed: 0,
        }
    }
}

/// The shape of the problem: `n` variables in their bounds, `m` objectives to minimize,
/// `k` constraints `g(x) ≤ 0`.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// Bounds of the variables.
    pub bounds: Vec<Interval>,
    /// Number of objectives `m` (at least 1).
    pub n_objectives: usize,
    /// Number of constraints `k` (0 for none).
    pub n_constraints: usize,
}

/// What can go wrong in [`nsga2`]: bad settings, or the caller's function at one design.
#[derive(Debug, thiserror::Error)]
pub enum Nsga2Error<E> {
    /// A setting or the problem's shape is invalid.
    #[error(transparent)]
    Setup(#[from] DoeError),
    /// The caller's function failed at a design.
    #[error("evaluation of design {index} of generation {generation} failed (x = {x:?}): {source}")]
    Evaluation {
        /// Generation (0: the initial population).
        generation: usize,
        /// Position of the design in that generation's batch.
        index: usize,
        /// The design.
        x: Vec<f64>,
        /// The caller's error.
        source: E,
    },
    /// The caller's function returned a NaN or infinite objective or constraint.
    #[error(
        "design {index} of generation {generation} (x = {x:?}): {what} {which} is {value}, \
         values must be finite"
    )]
    NonFinite {
        /// Generation (0: the initial population).
        generation: usize,
        /// Position of the design in that generation's batch.
        index: usize,
        /// The design.
        x: Vec<f64>,
        /// "objective" or "constraint".
        what: &'static str,
        /// Which objective or constraint.
        which: usize,
        /// The value.
        value: f64,
    },
}

/// The final non-dominated feasible designs, sorted by their objectives
/// lexicographically (then by the design, for exact ties), duplicates removed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ParetoFront {
    n_vars: usize,
    n_objectives: usize,
    n_constraints: usize,
    x: Vec<f64>,
    objectives: Vec<f64>,
    constraints: Vec<f64>,
    evaluations: usize,
}

impl ParetoFront {
    /// Number of designs on the front (0 if the last population had no feasible one).
    pub fn len(&self) -> usize {
        self.objectives.len() / self.n_objectives
    }

    /// Whether no feasible design was found.
    pub fn is_empty(&self) -> bool {
        self.objectives.is_empty()
    }

    /// Number of variables.
    pub fn n_vars(&self) -> usize {
        self.n_vars
    }

    /// Number of objectives.
    pub fn n_objectives(&self) -> usize {
        self.n_objectives
    }

    /// Number of constraints.
    pub fn n_constraints(&self) -> usize {
        self.n_constraints
    }

    /// The designs, row-major `len × n_vars`.
    pub fn x(&self) -> &[f64] {
        &self.x
    }

    /// The objectives, row-major `len × n_objectives`.
    pub fn objectives(&self) -> &[f64] {
        &self.objectives
    }

    /// The constraint values `g_k`, row-major `len × n_constraints` (all `≤ 0`).
    pub fn constraints(&self) -> &[f64] {
        &self.constraints
    }

    /// Design `i`, its objectives and its constraint values.
    pub fn get(&self, i: usize) -> (&[f64], &[f64], &[f64]) {
        let (n, m, k) = (self.n_vars, self.n_objectives, self.n_constraints);
        (
            &self.x[i * n..(i + 1) * n],
            &self.objectives[i * m..(i + 1) * m],
            &self.constraints[i * k..(i + 1) * k],
        )
    }

    /// Function evaluations made, `N (generations + 1)`.
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }
}

/// One population: designs, objectives, constraint values and overall violations.
#[derive(Debug, Clone, Default)]
struct Population {
    x: Vec<f64>,
    f: Vec<f64>,
    g: Vec<f64>,
    cv: Vec<f64>,
}

impl Population {
    fn len(&self) -> usize {
        self.cv.len()
    }

    fn append(&mut self, other: Population) {
        self.x.extend(other.x);
        self.f.extend(other.f);
        self.g.extend(other.g);
        self.cv.extend(other.cv);
    }

    fn select(&self, idx: &[usize], p: &Problem) -> Population {
        let (n, m, k) = (p.bounds.len(), p.n_objectives, p.n_constraints);
        let gather = |v: &[f64], w: usize| -> Vec<f64> {
            idx.iter()
                .flat_map(|&i| v[i * w..(i + 1) * w].iter().copied())
                .collect()
        };
        Population {
            x: gather(&self.x, n),
            f: gather(&self.f, m),
            g: gather(&self.g, k),
            cv: idx.iter().map(|&i| self.cv[i]).collect(),
        }
    }
}

/// Runs NSGA-II on `problem` with the caller's function
/// `eval(x, objectives, constraints)`, which writes the `m` objectives (to minimize) and
/// the `k` constraint values (`g ≤ 0` is feasible) of design `x`.
///
/// `eval` must be pure: it is called from several threads, a generation at a time.
///
/// # Errors
/// Invalid settings or problem ([`Nsga2Error::Setup`]: empty or invalid bounds, zero
/// objectives, a population that is odd or below 4, zero generations, probabilities
/// outside `[0, 1]`, negative or non-finite distribution indices); the first design, in
/// population order, at which `eval` fails or returns a non-finite value.
pub fn nsga2<E, F>(
    problem: &Problem,
    config: &Nsga2Config,
    eval: F,
) -> Result<ParetoFront, Nsga2Error<E>>
where
    E: Send,
    F: Fn(&[f64], &mut [f64], &mut [f64]) -> Result<(), E> + Sync,
{
    nsga2_blocks(problem, config, 1, |x, f, g| {
        eval(x, f, g).map_err(|e| (0, e))
    })
}

/// [`nsga2`] with the designs of a generation handed to `eval` in blocks of up to `block`
/// (for a caller that evaluates several designs at once faster than one at a time):
/// `eval(xs, objectives, constraints)` receives the row-major designs `xs` of one block
/// and writes their objectives (`m` per design) and constraint values (`k` per design),
/// row-major; on failure it returns the position in the block of the first design that
/// failed, with the error. Rows after a failing one need not be written.
///
/// The result is that of [`nsga2`] with the same function applied row by row, for any
/// block size and thread count, as long as each design's values do not depend on the
/// other designs of its block.
///
/// # Errors
/// As [`nsga2`]; a `block` of zero is a setup error.
pub fn nsga2_blocks<E, F>(
    problem: &Problem,
    config: &Nsga2Config,
    block: usize,
    eval: F,
) -> Result<ParetoFront, Nsga2Error<E>>
where
    E: Send,
    F: Fn(&[f64], &mut [f64], &mut [f64]) -> Result<(), (usize, E)> + Sync,
{
    if block == 0 {
        return Err(DoeError::ZeroSize {
            what: "evaluation block",
        }
        .into());
    }
    let p_mut = check(problem, config)?;
    let (n, big_n) = (problem.bounds.len(), config.population);
    let mut rng = ChaCha8Rng::seed_from_u64(config.seed);
    let x0: Vec<f64> = (0..big_n * n)
        .map(|q| {
            let b = &problem.bounds[q % n];
            b.from_fraction(rng.random::<f64>())
        })
        .collect();
    let mut pop = evaluate(problem, x0, 0, block, &eval)?;
    let (mut ranking, _) = Ranking::of(&pop.f, &pop.cv, problem.n_objectives);
    for generation in 1..=config.generations {
        let children = offspring(&pop, &ranking, problem, config, p_mut, &mut rng);
        let q = evaluate(problem, children, generation, block, &eval)?;
        pop.append(q);
        let (r, fronts) = Ranking::of(&pop.f, &pop.cv, problem.n_objectives);
        let keep = survivors(&fronts, &r, big_n);
        pop = pop.select(&keep, problem);
        ranking = Ranking {
            rank: keep.iter().map(|&i| r.rank[i]).collect(),
            crowding: keep.iter().map(|&i| r.crowding[i]).collect(),
        };
    }
    Ok(front_of(
        &pop,
        &ranking,
        problem,
        big_n * (config.generations + 1),
    ))
}

/// Validates the settings; returns the mutation probability.
fn check(problem: &Problem, c: &Nsga2Config) -> Result<f64, DoeError> {
    check_bounds(&problem.bounds)?;
    if problem.n_objectives == 0 {
        return Err(DoeError::ZeroSize {
            what: "number of objectives",
        });
    }
    if c.population < 4 || !c.population.is_multiple_of(2) {
        return Err(DoeError::InvalidParameter {
            name: "population",
            value: c.population as f64,
            allowed: "an even integer ≥ 4",
        });
    }
    if c.generations == 0 {
        return Err(DoeError::ZeroSize {
            what: "number of generations",
        });
    }
    let p_mut = c
        .mutation_probability
        .unwrap_or(1.0 / problem.bounds.len() as f64);
    for (name, v) in [
        ("crossover_probability", c.crossover_probability),
        ("mutation_probability", p_mut),
    ] {
        if !(0.0..=1.0).contains(&v) {
            return Err(DoeError::InvalidParameter {
                name,
                value: v,
                allowed: "in [0, 1]",
            });
        }
    }
    for (name, v) in [
        ("eta_crossover", c.eta_crossover),
        ("eta_mutation", c.eta_mutation),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(DoeError::InvalidParameter {
                name,
                value: v,
                allowed: "finite and ≥ 0",
            });
        }
    }
    Ok(p_mut)
}

/// `N` offspring of `pop`: for each pair, two tournaments pick the parents, which are
/// crossed with probability `p_c` (else copied), and both children are mutated.
fn offspring(
    pop: &Population,
    ranking: &Ranking,
    problem: &Problem,
    c: &Nsga2Config,
    p_mut: f64,
    rng: &mut ChaCha8Rng,
) -> Vec<f64> {
    let n = problem.bounds.len();
    let mut x = vec![0.0; pop.len() * n];
    for pair in x.chunks_exact_mut(2 * n) {
        let (c1, c2) = pair.split_at_mut(n);
        let (a, b) = (ranking.tournament(rng), ranking.tournament(rng));
        c1.copy_from_slice(&pop.x[a * n..(a + 1) * n]);
        c2.copy_from_slice(&pop.x[b * n..(b + 1) * n]);
        if rng.random_bool(c.crossover_probability) {
            variation::sbx(c1, c2, &problem.bounds, c.eta_crossover, rng);
        }
        variation::polynomial_mutation(c1, &problem.bounds, p_mut, c.eta_mutation, rng);
        variation::polynomial_mutation(c2, &problem.bounds, p_mut, c.eta_mutation, rng);
    }
    x
}

/// Evaluates the designs `x` (row-major) in parallel, `block` designs per call of `eval`,
/// results in population order; the first failure in that order is the error.
fn evaluate<E, F>(
    problem: &Problem,
    x: Vec<f64>,
    generation: usize,
    block: usize,
    eval: &F,
) -> Result<Population, Nsga2Error<E>>
where
    E: Send,
    F: Fn(&[f64], &mut [f64], &mut [f64]) -> Result<(), (usize, E)> + Sync,
{
    let (n, m, k) = (
        problem.bounds.len(),
        problem.n_objectives,
        problem.n_constraints,
    );
    let len = x.len() / n;
    // A chunk length of at least 1 for rayon; with k = 0 the slices passed are empty.
    let kc = k.max(1);
    let mut f = vec![0.0; len * m];
    let mut g = vec![0.0; len * kc];
    // per block: its first failure (index in the generation, error), if any; a block's
    // k·rows constraint values are its rows of k (kc = k when k > 0)
    let failures: Vec<Option<(usize, E)>> = x
        .par_chunks(n * block)
        .zip(f.par_chunks_mut(m * block))
        .zip(g.par_chunks_mut(kc * block))
        .enumerate()
        .map(|(b, ((xb, fb), gb))| {
            let rows = xb.len() / n;
            let gb = &mut gb[..rows * k];
            eval(xb, fb, gb)
                .err()
                .map(|(j, e)| (b * block + j.min(rows - 1), e))
        })
        .collect();
    // the blocks' failures in block order: the first is the first in population order
    let mut first_failure = failures.into_iter().flatten().next();
    let design = |i: usize| x[i * n..(i + 1) * n].to_vec();
    for index in 0..len {
        if first_failure.as_ref().is_some_and(|(i, _)| *i == index) {
            let (_, source) = first_failure.take().expect("checked just above");
            return Err(Nsga2Error::Evaluation {
                generation,
                index,
                x: design(index),
                source,
            });
        }
        for (what, vals) in [
            ("objective", &f[index * m..(index + 1) * m]),
            ("constraint", &g[index * kc..index * kc + k]),
        ] {
            if let Some(which) = vals.iter().position(|v| !v.is_finite()) {
                return Err(Nsga2Error::NonFinite {
                    generation,
                    index,
                    x: design(index),
                    what,
                    which,
                    value: vals[which],
                });
            }
        }
    }
    if k == 0 {
        g.clear();
    }
    let cv = (0..len)
        .map(|i| g[i * k..(i + 1) * k].iter().map(|v| v.max(0.0)).sum())
        .collect();
    Ok(Population { x, f, g, cv })
}

/// The feasible rank-0 designs of the final population, without duplicates, sorted.
fn front_of(
    pop: &Population,
    ranking: &Ranking,
    problem: &Problem,
    evaluations: usize,
) -> ParetoFront {
    let (n, m) = (problem.bounds.len(), problem.n_objectives);
    let mut idx: Vec<usize> = (0..pop.len())
        .filter(|&i| ranking.rank[i] == 0 && pop.cv[i] == 0.0)
        .collect();
    let key = |i: usize| {
        pop.f[i * m..(i + 1) * m]
            .iter()
            .chain(&pop.x[i * n..(i + 1) * n])
            .copied()
    };
    let cmp = |a: &usize, b: &usize| {
        key(*a)
            .zip(key(*b))
            .map(|(u, v)| u.total_cmp(&v))
            .find(|o| o.is_ne())
            .unwrap_or(std::cmp::Ordering::Equal)
    };
    idx.sort_by(cmp);
    idx.dedup_by(|a, b| cmp(a, b).is_eq());
    let sel = pop.select(&idx, problem);
    ParetoFront {
        n_vars: n,
        n_objectives: m,
        n_constraints: problem.n_constraints,
        x: sel.x,
        objectives: sel.f,
        constraints: sel.g,
        evaluations,
    }
}
