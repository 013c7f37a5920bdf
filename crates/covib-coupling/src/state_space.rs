//! The state-space form of a basis with sprung bodies (paper §2.2, eqs 16-25) and the
//! coupling and attenuation coefficients (§2.3, eqs 26-30) by the reference path.

use covib_mount::Assembly;
use nalgebra::DMatrix;

use crate::error::{CouplingError, Result};
use crate::layout::{Slot, resolve, spd_inverse};
use crate::lyapunov::inspection_norm;

/// One listed body: where its coordinates, inputs and states sit.
///
/// States are in listed order (basis first, then the sprung bodies in the order given), each
/// body's block being `Q_b = (q̇_b, q_b)` (velocities first, eq 16). Inputs (the columns of
/// `B`, the forces `U_b`) and mode shapes are in listed order too.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct StateBody {
    /// The body's name.
    pub name: String,
    /// First coordinate of the body in the assembly's `q`.
    pub dof_offset: usize,
    /// Number of coordinates (DOFs) of the body.
    pub ndof: usize,
    /// First input of the body among the columns of `B` (listed order).
    pub input_offset: usize,
    /// First state of the body in the state vector.
    pub state_offset: usize,
}

impl StateBody {
    /// All states of the body: velocities, then displacements.
    pub fn states(&self) -> std::ops::Range<usize> {
        self.state_offset..self.state_offset + 2 * self.ndof
    }
    /// The velocity states `q̇_b`.
    pub fn velocity_states(&self) -> std::ops::Range<usize> {
        self.state_offset..self.state_offset + self.ndof
    }
    /// The displacement states `q_b`.
    pub fn displacement_states(&self) -> std::ops::Range<usize> {
        self.state_offset + self.ndof..self.state_offset + 2 * self.ndof
    }
    /// The body's inputs (columns of `B`) and its entries in a mode shape.
    pub fn inputs(&self) -> std::ops::Range<usize> {
        self.input_offset..self.input_offset + self.ndof
    }
}

/// The state matrices of a multi-supported system with one basis and sprung bodies:
/// `D_uncoupled` (eq 24), the couplings' `A_i` (eq 25), `D_coupled` (eq 23, with the
/// interactions between sprung bodies) and the input matrix `B` (eq 61).
#[derive(Debug, Clone, PartialEq)]
pub struct StateSpace {
    bodies: Vec<StateBody>,
    m_inv: Vec<DMatrix<f64>>,
    d_uncoupled: DMatrix<f64>,
    d_coupled: DMatrix<f64>,
    a: Vec<DMatrix<f64>>,
    b: DMatrix<f64>,
}

/// `M_k⁻¹` of every listed body, from the assembly's mass matrix.
pub(crate) fn mass_inverses(asm: &Assembly, slots: &[Slot]) -> Result<Vec<DMatrix<f64>>> {
    let n = asm.m.nrows();
    slots
        .iter()
        .map(|s| {
            let mut inv = DMatrix::zeros(s.ndof, s.ndof);
            let mut work = vec![0.0; s.ndof * s.ndof];
            if spd_inverse(
                asm.m.as_slice(),
                n,
                s.dof_offset,
                s.ndof,
                inv.as_mut_slice(),
                &mut work,
            ) {
                Ok(inv)
            } else {
                Err(CouplingError::MassNotPositiveDefinite {
                    body: asm.bodies[s.body].name.clone(),
                })
            }
        })
        .collect()
}

