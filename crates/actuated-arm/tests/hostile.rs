//! Hostile inputs for every public entry point of actuated-arm: no panic, no non-finite `Ok`, no
//! call over a second (`test_support::check`). `HOSTILE_CASES=10000` runs the full count.

use actuated_arm::arm::{ActuatorInputs, Arm, ArmPose, JointAngles, joint_distance};
use actuated_arm::bodies::ShoulderBodies;
use actuated_arm::chain::EquivalentChain;
use actuated_arm::design::{ChainDesign, Design, DriveDesign, Stroke};
use actuated_arm::dexterity::{
    DexterityParams, Reachable, ScanResolution, dexterity, planar_range, section, swing_twist, tilt,
};
use actuated_arm::elbow::Elbow;
use actuated_arm::forward::EulerBounds;
use actuated_arm::revolute::{LinearDrive, feasible_intervals};
use actuated_arm::shoulder::{EulerConvention, Shoulder};
use actuated_arm::wrist::Wrist;
use kin_core::rotation::EulerZyx;
use nalgebra::{Isometry3, Matrix3, Quaternion, Rotation3, Translation3, UnitQuaternion, Vector2, Vector3};
use proptest::prelude::*;
use test_support::{Outcome, array, check, hostile_f64, hostile_in};

fn arm() -> Arm {
    Arm::new(&Design::default()).unwrap()
}

/// A rotation: mostly ZYX of in-range angles (valid), sometimes a matrix of hostile entries.
fn rotation() -> impl Strategy<Value = Rotation3<f64>> {
    prop_oneof![
        3 => array::<3, _>(hostile_in(-3.2, 3.2)).prop_map(|a| kin_core::rotation::zyx(a[0], a[1], a[2])),
        1 => array::<9, _>(hostile_f64()).prop_map(|m| Rotation3::from_matrix_unchecked(Matrix3::from_column_slice(&m))),
    ]
}

fn joints() -> impl Strategy<Value = JointAngles> {
    (rotation(), array::<3, _>(hostile_in(-4.0, 4.0))).prop_map(|(r, t)| JointAngles {
        shoulder: r,
        theta1: t[0],
        theta2: t[1],
        theta3: t[2],
    })
}

fn inputs() -> impl Strategy<Value = ActuatorInputs> {
    (array::<3, _>(hostile_in(190.0, 350.0)), array::<3, _>(hostile_in(-3.5, 350.0))).prop_map(|(s, x)| {
        ActuatorInputs { shoulder_mm: s, l1_mm: x[0].abs(), theta2: x[1] / 100.0, l3_mm: x[2].abs() }
    })
}

fn goal() -> impl Strategy<Value = Isometry3<f64>> {
    (array::<3, _>(hostile_in(-800.0, 800.0)), array::<4, _>(hostile_in(-1.0, 1.0)), any::<bool>()).prop_map(
        |(t, q, normalise)| {
            let q = Quaternion::new(q[0], q[1], q[2], q[3]);
            let r =
                if normalise { UnitQuaternion::from_quaternion(q) } else { UnitQuaternion::new_unchecked(q) };
            Isometry3::from_parts(Translation3::new(t[0], t[1], t[2]), r)
        },
    )
}

fn pose_numbers(p: &ArmPose) -> Vec<f64> {
    let mut v: Vec<f64> = p.joints.shoulder.matrix().iter().copied().collect();
    v.extend([
        p.joints.theta1,
        p.joints.theta2,
        p.joints.theta3,
        p.inputs.l1_mm,
        p.inputs.theta2,
        p.inputs.l3_mm,
    ]);
    v.extend(p.inputs.shoulder_mm);
    v.extend(p.tool.translation.vector.iter().chain(p.tool.rotation.coords.iter()));
    v
}

fn poses(r: actuated_arm::Result<Vec<ArmPose>>) -> Outcome {
    match r {
        Ok(ps) => Outcome::Ok(ps.iter().flat_map(pose_numbers).collect()),
        Err(_) => Outcome::Err,
    }
}

fn pose(r: actuated_arm::Result<ArmPose>) -> Outcome {
    poses(r.map(|p| vec![p]))
}

