//! The figures of Korayem's paper, registered for `cargo xtask figures`.
//!
//! | id | paper | what |
//! |---|---|---|
//! | `korayem_fig3_plan` | Fig. 3 | plan-view section of the wrist workspace, without and with the torso |
//! | `korayem_fig4_volume` | Figs. 3-4 | workspace volume against sample count and voxel size; bounding box |
//! | `korayem_fig5_joints` | Fig. 5 | joint displacements at the 14 points of the propulsion arc |
//! | `korayem_fig7_torques` | Fig. 7 | joint torques along the path (the dynamics half, [`crate::dynamics`]) |
//!
//! `--design FILE` takes a [`KinematicsDesign`] (TOML or JSON): any DH chain of 1 to 8 joints
//! (`[chain]`, see [`crate::chain::ChainSpec`]), optionally the torso, the workspace settings,
//! the path and the IK seed of its first point.

use kin_core::dh::JointKind;
use nalgebra::SVector;
use serde::{Deserialize, Serialize};
use workspace_sweep::figure::{
    Column, Figure, FigureContext, FigureError, FigureSpec, Headline, Plot, Resolution, Series, SeriesStyle,
    Table, Value,
};

use crate::chain::{ChainSpec, SerialChain};
use crate::error::ArmError;
use crate::path::{JointTrajectory, PropulsionPath};
use crate::workspace::{self, Torso, WorkspaceSpec};

/// A user's design for the kinematic figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KinematicsDesign {
    /// The chain.
    pub chain: ChainSpec,
    /// The body (default: [`Torso::default`]).
    #[serde(default)]
    pub torso: Torso,
    /// The path (default: the paper's).
    #[serde(default)]
    pub path: PropulsionPath,
    /// Seed of the first path point's inverse kinematics, one value per joint (deg for a
    /// revolute joint, m for a prismatic one); default: mid-range.
    #[serde(default)]
    pub seed: Option<Vec<f64>>,
}

impl Default for KinematicsDesign {
    /// Korayem's arm, the default torso and path, seeded from the base position of Table 2.
    fn default() -> Self {
        Self {
            chain: crate::korayem::arm().to_spec(),
            torso: Torso::default(),
            path: PropulsionPath::default(),
            seed: Some(crate::korayem::BASE_POSITION_DEG.to_vec()),
        }
    }
}

/// Every figure of this crate, in the order `cargo xtask figures --list` shows them.
pub fn figures() -> Vec<FigureSpec> {
    vec![
        FigureSpec {
            id: "korayem_fig3_plan",
            mechanism: workspace_sweep::figure::Mechanism::SerialArmDh,
            paper: "Korayem, Fig. 3",
            description: "plan-view section (z = 0) of the wrist's reachable workspace, without and with the torso",
            run: run_plan,
        },
        FigureSpec {
            id: "korayem_fig4_volume",
            mechanism: workspace_sweep::figure::Mechanism::SerialArmDh,
            paper: "Korayem, Figs. 3-4",
            description: "reachable-workspace volume of the wrist against joint samples and voxel size",
            run: run_volume,
        },
        FigureSpec {
            id: "korayem_fig5_joints",
            mechanism: workspace_sweep::figure::Mechanism::SerialArmDh,
            paper: "Korayem, Fig. 5",
            description: "joint displacements at the 14 points of the wheelchair-propulsion arc",
            run: run_joints,
        },
        crate::dynamics::torque_figure_spec(),
    ]
}

fn compute_err(e: ArmError) -> FigureError {
    FigureError::Compute(e.to_string())
}

