//! The outputs a design can be judged by: every `gamma_LABEL` and `lambda_LABEL` of the
//! `[coupling]` set, and `f1, f2, …`, the whole system's undamped normal-mode frequencies
//! in ascending order (Hz, `K φ = ω² M φ`, every body, nothing held).

use std::cell::RefCell;

use covib_system::{
    Coefficients, CouplingRunner, Evaluated, SystemError, SystemModel, closest, normal_modes,
};

use crate::error::{Result, StudyError};

/// One output of a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Output {
    /// `γ` of subsystem `i` (eq 26).
    Gamma(usize),
    /// `λ` of subsystem `i` (eq 28).
    Lambda(usize),
    /// The `j`-th undamped normal-mode frequency (0-based; named `f{j+1}`), Hz.
    Frequency(usize),
}

/// The outputs of a system, by name.
#[derive(Debug, Clone, PartialEq)]
pub struct OutputSet {
    /// The subsystems' labels.
    pub labels: Vec<String>,
    /// Number of normal modes (the system's coordinates).
    pub modes: usize,
    /// The coordinates of the whole system (`body.dof`), for the error of a free mode.
    coordinates: Vec<String>,
}

impl OutputSet {
    /// The outputs of `model` (its `[coupling]` labels, if any, and one frequency per
    /// coordinate).
    pub fn of(model: &SystemModel) -> OutputSet {
        let labels = model
            .coupling
            .as_ref()
            .map(|c| c.subsystems.iter().map(|s| s.label.clone()).collect())
            .unwrap_or_default();
        let all: Vec<usize> = (0..model.bodies.len()).collect();
        let coordinates = model.coordinate_labels(&all);
        OutputSet {
            labels,
            modes: coordinates.len(),
            coordinates,
        }
    }

    /// The name of `o`: `gamma_LABEL`, `lambda_LABEL` or `fJ`.
    pub fn name(&self, o: Output) -> String {
        match o {
            Output::Gamma(i) => format!("gamma_{}", self.labels[i]),
            Output::Lambda(i) => format!("lambda_{}", self.labels[i]),
            Output::Frequency(j) => format!("f{}", j + 1),
        }
    }

    /// Every output, in the order: `gamma_*`, `lambda_*`, `f1..fn`.
    pub fn all(&self) -> Vec<Output> {
        let n = self.labels.len();
        (0..n)
            .map(Output::Gamma)
            .chain((0..n).map(Output::Lambda))
            .chain((0..self.modes).map(Output::Frequency))
            .collect()
    }

    /// The valid names for people: `gamma_cab, gamma_car, lambda_cab, lambda_car, f1 to f15`.
    pub fn valid_text(&self) -> String {
        let mut parts: Vec<String> = self
            .all()
            .into_iter()
            .filter(|o| !matches!(o, Output::Frequency(_)))
            .map(|o| self.name(o))
            .collect();
        parts.push(match self.modes {
            0 => "no frequencies".into(),
            1 => "f1".into(),
            m => format!("f1 to f{m}"),
        });
        parts.join(", ")
    }

    /// The output called `name`.
    ///
    /// # Errors
    /// [`StudyError::UnknownOutput`] with the closest valid name.
    pub fn parse(&self, name: &str) -> Result<Output> {
        let name = name.trim();
        if let Some(o) = self.all().into_iter().find(|&o| self.name(o) == name) {
            return Ok(o);
        }
        let names: Vec<String> = self.all().into_iter().map(|o| self.name(o)).collect();
        Err(StudyError::UnknownOutput {
            name: name.to_string(),
            suggestion: closest(name, names.iter().map(String::as_str)).map(str::to_string),
            valid: self.valid_text(),
        })
    }
}

/// What an evaluation needs: the coupling analysis, the normal modes, or both.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
struct Needs {
    coupling: bool,
    modes: bool,
}

/// Per-thread workspace of [`Evaluator::eval`] and [`Evaluator::eval_block`].
#[derive(Default)]
struct Work {
    runner: CouplingRunner,
    values: Vec<f64>,
    frequencies: Vec<f64>,
    /// The parameter vectors of a block.
    block: Vec<Vec<f64>>,
    /// The coupling results of a block.
    results: Vec<std::result::Result<Coefficients, SystemError>>,
}

thread_local! {
    static WORK: RefCell<Work> = RefCell::new(Work::default());
}

/// Evaluates a list of outputs at designs of the study variables, the other parameters at
/// their base values; safe to call from many threads at once (each thread keeps its own
/// workspace).
pub(crate) struct Evaluator<'a> {
    model: &'a SystemModel,
    set: &'a OutputSet,
    base: &'a [f64],
    index: &'a [usize],
    outputs: Vec<Output>,
    needs: Needs,
}

