//! Kinematics benchmarks of Korayem's arm: forward kinematics of the wrist pose (ours and the
//! `k` crate's, side by side), every frame, the Jacobian, its derivative, the inverse
//! kinematics, and the workspace sweep of 10^6 joint samples.
//!
//! Goals (issue 5): FK < 100 ns, Jacobian < 200 ns, position IK from a nearby seed < 5 µs,
//! 10^6-sample sweep < 1 s (release, 2 cores). Issue 12: the sweep per sample within 2x its FK
//! kernel, so the `workspace` group times the pieces of a sample side by side over the same
//! 10^6 Halton samples through the same `reduce` (sampling alone, + FK, + torso test, the whole
//! sweep) and the sweep on 1 and on 2 threads. Inputs vary across iterations (a table of 256
//! configurations cycled). `calibration/libm_six_sin_cos` lets a reader rescale, and
//! `calibration/parallel_ceiling` gives this machine's 2-core speed-up on perfectly parallel work
//! in the same run, the bound of the sweep's (`test_support::bench`).

use criterion::{Criterion, criterion_group, criterion_main};
use k::nalgebra as kna;
use nalgebra::Vector3;
use serial_arm_dh::chain::JointLimits;
use serial_arm_dh::inverse::{IkParams, solve_position};
use serial_arm_dh::korayem::closed_form::closed_form;
use serial_arm_dh::korayem::{self, Joints, KorayemGeometry};
use serial_arm_dh::sampling::halton_joints_towards_limits;
use serial_arm_dh::workspace::{WorkspaceSpec, sweep};
use std::hint::black_box;
use workspace_sweep::sweep::{Stats, reduce};

/// The same arm for the `k` crate: standard DH `Rz(θ) [Tz(d) Tx(a) Rx(α)]`, so each joint node's
/// origin is the previous link's fixed part and a last fixed node carries link 6's.
fn k_arm() -> k::SerialChain<f64> {
    let links = korayem::arm().links().to_vec();
    let fixed = |i: usize| -> kna::Isometry3<f64> {
        if i == 0 {
            return kna::Isometry3::identity();
        }
        let p = links[i - 1].params;
        kna::Isometry3::from_parts(
            kna::Translation3::new(p.a, 0.0, p.d),
            kna::UnitQuaternion::from_axis_angle(&kna::Vector3::x_axis(), p.alpha),
        )
    };
    let nodes: Vec<k::Node<f64>> = (0..=6)
        .map(|i| {
            let joint = if i < 6 {
                k::JointType::Rotational { axis: kna::Vector3::z_axis() }
            } else {
                k::JointType::Fixed
            };
            k::NodeBuilder::new().name(&format!("j{i}")).joint_type(joint).origin(fixed(i)).into_node()
        })
        .collect();
    for w in nodes.windows(2) {
        w[1].set_parent(&w[0]);
    }
    k::SerialChain::new_unchecked(k::Chain::from_root(nodes[0].clone()))
}

/// 256 configurations spread over the joint ranges, cycled through by the benchmarks.
fn table() -> Vec<Joints> {
    let limits = korayem::limits();
    (0..256)
        .map(|i| halton_joints_towards_limits(&limits, i * 37 + 11).unwrap_or_else(|_| unreachable!()))
        .collect()
}

/// Sums the coordinates of `n` Halton samples of `limits` after `f` in a `reduce`: the same
/// loop as the sweep, with the per-sample work replaced.
fn reduce_pieces(n: usize, limits: &[JointLimits; 6], f: impl Fn(&Joints) -> f64 + Sync) -> f64 {
    reduce(n, Stats::default, |i| {
        f(&halton_joints_towards_limits(limits, i as u64).unwrap_or_else(|_| unreachable!()))
    })
    .mean()
}

fn benches(c: &mut Criterion) {
    let arm = korayem::arm();
    let q = Joints::from([0.1, -0.2, -1.0, -1.2, 2.0, 0.8]);
    let qd = Joints::from([0.3, -0.1, 0.5, 0.2, -0.4, 0.6]);

    // The two implementations agree before they are timed.
    let kc = k_arm();
    kc.set_joint_positions_unchecked(q.as_slice());
    let kt = kc.end_transform();
    let ours = arm.end_pose(&q).unwrap_or_else(|_| unreachable!());
    let kp = kt.translation.vector;
    assert!((ours.translation - Vector3::new(kp.x, kp.y, kp.z)).norm() < 1e-12);

    let qs = table();
    let mut k = 0usize;
    let mut next = || {
        k = (k + 1) & 255;
        black_box(&qs[k])
    };
    test_support::bench::calibration(c);
    test_support::bench::parallel_ceiling(c);
    let mut g = c.benchmark_group("fk_wrist_pose");
    g.bench_function("serial_arm_dh", |b| b.iter(|| arm.end_pose(next())));
    g.bench_function("k_crate", |b| {
        b.iter(|| {
            kc.set_joint_positions_unchecked(next().as_slice());
            kc.end_transform()
        })
    });
    g.finish();
    c.bench_function("fk_all_frames", |b| b.iter(|| arm.forward(next())));
    c.bench_function("jacobian", |b| b.iter(|| arm.jacobian(next())));
    c.bench_function("jacobian_dot", |b| b.iter(|| arm.jacobian_dot(next(), black_box(&qd))));

    let target = arm.end_pose(&q).unwrap_or_else(|_| unreachable!()).translation;
    let seed = q + Joints::repeat(0.02);
    let params = IkParams::default();
    c.bench_function("position_ik_nearby_seed", |b| {
        b.iter(|| solve_position(&arm, black_box(&target), black_box(&seed), &params))
    });
    let pose = arm.end_pose(&q).unwrap_or_else(|_| unreachable!());
    let g6 = KorayemGeometry::default();
    c.bench_function("closed_form_all_branches", |b| b.iter(|| closed_form(&g6, black_box(&pose))));

    let mut g = c.benchmark_group("workspace");
    g.sample_size(10);
    let spec = WorkspaceSpec {
        samples: 1_000_000,
        coarsest_voxel_m: 0.04,
        levels: 3,
        torso: korayem::torso(),
        section_z_m: 0.0,
    };
    let limits = korayem::limits();
    let n = spec.samples;
    g.bench_function("piece_sampling_1e6", |b| b.iter(|| reduce_pieces(black_box(n), &limits, |q| q[0])));
    g.bench_function("piece_sampling_fk_1e6", |b| {
        b.iter(|| reduce_pieces(black_box(n), &limits, |q| arm.forward_unchecked(q).end().translation.x))
    });
    let torso = korayem::torso();
    g.bench_function("piece_sampling_fk_torso_1e6", |b| {
        b.iter(|| {
            reduce_pieces(black_box(n), &limits, |q| {
                let f = arm.forward_unchecked(q);
                let clear =
                    f.origins().zip(f.origins().skip(1)).all(|(a, b)| !torso.segment_passes_through(&a, &b));
                f.end().translation.x + f64::from(u8::from(clear))
            })
        })
    });
    g.bench_function("sweep_1e6_samples", |b| b.iter(|| sweep(&arm, black_box(&spec))));
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap_or_else(|e| panic!("{e}"));
    g.bench_function("sweep_1e6_samples_1_thread", |b| {
        b.iter(|| one.install(|| sweep(&arm, black_box(&spec))))
    });
    g.finish();
}

criterion_group!(kinematics, benches);
criterion_main!(kinematics);
