//! Rigid bodies: mass, inertia about the CoG and the kept DOFs.

use nalgebra::{DMatrix, Matrix3, Matrix3xX, Matrix6, SymmetricEigen, Vector3};

use crate::{Dof, DofSet, Error, Result, displacement_transform_set};

/// A rigid body with its generalized coordinates at its centre of gravity (CoG).
///
/// Attachment points on the body are given relative to the CoG (paper eq 6). The global
/// position of the CoG is optional ([`Body::at`]); the assembly does not use it, only
/// [`System::rigid_motion`](crate::System::rigid_motion) does.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    name: String,
    mass: f64,
    inertia: Matrix3<f64>,
    dofs: DofSet,
    position: Vector3<f64>,
}

impl Body {
    /// A body of `mass` (kg) and inertia tensor `inertia` about its CoG (kg m²), keeping the
    /// DOFs `dofs` (any order; the body's coordinates are always in canonical order
    /// `x, y, z, α, β, γ`, see [`DofSet`]).
    ///
    /// Validation (choice, docs/MODEL.md restricts `I` to the kept DOFs): the mass must be finite
    /// and > 0; every entry of the full tensor must be finite and the tensor symmetric
    /// (to a relative 1e-12); only the principal submatrix on the *kept rotations* must be
    /// positive definite, so a body keeping `(z, α, β)` may give `I_z = 0`.
    ///
    /// # Errors
    /// [`Error::EmptyName`], [`Error::InvalidMass`], [`Error::NonFiniteInertia`],
    /// [`Error::AsymmetricInertia`], [`Error::InertiaNotPositiveDefinite`],
    /// [`Error::NoDofs`], [`Error::DuplicateDof`].
    pub fn new(
        name: impl Into<String>,
        mass: f64,
        inertia: Matrix3<f64>,
        dofs: &[Dof],
    ) -> Result<Body> {
        let name = name.into();
        if name.is_empty() {
            return Err(Error::EmptyName { what: "body" });
        }
        check_mass(&name, mass)?;
        let dofs = match DofSet::from_slice(dofs) {
            Ok(d) => d,
            Err(dof) => return Err(Error::DuplicateDof { body: name, dof }),
        };
        if dofs.is_empty() {
            return Err(Error::NoDofs { body: name });
        }
        check_inertia(&name, &inertia, dofs)?;
        Ok(Body {
            name,
            mass,
            inertia,
            dofs,
            position: Vector3::zeros(),
        })
    }

    /// A body with a diagonal inertia tensor `diag(ix, iy, iz)` (principal axes along the
    /// global axes). The vehicle's bodies, keeping `(z, α, β)`, use `diag(m, I_x, I_y)`.
    ///
    /// # Errors
    /// As [`Body::new`].
    pub fn with_principal_inertia(
        name: impl Into<String>,
        mass: f64,
        [ix, iy, iz]: [f64; 3],
        dofs: &[Dof],
    ) -> Result<Body> {
        Body::new(
            name,
            mass,
            Matrix3::from_diagonal(&Vector3::new(ix, iy, iz)),
            dofs,
        )
    }

    /// Replaces the mass and the inertia tensor, keeping the name, the DOFs and the
    /// position: for re-evaluating a built system at other parameter values without
    /// building it again.
    ///
    /// # Errors
    /// As [`Body::new`] for the mass and the tensor; the body is then unchanged.
    pub fn set_mass_properties(&mut self, mass: f64, inertia: Matrix3<f64>) -> Result<()> {
        check_mass(&self.name, mass)?;
        check_inertia(&self.name, &inertia, self.dofs)?;
        self.mass = mass;
        self.inertia = inertia;
        Ok(())
    }

    /// Replaces the global position of the CoG (m), as [`Body::at`] in place.
    ///
    /// # Errors
    /// As [`Body::at`]; the body is then unchanged.
    pub fn set_position(&mut self, position: Vector3<f64>) -> Result<()> {
        if !position.iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinitePosition {
                body: self.name.clone(),
                value: position.into(),
            });
        }
        self.position = position;
        Ok(())
    }

    /// Sets the global position of the CoG (m). Default: the origin.
    ///
    /// # Errors
    /// [`Error::NonFinitePosition`] if a coordinate is NaN or infinite.
    pub fn at(mut self, position: impl Into<Vector3<f64>>) -> Result<Body> {
        self.set_position(position.into())?;
        Ok(self)
    }

    /// The body's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The mass (kg).
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// The full inertia tensor about the CoG (kg m²).
    pub fn inertia(&self) -> &Matrix3<f64> {
        &self.inertia
    }

    /// The kept DOFs.
    pub fn dofs(&self) -> DofSet {
        self.dofs
    }

    /// The number of kept DOFs.
    pub fn ndof(&self) -> usize {
        self.dofs.len()
    }

    /// The global position of the CoG (m).
    pub fn position(&self) -> &Vector3<f64> {
        &self.position
    }

    /// The full 6x6 mass matrix `diag(m, m, m, I)` about the CoG.
    pub(crate) fn mass_matrix_full(&self) -> Matrix6<f64> {
        let mut m6 = Matrix6::zeros();
        for i in 0..3 {
            m6[(i, i)] = self.mass;
        }
        m6.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.inertia);
        m6
    }

    /// The mass matrix `M_b = diag(m, m, m, I)` restricted to the kept DOFs (docs/MODEL.md §1).
    pub fn mass_matrix(&self) -> DMatrix<f64> {
        let m6 = self.mass_matrix_full();
        let (idx, n) = self.dofs.indices();
        DMatrix::from_fn(n, n, |i, j| m6[(idx[i], idx[j])])
    }

    /// The displacement transform `E(r)` of a point `r` relative to the CoG, restricted to
    /// the kept DOFs (paper eqs 5-6).
    pub fn transform(&self, point: &Vector3<f64>) -> Matrix3xX<f64> {
        displacement_transform_set(point, self.dofs)
    }
}

