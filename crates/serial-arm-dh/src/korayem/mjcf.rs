//! Korayem's arm as MuJoCo MJCF ([`export`], [`model`]): the serial chain of the matrices (3-1)
//! with de Leva's inertias ([`super::anthropometry`]) and the ranges (4-1), from the general
//! pieces of `workspace_sweep::export`.
//!
//! **Frames.** As in the URDF export, body `link_k` carries the *joint frame* J_k of
//! [`crate::dynamics`] (z = joint k's axis through its origin) and each DH frame
//! F_k = J_k · post_k is a site `dh_frame_k` (`dh_frame_6` is the wrist). The body placements are
//! the relative joint frames at q = 0, `J_{k-1}(0)⁻¹ J_k(0)` with `J_k(0) = F_k(0) post_k⁻¹`, so the
//! hinge `joint_k`'s value is θ_k itself. Korayem's base z points along the hanging arm (gravity
//! +z, docs/errata.md): the `base` body is turned by π about x under a z-up world whose gravity
//! is (0, 0, −g), which is +z·g in the base.
//!
//! **Comparable dynamics.** No armature, damping, friction loss or joint stiffness is written, so
//! `mj_inverse` is RNEA and MuJoCo's `qM` is the CRBA mass matrix, with the joint limits' constraints
//! disabled for the comparison (`sim/check_korayem.py` sets `mjDSBL_CONSTRAINT`). MuJoCo refuses
//! moving bodies without mass, and links 1-4 are massless in our model (de Leva's segments sit
//! on links 5 and 6): they get [`MUJOCO_MIN_LINK_MASS`] kg and kg m², which changes the mass matrix
//! by at most ~1e-14 and the torques by ~1e-13 N m, far below the checks' tolerances.
//!
//! ```
//! let e = serial_arm_dh::korayem::mjcf::export(&serial_arm_dh::korayem::Design::default(), 3).unwrap();
//! assert_eq!(e.mjcf.matches("type=\"hinge\"").count(), 6);
//! assert_eq!(e.reference.unwrap()["states"].as_array().unwrap().len(), 3);
//! ```

use nalgebra::{Isometry3, SMatrix, SVector, Vector3};
use serde_json::{Value, json};
use workspace_sweep::export::mjcf::{self as scene, Key, arr, body_at, capsule, header, quat};
use workspace_sweep::export::xml::Element;
use workspace_sweep::export::{Export, ExportError, check_poses};

use super::Design as KorayemDesign;
use super::anthropometry::korayem_dynamic_chain_with;
use crate::dynamics::{DynamicChain, split_dh_link};
use crate::workspace::Torso;

/// Mass (kg) and principal moments (kg m²) given to the links our model has massless: the least
/// MuJoCo accepts is 1e-15 (`mjMINVAL`).
pub const MUJOCO_MIN_LINK_MASS: f64 = 1e-14;

/// The home pose lies this far (deg) inside every joint range: Table 2's base position with each
/// joint clamped to `[lower + inset, upper - inset]`.
pub const HOME_INSET_DEG: f64 = 10.0;

/// Table 2's base position (rad).
pub fn table2_base() -> SVector<f64, 6> {
    SVector::from_fn(|k, _| super::BASE_POSITION_DEG[k].to_radians())
}

/// Seed of the random states.
pub const SEED: u64 = 14;
/// Joint rates and accelerations of the random states are uniform in ±this (rad/s, rad/s²).
pub const RATE_MAX: f64 = 2.0;

/// The arm with its inertias and limits.
struct Arm {
    chain: DynamicChain<6>,
    limits: [(f64, f64); 6],
    torso: Torso,
}

impl Arm {
    /// Korayem's arm for a [`KorayemDesign`] (its lengths, subject and torso; a general
    /// `chain` is refused: the model hangs de Leva's segments on Korayem's links).
    fn new(d: &KorayemDesign) -> Result<Self, ExportError> {
        if !d.is_korayem_arm() {
            return Err(ExportError::design(crate::error::ArmError::InvalidChain {
                reason: format!("the Korayem MJCF {}", super::design::NEEDS_KORAYEM_ARM),
            }));
        }
        let chain = korayem_dynamic_chain_with(&d.geometry, &d.body).map_err(ExportError::design)?;
        let limits = super::limits().map(|l| (l.lower, l.upper));
        Ok(Self { chain, limits, torso: d.torso })
    }

