//! URDF export of any DH chain with its inertias, so that the same arm loads in ROS,
//! Pinocchio or MuJoCo ([`to_urdf`], [`to_urdf_in_world`], and for a user's chain file
//! [`chain_design_urdf`]; the command line `cargo xtask urdf` calls these).
//!
//! **Frames.** URDF moves a child link's frame by the joint about an axis through that frame's
//! origin, so each URDF link `link_i` carries the *joint frame* `J_i` of [`crate::dynamics`]
//! (z = joint `i`'s axis), not the DH frame `F_i`:
//!
//! * standard DH, `A = Rz(θ) Tz(d) Tx(a) Rx(α)`: joint `i`'s origin (in `J_{i-1}`) is
//!   `post_{i-1} · Rz(θ₀) Tz(d₀)` with `post = Tx(a) Rx(α)` of the previous link;
//! * modified DH, `A = Rx(α) Tx(a) Rz(θ) Tz(d)`: it is `post_{i-1} · Rx(α) Tx(a) · Rz(θ₀) Tz(d₀)`;
//!
//! and the axis is `0 0 1`. Each DH frame `F_i = J_i · post_i` is also exported as a massless
//! link `dh_frame_i` on a fixed joint, so a loader can name the wrist (`dh_frame_N`) directly.
//! Orientations are written as URDF `rpy` (roll about x, pitch about y, yaw about z, fixed
//! axes: `R = Rz(yaw) Ry(pitch) Rx(roll)`, kin-core's [`kin_core::rotation::EulerZyx`]);
//! numbers in Rust's shortest round-trip decimal form, so the file reproduces the chain to
//! rounding. The XML is written with `workspace_sweep::export::xml::Element`, the workspace's one
//! element builder.
//!
//! **Inertias.** Each link's `<inertial>` has its centre of mass in `J_i` and the tensor about
//! it in `J_i` axes (`rpy = 0 0 0`). Massless links get no `<inertial>` (valid URDF; MuJoCo
//! wants some mass on bodies with joints, so give it one there if it complains).
//!
//! **Geometry.** Each link has the same `<visual>` and `<collision>`: a sphere at its joint and a
//! cylinder from the joint to the next joint's origin (the last link: to its DH frame), of
//! radius [`VISUAL_RADIUS_FRACTION`] of the longest link, so that RViz, meshcat or Gazebo show
//! the arm (its interference is still the `collision` crate's job).
//!
//! **Limits.** Joints with finite limits are `revolute`/`prismatic` with `<limit>`; an
//! unlimited revolute joint is `continuous`. URDF requires `effort` and `velocity`: we write
//! [`DEFAULT_EFFORT`] and [`DEFAULT_VELOCITY`] (not modelled by the paper).

use crate::chain::{ChainSpec, JointLimits, MAX_JOINTS, check_link};
use crate::dynamics::{DynamicsError, LinkInertia, Result, split_dh_link as split};
use kin_core::dh::{DhLink, JointKind};
use kin_core::rotation::EulerZyx;
use nalgebra::{Isometry3, Rotation3, Translation3, UnitQuaternion, Vector3};
use workspace_sweep::export::xml::Element;

/// The `effort` written into every `<limit>` (N m or N): a bound of the order of the peak
/// human shoulder moment; not part of the paper's model.
pub const DEFAULT_EFFORT: f64 = 100.0;
/// The `velocity` written into every `<limit>` (rad/s or m/s); not part of the paper's model.
pub const DEFAULT_VELOCITY: f64 = 10.0;

/// The fixed screw `Rz(θ₀) Tz(d₀)` of a link at joint value 0.
fn screw0(link: &DhLink) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(0.0, 0.0, link.params.d),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), link.params.theta),
    )
}

fn num(x: f64) -> String {
    // Shortest round-trip decimal; `-0` printed as `0`.
    if x == 0.0 { "0".into() } else { format!("{x}") }
}

/// Three numbers separated by spaces.
fn three(a: f64, b: f64, c: f64) -> String {
    format!("{} {} {}", num(a), num(b), num(c))
}

fn origin(t: &Isometry3<f64>) -> Element {
    let r: Rotation3<f64> = t.rotation.to_rotation_matrix();
    let e = EulerZyx::from_rotation(&r);
    let p = t.translation.vector;
    Element::new("origin").attr("xyz", three(p.x, p.y, p.z)).attr("rpy", three(e.x, e.y, e.z))
}

