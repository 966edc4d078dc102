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
//! | Sec. IV-B table, `g_{i+1}^i` | equivalent serial chain (modified DH) | [`arm::SerialChain`] |
//! | Sec. IV-C, `g_T^s(d_S1, ..., d_L3)` | whole-arm forward kinematics | [`arm::Arm::forward_all`], [`arm::Arm::forward_near`] |
//! | Sec. VI | inverse kinematics to actuator lengths | [`arm::Arm::inverse`] |
//! | Figs. 3, 5, 7, 10, 12 | figures | [`figures`] |
//!
//! Units: millimetres and radians inside; degrees only in design files and tables (`_deg`).
//! Interpretation decisions are in `docs/errata.md`.

pub mod arm;
pub mod bodies;
pub mod design;
pub mod dexterity;
pub mod elbow;
pub mod error;
pub mod figures;
pub mod forward;
pub mod metrics;
pub mod revolute;
pub mod shoulder;
pub mod wrist;

pub use design::Design;
pub use error::{ArmError, Result};
