//! [`SmithBatch`]: the squared Smith solver on [`LANES`] matrices of one size at once, one
//! per SIMD lane (the module docs of [`super`]).

use super::{CheckSums, Iterates, MAX_STEPS, NormsOfH, Outcome, Progress, SUMS, progress};
use crate::linalg::lanes::{LANES, Lane, gauss_jordan_inverse, gemm_nn, gemm_nt};

/// Reusable buffers of the batched Smith solver (no allocation once grown).
#[derive(Debug, Clone, Default)]
pub(crate) struct SmithBatch {
    /// The matrices of the iteration.
    it: Iterates,
    /// `X` of each lane at its convergence: `H'`.
    q_done: Vec<Lane>,
    /// Pivot rows of the Gauss-Jordan inverse.
    piv: Vec<[usize; LANES]>,
    /// Workspace of the Gauss-Jordan inverse.
    gj_work: Vec<Lane>,
    /// Balancing scale factors `s`.
    s: Vec<Lane>,
    /// Their reciprocals (exact: powers of two).
    inv_s: Vec<Lane>,
    /// `−I`, the matrix of an unused lane.
    neg_identity: Vec<f64>,
    /// Scale factors `1`, of an unused lane.
    ones: Vec<f64>,
    /// The checks' last part (`H` to `‖H‖₂`).
    norms: NormsOfH,
    /// Smith steps of the last [`SmithBatch::solve`] (all lanes step together).
    pub(crate) steps: usize,
}

impl SmithBatch {
    fn grow(&mut self, m: usize) {
        let mm = m * m;
        self.it.grow(mm);
        if self.q_done.len() < mm {
            self.q_done.resize(mm, [0.0; LANES]);
        }
        if self.s.len() < m {
            self.piv.resize(m, [0; LANES]);
            self.gj_work.resize(2 * m, [0.0; LANES]);
            self.s.resize(m, [1.0; LANES]);
            self.inv_s.resize(m, [1.0; LANES]);
        }
    }

    /// `‖H(D)‖₂` for up to [`LANES`] problems of size `m`: `problems[l] = (D', s)`, `D'` the
    /// balanced `m x m` column-major matrix and `s` its scale factors (`D = S D' S⁻¹`).
    /// `out[l]` receives the outcome of problem `l`, `Empty` beyond `problems.len()`. Each
    /// lane's result depends on its own problem only.
    pub(crate) fn solve(
        &mut self,
        m: usize,
        problems: &[(&[f64], &[f64])],
        out: &mut [Outcome; LANES],
    ) {
        assert!(problems.len() <= LANES && m > 0);
        self.grow(m);
        let mm = m * m;
        // A = D'ᵀ and the scale factors, whole lane arrays; unused lanes A = −I (p = 1 and
        // B = 0: they converge at the first step), built only for a batch that has some
        if problems.len() < LANES {
            self.neg_identity.clear();
            self.neg_identity.resize(mm, 0.0);
            for i in 0..m {
                self.neg_identity[i * m + i] = -1.0;
            }
            self.ones.clear();
            self.ones.resize(m, 1.0);
        }
        let sources: [(&[f64], &[f64]); LANES] = std::array::from_fn(|l| {
            problems
                .get(l)
                .copied()
                .unwrap_or((&self.neg_identity[..], &self.ones[..]))
        });
        pack_transposed(&mut self.it.a[..mm], &mut self.s[..m], &sources);
        self.it.a0[..mm].copy_from_slice(&self.it.a[..mm]);
        // the shift p = ‖D'‖_F/√m per lane, and pI − A into inv
        let p = shifted(&self.it.a[..mm], &mut self.it.inv[..mm], m);
        let mut ok = [true; LANES];
        gauss_jordan_inverse(
            &mut self.it.inv,
            m,
            &mut self.piv,
            &mut self.gj_work,
            &mut ok,
        );
        // B = (pI − A)⁻¹ (pI + A) = 2p (pI − A)⁻¹ − I into a; G = (pI − A)⁻¹ S into w;
        // X₀ = 2p G Gᵀ into q
        let two_p: Lane = std::array::from_fn(|l| 2.0 * p[l]);
        cayley(
            &self.it.inv[..mm],
            &self.s[..m],
            two_p,
            &mut self.it.a[..mm],
            &mut self.it.w[..mm],
        );
        gemm_nt(&mut self.it.q, &self.it.w, &self.it.w, m, true);
        scale(&mut self.it.q[..mm], two_p);
        let mut state = [Progress::Running; LANES];
        for l in 0..LANES {
            if !ok[l] {
                state[l] = Progress::Failed;
            }
        }
        self.steps = 0;
        for _ in 0..MAX_STEPS {
            self.steps += 1;
            // Y = B X Bᵀ (X symmetric: B X = B Xᵀ), X ← X + Y
            gemm_nt(&mut self.it.w, &self.it.a, &self.it.q, m, false);
            gemm_nt(&mut self.it.qn, &self.it.w, &self.it.a, m, true);
            let (diff2, norm2) = step_x(&mut self.it.q[..mm], &self.it.qn[..mm]);
            let mut running = false;
            for l in 0..LANES {
                if state[l] != Progress::Running {
                    continue;
                }
                state[l] = progress(diff2[l], norm2[l]);
                match state[l] {
                    Progress::Converged => {
                        for (dst, src) in self.q_done[..mm].iter_mut().zip(&self.it.q[..mm]) {
                            dst[l] = src[l];
                        }
                    }
                    Progress::Running => running = true,
                    Progress::Failed => {}
                }
            }
            if !running {
                break;
            }
            // B ← B²
            gemm_nn(&mut self.it.w, &self.it.a, &self.it.a, m);
            std::mem::swap(&mut self.it.a, &mut self.it.w);
        }
        self.check(m, problems.len(), &state, out);
    }

