//! An independent check of the voxel volume: Monte-Carlo membership through the inverse
//! kinematics.

use nalgebra::{SVector, Vector3};
use workspace_sweep::sweep::{Coverage, reduce};

use super::BoundingBox;
use crate::chain::SerialChain;
use crate::error::Result;
use crate::inverse::{IkParams, nearest_reachable};
use crate::sampling::{halton_joints_unchecked, radical_inverse_unchecked};

/// Most Monte-Carlo points of one estimate.
pub const MAX_POINTS: usize = 1 << 24;

/// An independent volume estimate: Monte-Carlo membership of `points` Halton points of the box
/// `bbox`, each decided by the inverse kinematics (a bounded least-squares search for a
/// configuration within the limits reaching it, started from the 3 joint samples of a 4096-sample
/// table whose wrists lie nearest the point). Returns `(volume_m3, standard_error_m3)`. Without
/// the torso; a point the search misses counts as outside, so this errs low where the voxel
/// volume errs high.
pub fn monte_carlo_volume<const N: usize>(
    chain: &SerialChain<N>,
    bbox: &BoundingBox,
    points: usize,
    tol_m: f64,
) -> Result<(f64, f64)> {
    kin_core::input::count("Monte-Carlo points", points, 1, MAX_POINTS)?;
    kin_core::input::in_range("membership tolerance (m)", tol_m, 0.0, 1.0)?;
    bbox.validate()?;
    let limits = *chain.limits();
    let table: Vec<(SVector<f64, N>, Vector3<f64>)> = (0..4096u64)
        .map(|k| {
            let q = halton_joints_unchecked(&limits, k);
            (q, chain.end_position_unchecked(&q))
        })
        .collect();
    let params = IkParams { restarts: 0, tol_m, ..IkParams::default() };
    let e = bbox.extent();
    let inside = reduce(points, Coverage::default, |i| {
        let r = |b| radical_inverse_unchecked(i as u64 + 1, b);
        let x = bbox.min + Vector3::new(e.x * r(2), e.y * r(3), e.z * r(5));
        let mut near: [(f64, usize); 3] = [(f64::INFINITY, 0); 3];
        for (k, (_, p)) in table.iter().enumerate() {
            let d = (p - x).norm_squared();
            if d < near[2].0 {
                near[2] = (d, k);
                near.sort_by(|a, b| a.0.total_cmp(&b.0));
            }
        }
        let hit = near.iter().any(|&(_, k)| {
            nearest_reachable(chain, &x, &table[k].0, &params).is_ok_and(|(_, _, d)| d <= tol_m)
        });
        (hit, 1.0)
    });
    let box_volume = e.x * e.y * e.z;
    Ok((inside.fraction() * box_volume, inside.standard_error() * box_volume))
}
