//! The Suh arm's geometry as the model needs it: configurations, the frames of every body, the
//! drives' attachment points in 3-D, and the reference poses, all through the crate's public
//! API ([`Arm`]).

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3};
use workspace_sweep::export::ExportError;

use super::{M_PER_MM, SHOULDER_SPREAD, SHOULDER_TWIST, TRACK_STEPS};
use crate::arm::{ActuatorInputs, Arm, JointAngles, joint_distance};
use crate::{Design, Result};

/// A vector given in s, in the axes of frame `f`.
pub(super) fn in_frame(f: &Isometry3<f64>, v: Vector3<f64>) -> Vector3<f64> {
    f.rotation.inverse() * v
}

/// The arm and what the model needs of it.
pub(super) struct SuhArm {
    pub(super) arm: Arm,
}

/// One configuration: the chain's joints with the design angles of elbow and wrist.
#[derive(Debug, Clone, Copy)]
pub(super) struct Config {
    /// The serial chain's joints (shoulder rotation, DH θ_1, θ_2, θ_3).
    pub(super) joints: JointAngles,
    /// The elbow's design angle (rad).
    pub(super) elbow: f64,
    /// The wrist's design angle (rad).
    pub(super) wrist: f64,
}

/// Attachment points in s (m): the shoulder's base points, its platform points, and the
/// (fixed, moving) ends of L1, L2 and L3.
pub(super) type Points = ([Vector3<f64>; 3], [Vector3<f64>; 3], [[Vector3<f64>; 2]; 3]);

/// The frames the model places bodies at, in s (metres): e, 1, 2, 3, T, and the drives'
/// pre-joint planes of links 1 and 3.
pub(super) struct Placed {
    pub(super) e: Isometry3<f64>,
    pub(super) f1: Isometry3<f64>,
    pub(super) f2: Isometry3<f64>,
    pub(super) f3: Isometry3<f64>,
    pub(super) tool: Isometry3<f64>,
    pub(super) elbow_plane: Isometry3<f64>,
    pub(super) wrist_plane: Isometry3<f64>,
}

fn metres(t: &Isometry3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(t.translation.vector * M_PER_MM), t.rotation)
}

fn in_plane(plane: &Isometry3<f64>, angle: f64, p: &Vector2<f64>) -> Vector3<f64> {
    let turned =
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle) * Vector3::new(p.x, p.y, 0.0) * M_PER_MM;
    (plane * nalgebra::Point3::from(turned)).coords
}

impl SuhArm {
    /// The arm of a design.
    pub(super) fn new(design: &Design) -> core::result::Result<Self, ExportError> {
        Ok(Self { arm: Arm::new(design).map_err(ExportError::design)? })
    }

    pub(super) fn design(&self) -> &Design {
        self.arm.design()
    }

    /// The configuration of given design angles and shoulder rotation.
    pub(super) fn config(
        &self,
        shoulder: Rotation3<f64>,
        elbow: f64,
        servo: f64,
        wrist: f64,
    ) -> Result<Config> {
        let joints = JointAngles {
            shoulder,
            theta1: self.arm.theta1_of_elbow(elbow)?,
            theta2: servo,
            theta3: self.arm.theta3_of_wrist(wrist)?,
        };
        Ok(Config { joints, elbow, wrist })
    }

    /// The default configuration (see the module doc).
    pub(super) fn neutral(&self) -> Result<Config> {
        let mid = |r: [f64; 2]| 0.5 * (r[0] + r[1]);
        self.config(
            kin_core::rotation::rot_z(SHOULDER_TWIST),
            mid(self.arm.elbow().allowed_hull()),
            mid(self.arm.servo_range()),
            mid(self.arm.wrist().allowed_hull()),
        )
    }

    /// The actuator variables of a configuration (Sec. VI), checked against strokes and ranges,
    /// in metres: `[S1, S2, S3, L1, L2, L3]` and the servo angle.
    pub(super) fn actuators(&self, c: &Config) -> Result<([f64; 6], f64)> {
        let x: ActuatorInputs = self.arm.actuators_of(&c.joints)?;
        let [l1, l2] = self.arm.elbow().lengths(c.elbow)?;
        let l3 = self.arm.wrist().length(c.wrist)?;
        let s = x.shoulder_mm;
        Ok(([s[0], s[1], s[2], l1, l2, l3].map(|v| v * M_PER_MM), x.theta2))
    }

