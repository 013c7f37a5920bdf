//! The six rigid-body degrees of freedom and sets of them.

use std::fmt;

/// One rigid-body generalized coordinate at a body's reference point (paper eqs 1-2).
///
/// Translations first, then small rotations about the x, y and z axes. The canonical order
/// `x, y, z, α, β, γ` is the order of the columns of the displacement transform `E`.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize, serde::Deserialize,
)]
pub enum Dof {
    /// Translation along x (m).
    X,
    /// Translation along y (m).
    Y,
    /// Translation along z (m), bounce in the vehicle.
    Z,
    /// Rotation α about x (rad), roll in the vehicle.
    Alpha,
    /// Rotation β about y (rad), pitch in the vehicle.
    Beta,
    /// Rotation γ about z (rad), yaw.
    Gamma,
}

impl Dof {
    /// All six DOFs in canonical order.
    pub const ALL: [Dof; 6] = [Dof::X, Dof::Y, Dof::Z, Dof::Alpha, Dof::Beta, Dof::Gamma];

    /// Position in the canonical order `x, y, z, α, β, γ` (0..6), the column of `E`.
    pub fn index(self) -> usize {
        self as usize
    }

    /// Whether this is a rotation (α, β or γ).
    pub fn is_rotation(self) -> bool {
        self.index() >= 3
    }

    /// Short name: `"x"`, `"y"`, `"z"`, `"alpha"`, `"beta"`, `"gamma"`.
    pub fn name(self) -> &'static str {
        match self {
            Dof::X => "x",
            Dof::Y => "y",
            Dof::Z => "z",
            Dof::Alpha => "alpha",
            Dof::Beta => "beta",
            Dof::Gamma => "gamma",
        }
    }
}

impl fmt::Display for Dof {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A set of kept DOFs, always iterated in canonical order `x, y, z, α, β, γ`.
///
/// A body's generalized coordinates `q_b` are its kept DOFs in this order, whatever order
/// they were listed in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct DofSet {
    bits: u8,
}

impl DofSet {
    /// All six DOFs.
    pub const ALL: DofSet = DofSet { bits: 0b11_1111 };

    /// Builds a set from a list; `Err(dof)` names the first DOF listed twice.
    pub(crate) fn from_slice(dofs: &[Dof]) -> std::result::Result<DofSet, Dof> {
        let mut bits = 0u8;
        for &d in dofs {
            let bit = 1u8 << d.index();
            if bits & bit != 0 {
                return Err(d);
            }
            bits |= bit;
        }
        Ok(DofSet { bits })
    }

    /// The set with `dof` added.
    pub fn with(self, dof: Dof) -> DofSet {
        DofSet {
            bits: self.bits | (1 << dof.index()),
        }
    }

    /// Whether the set holds `dof`.
    pub fn contains(self, dof: Dof) -> bool {
        self.bits & (1 << dof.index()) != 0
    }

    /// Number of DOFs in the set.
    pub fn len(self) -> usize {
        self.bits.count_ones() as usize
    }

    /// Whether the set is empty.
    pub fn is_empty(self) -> bool {
        self.bits == 0
    }

    /// Position of `dof` within the set (its row in `q_b`), if present.
    pub fn position(self, dof: Dof) -> Option<usize> {
        self.contains(dof)
            .then(|| (self.bits & ((1u8 << dof.index()) - 1)).count_ones() as usize)
    }

    /// The DOFs of the set in canonical order.
    pub fn iter(self) -> impl Iterator<Item = Dof> {
        Dof::ALL.into_iter().filter(move |&d| self.contains(d))
    }

    /// The canonical indices (columns of `E`) of the DOFs, in order; the first
    /// [`len`](Self::len) entries are valid.
    pub(crate) fn indices(self) -> ([usize; 6], usize) {
        let mut out = [0usize; 6];
        let mut n = 0;
        for d in self.iter() {
            out[n] = d.index();
            n += 1;
        }
        (out, n)
    }
}

impl fmt::Display for DofSet {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let names: Vec<&str> = self.iter().map(Dof::name).collect();
        f.write_str(&names.join(", "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn set_is_canonical_and_positions_count_lower_dofs() {
        let s = DofSet::from_slice(&[Dof::Beta, Dof::Z, Dof::Alpha]).unwrap();
        assert_eq!(
            s.iter().collect::<Vec<_>>(),
            vec![Dof::Z, Dof::Alpha, Dof::Beta]
        );
        assert_eq!(s.len(), 3);
        assert_eq!(s.position(Dof::Z), Some(0));
        assert_eq!(s.position(Dof::Beta), Some(2));
        assert_eq!(s.position(Dof::X), None);
        assert_eq!(s.to_string(), "z, alpha, beta");
        assert_eq!(DofSet::from_slice(&[Dof::X, Dof::X]), Err(Dof::X));
        assert_eq!(DofSet::ALL.len(), 6);
        let (idx, n) = s.indices();
        assert_eq!(&idx[..n], &[2, 3, 4]);
    }
}
