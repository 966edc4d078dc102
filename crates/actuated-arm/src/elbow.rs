//! The elbow (Sec. III-C): one revolute joint overconstrained by two actuators, L1 (biceps) and
//! L2 (triceps).
//!
//! `L_1 = R_f^e(θ) r_1^f - r_1^e`, `L_2 = R_f^e(θ) r_2^f - r_2^e`. The forward kinematics reads
//! the joint angle from L1 (Sec. IV-B); L2 is then determined ([`Elbow::l2_from_l1`]) and a
//! measured L2 can be checked against it ([`Elbow::check_consistency`]).

use crate::design::ElbowDesign;
use crate::error::{ArmError, Result};
use crate::revolute::{AngleRoots, Interval, LinearDrive, feasible_intervals};

/// The elbow's two drives and its joint range (built from a validated design).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Elbow {
    pub(crate) l1: LinearDrive,
    pub(crate) l2: LinearDrive,
    pub(crate) range: Interval,
}

impl Elbow {
    /// The elbow of a design (validated first, [`ElbowDesign::validate`]).
    pub fn new(d: &ElbowDesign) -> Result<Self> {
        d.validate()?;
        Ok(Self {
            l1: LinearDrive::new("L1", d.l1)?,
            l2: LinearDrive::new("L2", d.l2)?,
            range: [d.range_deg[0].to_radians(), d.range_deg[1].to_radians()],
        })
    }

    /// L1, the actuator the forward kinematics reads.
    pub fn l1(&self) -> &LinearDrive {
        &self.l1
    }
    /// L2.
    pub fn l2(&self) -> &LinearDrive {
        &self.l2
    }
    /// The mechanical range θ (rad), before the strokes cut it.
    pub fn range(&self) -> Interval {
        self.range
    }

    /// `(|L_1|, |L_2|)` (mm) at θ (rad), Sec. III-C; errors if θ is outside the mechanical range
    /// or either length outside its stroke.
    pub fn lengths(&self, theta: f64) -> Result<[f64; 2]> {
        check_angle("elbow", theta, self.range)?;
        let l = [self.l1.length_at(theta), self.l2.length_at(theta)];
        self.l1.stroke().check("L1", l[0])?;
        self.l2.stroke().check("L2", l[1])?;
        Ok(l)
    }

    /// The angles θ (rad) of the allowed interval whose L1 length is `d1` (mm): the closed form
    /// of Sec. IV-B, restricted to the allowed interval.
    pub fn angles_from_l1(&self, d1: f64) -> Result<AngleRoots> {
        self.l1.design.stroke.check("L1", d1)?;
        let allowed = self.allowed_hull();
        self.l1.angles_from_length(d1, allowed)
    }

    /// The single elbow angle θ (rad) for L1 = `d1` (mm) (the map is injective on the allowed
    /// interval of the paper's design; an ambiguous length is an error).
    pub fn angle_from_l1(&self, d1: f64) -> Result<f64> {
        self.l1.design.stroke.check("L1", d1)?;
        self.l1.angle_from_length(d1, self.allowed_hull())
    }

    /// The L2 length (mm) the overconstrained elbow must have when L1 = `d1` (mm).
    pub fn l2_from_l1(&self, d1: f64) -> Result<f64> {
        let theta = self.angle_from_l1(d1)?;
        Ok(self.l2.length_at(theta))
    }

    /// Checks that measured lengths agree: `|L2 - L2(L1)| <= tol_mm`. Returns the elbow angle
    /// (rad); a disagreement is [`ArmError::ElbowMismatch`] naming both lengths.
    pub fn check_consistency(&self, d1: f64, d2: f64, tol_mm: f64) -> Result<f64> {
        kin_core::input::in_range("L2 length (mm)", d2, 0.0, crate::design::MAX_SIZE_MM)?;
        kin_core::input::in_range("tolerance (mm)", tol_mm, 0.0, crate::design::MAX_SIZE_MM)?;
        let theta = self.angle_from_l1(d1)?;
        let expected = self.l2.length_at(theta);
        if (expected - d2).abs() <= tol_mm {
            Ok(theta)
        } else {
            Err(ArmError::ElbowMismatch {
                l1_mm: d1,
                angle_deg: theta.to_degrees(),
                l2_expected_mm: expected,
                l2_mm: d2,
            })
        }
    }

