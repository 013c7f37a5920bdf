//! Static deflection under gravity and the mount forces it causes.
//!
//! Gravity `g = 9.80665 m/s²` acts along `−z` at every body's CoG, so the generalized load is
//! `−m g` on the `z` coordinate of every body that keeps `z` (and nothing on rotations: the
//! load passes through the CoG). `K q = f` gives the deflection; a mount then deforms by
//! `Δ = Σ_ends ±Σ_j w_j E_j q_j` (eq 7, global axes), `Δ_local = Tᵀ Δ` along its principal
//! axes, and carries `K_M Δ_local` (its spring force, local axes; a compressed vertical
//! mount under a body has `Δ_w < 0`).

use covib_mount::{Dof, displacement_transform_set};
use nalgebra::{DMatrix, DVector, Vector3};

use crate::build::Evaluated;
use crate::error::{AnalysisError, Result};
use crate::model::SystemModel;

/// Standard gravity, m/s² (ISO 80000-3).
pub const GRAVITY: f64 = 9.80665;

/// Deformation and force of one mount under gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct MountLoad {
    /// `Δ_local = (u, v, w)`, m, along the mount's principal axes.
    pub deformation_m: [f64; 3],
    /// `K_M Δ_local`, N.
    pub force_n: [f64; 3],
}

/// The static state under gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct Static {
    /// The deflection `q` (coordinates in the system's order), m and rad.
    pub displacement: DVector<f64>,
    /// Per mount, in file order.
    pub mounts: Vec<MountLoad>,
}

/// Offsets of each body's coordinates in the whole system's `q` (file order).
pub fn offsets(model: &SystemModel) -> Vec<usize> {
    let mut out = Vec::with_capacity(model.bodies.len());
    let mut next = 0;
    for b in &model.bodies {
        out.push(next);
        next += b.dofs.len();
    }
    out
}

/// The static deflection of the whole system (`k` assembled from [`SystemModel::mount_system`])
/// under gravity, and every mount's deformation and force.
///
/// # Errors
/// [`AnalysisError::FreeMode`] if `K` is singular (the caller normally finds this first
/// through the normal modes).
pub fn static_deflection(model: &SystemModel, ev: &Evaluated, k: &DMatrix<f64>) -> Result<Static> {
    let off = offsets(model);
    let mut f = DVector::zeros(k.nrows());
    for ((b, v), &o) in model.bodies.iter().zip(&ev.bodies).zip(&off) {
        if let Some(i) = b.dofs.iter().position(|&d| d == Dof::Z) {
            f[o + i] = -v.mass * GRAVITY;
        }
    }
    let q = k
        .clone()
        .cholesky()
        .map(|c| c.solve(&f))
        .ok_or_else(|| AnalysisError::FreeMode {
            coordinates: vec!["(the stiffness matrix is singular)".into()],
            omega_squared: 0.0,
        })?;
    let mut mounts = Vec::with_capacity(model.mounts.len());
    for (i, mv) in ev.mounts.iter().enumerate() {
        let mut delta = Vector3::zeros();
        for (b, w, r) in model.mount_parts(ev, i) {
            let def = &model.bodies[b];
            let e = displacement_transform_set(&r, dof_set(&def.dofs));
            let qb = q.rows(off[b], def.dofs.len());
            delta += (e * qb) * w;
        }
        let local = mv.orientation.matrix().transpose() * delta;
        let force = local.component_mul(&mv.stiffness);
        mounts.push(MountLoad {
            deformation_m: local.into(),
            force_n: force.into(),
        });
    }
    Ok(Static {
        displacement: q,
        mounts,
    })
}

/// The `covib-mount` DOF set of a list of DOFs.
pub(crate) fn dof_set(dofs: &[Dof]) -> covib_mount::DofSet {
    let mut set = covib_mount::DofSet::default();
    for &d in dofs {
        set = set.with(d);
    }
    set
}
