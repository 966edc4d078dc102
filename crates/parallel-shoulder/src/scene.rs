//! The mechanism as scene data for the 3D view (`cargo xtask view --mechanism lenarcic`), from
//! this crate's kinematics only: every end point is an inverse-kinematics position (Eqs. 7-14)
//! of [`Mechanism::inverse`] and [`Mechanism::leg_segments`].
//!
//! * **Parts** (Fig. 4, Fig. 5): the base plate through b_1..b_3 (Eqs. 8-10) and the platform
//!   plate through C + R p_i, centred at G = C + R (0, 0, a); the outer legs b_i → C + R p_i
//!   (Eq. 7), each a housing from b_i and a rod from the platform joint, both as long as the
//!   shortest leg over the workspace (they overlap where Eq. 23's o_i > 0, and a gap shows where
//!   not); the central leg O → C = (0, 0, l0) (Eq. 13) as a housing and a rod of length l0min
//!   (Eq. 5); the link C → G; spherical joints at b_i, at the platform points and at C; and, as
//!   the human reference, the human shoulder link S-G that O-G stands for (Fig. 4, Sec. 2).
//! * **Poses** (the workspace survey's layers, [`WorkspaceGrid`] order): the neutral pose (0, 0,
//!   φ_R0), the largest inclination at every grid azimuth, then upright over the φ_R range. Each
//!   pose shows l0..l3, δ_F, δ_A, δ_R (Eqs. 20-22), σ_min(J) (Eq. 15, l0 fixed) and the smallest
//!   leg distance (Eqs. 25-30); two legs closer than a leg's diameter are flagged colliding.
//! * **Cloud**: platform joint P1 (C + R p_1) over every pose of the survey grid, coloured by δ_R,
//!   σ_min and the smallest leg distance.
//!
//! Lengths are in units of h (every position divided by [`Design::h`]); the view's up is the
//! paper's vertical x (Sec. 1).

use nalgebra::Vector3;
use workspace_sweep::figure::Resolution;
use workspace_sweep::scene::{Cloud, Number, PartKind, Pose, Scene, SceneError, Shape};

use crate::design::{Design, Mechanism};
use crate::inverse::{Legs, PlatformAngles};
use crate::jacobian::{CentralLeg, Conditioning};
use crate::sensitivity::SensitivityNorms;
use crate::workspace::{WorkspaceGrid, tilt_to_angles};

/// The legs' housing radius (h); the rods are 0.6 of it, the joints' spheres 1.5 of it.
pub const LEG_RADIUS: f64 = 0.03;
/// The plates' thickness (h); the base plate's radius is 1.15 r_B, the platform's 1.2 r_P.
pub const PLATE: f64 = 0.04;

/// The survey grid of the poses and the cloud: (inclinations, azimuths, rotations).
pub fn grid(res: Resolution) -> Result<WorkspaceGrid, SceneError> {
    let (a, b, c) = res.pick((5, 12, 5), (13, 24, 9));
    WorkspaceGrid::new(a, b, c).map_err(err)
}

fn err(e: impl core::fmt::Display) -> SceneError {
    SceneError::model(e)
}

fn arr(v: &Vector3<f64>) -> [f64; 3] {
    [v.x, v.y, v.z]
}

/// The numbers and collision flag of one pose, from the Jacobian of Eq. (15) and the leg
/// distances of Eqs. (25)-(30).
struct PoseMetrics {
    legs: Legs,
    norms: SensitivityNorms,
    sigma_min: f64,
    distances: [f64; 9],
}

fn metrics(m: &Mechanism, pose: &PlatformAngles) -> Result<PoseMetrics, SceneError> {
    let (legs, j) = m.jacobian(pose, CentralLeg::Fixed).map_err(err)?;
    let norms = SensitivityNorms::of(&j).map_err(err)?;
    let sigma_min = Conditioning::of(&j).map_err(err)?.sigma_min;
    Ok(PoseMetrics { legs, norms, sigma_min, distances: m.leg_distances(&legs).to_array() })
}

