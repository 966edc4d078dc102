//! Non-dominated sorting of cost vectors (all objectives turned into costs to minimise).
//!
//! `a` dominates `b` when it is no worse in every objective and better in one. Rank 0 is the
//! non-dominated set (the Pareto front); rank k is the front once ranks below k are removed.
//! Points without costs, with a NaN cost, or with fewer or more costs than the first point
//! with costs get no rank.
//!
//! The points are sorted lexicographically once (identical vectors share one rank); a point
//! can then only be dominated by points before it, and "front k holds a point dominating p" is
//! true for every k below p's rank and false from it on (a dominating point of rank k is
//! itself dominated by one of rank k - 1), so each point's rank is a binary search over the
//! fronts (Zhang et al. 2015, ENS-BS). What one step of the search costs:
//!
//! | objectives | the test "front k dominates p" | total |
//! |---|---|---|
//! | 1, 2 | the front's last point (Jensen 2003: its smallest second cost) | O(N log N) |
//! | 3 | a staircase of the front's (cost 2, cost 3) pairs in a B-tree | O(N log² N) |
//! | 4 or more | the front's points, last first (ENS-BS) | O(M N²) at worst, far less when fronts are many |

use std::collections::BTreeMap;
use std::ops::Bound;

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

/// The rank of every point (None for points without costs; see the module doc).
///
/// ```
/// use workspace_sweep::explore::pareto::ranks;
/// let p = |a: f64, b: f64| Some(vec![a, b]);
/// let r = ranks(&[p(1.0, 5.0), p(2.0, 2.0), p(3.0, 3.0), None, p(2.0, 2.0)]);
/// assert_eq!(r, vec![Some(0), Some(0), Some(1), None, Some(0)]);
/// ```
pub fn ranks(points: &[Option<Vec<f64>>]) -> Vec<Option<usize>> {
    let m = points.iter().flatten().next().map_or(0, Vec::len);
    let mut rank = vec![None; points.len()];
    // The ranked points' costs (-0 as +0, so that the sort's total order agrees with the
    // comparisons of `dominates`), each with its index, sorted lexicographically: up to three
    // costs inline (the sort moves them, reading memory in order), more in one flat array.
    let usable = |c: &&Vec<f64>| c.len() == m && !c.iter().any(|x| x.is_nan());
    let lex = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x.total_cmp(y)).find(|o| o.is_ne());
    let mut fronts = Fronts::new(m);
    if m <= 3 {
        let mut keyed: Vec<([f64; 3], usize)> = Vec::new();
        for (i, c) in points.iter().enumerate() {
            if let Some(c) = c.as_ref().filter(usable) {
                let mut k = [0.0; 3];
                k.iter_mut().zip(c).for_each(|(k, x)| *k = x + 0.0);
                keyed.push((k, i));
            }
        }
        keyed.sort_unstable_by(|a, b| lex(&a.0, &b.0).unwrap_or(a.1.cmp(&b.1)));
        let mut start = 0;
        while start < keyed.len() {
            // A run of identical vectors: one rank for all.
            let p = keyed[start].0;
            let end = start + keyed[start..].iter().take_while(|k| k.0 == p).count();
            let r = fronts.insert(&p[..m.max(1)], 0, &[]);
            keyed[start..end].iter().for_each(|k| rank[k.1] = Some(r));
            start = end;
        }
        return rank;
    }
    let ranked: Vec<usize> =
        (0..points.len()).filter(|&i| points[i].as_ref().is_some_and(|c| usable(&c))).collect();
    let mut costs = Vec::with_capacity(ranked.len() * m);
    for &i in &ranked {
        costs.extend(points[i].iter().flatten().map(|x| x + 0.0));
    }
    let at = |k: usize| &costs[k * m..(k + 1) * m];
    let mut order: Vec<usize> = (0..ranked.len()).collect();
    order.sort_unstable_by(|&a, &b| lex(at(a), at(b)).unwrap_or(a.cmp(&b)));
    let mut start = 0;
    while start < order.len() {
        let p = at(order[start]);
        let end = start + order[start..].iter().take_while(|&&k| at(k) == p).count();
        let r = fronts.insert(p, order[start], &costs);
        for &k in &order[start..end] {
            rank[ranked[k]] = Some(r);
        }
        start = end;
    }
    rank
}

/// The fronts built so far, each in the form its test needs.
enum Fronts {
    /// One or two objectives: each front's last point.
    Last(Vec<[f64; 2]>),
    /// Three objectives: each front's staircase, the (cost 2, cost 3) pairs no other pair of
    /// the front is at most in both, keyed by cost 2 (increasing; cost 3 then decreases).
    Staircase(Vec<BTreeMap<u64, f64>>),
    /// More: each front's points (indices into the flat costs).
    Members(usize, Vec<Vec<usize>>),
}

/// A key of the B-tree whose order is the numeric order of non-NaN floats.
fn key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 { !b } else { b | 1 << 63 }
}

