//! A closed-loop MJCF model as URDF: the spanning tree, with the cut joints stated.
//!
//! URDF describes trees only (ros/urdfdom #264), and has no ball joint. The tree here is the
//! MJCF's own body tree, so the two files agree by construction:
//!
//! * each body is a link with its `<inertial>` and its geoms as `<visual>` and `<collision>`
//!   (capsules as a cylinder and two spheres, URDF having no capsule);
//! * a hinge or slide is a `revolute` or `prismatic` joint whose value is the MJCF joint's
//!   value (the `ref` folded into the joint's origin);
//! * a ball joint is three `continuous` joints `{ball}_x`, `{ball}_y`, `{ball}_z` about the
//!   body's x, y, z axes through two massless links `{ball}_link_x`, `{ball}_link_y`: the ball's
//!   rotation is Rx(a) Ry(b) Rz(c), singular where b = ±π/2 (no leg of either mechanism turns
//!   that far from its neutral direction);
//! * each site is a massless link on a `fixed` joint `{site}_fixed`;
//! * each `equality connect` (a cut joint: a point of one link held on a point of another) is a
//!   `<loop_closure name=".." frame1="SITE" frame2="SITE" type="point"/>` element under `<robot>`.
//!   URDF parsers ignore unknown elements (urdfdom does; so does Pinocchio's URDF reader), and a
//!   Pinocchio user builds each as a `RigidConstraintModel(ContactType.CONTACT_3D, model,
//!   joint1, placement1, joint2, placement2)` from the two frames (`sim/check_pinocchio.py`
//!   does exactly that). Pinocchio users can also load the MJCF itself, whose parser returns the
//!   same constraints (`buildModelAndLegacyConstraintsFromMJCF`).

use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};
use std::fmt::Write as _;

use super::ExportError;
use super::xml::{Element, escape, holds_non_finite, num};

/// The `effort` and `velocity` URDF requires in every `<limit>` (not part of the papers' models).
pub const LIMIT_EFFORT_VELOCITY: (f64, f64) = (1000.0, 10.0);

type Result<T> = core::result::Result<T, ExportError>;

fn nums_of(e: &Element, key: &str, n: usize) -> Result<Option<Vec<f64>>> {
    let Some(text) = e.get(key) else { return Ok(None) };
    let v: Vec<f64> = text
        .split_whitespace()
        .map(|x| {
            x.parse::<f64>().map_err(|source| ExportError::AttributeNumber {
                element: e.name().into(),
                key: key.into(),
                value: text.into(),
                source,
            })
        })
        .collect::<Result<_>>()?;
    if v.len() != n {
        return Err(ExportError::AttributeCount {
            element: e.name().into(),
            key: key.into(),
            count: v.len(),
            expected: n,
        });
    }
    Ok(Some(v))
}

fn missing(element: &str, missing: &'static str) -> ExportError {
    ExportError::Missing { element: element.into(), missing }
}

fn vec3(e: &Element, key: &str) -> Result<Vector3<f64>> {
    Ok(nums_of(e, key, 3)?.map_or_else(Vector3::zeros, |v| Vector3::new(v[0], v[1], v[2])))
}

fn placement(e: &Element) -> Result<Isometry3<f64>> {
    let q = nums_of(e, "quat", 4)?.map_or_else(UnitQuaternion::identity, |q| {
        UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(q[0], q[1], q[2], q[3]))
    });
    Ok(Isometry3::from_parts(Translation3::from(vec3(e, "pos")?), q))
}

fn origin(t: &Isometry3<f64>) -> String {
    let e = kin_core::rotation::EulerZyx::from_rotation(&t.rotation.to_rotation_matrix());
    let p = t.translation.vector;
    format!(
        "<origin xyz=\"{} {} {}\" rpy=\"{} {} {}\"/>",
        num(p.x),
        num(p.y),
        num(p.z),
        num(e.x),
        num(e.y),
        num(e.z)
    )
}

/// The shortest rotation taking z onto `d` (a half turn about x for -z).
fn z_onto(d: &Vector3<f64>) -> UnitQuaternion<f64> {
    let r = Rotation3::rotation_between(&Vector3::z(), d)
        .unwrap_or_else(|| Rotation3::from_axis_angle(&Vector3::x_axis(), core::f64::consts::PI));
    UnitQuaternion::from_rotation_matrix(&r)
}