/// The scene of a design: its parts, the survey's poses and the cloud of P1 (see the module doc).
///
/// ```
/// use parallel_shoulder::{design::Design, scene::scene};
/// let s = scene(&Design::default(), workspace_sweep::figure::Resolution::Snapshot)?;
/// assert_eq!(s.parts().len(), 19);
/// assert_eq!(s.poses().len(), 1 + 12 + 5);
/// # Ok::<(), workspace_sweep::scene::SceneError>(())
/// ```
///
/// Errors: a design that does not build ([`Design::build`]), a pose without inverse kinematics.
pub fn scene(design: &Design, res: Resolution) -> Result<Scene, SceneError> {
    let m = design.build().map_err(err)?;
    let g = grid(res)?;
    let part_length = shortest_legs(&m, &g)?;
    // Seen from the side (−y) and a little from above and from the platform's side: Fig. 4's
    // side view of the legs between the plates.
    let mut s = Scene::new("Lenarčič et al.: parallel humanoid shoulder", "h", [1.0, 0.0, 0.0])?
        .with_view_from([0.45, -1.0, 0.3])?;
    let kinds = [
        ("base plate", PartKind::Plate),
        ("platform plate", PartKind::Plate),
        ("leg 1 housing", PartKind::ActuatorHousing),
        ("leg 2 housing", PartKind::ActuatorHousing),
        ("leg 3 housing", PartKind::ActuatorHousing),
        ("leg 1 rod", PartKind::ActuatorRod),
        ("leg 2 rod", PartKind::ActuatorRod),
        ("leg 3 rod", PartKind::ActuatorRod),
        ("central leg housing", PartKind::ActuatorHousing),
        ("central leg rod", PartKind::ActuatorRod),
        ("link C-G", PartKind::Link),
        ("joint b1", PartKind::Joint),
        ("joint b2", PartKind::Joint),
        ("joint b3", PartKind::Joint),
        ("joint p1", PartKind::Joint),
        ("joint p2", PartKind::Joint),
        ("joint p3", PartKind::Joint),
        ("joint C", PartKind::Joint),
        ("human shoulder link S-G", PartKind::HumanReference),
    ];
    for (name, kind) in kinds {
        s.add_part(name, kind)?;
    }
    for (name, angles) in pose_set(&m, &g)? {
        s.push_pose(pose(&m, &name, &angles, part_length)?)?;
    }
    s.push_cloud(cloud(&m, &g)?)?;
    Ok(s)
}

/// The housing and rod lengths (h): the shortest outer and central legs over the survey grid,
/// less 1 % (so that the parts never reach past a joint).
fn shortest_legs(m: &Mechanism, g: &WorkspaceGrid) -> Result<[f64; 2], SceneError> {
    let s = m.survey(g);
    let outer = s.leg_min[1..].iter().copied().fold(f64::INFINITY, f64::min);
    let central = s.leg_min[0].min(m.l0_min());
    let ok = |v: f64| v.is_finite() && v > 0.0;
    if !(ok(outer) && ok(central)) {
        return Err(SceneError::Model(format!("a leg of zero length in the workspace ({outer}, {central})")));
    }
    Ok([0.99 * outer / m.h(), 0.99 * central / m.h()])
}

/// The poses: neutral, the largest inclination at each grid azimuth (φ_R0), upright over the
/// φ_R range.
fn pose_set(m: &Mechanism, g: &WorkspaceGrid) -> Result<Vec<(String, PlatformAngles)>, SceneError> {
    let (phi, r0) = (m.workspace_inclination_max(), m.phi_r0());
    let (lo, hi) = m.workspace_rotation_range();
    let mut out = vec![("neutral (0, 0, φ_R0)".to_string(), PlatformAngles::new(0.0, 0.0, r0))];
    for j in 0..g.n_azimuth() {
        let az = core::f64::consts::TAU * j as f64 / g.n_azimuth() as f64;
        let a = tilt_to_angles(phi, az, r0).map_err(err)?;
        out.push((format!("largest tilt, azimuth {:.0}°", az.to_degrees()), a));
    }
    for k in 0..g.n_rotation() {
        let r = lo + (hi - lo) * k as f64 / (g.n_rotation() - 1) as f64;
        out.push((format!("upright, φ_R = {:.1}°", r.to_degrees()), PlatformAngles::new(0.0, 0.0, r)));
    }
    Ok(out)
}

/// Housing and rod of a telescopic leg from `from` to `to` ([`Shape::telescope`]).
fn telescope(from: Vector3<f64>, to: Vector3<f64>, part: f64, radius: f64) -> Result<[Shape; 2], SceneError> {
    Shape::telescope(arr(&from), arr(&to), part, radius, 0.6 * radius)
}

