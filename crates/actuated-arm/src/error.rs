//! The error type of actuated-arm: every rejected input names the value and the valid range.

use kin_core::KinError;
use kin_core::input::{InputError, Sci};
use thiserror::Error;

/// Something actuated-arm cannot compute, or a design it rejects.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ArmError {
    /// Caller input that is non-finite, out of its valid range or an invalid count.
    #[error(transparent)]
    Input(#[from] InputError),
    /// A design whose numbers are each valid but which is inconsistent (crossed stroke limits,
    /// coincident attachment points, an attachment point on a rotation centre, ...).
    #[error("design value {field} = {} is invalid: {requirement}", Sci(*value))]
    InvalidDesign {
        /// Which field of the design (for example `"shoulder.stroke.max_mm"`).
        field: String,
        /// The value given.
        value: f64,
        /// What it must satisfy.
        requirement: &'static str,
    },
    /// An actuator length outside the actuator's stroke.
    #[error(
        "{actuator} length {} mm is outside its stroke [{}, {}] mm",
        Sci(*length_mm), Sci(*min_mm), Sci(*max_mm)
    )]
    OutOfStroke {
        /// Which actuator (`"S1"`, `"L1"`, ...).
        actuator: &'static str,
        /// The length given (mm).
        length_mm: f64,
        /// Shortest length (mm).
        min_mm: f64,
        /// Longest length (mm).
        max_mm: f64,
    },
    /// A length that no joint angle inside the joint's allowed range produces.
    #[error(
        "{actuator} length {} mm is reached by no angle in the joint range [{}, {}] deg",
        Sci(*length_mm), Sci(*min_deg), Sci(*max_deg)
    )]
    NoAngleInRange {
        /// Which actuator.
        actuator: &'static str,
        /// The length given (mm).
        length_mm: f64,
        /// Lower end of the joint range (deg).
        min_deg: f64,
        /// Upper end of the joint range (deg).
        max_deg: f64,
    },
    /// A length reached by two angles of the joint range (the map folds back): the caller must
    /// choose, e.g. with [`crate::revolute::LinearDrive::angles_from_length`].
    #[error(
        "{actuator} length {} mm is reached by two angles, {} and {} deg",
        Sci(*length_mm), Sci(*first_deg), Sci(*second_deg)
    )]
    AmbiguousAngle {
        /// Which actuator.
        actuator: &'static str,
        /// The length given (mm).
        length_mm: f64,
        /// One root (deg).
        first_deg: f64,
        /// The other root (deg).
        second_deg: f64,
    },
    /// A joint angle outside the joint's allowed range.
    #[error(
        "{joint} angle {} deg is outside its range [{}, {}] deg",
        Sci(*angle_deg), Sci(*min_deg), Sci(*max_deg)
    )]
    AngleOutOfRange {
        /// Which joint.
        joint: &'static str,
        /// The angle given (deg).
        angle_deg: f64,
        /// Lower end (deg).
        min_deg: f64,
        /// Upper end (deg).
        max_deg: f64,
    },
    /// The two elbow actuators disagree: L2 is not the length L1's angle implies.
    #[error(
        "elbow actuators disagree: L1 = {} mm puts the elbow at {} deg, where L2 must be {} mm, not {} mm",
        Sci(*l1_mm), Sci(*angle_deg), Sci(*l2_expected_mm), Sci(*l2_mm)
    )]
    ElbowMismatch {
        /// The L1 length given (mm).
        l1_mm: f64,
        /// The elbow angle L1 implies (deg).
        angle_deg: f64,
        /// The L2 length that angle implies (mm).
        l2_expected_mm: f64,
        /// The L2 length given (mm).
        l2_mm: f64,
    },
    /// Shoulder lengths for which no real assembly exists.
    #[error("shoulder lengths ({}, {}, {}) mm have no real assembly", Sci(*s1_mm), Sci(*s2_mm), Sci(*s3_mm))]
    NotAssemblable {
        /// S1 (mm).
        s1_mm: f64,
        /// S2 (mm).
        s2_mm: f64,
        /// S3 (mm).
        s3_mm: f64,
    },
    /// A goal whose wrist centre is too near or too far from the shoulder for the chain.
    #[error(
        "goal unreachable: wrist centre at {} mm from the shoulder, reachable [{}, {}] mm",
        Sci(*distance_mm), Sci(*min_mm), Sci(*max_mm)
    )]
    Unreachable {
        /// Distance of the goal's wrist centre from the shoulder centre (mm).
        distance_mm: f64,
        /// Nearest reachable distance (mm).
        min_mm: f64,
        /// Farthest reachable distance (mm).
        max_mm: f64,
    },
    /// A goal at a reachable distance that no joint solution attains within the joint ranges
    /// (for example an elbow angle outside the allowed elbow range).
    #[error("no inverse-kinematics solution: {reason}")]
    NoInverseSolution {
        /// Why no candidate survived.
        reason: &'static str,
    },
    /// An iterative solver did not converge.
    #[error("{what} did not converge: residual {} after {iterations} iterations", Sci(*residual))]
    NotConverged {
        /// Which solver.
        what: &'static str,
        /// Iterations taken.
        iterations: usize,
        /// The final residual.
        residual: f64,
    },
    /// A computation on valid input whose result is not finite (an overflow).
    #[error("{what} is not finite for this input (an overflow)")]
    NonFiniteResult {
        /// Which result.
        what: &'static str,
    },
    /// A kin-core routine failed on valid input (degenerate geometry, crossed solver bounds, a
    /// non-finite residual).
    #[error("shared kinematics routine failed: {0}")]
    Kin(KinError),
}

impl From<KinError> for ArmError {
    /// One condition, one variant: kin-core's input errors become [`ArmError::Input`], its
    /// non-convergence [`ArmError::NotConverged`], the rest [`ArmError::Kin`].
    fn from(e: KinError) -> Self {
        match e {
            KinError::Input(i) => ArmError::Input(i),
            KinError::NotConverged { what, iterations, residual } => {
                ArmError::NotConverged { what, iterations, residual }
            }
            other => ArmError::Kin(other),
        }
    }
}

/// Result alias of actuated-arm.
pub type Result<T, E = ArmError> = core::result::Result<T, E>;

/// Checks that every number of an output is finite ("`Ok` means finite").
#[inline]
pub(crate) fn finite_output(what: &'static str, values: &[f64]) -> Result<()> {
    if values.iter().all(|v| v.is_finite()) { Ok(()) } else { Err(ArmError::NonFiniteResult { what }) }
}

/// Checks that a matrix is a rotation: every entry finite, orthonormal to 1e-9, determinant +1.
pub(crate) fn check_rotation(name: &'static str, r: &nalgebra::Rotation3<f64>) -> Result<()> {
    let m = r.matrix();
    kin_core::input::finite_all(name, m.as_slice())?;
    let err = (m.transpose() * m - nalgebra::Matrix3::identity()).norm();
    kin_core::input::in_range("rotation orthonormality error", err, 0.0, 1e-9)?;
    kin_core::input::in_range("rotation determinant", m.determinant(), 0.5, 1.5)?;
    Ok(())
}