    /// Joint frames J_k(q) in the base frame, and post_k (J_k to F_k), for k = 1..6.
    fn joint_frames(&self, q: &SVector<f64, 6>) -> ([Isometry3<f64>; 6], [Isometry3<f64>; 6]) {
        let f = self.chain.frames(q);
        let post: [Isometry3<f64>; 6] = core::array::from_fn(|k| split_dh_link(&self.chain.links()[k]).1);
        (core::array::from_fn(|k| f[k] * post[k].inverse()), post)
    }

    /// The DH frames F_k(q) in the base frame.
    fn dh_frames(&self, q: &SVector<f64, 6>) -> [Isometry3<f64>; 6] {
        self.chain.frames(q)
    }

    /// Inertia of link k in its joint frame: mass, centre of mass, tensor about it.
    fn link_inertia(&self, k: usize, post: &Isometry3<f64>) -> (f64, Vector3<f64>, nalgebra::Matrix3<f64>) {
        let r = post.rotation.to_rotation_matrix().into_inner();
        let b = self.chain.inertia()[k].transformed(&r, &post.translation.vector);
        (b.mass, b.com, b.inertia)
    }

    /// Our RNEA torques and CRBA mass matrix.
    fn dynamics(
        &self,
        q: &SVector<f64, 6>,
        qd: &SVector<f64, 6>,
        qdd: &SVector<f64, 6>,
        label: &str,
    ) -> Result<(SVector<f64, 6>, SMatrix<f64, 6, 6>), ExportError> {
        let tau = self.chain.inverse_dynamics(q, qd, qdd, None).map_err(ExportError::at_pose(label))?;
        let h = self.chain.mass_matrix(q).map_err(ExportError::at_pose(label))?;
        Ok((tau, h))
    }

    fn gravity(&self) -> Vector3<f64> {
        self.chain.gravity()
    }

    /// The home pose (see the module doc).
    fn home(&self) -> SVector<f64, 6> {
        let inset = HOME_INSET_DEG.to_radians();
        let base = table2_base();
        SVector::from_fn(|k, _| base[k].clamp(self.limits[k].0 + inset, self.limits[k].1 - inset))
    }

    /// The chain's length: joint to joint and on to the wrist, at the home pose (a bound of the
    /// arm's reach from the shoulder).
    fn length(&self) -> f64 {
        let (j, post) = self.joint_frames(&self.home());
        let links: f64 =
            j.windows(2).map(|w| (w[1].translation.vector - w[0].translation.vector).norm()).sum();
        links + j[0].translation.vector.norm() + post[5].translation.vector.norm()
    }
}

/// `world_T_base`: the base turned by π about x, so that the world's z is up.
pub fn world_t_base() -> Isometry3<f64> {
    Isometry3::rotation(Vector3::x() * core::f64::consts::PI)
}

fn torso_mesh(t: &Torso) -> Element {
    let mut v = Vec::new();
    for z in [t.z_min_m, t.z_max_m] {
        for k in 0..32 {
            let a = core::f64::consts::TAU * k as f64 / 32.0;
            v.extend([t.centre_x_m + t.semi_axis_x_m * a.cos(), t.centre_y_m + t.semi_axis_y_m * a.sin(), z]);
        }
    }
    Element::new("mesh").attr("name", "torso").nums("vertex", &v)
}

