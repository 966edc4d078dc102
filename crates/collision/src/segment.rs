//! Closed-form distances between segments and from a point to a segment: Lenarčič et al.,
//! Eqs. (25)-(30), with the closest points kept on the segments.
//!
//! The paper writes the distance `L` between two legs as the distance between a point
//! `m = m1 + k_m (m2 - m1)` of the first (Eq. 26) and a point `n = n1 + k_n (n2 - n1)` of the
//! second (Eq. 27), with `(k_m, k_n)` from the 2x2 system `Q (k_m, k_n)^T = ...` (Eqs. 28-29).
//! That system is the minimum between the two *lines*; a leg is a *segment*, so here the line
//! parameters are restricted to `[0, 1]` the only correct way for a convex quadratic over the unit
//! square: clamp one parameter, recompute the other from the clamped one (the 1-D minimiser of
//! Eq. 30's kind), clamp that, and recompute the first once more when the second clamped
//! (Ericson, *Real-Time Collision Detection*, 5.1.9; the optimality argument is in
//! `docs/errata.md`). Clamping `k_m` and `k_n` each on its own is not the segment
//! distance and is not done.
//!
//! Both functions are total for finite input and allocation-free: no branch divides by zero
//! (parallel and zero-length segments have their own branches), and the results satisfy
//! `0 <= s, t <= 1` exactly. NaN input yields a NaN distance (no panic); the `try_` variants check
//! finiteness first and return [`CollisionError::Input`](crate::CollisionError::Input). Coordinates must stay below about
//! `1e150` in magnitude so that squared lengths do not overflow.

use nalgebra::Vector3;

use crate::error::{Result, check_vector};

/// Squared length below which a segment is a point (only exact zeros and subnormals: a very
/// short but real segment is still minimised over, so no accuracy is lost for small parts).
const ZERO_LENGTH_SQ: f64 = f64::MIN_POSITIVE;

/// `|d_a x d_b|^2 <= PARALLEL * |d_a|^2 |d_b|^2` means parallel to rounding: `sin^2` of the angle
/// below `(4 eps)^2`. Choosing `k_m = 0` then moves the distance by at most `4 eps |d_a|`.
const PARALLEL: f64 = 16.0 * f64::EPSILON * f64::EPSILON;

/// The minimal distance between two segments and where it is attained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentDistance {
    /// `L` of Eq. (25): the distance between [`Self::point_on_a`] and [`Self::point_on_b`].
    pub distance: f64,
    /// The closest point on segment a, `m` of Eq. (26): `a0 + s (a1 - a0)`.
    pub point_on_a: Vector3<f64>,
    /// The closest point on segment b, `n` of Eq. (27): `b0 + t (b1 - b0)`.
    pub point_on_b: Vector3<f64>,
    /// Parameter of the closest point on a (`k_m` of Eq. 26), in `[0, 1]`.
    pub s: f64,
    /// Parameter of the closest point on b (`k_n` of Eq. 27), in `[0, 1]`.
    pub t: f64,
}

/// The minimal distance from a point to a segment and where it is attained.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointSegmentDistance {
    /// `L` of Eq. (25) with `n` the point: the distance from the point to [`Self::closest`].
    pub distance: f64,
    /// The closest point of the segment: `b0 + t (b1 - b0)`.
    pub closest: Vector3<f64>,
    /// Its parameter (`k_m` of the corrected Eq. 30, clamped), in `[0, 1]`.
    pub t: f64,
}

#[inline(always)]
fn clamp01(x: f64) -> f64 {
    // `f64::clamp` keeps NaN as NaN, which is what the NaN-in/NaN-out contract needs.
    x.clamp(0.0, 1.0)
}

