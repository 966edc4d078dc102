//! Lenarčič et al.'s parallel shoulder as MuJoCo MJCF ([`export`], [`model`]) and its spanning
//! tree as URDF ([`urdf`]), from the general pieces of `workspace_sweep::export`.
//!
//! **Structure** (names are the contract, README.md "Simulators"):
//! * `base` (fixed): the base plate, the central leg's housing along z (Eq. 7: the central leg
//!   is `(0, 0, l0)`), the sites `base_b1..base_b3` at b_i (Eqs. 8-10);
//! * `leg0_rod`, on the slide `leg0_slide` along the base z (its value is l0), carrying
//!   * `platform` on the ball joint `platform_ball` at C = (0, 0, l0), with the sites
//!     `platform_p1..platform_p3` at p_i (Eqs. 8-10, platform frame with origin C) and
//!     `platform_centre` at G = C + R (0, 0, a);
//! * `leg1..leg3`: telescopic legs ([`Leg`]) with their ball joints `leg{i}_ball` at
//!   b_i and slides `leg{i}_slide` (value l_i of Eq. 12), tips tied to `platform_p{i}` by the
//!   equality constraints `leg{i}_closure`;
//! * position actuators `l0..l3` on the four slides: control = leg length.
//!
//! The default configuration is the workspace's neutral pose (φ_F, φ_A, φ_R) = (0, 0, φ_R0):
//! every body is placed there, so `qpos0` is assembled, and it is the keyframe `home`; the
//! keyframes `tilt_az0`, `tilt_az90`, `tilt_az180`, `tilt_az270` (the largest inclination at four
//! azimuths, φ_R0) and `rotation_min`, `rotation_max` (upright, φ_R at the ends of Tb. 3's s_R
//! range) are the workspace's extremes. Gravity is along −x of the base, the paper's vertical
//! axis (x is the axis of flexion-extension, "about the vertical axis", Sec. 1; the base mounted
//! upright, without `serial::BaseMounting`'s π/12 tilt): the `base` body is turned by −π/2 about
//! y under a z-up world ([`world_t_base`]), so the base's x is the world's z and the floor is
//! level.
//!
//! The model is in metres: a design in units of h (`h = 1`, the default of design files and
//! [`Design::default`]) is built at the physical model's size ([`physical`]).
//!
//! ```
//! let e = parallel_shoulder::mjcf::export(&parallel_shoulder::design::Design::default(), 5).unwrap();
//! assert!(e.mjcf.contains("<joint name=\"platform_ball\" type=\"ball\"/>"));
//! assert_eq!(e.reference.unwrap()["static"].as_array().unwrap().len(), 5);
//! ```

use nalgebra::{Isometry3, Rotation3, Vector3};
use serde_json::{Value, json};
use workspace_sweep::export::leg::Leg;
use workspace_sweep::export::mjcf::{
    self as scene, Key, arr, capsule, closed_loop_option, cylinder_inertial, header, position, quat, site,
};
use workspace_sweep::export::xml::Element;
use workspace_sweep::export::{Export, ExportError, GRAVITY, check_poses, commanded};

use crate::design::{Design, Mechanism, PHYSICAL_MODEL_H_M};
use crate::inverse::PlatformAngles;
use crate::workspace::{WorkspaceGrid, random_pose, tilt_to_angles};

/// Seeds of the reference poses (static and dynamic sets are disjoint streams).
pub const STATIC_SEED: u64 = 14;
/// Seed of the commanded poses of the dynamic check.
pub const DYNAMIC_SEED: u64 = 1014;

