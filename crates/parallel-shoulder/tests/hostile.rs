//! Hostile inputs against every public entry point of parallel-shoulder (issue 10): no panic, no
//! call over a second, and every `Ok` finite. `HOSTILE_CASES=10000` runs the full count.

use kin_core::spherical::TrackParams;
use nalgebra::{Matrix3, Rotation3, Vector3};
use parallel_shoulder::design::{Design, Mechanism};
use parallel_shoulder::human_shoulder::{self as human, BaseMounting, HumanAngles, HumanMapping};
use parallel_shoulder::inverse::PlatformAngles;
use parallel_shoulder::jacobian::{CentralLeg, Conditioning, euler_rate_matrix};
use parallel_shoulder::sensitivity::SensitivityNorms;
use parallel_shoulder::workspace::{WorkspaceGrid, WorkspaceLimits, random_pose, tilt_to_angles};
use parallel_shoulder::{direct, figures};
use proptest::prelude::*;
use test_support::{Outcome, array, check, hostile_f64, hostile_in};

fn paper() -> Mechanism {
    Design::default().build().unwrap()
}

/// Designs: valid ones around the paper's, and ones hostile in any field.
fn design() -> impl Strategy<Value = Design> {
    let valid = (0.5..2.0f64, 0.1..0.3f64, 0.35..0.7f64, 0.6..0.9f64, 0.3..0.6f64, 0.1..0.3f64, -1.6..0.1f64)
        .prop_map(|(h, s, p, d, rb, rp, phi_r0)| Design {
            h,
            s_max_rad: s,
            phi_max_rad: p,
            d_over_h: d,
            r_b_over_h: rb,
            r_p_over_h: rp,
            phi_r0_rad: phi_r0,
            ..Design::default()
        });
    prop_oneof![2 => valid, 1 => hostile_design()]
}

fn hostile_design() -> impl Strategy<Value = Design> {
    (
        array::<6, _>(hostile_in(0.05, 1.0)),
        hostile_in(-1.6, 0.1),
        (proptest::option::of(hostile_in(0.0, 0.6)), hostile_in(-0.5, 0.0), hostile_in(0.0, 0.3)),
    )
        .prop_map(|(v, phi_r0, (inc, rmin, rmax))| Design {
            h: v[0] * 2.0,
            s_max_rad: v[1] * 0.5,
            phi_max_rad: v[2] * 1.2,
            d_over_h: v[3],
            r_b_over_h: v[4],
            r_p_over_h: v[5] * 0.5,
            phi_r0_rad: phi_r0,
            workspace: WorkspaceLimits {
                inclination_max_rad: inc,
                rotation_min_rad: rmin,
                rotation_max_rad: rmax,
            },
        })
}

fn angles() -> impl Strategy<Value = PlatformAngles> {
    array::<3, _>(hostile_in(-1.5, 1.5)).prop_map(|a| PlatformAngles::new(a[0], a[1], a[2]))
}

/// Rotations: proper ones, and raw matrices from hostile entries (not rotations at all).
fn rotation() -> impl Strategy<Value = Rotation3<f64>> {
    prop_oneof![
        3 => angles().prop_map(|a| PlatformAngles::new(a.phi_f % 3.0, a.phi_a % 3.0, a.phi_r % 3.0).rotation()),
        1 => array::<9, _>(hostile_f64()).prop_map(|m| Rotation3::from_matrix_unchecked(Matrix3::from_column_slice(&m))),
    ]
}

fn count() -> impl Strategy<Value = usize> {
    prop_oneof![4 => 0usize..40, 1 => proptest::sample::select(vec![usize::MAX, 1 << 40, 1 << 22, 1 << 17])]
}

#[test]
fn design_build() {
    check("Design::build", design(), |d| Outcome::of(d.build().map(|m| (m.a(), m.l0_min(), m.l0_max()))));
}

#[test]
fn inverse_kinematics() {
    check("Mechanism::inverse", (design(), angles()), |(d, p)| match d.build() {
        Ok(m) => Outcome::of(m.inverse(&p).map(|l| (l.actuators(), l.vectors, *l.rotation.matrix()))),
        Err(_) => Outcome::Err,
    });
    let m = paper();
    check("Mechanism::actuator_lengths", angles(), |p| Outcome::of(m.actuator_lengths(&p)));
    check("Mechanism::outer_lengths", (rotation(), hostile_in(0.0, 1.0)), |(r, l0)| {
        Outcome::of(m.outer_lengths(&r, l0))
    });
}

