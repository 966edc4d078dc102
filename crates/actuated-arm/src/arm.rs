//! The whole arm: forward kinematics from the actuator lengths (Sec. IV-C) and inverse
//! kinematics from a goal pose to actuator lengths (Sec. VI), on the equivalent serial chain of
//! [`crate::chain`].

use nalgebra::Isometry3;

use kin_core::input;
use kin_core::rotation::rotation_distance;

use crate::revolute::MAX_ANGLE_RAD;

use crate::chain::{EquivalentChain, in_range};
use crate::design::Design;
use crate::elbow::{Elbow, check_angle};
use crate::error::{ArmError, Result};
use crate::forward::{EulerBounds, ShoulderForward};
use crate::revolute::Interval;
use crate::shoulder::Shoulder;
use crate::wrist::Wrist;

pub use crate::chain::{FRAME_NAMES, JointAngles};

/// The actuator variables `ρ_L = (d_S1, d_S2, d_S3, d_L1, θ_2, d_L3)` of Sec. VI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorInputs {
    /// `(d_S1, d_S2, d_S3)` (mm).
    pub shoulder_mm: [f64; 3],
    /// `d_L1` (mm).
    pub l1_mm: f64,
    /// θ_2 (rad), the servo.
    pub theta2: f64,
    /// `d_L3` (mm).
    pub l3_mm: f64,
}

/// A pose of the whole arm: joint values, the actuator variables and the tool pose.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArmPose {
    /// The serial chain's joints.
    pub joints: JointAngles,
    /// The actuator variables.
    pub inputs: ActuatorInputs,
    /// `g_T^s`.
    pub tool: Isometry3<f64>,
}

/// The whole arm of a design: built only from a validated design ([`Arm::new`]), so its parts
/// are read through getters.
///
/// ```
/// use actuated_arm::{arm::Arm, design::Design};
/// let arm = Arm::new(&Design::default()).unwrap();
/// let x = actuated_arm::figures::FIG12_INPUTS;
/// let poses = arm.forward_all(&x).unwrap(); // two shoulder assemblies (Fig. 8's ±ψ)
/// assert_eq!(poses.len(), 2);
/// let back = arm.inverse(&poses[0].tool).unwrap();
/// assert!(back.iter().any(|p| (p.inputs.l1_mm - x.l1_mm).abs() < 1e-9));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Arm {
    design: Design,
    shoulder_fk: ShoulderForward,
    elbow: Elbow,
    wrist: Wrist,
    chain: EquivalentChain,
    servo_range: Interval,
    elbow_offset: f64,
    wrist_offset: f64,
    /// θ_1 range of the allowed elbow interval (rad), precomputed.
    theta1_range: Interval,
}

impl Arm {
    /// The arm of a design (validated first).
    pub fn new(design: &Design) -> Result<Self> {
        design.validate()?;
        let shoulder = Shoulder::new(&design.shoulder)?;
        let c = &design.chain;
        let elbow = Elbow::new(&design.elbow)?;
        let elbow_offset = c.elbow_offset_deg.to_radians();
        let [lo, hi] = elbow.allowed_hull();
        Ok(Self {
            design: *design,
            shoulder_fk: ShoulderForward::new(shoulder),
            elbow,
            wrist: Wrist::new(&design.wrist)?,
            chain: EquivalentChain::new(c)?,
            servo_range: [c.servo_range_deg[0].to_radians(), c.servo_range_deg[1].to_radians()],
            elbow_offset,
            wrist_offset: c.wrist_offset_deg.to_radians(),
            theta1_range: [lo + elbow_offset, hi + elbow_offset],
        })
    }

    /// The design it was built from.
    pub fn design(&self) -> &Design {
        &self.design
    }
    /// The shoulder (inverse kinematics, strokes).
    pub fn shoulder(&self) -> &Shoulder {
        &self.shoulder_fk.shoulder
    }
    /// The shoulder's forward kinematics.
    pub fn shoulder_fk(&self) -> &ShoulderForward {
        &self.shoulder_fk
    }
    /// The elbow.
    pub fn elbow(&self) -> &Elbow {
        &self.elbow
    }
    /// The wrist.
    pub fn wrist(&self) -> &Wrist {
        &self.wrist
    }
    /// The equivalent serial chain.
    pub fn chain(&self) -> &EquivalentChain {
        &self.chain
    }
    /// The servo's range (rad).
    pub fn servo_range(&self) -> Interval {
        self.servo_range
    }

