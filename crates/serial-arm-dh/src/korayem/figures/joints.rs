//! Fig. 5: the joint displacements at the digitised points of the propulsion arc.

use kin_core::dh::JointKind;
use nalgebra::SVector;
use workspace_sweep::figure::{
    Column, Figure, FigureContext, FigureError, Headline, Plot, Series, SeriesStyle, Table, Value,
};

use super::{KinematicsDesign, compute_err, design};
use crate::chain::SerialChain;
use crate::korayem::path::JointTrajectory;

pub(super) fn run_joints(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    with_chain!(d, |chain| joints_figure(&chain, &d))
}

fn joints_figure<const N: usize>(
    chain: &SerialChain<N>,
    d: &KinematicsDesign,
) -> Result<Figure, FigureError> {
    let seed: SVector<f64, N> = match &d.seed {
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
    let mut columns = vec![Column::new("point", "1", 0), Column::new("rim_angle", "deg", 2)];
    for i in 0..N {
        let unit = if chain.links()[i].joint == JointKind::Revolute { "deg" } else { "m" };
        columns.push(Column::new(&format!("theta{}", i + 1), unit, 3));
    }
    let mut table = Table::new(columns);
    let shown =
        |i: usize, v: f64| if chain.links()[i].joint == JointKind::Revolute { v.to_degrees() } else { v };
    for (k, q) in tr.digitised().iter().enumerate() {
        let mut row: Vec<Value> =
            vec![(k + 1).into(), d.path.angle(d.path.point_parameter(k)).to_degrees().into()];
        row.extend((0..N).map(|i| Value::Num(shown(i, q[i]))));
        table.push(row)?;
    }
    let plot = Plot {
        title: "Joint displacements along the propulsion arc".into(),
        x_label: "rim angle (deg)".into(),
        y_label: "joint (deg or m)".into(),
        series: (0..N)
            .map(|i| Series {
                label: format!("theta{}", i + 1),
                x: 1,
                y: 2 + i,
                style: SeriesStyle::Line,
                filter: None,
            })
            .collect(),
        equal_axes: false,
    };
    let q = tr.digitised();
    let step = q.windows(2).map(|w| (w[1] - w[0]).amax()).fold(0.0, f64::max);
    let fine = tr.fine().windows(2).map(|w| (w[1] - w[0]).amax()).fold(0.0, f64::max);
    let headlines = vec![
        Headline::new(
            "path points reached",
            q.len() as f64,
            "1",
            "every point within 1e-12 m, within the ranges (4-1)",
        )
        .with_paper(14.0, "Sec. Simulation: fourteen digitized trajectory points"),
        Headline::new("largest joint change between points", step.to_degrees(), "deg", "revolute joints"),
        Headline::new(
            "largest joint change per continuation sub-step",
            fine.to_degrees(),
            "deg",
            "continuity check",
        ),
    ];
    Ok(Figure { table, plot: Some(plot), headlines })
}
