//! The solids a mechanism is made of: balls, capsules (legs, actuators), cylinders, boxes, convex
//! hulls and the elliptical-cylinder torso of Korayem's body model, each validated on
//! construction and usable by the queries in [`crate::query`].
//!
//! Local frames: every shape is centred at its frame's origin; the axis of [`Shape::cylinder`] and
//! [`Shape::elliptic_cylinder`] is the local **z** axis (parry3d's `Cylinder` is along y; the swap is
//! done inside, see [`ZCylinder`]).

use nalgebra::{Point3, Vector3};
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, SupportMap};

use crate::error::{CollisionError, Result};

/// Checks a dimension: finite and in `[0, MAX_COORDINATE]`.
pub(crate) fn check_dimension(body: &str, what: &'static str, value: f64) -> Result<f64> {
    if (0.0..=crate::error::MAX_COORDINATE).contains(&value) {
        // `abs` turns -0.0 into +0.0: parry3d asserts `is_sign_positive` on radii.
        Ok(value.abs())
    } else {
        Err(CollisionError::InvalidDimension {
            body: body.to_string(),
            what,
            value,
            requirement: "in [0, 1e9]",
        })
    }
}

/// A solid elliptical cylinder with its axis along local z: `(x/a)^2 + (y/b)^2 <= 1`, `|z| <= h`.
/// Korayem approximates the body by one (Sec. 4, "the body approximated by an elliptical
/// cylinder"); the paper gives no dimensions, so they come from the caller's description.
///
/// Exact: its support map is closed-form, so GJK treats it without facet approximation. The
/// support point in direction `d` is `(a^2 d_x, b^2 d_y) / sqrt(a^2 d_x^2 + b^2 d_y^2)` on the
/// ellipse and `h sign(d_z)` along the axis.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipticCylinder {
    pub(crate) semi_axis_x: f64,
    pub(crate) semi_axis_y: f64,
    pub(crate) half_height: f64,
}

/// Most steps of the segment search: bisection alone shrinks the bracket below 1e-18 of the
/// segment in 60, so the certificate is met long before.
const SEGMENT_STEPS: usize = 60;

/// One evaluation of the distance along a segment.
#[derive(Clone, Copy)]
struct Sample {
    t: f64,
    f: f64,
    slope: f64,
    q: Vector3<f64>,
    foot: Vector3<f64>,
}

impl Sample {
    fn result(&self) -> (f64, Vector3<f64>, Vector3<f64>) {
        (self.f, self.q, self.foot)
    }
}

/// The search stops once the certified gap to the minimum is below this, relative to the size of
/// the problem (the cylinder's largest dimension plus the segment's length).
const SEGMENT_TOL: f64 = 1e-14;

impl EllipticCylinder {
    /// A cylinder with these semi-axes and half height, each finite and in `[0, MAX_COORDINATE]`.
    ///
    /// ```
    /// use collision::EllipticCylinder;
    /// assert!(EllipticCylinder::new(0.3, 0.1, 0.5).is_ok());
    /// assert!(EllipticCylinder::new(0.3, 0.1, -0.5).is_err());
    /// ```
    pub fn new(semi_axis_x: f64, semi_axis_y: f64, half_height: f64) -> Result<Self> {
        Ok(Self {
            semi_axis_x: check_dimension("", "semi-axis x", semi_axis_x)?,
            semi_axis_y: check_dimension("", "semi-axis y", semi_axis_y)?,
            half_height: check_dimension("", "half height", half_height)?,
        })
    }

    /// Semi-axis along local x.
    pub fn semi_axis_x(&self) -> f64 {
        self.semi_axis_x
    }

    /// Semi-axis along local y.
    pub fn semi_axis_y(&self) -> f64 {
        self.semi_axis_y
    }

    /// Half of the height along local z.
    pub fn half_height(&self) -> f64 {
        self.half_height
    }

