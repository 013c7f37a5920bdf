//! The chassis-cab-carriage system as a `covib-mount` system (paper §2.4, eqs 31-50).

use covib_mount::{Assembly, Body, Dof, End, Mount, System};

use crate::layout::{BodyId, Layout};
use crate::{Params, Result};

/// The DOFs every body of the coupling model keeps: bounce, roll, pitch (eqs 31-33).
pub const DOFS: [Dof; 3] = [Dof::Z, Dof::Alpha, Dof::Beta];

/// The diagonal of the 9-DOF mass matrix, `diag(m, I_x, I_y)` of chassis, cab and carriage
/// in state order (eqs 35, 42, 47).
pub fn mass_diagonal(p: &Params) -> [f64; 9] {
    [
        p["m_cha"],
        p["ix_cha"],
        p["iy_cha"],
        p["m_cab"],
        p["ix_cab"],
        p["iy_cab"],
        p["m_car"],
        p["ix_car"],
        p["iy_car"],
    ]
}

/// The mount-model system of MODEL.md §3: chassis on four ground suspensions, cab on four
/// mounts, carriage on eight, all vertical.
pub fn system(p: &Params) -> Result<System> {
    let layout = Layout::new(p);
    let mut sys = System::new();
    let inertia = [
        ("m_cha", "ix_cha", "iy_cha"),
        ("m_cab", "ix_cab", "iy_cab"),
        ("m_car", "ix_car", "iy_car"),
    ];
    for ((id, (m, ix, iy)), cog) in BodyId::ALL.into_iter().zip(inertia).zip(layout.cog) {
        // I_z is not kept (DOFs z, α, β): its value does not enter; 0 is allowed.
        let body = Body::with_principal_inertia(id.name(), p[m], [p[ix], p[iy], 0.0], &DOFS)?
            .at([cog[0], cog[1], 0.0])?;
        sys.add_body(body)?;
    }
    for e in &layout.elements {
        let upper = End::body(e.upper.name(), [e.local[0], e.local[1], 0.0]);
        let lower = match e.lower {
            None => End::ground(),
            Some(b) => {
                let cog = layout.cog[BodyId::ALL.iter().position(|&x| x == b).unwrap_or(0)];
                End::body(b.name(), [e.global[0] - cog[0], e.global[1] - cog[1], 0.0])
            }
        };
        sys.add_mount(Mount::vertical(
            e.name,
            upper,
            lower,
            p[e.stiffness_param],
            p[e.damping_param],
        )?)?;
    }
    Ok(sys)
}

/// The assembled `M, C, K` of the 9-DOF coupling model (eqs 35-37, 42-44, 47-49).
pub fn assemble(p: &Params) -> Result<Assembly> {
    Ok(system(p)?.assemble()?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{DMatrix, RowVector3};

    /// The row `(1, y, -x)` of a vertical element at plan point `(x, y)` (MODEL.md §1).
    fn e(x: f64, y: f64) -> RowVector3<f64> {
        RowVector3::new(1.0, y, -x)
    }

    #[test]
    fn chassis_block_is_paper_eq_37() {
        // K_cha = E_susᵀ K_sus E_sus + E_cha,cabᵀ K_cab E_cha,cab + E_cha,carᵀ K_car E_cha,car,
        // built here row by row from the paper's eqs 38-40 (MODEL.md numbering).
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
        // E_cha rows from eq 39; the global block is its negative (MODEL.md §1 sign).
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
        let p = Params::baseline();
        let a = assemble(&p).unwrap();
        let diag = [
            p["m_cha"],
            p["ix_cha"],
            p["iy_cha"],
            p["m_cab"],
            p["ix_cab"],
            p["iy_cab"],
            p["m_car"],
            p["ix_car"],
            p["iy_car"],
        ];
        assert_eq!(
            a.m,
            DMatrix::from_diagonal(&nalgebra::DVector::from_row_slice(&diag))
        );
    }
}
