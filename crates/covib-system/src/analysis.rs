//! Everything every system gets: normal modes with their energy distribution, damped modes,
//! the static state under gravity, and with a `[coupling]` section γ, λ and the modes of
//! `D_coupled`.

use covib_coupling::{Analyzer, Coefficients, CouplingError, Mode, StateSpace};
use covib_mount::{Assembly, System};
use nalgebra::{DMatrix, Vector3};

use crate::build::Evaluated;
use crate::error::AnalysisError;
use crate::model::SystemModel;
use crate::modes::{NormalMode, damped_modes, normal_modes};
use crate::problem::Problems;
use crate::read::dof_name;
use crate::statics::{Static, offsets, static_deflection};

/// A system could not be built or analysed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SystemError {
    /// The file, or the parameter values, break a rule (every problem, with its place).
    #[error(transparent)]
    Problems(#[from] Problems),
    /// An analysis failed (a free mode, a singular matrix, a coupling error).
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
}

impl From<CouplingError> for SystemError {
    fn from(e: CouplingError) -> Self {
        SystemError::Analysis(AnalysisError::Coupling(e))
    }
}

/// The coupling analysis of the `[coupling]` set (docs/MODEL.md §2).
#[derive(Debug, Clone, PartialEq)]
pub struct CouplingAnalysis {
    /// The subsystems' names, in file order (coupling `i` = base with subsystem `i`).
    pub names: Vec<String>,
    /// Their labels (`gamma_LABEL`, `lambda_LABEL`).
    pub labels: Vec<String>,
    /// `γ_i = ‖A_i‖_F / ‖D_coupled‖_F` (eq 26).
    pub gamma: Vec<f64>,
    /// `λ_i = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_i)‖₂` (eq 28), or why it does not exist
    /// (`D_coupled` or some `D_coupled − A_i` is not asymptotically stable).
    pub lambda: Result<Vec<f64>, CouplingError>,
    /// The modes of `D_coupled`, by frequency.
    pub modes: Vec<Mode>,
    /// The coordinates of the coupling set (`body.dof`), the order of the mode shapes.
    pub coordinates: Vec<String>,
    /// The coupling set's mass matrix (for energy shares of the mode shapes).
    pub mass: DMatrix<f64>,
}

/// The whole analysis of a system at some parameter values.
#[derive(Debug, Clone, PartialEq)]
pub struct Analysis {
    /// The whole system's coordinates (`body.dof`, file order).
    pub coordinates: Vec<String>,
    /// The undamped normal modes of the whole system, ascending.
    pub normal_modes: Vec<NormalMode>,
    /// The damped modes of the whole system, by frequency.
    pub damped_modes: Vec<Mode>,
    /// The static state under gravity.
    pub statics: Static,
    /// γ, λ and the modes of `D_coupled`, with a `[coupling]` section.
    pub coupling: Option<CouplingAnalysis>,
}

impl SystemModel {
    /// The coordinates of bodies `bodies` (in that order) as `body.dof` labels.
    pub fn coordinate_labels(&self, bodies: &[usize]) -> Vec<String> {
        bodies
            .iter()
            .flat_map(|&b| {
                let body = &self.bodies[b];
                body.dofs
                    .iter()
                    .map(move |&d| format!("{}.{}", body.name, dof_name(d)))
            })
            .collect()
    }

    /// Every output of docs/SYSTEM.md "Outputs" at `values`.
    ///
    /// # Errors
    /// A broken rule at these values ([`SystemError::Problems`]), a free mode, a coupling
    /// error other than a missing λ (a coupling set that is not stable is not an error: its
    /// `lambda` holds the reason).
    pub fn analyze(&self, values: &[f64]) -> Result<Analysis, SystemError> {
        let ev = self.evaluate(values)?;
        self.analyze_evaluated(&ev)
    }

