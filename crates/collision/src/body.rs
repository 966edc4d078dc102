//! A mechanism's bodies: named shapes attached to frames, the pairs to ignore declared once, and
//! the queries "all pairwise distances", "the minimum and the pair attaining it" and "collision-free
//! with clearance c" for the frame poses of one configuration.
//!
//! The caller computes the frames' world poses from a configuration (forward kinematics lives in
//! the mechanism crates) and passes them in the order of [`BodyModel::frames`]. Every query checks
//! the poses (count and finiteness) and returns an error, never a panic; the per-pair work is
//! allocation-free ([`BodyModel::min_distance`] and [`BodyModel::is_collision_free`] allocate
//! nothing), so the model can run inside sweeps.

use nalgebra::{Isometry3, Point3, Vector3};

use crate::description::{BodyModelSpec, BodySpec, FramePointSpec};
use crate::error::{CollisionError, Result};
use crate::query::{Placed, Proximity, check_pose, placed_distance, placed_proximity};
use crate::shape::{Shape, check_dimension};

/// How a body hangs on the frames.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum BodyGeometry {
    /// A capsule of `radius` between `point_a` fixed in frame `frame_a` and `point_b` fixed in
    /// frame `frame_b`: a leg or a linear actuator.
    Strut {
        /// Frame index of the first end.
        frame_a: usize,
        /// First end, in that frame.
        point_a: Vector3<f64>,
        /// Frame index of the second end.
        frame_b: usize,
        /// Second end, in that frame.
        point_b: Vector3<f64>,
        /// Radius (>= 0).
        radius: f64,
    },
    /// A solid fixed to one frame at a constant offset.
    Rigid {
        /// Frame index.
        frame: usize,
        /// Pose of the shape in that frame.
        offset: Isometry3<f64>,
        /// The solid.
        shape: Shape,
    },
}

/// A named body.
#[derive(Debug, Clone)]
pub struct Body {
    /// Unique name.
    pub name: String,
    /// Its geometry and attachment.
    pub geometry: BodyGeometry,
}

/// A pair of bodies that is checked, with its required clearance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CheckedPair {
    /// Index of the first body (`a < b`).
    pub a: usize,
    /// Index of the second body.
    pub b: usize,
    /// Clearance this pair must keep, from the description.
    pub clearance: f64,
}

/// The minimal distance between two bodies in one configuration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairDistance {
    /// Index of the first body (`a < b`).
    pub a: usize,
    /// Index of the second body.
    pub b: usize,
    /// Minimal distance, zero when touching or overlapping.
    pub distance: f64,
}

/// Bodies on frames with their ignored pairs; see the [module docs](self).
#[derive(Debug, Clone)]
pub struct BodyModel {
    frames: Vec<String>,
    bodies: Vec<Body>,
    pairs: Vec<CheckedPair>,
}

fn known(names: impl Iterator<Item = impl AsRef<str>>) -> String {
    names.map(|n| n.as_ref().to_string()).collect::<Vec<_>>().join(", ")
}