fn pose(
    m: &Mechanism,
    name: &str,
    angles: &PlatformAngles,
    [outer, central]: [f64; 2],
) -> Result<Pose, SceneError> {
    let pm = metrics(m, angles)?;
    let h = m.h();
    let seg = m.leg_segments(&pm.legs);
    let scaled = |v: &Vector3<f64>| v / h;
    let (o, c, gp) =
        (scaled(&seg.central_lower[0]), scaled(&seg.central_lower[1]), scaled(&seg.central_upper[1]));
    let normal = pm.legs.rotation * Vector3::z();
    let b = seg.outer.map(|s| scaled(&s[0]));
    let p = seg.outer.map(|s| scaled(&s[1]));
    let r_b = m.base_points()[0].norm() / h;
    let r_p = m.platform_points()[0].xy().norm() / h;
    let mut shapes = vec![
        Shape::disc([0.0, 0.0, -0.5 * PLATE], [0.0, 0.0, 1.0], 1.15 * r_b, PLATE)?,
        Shape::disc(arr(&gp), arr(&normal), 1.2 * r_p, PLATE)?,
    ];
    let legs = (0..3).map(|i| telescope(b[i], p[i], outer, LEG_RADIUS)).collect::<Result<Vec<_>, _>>()?;
    shapes.extend(legs.iter().map(|l| l[0].clone()));
    shapes.extend(legs.iter().map(|l| l[1].clone()));
    shapes.extend(telescope(o, c, central, LEG_RADIUS)?);
    shapes.push(Shape::cylinder(arr(&c), arr(&gp), 0.5 * LEG_RADIUS)?);
    for q in b.iter().chain(&p).chain([&c]) {
        shapes.push(Shape::sphere(arr(q), 1.5 * LEG_RADIUS)?);
    }
    shapes.push(Shape::cylinder(arr(&o), arr(&gp), 0.25 * LEG_RADIUS)?);
    let l = pm.legs.actuators().map(|v| v / h);
    let d = pm.distances.map(|v| v / h);
    let clearance = d.iter().copied().fold(f64::INFINITY, f64::min);
    let mut numbers = vec![
        Number::new("φ_F", angles.phi_f.to_degrees(), "°")?,
        Number::new("φ_A", angles.phi_a.to_degrees(), "°")?,
        Number::new("φ_R", angles.phi_r.to_degrees(), "°")?,
    ];
    for (k, v) in l.iter().enumerate() {
        numbers.push(Number::new(&format!("l{k}"), *v, "h")?);
    }
    let n = pm.norms;
    numbers.extend([
        Number::new("δ_F", n.delta_f / h, "h/rad")?,
        Number::new("δ_A", n.delta_a / h, "h/rad")?,
        Number::new("δ_R", n.delta_r / h, "h/rad")?,
        Number::new("σ_min(J)", pm.sigma_min / h, "h/rad")?,
        Number::new("smallest leg distance", clearance, "h")?,
    ]);
    Pose::new(name, shapes, numbers)?.with_colliding(colliding(&d))
}

/// The parts (housing and rod) of two legs closer than a leg's diameter: the outer pairs of
/// [`crate::interference::OUTER_PAIRS`], then outer leg i to the central leg (lower: housing
/// and rod, upper: link C-G), in [`crate::interference::LegDistances::to_array`] order.
fn colliding(d: &[f64; 9]) -> Vec<usize> {
    let legs = |i: usize| [2 + i, 5 + i];
    let mut out = Vec::new();
    for (k, &(i, j)) in crate::interference::OUTER_PAIRS.iter().enumerate() {
        if d[k] < 2.0 * LEG_RADIUS {
            out.extend(legs(i).into_iter().chain(legs(j)));
        }
    }
    for i in 0..3 {
        if d[3 + i] < 2.0 * LEG_RADIUS {
            out.extend(legs(i).into_iter().chain([8, 9]));
        }
        if d[6 + i] < 1.5 * LEG_RADIUS {
            out.extend(legs(i).into_iter().chain([10]));
        }
    }
    out
}