    /// DH θ_1 of an elbow design angle (rad). Errors: not finite or beyond ±1e6 rad.
    pub fn theta1_of_elbow(&self, elbow: f64) -> Result<f64> {
        Ok(self.elbow_to_dh(input::in_range("elbow angle (rad)", elbow, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?))
    }
    /// DH θ_3 of a wrist design angle (rad). Errors: not finite or beyond ±1e6 rad.
    pub fn theta3_of_wrist(&self, wrist: f64) -> Result<f64> {
        Ok(self.wrist_to_dh(input::in_range("wrist angle (rad)", wrist, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?))
    }
    pub(crate) fn elbow_to_dh(&self, elbow: f64) -> f64 {
        elbow + self.elbow_offset
    }
    pub(crate) fn wrist_to_dh(&self, wrist: f64) -> f64 {
        wrist + self.wrist_offset
    }

    fn pose(&self, joints: JointAngles, inputs: ActuatorInputs) -> ArmPose {
        ArmPose { joints, inputs, tool: self.chain.tool_unchecked(&joints) }
    }

    fn check_inputs(&self, x: &ActuatorInputs) -> Result<()> {
        self.shoulder().check_lengths(x.shoulder_mm)?;
        check_angle("servo", x.theta2, self.servo_range)?;
        Ok(())
    }

    /// Every arm pose for the actuator variables (Sec. IV-C, complete): each shoulder assembly
    /// times each elbow angle and each wrist angle of the allowed intervals.
    pub fn forward_all(&self, x: &ActuatorInputs) -> Result<Vec<ArmPose>> {
        self.check_inputs(x)?;
        let assemblies = self.shoulder_fk.solve_all(x.shoulder_mm)?;
        if assemblies.is_empty() {
            let [s1_mm, s2_mm, s3_mm] = x.shoulder_mm;
            return Err(ArmError::NotAssemblable { s1_mm, s2_mm, s3_mm });
        }
        let elbows = self.elbow.angles_from_l1(x.l1_mm)?;
        let wrists = self.wrist.angles_from_length(x.l3_mm)?;
        let mut out = Vec::with_capacity(assemblies.len() * elbows.len() * wrists.len());
        for a in assemblies.as_slice() {
            for &te in elbows.as_slice() {
                for &tw in wrists.as_slice() {
                    let joints = JointAngles {
                        shoulder: a.rotation,
                        theta1: self.elbow_to_dh(te),
                        theta2: x.theta2,
                        theta3: self.wrist_to_dh(tw),
                    };
                    out.push(self.pose(joints, *x));
                }
            }
        }
        Ok(out)
    }

    /// The arm pose nearest a previous one (the tracker): Newton for the shoulder from
    /// `previous.shoulder`, and the elbow and wrist roots nearest the previous angles.
    ///
    /// Errors: inputs outside the strokes and ranges; a `previous` configuration that is not
    /// finite or whose shoulder matrix is not a rotation ([`JointAngles::check`]); a tracker that
    /// does not converge.
    pub fn forward_near(&self, x: &ActuatorInputs, previous: &JointAngles) -> Result<ArmPose> {
        self.check_inputs(x)?;
        previous.check()?;
        let step = self.shoulder_fk.track(x.shoulder_mm, &previous.shoulder)?;
        let nearest = |roots: &[f64], prev: f64, actuator: &'static str, length_mm: f64, range: Interval| {
            roots.iter().copied().min_by(|a, b| (a - prev).abs().total_cmp(&(b - prev).abs())).ok_or(
                ArmError::NoAngleInRange {
                    actuator,
                    length_mm,
                    min_deg: range[0].to_degrees(),
                    max_deg: range[1].to_degrees(),
                },
            )
        };
        let te = self.elbow.angles_from_l1(x.l1_mm)?;
        let tw = self.wrist.angles_from_length(x.l3_mm)?;
        let te =
            nearest(te.as_slice(), previous.theta1 - self.elbow_offset, "L1", x.l1_mm, self.elbow.range)?;
        let tw =
            nearest(tw.as_slice(), previous.theta3 - self.wrist_offset, "L3", x.l3_mm, self.wrist.range)?;
        let joints = JointAngles {
            shoulder: step.rotation,
            theta1: self.elbow_to_dh(te),
            theta2: x.theta2,
            theta3: self.wrist_to_dh(tw),
        };
        Ok(self.pose(joints, *x))
    }

    /// The paper's forward kinematics: the shoulder by bounded Levenberg-Marquardt (the bounds
    /// choose the assembly), the elbow and wrist by their closed forms (a folded wrist length
    /// takes the root nearer the range's middle).
    pub fn forward_lm(&self, x: &ActuatorInputs, bounds: &EulerBounds) -> Result<ArmPose> {
        self.check_inputs(x)?;
        let sol = self.shoulder_fk.levenberg_marquardt(x.shoulder_mm, bounds, None)?;
        let te = self.elbow.angle_from_l1(x.l1_mm)?;
        let tws = self.wrist.angles_from_length(x.l3_mm)?;
        let mid = 0.5 * (self.wrist.range[0] + self.wrist.range[1]);
        let tw = tws
            .as_slice()
            .iter()
            .copied()
            .min_by(|a, b| (a - mid).abs().total_cmp(&(b - mid).abs()))
            .unwrap_or(mid);
        let joints = JointAngles {
            shoulder: sol.rotation,
            theta1: self.elbow_to_dh(te),
            theta2: x.theta2,
            theta3: self.wrist_to_dh(tw),
        };
        Ok(self.pose(joints, *x))
    }

    /// The actuator variables of a joint configuration (Sec. VI's list of equations), checked
    /// against the strokes and ranges.
    pub fn actuators_of(&self, q: &JointAngles) -> Result<ActuatorInputs> {
        let shoulder_mm = self.shoulder().lengths_checked(&q.shoulder)?;
        let te = kin_core::wrap_to_pi(q.theta1 - self.elbow_offset);
        let te = in_range(te, self.elbow.range).unwrap_or(te);
        let [l1_mm, _] = self.elbow.lengths(te)?;
        let tw = kin_core::wrap_to_pi(q.theta3 - self.wrist_offset);
        let tw = in_range(tw, self.wrist.range).unwrap_or(tw);
        let l3_mm = self.wrist.length(tw)?;
        let theta2 = in_range(q.theta2, self.servo_range).unwrap_or(q.theta2);
        check_angle("servo", theta2, self.servo_range)?;
        Ok(ActuatorInputs { shoulder_mm, l1_mm, theta2, l3_mm })
    }

    /// Inverse kinematics (Sec. VI): every actuator solution for a goal pose `g_T^s`, through the
    /// serial chain's closed form, keeping those inside every stroke and range.
    ///
    /// Errors: a non-finite or unreachable goal; [`ArmError`] of the first infeasible solution
    /// when none is feasible.
    pub fn inverse(&self, goal: &Isometry3<f64>) -> Result<Vec<ArmPose>> {
        let sols = self.chain.inverse(goal, self.theta1_range)?;
        let mut out = Vec::new();
        let mut first_err = None;
        for q in sols {
            match self.actuators_of(&q) {
                Ok(x) => out.push(ArmPose { joints: q, inputs: x, tool: self.chain.tool_unchecked(&q) }),
                Err(e) => {
                    first_err.get_or_insert(e);
                }
            }
        }
        match (out.is_empty(), first_err) {
            (true, Some(e)) => Err(e),
            (true, None) => Err(ArmError::NoInverseSolution {
                reason: "the wrist centre is at a reachable distance, but no elbow angle of the allowed range \
                         (or no forearm and wrist angle) places it",
            }),
            _ => Ok(out),
        }
    }
}

/// The geodesic distance between two joint configurations' shoulder rotations plus the
/// absolute differences of the DH angles (rad), for matching solutions in tests and tables.
///
/// Errors: either configuration fails [`JointAngles::check`].
pub fn joint_distance(a: &JointAngles, b: &JointAngles) -> Result<f64> {
    a.check()?;
    b.check()?;
    Ok(joint_distance_unchecked(a, b))
}

/// [`joint_distance`] unchecked.
pub(crate) fn joint_distance_unchecked(a: &JointAngles, b: &JointAngles) -> f64 {
    rotation_distance(&a.shoulder, &b.shoulder)
        + kin_core::angle_distance(a.theta1, b.theta1)
        + kin_core::angle_distance(a.theta2, b.theta2)
        + kin_core::angle_distance(a.theta3, b.theta3)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::tests::random_joints;
    use proptest::prelude::*;

    fn arm() -> Arm {
        Arm::new(&Design::default()).unwrap()
    }

    #[test]
    fn unreachable_goals_are_errors() {
        let a = arm();
        let far = Isometry3::translation(5000.0, 0.0, 0.0);
        assert!(matches!(a.inverse(&far), Err(ArmError::Unreachable { .. })));
        let nan = Isometry3::translation(f64::NAN, 0.0, 0.0);
        assert!(a.inverse(&nan).is_err());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// Actuators -> pose -> actuators round trip, for feasible configurations.
        #[test]
        fn actuator_round_trip(i in 0u64..10_000) {
            let a = arm();
            let q = random_joints(i, &a);
            prop_assume!(a.shoulder().in_stroke(&q.shoulder));
            let x = a.actuators_of(&q).unwrap();
            let poses = a.forward_all(&x).unwrap();
            let best = poses.iter().map(|p| joint_distance_unchecked(&p.joints, &q)).fold(f64::INFINITY, f64::min);
            prop_assert!(best < 1e-8, "{}", best);
            let back = a.inverse(&a.chain().tool_unchecked(&q)).unwrap();
            let best = back.iter().map(|p| (p.inputs.l1_mm - x.l1_mm).abs() + (p.inputs.l3_mm - x.l3_mm).abs()
                + (0..3).map(|k| (p.inputs.shoulder_mm[k] - x.shoulder_mm[k]).abs()).sum::<f64>()).fold(f64::INFINITY, f64::min);
            prop_assert!(best < 1e-8, "{}", best);
        }
    }
}
