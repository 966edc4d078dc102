//! Cross-crate tests: serial-arm-dh. Every number Korayem's paper states about the kinematics,
//! asserted through the public API.

use nalgebra::Vector3;
use serial_arm_dh::inverse::{IkParams, solve_position};
use serial_arm_dh::korayem::closed_form::closed_form;
use serial_arm_dh::korayem::path::{JointTrajectory, PropulsionPath};
use serial_arm_dh::korayem::{self, BASE_POSITION_DEG, KorayemGeometry, RANGES_DEG};

#[test]
fn link_lengths_ranges_and_base_position_are_the_papers() {
    // "shoulder link is 0.11m, of the upper arm link is 0.27m, and forearm link is 0.23m".
    let g = KorayemGeometry::default();
    assert_eq!((g.shoulder_m, g.upper_arm_m, g.forearm_m), (0.11, 0.27, 0.23));
    // Eq. (4-1), exactly (degrees converted once).
    let arm = korayem::arm();
    let expected = [[-20.0, 20.0], [-20.0, 20.0], [-180.0, 0.0], [-180.0, 0.0], [30.0, 270.0], [0.0, 140.0]];
    assert_eq!(RANGES_DEG, expected);
    for (l, r) in arm.limits().iter().zip(expected) {
        assert_eq!((l.lower, l.upper), (r[0].to_radians(), r[1].to_radians()));
    }
    // Table 2, within the ranges; the straight arm hangs 0.5 m from the shoulder at (0.11, 0, 0).
    assert_eq!(BASE_POSITION_DEG, [0.0, 0.0, 0.0, -90.0, 90.0, 0.0]);
    let q = korayem::base_position();
    arm.check_limits(&q).unwrap();
    let wrist = arm.end_pose(&q).unwrap().translation;
    assert!((wrist - Vector3::new(0.11, 0.0, 0.50)).norm() < 1e-15);
}

#[test]
fn the_fourteen_point_arc_is_reached_continuously() {
    // "fourteen digitized trajectory points on a 75° arc (from -15° through 60°) ... diameter
    // 0.50m and the center (0.14m, -0.04m, 0.45m)".
    let p = PropulsionPath::default();
    assert_eq!(
        (p.points, p.start_deg, p.end_deg, p.diameter_m, p.centre_m),
        (14, -15.0, 60.0, 0.50, [0.14, -0.04, 0.45])
    );
    let tr = JointTrajectory::korayem().unwrap();
    let arm = korayem::arm();
    for (k, q) in tr.digitised().iter().enumerate() {
        let x = arm.end_pose(q).unwrap().translation;
        assert!((x - p.point(p.point_parameter(k)).0).norm() < 1e-10);
        assert!(arm.within_limits(q));
    }
    // The dynamics' input: states at rest at both ends of the push.
    let s = tr.states(5).unwrap();
    assert!(s[0].joints.qd.norm() < 1e-12 && s[4].joints.qd.norm() < 1e-12);
}

#[test]
fn closed_form_and_numerical_ik_agree_through_the_public_api() {
    let arm = korayem::arm();
    let q = korayem::Joints::from([0.2, 0.1, -0.8, -1.9, 1.2, 1.0]);
    let pose = arm.end_pose(&q).unwrap();
    let branches = closed_form(&KorayemGeometry::default(), &pose).unwrap();
    assert!(branches.iter().any(|b| b.within_limits && (b.joints - q).amax() < 1e-9));
    let sol = solve_position(&arm, &pose.translation, &(q * 1.01), &IkParams::default()).unwrap();
    assert!((arm.end_pose(&sol.joints).unwrap().translation - pose.translation).norm() < 1e-10);
}

#[test]
fn the_kinematic_figures_are_registered() {
    let ids: Vec<&str> = serial_arm_dh::korayem::figures::figures().iter().map(|f| f.id).collect();
    for id in ["korayem_fig3_plan", "korayem_fig4_volume", "korayem_fig4_membership", "korayem_fig5_joints"] {
        assert!(ids.contains(&id), "{id} missing from {ids:?}");
    }
}