impl StateSpace {
    /// Builds the state space of `asm` with `basis` as the basis `B` and `sprung` as the
    /// sprung bodies `S_1, S_2, …` (one coupling `(B, S_i)` each).
    ///
    /// # Errors
    /// [`CouplingError::BodyLayout`], [`CouplingError::DimensionMismatch`],
    /// [`CouplingError::NonFinite`], [`CouplingError::MassCoupling`] for a malformed assembly;
    /// [`CouplingError::UnknownBody`], [`CouplingError::DuplicateBody`],
    /// [`CouplingError::UnlistedBody`] for bad names;
    /// [`CouplingError::MassNotPositiveDefinite`]. Sprung bodies may interact with each
    /// other (see the crate docs).
    pub fn new(asm: &Assembly, basis: &str, sprung: &[&str]) -> Result<Self> {
        let mut slots = Vec::new();
        resolve(asm, basis, sprung, &mut slots)?;
        let m_inv = mass_inverses(asm, &slots)?;
        let ndof: usize = slots.iter().map(|s| s.ndof).sum();
        let ns = 2 * ndof;
        let bodies: Vec<StateBody> = slots
            .iter()
            .map(|s| StateBody {
                name: asm.bodies[s.body].name.clone(),
                dof_offset: s.dof_offset,
                ndof: s.ndof,
                input_offset: s.input_offset,
                state_offset: s.state_offset,
            })
            .collect();
        let block = |mat: &DMatrix<f64>, r: &StateBody, c: &StateBody| {
            mat.view((r.dof_offset, c.dof_offset), (r.ndof, c.ndof))
                .into_owned()
        };
        // D_b = [-M_b⁻¹ C_bb, -M_b⁻¹ K_bb; I, 0] (eqs 18-19), D_uncoupled = blockdiag (eq 24)
        let mut d_uncoupled = DMatrix::zeros(ns, ns);
        let mut b = DMatrix::zeros(ns, ndof);
        for (k, body) in bodies.iter().enumerate() {
            let n = body.ndof;
            let so = body.state_offset;
            let mc = -&m_inv[k] * block(&asm.c, body, body);
            let mk = -&m_inv[k] * block(&asm.k, body, body);
            d_uncoupled.view_mut((so, so), (n, n)).copy_from(&mc);
            d_uncoupled.view_mut((so, so + n), (n, n)).copy_from(&mk);
            d_uncoupled
                .view_mut((so + n, so), (n, n))
                .fill_with_identity();
            // B_b = [M_b⁻¹; 0] (eqs 55-57, 61)
            b.view_mut((so, body.input_offset), (n, n))
                .copy_from(&m_inv[k]);
        }
        // A_rs = [M_r⁻¹ C_rs, M_r⁻¹ K_rs; 0, 0] (eqs 20-21) with the paper-sign coupling
        // blocks C_rs = -C_global(r, s), K_rs = -K_global(r, s), written into block (r, s)
        // of `target`
        let put_interaction = |target: &mut DMatrix<f64>, r: usize, s: usize| {
            let (br, bs) = (&bodies[r], &bodies[s]);
            let c_rs = -block(&asm.c, br, bs);
            let k_rs = -block(&asm.k, br, bs);
            target
                .view_mut((br.state_offset, bs.state_offset), (br.ndof, bs.ndof))
                .copy_from(&(&m_inv[r] * c_rs));
            target
                .view_mut(
                    (br.state_offset, bs.state_offset + bs.ndof),
                    (br.ndof, bs.ndof),
                )
                .copy_from(&(&m_inv[r] * k_rs));
        };
        // A_i holds A_{Si,B} and A_{B,Si} (eq 25)
        let mut a = Vec::with_capacity(bodies.len().saturating_sub(1));
        for si in 1..bodies.len() {
            let mut ai = DMatrix::zeros(ns, ns);
            put_interaction(&mut ai, si, 0);
            put_interaction(&mut ai, 0, si);
            a.push(ai);
        }
        // D_coupled = D_uncoupled + Σ A_i (eq 23), plus the interactions between two sprung
        // bodies, which belong to no coupling (B, S_i)
        let mut d_coupled = d_uncoupled.clone();
        for ai in &a {
            d_coupled += ai;
        }
        for r in 1..bodies.len() {
            for s in (1..bodies.len()).filter(|&s| s != r) {
                let (br, bs) = (&bodies[r], &bodies[s]);
                let zero = |m: &DMatrix<f64>| block(m, br, bs).iter().all(|v| *v == 0.0);
                if !(zero(&asm.c) && zero(&asm.k)) {
                    put_interaction(&mut d_coupled, r, s);
                }
            }
        }
        Ok(Self {
            bodies,
            m_inv,
            d_uncoupled,
            d_coupled,
            a,
            b,
        })
    }