/// Runs `$body` with `$chain: SerialChain<N>` built from the design for its joint count.
macro_rules! with_chain {
    ($design:expr, |$chain:ident| $body:expr) => {{
        let spec = &$design.chain;
        match spec.dof() {
            1 => {
                let $chain = spec.build::<1>().map_err(compute_err)?;
                $body
            }
            2 => {
                let $chain = spec.build::<2>().map_err(compute_err)?;
                $body
            }
            3 => {
                let $chain = spec.build::<3>().map_err(compute_err)?;
                $body
            }
            4 => {
                let $chain = spec.build::<4>().map_err(compute_err)?;
                $body
            }
            5 => {
                let $chain = spec.build::<5>().map_err(compute_err)?;
                $body
            }
            6 => {
                let $chain = spec.build::<6>().map_err(compute_err)?;
                $body
            }
            7 => {
                let $chain = spec.build::<7>().map_err(compute_err)?;
                $body
            }
            8 => {
                let $chain = spec.build::<8>().map_err(compute_err)?;
                $body
            }
            n => Err(FigureError::Design {
                path: String::new(),
                message: format!("chain has {n} joints; 1 to 8 supported"),
            }),
        }
    }};
}

fn design(ctx: &FigureContext) -> Result<KinematicsDesign, FigureError> {
    ctx.design_or(KinematicsDesign::default)
}

fn workspace_spec(
    ctx: &FigureContext,
    torso: Torso,
    samples: usize,
    coarsest: f64,
    levels: usize,
) -> WorkspaceSpec {
    let _ = ctx;
    WorkspaceSpec { samples, coarsest_voxel_m: coarsest, levels, torso, section_z_m: 0.0 }
}

fn run_plan(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    let (samples, voxel) = ctx.resolution.pick((200_000, 0.04), (4_000_000, 0.02));
    with_chain!(d, |chain| plan_figure(&chain, &workspace_spec(ctx, d.torso, samples, voxel, 1)))
}

fn plan_figure<const N: usize>(chain: &SerialChain<N>, spec: &WorkspaceSpec) -> Result<Figure, FigureError> {
    let w = workspace::sweep(chain, spec).map_err(compute_err)?;
    let mut table = Table::new(vec![
        Column::new("x", "m", 3),
        Column::new("y", "m", 3),
        Column::new("with_torso", "1", 0),
    ]);
    for (x, y, t) in workspace::plan_section(&w, 0, spec.section_z_m) {
        table.push(vec![x.into(), y.into(), Value::Int(i64::from(t))])?;
    }
    let plot = Plot {
        title: format!("Wrist workspace, section z = {:.2} m (plan view)", spec.section_z_m),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        series: vec![
            Series {
                label: "no torso".into(),
                x: 0,
                y: 1,
                style: SeriesStyle::Points,
                filter: Some((2, Value::Int(0))),
            },
            Series {
                label: "clear of torso".into(),
                x: 0,
                y: 1,
                style: SeriesStyle::Points,
                filter: Some((2, Value::Int(1))),
            },
        ],
        equal_axes: true,
    };
    let e = w.bbox_free.extent();
    let note = format!("{} samples, voxel {} m", spec.samples, spec.free_voxel());
    let headlines = vec![
        Headline::new("bounding box x extent", e.x, "m", &note),
        Headline::new("bounding box y extent", e.y, "m", &note),
        Headline::new("bounding box z extent", e.z, "m", &note),
        Headline::new("bounding box x max", w.bbox_free.max.x, "m", "reach 0.11 + 0.27 + 0.23 m along +x"),
        Headline::new("samples clear of the torso", w.clear as f64 / w.samples as f64, "1", &note),
    ];
    Ok(Figure { table, plot: Some(plot), headlines })
}

impl WorkspaceSpec {
    fn free_voxel(&self) -> f64 {
        self.coarsest_voxel_m / f64::powi(2.0, self.levels as i32 - 1)
    }
}

fn run_volume(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    let (counts, coarsest, levels): (Vec<usize>, f64, usize) = match ctx.resolution {
        Resolution::Snapshot => (vec![25_000, 50_000, 100_000], 0.08, 2),
        Resolution::Full => (vec![1_000_000, 2_000_000, 4_000_000, 8_000_000, 16_000_000], 0.04, 3),
    };
    with_chain!(d, |chain| volume_figure(&chain, &workspace_spec(ctx, d.torso, 1, coarsest, levels), &counts))
}

