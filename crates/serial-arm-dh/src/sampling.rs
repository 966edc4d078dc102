//! Deterministic low-discrepancy samples of a joint box (Halton), addressed by index so that a
//! parallel sweep evaluates sample `i` anywhere and gets the same point.

use nalgebra::SVector;

use kin_core::input::{self, InputError};

use crate::chain::JointLimits;

/// The largest Halton index accepted (index 0 is skipped, so `index + 1` must fit).
pub const MAX_INDEX: u64 = u64::MAX - 1;

/// The largest radical-inverse base accepted.
pub const MAX_BASE: u64 = 1 << 32;

/// The first primes, the Halton bases of the first coordinates.
const PRIMES: [u64; 12] = [2, 3, 5, 7, 11, 13, 17, 19, 23, 29, 31, 37];

/// The radical inverse of `index` in `base`: the `index`-th Halton coordinate in [0, 1).
/// `base` must lie in `2..=MAX_BASE` (base 0 divides by zero, base 1 never ends).
///
/// ```
/// use serial_arm_dh::sampling::radical_inverse;
/// assert_eq!(radical_inverse(3, 2), Ok(0.75)); // 3 = 11 in binary -> 0.11
/// assert!(radical_inverse(3, 1).is_err());
/// ```
pub fn radical_inverse(index: u64, base: u64) -> Result<f64, InputError> {
    let base = input::count("radical-inverse base", base as usize, 2, MAX_BASE as usize)? as u64;
    Ok(radical_inverse_unchecked(index, base))
}

/// [`radical_inverse`] for a base known to be at least 2.
#[inline]
pub(crate) fn radical_inverse_unchecked(index: u64, base: u64) -> f64 {
    // One arm per base, so that the divisions are by constants (multiplications).
    match base {
        2 if index < 1 << 51 => radical_inverse_2(index),
        2 => radical_inverse_in::<2>(index),
        3 if index < 6561 * 6561 => radical_inverse_by_table::<6561>(index, &REVERSED_3),
        3 => radical_inverse_in::<3>(index),
        5 if index < 15625 * 15625 => radical_inverse_by_table::<15625>(index, &REVERSED_5),
        5 => radical_inverse_in::<5>(index),
        7 if index < 16807 * 16807 => radical_inverse_by_table::<16807>(index, &REVERSED_7),
        7 => radical_inverse_in::<7>(index),
        11 if index < 14641 * 14641 => radical_inverse_by_table::<14641>(index, &REVERSED_11),
        11 => radical_inverse_in::<11>(index),
        13 if index < 28561 * 28561 => radical_inverse_by_table::<28561>(index, &REVERSED_13),
        13 => radical_inverse_in::<13>(index),
        17 => radical_inverse_in::<17>(index),
        19 => radical_inverse_in::<19>(index),
        23 => radical_inverse_in::<23>(index),
        29 => radical_inverse_in::<29>(index),
        31 => radical_inverse_in::<31>(index),
        37 => radical_inverse_in::<37>(index),
        _ => radical_inverse_any(index, base),
    }
}

