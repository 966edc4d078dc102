//! Speed of actuated-arm's kernels and of the dexterity sweep beside its kernel (issue 12:
//! the sweep's cost per rotation ≤ 3× rotation generation plus shoulder IK; a 2-core speed-up
//! ≥ 1.8). Inputs vary across iterations; `black_box` on inputs and outputs. The calibration
//! bench (six libm sin/cos pairs) lets readers rescale to their machine, and the parallel
//! ceiling gives this machine's 2-core speed-up on perfectly parallel work in the same run
//! (`test_support::bench`).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use actuated_arm::arm::Arm;
use actuated_arm::design::Design;
use actuated_arm::dexterity::{DexterityParams, dexterity};
use kin_core::so3::random_rotation;
use nalgebra::Rotation3;

const SWEEP: usize = 1_000_000;

fn kernels(c: &mut Criterion) {
    let arm = Arm::new(&Design::default()).unwrap_or_else(|e| panic!("{e}"));
    let mut i = 0usize;
    test_support::bench::calibration(c);
    let rotations: Vec<Rotation3<f64>> =
        (0..1024).map(|k| random_rotation(7, k).to_rotation_matrix()).collect();
    c.bench_function("shoulder_ik_three_lengths", |b| {
        b.iter(|| {
            let r = black_box(&rotations[i % rotations.len()]);
            i += 1;
            black_box(arm.shoulder().lengths(r))
        })
    });
    let tracks: Vec<([f64; 3], Rotation3<f64>)> = rotations
        .iter()
        .filter(|r| arm.shoulder().in_stroke(r))
        .map(|r| (arm.shoulder().lengths(r), kin_core::rotation::rot_x(0.01) * r))
        .collect();
    c.bench_function("shoulder_fk_tracker_nearby", |b| {
        b.iter(|| {
            let (l, prev) = black_box(&tracks[i % tracks.len()]);
            i += 1;
            black_box(arm.shoulder_fk().track(*l, prev).ok())
        })
    });
    c.bench_function("shoulder_fk_all_assemblies", |b| {
        b.iter(|| {
            let (l, _) = black_box(&tracks[i % tracks.len()]);
            i += 1;
            black_box(arm.shoulder_fk().solve_all(*l).ok())
        })
    });
    let inputs = [actuated_arm::figures::FIG10_INPUTS, actuated_arm::figures::FIG12_INPUTS];
    c.bench_function("arm_fk_all_fig10_fig12", |b| {
        b.iter(|| {
            let x = black_box(&inputs[i % 2]);
            i += 1;
            black_box(arm.forward_all(x).ok())
        })
    });
    let goals: Vec<_> =
        inputs.iter().flat_map(|x| arm.forward_all(x).unwrap_or_default()).map(|p| p.tool).collect();
    c.bench_function("arm_ik_fig10_fig12", |b| {
        b.iter(|| {
            let g = black_box(&goals[i % goals.len()]);
            i += 1;
            black_box(arm.inverse(g).ok())
        })
    });
}

fn sweep(c: &mut Criterion) {
    let arm = Arm::new(&Design::default()).unwrap_or_else(|e| panic!("{e}"));
    let mut g = c.benchmark_group("dexterity");
    g.sample_size(10);
    // The kernel the sweep evaluates, per rotation: generation plus the three lengths and the
    // stroke test, over varying indices (divide the sweep's time by 10^6 to compare).
    let mut i = 0u64;
    g.bench_function("kernel_rotation_plus_ik", |b| {
        b.iter(|| {
            let r = random_rotation(black_box(1), i).to_rotation_matrix();
            i += 1;
            black_box(arm.shoulder().in_stroke(&r))
        })
    });
    let mut seed = 0u64;
    let params = |seed| DexterityParams { samples: SWEEP, seed, bodies: None, clearances_mm: &[] };
    g.bench_function("algorithm1_1e6_rotations", |b| {
        b.iter(|| {
            seed += 1;
            black_box(dexterity(arm.shoulder(), &params(black_box(seed))).ok())
        })
    });
    let one = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap_or_else(|e| panic!("{e}"));
    g.bench_function("algorithm1_1e6_rotations_1_thread", |b| {
        b.iter(|| {
            seed += 1;
            one.install(|| black_box(dexterity(arm.shoulder(), &params(black_box(seed))).ok()))
        })
    });
    g.finish();
}

criterion_group!(arm_benches, kernels, sweep, test_support::bench::parallel_ceiling);
criterion_main!(arm_benches);
