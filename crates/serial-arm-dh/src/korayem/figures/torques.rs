//! The joint-torque figure of the propulsion experiment (Korayem, Fig. 7's experiment):
//! the torques of the six joints along the hand-rim path, without and with the assumed
//! hand-rim force ([`crate::korayem::torques`]), on the smoothest IK branch
//! ([`crate::korayem::branch`]) and, for comparison, on the continuation branch from Table 2's
//! base position.

use super::{Design, korayem_design};
use crate::korayem::anthropometry::korayem_dynamic_chain_with;
use crate::korayem::branch::{search_params, smoothest_knots};
use crate::korayem::model::{self, Joints};
use crate::korayem::path::JointTrajectory;
use crate::korayem::torques::{PropulsionSample, propulsion_torques, spline_states};
use crate::path_search::largest_step;
use workspace_sweep::figure::{
    Column, Dash, Figure, FigureContext, FigureError, FigureSpec, Headline, Marker, Panel, Plot, Resolution,
    Series, Table,
};

/// Time samples of the push: few for snapshots, 1 per 5 ms at full resolution.
fn samples(ctx: &FigureContext) -> usize {
    ctx.resolution.pick(11, 101)
}

/// The joints at the digitised points on the two branches: `[smoothest, continuation from
/// Table 2's base position]` ([`crate::korayem::branch`], [`JointTrajectory::new`]).
pub(crate) fn branch_knots(design: &Design, resolution: Resolution) -> Result<[Vec<Joints>; 2], FigureError> {
    let arm = model::arm_with(&design.geometry).map_err(FigureError::compute)?;
    let base = model::base_position();
    let smooth = smoothest_knots(&arm, &design.path, &base, &search_params(resolution))
        .map_err(FigureError::compute)?
        .knots;
    let continuation =
        JointTrajectory::new(&arm, &design.path, &base).map_err(FigureError::compute)?.digitised();
    Ok([smooth, continuation])
}

/// The torques of a push of `duration_s` through `knots` at `samples` instants.
pub(crate) fn push_torques(
    design: &Design,
    knots: &[Joints],
    duration_s: f64,
    samples: usize,
) -> Result<Vec<PropulsionSample<6>>, FigureError> {
    let chain = korayem_dynamic_chain_with(&design.geometry, &design.body).map_err(FigureError::compute)?;
    // The paper's "time functions θ_i(t)" through the digitised points (Fig. 5), not the
    // resolved-rate states, whose accelerations jump at the joint limits (see spline_states).
    let states = spline_states(knots, duration_s, samples).map_err(FigureError::compute)?;
    propulsion_torques(&chain, &design.path, &states, &design.rim_force).map_err(FigureError::compute)
}

/// Peak |torque| over a push: `(without the rim force, with it)`.
pub(crate) fn peaks(rows: &[PropulsionSample<6>]) -> (f64, f64) {
    let peak = |f: &dyn Fn(&PropulsionSample<6>) -> f64| rows.iter().map(f).fold(0.0, f64::max);
    (peak(&|r| r.tau_free.amax()), peak(&|r| r.tau_rim.amax()))
}

/// The label of the alternative branch in every Korayem torque figure.
pub(crate) const CONTINUATION: &str = "continuation branch from Table 2's base position";

