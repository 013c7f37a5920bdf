//! [`SmithSingle`]: the squared Smith solver on one matrix, its columns in quads
//! ([`crate::linalg::quads`]), so that a design analysed alone keeps the SIMD registers
//! full. Every step is [`super::SmithBatch`]'s on one lane, in the same order: the same
//! bits (the module docs of [`super`]; the tests hold it to that).

use super::lanes::scale;
use super::{CheckSums, Iterates, MAX_STEPS, NormsOfH, Outcome, Progress, SUMS, progress};
use crate::linalg::lanes::{LANES, Lane};
use crate::linalg::quads::{gauss_jordan_inverse, gemm_nn, gemm_nt, get, quads, set, splat};

/// Reusable buffers of the single-matrix Smith solver (no allocation once grown).
#[derive(Debug, Clone, Default)]
pub(crate) struct SmithSingle {
    /// The matrices of the iteration.
    it: Iterates,
    /// Column `k` during the inverse.
    f: Vec<Lane>,
    /// Pivot rows of the inverse.
    piv: Vec<usize>,
    /// Reciprocals of the scale factors (exact: powers of two).
    inv_s: Vec<f64>,
    /// `H` of the problems of one [`SmithSingle::solve_group`], one per lane, column-major,
    /// for their tridiagonalization side by side.
    h: Vec<Lane>,
    /// The checks' last part (`H` to `‖H‖₂`).
    norms: NormsOfH,
    /// Smith steps of the last problem of the last [`SmithSingle::solve_group`].
    pub(crate) steps: usize,
}

impl SmithSingle {
    fn grow(&mut self, m: usize) {
        self.it.grow(quads(m) * m);
        if self.h.len() < m * m {
            self.h.resize(m * m, [0.0; LANES]);
        }
        if self.piv.len() < m {
            self.f.resize(quads(m), [0.0; LANES]);
            self.piv.resize(m, 0);
            self.inv_s.resize(m, 0.0);
        }
    }

    /// `‖H(D)‖₂` for up to [`LANES`] problems of size `m`, as [`super::SmithBatch::solve`]
    /// (the same arguments and the same outcomes, to the bit): each problem's iteration
    /// and checks alone, then the tridiagonal forms of their `H` and the largest
    /// eigenvalues side by side, by the batch's lane kernels (whose lanes do the
    /// single-matrix operations).
    pub(crate) fn solve_group(
        &mut self,
        m: usize,
        problems: &[(&[f64], &[f64])],
        out: &mut [Outcome; LANES],
    ) {
        assert!(problems.len() <= LANES && m > 0);
        self.grow(m);
        let mut passed = [false; LANES];
        for (l, &(d, s)) in problems.iter().enumerate() {
            out[l] = Outcome::Fallback;
            passed[l] = self.converge(m, d, s, l);
        }
        out[problems.len()..].fill(Outcome::Empty);
        if !passed.contains(&true) {
            return;
        }
        self.norms.outcomes(&mut self.h, m, passed, out);
    }

    /// The iteration and the checks of one problem `(d, s)`: `d` the balanced `m x m`
    /// column-major `D'`, `s` its scale factors (`D = S D' S⁻¹`); `true` when they passed,
    /// with `H` in lane `l` of `h`.
    fn converge(&mut self, m: usize, d: &[f64], s: &[f64], l: usize) -> bool {
        assert!(m > 0 && d.len() == m * m && s.len() == m);
        let q = quads(m);
        let len = q * m;
        // A = D'ᵀ (padding zero), the shift p = ‖D'‖_F/√m, pI − A
        let (a, inv) = (&mut self.it.a[..len], &mut self.it.inv[..len]);
        let p = pack_shifted(d, m, a, inv);
        self.it.a0[..len].copy_from_slice(a);
        self.steps = 0;
        if !gauss_jordan_inverse(inv, m, &mut self.piv, &mut self.f) {
            return false;
        }
        // B = 2p (pI − A)⁻¹ − I into a; G = (pI − A)⁻¹ S into w; X₀ = 2p G Gᵀ into q
        let two_p = 2.0 * p;
        cayley(inv, s, two_p, a, &mut self.it.w[..len]);
        gemm_nt(&mut self.it.q, &self.it.w, &self.it.w, m, true);
        scale(&mut self.it.q[..len], splat(two_p));
        let mut state = Progress::Running;
        for _ in 0..MAX_STEPS {
            self.steps += 1;
            // Y = B X Bᵀ (X symmetric: B X = B Xᵀ), X ← X + Y
            gemm_nt(&mut self.it.w, &self.it.a, &self.it.q, m, false);
            gemm_nt(&mut self.it.qn, &self.it.w, &self.it.a, m, true);
            let (diff2, norm2) = step_x(&mut self.it.q[..len], &self.it.qn[..len], m);
            state = progress(diff2, norm2);
            if state != Progress::Running {
                break;
            }
            // B ← B²
            gemm_nn(&mut self.it.w, &self.it.a, &self.it.a, m);
            std::mem::swap(&mut self.it.a, &mut self.it.w);
        }
        state == Progress::Converged && self.check(m, s, l)
    }

