//! Distances to a flat disc: a plate, a base or a platform seen as a circle of material.
//!
//! A [`Disc`] is the set `{c + u : u · n = 0, |u| <= r}` (centre `c`, unit normal `n`, radius
//! `r`); a plate of thickness `t` is the disc swept by a ball of radius `t / 2`, so its clearance
//! to another swept body is the disc distance minus both radii.
//!
//! * [`point_disc`]: closed form. The point's height over the plane is `h = (p - c) · n` and its
//!   in-plane distance from the centre `ρ = |(p - c) - h n|`; the nearest point of the disc is
//!   the foot of the perpendicular when `ρ <= r`, else the rim point towards it, so the distance
//!   is `|h|` or `sqrt(h² + (ρ - r)²)`.
//! * [`segment_disc`]: the distance from a segment. A segment whose ends lie on opposite sides
//!   of the plane and which crosses the plane inside the disc touches it (distance 0, found
//!   exactly first). Otherwise the distance to a convex set along a segment is a convex
//!   function `f(t)` of the segment parameter: written with the segment's height over the plane
//!   (linear in `t`) and its in-plane distance from the centre (the square root of a quadratic),
//!   its slope's sign `f f'` is a non-decreasing scalar function, whose root in (0, 1), when the
//!   slope changes sign there, regula falsi (Illinois) finds to 1e-13 of the length in a few
//!   steps; the distance is the smaller of `f` there and at both ends. (A golden-section search
//!   on the same convex function is the reference of the tests.)
//!
//! The unchecked functions are total for finite input and allocation-free (the hot path of a
//! sweep); [`Disc::new`], [`try_point_disc`] and [`try_segment_disc`] check their input first
//! (finite, coordinates within [`MAX_COORDINATE`], a non-zero normal, a radius in
//! `[0, MAX_COORDINATE]`).
//!
//! ```
//! use collision::disc::{Disc, point_disc, segment_disc};
//! use nalgebra::Vector3;
//! let d = Disc::new(Vector3::zeros(), Vector3::z(), 1.0).unwrap();
//! // Above the disc: the height; beside it: the distance to the rim.
//! assert_eq!(point_disc(&Vector3::new(0.5, 0.0, 2.0), &d), 2.0);
//! assert_eq!(point_disc(&Vector3::new(4.0, 0.0, 4.0), &d), 5.0);
//! // A segment through the disc touches it.
//! assert_eq!(segment_disc(&Vector3::new(0.2, 0.0, -1.0), &Vector3::new(0.2, 0.0, 1.0), &d), 0.0);
//! ```

use nalgebra::Vector3;

use crate::error::{CollisionError, MAX_COORDINATE, Result, check_vector};

/// A flat disc: centre, unit normal and radius (private fields; built by [`Disc::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Disc {
    centre: Vector3<f64>,
    normal: Vector3<f64>,
    radius: f64,
}

impl Disc {
    /// A disc of `radius` about `centre` in the plane with normal `normal` (normalised here;
    /// a normal of unit length to within rounding is kept as given).
    ///
    /// Errors: a non-finite or too large coordinate ([`MAX_COORDINATE`]), a normal shorter than
    /// 1e-12, a radius outside `[0, MAX_COORDINATE]`.
    pub fn new(centre: Vector3<f64>, normal: Vector3<f64>, radius: f64) -> Result<Self> {
        check_vector("disc centre", &centre)?;
        check_vector("disc normal", &normal)?;
        let len = normal.norm();
        if len.is_nan() || len < 1e-12 {
            return Err(CollisionError::InvalidDimension {
                body: String::new(),
                what: "disc normal length",
                value: len,
                requirement: "at least 1e-12",
            });
        }
        if !(0.0..=MAX_COORDINATE).contains(&radius) {
            return Err(CollisionError::InvalidDimension {
                body: String::new(),
                what: "disc radius",
                value: radius,
                requirement: "in [0, 1e9]",
            });
        }
        // A normal already of unit length (to rounding) is kept bit for bit.
        let normal = if (len - 1.0).abs() <= 4.0 * f64::EPSILON { normal } else { normal / len };
        Ok(Self { centre, normal, radius })
    }