/// The solver settings, chosen so that the closure error stays small and the platform neither
/// sags nor snaps into a mirror assembly (`sim/check_closed_loop.py` measures both):
/// * timestep 0.5 ms with the `implicitfast` integrator (stable with the stiff actuators);
/// * the Newton solver, 100 iterations, tolerance 1e-12;
/// * equality constraints stiff: `solref = "0.002 1"` (2 ms time constant, critically damped,
///   the smallest MuJoCo recommends at this timestep: 2 × 2 timesteps) and `solimp = "0.9999
///   0.9999 0.001"` (impedance 0.9999: the constraint takes 99.99 % of the correction);
/// * actuators `kp` = [`ACTUATOR_KP`], `kv` = [`ACTUATOR_KV`] on slides with [`ARMATURE`]:
///   stiff enough that gravity turns the platform by < 2e-4 rad (the legs' length errors are
///   ~1e-6 m and the orientation moves ~100 rad per metre of leg error), overdamped so that it
///   settles within ~10 ms of the end of the commanded ramp. With MuJoCo's default softness
///   (solref 0.02, solimp 0.9 0.95) the closures open by ~2 mm and the platform ends 0.13 rad off.
pub const TIMESTEP: f64 = 0.0005;
/// Position gain of the leg actuators (force per unit of length error).
pub const ACTUATOR_KP: f64 = 5.0e5;
/// Velocity gain of the leg actuators (force per unit of length rate).
pub const ACTUATOR_KV: f64 = 2000.0;
/// `solref` of the loop closures ([`scene::CLOSURE_SOLREF`]).
pub const SOLREF: [f64; 2] = scene::CLOSURE_SOLREF;
/// `solimp` of the loop closures ([`scene::CLOSURE_SOLIMP`]).
pub const SOLIMP: [f64; 5] = scene::CLOSURE_SOLIMP;

/// The slides' armature (kg): the reflected inertia of a leg's drive (a ball screw and its
/// motor); it keeps the stiff position loop stable at [`TIMESTEP`].
pub const ARMATURE: f64 = 1.0;

/// The plates' thickness, as a fraction of h (the platform's radius is 1.2 r_P, the base's
/// 1.15 r_B).
pub const PLATE: f64 = 0.04;

/// The legs' housing radius, as a fraction of h (the rods are 0.6 of it).
pub const LEG_RADIUS: f64 = 0.03;

/// Density of every part (kg per length unit³): 1000, printed plastic or water, in metres.
pub const DENSITY: f64 = 1000.0;

/// The mechanism and what the model needs of it.
struct Shoulder {
    m: Mechanism,
    /// The four legs' ranges for the actuators: l0 in [l0min, l0max] (Eqs. 5-6), l1..l3 the
    /// extremes over the workspace (`Mechanism::survey` on a 9 x 24 x 9 grid).
    ranges: [(f64, f64); 4],
}

/// One pose of the model: the platform rotation, the central length, the outer leg vectors.
struct PoseValues {
    /// The platform's angles (φ_F, φ_A, φ_R).
    angles: [f64; 3],
    /// The rotation `Rx Ry Rz` of Eq. (11).
    rotation: Rotation3<f64>,
    /// l0..l3.
    lengths: [f64; 4],
    /// The outer legs' vectors b_i -> C + R p_i (Eq. 7).
    vectors: [Vector3<f64>; 3],
}

impl Shoulder {
    /// The mechanism of a design (at its own size).
    fn new(design: &Design) -> Result<Self, ExportError> {
        let m = design.build().map_err(ExportError::design)?;
        let grid = WorkspaceGrid::new(9, 24, 9).map_err(ExportError::design)?;
        let s = m.survey(&grid);
        let ranges = [
            (m.l0_min(), m.l0_max()),
            (s.leg_min[1], s.leg_max[1]),
            (s.leg_min[2], s.leg_max[2]),
            (s.leg_min[3], s.leg_max[3]),
        ];
        Ok(Self { m, ranges })
    }

    /// h, a, r_B, the base points b_i and the platform points p_i.
    fn geometry(&self) -> (f64, f64, [Vector3<f64>; 3], [Vector3<f64>; 3]) {
        (self.m.h(), self.m.a(), *self.m.base_points(), *self.m.platform_points())
    }

