//! `H(D)` from the modes, for the state matrix of a second-order system: the modal solve
//! of [`crate::Analyzer::analyze_with_shapes_into`], tried on every decoupled block of
//! `D_coupled`, with the Schur path of [`super::fast`] as the fallback.
//!
//! A block of `D_coupled` is the first-order form of
//! `M q̈ + C q̇ + K q = 0` with `M` (block diagonal by body), `C` and `K` symmetric:
//! `D = [−M⁻¹C, −M⁻¹K; I, 0]` on the states `(q̇, q)`. Its eigenvalues `s_k` and right
//! eigenvectors `z_k = (s_k φ_k, φ_k)`, with `(s_k² M + s_k C + K) φ_k = 0`, come from the
//! eigenvalues of `D` (the Schur iteration without vectors) and two steps of inverse
//! iteration on the `p x p` quadratic pencil (`p` coordinates, `2p` states), as the mode
//! shapes of [`crate::Mode`] are found ([`crate::linalg::split_lu`]). Because the pencil is symmetric, the
//! left eigenvectors need no second solve: `y_k = (M φ_k, M (s_k φ_k − D_vv φ_k))` with
//! `D_vv = −M⁻¹C` satisfies `y_kᵀ D = s_k y_kᵀ` (it is `(M φ, s M φ + C φ)`), so with
//! `c_k = y_kᵀ z_k` the rows `y_kᵀ / c_k` are `V⁻¹`.
//!
//! With `D = V Λ V⁻¹`, `G = Vᵀ H V` turns `Dᵀ H + H D + I = 0` (eq 29) into
//! `Λ G + G Λ = −Vᵀ V`, entry by entry `G_ij = −z_iᵀ z_j / (s_i + s_j)`, and
//!
//! `H = Σ_ij G_ij y_i y_jᵀ / (c_i c_j)`,
//!
//! summed over all `2p` eigenvalues; each term is unchanged by a complex scaling of `φ_i`.
//! In the real basis (for a conjugate pair the real and imaginary parts of the vector with
//! `Im s > 0`; a real eigenvalue's vector is real) this is `H = Y_b Γ Y_bᵀ` with a real
//! `Γ` whose 2 x 2 blocks come from the `G_ij` of a pair and of its conjugate, and the
//! `z_iᵀ z_j` from the real Gram matrix `Z_bᵀ Z_b`: three products of `2p x 2p` matrices
//! (the tiled kernel of [`dense`]) after `p` complex `p x p` LU factorizations, in place
//! of the Schur vectors and Bartels-Stewart.
//!
//! The result is accepted only if it passes the same test as a Schur solve: the residual
//! of the balanced equation `D'ᵀ H' + H' D' = −S²` (`D' = S⁻¹ D S`, `H' = S H S`, see
//! [`super`]) within `RESIDUAL_FACTOR · 2p · ε · (‖D'‖_F ‖H'‖_F + ‖S²‖_F)`. Nearly repeated
//! eigenvalues (nearly parallel eigenvectors) fail it, and so does a block that is not of
//! this form; the caller then solves the block on its Schur form.

// Index loops mirror the textbook formulation of these kernels.
#![allow(clippy::needless_range_loop)]

use num_complex::Complex64;

use super::RESIDUAL_FACTOR;
use crate::linalg::{bartels_stewart, dense, split_lu, symmetric};

/// Where the second-order structure of a state matrix sits: each coordinate's velocity and
/// displacement state, and the mass matrix in coordinate order.
#[derive(Debug, Clone, Default)]
pub(crate) struct SecondOrder {
    /// Velocity state of each coordinate.
    pub(crate) vel: Vec<usize>,
    /// Displacement state of each coordinate.
    pub(crate) disp: Vec<usize>,
    /// The coordinate of each state.
    pub(crate) coord: Vec<usize>,
    /// The mass matrix, column-major, `vel.len()` square (block diagonal by body).
    pub(crate) mass: Vec<f64>,
}

