//! A multi-supported system: bodies, mounts, and the assembly of `M`, `C`, `K`.

use nalgebra::{DMatrix, DVector, Matrix3, Vector3};

use crate::{Assembly, Body, BodyBlock, Error, Mount, Result, displacement_transform_full};

/// A set of rigid bodies joined to each other and to the ground by mounts (paper §2.1).
///
/// Bodies must be added before the mounts that refer to them. The bodies' coordinates
/// appear in the global vector `q` in the order the bodies were added.
#[derive(Debug, Clone, Default)]
pub struct System {
    bodies: Vec<Body>,
    mounts: Vec<Mount>,
    /// For each mount, every body it moves with: `(body index, signed weight, point)`, the
    /// first end's parts with `+w`, the second end's with `−w` (eq 7: `Δ = E_s q_s − E_b q_b`).
    links: Vec<Vec<Link>>,
}

/// One body a mount moves with: its index, the signed weight `±w` and the point.
#[derive(Debug, Clone, Copy)]
struct Link {
    body: usize,
    sign: f64,
    point: Vector3<f64>,
}

/// One mount end ready for assembly: the coordinate offset of its body, the number `n` of
/// kept DOFs, and the displacement transform `E` of the attachment point restricted to the
/// kept DOF columns (first `n` columns used).
struct Side {
    offset: usize,
    n: usize,
    e: [[f64; 6]; 3],
}

impl Side {
    fn new(offset: usize, dofs: crate::DofSet, point: &Vector3<f64>) -> Side {
        let full = displacement_transform_full(point);
        let (idx, n) = dofs.indices();
        let mut e = [[0.0; 6]; 3];
        for (row, er) in e.iter_mut().enumerate() {
            for (j, &d) in idx[..n].iter().enumerate() {
                er[j] = full[(row, d)];
            }
        }
        Side { offset, n, e }
    }

    /// `G E` (3 x n).
    fn ge(&self, g: &Matrix3<f64>) -> [[f64; 6]; 3] {
        let mut out = [[0.0; 6]; 3];
        for (k, ok) in out.iter_mut().enumerate() {
            for (j, o) in ok[..self.n].iter_mut().enumerate() {
                *o = g[(k, 0)] * self.e[0][j] + g[(k, 1)] * self.e[1][j] + g[(k, 2)] * self.e[2][j];
            }
        }
        out
    }

    /// Entry `(i, j)` of `Eᵀ W` for a 3 x m matrix `W`.
    #[inline]
    fn et_w(&self, w: &[[f64; 6]; 3], i: usize, j: usize) -> f64 {
        self.e[0][i] * w[0][j] + self.e[1][i] * w[1][j] + self.e[2][i] * w[2][j]
    }
}

impl System {
    /// An empty system.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a body and returns its index.
    ///
    /// # Errors
    /// [`Error::DuplicateBody`] if a body of that name is already present.
    pub fn add_body(&mut self, body: Body) -> Result<usize> {
        if self.body_index(body.name()).is_some() {
            return Err(Error::DuplicateBody {
                name: body.name().to_owned(),
            });
        }
        self.bodies.push(body);
        Ok(self.bodies.len() - 1)
    }

    /// Adds a mount and returns its index.
    ///
    /// # Errors
    /// [`Error::DuplicateMount`] if a mount of that name is present; [`Error::UnknownBody`]
    /// if an end names a body not (yet) in the system.
    pub fn add_mount(&mut self, mount: Mount) -> Result<usize> {
        if self.mounts.iter().any(|m| m.name() == mount.name()) {
            return Err(Error::DuplicateMount {
                name: mount.name().to_owned(),
            });
        }
        let mut link = Vec::new();
        for (name, sign, point) in signed_parts(&mount) {
            match self.body_index(name) {
                Some(i) => link.push(Link {
                    body: i,
                    sign,
                    point: *point,
                }),
                None => {
                    let known: Vec<&str> = self.bodies.iter().map(Body::name).collect();
                    return Err(Error::UnknownBody {
                        mount: mount.name().to_owned(),
                        body: name.to_owned(),
                        known: known.join(", "),
                    });
                }
            }
        }
        self.mounts.push(mount);
        self.links.push(link);
        Ok(self.mounts.len() - 1)
    }

    /// Replaces the numbers of body `index` (see [`Body::set_mass_properties`] and
    /// [`Body::set_position`]), keeping its name and DOFs: for re-evaluating a built system
    /// at other parameter values; the assembly of the result is the one of a system built
    /// with these numbers.
    ///
    /// # Errors
    /// As [`Body::new`] and [`Body::at`], or [`Error::CountMismatch`] for an index out of
    /// range; the system is then unchanged.
    pub fn set_body_numbers(
        &mut self,
        index: usize,
        mass: f64,
        inertia: nalgebra::Matrix3<f64>,
        position: Vector3<f64>,
    ) -> Result<()> {
        let count = self.bodies.len();
        let body = self
            .bodies
            .get_mut(index)
            .ok_or_else(|| out_of_range("body", index, count))?;
        let before = *body.position();
        body.set_position(position)?;
        body.set_mass_properties(mass, inertia).inspect_err(|_| {
            // cannot fail: it held this position
            let _ = body.set_position(before);
        })
    }