    /// As [`SystemModel::analyze`], for an evaluated system.
    ///
    /// # Errors
    /// As [`SystemModel::analyze`].
    pub fn analyze_evaluated(&self, ev: &Evaluated) -> Result<Analysis, SystemError> {
        let all: Vec<usize> = (0..self.bodies.len()).collect();
        let coordinates = self.coordinate_labels(&all);
        let asm = self
            .mount_system(ev)?
            .assemble()
            .map_err(|e| AnalysisError::Assembly(e.to_string()))?;
        let normal_modes = normal_modes(&asm.m, &asm.k, &coordinates)?;
        // when the coupling set is every body, D_coupled is the whole system's first-order
        // form with its states in another order: its modes are the damped modes
        let whole = self.coupling_coordinates_in_file_order();
        let damped = match whole {
            None => Some(damped_modes(&asm.m, &asm.c, &asm.k)?),
            Some(_) => None,
        };
        let statics = static_deflection(self, ev, &asm.k)?;
        let coupling = self.coupling_analysis(ev)?;
        let damped_modes = match (damped, whole, &coupling) {
            (Some(d), _, _) => d,
            (None, Some(map), Some(c)) => c
                .modes
                .iter()
                .map(|mode| {
                    let mut shape = mode.shape.clone();
                    for (k, &i) in map.iter().enumerate() {
                        shape[i] = mode.shape[k];
                    }
                    Mode {
                        shape,
                        ..mode.clone()
                    }
                })
                .collect(),
            // a coupling set without a coupling analysis (not reached: every body is held
            // by the ground, so the set assembles); the damped modes as for any system
            (None, _, _) => damped_modes(&asm.m, &asm.c, &asm.k)?,
        };
        Ok(Analysis {
            coordinates,
            normal_modes,
            damped_modes,
            statics,
            coupling,
        })
    }

    /// The coupling analysis: γ and the modes of `D_coupled` from `covib-coupling`'s
    /// [`StateSpace`], λ by the fast path with the modes
    /// ([`Analyzer::analyze_with_shapes_into`]: the numbers [`CouplingRunner::coefficients`]
    /// gives to rounding, about 1e-13); the modes' eigenvalues and shapes are those it found
    /// for `D_coupled` on its way (one eigen-analysis, not two).
    ///
    /// # Errors
    /// As [`SystemModel::analyze`].
    pub fn coupling_analysis(
        &self,
        ev: &Evaluated,
    ) -> Result<Option<CouplingAnalysis>, SystemError> {
        let Some(c) = &self.coupling else {
            return Ok(None);
        };
        let Some(asm) = self.coupling_assembly(ev)? else {
            return Ok(None);
        };
        let names: Vec<&str> = c.subsystems.iter().map(|s| s.name.as_str()).collect();
        let ss = StateSpace::new(&asm, &c.base_name, &names)?;
        let gamma = ss.coupling_coefficients();
        let mut analyzer = Analyzer::new();
        let mut coefficients = Coefficients::default();
        let lambda = analyzer
            .analyze_with_shapes_into(&asm, &c.base_name, &names, &mut coefficients)
            .map(|()| coefficients.lambda);
        if let Err(e) = &lambda
            && !matches!(e, CouplingError::NotHurwitz { .. })
        {
            return Err(e.clone().into());
        }
        // the eigenvalues (and mostly the eigenvectors) the λ solve found on its way: one
        // eigen-analysis, not two
        let modes = match (analyzer.eigenvalues(), analyzer.eigenvector_shapes()) {
            (Some(eigs), Some(shapes)) => ss.modes_from_shapes(eigs, shapes),
            (Some(eigs), None) => ss.modes_from_eigenvalues(eigs),
            (None, _) => ss.modes()?,
        };
        Ok(Some(CouplingAnalysis {
            names: names.iter().map(|s| s.to_string()).collect(),
            labels: c.subsystems.iter().map(|s| s.label.clone()).collect(),
            gamma,
            lambda,
            modes,
            coordinates: self.coordinate_labels(&c.bodies()),
            mass: asm.m,
        }))
    }
}

