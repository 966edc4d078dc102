//! The checked pairs of [`super::ShoulderBodies`]: the bodies placed at a rotation, each pair's
//! clearance (closed form, or a segment against a plate with a lower bound that spares the
//! iterative distance), and the two orders the pairs are tried in.

use core::ops::ControlFlow;

use nalgebra::{Rotation3, Vector3};

use collision::disc::{Disc, segment_disc, segment_disc_lower_bound};
use collision::{point_segment, segment_segment};

use super::{BodyPair, ShoulderBodies};

/// The margin (mm) by which a disc pair's lower bound must exceed the best clearance (or the
/// threshold that matters) before its exact distance is skipped: far above the rounding of
/// either (about 1e-13 mm here).
pub(super) const DISC_BOUND_MARGIN_MM: f64 = 1e-9;

/// The checked pairs in the order [`ShoulderBodies::clearance`] offers them (a tie goes to the
/// first): per actuator its closed-form pairs, then the plates.
pub(super) const MIN_ORDER: [BodyPair; 22] = {
    use BodyPair::*;
    [
        Actuators(0, 1),
        Actuators(0, 2),
        Ball(0),
        BasePost(0),
        PlatformPost(0),
        UpperArm(0),
        Actuators(1, 2),
        Ball(1),
        BasePost(1),
        PlatformPost(1),
        UpperArm(1),
        Ball(2),
        BasePost(2),
        PlatformPost(2),
        UpperArm(2),
        Platform(0),
        Base(0),
        Platform(1),
        Base(1),
        Platform(2),
        Base(2),
        UpperArmBase,
    ]
};

/// The checked pairs in the order [`ShoulderBodies::clears`] tries them: the ones that most
/// often collide first, so that a colliding pose stops early. Over the in-stroke poses of the
/// Suh design space (`docs/designs/suh-space.toml`), an actuator against the platform plate is
/// most often the first colliding pair, an actuator against the platform post next; the order
/// of the rest hardly matters. The order changes only the time: the answer is the same for any
/// order (test `the_threshold_query_answers_as_the_clearance`).
pub(super) const THRESHOLD_ORDER: [BodyPair; 22] = {
    use BodyPair::*;
    [
        Platform(0),
        Platform(1),
        Platform(2),
        PlatformPost(0),
        PlatformPost(1),
        PlatformPost(2),
        UpperArmBase,
        Base(0),
        Base(1),
        Base(2),
        Actuators(0, 1),
        Actuators(0, 2),
        Actuators(1, 2),
        Ball(0),
        Ball(1),
        Ball(2),
        UpperArm(0),
        UpperArm(1),
        UpperArm(2),
        BasePost(0),
        BasePost(1),
        BasePost(2),
    ]
};

/// Calls `f` on each pair of `order` in turn until it breaks, written out call by call: each
/// call then sees a constant pair, so that [`ShoulderBodies::pair_clearance`]'s match folds away
/// (a loop over the table kept the match, and a closure left out of line cost as much: a
/// quarter more time than the hand-written sequence this replaced).
#[inline(always)]
pub(super) fn try_each_pair<B>(
    order: &[BodyPair; 22],
    mut f: impl FnMut(BodyPair) -> ControlFlow<B>,
) -> ControlFlow<B> {
    macro_rules! each {
        ($($k:literal)*) => { $( f(order[$k])?; )* };
    }
    each!(0 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 18 19 20 21);
    ControlFlow::Continue(())
}

/// The bodies placed at one rotation (shoulder frame).
pub(super) struct Placed {
    /// The actuators' capsule axes, shortened by the rod-ends.
    actuators: [(Vector3<f64>, Vector3<f64>); 3],
    /// The platform plate.
    platform_disc: Disc,
    /// The upper arm's axis: from the platform plate's centre outwards along its normal.
    upper_arm: (Vector3<f64>, Vector3<f64>),
}

impl Placed {
    /// Actuator `i`'s axis (`i` is below 3 by construction of the pair tables; the remainder
    /// keeps the indexing total).
    #[inline(always)]
    fn actuator(&self, i: usize) -> (&Vector3<f64>, &Vector3<f64>) {
        let (a, b) = &self.actuators[i % 3];
        (a, b)
    }
}

/// One pair's clearance at a placement: closed form, or a segment against a plate, whose
/// distance is iterative and so is tried against its lower bound first.
pub(super) enum PairClearance<'a> {
    /// The clearance (mm) of a pair of capsules or of a capsule and the ball.
    Closed(f64),
    /// A segment `a`-`b` against a plate `disc`; the clearance is the distance minus `radii`.
    Plate { a: &'a Vector3<f64>, b: &'a Vector3<f64>, disc: &'a Disc, radii: f64 },
}