    /// The parts of the mechanical range where both L1 and L2 are inside their strokes (rad).
    pub fn allowed_intervals(&self) -> Vec<Interval> {
        feasible_intervals(&[&self.l1, &self.l2], self.range).unwrap_or_default()
    }

    /// The smallest interval holding every allowed angle (rad); the range itself if none is.
    pub fn allowed_hull(&self) -> Interval {
        hull(&self.allowed_intervals(), self.range)
    }
}

/// The smallest interval holding all of `parts`, or `fallback` when there are none.
pub(crate) fn hull(parts: &[Interval], fallback: Interval) -> Interval {
    match (parts.first(), parts.last()) {
        (Some(a), Some(b)) => [a[0], b[1]],
        _ => fallback,
    }
}

/// Checks an angle against a closed range (rad); the error is in degrees.
pub(crate) fn check_angle(joint: &'static str, theta: f64, range: Interval) -> Result<f64> {
    if theta.is_finite() && theta >= range[0] - 1e-12 && theta <= range[1] + 1e-12 {
        Ok(theta)
    } else {
        Err(ArmError::AngleOutOfRange {
            joint,
            angle_deg: theta.to_degrees(),
            min_deg: range[0].to_degrees(),
            max_deg: range[1].to_degrees(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use proptest::prelude::*;

    fn elbow() -> Elbow {
        Elbow::new(&Design::default().elbow).unwrap()
    }

    /// Sec. III-C: "an allowable range of -180° <= θ <= -50.34°". The lower end is the
    /// mechanical range's (L1 = 346.2 mm < 347 there; the stroke alone would allow -181.5°);
    /// the upper end is L1 = 197 mm, which we find at -50.29°: 0.05° from the paper's, inside
    /// the 0.1° tolerance (the paper's value is read off a sampled curve, Fig. 5).
    #[test]
    fn allowed_range_is_the_papers() {
        let e = elbow();
        let parts = e.allowed_intervals();
        assert_eq!(parts.len(), 1, "{parts:?}");
        let [lo, hi] = parts[0];
        assert!((lo.to_degrees() + 180.0).abs() < 1e-9, "{}", lo.to_degrees());
        assert!((hi.to_degrees() + 50.34).abs() < 0.1, "{}", hi.to_degrees());
        assert!((e.l1.length_at(hi) - 197.0).abs() < 1e-9);
    }

    /// Sec. IV-B: "they were designed to be bijective". True for L1 on the allowed interval;
    /// L2 folds at -172.3° (it is in stroke everywhere, so it never limits the range).
    #[test]
    fn l1_is_bijective_and_l2_folds() {
        let e = elbow();
        let allowed = e.allowed_hull();
        assert!(e.l1.is_injective_on(allowed));
        assert!(!e.l2.is_injective_on(allowed));
        let folds = e.l2.fold_angles(allowed).unwrap();
        assert_eq!(folds.len(), 1);
        assert!((folds.as_slice()[0].to_degrees() + 172.31).abs() < 0.01, "{:?}", folds);
    }

    #[test]
    fn l2_follows_l1_and_mismatch_is_reported() {
        let e = elbow();
        let theta = -1.5;
        let [d1, d2] = e.lengths(theta).unwrap();
        assert!((e.l2_from_l1(d1).unwrap() - d2).abs() < 1e-9);
        assert!((e.check_consistency(d1, d2, 1e-6).unwrap() - theta).abs() < 1e-9);
        let err = e.check_consistency(d1, d2 + 2.0, 0.5).unwrap_err();
        assert!(matches!(err, ArmError::ElbowMismatch { .. }));
        assert!(err.to_string().contains("L2 must be"), "{err}");
    }

    #[test]
    fn outside_the_range_is_an_error() {
        let e = elbow();
        assert!(matches!(e.lengths(0.0), Err(ArmError::AngleOutOfRange { .. })));
        // -47° is inside the mechanical range but L1 < 197 there.
        assert!(matches!(e.lengths((-47.0f64).to_radians()), Err(ArmError::OutOfStroke { .. })));
        assert!(e.angle_from_l1(400.0).is_err());
    }

    proptest! {
        #[test]
        fn angle_round_trip(t in -180.0f64..-50.3) {
            let e = elbow();
            let theta = t.to_radians();
            let d1 = e.l1.length_at(theta);
            let back = e.angle_from_l1(d1).unwrap();
            prop_assert!((back - theta).abs() < 1e-10, "{} vs {}", back, theta);
        }
    }
}
