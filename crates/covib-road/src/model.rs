//! The generic ride model: `M q̈ + C q̇ + K q = Σ_j (s_j w_j(t) + d_j ẇ_j(t))` for any
//! system, its road inputs and its response points.

use crate::error::{Result, RoadError};
use crate::road::Track;
use nalgebra::{DMatrix, DVector};
use std::collections::HashSet;

/// Relative tolerance of the symmetry check: `|a_ij − a_ji| ≤ 1e-10 · max |a|` (choice:
/// matrices assembled as sums of `k gᵀg` are symmetric up to the round-off of the products).
pub const SYMMETRY_TOLERANCE: f64 = 1e-10;

/// A ground point that rises with the road: the ground end of a mount with a road input.
///
/// Its generalized force on the system is `stiffness · w(t) + damping · ẇ(t)`, `w` the
/// road height under the point. For a mount of global stiffness `K_g`, damping `C_g` and
/// displacement transform `E` of its body end, `stiffness = Eᵀ K_g e_z` and
/// `damping = Eᵀ C_g e_z`; for a vertical tyre of stiffness `k`, damping `c` and row `g`,
/// `k g` and `c g`.
#[derive(Debug, Clone, PartialEq)]
pub struct RoadInput {
    /// Name (unique among the inputs).
    pub name: String,
    /// The wheel track it runs on.
    pub track: Track,
    /// Global longitudinal position `x`, m (forward positive).
    pub x: f64,
    /// Force per unit road height, `Eᵀ K_g e_z` (N/m per DOF unit).
    pub stiffness: DVector<f64>,
    /// Force per unit road velocity, `Eᵀ C_g e_z` (N s/m per DOF unit).
    pub damping: DVector<f64>,
}

/// A point whose vertical acceleration is reported: its vertical displacement is
/// `row · q`, so its acceleration is `row · q̈`.
#[derive(Debug, Clone, PartialEq)]
pub struct ResponsePoint {
    /// Name (unique among the points).
    pub name: String,
    /// Vertical displacement row.
    pub row: DVector<f64>,
}

/// A linear system on the road: `M, C, K` (the input mounts already in `C` and `K`), its
/// road inputs and its response points. Build it with the fields, then
/// [`RideModel::validate`] (every ride function validates it again).
#[derive(Debug, Clone, PartialEq)]
pub struct RideModel {
    /// Mass matrix, symmetric positive definite.
    pub m: DMatrix<f64>,
    /// Damping matrix, symmetric, input mounts included.
    pub c: DMatrix<f64>,
    /// Stiffness matrix, symmetric, input mounts included.
    pub k: DMatrix<f64>,
    /// DOF names, one per row of `M`.
    pub dof_names: Vec<String>,
    /// The road inputs (at least one).
    pub inputs: Vec<RoadInput>,
    /// The response points (at least one).
    pub points: Vec<ResponsePoint>,
}

fn check_finite(what: impl Fn() -> String, x: &[f64]) -> Result<()> {
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(RoadError::NotFinite { what: what() })
    }
}

fn check_len(what: impl Fn() -> String, expected: usize, got: usize) -> Result<()> {
    if expected == got {
        Ok(())
    } else {
        Err(RoadError::ModelSize {
            what: what(),
            expected,
            got,
        })
    }
}

fn check_symmetric(what: &'static str, a: &DMatrix<f64>) -> Result<()> {
    let scale = a.amax();
    let n = a.nrows();
    for j in 0..n {
        for i in j + 1..n {
            let (x, y) = (a[(i, j)], a[(j, i)]);
            if (x - y).abs() > SYMMETRY_TOLERANCE * scale {
                return Err(RoadError::NotSymmetric {
                    what,
                    row: i,
                    col: j,
                    value: x,
                    transposed: y,
                });
            }
        }
    }
    Ok(())
}

fn check_unique<'a>(kind: &'static str, names: impl Iterator<Item = &'a str>) -> Result<()> {
    let mut seen = HashSet::new();
    for n in names {
        if !seen.insert(n) {
            return Err(RoadError::DuplicateName {
                kind,
                name: n.to_string(),
            });
        }
    }
    Ok(())
}

