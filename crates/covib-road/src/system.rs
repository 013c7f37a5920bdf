//! The ride model of any system file: `M, C, K` of the whole system, a road input per
//! mount whose ground end carries `input`, a response point per `[[point]]`.

use covib_mount::displacement_transform;
use covib_system::{EndDef, Evaluated, SystemModel, WheelTrack, dof_name};
use nalgebra::{DVector, Vector3};

use crate::error::{Result, RoadError};
use crate::model::{ResponsePoint, RideModel, RoadInput};
use crate::road::Track;

impl From<WheelTrack> for Track {
    fn from(t: WheelTrack) -> Self {
        match t {
            WheelTrack::Left => Track::Left,
            WheelTrack::Right => Track::Right,
        }
    }
}

impl RideModel {
    /// The ride model of `system` at parameter `values` (indexed as its parameters):
    /// [`SystemModel::evaluate`], then [`RideModel::from_evaluated`].
    ///
    /// # Errors
    /// Every broken rule of the file's values ([`RoadError::System`]), and as
    /// [`RideModel::from_evaluated`].
    pub fn from_system(system: &SystemModel, values: &[f64]) -> Result<RideModel> {
        if values.len() < system.parameters.len() {
            return Err(RoadError::ModelSize {
                what: format!("the parameter values of {}", system.origin),
                expected: system.parameters.len(),
                got: values.len(),
            });
        }
        let ev = system.evaluate(values)?;
        RideModel::from_evaluated(system, &ev)
    }

    /// The ride model of an evaluated system.
    ///
    /// - `M, C, K`: the assembly of the whole system ([`SystemModel::mount_system`]: every
    ///   body, every DOF, file order), the road-input mounts included; DOF names
    ///   `body.dof` (e.g. `cab.z`, `cab.rx`).
    /// - Road input `j`, one per mount whose ground end carries `input`: the ground point
    ///   rises by the road height `w` along global `z`, so the mount deforms by
    ///   `Δ = S q − σ w e_z` with `S = Σ_parts (±w_p) E(r_p)` its signed displacement
    ///   transform (eq 7: `+` on the first end, `−` on the second, lever weights `w_p`) and
    ///   `σ = +1` when the ground is the second end (`−1` the first). Its energy
    ///   `½ Δᵀ K_g Δ` (and the dissipation `½ Δ̇ᵀ C_g Δ̇`) gives the generalized force
    ///   `σ Sᵀ K_g e_z w + σ Sᵀ C_g e_z ẇ`: `stiffness_j = σ Sᵀ K_g e_z`,
    ///   `damping_j = σ Sᵀ C_g e_z` (for a body on the first end, `Eᵀ K_g e_z`). Its `x`
    ///   is the joint's global `x`, its track the file's `input`.
    /// - Response point `p` on body `b` at global `at`: `row_p` is the `z` row of
    ///   `E(at − cg_b)` (eqs 5-6) in body `b`'s columns, so `a_p = row_p · q̈`.
    ///
    /// # Errors
    /// [`RoadError::NoRoadInput`], [`RoadError::NoResponsePoint`], [`RoadError::Undamped`]
    /// (every damping of the system is zero: the frequency-domain response is infinite at
    /// its resonances), [`RoadError::System`] for a rule only the assembled body can check,
    /// and [`RideModel::validate`]'s checks.
    pub fn from_evaluated(system: &SystemModel, ev: &Evaluated) -> Result<RideModel> {
        if !system.mounts.iter().any(|m| m.input.is_some()) {
            return Err(RoadError::NoRoadInput);
        }
        if system.points.is_empty() {
            return Err(RoadError::NoResponsePoint);
        }
        let sys = system.mount_system(ev)?;
        let asm = sys.assemble().map_err(|e| RoadError::Assembly {
            origin: system.origin.clone(),
            message: e.to_string(),
        })?;
        let n = asm.ndof();
        if asm.c.iter().all(|&c| c == 0.0) {
            return Err(RoadError::Undamped {
                origin: system.origin.clone(),
            });
        }
        // The whole system keeps every body, in file order.
        let offsets: Vec<usize> = asm.bodies.iter().map(|b| b.offset).collect();
        let mut dof_names = vec![String::new(); n];
        for (b, &o) in system.bodies.iter().zip(&offsets) {
            for (i, &d) in b.dofs.iter().enumerate() {
                dof_names[o + i] = format!("{}.{}", b.name, dof_name(d));
            }
        }
        let mut inputs = Vec::new();
        for (i, (m, track)) in system
            .mounts
            .iter()
            .enumerate()
            .filter_map(|(i, m)| m.input.map(|t| (i, (m, t))))
        {
            let sigma = match (&m.from, &m.to) {
                (_, EndDef::Ground) => 1.0,
                (EndDef::Ground, _) => -1.0,
                _ => {
                    return Err(RoadError::InputWithoutGround {
                        mount: m.name.clone(),
                    });
                }
            };
            let Some(mount) = sys.mounts().iter().find(|x| x.name() == m.name) else {
                return Err(RoadError::InputWithoutGround {
                    mount: m.name.clone(),
                });
            };
            let ez = Vector3::z();
            let kz = mount.global_stiffness() * ez;
            let cz = mount.global_damping() * ez;
            let mut stiffness = DVector::zeros(n);
            let mut damping = DVector::zeros(n);
            for (b, w, r) in system.mount_parts(ev, i) {
                let e = displacement_transform(&r, &system.bodies[b].dofs);
                let o = offsets[b];
                for col in 0..e.ncols() {
                    let ec = e.column(col);
                    stiffness[o + col] += sigma * w * ec.dot(&kz);
                    damping[o + col] += sigma * w * ec.dot(&cz);
                }
            }
            inputs.push(RoadInput {
                name: m.name.clone(),
                track: track.into(),
                x: ev.mounts[i].at.x,
                stiffness,
                damping,
            });
        }
        let points = system
            .points
            .iter()
            .zip(&ev.points)
            .map(|(p, at)| {
                let def = &system.bodies[p.body];
                let e = displacement_transform(&(at - ev.bodies[p.body].cg), &def.dofs);
                let mut row = DVector::zeros(n);
                for col in 0..e.ncols() {
                    row[offsets[p.body] + col] = e[(2, col)];
                }
                ResponsePoint {
                    name: p.name.clone(),
                    row,
                }
            })
            .collect();
        let model = RideModel {
            m: asm.m,
            c: asm.c,
            k: asm.k,
            dof_names,
            inputs,
            points,
        };
        model.validate()?;
        Ok(model)
    }
}
