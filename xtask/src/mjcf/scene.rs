//! What every model needs to start right and to be seen: keyframes (`home`, inside every joint
//! range, and the papers' poses), a floor, lights, an explicit `<inertial>` on the fixed
//! bodies (Pinocchio's MJCF parser wants one on every body when inertias are not derived from
//! the geometry; MuJoCo ignores a body welded to the world), and the [`mount`] every model's
//! base hangs from (Pinocchio 4.1's parser takes the first body under `<worldbody>` as its root
//! at the origin, dropping that body's `pos`, `quat` and sites).
//!
//! A keyframe is written from joint values by name ([`Key`]) in MuJoCo's `qpos` order, which is
//! the document order of the joints under `<worldbody>` (a ball joint takes 4 numbers, a hinge or
//! slide 1), so a builder lists its poses by name and never counts positions.

use std::collections::BTreeMap;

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
    pub fn from_json(name: &str, qpos: &serde_json::Value, ctrl: Vec<f64>) -> Result<Self, String> {
        let qpos = serde_json::from_value(qpos.clone()).map_err(|e| format!("keyframe {name}: {e}"))?;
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
pub fn keyframes(root: &Element, keys: &[Key]) -> Result<Element, String> {
    let order = joint_order(root);
    let mut out = Element::new("keyframe");
    for k in keys {
        let mut qpos = Vec::new();
        for (joint, width) in &order {
            let v = k.qpos.get(joint).ok_or_else(|| format!("keyframe {}: joint {joint} unset", k.name))?;
            if v.len() != *width {
                return Err(format!(
                    "keyframe {}: joint {joint} has {} values, not {width}",
                    k.name,
                    v.len()
                ));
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

#[cfg(test)]
mod tests {
    use super::*;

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
        let err = keyframes(&root, &[Key { name: "x".into(), qpos, ctrl: vec![] }]).unwrap_err();
        assert!(err.contains("joint s unset"), "{err}");
    }
}