    /// The residual and the stability certificate of the converged `X = H'`; where they
    /// pass, `H` into lane `l` of `h`.
    fn check(&mut self, m: usize, s: &[f64], l: usize) -> bool {
        let q = quads(m);
        // P' = H' D' (D'ᵀ is a0: gemm_nt gives Σ_k H'[i,k] D'ᵀ[j,k])
        gemm_nt(&mut self.it.qn, &self.it.q, &self.it.a0, m, false);
        for (inv, s) in self.inv_s[..m].iter_mut().zip(s) {
            *inv = 1.0 / s;
        }
        let inv_s = &self.inv_s[..m];
        let (p, h_bal, a0) = (
            &self.it.qn[..q * m],
            &self.it.q[..q * m],
            &self.it.a0[..q * m],
        );
        if !check_sums(p, h_bal, a0, s, inv_s).pass(m) {
            return false;
        }
        // H = S⁻¹ H' S⁻¹
        unscale(h_bal, inv_s, &mut self.h[..m * m], l);
        true
    }
}

crate::simd::dispatch! {
    /// `A = D'ᵀ` into the quad matrix `a` from the column-major `m x m` `d`, `pI − A` into
    /// `inv`; returns the shift `p = ‖A‖_F/√m` (summed over the entries in column-major
    /// order, as the lanes' sum).
    fn pack_shifted(d: &[f64], m: usize, a: &mut [Lane], inv: &mut [Lane]) -> f64 = pack_shifted_impl;
}

/// The body of [`pack_shifted`].
#[inline(always)]
fn pack_shifted_impl(d: &[f64], m: usize, a: &mut [Lane], inv: &mut [Lane]) -> f64 {
    let q = quads(m);
    a.fill([0.0; LANES]);
    let mut p = 0.0f64;
    for j in 0..m {
        for i in 0..m {
            let x = d[i * m + j];
            set(a, q, i, j, x);
            p = x.mul_add(x, p);
        }
    }
    let p = (p / m as f64).sqrt();
    for (x, y) in inv.iter_mut().zip(a.iter()) {
        *x = std::array::from_fn(|l| -y[l]);
    }
    for j in 0..m {
        set(inv, q, j, j, p - get(a, q, j, j));
    }
    p
}

crate::simd::dispatch! {
    /// The sums of the checks ([`CheckSums`]) from the quad matrices `P' = H' D'` (`p`),
    /// `H'` (`h`) and `D'ᵀ` (`a0`), the scale factors `s` and their reciprocals `inv_s`.
    fn check_sums(p: &[Lane], h: &[Lane], a0: &[Lane], s: &[f64], inv_s: &[f64]) -> CheckSums = check_sums_impl;
}

/// The body of [`check_sums`].
#[inline(always)]
fn check_sums_impl(p: &[Lane], h: &[Lane], a0: &[Lane], s: &[f64], inv_s: &[f64]) -> CheckSums {
    let m = s.len();
    let q = quads(m);
    let mut sums = CheckSums::default();
    for j in 0..m {
        for i in 0..m {
            sums.add(
                i == j,
                get(p, q, i, j),
                get(p, q, j, i),
                get(h, q, i, j),
                get(a0, q, i, j),
                s[i],
                inv_s[i],
                inv_s[j],
            );
        }
    }
    sums
}

crate::simd::dispatch! {
    /// `H = S⁻¹ H' S⁻¹` into lane `l` of the column-major lane matrix `h` from the quad
    /// matrix `h_bal`: entry `(i, j)` times `inv_s_i inv_s_j`.
    fn unscale(h_bal: &[Lane], inv_s: &[f64], h: &mut [Lane], l: usize) = unscale_impl;
}

/// The body of [`unscale`].
#[inline(always)]
fn unscale_impl(h_bal: &[Lane], inv_s: &[f64], h: &mut [Lane], l: usize) {
    let m = inv_s.len();
    let q = quads(m);
    for j in 0..m {
        for i in 0..m {
            h[j * m + i][l] = get(h_bal, q, i, j) * (inv_s[i] * inv_s[j]);
        }
    }
}

