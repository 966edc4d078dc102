//! Suh, Deacon and Keller's closed-loop arm as MuJoCo MJCF ([`export`], [`model`]), in metres
//! (the paper's millimetres / 1000), and its spanning tree as URDF ([`urdf`]), from the general
//! pieces of `workspace_sweep::export`.
//!
//! **Structure** (names are the contract, README.md "Simulators"):
//! * `base` (fixed): the shoulder frame s, the base plate, sites `base_r1..base_r3` at r_i^s;
//! * `upper_arm` (frame e) on the ball joint `upper_arm_ball` at the spherical joint, sites
//!   `upper_arm_r1..r3` at r_i^e (Sec. III-B), tied to the shoulder legs `shoulder_1..shoulder_3`
//!   ([`Leg`], from r_i^s);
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
//! ([`crate::revolute`]): the elbow's in the pre-joint frame of DH link 1 (y up the upper
//! arm: r_1^e = (31.75, 270) is 270 mm above the elbow), the wrist's in that of DH link 3 turned
//! by π (y along the forearm towards the wrist: r_3^f = (31.75, −200) is 200 mm before it). The
//! moving point turns with the joint's design angle, so every drive's length is the crate's
//! `|R(θ) m − f|` whatever the in-plane reference; the placement only decides how it looks.
//!
//! The default configuration: shoulder R = Rz([`SHOULDER_TWIST`]) (R = I is a twist
//! singularity), elbow and wrist at the middle of their allowed
//! intervals, servo at the middle of its range; it is the keyframe `home`. The keyframes
//! `elbow_min`, `elbow_max`, `wrist_min`, `wrist_max` move one joint to [`KEY_INSET`] inside an
//! end of its allowed interval (Sec. III-C, III-D), the others at `home` (a keyframe a user's
//! design cannot reach in stroke is left out, named in a comment). Gravity along +z of s (the straight arm hangs
//! along e's z); the base is turned by π about x under a z-up world, as for Korayem.
//!
//! The arm's geometry comes from the crate's public API only (`geometry::SuhArm`).
//!
//! ```
//! let e = actuated_arm::mjcf::export(&actuated_arm::Design::default(), 5).unwrap();
//! assert!(e.mjcf.contains("<joint name=\"upper_arm_ball\" type=\"ball\"/>"));
//! assert_eq!(e.reference.unwrap()["dynamic"].as_array().unwrap().len(), 1);
//! ```

use nalgebra::{Isometry3, Rotation3, Vector3};
use serde_json::{Value, json};
use workspace_sweep::export::leg::Leg;
use workspace_sweep::export::mjcf::{
    self as scene, Key, arr, body_at, capsule, closed_loop_option, cylinder_inertial, header, hinge,
    position, quat, site,
};
use workspace_sweep::export::xml::Element;
use workspace_sweep::export::{Export, ExportError, GRAVITY, Source, check_poses, commanded};

use crate::Design;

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
/// `solref` of the loop closures (as Lenarčič's model): [`scene::CLOSURE_SOLREF`].
pub const SOLREF: [f64; 2] = scene::CLOSURE_SOLREF;
/// `solimp` of the loop closures (as Lenarčič's model): [`scene::CLOSURE_SOLIMP`].
pub const SOLIMP: [f64; 5] = scene::CLOSURE_SOLIMP;
/// The slides' joint range: the stroke times these factors (a limit engaging in simulation
/// would fight the actuator); the control range is the stroke.
pub const STROKE_SLACK: (f64, f64) = (0.95, 1.05);
/// Density of every part (kg/m³).
pub const DENSITY: f64 = 1000.0;
/// The keyframes' elbow and wrist angles lie this fraction of the allowed interval inside its
/// ends (an end may be a stroke limit, which rounding must not cross).
pub const KEY_INSET: f64 = 0.02;

mod geometry;
use geometry::{Config, SuhArm, in_frame};

struct Built {
    root: Element,
    legs: Vec<(Leg, String)>,
}

fn legs_at(s: &SuhArm, n: &Config) -> Result<Vec<(Leg, String)>, ExportError> {
    let d = s.design();
    let (base, plat, drives) = s.points(n).map_err(ExportError::at_pose("neutral"))?;
    let p = s.placed(n).map_err(ExportError::at_pose("neutral"))?;
    let r = 0.5 * d.bodies.actuator_diameter_mm * M_PER_MM;
    let stroke_range = |st: crate::design::Stroke| (st.min_mm * M_PER_MM * 0.95, st.max_mm * M_PER_MM * 1.05);
    let part = |st: crate::design::Stroke| 0.98 * st.min_mm * M_PER_MM;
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
    Ok(out)
}

