//! Minimal distance and contact between two [`Shape`]s at two poses.
//!
//! Balls and capsules (legs, actuators) against each other use the closed form of Eqs. (25)-(30)
//! minus the radii; against circular and elliptical cylinders (Korayem's body) the exact foot
//! points of [`crate::EllipticCylinder`]; every other pair goes through parry3d's GJK on support
//! maps (balls and capsules as their core point or segment). All allocation-free.

use nalgebra::{Isometry3, Point3, Vector3};
use parry3d_f64::query::ClosestPoints;
use parry3d_f64::query::details::{closest_points_support_map_support_map, distance_support_map_support_map};
use parry3d_f64::shape::{Segment, SupportMap};

use crate::error::{CollisionError, Result, check_vector};
use crate::segment::segment_segment;
use crate::shape::Shape;

/// Checks that an isometry has a finite translation within [`crate::MAX_COORDINATE`] (an input
/// error named `translation`, with the coordinate's index) and a finite unit rotation quaternion
/// (a NaN or non-unit one is [`CollisionError::NonUnitRotation`] naming `what`).
pub(crate) fn check_pose(translation: &'static str, what: &str, pose: &Isometry3<f64>) -> Result<()> {
    check_vector(translation, &pose.translation.vector)?;
    let norm = pose.rotation.coords.norm();
    // NaN fails: only a norm within 1e-6 of one passes.
    let unit = (norm - 1.0).abs() <= 1e-6;
    if !unit {
        return Err(CollisionError::NonUnitRotation { what: what.to_string(), norm });
    }
    Ok(())
}

/// A shape put into the world: balls and capsules as a world segment with a radius (for the
/// closed form), every other shape as itself at a world pose (for GJK). Body models place their
/// struts (legs, actuators) directly as world segments.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Placed<'a> {
    /// A segment swept by a ball, world coordinates.
    Swept { a: Vector3<f64>, b: Vector3<f64>, radius: f64 },
    /// A support-mapped shape at a world pose.
    Solid { pose: Isometry3<f64>, shape: &'a Shape },
}

impl<'a> Placed<'a> {
    /// `shape` at `pose`.
    #[inline]
    pub(crate) fn new(pose: &Isometry3<f64>, shape: &'a Shape) -> Self {
        match shape.as_swept_segment() {
            Some((a, b, radius)) => {
                Self::Swept { a: (pose * Point3::from(a)).coords, b: (pose * Point3::from(b)).coords, radius }
            }
            None => Self::Solid { pose: *pose, shape },
        }
    }
}

/// How two placed shapes relate: the closed form when both are swept segments, else GJK.
enum Relation {
    /// Closed form: the segment distance minus the radii (negative when overlapping) and the
    /// closest points of the two surfaces when apart.
    Swept { signed: f64, points: Option<(Vector3<f64>, Vector3<f64>)> },
    /// Not both swept segments: GJK decides.
    Gjk,
}

fn relation(p: &Placed, q: &Placed, want_points: bool) -> Relation {
    if let (Placed::Swept { a: a0, b: a1, radius: ra }, Placed::Swept { a: b0, b: b1, radius: rb }) = (p, q) {
        let d = segment_segment(a0, a1, b0, b1);
        let signed = d.distance - ra - rb;
        let points = (want_points && signed > 0.0).then(|| {
            let u = (d.point_on_b - d.point_on_a) / d.distance;
            (d.point_on_a + u * *ra, d.point_on_b - u * *rb)
        });
        return Relation::Swept { signed, points };
    }
    Relation::Gjk
}

/// The GJK operand of a placed shape: a swept segment is its *core* segment (a polytope, on
/// which GJK terminates exactly; the radius is subtracted afterwards, exact because a capsule is
/// the Minkowski sum of its segment and a ball), a solid is itself.
fn gjk_operand<'a>(
    p: &'a Placed<'a>,
    core: &'a mut Option<Segment>,
) -> (Isometry3<f64>, &'a dyn SupportMap, f64) {
    match p {
        Placed::Swept { a, b, radius } => {
            let s = core.insert(Segment::new(Point3::from(*a), Point3::from(*b)));
            (Isometry3::identity(), s, *radius)
        }
        Placed::Solid { pose, shape } => (*pose, shape.support_map(), 0.0),
    }
}

