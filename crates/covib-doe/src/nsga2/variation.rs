//! Variation operators on box-bounded real variables: simulated binary crossover and
//! polynomial mutation, in the bounded forms of Deb's NSGA-II reference implementation
//! (the operators of Deb et al. 2002, §V: `p_c = 0.9`, `p_m = 1/n`, `η_c = η_m = 20`).

use crate::interval::Interval;
use rand::Rng;

/// Parents closer than this in a variable are not crossed in it (their children would
/// equal them anyway; it also avoids dividing by `y2 − y1 = 0`).
const SAME: f64 = 1e-14;

/// Simulated binary crossover (Deb & Agrawal 1995, "Simulated binary crossover for
/// continuous search space", Complex Systems 9), bounded: in each variable, with
/// probability ½, parents `y1 < y2` in `[lo, hi]` give
///
/// `c1 = ½ ((y1 + y2) − β_q (y2 − y1))`, `c2 = ½ ((y1 + y2) + β'_q (y2 − y1))`,
///
/// `β_q = (u α)^{1/(η+1)}` if `u ≤ 1/α`, else `(1/(2 − u α))^{1/(η+1)}`, with
/// `α = 2 − β^{−(η+1)}`, `β = 1 + 2 (y1 − lo)/(y2 − y1)` for `c1` and
/// `β = 1 + 2 (hi − y2)/(y2 − y1)` for `c2` (the spread distribution truncated to the
/// bounds), one `u ~ U[0, 1)` for both; the children are clamped to the bounds and
/// exchanged with probability ½. The other variables are copied. `c1`, `c2` hold the
/// parents on entry and the children on return.
///
/// Draws, in order, per variable: the ½ test, then (if crossed) `u` and the exchange.
pub(crate) fn sbx(
    c1: &mut [f64],
    c2: &mut [f64],
    bounds: &[Interval],
    eta: f64,
    rng: &mut impl Rng,
) {
    let e = 1.0 / (eta + 1.0);
    for ((a, b), bd) in c1.iter_mut().zip(c2.iter_mut()).zip(bounds) {
        if !rng.random_bool(0.5) {
            continue;
        }
        if (*a - *b).abs() <= SAME {
            continue;
        }
        let (y1, y2) = if *a < *b { (*a, *b) } else { (*b, *a) };
        let u: f64 = rng.random();
        let beta_q = |beta: f64| {
            let alpha = 2.0 - beta.powf(-(eta + 1.0));
            if u <= 1.0 / alpha {
                (u * alpha).powf(e)
            } else {
                (1.0 / (2.0 - u * alpha)).powf(e)
            }
        };
        let span = y2 - y1;
        let lo_child = 0.5 * ((y1 + y2) - beta_q(1.0 + 2.0 * (y1 - bd.lo) / span) * span);
        let hi_child = 0.5 * ((y1 + y2) + beta_q(1.0 + 2.0 * (bd.hi - y2) / span) * span);
        let (lo_child, hi_child) = (clamp(lo_child, bd), clamp(hi_child, bd));
        if rng.random_bool(0.5) {
            (*a, *b) = (hi_child, lo_child);
        } else {
            (*a, *b) = (lo_child, hi_child);
        }
    }
}

/// Polynomial mutation (Deb & Goyal 1996, "A combined genetic adaptive search (GeneAS)
/// for engineering design", Comput. Sci. Inform. 26), bounded form (Deb & Deb 2014,
/// "Analysing mutation schemes for real-parameter genetic algorithms", IJAISC 4): each
/// variable `y ∈ [lo, hi]` mutates with probability `p`; with `δ1 = (y − lo)/(hi − lo)`,
/// `δ2 = (hi − y)/(hi − lo)`, `u ~ U[0, 1)`:
///
/// `δ_q = (2u + (1 − 2u)(1 − δ1)^{η+1})^{1/(η+1)} − 1` if `u < ½`, else
/// `δ_q = 1 − (2(1 − u) + 2(u − ½)(1 − δ2)^{η+1})^{1/(η+1)}`,
///
/// `y ← clamp(y + δ_q (hi − lo))`. Draws per variable: the `p` test, then `u`.
pub(crate) fn polynomial_mutation(
    x: &mut [f64],
    bounds: &[Interval],
    p: f64,
    eta: f64,
    rng: &mut impl Rng,
) {
    let e = 1.0 / (eta + 1.0);
    for (y, bd) in x.iter_mut().zip(bounds) {
        if !rng.random_bool(p) {
            continue;
        }
        let w = bd.hi - bd.lo;
        let u: f64 = rng.random();
        let dq = if u < 0.5 {
            let xy = 1.0 - (*y - bd.lo) / w;
            (2.0 * u + (1.0 - 2.0 * u) * xy.powf(eta + 1.0)).powf(e) - 1.0
        } else {
            let xy = 1.0 - (bd.hi - *y) / w;
            1.0 - (2.0 * (1.0 - u) + 2.0 * (u - 0.5) * xy.powf(eta + 1.0)).powf(e)
        };
        *y = clamp(*y + dq * w, bd);
    }
}