    /// The residual, the stability certificate and `‖H‖₂` of every converged lane.
    fn check(
        &mut self,
        m: usize,
        used: usize,
        state: &[Progress; LANES],
        out: &mut [Outcome; LANES],
    ) {
        let mm = m * m;
        // H' = X (q_done), P' = H' D' (D'ᵀ is a0: gemm_nt gives Σ_k H'[i,k] D'ᵀ[j,k])
        gemm_nt(&mut self.it.qn, &self.q_done, &self.it.a0, m, false);
        // 1/s, exact (powers of two)
        for (inv, s) in self.inv_s[..m].iter_mut().zip(&self.s[..m]) {
            *inv = std::array::from_fn(|l| 1.0 / s[l]);
        }
        let sums = residual_sums(
            &self.it.qn[..mm],
            &self.q_done[..mm],
            &self.it.a0[..mm],
            &self.s[..m],
            &self.inv_s[..m],
        );
        let mut passed = [false; LANES];
        for l in 0..LANES {
            if l >= used {
                out[l] = Outcome::Empty;
                continue;
            }
            out[l] = Outcome::Fallback;
            if state[l] != Progress::Converged {
                continue;
            }
            passed[l] = sums[l].pass(m);
        }
        if !passed.contains(&true) {
            return;
        }
        // H = S⁻¹ H' S⁻¹ and its tridiagonal form, the lanes that passed side by side; then
        // the largest eigenvalues and H ≻ 0
        unscale(&self.q_done[..mm], &self.inv_s[..m], &mut self.it.w[..mm]);
        self.norms.outcomes(&mut self.it.w, m, passed, out);
    }

    /// Lane `l` of the packed `D'ᵀ`, column-major (tests only).
    #[cfg(test)]
    fn lane_a0(&self, m: usize, l: usize) -> Vec<f64> {
        let mut out = vec![0.0; m * m];
        crate::linalg::lanes::unpack(&mut out, l, &self.it.a0[..m * m]);
        out
    }
}

crate::simd::dispatch! {
    /// The sums of the checks ([`CheckSums`]) of every lane, from `P' = H' D'` (`p`), `H'`
    /// (`h`), `D'ᵀ` (`a0`), the scale factors `s` and their reciprocals `inv_s`.
    fn residual_sums(p: &[Lane], h: &[Lane], a0: &[Lane], s: &[Lane], inv_s: &[Lane]) -> [CheckSums; LANES] = residual_sums_impl;
}