impl RideModel {
    /// Number of DOFs `n`.
    pub fn ndof(&self) -> usize {
        self.m.nrows()
    }

    /// Checks the model once: `M, C, K` square of one size `n ≥ 1`, finite and symmetric
    /// (within [`SYMMETRY_TOLERANCE`]), `M` positive definite; `n` DOF names; at least one
    /// road input and one response point, each with vectors of length `n`, finite values
    /// and a unique name.
    pub fn validate(&self) -> Result<()> {
        let n = self.m.nrows();
        if n == 0 {
            return Err(RoadError::ModelSize {
                what: "the mass matrix M (rows)".into(),
                expected: 1,
                got: 0,
            });
        }
        for (what, a) in [("M", &self.m), ("C", &self.c), ("K", &self.k)] {
            check_len(|| format!("the matrix {what} (rows)"), n, a.nrows())?;
            check_len(|| format!("the matrix {what} (columns)"), n, a.ncols())?;
            check_finite(|| format!("the matrix {what}"), a.as_slice())?;
            check_symmetric(what, a)?;
        }
        if self.m.clone().cholesky().is_none() {
            return Err(RoadError::NotPositiveDefinite {
                what: "the mass matrix M",
            });
        }
        check_len(|| "the DOF names".into(), n, self.dof_names.len())?;
        if self.inputs.is_empty() {
            return Err(RoadError::NoRoadInput);
        }
        if self.points.is_empty() {
            return Err(RoadError::NoResponsePoint);
        }
        for r in &self.inputs {
            let name = &r.name;
            check_len(
                || format!("road input `{name}`: stiffness"),
                n,
                r.stiffness.len(),
            )?;
            check_len(
                || format!("road input `{name}`: damping"),
                n,
                r.damping.len(),
            )?;
            check_finite(|| format!("road input `{name}`: position x"), &[r.x])?;
            check_finite(
                || format!("road input `{name}`: stiffness"),
                r.stiffness.as_slice(),
            )?;
            check_finite(
                || format!("road input `{name}`: damping"),
                r.damping.as_slice(),
            )?;
        }
        for p in &self.points {
            let name = &p.name;
            check_len(|| format!("response point `{name}`: row"), n, p.row.len())?;
            check_finite(|| format!("response point `{name}`: row"), p.row.as_slice())?;
        }
        check_unique("road input", self.inputs.iter().map(|r| r.name.as_str()))?;
        check_unique(
            "response point",
            self.points.iter().map(|p| p.name.as_str()),
        )?;
        Ok(())
    }

    /// The front-most input position `x_front = max_j x_j`, m.
    pub fn x_front(&self) -> f64 {
        self.inputs
            .iter()
            .map(|r| r.x)
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The rearmost input position `x_rear = min_j x_j`, m.
    pub fn x_rear(&self) -> f64 {
        self.inputs
            .iter()
            .map(|r| r.x)
            .fold(f64::INFINITY, f64::min)
    }

    /// Road delay of input `j` behind the front-most input at speed `v`:
    /// `τ_j = (x_front − x_j)/v`, s.
    pub fn delay(&self, j: usize, v: f64) -> f64 {
        (self.x_front() - self.inputs[j].x) / v
    }

    /// Whether any input carries a damping (velocity) term.
    pub fn has_input_damping(&self) -> bool {
        self.inputs
            .iter()
            .any(|r| r.damping.iter().any(|&d| d != 0.0))
    }

    /// The index of the response point named `name`.
    pub fn point_index(&self, name: &str) -> Option<usize> {
        self.points.iter().position(|p| p.name == name)
    }
}

/// Name of the embedded truck's carriage floor centre point (at the carriage CoG's plan
/// point).
pub const CARRIAGE_FLOOR: &str = "carriage_floor";
/// Name of the embedded truck's cab floor point (at the cab CoG's plan point).
pub const CAB_FLOOR: &str = "cab_floor";
