//! The study space of a system: its parameters with `study = true`, on their bounds.

use covib_doe::Interval;
use covib_system::SystemModel;

use crate::error::{Result, StudyError};

/// The study variables of a system and the outputs a study computes.
#[derive(Debug, Clone, PartialEq)]
pub struct StudySpace {
    /// The study variables' indices into the model's parameters, in file order.
    pub index: Vec<usize>,
    /// Their names.
    pub names: Vec<String>,
    /// Their bounds.
    pub bounds: Vec<Interval>,
    /// The subsystems' labels (`gamma_LABEL`, `lambda_LABEL`).
    pub labels: Vec<String>,
}

impl StudySpace {
    /// The space of `model`.
    ///
    /// # Errors
    /// [`StudyError::Space`] if the model has no `[coupling]` section or no parameter with
    /// `study = true`.
    pub fn of(model: &SystemModel) -> Result<StudySpace> {
        let Some(c) = &model.coupling else {
            return Err(StudyError::Space(format!(
                "{} has no [coupling] section: a study samples γ and λ, which need a base and \
                 its subsystems",
                model.origin
            )));
        };
        let index = model.parameters.study();
        if index.is_empty() {
            return Err(StudyError::Space(format!(
                "{} has no parameter with `study = true` (and `bounds`): nothing to vary",
                model.origin
            )));
        }
        let list = model.parameters.list();
        let bounds = index
            .iter()
            .map(|&i| Interval::new(list[i].lower(), list[i].upper()))
            .collect::<covib_doe::Result<Vec<_>>>()?;
        Ok(StudySpace {
            names: index.iter().map(|&i| list[i].name.clone()).collect(),
            index,
            bounds,
            labels: c.subsystems.iter().map(|s| s.label.clone()).collect(),
        })
    }

    /// Number of study variables.
    pub fn dim(&self) -> usize {
        self.index.len()
    }

    /// The response names: `gamma_LABEL` for every subsystem, then `lambda_LABEL`.
    pub fn responses(&self) -> Vec<String> {
        let g = self.labels.iter().map(|l| format!("gamma_{l}"));
        g.chain(self.labels.iter().map(|l| format!("lambda_{l}")))
            .collect()
    }
}