/// The body of [`residual_sums`].
#[inline(always)]
fn residual_sums_impl(
    p: &[Lane],
    h: &[Lane],
    a0: &[Lane],
    s: &[Lane],
    inv_s: &[Lane],
) -> [CheckSums; LANES] {
    let m = s.len();
    let mut sums = [CheckSums::default(); LANES];
    for j in 0..m {
        for i in 0..m {
            let (p_ij, p_ji) = (p[j * m + i], p[i * m + j]);
            let (h, d) = (h[j * m + i], a0[j * m + i]);
            for (l, sums) in sums.iter_mut().enumerate() {
                sums.add(
                    i == j,
                    p_ij[l],
                    p_ji[l],
                    h[l],
                    d[l],
                    s[i][l],
                    inv_s[i][l],
                    inv_s[j][l],
                );
            }
        }
    }
    sums
}

/// `A = D'ᵀ` and the scale factors of every lane from its `(D', s)` (`D'` column-major
/// `m x m`), each entry written as a whole lane array.
fn pack_transposed(a: &mut [Lane], s: &mut [Lane], sources: &[(&[f64], &[f64]); LANES]) {
    let m = s.len();
    // column j of A = D'ᵀ is row j of D'
    for (j, (col, sj)) in a.chunks_exact_mut(m).zip(s.iter_mut()).enumerate() {
        for (i, x) in col.iter_mut().enumerate() {
            *x = std::array::from_fn(|l| sources[l].0[i * m + j]);
        }
        *sj = std::array::from_fn(|l| sources[l].1[j]);
    }
}

crate::simd::dispatch! {
    /// The shift `p = ‖A‖_F/√m` of every lane, and `pI − A` into `inv`.
    fn shifted(a: &[Lane], inv: &mut [Lane], m: usize) -> Lane = shifted_impl;
}

/// The body of [`shifted`].
#[inline(always)]
fn shifted_impl(a: &[Lane], inv: &mut [Lane], m: usize) -> Lane {
    let mut p: Lane = [0.0; LANES];
    for x in a {
        for l in 0..LANES {
            p[l] = x[l].mul_add(x[l], p[l]);
        }
    }
    let p: Lane = std::array::from_fn(|l| (p[l] / m as f64).sqrt());
    for (j, (dst, src)) in inv.chunks_exact_mut(m).zip(a.chunks_exact(m)).enumerate() {
        for (i, (y, x)) in dst.iter_mut().zip(src).enumerate() {
            *y = std::array::from_fn(|l| if i == j { p[l] - x[l] } else { -x[l] });
        }
    }
    p
}

crate::simd::dispatch! {
    /// From `inv = (pI − A)⁻¹`: `B = 2p·inv − I` into `b` and `G = inv·S` into `g`.
    fn cayley(inv: &[Lane], s: &[Lane], two_p: Lane, b: &mut [Lane], g: &mut [Lane]) = cayley_impl;
}

/// The body of [`cayley`].
#[inline(always)]
fn cayley_impl(inv: &[Lane], s: &[Lane], two_p: Lane, b: &mut [Lane], g: &mut [Lane]) {
    let m = s.len();
    let cols = inv
        .chunks_exact(m)
        .zip(b.chunks_exact_mut(m))
        .zip(g.chunks_exact_mut(m));
    for (j, ((inv, b), g)) in cols.enumerate() {
        for (i, ((x, b), g)) in inv.iter().zip(b.iter_mut()).zip(g.iter_mut()).enumerate() {
            *b = std::array::from_fn(|l| {
                let v = two_p[l] * x[l];
                if i == j { v - 1.0 } else { v }
            });
            *g = std::array::from_fn(|l| x[l] * s[j][l]);
        }
    }
}

crate::simd::dispatch! {
    /// `x ← c·x` in every lane (also of a quad matrix, `c` splat).
    pub(super) fn scale(x: &mut [Lane], c: Lane) = scale_impl;
}

/// The body of [`scale`].
#[inline(always)]
fn scale_impl(x: &mut [Lane], c: Lane) {
    for x in x {
        *x = std::array::from_fn(|l| c[l] * x[l]);
    }
}