fn inertial(e: &Element) -> Result<String> {
    let mass = nums_of(e, "mass", 1)?.ok_or_else(|| missing("an inertial", "mass"))?[0];
    let (i, rot) = if let Some(d) = nums_of(e, "diaginertia", 3)? {
        ([d[0], d[1], d[2], 0.0, 0.0, 0.0], placement(e)?.rotation)
    } else {
        let f = nums_of(e, "fullinertia", 6)?.ok_or_else(|| missing("an inertial", "inertia"))?;
        ([f[0], f[1], f[2], f[3], f[4], f[5]], UnitQuaternion::identity())
    };
    let at = Isometry3::from_parts(Translation3::from(vec3(e, "pos")?), rot);
    Ok(format!(
        "    <inertial>{}<mass value=\"{}\"/><inertia ixx=\"{}\" ixy=\"{}\" ixz=\"{}\" iyy=\"{}\" iyz=\"{}\" izz=\"{}\"/></inertial>\n",
        origin(&at),
        num(mass),
        num(i[0]),
        num(i[3]),
        num(i[4]),
        num(i[1]),
        num(i[5]),
        num(i[2])
    ))
}

/// A geom's shapes: (placement, URDF geometry), capsules as a cylinder and two spheres.
fn shapes(g: &Element) -> Result<Vec<(Isometry3<f64>, String)>> {
    let size = |n| nums_of(g, "size", n);
    Ok(match g.get("type").unwrap_or("sphere") {
        "capsule" => {
            let r = size(1)?.ok_or_else(|| missing("a capsule", "size"))?[0];
            let f = nums_of(g, "fromto", 6)?.ok_or_else(|| missing("a capsule", "fromto"))?;
            let (a, b) = (Vector3::new(f[0], f[1], f[2]), Vector3::new(f[3], f[4], f[5]));
            let ball = format!("<sphere radius=\"{}\"/>", num(r));
            let mut out = vec![
                (Isometry3::from_parts(Translation3::from(a), UnitQuaternion::identity()), ball.clone()),
                (Isometry3::from_parts(Translation3::from(b), UnitQuaternion::identity()), ball),
            ];
            let len = (b - a).norm();
            if len > 0.0 {
                let at = Isometry3::from_parts(Translation3::from((a + b) * 0.5), z_onto(&(b - a)));
                out.push((at, format!("<cylinder radius=\"{}\" length=\"{}\"/>", num(r), num(len))));
            }
            out
        }
        "cylinder" => {
            let s = size(2)?.ok_or_else(|| missing("a cylinder", "size"))?;
            vec![(
                placement(g)?,
                format!("<cylinder radius=\"{}\" length=\"{}\"/>", num(s[0]), num(2.0 * s[1])),
            )]
        }
        "sphere" => {
            let s = size(1)?.ok_or_else(|| missing("a sphere", "size"))?;
            vec![(placement(g)?, format!("<sphere radius=\"{}\"/>", num(s[0])))]
        }
        // Planes and meshes are scenery or need files: left out.
        _ => Vec::new(),
    })
}

fn rgba(g: &Element) -> String {
    g.get("rgba").unwrap_or("0.7 0.7 0.7 1").to_owned()
}

struct Writer {
    out: String,
    materials: Vec<String>,
}

impl Writer {
    fn material(&mut self, rgba: &str) -> String {
        let i = self.materials.iter().position(|m| m == rgba).unwrap_or_else(|| {
            self.materials.push(rgba.to_owned());
            self.materials.len() - 1
        });
        format!("colour_{i}")
    }

    fn link(&mut self, name: &str, body: Option<&Element>) -> Result<()> {
        let _ = writeln!(self.out, "  <link name=\"{}\">", escape(name));
        if let Some(b) = body {
            for c in b.child_elements() {
                match c.name() {
                    "inertial" => self.out.push_str(&inertial(c)?),
                    "geom" => {
                        let m = self.material(&rgba(c));
                        for (at, shape) in shapes(c)? {
                            let o = origin(&at);
                            let _ = writeln!(
                                self.out,
                                "    <visual>{o}<geometry>{shape}</geometry><material name=\"{m}\"/></visual>"
                            );
                            let _ = writeln!(
                                self.out,
                                "    <collision>{o}<geometry>{shape}</geometry></collision>"
                            );
                        }
                    }
                    _ => {}
                }
            }
        }
        let _ = writeln!(self.out, "  </link>");
        Ok(())
    }