impl PairClearance<'_> {
    /// A lower bound (mm) of [`Self::exact`], without iteration (the exact value itself for a
    /// closed-form pair).
    #[inline(always)]
    pub(super) fn lower_bound(&self) -> f64 {
        match *self {
            PairClearance::Closed(c) => c,
            PairClearance::Plate { a, b, disc, radii } => segment_disc_lower_bound(a, b, disc) - radii,
        }
    }

    /// The clearance (mm).
    #[inline(always)]
    pub(super) fn exact(&self) -> f64 {
        match *self {
            PairClearance::Closed(c) => c,
            PairClearance::Plate { a, b, disc, radii } => segment_disc(a, b, disc) - radii,
        }
    }

    /// Whether the exact clearance is certainly above `level` (mm) from the lower bound alone:
    /// never for a closed-form pair (its value is at hand anyway).
    #[inline(always)]
    pub(super) fn bounded_above(&self, level: f64) -> bool {
        match self {
            PairClearance::Closed(_) => false,
            PairClearance::Plate { .. } => self.lower_bound() > level + DISC_BOUND_MARGIN_MM,
        }
    }
}

impl ShoulderBodies {
    /// The bodies at `R_e^s = r`.
    #[inline(always)]
    pub(super) fn place(&self, r: &Rotation3<f64>) -> Placed {
        let s = &self.sizes;
        let actuator = |(b, p): (Vector3<f64>, Vector3<f64>)| {
            let p = r * p;
            let l = (p - b).norm();
            let u = if l > 0.0 { (p - b) / l } else { Vector3::zeros() };
            let cut = s.rod_end_mm.min(0.5 * l);
            (b + u * cut, p - u * cut)
        };
        // Written out rather than `core::array::from_fn`, which built the array through a
        // memcpy (3% of an exploration's time once the threshold query made the rest cheap).
        let [b0, b1, b2] = self.base;
        let [p0, p1, p2] = self.platform;
        let actuators = [actuator((b0, p0)), actuator((b1, p1)), actuator((b2, p2))];
        let platform_disc = self.platform_disc.rotated(r);
        let pc = platform_disc.centre();
        let upper_arm = (pc, pc + platform_disc.normal() * s.upper_arm_length_mm);
        Placed { actuators, platform_disc, upper_arm }
    }

    /// How the clearance of `pair` at a placement is found: the closed-form distances of
    /// [`collision::segment_segment`] and [`collision::point_segment`] (Lenarčič et al.,
    /// Eqs. 25-30) minus both radii, or a segment against a plate
    /// ([`collision::disc::segment_disc`]).
    #[inline(always)]
    pub(super) fn pair_clearance<'a>(&'a self, at: &'a Placed, pair: BodyPair) -> PairClearance<'a> {
        let s = &self.sizes;
        let ra = 0.5 * s.actuator_diameter_mm;
        let rp = 0.5 * s.post_diameter_mm;
        let half_plate = 0.5 * s.plate_thickness_mm;
        let origin = Vector3::zeros();
        let (pc, arm_top) = (&at.upper_arm.0, &at.upper_arm.1);
        let bc = self.base_disc.centre();
        // The radii are subtracted one by one, as they always were (the same rounding).
        let seg = |(a0, a1): (&Vector3<f64>, &Vector3<f64>), b0: &Vector3<f64>, b1: &Vector3<f64>| {
            segment_segment(a0, a1, b0, b1).distance
        };
        match pair {
            BodyPair::Actuators(i, j) => {
                let (b0, b1) = at.actuator(j);
                PairClearance::Closed(seg(at.actuator(i), b0, b1) - 2.0 * ra)
            }
            BodyPair::Ball(i) => {
                let (a0, a1) = at.actuator(i);
                PairClearance::Closed(point_segment(&origin, a0, a1).distance - ra - 0.5 * s.ball_diameter_mm)
            }
            BodyPair::BasePost(i) => PairClearance::Closed(seg(at.actuator(i), &origin, &bc) - ra - rp),
            BodyPair::PlatformPost(i) => PairClearance::Closed(seg(at.actuator(i), &origin, pc) - ra - rp),
            BodyPair::UpperArm(i) => {
                PairClearance::Closed(seg(at.actuator(i), pc, arm_top) - ra - 0.5 * s.upper_arm_diameter_mm)
            }
            BodyPair::Platform(i) => {
                let (a, b) = at.actuator(i);
                PairClearance::Plate { a, b, disc: &at.platform_disc, radii: ra + half_plate }
            }
            BodyPair::Base(i) => {
                let (a, b) = at.actuator(i);
                PairClearance::Plate { a, b, disc: &self.base_disc, radii: ra + half_plate }
            }
            BodyPair::UpperArmBase => PairClearance::Plate {
                a: pc,
                b: arm_top,
                disc: &self.base_disc,
                radii: 0.5 * s.upper_arm_diameter_mm + half_plate,
            },
        }
    }
}
