//! The metrics `cargo xtask explore` searches designs by, each a function of a [`Design`](crate::design::Design) at a
//! stated resolution, computed by this crate's own machinery (no second implementation):
//!
//! | group | metrics | machinery | resolution (test / default / full) |
//! |---|---|---|---|
//! | `survey` | `min_delta_f`, `min_delta_a`, `min_delta_r` (Eqs. 20-22, l0 fixed as printed); `l0_min` .. `l3_max` (Eqs. 12-13); `overlap_min` (Eq. 23, smallest o_i); `min_leg_leg_distance`, `min_leg_central_distance` (Eqs. 25-30) | [`Mechanism::survey`] | workspace grid 6x12x6 / [`DEFAULT_GRID`] / [`crate::figures::full_grid`] |
//! | `conditioning` | `sigma_min`: smallest singular value of J (Eq. 15) over the workspace | [`Mechanism::jacobian`], [`Conditioning::of`] | same grids |
//! | `direct` | `dk_unique_fraction`: share of random workspace poses whose direct kinematics has exactly one assembly in the workspace | [`crate::direct::tally_workspace`] (seed 2026) | 200 / [`DEFAULT_DK_POSES`] / 20 000 poses |
//! | `human` | `human_coverage` (the box of Tbs. 1-3), `human_coverage_frontal`, `_horizontal`, `_sagittal` | [`Mechanism::human_coverage`] (default mounting, platform-orientation mapping) | 5 / [`DEFAULT_HUMAN_STEPS`] / 121 steps per range (the box at n³) |
//!
//! Lengths are in units of h (divided by [`Design::h`](crate::design::Design::h)), as the figures report them. The test
//! level equals the figures' snapshot resolution, so a design's metrics can be compared with
//! `cargo xtask figures --snapshot --design FILE` exactly; the default level lies within 1% of
//! the full level on the paper's design (test `default_resolution_is_within_one_percent`).

use workspace_sweep::explore::metric::{Better, DesignError, MetricGroup, MetricResolution, MetricSpec};
use workspace_sweep::sweep::{Stats, reduce};

use crate::design::Mechanism;
use crate::human_shoulder::{BaseMounting, HumanMapping};
use crate::jacobian::{CentralLeg, Conditioning};
use crate::workspace::WorkspaceGrid;

/// The default workspace grid of the `survey` and `conditioning` metrics (inclinations,
/// azimuths, rotations).
pub const DEFAULT_GRID: (usize, usize, usize) = (13, 24, 9);
/// Random poses of the default `direct` metric.
pub const DEFAULT_DK_POSES: usize = 64;
/// Steps per human range of the default `human` metrics.
pub const DEFAULT_HUMAN_STEPS: usize = 41;
/// Seed of the direct-kinematics poses (the `lenarcic_dk_counts` figure's).
pub const DK_SEED: u64 = 2026;

/// The workspace grid at a resolution.
pub fn grid(res: MetricResolution) -> WorkspaceGrid {
    let (a, b, c) = DEFAULT_GRID;
    res.pick(
        WorkspaceGrid::from_valid_counts(6, 12, 6),
        WorkspaceGrid::from_valid_counts(a, b, c),
        crate::figures::full_grid(),
    )
}

use Better::{Either, Higher};

const SURVEY: [MetricSpec; 14] = [
    MetricSpec::new(
        "min_delta_f",
        "h/rad",
        Higher,
        "minimum over the workspace of delta_F (Eq. 20, l0 fixed as printed)",
    ),
    MetricSpec::new("min_delta_a", "h/rad", Higher, "minimum over the workspace of delta_A (Eq. 21)"),
    MetricSpec::new("min_delta_r", "h/rad", Higher, "minimum over the workspace of delta_R (Eq. 22)"),
    MetricSpec::new("l0_min", "h", Either, "shortest central leg over the workspace (Eq. 12)"),
    MetricSpec::new("l0_max", "h", Either, "longest central leg"),
    MetricSpec::new("l1_min", "h", Either, "shortest leg 1 (Eq. 13)"),
    MetricSpec::new("l1_max", "h", Either, "longest leg 1"),
    MetricSpec::new("l2_min", "h", Either, "shortest leg 2"),
    MetricSpec::new("l2_max", "h", Either, "longest leg 2"),
    MetricSpec::new("l3_min", "h", Either, "shortest leg 3"),
    MetricSpec::new("l3_max", "h", Either, "longest leg 3"),
    MetricSpec::new(
        "overlap_min",
        "h",
        Higher,
        "smallest overlap o_i = 2 l_imin - l_imax of the four legs (Eq. 23)",
    ),
    MetricSpec::new(
        "min_leg_leg_distance",
        "h",
        Higher,
        "smallest distance between two outer legs (Eqs. 25-30)",
    ),
    MetricSpec::new(
        "min_leg_central_distance",
        "h",
        Higher,
        "smallest distance of an outer leg to the central leg",
    ),
];

