//! Leg interference, Eqs. (25)-(30): the minimal distances between the legs of a pose.
//!
//! The legs are segments (Sec. 5): outer leg i from b_i to b_i + l_i; the central leg's lower part
//! from O to C = l0 and its upper part from C to C + T_F T_A T_R (0, 0, a). The distances are the
//! segment distances of the collision crate ([`collision::segment_segment`]), which solves
//! Eqs. (28)-(29) for the lines and restricts the parameters to the segments correctly; the
//! printed Eq. (30) has a sign slip and clamping the two parameters of Eqs. (28)-(29)
//! independently is not the segment distance (both shown by the tests below and recorded in
//! docs/errata.md).

use nalgebra::Vector3;

use crate::design::Mechanism;
use crate::inverse::Legs;

/// The index pairs (i, j) of the outer legs in [`LegDistances::outer`]: L_12, L_13, L_23.
pub const OUTER_PAIRS: [(usize, usize); 3] = [(0, 1), (0, 2), (1, 2)];

/// The segments of a pose's legs, as `[start, end]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegSegments {
    /// Outer legs 1-3: `[b_i, b_i + l_i]`.
    pub outer: [[Vector3<f64>; 2]; 3],
    /// Central leg, lower part (the actuator): `[0, l0]`.
    pub central_lower: [Vector3<f64>; 2],
    /// Central leg, upper part (C to the platform centre G): `[l0, l0 + R (0, 0, a)]`.
    pub central_upper: [Vector3<f64>; 2],
}

/// The minimal distances between legs at one pose (Fig. 8), in the length unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LegDistances {
    /// L_12, L_13, L_23 between the outer legs (order of [`OUTER_PAIRS`]).
    pub outer: [f64; 3],
    /// L_i0 between outer leg i and the central leg's lower part.
    pub central_lower: [f64; 3],
    /// L_i0 between outer leg i and the central leg's upper part.
    pub central_upper: [f64; 3],
}

impl LegDistances {
    /// All nine distances: outer pairs, then lower-central, then upper-central.
    #[inline]
    pub fn to_array(&self) -> [f64; 9] {
        let (o, l, u) = (self.outer, self.central_lower, self.central_upper);
        [o[0], o[1], o[2], l[0], l[1], l[2], u[0], u[1], u[2]]
    }
}

impl Mechanism {
    /// The leg segments of a pose from its inverse kinematics (end points as in Sec. 5).
    #[inline]
    pub fn leg_segments(&self, legs: &Legs) -> LegSegments {
        let b = self.base_points();
        let c = legs.centre();
        let g = c + legs.rotation * Vector3::new(0.0, 0.0, self.a());
        LegSegments {
            // Array literals, not `[0, 1, 2].map`, here and below: the maps' closures were left
            // out of line in the survey of Figs. 6-8 (perf, issue 12).
            outer: [
                [b[0], b[0] + legs.vectors[0]],
                [b[1], b[1] + legs.vectors[1]],
                [b[2], b[2] + legs.vectors[2]],
            ],
            central_lower: [Vector3::zeros(), c],
            central_upper: [c, g],
        }
    }

    /// The distances of Eqs. (25)-(29) between every pair of legs of a pose: each of the five
    /// segments prepared once ([`collision::PreparedSegment`]) for the nine pairs.
    #[inline]
    pub fn leg_distances(&self, legs: &Legs) -> LegDistances {
        let s = self.leg_segments(legs);
        let prepare = |seg: &[Vector3<f64>; 2]| collision::PreparedSegment::new(&seg[0], &seg[1]);
        let outer = [prepare(&s.outer[0]), prepare(&s.outer[1]), prepare(&s.outer[2])];
        let (lower, upper) = (prepare(&s.central_lower), prepare(&s.central_upper));
        let pair = |(i, j): (usize, usize)| outer[i].distance_to(&outer[j]).distance;
        let to = |central: &collision::PreparedSegment| {
            let d = |i: usize| outer[i].distance_to(central).distance;
            [d(0), d(1), d(2)]
        };
        LegDistances {
            outer: [pair(OUTER_PAIRS[0]), pair(OUTER_PAIRS[1]), pair(OUTER_PAIRS[2])],
            central_lower: to(&lower),
            central_upper: to(&upper),
        }
    }
}

/// Eqs. (28)-(29) read literally for two segments `m` and `n` (`[start, end]`): the parameters
/// of the two *lines*' closest points, each then clamped to [0, 1] on its own, and the distance
/// between the two points they give. Not the segment distance (it can only be larger: both
/// points lie on the segments); `None` for parallel segments, where Eqs. (28)-(29) are singular.
/// Kept to measure what the naive reading would do to Fig. 8 (docs/errata.md).
pub fn naive_clamped_distance(m: &[Vector3<f64>; 2], n: &[Vector3<f64>; 2]) -> Option<f64> {
    let (km, kn) = collision::line_line_parameters(&m[0], &m[1], &n[0], &n[1])?;
    let (km, kn) = (km.clamp(0.0, 1.0), kn.clamp(0.0, 1.0));
    Some(((m[0] + (m[1] - m[0]) * km) - (n[0] + (n[1] - n[0]) * kn)).norm())
}