fn compute(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let design = korayem_design(ctx)?;
    let knots = branch_knots(&design, ctx.resolution)?;
    let [rows, alt] =
        [&knots[0], &knots[1]].map(|k| push_torques(&design, k, design.path.duration_s, samples(ctx)));
    let (rows, alt) = (rows?, alt?);

    let mut columns = vec![Column::new("t", "s", 3), Column::new("s", "1", 4)];
    for branch in ["", "_continuation"] {
        for case in ["free", "rim"] {
            for j in 1..=6 {
                columns.push(Column::new(&format!("tau{j}_{case}{branch}"), "N m", 3));
            }
        }
    }
    columns.push(Column::new("rim_force", "N", 2));
    let mut table = Table::new(columns);
    for (r, c) in rows.iter().zip(&alt) {
        let mut row = vec![r.state.t.into(), r.state.s.into()];
        for x in [r, c] {
            row.extend(x.tau_free.iter().map(|&v| v.into()));
            row.extend(x.tau_rim.iter().map(|&v| v.into()));
        }
        row.push(r.rim_force.norm().into());
        table.push(row)?;
    }
    // Small multiples: one panel per joint, the three cases in each by colour, dash and marker.
    let series = (0..6)
        .flat_map(|j| {
            [
                Series::line("smoothest branch, no rim force", 0, 2 + j).colored(0).in_panel(j),
                Series::line("smoothest branch, with rim force", 0, 8 + j)
                    .colored(1)
                    .dashed(Dash::Dashed)
                    .in_panel(j),
                Series::points(
                    "continuation branch from Table 2's base position, with rim force",
                    0,
                    20 + j,
                    Marker::Dot,
                )
                .colored(2)
                .in_panel(j),
            ]
        })
        .collect();
    let peak = |f: &dyn Fn(&PropulsionSample<6>) -> f64| rows.iter().map(f).fold(0.0, f64::max);
    let (peak_free, peak_rim) = peaks(&rows);
    let (alt_free, alt_rim) = peaks(&alt);
    let peak_shoulder_rim = peak(&|r| r.tau_rim.fixed_rows::<3>(2).amax());
    let peak_elbow_rim = peak(&|r| r.tau_rim[5].abs());
    let assumed = "assumed half-sine hand-rim force (not Moienzadeh's data, which the paper does not print)";
    let smooth_note = "on the smoothest IK branch (korayem_fig5_joints)";
    let headlines = vec![
        Headline::new(
            "peak |joint torque| without rim force",
            peak_free,
            "N m",
            "gravity and inertia of de Leva's arm along the path, on the smoothest IK branch",
        ),
        Headline::new("peak |joint torque| with rim force", peak_rim, "N m", assumed),
        Headline::new(
            "peak |outer-shoulder torque| (joints 3-5) with rim force",
            peak_shoulder_rim,
            "N m",
            assumed,
        ),
        Headline::new("peak |elbow torque| (joint 6) with rim force", peak_elbow_rim, "N m", assumed),
        Headline::new(
            &format!("peak |joint torque| without rim force, {CONTINUATION}"),
            alt_free,
            "N m",
            "the branch of the earlier figures, for comparison",
        ),
        Headline::new(
            &format!("peak |joint torque| with rim force, {CONTINUATION}"),
            alt_rim,
            "N m",
            assumed,
        ),
        Headline::new(
            &format!("peak |outer-shoulder torque| (joints 3-5) with rim force, {CONTINUATION}"),
            alt.iter().map(|r| r.tau_rim.fixed_rows::<3>(2).amax()).fold(0.0, f64::max),
            "N m",
            "the explore metric peak_shoulder_torque (korayem::metrics, on this branch)",
        ),
        Headline::new(
            "largest joint change between points, smoothest branch",
            largest_step(&knots[0]).to_degrees(),
            "deg",
            smooth_note,
        ),
        Headline::new(
            &format!("largest joint change between points, {CONTINUATION}"),
            largest_step(&knots[1]).to_degrees(),
            "deg",
            "nearest-to-previous IK from Table 2's base position",
        ),
    ];
    Ok(Figure {
        table,
        plot: Some(Plot {
            panels: (1..=6)
                .map(|j| Panel {
                    title: format!("joint {j}"),
                    x_label: "t (s)".into(),
                    y_label: format!("τ_{j} (N m)"),
                })
                .collect(),
            ..Plot::new(
                "Joint torques along the wheelchair-propulsion path (Eq. 5-1)",
                "t (s)",
                "joint torque (N m)",
                series,
            )
        }),
        headlines,
    })
}

/// The torque figure, id `korayem_fig7_torques`: the joint torques of Eq. (5-1) along the
/// propulsion path of Fig. 5, without and with a hand-rim force. Honours `ctx.design` as a
/// [`Design`] and `ctx.resolution` (11 time samples for snapshots, 101 in full).
pub fn torque_figure_spec() -> FigureSpec {
    FigureSpec {
        id: "korayem_fig7_torques",
        paper: "Korayem, Fig. 7 (the experiment; the force data are assumed)",
        description: "joint torques along the wheelchair-propulsion path, without and with an assumed hand-rim force",
        run: compute,
    }
}
