//! The Newmark-β integrator for `M q̈ + C q̇ + K q = f(t)`.
//!
//! Update (displacement form), with `a0 = 1/(βh²)`, `a1 = γ/(βh)`, `a2 = 1/(βh)`,
//! `a3 = 1/(2β) − 1`, `a4 = γ/β − 1`, `a5 = h(γ/(2β) − 1)`:
//!
//! ```text
//! K̂ q_{n+1} = f_{n+1} + M (a0 q_n + a2 q̇_n + a3 q̈_n) + C (a1 q_n + a4 q̇_n + a5 q̈_n),
//!             K̂ = K + a0 M + a1 C   (inverted once)
//! q̈_{n+1} = a0 (q_{n+1} − q_n) − a2 q̇_n − a3 q̈_n
//! q̇_{n+1} = q̇_n + h ((1 − γ) q̈_n + γ q̈_{n+1})
//! ```
//!
//! which is the classical pair
//! `q_{n+1} = q_n + h q̇_n + h² ((½ − β) q̈_n + β q̈_{n+1})`,
//! `q̇_{n+1} = q̇_n + h ((1 − γ) q̈_n + γ q̈_{n+1})` with the equation of motion at `t_{n+1}`.

use crate::error::{Result, RoadError};
use nalgebra::allocator::Allocator;
use nalgebra::{DMatrix, DefaultAllocator, Dim, OMatrix, OVector};

/// Newmark's `β` and `γ`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewmarkParams {
    /// `β` (> 0).
    pub beta: f64,
    /// `γ` (≥ 0).
    pub gamma: f64,
}

impl Default for NewmarkParams {
    /// The average-acceleration (trapezoidal) rule `β = 1/4, γ = 1/2`: unconditionally
    /// stable, second order, no numerical damping.
    fn default() -> Self {
        NewmarkParams {
            beta: 0.25,
            gamma: 0.5,
        }
    }
}

/// A Newmark-β integrator of fixed step `h`, for any size: `D` is a nalgebra dimension
/// (`Const<N>` for stack matrices, `Dyn` for heap ones). `K̂⁻¹` is computed once at
/// construction; [`Newmark::step`] allocates nothing.
#[derive(Debug, Clone)]
pub struct Newmark<D: Dim>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    m: OMatrix<f64, D, D>,
    /// `Some(diag)` when `M` is diagonal (a faster `M·x`).
    m_diag: Option<OVector<f64, D>>,
    c: OMatrix<f64, D, D>,
    k: OMatrix<f64, D, D>,
    keff_inv: OMatrix<f64, D, D>,
    h: f64,
    gamma: f64,
    a: [f64; 6],
    t: f64,
    q: OVector<f64, D>,
    v: OVector<f64, D>,
    acc: OVector<f64, D>,
    u1: OVector<f64, D>,
    u2: OVector<f64, D>,
    rhs: OVector<f64, D>,
    q_new: OVector<f64, D>,
}

/// `y += A x` for a column-major square `A` (columns as contiguous chunks: the inner
/// loop is an axpy that keeps `y` in registers for small sizes).
#[inline(always)]
fn matvec_add(a: &[f64], x: &[f64], y: &mut [f64]) {
    let n = y.len();
    for (col, &xj) in a.chunks_exact(n).zip(x) {
        for (yi, aij) in y.iter_mut().zip(col) {
            *yi += aij * xj;
        }
    }
}