    #[allow(clippy::too_many_arguments)]
    fn joint(
        &mut self,
        name: &str,
        kind: &str,
        parent: &str,
        child: &str,
        at: &Isometry3<f64>,
        axis: &Vector3<f64>,
        range: Option<Vec<f64>>,
    ) {
        let _ = writeln!(self.out, "  <joint name=\"{}\" type=\"{kind}\">", escape(name));
        let _ = writeln!(
            self.out,
            "    <parent link=\"{}\"/><child link=\"{}\"/>",
            escape(parent),
            escape(child)
        );
        let _ = writeln!(self.out, "    {}", origin(at));
        if kind != "fixed" {
            let _ = writeln!(self.out, "    <axis xyz=\"{} {} {}\"/>", num(axis.x), num(axis.y), num(axis.z));
        }
        if let Some(r) = range {
            let (effort, velocity) = LIMIT_EFFORT_VELOCITY;
            let _ = writeln!(
                self.out,
                "    <limit lower=\"{}\" upper=\"{}\" effort=\"{}\" velocity=\"{}\"/>",
                num(r[0]),
                num(r[1]),
                num(effort),
                num(velocity)
            );
        }
        let _ = writeln!(self.out, "  </joint>");
    }

    /// Body `b` under link `parent`: its joint (or joints), its link, its sites, its children.
    fn body(&mut self, b: &Element, parent: &str) -> Result<()> {
        let name = b.get("name").ok_or_else(|| missing("a body", "a name"))?;
        let at = placement(b)?;
        let joints: Vec<&Element> = b.child_elements().iter().filter(|c| c.name() == "joint").collect();
        match joints.as_slice() {
            [] => self.joint(&format!("{name}_fixed"), "fixed", parent, name, &at, &Vector3::z(), None),
            [j] => {
                let jn = j.get("name").ok_or_else(|| missing("a joint", "a name"))?;
                let axis = vec3(j, "axis").map(|a| if a == Vector3::zeros() { Vector3::z() } else { a })?;
                let reference = nums_of(j, "ref", 1)?.map_or(0.0, |r| r[0]);
                let range = nums_of(j, "range", 2)?;
                match j.get("type").unwrap_or("hinge") {
                    "hinge" => {
                        let zero = at * UnitQuaternion::from_scaled_axis(axis.normalize() * -reference);
                        let kind = if range.is_some() { "revolute" } else { "continuous" };
                        self.joint(jn, kind, parent, name, &zero, &axis, range);
                    }
                    "slide" => {
                        let zero = at * Translation3::from(axis.normalize() * -reference);
                        let range = range.ok_or_else(|| missing(&format!("slide {jn}"), "a range"))?;
                        self.joint(jn, "prismatic", parent, name, &zero, &axis, Some(range));
                    }
                    "ball" => {
                        let (lx, ly) = (format!("{jn}_link_x"), format!("{jn}_link_y"));
                        let id = Isometry3::identity();
                        self.joint(&format!("{jn}_x"), "continuous", parent, &lx, &at, &Vector3::x(), None);
                        self.link(&lx, None)?;
                        self.joint(&format!("{jn}_y"), "continuous", &lx, &ly, &id, &Vector3::y(), None);
                        self.link(&ly, None)?;
                        self.joint(&format!("{jn}_z"), "continuous", &ly, name, &id, &Vector3::z(), None);
                    }
                    other => {
                        return Err(ExportError::NoUrdfForm {
                            element: format!("joint {jn}"),
                            what: format!("type {other}"),
                        });
                    }
                }
            }
            _ => {
                return Err(ExportError::NoUrdfForm {
                    element: format!("body {name}"),
                    what: "more than one joint".into(),
                });
            }
        }
        self.link(name, Some(b))?;
        for c in b.child_elements() {
            match c.name() {
                "site" => {
                    let s = c.get("name").ok_or_else(|| missing("a site", "a name"))?;
                    self.joint(&format!("{s}_fixed"), "fixed", name, s, &placement(c)?, &Vector3::z(), None);
                    self.link(s, None)?;
                }
                "body" => self.body(c, name)?,
                _ => {}
            }
        }
        Ok(())
    }
}

