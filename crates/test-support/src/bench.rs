//! The two references every benchmark file registers beside its own benchmarks (issue 12), so
//! that its goals read as ratios measured in the same run:
//!
//! * [`calibration`], `calibration/libm_six_sin_cos`: six libm sine/cosine pairs (the
//!   trigonometry of one 6-joint forward kinematics) on inputs that change every iteration
//!   (256 sets in turn).
//!   Divide another benchmark by it to rescale to another machine.
//! * [`parallel_ceiling`], `calibration/parallel_ceiling/{1_thread,2_threads}`: the same kernel
//!   [`CEILING_CALLS`] times on one thread, and split in 64 blocks that two threads sharing
//!   nothing claim in turn (as the sweeps' work stealing balances their chunks). Their ratio is
//!   the 2-core speed-up this machine gives perfectly parallel, balanced work at that moment:
//!   the bound of a sweep's speed-up measured in the same run. On a virtual machine whose two
//!   cores are shared with other guests it can fall well below 2. (The two threads once took
//!   fixed halves: a core slowed by the host then held up the other, and the sweeps, which
//!   balance, measured above that "ceiling".)

use criterion::Criterion;
use std::hint::black_box;
use std::sync::atomic::{AtomicU64, Ordering};

/// The arguments of the calibration: 256 sets of six angles, `0.01 (6 i + j) - 3` rad for set
/// `i` and angle `j` (-3 to 12.35 rad), the table parallel-shoulder's benchmark used before
/// this module, so that the calibration reads the same as in earlier runs.
fn calibration_arguments() -> [[f64; 6]; 256] {
    core::array::from_fn(|i| core::array::from_fn(|j| 0.01 * (i * 6 + j) as f64 - 3.0))
}

/// The calibration kernel: the six libm `sin_cos` pairs of one set of arguments, summed.
#[inline]
fn six_sin_cos(x: [f64; 6]) -> f64 {
    let mut acc = 0.0;
    for v in x {
        let (s, c) = v.sin_cos();
        acc += s * c;
    }
    acc
}

/// Registers `calibration/libm_six_sin_cos` (see the module docs): the kernel on the argument
/// sets in turn, each behind `black_box`.
pub fn calibration(c: &mut Criterion) {
    let xs = calibration_arguments();
    let mut k = 0usize;
    c.bench_function("calibration/libm_six_sin_cos", |b| {
        b.iter(|| {
            k = (k + 1) % xs.len();
            black_box(six_sin_cos(black_box(xs[k])))
        })
    });
}

/// Calls of the calibration kernel per iteration of [`parallel_ceiling`] (about 10-20 ms on one
/// thread here, so that a thread's start, tens of µs, weighs well under 1%).
pub const CEILING_CALLS: u64 = 1 << 18;

/// Blocks of [`CEILING_CALLS`] / `CEILING_BLOCKS` calls that the two threads of
/// `parallel_ceiling/2_threads` claim in turn (it divides [`CEILING_CALLS`]).
const CEILING_BLOCKS: u64 = 64;

/// The calibration kernel over the argument sets `k % 256` for `k` in `range`, summed.
fn kernel_sum(xs: &[[f64; 6]; 256], range: core::ops::Range<u64>) -> f64 {
    range.map(|k| six_sin_cos(black_box(xs[(k % 256) as usize]))).sum()
}

/// Registers `calibration/parallel_ceiling/1_thread` and `.../2_threads` (see the module docs).
pub fn parallel_ceiling(c: &mut Criterion) {
    let xs = calibration_arguments();
    let mut g = c.benchmark_group("calibration/parallel_ceiling");
    g.sample_size(20);
    g.bench_function("1_thread", |b| b.iter(|| black_box(kernel_sum(&xs, 0..black_box(CEILING_CALLS)))));
    g.bench_function("2_threads", |b| {
        b.iter(|| {
            let n = black_box(CEILING_CALLS);
            let next = AtomicU64::new(0);
            // Blocks claimed in turn, as a work-stealing sweep balances its chunks: a core that
            // the host slows for a while takes fewer blocks instead of holding up the other.
            let worker = || {
                let mut sum = 0.0;
                loop {
                    let k = next.fetch_add(1, Ordering::Relaxed);
                    if k >= CEILING_BLOCKS {
                        return sum;
                    }
                    let block = n / CEILING_BLOCKS;
                    sum += kernel_sum(&xs, k * block..(k + 1) * block);
                }
            };
            std::thread::scope(|s| {
                let later = s.spawn(worker);
                let first = worker();
                // A panic in the kernel would be a bug of this file; report it as the panic.
                let second = later.join().unwrap_or_else(|p| std::panic::resume_unwind(p));
                black_box(first + second)
            })
        })
    });
    g.finish();
}
