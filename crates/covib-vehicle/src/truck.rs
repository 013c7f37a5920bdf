//! The truck's coupling-model assembly (chassis, cab, carriage; axles held), from the file.

use covib_mount::Assembly;

use crate::{Params, Result, model};

/// The assembled `M, C, K` of the 9-DOF coupling model (eqs 35-37, 42-44, 47-49): the
/// file's `[coupling]` set with the axles held, so the suspensions act as springs to ground.
///
/// # Errors
/// A value that breaks a rule of the file.
pub fn assemble(p: &Params) -> Result<Assembly> {
    let m = model();
    let ev = m.evaluate(p.values())?;
    Ok(m.coupling_assembly(&ev)
        .map_err(covib_system::SystemError::from)?
        .expect("the truck file has a [coupling] section"))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, RowVector3};

    /// The row `(1, y, -x)` of a vertical element at plan point `(x, y)` (docs/MODEL.md §1).
    fn e(x: f64, y: f64) -> RowVector3<f64> {
        RowVector3::new(1.0, y, -x)
    }

    #[test]
    fn chassis_block_is_paper_eq_37() {
        // K_cha = E_susᵀ K_sus E_sus + E_cha,cabᵀ K_cab E_cha,cab + E_cha,carᵀ K_car E_cha,car,
        // built here row by row from the paper's eqs 38-40 (docs/MODEL.md numbering).
        let p = Params::baseline();
        let rows: Vec<(RowVector3<f64>, f64)> = vec![
            (e(p["l1"], p["l3"]), p["k_sus1"]),
            (e(p["l1"], -p["l3"]), p["k_sus2"]),
            (e(-p["l2"], p["l4"]), p["k_sus3"]),
            (e(-p["l2"], -p["l4"]), p["k_sus4"]),
            (e(p["l5"] + p["l11"], p["l13"]), p["k_cab1"]),
            (e(p["l5"] + p["l11"], -p["l13"]), p["k_cab2"]),
            (e(p["l5"] - p["l12"], p["l14"]), p["k_cab3"]),
            (e(p["l5"] - p["l12"], -p["l14"]), p["k_cab4"]),
            (e(p["l23"] - p["l6"], p["l25"]), p["k_car1"]),
            (e(p["l23"] - p["l6"], -p["l25"]), p["k_car2"]),
            (e(p["l21"] - p["l6"], p["l26"]), p["k_car3"]),
            (e(p["l21"] - p["l6"], -p["l26"]), p["k_car4"]),
            (e(-p["l22"] - p["l6"], p["l27"]), p["k_car5"]),
            (e(-p["l22"] - p["l6"], -p["l27"]), p["k_car6"]),
            (e(-p["l24"] - p["l6"], p["l28"]), p["k_car7"]),
            (e(-p["l24"] - p["l6"], -p["l28"]), p["k_car8"]),
        ];
        let mut k = DMatrix::zeros(3, 3);
        for (row, kz) in &rows {
            k += row.transpose() * row * *kz;
        }
        let a = assemble(&p).unwrap();
        let got = a.k.view((0, 0), (3, 3));
        for i in 0..3 {
            for j in 0..3 {
                let tol = 1e-9 * k[(i, i)].abs().max(k[(j, j)].abs());
                assert!((got[(i, j)] - k[(i, j)]).abs() <= tol, "({i},{j})");
            }
        }
    }

    #[test]
    fn cab_coupling_block_is_paper_form() {
        // K_sb for s = cab, b = chassis: Σ E_cabᵀ k E_cha with E_cab rows from eq 45 and
        // E_cha rows from eq 39; the global block is its negative (docs/MODEL.md §1 sign).
        let p = Params::baseline();
        let mut ksb = DMatrix::zeros(3, 3);
        let pts = [
            (p["l11"], p["l13"], "k_cab1"),
            (p["l11"], -p["l13"], "k_cab2"),
            (-p["l12"], p["l14"], "k_cab3"),
            (-p["l12"], -p["l14"], "k_cab4"),
        ];
        for (x, y, k) in pts {
            ksb += e(x, y).transpose() * e(x + p["l5"], y) * p[k];
        }
        let a = assemble(&p).unwrap();
        let got = a.k.view((3, 0), (3, 3));
        for i in 0..3 {
            for j in 0..3 {
                assert!((got[(i, j)] + ksb[(i, j)]).abs() <= 1e-9 * ksb.amax());
            }
        }
    }

    #[test]
    fn mass_matrix_is_eqs_35_42_47() {
        // diag(m, I_x, I_y) of chassis, cab and carriage in state order.
        let p = Params::baseline();
        let a = assemble(&p).unwrap();
        let names = [
            "m_cha", "ix_cha", "iy_cha", "m_cab", "ix_cab", "iy_cab", "m_car", "ix_car", "iy_car",
        ];
        let diag = names.map(|n| p[n]);
        assert_eq!(
            a.m,
            DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&diag))
        );
    }
}
