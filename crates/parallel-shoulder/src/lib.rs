//! # parallel-shoulder
//!
//! The 4-DOF fully parallel humanoid shoulder of Lenarčič, Stanišić and Parenti-Castelli,
//! "Kinematic design of a humanoid robotic shoulder complex": three outer extendable legs on
//! spherical joints and a central extendable leg with the spherical joint C, giving the platform
//! three rotations and, through the control law of Eq. (13), a coupled translation.
//!
//! The main task, a controller's round trip: the four actuator lengths of a platform orientation
//! (inverse kinematics), then back from the lengths to the one assembly in the workspace (direct
//! kinematics):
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
//!
//! | paper | what | where |
//! |---|---|---|
//! | Tb. 4, Eqs. (4)-(6), Fig. 4 | design (serde), derived a, l0min, l0max, the \|OG\| check | [`design::Design`], [`design::Mechanism`] |
//! | Eqs. (8)-(10), Fig. 5 | attachment points | [`design::Mechanism::base_points`], [`design::Mechanism::platform_points`] |
//! | Eqs. (7), (11)-(12), (14) | inverse kinematics | [`design::Mechanism::inverse`], [`inverse::PlatformAngles`] |
//! | Eq. (13), Fig. 4 | control law and its inverse, \|OG\|, link inclination s | [`control_law`]: [`design::Mechanism::central_length`], [`design::Mechanism::inclination_from_central_length`], [`design::Mechanism::link_inclination`] |
//! | Eqs. (15)-(18) | Jacobian, l0 fixed (as printed) or total | [`design::Mechanism::jacobian`], [`jacobian::CentralLeg`] |
//! | Eq. (19) | angular velocity from leg rates | [`design::Mechanism::angular_velocity`], [`jacobian::euler_rate_matrix`] |
//! | Sec. 4 | singularity measures | [`jacobian::Conditioning`] |
//! | Sec. 6 ("no singularity in the workspace") | σ_min(J) over the workspace and its pose | [`design::Mechanism::singularity_margin`] |
//! | Eqs. (20)-(22), Fig. 6 | sensitivity norms | [`sensitivity::SensitivityNorms`] |
//! | Eq. (23), Fig. 7 | leg ranges and overlap | [`survey::WorkspaceSurvey`] |
//! | Eqs. (25)-(30), Fig. 8 | leg distances (collision crate); Eqs. (28)-(29) read literally, to measure | [`interference`], [`interference::naive_clamped_distance`], [`design::Mechanism::naive_clamp_survey`] |
//! | Sec. 5 (direct kinematics) | every assembly, the one in the workspace, a tracker, the tally | [`direct`] |
//! | Sec. 4-5 ("the workspace") | our reading, configurable | [`workspace`] |
//! | Sec. 2, Tbs. 1-3, Eqs. (1)-(3), Fig. 1 | the human shoulder (serial model), human-to-platform map | [`human_shoulder`] |
//! | Figs. 4-5, Sec. 4-5 | parts, survey poses and workspace cloud for the 3D view | [`scene::scene`] |
//! | Figs. 6-8 | registered figures | [`figures`] |
//! | | exploration metrics, and the one registration every command uses | [`metrics`], [`registration::ParallelShoulder`] |
//! | (simulators) | MuJoCo MJCF with reference poses, the spanning tree as URDF | [`mjcf::export`], [`mjcf::urdf`] |
//!
//! Lengths are in units of h (the default `Design::h = 1`) or metres ([`design::Design::physical_model`],
//! h = 0.17 m); angles in radians. Interpretation decisions are in docs/errata.md.
//!
//! Modules depend downwards only: `error` < `design` < `control_law` < `inverse` < `workspace`,
//! `jacobian`, `interference` < `sensitivity`, `survey`, `direct`, `human_shoulder` < `figures`.
//! Caller input is checked at every public function ([`ShoulderError::Input`]) and every `Ok`
//! holds finite numbers.

pub mod control_law;
pub mod design;
pub mod direct;
pub mod error;
pub mod figures;
pub mod human_shoulder;
pub mod interference;
pub mod inverse;
pub mod jacobian;
pub mod metrics;
pub mod mjcf;
pub mod registration;
pub mod scene;
pub mod sensitivity;
pub mod survey;
pub mod workspace;

pub use error::{Result, ShoulderError};