fn local(frame: &Isometry3<f64>, p: &Vector3<f64>) -> [f64; 3] {
    arr(&(frame.inverse() * nalgebra::Point3::from(*p)).coords)
}

/// A uniform rod from `a` to `b` (body coordinates) as the body's inertia: a cylinder along
/// that segment, its axes turned onto it with `quat`.
fn link_inertial(a: [f64; 3], b: [f64; 3], radius: f64) -> Element {
    let (va, vb) = (Vector3::from(a), Vector3::from(b));
    let len = (vb - va).norm().max(radius);
    let rot = scene::z_to(&(vb - va)).unwrap_or_else(|_| Rotation3::identity());
    let mid = (va + vb) * 0.5;
    let (inertial, _) = cylinder_inertial(DENSITY, radius, len, arr(&mid));
    inertial.nums("quat", &quat(&rot))
}

/// The bone radius (m) of upper arm and forearm; the wrist link and hand are half of it.
pub const BONE_RADIUS: f64 = 0.02;
/// Length (m) drawn of the wrist link behind the wrist.
const WRIST_LINK_M: f64 = 0.05;
const SKIN: &str = "0.85 0.7 0.6 1";

/// The forearm with the servo's wrist link, the wrist drive and the hand (DH frames 1-3).
fn forearm(s: &SuhArm, n: &Config, legs: &[(Leg, String)]) -> Result<Element, ExportError> {
    let at_neutral = ExportError::at_pose::<crate::ArmError>;
    let (p, (_, _, drives)) =
        (s.placed(n).map_err(at_neutral("neutral"))?, s.points(n).map_err(at_neutral("neutral"))?);
    let (one_to_2, hand_end) =
        ((p.f1.inverse() * p.f2).translation.vector, (p.f3.inverse() * p.tool).translation.vector);
    let b = BONE_RADIUS;
    let [w0, w1] = s.arm.wrist().range();
    let wrist_range = [
        s.arm.theta3_of_wrist(w0).map_err(ExportError::design)?,
        s.arm.theta3_of_wrist(w1).map_err(ExportError::design)?,
    ];
    let hand = body_at("hand", &p.f2, &p.f3)
        .child(link_inertial([0.0; 3], arr(&hand_end), 0.5 * b))
        .child(hinge("wrist", n.joints.theta3, wrist_range))
        .child(capsule("hand", [0.0; 3], arr(&hand_end), 0.5 * b, SKIN))
        .child(site("tool", arr(&hand_end), 0.01))
        .child(site("hand_l3", local(&p.f3, &drives[2][1]), 0.005));
    let mut wrist_link = body_at("wrist_link", &p.f1, &p.f2)
        .child(link_inertial([0.0; 3], [0.0, 0.0, -WRIST_LINK_M], 0.5 * b))
        .child(hinge("wrist_servo", n.joints.theta2, s.arm.servo_range()).num("armature", SERVO_ARMATURE))
        .child(capsule("wrist_link", [0.0, 0.0, -WRIST_LINK_M], [0.0; 3], 0.6 * b, "0.7 0.7 0.75 1"));
    for (leg, _) in &legs[5..] {
        wrist_link.push(leg.body()?);
    }
    wrist_link.push(hand);
    let [e0, e1] = s.arm.elbow().range();
    let elbow_range = [
        s.arm.theta1_of_elbow(e0).map_err(ExportError::design)?,
        s.arm.theta1_of_elbow(e1).map_err(ExportError::design)?,
    ];
    Ok(body_at("forearm", &p.e, &p.f1)
        .child(link_inertial([0.0; 3], arr(&one_to_2), b))
        .child(hinge("elbow", n.joints.theta1, elbow_range))
        .child(capsule("forearm", [0.0; 3], arr(&one_to_2), b, SKIN))
        .child(site("forearm_l1", local(&p.f1, &drives[0][1]), 0.005))
        .child(site("forearm_l2", local(&p.f1, &drives[1][1]), 0.005))
        .child(wrist_link))
}

/// The upper arm on its ball, with the elbow drives and the forearm.
fn upper_arm(s: &SuhArm, n: &Config, legs: &[(Leg, String)]) -> Result<Element, ExportError> {
    let p = s.placed(n).map_err(ExportError::at_pose("neutral"))?;
    let e_to_1 = (p.e.inverse() * p.f1).translation.vector;
    let mut upper = body_at("upper_arm", &Isometry3::identity(), &p.e)
        .child(link_inertial([0.0; 3], arr(&e_to_1), BONE_RADIUS))
        .child(Element::new("joint").attr("name", "upper_arm_ball").attr("type", "ball"))
        .child(capsule("upper_arm", [0.0; 3], arr(&e_to_1), BONE_RADIUS, SKIN));
    for (i, r) in s.design().shoulder.platform_mm.iter().enumerate() {
        upper.push(site(&format!("upper_arm_r{}", i + 1), arr(&(r * M_PER_MM)), 0.005));
    }
    for (leg, _) in &legs[3..5] {
        upper.push(leg.body()?);
    }
    upper.push(forearm(s, n, legs)?);
    Ok(upper)
}

