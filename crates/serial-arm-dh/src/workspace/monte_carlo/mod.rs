//! An independent check of the voxel volume: Monte-Carlo membership through the inverse
//! kinematics, with the miss rate measured against the number of starts.
//!
//! Each Halton point of the bounding box is tried from its `k` nearest starts of a table of
//! joint samples inside the joint box and on its faces, edges and corners ([`starts`]),
//! by a bounded search that can rest joints on their limits ([`membership::reach`]). A
//! point found is certified (its residual is evaluated); a point no start finds counts as
//! outside, so the estimate can only err low. Which start first found each point is recorded,
//! so one survey gives the estimate for every `k` up to its largest: a point is *missed at k*
//! when its first `k` starts fail and a later one finds it.

use nalgebra::{SVector, Vector3};
use workspace_sweep::sweep::{Reduce, reduce};

use super::{BoundingBox, Torso, frames_clear};
use membership::reach;
use starts::{MAX_STARTS, StartTable};

pub(super) mod membership;
pub(super) mod starts;
use crate::chain::SerialChain;
use crate::error::Result;
use crate::sampling::radical_inverse_unchecked;

/// Most Monte-Carlo points of one estimate.
pub const MAX_POINTS: usize = 1 << 24;

/// The starts [`monte_carlo_volume`] gives each point.
pub const DEFAULT_STARTS: usize = 32;

/// For each point, the rank of the first start that found it (`MAX_STARTS` for none): a
/// histogram over ranks, without and with the torso.
#[derive(Debug, Clone, PartialEq)]
struct FirstHits {
    free: [u64; MAX_STARTS + 1],
    torso: [u64; MAX_STARTS + 1],
}

impl Reduce<(usize, usize)> for FirstHits {
    fn add(&mut self, _index: usize, &(free, torso): &(usize, usize)) {
        self.free[free] += 1;
        self.torso[torso] += 1;
    }
    fn merge(&mut self, later: Self) {
        for k in 0..=MAX_STARTS {
            self.free[k] += later.free[k];
            self.torso[k] += later.torso[k];
        }
    }
}

/// The outcome of a membership survey: for every number of starts `k` up to
/// [`MembershipSurvey::starts`], how many points were found without and with the torso.
#[derive(Debug, Clone, PartialEq)]
pub struct MembershipSurvey {
    box_volume_m3: f64,
    points: usize,
    starts: usize,
    hits: FirstHits,
    with_torso: bool,
}

impl MembershipSurvey {
    /// Points surveyed.
    pub fn points(&self) -> usize {
        self.points
    }

    /// The largest number of starts tried.
    pub fn starts(&self) -> usize {
        self.starts
    }

    /// Volume of the bounding box (m^3).
    pub fn box_volume_m3(&self) -> f64 {
        self.box_volume_m3
    }

    /// Points found by their first `k` starts (`k` capped at [`MembershipSurvey::starts`]),
    /// without the torso, and with it (`None` when surveyed without one).
    pub fn found(&self, k: usize) -> (usize, Option<usize>) {
        let k = k.min(self.starts);
        let sum = |h: &[u64]| h[..k].iter().sum::<u64>() as usize;
        (sum(&self.hits.free), self.with_torso.then(|| sum(&self.hits.torso)))
    }

    /// The volume found by `k` starts and its standard error `sqrt(p (1 - p) / n)` times the box
    /// volume (the i.i.d. binomial error; for Halton points it is an upper estimate), without
    /// and with the torso.
    pub fn volume(&self, k: usize) -> ((f64, f64), Option<(f64, f64)>) {
        let (free, torso) = self.found(k);
        let est = |n: usize| {
            let p = n as f64 / self.points as f64;
            (p * self.box_volume_m3, (p * (1.0 - p) / self.points as f64).sqrt() * self.box_volume_m3)
        };
        (est(free), torso.map(est))
    }

    /// The share of the points found by all starts that the first `k` miss, without and with
    /// the torso (0 when none was found).
    pub fn missed_fraction(&self, k: usize) -> (f64, Option<f64>) {
        let (all, all_t) = self.found(self.starts);
        let (some, some_t) = self.found(k);
        let share = |a: usize, s: usize| if a == 0 { 0.0 } else { (a - s) as f64 / a as f64 };
        (share(all, some), all_t.zip(some_t).map(|(a, s)| share(a, s)))
    }
}

/// Point `i` of the survey: Halton (bases 2, 3, 5) in the box.
fn survey_point(bbox: &BoundingBox, i: usize) -> Vector3<f64> {
    let r = |b| radical_inverse_unchecked(i as u64 + 1, b);
    let e = bbox.extent();
    bbox.min + Vector3::new(e.x * r(2), e.y * r(3), e.z * r(5))
}