    /// Replaces the numbers of mount `index` (see [`Mount::set_numbers`]), keeping its name
    /// and the bodies of its ends; the assembly of the result is the one of a system built
    /// with these numbers.
    ///
    /// # Errors
    /// As [`Mount::set_numbers`], or [`Error::CountMismatch`] for an index out of range; the
    /// system is then unchanged.
    pub fn set_mount_numbers(
        &mut self,
        index: usize,
        orientation: crate::Orientation,
        stiffness: Vector3<f64>,
        damping: Vector3<f64>,
        points: &[Vector3<f64>],
        weights: &[f64],
    ) -> Result<()> {
        let count = self.mounts.len();
        let mount = self
            .mounts
            .get_mut(index)
            .ok_or_else(|| out_of_range("mount", index, count))?;
        mount.set_numbers(orientation, stiffness, damping, points, weights)?;
        for (link, (_, sign, point)) in self.links[index].iter_mut().zip(signed_parts(mount)) {
            link.sign = sign;
            link.point = *point;
        }
        Ok(())
    }

    /// The bodies, in coordinate order.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The mounts, in the order added.
    pub fn mounts(&self) -> &[Mount] {
        &self.mounts
    }

    /// The index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name() == name)
    }

    /// The body called `name`.
    pub fn body(&self, name: &str) -> Option<&Body> {
        self.bodies.iter().find(|b| b.name() == name)
    }

    /// The total number of coordinates (length of `q`).
    pub fn ndof(&self) -> usize {
        self.bodies.iter().map(Body::ndof).sum()
    }

    /// The coordinates `q` of a common small rigid motion of the whole system: translation
    /// `t` (m) and rotation `theta` (rad) about the global origin, so that the global point
    /// `X` moves by `t + θ × X`.
    ///
    /// Body `b`, with CoG at global `p_b` (see [`Body::at`]), gets `(t + θ × p_b, θ)`
    /// restricted to its kept DOFs. If every body keeps all six DOFs, this motion deforms no
    /// mount between bodies, so `K q = 0` when no mount goes to the ground. With fewer DOFs
    /// it is the projection onto the kept ones: exact for the vehicle's `(z, α, β)` bodies
    /// with CoGs and mount points in one horizontal plane, `t = (0, 0, t_z)`, `θ_z = 0`.
    pub fn rigid_motion(&self, t: &Vector3<f64>, theta: &Vector3<f64>) -> DVector<f64> {
        let mut q = DVector::zeros(self.ndof());
        let mut row = 0;
        for b in &self.bodies {
            let u = t + theta.cross(b.position());
            let q6 = [u.x, u.y, u.z, theta.x, theta.y, theta.z];
            for d in b.dofs().iter() {
                q[row] = q6[d.index()];
                row += 1;
            }
        }
        q
    }

    /// Assembles the global `M`, `C` and `K` (paper eqs 12-15, docs/MODEL.md §1).
    ///
    /// Every mount joining `s` and `b` adds `E_sᵀ G E_s` to block `(s, s)`, `E_bᵀ G E_b` to
    /// `(b, b)`, and `−E_sᵀ G E_b`, `−E_bᵀ G E_s` to `(s, b)`, `(b, s)`, for `G = K_g` and
    /// `G = C_g`; a ground end adds nothing. The result is exactly symmetric.
    ///
    /// # Errors
    /// [`Error::EmptySystem`] if there are no bodies.
    pub fn assemble(&self) -> Result<Assembly> {
        let mut out = Assembly::empty();
        self.assemble_into(&mut out)?;
        Ok(out)
    }

    /// As [`System::assemble`], into `out`, reusing its matrices and names where their
    /// sizes allow (no allocation when `out` holds an assembly of the same shape): the same
    /// numbers, bit for bit.
    ///
    /// # Errors
    /// As [`System::assemble`]; `out` is then unchanged.
    pub fn assemble_into(&self, out: &mut Assembly) -> Result<()> {
        if self.bodies.is_empty() {
            return Err(Error::EmptySystem);
        }
        out.bodies.truncate(self.bodies.len());
        let mut offset = 0;
        for (i, b) in self.bodies.iter().enumerate() {
            match out.bodies.get_mut(i) {
                Some(blk) => {
                    blk.name.clear();
                    blk.name.push_str(b.name());
                    blk.offset = offset;
                    blk.ndof = b.ndof();
                }
                None => out.bodies.push(BodyBlock {
                    name: b.name().to_owned(),
                    offset,
                    ndof: b.ndof(),
                }),
            }
            offset += b.ndof();
        }
        let n = offset;
        for x in [&mut out.m, &mut out.c, &mut out.k] {
            if x.shape() == (n, n) {
                x.fill(0.0);
            } else {
                *x = DMatrix::zeros(n, n);
            }
        }
        let (m, c, k) = (&mut out.m, &mut out.c, &mut out.k);
        for (b, blk) in self.bodies.iter().zip(&out.bodies) {
            let m6 = b.mass_matrix_full();
            let (idx, nd) = b.dofs().indices();
            for i in 0..nd {
                for j in 0..nd {
                    m[(blk.offset + i, blk.offset + j)] = m6[(idx[i], idx[j])];
                }
            }
        }
        let mut sides: Vec<(Side, f64)> = Vec::with_capacity(4);
        for (mount, link) in self.mounts.iter().zip(&self.links) {
            sides.clear();
            sides.extend(link.iter().map(|l| {
                let side = Side::new(
                    out.bodies[l.body].offset,
                    self.bodies[l.body].dofs(),
                    &l.point,
                );
                (side, l.sign)
            }));
            add_mount(k, mount.global_stiffness(), &sides);
            add_mount(c, mount.global_damping(), &sides);
        }
        Ok(())
    }
}