/// The mass rule of [`Body::new`]: finite and > 0.
fn check_mass(name: &str, mass: f64) -> Result<()> {
    if !(mass.is_finite() && mass > 0.0) {
        return Err(Error::InvalidMass {
            body: name.to_owned(),
            value: mass,
        });
    }
    Ok(())
}

/// The inertia rules of [`Body::new`]: finite, symmetric, positive definite on the kept
/// rotations.
fn check_inertia(name: &str, inertia: &Matrix3<f64>, dofs: DofSet) -> Result<()> {
    for row in 0..3 {
        for col in 0..3 {
            let value = inertia[(row, col)];
            if !value.is_finite() {
                return Err(Error::NonFiniteInertia {
                    body: name.to_owned(),
                    row,
                    col,
                    value,
                });
            }
        }
    }
    let scale = inertia.amax();
    for row in 0..3 {
        for col in row + 1..3 {
            let (upper, lower) = (inertia[(row, col)], inertia[(col, row)]);
            if (upper - lower).abs() > 1e-12 * scale {
                return Err(Error::AsymmetricInertia {
                    body: name.to_owned(),
                    row,
                    col,
                    upper,
                    lower,
                });
            }
        }
    }
    // Positive definiteness of the restriction to the kept rotations: a Cholesky
    // factorization (no allocation); the eigenvalues only for the error message.
    let (idx, n) = dofs.indices();
    let mut rot = [0usize; 3];
    let mut nrot = 0;
    for &d in idx[..n].iter().filter(|&&d| d >= 3) {
        rot[nrot] = d - 3;
        nrot += 1;
    }
    let rot = &rot[..nrot];
    if !rot.is_empty() {
        let mut sub = Matrix3::identity();
        for (i, &ri) in rot.iter().enumerate() {
            for (j, &rj) in rot.iter().enumerate() {
                sub[(i, j)] = inertia[(ri, rj)];
            }
        }
        if sub.cholesky().is_none() {
            let restricted = DMatrix::from_fn(rot.len(), rot.len(), |i, j| sub[(i, j)]);
            let min_eigenvalue = SymmetricEigen::new(restricted).eigenvalues.min();
            let rotations: Vec<&str> = dofs
                .iter()
                .filter(|d| d.is_rotation())
                .map(Dof::name)
                .collect();
            return Err(Error::InertiaNotPositiveDefinite {
                body: name.to_owned(),
                rotations: rotations.join(", "),
                min_eigenvalue,
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mass_matrix_of_bounce_roll_pitch_body_is_diag_m_ix_iy() {
        // docs/MODEL.md §1: the vehicle uses diag(m, I_x, I_y); I_z = 0 is allowed because γ is
        // not kept.
        let b = Body::with_principal_inertia(
            "cab",
            2280.0,
            [314.0, 478.0, 0.0],
            &[Dof::Beta, Dof::Alpha, Dof::Z],
        )
        .unwrap();
        assert_eq!(
            b.mass_matrix(),
            DMatrix::from_diagonal(&nalgebra::DVector::from_vec(vec![2280.0, 314.0, 478.0]))
        );
        assert_eq!(b.ndof(), 3);
        assert_eq!(b.name(), "cab");
        assert_eq!(b.mass(), 2280.0);
        assert_eq!(b.position(), &Vector3::zeros());
    }

    #[test]
    fn mass_matrix_keeps_products_of_inertia_between_kept_rotations() {
        let i = Matrix3::new(10.0, -1.0, -2.0, -1.0, 20.0, -3.0, -2.0, -3.0, 30.0);
        let b = Body::new("b", 5.0, i, &[Dof::X, Dof::Alpha, Dof::Gamma]).unwrap();
        let expect =
            DMatrix::from_row_slice(3, 3, &[5.0, 0.0, 0.0, 0.0, 10.0, -2.0, 0.0, -2.0, 30.0]);
        assert_eq!(b.mass_matrix(), expect);
        assert_eq!(b.inertia(), &i);
    }
}