    /// The point of the solid closest to `p` (local coordinates; `p` itself when inside).
    ///
    /// The solid is an ellipse times an interval, so the foot point is the 2-D foot on the
    /// elliptical disc with the axial coordinate clamped to `[-h, h]`. The 2-D foot outside the
    /// disc is `(a^2 x / (t + a^2), b^2 y / (t + b^2))` at the root `t > 0` of
    /// `F(t) = (a x / (t + a^2))^2 + (b y / (t + b^2))^2 - 1`, which is convex and decreasing, so
    /// Newton's method started left of the root (where `F >= 0`) climbs to it monotonically
    /// (Eberly, "Distance from a point to an ellipse").
    pub fn closest_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        let (a, b, h) = (self.semi_axis_x, self.semi_axis_y, self.half_height);
        let (x, y) = (p.x.abs(), p.y.abs());
        let (fx, fy) = if a * a == 0.0 || b * b == 0.0 {
            // a flat strip |x| <= a, |y| <= b (one of them zero, or so small that its square
            // underflows and the ellipse foot's division would give NaN)
            (x.min(a), y.min(b))
        } else if (x / a).powi(2) + (y / b).powi(2) <= 1.0 {
            (x, y)
        } else if y == 0.0 {
            (a, 0.0)
        } else if x == 0.0 {
            (0.0, b)
        } else {
            let (ax, by, aa, bb) = (a * x, b * y, a * a, b * b);
            let mut t = (ax - aa).max(by - bb);
            for _ in 0..100 {
                let (u, v) = (ax / (t + aa), by / (t + bb));
                let f = u * u + v * v - 1.0;
                let df = -2.0 * (u * u / (t + aa) + v * v / (t + bb));
                let next = t - f / df;
                // monotone ascent: stop when it stalls (converged) or on NaN
                match next.partial_cmp(&t) {
                    Some(core::cmp::Ordering::Greater) => t = next,
                    _ => break,
                }
            }
            (aa * x / (t + aa), bb * y / (t + bb))
        };
        Vector3::new(fx.copysign(p.x), fy.copysign(p.y), p.z.clamp(-h, h))
    }

    /// Exact distance from `p` (local coordinates) to the solid, zero inside.
    pub fn distance_to_point(&self, p: &Vector3<f64>) -> f64 {
        (p - self.closest_point(p)).norm()
    }

    /// Closest points of the segment `p0`-`p1` (local coordinates) and the solid, and their
    /// distance (zero when the segment enters the solid).
    ///
    /// The distance to a convex set is convex along a segment, with derivative `d . u` (`d` the
    /// segment direction, `u` the unit vector from the foot point to the segment point), so the
    /// minimiser is an end where that derivative points outwards, or the root of the derivative,
    /// found by a safeguarded secant (regula falsi, bisection when the secant step lands near the
    /// bracket's ends). Stops when the tangents at the bracket's ends, which lie below a convex
    /// function, certify the best point found to within 1e-14 of the problem's size.
    /// The best evaluated point is returned, so the answer is always a true distance.
    pub fn closest_to_segment(
        &self,
        p0: &Vector3<f64>,
        p1: &Vector3<f64>,
    ) -> (f64, Vector3<f64>, Vector3<f64>) {
        let d = p1 - p0;
        let eval = |t: f64| {
            let q = p0 + d * t;
            let foot = self.closest_point(&q);
            let r = q - foot;
            let f = r.norm();
            let slope = if f > 0.0 { d.dot(&r) / f } else { 0.0 };
            Sample { t, f, slope, q, foot }
        };
        let (mut lo, mut hi) = (eval(0.0), eval(1.0));
        if lo.f == 0.0 || lo.slope >= 0.0 {
            return lo.result();
        }
        if hi.f == 0.0 || hi.slope <= 0.0 {
            return hi.result();
        }
        let mut best = if lo.f <= hi.f { lo } else { hi };
        let tol = SEGMENT_TOL * (self.semi_axis_x.max(self.semi_axis_y).max(self.half_height) + d.norm());
        for _ in 0..SEGMENT_STEPS {
            // the tangents at the two ends meet at the lowest point a convex f can reach
            let cross = (hi.f - lo.f + lo.slope * lo.t - hi.slope * hi.t) / (lo.slope - hi.slope);
            let lower = lo.f + lo.slope * (cross - lo.t);
            if best.f - lower <= tol {
                break;
            }
            let w = hi.t - lo.t;
            let secant = lo.t - lo.slope * w / (hi.slope - lo.slope);
            let t = if secant > lo.t + 0.1 * w && secant < hi.t - 0.1 * w { secant } else { lo.t + 0.5 * w };
            let m = eval(t);
            if m.f < best.f {
                best = m;
            }
            if m.f == 0.0 {
                break;
            }
            if m.slope < 0.0 {
                lo = m;
            } else {
                hi = m;
            }
        }
        best.result()
    }
}

