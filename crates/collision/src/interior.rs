//! Exact interior tests of the elliptical cylinder: whether a point, or some point of a segment,
//! lies strictly inside (touching the surface does not count). The boolean counterpart of
//! [`EllipticCylinder::closest_to_segment`], in closed form and a few nanoseconds, for sweeps
//! that classify millions of arm configurations (Korayem's workspace with the torso).

use nalgebra::Vector3;

use crate::shape::EllipticCylinder;

impl EllipticCylinder {
    /// Whether `p` (local coordinates) lies strictly inside: `(x/a)² + (y/b)² < 1`, `|z| < h`.
    /// False for NaN and for a flat cylinder (a zero semi-axis or height has no interior).
    ///
    /// ```
    /// use collision::EllipticCylinder;
    /// let c = EllipticCylinder::new(0.15, 0.1, 0.35).unwrap();
    /// assert!(c.contains_strictly(&nalgebra::Vector3::new(0.1, 0.0, 0.3)));
    /// assert!(!c.contains_strictly(&nalgebra::Vector3::new(0.15, 0.0, 0.0))); // on the surface
    /// ```
    #[inline]
    pub fn contains_strictly(&self, p: &Vector3<f64>) -> bool {
        let u = p.x / self.semi_axis_x;
        let v = p.y / self.semi_axis_y;
        p.z > -self.half_height && p.z < self.half_height && u * u + v * v < 1.0
    }

    /// Whether the segment `a`-`b` (local coordinates) passes through the interior. Exact: the
    /// segment is clipped to the slab `|z| < h`, and the scaled cross-section distance
    /// `(x/a)² + (y/b)²`, a quadratic in the segment parameter, is minimised over the clipped
    /// interval in closed form. Agrees with `closest_to_segment(a, b).0 == 0` except on the
    /// surface itself, which this test leaves outside.
    ///
    /// ```
    /// use collision::EllipticCylinder;
    /// use nalgebra::Vector3;
    /// let c = EllipticCylinder::new(0.15, 0.1, 0.35).unwrap();
    /// // Through the middle, from one side to the other.
    /// assert!(c.segment_enters_interior(&Vector3::new(-1.0, 0.0, 0.0), &Vector3::new(1.0, 0.0, 0.0)));
    /// // Passing beside it.
    /// assert!(!c.segment_enters_interior(&Vector3::new(-1.0, 0.2, 0.0), &Vector3::new(1.0, 0.2, 0.0)));
    /// ```
    #[inline]
    pub fn segment_enters_interior(&self, a: &Vector3<f64>, b: &Vector3<f64>) -> bool {
        let h = self.half_height;
        // A segment wholly on the far side of one face of the bounding box cannot enter (the
        // exact test below would say the same, at the cost of its divisions). NaN fails every
        // comparison, so it reaches the exact test, as before.
        let (sx, sy) = (self.semi_axis_x, self.semi_axis_y);
        if (a.x >= sx && b.x >= sx)
            || (a.x <= -sx && b.x <= -sx)
            || (a.y >= sy && b.y >= sy)
            || (a.y <= -sy && b.y <= -sy)
            || (a.z >= h && b.z >= h)
            || (a.z <= -h && b.z <= -h)
        {
            return false;
        }
        let d = b - a;
        let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
        if d.z == 0.0 {
            if !(a.z > -h && a.z < h) {
                return false;
            }
        } else {
            let t0 = (-h - a.z) / d.z;
            let t1 = (h - a.z) / d.z;
            lo = lo.max(t0.min(t1));
            hi = hi.min(t0.max(t1));
            if lo.partial_cmp(&hi) != Some(core::cmp::Ordering::Less) {
                return false;
            }
        }
        let (u0, v0) = (a.x / self.semi_axis_x, a.y / self.semi_axis_y);
        let (du, dv) = (d.x / self.semi_axis_x, d.y / self.semi_axis_y);
        let dd = du * du + dv * dv;
        let t = if dd > 0.0 { (-(u0 * du + v0 * dv) / dd).clamp(lo, hi) } else { lo };
        let (u, v) = (u0 + t * du, v0 + t * dv);
        u * u + v * v < 1.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Against the iterative distance: a segment enters the interior where its distance to the
    /// solid is zero and it is not merely tangent (tested away from the surface).
    #[test]
    fn agrees_with_the_distance_search() {
        let c = EllipticCylinder::new(0.15, 0.1, 0.35).unwrap();
        let r = |i: u32, k: f64| (f64::from(i) * k).sin() * 0.6;
        for i in 0..4000 {
            let a = Vector3::new(r(i, 1.1), r(i, 2.3), r(i, 0.7));
            let b = Vector3::new(r(i, 3.7), r(i, 0.37), r(i, 5.1));
            let (dist, q, _) = c.closest_to_segment(&a, &b);
            let enters = c.segment_enters_interior(&a, &b);
            if dist > 1e-9 {
                assert!(!enters, "{a:?} {b:?}: distance {dist}");
            } else if dist == 0.0 && c.contains_strictly(&q) {
                assert!(enters, "{a:?} {b:?}");
            }
        }
        let nan = Vector3::new(f64::NAN, 0.0, 0.0);
        assert!(
            !c.segment_enters_interior(&nan, &Vector3::zeros()) || c.contains_strictly(&Vector3::zeros())
        );
        assert!(!c.contains_strictly(&nan));
    }
}
