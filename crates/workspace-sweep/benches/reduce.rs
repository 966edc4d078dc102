//! What the sweep machinery costs per sample: `reduce` over a trivial kernel (an index to a
//! float) with each accumulator, beside the bare sequential loop, so that the overhead of the
//! chunking, the rayon tasks and the accumulators' `add` can be read off per sample.

use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use workspace_sweep::sweep::{Coverage, Extremum, Histogram, Stats, reduce};

const N: usize = 1 << 20;

fn kernel(i: usize) -> f64 {
    (i as f64) * 1e-6
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("reduce_1m_trivial");
    g.bench_function("sequential_sum_baseline", |b| {
        b.iter(|| (0..black_box(N)).map(kernel).fold(0.0, |s, x| s + x))
    });
    g.bench_function("stats", |b| b.iter(|| reduce(black_box(N), Stats::default, kernel)));
    g.bench_function("extremum_min", |b| {
        b.iter(|| reduce(black_box(N), Extremum::<usize>::min, |i| (kernel(i), i)))
    });
    g.bench_function("coverage", |b| {
        b.iter(|| reduce(black_box(N), Coverage::default, |i| (kernel(i) < 0.5, 1.0)))
    });
    g.bench_function("histogram_64", |b| {
        b.iter(|| {
            reduce(black_box(N), || Histogram::new(0.0, 1.1, 64).expect("valid bins"), |i| (kernel(i), 1.0))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
