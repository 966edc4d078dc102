//! The pose figures, Suh Figs. 10 and 12: the arm drawn at the paper's actuator inputs (Sec. V),
//! or, on a user's design, at the inputs of the paper's pose ([`pose_inputs`]).

use core::f64::consts::FRAC_PI_2;

use workspace_sweep::figure::{Column, Figure, FigureContext, FigureError, Headline, Table};

use super::{compute, design};
use crate::arm::{ActuatorInputs, Arm, FRAME_NAMES};
use crate::design::Design;

/// The actuator inputs of a pose figure on the design of `ctx`, and on a user's design what they
/// are (`None` on the paper's: its own inputs of Sec. V).
///
/// The paper's lengths belong to the paper's attachment points; on other points they need not
/// assemble at all. So a user's design is shown in the paper's pose: the joint angles of the
/// paper's first assembly at `paper`, and the design's actuator variables for them
/// ([`Arm::actuators_of`]). Where that pose leaves one of the design's strokes or ranges, every
/// actuator is at mid-stroke and the servo at the paper's angle.
pub fn pose_inputs(
    ctx: &FigureContext,
    arm: &Arm,
    paper: ActuatorInputs,
) -> Result<(ActuatorInputs, Option<&'static str>), FigureError> {
    if ctx.design.is_none() {
        return Ok((paper, None));
    }
    let paper_arm = Arm::new(&Design::default()).map_err(compute)?;
    let first = paper_arm.forward_all(&paper).map_err(compute)?.first().copied();
    if let Some(x) = first.and_then(|p| arm.actuators_of(&p.joints).ok()) {
        return Ok((x, Some("the paper's pose (its solution 1) on this design")));
    }
    let d = arm.design();
    let mid = |s: crate::design::Stroke| 0.5 * (s.min_mm + s.max_mm);
    let x = ActuatorInputs {
        shoulder_mm: [mid(d.shoulder.stroke); 3],
        l1_mm: mid(d.elbow.l1.stroke),
        theta2: paper.theta2,
        l3_mm: mid(d.wrist.l3.stroke),
    };
    Ok((x, Some("every actuator at mid-stroke (the paper's pose leaves this design's strokes)")))
}

/// The table of every solution and every frame for one actuator input.
fn pose_figure(ctx: &FigureContext, paper: ActuatorInputs, title: &str) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    let arm = Arm::new(&d).map_err(compute)?;
    let (x, which) = pose_inputs(ctx, &arm, paper)?;
    let poses = match (arm.forward_all(&x), which) {
        (Ok(p), None) => p,
        (Ok(p), Some(_)) if !p.is_empty() => p,
        (Ok(_), Some(w)) => {
            return Err(FigureError::NotApplicable(format!("the arm does not assemble at {w}")));
        }
        (Err(e), Some(w)) => return Err(FigureError::NotApplicable(format!("at {w}: {e}"))),
        (Err(e), None) => return Err(compute(e)),
    };
    let title = match which {
        None => title.to_string(),
        Some(w) => format!("{title}, at {w}"),
    };
    let mut table = Table::new(vec![
        Column::new("solution", "1", 0),
        Column::new("frame", "", 0),
        Column::new("x", "mm", 3),
        Column::new("y", "mm", 3),
        Column::new("z", "mm", 3),
        Column::new("psi_zyx", "deg", 3),
        Column::new("theta_zyx", "deg", 3),
        Column::new("phi_zyx", "deg", 3),
    ]);
    for (k, p) in poses.iter().enumerate() {
        let frames = arm.chain().frames_unchecked(&p.joints);
        for (name, g) in FRAME_NAMES.iter().zip(frames.iter()) {
            let e = kin_core::rotation::EulerZyx::from_rotation(&g.rotation.to_rotation_matrix());
            let v = g.translation.vector;
            table.push(vec![
                (k + 1).into(),
                (*name).into(),
                v.x.into(),
                v.y.into(),
                v.z.into(),
                e.z.to_degrees().into(),
                e.y.to_degrees().into(),
                e.x.to_degrees().into(),
            ])?;
        }
    }
    let plot = super::assembly::assembly_plot(&d, &poses, &title);
    let n_shoulder = arm.shoulder_fk().solve_all(x.shoulder_mm).map_err(compute)?.len();
    let tilt_min = poses
        .iter()
        .map(|p| crate::dexterity::tilt_unchecked(&p.joints.shoulder))
        .fold(f64::INFINITY, f64::min);
    let mut headlines = vec![
        Headline::new(
            "shoulder assemblies",
            n_shoulder as f64,
            "1",
            "real solutions of the eighth-degree univariate",
        ),
        Headline::new("arm solutions", poses.len() as f64, "1", "assemblies x elbow roots x wrist roots"),
        Headline::new("smallest arm tilt off z among the assemblies", tilt_min.to_degrees(), "deg", ""),
    ];
    if let Some(w) = which {
        let inputs = [
            ("shoulder length d_S1", x.shoulder_mm[0]),
            ("shoulder length d_S2", x.shoulder_mm[1]),
            ("shoulder length d_S3", x.shoulder_mm[2]),
            ("elbow length d_L1", x.l1_mm),
            ("wrist length d_L3", x.l3_mm),
        ];
        for (name, v) in inputs {
            headlines.push(Headline::new(name, v, "mm", w));
        }
        headlines.push(Headline::new("servo angle theta_2", x.theta2.to_degrees(), "deg", w));
    }
    Ok(Figure { table, plot: Some(plot), headlines })
}

/// Sec. V-A's inputs (Fig. 10).
pub const FIG10_INPUTS: ActuatorInputs =
    ActuatorInputs { shoulder_mm: [286.0, 197.0, 197.0], l1_mm: 260.0, theta2: 0.0, l3_mm: 180.0 };

/// Sec. V-B's inputs (Fig. 12).
pub const FIG12_INPUTS: ActuatorInputs =
    ActuatorInputs { shoulder_mm: [260.0, 260.0, 260.0], l1_mm: 310.0, theta2: FRAC_PI_2, l3_mm: 200.0 };

pub(super) fn fig10(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let mut f = pose_figure(ctx, FIG10_INPUTS, "Fig. 10: maximum shoulder angle")?;
    if ctx.design.is_none()
        && let Some(h) = f.headlines.get_mut(2)
    {
        *h = h.clone().with_paper(45.0, "Sec. V-A: the hardware modelled on Fig. 10 reaches 45 deg off z");
    }
    Ok(f)
}

pub(super) fn fig12(ctx: &FigureContext) -> Result<Figure, FigureError> {
    pose_figure(ctx, FIG12_INPUTS, "Fig. 12: shoulder circumduction")
}
