//! The figures of Korayem's paper, registered for `cargo xtask figures`.
//!
//! | id | paper | what |
//! |---|---|---|
//! | `korayem_fig3_plan` | Fig. 3 | plan-view section of the wrist workspace, without and with the torso |
//! | `korayem_fig4_volume` | Figs. 3-4 | workspace volume against sample count and voxel size; bounding box |
//! | `korayem_fig4_membership` | Figs. 3-4 | Monte-Carlo volume through the IK against the starts per point |
//! | `korayem_fig5_joints` | Fig. 5 | joint displacements at the 14 points of the propulsion arc, smoothest and continuation branches |
//! | `korayem_fig7_torques` | Fig. 7 | joint torques along the path ([`super::torques`]), on both IK branches |
//! | `korayem_time_law` | Fig. 7's experiment | peak torques against the push duration (the time law is assumed) |
//!
//! `--design FILE` takes a [`KinematicsDesign`] (TOML or JSON): any DH chain of 1 to 8 joints
//! (`[chain]`, see [`crate::chain::ChainSpec`]), optionally the torso, the workspace settings,
//! the path and the IK seed of its first point.

use serde::{Deserialize, Serialize};
use workspace_sweep::figure::{FigureContext, FigureError, FigureSpec};

use super::model;
use super::path::PropulsionPath;
use crate::chain::ChainSpec;
use crate::error::ArmError;
use crate::workspace::Torso;

/// A user's design for the kinematic figures.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct KinematicsDesign {
    /// The chain.
    pub chain: ChainSpec,
    /// The body (default: [`model::torso`], the assumed torso).
    #[serde(default = "model::torso")]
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
            chain: model::arm().to_spec(),
            torso: model::torso(),
            path: PropulsionPath::default(),
            seed: Some(model::BASE_POSITION_DEG.to_vec()),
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
            run: workspace::run_plan,
        },
        FigureSpec {
            id: "korayem_fig4_volume",
            mechanism: workspace_sweep::figure::Mechanism::SerialArmDh,
            paper: "Korayem, Figs. 3-4",
            description: "reachable-workspace volume of the wrist against joint samples and voxel size",
            run: workspace::run_volume,
        },
        FigureSpec {
            id: "korayem_fig4_membership",
            mechanism: workspace_sweep::figure::Mechanism::SerialArmDh,
            paper: "Korayem, Figs. 3-4",
            description: "Monte-Carlo volume of the wrist workspace against the IK starts per point (miss rate)",
            run: membership::run_membership,
        },
        FigureSpec {
            id: "korayem_fig5_joints",
            mechanism: workspace_sweep::figure::Mechanism::SerialArmDh,
            paper: "Korayem, Fig. 5",
            description: "joint displacements at the 14 points of the wheelchair-propulsion arc",
            run: joints::run_joints,
        },
        torque_figure_spec(),
        time_law_figure_spec(),
    ]
}

pub(crate) fn compute_err(e: ArmError) -> FigureError {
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

pub(crate) fn design(ctx: &FigureContext) -> Result<KinematicsDesign, FigureError> {
    ctx.design_or(KinematicsDesign::default)
}

mod joints;
mod membership;
mod time_law;
mod torques;
mod workspace;

pub use time_law::time_law_figure_spec;
pub use torques::{TorqueDesign, torque_figure_spec};
