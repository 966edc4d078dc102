//! Korayem's arm as scene data for the 3D view (`cargo xtask view --mechanism korayem`), from
//! this crate's kinematics and dynamics only.
//!
//! * **Parts**: the torso (the elliptical cylinder of [`crate::workspace::Torso`]), the
//!   hand-rim arc ([`PropulsionPath::point`]), the six links between the frame origins of the
//!   matrices (3-1) ([`crate::chain::SerialChain::forward`]), the joints 1-6 at the origins of
//!   frames 0-5 (joint k turns about z of frame k − 1) and the wrist at the origin of frame 6.
//! * **Poses**: the propulsion push as an animation: the joint states of
//!   [`spline_states`] through the knots on the smoothest IK branch
//!   ([`smoothest_knots`], Fig. 5) under the push's time law, each with its time, θ1-θ6 and
//!   the torques with the hand-rim force ([`propulsion_torques`], Eq. 5-1, Fig. 7); a link that
//!   passes through the torso is flagged colliding with it.
//! * **Cloud**: the wrist over Halton samples of the joint box (4-1) (the sweep of Figs. 3-4),
//!   coloured by Yoshikawa's manipulability `w = sqrt(det(J_p J_pᵀ))` of the position Jacobian
//!   (T. Yoshikawa, "Manipulability of robotic mechanisms", IJRR 4(2), 1985) and by whether the
//!   arm clears the torso.
//!
//! Metres; the view's up is −z of the base (the arm hangs along +z, gravity +z).

use nalgebra::Vector3;
use workspace_sweep::figure::Resolution;
use workspace_sweep::scene::{Cloud, Number, PartKind, Pose, Scene, SceneError, Shape};

use super::anthropometry::korayem_dynamic_chain_with;
use super::branch::{search_params, smoothest_knots};
use super::design::{Design, NEEDS_KORAYEM_ARM};
use super::model::{KorayemArm, arm_with, base_position};
use super::path::PropulsionPath;
use super::torques::{PropulsionSample, propulsion_torques, spline_states};
use crate::sampling::halton_joints;
use crate::workspace::clears_torso;

/// Radii (m) of the links, the joints' spheres, the wrist and the hand-rim tube.
pub const RADII: [f64; 4] = [0.022, 0.032, 0.03, 0.006];
/// Points of the drawn hand-rim arc.
pub const ARC_POINTS: usize = 64;

/// Poses of the push and Halton samples of the cloud at a resolution.
pub fn counts(res: Resolution) -> (usize, usize) {
    res.pick((11, 2_000), (51, 10_000))
}