crate::simd::dispatch! {
    /// From `inv = (pI − A)⁻¹`: `B = 2p·inv − I` into `b` and `G = inv·S` into `g`.
    fn cayley(inv: &[Lane], s: &[f64], two_p: f64, b: &mut [Lane], g: &mut [Lane]) = cayley_impl;
}

/// The body of [`cayley`].
#[inline(always)]
fn cayley_impl(inv: &[Lane], s: &[f64], two_p: f64, b: &mut [Lane], g: &mut [Lane]) {
    let m = s.len();
    let q = quads(m);
    let cols = inv
        .chunks_exact(q)
        .zip(b.chunks_exact_mut(q))
        .zip(g.chunks_exact_mut(q));
    for (j, ((inv, b), g)) in cols.enumerate() {
        let sj = splat(s[j]);
        for ((x, b), g) in inv.iter().zip(b.iter_mut()).zip(g.iter_mut()) {
            *b = std::array::from_fn(|l| two_p * x[l]);
            *g = std::array::from_fn(|l| x[l] * sj[l]);
        }
        let bjj = get(b, q, j, 0) - 1.0;
        set(b, q, j, 0, bjj);
    }
}

crate::simd::dispatch! {
    /// `X ← X + Y` for the quad matrices `x`, `y` of size `m`; returns `‖Y‖_F²` and
    /// `‖X_new‖_F²`, each in [`SUMS`] partial sums over the column-major entries (the
    /// lanes' order).
    fn step_x(x: &mut [Lane], y: &[Lane], m: usize) -> (f64, f64) = step_x_impl;
}

/// The body of [`step_x`]: the [`SUMS`] partial sums are the lanes of one register; entry
/// `(i, j)` is entry `k = j·m + i` of the column-major matrix and goes to sum `k mod 4`,
/// so row `4r + t` of column `j` goes to lane `(j·m + t) mod 4`: each column's quads are
/// rotated by `j·m mod 4` lanes (the padding rows add zeros, which change no sum).
#[inline(always)]
fn step_x_impl(x: &mut [Lane], y: &[Lane], m: usize) -> (f64, f64) {
    const { assert!(SUMS == LANES) };
    let q = quads(m);
    let mut diff2 = [0.0f64; LANES];
    let mut norm2 = [0.0f64; LANES];
    for (j, (xc, yc)) in x.chunks_exact_mut(q).zip(y.chunks_exact(q)).enumerate() {
        let (d, n) = (&mut diff2, &mut norm2);
        match (j * m) % LANES {
            0 => column_sums::<0>(xc, yc, d, n),
            1 => column_sums::<1>(xc, yc, d, n),
            2 => column_sums::<2>(xc, yc, d, n),
            _ => column_sums::<3>(xc, yc, d, n),
        }
    }
    let total = |s: &[f64; LANES]| (s[0] + s[1]) + (s[2] + s[3]);
    (total(&diff2), total(&norm2))
}

