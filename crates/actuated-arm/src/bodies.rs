//! The shoulder's bodies for collision checks (Sec. V-A, Fig. 11: "the actual dexterity space is
//! considerably smaller ... due to collision issues").
//!
//! The paper gives no body sizes; [`crate::design::BodyDesign`] holds ours. Bodies:
//! * actuator i: a capsule on the segment between its joint centres, shortened at each end by
//!   the rod-end length, of the actuator's diameter;
//! * the spherical joint: a ball at the centre, a post from it to the base plate (fixed) and one
//!   to the platform (moving), and the upper arm above the platform (moving), all capsules;
//! * the platform and base plates: discs parallel to the planes of their attachment points,
//!   set off from them (away from the spherical joint) by the brackets' standoff; the plate's
//!   thickness is added as a swept radius.
//!
//! Checked pairs: every actuator against the other two, the ball, both posts, the upper arm and
//! both plates; the upper arm against the base plate. An actuator is never checked against its
//! own rod-end (the capsule stops short of the joint by the rod-end length). Every distance is
//! the collision crate's: [`collision::segment_segment`], [`collision::point_segment`] and, for
//! the plates, [`collision::disc::segment_disc`].

use nalgebra::{Rotation3, Vector3};

use collision::disc::{Disc, segment_disc, segment_disc_lower_bound};
use collision::{point_segment, segment_segment};

use crate::design::{BodyDesign, ShoulderDesign};
use crate::error::{ArmError, Result};

/// Which two bodies are closest.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BodyPair {
    /// Actuators i and j (0-based).
    Actuators(usize, usize),
    /// Actuator i and the central ball.
    Ball(usize),
    /// Actuator i and the base post.
    BasePost(usize),
    /// Actuator i and the platform post.
    PlatformPost(usize),
    /// Actuator i and the upper arm.
    UpperArm(usize),
    /// Actuator i and the platform plate.
    Platform(usize),
    /// Actuator i and the base plate.
    Base(usize),
    /// The upper arm and the base plate.
    UpperArmBase,
}

impl BodyPair {
    /// A short label for tables.
    pub fn label(&self) -> String {
        match self {
            BodyPair::Actuators(i, j) => format!("S{}-S{}", i + 1, j + 1),
            BodyPair::Ball(i) => format!("S{}-ball", i + 1),
            BodyPair::BasePost(i) => format!("S{}-base post", i + 1),
            BodyPair::PlatformPost(i) => format!("S{}-platform post", i + 1),
            BodyPair::UpperArm(i) => format!("S{}-upper arm", i + 1),
            BodyPair::Platform(i) => format!("S{}-platform", i + 1),
            BodyPair::Base(i) => format!("S{}-base", i + 1),
            BodyPair::UpperArmBase => "upper arm-base".into(),
        }
    }
}

/// The smallest clearance (surface-to-surface distance, negative when bodies overlap) at a pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clearance {
    /// Clearance (mm).
    pub clearance_mm: f64,
    /// The pair attaining it.
    pub pair: BodyPair,
}

/// The bodies of a shoulder design, ready for clearance queries.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShoulderBodies {
    base: [Vector3<f64>; 3],
    platform: [Vector3<f64>; 3],
    sizes: BodyDesign,
    /// Platform plate in the elbow frame.
    platform_disc: Disc,
    /// Base plate in the shoulder frame.
    base_disc: Disc,
}

/// The centre and unit normal (pointing away from the rotation centre) of three points' plane.
fn plane(points: &[Vector3<f64>; 3]) -> (Vector3<f64>, Vector3<f64>) {
    let c = (points[0] + points[1] + points[2]) / 3.0;
    let n = (points[1] - points[0]).cross(&(points[2] - points[0]));
    let n = if n.norm() > 0.0 { n.normalize() } else { Vector3::z() };
    (c, if n.dot(&c) < 0.0 { -n } else { n })
}

fn disc(centre: Vector3<f64>, normal: Vector3<f64>, radius: f64) -> Result<Disc> {
    Disc::new(centre, normal, radius).map_err(|_| ArmError::InvalidDesign {
        field: "bodies".into(),
        value: radius,
        requirement: "the plates must be discs the collision crate accepts (coordinates within 1e9 mm)",
    })
}

/// The margin (mm) by which a disc pair's lower bound must exceed the best clearance before its
/// exact distance is skipped: far above the rounding of either (about 1e-13 mm here).
const DISC_BOUND_MARGIN_MM: f64 = 1e-9;

impl ShoulderBodies {
    /// The bodies of a design (both parts validated first).
    pub fn new(shoulder: &ShoulderDesign, sizes: &BodyDesign) -> Result<Self> {
        shoulder.validate()?;
        sizes.validate()?;
        let (pc, pn) = plane(&shoulder.platform_mm);
        let (bc, bn) = plane(&shoulder.base_mm);
        let (pc, bc) = (pc + pn * sizes.plate_standoff_mm, bc + bn * sizes.plate_standoff_mm);
        Ok(Self {
            base: shoulder.base_mm,
            platform: shoulder.platform_mm,
            sizes: *sizes,
            platform_disc: disc(pc, pn, sizes.platform_radius_mm)?,
            base_disc: disc(bc, bn, sizes.base_radius_mm)?,
        })
    }

    /// The smallest clearance over all checked pairs at `R_e^s = r`, checked: `r` must be a
    /// finite rotation matrix (orthonormal to 1e-9). A NaN pose is an error, never "infinitely
    /// clear".
    pub fn clearance(&self, r: &Rotation3<f64>) -> Result<Clearance> {
        crate::error::check_rotation("rotation matrix entries", r)?;
        let c = self.clearance_unchecked(r);
        crate::error::finite_output("clearance (mm)", &[c.clearance_mm])?;
        Ok(c)
    }