/// A swept segment against a circular or elliptical cylinder, exact: the closest points of
/// [`EllipticCylinder::closest_to_segment`](crate::EllipticCylinder::closest_to_segment) in the
/// cylinder's frame, in world coordinates, the segment's one moved out by the radius, and the
/// signed distance (the segment distance minus the radius). `None` for other pairs.
fn swept_cylinder(p: &Placed, q: &Placed) -> Option<(f64, Vector3<f64>, Vector3<f64>)> {
    let (Placed::Swept { a, b, radius }, Placed::Solid { pose, shape }) = (p, q) else { return None };
    let e = shape.as_elliptic_cylinder()?;
    let local = |v: &Vector3<f64>| pose.inverse_transform_point(&Point3::from(*v)).coords;
    let (d, on_segment, on_solid) = e.closest_to_segment(&local(a), &local(b));
    let (w1, w2) = ((pose * Point3::from(on_segment)).coords, (pose * Point3::from(on_solid)).coords);
    let moved = if d > 0.0 { w1 + (w2 - w1) * (*radius / d) } else { w1 };
    Some((d - radius, moved, w2))
}

/// [`swept_cylinder`] in either order, with the points in the order of the arguments.
fn either_swept_cylinder(p: &Placed, q: &Placed) -> Option<(f64, Vector3<f64>, Vector3<f64>)> {
    swept_cylinder(p, q).or_else(|| swept_cylinder(q, p).map(|(d, w1, w2)| (d, w2, w1)))
}

/// Minimal distance between two placed shapes, zero when touching or overlapping.
#[inline]
pub(crate) fn placed_distance(p: &Placed, q: &Placed) -> f64 {
    if let Some((signed, ..)) = either_swept_cylinder(p, q) {
        return signed.max(0.0);
    }
    match relation(p, q, false) {
        Relation::Swept { signed, .. } => signed.max(0.0),
        Relation::Gjk => {
            let (mut c1, mut c2) = (None, None);
            let (pos1, g1, r1) = gjk_operand(p, &mut c1);
            let (pos2, g2, r2) = gjk_operand(q, &mut c2);
            (distance_support_map_support_map(&pos1.inv_mul(&pos2), g1, g2) - r1 - r2).max(0.0)
        }
    }
}

/// Distance, contact flag and world closest points of two placed shapes.
pub(crate) fn placed_proximity(p: &Placed, q: &Placed) -> Proximity {
    let touching = Proximity { distance: 0.0, in_contact: true, closest_points: None };
    if let Some((signed, w1, w2)) = either_swept_cylinder(p, q) {
        return if signed > 0.0 {
            Proximity { distance: signed, in_contact: false, closest_points: Some((w1, w2)) }
        } else {
            touching
        };
    }
    match relation(p, q, true) {
        Relation::Swept { signed, points } => match points {
            Some(points) => Proximity { distance: signed, in_contact: false, closest_points: Some(points) },
            None => touching,
        },
        Relation::Gjk => {
            let (mut c1, mut c2) = (None, None);
            let (pos1, g1, r1) = gjk_operand(p, &mut c1);
            let (pos2, g2, r2) = gjk_operand(q, &mut c2);
            match closest_points_support_map_support_map(&pos1.inv_mul(&pos2), g1, g2, f64::MAX) {
                ClosestPoints::WithinMargin(p1, p2) => {
                    let (w1, w2) = ((pos1 * p1).coords, (pos2 * p2).coords);
                    let core = (w2 - w1).norm();
                    let distance = core - r1 - r2;
                    if distance > 0.0 {
                        let u = (w2 - w1) / core;
                        let points = (w1 + u * r1, w2 - u * r2);
                        Proximity { distance, in_contact: false, closest_points: Some(points) }
                    } else {
                        touching
                    }
                }
                ClosestPoints::Intersecting | ClosestPoints::Disjoint => touching,
            }
        }
    }
}

