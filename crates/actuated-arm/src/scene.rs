//! The arm as scene data for the 3D view (`cargo xtask view --mechanism suh`), from this
//! crate's kinematics only: the equivalent chain's frames ([`crate::chain::EquivalentChain::frames`],
//! Sec. IV-B), the shoulder's inverse kinematics (Sec. III-B, `S_i = R r_i^e - r_i^s`) and the
//! drives' planes (Sec. III-C, III-D).
//!
//! * **Parts**: the base and platform plates (the discs of [`crate::bodies`], set off from the
//!   attachment planes by the brackets' standoff), the shoulder actuators S1-S3 from r_i^s to
//!   R r_i^e, each a housing and a rod of half the longest stroke (so they overlap over the
//!   whole stroke), the spherical joint's ball, the base and platform posts, the chain's links
//!   e → 0 → 1 → 2 → 3 → T (upper arm, forearm, hand), the elbow's L1, L2 and the wrist's L3
//!   between their attachment points, the elbow, servo and wrist joints and the tool.
//! * **Poses**: the dexterity rotations, Algorithm 1's Haar-random rotations (seed of
//!   [`DexterityParams::default`]) that are inside the strokes, by increasing tilt, the elbow,
//!   wrist and servo mid-range. Each shows its tilt, S1-S3, L1-L3, the servo angle and the
//!   clearance of [`ShoulderBodies`]; the pair of bodies closest to each other is flagged
//!   colliding where the clearance is negative.
//! * **Cloud**: the elbow (origin of DH frame 1) over the rotations of the same stream inside
//!   the strokes, coloured by tilt and clearance: the dexterity space 𝒟 seen from the arm.
//!
//! Millimetres; the view's up is −z of s (the straight arm hangs along +z, gravity +z).

use kin_core::so3::random_rotation;
use nalgebra::{Isometry3, Point3, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3};
use workspace_sweep::figure::Resolution;
use workspace_sweep::scene::{Cloud, Number, PartKind, Pose, Scene, SceneError, Shape};

use crate::arm::{Arm, JointAngles};
use crate::bodies::{BodyPair, ShoulderBodies};
use crate::design::{Design, DriveDesign};
use crate::dexterity::{DexterityParams, tilt};

