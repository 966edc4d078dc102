//! # collision: leg, actuator and body interference
//!
//! How close do two parts of a mechanism come, and where. Used by all three mechanism crates:
//! Lenarčič et al. choose `φ_R0` partly from the minimal distances between the legs (Fig. 8), Suh
//! et al.'s dexterity space is cut by actuator collisions, and Korayem's workspace excludes the
//! body.
//!
//! | paper | equation | function |
//! |---|---|---|
//! | Lenarčič et al. | Eq. (25) `L = sqrt((m-n)^T (m-n))` | [`SegmentDistance::distance`], [`PointSegmentDistance::distance`] |
//! | Lenarčič et al. | Eqs. (26, 27) `m = m1 + k_m (m2-m1)`, `n = n1 + k_n (n2-n1)` | [`SegmentDistance::point_on_a`] (`s = k_m`), [`SegmentDistance::point_on_b`] (`t = k_n`) |
//! | Lenarčič et al. | Eqs. (28, 29) `(k_m, k_n) = Q^{-1} (...)`, lines | [`line_line_parameters`]; restricted to segments in [`segment_segment`] |
//! | Lenarčič et al. | Eq. (30) point to segment, **sign corrected** | [`point_segment`] |
//!
//! The closed forms keep the closest points on the segments exactly (`0 <= s, t <= 1`), handle
//! parallel, collinear, zero-length and touching segments, allocate nothing, and are total for
//! finite input (NaN in, NaN out; [`try_segment_segment`] and [`try_point_segment`] check first).
//! Interpretation decisions are in `docs/errata.md`.
//!
//! | module | what |
//! |---|---|
//! | [`segment`] | the closed forms above (timed beside parry3d's in `cargo bench -p collision --bench distance`) |
//! | [`shape`] | [`Shape`]: ball, capsule, cylinder (axis z), cuboid, convex hull, and Korayem's elliptical-cylinder body as an exact support map ([`EllipticCylinder`]) |
//! | [`query`] | distance, contact flag and closest points of two shapes at two poses: the closed form for balls and capsules, exact foot points for capsules against (elliptical) cylinders, parry3d's GJK otherwise |
//! | [`disc`] | distances to a flat disc (Suh et al.'s plates): point in closed form, segment by the root of its convex distance's slope |
//! | [`error`] | [`CollisionError`]: every bad input (negative radius, NaN pose) is an error, never a panic |
//!
//! Invariants: lengths are in the caller's unit (the papers use metres) and bounded by
//! [`MAX_COORDINATE`] at the checked entry points; poses map local into world coordinates; this
//! is the only crate that imports parry3d, and it uses the workspace's nalgebra.
//!
//! ```
//! use nalgebra::Vector3;
//! use collision::{segment_segment, point_segment};
//! // Two crossing legs 0.1 apart.
//! let d = segment_segment(
//!     &Vector3::new(-1.0, 0.0, 0.0), &Vector3::new(1.0, 0.0, 0.0),
//!     &Vector3::new(0.0, -1.0, 0.1), &Vector3::new(0.0, 1.0, 0.1),
//! );
//! assert!((d.distance - 0.1).abs() < 1e-15 && (d.s - 0.5).abs() < 1e-15);
//! let p = point_segment(&Vector3::new(2.0, 1.0, 0.0), &Vector3::zeros(), &Vector3::x());
//! assert_eq!((p.t, p.distance), (1.0, 2f64.sqrt()));
//! ```

pub mod disc;
pub mod error;
mod interior;
pub mod query;
pub mod segment;
pub mod shape;

pub use error::{CollisionError, MAX_COORDINATE, Result};
pub use segment::{
    PointSegmentDistance, PreparedSegment, SegmentDistance, line_line_parameters, point_segment,
    segment_segment, try_point_segment, try_segment_segment,
};
pub use shape::{EllipticCylinder, Shape};