/// One block of the modal solve: its second-order data, eigenvectors and sums (`p`
/// coordinates, `m = 2p` states, in the order of the block's states).
#[derive(Debug, Clone, Default)]
struct Block {
    p: usize,
    m: usize,
    /// Position of each coordinate's velocity and displacement state in the block.
    vel_pos: Vec<usize>,
    disp_pos: Vec<usize>,
    /// `D_vv`, `D_vq` and `M` of the block, `p x p`.
    dvv: Vec<f64>,
    dvq: Vec<f64>,
    mass: Vec<f64>,
    /// The pencil matrix (real and imaginary parts) and its row order, the
    /// inverse-iteration vector `φ`, `g = s φ − D_vv φ`, and `t`: the solves' workspace,
    /// then `s φ`.
    qr: Vec<f64>,
    qi: Vec<f64>,
    perm: Vec<usize>,
    phr: Vec<f64>,
    phi: Vec<f64>,
    gr: Vec<f64>,
    gi: Vec<f64>,
    tr: Vec<f64>,
    ti: Vec<f64>,
    /// `φ` of each entry of `reps`, `p` each (unit norm).
    phis: Vec<Complex64>,
    /// Right (`z`) and left (`y`) eigenvectors in the real basis: for a conjugate pair,
    /// the real and imaginary parts of the one with `Im s > 0` in two adjacent columns;
    /// for a real eigenvalue, one column.
    zb: Vec<f64>,
    yb: Vec<f64>,
    /// One entry per real eigenvalue and per conjugate pair: its first column, whether it
    /// is a pair, its eigenvalue (`Im s ≥ 0`) and `c = yᵀ z`.
    reps: Vec<(usize, bool, Complex64, Complex64)>,
    /// `Z_bᵀ`, the Gram matrix `Z_bᵀ Z_b`, the coefficients `Γ` of `H = Y_b Γ Y_bᵀ`, and
    /// `Y_b Γᵀ`.
    zt: Vec<f64>,
    gram: Vec<f64>,
    gamma: Vec<f64>,
    prod: Vec<f64>,
}

/// Buffers of the modal solve, grown on first use (no allocation afterwards).
#[derive(Debug, Clone, Default)]
pub(crate) struct ModalWorkspace {
    block: Block,
    /// Position of each state in the current block.
    pos: Vec<usize>,
    /// The block's coordinates.
    coords: Vec<usize>,
    /// Whether the last [`Self::norm`] wrote its `shapes`.
    shapes_found: bool,
    /// `H`, `H' = S H S`, `D'ᵀ`, the diagonal right-hand side `−S²` and a product buffer.
    h: Vec<f64>,
    x: Vec<f64>,
    tt: Vec<f64>,
    rhs: Vec<f64>,
    prod: Vec<f64>,
}

fn grow<T: Clone + Default>(v: &mut Vec<T>, n: usize) {
    if v.len() < n {
        v.resize(n, T::default());
    }
}

/// A state not in the current block.
const OUTSIDE: usize = usize::MAX;

impl Block {
    fn grow(&mut self, p: usize) {
        let m = 2 * p;
        (self.p, self.m) = (p, m);
        for b in [&mut self.dvv, &mut self.dvq, &mut self.mass] {
            grow(b, p * p);
        }
        grow(&mut self.qr, p * p);
        grow(&mut self.qi, p * p);
        grow(&mut self.perm, p);
        for v in [
            &mut self.phr,
            &mut self.phi,
            &mut self.gr,
            &mut self.gi,
            &mut self.tr,
            &mut self.ti,
        ] {
            grow(v, p);
        }
        grow(&mut self.phis, p * m);
        for b in [
            &mut self.zb,
            &mut self.yb,
            &mut self.zt,
            &mut self.gram,
            &mut self.gamma,
            &mut self.prod,
        ] {
            grow(b, m * m);
        }
    }
}

impl ModalWorkspace {
    /// Whether the last [`Self::norm`] wrote the eigenvectors to its `shapes`.
    pub(crate) fn shapes_found(&self) -> bool {
        self.shapes_found
    }

