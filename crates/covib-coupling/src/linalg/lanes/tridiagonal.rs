//! The largest eigenvalue of [`LANES`] symmetric tridiagonal matrices of one size at once.
//!
//! [`symmetric::max_eigenvalue_tridiagonal`] spends its time in Laguerre's descent from
//! above (see there), whose pivot recurrence `q_i = d_i − x − e_{i−1}²/q_{i−1}` is one
//! chain of divisions: a single matrix leaves the divider idle most of the time. Here the
//! descents of all lanes run in lock-step, so the divisions of the lanes overlap; each lane
//! does the operations of the single-matrix kernel in the same order (the same bits), and
//! stops where that kernel would stop. A lane whose descent does not converge, and the
//! cases the descent does not handle (`n ≤ 1`, a zero matrix), get the single-matrix kernel
//! itself, which then bisects as before. The test checks every lane against it to the bit.
//! [`counts_below_tridiagonal`] does the same for the Sturm count of the single-matrix
//! `symmetric::count_below` (the `H ≻ 0` test after the largest eigenvalue), which its test
//! holds it to.

use super::{LANES, Lane};
use crate::linalg::symmetric;

/// The steps of Laguerre's descent before the single-matrix kernel takes over (as there).
const LAGUERRE_STEPS: usize = 12;

crate::simd::dispatch! {
    /// The largest eigenvalue of each lane `l` with `used[l]` of the symmetric tridiagonal
    /// matrices with diagonal `d[..n]` and subdiagonal `e[..n − 1]`: the numbers of
    /// [`symmetric::max_eigenvalue_tridiagonal`] on that lane, bit for bit (`0` for a
    /// lane not used).
    pub(crate) fn max_eigenvalues_tridiagonal(d: &[Lane], e: &[Lane], used: [bool; LANES]) -> Lane = max_eigenvalues_impl;
}

crate::simd::dispatch! {
    /// For each lane `l` with `used[l]`, the number of eigenvalues below `x[l]` of the
    /// symmetric tridiagonal matrix with diagonal `d[..n]` and subdiagonal `e[..n − 1]`:
    /// the single-matrix `symmetric::count_below` on that lane, with the same operations (its pivot
    /// recurrence is one chain of divisions too), the lanes side by side (`0` for a lane
    /// not used).
    pub(crate) fn counts_below_tridiagonal(d: &[Lane], e: &[Lane], x: Lane, used: [bool; LANES]) -> [usize; LANES] = counts_below_impl;
}

/// The body of [`counts_below_tridiagonal`].
#[inline(always)]
fn counts_below_impl(d: &[Lane], e: &[Lane], x: Lane, used: [bool; LANES]) -> [usize; LANES] {
    let n = d.len();
    let mut count = [0usize; LANES];
    if n == 0 {
        return count;
    }
    let pivmin: Lane = std::array::from_fn(|l| {
        let scale = d
            .iter()
            .chain(&e[..n - 1])
            .fold(0.0_f64, |m, v| m.max(v[l].abs()));
        f64::MIN_POSITIVE * scale.max(1.0)
    });
    let mut q: Lane = std::array::from_fn(|l| d[0][l] - x[l]);
    for l in 0..LANES {
        if q[l].abs() < pivmin[l] {
            q[l] = -pivmin[l];
        }
        count[l] += (q[l] < 0.0) as usize;
    }
    for i in 1..n {
        for l in 0..LANES {
            q[l] = d[i][l] - x[l] - e[i - 1][l] * e[i - 1][l] / q[l];
            if q[l].abs() < pivmin[l] {
                q[l] = -pivmin[l];
            }
            count[l] += (q[l] < 0.0) as usize;
        }
    }
    for l in 0..LANES {
        if !used[l] {
            count[l] = 0;
        }
    }
    count
}

/// Where a lane's descent stands.
#[derive(Clone, Copy, PartialEq)]
enum Descent {
    Running,
    Done(f64),
    /// Left the bracket, did not converge, or not a case for the descent.
    Kernel,
    Unused,
}

