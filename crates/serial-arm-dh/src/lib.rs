//! # serial-arm-dh
//!
//! General serial DH chains, and on top of them Korayem's 6-DOF human shoulder-elbow model
//! ("Kinematics and dynamic modelling of the human shoulder").
//!
//! **General below, paper above.** The general part, usable for any DH chain without touching
//! the paper's model, is [`chain`] (forward kinematics, Jacobians, chain files), [`trig`],
//! [`sampling`], [`inverse`] (numerical inverse kinematics), [`path_search`] (the joint path
//! through a list of points with the smallest largest step), [`dynamics`] (Lagrange, RNEA,
//! CRBA, forward dynamics), [`urdf`] and [`workspace`] (the reachable-workspace sweep). None of
//! them imports [`korayem`] (a test, `tests/layering.rs`, fails if one does). The paper's
//! model, its closed-form inverse kinematics, anthropometry, propulsion path, torques and
//! figures live in [`korayem`]. Interpretation decisions: `docs/errata.md`.
//!
//! | paper | what | here |
//! |---|---|---|
//! | Table 1, Eq. (3-1) | DH parameters and link matrices (reconciled: the matrices) | [`korayem::model::KorayemGeometry::links`], [`korayem::model::arm`] |
//! | Eq. (3-2) | `T_6^0`, forward kinematics | [`chain::SerialChain::end_pose`], [`chain::SerialChain::forward`] (every frame) |
//! | — | geometric Jacobian and its time derivative | [`chain::SerialChain::jacobian`], [`chain::SerialChain::jacobian_dot`] |
//! | Eqs. (3-3)-(3-11) | geometric inverse kinematics, all branches | [`korayem::closed_form::closed_form`] (steps `theta6_eq_3_4`, `theta1_eq_3_5`, `theta2_eq_3_6` inside) |
//! | Sec. "Simulation" | wrist-position IK of the redundant arm | [`inverse::solve_position`] (nearest a seed), [`inverse::solve_pose`] |
//! | Eq. (4-1), Table 2 | joint ranges, base position | [`korayem::model::RANGES_DEG`], [`korayem::model::limits`], [`korayem::model::base_position`] |
//! | Figs. 3-4 | reachable workspace, torso, volume | [`workspace::sweep`], [`workspace::Torso`], [`korayem::model::torso`], [`workspace::convergence`], [`workspace::membership_survey`] (the volume through the IK), [`workspace::close`] (the voxels the samples missed) |
//! | Fig. 5 | joint displacements along the propulsion arc | [`korayem::path::PropulsionPath`], [`korayem::path::JointTrajectory`] |
//! | Fig. 5 (issue 11) | the joints at the arc's points on the smoothest IK branch | [`path_search::smoothest_path`] (general), [`korayem::branch::smoothest_knots`] |
//! | Eq. (5-1) | dynamics of a DH chain | [`dynamics`] |
//! | Fig. 7 | torques along the path | [`korayem::torques`], [`korayem::anthropometry`] |
//! | — | figures for `cargo xtask figures` | [`korayem::figures::figures`] |
//!
//! Fast paths: forward kinematics uses [`trig::sin_cos_array`] (agrees with libm to 1e-15) and
//! stack matrices only; nothing in [`chain`] allocates.
//!
//! ```
//! use serial_arm_dh::{inverse, korayem};
//! let arm = korayem::arm();
//! let q = korayem::base_position();
//! let wrist = arm.end_pose(&q).unwrap().translation; // (0.11, 0, 0.50) m: the straight arm
//! let sol = inverse::solve_position(&arm, &(wrist - nalgebra::Vector3::new(0.0, 0.1, 0.1)), &q,
//!     &inverse::IkParams::default()).unwrap();
//! assert!(arm.within_limits(&sol.joints));
//! ```

// The project writes comparisons so that NaN fails them, `!(x <= tol)`: that is the point.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod chain;
pub mod dynamics;
pub mod error;
pub mod inverse;
pub mod korayem;
pub mod path_search;
pub mod sampling;
/// The fast `sin_cos` of the kinematic kernels, now in kin-core (re-exported for compatibility).
pub use kin_core::trig;
pub mod urdf;
pub mod workspace;

pub use chain::{ChainSpec, Frames, JointLimits, JointSpec, Pose, SerialChain};
pub use error::{ArmError, Result};
