//! Fast, accurate `sin_cos` for joint angles, so that forward kinematics is not dominated by six
//! libm calls (`calibration/libm_six_sin_cos` in every benchmark file times those six).
//!
//! Cody-Waite reduction by π/2 (the 33-bit split of FreeBSD msun `e_rem_pio2.c`) followed by the
//! minimax kernels of FreeBSD msun `k_sin.c` and `k_cos.c` on [-π/4, π/4]. The reduction is exact
//! in its first product for |n| < 2^20, so for |x| ≤ [`FAST_LIMIT`] the absolute error is below
//! 2.3e-16; larger or non-finite arguments fall back to libm. Tests assert agreement with libm to
//! 1e-15 (absolute) over millions of arguments. The array form is branch-free so that the
//! compiler vectorises it.

// The constants are copied digit for digit from FreeBSD msun, so that they can be compared
// with the source; their decimal forms carry more digits than an f64 holds.
#![allow(clippy::excessive_precision)]

use core::f64::consts::FRAC_2_PI;

/// Arguments up to this magnitude (rad) take the fast path; beyond it, libm.
pub const FAST_LIMIT: f64 = 1.0e5;

/// The first 33 bits of π/2 (FreeBSD `pio2_1`): `n * PIO2_1` is exact for |n| < 2^20.
const PIO2_1: f64 = 1.570_796_326_734_125_614_17e0;
/// π/2 - `PIO2_1` (FreeBSD `pio2_1t`).
const PIO2_1T: f64 = 6.077_100_506_506_192_249_32e-11;
/// 1.5 * 2^52: adding and subtracting it rounds to the nearest integer (ties to even).
const ROUND_MAGIC: f64 = 6_755_399_441_055_744.0;

const S1: f64 = -1.666_666_666_666_663_243_48e-01;
const S2: f64 = 8.333_333_333_322_489_461_24e-03;
const S3: f64 = -1.984_126_982_985_794_931_34e-04;
const S4: f64 = 2.755_731_370_707_006_767_89e-06;
const S5: f64 = -2.505_076_025_340_686_341_95e-08;
const S6: f64 = 1.589_690_995_211_550_102_21e-10;

const C1: f64 = 4.166_666_666_666_660_190_37e-02;
const C2: f64 = -1.388_888_888_887_410_957_49e-03;
const C3: f64 = 2.480_158_728_947_672_941_78e-05;
const C4: f64 = -2.755_731_435_139_066_330_35e-07;
const C5: f64 = 2.087_572_321_298_174_827_90e-09;
const C6: f64 = -1.135_964_755_778_819_482_65e-11;

/// `(sin x, cos x)` by the fast path, valid for |x| ≤ [`FAST_LIMIT`] (no check).
#[inline(always)]
fn sin_cos_reduced(x: f64) -> (f64, f64) {
    let k = x * FRAC_2_PI + ROUND_MAGIC;
    let quadrant = k.to_bits();
    let n = k - ROUND_MAGIC;
    let r = (x - n * PIO2_1) - n * PIO2_1T;
    let z = r * r;
    let w = z * z;
    // FreeBSD k_sin.c with y = 0.
    let sr = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let s = r + z * r * (S1 + z * sr);
    // FreeBSD k_cos.c with y = 0.
    let cr = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    let c = one_minus + (((1.0 - one_minus) - hz) + z * cr);
    // Quadrant n mod 4: (s, c), (c, -s), (-s, -c), (-c, s); selected by bit masks, not arithmetic,
    // so that the selection itself adds no rounding.
    let swap = 0u64.wrapping_sub(quadrant & 1);
    let (sb, cb) = (s.to_bits(), c.to_bits());
    let sin_bits = (sb & !swap) | (cb & swap);
    let cos_bits = (cb & !swap) | (sb & swap);
    let sin_sign = (quadrant & 2) << 62;
    let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
    (f64::from_bits(sin_bits ^ sin_sign), f64::from_bits(cos_bits ^ cos_sign))
}

/// `(sin x, cos x)`, agreeing with libm to 1e-15 for every finite `x` (libm itself beyond
/// [`FAST_LIMIT`]; NaN in, NaN out).
///
/// ```
/// let (s, c) = kin_core::trig::sin_cos(2.5);
/// assert!((s - 2.5_f64.sin()).abs() < 1e-15 && (c - 2.5_f64.cos()).abs() < 1e-15);
/// ```
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    if x.abs() <= FAST_LIMIT { sin_cos_reduced(x) } else { x.sin_cos() }
}

