//! # serial-arm-dh
//!
//! General serial DH chains and Korayem's 6-DOF human shoulder-elbow model ("Kinematics and
//! dynamic modelling of the human shoulder"): forward and inverse kinematics, the reachable
//! workspace of the wrist, the wheelchair-propulsion path, Lagrangian and Newton-Euler dynamics,
//! URDF. Interpretation decisions: `docs/errata.md` (kinematics) and
//! `docs/errata.md` (dynamics).
//!
//! | paper | what | here |
//! |---|---|---|
//! | Table 1, Eq. (3-1) | DH parameters and link matrices (reconciled: the matrices) | [`korayem::KorayemGeometry::links`], [`korayem::arm`] |
//! | Eq. (3-2) | `T_6^0`, forward kinematics | [`chain::SerialChain::end_pose`], [`chain::SerialChain::forward`] (every frame) |
//! | — | geometric Jacobian and its time derivative | [`chain::SerialChain::jacobian`], [`chain::SerialChain::jacobian_dot`] |
//! | Eqs. (3-3)-(3-11) | geometric inverse kinematics, all branches | [`inverse::closed_form`] ([`inverse::theta6_eq_3_4`], [`inverse::theta1_eq_3_5`], [`inverse::theta2_eq_3_6`]) |
//! | Sec. "Simulation" | wrist-position IK of the redundant arm | [`inverse::solve_position`] (nearest a seed), [`inverse::solve_pose`] |
//! | Eq. (4-1), Table 2 | joint ranges, base position | [`korayem::RANGES_DEG`], [`korayem::limits`], [`korayem::base_position`] |
//! | Figs. 3-4 | reachable workspace, torso, volume | [`workspace::sweep`], [`workspace::Torso`], [`workspace::convergence`] |
//! | Fig. 5 | joint displacements along the propulsion arc | [`path::PropulsionPath`], [`path::JointTrajectory`] |
//! | Eq. (5-1), Fig. 7 | dynamics along the path | [`dynamics`] |
//! | — | figures for `cargo xtask figures` | [`figures::figures`] |
//!
//! Fast paths: forward kinematics uses [`trig::sin_cos_array`] (agrees with libm to 1e-15) and
//! stack matrices only; nothing in [`chain`] allocates.
//!
//! ```
//! use serial_arm_dh::{korayem, inverse};
//! let arm = korayem::arm();
//! let q = korayem::base_position();
//! let wrist = arm.end_pose(&q).unwrap().translation; // (0.11, 0, 0.50) m: the straight arm
//! let sol = inverse::solve_position(&arm, &(wrist - nalgebra::Vector3::new(0.0, 0.1, 0.1)), &q,
//!     &inverse::IkParams::default()).unwrap();
//! assert!(arm.within_limits(&sol.joints));
//! ```

pub mod anthropometry;
pub mod chain;
pub mod dynamics;
pub mod error;
pub mod figures;
pub mod inverse;
pub mod korayem;
pub mod metrics;
pub mod path;
pub mod sampling;
pub mod trig;
pub mod urdf;
pub mod workspace;

pub use chain::{ChainSpec, Frames, JointLimits, JointSpec, Pose, SerialChain};
pub use error::{ArmError, Result};