impl Mechanism {
    /// The nine distances of [`Mechanism::leg_distances`] by [`naive_clamped_distance`] (the
    /// exact distance where the naive one is undefined).
    pub fn naive_leg_distances(&self, legs: &Legs) -> LegDistances {
        let s = self.leg_segments(legs);
        let d = |a: &[Vector3<f64>; 2], b: &[Vector3<f64>; 2]| {
            naive_clamped_distance(a, b)
                .unwrap_or_else(|| collision::segment_segment(&a[0], &a[1], &b[0], &b[1]).distance)
        };
        LegDistances {
            outer: OUTER_PAIRS.map(|(i, j)| d(&s.outer[i], &s.outer[j])),
            central_lower: [0, 1, 2].map(|i| d(&s.outer[i], &s.central_lower)),
            central_upper: [0, 1, 2].map(|i| d(&s.outer[i], &s.central_upper)),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::inverse::PlatformAngles;
    use kin_core::tol;

    /// Eq. (30) exactly as printed: `k_m = (m1 - n)ᵀ (m2 - m1) / |m2 - m1|²`.
    fn eq30_as_printed(n: &Vector3<f64>, m1: &Vector3<f64>, m2: &Vector3<f64>) -> f64 {
        (m1 - n).dot(&(m2 - m1)) / (m2 - m1).norm_squared()
    }

    /// Eqs. (28)-(29) as printed, each parameter then clamped to [0, 1] on its own.
    fn eqs28_29_clamped_independently(m: [Vector3<f64>; 2], n: [Vector3<f64>; 2]) -> f64 {
        let (u, v, w) = (m[1] - m[0], n[1] - n[0], m[0] - n[0]);
        let q = nalgebra::Matrix2::new(-u.dot(&u), u.dot(&v), -u.dot(&v), v.dot(&v));
        let k = q.try_inverse().unwrap() * nalgebra::Vector2::new(w.dot(&u), w.dot(&v));
        let (km, kn) = (k[0].clamp(0.0, 1.0), k[1].clamp(0.0, 1.0));
        ((m[0] + u * km) - (n[0] + v * kn)).norm()
    }

    #[test]
    fn printed_eq_30_has_a_sign_slip() {
        let (m1, m2) = (Vector3::zeros(), Vector3::new(2.0, 0.0, 0.0));
        let n = Vector3::new(0.5, 1.0, 0.0);
        // The foot of the perpendicular is at k = 0.25; the printed sign gives -0.25.
        assert!((eq30_as_printed(&n, &m1, &m2) + 0.25).abs() < tol::EXACT);
        let d = collision::point_segment(&n, &m1, &m2);
        assert!((d.t - 0.25).abs() < tol::EXACT && (d.distance - 1.0).abs() < tol::EXACT);
        // Read literally (then clamped to the segment) it gives the distance to m1 instead.
        let k = eq30_as_printed(&n, &m1, &m2).clamp(0.0, 1.0);
        assert!(((m1 + (m2 - m1) * k - n).norm() - 1.0).abs() > 0.1);
    }

    #[test]
    fn eqs_28_29_solve_the_line_problem() {
        // As printed (Q and the right side), Eqs. (28)-(29) are the normal equations of the lines.
        let m = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0)];
        let n = [Vector3::new(0.3, -1.0, 1.0), Vector3::new(0.3, 2.0, 1.0)];
        let (u, v, w) = (m[1] - m[0], n[1] - n[0], m[0] - n[0]);
        let q = nalgebra::Matrix2::new(-u.dot(&u), u.dot(&v), -u.dot(&v), v.dot(&v));
        let k = q.try_inverse().unwrap() * nalgebra::Vector2::new(w.dot(&u), w.dot(&v));
        let (km, kn) = collision::line_line_parameters(&m[0], &m[1], &n[0], &n[1]).unwrap();
        assert!((k[0] - km).abs() < tol::EXACT && (k[1] - kn).abs() < tol::EXACT);
    }

    #[test]
    fn independent_clamping_is_not_the_segment_distance() {
        // b = (3 + t, t, 1), t in [-2, 2]: the line solution is (k_m, k_n) = (3, 0.5). Clamping
        // k_m to 1 and keeping k_n = 0.5 pairs (1, 0, 0) with (3, 0, 1), distance √5; the segment
        // minimum pairs a's end with its own foot on b, t = -1 (k_n = 0.25), distance √3.
        let m = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0)];
        let n = [Vector3::new(1.0, -2.0, 1.0), Vector3::new(5.0, 2.0, 1.0)];
        let naive = eqs28_29_clamped_independently(m, n);
        let exact = collision::segment_segment(&m[0], &m[1], &n[0], &n[1]);
        assert!((naive - 5f64.sqrt()).abs() < tol::EXACT, "{naive}");
        assert!((exact.distance - 3f64.sqrt()).abs() < tol::EXACT, "{exact:?}");
        assert!((exact.t - 0.25).abs() < tol::EXACT);
    }

    #[test]
    fn distances_of_the_upright_pose() {
        let m = Design::default().build().unwrap();
        let legs = m.inverse(&PlatformAngles::new(0.0, 0.0, 0.0)).unwrap();
        let d = m.leg_distances(&legs);
        // Upright with φ_R = 0 each outer leg lies in the vertical plane through the axis, at 120°
        // to the others; they lean inward from r_B to r_P, so the outer legs are closest at their
        // top ends (distance √3 r_P) and the central leg is nearest at the top (r_P from C's axis).
        for v in d.outer {
            assert!((v - 3f64.sqrt() * 4.0 / 17.0).abs() < tol::EXACT, "{d:?}");
        }
        for v in d.central_upper {
            assert!((v - 4.0 / 17.0).abs() < tol::EXACT, "{d:?}");
        }
        let s = m.leg_segments(&legs);
        assert!((s.central_upper[1] - Vector3::new(0.0, 0.0, 1.0)).norm() < tol::EXACT, "G is at h");
    }
}
