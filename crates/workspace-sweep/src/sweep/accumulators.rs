//! The accumulators of [`super::reduce`]: the extremum with its sample, a weighted histogram, the
//! Haar-weighted coverage of a condition, and count/sum/min/max statistics, plus their
//! combinations (pairs and arrays of accumulators).

use kin_core::input::{self, InputError};

use super::Reduce;

/// The extremum (min or max) of a scalar over a sweep, with the index and the sample attaining it.
///
/// Items are `(value, sample)`; NaN values are counted in [`Extremum::nan_count`] and never win.
/// Ties go to the smaller index, which keeps the result independent of the chunking.
#[derive(Debug, Clone, PartialEq)]
pub struct Extremum<S> {
    best: Option<(f64, usize, S)>,
    maximise: bool,
    nan_count: usize,
}

impl<S> Extremum<S> {
    /// Tracks the minimum.
    pub fn min() -> Self {
        Self { best: None, maximise: false, nan_count: 0 }
    }
    /// Tracks the maximum.
    pub fn max() -> Self {
        Self { best: None, maximise: true, nan_count: 0 }
    }
    /// The extreme value, if any non-NaN value was seen.
    pub fn value(&self) -> Option<f64> {
        self.best.as_ref().map(|b| b.0)
    }
    /// The index attaining it.
    pub fn index(&self) -> Option<usize> {
        self.best.as_ref().map(|b| b.1)
    }
    /// The sample attaining it.
    pub fn sample(&self) -> Option<&S> {
        self.best.as_ref().map(|b| &b.2)
    }
    /// How many NaN values were offered.
    pub fn nan_count(&self) -> usize {
        self.nan_count
    }

    fn better(&self, v: f64, i: usize, than: &(f64, usize, S)) -> bool {
        let (bv, bi) = (than.0, than.1);
        if self.maximise { v > bv || (v == bv && i < bi) } else { v < bv || (v == bv && i < bi) }
    }

    /// Offers value `v` of sample `index`; `sample` is only built when it wins.
    #[inline]
    pub fn offer_with(&mut self, v: f64, index: usize, sample: impl FnOnce() -> S) {
        if v.is_nan() {
            self.nan_count += 1;
            return;
        }
        let wins = match &self.best {
            None => true,
            Some(b) => self.better(v, index, b),
        };
        if wins {
            self.best = Some((v, index, sample()));
        }
    }

    /// Merges another extremum of the same kind.
    pub fn merge_from(&mut self, other: Self) {
        self.nan_count += other.nan_count;
        if let Some((v, i, s)) = other.best {
            self.offer_with(v, i, || s);
        }
    }
}

impl<S: Clone + Send> Reduce<(f64, S)> for Extremum<S> {
    fn add(&mut self, index: usize, item: &(f64, S)) {
        self.offer_with(item.0, index, || item.1.clone());
    }
    fn merge(&mut self, later: Self) {
        self.merge_from(later);
    }
}

impl<S: Clone + Send> Reduce<Option<(f64, S)>> for Extremum<S> {
    fn add(&mut self, index: usize, item: &Option<(f64, S)>) {
        if let Some((v, s)) = item {
            self.offer_with(*v, index, || s.clone());
        }
    }
    fn merge(&mut self, later: Self) {
        self.merge_from(later);
    }
}

/// A fixed-bin histogram on `[lo, hi)`, with under- and overflow counts.
#[derive(Debug, Clone, PartialEq)]
pub struct Histogram {
    lo: f64,
    hi: f64,
    bins: Vec<f64>,
    underflow: f64,
    overflow: f64,
}

/// The most bins a [`Histogram`] may have.
pub const MAX_BINS: usize = 1 << 24;

