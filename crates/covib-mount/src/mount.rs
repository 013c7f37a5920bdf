//! Mounts: spring-damper elements joining two bodies or a body and the ground.

use std::fmt;

use nalgebra::{Matrix3, Vector3};

use crate::{Error, Orientation, Result};

/// One end of a mount: the fixed ground, a point on a body, or a lever over several bodies.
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
    /// A massless lever whose end moves with the weighted sum `Σ_j w_j E_j q_j` of one point
    /// on each of several bodies (each `E_j` at that body's point). The truck's balance beam
    /// is a lever over the middle and rear axles with weights `½, ½`. With weights summing to
    /// one, a common rigid motion of the bodies moves the lever end rigidly too.
    Lever {
        /// The bodies, with their weights and points.
        parts: Vec<LeverPart>,
    },
}

/// One body of a [`End::Lever`].
#[derive(Debug, Clone, PartialEq)]
pub struct LeverPart {
    /// The body's name.
    pub name: String,
    /// The weight `w_j` of this body's point in the lever end's motion.
    pub weight: f64,
    /// The point relative to the body's CoG (m).
    pub point: Vector3<f64>,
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

    /// A lever over `(body, weight, point relative to that body's CoG)` triples.
    pub fn lever<S: Into<String>, P: Into<Vector3<f64>>>(
        parts: impl IntoIterator<Item = (S, f64, P)>,
    ) -> End {
        End::Lever {
            parts: parts
                .into_iter()
                .map(|(name, weight, point)| LeverPart {
                    name: name.into(),
                    weight,
                    point: point.into(),
                })
                .collect(),
        }
    }

    /// The body's name for a single-body end, or `None` for the ground and for a lever.
    pub fn body_name(&self) -> Option<&str> {
        match self {
            End::Body { name, .. } => Some(name),
            End::Ground | End::Lever { .. } => None,
        }
    }

    /// Every `(body, weight, point)` this end moves with: none for the ground, one with
    /// weight 1 for a body, the parts of a lever.
    pub fn parts(&self) -> impl Iterator<Item = EndPart<'_>> {
        let (single, lever): (Option<EndPart<'_>>, &[LeverPart]) = match self {
            End::Ground => (None, &[]),
            End::Body { name, point } => (Some((name.as_str(), 1.0, point)), &[]),
            End::Lever { parts } => (None, parts.as_slice()),
        };
        single
            .into_iter()
            .chain(lever.iter().map(|p| (p.name.as_str(), p.weight, &p.point)))
    }
}

/// One body an end moves with: its name, the weight of its motion, the point on it.
pub type EndPart<'a> = (&'a str, f64, &'a Vector3<f64>);

