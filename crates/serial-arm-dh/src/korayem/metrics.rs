//! The metrics `cargo xtask explore` searches Korayem's arm by, each a function of a
//! [`Design`] (link lengths, body mass and stature through de Leva's anthropometry, the
//! hand-rim path with its centre relative to the shoulder, the rim force) at a stated
//! resolution, computed with this crate's own machinery:
//!
//! | group | metrics | machinery | resolution (test / default / full) |
//! |---|---|---|---|
//! | `workspace` | `workspace_volume`, `workspace_volume_torso`: the wrist's reachable volume at a [`VOXEL_M`] voxel, without and with the torso | [`crate::workspace::sweep`] (Halton joint samples), then [`crate::workspace::close`] (the voxels the samples missed, searched from the nearest starts) | 2 000 samples, 4 starts / [`DEFAULT_WORKSPACE_SAMPLES`], [`DEFAULT_CLOSURE_STARTS`] / 1 000 000, 32 |
//! | `path` | `path_max_joint_step` (largest change of one joint between consecutive digitised points of the arc); `peak_shoulder_torque`, `rms_shoulder_torque` (joints 3-5, with the rim force), `peak_elbow_torque` (joint 6) | [`JointTrajectory::new`] (IK continuation within the ranges of Eq. 4-1), [`spline_states`], [`propulsion_torques`] (Eq. 5-1 by Newton-Euler) | 11 / [`DEFAULT_TIME_SAMPLES`] / 1001 time samples |
//!
//! **The volume is the closed voxel count.** The samples alone miss the boundary voxels the
//! wrist only grazes, so their count keeps growing with the samples, and at any affordable count
//! it lies well below the converged one. The closure adds the voxels that the samples missed,
//! each certified by a configuration whose end point lies in it. What it still misses, it misses
//! by its starts, not by the samples: with 16 starts per voxel the count barely moves between
//! 5 000 and 10^6 samples. Test `default_resolution_is_within_one_percent` holds every metric of
//! the group, the volumes included, within 1% of the full resolution. It is a coarse-voxel
//! volume (it counts the whole of every boundary voxel the wrist meets), so it ranks designs;
//! `korayem_fig4_volume` gives the absolute volume.
//! The path metrics are within 0.4% of 1001 time samples at the default 101.
//!
//! **The path metrics stay on the continuation branch** from Table 2's base position, not the
//! smoothest branch of `korayem_fig5_joints` / `korayem_fig7_torques`
//! ([`super::branch::smoothest_knots`]): the branch search solves hundreds of inverse
//! kinematics per point (its candidates, forwards and backwards, and every descent step)
//! against the continuation's sixteen, so it would cost the group many times over, more than
//! the workspace group too; and its local optimum moves a little with its settings. The
//! figures give both branches; `korayem_fig7_torques`'s headline "peak |outer-shoulder torque|
//! (joints 3-5) with rim force, continuation branch from Table 2's base position" is this
//! group's `peak_shoulder_torque`.
//!
//! A path that leaves the reachable workspace within the joint ranges makes the design invalid
//! with [`crate::ArmError::Unreachable`]'s message (which point, how far): the arc must be
//! reachable for the torques to exist. The test level is the figures' snapshot resolution
//! (`korayem_fig7_torques --snapshot` gives the same peak shoulder torque).

use workspace_sweep::explore::metric::{Better, DesignError, MetricGroup, MetricResolution, MetricSpec};

use super::anthropometry::korayem_dynamic_chain_with;
use super::design::Design;
use super::path::JointTrajectory;
use super::torques::{PropulsionSample, propulsion_torques, spline_states};
use super::{arm_with, base_position};
use crate::workspace::{WorkspaceSpec, close, sweep};

/// The voxel side (m) of the volume metrics: twice the coarsest of `korayem_fig4_volume`'s ladder.
pub const VOXEL_M: f64 = 0.08;
/// Joint samples of the default volume.
pub const DEFAULT_WORKSPACE_SAMPLES: usize = 5_000;
/// Starts per candidate voxel of the default volume's closure.
pub const DEFAULT_CLOSURE_STARTS: usize = 16;
/// Most voxels of [`VOXEL_M`] in the ball the arm reaches (the sum of its link lengths) that the
/// workspace group takes: 2^17, about 70 times Korayem's arm (0.61 m), an arm of up to
/// [`max_reach_m`] reach.
pub const MAX_REACH_VOXELS: usize = 1 << 17;

/// The largest reach (m) the workspace group takes: the ball of [`MAX_REACH_VOXELS`] voxels.
pub fn max_reach_m() -> f64 {
    (MAX_REACH_VOXELS as f64 * VOXEL_M.powi(3) * 3.0 / (4.0 * core::f64::consts::PI)).cbrt()
}

/// Time samples of the default torques.
pub const DEFAULT_TIME_SAMPLES: usize = 101;

use Better::{Higher, Lower};

