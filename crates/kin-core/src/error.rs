//! The error type of kin-core: every check of caller input names the value and the valid range.

use crate::input::{InputError, Sci};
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
