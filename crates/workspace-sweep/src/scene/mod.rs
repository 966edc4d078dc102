//! Scene data: a mechanism's parts, a set of its poses with each pose's numbers, and its
//! workspace as a point cloud coloured by named metrics, ready to serialise for a 3D view
//! (`cargo xtask view`). General: no paper's model is in it; each mechanism crate builds its
//! scene from its own kinematics.
//!
//! A [`Scene`] is built through [`Scene::new`], [`Scene::add_part`], [`Scene::push_pose`] and
//! [`Scene::push_cloud`], each of which validates what it is given: every coordinate, size and
//! value finite, every count below its cap, every pose giving one shape per part. Fields are
//! private, so a scene that exists is valid.
//!
//! ```
//! use workspace_sweep::scene::{Cloud, Number, PartKind, Pose, Scene, Shape};
//! let mut s = Scene::new("a pendulum", "m", [0.0, 0.0, 1.0])?;
//! let rod = s.add_part("rod", PartKind::Link)?;
//! let bob = s.add_part("bob", PartKind::Joint)?;
//! assert_eq!((rod, bob), (0, 1));
//! for k in 0..3 {
//!     let a = 0.3 * k as f64;
//!     let tip = [a.sin(), 0.0, -a.cos()];
//!     let shapes = vec![
//!         Shape::cylinder([0.0; 3], tip, 0.02)?,
//!         Shape::sphere(tip, 0.05)?,
//!     ];
//!     let numbers = vec![Number::new("angle", a, "rad")?];
//!     s.push_pose(Pose::new(&format!("pose {k}"), shapes, numbers)?)?;
//! }
//! s.push_cloud(Cloud::new("tip", vec![[0.0, 0.0, -1.0]], vec![("height", "m", vec![-1.0])])?)?;
//! assert_eq!(s.poses().len(), 3);
//! assert!(Shape::sphere([f64::NAN, 0.0, 0.0], 1.0).is_err());
//! # Ok::<(), workspace_sweep::scene::SceneError>(())
//! ```

use serde::Serialize;
use thiserror::Error;

/// The most parts one scene holds.
pub const MAX_PARTS: usize = 1_000;
/// The most poses one scene holds.
pub const MAX_POSES: usize = 2_000;
/// The most numbers one pose shows.
pub const MAX_NUMBERS: usize = 64;
/// The most points of one polyline.
pub const MAX_POLYLINE_POINTS: usize = 10_000;
/// The most points of all clouds of a scene together.
pub const MAX_CLOUD_POINTS: usize = 200_000;
/// The most clouds of a scene.
pub const MAX_CLOUDS: usize = 8;
/// The most metrics one cloud is coloured by.
pub const MAX_METRICS: usize = 16;
/// The longest name, title or unit (bytes).
pub const MAX_NAME_BYTES: usize = 200;
/// The largest magnitude of a coordinate, size or value: far beyond any mechanism, small enough
/// that a browser's single-precision arithmetic never overflows on it.
pub const MAX_MAGNITUDE: f64 = 1e12;

