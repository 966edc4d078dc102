//! Korayem's model of the human shoulder and elbow, built on the general chain, inverse
//! kinematics and dynamics of this crate (nothing below imports this module).
//!
//! | module | paper | what |
//! |---|---|---|
//! | [`design`] | — | the one design: geometry or a general chain, torso, body, path, rim force, seed |
//! | [`model`] | Table 1, Eqs. (3-1), (4-1), Table 2 | link lengths, the arm, joint ranges, base position, the assumed torso |
//! | [`closed_form`] | Eqs. (3-3)-(3-11) | the geometric inverse kinematics, all branches |
//! | [`path`] | Sec. "Simulation", Fig. 5 | the hand-rim arc, its time law and joint trajectory |
//! | [`branch`] | Sec. "Simulation", Fig. 5 | the joints at the 14 points on the smoothest IK branch |
//! | [`anthropometry`] | Sec. "Dynamics" | de Leva's segment parameters as link inertias |
//! | [`torques`] | Eq. (5-1), Fig. 7 | torques along the propulsion path |
//! | [`scene`] | — | the arm, the push and the workspace as scene data for the 3D view |
//! | [`urdf`] | — | Korayem's arm as URDF (with a z-up world link) |
//! | [`mjcf`] | — | Korayem's arm as MuJoCo MJCF, with reference states (our RNEA torques and CRBA mass matrix) |
//! | [`figures`] | Figs. 3, 4, 5, 7 | the figures for `cargo xtask figures` |

pub mod anthropometry;
pub mod branch;
pub mod closed_form;
pub mod design;
pub mod figures;
pub mod metrics;
pub mod mjcf;
pub mod model;
pub mod path;
pub mod registration;
pub mod scene;
pub mod torques;
pub mod urdf;

pub use design::Design;
pub use model::{
    BASE_POSITION_DEG, Joints, KorayemArm, KorayemGeometry, RANGES_DEG, arm, arm_with, base_position, limits,
    link_vectors, torso,
};

#[cfg(test)]
mod workspace_tests;
