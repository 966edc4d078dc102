//! The speed goal of the non-dominated sort (issue 29): the Pareto ranks of 10⁶ designs in
//! under a second, so that a cluster run's front costs less than one design's metrics.
//!
//! `pareto/ranks/2_objectives/1000000` is the goal (O(N log N)); three objectives (O(N log² N))
//! at 10⁵ and 10⁶ points, and four (ENS-BS, quadratic in the size of a front) at 10⁴, show the
//! other paths. Costs are
//! deterministic pseudo-random points in the unit square or cube (a SplitMix64 stream), where
//! the fronts are many and short, as in a sampled design space. `calibration/libm_six_sin_cos`
//! rescales the timings to another machine (`test_support::bench`).

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use workspace_sweep::explore::pareto::ranks;

/// `n` points of `m` costs in [0, 1), the SplitMix64 stream from a fixed seed.
fn points(n: usize, m: usize) -> Vec<Option<Vec<f64>>> {
    let mut state = 0x9e37_79b9_7f4a_7c15_u64;
    let mut next = || {
        state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        (z ^ (z >> 31)) as f64 / 2f64.powi(64)
    };
    (0..n).map(|_| Some((0..m).map(|_| next()).collect())).collect()
}

fn bench(c: &mut Criterion) {
    test_support::bench::calibration(c);
    let mut g = c.benchmark_group("pareto/ranks");
    g.sample_size(10);
    for (m, n) in [(2, 100_000), (2, 1_000_000), (3, 100_000), (3, 1_000_000), (4, 10_000)] {
        let pts = points(n, m);
        g.bench_with_input(BenchmarkId::new(format!("{m}_objectives"), n), &pts, |b, p| {
            b.iter(|| ranks(black_box(p)))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