impl SystemModel {
    /// For a `[coupling]` section that holds every body: where each coordinate of the
    /// coupling set (base first, then the subsystems) sits among the whole system's
    /// coordinates (file order). `None` otherwise.
    fn coupling_coordinates_in_file_order(&self) -> Option<Vec<usize>> {
        let c = self.coupling.as_ref()?;
        let set = c.bodies();
        if set.len() != self.bodies.len() {
            return None;
        }
        let offset = offsets(self);
        Some(
            set.iter()
                .flat_map(|&b| offset[b]..offset[b] + self.bodies[b].dofs.len())
                .collect(),
        )
    }
}

/// The fast path for studies: γ and λ of the coupling set with reusable workspaces
/// (`covib-coupling`'s [`Analyzer`]).
#[derive(Debug, Clone, Default)]
pub struct CouplingRunner {
    analyzer: Analyzer,
    out: Coefficients,
    /// The assemblies of a batch that built (the first `batch_designs.len()`; the rest are
    /// kept for their matrices) ...
    batch: Vec<Assembly>,
    /// The coupling set's system of the batch's last design that built, refilled with the
    /// next design's numbers instead of built again.
    system: Option<System>,
    /// Scratch for [`SystemModel::refill_system`].
    points: Vec<Vector3<f64>>,
    /// See `points`.
    weights: Vec<f64>,
    /// ... and the design each one is.
    batch_designs: Vec<usize>,
    /// The batch's coefficients, in `batch` order.
    batch_out: Vec<Result<Coefficients, CouplingError>>,
}

impl CouplingRunner {
    /// A new workspace.
    pub fn new() -> Self {
        Self::default()
    }

    /// γ and λ of every subsystem of `model` at `values` (in subsystem order).
    ///
    /// # Errors
    /// A broken rule at these values, a model without `[coupling]`, or a coupling error
    /// (including a coupling set that is not stable: a study needs λ).
    pub fn coefficients(
        &mut self,
        model: &SystemModel,
        values: &[f64],
    ) -> Result<&Coefficients, SystemError> {
        let ev = model.evaluate(values)?;
        self.coefficients_evaluated(model, &ev)
    }

    /// As [`CouplingRunner::coefficients`], for an evaluated system.
    ///
    /// # Errors
    /// As [`CouplingRunner::coefficients`].
    pub fn coefficients_evaluated(
        &mut self,
        model: &SystemModel,
        ev: &Evaluated,
    ) -> Result<&Coefficients, SystemError> {
        let Some(c) = &model.coupling else {
            return Err(AnalysisError::NoCoupling.into());
        };
        let asm = model
            .coupling_assembly(ev)?
            .ok_or(AnalysisError::NoCoupling)?;
        let names: Vec<&str> = c.subsystems.iter().map(|s| s.name.as_str()).collect();
        self.analyzer
            .analyze_into(&asm, &c.base_name, &names, &mut self.out)?;
        Ok(&self.out)
    }

    /// Evaluates `model` at `values` and assembles its coupling set into `self.batch[slot]`
    /// (grown to hold it):
    /// the numbers of [`SystemModel::coupling_assembly`], bit for bit, with the system of the
    /// previous design refilled rather than built again.
    fn assemble_coupling_set(
        &mut self,
        model: &SystemModel,
        values: &[f64],
        keep: &[usize],
        slot: usize,
    ) -> Result<(), SystemError> {
        let ev = model.evaluate(values)?;
        let refilled = self.system.as_mut().is_some_and(|sys| {
            model
                .refill_system(sys, &ev, keep, &mut self.points, &mut self.weights)
                .is_ok()
        });
        if !refilled {
            // the first design, or a number the refill rejects: build it (and its error)
            self.system = None;
            self.system = Some(model.system_of(&ev, keep)?);
        }
        let sys = self.system.as_ref().expect("built above");
        while self.batch.len() <= slot {
            self.batch.push(Assembly::empty());
        }
        let asm = &mut self.batch[slot];
        sys.assemble_into(asm)
            .map_err(|e| model.assembly_problem(&e))?;
        model.group_coupling_blocks(asm);
        Ok(())
    }

