//! Suh, Deacon and Keller's closed-loop arm as MJCF, in metres (the paper's millimetres / 1000).
//!
//! **Structure** (names are the contract, README.md "Simulators"):
//! * `base` (fixed): the shoulder frame s, the base plate, sites `base_r1..base_r3` at r_i^s;
//! * `upper_arm` (frame e) on the ball joint `upper_arm_ball` at the spherical joint, sites
//!   `upper_arm_r1..r3` at r_i^e (Sec. III-B), tied to the shoulder legs `shoulder_1..shoulder_3`
//!   ([`super::leg::Leg`], from r_i^s);
//! * `forearm` (DH frame 1) on the hinge `elbow` (value DH θ_1 = θ_elbow + 180°), driven by the
//!   legs `elbow_l1`, `elbow_l2` from the upper arm (r_1^e, r_2^e) to the forearm sites
//!   `forearm_l1`, `forearm_l2` (r_1^f, r_2^f; Sec. III-C);
//! * `wrist_link` (DH frame 2) on the hinge `wrist_servo` (θ_2, the forearm servo);
//! * `hand` (DH frame 3) on the hinge `wrist` (value DH θ_3 = θ_wrist − 90°), driven by the leg
//!   `wrist_l3` from the wrist link (r_3^f) to the hand site `hand_l3` (r_3^h; Sec. III-D), and
//!   the site `tool` at g_T;
//! * actuators: position actuators `shoulder_1..shoulder_3`, `elbow_l1`, `elbow_l2`, `wrist_l3`
//!   on the legs' slides (control = length in m) and `wrist_servo` on its hinge (rad).
//!
//! **The drives' planes.** A drive's points are 2-D, in the plane normal to its joint axis
//! ([`actuated_arm::revolute`]): the elbow's in the pre-joint frame of DH link 1 (y up the upper
//! arm: r_1^e = (31.75, 270) is 270 mm above the elbow), the wrist's in that of DH link 3 turned
//! by π (y along the forearm towards the wrist: r_3^f = (31.75, −200) is 200 mm before it). The
//! moving point turns with the joint's design angle, so every drive's length is the crate's
//! `|R(θ) m − f|` whatever the in-plane reference; the placement only decides how it looks.
//!
//! The default configuration: shoulder R = Rz([`SHOULDER_TWIST`]) (R = I is a twist
//! singularity), elbow and wrist at the middle of their allowed
//! intervals, servo at the middle of its range. Gravity along +z of s (the straight arm hangs
//! along e's z); the base is turned by π about x under a z-up world, as for Korayem.
//!
//! Only this file calls `actuated_arm` (see [`SuhArm`]).

use actuated_arm::Design;
use actuated_arm::arm::{ActuatorInputs, Arm, JointAngles, joint_distance};
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3};
use serde_json::{Value, json};
use workspace_sweep::figure::DesignFile;

use super::leg::Leg;
use super::xml::Element;
use super::{Export, GRAVITY, arr, capsule, cylinder_inertial, design_or, header, quat, site};

/// Metres per millimetre: the model is in metres.
pub const M_PER_MM: f64 = 1e-3;
/// Seed of the static poses.
pub const STATIC_SEED: u64 = 14;
/// Seed of the commanded poses.
pub const DYNAMIC_SEED: u64 = 1014;
/// The default configuration's shoulder twist ψ (rad, ZYX about z). At R = I the three legs lie
/// in radial planes and their moment axes are coplanar: a twist singularity (the lengths of a
/// small twist have no real assembly nearby), so the model rests twisted instead.
pub const SHOULDER_TWIST: f64 = 0.6;
/// The sampled shoulder rotations: ZYX angles ψ in `SHOULDER_TWIST ± SHOULDER_SPREAD[0]`, θ and φ
/// within `± SHOULDER_SPREAD[1]` (rad); draws out of stroke are skipped.
pub const SHOULDER_SPREAD: [f64; 2] = [0.3, 0.4];

/// Steps of the direct kinematics' tracker along the commanded ramp.
pub const TRACK_STEPS: usize = 200;

