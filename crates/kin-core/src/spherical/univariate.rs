//! The eighth-degree univariate of [`super::ThreeLegSpherical::solve_all`], built in named steps.
//!
//! * [`LegOne`] (step 1): leg 1 alone fixes the angle β between the unit axes `e = b_1/|b_1|`
//!   and `R f`, `f = p_1/|p_1|`; every rotation satisfying it is `Rot(e, α) M Rot(f, γ)`.
//! * [`Octic`] (step 2): legs 2 and 3 as `A_i cos γ + B_i sin γ + C_i = 0` with A, B, C
//!   quadratics in `x = tan(α/2)`, and the eliminant of γ, a polynomial of degree 8 in x
//!   (Innocenti and Parenti-Castelli 1993).
//! * [`Octic::gammas`] (step 3): γ at a real root x, from legs 2 and 3 together, or from leg 2
//!   alone where their conditions are parallel.
//!
//! Step 4 (Newton polishing and certification) is in the parent module.

use nalgebra::{Matrix3, Rotation3, Vector3};

use super::{ThreeLegSpherical, perpendicular, rot};
use crate::error::{KinError, Result};

/// The shifts `α_off` (rad) tried, in order, for the reference rotation `Rot(e, α_off) M`.
///
/// Why a shift at all: the substitution `x = tan(α/2)` sends `α = π` to `x = ∞`, and the
/// coefficient of `x⁸` is the eliminant evaluated at `α = π`. When an assembly lies at (or near)
/// `α = π`, the octic loses degree and that assembly escapes to infinity, where no root finder
/// sees it. Writing `α = α_off + α'` moves the lost point to `α = α_off + π`. The eliminant has
/// at most eight zeros in α, so a bad shift is a coincidence; the values are distinct modulo 2π
/// and not rationally related to π or to each other, so two shifts are never bad for the same
/// reason. The first one whose leading coefficient is above `1e-6` of the largest is taken; if
/// none is, the one with the largest ratio. `0.0` first keeps the unshifted univariate whenever
/// it is well-conditioned.
pub(super) const SHIFTS: [f64; 6] = [0.0, 1.1, 2.3, -0.7, 0.45, -1.9];

/// Smallest acceptable ratio `|x⁸ coefficient| / max |coefficient|` of a shifted octic.
const MIN_LEADING_RATIO: f64 = 1e-6;

/// Step 1: what leg 1 fixes.
pub(super) struct LegOne {
    /// `k_i = (|p_i|² + |b_i|² - l_i²) / 2`, so that leg i reads `b_iᵀ R p_i = k_i`.
    k: [f64; 3],
    /// `b_1 / |b_1|`.
    pub(super) e: Vector3<f64>,
    /// `p_1 / |p_1|`.
    pub(super) f: Vector3<f64>,
    /// A fixed rotation with `e · (M f) = cos β`.
    m: Rotation3<f64>,
}

impl LegOne {
    /// Leg 1's tilt `cos β = k_1 / (|b_1| |p_1|)`, or `None` when leg 1 alone cannot reach
    /// (`|cos β| > 1` beyond rounding).
    pub(super) fn new(w: &ThreeLegSpherical, lengths: &[f64; 3]) -> Option<Self> {
        let (b, p) = (&w.base, &w.platform);
        let k: [f64; 3] =
            core::array::from_fn(|i| 0.5 * (p[i].norm_squared() + b[i].norm_squared() - lengths[i].powi(2)));
        let (nb, np) = (b[0].norm(), p[0].norm());
        let cos_beta = k[0] / (nb * np);
        if !(-1.0 - 1e-12..=1.0 + 1e-12).contains(&cos_beta) {
            return None;
        }
        let beta = cos_beta.clamp(-1.0, 1.0).acos();
        let e = b[0] / nb;
        let f = p[0] / np;
        let r0 = Rotation3::rotation_between(&f, &e)
            .unwrap_or_else(|| rot(&perpendicular(&f), core::f64::consts::PI));
        let m = r0 * rot(&perpendicular(&f), beta);
        Some(Self { k, e, f, m })
    }
}

/// A quadratic in x, lowest coefficient first.
type Quad = [f64; 3];

/// Step 2: the octic for one shifted reference rotation.
pub(super) struct Octic {
    /// The shifted reference `Rot(e, α_off) M`.
    pub(super) m_eff: Rotation3<f64>,
    /// `A_i`, `B_i`, `C_i` of legs 2 and 3 (times `1 + x²`).
    a: [Quad; 2],
    b: [Quad; 2],
    c: [Quad; 2],
    /// The eliminant's coefficients in x, lowest first.
    pub(super) poly: [f64; 9],
    /// The largest coefficient of the three squares it is the sum of (for the cancellation test).
    scale: f64,
}

impl Octic {
    /// The octic of the first shift of [`SHIFTS`] whose leading coefficient is well away from zero.
    pub(super) fn with_good_shift(w: &ThreeLegSpherical, leg1: &LegOne) -> Result<Self> {
        let mut best: Option<(f64, Octic)> = None;
        for &off in &SHIFTS {
            let octic = Self::build(w, leg1, rot(&leg1.e, off) * leg1.m);
            let ratio = octic.poly[8].abs()
                / octic.poly.iter().fold(0.0f64, |s, v| s.max(v.abs())).max(f64::MIN_POSITIVE);
            if best.as_ref().is_none_or(|(r, _)| ratio > *r) {
                best = Some((ratio, octic));
            }
            if ratio > MIN_LEADING_RATIO {
                break;
            }
        }
        best.map(|(_, o)| o).ok_or(KinError::Degenerate("no univariate could be built"))
    }