crate::simd::dispatch! {
    /// `H = S⁻¹ H' S⁻¹` in every lane: entry `(i, j)` of `h_bal` times `inv_s_i inv_s_j`.
    fn unscale(h_bal: &[Lane], inv_s: &[Lane], h: &mut [Lane]) = unscale_impl;
}

/// The body of [`unscale`].
#[inline(always)]
fn unscale_impl(h_bal: &[Lane], inv_s: &[Lane], h: &mut [Lane]) {
    let m = inv_s.len();
    for (j, (dst, src)) in h.chunks_exact_mut(m).zip(h_bal.chunks_exact(m)).enumerate() {
        for (i, (y, x)) in dst.iter_mut().zip(src).enumerate() {
            *y = std::array::from_fn(|l| x[l] * (inv_s[i][l] * inv_s[j][l]));
        }
    }
}

crate::simd::dispatch! {
    /// `X ← X + Y` in every lane; returns `‖Y‖_F²` and `‖X_new‖_F²` per lane.
    pub(super) fn step_x(x: &mut [Lane], y: &[Lane]) -> (Lane, Lane) = step_x_impl;
}

/// The body of [`step_x`].
#[inline(always)]
fn step_x_impl(x: &mut [Lane], y: &[Lane]) -> (Lane, Lane) {
    let mut diff2 = [[0.0; LANES]; SUMS];
    let mut norm2 = [[0.0; LANES]; SUMS];
    let mut add = |x: &mut Lane, y: &Lane, k: usize| {
        let new: Lane = std::array::from_fn(|l| x[l] + y[l]);
        for l in 0..LANES {
            diff2[k][l] = y[l].mul_add(y[l], diff2[k][l]);
            norm2[k][l] = new[l].mul_add(new[l], norm2[k][l]);
        }
        *x = new;
    };
    let mut xs = x.chunks_exact_mut(SUMS);
    let mut ys = y.chunks_exact(SUMS);
    for (xc, yc) in (&mut xs).zip(&mut ys) {
        for (k, (x, y)) in xc.iter_mut().zip(yc).enumerate() {
            add(x, y, k);
        }
    }
    for (k, (x, y)) in xs
        .into_remainder()
        .iter_mut()
        .zip(ys.remainder())
        .enumerate()
    {
        add(x, y, k);
    }
    let total = |s: &[Lane; SUMS]| -> Lane {
        std::array::from_fn(|l| (s[0][l] + s[1][l]) + (s[2][l] + s[3][l]))
    };
    (total(&diff2), total(&norm2))
}

#[cfg(test)]
mod tests {
    use super::super::balanced;
    use super::*;
    use covib_testkit::{dense_hurwitz, kronecker_norm};
    use nalgebra::DMatrix;

    fn solve_all(ds: &[DMatrix<f64>]) -> [Outcome; LANES] {
        let m = ds[0].nrows();
        let packed: Vec<(Vec<f64>, Vec<f64>)> = ds.iter().map(balanced).collect();
        let problems: Vec<(&[f64], &[f64])> =
            packed.iter().map(|(d, s)| (&d[..], &s[..])).collect();
        let mut batch = SmithBatch::default();
        let mut out = [Outcome::Empty; LANES];
        batch.solve(m, &problems, &mut out);
        // the packed D'ᵀ is the transpose of what was handed in
        for (l, (d, _)) in packed.iter().enumerate() {
            let a0 = batch.lane_a0(m, l);
            for j in 0..m {
                for i in 0..m {
                    assert_eq!(a0[j * m + i], d[i * m + j]);
                }
            }
        }
        out
    }

    /// A lightly damped second-order system `[−C, −K; I, 0]` with `K = diag(ω²)` and
    /// `C = 2ζ diag(ω)` plus a small non-proportional part, `ω` over two decades.
    fn oscillators(n: usize, zeta: f64) -> DMatrix<f64> {
        let w: Vec<f64> = (0..n).map(|i| 3.0 * 1.6f64.powi(i as i32)).collect();
        let mut d = DMatrix::zeros(2 * n, 2 * n);
        for i in 0..n {
            for j in 0..n {
                let mix = if i == j {
                    0.0
                } else {
                    0.1 * zeta * (w[i] * w[j]).sqrt()
                };
                d[(i, j)] = -(if i == j { 2.0 * zeta * w[i] } else { mix });
            }
            d[(i, n + i)] = -w[i] * w[i];
            d[(n + i, i)] = 1.0;
        }
        d
    }

