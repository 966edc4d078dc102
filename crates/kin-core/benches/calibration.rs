//! The calibration benchmarks alone: six libm `sin_cos` pairs, and the machine's 2-core
//! ceiling for perfectly parallel work (`test_support::bench`). Every other benchmark file
//! registers the same two beside its own, so that its goals read as ratios in one run.

use criterion::{criterion_group, criterion_main};

criterion_group!(benches, test_support::bench::calibration, test_support::bench::parallel_ceiling);
criterion_main!(benches);