impl BodyModel {
    /// Builds and validates a model from its description: unique frame and body names, known
    /// frame names, non-negative radii and dimensions, known body names in `ignore` and
    /// `clearances`, finite non-negative clearances.
    pub fn from_spec(spec: &BodyModelSpec) -> Result<Self> {
        let frames = spec.frames.clone();
        for (i, f) in frames.iter().enumerate() {
            if frames[..i].contains(f) {
                return Err(CollisionError::DuplicateBody { name: f.clone() });
            }
        }
        let frame_index = |body: &str, frame: &str| {
            frames.iter().position(|f| f == frame).ok_or_else(|| CollisionError::UnknownFrame {
                body: body.to_string(),
                frame: frame.to_string(),
                known: known(frames.iter()),
            })
        };
        let point = |body: &str, p: &FramePointSpec| -> Result<(usize, Vector3<f64>)> {
            let v = Vector3::from(p.point);
            crate::error::check_vector("strut end point", &v)?;
            Ok((frame_index(body, &p.frame)?, v))
        };
        let mut bodies: Vec<Body> = Vec::with_capacity(spec.bodies.len());
        for b in &spec.bodies {
            let name = b.name();
            if bodies.iter().any(|x| x.name == name) {
                return Err(CollisionError::DuplicateBody { name: name.to_string() });
            }
            let geometry = match b {
                BodySpec::Strut { radius, from, to, .. } => {
                    let (frame_a, point_a) = point(name, from)?;
                    let (frame_b, point_b) = point(name, to)?;
                    let radius = check_dimension(name, "radius", *radius)?;
                    BodyGeometry::Strut { frame_a, point_a, frame_b, point_b, radius }
                }
                BodySpec::Rigid { frame, offset, shape, .. } => BodyGeometry::Rigid {
                    frame: frame_index(name, frame)?,
                    offset: offset.isometry(name)?,
                    shape: shape.build(name)?,
                },
            };
            bodies.push(Body { name: name.to_string(), geometry });
        }
        let body_index = |name: &str, context: String| {
            bodies.iter().position(|b| b.name == name).ok_or_else(|| CollisionError::UnknownBody {
                name: name.to_string(),
                context,
                known: known(bodies.iter().map(|b| &b.name)),
            })
        };
        let ordered = |i: usize, j: usize| if i < j { (i, j) } else { (j, i) };
        let mut ignored = Vec::with_capacity(spec.ignore.len());
        for (k, [x, y]) in spec.ignore.iter().enumerate() {
            let context = format!("ignored pair {k}");
            ignored.push(ordered(body_index(x, context.clone())?, body_index(y, context)?));
        }
        let default = check_clearance(spec.clearance)?;
        let mut overrides = Vec::with_capacity(spec.clearances.len());
        for (k, c) in spec.clearances.iter().enumerate() {
            let context = format!("clearance {k}");
            let pair = ordered(body_index(&c.a, context.clone())?, body_index(&c.b, context)?);
            overrides.push((pair, check_clearance(c.clearance)?));
        }
        let mut pairs = Vec::new();
        for a in 0..bodies.len() {
            for b in a + 1..bodies.len() {
                if ignored.contains(&(a, b)) {
                    continue;
                }
                // the last override of a pair wins
                let clearance =
                    overrides.iter().rev().find(|(p, _)| *p == (a, b)).map_or(default, |(_, c)| *c);
                pairs.push(CheckedPair { a, b, clearance });
            }
        }
        Ok(Self { frames, bodies, pairs })
    }

    /// The frame names, in the order poses are given.
    pub fn frames(&self) -> &[String] {
        &self.frames
    }

    /// The bodies, in description order.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The pairs that are checked (every pair of distinct bodies except the ignored ones).
    pub fn pairs(&self) -> &[CheckedPair] {
        &self.pairs
    }

    /// The index of the body called `name`.
    pub fn body_index(&self, name: &str) -> Result<usize> {
        self.bodies.iter().position(|b| b.name == name).ok_or_else(|| CollisionError::UnknownBody {
            name: name.to_string(),
            context: "a query".to_string(),
            known: known(self.bodies.iter().map(|b| &b.name)),
        })
    }

    /// The names of a pair's bodies.
    pub fn pair_names(&self, a: usize, b: usize) -> Option<(&str, &str)> {
        Some((self.bodies.get(a)?.name.as_str(), self.bodies.get(b)?.name.as_str()))
    }

    fn check_poses(&self, poses: &[Isometry3<f64>]) -> Result<()> {
        if poses.len() != self.frames.len() {
            return Err(CollisionError::PoseCount { given: poses.len(), needed: self.frames.len() });
        }
        for (pose, name) in poses.iter().zip(&self.frames) {
            check_pose("frame pose translation", name, pose)?;
        }
        Ok(())
    }