/// Timestep (s) and integrator as for Lenarčič's model (implicitfast).
pub const TIMESTEP: f64 = 0.0005;
/// Position gain of the linear actuators (N/m).
pub const ACTUATOR_KP: f64 = 2.0e6;
/// Velocity gain of the linear actuators (N s/m).
pub const ACTUATOR_KV: f64 = 2.0e4;
/// The linear actuators' armature (kg): the lead screw's reflected inertia.
pub const ARMATURE: f64 = 5.0;
/// Position gain of the servo (N m/rad).
pub const SERVO_KP: f64 = 1.0e3;
/// Velocity gain of the servo (N m s/rad).
pub const SERVO_KV: f64 = 20.0;
/// The servo's armature (kg m²).
pub const SERVO_ARMATURE: f64 = 0.1;
/// `solref` and `solimp` of the loop closures (as Lenarčič's).
pub const SOLREF: [f64; 2] = super::lenarcic::SOLREF;
/// `solimp` of the loop closures.
pub const SOLIMP: [f64; 5] = super::lenarcic::SOLIMP;
/// Density of every part (kg/m³).
pub const DENSITY: f64 = 1000.0;

/// The arm and what the model needs of it: the only place this module meets `actuated_arm`.
pub struct SuhArm {
    arm: Arm,
}

/// One configuration: the chain's joints with the design angles of elbow and wrist.
#[derive(Debug, Clone, Copy)]
pub struct Config {
    /// The serial chain's joints (shoulder rotation, DH θ_1, θ_2, θ_3).
    pub joints: JointAngles,
    /// The elbow's design angle (rad).
    pub elbow: f64,
    /// The wrist's design angle (rad).
    pub wrist: f64,
}

/// The frames the model places bodies at, in s (metres): e, 1, 2, 3, T, and the drives'
/// pre-joint planes of links 1 and 3.
/// Attachment points in s (m): the shoulder's base points, its platform points, and the
/// (fixed, moving) ends of L1, L2 and L3.
type Points = ([Vector3<f64>; 3], [Vector3<f64>; 3], [[Vector3<f64>; 2]; 3]);

struct Placed {
    e: Isometry3<f64>,
    f1: Isometry3<f64>,
    f2: Isometry3<f64>,
    f3: Isometry3<f64>,
    tool: Isometry3<f64>,
    elbow_plane: Isometry3<f64>,
    wrist_plane: Isometry3<f64>,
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
    /// The arm of a design (default: the paper's).
    pub fn new(design: &Design) -> Result<Self, String> {
        Ok(Self { arm: Arm::new(design).map_err(|e| e.to_string())? })
    }

    fn design(&self) -> &Design {
        &self.arm.design()
    }

    /// The configuration of given design angles and shoulder rotation.
    pub fn config(&self, shoulder: Rotation3<f64>, elbow: f64, servo: f64, wrist: f64) -> Config {
        let joints = JointAngles {
            shoulder,
            theta1: self.arm.theta1_of_elbow(elbow),
            theta2: servo,
            theta3: self.arm.theta3_of_wrist(wrist),
        };
        Config { joints, elbow, wrist }
    }

    /// The default configuration (see the module doc).
    pub fn neutral(&self) -> Config {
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
    pub fn actuators(&self, c: &Config) -> Result<([f64; 6], f64), String> {
        let x: ActuatorInputs = self.arm.actuators_of(&c.joints).map_err(|e| e.to_string())?;
        let [l1, l2] = self.arm.elbow().lengths(c.elbow).map_err(|e| e.to_string())?;
        let l3 = self.arm.wrist().length(c.wrist).map_err(|e| e.to_string())?;
        let s = x.shoulder_mm;
        Ok(([s[0], s[1], s[2], l1, l2, l3].map(|v| v * M_PER_MM), x.theta2))
    }

    /// The configuration our direct kinematics reaches when the actuators move from the default
    /// configuration's values to these on a straight line (the commanded ramp of the dynamic
    /// check), followed in [`TRACK_STEPS`] steps, each taking the assembly of the complete direct
    /// kinematics (`Arm::forward_all`) nearest the previous step (`arm::joint_distance`). The shoulder has several
    /// assemblies close together (two within the sampled box at some poses), so the assembly is
    /// the one connected to the start, as in a simulation.
    pub fn forward(&self, lengths_m: &[f64; 6], servo: f64) -> Result<Config, String> {
        let n = self.neutral();
        let (start, servo0) = self.actuators(&n)?;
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
            let all = self.arm.forward_all(&x).map_err(|e| format!("tracking step {k}: {e}"))?;
            prev = all
                .iter()
                .map(|p| p.joints)
                .min_by(|a, b| joint_distance(a, &prev).total_cmp(&joint_distance(b, &prev)))
                .ok_or_else(|| format!("tracking step {k}: no assembly"))?;
        }
        let elbow = prev.theta1 - self.arm.theta1_of_elbow(0.0);
        let wrist = prev.theta3 - self.arm.theta3_of_wrist(0.0);
        Ok(Config { joints: prev, elbow, wrist })
    }