    /// The inverse kinematics (Eqs. 7-14) of a pose (`label` names it in an error).
    fn pose(&self, angles: [f64; 3], label: &str) -> Result<PoseValues, ExportError> {
        let legs = self
            .m
            .inverse(&PlatformAngles::new(angles[0], angles[1], angles[2]))
            .map_err(ExportError::at_pose(label))?;
        Ok(PoseValues { angles, rotation: legs.rotation, lengths: legs.actuators(), vectors: legs.vectors })
    }

    /// The neutral pose (0, 0, φ_R0).
    fn neutral(&self) -> Result<PoseValues, ExportError> {
        self.pose([0.0, 0.0, self.m.phi_r0()], "neutral")
    }

    /// Pose `index` of the random stream `seed` over the workspace.
    fn random(&self, seed: u64, index: u64, label: &str) -> Result<PoseValues, ExportError> {
        self.pose(random_pose(&self.m, seed, index).to_array(), label)
    }

    /// The keyframes' poses (see the module doc): `home` and the workspace's extremes.
    fn key_poses(&self) -> Result<Vec<(String, PoseValues)>, ExportError> {
        let (phi, r0) = (self.m.workspace_inclination_max(), self.m.phi_r0());
        let (r_min, r_max) = self.m.workspace_rotation_range();
        let mut out = vec![("home".to_string(), self.neutral()?)];
        for az in [0, 90, 180, 270] {
            let name = format!("tilt_az{az}");
            let label = format!("keyframe {name}");
            let a =
                tilt_to_angles(phi, f64::from(az).to_radians(), r0).map_err(ExportError::at_pose(&label))?;
            out.push((name, self.pose(a.to_array(), &label)?));
        }
        out.push(("rotation_min".into(), self.pose([0.0, 0.0, r_min], "keyframe rotation_min")?));
        out.push(("rotation_max".into(), self.pose([0.0, 0.0, r_max], "keyframe rotation_max")?));
        Ok(out)
    }

    /// The assembly our direct kinematics marks as the workspace one for the lengths
    /// `[l0, l1, l2, l3]`, and the number of real assemblies.
    fn workspace_assembly(
        &self,
        lengths: [f64; 4],
        label: &str,
    ) -> Result<(Rotation3<f64>, usize), ExportError> {
        let dk = self.m.direct(lengths).map_err(ExportError::at_pose(label))?;
        let one = dk.unique_in_workspace().ok_or_else(|| ExportError::PoseNotFound {
            pose: label.into(),
            reason: "the direct kinematics has no unique workspace assembly",
        })?;
        Ok((one.rotation, dk.len()))
    }
}

fn widen((lo, hi): (f64, f64), fraction: f64) -> (f64, f64) {
    let w = fraction * (hi - lo);
    (lo - w, hi + w)
}

/// The actuators' control range: the legs' ranges widened by this fraction of the stroke on each
/// side (the survey's grid can miss an extreme between its samples).
pub const CTRL_MARGIN: f64 = 0.01;
/// The slides' joint range: widened by this fraction (a limit engaging in simulation would fight
/// the actuator).
pub const JOINT_MARGIN: f64 = 0.05;

/// The three outer legs, placed at the neutral pose `n`.
fn outer_legs(s: &Shoulder, n: &PoseValues) -> Vec<Leg> {
    let (h, _, b, _) = s.geometry();
    let joint = s.ranges.map(|r| widen(r, JOINT_MARGIN));
    // Housing and rod each as long as the shortest leg: they overlap at every length because
    // the overlap of Eq. (23), 2 l_min - l_max, is positive for the paper's design.
    let part = (1.0 - 2.0 * CTRL_MARGIN) * s.ranges[1..].iter().map(|r| r.0).fold(f64::INFINITY, f64::min);
    (0..3)
        .map(|i| Leg {
            name: format!("leg{}", i + 1),
            anchor: b[i],
            neutral: n.vectors[i],
            range: joint[i + 1],
            part_length: part,
            radius: LEG_RADIUS * h,
            density: DENSITY,
            armature: ARMATURE,
        })
        .collect()
}