/// Every body a mount moves with, as `(name, signed weight, point)`: the first end's parts
/// with `+w`, the second end's with `−w` (eq 7: `Δ = E_s q_s − E_b q_b`).
fn signed_parts(mount: &Mount) -> impl Iterator<Item = (&str, f64, &Vector3<f64>)> {
    [(mount.first(), 1.0), (mount.second(), -1.0)]
        .into_iter()
        .flat_map(|(end, sign)| end.parts().map(move |(name, w, p)| (name, sign * w, p)))
}

/// The error for `what` index `index` of a system holding `count` of them.
fn out_of_range(what: &str, index: usize, count: usize) -> Error {
    Error::CountMismatch {
        what: format!("{what} index {index} of the system"),
        expected: count,
        got: index + 1,
    }
}

/// Adds one mount's contribution `G` (global 3x3 stiffness or damping) to `out`: for every
/// pair of the bodies it moves with, `σ_p σ_r E_pᵀ G E_r` to block `(p, r)`, with `σ = +w` on
/// the first end and `−w` on the second (eq 7). For two plain ends this is `E_sᵀ G E_s`,
/// `E_bᵀ G E_b` on the diagonal and `−E_sᵀ G E_b` off it (eq 15 moved to the left-hand side).
fn add_mount(out: &mut DMatrix<f64>, g: &Matrix3<f64>, sides: &[(Side, f64)]) {
    if g.iter().all(|&v| v == 0.0) {
        return;
    }
    // Diagonal blocks: the upper triangle is computed and mirrored, so `out` stays exactly
    // symmetric.
    for (side, sign) in sides {
        let ge = side.ge(g);
        let f = sign * sign;
        for i in 0..side.n {
            for j in i..side.n {
                let v = f * side.et_w(&ge, i, j);
                out[(side.offset + i, side.offset + j)] += v;
                if i != j {
                    out[(side.offset + j, side.offset + i)] += v;
                }
            }
        }
    }
    // Off-diagonal blocks (p, r) and their transposes (r, p).
    for (a, (p, sp)) in sides.iter().enumerate() {
        for (r, sr) in &sides[a + 1..] {
            let ge_r = r.ge(g);
            let f = sp * sr;
            for i in 0..p.n {
                for j in 0..r.n {
                    let v = f * p.et_w(&ge_r, i, j);
                    out[(p.offset + i, r.offset + j)] += v;
                    out[(r.offset + j, p.offset + i)] += v;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Dof;

    /// u = t + θ × p: for p = (1, 2, 0), t = (0, 0, 0.5), θ = (0, 0, 0.1),
    /// θ × p = (0·0 − 0.1·2, 0.1·1 − 0·0, 0·2 − 0·1) = (−0.2, 0.1, 0).
    #[test]
    fn rigid_motion_by_hand() {
        let mut sys = System::new();
        let b = Body::with_principal_inertia("a", 1.0, [1.0; 3], &Dof::ALL).unwrap();
        sys.add_body(b.at([1.0, 2.0, 0.0]).unwrap()).unwrap();
        let b = Body::with_principal_inertia("b", 1.0, [1.0; 3], &[Dof::Y, Dof::Gamma]).unwrap();
        sys.add_body(b).unwrap();
        assert_eq!(sys.ndof(), 8);
        assert_eq!(sys.body("b").unwrap().ndof(), 2);
        assert!(sys.body("c").is_none());
        let q = sys.rigid_motion(&Vector3::new(0.0, 0.0, 0.5), &Vector3::new(0.0, 0.0, 0.1));
        let expect = [-0.2, 0.1, 0.5, 0.0, 0.0, 0.1, 0.0, 0.1];
        for (a, b) in q.iter().zip(expect) {
            assert!((a - b).abs() < 1e-15, "{q}");
        }
    }
}