    fn placed(&self, c: &Config) -> Placed {
        let f = self.arm.chain().frames(&c.joints);
        let links = self.arm.chain().links();
        // The pre-joint frame of a modified-DH link: its frame at θ = 0 without the Tz(d).
        let plane = |q: JointAngles, k: usize, frame: usize| {
            metres(&(self.arm.chain().frames(&q)[frame] * Translation3::new(0.0, 0.0, -links[k].params.d)))
        };
        let q1 = JointAngles { theta1: 0.0, ..c.joints };
        let q3 = JointAngles { theta3: 0.0, ..c.joints };
        let half_turn = Isometry3::rotation(Vector3::z() * core::f64::consts::PI);
        Placed {
            e: metres(&f[0]),
            f1: metres(&f[2]),
            f2: metres(&f[3]),
            f3: metres(&f[4]),
            tool: metres(&f[5]),
            elbow_plane: plane(q1, 0, 2),
            wrist_plane: plane(q3, 2, 4) * half_turn,
        }
    }

    /// Every attachment point in s (m): shoulder base and platform points, L1, L2 (fixed,
    /// moving), L3 (fixed, moving).
    fn points(&self, c: &Config) -> Points {
        let d = self.design();
        let p = self.placed(c);
        let base = d.shoulder.base_mm.map(|b| b * M_PER_MM);
        let plat =
            d.shoulder.platform_mm.map(|r| p.e * nalgebra::Point3::from(r * M_PER_MM)).map(|q| q.coords);
        let drive = |plane: &Isometry3<f64>, angle: f64, dd: &actuated_arm::design::DriveDesign| {
            [in_plane(plane, 0.0, &dd.fixed_mm), in_plane(plane, angle, &dd.moving_mm)]
        };
        let drives = [
            drive(&p.elbow_plane, c.elbow, &d.elbow.l1),
            drive(&p.elbow_plane, c.elbow, &d.elbow.l2),
            drive(&p.wrist_plane, c.wrist, &d.wrist.l3),
        ];
        (base, plat, drives)
    }

    /// Pose `index` of stream `seed`: a random shoulder rotation (ZYX angles in the box of
    /// [`SHOULDER_SPREAD`]), elbow and wrist in their allowed hulls, servo in range; the
    /// first of up to 64 draws whose actuators are all in stroke.
    pub fn random(&self, seed: u64, index: u64) -> Result<Config, String> {
        let mut g = kin_core::so3::SplitMix64::for_index(seed, index);
        let mut u = |r: [f64; 2]| r[0] + (r[1] - r[0]) * g.next_f64();
        for _ in 0..64 {
            let [a, b] = SHOULDER_SPREAD;
            let r =
                kin_core::rotation::zyx(u([SHOULDER_TWIST - a, SHOULDER_TWIST + a]), u([-b, b]), u([-b, b]));
            let c = self.config(
                r,
                u(self.arm.elbow().allowed_hull()),
                u(self.arm.servo_range()),
                u(self.arm.wrist().allowed_hull()),
            );
            if self.actuators(&c).is_ok() {
                return Ok(c);
            }
        }
        Err(format!("no pose in stroke found for index {index}"))
    }
}

struct Built {
    root: Element,
    legs: Vec<(Leg, String)>,
}

