//! A linear actuator driving a revolute joint: the 3-bar linkage of Sec. III-C and III-D, in
//! both directions.
//!
//! The actuator joins `f` on the proximal link to `m` on the distal link; the distal link turns
//! by θ about the joint axis, so the length is (Sec. III-C, `L_1 = R_f^e(θ) r_1^f - r_1^e`)
//!
//! `d(θ) = |R(θ) m - f|`, with `R(θ) = [[cos θ, -sin θ], [sin θ, cos θ]]`.
//!
//! Squaring gives the paper's equation of Sec. IV-B,
//! `A cos²θ + B sin²θ + C cos θ sin θ + D cos θ + E sin θ + F = 0` ([`LinearDrive::quadratic`]);
//! for a rotation `A = B = |m|²` and `C = 0`, so it is *linear* in (cos θ, sin θ),
//! `D cos θ + E sin θ + (A + F) = 0`, with the two roots `θ = atan2(E, D) ± acos(-(A + F) / √(D² + E²))`
//! ([`LinearDrive::angles_from_length`]). The length is extremal (the map folds back) where
//! `R(θ) m` is parallel to `f` ([`LinearDrive::fold_angles`]).

use core::f64::consts::{PI, TAU};

use kin_core::input;

use crate::design::{DriveDesign, MAX_SIZE_MM, Stroke};
use crate::error::{ArmError, Result};

/// Largest magnitude of an angle argument (rad).
pub const MAX_ANGLE_RAD: f64 = 1e6;

/// Slack (rad) with which a root on the boundary of a range still counts as inside.
const ANGLE_SLACK: f64 = 1e-12;

/// A closed angle interval `[lo, hi]` (rad).
pub type Interval = [f64; 2];

/// Zero, one or two joint angles (rad), in increasing order.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AngleRoots {
    roots: [f64; 2],
    len: usize,
}

impl AngleRoots {
    const NONE: Self = Self { roots: [0.0; 2], len: 0 };

    /// The roots.
    pub fn as_slice(&self) -> &[f64] {
        &self.roots[..self.len]
    }
    /// How many.
    pub fn len(&self) -> usize {
        self.len
    }
    /// Whether there is none.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    fn push(&mut self, x: f64) {
        if self.len < 2 && self.as_slice().iter().all(|r| (r - x).abs() > 1e-12) {
            self.roots[self.len] = x;
            self.len += 1;
            if self.len == 2 && self.roots[0] > self.roots[1] {
                self.roots.swap(0, 1);
            }
        }
    }
}

/// Checks an angle interval: both ends finite, within ±2 turns, ordered.
pub(crate) fn check_interval(name: &'static str, range: Interval) -> Result<()> {
    input::in_range_at(name, 0, range[0], -2.0 * TAU, 2.0 * TAU)?;
    input::in_range_at(name, 1, range[1], range[0], 2.0 * TAU)?;
    Ok(())
}

/// Every representative `x + 2πk` of an angle inside `[lo, hi]` (with slack), at most two.
fn representatives(x: f64, lo: f64, hi: f64, out: &mut AngleRoots) {
    let k0 = ((lo - x) / TAU).ceil() - 1.0;
    for k in 0..3 {
        let y = x + (k0 + k as f64) * TAU;
        if y >= lo - ANGLE_SLACK && y <= hi + ANGLE_SLACK {
            out.push(y.clamp(lo, hi));
        }
    }
}

/// One actuator on one revolute joint, with its constants precomputed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearDrive {
    pub(crate) name: &'static str,
    pub(crate) design: DriveDesign,
    /// `|m|² + |f|²`.
    k: f64,
    /// `f · m`: `d² = k - 2 (p cos θ + q sin θ)`.
    p: f64,
    /// `f_y m_x - f_x m_y`.
    q: f64,
}

