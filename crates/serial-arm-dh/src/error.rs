//! The error type of the kinematics half of this crate.

use kin_core::KinError;
use kin_core::input::{self, InputError, Sci};
use thiserror::Error;

/// Bad input or an impossible request in the chain, inverse-kinematics, workspace or path code.
///
/// Every variant names the offending value and, where one exists, the valid range.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ArmError {
    /// Caller input that is non-finite, out of range or an invalid count.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A joint value outside its limits.
    #[error("joint {joint} = {} is outside its limits [{}, {}] (rad or m)", Sci(*value), Sci(*lower), Sci(*upper))]
    OutOfLimits {
        /// Joint index (0-based).
        joint: usize,
        /// The value given.
        value: f64,
        /// Lower limit.
        lower: f64,
        /// Upper limit.
        upper: f64,
    },
    /// A chain description that cannot be used.
    #[error("invalid chain: {reason}")]
    InvalidChain {
        /// What is wrong, naming the joint and the field.
        reason: String,
    },
    /// The target cannot be reached within the joint limits.
    #[error(
        "no inverse-kinematics solution: target ({}, {}, {}) m lies {} m from the nearest reachable point \
         found, ({}, {}, {}) m",
        Sci(target[0]), Sci(target[1]), Sci(target[2]), Sci(*distance_m),
        Sci(nearest[0]), Sci(nearest[1]), Sci(nearest[2])
    )]
    Unreachable {
        /// The requested point (m).
        target: [f64; 3],
        /// The nearest reachable point the search found (m).
        nearest: [f64; 3],
        /// Distance from the target to that point (m): how far outside the workspace the target is
        /// (an upper bound, found by a multi-start bounded least-squares search).
        distance_m: f64,
    },
    /// A full-pose target cannot be reached within the joint limits.
    #[error(
        "no inverse-kinematics solution for the pose: best residual {} m in position and {} rad in orientation",
        Sci(*pos_err_m), Sci(*ang_err_rad)
    )]
    PoseUnreachable {
        /// Position error of the best configuration found (m).
        pos_err_m: f64,
        /// Orientation error of the best configuration found (rad).
        ang_err_rad: f64,
    },
    /// A computation from valid, finite input overflowed or lost all precision.
    #[error("{what} is not finite for this input (overflow or a degenerate configuration)")]
    Overflow {
        /// Which result.
        what: &'static str,
    },
    /// A kin-core solver failed for a reason other than bad input (no convergence, degenerate
    /// geometry, crossed bounds).
    #[error("numerical solver failed: {0}")]
    Solver(KinError),
}

impl From<KinError> for ArmError {
    /// `KinError::Input` becomes [`ArmError::Input`] (one condition, one variant); the others
    /// [`ArmError::Solver`].
    fn from(e: KinError) -> Self {
        match e {
            KinError::Input(e) => ArmError::Input(e),
            other => ArmError::Solver(other),
        }
    }
}

/// Result alias of the kinematics half of this crate.
pub type Result<T, E = ArmError> = core::result::Result<T, E>;

/// The largest length (m) or prismatic travel a chain, a target or a body may have: far beyond
/// any arm, and small enough that squares and sums of such values stay finite.
pub const MAX_LENGTH_M: f64 = 1e6;

/// Checks that `value` is finite and positive, at most [`MAX_LENGTH_M`] (a length in m, a
/// duration in s or a similar scale); the error names it and the valid range.
pub(crate) fn check_positive(name: &'static str, value: f64) -> Result<f64> {
    Ok(input::positive(name, value, MAX_LENGTH_M)?)
}

/// Checks that every entry of `values` is finite.
pub(crate) fn check_finite_all(name: &'static str, values: &[f64]) -> Result<()> {
    Ok(input::finite_all(name, values)?)
}
