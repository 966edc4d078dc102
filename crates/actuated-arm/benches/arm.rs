//! Speed goals of issue 6: shoulder IK < 60 ns, tracker FK < 1 µs, complete FK < 50 µs,
//! dexterity search at 10^6 rotations < 1 s (release, 2 cores).

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use actuated_arm::arm::Arm;
use actuated_arm::design::Design;
use actuated_arm::dexterity::{DexterityParams, dexterity};
use kin_core::rotation::zyx;

fn benches(c: &mut Criterion) {
    let arm = Arm::new(&Design::default()).unwrap_or_else(|e| panic!("{e}"));
    let r = zyx(0.4, 0.3, -0.2);
    let lengths = arm.shoulder().lengths(&r);
    c.bench_function("shoulder_ik_three_lengths", |b| b.iter(|| arm.shoulder().lengths(black_box(&r))));
    let prev = zyx(0.41, 0.29, -0.19);
    c.bench_function("shoulder_fk_tracker_nearby", |b| {
        b.iter(|| arm.shoulder_fk().track(black_box(lengths), black_box(&prev)))
    });
    c.bench_function("shoulder_fk_all_assemblies", |b| {
        b.iter(|| arm.shoulder_fk().solve_all(black_box(lengths)))
    });
    let x = actuated_arm::figures::FIG10_INPUTS;
    c.bench_function("arm_fk_all_fig10", |b| b.iter(|| arm.forward_all(black_box(&x))));
    let goal = arm.forward_all(&x).unwrap_or_default()[0].tool;
    c.bench_function("arm_ik_fig10", |b| b.iter(|| arm.inverse(black_box(&goal))));
    let mut g = c.benchmark_group("dexterity");
    g.sample_size(10);
    g.bench_function("algorithm1_1e6_rotations", |b| {
        b.iter(|| {
            dexterity(
                arm.shoulder(),
                &DexterityParams { samples: 1_000_000, seed: 1, bodies: None, clearances_mm: &[] },
            )
        })
    });
    g.finish();
}

criterion_group!(arm_benches, benches);
criterion_main!(arm_benches);
