//! The two references every benchmark file registers beside its own benchmarks (issue 12), so
//! that its goals read as ratios measured in the same run:
//!
//! * [`calibration`], `calibration/libm_six_sin_cos`: six libm sine/cosine pairs (the
//!   trigonometry of one 6-joint forward kinematics) on inputs that change every iteration.
//!   Divide another benchmark by it to rescale to another machine.
//! * [`parallel_ceiling`], `calibration/parallel_ceiling/{1_thread,2_threads}`: the same kernel
//!   [`CEILING_CALLS`] times on one thread, and split in two halves over two threads that share
//!   nothing. Their ratio is the 2-core speed-up this machine gives perfectly parallel work at
//!   that moment: the bound of a sweep's speed-up measured in the same run. On a virtual
//!   machine whose two cores are shared with other guests it can fall well below 2.

use criterion::Criterion;
use std::hint::black_box;

/// The calibration kernel: six libm `sin_cos` pairs of arguments derived from `k` (0 to 2π in
/// 1024 steps, plus 0.377 rad per pair), summed.
#[inline]
fn six_sin_cos(k: u64) -> f64 {
    let base = (k % 1024) as f64 * 6.1359e-3;
    let mut acc = 0.0;
    for j in 0..6 {
        let (s, c) = black_box(base + j as f64 * 0.377).sin_cos();
        acc += s * c;
    }
    acc
}

/// Registers `calibration/libm_six_sin_cos` (see the module docs).
pub fn calibration(c: &mut Criterion) {
    let mut k = 0u64;
    c.bench_function("calibration/libm_six_sin_cos", |b| {
        b.iter(|| {
            k = k.wrapping_add(1);
            black_box(six_sin_cos(black_box(k)))
        })
    });
}

/// Calls of the calibration kernel per iteration of [`parallel_ceiling`] (about 10 ms on one
/// thread, so that a thread's start, tens of µs, weighs well under 1%).
pub const CEILING_CALLS: u64 = 1 << 18;

/// The calibration kernel over `range`, summed.
fn kernel_sum(range: core::ops::Range<u64>) -> f64 {
    range.map(six_sin_cos).sum()
}

/// Registers `calibration/parallel_ceiling/1_thread` and `.../2_threads` (see the module docs).
pub fn parallel_ceiling(c: &mut Criterion) {
    let mut g = c.benchmark_group("calibration/parallel_ceiling");
    g.sample_size(20);
    g.bench_function("1_thread", |b| b.iter(|| black_box(kernel_sum(0..black_box(CEILING_CALLS)))));
    g.bench_function("2_threads", |b| {
        b.iter(|| {
            let n = black_box(CEILING_CALLS);
            std::thread::scope(|s| {
                let later = s.spawn(|| kernel_sum(n / 2..n));
                let first = kernel_sum(0..n / 2);
                // A panic in the kernel would be a bug of this file; report it as the panic.
                let second = later.join().unwrap_or_else(|p| std::panic::resume_unwind(p));
                black_box(first + second)
            })
        })
    });
    g.finish();
}