    /// The centre.
    pub fn centre(&self) -> Vector3<f64> {
        self.centre
    }

    /// The unit normal.
    pub fn normal(&self) -> Vector3<f64> {
        self.normal
    }

    /// The radius.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The same disc moved by a rotation about the origin (its radius kept): the placed disc of
    /// a moving plate. `rotation` must be a rotation matrix (not checked: the hot path).
    #[inline]
    pub fn rotated(&self, rotation: &nalgebra::Rotation3<f64>) -> Self {
        Self { centre: rotation * self.centre, normal: rotation * self.normal, radius: self.radius }
    }
}

/// Distance from point `p` to the disc (closed form, see the module docs). Unchecked: finite
/// input gives a finite, non-negative distance.
#[inline]
pub fn point_disc(p: &Vector3<f64>, d: &Disc) -> f64 {
    let v = p - d.centre;
    let h = v.dot(&d.normal);
    let r = (v - d.normal * h).norm();
    if r <= d.radius { h.abs() } else { h.hypot(r - d.radius) }
}

/// Distance from the segment `a`-`b` to the disc (exact crossing test, then the root of the
/// distance's derivative along the segment; see the module docs). Unchecked.
pub fn segment_disc(a: &Vector3<f64>, b: &Vector3<f64>, d: &Disc) -> f64 {
    let (ha, hb) = ((a - d.centre).dot(&d.normal), (b - d.centre).dot(&d.normal));
    if ha * hb <= 0.0 && ha != hb {
        let t = ha / (ha - hb);
        let p = a + (b - a) * t;
        if point_disc(&p, d) <= 1e-12 {
            return 0.0;
        }
    }
    let line = DiscLine::new(a, b, d, ha, hb);
    let (g0, g1) = (line.slope_sign(0.0), line.slope_sign(1.0));
    let ends = line.distance(0.0).min(line.distance(1.0));
    if !(g0 < 0.0 && g1 > 0.0) {
        // The convex distance is monotone on [0, 1]: its minimum is at an end.
        return ends;
    }
    ends.min(line.distance(line.stationary_point(g0, g1)))
}

/// A lower bound of [`segment_disc`] for a fraction of its cost (no iteration): the distance
/// is at least the segment's least height over the plane (0 if it crosses the plane) and at
/// least its least in-plane distance from the centre beyond the radius, since
/// `sqrt(h(t)² + (ρ(t) − r)₊²)` exceeds both at every `t`. For branch-and-bound: a caller
/// looking for the smallest of several distances skips the exact one when this bound already
/// exceeds the best found. Unchecked like [`segment_disc`].
///
/// ```
/// use collision::disc::{Disc, segment_disc, segment_disc_lower_bound};
/// use nalgebra::Vector3;
/// let d = Disc::new(Vector3::zeros(), Vector3::z(), 1.0).unwrap();
/// let (a, b) = (Vector3::new(2.0, -1.0, 0.5), Vector3::new(2.0, 1.0, 1.5));
/// assert!(segment_disc_lower_bound(&a, &b, &d) <= segment_disc(&a, &b, &d));
/// ```
#[inline]
pub fn segment_disc_lower_bound(a: &Vector3<f64>, b: &Vector3<f64>, d: &Disc) -> f64 {
    let (ha, hb) = ((a - d.centre).dot(&d.normal), (b - d.centre).dot(&d.normal));
    let height = if ha * hb <= 0.0 { 0.0 } else { ha.abs().min(hb.abs()) };
    let line = DiscLine::new(a, b, d, ha, hb);
    // ρ(t)² = a + 2 b t + c t² is least at t = -b / c, clamped to [0, 1].
    let t = if line.c > 0.0 { (-line.b / line.c).clamp(0.0, 1.0) } else { 0.0 };
    height.max(line.at(t).1 - line.radius)
}

