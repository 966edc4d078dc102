//! Hostile inputs for every public entry point: NaN, ±inf, ±0, ±1e300, subnormals and in-range
//! values. Each `check` fails on a panic, an `Ok` holding a non-finite number, or a call slower
//! than a second (`test_support`). `HOSTILE_CASES=10000 cargo test -p serial-arm-dh --test
//! hostile -- --nocapture` runs the full count and prints the counts per entry point.

use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use proptest::prelude::*;
use serial_arm_dh::chain::{JointLimits, Pose, SerialChain};
use serial_arm_dh::dynamics::{DynamicChain, JointState, LinkInertia, Wrench};
use serial_arm_dh::inverse::{IkParams, nearest_reachable, solve_pose, solve_position, wrap_into_range};
use serial_arm_dh::korayem::anthropometry::{BodyParams, Segment, SegmentParams, korayem_dynamic_chain_with};
use serial_arm_dh::korayem::closed_form::closed_form;
use serial_arm_dh::korayem::path::{JointTrajectory, PropulsionPath};
use serial_arm_dh::korayem::torques::{HandRimForce, JointSpline, propulsion_torques, spline_states};
use serial_arm_dh::korayem::{self, KorayemGeometry};
use serial_arm_dh::sampling::{halton_joints, halton_joints_towards_limits, radical_inverse};
use serial_arm_dh::workspace::{
    BoundingBox, Convergence, ConvergenceRow, Torso, WorkspaceSpec, clears_torso, close, convergence,
    max_reach, membership_survey, monte_carlo_volume, reach_bound, sweep,
};
use serial_arm_dh::{trig, urdf};
use test_support::{Outcome, array, check, hostile_f64, hostile_in};
use workspace_sweep::voxel::OccupancyGrid;

type V6 = SVector<f64, 6>;

fn v6(a: [f64; 6]) -> V6 {
    V6::from(a)
}

fn link(p: [f64; 4], prismatic: bool, modified: bool) -> DhLink {
    DhLink {
        params: DhParams::new(p[0], p[1], p[2], p[3]),
        joint: if prismatic { JointKind::Prismatic } else { JointKind::Revolute },
        convention: if modified { DhConvention::Modified } else { DhConvention::Standard },
    }
}

fn joints() -> impl Strategy<Value = V6> {
    array::<6, _>(hostile_in(-3.5, 3.5)).prop_map(v6)
}

#[test]
fn chain_entry_points() {
    check("JointLimits::new", (hostile_f64(), hostile_f64()), |(a, b)| {
        Outcome::of(
            JointLimits::new(a, b).map(|l| [l.lower.clamp(-1e300, 1e300), l.upper.clamp(-1e300, 1e300)]),
        )
    });
    let links = || (array::<4, _>(hostile_in(-1.0, 1.0)), any::<bool>(), any::<bool>());
    check("SerialChain::new + forward", (links(), hostile_in(-3.0, 3.0)), |((p, pr, m), q)| {
        let limits = [JointLimits::unlimited()];
        match SerialChain::new("x", [link(p, pr, m)], limits) {
            Ok(c) => Outcome::of(c.forward(&SVector::from([q])).map(|f| f.end().to_isometry())),
            Err(_) => Outcome::Err,
        }
    });
    let limits = (hostile_f64(), hostile_f64());
    check("workspace::max_reach + reach_bound", (links(), limits), |((p, pr, m), (a, b))| {
        match JointLimits::new(a, b).and_then(|l| SerialChain::new("x", [link(p, pr, m)], [l])) {
            Ok(c) => Outcome::of(Ok::<_, ()>([max_reach(&c).unwrap_or(0.0), reach_bound(&c)])),
            Err(_) => Outcome::Err,
        }
    });
    let arm = korayem::arm();
    check("SerialChain::end_pose", joints(), |q| Outcome::of(arm.end_pose(&q).map(|p| p.to_isometry())));
    check("SerialChain::jacobian", joints(), |q| Outcome::of(arm.jacobian(&q)));
    check("SerialChain::jacobian_dot", (joints(), joints()), |(q, qd)| {
        Outcome::of(arm.jacobian_dot(&q, &qd))
    });
    check("SerialChain::check_limits", joints(), |q| Outcome::of(arm.check_limits(&q)));
}

