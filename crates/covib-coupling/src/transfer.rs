//! Transfer functions `G(s) = (sI - D_coupled)⁻¹ B` (paper eqs 63-64) and the block forms
//! for excitation of the basis (eq 65, and eqs 66-67 corrected as docs/MODEL.md §2 says; sprung
//! bodies that interact with each other are taken together as one block).

use nalgebra::DMatrix;
use num_complex::Complex64;

use crate::complex_lu::ComplexLu;
use crate::error::{CouplingError, Result};
use crate::state_space::StateSpace;

/// `sI - D`, and an error if `s` is not finite.
fn shifted(s: Complex64, d: &DMatrix<f64>) -> Result<DMatrix<Complex64>> {
    if !s.re.is_finite() || !s.im.is_finite() {
        return Err(CouplingError::NonFiniteFrequency { value: s });
    }
    let n = d.nrows();
    Ok(DMatrix::from_fn(n, n, |i, j| {
        let v = Complex64::new(-d[(i, j)], 0.0);
        if i == j { v + s } else { v }
    }))
}

/// Solves `(sI - D) X = rhs`, or `SingularAtS` if `sI - D` is singular to working precision.
fn solve_shifted(
    s: Complex64,
    d: &DMatrix<f64>,
    mut rhs: DMatrix<Complex64>,
) -> Result<DMatrix<Complex64>> {
    let n = d.nrows();
    let lu = ComplexLu::new(shifted(s, d)?, None);
    if lu.min_rel_pivot <= n as f64 * f64::EPSILON {
        return Err(CouplingError::SingularAtS { s });
    }
    lu.solve_in_place(&mut rhs);
    Ok(rhs)
}

fn to_complex(m: &DMatrix<f64>) -> DMatrix<Complex64> {
    m.map(|v| Complex64::new(v, 0.0))
}

/// The response of the system to forces on the basis only (paper eqs 65-67, corrected):
/// `G_B→B = (sI - D_B - Σ_i A_{B,Si} (sI - D_Si)⁻¹ A_{Si,B})⁻¹ B_B` (eq 65, a Schur
/// complement) and `G_B→Si = (sI - D_Si)⁻¹ A_{Si,B} G_B→B` (the correct form of eqs 66-67:
/// as printed they invert the singular `A_{Si,B}`). Sprung bodies that interact with each
/// other form one group `S_g` in these sums, `D_Sg` being `D_coupled` on all their states
/// (with the interaction blocks) and `A_{Sg,B}`, `A_{B,Sg}` their stacked blocks.
#[derive(Debug, Clone, PartialEq)]
pub struct BasisTransfer {
    /// `G_B→B`: basis states (`2 n_B` rows) per basis force (`n_B` columns).
    pub basis: DMatrix<Complex64>,
    /// `G_B→Si` for each sprung body: its states (`2 n_Si` rows) per basis force.
    pub sprung: Vec<DMatrix<Complex64>>,
}

/// The sprung bodies (listed indices from 1) in groups of bodies joined by interactions
/// (connected through nonzero blocks of `D_coupled`), each group ascending, the groups in
/// the order of their first body.
fn sprung_groups(ss: &StateSpace) -> Vec<Vec<usize>> {
    let nb = ss.bodies().len();
    let mut group: Vec<usize> = (0..nb).collect();
    for r in 1..nb {
        for s in r + 1..nb {
            let joined = [(r, s), (s, r)].iter().any(|&(a, b)| {
                ss.interaction_matrix(a, b)
                    .is_some_and(|m| m.iter().any(|v| *v != 0.0))
            });
            if joined {
                // relabel the later group with the earlier one
                let (keep, drop) = (group[r].min(group[s]), group[r].max(group[s]));
                group
                    .iter_mut()
                    .filter(|g| **g == drop)
                    .for_each(|g| *g = keep);
            }
        }
    }
    let mut groups: Vec<Vec<usize>> = Vec::new();
    for k in 1..nb {
        match groups.iter_mut().find(|g| group[g[0]] == group[k]) {
            Some(g) => g.push(k),
            None => groups.push(vec![k]),
        }
    }
    groups
}