/// A `<link>` or `<joint>` element named `name`.
fn named(tag: &str, name: &str) -> Element {
    Element::new(tag).attr("name", name)
}

/// A joint's `<parent>` and `<child>`.
fn parent_child(parent: &str, child: &str) -> [Element; 2] {
    [Element::new("parent").attr("link", parent), Element::new("child").attr("link", child)]
}

/// The URDF text of a DH chain: `links[i]` with inertial parameters `inertia[i]` (in the DH
/// frame `F_i`, as [`LinkInertia`] defines them) and limits `limits[i]` (rad or m). The robot
/// is called `name`; its links are `base`, `link_1..link_N` (joint frames) and
/// `dh_frame_1..dh_frame_N`; its joints `joint_1..joint_N` and `dh_frame_i_fixed`.
///
/// Errors if the lists differ in length, the chain is empty, or a number is not finite or an
/// inertia not physical.
///
/// ```
/// use serial_arm_dh::urdf::to_urdf;
/// use serial_arm_dh::chain::JointLimits;
/// use serial_arm_dh::dynamics::LinkInertia;
/// use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
/// let link = DhLink { params: DhParams::new(0.3, 0.0, 0.0, 0.0), joint: JointKind::Revolute,
///                     convention: DhConvention::Standard };
/// let rod = LinkInertia::rod(1.0, nalgebra::Vector3::new(-0.3, 0.0, 0.0), nalgebra::Vector3::zeros(), 0.01);
/// let text = to_urdf(&[link], &[rod], &[JointLimits::new(-1.0, 1.0).unwrap()], "one").unwrap();
/// assert!(text.contains("<joint name=\"joint_1\" type=\"revolute\">"));
/// assert!(text.contains("<limit lower=\"-1\" upper=\"1\""));
/// ```
pub fn to_urdf(
    links: &[DhLink],
    inertia: &[LinkInertia],
    limits: &[JointLimits],
    name: &str,
) -> Result<String> {
    urdf_text(links, inertia, limits, name, None)
}

/// [`to_urdf`] with a `world` link above `base` on a fixed joint `world_t_base` (for example
/// a turn that makes the file's z up when the chain's base z points down).
pub fn to_urdf_in_world(
    links: &[DhLink],
    inertia: &[LinkInertia],
    limits: &[JointLimits],
    name: &str,
    world_t_base: &Isometry3<f64>,
) -> Result<String> {
    urdf_text(links, inertia, limits, name, Some(world_t_base))
}

/// Checks the lists: equal lengths, 1 to [`MAX_JOINTS`] links, each link's DH parameters
/// bounded, inertias physical, limits ordered, the world transform finite and bounded.
fn check_urdf_input(
    links: &[DhLink],
    inertia: &[LinkInertia],
    limits: &[JointLimits],
    world_t_base: Option<&Isometry3<f64>>,
) -> Result<()> {
    let n = kin_core::input::count("DH links", links.len(), 1, MAX_JOINTS)?;
    for (what, got) in [("link inertias", inertia.len()), ("joint limits", limits.len())] {
        if got != n {
            return Err(DynamicsError::LengthMismatch { what, expected: n, got });
        }
    }
    for (i, ((l, b), lim)) in links.iter().zip(inertia).zip(limits).enumerate() {
        check_link(i, l)?;
        b.validate(i)?;
        JointLimits::new(lim.lower, lim.upper)?;
    }
    if let Some(t) = world_t_base {
        let v = t.translation.vector;
        kin_core::input::bounded_all("world translation (m)", v.as_slice(), crate::error::MAX_LENGTH_M)?;
        kin_core::input::finite_all("world rotation", t.rotation.coords.as_slice())?;
    }
    Ok(())
}

