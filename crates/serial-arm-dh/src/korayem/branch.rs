//! The wheelchair-propulsion path on its smoothest inverse-kinematics branch (issue 11): the
//! arm is redundant for the wrist point (6 joints, 3 coordinates), so the 14 digitised points of
//! Sec. "Simulation" do not fix the joints. [`super::path::JointTrajectory::new`] picks them by
//! continuation from Table 2's base position; that branch drives θ5 onto its 30° limit and
//! then sweeps θ4 by about 50° over two knots. [`smoothest_knots`] instead searches the
//! branches and the self-motion for the knots whose largest knot-to-knot joint change is
//! smallest, within the ranges (4-1) ([`crate::path_search::smoothest_path`]).

use nalgebra::{SVector, Vector3};
use workspace_sweep::figure::Resolution;

use super::path::PropulsionPath;
use crate::chain::SerialChain;
use crate::error::Result;
use crate::path_search::{JointPath, PathSearchParams, smoothest_path};

/// The search settings of the figures and metrics: 12 Halton seeds per point and 15
/// refinement iterations per stage for snapshots, 32 and 40 ([`PathSearchParams::default`])
/// at full resolution.
pub fn search_params(resolution: Resolution) -> PathSearchParams {
    let full = PathSearchParams::default();
    resolution.pick(PathSearchParams { seeds: 12, max_candidates: 80, refine_iters: 15, ..full }, full)
}

/// The `points` digitised points of the arc (m, base frame).
pub fn digitised_points(path: &PropulsionPath) -> Result<Vec<Vector3<f64>>> {
    path.validate()?;
    Ok((0..path.points).map(|k| path.point(path.point_parameter(k)).0).collect())
}

/// The smoothest joint path of `chain` through the digitised points of `path` (see the module
/// docs), `seed` (for Korayem's arm, Table 2's base position) joining the search's seeds.
///
/// ```
/// use serial_arm_dh::korayem::{self, branch, path::PropulsionPath};
/// use workspace_sweep::figure::Resolution;
/// let arm = korayem::arm();
/// let params = branch::search_params(Resolution::Snapshot);
/// let smooth = branch::smoothest_knots(&arm, &PropulsionPath::default(), &korayem::base_position(), &params)
///     .unwrap();
/// assert_eq!(smooth.knots.len(), 14);
/// assert!(smooth.knots.iter().all(|q| arm.within_limits(q)));
/// ```
pub fn smoothest_knots<const N: usize>(
    chain: &SerialChain<N>,
    path: &PropulsionPath,
    seed: &SVector<f64, N>,
    params: &PathSearchParams,
) -> Result<JointPath<N>> {
    smoothest_path(chain, &digitised_points(path)?, core::slice::from_ref(seed), params)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::korayem::path::JointTrajectory;
    use crate::korayem::{arm, base_position};
    use crate::path_search::{bottleneck_path, candidates, largest_step};

    /// The smooth path reaches every point to 1e-10 m (forward map), stays within the ranges
    /// (4-1), and its largest step is no larger than the continuation branch's, than the DP's
    /// over its candidates, or than any of 2000 random paths through those candidates, and at
    /// most 5% above the minimax stage's.
    #[test]
    fn the_smoothest_branch_reaches_the_arc_and_beats_the_continuation() {
        let (chain, path) = (arm(), PropulsionPath::default());
        let params = search_params(Resolution::Snapshot);
        let smooth = smoothest_knots(&chain, &path, &base_position(), &params).unwrap();
        let points = digitised_points(&path).unwrap();
        for (q, x) in smooth.knots.iter().zip(&points) {
            assert!((chain.end_pose(q).unwrap().translation - x).norm() < 1e-10);
            assert!(chain.within_limits(q), "{q}");
        }
        let continuation = largest_step(&JointTrajectory::korayem().unwrap().digitised());
        assert!(smooth.largest_step <= continuation, "{} vs {}", smooth.largest_step, continuation);
        assert!(smooth.largest_step <= smooth.dp_largest_step);
        assert!(smooth.largest_step <= 1.05 * smooth.minimax_step);
        let layers = candidates(&chain, &points, &[base_position()], &params).unwrap();
        let mut rng = 0x2545_f491_4f6c_dd1du64;
        for _ in 0..2000 {
            let q: Vec<_> = layers
                .iter()
                .map(|l| {
                    rng ^= rng << 13;
                    rng ^= rng >> 7;
                    rng ^= rng << 17;
                    l[(rng % l.len() as u64) as usize]
                })
                .collect();
            assert!(largest_step(&q) >= smooth.largest_step);
        }
        // The DP is exact over the candidates: on the first five points with three candidates
        // each, it equals the enumeration of all 243 paths.
        let small: Vec<Vec<_>> = layers.iter().take(5).map(|l| l.iter().take(3).copied().collect()).collect();
        let (_, bound) = bottleneck_path(&small).unwrap();
        let mut best = f64::INFINITY;
        for code in 0..3usize.pow(5) {
            let q: Vec<_> = (0..5).map(|k| small[k][(code / 3usize.pow(k as u32)) % 3]).collect();
            best = best.min(largest_step(&q));
        }
        assert_eq!(bound, best);
    }
}
