//! Multi-objective design: NSGA-II (covib-doe's [`covib_doe::nsga2_blocks`]) over the
//! study variables within their bounds, on any outputs of [`OutputSet`], with constraints
//! on outputs. Each generation is evaluated in blocks of designs, γ and λ through the
//! batched coupling path (as `covib study` and `covib sensitivity` do).
//!
//! An objective is minimized as it is and maximized as its negative; a constraint
//! `OUT <= V` is `g = OUT − V ≤ 0`, `OUT >= V` is `g = V − OUT ≤ 0`, handled by constrained
//! domination (Deb et al. 2002, §VI: feasible designs first, infeasible ones by their
//! summed violation `Σ max(0, g_k)`, in the outputs' own units). The result is the final
//! population's non-dominated feasible designs with every objective and constrained output
//! recomputed at each, and the front's hypervolume against a stated reference point: each
//! objective's worst value on the front, moved a tenth of the front's range further
//! (Zitzler & Thiele 1998).

use std::sync::atomic::{AtomicUsize, Ordering};

use rayon::prelude::*;

use covib_doe::{Nsga2Config, Nsga2Error, Problem, hypervolume, nsga2_blocks};
use covib_system::SystemModel;

use crate::error::{Result, StudyError};
use crate::outputs::{Evaluator, Output, OutputSet};
use crate::space::StudySpace;

/// Designs per call of the batched evaluation: small enough that a population of 100
/// splits into blocks for every core, large enough to fill the coupling solver's lanes.
/// A design's outputs do not depend on its block, so neither does the front.
const BLOCK: usize = 16;

/// Whether an objective is minimized or maximized.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sense {
    /// Smaller is better.
    Minimize,
    /// Larger is better.
    Maximize,
}

impl Sense {
    /// `+1` to minimize, `−1` to maximize: the factor of the minimized objective.
    fn sign(self) -> f64 {
        match self {
            Sense::Minimize => 1.0,
            Sense::Maximize => -1.0,
        }
    }
}

/// One objective.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Objective {
    /// The output.
    pub output: Output,
    /// Minimized or maximized.
    pub sense: Sense,
}

/// The side of a constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Relation {
    /// `OUT <= V`.
    AtMost,
    /// `OUT >= V`.
    AtLeast,
}

/// A constraint `OUT <= V` or `OUT >= V`.
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// The output.
    pub output: Output,
    /// Its side.
    pub relation: Relation,
    /// `V`.
    pub value: f64,
    /// The constraint as given.
    pub text: String,
}

impl Constraint {
    /// Reads `OUT <= V` or `OUT >= V` (spaces optional; `V` a finite number).
    ///
    /// # Errors
    /// Another form, a `V` that is not a finite number, or an unknown output (the closest
    /// valid name suggested).
    pub fn parse(text: &str, set: &OutputSet) -> Result<Constraint> {
        let bad = |rule: String| StudyError::Constraint {
            text: text.to_string(),
            rule,
        };
        let (at, relation) = match (text.find("<="), text.find(">=")) {
            (Some(i), None) => (i, Relation::AtMost),
            (None, Some(i)) => (i, Relation::AtLeast),
            _ => {
                return Err(bad(
                    "must be `OUT <= V` or `OUT >= V` (one `<=` or `>=`, V a number)".into(),
                ));
            }
        };
        let (name, v) = (text[..at].trim(), text[at + 2..].trim());
        if name.is_empty() {
            return Err(bad("the output before the comparison is missing".into()));
        }
        let value: f64 = v
            .parse()
            .ok()
            .filter(|x: &f64| x.is_finite())
            .ok_or_else(|| bad(format!("V = `{v}` is not a finite number")))?;
        let output = set.parse(name).map_err(|e| bad(e.to_string()))?;
        Ok(Constraint {
            output,
            relation,
            value,
            text: text.to_string(),
        })
    }

    /// `g ≤ 0` is feasible.
    fn g(&self, out: f64) -> f64 {
        match self.relation {
            Relation::AtMost => out - self.value,
            Relation::AtLeast => self.value - out,
        }
    }
}

/// The objectives and constraints of an optimization.
#[derive(Debug, Clone, PartialEq)]
pub struct Goals {
    /// The objectives, in order.
    pub objectives: Vec<Objective>,
    /// The constraints, in order.
    pub constraints: Vec<Constraint>,
}

