//! Cross-crate tests: actuated-arm against kin-core, collision and serial-arm-dh.

use actuated_arm::arm::{Arm, JointAngles};
use actuated_arm::design::Design;
use kin_core::rotation::rotation_distance;
use kin_core::so3::random_rotation;
use nalgebra::{Isometry3, SVector, Translation3};

fn arm() -> Arm {
    Arm::new(&Design::default()).unwrap()
}

/// The arm's chain is serial-arm-dh's general DH chain behind the shoulder's rotation and
/// `Tz(d_0)`: its tool pose equals the product of kin-core's link transforms
/// `g_e^s Tz(d_0) g_1^0(θ_1) g_2^1(θ_2) g_3^2(θ_3) g_T^3`, computed independently here.
#[test]
fn the_equivalent_chain_is_serial_arm_dhs_chain() {
    let a = arm();
    let links = a.chain().links();
    for i in 0..50u64 {
        let u = |k: u64| kin_core::so3::SplitMix64::for_index(k, i).next_f64() * 6.0 - 3.0;
        let q = JointAngles {
            shoulder: random_rotation(4, i).to_rotation_matrix(),
            theta1: u(1),
            theta2: u(2),
            theta3: u(3),
        };
        let ours = a.chain().tool(&q).unwrap();
        let g0 = Isometry3::from_parts(Translation3::new(0.0, 0.0, a.chain().d0()), Default::default());
        let product = kin_core::dh::isometry(&q.shoulder, &nalgebra::Vector3::zeros())
            * g0
            * links[0].transform(q.theta1)
            * links[1].transform(q.theta2)
            * links[2].transform(q.theta3)
            * links[3].transform(0.0);
        assert!((ours.translation.vector - product.translation.vector).norm() < 1e-9);
        assert!(
            rotation_distance(&ours.rotation.to_rotation_matrix(), &product.rotation.to_rotation_matrix())
                < 1e-9
        );
        let serial = a.chain().serial().end_pose(&SVector::<f64, 4>::new(q.theta1, q.theta2, q.theta3, 0.0));
        assert!(serial.is_ok());
    }
}

/// The shoulder is kin-core's three-leg spherical wrist: its lengths are the wrist's, and its
/// complete forward kinematics finds every in-stroke random pose.
#[test]
fn the_shoulder_is_kin_cores_spherical_wrist() {
    let a = arm();
    let mut hits = 0;
    for i in 0..400 {
        let r = random_rotation(8, i).to_rotation_matrix();
        assert_eq!(a.shoulder().lengths(&r), a.shoulder().legs().lengths(&r));
        if a.shoulder().in_stroke(&r) {
            hits += 1;
            let all = a.shoulder_fk().solve_all(a.shoulder().lengths(&r)).unwrap();
            assert!(all.nearest(&r).unwrap().1 < 1e-8);
        }
    }
    assert!(hits > 50);
}

/// The collision bodies use the collision crate's segment distances: two actuators' capsules at
/// the home pose are as far apart as collision::segment_segment says, less two radii.
#[test]
fn actuator_clearance_uses_the_collision_crate() {
    let d = Design::default();
    let b = actuated_arm::bodies::ShoulderBodies::new(&d.shoulder, &d.bodies).unwrap();
    let c = b.clearance(&nalgebra::Rotation3::identity()).unwrap();
    assert!(c.clearance_mm > 0.0);
    let s = &d.shoulder;
    let seg = collision::segment_segment(&s.base_mm[0], &s.platform_mm[0], &s.base_mm[1], &s.platform_mm[1]);
    assert!(seg.distance - d.bodies.actuator_diameter_mm >= c.clearance_mm - 1e-9);
}
