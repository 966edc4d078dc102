//! # parallel-shoulder
//!
//! The 4-DOF fully parallel humanoid shoulder of Lenarčič, Stanišić and Parenti-Castelli,
//! "Kinematic design of a humanoid robotic shoulder complex": three outer extendable legs on
//! spherical joints and a central extendable leg with the spherical joint C, giving the platform
//! three rotations and, through the control law of Eq. (13), a coupled translation.
//!
//! | paper | what | where |
//! |---|---|---|
//! | Tb. 4, Eqs. (4)-(6), Fig. 4 | design (serde), derived a, l0min, l0max, the \|OG\| check | [`design::Design`], [`design::Mechanism`] |
//! | Eqs. (8)-(10), Fig. 5 | attachment points | [`design::Mechanism::base_points`], [`design::Mechanism::platform_points`] |
//! | Eqs. (7), (11)-(14) | inverse kinematics, control law and its inverse | [`design::Mechanism::inverse`], [`design::Mechanism::central_length`], [`design::Mechanism::inclination_from_central_length`] |
//! | Eqs. (15)-(18) | Jacobian, l0 fixed (as printed) or total | [`design::Mechanism::jacobian`], [`jacobian::CentralLeg`] |
//! | Eq. (19) | angular velocity from leg rates | [`design::Mechanism::angular_velocity`], [`jacobian::euler_rate_matrix`] |
//! | Sec. 4 | singularity measures | [`jacobian::Conditioning`] |
//! | Eqs. (20)-(22), Fig. 6 | sensitivity norms | [`sensitivity::SensitivityNorms`] |
//! | Eq. (23), Fig. 7 | leg ranges and overlap | [`survey::WorkspaceSurvey`] |
//! | Eqs. (25)-(30), Fig. 8 | leg distances (collision crate) | [`interference`] |
//! | Sec. 5 (direct kinematics) | every assembly, the one in the workspace, a tracker | [`direct`] |
//! | Sec. 4-5 ("the workspace") | our reading, configurable | [`workspace`] |
//! | Sec. 2, Tbs. 1-3, Eqs. (1)-(3), Fig. 1 | serial shoulder model, human-to-platform map | [`serial`] |
//! | Figs. 6-8 | registered figures | [`figures`] |
//!
//! Lengths are in units of h (the default `Design::h = 1`) or metres ([`design::Design::physical_model`],
//! h = 0.17 m); angles in radians. Interpretation decisions are in docs/errata.md.
//!
//! ```
//! use parallel_shoulder::{design::Design, inverse::PlatformAngles};
//! let m = Design::default().build()?; // Tb. 4, φ_R0 = -π/3
//! let pose = PlatformAngles::new(0.1, 0.2, m.phi_r0());
//! let lengths = m.inverse(&pose)?.actuators(); // [l0, l1, l2, l3]
//! let back = m.direct(lengths)?.unique_in_workspace().map(|s| s.angles);
//! assert!((back.unwrap().phi_a - 0.2).abs() < 1e-9);
//! # Ok::<(), parallel_shoulder::ShoulderError>(())
//! ```

pub mod design;
pub mod direct;
pub mod error;
pub mod figures;
pub mod interference;
pub mod inverse;
pub mod jacobian;
pub mod metrics;
pub mod sensitivity;
pub mod serial;
pub mod survey;
pub mod workspace;

pub use error::{Result, ShoulderError};