/// The `workspace` group.
pub fn workspace(d: &Design, res: MetricResolution) -> Result<Vec<f64>, DesignError> {
    // The closure's work grows with the voxels in reach: bound it by the arm's size before any
    // sweep, so that an outsized arm is a clear error, not a minutes-long metric.
    let g = &d.geometry;
    let reach = g.shoulder_m.abs() + g.shoulder_offset_m.abs() + g.upper_arm_m.abs() + g.forearm_m.abs();
    let voxels = 4.0 / 3.0 * core::f64::consts::PI * reach.powi(3) / VOXEL_M.powi(3);
    if !(voxels <= MAX_REACH_VOXELS as f64) {
        return Err(format!(
            "the arm's reach of {} m holds about {} voxels of {VOXEL_M} m, above the {MAX_REACH_VOXELS} \
             the workspace metric takes (an arm of at most {:.2} m reach)",
            kin_core::input::Sci(reach),
            kin_core::input::Sci(voxels.round()),
            max_reach_m()
        )
        .into());
    }
    let arm = arm_with(&d.geometry)?;
    let spec = WorkspaceSpec {
        samples: res.pick(2_000, DEFAULT_WORKSPACE_SAMPLES, 1_000_000),
        coarsest_voxel_m: VOXEL_M,
        levels: 1,
        torso: d.torso,
        section_z_m: 0.0,
    };
    let w = sweep(&arm, &spec)?;
    let c = close(&arm, &w, 0, &spec.torso, res.pick(4, DEFAULT_CLOSURE_STARTS, 32))?;
    Ok(vec![c.free.volume(), c.with_torso.volume()])
}

/// The `path` group.
pub fn path(d: &Design, res: MetricResolution) -> Result<Vec<f64>, DesignError> {
    let arm = arm_with(&d.geometry)?;
    let chain = korayem_dynamic_chain_with(&d.geometry, &d.body)?;
    let trajectory = JointTrajectory::new(&arm, &d.path, &base_position())?;
    let knots = trajectory.digitised();
    let step = knots.windows(2).map(|w| (w[1] - w[0]).amax()).fold(0.0, f64::max);
    let samples = res.pick(11, DEFAULT_TIME_SAMPLES, 1001);
    let states = spline_states(&knots, d.path.duration_s, samples)?;
    let rows = propulsion_torques(&chain, &d.path, &states, &d.rim_force)?;
    let shoulder = |r: &PropulsionSample<6>| r.tau_rim.fixed_rows::<3>(2).into_owned();
    let peak = rows.iter().map(|r| shoulder(r).amax()).fold(0.0, f64::max);
    let rms = (rows.iter().map(|r| shoulder(r).norm_squared()).sum::<f64>() / rows.len() as f64).sqrt();
    let elbow = rows.iter().map(|r| r.tau_rim[5].abs()).fold(0.0, f64::max);
    Ok(vec![step, peak, rms, elbow])
}

/// The metric groups of Korayem's registration ([`super::registration::Korayem`]), on a
/// validated design of Korayem's arm.
pub const GROUPS: &[MetricGroup<Design>] = &[
    MetricGroup {
        name: "workspace",
        resolution: "(2 000, 4) / (5 000, 16) / (1 000 000, 32) (Halton joint samples, closure starts per voxel), 0.08 m voxels",
        metrics: &[
            MetricSpec::new(
                "workspace_volume",
                "m^3",
                Higher,
                "wrist workspace volume at 0.08 m voxels (sampled, then closed), no torso",
            ),
            MetricSpec::new(
                "workspace_volume_torso",
                "m^3",
                Higher,
                "wrist workspace volume at 0.08 m voxels (sampled, then closed), arm clear of the torso",
            ),
        ],
        eval: workspace,
    },
    MetricGroup {
        name: "path",
        resolution: "11 / 101 / 1001 time samples of the push (the IK continuation is fixed: 16 steps per arc interval)",
        metrics: &[
            MetricSpec::new(
                "path_max_joint_step",
                "rad",
                Lower,
                "largest joint change between consecutive digitised points of the arc",
            ),
            MetricSpec::new(
                "peak_shoulder_torque",
                "N m",
                Lower,
                "peak |torque| of joints 3-5 along the push, with the rim force (Eq. 5-1)",
            ),
            MetricSpec::new(
                "rms_shoulder_torque",
                "N m",
                Lower,
                "RMS over the push of the norm of the joint 3-5 torques, with the rim force",
            ),
            MetricSpec::new(
                "peak_elbow_torque",
                "N m",
                Lower,
                "peak |torque| of joint 6 along the push, with the rim force",
            ),
        ],
        eval: path,
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    fn all(res: MetricResolution) -> Vec<(&'static str, f64)> {
        let m = super::super::registration::MECHANISM;
        m.evaluate_all(&m.paper_design(), res).unwrap()
    }

    #[test]
    fn an_outsized_arm_is_refused_before_any_sweep() {
        let mut d = Design::default();
        d.geometry.forearm_m = 3.0;
        let e = workspace(&d, MetricResolution::Test).unwrap_err().to_string();
        assert!(e.contains("voxels") && e.contains("2.52"), "{e}");
        // Korayem's own arm is far inside the bound.
        assert!(0.61 < max_reach_m() / 4.0);
    }

    #[test]
    fn an_axle_out_of_reach_is_a_clear_error() {
        let mut d = Design::default();
        d.path.centre_m[2] = 1.5;
        let e = path(&d, MetricResolution::Test).unwrap_err().to_string();
        assert!(e.contains("reach"), "{e}");
        let m = all(MetricResolution::Test);
        assert!(m.iter().all(|(_, x)| x.is_finite() && *x > 0.0), "{m:?}");
    }

    #[test]
    #[ignore = "full resolution: cargo test -p serial-arm-dh --lib metrics -- --ignored --nocapture"]
    fn default_resolution_is_within_one_percent() {
        let full = all(MetricResolution::Full);
        let default = all(MetricResolution::Default);
        for ((name, f), (_, d)) in full.iter().zip(&default) {
            println!("| {name} | {d:.6} | {f:.6} | {:+.3}% |", 100.0 * (d - f) / f.abs().max(1e-300));
        }
        for ((name, f), (_, d)) in full.iter().zip(&default) {
            assert!((d - f).abs() <= 0.01 * f.abs(), "{name}: default {d} vs full {f}");
        }
    }
}