/// The platform on its ball joint at C, placed at the neutral rotation.
fn platform_body(s: &Shoulder, n: &PoseValues) -> Element {
    let (h, a, _, p) = s.geometry();
    let r_leg = LEG_RADIUS * h;
    let r_p = p[0].xy().norm();
    let plate = PLATE * h;
    let (platform_inertial, _) = cylinder_inertial(DENSITY, 1.2 * r_p, plate, [0.0, 0.0, a]);
    let mut platform = Element::new("body")
        .attr("name", "platform")
        .nums("quat", &quat(&n.rotation))
        .child(platform_inertial)
        .child(Element::new("joint").attr("name", "platform_ball").attr("type", "ball"))
        .child(
            Element::new("geom")
                .attr("name", "platform_plate")
                .attr("type", "cylinder")
                .nums("pos", &[0.0, 0.0, a])
                .nums("size", &[1.2 * r_p, 0.5 * plate])
                .attr("rgba", "0.8 0.5 0.2 0.8"),
        )
        .child(capsule("platform_link", [0.0, 0.0, 0.0], [0.0, 0.0, a], 0.5 * r_leg, "0.8 0.5 0.2 1"))
        .child(site("platform_centre", [0.0, 0.0, a], r_leg));
    for (i, pi) in p.iter().enumerate() {
        platform.push(site(&format!("platform_p{}", i + 1), arr(pi), 0.5 * r_leg));
    }
    platform
}

/// The central leg's rod on its slide along the base z (Eq. 7), carrying the platform.
fn central_rod(s: &Shoulder, n: &PoseValues) -> Element {
    let r_leg = LEG_RADIUS * s.geometry().0;
    let range = widen(s.ranges[0], JOINT_MARGIN);
    let (l0n, part) = (n.lengths[0], s.ranges[0].0);
    let (rod_inertial, _) = cylinder_inertial(DENSITY, 0.6 * r_leg, part, [0.0, 0.0, -0.5 * part]);
    Element::new("body")
        .attr("name", "leg0_rod")
        .nums("pos", &[0.0, 0.0, l0n])
        .child(rod_inertial)
        .child(
            Element::new("joint")
                .attr("name", "leg0_slide")
                .attr("type", "slide")
                .attr("axis", "0 0 1")
                .num("ref", l0n)
                .nums("range", &[range.0, range.1])
                .num("armature", ARMATURE),
        )
        .child(capsule("leg0_rod", [0.0, 0.0, -part], [0.0, 0.0, 0.0], 0.6 * r_leg, "0.75 0.75 0.8 1"))
        .child(platform_body(s, n))
}

/// `world_T_base`: the base turned by −π/2 about y, so that its x (the paper's vertical) is the
/// world's z.
pub fn world_t_base() -> Isometry3<f64> {
    Isometry3::rotation(Vector3::y() * -core::f64::consts::FRAC_PI_2)
}