fn legs_at(s: &SuhArm, n: &Config) -> Vec<(Leg, String)> {
    let d = s.design();
    let (base, plat, drives) = s.points(n);
    let p = s.placed(n);
    let r = 0.5 * d.bodies.actuator_diameter_mm * M_PER_MM;
    let stroke_range =
        |st: actuated_arm::design::Stroke| (st.min_mm * M_PER_MM * 0.95, st.max_mm * M_PER_MM * 1.05);
    let part = |st: actuated_arm::design::Stroke| 0.98 * st.min_mm * M_PER_MM;
    let mut out = Vec::new();
    for i in 0..3 {
        out.push((
            Leg {
                name: format!("shoulder_{}", i + 1),
                anchor: base[i],
                neutral: plat[i] - base[i],
                range: stroke_range(d.shoulder.stroke),
                part_length: part(d.shoulder.stroke),
                radius: r,
                density: DENSITY,
                armature: ARMATURE,
            },
            format!("upper_arm_r{}", i + 1),
        ));
    }
    // Elbow and wrist legs hang on moving bodies: anchor and neutral vector in that body's frame.
    let specs = [
        ("elbow_l1", p.e, drives[0], d.elbow.l1.stroke, "forearm_l1"),
        ("elbow_l2", p.e, drives[1], d.elbow.l2.stroke, "forearm_l2"),
        ("wrist_l3", p.f2, drives[2], d.wrist.l3.stroke, "hand_l3"),
    ];
    for (name, frame, [fixed, moving], stroke, tip) in specs {
        let inv = frame.inverse();
        let a = inv * nalgebra::Point3::from(fixed);
        let b = inv * nalgebra::Point3::from(moving);
        out.push((
            Leg {
                name: name.into(),
                anchor: a.coords,
                neutral: b - a,
                range: stroke_range(stroke),
                part_length: part(stroke),
                radius: r,
                density: DENSITY,
                armature: ARMATURE,
            },
            tip.into(),
        ));
    }
    out
}

fn body_at(name: &str, parent: &Isometry3<f64>, child: &Isometry3<f64>) -> Element {
    let rel = parent.inverse() * child;
    Element::new("body")
        .attr("name", name)
        .nums("pos", &arr(&rel.translation.vector))
        .nums("quat", &quat(&rel.rotation.to_rotation_matrix()))
}

fn local(frame: &Isometry3<f64>, p: &Vector3<f64>) -> [f64; 3] {
    arr(&(frame.inverse() * nalgebra::Point3::from(*p)).coords)
}

fn link_inertial(a: [f64; 3], b: [f64; 3], radius: f64) -> Element {
    // A uniform rod from a to b, as a cylinder along that segment (inertia in a frame aligned
    // with it, written with `quat`).
    let (va, vb) = (Vector3::from(a), Vector3::from(b));
    let len = (vb - va).norm().max(radius);
    let rot = super::z_to(&(vb - va)).unwrap_or_else(|_| Rotation3::identity());
    let mid = (va + vb) * 0.5;
    let (inertial, _) = cylinder_inertial(DENSITY, radius, len, arr(&mid));
    inertial.nums("quat", &quat(&rot))
}