/// Why a scene could not be built.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SceneError {
    /// A coordinate, size or value is NaN, infinite or beyond ±[`MAX_MAGNITUDE`].
    #[error("{what} is {value}; it must be finite and within ±{MAX_MAGNITUDE:e}")]
    NotFinite {
        /// What the number is.
        what: String,
        /// The number.
        value: f64,
    },
    /// A size (radius, thickness, semi-axis) that is not positive.
    #[error("{what} is {value}; it must be positive")]
    NotPositive {
        /// What the number is.
        what: &'static str,
        /// The number.
        value: f64,
    },
    /// A direction that is zero, or two directions that must be perpendicular and are not.
    #[error("{0}")]
    Direction(&'static str),
    /// A count above its cap (or below its least).
    #[error("{what}: {count} is outside [{min}, {max}]")]
    Count {
        /// What is counted.
        what: &'static str,
        /// The count.
        count: usize,
        /// The least allowed.
        min: usize,
        /// The cap.
        max: usize,
    },
    /// A name, title or unit that is empty (names only) or longer than [`MAX_NAME_BYTES`].
    #[error("{what} {name:?} must be 1 to {MAX_NAME_BYTES} bytes")]
    Name {
        /// What is named.
        what: &'static str,
        /// The name (cut to [`MAX_NAME_BYTES`]).
        name: String,
    },
    /// A pose whose shapes do not match the scene's parts.
    #[error("pose {pose:?} has {shapes} shapes for {parts} parts")]
    ShapeCount {
        /// The pose's name.
        pose: String,
        /// Its shapes.
        shapes: usize,
        /// The scene's parts.
        parts: usize,
    },
    /// A collision flag naming a part the scene does not have.
    #[error("pose {pose:?} flags part {index}, but the scene has {parts} parts")]
    NoSuchPart {
        /// The pose's name.
        pose: String,
        /// The index flagged.
        index: usize,
        /// The scene's parts.
        parts: usize,
    },
    /// The mechanism's own model refused or failed (its message).
    #[error("the mechanism's model: {0}")]
    Model(String),
    /// A cloud metric whose value count differs from the cloud's point count.
    #[error("cloud {cloud:?}: metric {metric:?} has {values} values for {points} points")]
    MetricLength {
        /// The cloud.
        cloud: String,
        /// The metric.
        metric: String,
        /// Its values.
        values: usize,
        /// The cloud's points.
        points: usize,
    },
}

impl SceneError {
    /// A mechanism crate's error, as [`SceneError::Model`].
    pub fn model(e: impl core::fmt::Display) -> Self {
        SceneError::Model(e.to_string())
    }
}

/// Result alias of this module.
pub type Result<T, E = SceneError> = core::result::Result<T, E>;

fn finite(what: impl FnOnce() -> String, value: f64) -> Result<f64> {
    if value.is_finite() && value.abs() <= MAX_MAGNITUDE {
        Ok(value)
    } else {
        Err(SceneError::NotFinite { what: what(), value })
    }
}

fn point(what: &'static str, p: [f64; 3]) -> Result<[f64; 3]> {
    for (k, v) in p.iter().enumerate() {
        finite(|| format!("{what} coordinate {k}"), *v)?;
    }
    Ok(p)
}

fn positive(what: &'static str, value: f64) -> Result<f64> {
    finite(|| what.to_string(), value)?;
    if value > 0.0 { Ok(value) } else { Err(SceneError::NotPositive { what, value }) }
}

fn count(what: &'static str, n: usize, min: usize, max: usize) -> Result<usize> {
    if (min..=max).contains(&n) { Ok(n) } else { Err(SceneError::Count { what, count: n, min, max }) }
}

fn name(what: &'static str, s: &str, may_be_empty: bool) -> Result<String> {
    if s.len() > MAX_NAME_BYTES || (s.is_empty() && !may_be_empty) {
        let mut cut = MAX_NAME_BYTES.min(s.len());
        while !s.is_char_boundary(cut) {
            cut -= 1;
        }
        return Err(SceneError::Name { what, name: s[..cut].to_string() });
    }
    Ok(s.to_string())
}

fn unit_vector(what: &'static str, v: [f64; 3]) -> Result<[f64; 3]> {
    point(what, v)?;
    let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
    if !n.is_finite() || n <= 1e-9 {
        return Err(SceneError::Direction("a direction (axis, normal, up) must be non-zero"));
    }
    Ok(v.map(|c| c / n))
}

/// What a part is: its colour and its legend entry in the view.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PartKind {
    /// A leg as a whole (a strut of fixed length or the line of a telescopic leg).
    Leg,
    /// The housing (cylinder) of a linear actuator.
    ActuatorHousing,
    /// The rod (piston) of a linear actuator.
    ActuatorRod,
    /// A base or platform plate.
    Plate,
    /// A joint (spherical, revolute).
    Joint,
    /// A rigid link of a serial chain.
    Link,
    /// The body the arm must stay out of.
    Torso,
    /// The human model the mechanism imitates, for comparison.
    HumanReference,
    /// A path the mechanism follows (a hand-rim arc).
    Path,
    /// The tool or hand.
    Tool,
}

mod cloud;
mod pose;
mod shape;
pub use cloud::{Cloud, Metric};
pub use pose::{Number, Pose};
pub use shape::Shape;