/// The fixed base: plate, the central leg's housing, the sites b_i, and every leg.
fn base_body(s: &Shoulder, n: &PoseValues, legs: &[Leg]) -> Result<Element, ExportError> {
    let (h, _, b, _) = s.geometry();
    let r_leg = LEG_RADIUS * h;
    let plate = PLATE * h;
    let r_base = 1.15 * b[0].norm();
    let (_, base_mass) = cylinder_inertial(DENSITY, r_base, plate, [0.0; 3]);
    let mut base = Element::new("body")
        .attr("name", "base")
        .nums("quat", &quat(&world_t_base().rotation.to_rotation_matrix()))
        .child(scene::fixed_inertial(base_mass, r_base, [0.0, 0.0, -0.5 * plate]))
        .child(
            Element::new("geom")
                .attr("name", "base_plate")
                .attr("type", "cylinder")
                .nums("pos", &[0.0, 0.0, -0.5 * plate])
                .nums("size", &[r_base, 0.5 * plate])
                .attr("rgba", "0.5 0.5 0.5 1"),
        )
        .child(capsule("leg0_housing", [0.0; 3], [0.0, 0.0, s.ranges[0].0], r_leg, "0.3 0.4 0.6 1"));
    for (i, bi) in b.iter().enumerate() {
        base.push(site(&format!("base_b{}", i + 1), arr(bi), 0.5 * r_leg));
    }
    base.push(central_rod(s, n));
    for leg in legs {
        base.push(leg.body()?);
    }
    Ok(base)
}

/// The MJCF model of a shoulder.
fn model_of(s: &Shoulder) -> Result<Element, ExportError> {
    let h = s.geometry().0;
    let n = s.neutral()?;
    let legs = outer_legs(s, &n);
    let wtb = world_t_base();
    let option = closed_loop_option(TIMESTEP, &(wtb.rotation * Vector3::new(-GRAVITY, 0.0, 0.0)));
    let mut root = header(
        "lenarcic_parallel_shoulder",
        "Lenarcic, Stanisic, Parenti-Castelli: the 4-DOF parallel shoulder, generated by `cargo xtask mjcf lenarcic`. \
         Lengths in the design's unit (h = 0.17: metres); actuators l0..l3 take leg lengths.",
        option,
        vec![Element::new("equality").nums("solref", &SOLREF).nums("solimp", &SOLIMP)],
    );
    let centre = wtb * nalgebra::Point3::new(0.0, 0.0, 0.5 * h);
    root.push(Element::new("statistic").num("extent", 2.0 * h).nums("center", &arr(&centre.coords)));
    root.push(scene::visual());
    root.push(Element::new("asset").children(scene::floor_assets()));
    // The floor 0.1 h below the lowest part at any pose: the base plate reaches 1.15 r_B from
    // the base's axis, the platform's rim a + 1.2 r_P from C, which is on that axis.
    let (_, a, b, p) = s.geometry();
    let low = (1.15 * b[0].norm()).max(a.abs() + 1.2 * p[0].xy().norm()) + 0.1 * h;
    root.push(
        Element::new("worldbody")
            .children(scene::floor_and_lights(-low, 4.0 * h))
            .child(scene::mount(base_body(s, &n, &legs)?)),
    );
    root.push(
        Element::new("equality")
            .children(legs.iter().enumerate().map(|(i, l)| l.closure(&format!("platform_p{}", i + 1)))),
    );
    let ctrl = s.ranges.map(|r| widen(r, CTRL_MARGIN));
    root.push(Element::new("actuator").children(ctrl.iter().enumerate().map(|(i, r)| {
        position(&format!("l{i}"), &format!("leg{i}_slide"), ACTUATOR_KP, ACTUATOR_KV, [r.0, r.1])
    })));
    let mut keys = Vec::new();
    for (name, p) in s.key_poses()? {
        keys.push(Key::from_json(&name, &qpos(s, &p)?, p.lengths.to_vec())?);
    }
    let keyframe = scene::keyframes(&root, &keys)?;
    root.push(keyframe);
    Ok(root)
}

/// Every joint value of a pose, by joint name (ball joints as `[w, x, y, z]`).
fn qpos(s: &Shoulder, pose: &PoseValues) -> Result<Value, ExportError> {
    let n = s.neutral()?;
    let mut q = serde_json::Map::new();
    q.insert("leg0_slide".into(), json!([pose.lengths[0]]));
    q.insert("platform_ball".into(), json!(quat(&(n.rotation.inverse() * pose.rotation))));
    for (leg, v) in outer_legs(s, &n).iter().zip(&pose.vectors) {
        let (ball, len) = leg.qpos(v)?;
        q.insert(leg.ball(), json!(ball));
        q.insert(leg.slide(), json!([len]));
    }
    Ok(Value::Object(q))
}

