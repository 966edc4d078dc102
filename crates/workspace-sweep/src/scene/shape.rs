//! The shapes a scene's parts take (cylinders, telescopes, spheres, discs, polylines), each
//! validated when made.

use serde::Serialize;

use super::{MAX_POLYLINE_POINTS, Result, SceneError, count, point, positive, unit_vector};

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The geometry of one part in one pose, in the scene's length unit and frame.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
pub enum Shape {
    /// A solid cylinder between two points.
    Cylinder {
        /// One end's centre.
        a: [f64; 3],
        /// The other end's centre.
        b: [f64; 3],
        /// Radius.
        radius: f64,
    },
    /// A cylinder of elliptical cross-section between two points: semi-axis `semi_x` along
    /// `x_axis` (a unit vector perpendicular to b − a) and `semi_y` along (b − a) × x_axis.
    EllipticCylinder {
        /// One end's centre.
        a: [f64; 3],
        /// The other end's centre.
        b: [f64; 3],
        /// Semi-axis along `x_axis`.
        semi_x: f64,
        /// The other semi-axis.
        semi_y: f64,
        /// The direction of `semi_x` (unit, perpendicular to the axis).
        x_axis: [f64; 3],
    },
    /// A sphere.
    Sphere {
        /// Centre.
        centre: [f64; 3],
        /// Radius.
        radius: f64,
    },
    /// A disc (a flat cylinder) of `thickness` centred at `centre` with axis `normal` (unit).
    Disc {
        /// Centre.
        centre: [f64; 3],
        /// Unit normal.
        normal: [f64; 3],
        /// Radius.
        radius: f64,
        /// Thickness along the normal.
        thickness: f64,
    },
    /// A tube through points (at least two).
    Polyline {
        /// The points in order.
        points: Vec<[f64; 3]>,
        /// The tube's radius.
        radius: f64,
    },
}

impl Shape {
    /// A cylinder from `a` to `b` (distinct points) of `radius > 0`.
    pub fn cylinder(a: [f64; 3], b: [f64; 3], radius: f64) -> Result<Self> {
        let (a, b) = (point("cylinder end a", a)?, point("cylinder end b", b)?);
        unit_vector("cylinder axis", [b[0] - a[0], b[1] - a[1], b[2] - a[2]])?;
        Ok(Shape::Cylinder { a, b, radius: positive("cylinder radius", radius)? })
    }

    /// An elliptic cylinder (see [`Shape::EllipticCylinder`]); `x_axis` is normalised and must
    /// be perpendicular to b − a (to 1e-9).
    pub fn elliptic_cylinder(
        a: [f64; 3],
        b: [f64; 3],
        semi_x: f64,
        semi_y: f64,
        x_axis: [f64; 3],
    ) -> Result<Self> {
        let (a, b) = (point("cylinder end a", a)?, point("cylinder end b", b)?);
        let axis = unit_vector("cylinder axis", [b[0] - a[0], b[1] - a[1], b[2] - a[2]])?;
        let x_axis = unit_vector("cylinder x axis", x_axis)?;
        if dot(axis, x_axis).abs() > 1e-9 {
            return Err(SceneError::Direction(
                "an elliptic cylinder's x axis must be perpendicular to its axis",
            ));
        }
        Ok(Shape::EllipticCylinder {
            a,
            b,
            semi_x: positive("semi-axis x", semi_x)?,
            semi_y: positive("semi-axis y", semi_y)?,
            x_axis,
        })
    }

    /// A sphere of `radius > 0`.
    pub fn sphere(centre: [f64; 3], radius: f64) -> Result<Self> {
        Ok(Shape::Sphere {
            centre: point("sphere centre", centre)?,
            radius: positive("sphere radius", radius)?,
        })
    }

    /// A disc; `normal` is normalised.
    pub fn disc(centre: [f64; 3], normal: [f64; 3], radius: f64, thickness: f64) -> Result<Self> {
        Ok(Shape::Disc {
            centre: point("disc centre", centre)?,
            normal: unit_vector("disc normal", normal)?,
            radius: positive("disc radius", radius)?,
            thickness: positive("disc thickness", thickness)?,
        })
    }

    /// A link from `a` to `b`: a cylinder, or a sphere of `radius` at `a` where the two points
    /// are closer than 1e-9 of the link's radius (a link of zero length in some design).
    pub fn link(a: [f64; 3], b: [f64; 3], radius: f64) -> Result<Self> {
        let d = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        if dot(d, d).sqrt() <= 1e-9 * radius.abs() {
            Shape::sphere(a, radius)
        } else {
            Shape::cylinder(a, b, radius)
        }
    }

    /// A telescopic actuator from `from` to `to`: the housing, a cylinder of `radius` from
    /// `from` towards `to`, and the rod, a cylinder of `rod_radius` back from `to`; each `part`
    /// long, or the actuator's length where that is shorter (they overlap when `part` exceeds
    /// half the length, and a gap shows where it does not).
    pub fn telescope(
        from: [f64; 3],
        to: [f64; 3],
        part: f64,
        radius: f64,
        rod_radius: f64,
    ) -> Result<[Self; 2]> {
        let (from, to) = (point("actuator end", from)?, point("actuator end", to)?);
        let u = unit_vector("actuator axis", [to[0] - from[0], to[1] - from[1], to[2] - from[2]])?;
        let len = dot(u, [to[0] - from[0], to[1] - from[1], to[2] - from[2]]);
        let p = positive("actuator part length", part)?.min(len);
        let along = |o: [f64; 3], t: f64| [o[0] + u[0] * t, o[1] + u[1] * t, o[2] + u[2] * t];
        Ok([Shape::cylinder(from, along(from, p), radius)?, Shape::cylinder(along(to, -p), to, rod_radius)?])
    }

    /// A tube through 2 to [`MAX_POLYLINE_POINTS`] points.
    pub fn polyline(points: Vec<[f64; 3]>, radius: f64) -> Result<Self> {
        count("polyline points", points.len(), 2, MAX_POLYLINE_POINTS)?;
        for p in &points {
            point("polyline point", *p)?;
        }
        Ok(Shape::Polyline { points, radius: positive("polyline radius", radius)? })
    }
}