fn build(s: &SuhArm) -> Result<Built, String> {
    let n = s.neutral();
    s.actuators(&n)?;
    let p = s.placed(&n);
    let d = s.design();
    let (base_pts, _, drives) = s.points(&n);
    let legs = legs_at(s, &n);
    let bones = 0.02;
    let (e_to_1, one_to_2) =
        ((p.e.inverse() * p.f1).translation.vector, (p.f1.inverse() * p.f2).translation.vector);
    // hand: from the wrist to the tool point
    let hand_end = (p.f3.inverse() * p.tool).translation.vector;
    let hand = body_at("hand", &p.f2, &p.f3)
        .child(link_inertial([0.0; 3], arr(&hand_end), 0.5 * bones))
        .child(
            Element::new("joint")
                .attr("name", "wrist")
                .attr("type", "hinge")
                .attr("axis", "0 0 1")
                .num("ref", n.joints.theta3)
                .nums("range", &s.arm.wrist().range.map(|w| s.arm.theta3_of_wrist(w))),
        )
        .child(capsule("hand", [0.0; 3], arr(&hand_end), 0.5 * bones, "0.85 0.7 0.6 1"))
        .child(site("tool", arr(&hand_end), 0.01))
        .child(site("hand_l3", local(&p.f3, &drives[2][1]), 0.005));
    let mut wrist_link = body_at("wrist_link", &p.f1, &p.f2)
        .child(link_inertial([0.0; 3], [0.0, 0.0, -0.05], 0.5 * bones))
        .child(
            Element::new("joint")
                .attr("name", "wrist_servo")
                .attr("type", "hinge")
                .attr("axis", "0 0 1")
                .num("ref", n.joints.theta2)
                .nums("range", &s.arm.servo_range())
                .num("armature", SERVO_ARMATURE),
        )
        .child(capsule("wrist_link", [0.0, 0.0, -0.05], [0.0; 3], 0.6 * bones, "0.7 0.7 0.75 1"));
    let mut forearm = body_at("forearm", &p.e, &p.f1)
        .child(link_inertial([0.0; 3], arr(&one_to_2), bones))
        .child(
            Element::new("joint")
                .attr("name", "elbow")
                .attr("type", "hinge")
                .attr("axis", "0 0 1")
                .num("ref", n.joints.theta1)
                .nums(
                    "range",
                    &[
                        s.arm.theta1_of_elbow(s.arm.elbow().range[0]),
                        s.arm.theta1_of_elbow(s.arm.elbow().range[1]),
                    ],
                ),
        )
        .child(capsule("forearm", [0.0; 3], arr(&one_to_2), bones, "0.85 0.7 0.6 1"))
        .child(site("forearm_l1", local(&p.f1, &drives[0][1]), 0.005))
        .child(site("forearm_l2", local(&p.f1, &drives[1][1]), 0.005));
    let mut upper = body_at("upper_arm", &Isometry3::identity(), &p.e)
        .child(link_inertial([0.0; 3], arr(&e_to_1), bones))
        .child(Element::new("joint").attr("name", "upper_arm_ball").attr("type", "ball"))
        .child(capsule("upper_arm", [0.0; 3], arr(&e_to_1), bones, "0.85 0.7 0.6 1"));
    for (i, r) in d.shoulder.platform_mm.iter().enumerate() {
        upper.push(site(&format!("upper_arm_r{}", i + 1), arr(&(r * M_PER_MM)), 0.005));
    }
    for (leg, _) in &legs[5..] {
        wrist_link.push(leg.body()?);
    }
    wrist_link.push(hand);
    forearm.push(wrist_link);
    for (leg, _) in &legs[3..5] {
        upper.push(leg.body()?);
    }
    upper.push(forearm);
    let world = Isometry3::rotation(Vector3::x() * core::f64::consts::PI);
    let mut base = Element::new("body")
        .attr("name", "base")
        .nums("quat", &quat(&world.rotation.to_rotation_matrix()))
        .child(
            Element::new("geom")
                .attr("name", "base_plate")
                .attr("type", "cylinder")
                .nums("pos", &[0.0, 0.0, base_pts[0].z])
                .nums(
                    "size",
                    &[d.bodies.base_radius_mm * M_PER_MM, 0.5 * d.bodies.plate_thickness_mm * M_PER_MM],
                )
                .attr("rgba", "0.5 0.5 0.5 1"),
        )
        .child(
            Element::new("geom")
                .attr("name", "ball")
                .attr("type", "sphere")
                .num("size", 0.5 * d.bodies.ball_diameter_mm * M_PER_MM)
                .attr("rgba", "0.4 0.4 0.45 1"),
        );
    for (i, b) in base_pts.iter().enumerate() {
        base.push(site(&format!("base_r{}", i + 1), arr(b), 0.005));
    }
    for (leg, _) in &legs[..3] {
        base.push(leg.body()?);
    }
    base.push(upper);
    let g = world.rotation * Vector3::new(0.0, 0.0, GRAVITY);
    let option = Element::new("option")
        .num("timestep", TIMESTEP)
        .nums("gravity", &arr(&g))
        .attr("integrator", "implicitfast")
        .attr("solver", "Newton")
        .attr("iterations", "100")
        .num("tolerance", 1e-12);
    let mut root = header(
        "suh_closed_loop_arm",
        "Suh, Deacon, Keller: the closed-loop anthropomorphic arm, generated by `cargo xtask mjcf suh`. \
         Metres (the paper's mm / 1000); linear actuators take lengths, the servo an angle.",
        option,
        vec![Element::new("equality").nums("solref", &SOLREF).nums("solimp", &SOLIMP)],
    );
    root.push(Element::new("worldbody").child(Element::new("light").attr("pos", "0 0 1.5")).child(base));
    root.push(Element::new("equality").children(legs.iter().map(|(l, tip)| l.closure(tip))));
    let mut act = Element::new("actuator");
    for (leg, _) in &legs {
        let (lo, hi) = leg.range;
        // The control range is the stroke itself (the joint range is 5 % wider).
        let ctrl = [lo / 0.95, hi / 1.05];
        act.push(
            Element::new("position")
                .attr("name", &leg.name)
                .attr("joint", leg.slide())
                .num("kp", ACTUATOR_KP)
                .num("kv", ACTUATOR_KV)
                .nums("ctrlrange", &ctrl),
        );
    }
    act.push(
        Element::new("position")
            .attr("name", "wrist_servo")
            .attr("joint", "wrist_servo")
            .num("kp", SERVO_KP)
            .num("kv", SERVO_KV)
            .nums("ctrlrange", &s.arm.servo_range()),
    );
    root.push(act);
    Ok(Built { root, legs })
}