/// Parameters `(k_m, k_n)` of the closest points of the two infinite *lines* through `a0, a1` and
/// `b0, b1`: Eqs. (28, 29) of Lenarčič et al., `Q (k_m, k_n)^T = ((m1-n1)^T d_m, (m1-n1)^T d_n)^T`
/// with `Q = [[-d_m^T d_m, d_m^T d_n], [-d_m^T d_n, d_n^T d_n]]`.
///
/// The 2x2 solve is written with the Lagrange identity `det Q = -|d_m x d_n|^2` and the matching
/// triple products, algebraically identical to Cramer's rule on the printed `Q` but without its
/// cancellation for nearly parallel lines (the relative error of `k_m` is `eps / sin(angle)`
/// instead of `eps / sin^2(angle)`). Returns `None` when the lines are parallel to rounding or a
/// segment has zero length (then `Q` is singular and the lines have no unique closest pair).
///
/// ```
/// use nalgebra::Vector3;
/// // x axis and a line parallel to y through (0.25, 0, 1): closest at k_m = 0.25, k_n = 0.25.
/// let (km, kn) = collision::line_line_parameters(
///     &Vector3::zeros(), &Vector3::x(),
///     &Vector3::new(0.25, -1.0, 1.0), &Vector3::new(0.25, 3.0, 1.0),
/// ).unwrap();
/// assert!((km - 0.25).abs() < 1e-15 && (kn - 0.25).abs() < 1e-15);
/// ```
#[inline]
pub fn line_line_parameters(
    a0: &Vector3<f64>,
    a1: &Vector3<f64>,
    b0: &Vector3<f64>,
    b1: &Vector3<f64>,
) -> Option<(f64, f64)> {
    let da = a1 - a0;
    let db = b1 - b0;
    let r = a0 - b0;
    let aa = da.norm_squared();
    let bb = db.norm_squared();
    if aa < ZERO_LENGTH_SQ || bb < ZERO_LENGTH_SQ {
        return None;
    }
    let n = da.cross(&db);
    let nn = n.norm_squared();
    if nn <= PARALLEL * aa * bb {
        return None;
    }
    // Cramer on Q: k_m = ((d_m.d_n)(r.d_n) - (r.d_m)|d_n|^2) / |n|^2 = ((d_n x r) . n) / |n|^2,
    //              k_n = (|d_m|^2 (r.d_n) - (d_m.d_n)(r.d_m)) / |n|^2 = ((d_m x r) . n) / |n|^2.
    let km = db.cross(&r).dot(&n) / nn;
    let kn = da.cross(&r).dot(&n) / nn;
    Some((km, kn))
}

/// Minimal distance between segment a (`a0`-`a1`) and segment b (`b0`-`b1`), with the closest
/// points: Eqs. (25)-(29) of Lenarčič et al. restricted to the segments.
///
/// Handles every degenerate case: parallel and collinear segments (then one of the closest pairs,
/// with `s` chosen at an end of a or where b's end projects), zero-length segments (a point to a
/// segment, Eq. 30 corrected, or point to point), and touching or crossing segments (distance 0
/// up to rounding). Allocation-free, total for finite input; NaN input gives a NaN distance.
///
/// ```
/// use nalgebra::Vector3;
/// use collision::segment_segment;
/// // Two skew unit segments whose line-line parameters are (2, 0.5): the line solution is off
/// // segment a, so s clamps to 1 and t is recomputed from the clamped s.
/// let d = segment_segment(
///     &Vector3::new(0.0, 0.0, 0.0), &Vector3::new(1.0, 0.0, 0.0),
///     &Vector3::new(2.0, -0.5, 1.0), &Vector3::new(2.0, 0.5, 1.0),
/// );
/// assert_eq!((d.s, d.t), (1.0, 0.5));
/// assert!((d.distance - 2f64.sqrt()).abs() < 1e-15);
/// ```
#[inline]
pub fn segment_segment(
    a0: &Vector3<f64>,
    a1: &Vector3<f64>,
    b0: &Vector3<f64>,
    b1: &Vector3<f64>,
) -> SegmentDistance {
    PreparedSegment::new(a0, a1).distance_to(&PreparedSegment::new(b0, b1))
}

/// A segment with what every [`segment_segment`] query of it computes first (its direction, its
/// squared length and that length's reciprocal), computed once: for a segment met by several
/// others, such as a leg in Fig. 8's nine pairs of a pose. [`PreparedSegment::distance_to`] is
/// [`segment_segment`], bit for bit.
///
/// ```
/// use nalgebra::Vector3;
/// use collision::{PreparedSegment, segment_segment};
/// let (a0, a1) = (Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0));
/// let (b0, b1) = (Vector3::new(2.0, -0.5, 1.0), Vector3::new(2.0, 0.5, 1.0));
/// let d = PreparedSegment::new(&a0, &a1).distance_to(&PreparedSegment::new(&b0, &b1));
/// assert_eq!(d, segment_segment(&a0, &a1, &b0, &b1));
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PreparedSegment {
    start: Vector3<f64>,
    dir: Vector3<f64>,
    len_sq: f64,
    inv_len_sq: f64,
}