/// One column of [`step_x`]: `x ← x + y`, and the squares of `y` and of the new `x` onto
/// the partial sums, lane `t` of each quad onto sum `(t + R) mod 4`.
#[inline(always)]
fn column_sums<const R: usize>(
    x: &mut [Lane],
    y: &[Lane],
    diff2: &mut [f64; LANES],
    norm2: &mut [f64; LANES],
) {
    let rotate = |v: Lane| -> Lane { std::array::from_fn(|s| v[(s + LANES - R) % LANES]) };
    for (x, y) in x.iter_mut().zip(y) {
        let new: Lane = std::array::from_fn(|l| x[l] + y[l]);
        *x = new;
        let (y, new) = (rotate(*y), rotate(new));
        for l in 0..LANES {
            diff2[l] = y[l].mul_add(y[l], diff2[l]);
            norm2[l] = new[l].mul_add(new[l], norm2[l]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::{SmithBatch, balanced};
    use super::*;
    use covib_testkit::dense_hurwitz;
    use nalgebra::DMatrix;

    /// The step's two norms are the lanes' to the bit (their partial sums in the same
    /// order: the solver's bits do not show it, they only pick the stopping step), and the
    /// new `X` too, with its padding still zero.
    #[test]
    fn step_sums_equal_the_lanes() {
        use crate::linalg::quads::{from_column_major, padding_is_zero, to_column_major};
        use rand::{Rng, SeedableRng};
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
        let mut order_shows = 0;
        for m in (1..=14).chain([18, 36, 60]) {
            let mm = m * m;
            // magnitudes over three decades: a reordered sum mostly rounds differently
            let mut draw = || rng.random_range(-1.0..1.0) * 10f64.powi(rng.random_range(0..3));
            let x: Vec<f64> = (0..mm).map(|_| draw()).collect();
            let y: Vec<f64> = (0..mm).map(|_| draw()).collect();
            let (mut qx, qy) = (from_column_major(&x, m), from_column_major(&y, m));
            let (d, n) = step_x(&mut qx, &qy, m);
            let mut lx: Vec<Lane> = x.iter().map(|&v| [v, 0.0, 1.0, 2.0]).collect();
            let ly: Vec<Lane> = y.iter().map(|&v| [v, 1.0, 0.0, -2.0]).collect();
            let (ld, ln) = super::super::lanes::step_x(&mut lx, &ly);
            assert_eq!(
                (d.to_bits(), n.to_bits()),
                (ld[0].to_bits(), ln[0].to_bits()),
                "m = {m}"
            );
            assert!(padding_is_zero(&qx, m));
            for (a, b) in to_column_major(&qx, m).iter().zip(&lx) {
                assert_eq!(a.to_bits(), b[0].to_bits());
            }
            // one chain through the entries (another order) mostly gives other bits
            let chain = y.iter().fold(0.0f64, |acc, v| v.mul_add(*v, acc));
            order_shows += usize::from(chain.to_bits() != d.to_bits());
        }
        assert!(
            order_shows >= 8,
            "{order_shows} of 17 sizes tell the orders apart"
        );
    }

    /// The single solver's outcome and steps are the batch's for the same problem, in
    /// every lane position, to the bit: Hurwitz matrices of the systems' sizes and others,
    /// and matrices the batch hands back (undamped, unstable).
    #[test]
    fn one_matrix_equals_its_lane_in_a_batch() {
        let mut single = SmithSingle::default();
        let mut batch = SmithBatch::default();
        for m in [1usize, 2, 3, 5, 6, 7, 12, 18, 24] {
            let ds: Vec<DMatrix<f64>> = (0..LANES as u64)
                .map(|k| dense_hurwitz(m, 90 + 7 * m as u64 + k))
                .collect();
            let packed: Vec<(Vec<f64>, Vec<f64>)> = ds.iter().map(balanced).collect();
            let problems: Vec<(&[f64], &[f64])> =
                packed.iter().map(|(d, s)| (&d[..], &s[..])).collect();
            let mut out = [Outcome::Empty; LANES];
            batch.solve(m, &problems, &mut out);
            let mut group = [Outcome::Fallback; LANES];
            single.solve_group(m, &problems, &mut group);
            for l in 0..LANES {
                let mut alone = [Outcome::Fallback; LANES];
                single.solve_group(m, &problems[l..l + 1], &mut alone);
                assert_eq!(alone[1..], [Outcome::Empty; LANES - 1]);
                for got in [group[l], alone[0]] {
                    let (Outcome::Norm(a), Outcome::Norm(b)) = (got, out[l]) else {
                        panic!("m = {m}, lane {l}: {got:?} vs {:?}", out[l])
                    };
                    assert_eq!(a.to_bits(), b.to_bits(), "m = {m}, lane {l}");
                }
                // alone in a batch: the same steps
                let mut one = [Outcome::Empty; LANES];
                batch.solve(m, &problems[l..l + 1], &mut one);
                assert_eq!(single.steps, batch.steps, "m = {m}, lane {l}");
            }
        }
        // handed back by both
        let mut undamped = DMatrix::<f64>::zeros(4, 4);
        undamped[(0, 2)] = -4.0;
        undamped[(1, 3)] = -9.0;
        undamped[(2, 0)] = 1.0;
        undamped[(3, 1)] = 1.0;
        for d in [undamped, DMatrix::<f64>::identity(4, 4)] {
            let (db, s) = balanced(&d);
            let good = balanced(&dense_hurwitz(4, 3));
            let problems = [(&good.0[..], &good.1[..]), (&db[..], &s[..])];
            let mut got = [Outcome::Empty; LANES];
            single.solve_group(4, &problems, &mut got);
            assert!(matches!(got[0], Outcome::Norm(_)));
            assert_eq!(
                got[1..],
                [Outcome::Fallback, Outcome::Empty, Outcome::Empty]
            );
            let mut out = [Outcome::Empty; LANES];
            batch.solve(4, &problems, &mut out);
            assert_eq!(out, got);
        }
    }
}
