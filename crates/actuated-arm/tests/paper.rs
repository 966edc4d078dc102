//! Every number of Suh, Deacon and Keller that this crate reproduces, with its tolerance.

use core::f64::consts::PI;

use actuated_arm::arm::{Arm, joint_distance};
use actuated_arm::bodies::ShoulderBodies;
use actuated_arm::design::Design;
use actuated_arm::dexterity::{Reachable, ScanResolution, planar_range, section, tilt};
use actuated_arm::figures::{FIG10_INPUTS, FIG12_INPUTS};
use actuated_arm::forward::EulerBounds;
use kin_core::rotation::{rot_z, rotation_distance};

fn arm() -> Arm {
    Arm::new(&Design::default()).unwrap()
}

/// Fig. 8: equal lengths (260 mm each, Sec. V-B) are a turn about z of either sign, and nothing
/// else: exactly two real assemblies, ψ = ±100.18°. The bounded LM of Sec. IV-A picks the sign
/// by its ψ bounds.
#[test]
fn fig8_and_fig12_sign_ambiguity() {
    let a = arm();
    let all = a.shoulder_fk().solve_all([260.0; 3]).unwrap();
    assert_eq!(all.len(), 2);
    let psi = ((65126.16 - 260.0f64 * 260.0) / 14000.0).acos();
    for s in [1.0, -1.0] {
        let (_, d) = all.nearest(&rot_z(s * psi)).unwrap();
        assert!(d < 1e-5, "{d}"); // table coordinates are rounded to 1e-4 mm
    }
    let mut pos = EulerBounds::default();
    pos.lower[0] = 0.0;
    let mut neg = EulerBounds::default();
    neg.upper[0] = 0.0;
    let p = a.shoulder_fk().levenberg_marquardt([260.0; 3], &pos, None).unwrap();
    let n = a.shoulder_fk().levenberg_marquardt([260.0; 3], &neg, None).unwrap();
    assert!(
        (p.angles.z - psi).abs() < 1e-5 && p.angles.y.abs() < 1e-5 && p.angles.x.abs() < 1e-5,
        "{:?}",
        p.angles
    );
    assert!((n.angles.z + psi).abs() < 1e-5, "{:?}", n.angles);
    assert!((psi.to_degrees() - 100.18).abs() < 0.01);
}

/// Fig. 10 (286, 197, 197) mm: four real assemblies in two mirror pairs (y -> -y, since S2 = S3),
/// tilted 50.50° and 92.68° off z. The paper's hardware "modelled after Fig. 10" reaches 45°.
#[test]
fn fig10_all_assemblies() {
    let a = arm();
    let all = a.shoulder_fk().solve_all([286.0, 197.0, 197.0]).unwrap();
    assert_eq!(all.len(), 4);
    assert_eq!(all.complex_roots, 4);
    let mut tilts: Vec<f64> =
        all.as_slice().iter().map(|x| tilt(&x.rotation).unwrap().to_degrees()).collect();
    tilts.sort_by(f64::total_cmp);
    for (t, e) in tilts.iter().zip([50.498, 50.498, 92.679, 92.679]) {
        assert!((t - e).abs() < 1e-3, "{tilts:?}");
    }
    // Every assembly's mirror image is also an assembly.
    let m = nalgebra::Matrix3::from_diagonal(&nalgebra::Vector3::new(1.0, -1.0, 1.0));
    for x in all.as_slice() {
        let mirrored = nalgebra::Rotation3::from_matrix_unchecked(m * x.rotation.matrix() * m);
        assert!(all.nearest(&mirrored).unwrap().1 < 1e-6);
    }
    // The paper's LM: f is not convex (from the middle of the default bounds it stalls in a local
    // minimum with 12.7 mm residual); bounds around one assembly, ψ >= 0, find it.
    let stalled = a.shoulder_fk().levenberg_marquardt([286.0, 197.0, 197.0], &EulerBounds::default(), None);
    assert!(matches!(stalled, Err(actuated_arm::ArmError::NotConverged { .. })));
    let b = EulerBounds { lower: [0.0, -PI / 2.0, -PI / 2.0], upper: [PI / 2.0, 0.0, 0.0] };
    let lm = a.shoulder_fk().levenberg_marquardt([286.0, 197.0, 197.0], &b, None).unwrap();
    let (_, d) = all.nearest(&lm.rotation).unwrap();
    assert!(d < 1e-8 && (tilt(&lm.rotation).unwrap().to_degrees() - 50.498).abs() < 1e-3, "{:?}", lm.angles);
}