impl Goals {
    /// Checks the goals.
    ///
    /// # Errors
    /// No objective, or an output that is an objective twice (both minimized and
    /// maximized, or named twice).
    pub fn new(
        objectives: Vec<Objective>,
        constraints: Vec<Constraint>,
        set: &OutputSet,
    ) -> Result<Goals> {
        if objectives.is_empty() {
            return Err(StudyError::Objectives(
                "nothing to optimize: give at least one output to --minimize or --maximize".into(),
            ));
        }
        for (i, a) in objectives.iter().enumerate() {
            if let Some(b) = objectives[..i].iter().find(|b| b.output == a.output) {
                let name = set.name(a.output);
                return Err(StudyError::Objectives(if a.sense == b.sense {
                    format!("output `{name}` is named twice as an objective")
                } else {
                    format!(
                        "output `{name}` is both minimized and maximized: an objective has one \
                         sense"
                    )
                }));
            }
        }
        Ok(Goals {
            objectives,
            constraints,
        })
    }

    /// The columns of the result: the objectives, then the constrained outputs that are not
    /// objectives (each once).
    pub fn columns(&self) -> Vec<Output> {
        let mut cols: Vec<Output> = self.objectives.iter().map(|o| o.output).collect();
        for c in &self.constraints {
            if !cols.contains(&c.output) {
                cols.push(c.output);
            }
        }
        cols
    }
}

/// The result of [`optimize`].
#[derive(Debug, Clone, PartialEq)]
pub struct Optimum {
    /// The study variables, in file order.
    pub variables: Vec<String>,
    /// The output columns: the objectives, then the other constrained outputs.
    pub columns: Vec<String>,
    /// The objectives' senses (the first `senses.len()` columns).
    pub senses: Vec<Sense>,
    /// The non-dominated feasible designs, row-major `len × variables.len()`.
    pub x: Vec<f64>,
    /// Every column's value at each design, row-major `len × columns.len()`.
    pub values: Vec<f64>,
    /// The hypervolume of the front against [`Optimum::reference`], in the product of the
    /// objectives' units.
    pub hypervolume: f64,
    /// The reference point, one value per objective in the output's units.
    pub reference: Vec<f64>,
    /// Designs evaluated, `population × (generations + 1)`.
    pub evaluations: usize,
    /// The settings.
    pub config: Nsga2Config,
}

impl Optimum {
    /// Number of designs on the front.
    pub fn len(&self) -> usize {
        self.values.len() / self.columns.len().max(1)
    }

    /// Whether the front is empty (never, for a result of [`optimize`]).
    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Column `c` of design `i`.
    pub fn value(&self, i: usize, c: usize) -> f64 {
        self.values[i * self.columns.len() + c]
    }

    /// The design best in objective `k`.
    pub fn extreme(&self, k: usize) -> usize {
        let s = self.senses[k].sign();
        (0..self.len())
            .min_by(|&a, &b| (s * self.value(a, k)).total_cmp(&(s * self.value(b, k))))
            .unwrap_or(0)
    }

    /// `pareto.csv`: every study variable, then every column; shortest round-trip numbers.
    pub fn to_csv(&self) -> String {
        let mut s = self
            .variables
            .iter()
            .chain(&self.columns)
            .cloned()
            .collect::<Vec<_>>()
            .join(",");
        s.push('\n');
        let (d, c) = (self.variables.len(), self.columns.len());
        for i in 0..self.len() {
            let row: Vec<String> = self.x[i * d..(i + 1) * d]
                .iter()
                .chain(&self.values[i * c..(i + 1) * c])
                .map(f64::to_string)
                .collect();
            s.push_str(&row.join(","));
            s.push('\n');
        }
        s
    }
}