/// The URDF text, optionally with a `world` link above `base` on a fixed joint `world_T_base`.
fn urdf_text(
    links: &[DhLink],
    inertia: &[LinkInertia],
    limits: &[JointLimits],
    name: &str,
    world_t_base: Option<&Isometry3<f64>>,
) -> Result<String> {
    check_urdf_input(links, inertia, limits, world_t_base)?;
    let n = links.len();
    let mut robot = named("robot", name).comment(&format!(
        "Generated by serial-arm-dh: {n}-joint DH chain; link_i frames are the joint frames J_i, dh_frame_i the DH frames F_i."
    ));
    if let Some(t) = world_t_base {
        robot.push(named("link", "world"));
        robot.push(
            named("joint", "world_to_base")
                .attr("type", "fixed")
                .children(parent_child("world", "base"))
                .child(origin(t)),
        );
    }
    robot.push(
        named("material", "link")
            .child(Element::new("color").attr("rgba", VISUAL_RGBA.map(num).join(" ")))
            .inline(),
    );
    robot.push(named("link", "base"));
    // Each joint's origin in the previous joint frame, and each link's end: the next joint's
    // origin, or the last DH frame's.
    let mut origins = Vec::with_capacity(n);
    let mut prev_post = Isometry3::identity();
    for l in links {
        let (pre, post) = split(l);
        origins.push(prev_post * pre * screw0(l));
        prev_post = post;
    }
    let ends: Vec<Vector3<f64>> =
        (0..n).map(|i| origins.get(i + 1).map_or(prev_post, |o| *o).translation.vector).collect();
    let longest = ends.iter().map(|e| e.norm()).fold(0.0, f64::max);
    let radius = if longest > 0.0 { VISUAL_RADIUS_FRACTION * longest } else { 0.01 };
    for (i, ((l, b), lim)) in links.iter().zip(inertia).zip(limits).enumerate() {
        for e in joint_elements(i, l, b, lim, &origins[i], link_geometry(&ends[i], radius)) {
            robot.push(e);
        }
    }
    Ok(robot.to_document_with("<?xml version=\"1.0\"?>"))
}

/// The radius of the links' cylinders and joint spheres, as a fraction of the longest link
/// (joint to joint): 0.08, about Korayem's arm segments at a human scale.
pub const VISUAL_RADIUS_FRACTION: f64 = 0.08;
/// The links' colour (RGBA).
pub const VISUAL_RGBA: [f64; 4] = [0.8, 0.6, 0.5, 1.0];

/// A link's `<visual>` and `<collision>` geometry, in its joint frame: a sphere of `radius` at
/// the joint and a cylinder from the joint to `end` (the next joint's origin), if apart.
fn link_geometry(end: &Vector3<f64>, radius: f64) -> Vec<Element> {
    let mut shapes = vec![(Isometry3::identity(), Element::new("sphere").attr("radius", num(radius)))];
    let length = end.norm();
    if length > 1e-9 {
        let turn = Rotation3::rotation_between(&Vector3::z(), end).unwrap_or_else(|| {
            // `end` along -z: a half turn about x.
            Rotation3::from_axis_angle(&Vector3::x_axis(), core::f64::consts::PI)
        });
        let at =
            Isometry3::from_parts(Translation3::from(end * 0.5), UnitQuaternion::from_rotation_matrix(&turn));
        shapes.push((at, Element::new("cylinder").attr("radius", num(radius)).attr("length", num(length))));
    }
    let mut out = Vec::new();
    for (at, shape) in shapes {
        let geometry = Element::new("geometry").child(shape);
        out.push(
            Element::new("visual")
                .child(origin(&at))
                .child(geometry.clone())
                .child(named("material", "link"))
                .inline(),
        );
        out.push(Element::new("collision").child(origin(&at)).child(geometry).inline());
    }
    out
}