/// `world_T_s`: the shoulder frame turned by π about x, so that the world's z is up.
fn world_t_s() -> Isometry3<f64> {
    Isometry3::rotation(Vector3::x() * core::f64::consts::PI)
}

/// The fixed base: plate, ball, the sites r_i^s, the shoulder legs and the arm.
fn base(s: &SuhArm, n: &Config, legs: &[(Leg, String)]) -> Result<Element, ExportError> {
    let d = s.design();
    let (base_pts, _, _) = s.points(n).map_err(ExportError::at_pose("neutral"))?;
    let (r_plate, t_plate) = (d.bodies.base_radius_mm * M_PER_MM, d.bodies.plate_thickness_mm * M_PER_MM);
    let (_, plate_mass) = cylinder_inertial(DENSITY, r_plate, t_plate, [0.0; 3]);
    let mut base = Element::new("body")
        .attr("name", "base")
        .nums("quat", &quat(&world_t_s().rotation.to_rotation_matrix()))
        .child(scene::fixed_inertial(plate_mass, r_plate, [0.0, 0.0, base_pts[0].z]))
        .child(
            Element::new("geom")
                .attr("name", "base_plate")
                .attr("type", "cylinder")
                .nums("pos", &[0.0, 0.0, base_pts[0].z])
                .nums("size", &[r_plate, 0.5 * t_plate])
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
    base.push(upper_arm(s, n, legs)?);
    Ok(base)
}

fn build(s: &SuhArm) -> Result<Built, ExportError> {
    let n = s.neutral().map_err(ExportError::at_pose("neutral"))?;
    s.actuators(&n).map_err(ExportError::at_pose("neutral"))?;
    let legs = legs_at(s, &n)?;
    let g = world_t_s().rotation * Vector3::new(0.0, 0.0, GRAVITY);
    let mut root = header(
        "suh_closed_loop_arm",
        "Suh, Deacon, Keller: the closed-loop anthropomorphic arm, generated by `cargo xtask mjcf suh`. \
         Metres (the paper's mm / 1000); linear actuators take lengths, the servo an angle.",
        closed_loop_option(TIMESTEP, &g),
        vec![Element::new("equality").nums("solref", &SOLREF).nums("solimp", &SOLIMP)],
    );
    // The arm hangs from the shoulder (the world origin): the floor lies 5 cm below its reach,
    // the sum of its links' lengths at the default configuration.
    let p = s.placed(&n).map_err(ExportError::at_pose("neutral"))?;
    let reach = [(p.e, p.f1), (p.f1, p.f2), (p.f2, p.f3), (p.f3, p.tool)]
        .iter()
        .map(|(a, b)| (b.translation.vector - a.translation.vector).norm())
        .sum::<f64>();
    root.push(Element::new("statistic").num("extent", reach).nums("center", &[0.0, 0.0, -0.5 * reach]));
    root.push(scene::visual());
    root.push(Element::new("asset").children(scene::floor_assets()));
    root.push(
        Element::new("worldbody")
            .children(scene::floor_and_lights(-(reach + 0.05), 1.5))
            .child(scene::mount(base(s, &n, &legs)?)),
    );
    root.push(Element::new("equality").children(legs.iter().map(|(l, tip)| l.closure(tip))));
    // The control range is the stroke itself (the joint range is 5 % wider).
    let mut act = Element::new("actuator").children(legs.iter().map(|(leg, _)| {
        let (lo, hi) = leg.range;
        position(
            &leg.name,
            &leg.slide(),
            ACTUATOR_KP,
            ACTUATOR_KV,
            [lo / STROKE_SLACK.0, hi / STROKE_SLACK.1],
        )
    }));
    act.push(position("wrist_servo", "wrist_servo", SERVO_KP, SERVO_KV, s.arm.servo_range()));
    root.push(act);
    let (mut keys, mut skipped) = (Vec::new(), Vec::new());
    for (name, c) in key_configs(s).map_err(ExportError::at_pose("keyframes"))? {
        let key = || -> Result<Key, Source> {
            let (lengths, servo) = s.actuators(&c)?;
            let (qpos, _) = pose_values(s, &legs, &c)?;
            let mut ctrl = lengths.to_vec();
            ctrl.push(servo);
            Ok(Key::from_json(&name, &qpos, ctrl)?)
        };
        match key() {
            Ok(k) => keys.push(k),
            // A user's design may not reach one of the paper's poses in stroke: that keyframe
            // is left out and named in a comment (`home` is the default configuration, checked
            // in stroke above).
            Err(e) if name != "home" => skipped.push(format!("{name} ({e})")),
            Err(source) => return Err(ExportError::Pose { pose: "keyframe home".into(), source }),
        }
    }
    let mut keyframe = scene::keyframes(&root, &keys)?;
    if !skipped.is_empty() {
        keyframe = keyframe.comment(&format!("left out for this design: {}", skipped.join("; ")));
    }
    root.push(keyframe);
    Ok(Built { root, legs })
}

/// The keyframes' configurations (see the module doc).
fn key_configs(s: &SuhArm) -> crate::Result<Vec<(String, Config)>> {
    let n = s.neutral()?;
    let shoulder = n.joints.shoulder;
    let inset = |r: [f64; 2]| {
        let w = KEY_INSET * (r[1] - r[0]);
        [r[0] + w, r[1] - w]
    };
    let [e0, e1] = inset(s.arm.elbow().allowed_hull());
    let [w0, w1] = inset(s.arm.wrist().allowed_hull());
    let servo = n.joints.theta2;
    Ok(vec![
        ("home".into(), n),
        ("elbow_min".into(), s.config(shoulder, e0, servo, n.wrist)?),
        ("elbow_max".into(), s.config(shoulder, e1, servo, n.wrist)?),
        ("wrist_min".into(), s.config(shoulder, n.elbow, servo, w0)?),
        ("wrist_max".into(), s.config(shoulder, n.elbow, servo, w1)?),
    ])
}

/// The MJCF model alone, as an element tree.
pub fn model(design: &Design) -> Result<Element, ExportError> {
    Ok(build(&SuhArm::new(design)?)?.root)
}

/// The URDF of the model's spanning tree, the cut joints as `loop_closure` elements
/// (`workspace_sweep::export::urdf::urdf_of` of [`model`]).
pub fn urdf(design: &Design) -> Result<String, ExportError> {
    workspace_sweep::export::urdf::urdf_of(&model(design)?)
}

/// Every joint value of a configuration, by name, and the bodies' orientations in s.
fn pose_values(s: &SuhArm, legs: &[(Leg, String)], c: &Config) -> Result<(Value, Value), Source> {
    let p = s.placed(c)?;
    let n = s.placed(&s.neutral()?)?;
    let (base, plat, drives) = s.points(c)?;
    let mut q = serde_json::Map::new();
    q.insert(
        "upper_arm_ball".into(),
        json!(quat(&(n.e.rotation.to_rotation_matrix().inverse() * p.e.rotation.to_rotation_matrix()))),
    );
    q.insert("elbow".into(), json!([c.joints.theta1]));
    q.insert("wrist_servo".into(), json!([c.joints.theta2]));
    q.insert("wrist".into(), json!([c.joints.theta3]));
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

/// The model, `poses` static poses and `poses / 5` commanded ones (at least one).
///
/// Errors: `poses` above [`workspace_sweep::export::MAX_POSES`], a design that does not
/// build or whose default configuration is out of stroke, a pose the kinematics cannot solve,
/// a non-finite number in the output.
pub fn export(design: &Design, poses: usize) -> Result<Export, ExportError> {
    check_poses(poses)?;
    let s = SuhArm::new(design)?;
    let built = build(&s)?;
    let mjcf = built.root.to_document();
    if poses == 0 {
        return Export { mjcf, reference: None }.checked(NAME);
    }
    let pose_err = |label: &str| {
        let label = label.to_owned();
        move |source| ExportError::Pose { pose: label, source }
    };
    let mut statics = Vec::with_capacity(poses);
    for i in 0..poses as u64 {
        let label = format!("static {i}");
        let c = s.random(STATIC_SEED, i, &label)?;
        let (lengths, servo) = s.actuators(&c).map_err(ExportError::at_pose(&label))?;
        let (qpos, bodies) = pose_values(&s, &built.legs, &c).map_err(pose_err(&label))?;
        statics.push(json!({ "ctrl": ctrl(&lengths, servo), "bodies": bodies, "qpos": qpos }));
    }
    let mut dynamics = Vec::new();
    for i in 0..commanded(poses) as u64 {
        let label = format!("commanded {i}");
        let c = s.random(DYNAMIC_SEED, i, &label)?;
        let (lengths, servo) = s.actuators(&c).map_err(ExportError::at_pose(&label))?;
        let tracked = s.forward(&lengths, servo, &label)?;
        let (_, bodies) = pose_values(&s, &built.legs, &tracked).map_err(pose_err(&label))?;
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
    Export { mjcf, reference: Some(reference) }.checked(NAME)
}

/// The model's name in errors.
const NAME: &str = "actuated-arm";