/// The body of [`max_eigenvalues_tridiagonal`].
#[inline(always)]
fn max_eigenvalues_impl(d: &[Lane], e: &[Lane], used: [bool; LANES]) -> Lane {
    let n = d.len();
    let nf = n as f64;
    let mut state = [Descent::Unused; LANES];
    let (mut x, mut lo, mut pivmin, mut tol) =
        ([0.0; LANES], [0.0; LANES], [0.0; LANES], [0.0; LANES]);
    for l in 0..LANES {
        if !used[l] {
            continue;
        }
        if n <= 1 {
            state[l] = Descent::Kernel;
            continue;
        }
        // as the single-matrix kernel: Gershgorin interval, pivot floor, bracket
        let (mut glo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for i in 0..n {
            let r = if i > 0 { e[i - 1][l].abs() } else { 0.0 }
                + if i + 1 < n { e[i][l].abs() } else { 0.0 };
            glo = glo.min(d[i][l] - r);
            hi = hi.max(d[i][l] + r);
        }
        let norm = glo.abs().max(hi.abs());
        if norm == 0.0 {
            state[l] = Descent::Kernel;
            continue;
        }
        pivmin[l] = f64::MIN_POSITIVE * norm.max(1.0);
        let top = d[..n].iter().fold(f64::NEG_INFINITY, |m, v| m.max(v[l]));
        tol[l] = 2.0 * f64::EPSILON * norm;
        lo[l] = top - tol[l];
        x[l] = hi + tol[l];
        state[l] = Descent::Running;
    }
    for _ in 0..LAGUERRE_STEPS {
        if !state.contains(&Descent::Running) {
            break;
        }
        // the sums G and K of every lane, the pivots' divisions side by side
        let mut q: Lane = std::array::from_fn(|l| d[0][l] - x[l]);
        for l in 0..LANES {
            if q[l].abs() < pivmin[l] {
                q[l] = -pivmin[l];
            }
        }
        let (mut dq, mut ddq) = ([-1.0_f64; LANES], [0.0_f64; LANES]);
        let mut inv: Lane = std::array::from_fn(|l| 1.0 / q[l]);
        let mut g: Lane = std::array::from_fn(|l| dq[l] * inv[l]);
        let mut k: Lane = std::array::from_fn(|l| g[l] * g[l]);
        for i in 1..n {
            for l in 0..LANES {
                let r = e[i - 1][l] * e[i - 1][l] * inv[l];
                ddq[l] = r * inv[l] * (-2.0 * dq[l] * dq[l]).mul_add(inv[l], ddq[l]);
                dq[l] = (r * dq[l]).mul_add(inv[l], -1.0);
                q[l] = d[i][l] - x[l] - r;
                if q[l].abs() < pivmin[l] {
                    q[l] = -pivmin[l];
                }
                inv[l] = 1.0 / q[l];
                let gi = dq[l] * inv[l];
                g[l] += gi;
                k[l] += gi.mul_add(gi, -(ddq[l] * inv[l]));
            }
        }
        // each running lane's step, as the single-matrix kernel takes it
        for l in 0..LANES {
            if state[l] != Descent::Running {
                continue;
            }
            let (g, k) = (g[l], k[l]);
            if !g.is_finite() || g == 0.0 {
                state[l] = Descent::Kernel;
                continue;
            }
            let disc = (nf - 1.0) * nf.mul_add(k, -(g * g));
            if !disc.is_finite() {
                state[l] = Descent::Kernel;
                continue;
            }
            let root = disc.max(0.0).sqrt();
            let step = nf / if g > 0.0 { g + root } else { g - root };
            let next = x[l] - step;
            if !(next > lo[l] && next <= x[l]) {
                state[l] = if step.abs() <= tol[l] {
                    Descent::Done(x[l])
                } else {
                    Descent::Kernel
                };
                continue;
            }
            if step.abs() <= 0.5 * tol[l] {
                state[l] = Descent::Done(next);
                continue;
            }
            x[l] = next;
        }
    }
    let mut out = [0.0; LANES];
    let (mut dl, mut el) = ([0.0; 64], [0.0; 64]);
    for l in 0..LANES {
        out[l] = match state[l] {
            Descent::Done(v) => v,
            Descent::Unused => 0.0,
            Descent::Running | Descent::Kernel => {
                // the single-matrix kernel on this lane (it descends again, then bisects)
                if n <= dl.len() {
                    for i in 0..n {
                        dl[i] = d[i][l];
                        el[i] = e[i][l];
                    }
                    symmetric::max_eigenvalue_tridiagonal(&dl[..n], &el[..n])
                } else {
                    let dv: Vec<f64> = d.iter().map(|v| v[l]).collect();
                    let ev: Vec<f64> = e[..n].iter().map(|v| v[l]).collect();
                    symmetric::max_eigenvalue_tridiagonal(&dv, &ev)
                }
            }
        };
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    /// Every lane equals the single-matrix kernel to the bit: random tridiagonal matrices of
    /// many sizes and scales (lanes of different difficulty side by side), matrices with a
    /// double largest eigenvalue (the descent slows and the kernel bisects), zero and
    /// one-by-one matrices, and unused lanes.
    #[test]
    fn lanes_equal_the_single_matrix_kernel() {
        let mut rng = ChaCha8Rng::seed_from_u64(29);
        for round in 0..400 {
            let n = 1 + round % 70;
            let mut d = vec![[0.0; LANES]; n];
            let mut e = vec![[0.0; LANES]; n];
            let used: [bool; LANES] = std::array::from_fn(|l| round % 7 != 3 || l % 2 == 0);
            for l in 0..LANES {
                let scale = 10f64.powi(rng.random_range(-8..8));
                for i in 0..n {
                    d[i][l] = scale * rng.random_range(0.0..1.0);
                    e[i][l] = scale * rng.random_range(-1.0..1.0);
                }
                match (round + l) % 9 {
                    // a double largest eigenvalue: two equal decoupled blocks
                    0 if n >= 4 => {
                        let h = n / 2;
                        e[h - 1][l] = 0.0;
                        for i in 0..h {
                            d[h + i][l] = d[i][l];
                            if i + 1 < h {
                                e[h + i][l] = e[i][l];
                            }
                        }
                    }
                    1 => {
                        for i in 0..n {
                            d[i][l] = 0.0;
                            e[i][l] = 0.0;
                        }
                    }
                    _ => {}
                }
                e[n - 1][l] = 0.0;
            }
            let got = max_eigenvalues_tridiagonal(&d, &e, used);
            for l in 0..LANES {
                let want = if used[l] {
                    let dl: Vec<f64> = d.iter().map(|v| v[l]).collect();
                    let el: Vec<f64> = e.iter().map(|v| v[l]).collect();
                    symmetric::max_eigenvalue_tridiagonal(&dl, &el)
                } else {
                    0.0
                };
                assert_eq!(
                    got[l].to_bits(),
                    want.to_bits(),
                    "round {round} lane {l} n {n}"
                );
            }
            // the Sturm counts at the largest eigenvalue's floor, just above and below it,
            // and at a random point
            let points: [Lane; 4] = [
                std::array::from_fn(|l| 16.0 * n as f64 * f64::EPSILON * got[l]),
                std::array::from_fn(|l| got[l] * (1.0 + 1e-12)),
                std::array::from_fn(|l| got[l] * (1.0 - 1e-3)),
                std::array::from_fn(|l| got[l] * rng.random_range(-1.0..1.0)),
            ];
            for x in points {
                let counts = counts_below_tridiagonal(&d, &e, x, used);
                for l in 0..LANES {
                    let want = if used[l] {
                        let dl: Vec<f64> = d.iter().map(|v| v[l]).collect();
                        let el: Vec<f64> = e.iter().map(|v| v[l]).collect();
                        symmetric::count_below(&dl, &el, x[l])
                    } else {
                        0
                    };
                    assert_eq!(counts[l], want, "round {round} lane {l} n {n} x {}", x[l]);
                }
            }
        }
    }
}