fn clamp(v: f64, b: &Interval) -> f64 {
    v.clamp(b.lo, b.hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    /// SBX keeps the parents' mean in every crossed variable that is not clamped
    /// (c1 + c2 = y1 + y2 exactly when β_q is the same for both, i.e. far from the
    /// bounds), keeps children in bounds, and spreads them less for larger η.
    #[test]
    fn sbx_properties() {
        let b = [Interval::new(-100.0, 100.0).unwrap(); 1];
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        let spread = |eta: f64, rng: &mut ChaCha8Rng| {
            let mut s = 0.0;
            for _ in 0..20_000 {
                let (mut a, mut c) = ([0.0], [1.0]);
                sbx(&mut a, &mut c, &b, eta, rng);
                // Far from the bounds (β = 201 and 199) and for η = 20, both
                // α = 2 − β^{−21} round to 2, so both children use the same β_q and
                // keep the parents' mean to rounding (unless clamped).
                let clamped = a[0].abs() == 100.0 || c[0].abs() == 100.0;
                assert!(eta < 20.0 || clamped || (a[0] + c[0] - 1.0).abs() < 1e-9);
                s += (a[0] - c[0]).abs();
            }
            s / 20_000.0
        };
        let (wide, narrow) = (spread(2.0, &mut rng), spread(20.0, &mut rng));
        // Half the variables are not crossed (spread 1); crossed ones have
        // E|β_q| = 1 + ... > 1 for small η and → 1 for large η.
        assert!(wide > narrow && narrow > 0.9, "{wide} {narrow}");
        let bt = [Interval::new(0.0, 1.0).unwrap(); 8];
        for _ in 0..2000 {
            let (mut a, mut c) = ([0.01; 8], [0.99; 8]);
            sbx(&mut a, &mut c, &bt, 1.0, &mut rng);
            assert!(a.iter().chain(&c).all(|v| (0.0..=1.0).contains(v)));
        }
    }

    /// Mutation keeps values in bounds, changes each variable with probability p, and
    /// its perturbation has median 0 at the middle of the range.
    #[test]
    fn mutation_properties() {
        let b = [Interval::new(-1.0, 1.0).unwrap(); 10];
        let mut rng = ChaCha8Rng::seed_from_u64(2);
        let (mut changed, mut up) = (0, 0);
        for _ in 0..10_000 {
            let mut x = [0.0; 10];
            polynomial_mutation(&mut x, &b, 0.1, 20.0, &mut rng);
            assert!(x.iter().all(|v| (-1.0..=1.0).contains(v)));
            changed += x.iter().filter(|&&v| v != 0.0).count();
            up += x.iter().filter(|&&v| v > 0.0).count();
        }
        // 100 000 trials of probability 0.1: 10 000 ± 95 (σ); 5σ band.
        assert!((changed as i64 - 10_000).abs() < 475, "{changed}");
        assert!((up as f64 / changed as f64 - 0.5).abs() < 0.03);
        // At a bound the perturbation never leaves the range.
        let mut x = [1.0; 10];
        polynomial_mutation(&mut x, &b, 1.0, 20.0, &mut rng);
        assert!(x.iter().all(|v| (-1.0..=1.0).contains(v)));
    }
}