#[test]
fn sampling_and_trig_entry_points() {
    check("radical_inverse", (any::<u64>(), prop_oneof![0u64..40, any::<u64>()]), |(i, b)| {
        Outcome::of(radical_inverse(i, b))
    });
    let limits = korayem::limits();
    check("halton_joints", any::<u64>(), |i| Outcome::of(halton_joints(&limits, i)));
    check("halton_joints_towards_limits", any::<u64>(), |i| {
        Outcome::of(halton_joints_towards_limits(&limits, i))
    });
    let lim = (hostile_f64(), hostile_f64());
    check("halton_joints (user limits)", (lim, any::<u64>()), |((a, b), i)| {
        let l = JointLimits { lower: a, upper: b };
        Outcome::of(halton_joints(&[l; 2], i))
    });
    check("trig::sin_cos", hostile_f64(), |x| {
        let (s, c) = trig::sin_cos(x);
        if x.is_finite() { Outcome::ok([s, c]) } else { Outcome::Err }
    });
    check("wrap_into_range", hostile_f64(), |x| {
        Outcome::of(wrap_into_range(x, JointLimits::new(0.0, 1.0).unwrap()))
    });
}

#[test]
fn inverse_kinematics_entry_points() {
    let arm = korayem::arm();
    let target = || array::<3, _>(hostile_in(-0.7, 0.7)).prop_map(Vector3::from);
    let fast = IkParams { restarts: 2, ..IkParams::default() };
    check("solve_position", (target(), joints()), |(t, q)| {
        Outcome::of(solve_position(&arm, &t, &q, &fast).map(|s| (s.joints, s.residual_m)))
    });
    check("nearest_reachable", (target(), joints()), |(t, q)| {
        Outcome::of(nearest_reachable(&arm, &t, &q, &fast))
    });
    let params = (0usize..300, 0usize..5, hostile_in(0.0, 1e-3), hostile_in(0.0, 1.0));
    check("solve_position (hostile params)", params, |(it, r, tol, step)| {
        let p = IkParams { max_iters: it, restarts: r, tol_m: tol, max_step: step, ..IkParams::default() };
        Outcome::of(
            solve_position(&arm, &Vector3::new(0.2, 0.1, 0.3), &korayem::base_position(), &p)
                .map(|s| s.joints),
        )
    });
    let rot = array::<9, _>(hostile_in(-1.0, 1.0));
    check("solve_pose + closed_form", (rot, target()), |(r, t)| {
        let pose = Pose { rotation: Matrix3::from_column_slice(&r), translation: t };
        let a = solve_pose(&arm, &pose, &korayem::base_position(), &fast).map(|s| (s.joints, s.pos_err_m));
        let b = closed_form(&KorayemGeometry::default(), &pose)
            .map(|v| v.iter().map(|b| b.joints).collect::<Vec<_>>());
        match (a, b) {
            (Ok(x), Ok(y)) => Outcome::ok((x, y)),
            (_, Ok(y)) => Outcome::ok(y),
            (Ok(x), _) => Outcome::ok(x),
            _ => Outcome::Err,
        }
    });
    let pose_of = |q: V6| arm.end_pose(&q);
    check("closed_form (reachable poses)", joints(), |q| match pose_of(q) {
        Ok(p) => Outcome::of(
            closed_form(&KorayemGeometry::default(), &p)
                .map(|v| v.iter().map(|b| b.joints).collect::<Vec<_>>()),
        ),
        Err(_) => Outcome::Err,
    });
}

fn inertia() -> impl Strategy<Value = LinkInertia> {
    (hostile_in(0.0, 5.0), array::<3, _>(hostile_in(-0.5, 0.5)), hostile_in(0.0, 0.1))
        .prop_map(|(m, c, r)| LinkInertia::rod(m, Vector3::from(c), Vector3::zeros(), r))
}