impl PreparedSegment {
    /// The segment from `start` to `end`, unchecked like [`segment_segment`]: NaN in gives NaN
    /// distances out ([`PreparedSegment::try_new`] checks first).
    #[inline]
    pub fn new(start: &Vector3<f64>, end: &Vector3<f64>) -> Self {
        let dir = end - start;
        let len_sq = dir.norm_squared();
        Self { start: *start, dir, len_sq, inv_len_sq: 1.0 / len_sq }
    }

    /// [`PreparedSegment::new`] after checking that every coordinate is finite and within
    /// [`MAX_COORDINATE`](crate::MAX_COORDINATE), so that every distance to another checked
    /// segment is finite.
    ///
    /// ```
    /// use nalgebra::Vector3;
    /// let bad = Vector3::new(0.0, f64::INFINITY, 0.0);
    /// assert!(collision::PreparedSegment::try_new(&Vector3::zeros(), &bad).is_err());
    /// ```
    pub fn try_new(start: &Vector3<f64>, end: &Vector3<f64>) -> Result<Self> {
        check_vector("segment start", start)?;
        check_vector("segment end", end)?;
        Ok(Self::new(start, end))
    }

    /// The minimal distance to segment `b` and where it is attained, with `s` on `self` and `t`
    /// on `b`: [`segment_segment`].
    #[inline(always)]
    pub fn distance_to(&self, b: &PreparedSegment) -> SegmentDistance {
        let (a0, da, aa) = (&self.start, &self.dir, self.len_sq);
        let (b0, db, bb) = (&b.start, &b.dir, b.len_sq);
        let r = a0 - b0;
        let rb = r.dot(db);

        let (s, t) = if aa < ZERO_LENGTH_SQ && bb < ZERO_LENGTH_SQ {
            (0.0, 0.0)
        } else if aa < ZERO_LENGTH_SQ {
            // a is a point: the corrected Eq. (30) on b.
            (0.0, clamp01(rb / bb))
        } else {
            let ra = r.dot(da);
            if bb < ZERO_LENGTH_SQ {
                // b is a point: the corrected Eq. (30) on a.
                (clamp01(-ra / aa), 0.0)
            } else {
                // The reciprocals were computed with the segments, off this solve's critical path.
                let (inv_aa, inv_bb) = (self.inv_len_sq, b.inv_len_sq);
                let ab = da.dot(db);
                let n = da.cross(db);
                let nn = n.norm_squared();
                // Eqs. (28, 29) for k_m (see `line_line_parameters`), clamped; any s is on a
                // closest pair of parallel lines, so 0 is taken.
                let s_line = if nn > PARALLEL * aa * bb { clamp01(db.cross(&r).dot(&n) / nn) } else { 0.0 };
                // k_n minimising over b for that s (Eq. 30 corrected, with n = a0 + s d_a).
                let t_line = (ab * s_line + rb) * inv_bb;
                if t_line < 0.0 {
                    (clamp01(-ra * inv_aa), 0.0)
                } else if t_line > 1.0 {
                    (clamp01((ab - ra) * inv_aa), 1.0)
                } else {
                    (s_line, t_line)
                }
            }
        };
        let point_on_a = a0 + da * s;
        let point_on_b = b0 + db * t;
        SegmentDistance { distance: (point_on_a - point_on_b).norm(), point_on_a, point_on_b, s, t }
    }
}

/// Minimal distance from point `p` to segment `b0`-`b1`: Eqs. (25, 26) with the parameter of
/// Eq. (30) *with its sign corrected*, `k = (p - b0)^T (b1 - b0) / |b1 - b0|^2` (the paper prints
/// `(m1 - n)^T`, which mirrors the foot point about `b0`; see `docs/errata.md`), clamped
/// to `[0, 1]`. A zero-length segment gives the distance to its point. NaN input gives NaN.
///
/// ```
/// use nalgebra::Vector3;
/// let d = collision::point_segment(&Vector3::new(0.3, 1.0, 0.0), &Vector3::zeros(), &Vector3::x());
/// assert_eq!(d.t, 0.3); // the printed sign would give -0.3, clamped to 0: distance 1.044 not 1
/// assert_eq!(d.distance, 1.0);
/// ```
#[inline]
pub fn point_segment(p: &Vector3<f64>, b0: &Vector3<f64>, b1: &Vector3<f64>) -> PointSegmentDistance {
    let db = b1 - b0;
    let bb = db.norm_squared();
    let t = if bb < ZERO_LENGTH_SQ { 0.0 } else { clamp01((p - b0).dot(&db) / bb) };
    let closest = b0 + db * t;
    PointSegmentDistance { distance: (p - closest).norm(), closest, t }
}