/// Distance between a ball or capsule at `pos1` and another at `pos2`: Eqs. (25)-(29) on the
/// world segments, minus the radii; negative when they overlap (then minus the penetration depth,
/// exact as long as the two axis segments do not cross). `None` when a shape is neither ball nor
/// capsule, or a pose is not finite.
pub fn swept_segment_signed_distance(
    pos1: &Isometry3<f64>,
    s1: &Shape,
    pos2: &Isometry3<f64>,
    s2: &Shape,
) -> Option<f64> {
    check_pose("pose 1 translation", "pose 1", pos1).ok()?;
    check_pose("pose 2 translation", "pose 2", pos2).ok()?;
    match relation(&Placed::new(pos1, s1), &Placed::new(pos2, s2), false) {
        Relation::Swept { signed, .. } => Some(signed),
        Relation::Gjk => None,
    }
}

/// Minimal distance between shape `s1` at pose `pos1` and `s2` at `pos2` (world poses, each
/// mapping its shape's local coordinates into the world); zero when they touch or overlap.
///
/// Allocation-free. A pose with a NaN or infinite entry is an error (parry3d's GJK would assert).
/// Accuracy: exact to rounding for balls and capsules against each other (closed form), against
/// cuboids and hulls (GJK on the core segment, which terminates exactly on a polytope) and against
/// circular and elliptical cylinders (exact foot points and a certified search along the
/// segment). Solid-solid pairs of curved shapes use GJK: its relative stopping rule
/// (`sqrt(10 eps)`, about 5e-8 of the distance) or worse when its simplex stalls on a smooth
/// surface (measured up to 1e-5; see `docs/errata.md`).
///
/// ```
/// use collision::{query::distance, Shape};
/// use nalgebra::{Isometry3, Vector3};
/// let torso = Shape::elliptic_cylinder(0.15, 0.10, 0.30).unwrap();
/// let hand = Shape::ball(0.04).unwrap();
/// let d = distance(&Isometry3::identity(), &torso, &Isometry3::translation(0.0, 0.3, 0.0), &hand);
/// assert!((d.unwrap() - (0.3 - 0.10 - 0.04)).abs() < 1e-15);
/// ```
pub fn distance(pos1: &Isometry3<f64>, s1: &Shape, pos2: &Isometry3<f64>, s2: &Shape) -> Result<f64> {
    check_pose("pose 1 translation", "pose 1", pos1)?;
    check_pose("pose 2 translation", "pose 2", pos2)?;
    Ok(placed_distance(&Placed::new(pos1, s1), &Placed::new(pos2, s2)))
}

/// Whether the two shapes touch or overlap (the contact flag): `distance == 0`.
pub fn in_contact(pos1: &Isometry3<f64>, s1: &Shape, pos2: &Isometry3<f64>, s2: &Shape) -> Result<bool> {
    Ok(distance(pos1, s1, pos2, s2)? <= 0.0)
}

/// Distance, contact flag and witness points of two shapes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Proximity {
    /// Minimal distance, zero when touching or overlapping.
    pub distance: f64,
    /// The contact flag: the shapes touch or overlap.
    pub in_contact: bool,
    /// The closest points (world coordinates) on shape 1 and shape 2 when they are apart.
    pub closest_points: Option<(Vector3<f64>, Vector3<f64>)>,
}

