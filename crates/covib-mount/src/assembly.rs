//! The assembled second-order system `M q̈ + C q̇ + K q = F` (paper eqs 14-15).

use nalgebra::DMatrix;

/// Where one body's generalized coordinates sit in the global vector `q`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BodyBlock {
    /// The body's name, as given when it was added.
    pub name: String,
    /// Index of the body's first coordinate in `q`.
    pub offset: usize,
    /// Number of coordinates the body keeps.
    pub ndof: usize,
}

impl BodyBlock {
    /// The index range of the body's coordinates in `q`.
    pub fn range(&self) -> std::ops::Range<usize> {
        self.offset..self.offset + self.ndof
    }
}

/// The global mass, damping and stiffness matrices of a multi-supported system.
///
/// Sign convention (docs/MODEL.md §1): the diagonal block `(s, s)` of `k` is `K_ss`, which holds
/// every mount touching body `s`; an off-diagonal block `(s, b)` of `k` is `-K_sb`, because
/// the coupling term `K_sb q_b` of eq 15 stands on the right-hand side with a plus sign.
/// The same holds for `c`. So `M q̈ + C q̇ + K q = F` with these global matrices.
#[derive(Debug, Clone, PartialEq)]
pub struct Assembly {
    /// The bodies in the order of their coordinates in `q`.
    pub bodies: Vec<BodyBlock>,
    /// Global mass matrix `M = blockdiag(M_b)`.
    pub m: DMatrix<f64>,
    /// Global damping matrix `C`.
    pub c: DMatrix<f64>,
    /// Global stiffness matrix `K`.
    pub k: DMatrix<f64>,
}

impl Assembly {
    /// An assembly of no bodies (0 x 0 matrices): a target for
    /// [`System::assemble_into`](crate::System::assemble_into).
    pub fn empty() -> Assembly {
        Assembly {
            bodies: Vec::new(),
            m: DMatrix::zeros(0, 0),
            c: DMatrix::zeros(0, 0),
            k: DMatrix::zeros(0, 0),
        }
    }

    /// The total number of coordinates (size of `m`, `c`, `k`).
    pub fn ndof(&self) -> usize {
        self.m.nrows()
    }

    /// The index in [`bodies`](Self::bodies) of the body called `name`.
    pub fn body_index(&self, name: &str) -> Option<usize> {
        self.bodies.iter().position(|b| b.name == name)
    }

    fn ranges(
        &self,
        r: usize,
        s: usize,
    ) -> crate::Result<(std::ops::Range<usize>, std::ops::Range<usize>)> {
        let count = self.bodies.len();
        let size = self.m.nrows();
        let mut out = [0..0, 0..0];
        for (slot, index) in out.iter_mut().zip([r, s]) {
            let block = self
                .bodies
                .get(index)
                .ok_or(crate::Error::BodyIndexOutOfRange { index, count })?;
            let range = block.range();
            let fits = [&self.m, &self.c, &self.k]
                .iter()
                .all(|a| a.nrows() >= range.end && a.ncols() >= range.end);
            if !fits {
                return Err(crate::Error::InconsistentAssembly {
                    body: block.name.clone(),
                    end: range.end,
                    size,
                });
            }
            *slot = range;
        }
        let [a, b] = out;
        Ok((a, b))
    }

    fn paper_block(&self, a: &DMatrix<f64>, r: usize, s: usize) -> crate::Result<DMatrix<f64>> {
        let (rr, rs) = self.ranges(r, s)?;
        let blk = a
            .view((rr.start, rs.start), (rr.len(), rs.len()))
            .into_owned();
        Ok(if r == s { blk } else { -blk })
    }

    /// The mass block `M_b` of body `b`.
    ///
    /// # Errors
    /// [`Error::BodyIndexOutOfRange`](crate::Error::BodyIndexOutOfRange),
    /// [`Error::InconsistentAssembly`](crate::Error::InconsistentAssembly).
    pub fn mass_block(&self, b: usize) -> crate::Result<DMatrix<f64>> {
        self.paper_block(&self.m, b, b)
    }

    /// The stiffness block `K_rs` with the paper's sign (eqs 14-15): for `r = s` the block
    /// `K_ss` of every mount touching `s`; for `r ≠ s` the coupling `K_rs = Σ E_rᵀ K_g E_s`
    /// over the mounts joining them, which is minus block `(r, s)` of [`k`](Self::k).
    ///
    /// # Errors
    /// As [`mass_block`](Self::mass_block).
    pub fn stiffness_block(&self, r: usize, s: usize) -> crate::Result<DMatrix<f64>> {
        self.paper_block(&self.k, r, s)
    }

    /// The damping block `C_rs` with the paper's sign, as
    /// [`stiffness_block`](Self::stiffness_block).
    ///
    /// # Errors
    /// As [`mass_block`](Self::mass_block).
    pub fn damping_block(&self, r: usize, s: usize) -> crate::Result<DMatrix<f64>> {
        self.paper_block(&self.c, r, s)
    }
}