    fn placed<'a>(&'a self, body: usize, poses: &[Isometry3<f64>]) -> Placed<'a> {
        match &self.bodies[body].geometry {
            BodyGeometry::Strut { frame_a, point_a, frame_b, point_b, radius } => Placed::Swept {
                a: (poses[*frame_a] * Point3::from(*point_a)).coords,
                b: (poses[*frame_b] * Point3::from(*point_b)).coords,
                radius: *radius,
            },
            BodyGeometry::Rigid { frame, offset, shape } => Placed::new(&(poses[*frame] * offset), shape),
        }
    }

    fn pair_distance(&self, pair: &CheckedPair, poses: &[Isometry3<f64>]) -> PairDistance {
        let d = placed_distance(&self.placed(pair.a, poses), &self.placed(pair.b, poses));
        PairDistance { a: pair.a, b: pair.b, distance: d }
    }

    /// The minimal distance of every checked pair, in [`Self::pairs`] order.
    pub fn pair_distances(&self, poses: &[Isometry3<f64>]) -> Result<Vec<PairDistance>> {
        self.check_poses(poses)?;
        Ok(self.pairs.iter().map(|p| self.pair_distance(p, poses)).collect())
    }

    /// The smallest pairwise distance and the pair attaining it (the first such pair in
    /// [`Self::pairs`] order on ties); `None` when no pair is checked. Allocation-free.
    pub fn min_distance(&self, poses: &[Isometry3<f64>]) -> Result<Option<PairDistance>> {
        self.check_poses(poses)?;
        let mut best: Option<PairDistance> = None;
        for p in &self.pairs {
            let d = self.pair_distance(p, poses);
            if best.is_none_or(|b| d.distance < b.distance) {
                best = Some(d);
            }
        }
        Ok(best)
    }

    /// Whether every checked pair is farther apart than `clearance` (strictly: with clearance 0,
    /// touching counts as a collision). Stops at the first violating pair; allocation-free.
    pub fn is_collision_free(&self, poses: &[Isometry3<f64>], clearance: f64) -> Result<bool> {
        check_clearance(clearance)?;
        self.check_poses(poses)?;
        Ok(self.pairs.iter().all(|p| self.pair_distance(p, poses).distance > clearance))
    }

    /// Whether every checked pair keeps the clearance its description gives it (strictly, as in
    /// [`Self::is_collision_free`]). Allocation-free.
    pub fn meets_clearances(&self, poses: &[Isometry3<f64>]) -> Result<bool> {
        self.check_poses(poses)?;
        Ok(self.pairs.iter().all(|p| self.pair_distance(p, poses).distance > p.clearance))
    }

    /// Distance, contact flag and closest points of bodies `a` and `b` (any two bodies, ignored
    /// or not).
    pub fn proximity(&self, poses: &[Isometry3<f64>], a: usize, b: usize) -> Result<Proximity> {
        self.check_poses(poses)?;
        for i in [a, b] {
            if i >= self.bodies.len() {
                return Err(CollisionError::UnknownBody {
                    name: format!("#{i}"),
                    context: "a proximity query".to_string(),
                    known: known(self.bodies.iter().map(|b| &b.name)),
                });
            }
        }
        Ok(placed_proximity(&self.placed(a, poses), &self.placed(b, poses)))
    }
}