#[test]
fn dynamics_entry_points() {
    let chain = korayem_dynamic_chain_with(&KorayemGeometry::default(), &BodyParams::default()).unwrap();
    let rates = || array::<6, _>(prop_oneof![hostile_in(-10.0, 10.0), hostile_f64()]).prop_map(v6);
    let force = || array::<3, _>(hostile_in(-100.0, 100.0)).prop_map(Vector3::from);
    check("inverse_dynamics", (joints(), rates(), rates(), force()), |(q, qd, qdd, f)| {
        Outcome::of(chain.inverse_dynamics(&q, &qd, &qdd, Some(&Wrench::force(f))))
    });
    check("inverse_dynamics_lagrange", (joints(), rates(), rates()), |(q, qd, qdd)| {
        Outcome::of(chain.inverse_dynamics_lagrange(&q, &qd, &qdd, None))
    });
    check("mass_matrix", joints(), |q| Outcome::of(chain.mass_matrix(&q)));
    check("mass_matrix_into", joints(), |q| {
        let mut h = SMatrix::<f64, 6, 6>::repeat(7.0);
        let r = chain.mass_matrix_into(&q, &mut h);
        // On an error the caller's matrix is left as it was.
        assert!(r.is_ok() || h == SMatrix::<f64, 6, 6>::repeat(7.0), "{r:?}: matrix written");
        Outcome::of(r.map(|()| h))
    });
    check("energy", (joints(), rates()), |(q, qd)| Outcome::of(chain.energy(&q, &qd)));
    check("forward_dynamics", (joints(), rates(), rates()), |(q, qd, tau)| {
        Outcome::of(chain.forward_dynamics(&q, &qd, &tau, None))
    });
    check("rk4_step", (joints(), rates(), hostile_in(0.0, 0.01)), |(q, qd, dt)| {
        Outcome::of(chain.rk4_step(&JointState { q, qd }, &V6::zeros(), None, dt).map(|s| (s.q, s.qd)))
    });
    check("lagrange_terms", joints(), |q| Outcome::of(chain.lagrange_terms(&q).map(|t| (t.h, t.g))));
    let links = array::<4, _>(hostile_in(-1.0, 1.0));
    check(
        "DynamicChain::new + RNEA",
        (links, inertia(), array::<3, _>(hostile_in(-10.0, 10.0))),
        |(p, b, g)| {
            let c = DynamicChain::new([link(p, false, false)], [b])
                .and_then(|c| c.with_gravity(Vector3::from(g)));
            match c {
                Ok(c) => Outcome::of(c.inverse_dynamics(
                    &SVector::from([0.3]),
                    &SVector::from([1.0]),
                    &SVector::from([0.5]),
                    None,
                )),
                Err(_) => Outcome::Err,
            }
        },
    );
    check("urdf::to_urdf", (links_and_inertia(), hostile_f64(), hostile_f64()), |((p, b), lo, hi)| {
        let lim = JointLimits { lower: lo, upper: hi };
        match urdf::to_urdf(&[link(p, false, true)], &[b], &[lim], "x") {
            Ok(text) if text.contains("inf") || text.contains("NaN") => Outcome::ok([f64::NAN]),
            r => Outcome::of(r),
        }
    });
}

fn links_and_inertia() -> impl Strategy<Value = ([f64; 4], LinkInertia)> {
    (array::<4, _>(hostile_in(-1.0, 1.0)), inertia())
}

