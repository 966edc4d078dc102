//! Fig. 5: the joint displacements at the digitised points of the propulsion arc, on the
//! smoothest IK branch ([`crate::korayem::branch`]) and, for comparison, on the continuation
//! branch from the seed (Table 2's base position).

use kin_core::dh::JointKind;
use nalgebra::SVector;
use workspace_sweep::figure::{
    Column, Figure, FigureContext, FigureError, Headline, Marker, Panel, Plot, Series, Table, Value,
};

use super::{Design, compute_err, design};
use crate::chain::SerialChain;
use crate::korayem::branch::{search_params, smoothest_knots};
use crate::korayem::path::JointTrajectory;
use crate::path_search::largest_step;

pub(super) fn run_joints(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    with_chain!(d, |chain| joints_figure(&chain, &d, ctx))
}

fn joints_figure<const N: usize>(
    chain: &SerialChain<N>,
    d: &Design,
    ctx: &FigureContext,
) -> Result<Figure, FigureError> {
    let seed: SVector<f64, N> = match &d.seed() {
        Some(v) if v.len() == N => SVector::from_fn(|i, _| match chain.links()[i].joint {
            JointKind::Revolute => v[i].to_radians(),
            JointKind::Prismatic => v[i],
        }),
        Some(v) => {
            return Err(FigureError::Design {
                path: String::new(),
                message: format!("seed has {} values for {N} joints", v.len()),
            });
        }
        None => (chain.lower() + chain.upper()).map(|x| if x.is_finite() { 0.5 * x } else { 0.0 }),
    };
    let tr = JointTrajectory::new(chain, &d.path, &seed).map_err(compute_err)?;
    let smooth =
        smoothest_knots(chain, &d.path, &seed, &search_params(ctx.resolution)).map_err(compute_err)?;
    let continuation = tr.digitised();
    let revolute = |i: usize| chain.links()[i].joint == JointKind::Revolute;
    let mut columns = vec![Column::new("point", "1", 0), Column::new("rim_angle", "deg", 2)];
    for suffix in ["", "_continuation"] {
        for i in 0..N {
            let unit = if revolute(i) { "deg" } else { "m" };
            columns.push(Column::new(&format!("theta{}{suffix}", i + 1), unit, 3));
        }
    }
    let mut table = Table::new(columns);
    let shown = |i: usize, v: f64| if revolute(i) { v.to_degrees() } else { v };
    for (k, (q, c)) in smooth.knots.iter().zip(&continuation).enumerate() {
        let mut row: Vec<Value> =
            vec![(k + 1).into(), d.path.angle(d.path.point_parameter(k)).to_degrees().into()];
        row.extend((0..N).map(|i| Value::Num(shown(i, q[i]))));
        row.extend((0..N).map(|i| Value::Num(shown(i, c[i]))));
        table.push(row)?;
    }
    let alternative = continuation_label(d);
    // Small multiples: one panel per joint, each in its own unit.
    let series = (0..N)
        .flat_map(|i| {
            [
                Series::line("smoothest branch", 1, 2 + i).marked(Marker::Circle).colored(0).in_panel(i),
                Series::points(alternative, 1, 2 + N + i, Marker::Cross).colored(1).in_panel(i),
            ]
        })
        .collect();
    let plot = Plot {
        panels: (0..N)
            .map(|i| Panel {
                title: format!("joint {}", i + 1),
                x_label: "rim angle (deg)".into(),
                y_label: format!("θ_{} ({})", i + 1, if revolute(i) { "deg" } else { "m" }),
            })
            .collect(),
        ..Plot::new("Joint displacements along the propulsion arc", "rim angle (deg)", "joint value", series)
    };
    let step = largest_step(&continuation);
    let fine = largest_step(tr.fine());
    let unit = if (0..N).all(revolute) { "deg" } else { "deg or m" };
    let shown_step = |v: f64| if (0..N).all(revolute) { v.to_degrees() } else { v };
    let headlines = vec![
        Headline::new(
            "path points reached",
            smooth.knots.len() as f64,
            "1",
            "every point within 1e-12 m, within the ranges (4-1), on both branches",
        )
        .with_paper(14.0, "Sec. Simulation: fourteen digitized trajectory points"),
        Headline::new(
            "largest joint change between points, smoothest branch",
            shown_step(smooth.largest_step),
            unit,
            "the minimax path over the IK branches and the redundancy (serial_arm_dh::path_search)",
        ),
        Headline::new(
            "largest joint change between points, minimax before smoothing",
            shown_step(smooth.minimax_step),
            unit,
            "stage 3 of the search; the smoothing may add up to 5% for less curvature",
        ),
        Headline::new(
            &format!("largest joint change between points, {alternative}"),
            shown_step(step),
            unit,
            "nearest-to-previous IK, 16 sub-steps per interval",
        ),
        Headline::new(
            "largest joint change per continuation sub-step",
            shown_step(fine),
            unit,
            "continuity check of the continuation branch",
        ),
    ];
    Ok(Figure { table, plot: Some(plot), headlines })
}

/// The label of the continuation branch: from Table 2's base position (the paper's design) or
/// from the design's own seed.
pub(super) fn continuation_label(d: &Design) -> &'static str {
    match &d.seed() {
        Some(v) if v.as_slice() == crate::korayem::model::BASE_POSITION_DEG.as_slice() => {
            "continuation branch from Table 2's base position"
        }
        Some(_) => "continuation branch from the design's seed",
        None => "continuation branch from mid-range",
    }
}