    /// γ and λ of many designs at once, `out[k]` for the design `rows[k]` (each a full
    /// vector of parameter values): `covib-coupling`'s batched path
    /// ([`Analyzer::analyze_batch`]), about 0.7 times the time of one
    /// [`CouplingRunner::coefficients`] call per design on the truck's study. A design's
    /// result does not depend on the others in the batch; its γ is the same number as
    /// [`CouplingRunner::coefficients`] gives, its λ agrees to within 1e-11 relative on the
    /// truck (the batched Lyapunov solver is another algorithm), and its error is the one
    /// `coefficients` would give.
    pub fn coefficients_batch<'v>(
        &mut self,
        model: &SystemModel,
        rows: impl IntoIterator<Item = &'v [f64]>,
        out: &mut Vec<Result<Coefficients, SystemError>>,
    ) {
        out.clear();
        self.batch_designs.clear();
        // a system from another model must not be refilled
        self.system = None;
        let Some(c) = &model.coupling else {
            out.extend(
                rows.into_iter()
                    .map(|_| Err(AnalysisError::NoCoupling.into())),
            );
            return;
        };
        let keep = c.bodies();
        for (k, values) in rows.into_iter().enumerate() {
            let slot = self.batch_designs.len();
            match self.assemble_coupling_set(model, values, &keep, slot) {
                Ok(()) => {
                    self.batch_designs.push(k);
                    out.push(Ok(Coefficients::default()));
                }
                Err(e) => out.push(Err(e)),
            }
        }
        let names: Vec<&str> = c.subsystems.iter().map(|s| s.name.as_str()).collect();
        self.analyzer.analyze_batch(
            &self.batch[..self.batch_designs.len()],
            &c.base_name,
            &names,
            &mut self.batch_out,
        );
        for (&k, r) in self.batch_designs.iter().zip(self.batch_out.drain(..)) {
            out[k] = r.map_err(SystemError::from);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Format, read};

    /// The batched path's assemblies (one system per batch, refilled design after design)
    /// are [`SystemModel::coupling_assembly`]'s, bit for bit, for every example with a
    /// `[coupling]` section, also after a design that fails and for the design after it.
    #[test]
    fn refilled_assemblies_are_the_built_ones() {
        for name in [
            "truck.toml",
            "powertrain.toml",
            "bus.toml",
            "two_stage.toml",
        ] {
            let path = format!(
                "{}/../../examples/systems/{name}",
                env!("CARGO_MANIFEST_DIR")
            );
            let text = std::fs::read_to_string(&path).unwrap();
            let model = read(&text, Format::Toml, name).unwrap();
            let Some(c) = &model.coupling else {
                continue;
            };
            let keep = c.bodies();
            let list = model.parameters.list();
            let mut state = 11u64;
            let mut runner = CouplingRunner::new();
            for design in 0..12 {
                let mut values: Vec<f64> = list
                    .iter()
                    .map(|p| {
                        state = state
                            .wrapping_mul(6364136223846793005)
                            .wrapping_add(1442695040888963407);
                        let u = (state >> 11) as f64 / (1u64 << 53) as f64;
                        p.lower() + u * (p.upper() - p.lower())
                    })
                    .collect();
                if design == 5 {
                    values[0] = f64::NAN;
                }
                let got = runner.assemble_coupling_set(&model, &values, &keep, 0);
                let want = model
                    .evaluate(&values)
                    .map_err(SystemError::from)
                    .and_then(|ev| Ok(model.coupling_assembly(&ev)?.unwrap()));
                match want {
                    Ok(want) => {
                        got.unwrap();
                        assert_eq!(runner.batch[0], want, "{name} design {design}");
                    }
                    Err(e) => assert_eq!(got.unwrap_err().to_string(), e.to_string()),
                }
            }
        }
    }
}