fn invert<D: Dim>(a: &OMatrix<f64, D, D>, what: &'static str) -> Result<OMatrix<f64, D, D>>
where
    DefaultAllocator: Allocator<D, D>,
{
    let (r, c) = a.shape_generic();
    let n = a.nrows();
    let dm = DMatrix::from_fn(n, n, |i, j| a[(i, j)]);
    if dm.iter().any(|x| !x.is_finite()) {
        return Err(RoadError::Singular { what });
    }
    let inv = dm.lu().try_inverse().ok_or(RoadError::Singular { what })?;
    if inv.iter().any(|x| !x.is_finite()) {
        return Err(RoadError::Singular { what });
    }
    Ok(OMatrix::from_fn_generic(r, c, |i, j| inv[(i, j)]))
}

impl<D: Dim> Newmark<D>
where
    DefaultAllocator: Allocator<D, D> + Allocator<D>,
{
    /// An integrator for `M, C, K` (square, the same size) with step `h`, starting at rest
    /// (`q = q̇ = q̈ = 0`, `t = 0`).
    ///
    /// Errors: `h` not finite and > 0; `β ≤ 0` or `γ < 0`; mismatched sizes; `M` or `K̂`
    /// singular.
    pub fn new(
        m: OMatrix<f64, D, D>,
        c: OMatrix<f64, D, D>,
        k: OMatrix<f64, D, D>,
        h: f64,
        params: NewmarkParams,
    ) -> Result<Self> {
        if !(h.is_finite() && h > 0.0) {
            return Err(RoadError::InvalidTimeStep { value: h });
        }
        let NewmarkParams { beta, gamma } = params;
        if !(beta.is_finite() && gamma.is_finite() && beta > 0.0 && gamma >= 0.0) {
            return Err(RoadError::InvalidNewmark { beta, gamma });
        }
        let n = m.nrows();
        for (what, x) in [("M", &m), ("C", &c), ("K", &k)] {
            if x.nrows() != x.ncols() {
                return Err(RoadError::DimensionMismatch {
                    what,
                    expected: x.nrows(),
                    got: x.ncols(),
                });
            }
            if x.nrows() != n {
                return Err(RoadError::DimensionMismatch {
                    what,
                    expected: n,
                    got: x.nrows(),
                });
            }
        }
        invert(&m, "the mass matrix M")?;
        let a = [
            1.0 / (beta * h * h),
            gamma / (beta * h),
            1.0 / (beta * h),
            0.5 / beta - 1.0,
            gamma / beta - 1.0,
            h * (0.5 * gamma / beta - 1.0),
        ];
        let keff = &k + &m * a[0] + &c * a[1];
        let keff_inv = invert(&keff, "the effective stiffness K + M/(βh²) + γC/(βh)")?;
        let is_diag = (0..n).all(|i| (0..n).all(|j| i == j || m[(i, j)] == 0.0));
        let m_diag = is_diag.then(|| m.diagonal());
        let zero = || OVector::<f64, D>::zeros_generic(m.shape_generic().0, nalgebra::Const::<1>);
        Ok(Newmark {
            m_diag,
            keff_inv,
            h,
            gamma,
            a,
            t: 0.0,
            q: zero(),
            v: zero(),
            acc: zero(),
            u1: zero(),
            u2: zero(),
            rhs: zero(),
            q_new: zero(),
            m,
            c,
            k,
        })
    }

    /// Sets the state at time `t`: `q`, `q̇`, and `q̈` from the equation of motion
    /// `M q̈ = f − C q̇ − K q` with the given force `f` (allocates: call it once).
    pub fn set_state(
        &mut self,
        t: f64,
        q: &OVector<f64, D>,
        v: &OVector<f64, D>,
        f: &OVector<f64, D>,
    ) -> Result<()> {
        let n = self.m.nrows();
        for (what, x) in [("q", q), ("q̇", v), ("f", f)] {
            if x.nrows() != n {
                return Err(RoadError::DimensionMismatch {
                    what,
                    expected: n,
                    got: x.nrows(),
                });
            }
        }
        let minv = invert(&self.m, "the mass matrix M")?;
        let r = f - &self.c * v - &self.k * q;
        self.acc = minv * r;
        self.q.copy_from(q);
        self.v.copy_from(v);
        self.t = t;
        Ok(())
    }

    /// Advances one step with the force `f_{n+1}` at the new time `t + h`.
    ///
    /// Errors: `f_next` of the wrong size (possible only for dynamic sizes).
    pub fn step(&mut self, f_next: &OVector<f64, D>) -> Result<()> {
        if f_next.nrows() != self.q.nrows() {
            return Err(RoadError::DimensionMismatch {
                what: "f",
                expected: self.q.nrows(),
                got: f_next.nrows(),
            });
        }
        let [a0, a1, a2, a3, a4, a5] = self.a;
        // u1 = a0 q + a2 v + a3 acc; u2 = a1 q + a4 v + a5 acc.
        for i in 0..self.q.nrows() {
            let (q, v, ac) = (self.q[i], self.v[i], self.acc[i]);
            self.u1[i] = a0 * q + a2 * v + a3 * ac;
            self.u2[i] = a1 * q + a4 * v + a5 * ac;
        }
        self.rhs.copy_from(f_next);
        match &self.m_diag {
            Some(d) => self.rhs.zip_zip_apply(d, &self.u1, |r, d, u| *r += d * u),
            None => matvec_add(
                self.m.as_slice(),
                self.u1.as_slice(),
                self.rhs.as_mut_slice(),
            ),
        }
        matvec_add(
            self.c.as_slice(),
            self.u2.as_slice(),
            self.rhs.as_mut_slice(),
        );
        self.q_new.fill(0.0);
        matvec_add(
            self.keff_inv.as_slice(),
            self.rhs.as_slice(),
            self.q_new.as_mut_slice(),
        );
        let (h, g) = (self.h, self.gamma);
        for i in 0..self.q.nrows() {
            let qn = self.q_new[i];
            let an = a0 * (qn - self.q[i]) - a2 * self.v[i] - a3 * self.acc[i];
            self.v[i] += h * ((1.0 - g) * self.acc[i] + g * an);
            self.acc[i] = an;
            self.q[i] = qn;
        }
        self.t += h;
        Ok(())
    }

    /// Time step `h`.
    pub fn step_size(&self) -> f64 {
        self.h
    }

    /// Current time.
    pub fn time(&self) -> f64 {
        self.t
    }

    /// Displacements `q`.
    pub fn displacement(&self) -> &OVector<f64, D> {
        &self.q
    }

    /// Velocities `q̇`.
    pub fn velocity(&self) -> &OVector<f64, D> {
        &self.v
    }

    /// Accelerations `q̈`.
    pub fn acceleration(&self) -> &OVector<f64, D> {
        &self.acc
    }

    /// The discrete energy `½ q̇ᵀ M q̇ + ½ qᵀ K q`.
    pub fn energy(&self) -> f64 {
        0.5 * self.v.dot(&(&self.m * &self.v)) + 0.5 * self.q.dot(&(&self.k * &self.q))
    }

    /// The mass matrix `M`.
    pub fn mass(&self) -> &OMatrix<f64, D, D> {
        &self.m
    }

    /// The damping matrix `C`.
    pub fn damping(&self) -> &OMatrix<f64, D, D> {
        &self.c
    }

    /// The stiffness matrix `K`.
    pub fn stiffness(&self) -> &OMatrix<f64, D, D> {
        &self.k
    }
}
