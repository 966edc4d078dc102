//! The joint-torque figure of the propulsion experiment (Korayem, Fig. 7's experiment):
//! the torques of the six joints along the hand-rim path, without and with the assumed
//! hand-rim force ([`crate::korayem::torques`]).

use crate::korayem::anthropometry::{BodyParams, korayem_dynamic_chain_with};
use crate::korayem::model::{self, KorayemGeometry};
use crate::korayem::path::{JointTrajectory, PropulsionPath};
use crate::korayem::torques::{HandRimForce, PropulsionSample, propulsion_torques, spline_states};
use serde::{Deserialize, Serialize};
use workspace_sweep::figure::{
    Column, Figure, FigureContext, FigureError, FigureSpec, Headline, Plot, Series, SeriesStyle, Table,
};

/// The design a user's `--design FILE` gives the torque figure: every part optional (the
/// paper's lengths, de Leva's reference male, the paper's path, the assumed rim force).
/// Unknown keys are errors (a misspelled table must not silently fall back to the paper's).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct TorqueDesign {
    /// Link lengths (m).
    pub geometry: KorayemGeometry,
    /// The subject (de Leva's tables).
    pub body: BodyParams,
    /// The hand-rim arc and the push duration.
    pub path: PropulsionPath,
    /// The assumed hand-rim force.
    pub rim_force: HandRimForce,
}

/// Time samples of the push: few for snapshots, 1 per 5 ms at full resolution.
fn samples(ctx: &FigureContext) -> usize {
    ctx.resolution.pick(11, 101)
}

fn compute(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let design: TorqueDesign = ctx.design_or(TorqueDesign::default)?;
    let err = |e: &dyn core::fmt::Display| FigureError::Compute(e.to_string());
    let chain = korayem_dynamic_chain_with(&design.geometry, &design.body).map_err(|e| err(&e))?;
    let arm = model::arm_with(&design.geometry).map_err(|e| err(&e))?;
    let trajectory =
        JointTrajectory::new(&arm, &design.path, &model::base_position()).map_err(|e| err(&e))?;
    // The paper's "time functions θ_i(t)" through the digitised points (Fig. 5), not the
    // resolved-rate states, whose accelerations jump at the joint limits (see spline_states).
    let states =
        spline_states(&trajectory.digitised(), design.path.duration_s, samples(ctx)).map_err(|e| err(&e))?;
    let rows = propulsion_torques(&chain, &design.path, &states, &design.rim_force).map_err(|e| err(&e))?;

    let mut columns = vec![Column::new("t", "s", 3), Column::new("s", "1", 4)];
    for case in ["free", "rim"] {
        for j in 1..=6 {
            columns.push(Column::new(&format!("tau{j}_{case}"), "N m", 3));
        }
    }
    columns.push(Column::new("rim_force", "N", 2));
    let mut table = Table::new(columns);
    for r in &rows {
        let mut row = vec![r.state.t.into(), r.state.s.into()];
        row.extend(r.tau_free.iter().map(|&v| v.into()));
        row.extend(r.tau_rim.iter().map(|&v| v.into()));
        row.push(r.rim_force.norm().into());
        table.push(row)?;
    }
    let series = (0..12)
        .map(|k| Series {
            label: format!("joint {} {}", k % 6 + 1, if k < 6 { "no rim force" } else { "with rim force" }),
            x: 0,
            y: 2 + k,
            style: SeriesStyle::Line,
            filter: None,
        })
        .collect();
    let peak = |f: &dyn Fn(&PropulsionSample<6>) -> f64| rows.iter().map(f).fold(0.0, f64::max);
    let peak_free = peak(&|r| r.tau_free.amax());
    let peak_rim = peak(&|r| r.tau_rim.amax());
    let peak_shoulder_rim = peak(&|r| r.tau_rim.fixed_rows::<3>(2).amax());
    let peak_elbow_rim = peak(&|r| r.tau_rim[5].abs());
    let assumed = "assumed half-sine hand-rim force (not Moienzadeh's data, which the paper does not print)";
    let headlines = vec![
        Headline::new(
            "peak |joint torque| without rim force",
            peak_free,
            "N m",
            "gravity and inertia of de Leva's arm along the path",
        ),
        Headline::new("peak |joint torque| with rim force", peak_rim, "N m", assumed),
        Headline::new(
            "peak |outer-shoulder torque| (joints 3-5) with rim force",
            peak_shoulder_rim,
            "N m",
            assumed,
        ),
        Headline::new("peak |elbow torque| (joint 6) with rim force", peak_elbow_rim, "N m", assumed),
    ];
    Ok(Figure {
        table,
        plot: Some(Plot {
            title: "Joint torques along the wheelchair-propulsion path (Korayem Eq. 5-1)".into(),
            x_label: "t (s)".into(),
            y_label: "joint torque (N m)".into(),
            series,
            equal_axes: false,
        }),
        headlines,
    })
}

/// The torque figure, id `korayem_fig7_torques`: the joint torques of Eq. (5-1) along the
/// propulsion path of Fig. 5, without and with a hand-rim force. Honours `ctx.design` as a
/// [`TorqueDesign`] and `ctx.resolution` (11 time samples for snapshots, 101 in full).
pub fn torque_figure_spec() -> FigureSpec {
    FigureSpec {
        id: "korayem_fig7_torques",
        mechanism: workspace_sweep::figure::Mechanism::SerialArmDh,
        paper: "Korayem, Fig. 7 (the experiment; the force data are assumed)",
        description: "joint torques along the wheelchair-propulsion path, without and with an assumed hand-rim force",
        run: compute,
    }
}
