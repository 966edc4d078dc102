//! The simulator exports' general machinery: what every mechanism's MJCF and URDF builder (in
//! its own crate) is made of, naming no paper.
//!
//! | module | what |
//! |---|---|
//! | [`xml`] | the element builder: attributes in order, text escaped, numbers in their shortest round-trip form |
//! | [`mjcf`] | MJCF pieces: header, options, bodies, hinges, actuators, capsules, sites, cylinder inertias, keyframes by joint name, floor, lights, the `mount` body |
//! | [`leg`] | the telescopic leg of a closed loop: a housing on a ball, a rod on a slide, its tip tied by an `equality connect` |
//! | [`urdf`] | an MJCF body tree as URDF: the spanning tree, each ball as three continuous joints, the cut joints as `loop_closure` elements |
//!
//! A builder returns an [`Export`] (the MJCF text and, with `poses > 0`, the reference data
//! that `sim/` checks inside the simulators) or an [`ExportError`]; `Ok` means every number
//! written is finite ([`Export::checked`]).

pub mod leg;
pub mod mjcf;
pub mod urdf;
pub mod xml;

use std::error::Error as StdError;

use thiserror::Error;

/// Standard gravity (m/s²) written into every model.
pub const GRAVITY: f64 = 9.80665;

/// The largest number of reference poses or states one call writes.
pub const MAX_POSES: usize = 10_000;

/// The most commanded poses one call writes (each is a simulation of the dynamic check).
pub const MAX_COMMANDED: usize = 100;

/// The number of commanded poses for `poses` static ones: a fifth, at least one, at most
/// [`MAX_COMMANDED`].
///
/// ```
/// use workspace_sweep::export::commanded;
/// assert_eq!((commanded(1), commanded(100), commanded(10_000)), (1, 20, 100));
/// ```
pub fn commanded(poses: usize) -> usize {
    (poses / 5).clamp(1, MAX_COMMANDED)
}

/// Refuses more than [`MAX_POSES`] reference poses (before any work).
pub fn check_poses(poses: usize) -> Result<(), ExportError> {
    if poses > MAX_POSES {
        return Err(ExportError::TooManyPoses { value: poses, limit: MAX_POSES });
    }
    Ok(())
}

/// A boxed error of the crate an export calls (a design that does not build, a pose the
/// kinematics refuses).
pub type Source = Box<dyn StdError + Send + Sync>;

/// Why an export failed.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The design does not parse or does not build (the mechanism crate's error).
    #[error("design: {source}")]
    Design {
        /// The mechanism crate's (or the design file parser's) error.
        #[source]
        source: Source,
    },
    /// More reference poses asked for than one call writes.
    #[error("{value} reference poses is above the limit {limit}")]
    TooManyPoses {
        /// The number asked for.
        value: usize,
        /// [`MAX_POSES`].
        limit: usize,
    },
    /// The output would hold a NaN or an infinite number (a design that builds and still
    /// overflows, for example a huge size squared in an inertia).
    #[error("{what} would hold a non-finite number; check the design's magnitudes")]
    NonFinite {
        /// Which output (`the parallel-shoulder model`, `its reference data`, ...).
        what: String,
    },
    /// The kinematics refuses a pose the export needs.
    #[error("pose {pose}: {source}")]
    Pose {
        /// Which pose (`static 3`, `commanded 0 tracking step 12`, `keyframe home`, ...).
        pose: String,
        /// The mechanism crate's error.
        #[source]
        source: Source,
    },
    /// A pose the export needs has no solution of the kind it needs.
    #[error("pose {pose}: {reason}")]
    PoseNotFound {
        /// Which pose.
        pose: String,
        /// What is missing (`no assembly`, ...).
        reason: &'static str,
    },
    /// A leg or link direction that no frame can be turned onto (zero, not finite, or along
    /// -z, see [`mjcf::z_to`]).
    #[error(
        "cannot orient a leg along ({}, {}, {})",
        xml::num(direction[0]),
        xml::num(direction[1]),
        xml::num(direction[2])
    )]
    Direction {
        /// The direction.
        direction: [f64; 3],
    },
    /// A keyframe leaves a joint unset.
    #[error("keyframe {key}: joint {joint} unset")]
    KeyframeJointUnset {
        /// The keyframe.
        key: String,
        /// The joint.
        joint: String,
    },
    /// A keyframe gives a joint the wrong number of values (a ball takes 4, a hinge or slide 1).
    #[error("keyframe {key}: joint {joint} has {values} values, not {width}")]
    KeyframeJointWidth {
        /// The keyframe.
        key: String,
        /// The joint.
        joint: String,
        /// The number of values given.
        values: usize,
        /// The number the joint takes.
        width: usize,
    },
    /// JSON that does not convert (keyframe values, or the reference data as text).
    #[error("{what}: {source}")]
    Json {
        /// What was converted.
        what: String,
        /// serde_json's error.
        #[source]
        source: serde_json::Error,
    },
    /// An MJCF attribute the URDF converter reads is not a list of numbers.
    #[error("{element}: {key} = {value:?}: {source}")]
    AttributeNumber {
        /// The element's name.
        element: String,
        /// The attribute.
        key: String,
        /// Its text.
        value: String,
        /// The parser's error.
        #[source]
        source: std::num::ParseFloatError,
    },
    /// An MJCF attribute the URDF converter reads has the wrong count of numbers.
    #[error("{element} {key}: {count} numbers, not {expected}")]
    AttributeCount {
        /// The element's name.
        element: String,
        /// The attribute.
        key: String,
        /// The count found.
        count: usize,
        /// The count it takes.
        expected: usize,
    },
    /// An MJCF element the URDF converter needs lacks a part (a body without a name, an
    /// inertial without mass, a slide without a range, ...).
    #[error("{element} without {missing}")]
    Missing {
        /// The element (`a capsule`, `slide leg1_slide`, ...).
        element: String,
        /// What it lacks.
        missing: &'static str,
    },
    /// An MJCF structure with no URDF form here (a body with two joints, a free joint).
    #[error("{element}: {what} has no URDF form here")]
    NoUrdfForm {
        /// The element (`body base`, `joint j`).
        element: String,
        /// What has no form (`more than one joint`, `type free`).
        what: String,
    },
}