impl<'a> Evaluator<'a> {
    /// `outputs` of `model` at designs of the parameters `index`, the rest at `base`.
    pub(crate) fn new(
        model: &'a SystemModel,
        set: &'a OutputSet,
        base: &'a [f64],
        index: &'a [usize],
        outputs: Vec<Output>,
    ) -> Self {
        let needs = Needs {
            coupling: outputs
                .iter()
                .any(|o| matches!(o, Output::Gamma(_) | Output::Lambda(_))),
            modes: outputs.iter().any(|o| matches!(o, Output::Frequency(_))),
        };
        Evaluator {
            model,
            set,
            base,
            index,
            outputs,
            needs,
        }
    }

    /// The values of the outputs at the design `x` (one value per study variable) into
    /// `out` (one slot per output, in order).
    ///
    /// # Errors
    /// A broken rule at these values, a free mode, or a coupling error (a coupling set
    /// that is not stable names the eigenvalue).
    pub(crate) fn eval<'o>(
        &self,
        x: &[f64],
        out: impl IntoIterator<Item = &'o mut f64>,
    ) -> std::result::Result<(), SystemError> {
        WORK.with(|w| {
            let mut w = w.borrow_mut();
            let w = &mut *w;
            w.values.clear();
            w.values.extend_from_slice(self.base);
            for (&p, &v) in self.index.iter().zip(x) {
                w.values[p] = v;
            }
            let ev = self.model.evaluate(&w.values)?;
            if self.needs.modes {
                self.frequencies_into(&ev, &mut w.frequencies)?;
            }
            let coefficients = if self.needs.coupling {
                Some(w.runner.coefficients_evaluated(self.model, &ev)?)
            } else {
                None
            };
            self.fill(out, coefficients, &w.frequencies);
            Ok(())
        })
    }

    /// The output values from the coupling coefficients and the frequencies of one design.
    fn fill<'o>(
        &self,
        out: impl IntoIterator<Item = &'o mut f64>,
        coefficients: Option<&Coefficients>,
        frequencies: &[f64],
    ) {
        for (o, v) in self.outputs.iter().zip(out) {
            *v = match (*o, coefficients) {
                (Output::Gamma(i), Some(c)) => c.gamma[i],
                (Output::Lambda(i), Some(c)) => c.lambda[i],
                (Output::Frequency(j), _) => frequencies[j],
                // `needs` covers every output listed.
                _ => f64::NAN,
            };
        }
    }

    /// [`Evaluator::eval`] for the designs `xs` (row-major, one value per study variable)
    /// into `out` (row-major, one slot per output): γ and λ of the whole block through the
    /// batched coupling path (`CouplingRunner::coefficients_batch`: the same γ, λ within
    /// 1e-11 relative of the one-design path on the truck, each design's numbers
    /// independent of its block-mates), the frequencies design by design.
    ///
    /// # Errors
    /// The position in the block of the first design that fails, with the error `eval`
    /// gives for it; the rows after it are not written.
    pub(crate) fn eval_block(
        &self,
        xs: &[f64],
        out: &mut [f64],
    ) -> std::result::Result<(), (usize, SystemError)> {
        let d = self.index.len();
        let rows = xs.len().checked_div(d).unwrap_or(0);
        let width = self.outputs.len();
        WORK.with(|w| {
            let mut w = w.borrow_mut();
            let w = &mut *w;
            if w.block.len() < rows {
                w.block.resize(rows, Vec::new());
            }
            for (v, x) in w.block.iter_mut().zip(xs.chunks_exact(d.max(1))) {
                v.clear();
                v.extend_from_slice(self.base);
                for (&p, &xv) in self.index.iter().zip(x) {
                    v[p] = xv;
                }
            }
            let mut results = std::mem::take(&mut w.results);
            if self.needs.coupling {
                w.runner.coefficients_batch(
                    self.model,
                    w.block[..rows].iter().map(Vec::as_slice),
                    &mut results,
                );
            }
            let mut outcome = Ok(());
            for (j, o) in out.chunks_exact_mut(width.max(1)).take(rows).enumerate() {
                if self.needs.modes
                    && let Err(e) = self
                        .model
                        .evaluate(&w.block[j])
                        .map_err(SystemError::from)
                        .and_then(|ev| self.frequencies_into(&ev, &mut w.frequencies))
                {
                    outcome = Err((j, e));
                    break;
                }
                let coefficients = match results.get(j) {
                    Some(Ok(c)) => Some(c),
                    Some(Err(_)) => {
                        let e = std::mem::replace(&mut results[j], Ok(Coefficients::default()));
                        outcome = Err((j, e.expect_err("an error, matched just above")));
                        break;
                    }
                    None => None,
                };
                self.fill(o.iter_mut(), coefficients, &w.frequencies);
            }
            w.results = results;
            outcome
        })
    }

    /// The normal-mode frequencies of the evaluated design `ev`.
    fn frequencies_into(
        &self,
        ev: &Evaluated,
        frequencies: &mut Vec<f64>,
    ) -> std::result::Result<(), SystemError> {
        let asm = self
            .model
            .mount_system(ev)?
            .assemble()
            .map_err(|e| covib_system::AnalysisError::Assembly(e.to_string()))?;
        let modes = normal_modes(&asm.m, &asm.k, &self.set.coordinates)?;
        frequencies.clear();
        frequencies.extend(modes.iter().map(|m| m.frequency_hz));
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_parse_back_and_unknown_ones_suggest() {
        let m = covib_vehicle::model();
        let set = OutputSet::of(m);
        assert_eq!(set.modes, 15);
        for o in set.all() {
            assert_eq!(set.parse(&set.name(o)).unwrap(), o);
        }
        assert_eq!(set.parse("f15").unwrap(), Output::Frequency(14));
        let e = set.parse("lamda_cab").unwrap_err().to_string();
        assert!(e.contains("did you mean `lambda_cab`?"), "{e}");
        assert!(e.contains("f1 to f15"), "{e}");
        assert!(set.parse("f16").is_err());
        assert!(set.parse("f0").is_err());
    }

    /// The frequencies are those `analyze` gives (its normal modes), and γ, λ those of the
    /// reference coupling analysis, at the baseline.
    #[test]
    fn values_match_the_full_analysis() {
        let m = covib_vehicle::model();
        let set = OutputSet::of(m);
        let outputs = set.all();
        let mut out = vec![0.0; outputs.len()];
        let base = m.parameters.baseline();
        Evaluator::new(m, &set, &base, &[], outputs)
            .eval(&[], out.iter_mut())
            .unwrap();
        let a = m.analyze(&base).unwrap();
        let c = a.coupling.unwrap();
        let lambda = c.lambda.unwrap();
        assert!((out[0] / c.gamma[0] - 1.0).abs() < 1e-9);
        assert!((out[3] / lambda[1] - 1.0).abs() < 1e-9);
        for (j, mode) in a.normal_modes.iter().enumerate() {
            assert_eq!(out[4 + j], mode.frequency_hz);
        }
    }

    /// A block of designs gives what the designs give one at a time: the same γ and
    /// frequencies to the bit, λ within 1e-11 relative (the batched solver is another
    /// algorithm); a design whose masses are negative fails at its own position in the
    /// block with the error `eval` gives it.
    #[test]
    fn blocks_match_one_design_at_a_time() {
        let m = covib_vehicle::model();
        let set = OutputSet::of(m);
        let space = crate::space::StudySpace::of(m).unwrap();
        let outputs = set.all();
        let base = m.parameters.baseline();
        let ev = Evaluator::new(m, &set, &base, &space.index, outputs.clone());
        let d = space.dim();
        let rows = 9;
        // spread over the bounds: the fractional parts of q/φ
        let xs: Vec<f64> = (0..rows * d)
            .map(|q| space.bounds[q % d].from_fraction((q as f64 * 0.618_033_988_749_895).fract()))
            .collect();
        let w = outputs.len();
        let mut block = vec![0.0; rows * w];
        ev.eval_block(&xs, &mut block).unwrap();
        for j in 0..rows {
            let mut one = vec![0.0; w];
            ev.eval(&xs[j * d..(j + 1) * d], one.iter_mut()).unwrap();
            for (k, o) in outputs.iter().enumerate() {
                let (a, b) = (one[k], block[j * w + k]);
                match o {
                    Output::Lambda(_) => assert!((a - b).abs() <= 1e-11 * a.abs(), "{a} {b}"),
                    _ => assert_eq!(a.to_bits(), b.to_bits(), "{}", set.name(*o)),
                }
            }
        }
        // a mass parameter made negative in row 5 of the block
        let list = m.parameters.list();
        let (pos, _) = space
            .index
            .iter()
            .enumerate()
            .find(|(_, k)| list[**k].name.starts_with("m_"))
            .expect("the truck studies a mass");
        let mut bad = xs.clone();
        bad[5 * d + pos] = -1.0;
        let (at, e) = ev.eval_block(&bad, &mut block).unwrap_err();
        assert_eq!(at, 5);
        let want = ev
            .eval(&bad[5 * d..6 * d], vec![0.0; w].iter_mut())
            .unwrap_err();
        assert_eq!(e.to_string(), want.to_string());
    }
}