/// Sines and cosines of an array of angles: a branch-free vectorisable pass, then libm for the
/// (rare) entries beyond [`FAST_LIMIT`] or not finite.
///
/// Always inlined: out of line, its vector load of the angles that the caller had just stored
/// one by one missed store forwarding, and the call spilled the caller's registers (perf of the
/// mass matrix, issue 12: 17% of this function's time on that one load).
#[inline(always)]
pub fn sin_cos_array<const N: usize>(x: &[f64; N]) -> ([f64; N], [f64; N]) {
    let mut s = [0.0; N];
    let mut c = [0.0; N];
    let mut all_fast = true;
    for i in 0..N {
        let (si, ci) = sin_cos_reduced(x[i]);
        s[i] = si;
        c[i] = ci;
        all_fast &= x[i].abs() <= FAST_LIMIT;
    }
    if !all_fast {
        for i in 0..N {
            if x[i].abs() > FAST_LIMIT || !x[i].is_finite() {
                (s[i], c[i]) = x[i].sin_cos();
            }
        }
    }
    (s, c)
}

/// FreeBSD msun `e_acos.c`: the rational approximation `R(z) = z P(z) / Q(z)` of
/// `(asin √z − √z) / √z` on [0, 1/4].
const PS0: f64 = 1.666_666_666_666_666_574_15e-01;
const PS1: f64 = -3.255_658_186_224_009_154_05e-01;
const PS2: f64 = 2.012_125_321_348_629_258_81e-01;
const PS3: f64 = -4.005_553_450_067_941_140_27e-02;
const PS4: f64 = 7.915_349_942_898_145_321_76e-04;
const PS5: f64 = 3.479_331_075_960_211_675_70e-05;
const QS1: f64 = -2.403_394_911_734_414_218_78e+00;
const QS2: f64 = 2.020_945_760_233_505_694_71e+00;
const QS3: f64 = -6.882_839_716_054_532_930_30e-01;
const QS4: f64 = 7.703_815_055_590_193_527_91e-02;
/// π/2 split in two (FreeBSD `pio2_hi`, `pio2_lo`).
const PIO2_HI: f64 = core::f64::consts::FRAC_PI_2; // 1.57079632679489655800e+00, FreeBSD `pio2_hi`
const PIO2_LO: f64 = 6.123_233_995_736_766_035_87e-17;

#[inline(always)]
fn acos_rational(z: f64) -> f64 {
    let p = z * (PS0 + z * (PS1 + z * (PS2 + z * (PS3 + z * (PS4 + z * PS5)))));
    let q = 1.0 + z * (QS1 + z * (QS2 + z * (QS3 + z * QS4)));
    p / q
}

