//! Crowding distance (Deb et al. 2002, NSGA-II, §III-B).

/// Crowding distance of the members of one front into `dist` (indexed by design):
/// for each objective the front is sorted by that objective (ties by index), the two
/// boundary members get `+∞` and every interior member adds
/// `(f_m(next) − f_m(previous)) / (f_m^max − f_m^min)`. An objective on which the whole
/// front is equal adds nothing (the formula's 0/0), boundaries included. A front of one
/// or two members is all boundary (`+∞`), as in Deb's reference implementation.
pub(crate) fn crowding_distance(front: &[usize], f: &[f64], m: usize, dist: &mut [f64]) {
    let edge = if front.len() <= 2 { f64::INFINITY } else { 0.0 };
    for &i in front {
        dist[i] = edge;
    }
    if front.len() <= 2 {
        return;
    }
    let mut order = front.to_vec();
    for k in 0..m {
        let val = |i: usize| f[i * m + k];
        order.sort_by(|&a, &b| val(a).total_cmp(&val(b)).then(a.cmp(&b)));
        let (lo, hi) = (val(order[0]), val(order[order.len() - 1]));
        let range = hi - lo;
        if range <= 0.0 {
            continue; // objectives are finite, so the range is not NaN
        }
        dist[order[0]] = f64::INFINITY;
        dist[order[order.len() - 1]] = f64::INFINITY;
        for w in order.windows(3) {
            dist[w[1]] += (val(w[2]) - val(w[0])) / range;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crowding_by_hand() {
        // Front (0,4) (1,2) (3,1) (4,0): ranges 4 and 4.
        // (1,2): (3 − 0)/4 + (4 − 1)/4 = 1.5; (3,1): (4 − 1)/4 + (2 − 0)/4 = 1.25.
        let f = [3.0, 1.0, 0.0, 4.0, 4.0, 0.0, 1.0, 2.0];
        let mut d = vec![-1.0; 4];
        crowding_distance(&[0, 1, 2, 3], &f, 2, &mut d);
        assert_eq!(d, vec![1.25, f64::INFINITY, f64::INFINITY, 1.5]);
        // Two members: both boundaries. One member: boundary.
        crowding_distance(&[0, 3], &f, 2, &mut d);
        assert_eq!((d[0], d[3]), (f64::INFINITY, f64::INFINITY));
        crowding_distance(&[2], &f, 2, &mut d);
        assert_eq!(d[2], f64::INFINITY);
        // Three members equal in objective 1: only objective 0 counts.
        let g = [0.0, 5.0, 2.0, 5.0, 1.0, 5.0];
        let mut e = vec![-1.0; 3];
        crowding_distance(&[0, 1, 2], &g, 2, &mut e);
        assert_eq!(e, vec![f64::INFINITY, f64::INFINITY, 1.0]);
    }
}