impl Histogram {
    /// `n_bins` equal bins on `[lo, hi)`: `lo < hi`, both finite with a finite width, and
    /// `1 <= n_bins <= MAX_BINS`.
    ///
    /// ```
    /// use workspace_sweep::sweep::Histogram;
    /// assert!(Histogram::new(0.0, 1.0, 10).is_ok());
    /// assert!(Histogram::new(0.0, 1.0, usize::MAX).is_err());
    /// assert!(Histogram::new(1.0, 0.0, 10).is_err());
    /// ```
    pub fn new(lo: f64, hi: f64, n_bins: usize) -> Result<Self, InputError> {
        input::finite("histogram lower edge", lo)?;
        input::in_range("histogram upper edge", hi, lo, f64::MAX)?;
        input::positive("histogram width", hi - lo, f64::MAX)?;
        input::count("histogram bins", n_bins, 1, MAX_BINS)?;
        Ok(Self { lo, hi, bins: vec![0.0; n_bins], underflow: 0.0, overflow: 0.0 })
    }

    /// Lower edge.
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// Upper edge.
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// Counts (weights) per bin.
    pub fn bins(&self) -> &[f64] {
        &self.bins
    }

    /// Weight below `lo`.
    pub fn underflow(&self) -> f64 {
        self.underflow
    }

    /// Weight at or above `hi`, or at NaN.
    pub fn overflow(&self) -> f64 {
        self.overflow
    }

    /// Adds `weight` at `x`.
    #[inline]
    pub fn add_weighted(&mut self, x: f64, weight: f64) {
        if x < self.lo {
            self.underflow += weight;
        } else if x >= self.hi || x.is_nan() {
            self.overflow += weight;
        } else {
            let n = self.bins.len();
            let k = (((x - self.lo) / (self.hi - self.lo)) * n as f64) as usize;
            self.bins[k.min(n - 1)] += weight;
        }
    }

    /// Centre of bin `k`.
    pub fn bin_centre(&self, k: usize) -> f64 {
        self.lo + (self.hi - self.lo) * (k as f64 + 0.5) / self.bins.len() as f64
    }

    /// Adds another histogram with the same bins (a histogram of other bins is not merged: the
    /// accumulators of one sweep are all made by the same constructor).
    pub fn merge_from(&mut self, other: &Self) {
        for (a, b) in self.bins.iter_mut().zip(&other.bins) {
            *a += b;
        }
        self.underflow += other.underflow;
        self.overflow += other.overflow;
    }
}

impl Reduce<(f64, f64)> for Histogram {
    /// Items are `(x, weight)`.
    fn add(&mut self, _index: usize, item: &(f64, f64)) {
        self.add_weighted(item.0, item.1);
    }
    fn merge(&mut self, later: Self) {
        self.merge_from(&later);
    }
}

/// A weighted coverage fraction: the share of the total weight whose sample is inside a set.
///
/// With the Haar weights of `kin_core::so3`, [`Coverage::fraction`] estimates the Haar measure
/// of the set; [`Coverage::standard_error`] is the binomial error for equal-weight random samples.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coverage {
    /// Weight of samples inside.
    pub inside: f64,
    /// Weight of all samples.
    pub total: f64,
    /// Number of samples inside.
    pub count_inside: usize,
    /// Number of samples.
    pub count: usize,
}

impl Coverage {
    /// Adds one sample.
    #[inline]
    pub fn add_sample(&mut self, inside: bool, weight: f64) {
        self.total += weight;
        self.count += 1;
        if inside {
            self.inside += weight;
            self.count_inside += 1;
        }
    }

    /// `inside / total` (0 when empty).
    pub fn fraction(&self) -> f64 {
        if self.total > 0.0 { self.inside / self.total } else { 0.0 }
    }

    /// `sqrt(p (1 - p) / n)`, the standard error of the fraction for i.i.d. equal-weight samples.
    pub fn standard_error(&self) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        let p = self.fraction();
        (p * (1.0 - p) / self.count as f64).sqrt()
    }
}

impl Reduce<(bool, f64)> for Coverage {
    /// Items are `(inside, weight)`.
    fn add(&mut self, _index: usize, item: &(bool, f64)) {
        self.add_sample(item.0, item.1);
    }
    fn merge(&mut self, later: Self) {
        self.inside += later.inside;
        self.total += later.total;
        self.count_inside += later.count_inside;
        self.count += later.count;
    }
}