#[test]
fn workspace_entry_points() {
    let arm = korayem::arm();
    let torso = || {
        array::<6, _>(hostile_in(-0.3, 0.7)).prop_map(|t| Torso {
            centre_x_m: t[0],
            centre_y_m: t[1],
            semi_axis_x_m: t[2],
            semi_axis_y_m: t[3],
            z_min_m: t[4],
            z_max_m: t[5],
        })
    };
    check("clears_torso", (joints(), torso()), |(q, t)| Outcome::of(clears_torso(&arm, &q, &t)));
    check("Torso::collision_shape", torso(), |t| Outcome::of(t.collision_shape().map(|(p, _)| p)));
    let spec = (0usize..3000, hostile_in(0.0, 0.2), 0usize..4, torso(), hostile_in(-0.5, 0.5));
    check("workspace::sweep", spec, |(n, h, levels, torso, z)| {
        let s = WorkspaceSpec { samples: n, coarsest_voxel_m: h, levels, torso, section_z_m: z };
        Outcome::of(
            sweep(&arm, &s).map(|w| (w.free.iter().map(|g| g.volume()).collect::<Vec<_>>(), w.samples)),
        )
    });
    let volumes =
        |rows: &[ConvergenceRow]| rows.iter().flat_map(|r| [r.volume_free_m3, r.volume_torso_m3]).collect();
    let spec = || (proptest::collection::vec(0usize..2000, 0..4), hostile_in(0.0, 0.2), 0usize..4, torso());
    check("workspace::convergence", spec(), |(counts, h, levels, torso)| {
        let s = WorkspaceSpec { samples: 1, coarsest_voxel_m: h, levels, torso, section_z_m: 0.0 };
        Outcome::of(convergence(&arm, &s, &counts).map(|rows| volumes(&rows)))
    });
    check("Convergence::new + grow_to", spec(), |(counts, h, levels, torso)| {
        let s = WorkspaceSpec { samples: 1, coarsest_voxel_m: h, levels, torso, section_z_m: 0.0 };
        Outcome::of(Convergence::new(&arm, &s).and_then(|mut ladder| {
            for &n in &counts {
                ladder.grow_to(n)?;
            }
            Ok::<Vec<f64>, _>(volumes(ladder.rows()))
        }))
    });
    let spec = (0usize..300, hostile_in(0.1, 0.3), 0usize..3, torso(), 0usize..3, 0usize..70);
    check("workspace::close", spec, |(n, h, levels, torso, level, starts)| {
        let s = WorkspaceSpec { samples: n, coarsest_voxel_m: h, levels, torso, section_z_m: 0.0 };
        match sweep(&arm, &s) {
            Ok(w) => Outcome::of(
                close(&arm, &w, level, &torso, starts).map(|c| [c.free.volume(), c.with_torso.volume()]),
            ),
            Err(_) => Outcome::Err,
        }
    });
    let corner = || array::<3, _>(hostile_in(-0.7, 0.7)).prop_map(Vector3::from);
    check("monte_carlo_volume", (corner(), corner(), 0usize..20, hostile_in(0.0, 1e-6)), |(a, b, n, tol)| {
        match BoundingBox::new(a, b) {
            Ok(bb) => Outcome::of(monte_carlo_volume(&arm, &bb, n, tol)),
            Err(_) => Outcome::Err,
        }
    });
    let survey =
        (corner(), corner(), 0usize..20, 0usize..70, hostile_in(0.0, 1e-6), proptest::option::of(torso()));
    check("membership_survey", survey, |(a, b, n, k, tol, t)| match BoundingBox::new(a, b) {
        Ok(bb) => Outcome::of(membership_survey(&arm, &bb, n, k, tol, t.as_ref()).map(|s| {
            let ((v, se), vt) = s.volume(k);
            [v, se, vt.map_or(0.0, |t| t.0), s.missed_fraction(k).0]
        })),
        Err(_) => Outcome::Err,
    });
    check(
        "OccupancyGrid::new + insert",
        (hostile_f64(), hostile_f64(), array::<3, _>(hostile_f64())),
        |(h, half, p)| match OccupancyGrid::new(h, half) {
            Ok(mut g) => {
                g.insert(&nalgebra::Point3::from(p));
                Outcome::ok([g.volume()])
            }
            Err(_) => Outcome::Err,
        },
    );
    check(
        "OccupancyGrid::coords_of + cell_bounds + face_neighbours + is_occupied + occupied_cells",
        (
            hostile_in(0.05, 1.0),
            hostile_in(0.5, 2.0),
            any::<u32>(),
            [any::<usize>(), any::<usize>(), any::<usize>()],
        ),
        |(h, half, cell, c)| match OccupancyGrid::new(h, half) {
            Ok(mut g) => {
                g.insert(&nalgebra::Point3::new(0.0, 0.0, 0.0));
                let coords = g.coords_of(cell);
                let bounds = [c, coords.unwrap_or([0; 3])].map(|k| g.cell_bounds(k));
                let corners: Vec<f64> = bounds
                    .iter()
                    .flatten()
                    .flat_map(|(lo, hi)| [lo.x, lo.y, lo.z, hi.x, hi.y, hi.z])
                    .collect();
                let nb = g.face_neighbours(c).count() + coords.map_or(0, |k| g.face_neighbours(k).count());
                let occupied = g.occupied_cells();
                let flags =
                    usize::from(g.is_occupied(cell)) + occupied.iter().filter(|&&k| g.is_occupied(k)).count();
                let mut out = corners;
                out.extend([nb as f64, flags as f64, occupied.len() as f64]);
                Outcome::ok(out)
            }
            Err(_) => Outcome::Err,
        },
    );
    check(
        "OccupancyGrid::cell_coords + index_of + halved_cell",
        (
            hostile_f64(),
            hostile_f64(),
            array::<3, _>(hostile_f64()),
            [any::<usize>(), any::<usize>(), any::<usize>()],
        ),
        |(h, half, p, c)| match (OccupancyGrid::new(h, half), OccupancyGrid::new(2.0 * h, half)) {
            (Ok(fine), Ok(coarse)) => {
                let coords = fine.cell_coords(&nalgebra::Point3::from(p));
                let derived = coords.and_then(|k| coarse.halved_cell(&fine, k)).map(|(i, _)| i);
                let any = fine.index_of(c).map_or(0, |_| 1) + coarse.halved_cell(&fine, c).map_or(0, |_| 1);
                Outcome::ok([f64::from(derived.unwrap_or(0)), f64::from(any)])
            }
            _ => Outcome::Err,
        },
    );
}