impl Fronts {
    fn new(m: usize) -> Self {
        match m {
            0..=2 => Fronts::Last(Vec::new()),
            3 => Fronts::Staircase(Vec::new()),
            _ => Fronts::Members(m, Vec::new()),
        }
    }

    /// Places `p` (point `k` of the flat `costs`), which follows every point already placed in
    /// the lexicographic order and differs from all of them, into its front; returns the rank.
    fn insert(&mut self, p: &[f64], k: usize, costs: &[f64]) -> usize {
        // Every placed point is at most p in the first cost and differs from p: it dominates p
        // exactly when it is at most p in the others.
        match self {
            Fronts::Last(last) => {
                let two = [p[0], p.get(1).copied().unwrap_or(0.0)];
                let r = last.partition_point(|q| q[1] <= two[1]);
                if r == last.len() {
                    last.push(two);
                } else {
                    last[r] = two;
                }
                r
            }
            Fronts::Staircase(fronts) => {
                let (b, c) = (p[1], p[2]);
                let dominated =
                    |s: &BTreeMap<u64, f64>| s.range(..=key(b)).next_back().is_some_and(|(_, &z)| z <= c);
                let r = fronts.partition_point(dominated);
                if r == fronts.len() {
                    fronts.push(BTreeMap::new());
                }
                let s = &mut fronts[r];
                let gone: Vec<u64> = s
                    .range((Bound::Excluded(key(b)), Bound::Unbounded))
                    .take_while(|(_, z)| **z >= c)
                    .map(|(q, _)| *q)
                    .collect();
                gone.iter().for_each(|q| {
                    s.remove(q);
                });
                s.insert(key(b), c);
                r
            }
            Fronts::Members(m, fronts) => {
                let m = *m;
                let below = |q: usize| costs[q * m + 1..(q + 1) * m].iter().zip(&p[1..]).all(|(x, y)| x <= y);
                let r = fronts.partition_point(|f| f.iter().rev().any(|&q| below(q)));
                if r == fronts.len() {
                    fronts.push(Vec::new());
                }
                fronts[r].push(k);
                r
            }
        }
    }
}

/// Indices of the non-dominated points, in index order.
pub fn front(points: &[Option<Vec<f64>>]) -> Vec<usize> {
    ranks(points).iter().enumerate().filter(|(_, r)| **r == Some(0)).map(|(i, _)| i).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Deb et al.'s fast non-dominated sort (O(M N²)), the definition the fast sort must meet.
    fn reference(points: &[Option<Vec<f64>>]) -> Vec<Option<usize>> {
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
        let mut current: Vec<usize> =
            (0..n).filter(|&i| points[i].is_some() && dominated_by[i] == 0).collect();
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
            current = next;
            r += 1;
        }
        rank
    }

    #[test]
    fn fronts_of_a_small_set() {
        let p = |a: f64, b: f64| Some(vec![a, b]);
        let pts = vec![p(1.0, 5.0), p(2.0, 2.0), p(3.0, 3.0), None, p(5.0, 1.0), p(2.0, 2.0), p(4.0, 4.0)];
        assert_eq!(front(&pts), vec![0, 1, 4, 5]);
        assert_eq!(ranks(&pts), vec![Some(0), Some(0), Some(1), None, Some(0), Some(0), Some(2)]);
    }

    #[test]
    fn nan_and_odd_lengths_get_no_rank_and_signed_zeros_are_equal() {
        let pts =
            vec![Some(vec![0.0, 1.0]), Some(vec![f64::NAN, 0.0]), Some(vec![1.0]), Some(vec![-0.0, 1.0])];
        assert_eq!(ranks(&pts), vec![Some(0), None, None, Some(0)]);
        let inf = vec![Some(vec![f64::INFINITY, 0.0]), Some(vec![f64::NEG_INFINITY, f64::INFINITY])];
        assert_eq!(ranks(&inf), reference(&inf));
        assert!(ranks(&[]).is_empty());
    }

    fn points(m: usize, raw: &[(u8, u8, u8, u8, bool)]) -> Vec<Option<Vec<f64>>> {
        raw.iter()
            .map(|&(a, b, c, d, some)| {
                some.then(|| [a, b, c, d][..m].iter().map(|&x| f64::from(x % 7)).collect())
            })
            .collect()
    }

    proptest! {
        #[test]
        fn every_rank_is_the_reference_rank(m in 1usize..=5, raw in proptest::collection::vec(any::<(u8, u8, u8, u8, bool)>(), 0..80)) {
            // Costs among 0..7, so that ties in every objective and identical points are common.
            let mut pts = points(m.min(4), &raw);
            if m == 5 {
                pts.iter_mut().flatten().for_each(|c| c.push(c[0] - c[1]));
            }
            prop_assert_eq!(ranks(&pts), reference(&pts));
        }
    }
}
