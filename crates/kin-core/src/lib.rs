//! # kin-core: the geometry every mechanism crate shares
//!
//! One place for conventions, so that no crate re-derives a rotation locally.
//!
//! | module | what | source |
//! |---|---|---|
//! | [`rotation`] | elementary rotations and derivatives; Lenarčič's `T_F T_A T_R`; the standard ZYX; Suh's printed "ZYX" matrix (the transpose); Euler ↔ matrix ↔ quaternion | Lenarčič et al. Eq. (11); Suh et al. Sec. IV-A |
//! | [`dh`] | isometries; standard and modified (Craig) DH link transforms | Korayem Eq. (3-1) |
//! | [`so3`] | seeded uniform random rotations (Shoemake) and a Haar equal-measure grid | Suh et al. Algorithm 1 needs it |
//! | [`lm`] | bounded Levenberg-Marquardt, allocation-free | Suh et al. Sec. IV-A |
//! | [`poly`] | all complex roots of a real polynomial (Aberth-Ehrlich) | the eighth-degree univariates |
//! | [`spherical`] | every assembly of a three-leg spherical parallel wrist, and a Newton tracker | Innocenti and Parenti-Castelli 1993; used by both parallel mechanisms |
//! | [`fd`] | central finite differences, for checking analytic derivatives | |
//! | [`tol`] | the named tolerances tests use | |
//! | [`trig`] | a fast `sin_cos` (and its branch-free array form) agreeing with libm to 1e-15, for the kinematic kernels | FreeBSD msun |
//! | [`input`] | [`InputError`], the one input-error type of the workspace, and its checks | |
//! | [`error`] | [`KinError`]: input errors and failed constructions of this crate | |
//!
//! ## Conventions (the invariants)
//! * Radians and the papers' length units inside; degrees only at input and output, labelled `_deg`.
//! * Right-handed frames, active rotations on column vectors; `a_T_b` maps b-coordinates into a.
//! * Euler angle sets carry their order in the type name ([`rotation::EulerXyz`] is
//!   `Rx Ry Rz`, [`rotation::EulerZyx`] is `Rz Ry Rx`).
//!
//! ```
//! use kin_core::rotation::{lenarcic_platform, EulerXyz};
//! let r = lenarcic_platform(0.2, -0.1, 0.5);
//! let e = EulerXyz::from_rotation(&r);
//! assert!((e.x - 0.2).abs() < 1e-12 && (e.y + 0.1).abs() < 1e-12 && (e.z - 0.5).abs() < 1e-12);
//! ```

pub mod angle;
pub mod dh;
pub mod error;
pub mod fd;
pub mod input;
pub mod lm;
pub mod poly;
pub mod rotation;
pub mod so3;
pub mod spherical;
pub mod tol;
pub mod trig;

pub use angle::{angle_distance, deg_to_rad, rad_to_deg, wrap_to_pi};
pub use error::{KinError, Result};
pub use input::InputError;