impl StateSpace {
    /// `G(s) = (sI - D_coupled)⁻¹ B` (eq 63) at a complex `s`: all states (rows, listed
    /// order, velocities first per body) per input force (columns, listed order).
    ///
    /// # Errors
    /// [`CouplingError::NonFiniteFrequency`], or [`CouplingError::SingularAtS`] if `s` is an
    /// eigenvalue of `D_coupled` to working precision.
    pub fn transfer(&self, s: Complex64) -> Result<DMatrix<Complex64>> {
        solve_shifted(s, self.d_coupled(), to_complex(self.b()))
    }

    /// Frequency responses `G(i 2π f)` for every frequency `f` (Hz) of `freqs`.
    ///
    /// # Errors
    /// [`CouplingError::NonFiniteFrequency`] for a non-finite frequency, and as
    /// [`StateSpace::transfer`].
    pub fn frequency_response(&self, freqs: &[f64]) -> Result<Vec<DMatrix<Complex64>>> {
        freqs
            .iter()
            .map(|&f| {
                if !f.is_finite() {
                    return Err(CouplingError::NonFiniteFrequency {
                        value: Complex64::new(f, 0.0),
                    });
                }
                self.transfer(Complex64::new(0.0, 2.0 * std::f64::consts::PI * f))
            })
            .collect()
    }

    /// The block forms for excitation of the basis: eq 65 and the corrected eqs 66-67.
    ///
    /// # Errors
    /// As [`StateSpace::transfer`], also when `sI - D_Si` of a sprung body is singular.
    pub fn basis_transfer(&self, s: Complex64) -> Result<BasisTransfer> {
        let bodies = self.bodies();
        let basis = &bodies[0];
        let nb = 2 * basis.ndof;
        let d_b = self.state_matrix(0).expect("the basis exists");
        // Z = sI - D_B - Σ_g A_{B,Sg} (sI - D_Sg)⁻¹ A_{Sg,B}
        let mut z = shifted(s, &d_b)?;
        let groups = sprung_groups(self);
        let mut ys = Vec::with_capacity(groups.len());
        for g in &groups {
            let (d_g, a_gb, a_bg) = if let [k] = g[..] {
                (
                    self.state_matrix(k).expect("listed body"),
                    self.interaction_matrix(k, 0).expect("listed body"),
                    self.interaction_matrix(0, k).expect("listed body"),
                )
            } else {
                let states: Vec<usize> = g.iter().flat_map(|&k| bodies[k].states()).collect();
                let d = self.d_coupled();
                let basis_states: Vec<usize> = basis.states().collect();
                (
                    d.select_rows(&states).select_columns(&states),
                    d.select_rows(&states).select_columns(&basis_states),
                    d.select_rows(&basis_states).select_columns(&states),
                )
            };
            // Y = (sI - D_Sg)⁻¹ A_{Sg,B}
            let y = solve_shifted(s, &d_g, to_complex(&a_gb))?;
            z -= &to_complex(&a_bg) * &y;
            ys.push(y);
        }
        let lu = ComplexLu::new(z, None);
        if lu.min_rel_pivot <= nb as f64 * f64::EPSILON {
            return Err(CouplingError::SingularAtS { s });
        }
        let mut g_bb = to_complex(
            &self
                .b()
                .view((basis.state_offset, basis.input_offset), (nb, basis.ndof))
                .into_owned(),
        );
        lu.solve_in_place(&mut g_bb);
        let mut sprung = vec![DMatrix::zeros(0, 0); bodies.len() - 1];
        for (g, y) in groups.iter().zip(&ys) {
            let gy = y * &g_bb;
            let mut row = 0;
            for &k in g {
                let rows = 2 * bodies[k].ndof;
                sprung[k - 1] = gy.rows(row, rows).into_owned();
                row += rows;
            }
        }
        Ok(BasisTransfer {
            basis: g_bb,
            sprung,
        })
    }
}