fn err(e: impl core::fmt::Display) -> SceneError {
    SceneError::model(e)
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Poses and cloud draws at a resolution: (poses, rotations drawn for the cloud).
pub fn counts(res: Resolution) -> (usize, usize) {
    res.pick((12, 2_000), (36, 20_000))
}

/// The most draws of the stream searched for the poses inside the strokes.
pub const MAX_DRAWS: u64 = 100_000;

const PART_NAMES: [(&str, PartKind); 21] = [
    ("base plate", PartKind::Plate),
    ("platform plate", PartKind::Plate),
    ("S1 housing", PartKind::ActuatorHousing),
    ("S2 housing", PartKind::ActuatorHousing),
    ("S3 housing", PartKind::ActuatorHousing),
    ("S1 rod", PartKind::ActuatorRod),
    ("S2 rod", PartKind::ActuatorRod),
    ("S3 rod", PartKind::ActuatorRod),
    ("spherical joint", PartKind::Joint),
    ("base post", PartKind::Link),
    ("platform post", PartKind::Link),
    ("upper arm e-0", PartKind::Link),
    ("upper arm 0-1", PartKind::Link),
    ("forearm 1-2", PartKind::Link),
    ("forearm 2-3", PartKind::Link),
    ("hand 3-T", PartKind::Tool),
    ("elbow L1", PartKind::Leg),
    ("elbow L2", PartKind::Leg),
    ("wrist L3", PartKind::Leg),
    ("elbow joint", PartKind::Joint),
    ("wrist joint", PartKind::Joint),
];

/// The arm's configuration of one pose.
#[derive(Debug, Clone, Copy)]
struct Config {
    joints: JointAngles,
    elbow: f64,
    servo: f64,
    wrist: f64,
}

/// The scene of a design (see the module doc).
///
/// ```
/// use actuated_arm::{design::Design, scene::scene};
/// let s = scene(&Design::default(), workspace_sweep::figure::Resolution::Snapshot)?;
/// assert_eq!(s.parts().len(), 21);
/// assert_eq!(s.poses().len(), 12);
/// # Ok::<(), workspace_sweep::scene::SceneError>(())
/// ```
///
/// Errors: a design that does not build ([`Arm::new`], [`ShoulderBodies::new`]), fewer
/// rotations inside the strokes than poses among the first [`MAX_DRAWS`].
pub fn scene(design: &Design, res: Resolution) -> Result<Scene, SceneError> {
    let arm = Arm::new(design).map_err(err)?;
    let bodies = ShoulderBodies::new(&design.shoulder, &design.bodies).map_err(err)?;
    let (n_poses, n_draws) = counts(res);
    let mut s =
        Scene::new("Suh, Deacon and Keller: closed-loop anthropomorphic arm", "mm", [0.0, 0.0, -1.0])?;
    for (name, kind) in PART_NAMES {
        s.add_part(name, kind)?;
    }
    for (k, r) in pose_rotations(&arm, n_poses)?.iter().enumerate() {
        let c = config(&arm, *r)?;
        s.push_pose(pose(&arm, &bodies, &format!("dexterity rotation {}", k + 1), &c)?)?;
    }
    s.push_cloud(cloud(&arm, &bodies, n_draws)?)?;
    Ok(s)
}

/// The first `n` rotations of Algorithm 1's stream inside the strokes, by increasing tilt.
fn pose_rotations(arm: &Arm, n: usize) -> Result<Vec<Rotation3<f64>>, SceneError> {
    let seed = DexterityParams::default().seed;
    let mut out = Vec::with_capacity(n);
    for i in 0..MAX_DRAWS {
        if out.len() == n {
            break;
        }
        let r = random_rotation(seed, i).to_rotation_matrix();
        if arm.shoulder().in_stroke(&r) {
            out.push((tilt(&r).map_err(err)?, r));
        }
    }
    if out.len() < n {
        return Err(SceneError::Model(format!(
            "only {} of the first {MAX_DRAWS} random rotations are inside the shoulder's strokes; {n} are shown",
            out.len()
        )));
    }
    out.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(out.into_iter().map(|(_, r)| r).collect())
}

/// The elbow, wrist and servo mid-range with shoulder rotation `r`.
fn config(arm: &Arm, r: Rotation3<f64>) -> Result<Config, SceneError> {
    let mid = |i: [f64; 2]| 0.5 * (i[0] + i[1]);
    let (elbow, servo, wrist) =
        (mid(arm.elbow().allowed_hull()), mid(arm.servo_range()), mid(arm.wrist().allowed_hull()));
    let joints = JointAngles {
        shoulder: r,
        theta1: arm.theta1_of_elbow(elbow).map_err(err)?,
        theta2: servo,
        theta3: arm.theta3_of_wrist(wrist).map_err(err)?,
    };
    Ok(Config { joints, elbow, servo, wrist })
}

/// A drive's (fixed, moving) attachment points in s: its 2-D points in the plane normal to the
/// joint axis, the pre-joint frame of the joint's DH link (its frame at θ = 0 without the
/// Tz(d)), the moving point turned by the joint's design angle `angle` (so that the distance
/// is [`crate::revolute::LinearDrive`]'s `|R(θ) m − f|`).
fn drive_points(plane: &Isometry3<f64>, angle: f64, d: &DriveDesign) -> [Vector3<f64>; 2] {
    let at = |p: &Vector2<f64>, a: f64| {
        let turned = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), a) * Vector3::new(p.x, p.y, 0.0);
        (plane * Point3::from(turned)).coords
    };
    [at(&d.fixed_mm, 0.0), at(&d.moving_mm, angle)]
}