fn volume_figure<const N: usize>(
    chain: &SerialChain<N>,
    spec: &WorkspaceSpec,
    counts: &[usize],
) -> Result<Figure, FigureError> {
    let rows = workspace::convergence(chain, spec, counts).map_err(compute_err)?;
    let n_max = counts.last().copied().unwrap_or(1);
    let bbox = workspace::sweep(chain, &WorkspaceSpec { samples: n_max.min(1_000_000), levels: 1, ..*spec })
        .map_err(compute_err)?
        .bbox_free;
    let mc_points = if n_max >= 1_000_000 { 32_000 } else { 400 };
    let (mc, mc_se) = workspace::monte_carlo_volume(chain, &bbox, mc_points, 1e-9).map_err(compute_err)?;
    let mut table = Table::new(vec![
        Column::new("samples", "1", 0),
        Column::new("voxel", "m", 3),
        Column::new("volume_free", "m^3", 4),
        Column::new("volume_torso", "m^3", 4),
    ]);
    for r in &rows {
        table.push(vec![
            r.samples.into(),
            r.voxel_m.into(),
            r.volume_free_m3.into(),
            r.volume_torso_m3.into(),
        ])?;
    }
    let sizes: Vec<f64> = rows.iter().filter(|r| r.samples == counts[0]).map(|r| r.voxel_m).collect();
    let series = sizes
        .iter()
        .flat_map(|&h| {
            [
                Series {
                    label: format!("free, voxel {h} m"),
                    x: 0,
                    y: 2,
                    style: SeriesStyle::Line,
                    filter: Some((1, Value::Num(h))),
                },
                Series {
                    label: format!("torso, voxel {h} m"),
                    x: 0,
                    y: 3,
                    style: SeriesStyle::Line,
                    filter: Some((1, Value::Num(h))),
                },
            ]
        })
        .collect();
    let plot = Plot {
        title: "Wrist workspace volume: convergence".into(),
        x_label: "joint samples".into(),
        y_label: "volume (m^3)".into(),
        series,
        equal_axes: false,
    };
    let mut headlines = Vec::new();
    match workspace::converged_volume(&rows, 0.01) {
        Some((h, vf, vt, cf, ct)) => {
            let note = format!(
                "voxel {h} m at {} samples; doubling the samples changed it by {:.2}% (free) and {:.2}% (torso); \
                 a voxel volume overestimates by a boundary layer of order h x area",
                counts.last().copied().unwrap_or(0),
                100.0 * cf,
                100.0 * ct
            );
            headlines.push(Headline::new("workspace volume without torso", vf, "m^3", &note));
            headlines.push(Headline::new("workspace volume with torso", vt, "m^3", &note));
        }
        None => headlines.push(Headline::new(
            "workspace volume converged",
            0.0,
            "1",
            "no voxel size converged to 1% at these sample counts: no volume is quoted",
        )),
    }
    headlines.push(Headline::new(
        "workspace volume without torso, Monte-Carlo through the IK",
        mc,
        "m^3",
        &format!("{mc_points} Halton points of the bounding box, standard error {mc_se:.4} m^3; errs low where the IK misses"),
    ));
    let top: Vec<&workspace::ConvergenceRow> = rows.iter().filter(|r| r.samples == n_max).collect();
    if let [coarse, fine, ..] = top.as_slice() {
        headlines.push(Headline::new(
            "workspace volume without torso, Richardson h -> 0 from the two coarsest voxels",
            2.0 * fine.volume_free_m3 - coarse.volume_free_m3,
            "m^3",
            &format!(
                "2 V({}) - V({}) at {n_max} samples, assuming an O(h) boundary layer",
                fine.voxel_m, coarse.voxel_m
            ),
        ));
    }
    Ok(Figure { table, plot: Some(plot), headlines })
}

fn run_joints(ctx: &FigureContext) -> Result<Figure, FigureError> {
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