/// Body `link_{k+1}`: its placement at the home pose, inertia, hinge, the link's capsule and its DH
/// frame's site (joint frames `j`, `post_k` as in [`Arm::joint_frames`]).
fn link_body(
    arm: &Arm,
    k: usize,
    j: &[Isometry3<f64>; 6],
    post: &[Isometry3<f64>; 6],
    home: &SVector<f64, 6>,
) -> Element {
    let parent = if k == 0 { Isometry3::identity() } else { j[k - 1] };
    let (mass, com, i) = arm.link_inertia(k, &post[k]);
    let name = format!("link_{}", k + 1);
    let mut body = body_at(&name, &parent, &j[k]);
    body.push(if mass > 0.0 {
        Element::new("inertial")
            .nums("pos", &arr(&com))
            .num("mass", mass)
            .nums("fullinertia", &[i[(0, 0)], i[(1, 1)], i[(2, 2)], i[(0, 1)], i[(0, 2)], i[(1, 2)]])
    } else {
        Element::new("inertial")
            .nums("pos", &[0.0; 3])
            .num("mass", MUJOCO_MIN_LINK_MASS)
            .nums("diaginertia", &[MUJOCO_MIN_LINK_MASS; 3])
            .comment("massless in our model; MuJoCo needs some mass on a moving body")
    });
    let (lo, hi) = arm.limits[k];
    // Korayem's joint values are the DH angles themselves: the placement is at the home pose,
    // whose angle is the `ref`.
    let joint = Element::new("joint").attr("name", format!("joint_{}", k + 1)).attr("type", "hinge");
    body.push(joint.attr("axis", "0 0 1").num("ref", home[k]).nums("range", &[lo, hi]));
    // The link drawn from its joint to the next joint (or to the wrist for link 6).
    let end = if k < 5 { (j[k].inverse() * j[k + 1]).translation.vector } else { post[5].translation.vector };
    if end.norm() > 1e-9 {
        body.push(capsule(&format!("{name}_geom"), [0.0; 3], arr(&end), 0.025, "0.8 0.6 0.5 1"));
    }
    body.push(
        Element::new("site")
            .attr("name", format!("dh_frame_{}", k + 1))
            .nums("pos", &arr(&post[k].translation.vector))
            .nums("quat", &quat(&post[k].rotation.to_rotation_matrix()))
            .num("size", 0.01),
    );
    body
}

/// The MJCF model of the arm.
fn model_of(arm: &Arm) -> Result<Element, ExportError> {
    let home = arm.home();
    let (j, post) = arm.joint_frames(&home);
    let wtb = world_t_base();
    // Nest link_6 inside link_5 ... inside link_1.
    let mut chain = link_body(arm, 5, &j, &post, &home);
    for k in (0..5).rev() {
        let mut parent = link_body(arm, k, &j, &post, &home);
        parent.push(chain);
        chain = parent;
    }
    let t = &arm.torso;
    let base = Element::new("body")
        .attr("name", "base")
        .nums("quat", &quat(&wtb.rotation.to_rotation_matrix()))
        .child(scene::fixed_inertial(
            1.0,
            t.semi_axis_x_m,
            [t.centre_x_m, t.centre_y_m, 0.5 * (t.z_min_m + t.z_max_m)],
        ))
        .child(
            Element::new("geom")
                .attr("name", "torso")
                .attr("type", "mesh")
                .attr("mesh", "torso")
                .attr("rgba", "0.6 0.6 0.7 0.5"),
        )
        .child(Element::new("site").attr("name", "shoulder").num("size", 0.02))
        .child(chain);
    let g_world = wtb.rotation * arm.gravity();
    let option = Element::new("option")
        .num("timestep", 0.001)
        .nums("gravity", &arr(&g_world))
        .attr("integrator", "RK4");
    let mut root = header(
        "korayem_arm",
        "Korayem: the 6-DOF human arm (matrices (3-1), ranges (4-1), de Leva's inertias), generated by \
         `cargo xtask mjcf korayem`. Metres, radians; no armature, damping or friction.",
        option,
        vec![],
    );
    // The floor 5 cm below the lower of the hanging arm's reach and the torso (base z is down).
    let low = arm.length().max(t.z_max_m) + 0.05;
    root.push(Element::new("statistic").num("extent", low).nums("center", &[0.0, 0.0, -0.5 * low]));
    root.push(scene::visual());
    root.push(Element::new("asset").child(torso_mesh(&arm.torso)).children(scene::floor_assets()));
    root.push(
        Element::new("worldbody").children(scene::floor_and_lights(-low, 1.5)).child(scene::mount(base)),
    );
    root.push(Element::new("actuator").children((1..=6).map(|k| {
        Element::new("motor").attr("name", format!("tau_{k}")).attr("joint", format!("joint_{k}"))
    })));
    let key = |name: &str, q: SVector<f64, 6>| Key {
        name: name.into(),
        qpos: (0..6).map(|k| (format!("joint_{}", k + 1), vec![q[k]])).collect(),
        ctrl: Vec::new(),
    };
    let keyframe = scene::keyframes(&root, &[key("home", arm.home()), key("table2_base", table2_base())])?;
    root.push(keyframe);
    Ok(root)
}

