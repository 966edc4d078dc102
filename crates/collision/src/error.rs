//! The error type of the collision crate: every rejected input names the value and the valid range.

use kin_core::input::{self, InputError, Sci};
use thiserror::Error;

/// An input the collision queries cannot work with.
///
/// Every variant names the offending quantity and its value, so that a message read in a log is
/// enough to find the bad input.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum CollisionError {
    /// A coordinate or length that is NaN, infinite or beyond [`crate::MAX_COORDINATE`] (so large
    /// that squared lengths could overflow).
    #[error(transparent)]
    Input(#[from] InputError),
    /// A pose's rotation quaternion is not of unit length.
    #[error("the rotation of {what} has quaternion norm {}, not 1 (within 1e-6)", Sci(*norm))]
    NonUnitRotation {
        /// Which pose.
        what: String,
        /// The norm found.
        norm: f64,
    },
    /// A radius, half-height or semi-axis is negative (or zero where a solid needs extent).
    #[error("{what} of body `{body}` = {} is invalid: must be {requirement}", Sci(*value))]
    InvalidDimension {
        /// The body the dimension belongs to (empty for a bare shape).
        body: String,
        /// Which dimension (for example `"radius (m)"`).
        what: &'static str,
        /// The value given.
        value: f64,
        /// The valid range in words (for example `">= 0 and finite"`).
        requirement: &'static str,
    },
    /// A convex shape could not be built (for example a hull of coplanar points).
    #[error("convex shape of body `{body}` could not be built: {reason}")]
    DegenerateShape {
        /// The body.
        body: String,
        /// Why.
        reason: String,
    },
}

/// Result alias of the collision crate.
pub type Result<T, E = CollisionError> = core::result::Result<T, E>;

/// Largest coordinate or length magnitude accepted by the checked entry points (in the caller's
/// unit): far beyond any mechanism, and small enough that squared lengths and GJK's dot products
/// stay finite.
pub const MAX_COORDINATE: f64 = 1e9;

/// Checks that all three coordinates of `v` are finite and within [`MAX_COORDINATE`]; `what`
/// names the vector in the error, with the coordinate's index.
#[inline]
pub(crate) fn check_vector(what: &'static str, v: &nalgebra::Vector3<f64>) -> Result<()> {
    input::bounded_all(what, v.as_slice(), MAX_COORDINATE)?;
    Ok(())
}