/// NSGA-II over the study space of `model` (the other parameters at `base`) for `goals`.
/// `progress(n)` is called with the number of designs evaluated so far, from any thread.
/// The result is the same for any number of threads.
///
/// # Errors
/// No study space; invalid settings; the analysis of a design (the first failing one of
/// its generation); no feasible design in the last generation.
pub fn optimize(
    model: &SystemModel,
    base: &[f64],
    goals: &Goals,
    config: &Nsga2Config,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Optimum> {
    let space = StudySpace::of(model)?;
    let set = OutputSet::of(model);
    let m = goals.objectives.len();
    let outputs: Vec<Output> = goals
        .objectives
        .iter()
        .map(|o| o.output)
        .chain(goals.constraints.iter().map(|c| c.output))
        .collect();
    let eval = Evaluator::new(model, &set, base, &space.index, outputs);
    let problem = Problem {
        bounds: space.bounds.clone(),
        n_objectives: m,
        n_constraints: goals.constraints.len(),
    };
    let done = AtomicUsize::new(0);
    let (d, k) = (space.dim(), goals.constraints.len());
    let front = nsga2_blocks(&problem, config, BLOCK, |xs, f, g| {
        let rows = xs.len() / d;
        let mut values = vec![0.0; rows * (m + k)];
        eval.eval_block(xs, &mut values)?;
        for (j, row) in values.chunks_exact(m + k).enumerate() {
            let (objectives, constrained) = row.split_at(m);
            for ((v, o), x) in f[j * m..(j + 1) * m]
                .iter_mut()
                .zip(&goals.objectives)
                .zip(objectives)
            {
                *v = x * o.sense.sign();
            }
            for ((v, c), x) in g[j * k..(j + 1) * k]
                .iter_mut()
                .zip(&goals.constraints)
                .zip(constrained)
            {
                *v = c.g(*x);
            }
        }
        progress(done.fetch_add(rows, Ordering::Relaxed) + rows);
        Ok(())
    })
    .map_err(|e| match e {
        Nsga2Error::Setup(e) => StudyError::Doe(e),
        Nsga2Error::Evaluation {
            generation,
            index,
            source,
            ..
        } => StudyError::Design {
            generation,
            index,
            source,
        },
        Nsga2Error::NonFinite {
            generation,
            index,
            what,
            which,
            value,
            ..
        } => StudyError::Objectives(format!(
            "design {index} of generation {generation}: {what} {which} is {value}; outputs \
             must be finite"
        )),
    })?;
    if front.is_empty() {
        return Err(StudyError::Infeasible {
            constraints: goals
                .constraints
                .iter()
                .map(|c| c.text.as_str())
                .collect::<Vec<_>>()
                .join("; "),
        });
    }
    // Every column at every front design, recomputed (a constrained output is not
    // recoverable bit for bit from g).
    let columns = goals.columns();
    let cols = Evaluator::new(model, &set, base, &space.index, columns.clone());
    let (d, c) = (space.dim(), columns.len());
    let mut values = vec![0.0; front.len() * c];
    values
        .par_chunks_mut(c)
        .zip(front.x().par_chunks(d))
        .enumerate()
        .try_for_each(|(i, (out, x))| {
            cols.eval(x, out.iter_mut())
                .map_err(|source| StudyError::Design {
                    generation: config.generations,
                    index: i,
                    source,
                })
        })?;
    let (hv, reference) = hypervolume_of(front.objectives(), m)?;
    let senses: Vec<Sense> = goals.objectives.iter().map(|o| o.sense).collect();
    Ok(Optimum {
        variables: space.names.clone(),
        columns: columns.iter().map(|&o| set.name(o)).collect(),
        reference: reference
            .iter()
            .zip(&senses)
            .map(|(r, s)| r * s.sign())
            .collect(),
        senses,
        x: front.x().to_vec(),
        values,
        hypervolume: hv,
        evaluations: front.evaluations(),
        config: *config,
    })
}

/// The hypervolume of `points` (`m` minimized objectives each) and its reference point:
/// per objective the worst value plus a tenth of the range (of its magnitude if the range
/// is zero, or 1 if that is zero too).
fn hypervolume_of(points: &[f64], m: usize) -> Result<(f64, Vec<f64>)> {
    let reference: Vec<f64> = (0..m)
        .map(|k| {
            let col = points.iter().skip(k).step_by(m);
            let lo = col.clone().copied().fold(f64::INFINITY, f64::min);
            let hi = col.copied().fold(f64::NEG_INFINITY, f64::max);
            let pad = if hi > lo {
                0.1 * (hi - lo)
            } else if hi != 0.0 {
                0.1 * hi.abs()
            } else {
                1.0
            };
            hi + pad
        })
        .collect();
    Ok((hypervolume(points, &reference)?, reference))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn set() -> OutputSet {
        OutputSet::of(covib_vehicle::model())
    }

    #[test]
    fn constraints_parse_and_name_every_mistake() {
        let s = set();
        let c = Constraint::parse("lambda_cab<=1.006", &s).unwrap();
        assert_eq!(c.output, Output::Lambda(0));
        assert_eq!(c.relation, Relation::AtMost);
        assert_eq!(c.value, 1.006);
        let c = Constraint::parse("  f1 >= -2e-1 ", &s).unwrap();
        assert_eq!(
            (c.output, c.relation, c.value),
            (Output::Frequency(0), Relation::AtLeast, -0.2)
        );
        for (text, rule) in [
            ("lambda_cab < 1", "must be `OUT <= V` or `OUT >= V`"),
            ("lambda_cab <= 1 >= 2", "must be"),
            ("lambda_cab <= one", "V = `one` is not a finite number"),
            ("lambda_cab <= inf", "is not a finite number"),
            ("<= 1", "output before the comparison is missing"),
            ("lamda_cab <= 1", "did you mean `lambda_cab`?"),
        ] {
            let e = Constraint::parse(text, &s).unwrap_err().to_string();
            assert!(e.contains(text) && e.contains(rule), "{text}: {e}");
        }
    }

    #[test]
    fn goals_refuse_an_output_both_ways() {
        let s = set();
        let o = |output, sense| Objective { output, sense };
        let e = Goals::new(
            vec![
                o(Output::Lambda(0), Sense::Minimize),
                o(Output::Lambda(0), Sense::Maximize),
            ],
            vec![],
            &s,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("`lambda_cab` is both minimized and maximized"),
            "{e}"
        );
        assert!(Goals::new(vec![], vec![], &s).is_err());
        let c = Constraint::parse("f2 <= 9", &s).unwrap();
        let g = Goals::new(
            vec![o(Output::Gamma(1), Sense::Maximize)],
            vec![c.clone(), c],
            &s,
        )
        .unwrap();
        assert_eq!(g.columns(), [Output::Gamma(1), Output::Frequency(1)]);
    }

    /// By hand: front (1, 3), (2, 2), (3, 1) → reference (3.2, 3.2), hypervolume
    /// 2.2·0.2 + 1.2·1 + 0.2·1 = 0.44 + 1.2 + 0.2 = 1.84.
    #[test]
    fn reference_point_is_a_tenth_beyond_the_worst() {
        let (hv, r) = hypervolume_of(&[1.0, 3.0, 2.0, 2.0, 3.0, 1.0], 2).unwrap();
        assert_eq!(r, [3.2, 3.2]);
        assert!((hv - 1.84).abs() < 1e-12, "{hv}");
        let (hv, r) = hypervolume_of(&[-4.0], 1).unwrap();
        assert_eq!(r, [-3.6]);
        assert!((hv - 0.4).abs() < 1e-12);
    }

    /// A small run on the truck: every front design is feasible, within the bounds, and no
    /// front design dominates another; maximizing γ_car is minimizing −γ_car.
    #[test]
    fn a_small_front_is_feasible_and_non_dominated() {
        let m = covib_vehicle::model();
        let s = set();
        let goals = Goals::new(
            vec![
                Objective {
                    output: Output::Lambda(0),
                    sense: Sense::Minimize,
                },
                Objective {
                    output: Output::Gamma(1),
                    sense: Sense::Maximize,
                },
            ],
            vec![Constraint::parse("f1 >= 1.2", &s).unwrap()],
            &s,
        )
        .unwrap();
        let config = Nsga2Config {
            population: 12,
            generations: 4,
            seed: 3,
            ..Nsga2Config::default()
        };
        let r = optimize(m, &m.parameters.baseline(), &goals, &config, &|_| {}).unwrap();
        assert_eq!(r.columns, ["lambda_cab", "gamma_car", "f1"]);
        assert_eq!(r.evaluations, 60);
        assert!(!r.is_empty());
        let space = StudySpace::of(m).unwrap();
        for i in 0..r.len() {
            assert!(r.value(i, 2) >= 1.2);
            for (x, b) in r.x[i * 55..(i + 1) * 55].iter().zip(&space.bounds) {
                assert!(*x >= b.lo && *x <= b.hi);
            }
            for j in 0..r.len() {
                let better = r.value(j, 0) <= r.value(i, 0) && r.value(j, 1) >= r.value(i, 1);
                let strictly = r.value(j, 0) < r.value(i, 0) || r.value(j, 1) > r.value(i, 1);
                assert!(!(better && strictly), "{j} dominates {i}");
            }
        }
        // The reference is beyond the worst design of each objective.
        let worst_lambda = (0..r.len()).map(|i| r.value(i, 0)).fold(f64::MIN, f64::max);
        let worst_gamma = (0..r.len()).map(|i| r.value(i, 1)).fold(f64::MAX, f64::min);
        assert!(r.reference[0] > worst_lambda && r.reference[1] < worst_gamma);
        assert!(r.hypervolume > 0.0);
    }
}
