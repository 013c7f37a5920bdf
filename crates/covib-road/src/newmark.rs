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
    c: OMatrix<f64, D, D>,
    k: OMatrix<f64, D, D>,
    h: f64,
    gamma: f64,
    a: [f64; 6],
    t: f64,
    q: OVector<f64, D>,
    v: OVector<f64, D>,
    acc: OVector<f64, D>,
    kernel: Kernel,
}

/// The step's matrices in column-major storage padded to a column stride `S ≥ n` with
/// zero rows, so that the per-step products run on fixed-size stack vectors: for
/// `S ≤ MAX_PADDED` the compiler unrolls `y += A x` column by column (an axpy per column,
/// `y` held in registers), the same operations in the same order as the plain loop.
#[derive(Debug, Clone)]
struct Kernel {
    n: usize,
    stride: usize,
    /// `K̂⁻¹`, padded.
    keff_inv: Vec<f64>,
    /// `C`, padded.
    c: Vec<f64>,
    /// `M`, padded, when it is not diagonal.
    m: Option<Vec<f64>>,
    /// `diag M` when `M` is diagonal.
    m_diag: Vec<f64>,
    /// Work vectors of the unpadded fallback (`n > MAX_PADDED`).
    work: Vec<f64>,
    /// Whether the CPU has AVX.
    avx: bool,
}

#[cfg(target_arch = "x86_64")]
fn has_avx() -> bool {
    std::is_x86_feature_detected!("avx")
}

#[cfg(not(target_arch = "x86_64"))]
fn has_avx() -> bool {
    false
}

/// Largest padded stride with a fixed-size kernel.
const MAX_PADDED: usize = 32;

/// `y += A x`, `A` column-major with column stride `S` (the columns as contiguous
/// chunks: the inner loop is an axpy that keeps `y` in registers).
#[inline(always)]
fn matvec_add<const S: usize>(a: &[f64], x: &[f64], y: &mut [f64; S]) {
    for (col, &xj) in a.chunks_exact(S).zip(x) {
        let col: &[f64; S] = col.try_into().expect("chunks of S");
        for i in 0..S {
            y[i] += col[i] * xj;
        }
    }
}

/// `y += A x` for a column-major square `A` of any size (the fallback).
fn matvec_add_dyn(a: &[f64], x: &[f64], y: &mut [f64]) {
    let n = y.len();
    for (col, &xj) in a.chunks_exact(n).zip(x) {
        for (yi, aij) in y.iter_mut().zip(col) {
            *yi += aij * xj;
        }
    }
}

impl Kernel {
    fn new(m: &[f64], m_diag: Option<Vec<f64>>, c: &[f64], keff_inv: &[f64], n: usize) -> Self {
        let stride = if n <= MAX_PADDED {
            n.div_ceil(4) * 4
        } else {
            n
        };
        let pad = |a: &[f64]| {
            let mut p = vec![0.0; stride * n];
            for (dst, src) in p.chunks_exact_mut(stride).zip(a.chunks_exact(n)) {
                dst[..n].copy_from_slice(src);
            }
            p
        };
        Kernel {
            n,
            stride,
            keff_inv: pad(keff_inv),
            c: pad(c),
            m: if m_diag.is_some() { None } else { Some(pad(m)) },
            m_diag: m_diag.unwrap_or_default(),
            work: if n > MAX_PADDED {
                vec![0.0; 4 * n]
            } else {
                Vec::new()
            },
            avx: has_avx(),
        }
    }

