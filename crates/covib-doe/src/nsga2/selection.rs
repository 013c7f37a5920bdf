//! Binary tournament by the crowded-comparison operator (Deb et al. 2002, NSGA-II,
//! §III-C) and the elitist survival of the best `N` of parents and offspring.

use super::crowding::crowding_distance;
use super::dominance::non_dominated_fronts;
use rand::Rng;

/// Non-domination rank (0 = best front) and crowding distance of every design.
#[derive(Debug, Clone, Default)]
pub(crate) struct Ranking {
    pub rank: Vec<usize>,
    pub crowding: Vec<f64>,
}

impl Ranking {
    /// Ranks and crowding distances of `n` designs (objectives `f`, `n × m`; violations
    /// `cv`), returning the fronts too.
    pub(crate) fn of(f: &[f64], cv: &[f64], m: usize) -> (Self, Vec<Vec<usize>>) {
        let n = cv.len();
        let fronts = non_dominated_fronts(f, cv, m);
        let mut r = Self {
            rank: vec![0; n],
            crowding: vec![0.0; n],
        };
        for (k, front) in fronts.iter().enumerate() {
            for &i in front {
                r.rank[i] = k;
            }
            crowding_distance(front, f, m, &mut r.crowding);
        }
        (r, fronts)
    }

    /// The crowded-comparison operator `a ≺_n b`: a lower rank, or the same rank and
    /// a larger crowding distance.
    fn better(&self, a: usize, b: usize) -> Option<bool> {
        match self.rank[a].cmp(&self.rank[b]) {
            std::cmp::Ordering::Less => Some(true),
            std::cmp::Ordering::Greater => Some(false),
            std::cmp::Ordering::Equal => match self.crowding[a].partial_cmp(&self.crowding[b]) {
                Some(std::cmp::Ordering::Greater) => Some(true),
                Some(std::cmp::Ordering::Less) => Some(false),
                _ => None,
            },
        }
    }

    /// Binary tournament: two distinct designs drawn uniformly, the winner by `≺_n`, a
    /// tie by a fair coin. Draws: the two indices, then the coin if needed.
    pub(crate) fn tournament(&self, rng: &mut impl Rng) -> usize {
        let n = self.rank.len();
        let a = rng.random_range(0..n);
        let mut b = rng.random_range(0..n - 1);
        if b >= a {
            b += 1;
        }
        match self.better(a, b) {
            Some(true) => a,
            Some(false) => b,
            None => {
                if rng.random_bool(0.5) {
                    a
                } else {
                    b
                }
            }
        }
    }
}

/// Indices of the `keep` designs that survive (§III-C): whole fronts in order while they
/// fit, then the members of the first front that does not fit by decreasing crowding
/// distance (ties by index). Returned in that order.
pub(crate) fn survivors(fronts: &[Vec<usize>], ranking: &Ranking, keep: usize) -> Vec<usize> {
    let mut out = Vec::with_capacity(keep);
    for front in fronts {
        if out.len() + front.len() <= keep {
            out.extend_from_slice(front);
            continue;
        }
        let mut last = front.clone();
        last.sort_by(|&a, &b| {
            ranking.crowding[b]
                .total_cmp(&ranking.crowding[a])
                .then(a.cmp(&b))
        });
        last.truncate(keep - out.len());
        out.extend(last);
        break;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn survivors_fill_by_front_then_crowding() {
        // Front 0: (0,3) (1,1) (3,0) — crowding ∞, 2, ∞. Front 1: (2,4) (4,2) (3,3):
        // boundaries (2,4), (4,2) ∞, (3,3) 2. Keep 5: front 0 and the two boundaries.
        let f = [0.0, 3.0, 1.0, 1.0, 3.0, 0.0, 2.0, 4.0, 4.0, 2.0, 3.0, 3.0];
        let cv = [0.0; 6];
        let (r, fronts) = Ranking::of(&f, &cv, 2);
        assert_eq!(fronts, vec![vec![0, 1, 2], vec![3, 4, 5]]);
        assert_eq!(survivors(&fronts, &r, 5), vec![0, 1, 2, 3, 4]);
        assert_eq!(survivors(&fronts, &r, 3), vec![0, 1, 2]);
        assert_eq!(survivors(&fronts, &r, 2), vec![0, 2]);
    }

    /// The best design (rank 0, alone in its front) wins every tournament it enters:
    /// it enters a fraction 2/n of them.
    #[test]
    fn tournament_prefers_lower_rank() {
        let f = [0.0, 0.0, 1.0, 1.0, 2.0, 2.0, 3.0, 3.0];
        let (r, _) = Ranking::of(&f, &[0.0; 4], 2);
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut wins = [0usize; 4];
        for _ in 0..12_000 {
            wins[r.tournament(&mut rng)] += 1;
        }
        // P(win) for rank k of 4 chained designs: (3 − k)/6 → 1/2, 1/3, 1/6, 0.
        assert!((wins[0] as f64 / 12_000.0 - 0.5).abs() < 0.02, "{wins:?}");
        assert!(
            (wins[1] as f64 / 12_000.0 - 1.0 / 3.0).abs() < 0.02,
            "{wins:?}"
        );
        assert_eq!(wins[3], 0);
    }
}