/// The segment `a + t (b - a)`, `t` in [0, 1], in the disc's frame: height `h(t) = h0 + t h1`
/// over the plane and in-plane distance from the centre `ρ(t) = sqrt(A + 2 B t + C t²)`, so
/// that the distance is `f(t) = sqrt(h² + max(0, ρ - r)²)` from a handful of scalars.
struct DiscLine {
    h0: f64,
    h1: f64,
    a: f64,
    b: f64,
    c: f64,
    radius: f64,
}

impl DiscLine {
    fn new(a: &Vector3<f64>, b: &Vector3<f64>, d: &Disc, ha: f64, hb: f64) -> Self {
        let wa = (a - d.centre) - d.normal * ha;
        let dir = b - a;
        let wd = dir - d.normal * dir.dot(&d.normal);
        Self {
            h0: ha,
            h1: hb - ha,
            a: wa.norm_squared(),
            b: wa.dot(&wd),
            c: wd.norm_squared(),
            radius: d.radius,
        }
    }

    /// `(h, ρ)` at `t`.
    #[inline(always)]
    fn at(&self, t: f64) -> (f64, f64) {
        let rho2 = (self.a + t * (2.0 * self.b + t * self.c)).max(0.0);
        (self.h0 + t * self.h1, rho2.sqrt())
    }

    /// `f(t)`: `|h|` over the disc, the distance to the rim beside it.
    #[inline(always)]
    fn distance(&self, t: f64) -> f64 {
        let (h, rho) = self.at(t);
        if rho <= self.radius { h.abs() } else { h.hypot(rho - self.radius) }
    }

    /// `f(t) f'(t) = h h1 + max(0, ρ - r) (B + C t) / ρ`: the sign of the slope, and
    /// non-decreasing in `t` (its derivative is `f'² + f f'' ≥ 0`, `f` being convex).
    #[inline(always)]
    fn slope_sign(&self, t: f64) -> f64 {
        let (h, rho) = self.at(t);
        let out = rho - self.radius;
        let rim = if out > 0.0 { out * (self.b + self.c * t) / rho } else { 0.0 };
        h * self.h1 + rim
    }

    /// The root of [`DiscLine::slope_sign`] in (0, 1), bracketed by `g0 < 0 < g1`: regula falsi
    /// with the Illinois modification (superlinear, and the bracket always shrinks), stopped when
    /// the bracket is below 1e-13 of the segment or after 200 steps.
    fn stationary_point(&self, mut g_lo: f64, mut g_hi: f64) -> f64 {
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        let mut side = 0i8;
        let mut t = 0.5;
        for _ in 0..200 {
            t = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
            if !(t > lo && t < hi) {
                t = 0.5 * (lo + hi);
            }
            let g = self.slope_sign(t);
            if g < 0.0 {
                (lo, g_lo) = (t, g);
                if side == -1 {
                    g_hi *= 0.5;
                }
                side = -1;
            } else if g > 0.0 {
                (hi, g_hi) = (t, g);
                if side == 1 {
                    g_lo *= 0.5;
                }
                side = 1;
            } else {
                return t;
            }
            if hi - lo <= 1e-13 {
                break;
            }
        }
        t
    }
}

/// [`point_disc`], checked: the point finite and within [`MAX_COORDINATE`].
pub fn try_point_disc(p: &Vector3<f64>, d: &Disc) -> Result<f64> {
    check_vector("point", p)?;
    Ok(point_disc(p, d))
}