fn err(e: impl core::fmt::Display) -> SceneError {
    SceneError::model(e)
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// Yoshikawa's manipulability of the wrist position, `sqrt(det(J_p J_pᵀ))` (m³), at `q`.
pub fn manipulability(arm: &KorayemArm, q: &super::Joints) -> Result<f64, SceneError> {
    let j = arm.jacobian(q).map_err(err)?;
    let jp = j.fixed_rows::<3>(0);
    Ok((jp * jp.transpose()).determinant().max(0.0).sqrt())
}

/// The scene of a design (see the module doc).
///
/// ```
/// use serial_arm_dh::korayem::{Design, scene::scene};
/// let s = scene(&Design::default(), workspace_sweep::figure::Resolution::Snapshot)?;
/// assert_eq!(s.parts().len(), 15);
/// assert!(s.is_animated() && s.poses().len() == 11);
/// # Ok::<(), workspace_sweep::scene::SceneError>(())
/// ```
///
/// Errors: a design with a general `chain` (the torques need Korayem's arm), a design that does
/// not validate, a push the IK branch search or the dynamics refuse.
pub fn scene(design: &Design, res: Resolution) -> Result<Scene, SceneError> {
    if !design.is_korayem_arm() {
        return Err(SceneError::Model(format!("the 3D view {NEEDS_KORAYEM_ARM}")));
    }
    design.validate().map_err(err)?;
    let arm = arm_with(&design.geometry).map_err(err)?;
    let (n_poses, n_cloud) = counts(res);
    let rows = push(design, &arm, res, n_poses)?;
    let mut s =
        Scene::new("Korayem et al.: human shoulder-elbow arm on the hand-rim push", "m", [0.0, 0.0, -1.0])?
            .animated();
    s.add_part("torso", PartKind::Torso)?;
    s.add_part("hand-rim arc", PartKind::Path)?;
    for k in 1..=6 {
        s.add_part(&format!("link {k}"), PartKind::Link)?;
    }
    for k in 1..=6 {
        s.add_part(&format!("joint {k}"), PartKind::Joint)?;
    }
    s.add_part("wrist", PartKind::Tool)?;
    let fixed = [torso_shape(design)?, arc_shape(&design.path)?];
    for row in &rows {
        s.push_pose(pose(design, &arm, &fixed, row)?)?;
    }
    s.push_cloud(cloud(design, &arm, n_cloud)?)?;
    Ok(s)
}

/// The push's states and torques on the smoothest branch (Fig. 7's experiment).
fn push(
    design: &Design,
    arm: &KorayemArm,
    res: Resolution,
    n: usize,
) -> Result<Vec<PropulsionSample<6>>, SceneError> {
    let knots = smoothest_knots(arm, &design.path, &base_position(), &search_params(res)).map_err(err)?.knots;
    let chain = korayem_dynamic_chain_with(&design.geometry, &design.body).map_err(err)?;
    let states = spline_states(&knots, design.path.duration_s, n).map_err(err)?;
    propulsion_torques(&chain, &design.path, &states, &design.rim_force).map_err(err)
}

fn torso_shape(design: &Design) -> Result<Shape, SceneError> {
    let t = &design.torso;
    Shape::elliptic_cylinder(
        [t.centre_x_m, t.centre_y_m, t.z_min_m],
        [t.centre_x_m, t.centre_y_m, t.z_max_m],
        t.semi_axis_x_m,
        t.semi_axis_y_m,
        [1.0, 0.0, 0.0],
    )
}

fn arc_shape(path: &PropulsionPath) -> Result<Shape, SceneError> {
    let points = (0..ARC_POINTS).map(|k| arr(&path.point(k as f64 / (ARC_POINTS - 1) as f64).0)).collect();
    Shape::polyline(points, RADII[3])
}

fn pose(
    design: &Design,
    arm: &KorayemArm,
    fixed: &[Shape; 2],
    row: &PropulsionSample<6>,
) -> Result<Pose, SceneError> {
    let q = &row.state.joints.q;
    let f = arm.forward(q).map_err(err)?;
    let o: Vec<Vector3<f64>> = f.origins().collect();
    let mut shapes = fixed.to_vec();
    let mut hit = Vec::new();
    for k in 0..6 {
        shapes.push(Shape::link(arr(&o[k]), arr(&o[k + 1]), RADII[0])?);
        if design.torso.segment_passes_through(&o[k], &o[k + 1]) {
            hit.extend([0, 2 + k]);
        }
    }
    for p in &o[..6] {
        shapes.push(Shape::sphere(arr(p), RADII[1])?);
    }
    shapes.push(Shape::sphere(arr(&o[6]), RADII[2])?);
    let mut numbers =
        vec![Number::new("t", row.state.t, "s")?, Number::new("arc parameter s", row.state.s, "1")?];
    for (k, v) in q.iter().enumerate() {
        numbers.push(Number::new(&format!("θ{}", k + 1), v.to_degrees(), "°")?);
    }
    for (k, v) in row.tau_rim.iter().enumerate() {
        numbers.push(Number::new(&format!("τ{} (with rim force)", k + 1), *v, "N m")?);
    }
    numbers.push(Number::new("rim force |F|", row.rim_force.norm(), "N")?);
    let name = format!("t = {:.3} s", row.state.t);
    Pose::new(&name, shapes, numbers)?.with_colliding(hit)
}

fn cloud(design: &Design, arm: &KorayemArm, n: usize) -> Result<Cloud, SceneError> {
    let (mut points, mut w, mut clear) =
        (Vec::with_capacity(n), Vec::with_capacity(n), Vec::with_capacity(n));
    for i in 1..=n as u64 {
        let q = halton_joints(arm.limits(), i).map_err(err)?;
        points.push(arr(&arm.end_pose(&q).map_err(err)?.translation));
        w.push(manipulability(arm, &q)?);
        clear.push(if clears_torso(arm, &q, &design.torso).map_err(err)? { 1.0 } else { 0.0 });
    }
    Cloud::new(
        "wrist over the joint box",
        points,
        vec![("manipulability w", "m³", w), ("clears the torso", "1 = yes", clear)],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ends(s: &Shape) -> [Vector3<f64>; 2] {
        match s {
            Shape::Cylinder { a, b, .. } => [Vector3::from(*a), Vector3::from(*b)],
            Shape::Sphere { centre, .. } => [Vector3::from(*centre); 2],
            other => panic!("unexpected shape {other:?}"),
        }
    }

    /// Links and joints sit at the forward kinematics' frame origins (Eq. 3-2) to 1e-12 m, the
    /// wrist at `T_6^0`'s translation; the numbers are the push's joints and torques.
    #[test]
    fn parts_sit_at_the_forward_kinematics() {
        let d = Design::default();
        let arm = arm_with(&d.geometry).unwrap();
        let s = scene(&d, Resolution::Snapshot).unwrap();
        let rows = push(&d, &arm, Resolution::Snapshot, counts(Resolution::Snapshot).0).unwrap();
        assert_eq!(s.poses().len(), rows.len());
        for (pose, row) in s.poses().iter().zip(&rows) {
            let q = row.state.joints.q;
            let f = arm.forward(&q).unwrap();
            let sh = pose.shapes();
            for k in 0..6 {
                let [a, b] = ends(&sh[2 + k]);
                assert!((a - f.frame(k).translation).norm() < 1e-12);
                if f.frame(k).translation != f.frame(k + 1).translation {
                    assert!((b - f.frame(k + 1).translation).norm() < 1e-12);
                }
                assert!((ends(&sh[8 + k])[0] - f.frame(k).translation).norm() < 1e-12);
            }
            assert!((ends(&sh[14])[0] - arm.end_pose(&q).unwrap().translation).norm() < 1e-12);
            for k in 0..6 {
                assert_eq!(pose.numbers()[2 + k].value(), q[k].to_degrees());
                assert_eq!(pose.numbers()[8 + k].value(), row.tau_rim[k]);
            }
        }
        // The wrist passes through the arc's ends (the spline goes through the digitised points).
        let first = ends(&s.poses()[0].shapes()[14])[0];
        assert!((first - d.path.point(0.0).0).norm() < 1e-9, "{first}");
        let Shape::Polyline { points, .. } = &s.poses()[0].shapes()[1] else {
            panic!("the arc is a polyline")
        };
        assert!((Vector3::from(points[ARC_POINTS - 1]) - d.path.point(1.0).0).norm() < 1e-15);
    }

    /// Yoshikawa's measure against a central-difference position Jacobian.
    #[test]
    fn manipulability_matches_finite_differences() {
        let arm = super::super::arm();
        let q = halton_joints(arm.limits(), 17).unwrap();
        let h = 1e-6;
        let jp = nalgebra::Matrix3x6::from_fn(|r, c| {
            let mut qp = q;
            let mut qm = q;
            qp[c] += h;
            qm[c] -= h;
            (arm.end_pose(&qp).unwrap().translation[r] - arm.end_pose(&qm).unwrap().translation[r])
                / (2.0 * h)
        });
        let want = (jp * jp.transpose()).determinant().sqrt();
        let got = manipulability(&arm, &q).unwrap();
        assert!((got - want).abs() < 1e-7 * want.max(1e-3), "{got} vs {want}");
        let general = Design { chain: Some(arm.to_spec()), ..Design::default() };
        assert!(matches!(scene(&general, Resolution::Snapshot), Err(SceneError::Model(_))));
    }
}