fn roots(r: actuated_arm::Result<actuated_arm::revolute::AngleRoots>) -> Outcome {
    Outcome::of(r.map(|x| x.as_slice().to_vec()))
}

/// A design with one number (picked by index) replaced by a hostile value.
fn design() -> impl Strategy<Value = Design> {
    (0usize..40, hostile_f64()).prop_map(|(k, x)| {
        let mut d = Design::default();
        let s = &mut d.shoulder;
        match k {
            0..=2 => s.base_mm[k % 3].x = x,
            3..=5 => s.platform_mm[k % 3].z = x,
            6 => s.stroke.min_mm = x,
            7 => s.stroke.max_mm = x,
            8 => d.elbow.l1.fixed_mm.x = x,
            9 => d.elbow.l1.moving_mm.y = x,
            10 => d.elbow.l2.stroke.max_mm = x,
            11 => d.elbow.range_deg[0] = x,
            12 => d.elbow.range_deg[1] = x,
            13 => d.wrist.l3.fixed_mm.y = x,
            14 => d.wrist.l3.stroke.min_mm = x,
            15 => d.wrist.range_deg[1] = x,
            16 => d.chain.d0_mm = x,
            17 => d.chain.a1_mm = x,
            18 => d.chain.d2_mm = x,
            19 => d.chain.a3_mm = x,
            20 => d.chain.elbow_offset_deg = x,
            21 => d.chain.wrist_offset_deg = x,
            22 => d.chain.servo_range_deg[0] = x,
            23 => d.bodies.actuator_diameter_mm = x,
            24 => d.bodies.rod_end_mm = x,
            25 => d.bodies.ball_diameter_mm = x,
            26 => d.bodies.platform_radius_mm = x,
            27 => d.bodies.base_radius_mm = x,
            28 => d.bodies.plate_standoff_mm = x,
            29 => d.bodies.upper_arm_length_mm = x,
            30 => d.bodies.plate_thickness_mm = x,
            // Sizes scaled together: large but finite designs must build and compute or fail.
            _ => {
                let f = if x.is_finite() && x != 0.0 { x.abs() } else { 1e5 };
                for p in s.base_mm.iter_mut().chain(s.platform_mm.iter_mut()) {
                    *p *= f;
                }
                s.stroke = Stroke { min_mm: s.stroke.min_mm * f, max_mm: s.stroke.max_mm * f };
                d.chain.d0_mm *= f;
                d.chain.d2_mm *= f;
            }
        }
        d
    })
}

#[test]
fn design_and_arm() {
    check("Design::validate", design(), |d| Outcome::of(d.validate()));
    check("Arm::new", design(), |d| Outcome::of(Arm::new(&d).map(|_| ())));
    check("ShoulderBodies::new", design(), |d| {
        Outcome::of(ShoulderBodies::new(&d.shoulder, &d.bodies).map(|_| ()))
    });
    check("EquivalentChain::new", design(), |d| Outcome::of(EquivalentChain::new(&d.chain).map(|c| c.d0())));
    check("Shoulder::new", design(), |d| Outcome::of(Shoulder::new(&d.shoulder).map(|_| ())));
    check("Elbow::new", design(), |d| Outcome::of(Elbow::new(&d.elbow).map(|e| e.allowed_hull())));
    check("Wrist::new", design(), |d| Outcome::of(Wrist::new(&d.wrist).map(|w| w.allowed_hull())));
    // A design that builds answers the paper's simulation case with finite numbers or an error.
    check("Arm::forward_all on hostile designs", design(), |d| match Arm::new(&d) {
        Ok(a) => poses(a.forward_all(&actuated_arm::figures::FIG12_INPUTS)),
        Err(_) => Outcome::Err,
    });
    check("Arm::inverse on hostile designs", (design(), goal()), |(d, g)| match Arm::new(&d) {
        Ok(a) => poses(a.inverse(&g)),
        Err(_) => Outcome::Err,
    });
}