    /// One step on `q, v, acc` (length `n`) with the force `f`: with 256-bit AVX
    /// arithmetic where the CPU has it (selected at run time; the same operations, no
    /// fused multiply-add, so the same bits).
    fn step(&mut self, a: &[f64; 6], h: f64, g: f64, st: State<'_>) {
        #[cfg(target_arch = "x86_64")]
        if self.avx {
            // SAFETY: `avx` is set only when the CPU reports AVX.
            unsafe { self.step_avx(a, h, g, st) };
            return;
        }
        self.dispatch(a, h, g, st);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    unsafe fn step_avx(&mut self, a: &[f64; 6], h: f64, g: f64, st: State<'_>) {
        self.dispatch(a, h, g, st);
    }

    #[inline(always)]
    fn dispatch(&mut self, a: &[f64; 6], h: f64, g: f64, st: State<'_>) {
        match self.stride {
            4 => self.step_fixed::<4>(a, h, g, st),
            8 => self.step_fixed::<8>(a, h, g, st),
            12 => self.step_fixed::<12>(a, h, g, st),
            16 => self.step_fixed::<16>(a, h, g, st),
            20 => self.step_fixed::<20>(a, h, g, st),
            24 => self.step_fixed::<24>(a, h, g, st),
            28 => self.step_fixed::<28>(a, h, g, st),
            32 => self.step_fixed::<32>(a, h, g, st),
            _ => self.step_dyn(a, h, g, st),
        }
    }

    #[inline(always)]
    fn step_fixed<const S: usize>(&self, a: &[f64; 6], h: f64, g: f64, st: State<'_>) {
        let [a0, a1, a2, a3, a4, a5] = *a;
        let n = self.n;
        let (mut u1, mut u2, mut rhs, mut qn) = ([0.0; S], [0.0; S], [0.0; S], [0.0; S]);
        // u1 = a0 q + a2 v + a3 acc; u2 = a1 q + a4 v + a5 acc.
        for i in 0..n {
            let (q, v, ac) = (st.q[i], st.v[i], st.acc[i]);
            u1[i] = a0 * q + a2 * v + a3 * ac;
            u2[i] = a1 * q + a4 * v + a5 * ac;
        }
        rhs[..n].copy_from_slice(st.f);
        match &self.m {
            None => {
                for i in 0..n {
                    rhs[i] += self.m_diag[i] * u1[i];
                }
            }
            Some(m) => matvec_add::<S>(m, &u1[..n], &mut rhs),
        }
        matvec_add::<S>(&self.c, &u2[..n], &mut rhs);
        matvec_add::<S>(&self.keff_inv, &rhs[..n], &mut qn);
        update(a, h, g, st, &qn[..n]);
    }

    #[inline(always)]
    fn step_dyn(&mut self, a: &[f64; 6], h: f64, g: f64, st: State<'_>) {
        let [a0, a1, a2, a3, a4, a5] = *a;
        let n = self.n;
        let (u1, rest) = self.work.split_at_mut(n);
        let (u2, rest) = rest.split_at_mut(n);
        let (rhs, qn) = rest.split_at_mut(n);
        for i in 0..n {
            let (q, v, ac) = (st.q[i], st.v[i], st.acc[i]);
            u1[i] = a0 * q + a2 * v + a3 * ac;
            u2[i] = a1 * q + a4 * v + a5 * ac;
        }
        rhs.copy_from_slice(st.f);
        match &self.m {
            None => {
                for i in 0..n {
                    rhs[i] += self.m_diag[i] * u1[i];
                }
            }
            Some(m) => matvec_add_dyn(m, u1, rhs),
        }
        matvec_add_dyn(&self.c, u2, rhs);
        qn.fill(0.0);
        matvec_add_dyn(&self.keff_inv, rhs, qn);
        update(a, h, g, st, qn);
    }
}

/// `q̈_{n+1} = a0 (q_{n+1} − q_n) − a2 q̇_n − a3 q̈_n`,
/// `q̇_{n+1} = q̇_n + h ((1 − γ) q̈_n + γ q̈_{n+1})`, then `q = q_{n+1}`.
#[inline(always)]
fn update(a: &[f64; 6], h: f64, g: f64, st: State<'_>, q_new: &[f64]) {
    let (a0, a2, a3) = (a[0], a[2], a[3]);
    for (((q, v), acc), &qn) in
        st.q.iter_mut()
            .zip(st.v.iter_mut())
            .zip(st.acc.iter_mut())
            .zip(q_new)
    {
        let an = a0 * (qn - *q) - a2 * *v - a3 * *acc;
        *v += h * ((1.0 - g) * *acc + g * an);
        *acc = an;
        *q = qn;
    }
}

/// The state a step updates in place, and the force it uses.
struct State<'a> {
    q: &'a mut [f64],
    v: &'a mut [f64],
    acc: &'a mut [f64],
    f: &'a [f64],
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
        let cm = |x: &OMatrix<f64, D, D>| x.iter().copied().collect::<Vec<f64>>();
        let kernel = Kernel::new(
            &cm(&m),
            is_diag.then(|| m.diagonal().iter().copied().collect()),
            &cm(&c),
            &cm(&keff_inv),
            n,
        );
        let zero = || OVector::<f64, D>::zeros_generic(m.shape_generic().0, nalgebra::Const::<1>);
        Ok(Newmark {
            h,
            gamma,
            a,
            t: 0.0,
            q: zero(),
            v: zero(),
            acc: zero(),
            kernel,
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
        self.kernel.step(
            &self.a,
            self.h,
            self.gamma,
            State {
                q: self.q.as_mut_slice(),
                v: self.v.as_mut_slice(),
                acc: self.acc.as_mut_slice(),
                f: f_next.as_slice(),
            },
        );
        self.t += self.h;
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
