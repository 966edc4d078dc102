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
//! `--design FILE` takes the mechanism's one [`Design`] (TOML or JSON): every part optional.
//! With a general `chain` (a DH chain of 1 to 8 joints, [`crate::chain::ChainSpec`]) the
//! kinematic figures run on it and the two torque figures report that they do not apply
//! ([`FigureError::NotApplicable`]).

use workspace_sweep::figure::{FigureContext, FigureError, FigureSpec};

pub use super::design::Design;
use crate::error::ArmError;

/// Every figure of this crate, in the order `cargo xtask figures --list` shows them.
pub fn figures() -> Vec<FigureSpec> {
    vec![
        FigureSpec {
            id: "korayem_fig3_plan",
            paper: "Korayem, Fig. 3",
            description: "plan-view section (z = 0) of the wrist's reachable workspace, without and with the torso",
            run: workspace::run_plan,
        },
        FigureSpec {
            id: "korayem_fig4_volume",
            paper: "Korayem, Figs. 3-4",
            description: "reachable-workspace volume of the wrist against joint samples and voxel size",
            run: workspace::run_volume,
        },
        FigureSpec {
            id: "korayem_fig4_membership",
            paper: "Korayem, Figs. 3-4",
            description: "Monte-Carlo volume of the wrist workspace against the IK starts per point (miss rate)",
            run: membership::run_membership,
        },
        FigureSpec {
            id: "korayem_fig5_joints",
            paper: "Korayem, Fig. 5",
            description: "joint displacements at the 14 points of the wheelchair-propulsion arc",
            run: joints::run_joints,
        },
        torque_figure_spec(),
        time_law_figure_spec(),
    ]
}

pub(crate) fn compute_err(e: ArmError) -> FigureError {
    FigureError::compute(e)
}

/// Runs `$body` with `$chain: SerialChain<N>` built from the design for its joint count.
macro_rules! with_chain {
    ($design:expr, |$chain:ident| $body:expr) => {{
        let spec = $design.kinematic_chain().map_err(compute_err)?;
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

/// The design of `ctx` (the paper's without one).
pub(crate) fn design(ctx: &FigureContext) -> Result<Design, FigureError> {
    ctx.design_or(Design::default)
}

/// The design of `ctx` for a figure that needs Korayem's arm: a general chain does not apply.
pub(crate) fn korayem_design(ctx: &FigureContext) -> Result<Design, FigureError> {
    let d = design(ctx)?;
    if d.is_korayem_arm() {
        Ok(d)
    } else {
        Err(FigureError::NotApplicable(super::design::NEEDS_KORAYEM_ARM.into()))
    }
}

mod joints;
mod membership;
mod time_law;
mod torques;
mod workspace;

pub use time_law::time_law_figure_spec;
pub use torques::torque_figure_spec;
