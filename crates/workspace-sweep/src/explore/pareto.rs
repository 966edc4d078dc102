//! Non-dominated sorting of cost vectors (all objectives turned into costs to minimise).
//!
//! `a` dominates `b` when it is no worse in every objective and better in one. Rank 0 is the
//! non-dominated set (the Pareto front); rank k is the front once ranks below k are removed
//! (Deb et al.'s fast non-dominated sort, O(M N²)). Points without costs get no rank.

/// Whether `a` dominates `b` (both costs, same length).
///
/// ```
/// use workspace_sweep::explore::pareto::dominates;
/// assert!(dominates(&[1.0, 2.0], &[1.0, 3.0]));
/// assert!(!dominates(&[1.0, 2.0], &[1.0, 2.0]) && !dominates(&[0.0, 3.0], &[1.0, 2.0]));
/// ```
pub fn dominates(a: &[f64], b: &[f64]) -> bool {
    let mut better = false;
    for (x, y) in a.iter().zip(b) {
        if x > y {
            return false;
        }
        better |= x < y;
    }
    better
}

/// The rank of every point (None for points without costs).
pub fn ranks(points: &[Option<Vec<f64>>]) -> Vec<Option<usize>> {
    let n = points.len();
    let mut dominated_by = vec![0usize; n];
    let mut dominating: Vec<Vec<usize>> = vec![Vec::new(); n];
    for i in 0..n {
        let Some(a) = &points[i] else { continue };
        for j in i + 1..n {
            let Some(b) = &points[j] else { continue };
            if dominates(a, b) {
                dominating[i].push(j);
                dominated_by[j] += 1;
            } else if dominates(b, a) {
                dominating[j].push(i);
                dominated_by[i] += 1;
            }
        }
    }
    let mut rank = vec![None; n];
    let mut current: Vec<usize> = (0..n).filter(|&i| points[i].is_some() && dominated_by[i] == 0).collect();
    let mut r = 0;
    while !current.is_empty() {
        let mut next = Vec::new();
        for &i in &current {
            rank[i] = Some(r);
            for &j in &dominating[i] {
                dominated_by[j] -= 1;
                if dominated_by[j] == 0 {
                    next.push(j);
                }
            }
        }
        next.sort_unstable();
        current = next;
        r += 1;
    }
    rank
}

/// Indices of the non-dominated points, in index order.
pub fn front(points: &[Option<Vec<f64>>]) -> Vec<usize> {
    ranks(points).iter().enumerate().filter(|(_, r)| **r == Some(0)).map(|(i, _)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn fronts_of_a_small_set() {
        let p = |a: f64, b: f64| Some(vec![a, b]);
        let pts = vec![p(1.0, 5.0), p(2.0, 2.0), p(3.0, 3.0), None, p(5.0, 1.0), p(2.0, 2.0), p(4.0, 4.0)];
        assert_eq!(front(&pts), vec![0, 1, 4, 5]);
        assert_eq!(ranks(&pts), vec![Some(0), Some(0), Some(1), None, Some(0), Some(0), Some(2)]);
    }

    proptest! {
        #[test]
        fn no_front_point_is_dominated(raw in proptest::collection::vec((0.0f64..10.0, 0.0f64..10.0, 0.0f64..1.0), 1..60)) {
            let pts: Vec<Option<Vec<f64>>> = raw.iter().map(|&(a, b, _)| Some(vec![a.round(), b.round()])).collect();
            let f = front(&pts);
            let r = ranks(&pts);
            for i in 0..pts.len() {
                let dominated = (0..pts.len()).any(|j| dominates(pts[j].as_ref().unwrap(), pts[i].as_ref().unwrap()));
                prop_assert_eq!(f.contains(&i), !dominated);
                // Every point of rank k > 0 is dominated by one of rank k - 1.
                if let Some(k) = r[i].filter(|&k| k > 0) {
                    prop_assert!((0..pts.len()).any(|j| r[j] == Some(k - 1) && dominates(pts[j].as_ref().unwrap(), pts[i].as_ref().unwrap())));
                }
            }
        }
    }
}
