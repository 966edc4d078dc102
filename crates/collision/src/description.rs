//! The serde description of a mechanism's bodies, so users can give their own actuator diameters,
//! torso size and clearances. It is a serde type only: reading a file (TOML or JSON) is the
//! caller's, through the workspace's one design parser (`workspace_sweep::figure::DesignFile`)
//! or any serde format. Lengths are in the caller's unit (the papers use metres); rotations in
//! radians.
//!
//! ```
//! let toml = r#"
//! frames = ["base", "platform"]
//! clearance = 0.005
//! ignore = [["leg1", "torso"]]
//!
//! [[bodies]]
//! kind = "strut"                  # a leg or linear actuator between two joint centres
//! name = "leg1"
//! radius = 0.012
//! from = { frame = "base", point = [0.1, 0.0, 0.0] }
//! to = { frame = "platform", point = [0.05, 0.0, 0.1] }
//!
//! [[bodies]]
//! kind = "rigid"
//! name = "torso"
//! frame = "base"
//! offset = { translation = [0.0, -0.25, 0.0] }
//! shape = { type = "elliptic_cylinder", semi_axis_x = 0.15, semi_axis_y = 0.10, half_height = 0.3 }
//!
//! [[clearances]]
//! a = "leg1"
//! b = "torso"
//! clearance = 0.0
//! "#;
//! let spec: collision::BodyModelSpec = toml::from_str(toml).unwrap();
//! let model = collision::BodyModel::from_spec(&spec).unwrap();
//! assert_eq!(model.bodies().len(), 2);
//! assert_eq!(model.pairs().len(), 0); // the only pair is ignored
//! ```

use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{CollisionError, Result};
use crate::shape::Shape;

/// A mechanism's bodies: the frames they hang on, the bodies, the ignored pairs and clearances.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyModelSpec {
    /// Frame names; the caller supplies one world pose per frame, in this order.
    pub frames: Vec<String>,
    /// Default clearance every non-ignored pair must keep (>= 0; default 0).
    #[serde(default)]
    pub clearance: f64,
    /// The bodies.
    pub bodies: Vec<BodySpec>,
    /// Pairs never checked (bodies that share a joint), by body name.
    #[serde(default)]
    pub ignore: Vec<[String; 2]>,
    /// Per-pair clearances overriding [`Self::clearance`].
    #[serde(default)]
    pub clearances: Vec<PairClearanceSpec>,
}

/// One body.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum BodySpec {
    /// A capsule between a point fixed in one frame and a point fixed in another (a leg or a linear
    /// actuator, whose length changes with the configuration). Radius zero is the bare segment,
    /// the paper's leg model for Eqs. (25)-(30).
    Strut {
        /// Unique name.
        name: String,
        /// Capsule radius (half the actuator diameter), >= 0.
        radius: f64,
        /// First end.
        from: FramePointSpec,
        /// Second end.
        to: FramePointSpec,
    },
    /// A solid fixed to one frame.
    Rigid {
        /// Unique name.
        name: String,
        /// The frame it is fixed to.
        frame: String,
        /// Pose of the shape's local frame in `frame` (default identity).
        #[serde(default)]
        offset: OffsetSpec,
        /// The solid.
        shape: ShapeSpec,
    },
}

impl BodySpec {
    /// The body's name.
    pub fn name(&self) -> &str {
        match self {
            Self::Strut { name, .. } | Self::Rigid { name, .. } => name,
        }
    }
}

/// A point given in a named frame.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FramePointSpec {
    /// Frame name.
    pub frame: String,
    /// Coordinates in that frame.
    pub point: [f64; 3],
}

/// A rigid offset: translation, then rotation as a scaled axis (axis times angle, radians;
/// nalgebra's `UnitQuaternion::from_scaled_axis`).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OffsetSpec {
    /// Translation.
    #[serde(default)]
    pub translation: [f64; 3],
    /// Rotation vector (axis times angle), radians.
    #[serde(default)]
    pub rotation_scaled_axis_rad: [f64; 3],
}

impl OffsetSpec {
    /// The isometry, after checking finiteness.
    pub fn isometry(&self, _body: &str) -> Result<Isometry3<f64>> {
        let t = Vector3::from(self.translation);
        let r = Vector3::from(self.rotation_scaled_axis_rad);
        crate::error::check_vector("offset translation", &t)?;
        crate::error::check_vector("offset rotation", &r)?;
        Ok(Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_scaled_axis(r)))
    }
}

/// A solid, in its own local frame (axes of cylinders along local z).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ShapeSpec {
    /// [`Shape::ball`].
    Ball {
        /// Radius, >= 0.
        radius: f64,
    },
    /// [`Shape::capsule`].
    Capsule {
        /// First end of the axis segment.
        a: [f64; 3],
        /// Second end.
        b: [f64; 3],
        /// Radius, >= 0.
        radius: f64,
    },
    /// [`Shape::cylinder`].
    Cylinder {
        /// Half height along local z, >= 0.
        half_height: f64,
        /// Radius, >= 0.
        radius: f64,
    },
    /// [`Shape::cuboid`].
    Cuboid {
        /// Half extents, each >= 0.
        half_extents: [f64; 3],
    },
    /// [`Shape::convex_hull`].
    ConvexHull {
        /// The points, at least one.
        points: Vec<[f64; 3]>,
    },
    /// [`Shape::elliptic_cylinder`]: Korayem's body.
    EllipticCylinder {
        /// Semi-axis along local x, >= 0.
        semi_axis_x: f64,
        /// Semi-axis along local y, >= 0.
        semi_axis_y: f64,
        /// Half height along local z, >= 0.
        half_height: f64,
    },
}

impl ShapeSpec {
    /// The validated shape; errors name `body`.
    pub fn build(&self, body: &str) -> Result<Shape> {
        let shape = match self {
            Self::Ball { radius } => Shape::ball(*radius),
            Self::Capsule { a, b, radius } => Shape::capsule(Vector3::from(*a), Vector3::from(*b), *radius),
            Self::Cylinder { half_height, radius } => Shape::cylinder(*half_height, *radius),
            Self::Cuboid { half_extents } => Shape::cuboid(Vector3::from(*half_extents)),
            Self::ConvexHull { points } => {
                Shape::convex_hull(&points.iter().map(|p| Vector3::from(*p)).collect::<Vec<_>>())
            }
            Self::EllipticCylinder { semi_axis_x, semi_axis_y, half_height } => {
                Shape::elliptic_cylinder(*semi_axis_x, *semi_axis_y, *half_height)
            }
        };
        shape.map_err(|e| name_body(e, body))
    }
}

/// Puts the body's name into a shape-construction error.
pub(crate) fn name_body(e: CollisionError, name: &str) -> CollisionError {
    match e {
        CollisionError::InvalidDimension { what, value, requirement, .. } => {
            CollisionError::InvalidDimension { body: name.to_string(), what, value, requirement }
        }
        CollisionError::DegenerateShape { reason, .. } => {
            CollisionError::DegenerateShape { body: name.to_string(), reason }
        }
        other => other,
    }
}

/// A clearance for one pair of bodies.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PairClearanceSpec {
    /// First body name.
    pub a: String,
    /// Second body name.
    pub b: String,
    /// Clearance, >= 0.
    pub clearance: f64,
}