/// Both simulation cases, the whole arm: every solution's actuator lengths are the inputs, and
/// the inverse kinematics of each solution's tool pose returns it.
#[test]
fn simulation_cases_round_trip() {
    let a = arm();
    for (x, n) in [(FIG10_INPUTS, 4), (FIG12_INPUTS, 2)] {
        let poses = a.forward_all(&x).unwrap();
        assert_eq!(poses.len(), n);
        for p in &poses {
            let back = a.actuators_of(&p.joints).unwrap();
            for k in 0..3 {
                assert!((back.shoulder_mm[k] - x.shoulder_mm[k]).abs() < 1e-9);
            }
            assert!((back.l1_mm - x.l1_mm).abs() < 1e-9 && (back.l3_mm - x.l3_mm).abs() < 1e-9);
            let ik = a.inverse(&p.tool).unwrap();
            assert!(ik.iter().any(|s| joint_distance(&s.joints, &p.joints).unwrap() < 1e-8));
            // The tracker from a nearby pose finds the same solution.
            let mut near = p.joints;
            near.shoulder = kin_core::rotation::rot_x(0.01) * near.shoulder;
            let tr = a.forward_near(&x, &near).unwrap();
            assert!(rotation_distance(&tr.joints.shoulder, &p.joints.shoulder) < 1e-10);
        }
    }
}

/// Algorithm 1 with the paper's design. The paper states no fraction, only the goal "ideally
/// half", so the fraction is checked against an independent estimate (the equal-measure Euler
/// grid) and the goal: below half. The range in a single plane: the paper's "≈ 150°" within 10%
/// for the narrowest plane through z; the plane through a base point is wider.
#[test]
fn dexterity_numbers() {
    let a = arm();
    let rep = actuated_arm::dexterity::dexterity(
        a.shoulder(),
        &actuated_arm::dexterity::DexterityParams {
            samples: 200_000,
            seed: 5,
            bodies: None,
            clearances_mm: &[],
        },
    )
    .unwrap();
    let g = kin_core::so3::So3Grid::with_about(200_000).unwrap();
    let grid: f64 = (0..g.len())
        .map(|i| g.sample(i))
        .filter(|w| a.shoulder().in_stroke(&w.rotation))
        .map(|w| w.weight)
        .sum();
    assert!((rep.fraction - grid).abs() < 4.0 * rep.standard_error + 0.01, "{} vs {grid}", rep.fraction);
    assert!(rep.fraction < 0.5);
    let reach = Reachable { shoulder: a.shoulder(), bodies: None };
    let res = ScanResolution { tilt_steps: 720, twist_steps: 72 };
    let narrow = planar_range(&reach, PI / 2.0, res).unwrap();
    let narrow = (narrow.any_twist_interval[1] - narrow.any_twist_interval[0]).to_degrees();
    assert!((narrow - 150.0).abs() < 0.1 * 150.0, "{narrow}");
    let wide = planar_range(&reach, 0.0, res).unwrap();
    let wide = (wide.any_twist_interval[1] - wide.any_twist_interval[0]).to_degrees();
    assert!(wide > narrow, "{wide} <= {narrow}");
}

/// Sec. V-A: "only able to achieve a 45° offset from the z-axis". The collision-free cone is a
/// consequence of our body sizes (the paper gives none; `suh_cone_sensitivity` shows how it
/// moves with each), so no value is asserted: collisions shrink the cone, bigger actuators do
/// not widen it, and the cone of the default bodies lies strictly between 0 and the strokes-only
/// cone.
#[test]
fn collisions_shrink_the_cone() {
    let a = arm();
    let d = a.design();
    let bodies = ShoulderBodies::new(&d.shoulder, &d.bodies).unwrap();
    let res = ScanResolution { tilt_steps: 180, twist_steps: 36 };
    let az: Vec<f64> = (0..12).map(|i| PI * i as f64 / 6.0).collect();
    let cone = |reach: &Reachable| {
        section(reach, None, &az, res).unwrap().iter().map(|r| r.boundary_tilt).fold(f64::INFINITY, f64::min)
    };
    let free = cone(&Reachable { shoulder: a.shoulder(), bodies: None });
    let coll = cone(&Reachable { shoulder: a.shoulder(), bodies: Some((&bodies, 0.0)) });
    assert!(coll > 0.0 && coll < free, "{coll} vs {free}");
    let mut fat = d.bodies;
    fat.actuator_diameter_mm *= 1.5;
    let fat = ShoulderBodies::new(&d.shoulder, &fat).unwrap();
    assert!(cone(&Reachable { shoulder: a.shoulder(), bodies: Some((&fat, 0.0)) }) <= coll);
}