/// `acos x` for `x` in [-1, 1], inlined (libm's is an out-of-line call that dominated the
/// parallel-shoulder inverse kinematics): the three ranges of FreeBSD msun `e_acos.c`,
/// |x| < 1/2 by `π/2 − (x + x R(x²))`, and beyond by `2 asin √((1 ∓ x)/2)` with the same
/// rational kernel. Within 1 ulp of libm (tested over millions of arguments); NaN for NaN and
/// for |x| > 1, as libm.
///
/// ```
/// let x = 0.3_f64;
/// assert!((kin_core::trig::acos(x) - x.acos()).abs() <= f64::EPSILON);
/// assert_eq!(kin_core::trig::acos(1.0), 0.0);
/// ```
#[inline]
pub fn acos(x: f64) -> f64 {
    let ax = x.abs();
    if ax < 0.5 {
        // The rational term is below 2^-57 of π/2 for |x| <= 2^-57, so no special case is needed.
        let r = acos_rational(x * x);
        PIO2_HI - (x - (PIO2_LO - x * r))
    } else if x < 0.0 {
        if ax >= 1.0 {
            return if ax == 1.0 { 2.0 * PIO2_HI + 2.0 * PIO2_LO } else { f64::NAN };
        }
        let z = (1.0 + x) * 0.5;
        let s = z.sqrt();
        let w = acos_rational(z) * s - PIO2_LO;
        2.0 * PIO2_HI - 2.0 * (s + w)
    } else if ax < 1.0 {
        let z = (1.0 - x) * 0.5;
        let s = z.sqrt();
        // s split into a 21-bit head and a tail, so that 2 (head + tail) is accurate.
        let df = f64::from_bits(s.to_bits() & 0xffff_ffff_0000_0000);
        let c = (z - df * df) / (s + df);
        let w = acos_rational(z) * s + c;
        2.0 * (df + w)
    } else if x == 1.0 {
        0.0
    } else {
        // x > 1 or NaN.
        f64::NAN
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Deterministic arguments: a fine sweep plus points next to multiples of π/4 (where the
    /// reduction and the quadrant selection switch).
    fn arguments() -> impl Iterator<Item = f64> {
        let sweep = (0..2_000_000).map(|i| -40.0 + 80.0 * (i as f64) / 2_000_000.0);
        let near = (-200..200).flat_map(|k| {
            let m = k as f64 * core::f64::consts::FRAC_PI_4;
            [m, m.next_up(), m.next_down(), m + 1e-9, m - 1e-9]
        });
        sweep.chain(near).chain([1e4 + 0.3, -9.9e4, 1.5e5, 1e300, -0.0, 5e-300])
    }

    /// Units in the last place between two finite floats of the same sign.
    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn acos_within_one_ulp_of_libm() {
        let n = 2_000_000;
        let mut worst = 0;
        for i in 0..=n {
            // Uniform in [-1, 1], plus the neighbourhoods of 0, ±1/2 and ±1 at fine spacing.
            let u = -1.0 + 2.0 * i as f64 / n as f64;
            for x in [
                u,
                0.5 + u * 1e-6,
                -0.5 + u * 1e-6,
                1.0 - (u + 1.0) * 1e-9,
                -1.0 + (u + 1.0) * 1e-9,
                u * 1e-12,
            ] {
                let x = x.clamp(-1.0, 1.0);
                let (a, b) = (acos(x), x.acos());
                worst = worst.max(ulps(a, b));
                assert!(ulps(a, b) <= 1, "acos({x:e}) = {a:e}, libm {b:e}");
            }
        }
        assert!(worst <= 1);
        // The ends and the out-of-domain arguments, as libm.
        assert_eq!(acos(1.0), 0.0);
        assert_eq!(acos(-1.0), core::f64::consts::PI);
        assert_eq!(acos(0.0), core::f64::consts::FRAC_PI_2);
        for bad in [1.0 + f64::EPSILON, -1.0 - f64::EPSILON, 2.0, f64::INFINITY, f64::NEG_INFINITY, f64::NAN]
        {
            assert!(acos(bad).is_nan() && bad.acos().is_nan(), "acos({bad})");
        }
    }

    #[test]
    fn acos_inverts_cos() {
        // An independent check of the kernel's constants: cos(acos x) = x to rounding.
        for i in 0..=100_000 {
            let x = -1.0 + 2.0 * i as f64 / 100_000.0;
            assert!((acos(x).cos() - x).abs() < 4e-16, "cos(acos({x}))");
        }
    }

    #[test]
    fn agrees_with_libm_to_1e15() {
        let mut worst = 0.0_f64;
        for x in arguments() {
            let (s, c) = sin_cos(x);
            let (sl, cl) = x.sin_cos();
            worst = worst.max((s - sl).abs()).max((c - cl).abs());
        }
        assert!(worst <= 1e-15, "worst absolute deviation from libm {worst:e}");
    }

    #[test]
    fn array_form_matches_scalar_and_passes_nan() {
        let x = [0.1, -3.0, 2e5, f64::NAN, f64::INFINITY, 7.0];
        let (s, c) = sin_cos_array(&x);
        for i in 0..x.len() {
            let (si, ci) = sin_cos(x[i]);
            assert!(s[i] == si || (s[i].is_nan() && si.is_nan()));
            assert!(c[i] == ci || (c[i].is_nan() && ci.is_nan()));
        }
        assert!(s[3].is_nan() && c[4].is_nan());
    }

    #[test]
    fn exact_at_zero_and_signs_right_in_every_quadrant() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        for k in 0..8 {
            let x = 0.3 + k as f64 * core::f64::consts::FRAC_PI_2;
            let (s, c) = sin_cos(x);
            assert_eq!(s.signum(), x.sin().signum());
            assert_eq!(c.signum(), x.cos().signum());
        }
    }
}
