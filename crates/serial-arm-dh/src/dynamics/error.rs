//! The error type of the dynamics and URDF modules.

use kin_core::input::{InputError, Sci};
use thiserror::Error;

use crate::error::ArmError;

/// An input the dynamics, anthropometry or URDF code cannot work with.
///
/// Every variant names the offending quantity and its value, and where one exists the valid
/// range, so that a message in a log is enough to find the bad input.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum DynamicsError {
    /// Caller input that is non-finite, out of range or an invalid count.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A link's mass is negative or not finite.
    #[error("link {link}: mass {} kg must be finite and in [0, 1e6]", Sci(*mass))]
    BadMass {
        /// Link index (0-based).
        link: usize,
        /// The mass given (kg).
        mass: f64,
    },
    /// A link's inertia tensor is not the inertia of a rigid body.
    #[error("link {link}: inertia tensor about the centre of mass is invalid: {reason}")]
    BadInertia {
        /// Link index (0-based).
        link: usize,
        /// Which condition fails (symmetry, positive semi-definiteness, triangle inequality).
        reason: String,
    },
    /// Two per-link lists do not have the same length, or a list has the wrong length.
    #[error("{what}: expected {expected} entries, got {got}")]
    LengthMismatch {
        /// Which list.
        what: &'static str,
        /// The length required.
        expected: usize,
        /// The length given.
        got: usize,
    },
    /// The joint-space mass matrix is not positive definite, so `H q̈ = b` has no unique solution.
    #[error(
        "the mass matrix is not positive definite at q = {q:?}: a configuration where massless \
         links let two joint axes coincide (gimbal lock of a spherical joint), or a chain whose \
         links carry no mass"
    )]
    SingularMassMatrix {
        /// The configuration (rad or m).
        q: Vec<f64>,
    },
    /// A computation from valid, finite input overflowed (for example the velocity terms at
    /// extreme joint rates).
    #[error("{what} overflowed: the result is not finite for this input")]
    Overflow {
        /// Which result.
        what: &'static str,
    },
    /// A body segment that cannot be placed on the chain (zero length, a transverse axis along
    /// the segment, a placement naming frames the chain does not have or that do not move with
    /// the carrying link).
    #[error("segment cannot be placed: {reason}")]
    Segment {
        /// What is wrong.
        reason: &'static str,
    },
    /// A kinematics error of this crate (an unreachable path point, a bad chain).
    #[error(transparent)]
    Kinematics(ArmError),
}

impl From<ArmError> for DynamicsError {
    /// `ArmError::Input` becomes [`DynamicsError::Input`] (one condition, one variant); the
    /// others are kept typed in [`DynamicsError::Kinematics`].
    fn from(e: ArmError) -> Self {
        match e {
            ArmError::Input(e) => DynamicsError::Input(e),
            other => DynamicsError::Kinematics(other),
        }
    }
}

/// Result alias of the dynamics module.
pub type Result<T, E = DynamicsError> = core::result::Result<T, E>;