/// Every point a pose's parts are drawn between, in s (mm).
struct Placed {
    frames: [Isometry3<f64>; 6],
    platform: [Vector3<f64>; 3],
    drives: [[Vector3<f64>; 2]; 3],
}

fn placed(arm: &Arm, c: &Config) -> Result<Placed, SceneError> {
    let chain = arm.chain();
    let frames = chain.frames(&c.joints).map_err(err)?;
    let links = chain.links();
    let plane = |q: JointAngles, k: usize, frame: usize| -> Result<Isometry3<f64>, SceneError> {
        let f = chain.frames(&q).map_err(err)?;
        Ok(f[frame] * Translation3::new(0.0, 0.0, -links[k].params.d))
    };
    let elbow_plane = plane(JointAngles { theta1: 0.0, ..c.joints }, 0, 2)?;
    let half_turn = Isometry3::rotation(Vector3::z() * core::f64::consts::PI);
    let wrist_plane = plane(JointAngles { theta3: 0.0, ..c.joints }, 2, 4)? * half_turn;
    let d = arm.design();
    let platform = d.shoulder.platform_mm.map(|r| (frames[0] * Point3::from(r)).coords);
    let drives = [
        drive_points(&elbow_plane, c.elbow, &d.elbow.l1),
        drive_points(&elbow_plane, c.elbow, &d.elbow.l2),
        drive_points(&wrist_plane, c.wrist, &d.wrist.l3),
    ];
    Ok(Placed { frames, platform, drives })
}

/// The centre and unit normal (away from the rotation centre) of three points' plane, as
/// [`crate::bodies`] places its plates.
fn plane_of(points: &[Vector3<f64>; 3]) -> (Vector3<f64>, Vector3<f64>) {
    let c = (points[0] + points[1] + points[2]) / 3.0;
    let n = (points[1] - points[0]).cross(&(points[2] - points[0]));
    let n = if n.norm() > 0.0 { n.normalize() } else { Vector3::z() };
    (c, if n.dot(&c) < 0.0 { -n } else { n })
}

fn pose(arm: &Arm, bodies: &ShoulderBodies, name: &str, c: &Config) -> Result<Pose, SceneError> {
    let d = arm.design();
    let b = &d.bodies;
    let p = placed(arm, c)?;
    let r = c.joints.shoulder;
    let origin = |k: usize| p.frames[k].translation.vector;
    let (bc, bn) = plane_of(&d.shoulder.base_mm);
    let (pc_e, pn_e) = plane_of(&d.shoulder.platform_mm);
    let (pc, pn) = (r * (pc_e + pn_e * b.plate_standoff_mm), r * pn_e);
    let bc = bc + bn * b.plate_standoff_mm;
    let radius = 0.5 * b.actuator_diameter_mm;
    let stroke = d.shoulder.stroke;
    let part = 0.5 * stroke.max_mm;
    let mut shapes = vec![
        Shape::disc(arr(&bc), arr(&bn), b.base_radius_mm, b.plate_thickness_mm)?,
        Shape::disc(arr(&pc), arr(&pn), b.platform_radius_mm, b.plate_thickness_mm)?,
    ];
    let legs = (0..3)
        .map(|i| {
            Shape::telescope(arr(&d.shoulder.base_mm[i]), arr(&p.platform[i]), part, radius, 0.6 * radius)
        })
        .collect::<Result<Vec<_>, _>>()?;
    shapes.extend(legs.iter().map(|l| l[0].clone()));
    shapes.extend(legs.iter().map(|l| l[1].clone()));
    let post = 0.5 * b.post_diameter_mm;
    shapes.extend([
        Shape::sphere([0.0; 3], 0.5 * b.ball_diameter_mm)?,
        Shape::link([0.0; 3], arr(&bc), post)?,
        Shape::link([0.0; 3], arr(&pc), post)?,
    ]);
    let arm_radius = 0.5 * b.upper_arm_diameter_mm;
    for k in 0..5 {
        shapes.push(Shape::link(
            arr(&origin(k)),
            arr(&origin(k + 1)),
            if k < 2 { arm_radius } else { 0.7 * arm_radius },
        )?);
    }
    for [f, m] in &p.drives {
        shapes.push(Shape::cylinder(arr(f), arr(m), 0.6 * radius)?);
    }
    for k in [2, 4] {
        shapes.push(Shape::sphere(arr(&origin(k)), 1.1 * arm_radius)?);
    }
    let x = arm.actuators_of(&c.joints).map_err(err)?;
    let [l1, l2] = arm.elbow().lengths(c.elbow).map_err(err)?;
    let l3 = arm.wrist().length(c.wrist).map_err(err)?;
    let clearance = bodies.clearance(&r).map_err(err)?;
    let mut numbers = vec![Number::new("tilt", tilt(&r).map_err(err)?.to_degrees(), "°")?];
    for (k, s) in x.shoulder_mm.iter().enumerate() {
        numbers.push(Number::new(&format!("S{}", k + 1), *s, "mm")?);
    }
    numbers.extend([
        Number::new("L1", l1, "mm")?,
        Number::new("L2", l2, "mm")?,
        Number::new("L3", l3, "mm")?,
        Number::new("elbow", c.elbow.to_degrees(), "°")?,
        Number::new("servo θ2", c.servo.to_degrees(), "°")?,
        Number::new("wrist", c.wrist.to_degrees(), "°")?,
        Number::new(&format!("clearance ({})", clearance.pair.label()), clearance.clearance_mm, "mm")?,
    ]);
    let hit = if clearance.clearance_mm < 0.0 { colliding(clearance.pair) } else { Vec::new() };
    Pose::new(name, shapes, numbers)?.with_colliding(hit)
}