fn ctrl(lengths: &[f64; 4]) -> Value {
    json!({ "l0": lengths[0], "l1": lengths[1], "l2": lengths[2], "l3": lengths[3] })
}

/// The design at a physical size: a simulator needs one, so a design in units of h (`h = 1`,
/// the design files' default and [`Design::default`]'s) becomes the physical model's size
/// h = [`PHYSICAL_MODEL_H_M`] m; any other h is taken as metres.
///
/// ```
/// use parallel_shoulder::design::{Design, PHYSICAL_MODEL_H_M};
/// assert_eq!(parallel_shoulder::mjcf::physical(Design::default()), Design::physical_model());
/// assert_eq!(parallel_shoulder::mjcf::physical(Design { h: 0.3, ..Design::default() }).h, 0.3);
/// ```
pub fn physical(d: Design) -> Design {
    if d.h == 1.0 { Design { h: PHYSICAL_MODEL_H_M, ..d } } else { d }
}

/// The MJCF model alone, as an element tree (the design at its [`physical`] size).
pub fn model(design: &Design) -> Result<Element, ExportError> {
    model_of(&Shoulder::new(&physical(*design))?)
}

/// The URDF of the model's spanning tree, the cut joints as `loop_closure` elements
/// (`workspace_sweep::export::urdf::urdf_of` of [`model`]).
pub fn urdf(design: &Design) -> Result<String, ExportError> {
    workspace_sweep::export::urdf::urdf_of(&model(design)?)
}

/// The model, and `poses` static poses plus `poses / 5` commanded ones (at least one). The
/// model is in metres: the design is built at its [`physical`] size. The masses, gains and
/// armature are chosen for the physical model's size.
///
/// Errors: `poses` above [`workspace_sweep::export::MAX_POSES`], a design that does not
/// build, a pose the kinematics cannot solve, a non-finite number in the output.
pub fn export(design: &Design, poses: usize) -> Result<Export, ExportError> {
    check_poses(poses)?;
    let d = physical(*design);
    let s = Shoulder::new(&d)?;
    let mjcf = model_of(&s)?.to_document();
    if poses == 0 {
        return Export { mjcf, reference: None }.checked(NAME);
    }
    let mut statics = Vec::with_capacity(poses);
    for i in 0..poses as u64 {
        let p = s.random(STATIC_SEED, i, &format!("static {i}"))?;
        statics.push(json!({
            "angles": p.angles, "ctrl": ctrl(&p.lengths), "bodies": { "platform": quat(&p.rotation) },
            "qpos": qpos(&s, &p)?,
        }));
    }
    let mut dynamics = Vec::new();
    for i in 0..commanded(poses) as u64 {
        let label = format!("commanded {i}");
        let p = s.random(DYNAMIC_SEED, i, &label)?;
        let (r, assemblies) = s.workspace_assembly(p.lengths, &label)?;
        dynamics.push(json!({
            "angles": p.angles, "ctrl": ctrl(&p.lengths), "bodies": { "platform": quat(&r) },
            "assemblies": assemblies,
        }));
    }
    let reference = json!({
        "model": "lenarcic",
        "h": d.h,
        "frame_body": "base",
        "closures": [["leg1_tip", "platform_p1"], ["leg2_tip", "platform_p2"], ["leg3_tip", "platform_p3"]],
        "actuators": ["l0", "l1", "l2", "l3"],
        "ranges": s.ranges.map(|r| [r.0, r.1]),
        "static": statics,
        "dynamic": dynamics,
    });
    Export { mjcf, reference: Some(reference) }.checked(NAME)
}

/// The model's name in errors.
const NAME: &str = "parallel-shoulder";