/// The `survey` group: one [`Mechanism::survey`] over the grid.
pub fn survey(m: &Mechanism, res: MetricResolution) -> Result<Vec<f64>, DesignError> {
    let s = m.survey(&grid(res));
    let h = m.h();
    let n = s.min_norms;
    let mut out = vec![n.delta_f / h, n.delta_a / h, n.delta_r / h];
    for i in 0..4 {
        out.extend([s.leg_min[i] / h, s.leg_max[i] / h]);
    }
    out.push(s.overlap().iter().fold(f64::INFINITY, |a, &o| a.min(o)) / h);
    let d = s.min_distances;
    out.push(d[..3].iter().fold(f64::INFINITY, |a, &x| a.min(x)) / h);
    out.push(d[3..].iter().fold(f64::INFINITY, |a, &x| a.min(x)) / h);
    Ok(out)
}

/// The `conditioning` group: the smallest σ_min(J) over the grid (J of Eq. 15, l0 fixed).
pub fn conditioning(m: &Mechanism, res: MetricResolution) -> Result<Vec<f64>, DesignError> {
    let g = grid(res);
    let s: Stats = reduce(g.len(), Stats::default, |i| {
        g.sample(m, i)
            .and_then(|pose| m.jacobian(&pose, CentralLeg::Fixed))
            .and_then(|(_, j)| Conditioning::of(&j))
            .map_or(f64::NAN, |c| c.sigma_min)
    });
    if s.nan_count > 0 {
        return Err(format!("{} workspace poses have no inverse kinematics", s.nan_count).into());
    }
    Ok(vec![s.min / m.h()])
}

/// The `direct` group: the share of random workspace poses with exactly one assembly in the
/// workspace (Sec. 5's "only one solution").
pub fn direct(m: &Mechanism, res: MetricResolution) -> Result<Vec<f64>, DesignError> {
    let n = res.pick(200, DEFAULT_DK_POSES, 20_000);
    let t = crate::direct::tally_workspace(m, n, DK_SEED)?;
    Ok(vec![t.one_in_workspace() as f64 / n as f64])
}

/// The `human` group: coverage of the human shoulder's ranges (Tbs. 1-3) by the workspace.
pub fn human(m: &Mechanism, res: MetricResolution) -> Result<Vec<f64>, DesignError> {
    let n = res.pick(5, DEFAULT_HUMAN_STEPS, 121);
    let c = m.human_coverage(&BaseMounting::default(), HumanMapping::PlatformOrientation, n)?;
    Ok(vec![c.combined, c.frontal, c.horizontal, c.sagittal])
}

/// The metric groups of this crate's registration ([`crate::registration::ParallelShoulder`]).
pub const GROUPS: &[MetricGroup<Mechanism>] = &[
    MetricGroup {
        name: "survey",
        resolution: "workspace grid 6x12x6 / 13x24x9 / 25x64x64",
        metrics: &SURVEY,
        eval: survey,
    },
    MetricGroup {
        name: "conditioning",
        resolution: "workspace grid 6x12x6 / 13x24x9 / 25x64x64",
        metrics: &[MetricSpec::new(
            "sigma_min",
            "h/rad",
            Higher,
            "smallest singular value of J (Eq. 15) over the workspace",
        )],
        eval: conditioning,
    },
    MetricGroup {
        name: "direct",
        resolution: "200 / 64 / 20000 random workspace poses (seed 2026)",
        metrics: &[MetricSpec::new(
            "dk_unique_fraction",
            "1",
            Higher,
            "share of workspace poses whose direct kinematics has exactly one assembly in the workspace",
        )],
        eval: direct,
    },
    MetricGroup {
        name: "human",
        resolution: "5 / 41 / 121 steps per human range (the box at n^3)",
        metrics: &[
            MetricSpec::new(
                "human_coverage",
                "1",
                Higher,
                "share of the box of the human ranges (Tbs. 1-3) in the workspace",
            ),
            MetricSpec::new("human_coverage_frontal", "1", Higher, "share of the frontal range (Tb. 1)"),
            MetricSpec::new(
                "human_coverage_horizontal",
                "1",
                Higher,
                "share of the horizontal range (Tb. 2)",
            ),
            MetricSpec::new("human_coverage_sagittal", "1", Higher, "share of the sagittal range (Tb. 3)"),
        ],
        eval: human,
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    use crate::design::Design;

    fn all(res: MetricResolution) -> Vec<(&'static str, f64)> {
        let m = crate::registration::MECHANISM;
        m.evaluate_all(&m.paper_design(), res).unwrap()
    }

    #[test]
    fn survey_metrics_are_the_surveys_numbers() {
        let m = Design::default().build().unwrap();
        let s = m.survey(&grid(MetricResolution::Test));
        let v = survey(&m, MetricResolution::Test).unwrap();
        assert_eq!(v[2], s.min_norms.delta_r);
        // The workspace's edge pose has φ = φ_max to within an ulp of the inclination's arccosine.
        approx::assert_relative_eq!(v[3], m.l0_min(), max_relative = 4.0 * f64::EPSILON);
        assert_eq!(v.len(), SURVEY.len());
        let bad = serde_json::json!({"d_over_h": 1.5});
        let e = crate::registration::MECHANISM.evaluate(&bad, &[0], MetricResolution::Test).unwrap_err();
        assert!(e.to_string().contains("d_over_h"), "{e}");
    }

    #[test]
    #[ignore = "full resolution: cargo test -p parallel-shoulder --lib metrics -- --ignored --nocapture (a few seconds)"]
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