/// One part's name and kind.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Part {
    name: String,
    kind: PartKind,
}

impl Part {
    /// The name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The kind.
    pub fn kind(&self) -> PartKind {
        self.kind
    }
}

/// A mechanism's scene (see the module doc).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scene {
    title: String,
    length_unit: String,
    up: [f64; 3],
    #[serde(skip_serializing_if = "Option::is_none")]
    view_from: Option<[f64; 3]>,
    animated: bool,
    parts: Vec<Part>,
    poses: Vec<Pose>,
    clouds: Vec<Cloud>,
}

impl Scene {
    /// An empty scene: its title, the unit of every length in it, and the direction (in its
    /// frame) that the view draws upwards (normalised; the papers' vertical).
    pub fn new(title: &str, length_unit: &str, up: [f64; 3]) -> Result<Self> {
        Ok(Self {
            title: name("title", title, false)?,
            length_unit: name("unit", length_unit, false)?,
            up: unit_vector("up direction", up)?,
            view_from: None,
            animated: false,
            parts: Vec::new(),
            poses: Vec::new(),
            clouds: Vec::new(),
        })
    }

    /// The same scene, its poses a time sequence (the view offers play and pause).
    pub fn animated(mut self) -> Self {
        self.animated = true;
        self
    }

    /// The same scene, first seen from direction `from` (normalised; from the scene's centre
    /// towards the camera), as the paper draws the mechanism.
    pub fn with_view_from(mut self, from: [f64; 3]) -> Result<Self> {
        self.view_from = Some(unit_vector("view direction", from)?);
        Ok(self)
    }

    /// Adds a part and returns its index; at most [`MAX_PARTS`], and only before the first pose.
    pub fn add_part(&mut self, name_: &str, kind: PartKind) -> Result<usize> {
        count("parts", self.parts.len() + 1, 1, MAX_PARTS)?;
        if !self.poses.is_empty() {
            return Err(SceneError::Direction("parts are added before the first pose"));
        }
        self.parts.push(Part { name: name("part name", name_, false)?, kind });
        Ok(self.parts.len() - 1)
    }

    /// Adds a pose: one shape per part, collision flags naming parts of the scene.
    pub fn push_pose(&mut self, pose: Pose) -> Result<()> {
        count("poses", self.poses.len() + 1, 1, MAX_POSES)?;
        if pose.shapes.len() != self.parts.len() {
            return Err(SceneError::ShapeCount {
                pose: pose.name,
                shapes: pose.shapes.len(),
                parts: self.parts.len(),
            });
        }
        if let Some(&index) = pose.colliding.iter().find(|&&i| i >= self.parts.len()) {
            return Err(SceneError::NoSuchPart { pose: pose.name, index, parts: self.parts.len() });
        }
        self.poses.push(pose);
        Ok(())
    }

    /// Adds a cloud; at most [`MAX_CLOUDS`] and [`MAX_CLOUD_POINTS`] points in all.
    pub fn push_cloud(&mut self, cloud: Cloud) -> Result<()> {
        count("clouds", self.clouds.len() + 1, 1, MAX_CLOUDS)?;
        let total = self.clouds.iter().map(|c| c.points.len()).sum::<usize>() + cloud.points.len();
        count("cloud points of the scene", total, 1, MAX_CLOUD_POINTS)?;
        self.clouds.push(cloud);
        Ok(())
    }

    /// The title.
    pub fn title(&self) -> &str {
        &self.title
    }
    /// The length unit.
    pub fn length_unit(&self) -> &str {
        &self.length_unit
    }
    /// The up direction (unit).
    pub fn up(&self) -> [f64; 3] {
        self.up
    }
    /// The direction the view first looks from, if the mechanism chose one.
    pub fn view_from(&self) -> Option<[f64; 3]> {
        self.view_from
    }
    /// Whether the poses are a time sequence.
    pub fn is_animated(&self) -> bool {
        self.animated
    }
    /// The parts.
    pub fn parts(&self) -> &[Part] {
        &self.parts
    }
    /// The poses.
    pub fn poses(&self) -> &[Pose] {
        &self.poses
    }
    /// The clouds.
    pub fn clouds(&self) -> &[Cloud] {
        &self.clouds
    }

