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

use core::ops::ControlFlow;

use nalgebra::{Rotation3, Vector3};

use collision::disc::Disc;

mod pairs;
use pairs::{MIN_ORDER, THRESHOLD_ORDER, try_each_pair};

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
        let at = self.place(r);
        let mut best = Clearance { clearance_mm: f64::INFINITY, pair: BodyPair::UpperArmBase };
        let _ = try_each_pair::<()>(
            &MIN_ORDER,
            #[inline(always)]
            |pair| {
                // A disc distance is iterative (collision::disc): it is computed only when its lower
                // bound does not already exceed the best clearance found, which leaves the result
                // unchanged (the exact value is at least the bound; the margin covers rounding).
                let p = self.pair_clearance(&at, pair);
                if !(prune && p.bounded_above(best.clearance_mm)) {
                    let c = p.exact();
                    if c < best.clearance_mm {
                        best = Clearance { clearance_mm: c, pair };
                    }
                }
                ControlFlow::Continue(())
            },
        );
        best
    }

    /// Whether the clearance at `R_e^s = r` reaches each threshold (mm): exactly
    /// `thresholds_mm.map(|t| self.clearance_unchecked(r).clearance_mm >= t)` (tested), for
    /// sweeps that only classify poses (unchecked like [`Self::clearance_unchecked`]).
    ///
    /// Faster, as it needs no exact minimum: with `m` the least clearance found so far, a pair
    /// changes an answer only if its clearance is below `cut`, the largest threshold not above
    /// `m` (a pair of clearance `d >= cut` leaves every `min(m, d) >= t` as `m >= t`). So a
    /// disc pair whose lower bound exceeds `cut` (with the rounding margin) is skipped, and once
    /// `m` is below every threshold all answers are "no" and the search stops. The pairs that
    /// collide most often are tried first ([`THRESHOLD_ORDER`]). NaN thresholds are never
    /// reached, as in the comparison.
    #[inline]
    pub(crate) fn clears<const K: usize>(&self, r: &Rotation3<f64>, thresholds_mm: [f64; K]) -> [bool; K] {
        // The largest threshold not above `m`, if any.
        let cut = |m: f64| thresholds_mm.iter().copied().filter(|&t| t <= m).reduce(f64::max);
        let Some(mut level) = cut(f64::INFINITY) else {
            return [false; K];
        };
        let at = self.place(r);
        let mut least = f64::INFINITY;
        let search = try_each_pair(
            &THRESHOLD_ORDER,
            #[inline(always)]
            |pair| {
                let p = self.pair_clearance(&at, pair);
                if !p.bounded_above(level) {
                    let c = p.exact();
                    if c < level {
                        least = c;
                        // Below every threshold: every answer is "no" whatever follows.
                        level = match cut(least) {
                            Some(l) => l,
                            None => return ControlFlow::Break(()),
                        };
                    }
                }
                ControlFlow::Continue(())
            },
        );
        if search.is_break() {
            return [false; K];
        }
        thresholds_mm.map(|t| least >= t)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;

    #[test]
    fn pruning_the_disc_pairs_changes_nothing() {
        let (mut free, mut hit) = (0, 0);
        for (k, d) in designs().iter().enumerate() {
            let b = ShoulderBodies::new(&d.shoulder, &d.bodies).unwrap();
            for i in 0..20_000 {
                let r = kin_core::so3::super_fibonacci(i, 20_000).rotation;
                let (fast, full) = (b.clearance_pruned(&r, true), b.clearance_pruned(&r, false));
                assert_eq!(fast, full, "design {k}, rotation {i}");
                free += usize::from(fast.clearance_mm > 0.0);
                hit += usize::from(fast.clearance_mm < 0.0);
            }
        }
        // Both kinds of rotation are in the set.
        assert!(free > 1000 && hit > 1000, "{free} free, {hit} colliding");
    }

    /// The shoulder designs of the tests: the paper's, and the corners and centre of the Suh
    /// design space (`docs/designs/suh-space.toml`: base and platform circle radii and heights).
    fn designs() -> Vec<Design> {
        let mut out = vec![Design::default()];
        for (rb, rp, zb, zp) in [
            (150.0, 25.0, -120.0, 40.0),
            (250.0, 60.0, -40.0, 120.0),
            (150.0, 60.0, -40.0, 40.0),
            (250.0, 25.0, -120.0, 120.0),
            (200.0, 42.5, -80.0, 80.0),
        ] {
            let mut d = Design::default();
            for i in 0..3 {
                let (s, c) = (2.0 * core::f64::consts::PI * i as f64 / 3.0).sin_cos();
                d.shoulder.base_mm[i] = Vector3::new(rb * c, rb * s, zb);
                d.shoulder.platform_mm[i] = Vector3::new(rp * c, rp * s, zp);
            }
            out.push(d);
        }
        out
    }

    /// `clears` against the comparison it replaces, at one rotation and many threshold sets:
    /// the metrics' (0, 5 mm), each alone, both swapped, the clearance itself and its
    /// neighbouring floats (ties and near-ties), and NaN and infinite thresholds.
    fn check_clears(b: &ShoulderBodies, r: &Rotation3<f64>, what: &str) {
        let c = b.clearance_pruned(r, false).clearance_mm;
        let exact = |t: &[f64]| t.iter().map(|&t| c >= t).collect::<Vec<_>>();
        let (up, down) = (c.next_up(), c.next_down());
        for t in [[0.0, 5.0], [5.0, 0.0], [c, up], [down, c], [c - 1e-12, c + 1e-12], [f64::NAN, 0.0]] {
            assert_eq!(b.clears(r, t).to_vec(), exact(&t), "{what}: clearance {c}, thresholds {t:?}");
        }
        for t in [0.0, 5.0, c, up, down, f64::NEG_INFINITY, f64::INFINITY, f64::NAN] {
            assert_eq!(b.clears(r, [t]).to_vec(), exact(&[t]), "{what}: clearance {c}, threshold {t}");
        }
        assert_eq!(b.clears(r, [0.0, 1.0, 2.0, 5.0, 10.0]).to_vec(), exact(&[0.0, 1.0, 2.0, 5.0, 10.0]));
    }

    #[test]
    fn the_threshold_query_answers_as_the_clearance() {
        let (mut free, mut hit, mut near) = (0, 0, [0; 2]);
        for (k, d) in designs().iter().enumerate() {
            let b = ShoulderBodies::new(&d.shoulder, &d.bodies).unwrap();
            let n = 4_000;
            let rotations: Vec<_> = (0..n).map(|i| kin_core::so3::super_fibonacci(i, n).rotation).collect();
            for (i, r) in rotations.iter().enumerate() {
                check_clears(&b, r, &format!("design {k}, rotation {i}"));
                let c = b.clearance_pruned(r, false).clearance_mm;
                free += usize::from(c >= 5.0);
                hit += usize::from(c < 0.0);
            }
            // Poses on the boundaries: between consecutive rotations on either side of 0 or
            // 5 mm, bisect along the shortest arc until the clearance is within 1e-9 mm of it.
            for (j, level) in [0.0, 5.0].into_iter().enumerate() {
                for (i, w) in rotations.windows(2).enumerate().filter(|(i, _)| i % 4 == 0) {
                    let q = |r: &Rotation3<f64>| nalgebra::UnitQuaternion::from_rotation_matrix(r);
                    let (q0, q1) = (q(&w[0]), q(&w[1]));
                    let side = |t: f64| {
                        let r = q0.slerp(&q1, t).to_rotation_matrix();
                        (b.clearance_pruned(&r, false).clearance_mm >= level, r)
                    };
                    let (s0, s1) = (side(0.0).0, side(1.0).0);
                    if s0 == s1 {
                        continue;
                    }
                    let (mut lo, mut hi) = (0.0, 1.0);
                    for _ in 0..60 {
                        let mid = 0.5 * (lo + hi);
                        if side(mid).0 == s0 { lo = mid } else { hi = mid }
                    }
                    for t in [lo, hi] {
                        let r = side(t).1;
                        let c = b.clearance_pruned(&r, false).clearance_mm;
                        near[j] += usize::from((c - level).abs() < 1e-9);
                        check_clears(&b, &r, &format!("design {k}, arc {i}, t = {t}, near {level} mm"));
                    }
                }
            }
        }
        // Every kind of pose is in the set: free, colliding and on both boundaries.
        assert!(free > 1000 && hit > 1000 && near[0] > 100 && near[1] > 100, "{free} {hit} {near:?}");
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