    /// The listed bodies: the basis first, then the sprung bodies in the order given.
    pub fn bodies(&self) -> &[StateBody] {
        &self.bodies
    }

    /// Number of couplings (sprung bodies).
    pub fn n_couplings(&self) -> usize {
        self.a.len()
    }

    /// Number of states, twice the number of DOFs.
    pub fn n_states(&self) -> usize {
        self.d_coupled.nrows()
    }

    /// `D_uncoupled = blockdiag(D_B, D_S1, …)` (eq 24).
    pub fn d_uncoupled(&self) -> &DMatrix<f64> {
        &self.d_uncoupled
    }

    /// `D_coupled`, the first-order form of the whole system: `D_uncoupled + Σ_i A_i`
    /// (eq 23) plus the blocks `A_rs` between two sprung bodies that interact (which no
    /// `A_i` holds).
    pub fn d_coupled(&self) -> &DMatrix<f64> {
        &self.d_coupled
    }

    /// The interaction matrix `A_i` of coupling `i` (basis with the `i`-th sprung body,
    /// 0-based), eq 25; `None` if there is no such coupling.
    pub fn a(&self, i: usize) -> Option<&DMatrix<f64>> {
        self.a.get(i)
    }

    /// The input matrix `B = blockdiag([M_b⁻¹; 0])` (eqs 55-57, 61), states x inputs.
    pub fn b(&self) -> &DMatrix<f64> {
        &self.b
    }

    /// `M_b⁻¹` of listed body `k`.
    pub fn mass_inverse(&self, k: usize) -> Option<&DMatrix<f64>> {
        self.m_inv.get(k)
    }

    /// The state matrix `D_b` of listed body `k` (eqs 18-19).
    pub fn state_matrix(&self, k: usize) -> Option<DMatrix<f64>> {
        let b = self.bodies.get(k)?;
        let r = b.states();
        Some(
            self.d_uncoupled
                .view((r.start, r.start), (r.len(), r.len()))
                .into_owned(),
        )
    }

    /// The interaction matrix `A_rs` of listed body `r` driven by listed body `s` (eqs
    /// 20-21), the block `(r, s)` of `D_coupled`; `None` if `r == s` or an index is out of
    /// range. Zero when no mount joins the two bodies.
    pub fn interaction_matrix(&self, r: usize, s: usize) -> Option<DMatrix<f64>> {
        if r == s {
            return None;
        }
        let (br, bs) = (self.bodies.get(r)?, self.bodies.get(s)?);
        let (rr, rs) = (br.states(), bs.states());
        Some(
            self.d_coupled
                .view((rr.start, rs.start), (rr.len(), rs.len()))
                .into_owned(),
        )
    }

    /// Coupling coefficients `γ_i = ‖A_i‖_F / ‖D_coupled‖_F` (eq 26), one per sprung body.
    pub fn coupling_coefficients(&self) -> Vec<f64> {
        let dn = self.d_coupled.norm();
        self.a.iter().map(|a| a.norm() / dn).collect()
    }

    /// Attenuation coefficients `λ_i = ‖H(D_coupled)‖₂ / ‖H(D_coupled − A_i)‖₂` (eq 28,
    /// kept as written: see the crate docs), by the reference path: full-size
    /// [`crate::inspection_matrix`] solves on nalgebra's Schur form. `D_coupled − A_i`
    /// keeps every interaction between sprung bodies.
    ///
    /// # Errors
    /// As [`crate::inspection_matrix`], for `D_coupled` or any `D_coupled − A_i`.
    pub fn attenuation_coefficients(&self) -> Result<Vec<f64>> {
        let h = inspection_norm(&self.d_coupled)?;
        self.a
            .iter()
            .map(|a| Ok(h / inspection_norm(&(&self.d_coupled - a))?))
            .collect()
    }
}