#[test]
fn control_law() {
    let m = paper();
    check("Mechanism::central_length", hostile_in(0.0, 0.6), |x| Outcome::of(m.central_length(x)));
    check("Mechanism::inclination_from_central_length", hostile_in(0.4, 0.61), |x| {
        Outcome::of(m.inclination_from_central_length(x))
    });
    check("Mechanism::og_distance", (hostile_in(0.0, 1.0), hostile_in(0.0, 0.6)), |(l0, phi)| {
        Outcome::of(m.og_distance(l0, phi))
    });
    check("Mechanism::link_inclination", hostile_in(0.0, 0.6), |x| Outcome::of(m.link_inclination(x)));
    check("Mechanism::inclination_from_link", hostile_in(0.0, 0.3), |x| {
        Outcome::of(m.inclination_from_link(x))
    });
}

#[test]
fn jacobian_and_velocity() {
    for form in [CentralLeg::Fixed, CentralLeg::ControlLaw] {
        check("Mechanism::jacobian", (design(), angles()), |(d, p)| match d.build() {
            Ok(m) => Outcome::of(m.jacobian(&p, form).map(|(l, j)| (l.actuators(), j))),
            Err(_) => Outcome::Err,
        });
    }
    let m = paper();
    check("Mechanism::angular_velocity", (angles(), array::<3, _>(hostile_f64())), |(p, r)| {
        Outcome::of(m.angular_velocity(&p, &Vector3::from(r), CentralLeg::ControlLaw))
    });
    check("Mechanism::central_gradient", angles(), |p| Outcome::of(m.central_gradient(&p)));
    check("euler_rate_matrix", angles(), |p| Outcome::of(euler_rate_matrix(&p)));
    let matrix = || array::<9, _>(hostile_in(-2.0, 2.0)).prop_map(|m| Matrix3::from_column_slice(&m));
    check("Conditioning::of", matrix(), |j| {
        Outcome::of(Conditioning::of(&j).map(|c| (c.sigma_min, c.sigma_max)))
    });
    check("SensitivityNorms::of", matrix(), |j| Outcome::of(SensitivityNorms::of(&j).map(|n| n.to_array())));
}

#[test]
fn leg_distances() {
    check("Mechanism::leg_distances", (design(), angles()), |(d, p)| {
        match d.build().and_then(|m| m.inverse(&p).map(|l| m.leg_distances(&l).to_array())) {
            Ok(v) => Outcome::ok(v),
            Err(_) => Outcome::Err,
        }
    });
}

#[test]
fn direct_kinematics() {
    check("Mechanism::direct", (design(), array::<4, _>(hostile_in(0.3, 1.3))), |(d, l)| match d.build() {
        Ok(m) => Outcome::of(m.direct(l).map(|dk| {
            let v: Vec<f64> = dk
                .solutions()
                .flat_map(|s| {
                    [s.residual, s.control_law_residual, s.angles.phi_f, s.angles.phi_a, s.angles.phi_r]
                })
                .chain(dk.commanded_inclination)
                .collect();
            v
        })),
        Err(_) => Outcome::Err,
    });
    let m = paper();
    check("Mechanism::wrist", hostile_in(0.3, 0.7), |l0| Outcome::of(m.wrist(l0).map(|_| ())));
    let params = || {
        (0usize..30, hostile_in(1e-12, 1e-6), hostile_in(0.0, 1.0), hostile_in(0.0, 1e-2)).prop_map(
            |(max_iters, tol, max_step, min_conditioning)| TrackParams {
                max_iters,
                tol,
                max_step,
                min_conditioning,
            },
        )
    };
    check("Mechanism::track", (array::<4, _>(hostile_in(0.3, 1.3)), rotation(), params()), |(l, r, p)| {
        Outcome::of(m.track(l, &r, &p).map(|t| {
            (*t.step.rotation.matrix(), [t.step.residual, t.step.step_angle, t.control_law_residual])
        }))
    });
    // Lengths of a pose and a previous pose near it (or a NaN one): the path a controller takes.
    let near = (angles(), array::<3, _>(hostile_in(-0.05, 0.05)), params());
    check("Mechanism::track (near the previous pose)", near, |(p, d, params)| {
        let Ok(l) = m.actuator_lengths(&p) else { return Outcome::Err };
        let previous = PlatformAngles::new(p.phi_f + d[0], p.phi_a + d[1], p.phi_r + d[2]).rotation();
        Outcome::of(m.track(l, &previous, &params).map(|t| (*t.step.rotation.matrix(), t.angles.to_array())))
    });
    check("direct::tally_workspace", (count(), any::<u64>()), |(n, seed)| {
        let n = n.min(64).max(n * usize::from(n > 1 << 16));
        Outcome::of(direct::tally_workspace(&m, n, seed).map(|t| t.found))
    });
}

