//! All complex roots of a real polynomial, by the Aberth-Ehrlich simultaneous iteration.
//!
//! Aberth (1973) and Ehrlich (1967): every root estimate `z_k` moves by
//! `w / (1 - w Σ_{j≠k} 1/(z_k - z_j))` with `w = p(z_k) / p'(z_k)`, which converges cubically to
//! simple roots from any start off the real axis and keeps the estimates apart. Fixed-size
//! storage: no allocation, degree up to [`MAX_DEGREE`].

use nalgebra::Complex;

use crate::error::{KinError, Result};
use crate::input::InputError;

/// The largest degree [`roots`] accepts.
pub const MAX_DEGREE: usize = 16;

/// The roots of a polynomial, in a fixed-size buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Roots {
    roots: [Complex<f64>; MAX_DEGREE],
    len: usize,
    /// Iterations the simultaneous iteration took.
    pub iterations: usize,
}

impl Roots {
    /// The roots, sorted by real part then imaginary part.
    pub fn as_slice(&self) -> &[Complex<f64>] {
        &self.roots[..self.len]
    }

    /// The number of roots (the degree after trimming zero leading coefficients).
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether there are none (a constant polynomial).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// `1 / z`, or a huge finite value for `z = 0` (coincident estimates separate on the next sweep).
#[inline]
fn recip(z: Complex<f64>) -> Complex<f64> {
    let n = z.norm_sqr();
    if n > 0.0 {
        let inv = 1.0 / n;
        Complex::new(z.re * inv, -z.im * inv)
    } else {
        Complex::new(1e300, 0.0)
    }
}

/// Evaluates `p(z) = Σ c_k z^k` (coefficients lowest first) and `p'(z)` by Horner's rule.
#[inline]
pub fn eval_with_derivative(coeffs: &[f64], z: Complex<f64>) -> (Complex<f64>, Complex<f64>) {
    let mut p = Complex::new(0.0, 0.0);
    let mut dp = Complex::new(0.0, 0.0);
    for &c in coeffs.iter().rev() {
        dp = dp * z + p;
        p = p * z + c;
    }
    (p, dp)
}

/// Evaluates a real polynomial (coefficients lowest first) at a real `x`.
#[inline]
pub fn eval_real(coeffs: &[f64], x: f64) -> f64 {
    coeffs.iter().rev().fold(0.0, |acc, &c| acc * x + c)
}

/// All complex roots of `Σ c_k x^k` (coefficients lowest first).
///
/// Leading coefficients that are exactly zero are dropped (the degree falls). Errors: a
/// non-finite coefficient, a polynomial identically zero, or a degree above [`MAX_DEGREE`].
///
/// ```
/// // (x - 1)(x - 2)(x^2 + 1) = x^4 - 3x^3 + 3x^2 - 3x + 2
/// let r = kin_core::poly::roots(&[2.0, -3.0, 3.0, -3.0, 1.0]).unwrap();
/// let s = r.as_slice();
/// assert_eq!(s.len(), 4);
/// assert!((s[0].re - 0.0).abs() < 1e-12 && (s[0].im + 1.0).abs() < 1e-12);
/// assert!((s[2].re - 1.0).abs() < 1e-12 && (s[3].re - 2.0).abs() < 1e-12);
/// ```
pub fn roots(coeffs: &[f64]) -> Result<Roots> {
    crate::input::finite_all("polynomial coefficient", coeffs)?;
    let mut n = coeffs.len();
    while n > 0 && coeffs[n - 1] == 0.0 {
        n -= 1;
    }
    if n == 0 {
        return Err(KinError::Degenerate("the polynomial is identically zero"));
    }
    let degree = n - 1;
    if degree > MAX_DEGREE {
        return Err(InputError::InvalidCount {
            name: "polynomial degree",
            value: degree,
            min: 0,
            max: MAX_DEGREE,
        }
        .into());
    }
    let c = &coeffs[..n];
    let mut out = Roots { roots: [Complex::new(0.0, 0.0); MAX_DEGREE], len: degree, iterations: 0 };
    if degree == 0 {
        return Ok(out);
    }
    // Start on a circle of the roots' geometric-mean modulus, off the real axis.
    let lead = c[degree].abs();
    let r0 = if c[0] != 0.0 { (c[0].abs() / lead).powf(1.0 / degree as f64) } else { 1.0 };
    let r0 = if r0.is_finite() && r0 > 0.0 { r0 } else { 1.0 };
    let z = &mut out.roots[..degree];
    for (k, zk) in z.iter_mut().enumerate() {
        let t = core::f64::consts::TAU * k as f64 / degree as f64 + 0.4;
        *zk = Complex::from_polar(r0, t);
    }
    // Aberth-Ehrlich in total-step (Jacobi) form: the pairwise reciprocals 1/(z_k - z_j) are
    // computed once per sweep and used with both signs; converged roots are frozen.
    let mut done = [false; MAX_DEGREE];
    let mut iterations = 0;
    for _ in 0..500 {
        iterations += 1;
        let mut sums = [Complex::new(0.0, 0.0); MAX_DEGREE];
        for k in 0..degree {
            for j in k + 1..degree {
                let inv = recip(z[k] - z[j]);
                sums[k] += inv;
                sums[j] -= inv;
            }
        }
        let mut moved = false;
        for k in 0..degree {
            if done[k] {
                continue;
            }
            let (p, dp) = eval_with_derivative(c, z[k]);
            if p.norm_sqr() == 0.0 {
                done[k] = true;
                continue;
            }
            let w = p * recip(dp);
            let mut step = w * recip(Complex::new(1.0, 0.0) - w * sums[k]);
            if !(step.re.is_finite() && step.im.is_finite()) {
                step = w;
            }
            if step.re.is_finite() && step.im.is_finite() {
                z[k] -= step;
                if step.norm_sqr() > (4.0 * f64::EPSILON * (1.0 + z[k].norm())).powi(2) {
                    moved = true;
                } else {
                    done[k] = true;
                }
            }
        }
        if !moved {
            break;
        }
    }
    out.iterations = iterations;
    // Polish with Newton steps (harmless at simple roots, bounded at clusters).
    for zk in z.iter_mut() {
        for _ in 0..2 {
            let (p, dp) = eval_with_derivative(c, *zk);
            if dp.norm() > 0.0 {
                let step = p / dp;
                if step.re.is_finite() && step.im.is_finite() && step.norm() < 1e-6 * (1.0 + zk.norm()) {
                    *zk -= step;
                }
            }
        }
    }
    z.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Coefficients (lowest first) of Π (x - r_k).
    fn from_roots(r: &[f64]) -> Vec<f64> {
        let mut c = vec![1.0];
        for &rk in r {
            let mut n = vec![0.0; c.len() + 1];
            for (i, &ci) in c.iter().enumerate() {
                n[i + 1] += ci;
                n[i] -= rk * ci;
            }
            c = n;
        }
        c
    }

    #[test]
    fn eighth_degree_with_known_roots() {
        let r = [-2.5, -1.0, -0.3, 0.1, 0.7, 1.4, 2.2, 3.9];
        let got = roots(&from_roots(&r)).unwrap();
        for (g, e) in got.as_slice().iter().zip(r) {
            assert!((g.re - e).abs() < 1e-10 && g.im.abs() < 1e-10, "{g} vs {e}");
        }
    }

    #[test]
    fn degree_drop_and_errors() {
        assert_eq!(roots(&[1.0, 1.0, 0.0, 0.0]).unwrap().len(), 1);
        assert!(roots(&[0.0, 0.0]).is_err());
        assert!(roots(&[1.0, f64::NAN]).is_err());
        assert!(roots(&[1.0; 20]).is_err());
        assert!(roots(&[3.0]).unwrap().is_empty());
    }

    proptest! {
        #[test]
        fn residuals_are_small(c in proptest::collection::vec(-10.0..10.0f64, 2..10)) {
            prop_assume!(c.last().is_some_and(|l| l.abs() > 1e-3));
            let r = roots(&c).unwrap();
            let scale: f64 = c.iter().map(|x| x.abs()).sum();
            for z in r.as_slice() {
                let (p, _) = eval_with_derivative(&c, *z);
                let m = z.norm().max(1.0).powi(c.len() as i32 - 1);
                prop_assert!(p.norm() <= 1e-9 * scale * m, "root {} of {:?}: |p| = {}", z, c, p.norm());
            }
        }
    }
}