    /// Every lane of one batch of `ds` converged, its `‖H‖₂` within `tol` of the
    /// Kronecker solve's.
    fn assert_norms(ds: &[DMatrix<f64>], tol: f64) {
        let out = solve_all(ds);
        for (l, d) in ds.iter().enumerate() {
            let want = kronecker_norm(d);
            let Outcome::Norm(got) = out[l] else {
                panic!("{} states, lane {l}: {:?}", d.nrows(), out[l])
            };
            assert!(
                (got - want).abs() <= tol * want,
                "{} states, lane {l}: {got} vs {want}",
                d.nrows()
            );
        }
    }

    #[test]
    fn norms_match_the_kronecker_solve() {
        for m in [1usize, 2, 5, 12, 18] {
            let ds: Vec<DMatrix<f64>> = (0..LANES as u64)
                .map(|k| dense_hurwitz(m, 40 + k))
                .collect();
            assert_norms(&ds, 1e-12);
        }
        // lightly damped, badly scaled second-order systems (damping ratios 1e-3 to 0.3)
        let ds: Vec<DMatrix<f64>> = [1e-3, 1e-2, 0.05, 0.3]
            .iter()
            .map(|&z| oscillators(6, z))
            .collect();
        assert_norms(&ds, 1e-11);
    }

    /// A lane's result is the same to the bit whatever its lane-mates are, including
    /// lane-mates that pivot differently, converge later or fail.
    #[test]
    fn lanes_do_not_interact() {
        let m = 12;
        let target = oscillators(6, 0.02);
        let alone = solve_all(std::slice::from_ref(&target))[0];
        let mates = [
            vec![
                target.clone(),
                dense_hurwitz(m, 1),
                oscillators(6, 1e-3),
                dense_hurwitz(m, 2),
            ],
            vec![dense_hurwitz(m, 3), target.clone(), DMatrix::identity(m, m)],
            vec![oscillators(6, 0.3), oscillators(6, 0.0), target.clone()],
        ];
        for (k, ds) in mates.iter().enumerate() {
            let pos = ds.iter().position(|d| d == &target).unwrap();
            let got = solve_all(ds)[pos];
            let (Outcome::Norm(a), Outcome::Norm(b)) = (alone, got) else {
                panic!("{alone:?} {got:?}")
            };
            assert_eq!(a.to_bits(), b.to_bits(), "mates {k}");
        }
    }

    /// Matrices the rule rejects go to the Schur path: undamped, damped below `√ε`,
    /// unstable; and so does a stable one whose residual misses the bound or whose
    /// stability the certificate cannot prove (both grow with the conditioning, here at a
    /// damping ratio of 1e-7). Damping ratios of 1e-4 and 1e-6 pass every check.
    #[test]
    fn fallback_near_and_beyond_the_limit() {
        let out = solve_all(&[
            oscillators(6, 0.0),
            oscillators(6, 1e-9),
            DMatrix::<f64>::identity(12, 12),
            oscillators(6, 1e-4),
        ]);
        assert_eq!(out[..3], [Outcome::Fallback; 3]);
        let Outcome::Norm(h) = out[3] else {
            panic!("{:?}", out[3])
        };
        let want = kronecker_norm(&oscillators(6, 1e-4));
        assert!((h - want).abs() <= 1e-9 * want, "{h} vs {want}");
        let out = solve_all(&[oscillators(3, 1e-6), oscillators(3, 1e-7)]);
        let Outcome::Norm(h) = out[0] else {
            panic!("{:?}", out[0])
        };
        let want = kronecker_norm(&oscillators(3, 1e-6));
        assert!((h - want).abs() <= 1e-9 * want, "{h} vs {want}");
        assert_eq!(out[1], Outcome::Fallback);
    }
}
