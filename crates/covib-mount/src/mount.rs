//! Mounts: spring-damper elements joining two bodies or a body and the ground.

use std::fmt;

use nalgebra::{Matrix3, Vector3};

use crate::{Error, Orientation, Result};

/// One end of a mount: the fixed ground, or a point on a body.
#[derive(Debug, Clone, PartialEq)]
pub enum End {
    /// The fixed ground (its displacement is zero, `E_b q_b = 0`).
    Ground,
    /// A point on a body.
    Body {
        /// The body's name.
        name: String,
        /// The attachment point relative to the body's CoG (m).
        point: Vector3<f64>,
    },
}

impl End {
    /// The ground.
    pub fn ground() -> End {
        End::Ground
    }

    /// The point `point` (relative to the body's CoG, m) on body `name`.
    pub fn body(name: impl Into<String>, point: impl Into<Vector3<f64>>) -> End {
        End::Body {
            name: name.into(),
            point: point.into(),
        }
    }

    /// The body's name, or `None` for the ground.
    pub fn body_name(&self) -> Option<&str> {
        match self {
            End::Ground => None,
            End::Body { name, .. } => Some(name),
        }
    }
}

impl fmt::Display for End {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            End::Ground => f.write_str("the ground"),
            End::Body { name, .. } => write!(f, "body `{name}`"),
        }
    }
}

/// A spring-damper element with principal stiffness and damping along its local axes
/// (paper eqs 8-13).
///
/// Its deformation is `Δ = E_s q_s − E_b q_b` (eq 7) with `s` the first end and `b` the
/// second; the global stiffness is `K_g = T K_M Tᵀ`, `K_M = diag(k_x, k_y, k_z)`, and likewise
/// `C_g = T C_M Tᵀ`, with `T` the [`Orientation`].
#[derive(Debug, Clone, PartialEq)]
pub struct Mount {
    name: String,
    ends: [End; 2],
    orientation: Orientation,
    stiffness: Vector3<f64>,
    damping: Vector3<f64>,
    k_global: Matrix3<f64>,
    c_global: Matrix3<f64>,
}

impl Mount {
    /// A mount `name` from `first` (the `s` of eq 7) to `second` (the `b`), with principal
    /// axes `orientation`, principal stiffness `(k_x, k_y, k_z)` (N/m) and damping
    /// `(c_x, c_y, c_z)` (N s/m) along the local axes.
    ///
    /// # Errors
    /// [`Error::EmptyName`]; [`Error::InvalidStiffness`] / [`Error::InvalidDamping`] if a
    /// component is negative, NaN or infinite; [`Error::NonFinitePoint`] if an attachment
    /// point is not finite; [`Error::SameEnds`] if both ends are the ground or the same body.
    pub fn new(
        name: impl Into<String>,
        first: End,
        second: End,
        orientation: Orientation,
        stiffness: impl Into<Vector3<f64>>,
        damping: impl Into<Vector3<f64>>,
    ) -> Result<Mount> {
        let name = name.into();
        if name.is_empty() {
            return Err(Error::EmptyName { what: "mount" });
        }
        let stiffness = stiffness.into();
        let damping = damping.into();
        for (i, axis) in ['x', 'y', 'z'].into_iter().enumerate() {
            let value = stiffness[i];
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::InvalidStiffness {
                    mount: name,
                    axis,
                    value,
                });
            }
        }
        for (i, axis) in ['x', 'y', 'z'].into_iter().enumerate() {
            let value = damping[i];
            if !(value.is_finite() && value >= 0.0) {
                return Err(Error::InvalidDamping {
                    mount: name,
                    axis,
                    value,
                });
            }
        }
        for end in [&first, &second] {
            if let End::Body { name: body, point } = end
                && !point.iter().all(|v| v.is_finite())
            {
                return Err(Error::NonFinitePoint {
                    mount: name,
                    body: body.clone(),
                    value: (*point).into(),
                });
            }
        }
        let same = match (&first, &second) {
            (End::Ground, End::Ground) => true,
            (End::Body { name: a, .. }, End::Body { name: b, .. }) => a == b,
            _ => false,
        };
        if same {
            return Err(Error::SameEnds {
                mount: name,
                end: first.to_string(),
            });
        }
        Ok(Mount {
            k_global: orientation.to_global(&stiffness),
            c_global: orientation.to_global(&damping),
            name,
            ends: [first, second],
            orientation,
            stiffness,
            damping,
        })
    }

    /// A mount acting along the global z axis only (identity orientation, stiffness
    /// `(0, 0, k_z)`, damping `(0, 0, c_z)`), as every mount and suspension of the truck.
    ///
    /// # Errors
    /// As [`Mount::new`].
    pub fn vertical(
        name: impl Into<String>,
        first: End,
        second: End,
        k_z: f64,
        c_z: f64,
    ) -> Result<Mount> {
        Mount::new(
            name,
            first,
            second,
            Orientation::identity(),
            [0.0, 0.0, k_z],
            [0.0, 0.0, c_z],
        )
    }

    /// The mount's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The first end (`s` in `Δ = E_s q_s − E_b q_b`, eq 7).
    pub fn first(&self) -> &End {
        &self.ends[0]
    }

    /// The second end (`b` in eq 7).
    pub fn second(&self) -> &End {
        &self.ends[1]
    }

    /// The orientation of the principal axes.
    pub fn orientation(&self) -> &Orientation {
        &self.orientation
    }

    /// The principal stiffness `(k_x, k_y, k_z)` along the local axes (N/m).
    pub fn stiffness(&self) -> &Vector3<f64> {
        &self.stiffness
    }

    /// The principal damping `(c_x, c_y, c_z)` along the local axes (N s/m).
    pub fn damping(&self) -> &Vector3<f64> {
        &self.damping
    }

    /// The global stiffness `K_g = T K_M Tᵀ` (paper eqs 8, 12), exactly symmetric.
    pub fn global_stiffness(&self) -> &Matrix3<f64> {
        &self.k_global
    }

    /// The global damping `C_g = T C_M Tᵀ` (paper eqs 9, 13), exactly symmetric.
    pub fn global_damping(&self) -> &Matrix3<f64> {
        &self.c_global
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vertical_mount_has_only_zz_entries() {
        let m = Mount::vertical(
            "s1",
            End::body("cha", [1.0, 2.0, 0.0]),
            End::ground(),
            5.0,
            7.0,
        )
        .unwrap();
        let mut k = Matrix3::zeros();
        k[(2, 2)] = 5.0;
        assert_eq!(m.global_stiffness(), &k);
        k[(2, 2)] = 7.0;
        assert_eq!(m.global_damping(), &k);
        assert_eq!(m.first().body_name(), Some("cha"));
        assert_eq!(m.second().body_name(), None);
        assert_eq!(m.name(), "s1");
        assert_eq!(m.stiffness(), &Vector3::new(0.0, 0.0, 5.0));
        assert_eq!(m.damping(), &Vector3::new(0.0, 0.0, 7.0));
        assert_eq!(m.orientation(), &Orientation::identity());
    }
}