#[test]
fn arm_kinematics() {
    let a = arm();
    check("Arm::forward_all", inputs(), |x| poses(a.forward_all(&x)));
    check("Arm::forward_near", (inputs(), joints()), |(x, q)| pose(a.forward_near(&x, &q)));
    check("Arm::forward_lm", (inputs(), array::<6, _>(hostile_in(-3.2, 3.2))), |(x, b)| {
        let bounds = EulerBounds { lower: [b[0], b[1], b[2]], upper: [b[3], b[4], b[5]] };
        pose(a.forward_lm(&x, &bounds))
    });
    check("Arm::actuators_of", joints(), |q| {
        Outcome::of(a.actuators_of(&q).map(|x| {
            let mut v = x.shoulder_mm.to_vec();
            v.extend([x.l1_mm, x.theta2, x.l3_mm]);
            v
        }))
    });
    check("Arm::inverse", goal(), |g| poses(a.inverse(&g)));
    check("Arm::theta1_of_elbow", hostile_f64(), |x| Outcome::of(a.theta1_of_elbow(x)));
    check("Arm::theta3_of_wrist", hostile_f64(), |x| Outcome::of(a.theta3_of_wrist(x)));
    check("joint_distance", (joints(), joints()), |(p, q)| Outcome::of(joint_distance(&p, &q)));
    check("JointAngles::check", joints(), |q| Outcome::of(q.check()));
    let c = a.chain();
    check("EquivalentChain::tool", joints(), |q| Outcome::of(c.tool(&q)));
    check("EquivalentChain::frames", joints(), |q| Outcome::of(c.frames(&q).map(|f| f.to_vec())));
    check("EquivalentChain::inverse", (goal(), array::<2, _>(hostile_in(-7.0, 7.0))), |(g, r)| {
        Outcome::of(c.inverse(&g, r).map(|qs| {
            qs.iter()
                .flat_map(|q| {
                    q.shoulder
                        .matrix()
                        .iter()
                        .copied()
                        .chain([q.theta1, q.theta2, q.theta3])
                        .collect::<Vec<_>>()
                })
                .collect::<Vec<_>>()
        }))
    });
    check("EquivalentChain::new (chain table)", array::<4, _>(hostile_in(-500.0, 500.0)), |v| {
        let d = ChainDesign { d0_mm: v[0], a1_mm: v[1], d2_mm: v[2], a3_mm: v[3], ..ChainDesign::default() };
        Outcome::of(EquivalentChain::new(&d).map(|c| c.d0()))
    });
}

#[test]
fn shoulder() {
    let a = arm();
    let s = a.shoulder();
    let fk = a.shoulder_fk();
    check("Shoulder::try_lengths", rotation(), |r| Outcome::of(s.try_lengths(&r)));
    check("Shoulder::lengths_checked", rotation(), |r| Outcome::of(s.lengths_checked(&r)));
    check("Shoulder::vectors", rotation(), |r| Outcome::of(s.vectors(&r)));
    check("Shoulder::in_stroke", rotation(), |r| Outcome::ok(s.in_stroke(&r)));
    check("Shoulder::check_lengths", array::<3, _>(hostile_in(150.0, 350.0)), |l| {
        Outcome::of(s.check_lengths(l))
    });
    check("Shoulder::lengths_euler", (any::<bool>(), array::<3, _>(hostile_in(-4.0, 4.0))), |(p, e)| {
        let conv = if p { EulerConvention::Printed } else { EulerConvention::Zyx };
        Outcome::of(s.lengths_euler(conv, e[0], e[1], e[2]))
    });
    check("EulerConvention::rotation", array::<3, _>(hostile_in(-4.0, 4.0)), |e| {
        Outcome::of(EulerConvention::Zyx.rotation(e[0], e[1], e[2]))
    });
    check("EulerConvention::angles", rotation(), |r| {
        Outcome::of(EulerConvention::Printed.angles(&r).map(|e| [e.z, e.y, e.x]))
    });
    check("ShoulderForward::solve_all", array::<3, _>(hostile_in(190.0, 350.0)), |l| {
        Outcome::of(fk.solve_all(l).map(|all| {
            all.as_slice()
                .iter()
                .flat_map(|x| x.rotation.matrix().iter().copied().collect::<Vec<_>>())
                .collect::<Vec<_>>()
        }))
    });
    check("ShoulderForward::track", (array::<3, _>(hostile_in(190.0, 350.0)), rotation()), |(l, r)| {
        Outcome::of(fk.track(l, &r).map(|t| t.rotation))
    });
    check(
        "ShoulderForward::levenberg_marquardt",
        (
            array::<3, _>(hostile_in(190.0, 350.0)),
            array::<6, _>(hostile_in(-3.2, 3.2)),
            array::<3, _>(hostile_in(-3.2, 3.2)),
        ),
        |(l, b, x0)| {
            let bounds = EulerBounds { lower: [b[0], b[1], b[2]], upper: [b[3], b[4], b[5]] };
            let start = EulerZyx::new(x0[0], x0[1], x0[2]);
            Outcome::of(fk.levenberg_marquardt(l, &bounds, Some(start)).map(|s| s.rotation))
        },
    );
    check("Stroke::check", hostile_in(100.0, 400.0), |l| Outcome::of(s.stroke().check("S1", l)));
}

