//! The pieces every MJCF model is built of: the header (compiler settings, solver options, the
//! default class without contacts), bodies placed relative to their parent, hinges, position
//! actuators, capsules, sites and uniform cylinder inertias, and what every model needs to start
//! right and to be seen: keyframes (`home`, inside every joint range, and the papers' poses), a
//! floor, lights, an explicit `<inertial>` on the fixed bodies (Pinocchio's MJCF parser wants
//! one on every body when inertias are not derived from the geometry; MuJoCo ignores a body
//! welded to the world), and the [`mount`] every model's base hangs from (Pinocchio 4.1's parser
//! takes the first body under `<worldbody>` as its root at the origin, dropping that body's
//! `pos`, `quat` and sites).
//!
//! A keyframe is written from joint values by name ([`Key`]) in MuJoCo's `qpos` order, which is
//! the document order of the joints under `<worldbody>` (a ball joint takes 4 numbers, a hinge or
//! slide 1), so a builder lists its poses by name and never counts positions.
//!
//! Rotations are MuJoCo quaternions `[w, x, y, z]` ([`quat`]); every length is the model's own
//! unit, every angle radians.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Rotation3, UnitQuaternion, Vector3};

use super::ExportError;
use super::xml::Element;

/// One keyframe: every joint's value by name (ball joints `[w, x, y, z]`) and the actuators'
/// controls in the order of `<actuator>` (empty: none written).
#[derive(Debug, Clone, PartialEq)]
pub struct Key {
    /// The keyframe's name (`home`, or the paper's pose).
    pub name: String,
    /// Joint values by joint name.
    pub qpos: BTreeMap<String, Vec<f64>>,
    /// Controls, one per actuator.
    pub ctrl: Vec<f64>,
}

impl Key {
    /// A keyframe from a JSON object of joint values (as the reference data holds them).
    pub fn from_json(name: &str, qpos: &serde_json::Value, ctrl: Vec<f64>) -> Result<Self, ExportError> {
        let qpos = serde_json::from_value(qpos.clone())
            .map_err(|source| ExportError::Json { what: format!("keyframe {name}"), source })?;
        Ok(Self { name: name.into(), qpos, ctrl })
    }
}

/// The joints under `worldbody` in document order (MuJoCo's `qpos` order), with their widths.
pub fn joint_order(root: &Element) -> Vec<(String, usize)> {
    let Some(world) = root.child_elements().iter().find(|e| e.name() == "worldbody") else {
        return Vec::new();
    };
    world
        .descendants()
        .into_iter()
        .filter(|e| e.name() == "joint")
        .map(|j| {
            let width = if j.get("type") == Some("ball") { 4 } else { 1 };
            (j.get("name").unwrap_or_default().to_owned(), width)
        })
        .collect()
}

/// The `<keyframe>` element of `keys`. Errors if a key leaves a joint unset or gives it the
/// wrong number of values.
pub fn keyframes(root: &Element, keys: &[Key]) -> Result<Element, ExportError> {
    let order = joint_order(root);
    let mut out = Element::new("keyframe");
    for k in keys {
        let mut qpos = Vec::new();
        for (joint, width) in &order {
            let v = k.qpos.get(joint).ok_or_else(|| ExportError::KeyframeJointUnset {
                key: k.name.clone(),
                joint: joint.clone(),
            })?;
            if v.len() != *width {
                return Err(ExportError::KeyframeJointWidth {
                    key: k.name.clone(),
                    joint: joint.clone(),
                    values: v.len(),
                    width: *width,
                });
            }
            qpos.extend_from_slice(v);
        }
        let mut key = Element::new("key").attr("name", &k.name).nums("qpos", &qpos);
        if !k.ctrl.is_empty() {
            key = key.nums("ctrl", &k.ctrl);
        }
        out.push(key);
    }
    Ok(out)
}

/// The floor's texture and material, and a sky (an `<asset>`'s children).
pub fn floor_assets() -> [Element; 3] {
    [
        Element::new("texture")
            .attr("name", "sky")
            .attr("type", "skybox")
            .attr("builtin", "gradient")
            .attr("rgb1", "0.75 0.82 0.9")
            .attr("rgb2", "0.3 0.35 0.45")
            .attr("width", "256")
            .attr("height", "256"),
        Element::new("texture")
            .attr("name", "floor_grid")
            .attr("type", "2d")
            .attr("builtin", "checker")
            .attr("rgb1", "0.82 0.84 0.86")
            .attr("rgb2", "0.68 0.71 0.74")
            .attr("width", "256")
            .attr("height", "256"),
        Element::new("material")
            .attr("name", "floor_grid")
            .attr("texture", "floor_grid")
            .attr("texrepeat", "8 8"),
    ]
}

