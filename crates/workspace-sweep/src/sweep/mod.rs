//! Deterministic parallel map-reduce over `0..n`.
//!
//! The index range is cut into fixed chunks of [`CHUNK`] indices, *independently of the thread
//! count*; each chunk is folded sequentially in index order, and the chunk results are merged in
//! chunk order. Floating-point sums, ties of minima and histogram counts therefore come out
//! bit-identical whatever `RAYON_NUM_THREADS` is (tested in `tests/determinism.rs`). The merges
//! of one wave of chunks overlap the folding of the next.
//!
//! Samples are evaluated and folded on the fly: nothing of size `n` is ever stored.

use kin_core::input::{self, InputError};
use rayon::prelude::*;

mod accumulators;
pub use accumulators::{Coverage, Extremum, Histogram, MAX_BINS, Stats};

/// Indices per chunk. Fixed, so that the reduction tree does not depend on the thread count.
pub const CHUNK: usize = 4096;

/// An accumulator: folds items in index order and merges with the accumulator of the next chunk.
pub trait Reduce<T>: Send {
    /// Folds item `index`.
    fn add(&mut self, index: usize, item: &T);
    /// Merges the accumulator of the *following* indices into `self`.
    fn merge(&mut self, later: Self);
}

/// Evaluates `eval(i)` for every `i` in `0..n` in parallel and folds the items into one
/// accumulator made by `make`, deterministically (see the module docs).
///
/// After each chunk the [`ProgressObserver`] installed by the application, if any, is told how
/// many samples were done; the sweep itself prints nothing.
///
/// ```
/// use workspace_sweep::sweep::{reduce, Extremum};
/// // The smallest of (i - 500)^2 over 0..10000, with the index attaining it.
/// let m = reduce(10_000, Extremum::<usize>::min, |i| ((i as f64 - 500.0).powi(2), i));
/// assert_eq!(m.index(), Some(500));
/// ```
pub fn reduce<T, R>(n: usize, make: impl Fn() -> R + Sync, eval: impl Fn(usize) -> T + Sync) -> R
where
    R: Reduce<T>,
{
    let chunks = n.div_ceil(CHUNK);
    let observer = OBSERVER.get();
    let fold = |c: usize| {
        let mut acc = make();
        let start = c * CHUNK;
        let end = start.saturating_add(CHUNK).min(n);
        for i in start..end {
            acc.add(i, &eval(i));
        }
        if let Some(o) = observer {
            o.samples_done((end - start) as u64);
        }
        acc
    };
    // The chunks are folded wave by wave, and each wave's accumulators are merged, in chunk order,
    // while the next wave is folded: the merges (a sequential left fold, so the result does not
    // depend on the thread count) no longer leave the other threads idle at the end, and at most
    // two waves of accumulators are alive at once.
    let mut out = make();
    let mut folded: Vec<R> = Vec::new();
    let mut next = 0;
    while next < chunks || !folded.is_empty() {
        let end = next.saturating_add(WAVE_CHUNKS).min(chunks);
        let (wave, ()) = rayon::join(
            || (next..end).into_par_iter().map(fold).collect::<Vec<R>>(),
            || folded.drain(..).for_each(|p| out.merge(p)),
        );
        folded = wave;
        next = end;
    }
    out
}

/// Chunks per wave of [`reduce`]: enough to keep every thread busy while one merges the
/// previous wave.
const WAVE_CHUNKS: usize = 64;

/// Told the progress of every [`reduce`] in the process: an application (the xtask) installs
/// one to show a progress bar; the library never prints.
pub trait ProgressObserver: Sync {
    /// `samples` more samples of some sweep were evaluated.
    fn samples_done(&self, samples: u64);
}

static OBSERVER: std::sync::OnceLock<&'static dyn ProgressObserver> = std::sync::OnceLock::new();

/// Installs the process's progress observer; returns `false` (and changes nothing) if one is
/// already installed. Results do not depend on it.
pub fn set_progress_observer(observer: &'static dyn ProgressObserver) -> bool {
    OBSERVER.set(observer).is_ok()
}

