//! The error type of kin-core: every check of caller input names the value and the valid range.

use crate::input::{self, InputError, Sci};
use thiserror::Error;

/// An input that kin-core cannot work with.
///
/// Every variant names the offending quantity, its value and, where one exists, the valid range,
/// so that a message read in a log is enough to find the bad input.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KinError {
    /// Caller input that is non-finite, out of range or an invalid count.
    #[error(transparent)]
    Input(#[from] InputError),
    /// Lower and upper bounds are crossed.
    #[error("bounds of unknown {index} are crossed: lower {} > upper {}", Sci(*lower), Sci(*upper))]
    CrossedBounds {
        /// Index of the unknown.
        index: usize,
        /// Its lower bound.
        lower: f64,
        /// Its upper bound.
        upper: f64,
    },
    /// An iterative solver did not converge.
    #[error("{what} did not converge in {iterations} iterations (residual {})", Sci(*residual))]
    NotConverged {
        /// Which solver.
        what: &'static str,
        /// Iterations taken.
        iterations: usize,
        /// The final residual.
        residual: f64,
    },
    /// A residual evaluated at the starting point is NaN or infinite.
    #[error("the residual at the initial guess is not finite (|r|^2 = {})", Sci(*value))]
    NonFiniteResidual {
        /// The squared residual norm.
        value: f64,
    },
    /// A geometric construction is degenerate (coincident points, zero-length axis, ...).
    #[error("degenerate geometry: {0}")]
    Degenerate(&'static str),
}

/// Result alias of kin-core.
pub type Result<T, E = KinError> = core::result::Result<T, E>;

/// Checks that `value` is finite ([`input::finite`] as a [`KinError`]).
///
/// ```
/// assert!(kin_core::check_finite("l1 (m)", 0.3).is_ok());
/// let err = kin_core::check_finite("l1 (m)", f64::NAN).unwrap_err();
/// assert_eq!(err.to_string(), "l1 (m) must be finite, got NaN");
/// ```
#[inline]
pub fn check_finite(name: &'static str, value: f64) -> Result<f64> {
    Ok(input::finite(name, value)?)
}

/// Checks that `value` is finite and inside `[min, max]` ([`input::in_range`] as a [`KinError`]).
///
/// ```
/// use kin_core::{check_range, KinError};
/// assert_eq!(check_range("theta (rad)", 0.5, 0.0, 1.0), Ok(0.5));
/// assert!(matches!(check_range("theta (rad)", 2.0, 0.0, 1.0), Err(KinError::Input(_))));
/// ```
#[inline]
pub fn check_range(name: &'static str, value: f64, min: f64, max: f64) -> Result<f64> {
    Ok(input::in_range(name, value, min, max)?)
}

/// Checks that every entry of a slice is finite; the error names the first bad index.
#[inline]
pub fn check_all_finite(name: &'static str, values: &[f64]) -> Result<()> {
    Ok(input::finite_all(name, values)?)
}