    /// The same scene with every cloud thinned to every k-th point, k the smallest stride that
    /// leaves at most `max_points` points in all (`max_points >= 1`; a scene within it is
    /// returned as it is).
    pub fn with_clouds_within(mut self, max_points: usize) -> Result<Self> {
        count("cloud point budget", max_points, 1, MAX_CLOUD_POINTS)?;
        let total: usize = self.clouds.iter().map(|c| c.points.len()).sum();
        if total > max_points {
            let stride = total.div_ceil(max_points);
            self.clouds = self.clouds.iter().map(|c| c.decimated(stride)).collect::<Result<_>>()?;
        }
        Ok(self)
    }

    /// The scene as JSON (every number finite, so the text is valid JSON).
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|_| String::from("null"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scene_with_one_part() -> Scene {
        let mut s = Scene::new("t", "m", [0.0, 0.0, 2.0]).unwrap();
        s.add_part("p", PartKind::Joint).unwrap();
        s
    }

    #[test]
    fn bad_shapes_are_refused() {
        assert!(matches!(Shape::sphere([0.0; 3], 0.0), Err(SceneError::NotPositive { .. })));
        assert!(matches!(Shape::sphere([0.0, f64::INFINITY, 0.0], 1.0), Err(SceneError::NotFinite { .. })));
        assert!(matches!(Shape::cylinder([1.0; 3], [1.0; 3], 1.0), Err(SceneError::Direction(_))));
        assert!(matches!(Shape::disc([0.0; 3], [0.0; 3], 1.0, 1.0), Err(SceneError::Direction(_))));
        assert!(Shape::polyline(vec![[0.0; 3]], 1.0).is_err());
        assert!(Shape::polyline(vec![[0.0; 3]; MAX_POLYLINE_POINTS + 1], 1.0).is_err());
        let e = Shape::elliptic_cylinder([0.0; 3], [0.0, 0.0, 1.0], 1.0, 2.0, [0.0, 1.0, 1.0]);
        assert!(matches!(e, Err(SceneError::Direction(_))));
        assert!(Shape::elliptic_cylinder([0.0; 3], [0.0, 0.0, 1.0], 1.0, 2.0, [0.0, 3.0, 0.0]).is_ok());
        assert!(Shape::sphere([MAX_MAGNITUDE * 2.0, 0.0, 0.0], 1.0).is_err());
        assert!(matches!(Shape::link([1.0; 3], [1.0; 3], 0.1), Ok(Shape::Sphere { .. })));
        assert!(matches!(Shape::link([1.0; 3], [2.0; 3], 0.1), Ok(Shape::Cylinder { .. })));
        let [h, r] = Shape::telescope([0.0; 3], [0.0, 0.0, 3.0], 2.0, 0.1, 0.06).unwrap();
        assert_eq!(h, Shape::Cylinder { a: [0.0; 3], b: [0.0, 0.0, 2.0], radius: 0.1 });
        assert_eq!(r, Shape::Cylinder { a: [0.0, 0.0, 1.0], b: [0.0, 0.0, 3.0], radius: 0.06 });
        let [h, _] = Shape::telescope([0.0; 3], [0.0, 0.0, 1.0], 2.0, 0.1, 0.06).unwrap();
        assert_eq!(h, Shape::Cylinder { a: [0.0; 3], b: [0.0, 0.0, 1.0], radius: 0.1 });
        assert!(Shape::telescope([0.0; 3], [0.0; 3], 2.0, 0.1, 0.06).is_err());
    }

    #[test]
    fn a_pose_must_match_the_parts() {
        let mut s = scene_with_one_part();
        let sphere = Shape::sphere([0.0; 3], 1.0).unwrap();
        let two = Pose::new("two", vec![sphere.clone(), sphere.clone()], vec![]).unwrap();
        assert!(matches!(s.push_pose(two), Err(SceneError::ShapeCount { shapes: 2, parts: 1, .. })));
        let flagged = Pose::new("f", vec![sphere.clone()], vec![]).unwrap().with_colliding(vec![1]).unwrap();
        assert!(matches!(s.push_pose(flagged), Err(SceneError::NoSuchPart { index: 1, .. })));
        s.push_pose(Pose::new("ok", vec![sphere], vec![]).unwrap()).unwrap();
        assert!(s.add_part("late", PartKind::Link).is_err());
        assert_eq!(s.up(), [0.0, 0.0, 1.0]);
        let s = s.with_view_from([0.0, 2.0, 0.0]).unwrap();
        assert_eq!(s.view_from(), Some([0.0, 1.0, 0.0]));
        assert!(s.with_view_from([0.0; 3]).is_err());
    }

    #[test]
    fn clouds_are_checked_and_decimate() {
        let pts = vec![[0.0; 3], [1.0; 3], [2.0; 3]];
        assert!(matches!(
            Cloud::new("c", pts.clone(), vec![("m", "u", vec![1.0])]),
            Err(SceneError::MetricLength { values: 1, points: 3, .. })
        ));
        assert!(Cloud::new("c", pts.clone(), vec![("m", "u", vec![1.0, f64::NAN, 2.0])]).is_err());
        assert!(Cloud::new("c", pts.clone(), vec![]).is_err());
        let c = Cloud::new("c", pts, vec![("m", "u", vec![3.0, 1.0, 2.0])]).unwrap();
        assert_eq!(c.metrics()[0].range(), (1.0, 3.0));
        let d = c.decimated(2).unwrap();
        assert_eq!(d.points(), &[[0.0; 3], [2.0; 3]]);
        assert_eq!(d.metrics()[0].values(), &[3.0, 2.0]);
        assert!(c.decimated(0).is_err());
        let mut s = scene_with_one_part();
        s.push_cloud(c.clone()).unwrap();
        let thin = s.clone().with_clouds_within(2).unwrap();
        assert_eq!(thin.clouds()[0].points().len(), 2);
        assert_eq!(s.clone().with_clouds_within(3).unwrap(), s);
        assert!(s.clone().with_clouds_within(0).is_err());
        for _ in 1..MAX_CLOUDS {
            s.push_cloud(c.clone()).unwrap();
        }
        assert!(matches!(s.push_cloud(c), Err(SceneError::Count { what: "clouds", .. })));
    }

    #[test]
    fn names_and_numbers_are_checked() {
        assert!(Number::new("", 1.0, "m").is_err());
        assert!(Number::new("x", f64::NAN, "m").is_err());
        assert!(Number::new(&"é".repeat(150), 1.0, "m").is_err());
        assert!(Scene::new("t", "m", [0.0; 3]).is_err());
        let n = Number::new("x", 2.0, "").unwrap();
        assert_eq!((n.name(), n.value(), n.unit()), ("x", 2.0, ""));
        let json = scene_with_one_part().to_json();
        assert!(json.contains("\"kind\":\"joint\""), "{json}");
    }

    mod hostile {
        use super::super::*;
        use proptest::prelude::*;
        use test_support::{Outcome, check, hostile_f64};

        fn outcome(s: Result<Shape>) -> Outcome {
            match s {
                Ok(shape) => {
                    let json = serde_json::to_string(&shape).unwrap();
                    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
                    Outcome::Ok(crate::export::json_numbers(&v))
                }
                Err(_) => Outcome::Err,
            }
        }

        fn p3() -> impl Strategy<Value = [f64; 3]> + Clone {
            (hostile_f64(), hostile_f64(), hostile_f64()).prop_map(|(a, b, c)| [a, b, c])
        }

        /// Every shape constructor refuses or gives finite numbers, whatever the floats.
        #[test]
        fn hostile_shapes() {
            let s = (p3(), p3(), hostile_f64(), hostile_f64(), 0usize..6);
            check("scene::Shape constructors", s, |(a, b, r, t, which)| {
                outcome(match which {
                    0 => Shape::cylinder(a, b, r),
                    1 => Shape::sphere(a, r),
                    2 => Shape::disc(a, b, r, t),
                    3 => Shape::elliptic_cylinder(a, b, r, t, [1.0, 0.0, 0.0]),
                    4 => Shape::link(a, b, r),
                    _ => Shape::telescope(a, b, r, t, t).map(|[h, _]| h),
                })
            });
        }
    }
}