impl fmt::Display for End {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            End::Ground => f.write_str("the ground"),
            End::Body { name, .. } => write!(f, "body `{name}`"),
            End::Lever { parts } => {
                let names: Vec<String> = parts.iter().map(|p| format!("`{}`", p.name)).collect();
                write!(f, "a lever over {}", names.join(", "))
            }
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
        check_rates(&name, &stiffness, &damping)?;
        for end in [&first, &second] {
            if let End::Lever { parts } = end {
                if parts.is_empty() {
                    return Err(Error::EmptyLever { mount: name });
                }
                for p in parts {
                    check_weight(&name, &p.name, p.weight)?;
                }
            }
            for (body, _, point) in end.parts() {
                check_point(&name, body, point)?;
            }
        }
        if matches!((&first, &second), (End::Ground, End::Ground)) {
            return Err(Error::SameEnds {
                mount: name,
                end: first.to_string(),
            });
        }
        // A body may appear once among all the parts of both ends.
        let names: Vec<&str> = first.parts().chain(second.parts()).map(|p| p.0).collect();
        for (i, a) in names.iter().enumerate() {
            if names[i + 1..].contains(a) {
                let end = if first.body_name() == Some(*a) && second.body_name() == Some(*a) {
                    first.to_string()
                } else {
                    format!("body `{a}` (it appears more than once)")
                };
                return Err(Error::SameEnds { mount: name, end });
            }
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

    /// Replaces the mount's numbers, keeping its name and the bodies of its ends: for
    /// re-evaluating a built system at other parameter values without building it again.
    /// `points[i]` is the attachment point of the `i`-th part of
    /// `first().parts().chain(second().parts())` (relative to that body's CoG, m), and
    /// `weights` holds the lever weights, one per part of a lever end in the same order
    /// (none for a plain end, whose weight stays 1).
    ///
    /// # Errors
    /// As [`Mount::new`] for the numbers, and [`Error::CountMismatch`] if `points` or
    /// `weights` has the wrong length; the mount is then unchanged.
    pub fn set_numbers(
        &mut self,
        orientation: Orientation,
        stiffness: Vector3<f64>,
        damping: Vector3<f64>,
        points: &[Vector3<f64>],
        weights: &[f64],
    ) -> Result<()> {
        let name = &self.name;
        check_rates(name, &stiffness, &damping)?;
        let (mut n_points, mut n_weights) = (0, 0);
        for end in &self.ends {
            n_points += end.parts().count();
            if let End::Lever { parts } = end {
                n_weights += parts.len();
            }
        }
        for (what, expected, got) in [
            ("attachment points", n_points, points.len()),
            ("lever weights", n_weights, weights.len()),
        ] {
            if expected != got {
                return Err(Error::CountMismatch {
                    what: format!("{what} of mount `{name}`"),
                    expected,
                    got,
                });
            }
        }
        let lever_parts = self.ends.iter().flat_map(|end| match end {
            End::Lever { parts } => parts.as_slice(),
            _ => &[],
        });
        for (p, w) in lever_parts.zip(weights) {
            check_weight(name, &p.name, *w)?;
        }
        for ((body, _, _), point) in self.ends.iter().flat_map(End::parts).zip(points) {
            check_point(name, body, point)?;
        }
        let (mut points, mut weights) = (points.iter(), weights.iter());
        for end in &mut self.ends {
            match end {
                End::Ground => {}
                End::Body { point, .. } => *point = *points.next().expect("counted"),
                End::Lever { parts } => {
                    for p in parts {
                        p.point = *points.next().expect("counted");
                        p.weight = *weights.next().expect("counted");
                    }
                }
            }
        }
        self.k_global = orientation.to_global(&stiffness);
        self.c_global = orientation.to_global(&damping);
        self.orientation = orientation;
        self.stiffness = stiffness;
        self.damping = damping;
        Ok(())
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

/// The rate rules of [`Mount::new`]: every principal stiffness and damping finite and >= 0.
fn check_rates(name: &str, stiffness: &Vector3<f64>, damping: &Vector3<f64>) -> Result<()> {
    for (i, axis) in ['x', 'y', 'z'].into_iter().enumerate() {
        let value = stiffness[i];
        if !(value.is_finite() && value >= 0.0) {
            return Err(Error::InvalidStiffness {
                mount: name.to_owned(),
                axis,
                value,
            });
        }
    }
    for (i, axis) in ['x', 'y', 'z'].into_iter().enumerate() {
        let value = damping[i];
        if !(value.is_finite() && value >= 0.0) {
            return Err(Error::InvalidDamping {
                mount: name.to_owned(),
                axis,
                value,
            });
        }
    }
    Ok(())
}

/// A lever weight must be finite.
fn check_weight(name: &str, body: &str, value: f64) -> Result<()> {
    if !value.is_finite() {
        return Err(Error::InvalidLeverWeight {
            mount: name.to_owned(),
            body: body.to_owned(),
            value,
        });
    }
    Ok(())
}

/// An attachment point must be finite.
fn check_point(name: &str, body: &str, point: &Vector3<f64>) -> Result<()> {
    if !point.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinitePoint {
            mount: name.to_owned(),
            body: body.to_owned(),
            value: (*point).into(),
        });
    }
    Ok(())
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