/// Link `i + 1` (its joint frame, inertial, geometry), its joint at `joint_origin` in the
/// previous joint frame, and its DH frame on a fixed joint.
fn joint_elements(
    i: usize,
    l: &DhLink,
    b: &LinkInertia,
    lim: &JointLimits,
    joint_origin: &Isometry3<f64>,
    geometry: Vec<Element>,
) -> [Element; 4] {
    let k = i + 1;
    let (_, post) = split(l);
    let parent = if i == 0 { "base".to_string() } else { format!("link_{i}") };
    let limited = lim.lower.is_finite() && lim.upper.is_finite();
    let kind = match (l.joint, limited) {
        (JointKind::Revolute, true) => "revolute",
        (JointKind::Revolute, false) => "continuous",
        (JointKind::Prismatic, _) => "prismatic",
    };
    let (link_k, dh_k) = (format!("link_{k}"), format!("dh_frame_{k}"));
    // The link, in its joint frame J_k = F_k post_k⁻¹.
    let mut link = named("link", &link_k);
    if b.mass > 0.0 {
        let post_r = post.rotation.to_rotation_matrix().into_inner();
        let in_joint = b.transformed(&post_r, &post.translation.vector);
        let (c, t) = (in_joint.com, in_joint.inertia);
        link.push(
            Element::new("inertial")
                .child(Element::new("origin").attr("xyz", three(c.x, c.y, c.z)).attr("rpy", "0 0 0"))
                .child(Element::new("mass").attr("value", num(in_joint.mass)))
                .child(
                    Element::new("inertia")
                        .attr("ixx", num(t[(0, 0)]))
                        .attr("ixy", num(t[(0, 1)]))
                        .attr("ixz", num(t[(0, 2)]))
                        .attr("iyy", num(t[(1, 1)]))
                        .attr("iyz", num(t[(1, 2)]))
                        .attr("izz", num(t[(2, 2)])),
                ),
        );
    }
    let link = link.children(geometry);
    let mut joint = named("joint", &format!("joint_{k}"))
        .attr("type", kind)
        .children(parent_child(&parent, &link_k))
        .child(origin(joint_origin))
        .child(Element::new("axis").attr("xyz", "0 0 1"));
    if kind != "continuous" {
        let (lo, hi) = if limited { (lim.lower, lim.upper) } else { (-1.0e3, 1.0e3) };
        joint.push(
            Element::new("limit")
                .attr("lower", num(lo))
                .attr("upper", num(hi))
                .attr("effort", num(DEFAULT_EFFORT))
                .attr("velocity", num(DEFAULT_VELOCITY)),
        );
    }
    // The DH frame F_k on a fixed joint.
    let dh_joint = named("joint", &format!("{dh_k}_fixed"))
        .attr("type", "fixed")
        .children(parent_child(&link_k, &dh_k))
        .child(origin(&post));
    [link, joint, named("link", &dh_k), dh_joint]
}

/// A user's chain for `cargo xtask urdf chain --design FILE`: a chain file of
/// [`crate::chain::ChainSpec`] (under `[chain]`) and one [`LinkInertia`] per joint (under
/// `[[inertia]]`: `mass`, `com = [x, y, z]`, `inertia` = the 9 entries, column-major).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChainDesign {
    /// The DH chain and its limits.
    pub chain: ChainSpec,
    /// The links' inertial parameters in their DH frames; omitted: all massless.
    #[serde(default)]
    pub inertia: Vec<LinkInertia>,
}

/// The URDF text of a user's chain file: its chain (1 to [`MAX_JOINTS`] joints, through
/// [`ChainSpec::links_and_limits`]), and its inertias (all massless if none are given), the robot
/// named after the chain.
pub fn chain_design_urdf(design: &ChainDesign) -> Result<String> {
    let (links, limits) = design.chain.links_and_limits()?;
    let inertia =
        if design.inertia.is_empty() { vec![LinkInertia::ZERO; links.len()] } else { design.inertia.clone() };
    to_urdf(&links, &inertia, &limits, &design.chain.name)
}

#[cfg(test)]
mod tests {
    use super::*;
    use kin_core::dh::{DhConvention, DhParams};

    #[test]
    fn every_link_has_visual_and_collision_geometry_to_the_next_joint() {
        let link = |a: f64, d: f64| DhLink {
            params: DhParams::new(a, 0.0, d, 0.0),
            joint: JointKind::Revolute,
            convention: DhConvention::Standard,
        };
        let links = [link(0.0, 0.0), link(0.3, 0.0), link(0.25, 0.1)];
        let limits = [JointLimits::new(-1.0, 1.0).unwrap(); 3];
        let text = to_urdf(&links, &[LinkInertia::ZERO; 3], &limits, "three").unwrap();
        // Link 1 ends where joint 2 starts (coincident joints: a sphere only); link 2 at joint
        // 3's origin, a = 0.3 along and d = 0.1 up; link 3 at its DH frame, a = 0.25 along. The
        // radius is 0.08 of the longest.
        assert_eq!(text.matches("<visual>").count(), 5);
        assert_eq!(text.matches("<collision>").count(), 5);
        let longest = 0.1f64.sqrt();
        let r = num(VISUAL_RADIUS_FRACTION * longest);
        assert!(text.contains(&format!("<cylinder radius=\"{r}\" length=\"{}\"/>", num(longest))), "{text}");
        assert!(text.contains(&format!("<cylinder radius=\"{r}\" length=\"0.25\"/>")), "{text}");
        assert!(text.contains("<material name=\"link\"><color rgba=\"0.8 0.6 0.5 1\"/></material>"));
    }
}