/// One full reduction per value of a design parameter (the shape of Lenarčič et al.'s Figs.
/// 6-8: a quantity minimised over the workspace, as a function of φ_R0).
///
/// The parameter values run in parallel as well as each reduction inside them, so that one
/// value's tail overlaps the next value's work. Each value's result is a pure function of it and
/// the results keep the order of `params`: the same for any thread count.
pub fn design_sweep<P: Sync, O: Send>(params: &[P], f: impl Fn(&P) -> O + Sync) -> Vec<O> {
    params.par_iter().map(&f).collect()
}

/// Most values of one [`linspace`] (2^24: a grid axis, not a data set).
pub const MAX_LINSPACE: usize = 1 << 24;

/// `n` evenly spaced values from `lo` to `hi` inclusive (`n >= 2`; `n == 1` gives `lo`), the
/// ends exact.
///
/// Errors: `lo` or `hi` not finite or beyond ±1e300 (the spacing would overflow), `n` above
/// [`MAX_LINSPACE`].
///
/// ```
/// use workspace_sweep::sweep::linspace;
/// assert_eq!(linspace(0.0, 1.0, 3).unwrap(), vec![0.0, 0.5, 1.0]);
/// assert!(linspace(0.0, f64::NAN, 3).is_err());
/// assert!(linspace(0.0, 1.0, usize::MAX).is_err());
/// ```
pub fn linspace(lo: f64, hi: f64, n: usize) -> Result<Vec<f64>, InputError> {
    input::in_range("linspace start", lo, -1e300, 1e300)?;
    input::in_range("linspace end", hi, -1e300, 1e300)?;
    input::count("linspace values", n, 0, MAX_LINSPACE)?;
    Ok(match n {
        0 => Vec::new(),
        1 => vec![lo],
        _ => {
            (0..n).map(|i| if i + 1 == n { hi } else { lo + (hi - lo) * i as f64 / (n - 1) as f64 }).collect()
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Over several waves, the result is the left fold of the chunk accumulators in chunk order,
    /// bit for bit: a floating-point sum (not associative) computed sequentially the same way.
    #[test]
    fn waves_merge_in_chunk_order() {
        let n = 2 * WAVE_CHUNKS * CHUNK + 3 * CHUNK + 17;
        let value = |i: usize| (i as f64 * 0.37).sin() * 1e3 + 1.0 / (i as f64 + 1.0);
        let got = reduce(n, Stats::default, value);
        let mut expected = Stats::default();
        for c in 0..n.div_ceil(CHUNK) {
            let mut acc = Stats::default();
            for i in c * CHUNK..((c + 1) * CHUNK).min(n) {
                Reduce::<f64>::add(&mut acc, i, &value(i));
            }
            Reduce::<f64>::merge(&mut expected, acc);
        }
        assert_eq!(got.count, n);
        assert_eq!(got.sum.to_bits(), expected.sum.to_bits());
        assert_eq!((got.min, got.max), (expected.min, expected.max));
    }

    /// Parameter values in parallel, reductions inside: the results keep the parameters' order
    /// and their bits for any thread count.
    #[test]
    fn design_sweeps_keep_order_and_bits_for_any_thread_count() {
        let params: Vec<f64> = (0..23).map(|k| 0.1 * k as f64).collect();
        let run = |threads: usize| {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            pool.install(|| {
                design_sweep(&params, |&p| {
                    let s: Stats = reduce(3 * CHUNK + 5, Stats::default, |i| (p * i as f64).sin());
                    (p, s.sum.to_bits())
                })
            })
        };
        let one = run(1);
        assert_eq!(one.iter().map(|r| r.0).collect::<Vec<_>>(), params);
        assert_eq!(one, run(2));
        assert_eq!(one, run(3));
    }

    #[test]
    fn empty_sweeps_are_empty() {
        let m = reduce(0, Extremum::<()>::min, |_| (0.0, ()));
        assert_eq!(m.value(), None);
        let s: Stats = reduce(0, Stats::default, |i| i as f64);
        assert_eq!(s.count, 0);
    }

    #[test]
    fn linspace_ends_exactly() {
        let v = linspace(-1.0, 2.0, 4).unwrap();
        assert_eq!(v, vec![-1.0, 0.0, 1.0, 2.0]);
    }
}
