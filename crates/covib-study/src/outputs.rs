//! The outputs a design can be judged by: every `gamma_LABEL` and `lambda_LABEL` of the
//! `[coupling]` set, and `f1, f2, …`, the whole system's undamped normal-mode frequencies
//! in ascending order (Hz, `K φ = ω² M φ`, every body, nothing held).

use std::cell::RefCell;

use covib_system::{CouplingRunner, SystemError, SystemModel, closest, normal_modes};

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

/// Per-thread workspace of [`Evaluator::eval`].
#[derive(Default)]
struct Work {
    runner: CouplingRunner,
    values: Vec<f64>,
    frequencies: Vec<f64>,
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
                let asm = self
                    .model
                    .mount_system(&ev)?
                    .assemble()
                    .map_err(|e| covib_system::AnalysisError::Assembly(e.to_string()))?;
                let modes = normal_modes(&asm.m, &asm.k, &self.set.coordinates)?;
                w.frequencies.clear();
                w.frequencies.extend(modes.iter().map(|m| m.frequency_hz));
            }
            let coefficients = if self.needs.coupling {
                Some(w.runner.coefficients_evaluated(self.model, &ev)?)
            } else {
                None
            };
            for (o, v) in self.outputs.iter().zip(out) {
                *v = match (*o, coefficients) {
                    (Output::Gamma(i), Some(c)) => c.gamma[i],
                    (Output::Lambda(i), Some(c)) => c.lambda[i],
                    (Output::Frequency(j), _) => w.frequencies[j],
                    // `needs` covers every output listed.
                    _ => f64::NAN,
                };
            }
            Ok(())
        })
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
}