/// A floor (a plane with [`floor_assets`]' material, no contacts) at world height `z`, `size`
/// across each way, and the lights: a directional key light from above and in front, a fill
/// light from the side, neither casting shadows.
pub fn floor_and_lights(z: f64, size: f64) -> [Element; 3] {
    [
        Element::new("geom")
            .attr("name", "floor")
            .attr("type", "plane")
            .nums("pos", &[0.0, 0.0, z])
            .nums("size", &[size, size, 0.05 * size])
            .attr("material", "floor_grid"),
        Element::new("light")
            .attr("name", "key")
            .attr("directional", "true")
            .nums("pos", &[size, -size, 4.0 * size])
            .nums("dir", &[-0.3, 0.3, -1.0])
            .attr("diffuse", "0.8 0.8 0.8")
            // Shadow maps of a directional light come out speckled in OSMesa's software
            // renderer: no shadows.
            .attr("castshadow", "false"),
        Element::new("light")
            .attr("name", "fill")
            .attr("directional", "true")
            .nums("pos", &[-size, size, 2.0 * size])
            .nums("dir", &[0.5, -0.2, -0.5])
            .attr("diffuse", "0.3 0.3 0.3")
            .attr("castshadow", "false"),
    ]
}

/// `<visual>`: a soft headlight and an offscreen buffer of 960 x 720 for the renders.
pub fn visual() -> Element {
    Element::new("visual")
        .child(
            Element::new("headlight")
                .attr("ambient", "0.25 0.25 0.25")
                .attr("diffuse", "0.35 0.35 0.35")
                .attr("specular", "0.1 0.1 0.1"),
        )
        .child(Element::new("global").attr("offwidth", "960").attr("offheight", "720"))
}

/// The `<inertial>` of a fixed body: a thin uniform disc of `radius` and mass `mass` at `pos`
/// (MuJoCo ignores it; Pinocchio's parser needs an inertia on every body).
pub fn fixed_inertial(mass: f64, radius: f64, pos: [f64; 3]) -> Element {
    let across = mass * radius * radius / 4.0;
    Element::new("inertial")
        .nums("pos", &pos)
        .num("mass", mass)
        .nums("diaginertia", &[across, across, 2.0 * across])
        .comment("a fixed body: no effect on the dynamics (Pinocchio's MJCF parser needs an inertia)")
}

/// The fixed body `mount` at the world's origin, holding `base` (which keeps its own placement):
/// Pinocchio's MJCF parser places its root body at the origin whatever its `pos` and `quat`,
/// and loses the root's sites, so the root is this plain frame and the turned base a fixed
/// child, which both simulators place alike.
pub fn mount(base: Element) -> Element {
    Element::new("body").attr("name", "mount").child(fixed_inertial(1.0, 0.05, [0.0; 3])).child(base)
}

/// A rotation as MuJoCo's quaternion `[w, x, y, z]`.
pub fn quat(r: &Rotation3<f64>) -> [f64; 4] {
    quat_of(&kin_core::rotation::quaternion_of(r))
}

/// A unit quaternion as `[w, x, y, z]`, with `w >= 0` (the same rotation).
pub fn quat_of(q: &UnitQuaternion<f64>) -> [f64; 4] {
    let c = q.coords; // (x, y, z, w)
    let s = if c.w < 0.0 { -1.0 } else { 1.0 };
    [s * c.w, s * c.x, s * c.y, s * c.z]
}

/// The shortest rotation taking the z axis to the direction `d` (non-zero): the frame a leg's
/// housing has when its axis (local z) points along `d`. Errors if `d` is zero, not finite, or
/// points along -z (no leg of the closed loops does).
pub fn z_to(d: &Vector3<f64>) -> Result<Rotation3<f64>, ExportError> {
    let n = d.norm();
    let usable = n.is_finite() && n > 0.0 && d.z / n > -1.0 + 1e-9;
    if !usable {
        return Err(ExportError::Direction { direction: [d.x, d.y, d.z] });
    }
    Ok(Rotation3::rotation_between(&Vector3::z(), d).unwrap_or_else(Rotation3::identity))
}

/// A uniform solid cylinder of `radius` and `length` along the local z axis, centred at
/// `centre`, of `density`: its `<inertial>` element (`diaginertia` = m(3r² + L²)/12 twice and
/// m r²/2 about the axis), and its mass.
pub fn cylinder_inertial(density: f64, radius: f64, length: f64, centre: [f64; 3]) -> (Element, f64) {
    let m = density * core::f64::consts::PI * radius * radius * length;
    let across = m * (3.0 * radius * radius + length * length) / 12.0;
    let along = m * radius * radius / 2.0;
    (
        Element::new("inertial")
            .nums("pos", &centre)
            .num("mass", m)
            .nums("diaginertia", &[across, across, along]),
        m,
    )
}

/// A capsule geom from `a` to `b` (no contacts: the models are for kinematics and actuation;
/// interference is the collision crate's job).
pub fn capsule(name: &str, a: [f64; 3], b: [f64; 3], radius: f64, rgba: &str) -> Element {
    Element::new("geom")
        .attr("name", name)
        .attr("type", "capsule")
        .nums("fromto", &[a[0], a[1], a[2], b[0], b[1], b[2]])
        .num("size", radius)
        .attr("rgba", rgba)
}

/// A site (a named point).
pub fn site(name: &str, pos: [f64; 3], size: f64) -> Element {
    Element::new("site").attr("name", name).nums("pos", &pos).num("size", size)
}

