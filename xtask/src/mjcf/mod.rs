//! `cargo xtask mjcf`: the three mechanisms as MuJoCo MJCF models, closed loops as
//! `equality connect` constraints between sites, and the reference data (poses from our own
//! kinematics and dynamics) that `sim/` checks inside MuJoCo.
//!
//! | model | builder | what the reference data holds |
//! |---|---|---|
//! | Lenarčič's parallel shoulder | [`lenarcic`] | joint values of 100 IK poses, 20 commanded poses with the direct kinematics' workspace assembly |
//! | Suh's closed-loop arm | [`suh`] | joint values of 100 IK poses (shoulder, elbow, wrist), 20 commanded poses |
//! | Korayem's arm | [`korayem`] | 100 random states with our RNEA torques and CRBA mass matrix |
//!
//! Every length is the mechanism's own unit (metres for the defaults written here), every
//! angle radians. [`leg`] is the telescopic leg shared by both closed-loop models, [`xml`] the
//! element builder. The body, joint, site and actuator names are a contract, listed in
//! README.md ("Simulators") and asserted by the tests.

pub mod korayem;
pub mod leg;
pub mod lenarcic;
pub mod scene;
pub mod suh;
pub mod to_urdf;
pub mod xml;

use nalgebra::{Isometry3, Rotation3, UnitQuaternion, Vector3};
use workspace_sweep::figure::DesignFile;
use xml::Element;

/// Standard gravity (m/s²) written into every model.
pub const GRAVITY: f64 = 9.80665;

/// One exported model: the MJCF text and, when asked for, the reference data as JSON.
#[derive(Debug, Clone, PartialEq)]
pub struct Export {
    /// The MJCF document.
    pub mjcf: String,
    /// The reference data for `sim/` (poses or dynamic states), when `poses > 0`.
    pub reference: Option<serde_json::Value>,
}

/// The models `cargo xtask mjcf` knows.
pub const MODELS: &str = "parallel-shoulder (or lenarcic), actuated-arm (or suh), serial-arm-dh (or korayem)";

/// The largest number of reference poses or states one call writes.
pub const MAX_POSES: usize = 10_000;

/// The number of commanded poses for `poses` static ones: a fifth, at least one, at most
/// [`MAX_COMMANDED`].
pub fn commanded(poses: usize) -> usize {
    (poses / 5).clamp(1, MAX_COMMANDED)
}

/// The most commanded poses one call writes (each is a simulation of the dynamic check).
pub const MAX_COMMANDED: usize = 100;

/// The export for the command line: `model` one of [`MODELS`], an optional design file of that
/// mechanism's design type, and `poses` reference poses (0: the model alone).
///
/// Errors (as text for the command line): an unknown model, a design file that does not parse
/// or does not build, `poses` above [`MAX_POSES`], a pose our kinematics cannot solve.
pub fn export(model: &str, design: Option<&DesignFile>, poses: usize) -> Result<Export, String> {
    if poses > MAX_POSES {
        return Err(format!("--poses {poses} is above the limit {MAX_POSES}"));
    }
    let out = match crate::registry::resolve(model).map_err(|e| e.to_string())?.names().canonical {
        "parallel-shoulder" => lenarcic::export(design, poses),
        "actuated-arm" => suh::export(design, poses),
        "serial-arm-dh" => korayem::export(design, poses),
        other => Err(format!("mechanism {other:?} has no MJCF model; the models are: {MODELS}")),
    }?;
    // A design can build and still overflow somewhere (a huge size squared in an inertia):
    // `Ok` means every number written is finite.
    if let Some(bad) = out.mjcf.split(|c: char| c == '"' || c.is_whitespace()).find(|t| *t == xml::NON_FINITE)
    {
        return Err(format!(
            "the {model} model would hold a non-finite number ({bad}); check the design's magnitudes"
        ));
    }
    if out.reference.as_ref().is_some_and(|r| !finite_json(r)) {
        return Err(format!("the {model} reference data would hold a non-finite number; check the design"));
    }
    Ok(out)
}

fn finite_json(v: &serde_json::Value) -> bool {
    match v {
        serde_json::Value::Null => false,
        serde_json::Value::Number(n) => n.as_f64().is_some_and(f64::is_finite),
        serde_json::Value::Array(a) => a.iter().all(finite_json),
        serde_json::Value::Object(o) => o.values().all(finite_json),
        _ => true,
    }
}

/// Parses a design file into `T`, or `default` without one.
pub(crate) fn design_or<T: serde::de::DeserializeOwned>(
    design: Option<&DesignFile>,
    default: T,
) -> Result<T, String> {
    match design {
        Some(f) => f.parse().map_err(|e| e.to_string()),
        None => Ok(default),
    }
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
/// points along -z (no leg of either mechanism does).
pub fn z_to(d: &Vector3<f64>) -> Result<Rotation3<f64>, String> {
    let n = d.norm();
    let usable = n.is_finite() && n > 0.0 && d.z / n > -1.0 + 1e-9;
    if !usable {
        return Err(format!(
            "cannot orient a leg along ({}, {}, {})",
            xml::num(d.x),
            xml::num(d.y),
            xml::num(d.z)
        ));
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
pub(crate) fn header(model: &str, comment: &str, option: Element, defaults: Vec<Element>) -> Element {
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
pub(crate) fn body_at(name: &str, parent: &Isometry3<f64>, child: &Isometry3<f64>) -> Element {
    let rel = parent.inverse() * child;
    Element::new("body")
        .attr("name", name)
        .nums("pos", &arr(&rel.translation.vector))
        .nums("quat", &quat(&rel.rotation.to_rotation_matrix()))
}

/// A hinge about the body's z axis whose value is `reference` at the default configuration,
/// limited to `range`.
pub(crate) fn hinge(name: &str, reference: f64, range: [f64; 2]) -> Element {
    Element::new("joint")
        .attr("name", name)
        .attr("type", "hinge")
        .attr("axis", "0 0 1")
        .num("ref", reference)
        .nums("range", &range)
}

/// A position actuator on `joint` with gains `kp`, `kv` and a control range.
pub(crate) fn position(name: &str, joint: &str, kp: f64, kv: f64, range: [f64; 2]) -> Element {
    Element::new("position")
        .attr("name", name)
        .attr("joint", joint)
        .num("kp", kp)
        .num("kv", kv)
        .nums("ctrlrange", &range)
}

/// The solver options of both closed-loop models (see [`lenarcic::TIMESTEP`] for the reasons):
/// `implicitfast`, Newton with 100 iterations and tolerance 1e-12, gravity `g` (world frame).
pub(crate) fn closed_loop_option(timestep: f64, g: &Vector3<f64>) -> Element {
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
        assert!(z_to(&Vector3::new(0.0, 0.0, -1.0)).is_err());
        assert!(z_to(&Vector3::new(f64::NAN, 0.0, 1.0)).is_err());
    }

    #[test]
    fn unknown_models_and_huge_counts_are_errors() {
        assert!(export("puma", None, 0).unwrap_err().contains("lenarcic"));
        assert!(export("korayem", None, MAX_POSES + 1).unwrap_err().contains("limit"));
    }
}