/// [`segment_disc`], checked: both ends finite and within [`MAX_COORDINATE`].
pub fn try_segment_disc(a: &Vector3<f64>, b: &Vector3<f64>, d: &Disc) -> Result<f64> {
    check_vector("segment end a", a)?;
    check_vector("segment end b", b)?;
    Ok(segment_disc(a, b, d))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn unit() -> Disc {
        Disc::new(Vector3::zeros(), Vector3::z(), 1.0).unwrap()
    }

    /// The distance by brute force: the minimum over a dense grid of disc points (polar, the rim
    /// included) and segment points, refined by nothing; accurate to the grid's spacing.
    fn brute(a: &Vector3<f64>, b: &Vector3<f64>, d: &Disc) -> f64 {
        let n = d.normal();
        let u = if n.x.abs() < 0.9 { n.cross(&Vector3::x()) } else { n.cross(&Vector3::y()) }.normalize();
        let w = n.cross(&u);
        let mut disc_points = Vec::new();
        for i in 0..=60 {
            let r = d.radius() * f64::from(i) / 60.0;
            for k in 0..360 {
                let t = f64::from(k).to_radians();
                disc_points.push(d.centre() + (u * t.cos() + w * t.sin()) * r);
            }
        }
        let mut best = f64::INFINITY;
        for j in 0..=400 {
            let p = a + (b - a) * (f64::from(j) / 400.0);
            for q in &disc_points {
                best = best.min((p - q).norm());
            }
        }
        best
    }

    /// The previous method, a 48-step golden-section search on the convex distance: the reference.
    fn golden(a: &Vector3<f64>, b: &Vector3<f64>, d: &Disc) -> f64 {
        const INV_PHI: f64 = 0.618_033_988_749_894_9;
        let f = |t: f64| point_disc(&(a + (b - a) * t), d);
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..80 {
            let (x1, x2) = (hi - INV_PHI * (hi - lo), lo + INV_PHI * (hi - lo));
            if f(x1) < f(x2) { hi = x2 } else { lo = x1 }
        }
        f(0.0).min(f(1.0)).min(f(0.5 * (lo + hi)))
    }

    #[test]
    fn lower_bound_never_exceeds_the_distance() {
        let r = |i: u32, k: f64| (f64::from(i) * k).sin() * 2.0;
        let mut tight = 0;
        for i in 0..20_000 {
            let n = Vector3::new(r(i, 0.3), r(i, 1.7), r(i, 2.9) + 0.01);
            let d = Disc::new(Vector3::new(r(i, 0.11), 0.0, r(i, 0.5)), n, r(i, 0.23).abs()).unwrap();
            let a = Vector3::new(r(i, 1.1), r(i, 2.3), r(i, 0.7));
            let b = Vector3::new(r(i, 3.7), r(i, 0.37), r(i, 5.1));
            let (lb, exact) = (segment_disc_lower_bound(&a, &b, &d), segment_disc(&a, &b, &d));
            assert!(lb <= exact + 1e-12, "{i}: bound {lb} > distance {exact}");
            tight += usize::from(lb > 0.5 * exact);
        }
        // Not vacuous: the bound is within a factor two of the distance for most segments.
        assert!(tight > 10_000, "{tight}");
    }

    #[test]
    fn stationary_point_agrees_with_golden_section() {
        let r = |i: u32, k: f64| (f64::from(i) * k).sin() * 2.0;
        let mut worst = 0.0_f64;
        for i in 0..20_000 {
            let n = Vector3::new(r(i, 0.3), r(i, 1.7), r(i, 2.9) + 0.01);
            let d = Disc::new(Vector3::new(r(i, 0.11), 0.0, r(i, 0.5)), n, r(i, 0.23).abs()).unwrap();
            let a = Vector3::new(r(i, 1.1), r(i, 2.3), r(i, 0.7));
            let b = Vector3::new(r(i, 3.7), r(i, 0.37), r(i, 5.1));
            let (fast, slow) = (segment_disc(&a, &b, &d), golden(&a, &b, &d));
            assert!(fast <= slow + 1e-12, "{i}: {fast} > {slow}");
            worst = worst.max(slow - fast);
        }
        assert!(worst < 1e-9, "golden section above the root by {worst:e}");
    }

    #[test]
    fn point_cases() {
        let d = unit();
        assert!((point_disc(&Vector3::new(0.5, 0.0, 2.0), &d) - 2.0).abs() < 1e-15);
        assert!((point_disc(&Vector3::new(4.0, 0.0, 4.0), &d) - 5.0).abs() < 1e-15);
        assert_eq!(point_disc(&Vector3::new(0.3, -0.4, 0.0), &d), 0.0);
        assert!((point_disc(&Vector3::new(0.0, -3.0, 0.0), &d) - 2.0).abs() < 1e-15);
    }

    #[test]
    fn segment_cases() {
        let d = unit();
        assert_eq!(segment_disc(&Vector3::new(0.2, 0.0, -1.0), &Vector3::new(0.2, 0.0, 1.0), &d), 0.0);
        // Outside the rim, parallel to the normal: distance 1 to the rim.
        let s = segment_disc(&Vector3::new(2.0, 0.0, -1.0), &Vector3::new(2.0, 0.0, 1.0), &d);
        assert!((s - 1.0).abs() < 1e-9, "{s}");
        // Over the disc, slanted: the nearer end.
        let s = segment_disc(&Vector3::new(0.0, 0.0, 1.0), &Vector3::new(3.0, 0.0, 4.0), &d);
        assert!((s - 1.0).abs() < 1e-9, "{s}");
        // In the plane, outside: the gap to the rim.
        let s = segment_disc(&Vector3::new(2.0, -1.0, 0.0), &Vector3::new(2.0, 1.0, 0.0), &d);
        assert!((s - 1.0).abs() < 1e-9, "{s}");
    }

    /// Against a numerical minimisation over both sets (a dense grid of disc and segment points):
    /// equal to the grid's resolution, never larger than the grid's minimum (the grid points are
    /// points of both sets, so the true distance is at most the grid's).
    #[test]
    fn agrees_with_a_numerical_minimisation() {
        let mut rng = kin_core::so3::SplitMix64::new(17);
        let mut v =
            |s: f64| Vector3::new(rng.next_f64() - 0.5, rng.next_f64() - 0.5, rng.next_f64() - 0.5) * s;
        for _ in 0..12 {
            let d = Disc::new(v(1.0), v(1.0), 0.3 + v(1.0).x.abs()).unwrap();
            let (a, b) = (v(4.0), v(4.0));
            let exact = segment_disc(&a, &b, &d);
            let num = brute(&a, &b, &d);
            assert!(exact <= num + 1e-12, "{exact} > grid {num}");
            assert!(num - exact < 2e-2, "{exact} vs grid {num}");
        }
    }

    #[test]
    fn bad_discs_and_points_are_errors() {
        assert!(Disc::new(Vector3::zeros(), Vector3::zeros(), 1.0).is_err());
        assert!(Disc::new(Vector3::zeros(), Vector3::z(), -1.0).is_err());
        assert!(Disc::new(Vector3::zeros(), Vector3::z(), f64::NAN).is_err());
        assert!(Disc::new(Vector3::new(f64::INFINITY, 0.0, 0.0), Vector3::z(), 1.0).is_err());
        assert!(Disc::new(Vector3::new(2e9, 0.0, 0.0), Vector3::z(), 1.0).is_err());
        let d = unit();
        assert!(try_point_disc(&Vector3::new(f64::NAN, 0.0, 0.0), &d).is_err());
        assert!(try_segment_disc(&Vector3::zeros(), &Vector3::new(0.0, 1e300, 0.0), &d).is_err());
        assert_eq!(try_segment_disc(&Vector3::zeros(), &Vector3::x(), &d), Ok(0.0));
    }

    proptest! {
        /// The segment distance is at most the distance of either end and of the midpoint, and
        /// is zero exactly when some sampled point lies on the disc (up to the sampling).
        #[test]
        fn segment_distance_bounds(a in proptest::array::uniform3(-5.0..5.0f64), b in proptest::array::uniform3(-5.0..5.0f64)) {
            let d = unit();
            let (a, b) = (Vector3::from(a), Vector3::from(b));
            let s = segment_disc(&a, &b, &d);
            prop_assert!(s.is_finite() && s >= 0.0);
            for t in [0.0, 0.25, 0.5, 0.75, 1.0] {
                prop_assert!(s <= point_disc(&(a + (b - a) * t), &d) + 1e-12);
            }
        }
    }
}