#[test]
fn drives() {
    let a = arm();
    let (e, w) = (a.elbow(), a.wrist());
    let l1 = e.l1();
    check("LinearDrive::new", array::<6, _>(hostile_in(-300.0, 300.0)), |v| {
        let d = DriveDesign {
            fixed_mm: Vector2::new(v[0], v[1]),
            moving_mm: Vector2::new(v[2], v[3]),
            stroke: Stroke { min_mm: v[4], max_mm: v[5] },
        };
        Outcome::of(LinearDrive::new("L1", d).map(|d| d.length(0.5).unwrap_or(0.0)))
    });
    check("LinearDrive::length", hostile_in(-4.0, 4.0), |t| Outcome::of(l1.length(t)));
    check("LinearDrive::length_derivative", hostile_in(-4.0, 4.0), |t| Outcome::of(l1.length_derivative(t)));
    check("LinearDrive::quadratic", hostile_in(0.0, 400.0), |d| Outcome::of(l1.quadratic(d)));
    check("LinearDrive::angles_on_circle", hostile_in(0.0, 400.0), |d| {
        Outcome::ok(l1.angles_on_circle(d).as_slice().to_vec())
    });
    check(
        "LinearDrive::angles_from_length",
        (hostile_in(190.0, 350.0), array::<2, _>(hostile_in(-4.0, 4.0))),
        |(d, r)| roots(l1.angles_from_length(d, r)),
    );
    check(
        "LinearDrive::angle_from_length",
        (hostile_in(190.0, 350.0), array::<2, _>(hostile_in(-4.0, 4.0))),
        |(d, r)| Outcome::of(l1.angle_from_length(d, r)),
    );
    check("LinearDrive::fold_angles", array::<2, _>(hostile_in(-4.0, 4.0)), |r| roots(l1.fold_angles(r)));
    check("LinearDrive::is_injective_on", array::<2, _>(hostile_in(-4.0, 4.0)), |r| {
        Outcome::ok(l1.is_injective_on(r))
    });
    check("feasible_intervals", array::<2, _>(hostile_in(-4.0, 4.0)), |r| {
        Outcome::of(feasible_intervals(&[l1, e.l2()], r).map(|v| v.concat()))
    });
    check("Elbow::lengths", hostile_in(-3.5, 0.0), |t| Outcome::of(e.lengths(t)));
    check("Elbow::angles_from_l1", hostile_in(190.0, 350.0), |d| roots(e.angles_from_l1(d)));
    check("Elbow::angle_from_l1", hostile_in(190.0, 350.0), |d| Outcome::of(e.angle_from_l1(d)));
    check("Elbow::l2_from_l1", hostile_in(190.0, 350.0), |d| Outcome::of(e.l2_from_l1(d)));
    check("Elbow::check_consistency", array::<3, _>(hostile_in(0.0, 350.0)), |v| {
        Outcome::of(e.check_consistency(v[0], v[1], v[2] / 100.0))
    });
    check("Wrist::length", hostile_in(-2.0, 1.0), |t| Outcome::of(w.length(t)));
    check("Wrist::angles_from_length", hostile_in(140.0, 250.0), |d| roots(w.angles_from_length(d)));
}

