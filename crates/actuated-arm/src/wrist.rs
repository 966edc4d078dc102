//! The wrist's flexion joint (Sec. III-D), driven by L3: `L_3 = R_h^f(θ) r_3^h - r_3^f`.
//!
//! With the paper's points the map θ -> |L_3| folds back at θ = -35.98° inside the paper's range
//! -90°..45°, so a length can have two angles there ([`Wrist::angles_from_length`] returns
//! both; see `docs/errata.md`).

use crate::design::WristDesign;
use crate::elbow::{check_angle, hull};
use crate::error::Result;
use crate::revolute::{AngleRoots, Interval, LinearDrive, feasible_intervals};

/// The wrist's drive and joint range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Wrist {
    pub(crate) l3: LinearDrive,
    pub(crate) range: Interval,
}

impl Wrist {
    /// The wrist of a design (validated first, [`WristDesign::validate`]).
    pub fn new(d: &WristDesign) -> Result<Self> {
        d.validate()?;
        Ok(Self {
            l3: LinearDrive::new("L3", d.l3)?,
            range: [d.range_deg[0].to_radians(), d.range_deg[1].to_radians()],
        })
    }

    /// L3.
    pub fn l3(&self) -> &LinearDrive {
        &self.l3
    }
    /// The mechanical range θ (rad).
    pub fn range(&self) -> Interval {
        self.range
    }

    /// `|L_3|` (mm) at θ (rad); errors outside the range or the stroke.
    pub fn length(&self, theta: f64) -> Result<f64> {
        check_angle("wrist", theta, self.range)?;
        self.l3.stroke().check("L3", self.l3.length_at(theta))
    }

    /// Every angle θ (rad) of the allowed interval whose L3 length is `d` (mm): one, or two where
    /// the map folds back.
    pub fn angles_from_length(&self, d: f64) -> Result<AngleRoots> {
        self.l3.design.stroke.check("L3", d)?;
        self.l3.angles_from_length(d, self.allowed_hull())
    }

    /// The parts of the mechanical range where L3 is inside its stroke (rad).
    pub fn allowed_intervals(&self) -> Vec<Interval> {
        feasible_intervals(&[&self.l3], self.range).unwrap_or_default()
    }

    /// The smallest interval holding every allowed angle (rad).
    pub fn allowed_hull(&self) -> Interval {
        hull(&self.allowed_intervals(), self.range)
    }

    /// The parts of the whole circle (-π..π) where L3 is in stroke: what the stroke alone allows.
    pub fn stroke_only_intervals(&self) -> Vec<Interval> {
        feasible_intervals(&[&self.l3], [-core::f64::consts::PI, core::f64::consts::PI]).unwrap_or_default()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::error::ArmError;

    fn wrist() -> Wrist {
        Wrist::new(&Design::default().wrist).unwrap()
    }

    /// Sec. III-D: "-90° <= θ <= 45° under the constraint L_min <= L <= L_max": the whole range
    /// is in stroke (157.6..200.4 mm inside 147..247 mm), reproduced exactly.
    #[test]
    fn the_whole_range_is_in_stroke() {
        let w = wrist();
        let parts = w.allowed_intervals();
        assert_eq!(parts.len(), 1);
        assert!((parts[0][0].to_degrees() + 90.0).abs() < 1e-9);
        assert!((parts[0][1].to_degrees() - 45.0).abs() < 1e-9);
        // The stroke alone cuts only 135.5°..152.5° from the circle.
        let free = w.stroke_only_intervals();
        let covered: f64 = free.iter().map(|p| p[1] - p[0]).sum();
        assert!((covered.to_degrees() - 343.0).abs() < 0.1, "{}", covered.to_degrees());
    }

    /// Sec. IV-B claims the wrist map is bijective; with the printed points it folds at -35.98°.
    #[test]
    fn the_wrist_map_is_not_bijective() {
        let w = wrist();
        assert!(!w.l3.is_injective_on(w.allowed_hull()));
        let folds = w.l3.fold_angles(w.allowed_hull()).unwrap();
        assert_eq!(folds.len(), 1);
        assert!((folds.as_slice()[0].to_degrees() + 35.98).abs() < 0.01);
        // 165 mm is reached twice inside -90..45.
        let roots = w.angles_from_length(165.0).unwrap();
        assert_eq!(roots.len(), 2);
        for r in roots.as_slice() {
            assert!((w.l3.length_at(*r) - 165.0).abs() < 1e-9);
        }
        // Sec. V's lengths 180 and 200 mm each have a single root in the range.
        assert_eq!(w.angles_from_length(180.0).unwrap().len(), 1);
        assert_eq!(w.angles_from_length(200.0).unwrap().len(), 1);
        assert!(matches!(w.angles_from_length(150.0), Err(ArmError::NoAngleInRange { .. })));
        assert!(matches!(w.angles_from_length(250.0), Err(ArmError::OutOfStroke { .. })));
    }
}