/// The MJCF model of the arm.
pub fn model(s: &SuhArm) -> Result<Element, String> {
    Ok(build(s)?.root)
}

/// Every joint value of a configuration, by name, and the bodies' orientations in s.
fn pose_values(s: &SuhArm, legs: &[(Leg, String)], c: &Config) -> Result<(Value, Value), String> {
    let p = s.placed(c);
    let n = s.placed(&s.neutral());
    let (base, plat, drives) = s.points(c);
    let mut q = serde_json::Map::new();
    q.insert(
        "upper_arm_ball".into(),
        json!(quat(&(n.e.rotation.to_rotation_matrix().inverse() * p.e.rotation.to_rotation_matrix()))),
    );
    q.insert("elbow".into(), json!([c.joints.theta1]));
    q.insert("wrist_servo".into(), json!([c.joints.theta2]));
    q.insert("wrist".into(), json!([c.joints.theta3]));
    let in_frame = |f: &Isometry3<f64>, v: Vector3<f64>| f.rotation.inverse() * v;
    let vectors = [
        plat[0] - base[0],
        plat[1] - base[1],
        plat[2] - base[2],
        in_frame(&p.e, drives[0][1] - drives[0][0]),
        in_frame(&p.e, drives[1][1] - drives[1][0]),
        in_frame(&p.f2, drives[2][1] - drives[2][0]),
    ];
    for ((leg, _), v) in legs.iter().zip(vectors) {
        let (ball, len) = leg.qpos(&v)?;
        q.insert(leg.ball(), json!(ball));
        q.insert(leg.slide(), json!([len]));
    }
    let rot = |t: &Isometry3<f64>| quat(&t.rotation.to_rotation_matrix());
    let bodies = json!({ "upper_arm": rot(&p.e), "forearm": rot(&p.f1), "wrist_link": rot(&p.f2), "hand": rot(&p.f3) });
    Ok((Value::Object(q), bodies))
}

fn ctrl(lengths: &[f64; 6], servo: f64) -> Value {
    let names = ["shoulder_1", "shoulder_2", "shoulder_3", "elbow_l1", "elbow_l2", "wrist_l3"];
    let mut m = serde_json::Map::new();
    for (n, l) in names.iter().zip(lengths) {
        m.insert((*n).into(), json!(l));
    }
    m.insert("wrist_servo".into(), json!(servo));
    Value::Object(m)
}

/// `cargo xtask mjcf suh`: the model, `poses` static poses and `poses / 5` commanded ones.
pub fn export(design: Option<&DesignFile>, poses: usize) -> Result<Export, String> {
    let d: Design = design_or(design, Design::default())?;
    let s = SuhArm::new(&d)?;
    let built = build(&s)?;
    let mjcf = built.root.to_document();
    if poses == 0 {
        return Ok(Export { mjcf, reference: None });
    }
    let mut statics = Vec::with_capacity(poses);
    for i in 0..poses as u64 {
        let c = s.random(STATIC_SEED, i)?;
        let (lengths, servo) = s.actuators(&c)?;
        let (qpos, bodies) = pose_values(&s, &built.legs, &c)?;
        statics.push(json!({ "ctrl": ctrl(&lengths, servo), "bodies": bodies, "qpos": qpos }));
    }
    let mut dynamics = Vec::new();
    for i in 0..super::commanded(poses) as u64 {
        let c = s.random(DYNAMIC_SEED, i)?;
        let (lengths, servo) = s.actuators(&c)?;
        let tracked = s.forward(&lengths, servo)?;
        let (_, bodies) = pose_values(&s, &built.legs, &tracked)?;
        dynamics.push(json!({ "ctrl": ctrl(&lengths, servo), "bodies": bodies }));
    }
    let closures: Vec<[String; 2]> = built.legs.iter().map(|(l, tip)| [l.tip(), tip.clone()]).collect();
    let reference = json!({
        "model": "suh",
        "frame_body": "base",
        "closures": closures,
        "static": statics,
        "dynamic": dynamics,
    });
    Ok(Export { mjcf, reference: Some(reference) })
}