/// Base 2 by bit reversal: `index`'s bits mirrored about the binary point. For `index < 2^51`
/// every digit fits the mantissa, so this equals [`radical_inverse_in::<2>`] bit for bit (tested)
/// in one instruction instead of a loop over the digits.
#[inline(always)]
fn radical_inverse_2(index: u64) -> f64 {
    (index.reverse_bits() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// `REVERSED[x]`: the `m` base-`b` digits of `x < b^m` in reverse order, as an integer
/// (`x = Σ d_j b^j` gives `Σ d_j b^(m-1-j)`), for [`radical_inverse_by_table`].
const fn digit_reversal_table<const LEN: usize>(b: u64, m: u32) -> [u16; LEN] {
    let mut table = [0u16; LEN];
    let mut x = 0;
    while x < LEN {
        let (mut v, mut r, mut k) = (x as u64, 0u64, 0);
        while k < m {
            r = r * b + v % b;
            v /= b;
            k += 1;
        }
        table[x] = r as u16;
        x += 1;
    }
    table
}

// Blocks of m digits with b^m just below 2^15 (so the entries fit u16): 3^8, 5^6, 7^5, 11^4, 13^4.
static REVERSED_3: [u16; 6561] = digit_reversal_table(3, 8);
static REVERSED_5: [u16; 15625] = digit_reversal_table(5, 6);
static REVERSED_7: [u16; 16807] = digit_reversal_table(7, 5);
static REVERSED_11: [u16; 14641] = digit_reversal_table(11, 4);
static REVERSED_13: [u16; 28561] = digit_reversal_table(13, 4);

/// The radical inverse of `index < BM²` (`BM = b^m`) from two table look-ups: with
/// `index = hi BM + lo`, the `2m` reversed digits are `R(lo) BM + R(hi)`, over `BM²`. Both are
/// integers below 2^52, so the one division rounds the same rational as
/// [`radical_inverse_in`]'s `num / b^k` (the same value times `b^(2m-k)` over itself): the same
/// bits (tested), without a loop over the digits.
#[inline(always)]
fn radical_inverse_by_table<const BM: u64>(index: u64, reversed: &[u16]) -> f64 {
    let (hi, lo) = ((index / BM) as usize, (index % BM) as usize);
    let num = u64::from(reversed[lo]) * BM + u64::from(reversed[hi]);
    num as f64 / (BM * BM) as f64
}

#[inline(always)]
fn radical_inverse_in<const B: u64>(mut index: u64) -> f64 {
    // Digits are accumulated as an integer numerator over B^k (exact while it fits), then divided
    // once.
    let mut num: u64 = 0;
    let mut den: u64 = 1;
    while index > 0 && den < (1 << 52) / B {
        num = num * B + index % B;
        index /= B;
        den *= B;
    }
    num as f64 / den as f64
}

fn radical_inverse_any(mut index: u64, base: u64) -> f64 {
    let inv = 1.0 / base as f64;
    let mut f = inv;
    let mut r = 0.0;
    while index > 0 {
        r += f * (index % base) as f64;
        index /= base;
        f *= inv;
    }
    r
}

/// Checks a joint box and a sample index: limits as [`JointLimits::new`] accepts them, the
/// index at most [`MAX_INDEX`].
fn check_box<const N: usize>(limits: &[JointLimits; N], index: u64) -> crate::Result<()> {
    for l in limits {
        JointLimits::new(l.lower, l.upper)?;
    }
    input::count("Halton index", index as usize, 0, MAX_INDEX as usize)?;
    Ok(())
}

/// Sample `index` of the Halton sequence in the joint box `limits` (an unlimited range is
/// sampled over [-π, π]). Index 0 is skipped (it would sit on the lower corner). Supports up to
/// 12 joints; further joints sit mid-range.
///
/// ```
/// use serial_arm_dh::{sampling::halton_joints, JointLimits};
/// let q = halton_joints(&[JointLimits::new(0.0, 1.0).unwrap(); 2], 0).unwrap();
/// assert_eq!((q[0], q[1]), (0.5, 1.0 / 3.0));
/// assert!(halton_joints(&[JointLimits::new(0.0, 1.0).unwrap(); 2], u64::MAX).is_err());
/// ```
pub fn halton_joints<const N: usize>(
    limits: &[JointLimits; N],
    index: u64,
) -> crate::Result<SVector<f64, N>> {
    check_box(limits, index)?;
    Ok(halton_joints_unchecked(limits, index))
}

/// [`halton_joints`] on a checked box and index.
#[inline]
pub(crate) fn halton_joints_unchecked<const N: usize>(
    limits: &[JointLimits; N],
    index: u64,
) -> SVector<f64, N> {
    let u = halton_coordinates::<N>(index);
    SVector::from_fn(|i, _| {
        let (lo, hi) = finite_range(&limits[i]);
        lo + (hi - lo) * u[i]
    })
}

/// The coordinates of Halton point `index + 1` in the unit cube (0.5 beyond the 12th), one
/// statement per coordinate so that each base is a constant: no dispatch on the base per joint
/// (perf, issue 12).
#[inline(always)]
fn halton_coordinates<const N: usize>(index: u64) -> [f64; N] {
    let n = index + 1;
    let mut u = [0.5; N];
    let mut set = |k: usize, base: u64| {
        if k < N {
            u[k] = radical_inverse_unchecked(n, base);
        }
    };
    set(0, PRIMES[0]);
    set(1, PRIMES[1]);
    set(2, PRIMES[2]);
    set(3, PRIMES[3]);
    set(4, PRIMES[4]);
    set(5, PRIMES[5]);
    set(6, PRIMES[6]);
    set(7, PRIMES[7]);
    set(8, PRIMES[8]);
    set(9, PRIMES[9]);
    set(10, PRIMES[10]);
    set(11, PRIMES[11]);
    u
}

/// Sample `index` of a Halton sequence mapped to the joint box so that the limits are sampled
/// too: each joint sits exactly on its lower limit for the first 10% of its coordinate's unit
/// interval, on its upper limit for the last 10%, and in between the spacing is Chebyshev,
/// `q = lo + (hi - lo) (1 - cos(π v)) / 2`. For coverage (which cells a workspace occupies) only
/// the support matters, not the density; the cells that take longest to be hit are on the
/// workspace's boundary, the image of the joint box's faces, edges and corners, which uniform
/// samples almost never reach together.
pub fn halton_joints_towards_limits<const N: usize>(
    limits: &[JointLimits; N],
    index: u64,
) -> crate::Result<SVector<f64, N>> {
    check_box(limits, index)?;
    Ok(halton_joints_towards_limits_unchecked(limits, index))
}

/// [`halton_joints_towards_limits`] on a checked box and index.
#[inline]
pub(crate) fn halton_joints_towards_limits_unchecked<const N: usize>(
    limits: &[JointLimits; N],
    index: u64,
) -> SVector<f64, N> {
    // The angles in one branch-free pass (a loop: `core::array::from_fn`'s closure was left out
    // of line; perf, issue 12).
    let mut angle = halton_coordinates::<N>(index);
    for a in &mut angle {
        *a = core::f64::consts::PI * div_08(*a - 0.1).clamp(0.0, 1.0);
    }
    // All the cosines in one branch-free pass (the same bits as the scalar `sin_cos`).
    let (_, cos) = crate::trig::sin_cos_array(&angle);
    SVector::from_fn(|i, _| {
        let (lo, hi) = finite_range(&limits[i]);
        lo + (hi - lo) * 0.5 * (1.0 - cos[i])
    })
}

/// `x / 0.8`, correctly rounded as the division is, without a division or a fused multiply-add
/// (which, without the FMA target feature, is a libm call: 5% of a sweep; perf, issue 12). A
/// sweep computes six per sample, and the division was the largest single cost of the
/// sampling.
///
/// With `a = |x|`, `t = a / d` (`d` the double 0.8) and `q = RN(1.25 a)`: 1/d lies 0.31 ulp
/// below 1.25, so `t = 1.25 a (1 - 2^-54)`, below `1.25 a` by at most half the gap below `q`.
/// `1.25 a` lies within half a gap of `q`, so `q - (q - p) < t < q + gap/2` up to a hair below
/// `p`, the predecessor of `q`: `RN(t)` is `q` or `p`, and it is `p` exactly when
/// `t < q - (q - p) / 2`, that is when the residual `r = a - q d` is below `-d (q - p) / 2` (a
/// power of two times `d`: exact). `r` is exact: `q d = ph + pl` by Dekker's product (Veltkamp's
/// split), `a - ph` by Sterbenz's lemma, and `r` is representable, `q` being within an ulp of `t`
/// (Boldo and Daumas: the remainder of a faithful quotient). No tie can occur: a midpoint times
/// `d` has more significant bits than a double. Valid for `x` zero or of magnitude in
/// [2^-900, 2^900] (the split must neither overflow nor lose bits below the normal range); a
/// sample's `u - 0.1` is zero or at least 2^-56 in magnitude. Equality with `/` is tested bit for
/// bit.
#[inline(always)]
fn div_08(x: f64) -> f64 {
    /// Veltkamp's split of a double into 26- and 27-bit halves (`hi + lo` exactly).
    #[inline(always)]
    fn split(v: f64) -> (f64, f64) {
        let c = 134_217_729.0 * v; // 2^27 + 1
        let hi = c - (c - v);
        (hi, v - hi)
    }
    const D: f64 = 0.8;
    let a = x.abs();
    let q = a * 1.25;
    let (qh, ql) = split(q);
    let (dh, dl) = split(D);
    let ph = q * D;
    let pl = ((qh * dh - ph) + qh * dl + ql * dh) + ql * dl;
    let r = (a - ph) - pl;
    // For q = 0 the predecessor's bits wrap to a NaN, the comparison fails and 0 is kept.
    let p = f64::from_bits(q.to_bits().wrapping_sub(1));
    let half_gap_times_d = (q - p) * 0.5 * D;
    let rounded = if r < -half_gap_times_d { p } else { q };
    rounded.copysign(x)
}

/// The sampled range of a joint: its limits, or [-π, π] (from the finite limit, if one side
/// has one) where it has none.
pub fn finite_range(l: &JointLimits) -> (f64, f64) {
    use core::f64::consts::{PI, TAU};
    match (l.lower.is_finite(), l.upper.is_finite()) {
        (true, true) => (l.lower, l.upper.max(l.lower)),
        (true, false) => (l.lower, if l.lower < PI { PI } else { l.lower + TAU }),
        (false, true) => (if l.upper > -PI { -PI } else { l.upper - TAU }, l.upper),
        (false, false) => (-PI, PI),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn radical_inverse_is_the_van_der_corput_sequence() {
        let v: Vec<f64> = (1..8).map(|i| radical_inverse(i, 2).unwrap()).collect();
        assert_eq!(v, vec![0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875]);
        assert_eq!(radical_inverse(4, 3), Ok(1.0 / 3.0 + 1.0 / 9.0));
        assert!(radical_inverse(4, 0).is_err() && radical_inverse(4, 1).is_err());
    }

    #[test]
    fn base_two_by_bit_reversal_equals_the_digit_loop() {
        let mut i = 0u64;
        for k in 0..200_000u64 {
            assert_eq!(radical_inverse_2(i).to_bits(), radical_inverse_in::<2>(i).to_bits(), "{i}");
            i = k.wrapping_mul(k).wrapping_mul(2_654_435_761) % (1 << 51);
        }
        for i in [0, 1, (1 << 51) - 1, (1 << 50) + 12345] {
            assert_eq!(radical_inverse_2(i).to_bits(), radical_inverse_in::<2>(i).to_bits(), "{i}");
        }
    }

    #[test]
    fn table_radical_inverse_equals_the_digit_loop() {
        fn check<const B: u64>() {
            let top = match B {
                3 => 6561u64 * 6561,
                5 => 15625 * 15625,
                7 => 16807 * 16807,
                11 => 14641 * 14641,
                _ => 28561 * 28561,
            };
            let mut i = 0u64;
            let probes = (0..300_000u64).map(|k| {
                i = (i + k * 7919 + 1) % top;
                i
            });
            let edges = [0, 1, top - 1, top, top + 1, top / B, top / B - 1, 1 << 40];
            for i in probes.chain(edges) {
                let fast = radical_inverse_unchecked(i, B);
                assert_eq!(fast.to_bits(), radical_inverse_in::<B>(i).to_bits(), "base {B}, index {i}");
            }
            // Consecutive indices, as a sweep visits them.
            for i in 0..100_000 {
                assert_eq!(radical_inverse_unchecked(i, B).to_bits(), radical_inverse_in::<B>(i).to_bits());
            }
        }
        check::<3>();
        check::<5>();
        check::<7>();
        check::<11>();
        check::<13>();
    }

    #[test]
    fn towards_limits_cosines_equal_the_scalar_form() {
        let lim = [
            JointLimits { lower: -1.0, upper: 3.0 },
            JointLimits::unlimited(),
            JointLimits::new(0.0, 2.0).unwrap(),
        ];
        for i in (0..50_000).chain([1 << 30, u64::MAX - 2]) {
            let q = halton_joints_towards_limits_unchecked(&lim, i);
            for k in 0..3 {
                let (lo, hi) = finite_range(&lim[k]);
                let u = radical_inverse_in_any(i + 1, PRIMES[k]);
                let v = ((u - 0.1) / 0.8).clamp(0.0, 1.0);
                let scalar = lo + (hi - lo) * 0.5 * (1.0 - crate::trig::sin_cos(core::f64::consts::PI * v).1);
                assert_eq!(q[k].to_bits(), scalar.to_bits(), "{i} {k}");
            }
        }
    }

    #[test]
    fn division_by_0_8_equals_the_division() {
        // 1/0.8 rounds to 1.25, and from the exact residual 1 - 0.8 * 1.25 the reciprocal lies
        // 0.3125 ulp of 1.25 below it (the doc's 0.31): the hypotheses of the proof.
        assert_eq!(1.0 / 0.8, 1.25);
        let ulps = (-1.25f64).mul_add(0.8, 1.0) / 0.8 / f64::EPSILON;
        assert!((ulps + 0.3125).abs() < 1e-12, "{ulps}");
        // The domain the doc states: zero, or magnitudes in [2^-900, 2^900].
        let (tiny, huge) = (2f64.powi(-900), 2f64.powi(900));
        // The sampling's range (u - 0.1 for u in [0, 1)) densely, then doubles of every
        // exponent, both signs, and their neighbours, where the rounding is hardest.
        let dense = (0..2_000_000).map(|i| -0.1 + i as f64 / 2_000_000.0);
        let mut state = 0x9e37_79b9_7f4a_7c15_u64;
        let random = core::iter::repeat_with(move || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            f64::from_bits(state)
        })
        .filter(move |x| x.abs() <= huge && x.abs() >= tiny)
        .take(1_000_000);
        let edges = (-900..=899).flat_map(|e| {
            let x = 2f64.powi(e);
            [x, x.next_up(), x.next_down(), 0.8 * x, (0.8 * x).next_up(), -x]
        });
        for x in dense.chain(random).chain(edges).chain([0.0, -0.0, -0.1, 0.9]) {
            assert_eq!(div_08(x).to_bits(), (x / 0.8).to_bits(), "{x:e}");
        }
    }

    /// The radical inverse by the digit loop, whatever the base (the reference of the tests).
    fn radical_inverse_in_any(i: u64, b: u64) -> f64 {
        match b {
            2 => radical_inverse_in::<2>(i),
            3 => radical_inverse_in::<3>(i),
            _ => radical_inverse_in::<5>(i),
        }
    }

    #[test]
    fn samples_fill_the_box_evenly() {
        let lim = [JointLimits { lower: -1.0, upper: 3.0 }, JointLimits::unlimited()];
        let n = 10_000;
        let mean: f64 = (0..n).map(|i| halton_joints(&lim, i).unwrap()[0]).sum::<f64>() / n as f64;
        assert!((mean - 1.0).abs() < 1e-3, "{mean}");
        assert!((0..n).all(|i| halton_joints(&lim, i).unwrap()[1].abs() <= core::f64::consts::PI));
    }
}