    /// [`Self::clearance`] without the check, for sweeps over generated rotations.
    ///
    /// The pairs that need no iteration come first; the disc pairs after them, pruned by a lower
    /// bound against the best so far (the same result as computing all of them, tested).
    pub(crate) fn clearance_unchecked(&self, r: &Rotation3<f64>) -> Clearance {
        self.clearance_pruned(r, true)
    }

    /// The clearance, with the disc pairs pruned by their lower bounds or (`prune = false`, the
    /// reference of the tests) all computed.
    #[inline]
    fn clearance_pruned(&self, r: &Rotation3<f64>, prune: bool) -> Clearance {
        let s = &self.sizes;
        let ra = 0.5 * s.actuator_diameter_mm;
        let half_plate = 0.5 * s.plate_thickness_mm;
        let mut best = Clearance { clearance_mm: f64::INFINITY, pair: BodyPair::UpperArmBase };
        let offer = |best: &mut Clearance, c: f64, pair: BodyPair| {
            if c < best.clearance_mm {
                *best = Clearance { clearance_mm: c, pair };
            }
        };
        // Actuator capsule segments, shortened by the rod-ends.
        let seg: [(Vector3<f64>, Vector3<f64>); 3] = core::array::from_fn(|i| {
            let (b, p) = (self.base[i], r * self.platform[i]);
            let l = (p - b).norm();
            let u = if l > 0.0 { (p - b) / l } else { Vector3::zeros() };
            let cut = s.rod_end_mm.min(0.5 * l);
            (b + u * cut, p - u * cut)
        });
        let origin = Vector3::zeros();
        let pdisc = self.platform_disc.rotated(r);
        let (pc, pn) = (pdisc.centre(), pdisc.normal());
        let arm_top = pc + pn * s.upper_arm_length_mm;
        let bc = self.base_disc.centre();
        for i in 0..3 {
            let (a0, a1) = (&seg[i].0, &seg[i].1);
            for (j, sj) in seg.iter().enumerate().skip(i + 1) {
                offer(
                    &mut best,
                    segment_segment(a0, a1, &sj.0, &sj.1).distance - 2.0 * ra,
                    BodyPair::Actuators(i, j),
                );
            }
            offer(
                &mut best,
                point_segment(&origin, a0, a1).distance - ra - 0.5 * s.ball_diameter_mm,
                BodyPair::Ball(i),
            );
            let rp = 0.5 * s.post_diameter_mm;
            offer(&mut best, segment_segment(a0, a1, &origin, &bc).distance - ra - rp, BodyPair::BasePost(i));
            offer(
                &mut best,
                segment_segment(a0, a1, &origin, &pc).distance - ra - rp,
                BodyPair::PlatformPost(i),
            );
            offer(
                &mut best,
                segment_segment(a0, a1, &pc, &arm_top).distance - ra - 0.5 * s.upper_arm_diameter_mm,
                BodyPair::UpperArm(i),
            );
        }
        // The disc distances are iterative (collision::disc): each is computed only when its
        // lower bound does not already exceed the best clearance found, which leaves the result
        // unchanged (the exact value is at least the bound; the margin covers rounding).
        let offer_disc =
            |best: &mut Clearance, (a, b): (&Vector3<f64>, &Vector3<f64>), disc: &Disc, radii: f64, pair| {
                if !prune
                    || segment_disc_lower_bound(a, b, disc) - radii
                        <= best.clearance_mm + DISC_BOUND_MARGIN_MM
                {
                    offer(best, segment_disc(a, b, disc) - radii, pair);
                }
            };
        for (i, (a0, a1)) in seg.iter().enumerate() {
            offer_disc(&mut best, (a0, a1), &pdisc, ra + half_plate, BodyPair::Platform(i));
            offer_disc(&mut best, (a0, a1), &self.base_disc, ra + half_plate, BodyPair::Base(i));
        }
        offer_disc(
            &mut best,
            (&pc, &arm_top),
            &self.base_disc,
            0.5 * s.upper_arm_diameter_mm + half_plate,
            BodyPair::UpperArmBase,
        );
        best
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;

    #[test]
    fn pruning_the_disc_pairs_changes_nothing() {
        let d = Design::default();
        let b = ShoulderBodies::new(&d.shoulder, &d.bodies).unwrap();
        let (mut free, mut hit) = (0, 0);
        for i in 0..20_000 {
            let r = kin_core::so3::super_fibonacci(i, 20_000).rotation;
            let (fast, full) = (b.clearance_pruned(&r, true), b.clearance_pruned(&r, false));
            assert_eq!(fast, full, "rotation {i}");
            free += usize::from(fast.clearance_mm > 0.0);
            hit += usize::from(fast.clearance_mm < 0.0);
        }
        // Both kinds of rotation are in the set.
        assert!(free > 1000 && hit > 1000, "{free} free, {hit} colliding");
    }

    #[test]
    fn the_home_pose_is_free_and_a_large_tilt_collides() {
        let d = Design::default();
        let b = ShoulderBodies::new(&d.shoulder, &d.bodies).unwrap();
        let home = b.clearance(&Rotation3::identity()).unwrap();
        assert!(home.clearance_mm > 0.0, "{home:?}");
        let tilted = b.clearance(&kin_core::rotation::rot_y(80f64.to_radians())).unwrap();
        assert!(tilted.clearance_mm < 0.0, "{tilted:?}");
        let nan = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_element(f64::NAN));
        assert!(b.clearance(&nan).is_err());
    }
}