fn uniform(g: &mut kin_core::so3::SplitMix64, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * g.next_f64()
}

/// One random state with our torques, mass matrix and DH frames.
fn state(arm: &Arm, index: u64) -> Result<Value, ExportError> {
    let mut g = kin_core::so3::SplitMix64::for_index(SEED, index);
    let q = SVector::<f64, 6>::from_fn(|k, _| {
        let (lo, hi) = arm.limits[k];
        uniform(&mut g, lo, hi)
    });
    let qd = SVector::<f64, 6>::from_fn(|_, _| uniform(&mut g, -RATE_MAX, RATE_MAX));
    let qdd = SVector::<f64, 6>::from_fn(|_, _| uniform(&mut g, -RATE_MAX, RATE_MAX));
    let (tau, h) = arm.dynamics(&q, &qd, &qdd, &format!("state {index}"))?;
    let frames: Vec<Value> = arm
        .dh_frames(&q)
        .iter()
        .map(|f| json!({ "pos": arr(&f.translation.vector), "quat": quat(&f.rotation.to_rotation_matrix()) }))
        .collect();
    let rows: Vec<Vec<f64>> = (0..6).map(|i| (0..6).map(|c| h[(i, c)]).collect()).collect();
    Ok(json!({
        "q": q.as_slice(), "qd": qd.as_slice(), "qdd": qdd.as_slice(),
        "tau": tau.as_slice(), "mass_matrix": rows, "dh_frames": frames,
    }))
}

/// The MJCF model alone, as an element tree. A design with a general `chain` is refused (the
/// model hangs de Leva's segments on Korayem's links).
pub fn model(design: &KorayemDesign) -> Result<Element, ExportError> {
    model_of(&Arm::new(design)?)
}

/// The model and `poses` random states (joint values, rates and accelerations uniform in the
/// ranges and ±[`RATE_MAX`], with our RNEA torques, CRBA mass matrix and DH frames).
///
/// Errors: `poses` above [`workspace_sweep::export::MAX_POSES`], a design that does not
/// build or gives a general chain, a state the dynamics refuses, a non-finite number in the
/// output.
pub fn export(design: &KorayemDesign, poses: usize) -> Result<Export, ExportError> {
    check_poses(poses)?;
    let arm = Arm::new(design)?;
    let mjcf = model_of(&arm)?.to_document();
    if poses == 0 {
        return Export { mjcf, reference: None }.checked(NAME);
    }
    let states = (0..poses as u64).map(|i| state(&arm, i)).collect::<Result<Vec<_>, _>>()?;
    let w = world_t_base();
    let reference = json!({
        "model": "korayem",
        "home": arm.home().as_slice(),
        "gravity_base": arr(&arm.gravity()),
        "world_from_base": { "pos": arr(&w.translation.vector), "quat": quat(&w.rotation.to_rotation_matrix()) },
        "joints": (1..=6).map(|k| format!("joint_{k}")).collect::<Vec<_>>(),
        "states": states,
    });
    Export { mjcf, reference: Some(reference) }.checked(NAME)
}

/// The model's name in errors.
const NAME: &str = "serial-arm-dh";