#[test]
fn korayem_entry_points() {
    let geometry = || {
        array::<4, _>(hostile_in(0.0, 0.5)).prop_map(|g| KorayemGeometry {
            shoulder_m: g[0],
            shoulder_offset_m: g[1],
            upper_arm_m: g[2],
            forearm_m: g[3],
        })
    };
    let body = || {
        (hostile_in(1.0, 150.0), hostile_in(0.3, 3.0)).prop_map(|(m, h)| BodyParams {
            mass_kg: m,
            height_m: h,
            ..BodyParams::default()
        })
    };
    check("korayem::arm_with", geometry(), |g| {
        Outcome::of(
            korayem::arm_with(&g)
                .and_then(|a| a.end_pose(&korayem::base_position()).map(|p| p.to_isometry())),
        )
    });
    check("korayem_dynamic_chain_with", (geometry(), body()), |(g, b)| {
        Outcome::of(korayem_dynamic_chain_with(&g, &b).map(|c| c.total_mass()))
    });
    check("korayem::mjcf::export", (geometry(), body(), 0usize..3), |(g, b, poses)| {
        let d = korayem::Design { geometry: g, body: b, ..korayem::Design::default() };
        match korayem::mjcf::export(&d, poses) {
            Ok(e) => Outcome::Ok(e.numbers()),
            Err(_) => Outcome::Err,
        }
    });
    check("SegmentParams::scaled + body", (body(), array::<3, _>(hostile_in(-1.0, 1.0))), |(b, d)| {
        match SegmentParams::scaled(Segment::Forearm, &b) {
            Ok(s) => Outcome::of(
                s.body(Vector3::zeros(), Vector3::from(d), Vector3::x()).map(|l| (l.mass, l.com, l.inertia)),
            ),
            Err(_) => Outcome::Err,
        }
    });
    let path = || {
        (
            array::<3, _>(hostile_in(-0.5, 0.5)),
            hostile_in(0.0, 1.0),
            hostile_in(-90.0, 90.0),
            hostile_in(-90.0, 90.0),
            0usize..20,
            hostile_in(0.0, 2.0),
        )
            .prop_map(|(c, d, a, b, n, t)| PropulsionPath {
                centre_m: c,
                diameter_m: d,
                start_deg: a,
                end_deg: b,
                points: n,
                duration_s: t,
                ..PropulsionPath::default()
            })
    };
    let arm = korayem::arm();
    check(
        "JointTrajectory::new + state",
        (path(), hostile_in(-0.1, 1.0)),
        |(p, t)| match JointTrajectory::new(&arm, &p, &korayem::base_position()) {
            Ok(tr) => Outcome::of(tr.state(t).map(|s| (s.joints.q, s.joints.qd, s.qdd))),
            Err(_) => Outcome::Err,
        },
    );
    let force = || {
        array::<3, _>(hostile_in(-100.0, 100.0)).prop_map(|f| HandRimForce {
            peak_tangential_n: f[0],
            peak_radial_n: f[1],
            peak_lateral_n: f[2],
        })
    };
    check("HandRimForce::on_hand", (force(), path(), hostile_in(0.0, 1.0)), |(f, p, s)| {
        Outcome::of(f.on_hand(&p, s))
    });
    let knots = || proptest::collection::vec(joints(), 0..6);
    check("JointSpline::new + eval", (knots(), hostile_in(0.0, 1.0)), |(k, s)| {
        Outcome::of(JointSpline::new(&k).and_then(|sp| sp.eval(s)))
    });
    // Durations from hostile_f64 (subnormals among them: 1/T² overflowed, issue 29).
    check("spline_states", (knots(), hostile_f64(), 0usize..30), |(k, d, n)| {
        Outcome::of(
            spline_states(&k, d, n).map(|v| v.iter().flat_map(|s| [s.qdd, s.joints.qd]).collect::<Vec<_>>()),
        )
    });
    let chain = korayem_dynamic_chain_with(&KorayemGeometry::default(), &BodyParams::default()).unwrap();
    check(
        "spline_states + propulsion_torques",
        (knots(), hostile_in(0.0, 2.0), 0usize..30, force()),
        |(k, d, n, f)| match spline_states(&k, d, n) {
            Ok(states) => Outcome::of(
                propulsion_torques(&chain, &PropulsionPath::default(), &states, &f)
                    .map(|v| v.iter().map(|r| r.tau_rim).collect::<Vec<_>>()),
            ),
            Err(_) => Outcome::Err,
        },
    );
}