#[test]
fn workspace() {
    check("WorkspaceGrid::new", (count(), count(), count()), |(a, b, c)| {
        Outcome::of(WorkspaceGrid::new(a, b, c).map(|g| g.len()))
    });
    let m = paper();
    let g = WorkspaceGrid::new(5, 8, 4).unwrap();
    check("WorkspaceGrid::sample", count(), |i| Outcome::of(g.sample(&m, i).map(|p| p.to_array())));
    check("tilt_to_angles", array::<3, _>(hostile_in(-1.0, 1.5)), |a| {
        Outcome::of(tilt_to_angles(a[0], a[1], a[2]).map(|p| p.to_array()))
    });
    check("random_pose", (design(), any::<u64>(), any::<u64>()), |(d, seed, i)| match d.build() {
        Ok(m) => Outcome::ok(random_pose(&m, seed, i).to_array()),
        Err(_) => Outcome::Err,
    });
    check("Mechanism::in_workspace", (angles(), hostile_f64()), |(p, slack)| {
        Outcome::ok(m.in_workspace(&p, slack))
    });
}

#[test]
fn surveys() {
    let grid = (2usize..6, 1usize..6, 2usize..6);
    check("Mechanism::survey", (design(), grid), |(d, (a, b, c))| {
        match (d.build(), WorkspaceGrid::new(a, b, c)) {
            (Ok(m), Ok(g)) => {
                let s = m.survey(&g);
                Outcome::ok((
                    [s.min_norms.to_array(), s.min_norms_total.to_array()],
                    (s.leg_min, s.leg_max, s.min_distances),
                ))
            }
            _ => Outcome::Err,
        }
    });
    let g = WorkspaceGrid::new(3, 4, 3).unwrap();
    check("figures::phi_r0_sweep", (design(), count()), |(d, n)| {
        let n = if n < 1 << 16 { n % 12 } else { n };
        Outcome::of(figures::phi_r0_sweep(&d, &g, n).map(|rows| {
            rows.iter().flat_map(|(p, s)| [*p, s.min_norms.delta_r, s.leg_max[1]]).collect::<Vec<f64>>()
        }))
    });
}

#[test]
fn human_shoulder() {
    let m = paper();
    check("human_shoulder::frontal_s_a_range", hostile_in(0.0, 3.2), |x| {
        Outcome::of(human::frontal_s_a_range(x))
    });
    check("human_shoulder::frontal_g_a_range", hostile_in(0.0, 0.6), |x| {
        Outcome::of(human::frontal_g_a_range(x))
    });
    check("human_shoulder::translation_frontal", hostile_in(0.0, 0.6), |x| {
        Outcome::of(human::translation_frontal(x))
    });
    check("human_shoulder::translation_horizontal", hostile_in(-0.6, 0.0), |x| {
        Outcome::of(human::translation_horizontal(x))
    });
    check("human_shoulder::sagittal_s_r", hostile_in(-3.0, 1.0), |x| Outcome::of(human::sagittal_s_r(x)));
    let mapping = prop_oneof![Just(HumanMapping::PlatformOrientation), Just(HumanMapping::LinkDirection)];
    check(
        "Mechanism::platform_from_human",
        (array::<3, _>(hostile_in(-0.6, 0.6)), array::<2, _>(hostile_in(-0.3, 0.3)), mapping.clone()),
        |(h, b, map)| {
            let h = HumanAngles { s_f: h[0], s_a: h[1], s_r: h[2] };
            let mount = BaseMounting { forward_rad: b[0], upward_rad: b[1] };
            Outcome::of(m.platform_from_human(&h, &mount, map).map(|p| p.to_array()))
        },
    );
    check("Mechanism::human_coverage", (count(), mapping), |(n, map)| {
        let n = if n < 1 << 16 { n % 12 } else { n };
        Outcome::of(
            m.human_coverage(&BaseMounting::default(), map, n)
                .map(|c| [c.frontal, c.horizontal, c.sagittal, c.combined]),
        )
    });
}

/// The MJCF export and the spanning-tree URDF: an `Ok` holds only finite numbers.
#[test]
fn mjcf_exports() {
    check("mjcf::export", (design(), 0usize..3), |(d, poses)| {
        match parallel_shoulder::mjcf::export(&d, poses) {
            Ok(e) => Outcome::Ok(e.numbers()),
            Err(_) => Outcome::Err,
        }
    });
    check("mjcf::urdf", design(), |d| match parallel_shoulder::mjcf::urdf(&d) {
        Ok(text) => Outcome::Ok(workspace_sweep::export::xml::numbers(&text)),
        Err(_) => Outcome::Err,
    });
}