/// [`segment_segment`] after checking that every coordinate is finite.
///
/// ```
/// use nalgebra::Vector3;
/// let bad = Vector3::new(f64::NAN, 0.0, 0.0);
/// let err = collision::try_segment_segment(&bad, &Vector3::x(), &Vector3::y(), &Vector3::z());
/// assert!(matches!(err, Err(collision::CollisionError::Input(_))));
/// ```
pub fn try_segment_segment(
    a0: &Vector3<f64>,
    a1: &Vector3<f64>,
    b0: &Vector3<f64>,
    b1: &Vector3<f64>,
) -> Result<SegmentDistance> {
    check_vector("segment a, end 0", a0)?;
    check_vector("segment a, end 1", a1)?;
    check_vector("segment b, end 0", b0)?;
    check_vector("segment b, end 1", b1)?;
    Ok(segment_segment(a0, a1, b0, b1))
}

/// [`point_segment`] after checking that every coordinate is finite.
pub fn try_point_segment(
    p: &Vector3<f64>,
    b0: &Vector3<f64>,
    b1: &Vector3<f64>,
) -> Result<PointSegmentDistance> {
    check_vector("point", p)?;
    check_vector("segment, end 0", b0)?;
    check_vector("segment, end 1", b1)?;
    Ok(point_segment(p, b0, b1))
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix2, Vector2};

    fn v(x: f64, y: f64, z: f64) -> Vector3<f64> {
        Vector3::new(x, y, z)
    }

    /// Independent reference: the minimum of a convex quadratic over the unit square is the
    /// interior line solution when it lies inside, else the best of the four edges, and each
    /// edge minimum is an endpoint-to-segment distance.
    pub(crate) fn reference(
        a0: &Vector3<f64>,
        a1: &Vector3<f64>,
        b0: &Vector3<f64>,
        b1: &Vector3<f64>,
    ) -> f64 {
        let mut best = point_segment(a0, b0, b1)
            .distance
            .min(point_segment(a1, b0, b1).distance)
            .min(point_segment(b0, a0, a1).distance)
            .min(point_segment(b1, a0, a1).distance);
        if let Some((km, kn)) = line_line_parameters(a0, a1, b0, b1)
            && (0.0..=1.0).contains(&km)
            && (0.0..=1.0).contains(&kn)
        {
            best = best.min((a0 + (a1 - a0) * km - b0 - (b1 - b0) * kn).norm());
        }
        best
    }

    fn check_consistent(
        d: &SegmentDistance,
        a0: &Vector3<f64>,
        a1: &Vector3<f64>,
        b0: &Vector3<f64>,
        b1: &Vector3<f64>,
    ) {
        assert!((0.0..=1.0).contains(&d.s) && (0.0..=1.0).contains(&d.t), "{d:?}");
        assert_eq!(d.point_on_a, a0 + (a1 - a0) * d.s);
        assert_eq!(d.point_on_b, b0 + (b1 - b0) * d.t);
        assert_eq!(d.distance, (d.point_on_a - d.point_on_b).norm());
    }

    #[test]
    fn crossing_segments_interior_solution() {
        let (a0, a1, b0, b1) = (v(-1.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(0.2, -1.0, 0.3), v(0.2, 1.0, 0.3));
        let d = segment_segment(&a0, &a1, &b0, &b1);
        check_consistent(&d, &a0, &a1, &b0, &b1);
        assert!((d.distance - 0.3).abs() < 1e-15);
        assert!((d.s - 0.6).abs() < 1e-15 && (d.t - 0.5).abs() < 1e-15);
    }

    /// Lines meet at k_m = 2.5, k_n = 0.5. Clamping both on their own gives s = 1, t = 0.5 and
    /// distance 1.5; the segment distance recomputes t from s = 1: t = 1/8, distance 0.75 sqrt 2.
    #[test]
    fn clamping_recomputes_the_other_parameter() {
        let (a0, a1, b0, b1) = (v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0), v(1.5, -1.0, 0.0), v(3.5, 1.0, 0.0));
        let (km, kn) = line_line_parameters(&a0, &a1, &b0, &b1).unwrap();
        assert!((km - 2.5).abs() < 1e-14 && (kn - 0.5).abs() < 1e-14);
        let naive = (a0 + (a1 - a0) * clamp01(km) - b0 - (b1 - b0) * clamp01(kn)).norm();
        assert!((naive - 1.5).abs() < 1e-14);
        let d = segment_segment(&a0, &a1, &b0, &b1);
        check_consistent(&d, &a0, &a1, &b0, &b1);
        assert_eq!(d.s, 1.0);
        assert!((d.t - 0.125).abs() < 1e-15);
        assert!((d.distance - 0.75 * 2f64.sqrt()).abs() < 1e-15);
    }

    /// Eqs. (28, 29) as printed (Cramer on the printed Q) agree with the triple-product form for
    /// well-conditioned lines: the printed system itself has no sign slip.
    #[test]
    fn line_parameters_solve_the_printed_q_system() {
        let cases = [
            (v(0.1, 0.2, 0.3), v(1.0, -0.4, 0.7), v(-0.5, 0.9, 0.0), v(0.3, 0.1, 1.2)),
            (v(0.0, 0.0, 0.0), v(0.0, 0.0, 2.0), v(1.0, 1.0, 1.0), v(-1.0, 0.5, 3.0)),
        ];
        for (m1, m2, n1, n2) in cases {
            let (dm, dn, w) = (m2 - m1, n2 - n1, m1 - n1);
            let q = Matrix2::new(-dm.dot(&dm), dm.dot(&dn), -dm.dot(&dn), dn.dot(&dn));
            let rhs = Vector2::new(w.dot(&dm), w.dot(&dn));
            let k = q.lu().solve(&rhs).unwrap();
            let (km, kn) = line_line_parameters(&m1, &m2, &n1, &n2).unwrap();
            assert!((k[0] - km).abs() < 1e-13 && (k[1] - kn).abs() < 1e-13, "{k:?} vs {km} {kn}");
            // and they are the line minimum: both residual gradients vanish.
            let r = m1 + dm * km - n1 - dn * kn;
            assert!(r.dot(&dm).abs() < 1e-13 && r.dot(&dn).abs() < 1e-13);
        }
    }

    #[test]
    fn parallel_overlapping_collinear_and_antiparallel() {
        // parallel, overlapping in projection: distance 1
        let (a0, a1) = (v(0.0, 0.0, 0.0), v(1.0, 0.0, 0.0));
        let d = segment_segment(&a0, &a1, &v(0.5, 1.0, 0.0), &v(2.0, 1.0, 0.0));
        check_consistent(&d, &a0, &a1, &v(0.5, 1.0, 0.0), &v(2.0, 1.0, 0.0));
        assert!((d.distance - 1.0).abs() < 1e-15);
        // anti-parallel, disjoint in projection: from a1 to b1
        let d = segment_segment(&a0, &a1, &v(3.0, 1.0, 0.0), &v(2.0, 1.0, 0.0));
        assert!((d.distance - 2f64.sqrt()).abs() < 1e-15);
        assert_eq!((d.s, d.t), (1.0, 1.0));
        // collinear, disjoint
        let d = segment_segment(&a0, &a1, &v(2.0, 0.0, 0.0), &v(3.0, 0.0, 0.0));
        assert_eq!((d.distance, d.s, d.t), (1.0, 1.0, 0.0));
        // collinear, overlapping: distance 0 at a common point
        let d = segment_segment(&a0, &a1, &v(0.5, 0.0, 0.0), &v(3.0, 0.0, 0.0));
        assert_eq!(d.distance, 0.0);
        // identical segments
        assert_eq!(segment_segment(&a0, &a1, &a0, &a1).distance, 0.0);
        assert_eq!(segment_segment(&a0, &a1, &a1, &a0).distance, 0.0);
    }

    #[test]
    fn zero_length_segments() {
        let (b0, b1) = (v(0.0, 0.0, 0.0), v(2.0, 0.0, 0.0));
        let p = v(0.5, 1.0, 0.0);
        let d = segment_segment(&p, &p, &b0, &b1);
        assert_eq!((d.distance, d.s, d.t), (1.0, 0.0, 0.25));
        let d = segment_segment(&b0, &b1, &p, &p);
        assert_eq!((d.distance, d.s, d.t), (1.0, 0.25, 0.0));
        let q = v(0.5, 1.0, 2.0);
        let d = segment_segment(&p, &p, &q, &q);
        assert_eq!((d.distance, d.s, d.t), (2.0, 0.0, 0.0));
        let d = point_segment(&p, &q, &q);
        assert_eq!((d.distance, d.t), (2.0, 0.0));
        // a tiny but real segment is still a segment (no absolute epsilon on lengths)
        let e = 1e-12;
        let d = segment_segment(&v(0.0, 0.0, 0.0), &v(e, 0.0, 0.0), &v(e, 1.0, -1.0), &v(e, 1.0, 1.0));
        assert_eq!(d.s, 1.0);
        assert!((d.distance - 1.0).abs() < 1e-15);
    }

    #[test]
    fn touching_ends_give_zero() {
        let (a0, a1, b1) = (v(0.1, 0.2, 0.3), v(1.0, -0.5, 0.25), v(-2.0, 0.7, 0.9));
        for (x0, x1, y0, y1) in [(a0, a1, a1, b1), (a0, a1, b1, a1), (a1, a0, a1, b1), (a0, a1, a0, b1)] {
            let d = segment_segment(&x0, &x1, &y0, &y1);
            check_consistent(&d, &x0, &x1, &y0, &y1);
            assert!(d.distance < 1e-15, "{d:?}");
        }
        // T-junction: end of b on the inside of a
        let d = segment_segment(&v(0.0, 0.0, 0.0), &v(1.0, 0.0, 0.0), &v(0.3, 0.0, 0.0), &v(0.3, 1.0, 0.5));
        assert_eq!(d.distance, 0.0);
    }

    /// Eq. (30) as printed, `k = (m1 - n)^T (m2 - m1) / |m2 - m1|^2`, has the opposite sign of the
    /// minimiser; the corrected form gives the foot of the perpendicular.
    #[test]
    fn eq30_sign_correction() {
        let (m1, m2, n) = (v(1.0, 2.0, 3.0), v(3.0, 2.0, 3.0), v(2.5, 4.0, 3.0));
        let dm = m2 - m1;
        let printed = (m1 - n).dot(&dm) / dm.dot(&dm);
        let d = point_segment(&n, &m1, &m2);
        assert_eq!(d.t, 0.75);
        assert_eq!(printed, -0.75);
        assert!((n - d.closest).dot(&dm).abs() < 1e-15, "residual orthogonal to the segment");
        assert_eq!(d.distance, 2.0);
    }

    #[test]
    fn nan_input_gives_nan_distance_and_try_gives_error() {
        let nan = v(f64::NAN, 0.0, 0.0);
        let (x, y) = (v(1.0, 0.0, 0.0), v(0.0, 1.0, 0.0));
        assert!(segment_segment(&nan, &x, &y, &Vector3::zeros()).distance.is_nan());
        assert!(segment_segment(&x, &y, &Vector3::zeros(), &nan).distance.is_nan());
        assert!(point_segment(&nan, &x, &y).distance.is_nan());
        assert!(point_segment(&x, &nan, &y).distance.is_nan());
        let err = try_point_segment(&x, &y, &v(0.0, f64::INFINITY, 0.0)).unwrap_err();
        assert_eq!(err.to_string(), "segment, end 1[1] must be finite, got inf");
        assert!(try_segment_segment(&x, &y, &x, &y).is_ok());
    }

    #[test]
    fn matches_reference_on_a_grid_of_configurations() {
        let mut rng = kin_core::so3::SplitMix64::new(3);
        let mut r = || 2.0 * rng.next_f64() - 1.0;
        for _ in 0..2000 {
            let (a0, a1, b0, b1) = (v(r(), r(), r()), v(r(), r(), r()), v(r(), r(), r()), v(r(), r(), r()));
            let d = segment_segment(&a0, &a1, &b0, &b1);
            check_consistent(&d, &a0, &a1, &b0, &b1);
            assert!((d.distance - reference(&a0, &a1, &b0, &b1)).abs() < 1e-14);
            let swapped = segment_segment(&b0, &b1, &a0, &a1);
            assert!((d.distance - swapped.distance).abs() < 1e-14);
        }
    }
}
