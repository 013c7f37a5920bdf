//! Constrained domination and the fast non-dominated sort (Deb, Pratap, Agarwal &
//! Meyarivan 2002, "A fast and elitist multiobjective genetic algorithm: NSGA-II", IEEE
//! Trans. Evol. Comput. 6(2), §III-A and §VI).

/// Whether `a` constrained-dominates `b` (§VI, Definition 1): `a` is feasible and `b`
/// is not; or both are infeasible and `a` has the smaller overall violation; or both
/// are feasible and `a` Pareto-dominates `b` (no objective worse, one better; all
/// objectives minimized). `cv` is the overall violation `Σ_k max(0, g_k)`, zero exactly
/// for a feasible design.
pub(crate) fn constrained_dominates(fa: &[f64], cva: f64, fb: &[f64], cvb: f64) -> bool {
    match (cva == 0.0, cvb == 0.0) {
        (true, false) => true,
        (false, true) => false,
        (false, false) => cva < cvb,
        (true, true) => {
            let mut better = false;
            for (a, b) in fa.iter().zip(fb) {
                if a > b {
                    return false;
                }
                better |= a < b;
            }
            better
        }
    }
}

/// The fronts of `n` designs (objectives `f`, row-major `n × m`; violations `cv`) by
/// the fast non-dominated sort of §III-A, under constrained domination: front 0 holds
/// the designs nobody dominates, front `k + 1` those dominated only by designs of
/// fronts `≤ k`. Members of each front in increasing index order; `O(m n²)`.
pub(crate) fn non_dominated_fronts(f: &[f64], cv: &[f64], m: usize) -> Vec<Vec<usize>> {
    let n = cv.len();
    let row = |i: usize| &f[i * m..(i + 1) * m];
    // dominated[p]: the designs p dominates (S_p); count[q]: how many dominate q (n_q).
    let mut dominated: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut count = vec![0usize; n];
    for p in 0..n {
        for q in p + 1..n {
            if constrained_dominates(row(p), cv[p], row(q), cv[q]) {
                dominated[p].push(q);
                count[q] += 1;
            } else if constrained_dominates(row(q), cv[q], row(p), cv[p]) {
                dominated[q].push(p);
                count[p] += 1;
            }
        }
    }
    let mut fronts = Vec::new();
    let mut current: Vec<usize> = (0..n).filter(|&p| count[p] == 0).collect();
    while !current.is_empty() {
        let mut next = Vec::new();
        for &p in &current {
            for &q in &dominated[p] {
                count[q] -= 1;
                if count[q] == 0 {
                    next.push(q);
                }
            }
        }
        next.sort_unstable();
        fronts.push(std::mem::replace(&mut current, next));
    }
    fronts
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn domination_rules() {
        // Both feasible: Pareto domination.
        assert!(constrained_dominates(&[1.0, 2.0], 0.0, &[1.0, 3.0], 0.0));
        assert!(!constrained_dominates(&[1.0, 2.0], 0.0, &[1.0, 2.0], 0.0));
        assert!(!constrained_dominates(&[1.0, 4.0], 0.0, &[2.0, 3.0], 0.0));
        // Feasible beats infeasible whatever the objectives.
        assert!(constrained_dominates(&[9.0, 9.0], 0.0, &[0.0, 0.0], 0.1));
        assert!(!constrained_dominates(&[0.0, 0.0], 0.1, &[9.0, 9.0], 0.0));
        // Both infeasible: smaller violation.
        assert!(constrained_dominates(&[9.0, 9.0], 0.1, &[0.0, 0.0], 0.2));
        assert!(!constrained_dominates(&[0.0, 0.0], 0.2, &[0.0, 0.0], 0.2));
    }

    #[test]
    fn fronts_by_hand() {
        // (1,4) (2,2) (4,1) are mutually non-dominated; (3,3) is dominated by (2,2);
        // (4,4) by (3,3) too; the infeasible (0,0) comes after every feasible design.
        let f = [1.0, 4.0, 3.0, 3.0, 2.0, 2.0, 4.0, 4.0, 4.0, 1.0, 0.0, 0.0];
        let cv = [0.0, 0.0, 0.0, 0.0, 0.0, 1.0];
        let fronts = non_dominated_fronts(&f, &cv, 2);
        assert_eq!(fronts, vec![vec![0, 2, 4], vec![1], vec![3], vec![5]]);
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]
        /// The fronts partition the designs; nobody is dominated by a member of its own
        /// or a later front; everyone after front 0 is dominated by a member of the
        /// front just before (the definition, checked directly).
        #[test]
        fn fronts_are_the_definition(
            pts in proptest::collection::vec((0u8..5, 0u8..5, 0u8..3), 1..40)
        ) {
            let f: Vec<f64> = pts.iter().flat_map(|p| [f64::from(p.0), f64::from(p.1)]).collect();
            let cv: Vec<f64> = pts.iter().map(|p| if p.2 == 0 { 0.0 } else { f64::from(p.2) }).collect();
            let fronts = non_dominated_fronts(&f, &cv, 2);
            let mut rank = vec![usize::MAX; cv.len()];
            for (k, fr) in fronts.iter().enumerate() {
                for &i in fr {
                    prop_assert_eq!(rank[i], usize::MAX);
                    rank[i] = k;
                }
            }
            prop_assert!(rank.iter().all(|&r| r != usize::MAX));
            let dom = |a: usize, b: usize| {
                constrained_dominates(&f[2 * a..2 * a + 2], cv[a], &f[2 * b..2 * b + 2], cv[b])
            };
            for a in 0..cv.len() {
                for b in 0..cv.len() {
                    if dom(a, b) {
                        prop_assert!(rank[a] < rank[b]);
                    }
                }
                if rank[a] > 0 {
                    prop_assert!(fronts[rank[a] - 1].iter().any(|&b| dom(b, a)));
                }
            }
        }
    }
}
