//! Checking an [`Assembly`] and resolving the basis and sprung bodies into state positions.

// Index loops mirror the textbook (LAPACK) formulation of these kernels.
#![allow(clippy::needless_range_loop)]

use covib_mount::Assembly;
use nalgebra::DMatrix;

use crate::error::{CouplingError, Result};

/// Relative size below which an off-diagonal block counts as zero: round-off only.
const ZERO_BLOCK_RTOL: f64 = 1e-14;

/// Where a listed body's coordinates sit in `q` and its states in the state vector.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct Slot {
    /// Index of the body in `Assembly::bodies`.
    pub body: usize,
    /// First coordinate in the assembly's `q`.
    pub dof_offset: usize,
    /// Number of coordinates.
    pub ndof: usize,
    /// First input (force) position in listed order.
    pub input_offset: usize,
    /// First state in the state vector (velocities, then displacements).
    pub state_offset: usize,
}

/// Checks sizes, tiling of the body blocks, finiteness and the block-diagonal mass matrix.
pub(crate) fn check_assembly(asm: &Assembly) -> Result<usize> {
    let mut expected_start = 0;
    for b in &asm.bodies {
        if b.offset != expected_start || b.ndof == 0 {
            return Err(CouplingError::BodyLayout {
                body: b.name.clone(),
                start: b.offset,
                end: b.offset + b.ndof,
                expected_start,
            });
        }
        expected_start += b.ndof;
    }
    let n = expected_start;
    for (name, mat) in [("M", &asm.m), ("C", &asm.c), ("K", &asm.k)] {
        if mat.nrows() != n || mat.ncols() != n {
            return Err(CouplingError::DimensionMismatch {
                matrix: name,
                rows: mat.nrows(),
                cols: mat.ncols(),
                expected: n,
            });
        }
        check_finite(name, mat)?;
    }
    let scale = max_abs(&asm.m);
    for (i, bi) in asm.bodies.iter().enumerate() {
        for bj in asm.bodies.iter().skip(i + 1) {
            let mag = block_max(&asm.m, bi.range(), bj.range()).max(block_max(
                &asm.m,
                bj.range(),
                bi.range(),
            ));
            if mag > ZERO_BLOCK_RTOL * scale {
                return Err(CouplingError::MassCoupling {
                    a: bi.name.clone(),
                    b: bj.name.clone(),
                    magnitude: mag,
                });
            }
        }
    }
    Ok(n)
}

/// Returns an error naming the first non-finite entry of `mat`.
pub(crate) fn check_finite(name: &'static str, mat: &DMatrix<f64>) -> Result<()> {
    for j in 0..mat.ncols() {
        for i in 0..mat.nrows() {
            let value = mat[(i, j)];
            if !value.is_finite() {
                return Err(CouplingError::NonFinite {
                    matrix: name,
                    row: i,
                    col: j,
                    value,
                });
            }
        }
    }
    Ok(())
}

fn max_abs(mat: &DMatrix<f64>) -> f64 {
    mat.iter().fold(0.0_f64, |m, v| m.max(v.abs()))
}

fn block_max(
    mat: &DMatrix<f64>,
    rows: std::ops::Range<usize>,
    cols: std::ops::Range<usize>,
) -> f64 {
    let mut m = 0.0_f64;
    for j in cols {
        for i in rows.clone() {
            m = m.max(mat[(i, j)].abs());
        }
    }
    m
}

fn find_body(asm: &Assembly, name: &str) -> Result<usize> {
    asm.bodies
        .iter()
        .position(|b| b.name == name)
        .ok_or_else(|| CouplingError::UnknownBody {
            name: name.to_string(),
            valid: asm
                .bodies
                .iter()
                .map(|b| b.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// Resolves `basis` and `sprung` into `slots` (basis first, then the sprung bodies in the
/// given order), checking the assembly and that every body is listed exactly once. Any two
/// bodies may interact through `C` and `K` (see the crate docs). Reuses `slots`.
pub(crate) fn resolve(
    asm: &Assembly,
    basis: &str,
    sprung: &[&str],
    slots: &mut Vec<Slot>,
) -> Result<()> {
    check_assembly(asm)?;
    slots.clear();
    let mut input_offset = 0;
    for name in std::iter::once(&basis).chain(sprung.iter()) {
        let body = find_body(asm, name)?;
        if slots.iter().any(|s| s.body == body) {
            return Err(CouplingError::DuplicateBody {
                name: name.to_string(),
            });
        }
        let bb = &asm.bodies[body];
        slots.push(Slot {
            body,
            dof_offset: bb.offset,
            ndof: bb.ndof,
            input_offset,
            state_offset: 2 * input_offset,
        });
        input_offset += bb.ndof;
    }
    if let Some(b) = asm
        .bodies
        .iter()
        .enumerate()
        .find(|(i, _)| !slots.iter().any(|s| s.body == *i))
    {
        return Err(CouplingError::UnlistedBody {
            name: b.1.name.clone(),
        });
    }
    Ok(())
}

/// Inverse of a symmetric positive definite `n x n` matrix read from `src` (column-major,
/// leading dimension `ld`, starting at `(r0, r0)`), written to `out` (`n x n` column-major).
/// `work` needs `n * n` entries. Returns `false` if the matrix is not SPD.
pub(crate) fn spd_inverse(
    src: &[f64],
    ld: usize,
    r0: usize,
    n: usize,
    out: &mut [f64],
    work: &mut [f64],
) -> bool {
    let l = &mut work[..n * n];
    let scale = (0..n).fold(0.0_f64, |m, i| m.max(src[(r0 + i) * ld + r0 + i].abs()));
    // Cholesky factor L (lower, column-major) with a symmetry check.
    for j in 0..n {
        for i in 0..n {
            let a = src[(r0 + j) * ld + r0 + i];
            let b = src[(r0 + i) * ld + r0 + j];
            if (a - b).abs() > 1e-12 * scale {
                return false;
            }
        }
    }
    for j in 0..n {
        let mut d = src[(r0 + j) * ld + r0 + j];
        for k in 0..j {
            d -= l[k * n + j] * l[k * n + j];
        }
        if d.is_nan() || d <= f64::EPSILON * scale * n as f64 {
            return false;
        }
        let d = d.sqrt();
        l[j * n + j] = d;
        for i in j + 1..n {
            let mut s = src[(r0 + j) * ld + r0 + i];
            for k in 0..j {
                s -= l[k * n + i] * l[k * n + j];
            }
            l[j * n + i] = s / d;
        }
        for i in 0..j {
            l[j * n + i] = 0.0;
        }
    }
    // Solve L Lᵀ X = I column by column.
    for c in 0..n {
        let x = &mut out[c * n..(c + 1) * n];
        for i in 0..n {
            let mut s = if i == c { 1.0 } else { 0.0 };
            for k in 0..i {
                s -= l[k * n + i] * x[k];
            }
            x[i] = s / l[i * n + i];
        }
        for i in (0..n).rev() {
            let mut s = x[i];
            for k in i + 1..n {
                s -= l[i * n + k] * x[k];
            }
            x[i] = s / l[i * n + i];
        }
    }
    true
}