/// Distance, contact flag and closest points of `s1` at `pos1` and `s2` at `pos2`, after checking
/// both poses (closed form for balls and capsules, GJK otherwise; allocation-free).
///
/// Penetration depth is given by [`swept_segment_signed_distance`] for balls and capsules; for the
/// other shapes it would need parry3d's EPA, which is behind its `alloc` feature (not enabled).
///
/// ```
/// use collision::{query::proximity, Shape};
/// use nalgebra::Isometry3;
/// let a = Shape::ball(0.1).unwrap();
/// let b = Shape::cylinder(0.2, 0.05).unwrap();
/// let p = proximity(&Isometry3::identity(), &a, &Isometry3::translation(0.2, 0.0, 0.0), &b).unwrap();
/// assert!(!p.in_contact && (p.distance - 0.05).abs() < 1e-9);
/// let (p1, p2) = p.closest_points.unwrap();
/// assert!((p1.x - 0.1).abs() < 1e-9 && (p2.x - 0.15).abs() < 1e-9);
/// let q = proximity(&Isometry3::identity(), &a, &Isometry3::translation(0.12, 0.0, 0.0), &b).unwrap();
/// assert!(q.in_contact && q.distance == 0.0 && q.closest_points.is_none());
/// ```
pub fn proximity(pos1: &Isometry3<f64>, s1: &Shape, pos2: &Isometry3<f64>, s2: &Shape) -> Result<Proximity> {
    check_pose("pose 1 translation", "pose 1", pos1)?;
    check_pose("pose 2 translation", "pose 2", pos2)?;
    Ok(placed_proximity(&Placed::new(pos1, s1), &Placed::new(pos2, s2)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use kin_core::so3::{SplitMix64, random_rotation};
    use nalgebra::Translation3;

    /// parry3d's GJK on curved shapes (capsules, cylinders, the elliptical cylinder), in the
    /// tests' unit (shapes of 0.01 .. 0.3, distances up to ~1.5): the measured worst errors
    /// (1.7e-6 capsule-capsule, 7.1e-6 segment-elliptical cylinder) with a margin; GJK's own
    /// stopping rule is relative, ~5e-8 of the distance, but its simplex can stall earlier on
    /// smooth surfaces. Only the comparisons with GJK use it: our paths are exact.
    const GJK_CURVED: f64 = 2e-5;
    /// Exact paths: balls against polytopes (GJK on the centre point terminates exactly on a
    /// vertex, edge or face) and against cylinders (exact foot point); measured worst 1.7e-16.
    const GJK_FLAT: f64 = 1e-12;

    /// Exact distance from `p` (local coordinates) to the solid elliptical cylinder: the set is
    /// an ellipse times an interval, so the squared distance is the sum of the 2-D distance to the
    /// ellipse (Eberly's monotone root `t` of `(a x/(t+a^2))^2 + (b y/(t+b^2))^2 = 1`, by
    /// bisection) and the 1-D distance to `[-h, h]`.
    fn elliptic_reference(a: f64, b: f64, h: f64, p: &Vector3<f64>) -> f64 {
        let (x, y) = (p.x.abs(), p.y.abs());
        let dz = (p.z.abs() - h).max(0.0);
        let dr = if (x / a).powi(2) + (y / b).powi(2) <= 1.0 {
            0.0
        } else {
            let f = |t: f64| (a * x / (t + a * a)).powi(2) + (b * y / (t + b * b)).powi(2) - 1.0;
            let (mut lo, mut hi) = (0.0, a.max(b) * (x + y) + 1.0);
            for _ in 0..200 {
                let mid = 0.5 * (lo + hi);
                if f(mid) > 0.0 { lo = mid } else { hi = mid }
            }
            let t = 0.5 * (lo + hi);
            (x - a * a * x / (t + a * a)).hypot(y - b * b * y / (t + b * b))
        };
        dr.hypot(dz)
    }

    fn random_pose(g: &mut SplitMix64, i: u64) -> Isometry3<f64> {
        let t = Translation3::new(g.next_f64() - 0.5, g.next_f64() - 0.5, g.next_f64() - 0.5);
        Isometry3::from_parts(t, random_rotation(9, i))
    }

    #[test]
    fn ball_against_elliptic_cylinder_matches_the_reference() {
        let (a, b, h, r) = (0.15, 0.1, 0.3, 0.02);
        let torso = Shape::elliptic_cylinder(a, b, h).unwrap();
        let ball = Shape::ball(r).unwrap();
        let mut g = SplitMix64::new(4);
        let mut worst = 0.0f64;
        for i in 0..2000 {
            let pose = random_pose(&mut g, i);
            let c = pose.translation.vector * 2.0;
            let centre = Isometry3::translation(c.x, c.y, c.z);
            let local = pose.inverse_transform_point(&Point3::from(c)).coords;
            let expected = (elliptic_reference(a, b, h, &local) - r).max(0.0);
            let d = distance(&pose, &torso, &centre, &ball).unwrap();
            worst = worst.max((d - expected).abs());
            let p = proximity(&pose, &torso, &centre, &ball).unwrap();
            assert!((p.distance - d).abs() < GJK_CURVED, "{} vs {d}", p.distance);
            assert_eq!(p.in_contact, expected == 0.0);
        }
        println!("elliptic cylinder vs ball: worst |ours - reference| = {worst:e}");
        assert!(worst < 1e-12, "worst error {worst:e}");
    }

    #[test]
    fn cylinder_and_cuboid_against_closed_forms() {
        let cyl = Shape::cylinder(0.2, 0.05).unwrap();
        let cub = Shape::cuboid(Vector3::new(0.1, 0.2, 0.3)).unwrap();
        let ball = Shape::ball(0.01).unwrap();
        let hull = Shape::convex_hull(&[
            Vector3::new(-0.1, -0.2, -0.3),
            Vector3::new(0.1, -0.2, -0.3),
            Vector3::new(-0.1, 0.2, -0.3),
            Vector3::new(0.1, 0.2, -0.3),
            Vector3::new(-0.1, -0.2, 0.3),
            Vector3::new(0.1, -0.2, 0.3),
            Vector3::new(-0.1, 0.2, 0.3),
            Vector3::new(0.1, 0.2, 0.3),
        ])
        .unwrap();
        let mut g = SplitMix64::new(8);
        let id = Isometry3::identity();
        let mut worst = [0.0f64; 3];
        for _ in 0..1000 {
            let p = Vector3::new(g.next_f64() - 0.5, g.next_f64() - 0.5, g.next_f64() - 0.5);
            let at = Isometry3::translation(p.x, p.y, p.z);
            let cyl_ref = ((p.xy().norm() - 0.05).max(0.0)).hypot((p.z.abs() - 0.2).max(0.0));
            worst[0] =
                worst[0].max((distance(&id, &cyl, &at, &ball).unwrap() - (cyl_ref - 0.01).max(0.0)).abs());
            let q = p.abs() - Vector3::new(0.1, 0.2, 0.3);
            let box_ref = q.map(|x| x.max(0.0)).norm();
            let expected = (box_ref - 0.01).max(0.0);
            worst[1] = worst[1].max((distance(&id, &cub, &at, &ball).unwrap() - expected).abs());
            worst[2] = worst[2].max((distance(&id, &hull, &at, &ball).unwrap() - expected).abs());
        }
        println!(
            "worst |GJK - exact| vs a ball: cylinder {:e}, cuboid {:e}, hull {:e}",
            worst[0], worst[1], worst[2]
        );
        assert!(worst[0] < GJK_FLAT && worst[1] < GJK_FLAT && worst[2] < GJK_FLAT, "{worst:?}");
    }

    #[test]
    fn capsule_closed_form_matches_gjk_and_is_symmetric() {
        let mut g = SplitMix64::new(12);
        let mut v = || Vector3::new(g.next_f64() - 0.5, g.next_f64() - 0.5, g.next_f64() - 0.5);
        let mut worst = 0.0f64;
        for i in 0..1000 {
            let c1 = Shape::capsule(v(), v(), 0.03).unwrap();
            let c2 = Shape::capsule(v(), v(), 0.01).unwrap();
            let (p1, p2) =
                (random_pose(&mut SplitMix64::new(i), i), random_pose(&mut SplitMix64::new(i + 7), i + 1));
            let closed = distance(&p1, &c1, &p2, &c2).unwrap();
            let gjk = distance_support_map_support_map(&p1.inv_mul(&p2), c1.support_map(), c2.support_map());
            worst = worst.max((closed - gjk).abs());
            assert!((closed - distance(&p2, &c2, &p1, &c1).unwrap()).abs() < 1e-15);
            let prox = proximity(&p1, &c1, &p2, &c2).unwrap();
            assert_eq!(prox.distance, closed);
            if let Some((w1, w2)) = prox.closest_points {
                assert!(((w2 - w1).norm() - closed).abs() < 1e-12);
            }
        }
        println!("capsule-capsule: worst |closed form - GJK| = {worst:e}");
        assert!(worst < GJK_CURVED, "{worst:e}");
    }

    /// Capsule axes against the (exact) elliptical cylinder: never above GJK (both are true
    /// distances of points of the shapes, and ours is the optimum), within GJK's tolerance of it,
    /// and never above the best of 2,001 points sampled along the axis.
    #[test]
    fn capsule_against_elliptic_cylinder_is_exact() {
        let torso = Shape::elliptic_cylinder(0.15, 0.1, 0.3).unwrap();
        let mut g = SplitMix64::new(21);
        let mut worst = 0.0f64;
        for i in 0..300 {
            let pose = random_pose(&mut g, i);
            let mut v = || Vector3::new(g.next_f64() - 0.5, g.next_f64() - 0.5, g.next_f64() - 0.5) * 1.2;
            let (a, b, r) = (v(), v(), 0.01);
            let cap = Shape::capsule(a, b, r).unwrap();
            let id = Isometry3::identity();
            let ours = distance(&id, &cap, &pose, &torso).unwrap();
            let gjk = (distance_support_map_support_map(
                &pose,
                &parry3d_f64::shape::Segment::new(a.into(), b.into()),
                torso.support_map(),
            ) - r)
                .max(0.0);
            assert!(ours <= gjk + 1e-12, "{ours} > {gjk}");
            worst = worst.max(gjk - ours);
            let e = torso.as_elliptic_cylinder().unwrap();
            let sampled = (0..=2000)
                .map(|k| {
                    let q = a + (b - a) * (k as f64 / 2000.0);
                    e.distance_to_point(&pose.inverse_transform_point(&Point3::from(q)).coords)
                })
                .fold(f64::INFINITY, f64::min);
            assert!(ours <= (sampled - r).max(0.0) + 1e-12, "{ours} vs sampled {sampled}");
            let p = proximity(&id, &cap, &pose, &torso).unwrap();
            assert_eq!(p.distance, ours);
            if let Some((w1, w2)) = p.closest_points {
                assert!(((w2 - w1).norm() - ours).abs() < 1e-12);
                let q = proximity(&pose, &torso, &id, &cap).unwrap();
                assert_eq!(q.closest_points, Some((w2, w1)));
            }
        }
        println!("capsule vs elliptic cylinder: worst GJK excess over the exact distance {worst:e}");
        assert!(worst < GJK_CURVED);
    }

    #[test]
    fn nan_pose_is_an_error() {
        let b = Shape::ball(0.1).unwrap();
        let bad = Isometry3::translation(f64::NAN, 0.0, 0.0);
        let e = distance(&Isometry3::identity(), &b, &bad, &b).unwrap_err();
        assert!(in_contact(&bad, &b, &bad, &b).is_err());
        assert_eq!(e.to_string(), "pose 2 translation[0] must be finite, got NaN");
        assert!(proximity(&bad, &b, &Isometry3::identity(), &b).is_err());
    }
}