impl LinearDrive {
    /// The drive of `design`, named `name` in messages. Errors: attachment points not finite,
    /// beyond `MAX_SIZE_MM` or on the joint axis; an invalid stroke.
    pub fn new(name: &'static str, design: DriveDesign) -> Result<Self> {
        design.validate_as(name)?;
        let (f, m) = (design.fixed_mm, design.moving_mm);
        Ok(Self {
            name,
            design,
            k: f.norm_squared() + m.norm_squared(),
            p: f.dot(&m),
            q: f.y * m.x - f.x * m.y,
        })
    }

    /// The actuator's name in messages (`"L1"`, ...).
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// Its attachment points and stroke.
    pub fn design(&self) -> &DriveDesign {
        &self.design
    }

    /// The stroke.
    pub fn stroke(&self) -> Stroke {
        self.design.stroke
    }

    /// `d(θ) = |R(θ) m - f|` (mm), Sec. III-C / III-D, for any finite θ (no range check).
    ///
    /// Errors: θ not finite or beyond ±1e6 rad.
    pub fn length(&self, theta: f64) -> Result<f64> {
        input::in_range("theta (rad)", theta, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?;
        Ok(self.length_at(theta))
    }

    /// `dd/dθ` (mm/rad), checked as [`Self::length`].
    pub fn length_derivative(&self, theta: f64) -> Result<f64> {
        input::in_range("theta (rad)", theta, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?;
        Ok(self.length_derivative_at(theta))
    }

    /// [`Self::length`] unchecked (NaN in, NaN out).
    #[inline]
    pub(crate) fn length_at(&self, theta: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        (self.k - 2.0 * (self.p * c + self.q * s)).max(0.0).sqrt()
    }

    #[inline]
    pub(crate) fn length_derivative_at(&self, theta: f64) -> f64 {
        let (s, c) = theta.sin_cos();
        let d = self.length_at(theta);
        if d > 0.0 { (self.p * s - self.q * c) / d } else { 0.0 }
    }

    /// The coefficients `[A, B, C, D, E, F]` of Sec. IV-B's
    /// `A cos²θ + B sin²θ + C cos θ sin θ + D cos θ + E sin θ + F = 0` for length `d` (mm): the
    /// expansion of `|R(θ) m - f|² - d² = 0`. Errors: `d` not finite or beyond `MAX_SIZE_MM`.
    pub fn quadratic(&self, d: f64) -> Result<[f64; 6]> {
        input::in_range("length (mm)", d, -MAX_SIZE_MM, MAX_SIZE_MM)?;
        Ok(self.quadratic_at(d))
    }

    fn quadratic_at(&self, d: f64) -> [f64; 6] {
        let (f, m) = (self.design.fixed_mm, self.design.moving_mm);
        let mm = m.norm_squared();
        [mm, mm, 0.0, -2.0 * self.p, -2.0 * self.q, f.norm_squared() - d * d]
    }

    /// Both solutions θ in (-π, π] of the quadratic of Sec. IV-B for length `d` (mm), or none
    /// when `d` is outside `[| |f| - |m| |, |f| + |m|]`.
    pub fn angles_on_circle(&self, d: f64) -> AngleRoots {
        let [a, _, _, dd, e, f] = self.quadratic_at(d);
        let rho = dd.hypot(e);
        let mut out = AngleRoots::NONE;
        if !d.is_finite() || rho == 0.0 {
            return out;
        }
        let cos_arg = -(a + f) / rho;
        if !(-1.0 - 1e-14..=1.0 + 1e-14).contains(&cos_arg) {
            return out;
        }
        let phi0 = e.atan2(dd);
        let delta = cos_arg.clamp(-1.0, 1.0).acos();
        out.push(kin_core::wrap_to_pi(phi0 + delta));
        out.push(kin_core::wrap_to_pi(phi0 - delta));
        out
    }

    /// The angles in `[range[0], range[1]]` (rad) whose length is `d` (mm): one, or two where the
    /// map folds back inside the range.
    ///
    /// Errors: `d` outside the stroke ([`ArmError::OutOfStroke`]); no angle of the range has
    /// this length ([`ArmError::NoAngleInRange`]).
    pub fn angles_from_length(&self, d: f64, range: Interval) -> Result<AngleRoots> {
        self.design.stroke.check(self.name, d)?;
        check_interval("joint range (rad)", range)?;
        let mut out = AngleRoots::NONE;
        for &x in self.angles_on_circle(d).as_slice() {
            representatives(x, range[0], range[1], &mut out);
        }
        if out.is_empty() {
            return Err(ArmError::NoAngleInRange {
                actuator: self.name,
                length_mm: d,
                min_deg: range[0].to_degrees(),
                max_deg: range[1].to_degrees(),
            });
        }
        Ok(out)
    }

    /// The single angle of `range` with length `d`; [`ArmError::AmbiguousAngle`] if there are two.
    pub fn angle_from_length(&self, d: f64, range: Interval) -> Result<f64> {
        let roots = self.angles_from_length(d, range)?;
        match roots.as_slice() {
            [x] => Ok(*x),
            [a, b] => Err(ArmError::AmbiguousAngle {
                actuator: self.name,
                length_mm: d,
                first_deg: a.to_degrees(),
                second_deg: b.to_degrees(),
            }),
            _ => Err(ArmError::NoAngleInRange {
                actuator: self.name,
                length_mm: d,
                min_deg: range[0].to_degrees(),
                max_deg: range[1].to_degrees(),
            }),
        }
    }

    /// The angles of `range` where `dd/dθ = 0` (`R(θ) m ∥ f`): inside the range the map is not
    /// injective around them.
    ///
    /// Errors: a range that is not finite, beyond ±2 turns or crossed.
    pub fn fold_angles(&self, range: Interval) -> Result<AngleRoots> {
        check_interval("joint range (rad)", range)?;
        Ok(self.fold_angles_in(range))
    }

    fn fold_angles_in(&self, range: Interval) -> AngleRoots {
        let base = self.q.atan2(self.p);
        let mut out = AngleRoots::NONE;
        let mut all = [0.0; 4];
        let mut n = 0;
        for x in [base, base + PI] {
            let mut r = AngleRoots::NONE;
            representatives(kin_core::wrap_to_pi(x), range[0], range[1], &mut r);
            for &y in r.as_slice() {
                if n < 4 {
                    all[n] = y;
                    n += 1;
                }
            }
        }
        all[..n].sort_by(f64::total_cmp);
        for &y in &all[..n] {
            out.push(y);
        }
        out
    }

    /// Whether `θ -> d(θ)` is injective on `interval` (no fold strictly inside); false for an
    /// invalid interval.
    pub fn is_injective_on(&self, interval: Interval) -> bool {
        check_interval("interval (rad)", interval).is_ok()
            && self
                .fold_angles_in(interval)
                .as_slice()
                .iter()
                .all(|&x| x <= interval[0] + 1e-9 || x >= interval[1] - 1e-9)
    }
}

/// The parts of `range` (rad) where every drive's length is inside its stroke, as disjoint
/// closed intervals in increasing order (the "allowed interval under the strokes").
///
/// Errors: a range that is not finite, beyond ±2 turns or crossed.
pub fn feasible_intervals(drives: &[&LinearDrive], range: Interval) -> Result<Vec<Interval>> {
    check_interval("range (rad)", range)?;
    Ok(feasible_in(drives, range))
}

fn feasible_in(drives: &[&LinearDrive], range: Interval) -> Vec<Interval> {
    let mut cuts = vec![range[0], range[1]];
    for d in drives {
        for bound in [d.stroke().min_mm, d.stroke().max_mm] {
            for &x in d.angles_on_circle(bound).as_slice() {
                let mut r = AngleRoots::NONE;
                representatives(x, range[0], range[1], &mut r);
                cuts.extend_from_slice(r.as_slice());
            }
        }
    }
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-13);
    let inside = |t: f64| drives.iter().all(|d| d.stroke().contains(d.length_at(t)));
    let mut out: Vec<Interval> = Vec::new();
    for w in cuts.windows(2) {
        let mid = 0.5 * (w[0] + w[1]);
        if inside(mid) {
            match out.last_mut() {
                Some(last) if (last[1] - w[0]).abs() < 1e-13 => last[1] = w[1],
                _ => out.push([w[0], w[1]]),
            }
        }
    }
    if out.is_empty() && cuts.len() == 1 && inside(cuts[0]) {
        out.push([cuts[0], cuts[0]]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use kin_core::{fd, tol};
    use nalgebra::{SVector, Vector2};
    use proptest::prelude::*;

    fn l1() -> LinearDrive {
        LinearDrive::new("L1", Design::default().elbow.l1).unwrap()
    }

    #[test]
    fn length_is_the_norm_of_the_rotated_difference() {
        let d = l1();
        for &t in &[-3.0, -1.0, 0.0, 0.5, 2.0] {
            let (s, c) = f64::sin_cos(t);
            let m = d.design.moving_mm;
            let v = Vector2::new(c * m.x - s * m.y, s * m.x + c * m.y) - d.design.fixed_mm;
            assert!((d.length_at(t) - v.norm()).abs() < 1e-12);
        }
    }

    #[test]
    fn derivative_matches_finite_differences() {
        let d = l1();
        for &t in &[-2.5, -1.0, 0.3] {
            let num = fd::derivative(|x| SVector::<f64, 1>::new(d.length_at(x)), t, tol::FD_STEP)[0];
            assert!((num - d.length_derivative_at(t)).abs() < tol::FD_DERIVATIVE * 1e3, "{num}");
        }
    }

    #[test]
    fn quadratic_coefficients_vanish_at_the_true_angle() {
        let d = l1();
        let t = -1.2;
        let [a, b, c, dd, e, f] = d.quadratic(d.length_at(t)).unwrap();
        let (s, co) = t.sin_cos();
        let v = a * co * co + b * s * s + c * co * s + dd * co + e * s + f;
        assert!(v.abs() < 1e-9, "{v}");
    }

    #[test]
    fn closed_form_agrees_with_bisection() {
        // Numerical solve on the monotone branch [-π, -0.9] of L1.
        let d = l1();
        let target = 260.0;
        let (mut lo, mut hi) = (-PI, -0.9);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if (d.length_at(mid) - target) * (d.length_at(lo) - target) <= 0.0 { hi = mid } else { lo = mid }
        }
        let x = d.angle_from_length(target, [-PI, -0.9]).unwrap();
        assert!((x - 0.5 * (lo + hi)).abs() < 1e-12);
    }

    #[test]
    fn out_of_stroke_and_out_of_range_are_errors() {
        let d = l1();
        assert!(matches!(d.angles_from_length(100.0, [-PI, 0.0]), Err(ArmError::OutOfStroke { .. })));
        assert!(matches!(d.angles_from_length(f64::NAN, [-PI, 0.0]), Err(ArmError::OutOfStroke { .. })));
        assert!(matches!(d.angles_from_length(300.0, [0.0, 0.1]), Err(ArmError::NoAngleInRange { .. })));
    }

    proptest! {
        #[test]
        fn angle_length_round_trip(t in -PI..PI) {
            let d = l1();
            let len = d.length_at(t);
            let roots = d.angles_on_circle(len);
            prop_assert!(roots.as_slice().iter().any(|r| kin_core::angle_distance(*r, t) < 1e-7));
            for r in roots.as_slice() {
                prop_assert!((d.length_at(*r) - len).abs() < tol::ROUND_TRIP * 1e2);
            }
        }
    }
}