/// Monte-Carlo membership of `points` Halton points of `bbox`, each tried from up to `starts`
/// (1 to 64) starts, with tolerance `tol_m` on the end point; with a `torso`, also whether some
/// configuration found reaching the point clears it ([`super::clears_torso`]).
///
/// Without the torso, the starts are the `starts` table samples whose end points lie nearest
/// the point. With it, the point is searched again from the nearest table samples that clear
/// the torso, and counts if a configuration found from one of them clears it too (a point counts
/// with the torso at `k` only if it also counts without it at `k`). The torso search can miss a
/// point whose clearing configurations are all far, in joint space, from every clearing start
/// near it: the search keeps no clearance constraint while it moves.
///
/// ```
/// use nalgebra::Vector3;
/// use serial_arm_dh::{korayem, workspace::{membership_survey, BoundingBox}};
/// let arm = korayem::arm();
/// let b = BoundingBox::new(Vector3::new(-0.41, -0.55, -0.55), Vector3::new(0.62, 0.54, 0.55)).unwrap();
/// let s = membership_survey(&arm, &b, 300, 8, 1e-9, Some(&korayem::torso())).unwrap();
/// let ((v, se), torso) = s.volume(8);
/// assert!(v > 0.3 && se < 0.05 && torso.unwrap().0 < v);
/// assert!(s.found(1).0 <= s.found(8).0 && s.missed_fraction(8).0 == 0.0);
/// ```
pub fn membership_survey<const N: usize>(
    chain: &SerialChain<N>,
    bbox: &BoundingBox,
    points: usize,
    starts: usize,
    tol_m: f64,
    torso: Option<&Torso>,
) -> Result<MembershipSurvey> {
    kin_core::input::count("Monte-Carlo points", points, 1, MAX_POINTS)?;
    kin_core::input::count("membership starts", starts, 1, MAX_STARTS)?;
    kin_core::input::in_range("membership tolerance (m)", tol_m, 0.0, 1.0)?;
    bbox.validate()?;
    let body = torso.map(Torso::cylinder).transpose()?;
    let table = StartTable::new(chain, body.as_ref());
    let found_from = |x: &Vector3<f64>, k: usize, clear_only: bool| {
        reach(chain, x, table.joints(k), tol_m).is_some_and(|q: SVector<f64, N>| {
            body.as_ref().is_none_or(|b| !clear_only || frames_clear(&chain.origins_unchecked(&q), b))
        })
    };
    // The nearest start alone first (it finds most points inside), then the rest of the
    // `starts` nearest (the query's order is total, so the nearest comes first again).
    let first_hit = |x: &Vector3<f64>, clear_only: bool| {
        let nearest = table.nearest(x, 1, clear_only).indices().next();
        if nearest.is_some_and(|k| found_from(x, k, clear_only)) {
            return 0;
        }
        let near = table.nearest(x, starts, clear_only);
        near.indices().skip(1).position(|k| found_from(x, k, clear_only)).map_or(MAX_STARTS, |r| r + 1)
    };
    let make = || FirstHits { free: [0; MAX_STARTS + 1], torso: [0; MAX_STARTS + 1] };
    // A point farther from the base than any end point can be (plus the tolerance, and a margin
    // for the rounding of the norm) is out of reach: it is counted as the searches would count
    // it, missed by every start, without trying them.
    let out_of_reach = super::max_reach(chain).map_or(f64::INFINITY, |r| r * (1.0 + 1e-12) + tol_m);
    let hits = reduce(points, make, |i| {
        let x = survey_point(bbox, i);
        if x.norm() > out_of_reach {
            return (MAX_STARTS, MAX_STARTS);
        }
        let free = first_hit(&x, false);
        let torso =
            if body.is_some() && free < MAX_STARTS { first_hit(&x, true).max(free) } else { MAX_STARTS };
        (free, torso)
    });
    let e = bbox.extent();
    Ok(MembershipSurvey { box_volume_m3: e.x * e.y * e.z, points, starts, hits, with_torso: body.is_some() })
}

/// The volume without the torso by [`membership_survey`] with [`DEFAULT_STARTS`] starts per
/// point: `(volume_m3, standard_error_m3)`. A point the search misses counts as outside, so this
/// errs low where the voxel volume errs high.
pub fn monte_carlo_volume<const N: usize>(
    chain: &SerialChain<N>,
    bbox: &BoundingBox,
    points: usize,
    tol_m: f64,
) -> Result<(f64, f64)> {
    let s = membership_survey(chain, bbox, points, DEFAULT_STARTS, tol_m, None)?;
    Ok(s.volume(DEFAULT_STARTS).0)
}