#[test]
fn path_search_entry_points() {
    use serial_arm_dh::korayem::branch::{digitised_points, smoothest_knots};
    use serial_arm_dh::path_search::{
        PathSearchParams, bottleneck_path, candidates, largest_step, smoothest_path,
    };
    let layers = proptest::collection::vec(proptest::collection::vec(joints(), 0..4), 0..5);
    check("path_search::bottleneck_path + largest_step", layers, |l| match bottleneck_path(&l) {
        Some((path, bound)) => {
            let q: Vec<V6> = path.iter().zip(&l).map(|(&i, layer)| layer[i]).collect();
            Outcome::ok((bound, largest_step(&q)))
        }
        None => Outcome::Err,
    });
    let arm = korayem::arm();
    let targets = || {
        proptest::collection::vec(
            array::<3, _>(hostile_in(-0.6, 0.6)).prop_map(|a| Vector3::new(a[0], a[1], a[2])),
            0..5,
        )
    };
    let params = || {
        (0usize..4, 0usize..8, hostile_in(0.0, 0.05), 0usize..4).prop_map(|(seeds, c, tol, it)| {
            PathSearchParams {
                seeds,
                max_candidates: c,
                merge_tol: tol,
                refine_iters: it,
                ..PathSearchParams::default()
            }
        })
    };
    // Each call solves a few inverse kinematics per target: a fifth of the cases.
    let cases = test_support::cases() / 5;
    test_support::check_n("path_search::smoothest_path", cases, (targets(), params()), |(t, p)| {
        Outcome::of(
            smoothest_path(&arm, &t, &[korayem::base_position()], &p).map(|r| (r.knots, r.largest_step)),
        )
    });
    // Reachable targets (the wrist at joint samples within the ranges), so most calls are `Ok`.
    let reachable = proptest::collection::vec(joints(), 2..5).prop_map(move |qs| {
        qs.iter().map(|q| korayem::arm().end_position_unchecked(&korayem::arm().clamp(q))).collect::<Vec<_>>()
    });
    test_support::check_n(
        "path_search::smoothest_path (reachable)",
        cases,
        (reachable, params()),
        |(t, p)| {
            Outcome::of(smoothest_path(&arm, &t, &[], &p).map(|r| (r.knots, r.largest_step, r.minimax_step)))
        },
    );
    test_support::check_n("path_search::candidates", cases, (targets(), params()), |(t, p)| {
        Outcome::of(candidates(&arm, &t, &[], &p))
    });
    let path =
        (array::<3, _>(hostile_in(-0.5, 0.5)), hostile_in(0.0, 1.0), 0usize..6).prop_map(|(c, d, n)| {
            PropulsionPath { centre_m: c, diameter_m: d, points: n, ..PropulsionPath::default() }
        });
    let p = PathSearchParams { seeds: 2, max_candidates: 4, refine_iters: 2, ..PathSearchParams::default() };
    test_support::check_n("branch::smoothest_knots + digitised_points", cases, path, |path| {
        match digitised_points(&path) {
            Ok(_) => {
                Outcome::of(smoothest_knots(&arm, &path, &korayem::base_position(), &p).map(|r| r.knots))
            }
            Err(_) => Outcome::Err,
        }
    });
}
