//! The displacement transform `E(r)` of a point on a rigid body (paper eqs 5-6).

use nalgebra::{Matrix3x6, Matrix3xX, Vector3};

use crate::{Dof, DofSet};

/// The full 3x6 displacement transform of a point `r` relative to a body's reference point
/// (paper eqs 5-6, docs/MODEL.md §1):
///
/// ```text
///         | 1 0 0   0    r_z  -r_y |
/// E(r) =  | 0 1 0  -r_z  0     r_x |
///         | 0 0 1   r_y -r_x   0   |
/// ```
///
/// so that the point moves by `u = E(r) q = t + θ × r` for `q = (t, θ) = (x, y, z, α, β, γ)`
/// (small rotations).
pub fn displacement_transform_full(r: &Vector3<f64>) -> Matrix3x6<f64> {
    let (x, y, z) = (r.x, r.y, r.z);
    #[rustfmt::skip]
    let e = Matrix3x6::new(
        1.0, 0.0, 0.0, 0.0,   z,  -y,
        0.0, 1.0, 0.0,  -z, 0.0,   x,
        0.0, 0.0, 1.0,   y,  -x, 0.0,
    );
    e
}

/// The displacement transform of point `r` restricted to the columns of `dofs`, in the order
/// listed (paper eqs 5-6). For `dofs = [Z, Alpha, Beta]` the vertical row is
/// `(1, r_y, -r_x)`.
///
/// A DOF listed twice gives a repeated column; bodies never do this (see
/// [`Body::new`](crate::Body::new)).
pub fn displacement_transform(r: &Vector3<f64>, dofs: &[Dof]) -> Matrix3xX<f64> {
    let full = displacement_transform_full(r);
    Matrix3xX::from_fn(dofs.len(), |i, j| full[(i, dofs[j].index())])
}

/// [`displacement_transform`] for a [`DofSet`], columns in canonical order.
pub fn displacement_transform_set(r: &Vector3<f64>, dofs: DofSet) -> Matrix3xX<f64> {
    let list: Vec<Dof> = dofs.iter().collect();
    displacement_transform(r, &list)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use nalgebra::Vector6;

    /// `E(r) q` equals `t + θ × r`, the small-rotation rigid displacement, computed here
    /// independently with nalgebra's cross product.
    #[test]
    fn full_transform_is_translation_plus_cross_product() {
        let r = Vector3::new(0.7, -1.3, 2.1);
        let t = Vector3::new(0.01, -0.02, 0.03);
        let th = Vector3::new(-0.004, 0.005, 0.006);
        let q = Vector6::new(t.x, t.y, t.z, th.x, th.y, th.z);
        let u = displacement_transform_full(&r) * q;
        assert_relative_eq!(u, t + th.cross(&r), epsilon = 1e-15);
    }

    /// docs/MODEL.md §1: for (z, α, β) the vertical row is (1, r_y, −r_x); the other rows
    /// are (0, 0, r_z) and (0, −r_z, 0).
    #[test]
    fn bounce_roll_pitch_rows() {
        let r = Vector3::new(2.0, 3.0, 5.0);
        let e = displacement_transform(&r, &[Dof::Z, Dof::Alpha, Dof::Beta]);
        assert_eq!(e.ncols(), 3);
        assert_eq!(
            e.row(2).iter().copied().collect::<Vec<_>>(),
            vec![1.0, 3.0, -2.0]
        );
        assert_eq!(
            e.row(0).iter().copied().collect::<Vec<_>>(),
            vec![0.0, 0.0, 5.0]
        );
        assert_eq!(
            e.row(1).iter().copied().collect::<Vec<_>>(),
            vec![0.0, -5.0, 0.0]
        );
        let e2 = displacement_transform_set(
            &r,
            DofSet::from_slice(&[Dof::Beta, Dof::Z, Dof::Alpha]).unwrap(),
        );
        assert_eq!(e, e2);
    }

    /// Columns follow the order given.
    #[test]
    fn columns_follow_listed_order() {
        let r = Vector3::new(2.0, 3.0, 5.0);
        let e = displacement_transform(&r, &[Dof::Gamma, Dof::X]);
        // γ column of E is (−r_y, r_x, 0), x column is (1, 0, 0).
        assert_eq!(
            e.column(0).iter().copied().collect::<Vec<_>>(),
            vec![-3.0, 2.0, 0.0]
        );
        assert_eq!(
            e.column(1).iter().copied().collect::<Vec<_>>(),
            vec![1.0, 0.0, 0.0]
        );
    }
}