    /// `‖H‖₂` of the block of `src` (leading dimension `ld`) on the states `members`, from
    /// its eigenvalues `eigs` (every one, as the Schur form gives them), its balanced form
    /// `balanced` (`m x m` in member order, `m = members.len()`), the balancing scales
    /// `scale` and `‖D'‖_F`. `None` when the block is not of the second-order form of `so`
    /// or the solve fails its residual test. `scratch` is four workspaces of `m` entries
    /// for [`symmetric::max_eigenvalue`]. The eigenvector `φ` of each eigenvalue goes to
    /// its column of `shapes` (`m` columns of `so.vel.len()` entries, zero), in coordinate
    /// order, whenever they are found (whether or not the solve is then accepted);
    /// [`Self::shapes_found`] tells.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn norm(
        &mut self,
        src: &[f64],
        ld: usize,
        members: &[usize],
        so: &SecondOrder,
        eigs: &[Complex64],
        balanced: &[f64],
        scale: &[f64],
        t_norm: f64,
        scratch: [&mut [f64]; 4],
        shapes: &mut [Complex64],
    ) -> Option<f64> {
        self.shapes_found = false;
        let m = members.len();
        if !m.is_multiple_of(2) || eigs.len() != m || so.coord.len() < ld {
            return None;
        }
        let p = m / 2;
        let b = &mut self.block;
        b.grow(p);
        self.pos.clear();
        self.pos.resize(ld, OUTSIDE);
        for (k, &st) in members.iter().enumerate() {
            self.pos[st] = k;
        }
        b.vel_pos.clear();
        b.disp_pos.clear();
        let coords = &mut self.coords;
        coords.clear();
        for &st in members {
            let a = so.coord[st];
            if so.vel[a] == st {
                let d = self.pos[so.disp[a]];
                if d == OUTSIDE {
                    return None;
                }
                coords.push(a);
                b.vel_pos.push(self.pos[st]);
                b.disp_pos.push(d);
            }
        }
        if coords.len() != p {
            return None;
        }
        // the displacement rows must be (I, 0): q̇_a = v_a and nothing else
        let nd = so.vel.len();
        for (a, &ca) in coords.iter().enumerate() {
            let row = so.disp[ca];
            for &st in members {
                let want = if st == so.vel[ca] { 1.0 } else { 0.0 };
                if src[st * ld + row] != want {
                    return None;
                }
            }
            for (bb, &cb) in coords.iter().enumerate() {
                b.dvv[bb * p + a] = src[so.vel[cb] * ld + so.vel[ca]];
                b.dvq[bb * p + a] = src[so.disp[cb] * ld + so.vel[ca]];
                b.mass[bb * p + a] = so.mass[cb * nd + ca];
            }
        }
        if !eigenvectors(b, eigs) {
            return None;
        }
        {
            // every eigenvalue's φ: the one found for Im s ≥ 0, its conjugate for the
            // partner (the Schur form lists a pair with Im s > 0 first)
            let mut r = 0_usize;
            for (k, e) in eigs.iter().enumerate() {
                let col = &mut shapes[k * nd..(k + 1) * nd];
                let (rep, conj) = if e.im >= 0.0 {
                    r += 1;
                    (r - 1, false)
                } else {
                    (r.saturating_sub(1), true)
                };
                for (a, &ca) in coords.iter().enumerate() {
                    let v = b.phis[rep * p + a];
                    col[ca] = if conj { v.conj() } else { v };
                }
            }
            self.shapes_found = true;
        }
        for v in [
            &mut self.h,
            &mut self.x,
            &mut self.tt,
            &mut self.rhs,
            &mut self.prod,
        ] {
            grow(v, m * m);
        }
        let h = &mut self.h[..m * m];
        modal_h(b, h);
        if !h.iter().all(|v| v.is_finite()) {
            return None;
        }
        // the residual of the balanced equation, as a Schur solve is tested
        let (x, tt, rhs) = (
            &mut self.x[..m * m],
            &mut self.tt[..m * m],
            &mut self.rhs[..m * m],
        );
        rhs.fill(0.0);
        for j in 0..m {
            rhs[j * m + j] = -scale[j] * scale[j];
            for i in 0..m {
                x[j * m + i] = scale[i] * h[j * m + i] * scale[j];
                tt[j * m + i] = balanced[i * m + j];
            }
        }
        let residual = bartels_stewart::residual_tiled(tt, m, x, rhs, &mut self.prod[..m * m]);
        let bound = RESIDUAL_FACTOR
            * m as f64
            * f64::EPSILON
            * (t_norm * dense::frobenius(x) + dense::frobenius(rhs));
        if residual.is_nan() || residual > bound {
            return None;
        }
        let [v, pv, d, e] = scratch;
        Some(symmetric::max_eigenvalue(h, m, v, pv, d, e))
    }
}