/// The header every model shares: compiler settings (radians, inertias as written, no
/// geometry-derived inertia), the solver options and the default class that turns contacts off.
pub fn header(model: &str, comment: &str, option: Element, defaults: Vec<Element>) -> Element {
    Element::new("mujoco")
        .attr("model", model)
        .child(
            Element::new("compiler")
                .attr("angle", "radian")
                .attr("inertiafromgeom", "false")
                .attr("autolimits", "true"),
        )
        .child(option)
        .child(
            Element::new("default")
                .child(Element::new("geom").attr("contype", "0").attr("conaffinity", "0").attr("group", "1"))
                .children(defaults),
        )
        .comment(comment)
}

/// A body named `name` placed at `child` relative to `parent` (both in one frame).
pub fn body_at(name: &str, parent: &Isometry3<f64>, child: &Isometry3<f64>) -> Element {
    let rel = parent.inverse() * child;
    Element::new("body")
        .attr("name", name)
        .nums("pos", &arr(&rel.translation.vector))
        .nums("quat", &quat(&rel.rotation.to_rotation_matrix()))
}

/// A hinge about the body's z axis whose value is `reference` at the default configuration,
/// limited to `range`.
pub fn hinge(name: &str, reference: f64, range: [f64; 2]) -> Element {
    Element::new("joint")
        .attr("name", name)
        .attr("type", "hinge")
        .attr("axis", "0 0 1")
        .num("ref", reference)
        .nums("range", &range)
}

/// A position actuator on `joint` with gains `kp`, `kv` and a control range.
pub fn position(name: &str, joint: &str, kp: f64, kv: f64, range: [f64; 2]) -> Element {
    Element::new("position")
        .attr("name", name)
        .attr("joint", joint)
        .num("kp", kp)
        .num("kv", kv)
        .nums("ctrlrange", &range)
}

/// `solref` of a stiff loop closure (`equality connect`): a 2 ms time constant, critically
/// damped, the smallest MuJoCo recommends at a 0.5 ms timestep (2 × 2 timesteps).
pub const CLOSURE_SOLREF: [f64; 2] = [0.002, 1.0];
/// `solimp` of a stiff loop closure: impedance 0.9999 (the constraint takes 99.99 % of the
/// correction) over a width of 0.001.
pub const CLOSURE_SOLIMP: [f64; 5] = [0.9999, 0.9999, 0.001, 0.5, 2.0];

/// The solver options of a stiff closed-loop model: `implicitfast`, Newton with 100 iterations
/// and tolerance 1e-12, `timestep`, gravity `g` (world frame).
pub fn closed_loop_option(timestep: f64, g: &Vector3<f64>) -> Element {
    Element::new("option")
        .num("timestep", timestep)
        .nums("gravity", &arr(g))
        .attr("integrator", "implicitfast")
        .attr("solver", "Newton")
        .attr("iterations", "100")
        .num("tolerance", 1e-12)
}

/// `[x, y, z]` of a vector.
pub fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quaternions_follow_mujoco_order() {
        let r = kin_core::rotation::rot_z(0.5);
        let q = quat(&r);
        assert!((q[0] - 0.25f64.cos()).abs() < 1e-15 && (q[3] - 0.25f64.sin()).abs() < 1e-15);
        assert_eq!((q[1], q[2]), (0.0, 0.0));
        let t = z_to(&Vector3::new(1.0, 0.0, 1.0)).unwrap();
        assert!((t * Vector3::z() - Vector3::new(1.0, 0.0, 1.0).normalize()).norm() < 1e-15);
        assert!(matches!(z_to(&Vector3::new(0.0, 0.0, -1.0)), Err(ExportError::Direction { .. })));
        let nan = z_to(&Vector3::new(f64::NAN, 0.0, 1.0)).unwrap_err().to_string();
        assert_eq!(nan, "cannot orient a leg along (nan, 0, 1)");
    }

    #[test]
    fn keys_follow_the_joint_order_and_name_a_missing_joint() {
        let root = Element::new("mujoco").child(Element::new("worldbody").child(
            Element::new("body").child(Element::new("joint").attr("name", "b").attr("type", "ball")).child(
                Element::new("body").child(Element::new("joint").attr("name", "s").attr("type", "slide")),
            ),
        ));
        assert_eq!(joint_order(&root), [("b".to_owned(), 4), ("s".to_owned(), 1)]);
        let mut qpos = BTreeMap::new();
        qpos.insert("s".to_owned(), vec![0.5]);
        qpos.insert("b".to_owned(), vec![1.0, 0.0, 0.0, 0.0]);
        let k = Key { name: "home".into(), qpos: qpos.clone(), ctrl: vec![0.5] };
        let e = keyframes(&root, &[k]).unwrap();
        let key = &e.child_elements()[0];
        assert_eq!((key.get("qpos"), key.get("ctrl")), (Some("1 0 0 0 0.5"), Some("0.5")));
        qpos.remove("s");
        let err = keyframes(&root, &[Key { name: "x".into(), qpos, ctrl: vec![] }]).unwrap_err().to_string();
        assert!(err.contains("joint s unset"), "{err}");
    }
}