    /// An error when the octic vanishes identically (to rounding): a continuum of assemblies.
    pub(super) fn check_not_identically_zero(&self) -> Result<()> {
        let pmax = self.poly.iter().fold(0.0f64, |s, v| s.max(v.abs()));
        if pmax <= 1e-13 * self.scale || self.scale == 0.0 {
            return Err(KinError::Degenerate(
                "the eighth-degree univariate vanishes identically: a continuum of assemblies",
            ));
        }
        Ok(())
    }

    /// Legs 2 and 3 as quadratics in x, and the eliminant of γ:
    /// `(B_1C_2 - C_1B_2)² + (A_2C_1 - A_1C_2)² - (A_1B_2 - B_1A_2)²`.
    fn build(w: &ThreeLegSpherical, leg1: &LegOne, m_eff: Rotation3<f64>) -> Self {
        let (e, f) = (&leg1.e, &leg1.f);
        let mut a = [[0.0; 3]; 2];
        let mut bq = [[0.0; 3]; 2];
        let mut c = [[0.0; 3]; 2];
        for (n, i) in [1usize, 2].into_iter().enumerate() {
            let wb = w.base[i];
            let u = [e * e.dot(&wb), wb - e * e.dot(&wb), -e.cross(&wb)];
            let pi = w.platform[i];
            let pp = [f * f.dot(&pi), pi - f * f.dot(&pi), f.cross(&pi)];
            let kk = Matrix3::from_fn(|ai, bi| u[ai].dot(&(m_eff * pp[bi])));
            // (1 + x²)·{1, cos α, sin α} = {1 + x², 1 - x², 2x}
            let basis = |col: usize, konst: f64| -> Quad {
                let (c0, c1, c2) = (kk[(0, col)] - konst, kk[(1, col)], kk[(2, col)]);
                [c0 + c1, 2.0 * c2, c0 - c1]
            };
            a[n] = basis(1, 0.0);
            bq[n] = basis(2, 0.0);
            c[n] = basis(0, leg1.k[i]);
        }
        let pp = sub5(&mul(&bq[0], &c[1]), &mul(&c[0], &bq[1]));
        let qq = sub5(&mul(&a[1], &c[0]), &mul(&a[0], &c[1]));
        let dd = sub5(&mul(&a[0], &bq[1]), &mul(&bq[0], &a[1]));
        let (p2, q2, d2) = (square(&pp), square(&qq), square(&dd));
        let poly: [f64; 9] = core::array::from_fn(|i| p2[i] + q2[i] - d2[i]);
        let scale = p2.iter().chain(q2.iter()).chain(d2.iter()).fold(0.0f64, |s, v| s.max(v.abs()));
        Self { m_eff, a, b: bq, c, poly, scale }
    }

    /// Step 3: the candidate angles γ at the real root `x` (NaN where there is none).
    ///
    /// Legs 2 and 3 together give one γ by Cramer's rule; where their conditions are parallel
    /// (`A_1 B_2 - B_1 A_2 ≈ 0`) leg 2 alone gives two.
    pub(super) fn gammas(&self, x: f64) -> [f64; 2] {
        let ev = |q: &Quad| q[0] + x * (q[1] + x * q[2]);
        let (a1, b1, c1) = (ev(&self.a[0]), ev(&self.b[0]), ev(&self.c[0]));
        let (a2, b2, c2) = (ev(&self.a[1]), ev(&self.b[1]), ev(&self.c[1]));
        let det = a1 * b2 - b1 * a2;
        let mut gammas = [f64::NAN; 2];
        let norm = (a1.abs() + b1.abs()) * (a2.abs() + b2.abs());
        if det.abs() > 1e-9 * norm && norm > 0.0 {
            gammas[0] = (a2 * c1 - a1 * c2).atan2(b1 * c2 - c1 * b2)
                + if det < 0.0 { core::f64::consts::PI } else { 0.0 };
        } else {
            let h = a1.hypot(b1);
            if h > 0.0 {
                let base = b1.atan2(a1);
                let d = (-c1 / h).clamp(-1.0, 1.0).acos();
                gammas = [base + d, base - d];
            }
        }
        gammas
    }
}

fn mul(a: &Quad, b: &Quad) -> [f64; 5] {
    let mut out = [0.0; 5];
    for i in 0..3 {
        for j in 0..3 {
            out[i + j] += a[i] * b[j];
        }
    }
    out
}

fn sub5(a: &[f64; 5], b: &[f64; 5]) -> [f64; 5] {
    core::array::from_fn(|i| a[i] - b[i])
}

fn square(a: &[f64; 5]) -> [f64; 9] {
    let mut out = [0.0; 9];
    for i in 0..5 {
        for j in 0..5 {
            out[i + j] += a[i] * a[j];
        }
    }
    out
}
