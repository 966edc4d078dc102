//! The calibration benchmark: six libm `sin_cos` pairs (the trigonometry of one 6-joint forward
//! kinematics), on inputs that change every iteration. Readers divide any other benchmark by this
//! one to rescale the workspace's timings to their machine.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let mut k = 0u64;
    c.bench_function("calibration_six_sin_cos", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            let base = (k % 1024) as f64 * 6.1359e-3; // 0 .. 2π in 1024 steps
            let q: [f64; 6] = core::array::from_fn(|j| black_box(base + j as f64 * 0.377));
            black_box(q.map(f64::sin_cos))
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