/// Running count, sum, minimum and maximum of a scalar (NaN values are counted apart).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stats {
    /// Non-NaN values seen.
    pub count: usize,
    /// Their sum.
    pub sum: f64,
    /// Their minimum (+inf when empty).
    pub min: f64,
    /// Their maximum (-inf when empty).
    pub max: f64,
    /// NaN values seen.
    pub nan_count: usize,
}

impl Default for Stats {
    fn default() -> Self {
        Self { count: 0, sum: 0.0, min: f64::INFINITY, max: f64::NEG_INFINITY, nan_count: 0 }
    }
}

impl Stats {
    /// Adds a value.
    #[inline]
    pub fn add_value(&mut self, v: f64) {
        if v.is_nan() {
            self.nan_count += 1;
        } else {
            self.count += 1;
            self.sum += v;
            self.min = self.min.min(v);
            self.max = self.max.max(v);
        }
    }

    /// The mean (NaN when empty).
    pub fn mean(&self) -> f64 {
        self.sum / self.count as f64
    }

    /// Merges the statistics of later indices.
    pub fn merge_from(&mut self, o: &Self) {
        self.count += o.count;
        self.sum += o.sum;
        self.min = self.min.min(o.min);
        self.max = self.max.max(o.max);
        self.nan_count += o.nan_count;
    }
}

impl Reduce<f64> for Stats {
    fn add(&mut self, _index: usize, item: &f64) {
        self.add_value(*item);
    }
    fn merge(&mut self, later: Self) {
        self.merge_from(&later);
    }
}

impl Reduce<Option<f64>> for Stats {
    fn add(&mut self, _index: usize, item: &Option<f64>) {
        if let Some(v) = item {
            self.add_value(*v);
        }
    }
    fn merge(&mut self, later: Self) {
        self.merge_from(&later);
    }
}

/// Several accumulators side by side: `(A, B)` reduces items `(a, b)`.
impl<TA, TB, A: Reduce<TA>, B: Reduce<TB>> Reduce<(TA, TB)> for (A, B) {
    fn add(&mut self, index: usize, item: &(TA, TB)) {
        self.0.add(index, &item.0);
        self.1.add(index, &item.1);
    }
    fn merge(&mut self, later: Self) {
        self.0.merge(later.0);
        self.1.merge(later.1);
    }
}

/// An array of accumulators of one kind: `[R; K]` reduces items `[T; K]`.
impl<T, R: Reduce<T>, const K: usize> Reduce<[T; K]> for [R; K] {
    fn add(&mut self, index: usize, item: &[T; K]) {
        for (r, t) in self.iter_mut().zip(item) {
            r.add(index, t);
        }
    }
    fn merge(&mut self, later: Self) {
        for (r, l) in self.iter_mut().zip(later) {
            r.merge(l);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{CHUNK, reduce};

    #[test]
    fn extremum_ties_go_to_the_smallest_index() {
        let m = reduce(3 * CHUNK + 17, Extremum::<usize>::max, |i| ((i % 7) as f64, i));
        assert_eq!(m.value(), Some(6.0));
        assert_eq!(m.index(), Some(6));
        let m = reduce(100, Extremum::<usize>::min, |i| (if i == 50 { f64::NAN } else { 1.0 }, i));
        assert_eq!(m.index(), Some(0));
        assert_eq!(m.nan_count(), 1);
    }

    #[test]
    fn histogram_and_coverage_count_everything() {
        let h = reduce(10_000, || Histogram::new(0.0, 1.0, 10).unwrap(), |i| (i as f64 / 10_000.0, 1.0));
        assert!(h.bins.iter().all(|&b| b == 1000.0), "{:?}", h.bins);
        let c = reduce(10_000, Coverage::default, |i| (i % 4 == 0, 1e-4));
        assert!((c.fraction() - 0.25).abs() < 1e-12);
        assert_eq!(c.count_inside, 2500);
        let (s, e): (Stats, Extremum<usize>) =
            reduce(1000, || (Stats::default(), Extremum::min()), |i| (i as f64, ((i as f64 - 3.0).abs(), i)));
        assert_eq!(s.max, 999.0);
        assert_eq!(e.index(), Some(3));
    }
}
