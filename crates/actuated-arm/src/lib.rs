//! # actuated-arm
//!
//! The closed-loop anthropomorphic arm of Suh, Deacon and Keller ("Design of an anthropomorphic
//! closed-loop chain manipulator"): a spherical shoulder driven by three linear actuators, an
//! elbow overconstrained by two, a wrist flexed by one plus a forearm servo.
//!
//! | paper | what | here |
//! |---|---|---|
//! | Sec. III-B, table | shoulder attachment points | [`design::ShoulderDesign`] |
//! | Sec. III-C / III-D, tables | elbow and wrist points, strokes | [`design::ElbowDesign`], [`design::WristDesign`] |
//! | Sec. III-B, `S_i = R_e^s r_i^e - r_i^s` | shoulder inverse kinematics | [`shoulder::Shoulder::lengths`] |
//! | Algorithm 1 | dexterity space over SO(3) | [`dexterity`] |
//! | Sec. IV-A, `f(ψ, θ, φ)`, LM | shoulder forward kinematics | [`forward::ShoulderForward`] |
//! | Sec. IV-B, `A cos²θ + ... + F = 0` | elbow / wrist angle from length | [`revolute::LinearDrive::angles_from_length`] |
//! | Sec. III-C, `L_1, L_2` | elbow, overconstrained | [`elbow::Elbow`] |
//! | Sec. III-D, `L_3` | wrist | [`wrist::Wrist`] |
//! | Sec. IV-B table, `g_{i+1}^i` | equivalent serial chain (modified DH, on serial-arm-dh's chain) | [`chain::EquivalentChain`] |
//! | Sec. IV-C, `g_T^s(d_S1, ..., d_L3)` | whole-arm forward kinematics | [`arm::Arm::forward_all`], [`arm::Arm::forward_near`] |
//! | Sec. VI | inverse kinematics to actuator lengths | [`arm::Arm::inverse`] (closed form [`chain::EquivalentChain::inverse`]) |
//! | Sec. III, Algorithm 1 | parts, dexterity rotations and elbow cloud for the 3D view | [`scene::scene`] |
//! | Figs. 3, 5, 7, 10, 12 | figures | [`figures`] |
//! | (simulators) | MuJoCo MJCF with reference poses, the spanning tree as URDF | [`mjcf::export`], [`mjcf::urdf`] |
//!
//! Units: millimetres and radians inside; degrees only in design files and tables (`_deg`).
//! Interpretation decisions are in `docs/errata.md`.
//!
//! The arm of the paper's design, an inverse-kinematics call and the dexterity estimate of
//! Algorithm 1 with default parameters:
//!
//! ```
//! use actuated_arm::arm::{Arm, JointAngles};
//! use actuated_arm::design::Design;
//! use actuated_arm::dexterity::{dexterity, DexterityParams};
//! let arm = Arm::new(&Design::default())?;
//! // A goal for the tool: where the elbow at -90°, the servo at 0.4 rad and the wrist at 10°
//! // put it with the shoulder turned by ZYX angles (0.3, 0.2, 0.1) rad.
//! let q = JointAngles {
//!     shoulder: kin_core::rotation::zyx(0.3, 0.2, 0.1),
//!     theta1: arm.theta1_of_elbow(-core::f64::consts::FRAC_PI_2)?,
//!     theta2: 0.4,
//!     theta3: arm.theta3_of_wrist(10f64.to_radians())?,
//! };
//! let goal = arm.chain().tool(&q)?;
//! let solutions = arm.inverse(&goal)?; // every actuator solution inside the strokes
//! assert!(solutions.iter().any(|s| (s.inputs.theta2 - 0.4).abs() < 1e-9));
//! let stroke = arm.shoulder().stroke();
//! assert!(solutions.iter().all(|s| s.inputs.shoulder_mm.iter().all(|&l| stroke.contains(l))));
//! // Algorithm 1 with the default parameters (10^6 Haar-random rotations).
//! let report = dexterity(arm.shoulder(), &DexterityParams::default())?;
//! assert!(report.fraction > 0.25 && report.fraction < 0.28); // about 26% of SO(3)
//! # Ok::<(), actuated_arm::ArmError>(())
//! ```

// The workspace writes comparisons so that NaN fails them: `!(x <= tol)`.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod arm;
pub mod bodies;
pub mod chain;
pub mod design;
pub mod dexterity;
pub mod elbow;
pub mod error;
pub mod figures;
pub mod forward;
pub mod max_tilt;
pub mod metrics;
pub mod mjcf;
pub mod registration;
pub mod revolute;
pub mod scene;
pub mod sensitivity;
pub mod shoulder;
pub mod wrist;

pub use design::Design;
pub use error::{ArmError, Result};
