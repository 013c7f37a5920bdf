//! The split of a square matrix into exactly decoupled subsystems: the connected components
//! of the graph whose vertices are the states and whose edges are the nonzero off-diagonal
//! entries (either direction), by union-find. After reordering the states component by
//! component the matrix is block diagonal; so are its Lyapunov solution `H` (each block
//! solving its own equation) and its real Schur form, and `‖H‖₂` is the largest of the
//! blocks' norms.

/// Root of `i` in the union-find forest `parent`, halving the path on the way.
fn find(parent: &mut [usize], mut i: usize) -> usize {
    while parent[i] != i {
        parent[i] = parent[parent[i]];
        i = parent[i];
    }
    i
}

/// The components of the last [`Components::split`], reusable (no allocation once grown).
#[derive(Debug, Clone, Default)]
pub(crate) struct Components {
    /// Union-find parents over the positions of the index set.
    parent: Vec<usize>,
    /// Members of the components (indices into the source matrix), component after
    /// component.
    order: Vec<usize>,
    /// Start of each component in `order`, and the end of the last.
    bounds: Vec<usize>,
}

impl Components {
    /// Splits the index set `idx` into the connected components of the zero pattern of the
    /// principal submatrix of the column-major `src` (leading dimension `ld`) on `idx`:
    /// states `i`, `j` are joined when `D[i, j] ≠ 0` or `D[j, i] ≠ 0`. Members are in
    /// ascending position within a component, components ordered by their first member.
    pub(crate) fn split(&mut self, src: &[f64], ld: usize, idx: &[usize]) {
        let n = idx.len();
        let parent = &mut self.parent;
        parent.clear();
        parent.extend(0..n);
        // the number of components so far: once it is one, no entry can split anything
        let mut count = n;
        'scan: for (jj, &j) in idx.iter().enumerate() {
            for (ii, &i) in idx.iter().enumerate().skip(jj + 1) {
                if src[j * ld + i] != 0.0 || src[i * ld + j] != 0.0 {
                    let (a, b) = (find(parent, ii), find(parent, jj));
                    // the smaller position becomes the root: roots are first members
                    if a != b {
                        parent[a.max(b)] = a.min(b);
                        count -= 1;
                        if count == 1 {
                            break 'scan;
                        }
                    }
                }
            }
        }
        self.order.clear();
        self.bounds.clear();
        if count == 1 {
            // one component (every asymmetric design): the index set as it is
            self.order.extend_from_slice(idx);
            self.bounds.extend([0, n]);
            return;
        }
        // every position's root once (full compression: afterwards parent[ii] is the root)
        for ii in 0..n {
            let r = find(parent, ii);
            parent[ii] = r;
        }
        for root in 0..n {
            if parent[root] != root {
                continue;
            }
            self.bounds.push(self.order.len());
            for (ii, &i) in idx.iter().enumerate().skip(root) {
                if parent[ii] == root {
                    self.order.push(i);
                }
            }
        }
        self.bounds.push(self.order.len());
    }

    /// Number of components.
    pub(crate) fn len(&self) -> usize {
        self.bounds.len().saturating_sub(1)
    }

    /// Position of component `c`'s first member in the concatenation of all members.
    pub(crate) fn start(&self, c: usize) -> usize {
        self.bounds[c]
    }

    /// The members of component `c` (indices into the source matrix), ascending.
    pub(crate) fn members(&self, c: usize) -> &[usize] {
        &self.order[self.bounds[c]..self.bounds[c + 1]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    fn split(d: &DMatrix<f64>, idx: &[usize]) -> Vec<Vec<usize>> {
        let mut c = Components::default();
        c.split(d.as_slice(), d.nrows(), idx);
        (0..c.len()).map(|k| c.members(k).to_vec()).collect()
    }

    #[test]
    fn components_of_a_known_pattern() {
        // edges 0-3 (upper entry only), 3-5 (lower entry only), 1-4; 2 alone
        let mut d = DMatrix::<f64>::identity(6, 6) * -1.0;
        d[(0, 3)] = 2.0;
        d[(5, 3)] = -0.5;
        d[(1, 4)] = 1e-300;
        d[(4, 1)] = 3.0;
        let all: Vec<usize> = (0..6).collect();
        assert_eq!(split(&d, &all), vec![vec![0, 3, 5], vec![1, 4], vec![2]]);
        // a principal submatrix: the edge 3-5 is cut by leaving out 3
        assert_eq!(
            split(&d, &[0, 1, 2, 4, 5]),
            vec![vec![0], vec![1, 4], vec![2], vec![5]]
        );
        // a chain joins everything, whichever end the edges are listed from
        let mut chain = DMatrix::<f64>::zeros(5, 5);
        for i in 0..4 {
            chain[(i + 1, i)] = 1.0;
        }
        chain[(0, 4)] = 1.0;
        assert_eq!(split(&chain, &[4, 3, 2, 1, 0]), vec![vec![4, 3, 2, 1, 0]]);
        // a diagonal matrix: every state alone; an empty set: no component
        assert_eq!(split(&DMatrix::identity(3, 3), &[0, 1, 2]).len(), 3);
        assert!(split(&d, &[]).is_empty());
    }

    /// The members of all components are the index set, each once, and no nonzero entry
    /// joins two components (the matrix is block diagonal after the reordering).
    #[test]
    fn components_partition_the_states_and_leave_no_entry_between_them() {
        let mut state = 3u64;
        for n in 1..=24 {
            let d = DMatrix::from_fn(n, n, |_, _| {
                state = state
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                // about one entry in eight nonzero
                if state >> 61 == 0 { 1.0 } else { 0.0 }
            });
            let all: Vec<usize> = (0..n).collect();
            let comps = split(&d, &all);
            let mut seen: Vec<usize> = comps.iter().flatten().copied().collect();
            seen.sort_unstable();
            assert_eq!(seen, all);
            let label = |i: usize| comps.iter().position(|c| c.contains(&i)).unwrap();
            for j in 0..n {
                for i in 0..n {
                    if d[(i, j)] != 0.0 {
                        assert_eq!(label(i), label(j), "n = {n}: entry ({i}, {j})");
                    }
                }
            }
            // components are ordered by their first member, members ascending
            for c in &comps {
                assert!(c.windows(2).all(|w| w[0] < w[1]));
            }
            assert!(comps.windows(2).all(|w| w[0][0] < w[1][0]));
        }
    }
}