fn check_clearance(value: f64) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value)
    } else {
        Err(CollisionError::InvalidClearance { value })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::segment::segment_segment;
    use kin_core::so3::random_rotation;
    use nalgebra::Translation3;

    /// A three-leg parallel platform in the manner of Lenarčič et al.: outer legs from base points
    /// `b_i` to platform points `p_i`, leg radius 0.01, and a central leg from the base origin to
    /// the platform origin; each outer leg shares a joint with nothing else, the central leg is
    /// ignored against the platform plate it carries.
    const PLATFORM: &str = r#"
        frames = ["base", "platform"]
        clearance = 0.002
        ignore = [["central", "plate"]]

        [[bodies]]
        kind = "strut"
        name = "leg1"
        radius = 0.01
        from = { frame = "base", point = [0.1, 0.0, 0.0] }
        to = { frame = "platform", point = [0.05, 0.0, 0.0] }

        [[bodies]]
        kind = "strut"
        name = "leg2"
        radius = 0.01
        from = { frame = "base", point = [-0.05, 0.0866, 0.0] }
        to = { frame = "platform", point = [-0.025, 0.0433, 0.0] }

        [[bodies]]
        kind = "strut"
        name = "leg3"
        radius = 0.01
        from = { frame = "base", point = [-0.05, -0.0866, 0.0] }
        to = { frame = "platform", point = [-0.025, -0.0433, 0.0] }

        [[bodies]]
        kind = "strut"
        name = "central"
        radius = 0.015
        from = { frame = "base", point = [0.0, 0.0, 0.0] }
        to = { frame = "platform", point = [0.0, 0.0, 0.0] }

        [[bodies]]
        kind = "rigid"
        name = "plate"
        frame = "platform"
        offset = { translation = [0.0, 0.0, 0.02] }
        shape = { type = "cylinder", half_height = 0.005, radius = 0.06 }

        [[clearances]]
        a = "leg1"
        b = "leg2"
        clearance = 0.001
    "#;

    /// The model of a TOML description (parsing is the caller's: here the test's).
    fn platform(text: &str) -> Result<BodyModel> {
        BodyModel::from_spec(&toml::from_str::<BodyModelSpec>(text).unwrap())
    }

    fn poses(i: u64, height: f64) -> [Isometry3<f64>; 2] {
        let tilt = random_rotation(1, i).scaled_axis() * 0.4;
        let platform = Isometry3::from_parts(
            Translation3::new(0.0, 0.0, height),
            nalgebra::UnitQuaternion::from_scaled_axis(tilt),
        );
        [Isometry3::identity(), platform]
    }

    #[test]
    fn pairs_exclude_the_ignored_ones_and_carry_their_clearances() {
        let m = platform(PLATFORM).unwrap();
        assert_eq!(m.bodies().len(), 5);
        assert_eq!(m.pairs().len(), 10 - 1);
        let (central, plate) = (m.body_index("central").unwrap(), m.body_index("plate").unwrap());
        assert!(!m.pairs().iter().any(|p| (p.a, p.b) == (central, plate)));
        let p12 = m.pairs().iter().find(|p| (p.a, p.b) == (0, 1)).unwrap();
        assert_eq!(p12.clearance, 0.001);
        assert!(m.pairs().iter().filter(|p| (p.a, p.b) != (0, 1)).all(|p| p.clearance == 0.002));
    }

    #[test]
    fn strut_distances_are_the_closed_form_minus_radii() {
        let m = platform(PLATFORM).unwrap();
        for i in 0..200 {
            let ps = poses(i, 0.15);
            let all = m.pair_distances(&ps).unwrap();
            assert_eq!(all.len(), m.pairs().len());
            for d in &all {
                if let (
                    BodyGeometry::Strut { frame_a: fa, point_a: pa, frame_b: fb, point_b: pb, radius: ra },
                    BodyGeometry::Strut { frame_a: ga, point_a: qa, frame_b: gb, point_b: qb, radius: rb },
                ) = (&m.bodies()[d.a].geometry, &m.bodies()[d.b].geometry)
                {
                    let w = |f: usize, p: &Vector3<f64>| (ps[f] * Point3::from(*p)).coords;
                    let s = segment_segment(&w(*fa, pa), &w(*fb, pb), &w(*ga, qa), &w(*gb, qb));
                    assert_eq!(d.distance, (s.distance - ra - rb).max(0.0));
                }
            }
            let min = m.min_distance(&ps).unwrap().unwrap();
            let brute = all.iter().min_by(|x, y| x.distance.total_cmp(&y.distance)).unwrap();
            assert_eq!(min.distance, brute.distance);
            assert!(all.iter().all(|d| d.distance >= min.distance));
            // the collision-free answer is exactly "minimum above the clearance"
            for c in [0.0, 0.001, 0.01, 0.05] {
                assert_eq!(m.is_collision_free(&ps, c).unwrap(), min.distance > c);
            }
            let meets = all.iter().zip(m.pairs()).all(|(d, p)| d.distance > p.clearance);
            assert_eq!(m.meets_clearances(&ps).unwrap(), meets);
        }
    }

    /// Platform frame on the base frame: every leg lies in the plane z = 0 and the plate's lower
    /// face is at z = 0.015 over radius 0.06, which covers the legs' inner parts (x <= 0.06), so
    /// each outer leg (radius 0.01) is 0.015 - 0.01 = 0.005 under the plate; the legs themselves
    /// are farther apart (inner ends 0.075 apart, minus 0.02) and the central leg is ignored
    /// against the plate. Legs 1..3 tie; the first in pair order (leg1) is reported.
    #[test]
    fn flat_platform_minimum_is_a_leg_under_the_plate() {
        let m = platform(PLATFORM).unwrap();
        let flat = [Isometry3::identity(), Isometry3::identity()];
        let min = m.min_distance(&flat).unwrap().unwrap();
        assert_eq!(m.pair_names(min.a, min.b), Some(("leg1", "plate")));
        assert!((min.distance - 0.005).abs() < 1e-12, "{min:?}");
        assert!(m.is_collision_free(&flat, 0.004).unwrap());
        assert!(!m.is_collision_free(&flat, 0.006).unwrap());
        let p = m.proximity(&flat, min.a, min.b).unwrap();
        assert!(!p.in_contact && (p.distance - min.distance).abs() < 1e-12);
        let (w1, w2) = p.closest_points.unwrap();
        assert!(((w2 - w1).norm() - p.distance).abs() < 1e-12);
        assert!((w1.z - 0.01).abs() < 1e-12 && (w2.z - 0.015).abs() < 1e-12);
        // mounting the plate 8 mm lower puts its face (z = 0.007) into the legs (top z = 0.01)
        let low = platform(&PLATFORM.replace("[0.0, 0.0, 0.02]", "[0.0, 0.0, 0.012]")).unwrap();
        assert!(low.proximity(&flat, min.a, min.b).unwrap().in_contact);
        assert_eq!(low.min_distance(&flat).unwrap().unwrap().distance, 0.0);
        assert!(!low.is_collision_free(&flat, 0.0).unwrap());
    }

    #[test]
    fn toml_and_json_describe_the_same_model() {
        let spec: BodyModelSpec = toml::from_str(PLATFORM).unwrap();
        let json = serde_json::to_string(&spec).unwrap();
        let back: BodyModelSpec = serde_json::from_str(&json).unwrap();
        assert_eq!(spec, back);
        let (a, b) = (BodyModel::from_spec(&spec).unwrap(), BodyModel::from_spec(&back).unwrap());
        let ps = poses(3, 0.12);
        assert_eq!(a.pair_distances(&ps).unwrap(), b.pair_distances(&ps).unwrap());
    }

    #[test]
    fn bad_descriptions_are_errors_that_name_the_problem() {
        let err = |text: String| platform(&text).unwrap_err();
        let e = err(PLATFORM.replace("radius = 0.015", "radius = -0.015"));
        assert_eq!(e.to_string(), "radius of body `central` = -0.015 is invalid: must be in [0, 1e9]");
        let e =
            err(PLATFORM.replace(r#"ignore = [["central", "plate"]]"#, r#"ignore = [["central", "plat"]]"#));
        assert!(matches!(&e, CollisionError::UnknownBody { name, .. } if name == "plat"), "{e}");
        assert!(e.to_string().contains("ignored pair 0"));
        let e = err(PLATFORM.replace(r#"a = "leg1""#, r#"a = "leg9""#));
        assert!(matches!(e, CollisionError::UnknownBody { .. }));
        let e =
            err(PLATFORM.replace(r#"frame = "platform", point = [0.05"#, r#"frame = "top", point = [0.05"#));
        assert!(
            matches!(&e, CollisionError::UnknownFrame { frame, body, .. } if frame == "top" && body == "leg1")
        );
        let e = err(PLATFORM.replace(r#"name = "leg2""#, r#"name = "leg1""#));
        assert!(matches!(e, CollisionError::DuplicateBody { .. }));
        let e = err(PLATFORM.replace("clearance = 0.002", "clearance = -1.0"));
        assert!(matches!(e, CollisionError::InvalidClearance { .. }));
        let e = err(PLATFORM.replace("half_height = 0.005", "half_height = nan"));
        assert!(matches!(e, CollisionError::InvalidDimension { .. }), "{e}");
        // Unknown fields are the parser's error: every table of the description denies them.
        let typo = PLATFORM.replace("radius = 0.06", "radius = 0.06, colour = 3");
        assert!(toml::from_str::<BodyModelSpec>(&typo).unwrap_err().to_string().contains("colour"));
    }

    #[test]
    fn bad_poses_are_errors() {
        let m = platform(PLATFORM).unwrap();
        let e = m.min_distance(&[Isometry3::identity()]).unwrap_err();
        assert_eq!(e, CollisionError::PoseCount { given: 1, needed: 2 });
        let nan = Isometry3::translation(0.0, f64::NAN, 0.0);
        let e = m.pair_distances(&[Isometry3::identity(), nan]).unwrap_err();
        assert_eq!(e.to_string(), "frame pose translation[1] must be finite, got NaN");
        let far = Isometry3::translation(0.0, 1e12, 0.0);
        assert!(matches!(m.is_collision_free(&[far, far], 0.0), Err(CollisionError::Input(_))));
        let mut q = Isometry3::identity();
        q.rotation = nalgebra::UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(2.0, 0.0, 0.0, 0.0));
        assert!(matches!(m.meets_clearances(&[q, q]), Err(CollisionError::NonUnitRotation { .. })));
        assert!(matches!(
            m.is_collision_free(&poses(0, 0.1), f64::NAN),
            Err(CollisionError::InvalidClearance { .. })
        ));
        assert!(m.proximity(&poses(0, 0.1), 0, 99).is_err());
    }
}