crate::simd::dispatch! {
    /// The right and left eigenvectors of the block `b` (module docs), one column per
    /// eigenvalue of `eigs`; `false` if one of them has none that can be normalized.
    fn eigenvectors(b: &mut Block, eigs: &[Complex64]) -> bool = eigenvectors_impl;
}

#[inline(always)]
fn eigenvectors_impl(b: &mut Block, eigs: &[Complex64]) -> bool {
    let (p, m) = (b.p, b.m);
    b.reps.clear();
    let mut col = 0;
    let (dvv, dvq, mass) = (&b.dvv[..p * p], &b.dvq[..p * p], &b.mass[..p * p]);
    for &s in eigs {
        if s.im < 0.0 {
            continue;
        }
        let pair = s.im > 0.0;
        if col + usize::from(pair) >= m {
            return false;
        }
        // inverse iteration on s² I − s D_vv − D_vq, as the mode shapes are found
        let (qr, qi) = (&mut b.qr[..p * p], &mut b.qi[..p * p]);
        for (((r, i), &dv), &dq) in qr.iter_mut().zip(qi.iter_mut()).zip(dvv).zip(dvq) {
            (*r, *i) = ((-s.re).mul_add(dv, -dq), -s.im * dv);
        }
        let s2 = s * s;
        for i in 0..p {
            qr[i * p + i] += s2.re;
            qi[i * p + i] += s2.im;
        }
        let perm = &mut b.perm[..p];
        split_lu::factor(qr, qi, p, perm, f64::EPSILON);
        let (phr, phi) = (&mut b.phr[..p], &mut b.phi[..p]);
        // the mode shapes' start vector; real for a real eigenvalue, whose eigenvector then
        // stays real in every operation (the real basis keeps its real part only)
        let im = if pair { 0.05 } else { 0.0 };
        for i in 0..p {
            (phr[i], phi[i]) = (1.0 + 0.1 * i as f64, im * i as f64);
        }
        for _ in 0..2 {
            split_lu::solve(qr, qi, p, perm, phr, phi, &mut b.tr, &mut b.ti);
            let norm = phr
                .iter()
                .zip(phi.iter())
                .map(|(r, i)| r.mul_add(*r, i * i))
                .sum::<f64>()
                .sqrt();
            if !(norm.is_finite() && norm > 0.0) {
                return false;
            }
            let r = 1.0 / norm;
            phr.iter_mut().for_each(|v| *v *= r);
            phi.iter_mut().for_each(|v| *v *= r);
        }
        // t = s φ; g = s φ − D_vv φ; y = (M φ, M g); z = (t, φ)
        let (tr, ti) = (&mut b.tr[..p], &mut b.ti[..p]);
        for i in 0..p {
            (tr[i], ti[i]) = (
                s.re.mul_add(phr[i], -(s.im * phi[i])),
                s.re.mul_add(phi[i], s.im * phr[i]),
            );
        }
        let (gr, gi) = (&mut b.gr[..p], &mut b.gi[..p]);
        gr.copy_from_slice(tr);
        gi.copy_from_slice(ti);
        for j in 0..p {
            let (ur, ui) = (phr[j], phi[j]);
            for i in 0..p {
                gr[i] = (-dvv[j * p + i]).mul_add(ur, gr[i]);
                gi[i] = (-dvv[j * p + i]).mul_add(ui, gi[i]);
            }
        }
        let (mut cr, mut ci) = (0.0, 0.0);
        let (re, imc) = (col * m, (col + 1) * m);
        for a in 0..p {
            // M is symmetric: its column a is its row a
            let ma = &mass[a * p..(a + 1) * p];
            let (mpr, mpi) = (dense::dot(ma, phr), dense::dot(ma, phi));
            let (mgr, mgi) = (dense::dot(ma, gr), dense::dot(ma, gi));
            let (zvr, zvi) = (tr[a], ti[a]);
            let (vp, dp) = (b.vel_pos[a], b.disp_pos[a]);
            (b.zb[re + vp], b.zb[re + dp]) = (zvr, phr[a]);
            (b.yb[re + vp], b.yb[re + dp]) = (mpr, mgr);
            if pair {
                (b.zb[imc + vp], b.zb[imc + dp]) = (zvi, phi[a]);
                (b.yb[imc + vp], b.yb[imc + dp]) = (mpi, mgi);
            }
            // c += (M φ)_a (s φ)_a + (M g)_a φ_a
            cr += mpr.mul_add(zvr, -(mpi * zvi)) + mgr.mul_add(phr[a], -(mgi * phi[a]));
            ci += mpr.mul_add(zvi, mpi * zvr) + mgr.mul_add(phi[a], mgi * phr[a]);
        }
        let c = Complex64::new(cr, ci);
        if !(c.is_finite() && c.norm_sqr() > 0.0) {
            return false;
        }
        let r = b.reps.len();
        for a in 0..p {
            b.phis[r * p + a] = Complex64::new(phr[a], phi[a]);
        }
        b.reps.push((col, pair, s, c));
        col += 1 + usize::from(pair);
    }
    col == m
}