/// The URDF text of an MJCF model (as the closed loops' builders, `parallel_shoulder::mjcf` and
/// `actuated_arm::mjcf`, build it): see the module doc. Errors on what has no URDF form here (a
/// body with two joints, a free joint, a slide without a range) and on a non-finite number.
pub fn urdf_of(model: &Element) -> Result<String> {
    let name = model.get("model").unwrap_or("model");
    let mut w = Writer { out: String::new(), materials: Vec::new() };
    w.link("world", None)?;
    let world = model
        .child_elements()
        .iter()
        .find(|e| e.name() == "worldbody")
        .ok_or_else(|| missing("a model", "a worldbody"))?;
    for b in world.child_elements().iter().filter(|e| e.name() == "body") {
        w.body(b, "world")?;
    }
    let mut closures = String::new();
    for eq in model.child_elements().iter().filter(|e| e.name() == "equality") {
        for c in eq.child_elements().iter().filter(|e| e.name() == "connect") {
            let field = |k: &'static str| c.get(k).map(escape).ok_or_else(|| missing("a connect", k));
            let _ = writeln!(
                closures,
                "  <loop_closure name=\"{}\" frame1=\"{}\" frame2=\"{}\" type=\"point\"/>",
                field("name")?,
                field("site1")?,
                field("site2")?
            );
        }
    }
    let mut out = String::from("<?xml version=\"1.0\"?>\n");
    let _ = writeln!(
        out,
        "<!-- Generated by `cargo xtask urdf`: the spanning tree of the MJCF model {name} (same bodies, joints, \
         inertias); each ball joint is three continuous joints x, y, z. The cut joints are the loop_closure \
         elements at the end: frame1 held on frame2 (a point contact, Pinocchio's CONTACT_3D). -->"
    );
    let _ = writeln!(out, "<robot name=\"{}\">", escape(name));
    for (i, m) in w.materials.iter().enumerate() {
        let _ = writeln!(out, "  <material name=\"colour_{i}\"><color rgba=\"{}\"/></material>", escape(m));
    }
    out.push_str(&w.out);
    out.push_str(&closures);
    out.push_str("</robot>\n");
    if holds_non_finite(&out) {
        return Err(ExportError::NonFinite { what: format!("the {name} URDF") });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::mjcf::{capsule, site};

    fn model(body: Element) -> Element {
        Element::new("mujoco").attr("model", "m").child(Element::new("worldbody").child(body)).child(
            Element::new("equality")
                .child(Element::new("connect").attr("name", "c").attr("site1", "tip").attr("site2", "tip")),
        )
    }

    #[test]
    fn a_ball_is_three_continuous_joints_and_a_connect_a_loop_closure() {
        let body = Element::new("body")
            .attr("name", "b")
            .nums("pos", &[0.0, 0.0, 1.0])
            .child(
                Element::new("inertial")
                    .nums("pos", &[0.0; 3])
                    .num("mass", 2.0)
                    .nums("diaginertia", &[1.0; 3]),
            )
            .child(Element::new("joint").attr("name", "j").attr("type", "ball"))
            .child(capsule("g", [0.0; 3], [0.0, 0.0, 1.0], 0.1, "1 0 0 1"))
            .child(site("tip", [0.0, 0.0, 1.0], 0.01));
        let text = urdf_of(&model(body)).unwrap();
        for want in [
            "<joint name=\"j_x\" type=\"continuous\">",
            "<joint name=\"j_y\" type=\"continuous\">",
            "<joint name=\"j_z\" type=\"continuous\">",
            "<joint name=\"tip_fixed\" type=\"fixed\">",
            "<mass value=\"2\"/>",
            "<cylinder radius=\"0.1\" length=\"1\"/>",
            "<loop_closure name=\"c\" frame1=\"tip\" frame2=\"tip\" type=\"point\"/>",
        ] {
            assert!(text.contains(want), "{want} in {text}");
        }
        assert_eq!(text.matches("<sphere radius=\"0.1\"/>").count(), 4, "capsule ends, visual and collision");
    }

    #[test]
    fn what_has_no_urdf_form_is_a_typed_error() {
        let two = Element::new("body")
            .attr("name", "b")
            .child(Element::new("joint").attr("name", "j1"))
            .child(Element::new("joint").attr("name", "j2"));
        assert!(matches!(urdf_of(&model(two)), Err(ExportError::NoUrdfForm { .. })));
        let free = Element::new("body")
            .attr("name", "b")
            .child(Element::new("joint").attr("name", "f").attr("type", "free"));
        assert!(urdf_of(&model(free)).unwrap_err().to_string().contains("type free has no URDF form"));
        let slide = Element::new("body")
            .attr("name", "b")
            .child(Element::new("joint").attr("name", "s").attr("type", "slide"));
        assert!(matches!(urdf_of(&model(slide)), Err(ExportError::Missing { missing: "a range", .. })));
        let bad = Element::new("body").attr("name", "b").attr("pos", "1 x 2");
        assert!(matches!(urdf_of(&model(bad)), Err(ExportError::AttributeNumber { .. })));
        let nan = Element::new("body").attr("name", "b").nums("pos", &[f64::NAN, 0.0, 0.0]);
        assert!(matches!(urdf_of(&model(nan)), Err(ExportError::NonFinite { .. })));
        assert!(matches!(urdf_of(&Element::new("mujoco")), Err(ExportError::Missing { .. })));
    }
}