impl SupportMap for EllipticCylinder {
    fn local_support_point(&self, dir: &Vector3<f64>) -> Point3<f64> {
        let (ax, by) = (self.semi_axis_x * dir.x, self.semi_axis_y * dir.y);
        let n = ax.hypot(by);
        let (x, y) =
            if n > 0.0 { (self.semi_axis_x * ax / n, self.semi_axis_y * by / n) } else { (0.0, 0.0) };
        let z = if dir.z >= 0.0 { self.half_height } else { -self.half_height };
        Point3::new(x, y, z)
    }
}

/// parry3d's [`Cylinder`] (axis along y) seen with its axis along local z: the support map of the
/// reflection `(x, y, z) -> (x, z, y)` of a shape symmetric under that reflection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZCylinder(pub Cylinder);

impl SupportMap for ZCylinder {
    fn local_support_point(&self, dir: &Vector3<f64>) -> Point3<f64> {
        let p = self.0.local_support_point(&Vector3::new(dir.x, dir.z, dir.y));
        Point3::new(p.x, p.z, p.y)
    }
}

/// The convex hull of a finite point set, as a support map: the support point in a direction is
/// the vertex with the largest dot product, which is exactly the hull's support point, so no hull
/// needs to be built. (parry3d's `ConvexPolyhedron` needs its `alloc` feature, which the workspace
/// does not enable.) At least one point; a flat or degenerate set is a valid (thin) convex set.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPoints {
    points: Vec<Point3<f64>>,
}

impl ConvexPoints {
    /// The points, in local coordinates.
    pub fn points(&self) -> &[Point3<f64>] {
        &self.points
    }
}

impl SupportMap for ConvexPoints {
    fn local_support_point(&self, dir: &Vector3<f64>) -> Point3<f64> {
        let mut best = Point3::origin();
        let mut best_dot = f64::NEG_INFINITY;
        for p in &self.points {
            let d = p.coords.dot(dir);
            if d > best_dot {
                best_dot = d;
                best = *p;
            }
        }
        best
    }
}

/// One solid, in its own local frame.
#[derive(Debug, Clone)]
#[non_exhaustive]
pub enum Shape {
    /// A ball centred at the origin.
    Ball(Ball),
    /// A capsule: the segment `a`-`b` (local coordinates) swept by a ball of the given radius.
    Capsule(Capsule),
    /// A solid circular cylinder along local z.
    Cylinder(ZCylinder),
    /// A box with the given half extents.
    Cuboid(Cuboid),
    /// The convex hull of a point set.
    Convex(ConvexPoints),
    /// The elliptical-cylinder torso, exact.
    EllipticCylinder(EllipticCylinder),
}

impl Shape {
    /// A ball of `radius >= 0` (zero is a point).
    pub fn ball(radius: f64) -> Result<Self> {
        Ok(Self::Ball(Ball::new(check_dimension("", "radius", radius)?)))
    }

    /// A capsule of `radius >= 0` around the local segment `a`-`b` (radius zero is a segment).
    pub fn capsule(a: Vector3<f64>, b: Vector3<f64>, radius: f64) -> Result<Self> {
        crate::error::check_vector("capsule end a", &a)?;
        crate::error::check_vector("capsule end b", &b)?;
        let radius = check_dimension("", "radius", radius)?;
        Ok(Self::Capsule(Capsule::new(Point3::from(a), Point3::from(b), radius)))
    }

    /// A solid cylinder along local z, `|z| <= half_height`, of `radius` (both `>= 0`).
    pub fn cylinder(half_height: f64, radius: f64) -> Result<Self> {
        let h = check_dimension("", "half height", half_height)?;
        let r = check_dimension("", "radius", radius)?;
        Ok(Self::Cylinder(ZCylinder(Cylinder::new(h, r))))
    }

    /// A box with `half_extents >= 0`.
    pub fn cuboid(half_extents: Vector3<f64>) -> Result<Self> {
        for &h in half_extents.iter() {
            check_dimension("", "half extent", h)?;
        }
        Ok(Self::Cuboid(Cuboid::new(half_extents)))
    }