/// The parts of a pair of bodies (indices into the parts).
fn colliding(pair: BodyPair) -> Vec<usize> {
    let act = |i: usize| [2 + i, 5 + i];
    match pair {
        BodyPair::Actuators(i, j) => act(i).into_iter().chain(act(j)).collect(),
        BodyPair::Ball(i) => act(i).into_iter().chain([8]).collect(),
        BodyPair::BasePost(i) => act(i).into_iter().chain([9]).collect(),
        BodyPair::PlatformPost(i) => act(i).into_iter().chain([10]).collect(),
        BodyPair::UpperArm(i) => act(i).into_iter().chain([11, 12]).collect(),
        BodyPair::Platform(i) => act(i).into_iter().chain([1]).collect(),
        BodyPair::Base(i) => act(i).into_iter().chain([0]).collect(),
        BodyPair::UpperArmBase => vec![0, 11, 12],
    }
}

fn cloud(arm: &Arm, bodies: &ShoulderBodies, draws: usize) -> Result<Cloud, SceneError> {
    let seed = DexterityParams::default().seed;
    let (mut points, mut tilts, mut clear) = (Vec::new(), Vec::new(), Vec::new());
    let c0 = config(arm, Rotation3::identity())?;
    for i in 0..draws as u64 {
        let r = random_rotation(seed, i).to_rotation_matrix();
        if !arm.shoulder().in_stroke(&r) {
            continue;
        }
        let f = arm.chain().frames(&JointAngles { shoulder: r, ..c0.joints }).map_err(err)?;
        points.push(arr(&f[2].translation.vector));
        tilts.push(tilt(&r).map_err(err)?.to_degrees());
        clear.push(bodies.clearance(&r).map_err(err)?.clearance_mm);
    }
    if points.is_empty() {
        return Err(SceneError::Model(format!(
            "no rotation of the first {draws} is inside the shoulder's strokes"
        )));
    }
    Cloud::new(
        "elbow over the dexterity space",
        points,
        vec![("tilt", "°", tilts), ("clearance", "mm", clear)],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ends(s: &Shape) -> [Vector3<f64>; 2] {
        match s {
            Shape::Cylinder { a, b, .. } => [Vector3::from(*a), Vector3::from(*b)],
            Shape::Sphere { centre, .. } | Shape::Disc { centre, .. } => [Vector3::from(*centre); 2],
            other => panic!("unexpected shape {other:?}"),
        }
    }

    fn close(a: &Vector3<f64>, b: &Vector3<f64>) {
        let d = (a - b).norm();
        assert!(d <= 1e-12 * b.norm().max(1.0), "{a} vs {b}: {d:e}");
    }

    /// Every part sits at the kinematics' positions to 1e-12 (relative to the millimetre
    /// coordinates): the shoulder legs end at r_i^s and R r_i^e and are as long as
    /// Sec. III-B's S_i; the links join the chain's frame origins and the tool is g_T^s
    /// ([`crate::chain::EquivalentChain::tool`]); L1, L2, L3 are as long as the drives'
    /// `|R(θ) m − f|` ([`crate::elbow::Elbow::lengths`], [`crate::wrist::Wrist::length`]).
    #[test]
    fn parts_sit_at_the_kinematics_positions() {
        let d = Design::default();
        let arm = Arm::new(&d).unwrap();
        let s = scene(&d, Resolution::Snapshot).unwrap();
        let rotations = pose_rotations(&arm, counts(Resolution::Snapshot).0).unwrap();
        for (pose, r) in s.poses().iter().zip(&rotations) {
            let c = config(&arm, *r).unwrap();
            let sh = pose.shapes();
            let lengths = arm.shoulder().lengths(r);
            for i in 0..3 {
                let top = r * d.shoulder.platform_mm[i];
                close(&ends(&sh[2 + i])[0], &d.shoulder.base_mm[i]);
                close(&ends(&sh[5 + i])[1], &top);
                let l = (ends(&sh[5 + i])[1] - ends(&sh[2 + i])[0]).norm();
                assert!((l - lengths[i]).abs() < 1e-12 * lengths[i], "S{}: {l} vs {}", i + 1, lengths[i]);
            }
            let f = arm.chain().frames(&c.joints).unwrap();
            for k in 0..5 {
                let [a, b] = ends(&sh[11 + k]);
                close(&a, &f[k].translation.vector);
                if f[k].translation.vector != f[k + 1].translation.vector {
                    close(&b, &f[k + 1].translation.vector);
                }
            }
            close(&ends(&sh[15])[1], &arm.chain().tool(&c.joints).unwrap().translation.vector);
            let [l1, l2] = arm.elbow().lengths(c.elbow).unwrap();
            let l3 = arm.wrist().length(c.wrist).unwrap();
            for (k, want) in [l1, l2, l3].iter().enumerate() {
                let [a, b] = ends(&sh[16 + k]);
                assert!(
                    ((b - a).norm() - want).abs() < 1e-12 * want,
                    "drive {k}: {} vs {want}",
                    (b - a).norm()
                );
            }
            close(&ends(&sh[19])[0], &f[2].translation.vector);
            close(&ends(&sh[20])[0], &f[4].translation.vector);
            assert!(arm.shoulder().in_stroke(r));
        }
        // The tilt increases along the poses.
        let t: Vec<f64> = s.poses().iter().map(|p| p.numbers()[0].value()).collect();
        assert!(t.windows(2).all(|w| w[0] <= w[1]));
    }

    #[test]
    fn the_cloud_is_the_dexterity_space() {
        let d = Design::default();
        let s = scene(&d, Resolution::Snapshot).unwrap();
        let n = s.clouds()[0].points().len();
        let draws = counts(Resolution::Snapshot).1;
        // Algorithm 1 on the same stream: the same count inside the strokes.
        let shoulder = crate::shoulder::Shoulder::new(&d.shoulder).unwrap();
        let rep = crate::dexterity::dexterity(
            &shoulder,
            &DexterityParams { samples: draws, ..DexterityParams::default() },
        )
        .unwrap();
        assert!((n as f64 / draws as f64 - rep.fraction).abs() < 1e-12, "{n} vs {}", rep.fraction);
        assert_eq!(colliding(BodyPair::Actuators(0, 2)), vec![2, 5, 4, 7]);
    }
}