fn cloud(m: &Mechanism, g: &WorkspaceGrid) -> Result<Cloud, SceneError> {
    let h = m.h();
    let mut points = Vec::with_capacity(g.len());
    let (mut dr, mut sigma, mut clear) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..g.len() {
        let pm = metrics(m, &g.sample(m, i).map_err(err)?)?;
        let p1 = pm.legs.centre() + pm.legs.rotation * m.platform_points()[0];
        points.push(arr(&(p1 / h)));
        dr.push(pm.norms.delta_r / h);
        sigma.push(pm.sigma_min / h);
        clear.push(pm.distances.iter().copied().fold(f64::INFINITY, f64::min) / h);
    }
    Cloud::new(
        "platform joint P1 over the workspace",
        points,
        vec![("δ_R", "h/rad", dr), ("σ_min(J)", "h/rad", sigma), ("smallest leg distance", "h", clear)],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ends(s: &Shape) -> [[f64; 3]; 2] {
        match s {
            Shape::Cylinder { a, b, .. } => [*a, *b],
            Shape::Sphere { centre, .. } | Shape::Disc { centre, .. } => [*centre, *centre],
            other => panic!("unexpected shape {other:?}"),
        }
    }

    fn close(a: [f64; 3], b: &Vector3<f64>, scale: f64) {
        let d = (Vector3::from(a) - b).norm();
        assert!(d <= 1e-12 * scale.max(1.0), "{a:?} vs {b:?}: {d:e}");
    }

    /// Every part's end points are the positions of the inverse kinematics (Eq. 7: b_i + l_i =
    /// C + R p_i) and of the direct kinematics run on its lengths (Sec. 5), to 1e-12.
    #[test]
    fn parts_sit_at_the_kinematics_positions() {
        for design in [Design::default(), Design::physical_model()] {
            let m = design.build().unwrap();
            let s = scene(&design, Resolution::Snapshot).unwrap();
            let poses = pose_set(&m, &grid(Resolution::Snapshot).unwrap()).unwrap();
            assert_eq!(s.poses().len(), poses.len());
            for (pose, (_, angles)) in s.poses().iter().zip(&poses) {
                let h = m.h();
                let r = angles.rotation();
                let legs = m.inverse(angles).unwrap();
                let c = Vector3::new(0.0, 0.0, legs.l0);
                // The direct kinematics' workspace assembly of these lengths.
                let dk = m.direct(legs.actuators()).unwrap();
                let back = dk.unique_in_workspace().map(|a| a.rotation).unwrap_or(r);
                assert!((back.matrix() - r.matrix()).amax() < 1e-9);
                let sh = pose.shapes();
                for i in 0..3 {
                    let b = m.base_points()[i] / h;
                    let p = (c + r * m.platform_points()[i]) / h;
                    close(ends(&sh[2 + i])[0], &b, 1.0);
                    close(ends(&sh[5 + i])[1], &p, 1.0);
                    close(ends(&sh[11 + i])[0], &b, 1.0);
                    close(ends(&sh[14 + i])[0], &p, 1.0);
                    // Housing and rod lie on the leg's line b_i -> p_i.
                    for k in [2 + i, 5 + i] {
                        for e in ends(&sh[k]) {
                            let t = (Vector3::from(e) - b).cross(&(p - b)).norm() / (p - b).norm();
                            assert!(t < 1e-12, "part {k} off the leg's line by {t:e}");
                        }
                    }
                }
                let g = (c + r * Vector3::new(0.0, 0.0, m.a())) / h;
                close(ends(&sh[1])[0], &g, 1.0);
                close(ends(&sh[8])[0], &Vector3::zeros(), 1.0);
                close(ends(&sh[9])[1], &(c / h), 1.0);
                close(ends(&sh[10])[0], &(c / h), 1.0);
                close(ends(&sh[10])[1], &g, 1.0);
                close(ends(&sh[17])[0], &(c / h), 1.0);
                close(ends(&sh[18])[1], &g, 1.0);
                let l = |k: usize| pose.numbers()[3 + k].value();
                for (k, v) in legs.actuators().iter().enumerate() {
                    assert!((l(k) - v / h).abs() < 1e-12);
                }
            }
        }
    }

    #[test]
    fn the_cloud_is_the_survey_grid_and_its_metrics() {
        let d = Design::default();
        let m = d.build().unwrap();
        let g = grid(Resolution::Snapshot).unwrap();
        let s = scene(&d, Resolution::Snapshot).unwrap();
        let c = &s.clouds()[0];
        assert_eq!(c.points().len(), g.len());
        let (lo, _) = c.metrics()[0].range();
        // The survey's minimum δ_R over the same grid (Fig. 6's number at this φ_R0).
        let survey = m.survey(&g);
        let min_dr = survey.min_norms.delta_r;
        // The survey also sweeps the φ_R = 0 layer when the range holds 0; the paper's does not.
        assert!((lo - min_dr).abs() < 1e-12, "{lo} vs {min_dr}");
        let (clear_lo, _) = c.metrics()[2].range();
        let dmin = survey.min_distances.iter().copied().fold(f64::INFINITY, f64::min);
        assert!((clear_lo - dmin).abs() < 1e-12);
    }

    #[test]
    fn legs_closer_than_a_diameter_are_flagged() {
        let mut d = [1.0; 9];
        assert!(colliding(&d).is_empty());
        d[1] = 0.01; // L_13
        assert_eq!(colliding(&d), vec![2, 5, 4, 7]);
        let bad = Design { h: f64::NAN, ..Design::default() };
        assert!(matches!(scene(&bad, Resolution::Snapshot), Err(SceneError::Model(_))));
    }
}