    /// The convex hull of `points` (local coordinates); an error if a point is not finite or the
    /// set is empty.
    pub fn convex_hull(points: &[Vector3<f64>]) -> Result<Self> {
        for p in points {
            crate::error::check_vector("convex hull point", p)?;
        }
        if points.is_empty() {
            return Err(CollisionError::DegenerateShape {
                body: String::new(),
                reason: "a convex hull needs at least one point".to_string(),
            });
        }
        Ok(Self::Convex(ConvexPoints { points: points.iter().map(|p| Point3::from(*p)).collect() }))
    }

    /// Korayem's elliptical-cylinder body: semi-axes along local x and y, axis along local z.
    pub fn elliptic_cylinder(semi_axis_x: f64, semi_axis_y: f64, half_height: f64) -> Result<Self> {
        Ok(Self::EllipticCylinder(EllipticCylinder::new(semi_axis_x, semi_axis_y, half_height)?))
    }

    /// The shape as an exact elliptical cylinder (a circular cylinder is one with equal
    /// semi-axes), for the exact point and segment distances.
    pub fn as_elliptic_cylinder(&self) -> Option<EllipticCylinder> {
        match self {
            Self::EllipticCylinder(e) => Some(*e),
            Self::Cylinder(ZCylinder(c)) => Some(EllipticCylinder {
                semi_axis_x: c.radius,
                semi_axis_y: c.radius,
                half_height: c.half_height,
            }),
            _ => None,
        }
    }

    /// The shape as a support map, for GJK.
    pub fn support_map(&self) -> &dyn SupportMap {
        match self {
            Self::Ball(s) => s,
            Self::Capsule(s) => s,
            Self::Cylinder(s) => s,
            Self::Cuboid(s) => s,
            Self::Convex(s) => s,
            Self::EllipticCylinder(s) => s,
        }
    }

    /// The shape as a local segment and a radius, if it is a ball or a capsule (the shapes whose
    /// distances are the closed form of Eqs. (25)-(30) minus the radii).
    pub fn as_swept_segment(&self) -> Option<(Vector3<f64>, Vector3<f64>, f64)> {
        match self {
            Self::Ball(b) => Some((Vector3::zeros(), Vector3::zeros(), b.radius)),
            Self::Capsule(c) => Some((c.segment.a.coords, c.segment.b.coords, c.radius)),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bad_dimensions_are_errors_naming_the_value() {
        let e = Shape::ball(-0.1).unwrap_err();
        assert_eq!(e.to_string(), "radius of body `` = -0.1 is invalid: must be in [0, 1e9]");
        assert!(Shape::cylinder(f64::NAN, 1.0).is_err());
        assert!(Shape::elliptic_cylinder(0.2, -0.1, 0.3).is_err());
        assert!(Shape::cuboid(Vector3::new(1.0, f64::INFINITY, 1.0)).is_err());
        assert!(Shape::capsule(Vector3::zeros(), Vector3::new(f64::NAN, 0.0, 0.0), 0.1).is_err());
        assert!(matches!(Shape::convex_hull(&[]), Err(CollisionError::DegenerateShape { .. })));
        assert!(Shape::convex_hull(&[Vector3::new(0.0, f64::NAN, 0.0)]).is_err());
    }

    #[test]
    fn elliptic_support_maximises_the_dot_product() {
        let e = EllipticCylinder::new(0.3, 0.1, 0.5).unwrap();
        let mut rng = kin_core::so3::SplitMix64::new(5);
        for _ in 0..200 {
            let d = Vector3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5);
            let s = e.local_support_point(&d);
            assert!(((s.x / 0.3).powi(2) + (s.y / 0.1).powi(2) - 1.0).abs() < 1e-12);
            // no boundary point does better (dense sampling of the rim)
            for k in 0..720 {
                let th = k as f64 * core::f64::consts::TAU / 720.0;
                for z in [-0.5, 0.5] {
                    let q = Vector3::new(0.3 * th.cos(), 0.1 * th.sin(), z);
                    assert!(q.dot(&d) <= s.coords.dot(&d) + 1e-15);
                }
            }
        }
    }

    #[test]
    fn z_cylinder_has_its_axis_along_z() {
        let c = ZCylinder(Cylinder::new(0.5, 0.1));
        assert_eq!(c.local_support_point(&Vector3::new(0.0, 0.0, 1.0)).z, 0.5);
        assert_eq!(c.local_support_point(&Vector3::new(1.0, 0.0, 0.0)).x, 0.1);
        assert!((c.local_support_point(&Vector3::new(0.0, 1.0, 0.0)).y - 0.1).abs() < 1e-15);
    }
}
