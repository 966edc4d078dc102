//! The start configurations of the membership search: a table of joint samples with their end
//! points, inside the joint box and on its faces, edges and corners, and an exact k-nearest
//! query of the end points through a k-d tree.

use collision::EllipticCylinder;
use nalgebra::{SVector, Vector3};

use super::super::frames_clear;
use crate::chain::SerialChain;
use crate::sampling::{halton_joints_towards_limits_unchecked, halton_joints_unchecked};

/// Samples of the table strictly inside the joint box (Halton).
pub const TABLE_INTERIOR: usize = 4096;

/// Samples of the table drawn towards the limits
/// ([`crate::sampling::halton_joints_towards_limits`]: each joint on its lower limit in 10% of
/// them, on its upper limit in 10%, so every subset of joints at a limit is represented; the
/// workspace's boundary is the image of such configurations).
pub const TABLE_AT_LIMITS: usize = 12_288;

/// Most starts one query returns.
pub const MAX_STARTS: usize = 64;

/// One start: a configuration, its end point and whether its links clear the torso.
#[derive(Debug, Clone, Copy)]
struct Entry<const N: usize> {
    q: SVector<f64, N>,
    p: Vector3<f64>,
    clear: bool,
    /// Position in the sampling order (breaks ties while the tree is built).
    rank: usize,
}

/// The start table, its entries ordered as an implicit k-d tree of their end points: the
/// entries `lo..hi` of a node split at `mid = (lo + hi) / 2` on axis `depth % 3`, the lower half
/// before `mid`, the upper half after it.
#[derive(Debug, Clone)]
pub(crate) struct StartTable<const N: usize> {
    entries: Vec<Entry<N>>,
}

/// Nodes of at most this many entries are scanned.
const LEAF: usize = 8;

/// The nearest starts of a query, nearest first (ties by table order).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Nearest {
    len: usize,
    want: usize,
    found: [(f64, u32); MAX_STARTS],
}

impl Nearest {
    /// The table indices, nearest first.
    pub(crate) fn indices(&self) -> impl Iterator<Item = usize> + '_ {
        self.found[..self.len].iter().map(|&(_, k)| k as usize)
    }

    /// The squared distance a new entry must beat.
    #[inline]
    fn worst(&self) -> f64 {
        if self.len == self.want { self.found[self.want - 1].0 } else { f64::INFINITY }
    }

    /// Offers entry `k` at squared distance `d`; keeps the `want` nearest.
    #[inline]
    fn offer(&mut self, d: f64, k: u32) {
        let key = (d, k);
        let less = |a: &(f64, u32), b: &(f64, u32)| a.0 < b.0 || (a.0 == b.0 && a.1 < b.1);
        if self.len == self.want && !less(&key, &self.found[self.want - 1]) {
            return;
        }
        let mut i = if self.len < self.want { self.len } else { self.want - 1 };
        while i > 0 && less(&key, &self.found[i - 1]) {
            self.found[i] = self.found[i - 1];
            i -= 1;
        }
        self.found[i] = key;
        self.len = (self.len + 1).min(self.want);
    }
}

/// Orders `entries` as the implicit k-d tree (median splits, ties by the prior order).
fn build<const N: usize>(entries: &mut [Entry<N>], depth: usize) {
    if entries.len() <= LEAF {
        return;
    }
    let axis = depth % 3;
    let mid = entries.len() / 2;
    entries.select_nth_unstable_by(mid, |a, b| a.p[axis].total_cmp(&b.p[axis]).then(a.rank.cmp(&b.rank)));
    let (lower, upper) = entries.split_at_mut(mid);
    build(lower, depth + 1);
    build(&mut upper[1..], depth + 1);
}

impl<const N: usize> StartTable<N> {
    /// The table of `chain`: [`TABLE_INTERIOR`] interior samples and [`TABLE_AT_LIMITS`] samples
    /// towards the limits, each with whether it clears the torso `body` (all clear without one).
    pub(crate) fn new(chain: &SerialChain<N>, body: Option<&(EllipticCylinder, Vector3<f64>)>) -> Self {
        let limits = *chain.limits();
        let qs = (0..TABLE_INTERIOR as u64)
            .map(|k| halton_joints_unchecked(&limits, k))
            .chain((0..TABLE_AT_LIMITS as u64).map(|k| halton_joints_towards_limits_unchecked(&limits, k)));
        let mut entries: Vec<Entry<N>> = qs
            .enumerate()
            .map(|(rank, q)| {
                let origins = chain.origins_unchecked(&q);
                let p = origins.last().copied().unwrap_or_default();
                Entry { q, p, clear: body.is_none_or(|b| frames_clear(&origins, b)), rank }
            })
            .collect();
        build(&mut entries, 0);
        Self { entries }
    }

    /// Entry `k`'s configuration.
    pub(crate) fn joints(&self, k: usize) -> &SVector<f64, N> {
        &self.entries[k].q
    }

    /// The `want` (1 to [`MAX_STARTS`]) entries whose end points lie nearest `x`, only those
    /// clearing the torso if `clear_only`: an exact k-nearest search of the tree.
    pub(crate) fn nearest(&self, x: &Vector3<f64>, want: usize, clear_only: bool) -> Nearest {
        let mut out =
            Nearest { len: 0, want: want.clamp(1, MAX_STARTS), found: [(f64::INFINITY, 0); MAX_STARTS] };
        self.search(x, clear_only, 0, self.entries.len(), 0, &mut out);
        out
    }

    fn search(
        &self,
        x: &Vector3<f64>,
        clear_only: bool,
        lo: usize,
        hi: usize,
        depth: usize,
        out: &mut Nearest,
    ) {
        let mut offer = |k: usize| {
            let e = &self.entries[k];
            if !clear_only || e.clear {
                out.offer((e.p - x).norm_squared(), k as u32);
            }
        };
        if hi - lo <= LEAF {
            (lo..hi).for_each(offer);
            return;
        }
        let mid = lo + (hi - lo) / 2;
        offer(mid);
        let d = x[depth % 3] - self.entries[mid].p[depth % 3];
        let (near, far) = if d < 0.0 { ((lo, mid), (mid + 1, hi)) } else { ((mid + 1, hi), (lo, mid)) };
        self.search(x, clear_only, near.0, near.1, depth + 1, out);
        if d * d < out.worst() {
            self.search(x, clear_only, far.0, far.1, depth + 1, out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_tree_query_equals_a_linear_scan() {
        let (chain, torso) = crate::workspace::test_chain_and_torso();
        let table = StartTable::new(&chain, Some(&torso.cylinder().unwrap()));
        assert!(table.entries.iter().any(|e| e.clear) && table.entries.iter().any(|e| !e.clear));
        for i in 0..300u64 {
            let r = |b| crate::sampling::radical_inverse(i + 1, b).unwrap();
            let x = Vector3::new(1.4 * r(2) - 0.7, 1.4 * r(3) - 0.7, 1.4 * r(5) - 0.7);
            for (want, clear_only) in [(1, false), (7, true), (MAX_STARTS, false), (MAX_STARTS, true)] {
                let mut all: Vec<(f64, usize)> = (0..table.entries.len())
                    .filter(|&k| !clear_only || table.entries[k].clear)
                    .map(|k| ((table.entries[k].p - x).norm_squared(), k))
                    .collect();
                all.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
                let got: Vec<usize> = table.nearest(&x, want, clear_only).indices().collect();
                let expected: Vec<usize> = all[..want].iter().map(|&(_, k)| k).collect();
                assert_eq!(got, expected, "{x:?} {want} {clear_only}");
            }
        }
    }
}
