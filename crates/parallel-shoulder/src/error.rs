//! The error type of parallel-shoulder: every variant says what happened and names the offending
//! values (floats in short form, [`kin_core::input::Sci`]).
//!
//! Caller input that is non-finite, out of range or an invalid count is one variant,
//! [`ShoulderError::Input`], whichever check found it: the crate's own checks and kin-core's
//! (through `From<KinError>`, which maps `KinError::Input(e)` to `Input(e)`), so `direct([NaN, 1,
//! 1, 1])` and `direct([1, NaN, 1, 1])` fail the same way.
//!
//! ```
//! use parallel_shoulder::{ShoulderError, design::Design};
//! let m = Design::default().build()?;
//! let a = m.direct([f64::NAN, 1.0, 1.0, 1.0]).unwrap_err();
//! let b = m.direct([0.5, f64::NAN, 1.0, 1.0]).unwrap_err();
//! assert!(matches!(a, ShoulderError::Input(_)) && matches!(b, ShoulderError::Input(_)));
//! # Ok::<(), ShoulderError>(())
//! ```

use kin_core::KinError;
use kin_core::input::{InputError, Sci};
use thiserror::Error;

/// An input the parallel shoulder cannot work with, or a computation that cannot succeed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ShoulderError {
    /// Caller input that is non-finite, out of range or an invalid count (parameter, index, value
    /// and valid range).
    #[error(transparent)]
    Input(#[from] InputError),
    /// The platform inclination limit does not exceed the shoulder-link inclination limit, so
    /// Eqs. (4)-(5) give no mechanism (Fig. 4 needs φ_max > s_max).
    #[error(
        "no mechanism for these limits: phi_max = {} rad must exceed s_max = {} rad (Fig. 4, Eqs. 4-5)",
        Sci(*phi_max),
        Sci(*s_max)
    )]
    InclinationLimits {
        /// The shoulder-link inclination limit s_max (rad).
        s_max: f64,
        /// The platform inclination limit φ_max (rad).
        phi_max: f64,
    },
    /// The central leg's derived stroke is empty: l0max = h - a must exceed l0min (Eqs. 5-6).
    #[error(
        "no stroke for the central leg: l0min = {} >= l0max = {} (Eqs. 5-6); reduce d or s_max",
        Sci(*l0_min),
        Sci(*l0_max)
    )]
    CentralLegRange {
        /// Eq. (5).
        l0_min: f64,
        /// Eq. (6).
        l0_max: f64,
    },
    /// The workspace's range of φ_R - φ_R0 is empty, crossed or a full turn or more.
    #[error(
        "empty workspace rotation range [{}, {}] rad: need min < max and max - min < 2 pi",
        Sci(*min),
        Sci(*max)
    )]
    EmptyRotationRange {
        /// Its lower end (rad).
        min: f64,
        /// Its upper end (rad).
        max: f64,
    },
    /// The Jacobian is singular (to working precision) at the given pose.
    #[error(
        "no angular velocity: the Jacobian is singular (smallest singular value {} below {})",
        Sci(*sigma_min),
        Sci(*threshold)
    )]
    Singular {
        /// The smallest singular value of J.
        sigma_min: f64,
        /// The threshold below which J is treated as singular.
        threshold: f64,
    },
    /// The singular-value decomposition of a Jacobian did not converge.
    #[error("no singular values: the SVD of the Jacobian did not converge in {iterations} sweeps")]
    SvdNotConverged {
        /// The sweeps allowed.
        iterations: usize,
    },
    /// No pose of a workspace survey gave finite singular values.
    #[error("no singular values over the workspace: none of its {samples} poses gave a finite SVD")]
    NoSingularValues {
        /// The poses swept.
        samples: usize,
    },
    /// The direct-kinematics tracker did not reach the given lengths from the previous pose.
    #[error(
        "the direct-kinematics tracker did not converge in {iterations} iterations (length residual {}); \
         solve all assemblies with `direct` instead",
        Sci(*residual)
    )]
    TrackerNotConverged {
        /// Newton iterations taken.
        iterations: usize,
        /// The final largest leg-length error (NaN when the iteration broke down).
        residual: f64,
    },
    /// The three-leg wrist about C is degenerate (kin-core's diagnosis).
    #[error("degenerate three-leg wrist about C: {0}")]
    DegenerateWrist(&'static str),
    /// Another failure inside kin-core's spherical-wrist solver.
    #[error("the spherical-wrist solver failed: {0}")]
    Wrist(KinError),
}

impl From<KinError> for ShoulderError {
    /// `KinError::Input(e)` becomes [`ShoulderError::Input`] (one condition, one variant); the
    /// tracker's non-convergence and a degenerate wrist get their own variants.
    fn from(e: KinError) -> Self {
        match e {
            KinError::Input(e) => Self::Input(e),
            KinError::NotConverged { iterations, residual, .. } => {
                Self::TrackerNotConverged { iterations, residual }
            }
            KinError::Degenerate(what) => Self::DegenerateWrist(what),
            other => Self::Wrist(other),
        }
    }
}

/// Result alias of this crate.
pub type Result<T, E = ShoulderError> = core::result::Result<T, E>;
