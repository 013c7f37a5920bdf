//! Mount axes from z-x-z Euler angles (paper eq 11).

use nalgebra::{Matrix3, Vector3};

use crate::{Error, Result};

/// The orientation of a mount's principal axes: the rotation `T` that maps local mount axes
/// to global axes (paper eq 11, docs/MODEL.md §1).
///
/// `T = R_z(ψ) R_x(θ) R_z(φ)` with precession `ψ`, nutation `θ`, rotation `φ` (z-x-z Euler
/// angles, radians) and the active rotations
/// `R_z(a) = [cos a, −sin a, 0; sin a, cos a, 0; 0, 0, 1]`,
/// `R_x(a) = [1, 0, 0; 0, cos a, −sin a; 0, sin a, cos a]`.
/// Column `i` of `T` is local axis `i` in global coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Orientation {
    angles: [f64; 3],
    t: Matrix3<f64>,
}

impl Default for Orientation {
    fn default() -> Self {
        Self::identity()
    }
}

fn rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
}

fn rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
}

impl Orientation {
    /// Local axes equal to global axes (`T = I`), as for the truck's vertical mounts.
    pub fn identity() -> Self {
        Orientation {
            angles: [0.0; 3],
            t: Matrix3::identity(),
        }
    }

    /// Orientation from precession `psi`, nutation `theta` and rotation `phi` (radians).
    ///
    /// # Errors
    /// [`Error::NonFiniteAngle`] if an angle is NaN or infinite.
    pub fn euler(psi: f64, theta: f64, phi: f64) -> Result<Self> {
        for (angle, value) in [("psi", psi), ("theta", theta), ("phi", phi)] {
            if !value.is_finite() {
                return Err(Error::NonFiniteAngle { angle, value });
            }
        }
        Ok(Orientation {
            angles: [psi, theta, phi],
            t: rot_z(psi) * rot_x(theta) * rot_z(phi),
        })
    }

    /// The Euler angles `(ψ, θ, φ)` in radians.
    pub fn angles(&self) -> (f64, f64, f64) {
        (self.angles[0], self.angles[1], self.angles[2])
    }

    /// The rotation `T` (local to global).
    pub fn matrix(&self) -> &Matrix3<f64> {
        &self.t
    }

    /// The global matrix `T diag(p) Tᵀ` of a principal (local, diagonal) stiffness or
    /// damping `p` (paper eqs 8-13).
    ///
    /// Computed as `Σ_i p_i t_i t_iᵀ` over the columns `t_i` of `T`, so the result is
    /// exactly symmetric.
    pub fn to_global(&self, principal: &Vector3<f64>) -> Matrix3<f64> {
        let mut g = Matrix3::zeros();
        for i in 0..3 {
            let ti = self.t.column(i);
            g += principal[i] * ti * ti.transpose();
        }
        g
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    /// Reference: Goldstein, *Classical Mechanics* (3rd ed.), eq 4.46, gives the z-x-z
    /// space-to-body matrix A; the local-to-global T is its transpose. Goldstein names the
    /// precession φ and the rotation ψ, the other way round from the paper, so his φ is our
    /// `psi` and his ψ our `phi`. Entries written out here by hand, independently of the
    /// product of rotations used in the code.
    #[test]
    fn matches_goldstein_closed_form() {
        let (psi, theta, phi) = (0.3_f64, -1.1_f64, 2.2_f64);
        let (sps, cps) = psi.sin_cos();
        let (sth, cth) = theta.sin_cos();
        let (sph, cph) = phi.sin_cos();
        #[rustfmt::skip]
        let a = Matrix3::new(
            cps * cph - cth * sph * sps,  sps * cph + cth * sph * cps,  sph * sth,
            -cps * sph - cth * cph * sps, -sps * sph + cth * cph * cps, cph * sth,
            sth * sps,                    -sth * cps,                   cth,
        );
        let o = Orientation::euler(psi, theta, phi).unwrap();
        assert_relative_eq!(*o.matrix(), a.transpose(), epsilon = 1e-15);
        assert_eq!(o.angles(), (psi, theta, phi));
    }

    /// A precession of 90° alone turns the local x axis into global y.
    #[test]
    fn quarter_precession_maps_x_to_y() {
        let o = Orientation::euler(std::f64::consts::FRAC_PI_2, 0.0, 0.0).unwrap();
        let gx = o.matrix() * Vector3::x();
        assert_relative_eq!(gx, Vector3::y(), epsilon = 1e-15);
        assert_eq!(Orientation::default(), Orientation::identity());
    }

    #[test]
    fn non_finite_angles_are_rejected() {
        assert_eq!(
            Orientation::euler(f64::NAN, 0.0, 0.0)
                .unwrap_err()
                .to_string(),
            Error::NonFiniteAngle {
                angle: "psi",
                value: f64::NAN
            }
            .to_string()
        );
        assert!(matches!(
            Orientation::euler(0.0, f64::INFINITY, 0.0),
            Err(Error::NonFiniteAngle { angle: "theta", .. })
        ));
        assert!(matches!(
            Orientation::euler(0.0, 0.0, f64::NEG_INFINITY),
            Err(Error::NonFiniteAngle { angle: "phi", .. })
        ));
    }
}