    /// The configuration our direct kinematics reaches when the actuators move from the default
    /// configuration's values to these on a straight line (the commanded ramp of the dynamic
    /// check), followed in [`TRACK_STEPS`] steps, each taking the assembly of the complete direct
    /// kinematics (`Arm::forward_all`) nearest the previous step (`arm::joint_distance`). The shoulder has several
    /// assemblies close together (two within the sampled box at some poses), so the assembly is
    /// the one connected to the start, as in a simulation. `label` names the pose in an error.
    pub(super) fn forward(
        &self,
        lengths_m: &[f64; 6],
        servo: f64,
        label: &str,
    ) -> core::result::Result<Config, ExportError> {
        let n = self.neutral().map_err(ExportError::at_pose("neutral"))?;
        let (start, servo0) = self.actuators(&n).map_err(ExportError::at_pose("neutral"))?;
        let mut prev = n.joints;
        for k in 1..=TRACK_STEPS {
            let t = k as f64 / TRACK_STEPS as f64;
            let l = |i: usize| (start[i] + t * (lengths_m[i] - start[i])) / M_PER_MM;
            let x = ActuatorInputs {
                shoulder_mm: [l(0), l(1), l(2)],
                l1_mm: l(3),
                theta2: servo0 + t * (servo - servo0),
                l3_mm: l(5),
            };
            let step = || format!("{label} tracking step {k}");
            let all = self.arm.forward_all(&x).map_err(ExportError::at_pose(step()))?;
            let mut best: Option<(f64, JointAngles)> = None;
            for p in &all {
                let d = joint_distance(&p.joints, &prev).map_err(ExportError::at_pose(step()))?;
                if best.is_none_or(|(bd, _)| d < bd) {
                    best = Some((d, p.joints));
                }
            }
            prev = best.ok_or_else(|| ExportError::PoseNotFound { pose: step(), reason: "no assembly" })?.1;
        }
        let zero = |e| ExportError::at_pose(format!("{label} design angles"))(e);
        let elbow = prev.theta1 - self.arm.theta1_of_elbow(0.0).map_err(zero)?;
        let wrist = prev.theta3 - self.arm.theta3_of_wrist(0.0).map_err(zero)?;
        Ok(Config { joints: prev, elbow, wrist })
    }

    pub(super) fn placed(&self, c: &Config) -> Result<Placed> {
        let f = self.arm.chain().frames(&c.joints)?;
        let links = self.arm.chain().links();
        // The pre-joint frame of a modified-DH link: its frame at θ = 0 without the Tz(d).
        let plane = |q: JointAngles, k: usize, frame: usize| -> Result<Isometry3<f64>> {
            let f = self.arm.chain().frames(&q)?;
            Ok(metres(&(f[frame] * Translation3::new(0.0, 0.0, -links[k].params.d))))
        };
        let q1 = JointAngles { theta1: 0.0, ..c.joints };
        let q3 = JointAngles { theta3: 0.0, ..c.joints };
        let half_turn = Isometry3::rotation(Vector3::z() * core::f64::consts::PI);
        Ok(Placed {
            e: metres(&f[0]),
            f1: metres(&f[2]),
            f2: metres(&f[3]),
            f3: metres(&f[4]),
            tool: metres(&f[5]),
            elbow_plane: plane(q1, 0, 2)?,
            wrist_plane: plane(q3, 2, 4)? * half_turn,
        })
    }

    /// Every attachment point in s (m): shoulder base and platform points, L1, L2 (fixed,
    /// moving), L3 (fixed, moving).
    pub(super) fn points(&self, c: &Config) -> Result<Points> {
        let d = self.design();
        let p = self.placed(c)?;
        let base = d.shoulder.base_mm.map(|b| b * M_PER_MM);
        let plat =
            d.shoulder.platform_mm.map(|r| p.e * nalgebra::Point3::from(r * M_PER_MM)).map(|q| q.coords);
        let drive = |plane: &Isometry3<f64>, angle: f64, dd: &crate::design::DriveDesign| {
            [in_plane(plane, 0.0, &dd.fixed_mm), in_plane(plane, angle, &dd.moving_mm)]
        };
        let drives = [
            drive(&p.elbow_plane, c.elbow, &d.elbow.l1),
            drive(&p.elbow_plane, c.elbow, &d.elbow.l2),
            drive(&p.wrist_plane, c.wrist, &d.wrist.l3),
        ];
        Ok((base, plat, drives))
    }

    /// Pose `index` of stream `seed`: a random shoulder rotation (ZYX angles in the box of
    /// [`SHOULDER_SPREAD`]), elbow and wrist in their allowed hulls, servo in range; the
    /// first of up to [`DRAWS`] draws whose actuators are all in stroke. `label` names the pose
    /// in an error.
    pub(super) fn random(
        &self,
        seed: u64,
        index: u64,
        label: &str,
    ) -> core::result::Result<Config, ExportError> {
        let mut g = kin_core::so3::SplitMix64::for_index(seed, index);
        let mut u = |r: [f64; 2]| r[0] + (r[1] - r[0]) * g.next_f64();
        for _ in 0..DRAWS {
            let [a, b] = SHOULDER_SPREAD;
            let r =
                kin_core::rotation::zyx(u([SHOULDER_TWIST - a, SHOULDER_TWIST + a]), u([-b, b]), u([-b, b]));
            let c = self
                .config(
                    r,
                    u(self.arm.elbow().allowed_hull()),
                    u(self.arm.servo_range()),
                    u(self.arm.wrist().allowed_hull()),
                )
                .map_err(ExportError::at_pose(label))?;
            if self.actuators(&c).is_ok() {
                return Ok(c);
            }
        }
        Err(ExportError::PoseNotFound {
            pose: label.into(),
            reason: "no draw of the 64 has every actuator in stroke",
        })
    }
}

/// The draws [`SuhArm::random`] makes for one pose.
const DRAWS: usize = 64;