#[test]
fn dexterity_and_bodies() {
    let a = arm();
    let d = a.design();
    let bodies = ShoulderBodies::new(&d.shoulder, &d.bodies).unwrap();
    check("ShoulderBodies::clearance", rotation(), |r| {
        Outcome::of(bodies.clearance(&r).map(|c| c.clearance_mm))
    });
    check("tilt", rotation(), |r| Outcome::of(tilt(&r)));
    check("swing_twist", array::<3, _>(hostile_in(-4.0, 4.0)), |v| {
        Outcome::of(swing_twist(v[0], v[1], v[2]))
    });
    let counts = prop_oneof![Just(0usize), Just(1), 1usize..3000, Just(usize::MAX), Just(100_000_001)];
    check(
        "dexterity",
        (
            counts.clone(),
            any::<u64>(),
            proptest::collection::vec(hostile_in(-5.0, 20.0), 0..10),
            any::<bool>(),
        ),
        |(n, seed, c, with)| {
            let p = DexterityParams { samples: n, seed, bodies: with.then_some(&bodies), clearances_mm: &c };
            Outcome::of(dexterity(a.shoulder(), &p).map(|r| {
                let mut v = vec![r.fraction, r.standard_error, r.max_tilt];
                for f in &r.collision_free {
                    v.extend([f.clearance_mm, f.fraction, f.standard_error, f.max_tilt]);
                }
                v
            }))
        },
    );
    let small = prop_oneof![Just(0usize), 1usize..24, Just(usize::MAX), Just(5000)];
    let reach = Reachable { shoulder: a.shoulder(), bodies: Some((&bodies, 0.0)) };
    check("planar_range", (hostile_in(-4.0, 4.0), small.clone(), small.clone()), |(az, t, k)| {
        let r = ScanResolution { tilt_steps: t, twist_steps: k };
        Outcome::of(
            planar_range(&reach, az, r).map(|p| {
                [p.azimuth, p.any_twist, p.no_twist, p.any_twist_interval[0], p.no_twist_interval[1]]
            }),
        )
    });
    check(
        "section",
        (
            proptest::option::of(hostile_in(-4.0, 4.0)),
            proptest::collection::vec(hostile_in(-4.0, 4.0), 0..6),
            small.clone(),
            small,
        ),
        |(tw, az, t, k)| {
            let r = ScanResolution { tilt_steps: t, twist_steps: k };
            Outcome::of(
                section(&reach, tw, &az, r)
                    .map(|rays| rays.iter().flat_map(|r| [r.azimuth, r.boundary_tilt]).collect::<Vec<_>>()),
            )
        },
    );
    check("Reachable::contains", rotation(), |r| Outcome::ok(reach.contains(&r)));
    check("max_tilt::refine", rotation(), |r| {
        Outcome::of(actuated_arm::max_tilt::refine(a.shoulder(), &r).map(|m| [m.tilt, m.azimuth, m.twist]))
    });
    let tiny = prop_oneof![Just(0usize), 1usize..6, Just(usize::MAX)];
    check("sensitivity::collision_cone", (tiny.clone(), tiny.clone(), tiny.clone()), |(n, t, k)| {
        let r = ScanResolution { tilt_steps: t, twist_steps: k };
        Outcome::of(actuated_arm::sensitivity::collision_cone(a.shoulder(), &bodies, n, r))
    });
    check("sensitivity::cone_sensitivity", (design(), tiny.clone(), tiny), |(d, n, t)| {
        let r = ScanResolution { tilt_steps: t, twist_steps: 2 };
        Outcome::of(actuated_arm::sensitivity::cone_sensitivity(&d, n, r).map(|rows| {
            rows.iter().flat_map(|x| [x.default_mm, x.cone[0], x.cone[1], x.cone[2]]).collect::<Vec<_>>()
        }))
    });
    let _ = Vector3::<f64>::zeros();
}

/// The MJCF export and the spanning-tree URDF: an `Ok` holds only finite numbers.
#[test]
fn mjcf_exports() {
    check("mjcf::export", (design(), 0usize..3), |(d, poses)| match actuated_arm::mjcf::export(&d, poses) {
        Ok(e) => Outcome::Ok(e.numbers()),
        Err(_) => Outcome::Err,
    });
    check("mjcf::urdf", design(), |d| match actuated_arm::mjcf::urdf(&d) {
        Ok(text) => Outcome::Ok(workspace_sweep::export::xml::numbers(&text)),
        Err(_) => Outcome::Err,
    });
}