impl ExportError {
    /// A design error from the mechanism crate's (or the parser's) error.
    pub fn design(source: impl Into<Source>) -> Self {
        Self::Design { source: source.into() }
    }

    /// A closure turning the kinematics' error at `pose` into [`ExportError::Pose`].
    pub fn at_pose<E: Into<Source>>(pose: impl Into<String>) -> impl FnOnce(E) -> Self {
        let pose = pose.into();
        move |e| Self::Pose { pose, source: e.into() }
    }
}

/// One exported model: the MJCF text and, when asked for, the reference data as JSON.
#[derive(Debug, Clone, PartialEq)]
pub struct Export {
    /// The MJCF document.
    pub mjcf: String,
    /// The reference data for `sim/` (poses or dynamic states), when `poses > 0`.
    pub reference: Option<serde_json::Value>,
}

impl Export {
    /// The export, if every number it holds is finite (`what` names the model in the error):
    /// no `nan` token in the MJCF ([`xml::num`] writes one for a non-finite number) and no
    /// null or non-finite number in the reference data.
    pub fn checked(self, what: &str) -> Result<Self, ExportError> {
        if xml::holds_non_finite(&self.mjcf) {
            return Err(ExportError::NonFinite { what: format!("the {what} model") });
        }
        if self.reference.as_ref().is_some_and(|r| !json_numbers(r).iter().all(|x| x.is_finite())) {
            return Err(ExportError::NonFinite { what: format!("the {what} reference data") });
        }
        Ok(self)
    }

    /// Every number the export holds: the MJCF's numeric tokens ([`xml::numbers`]) and the
    /// reference data's numbers (a JSON null as NaN), for checks that an `Ok` is finite.
    pub fn numbers(&self) -> Vec<f64> {
        let mut out = xml::numbers(&self.mjcf);
        if let Some(r) = &self.reference {
            out.extend(json_numbers(r));
        }
        out
    }

    /// The reference data as one line of JSON, if there is any.
    pub fn reference_json(&self) -> Result<Option<String>, ExportError> {
        self.reference
            .as_ref()
            .map(serde_json::to_string)
            .transpose()
            .map_err(|source| ExportError::Json { what: "reference data".into(), source })
    }
}

/// Every number of a JSON value, in document order, a `null` as NaN (what a non-finite number
/// serialises to): for checks that a serialised output holds only finite numbers.
///
/// ```
/// let v = serde_json::json!({"a": [1.0, null], "b": {"c": 2}, "d": "x"});
/// let n = workspace_sweep::export::json_numbers(&v);
/// assert_eq!(n.len(), 3);
/// assert!(n[1].is_nan() && n[2] == 2.0);
/// ```
pub fn json_numbers(v: &serde_json::Value) -> Vec<f64> {
    fn walk(v: &serde_json::Value, out: &mut Vec<f64>) {
        match v {
            serde_json::Value::Null => out.push(f64::NAN),
            serde_json::Value::Number(n) => out.push(n.as_f64().unwrap_or(f64::NAN)),
            serde_json::Value::Array(a) => a.iter().for_each(|x| walk(x, out)),
            serde_json::Value::Object(o) => o.values().for_each(|x| walk(x, out)),
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(v, &mut out);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn huge_counts_and_non_finite_outputs_are_errors() {
        assert!(matches!(
            check_poses(MAX_POSES + 1),
            Err(ExportError::TooManyPoses { value, limit: MAX_POSES }) if value == MAX_POSES + 1
        ));
        assert!(check_poses(MAX_POSES).is_ok());
        let nan = Export { mjcf: "<a x=\"nan\"/>".into(), reference: None };
        assert!(matches!(nan.clone().checked("m"), Err(ExportError::NonFinite { .. })));
        let null =
            Export { mjcf: "<a x=\"1\"/>".into(), reference: Some(serde_json::json!({ "q": [1.0, null] })) };
        let err = null.clone().checked("m").unwrap_err().to_string();
        assert!(err.contains("the m reference data"), "{err}");
        let fine = Export { mjcf: "<a x=\"1\"/>".into(), reference: Some(serde_json::json!([0.5])) };
        assert_eq!(fine.numbers(), [1.0, 0.5]);
        assert!(null.numbers().iter().any(|x| x.is_nan()) && nan.numbers()[0].is_nan());
        assert_eq!(fine.checked("m").unwrap().reference_json().unwrap().as_deref(), Some("[0.5]"));
    }
}