crate::simd::dispatch! {
    /// `H = Σ_ij G_ij y_i y_jᵀ / (c_i c_j)` (module docs) from the eigenvectors of the block
    /// `b`, only the columns `j` of `b.reps` formed; `h` (`m x m`) gets the symmetric `H`.
    fn modal_h(b: &mut Block, h: &mut [f64]) = modal_h_impl;
}

#[inline(always)]
fn modal_h_impl(b: &mut Block, h: &mut [f64]) {
    let m = b.m;
    let mm = m * m;
    let (zb, yb, zt) = (&b.zb[..mm], &b.yb[..mm], &mut b.zt[..mm]);
    for j in 0..m {
        for i in 0..m {
            zt[i * m + j] = zb[j * m + i];
        }
    }
    // the real Gram matrix R = Z_bᵀ Z_b, from which every z_iᵀ z_j follows
    let r = &mut b.gram[..mm];
    dense::gemm_nt_impl(r, zt, zt, m, true);
    let gamma = &mut b.gamma[..mm];
    for &(cj, pj, sj, kj) in &b.reps {
        for &(ci, pi, si, ki) in &b.reps {
            let rr = |u: usize, v: usize| r[v * m + u];
            // z_iᵀ z_j and z̄_iᵀ z_j (the imaginary parts' columns follow the real ones)
            let (aa, ab) = (rr(ci, cj), if pj { rr(ci, cj + 1) } else { 0.0 });
            let (ba, bb) = if pi {
                (rr(ci + 1, cj), if pj { rr(ci + 1, cj + 1) } else { 0.0 })
            } else {
                (0.0, 0.0)
            };
            let zz = Complex64::new(aa - bb, ab + ba);
            // Ĝ_ij = −z_iᵀ z_j / ((s_i + s_j) c_i c_j); for the conjugate of i, h = conj(Ĝ_i'j)
            let g = -zz / ((si + sj) * ki * kj);
            let at = |u: usize, v: usize| v * m + u;
            match (pi, pj) {
                (false, false) => gamma[at(ci, cj)] = g.re,
                (false, true) => {
                    gamma[at(ci, cj)] = 2.0 * g.re;
                    gamma[at(ci, cj + 1)] = -2.0 * g.im;
                }
                (true, false) => {
                    gamma[at(ci, cj)] = 2.0 * g.re;
                    gamma[at(ci + 1, cj)] = -2.0 * g.im;
                }
                (true, true) => {
                    let zbz = Complex64::new(aa + bb, ab - ba);
                    let h = (-zbz / ((si.conj() + sj) * ki.conj() * kj)).conj();
                    gamma[at(ci, cj)] = 2.0 * (g.re + h.re);
                    gamma[at(ci + 1, cj + 1)] = 2.0 * (h.re - g.re);
                    gamma[at(ci, cj + 1)] = 2.0 * (h.im - g.im);
                    gamma[at(ci + 1, cj)] = -2.0 * (g.im + h.im);
                }
            }
        }
    }
    // H = Y_b Γ Y_bᵀ, symmetric
    let prod = &mut b.prod[..mm];
    dense::gemm_nt_impl(prod, yb, gamma, m, false);
    dense::gemm_nt_impl(h, yb, prod, m, true);
}
