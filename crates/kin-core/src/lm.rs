//! A small bounded Levenberg-Marquardt solver for `N <= ~8` unknowns and `M` residuals.
//!
//! Everything lives on the stack (`SVector`, `SMatrix`), so a solve allocates nothing. Bounds
//! are simple boxes handled by projection: each trial step is clamped into the box, and the
//! gradient test uses the projected gradient, so a minimum on a bound is recognised.
//!
//! The step solves `(JᵀJ + λ diag(JᵀJ)) δ = -Jᵀr` (Marquardt's scaling) and λ adapts by
//! Nielsen's gain-ratio rule (Madsen, Nielsen and Tingleff 2004, "Methods for non-linear least
//! squares problems", Alg. 3.16).

use nalgebra::{SMatrix, SVector};

use crate::error::{KinError, Result};
use crate::input::{At, InputError};

/// A nonlinear least-squares problem `min ½ |r(x)|²`, `r: R^N -> R^M`.
pub trait LeastSquares<const M: usize, const N: usize> {
    /// The residual vector at `x`.
    fn residual(&self, x: &SVector<f64, N>) -> SVector<f64, M>;

    /// The Jacobian `∂r/∂x` at `x`; by default central finite differences.
    fn jacobian(&self, x: &SVector<f64, N>) -> SMatrix<f64, M, N> {
        crate::fd::jacobian(|y| self.residual(y), x, 1e-7)
    }
}

/// Lower and upper bounds of the unknowns (use `±f64::INFINITY` for a free unknown). Private
/// fields: built by [`Bounds::new`] (no NaN, `lower <= upper`), so that [`Bounds::project`]
/// never meets crossed bounds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds<const N: usize> {
    lower: SVector<f64, N>,
    upper: SVector<f64, N>,
}

impl<const N: usize> Bounds<N> {
    /// Bounds from two vectors, checked: no NaN and `lower <= upper` everywhere.
    pub fn new(lower: SVector<f64, N>, upper: SVector<f64, N>) -> Result<Self> {
        for i in 0..N {
            if lower[i].is_nan() {
                return Err(InputError::NonFinite {
                    name: "lower bound",
                    index: At(Some(i)),
                    value: lower[i],
                }
                .into());
            }
            if upper[i].is_nan() {
                return Err(InputError::NonFinite {
                    name: "upper bound",
                    index: At(Some(i)),
                    value: upper[i],
                }
                .into());
            }
            if lower[i] > upper[i] {
                return Err(KinError::CrossedBounds { index: i, lower: lower[i], upper: upper[i] });
            }
        }
        Ok(Self { lower, upper })
    }

    /// The lower bounds.
    pub fn lower(&self) -> &SVector<f64, N> {
        &self.lower
    }

    /// The upper bounds.
    pub fn upper(&self) -> &SVector<f64, N> {
        &self.upper
    }

    /// No bounds at all.
    pub fn unbounded() -> Self {
        Self { lower: SVector::repeat(f64::NEG_INFINITY), upper: SVector::repeat(f64::INFINITY) }
    }

    /// `x` clamped into the box.
    #[inline]
    pub fn project(&self, x: &SVector<f64, N>) -> SVector<f64, N> {
        x.zip_zip_map(&self.lower, &self.upper, |v, lo, hi| v.clamp(lo, hi))
    }
}

/// Stopping criteria and the initial damping.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmParams {
    /// Iteration limit.
    pub max_iters: usize,
    /// Stop when `|r| <= residual_tol`.
    pub residual_tol: f64,
    /// Stop when the step is below `step_tol * (|x| + step_tol)`.
    pub step_tol: f64,
    /// Stop when the projected gradient's max norm is below `gradient_tol`.
    pub gradient_tol: f64,
    /// Initial λ relative to `max diag(JᵀJ)`.
    pub initial_damping: f64,
}

impl Default for LmParams {
    fn default() -> Self {
        Self {
            max_iters: 200,
            residual_tol: 1e-12,
            step_tol: 1e-15,
            gradient_tol: 1e-15,
            initial_damping: 1e-3,
        }
    }
}

/// Why the solver stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LmStop {
    /// `|r| <= residual_tol`: converged to a root.
    Residual,
    /// The step became negligible (a minimum, not necessarily a root).
    Step,
    /// The projected gradient vanished (a minimum, not necessarily a root).
    Gradient,
    /// The iteration limit was reached.
    MaxIterations,
    /// The damping grew without bound: no descent direction could be found.
    Stalled,
}

/// The outcome of a solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmReport<const N: usize> {
    /// The final point (inside the bounds).
    pub x: SVector<f64, N>,
    /// `|r(x)|`.
    pub residual_norm: f64,
    /// Iterations taken.
    pub iterations: usize,
    /// Why it stopped.
    pub stop: LmStop,
}

impl<const N: usize> LmReport<N> {
    /// Whether the final residual is at most `tol`: a root was found, whatever stopped the solver.
    pub fn converged(&self, tol: f64) -> bool {
        self.residual_norm <= tol
    }
}

/// Minimises `½ |r(x)|²` from `x0` within `bounds`.
///
/// Returns an error only for bad input (a non-finite start or a residual that is not finite at
/// the start); failure to find a root is reported by [`LmReport::converged`] and [`LmReport::stop`].
///
/// ```
/// use kin_core::lm::{solve, Bounds, LeastSquares, LmParams};
/// use nalgebra::{SMatrix, SVector, Vector2};
/// struct Circle;
/// impl LeastSquares<2, 2> for Circle {
///     fn residual(&self, x: &SVector<f64, 2>) -> SVector<f64, 2> {
///         Vector2::new(x[0] * x[0] + x[1] * x[1] - 1.0, x[0] - x[1])
///     }
/// }
/// let rep = solve(&Circle, &Vector2::new(2.0, 0.5), &Bounds::unbounded(), &LmParams::default()).unwrap();
/// assert!(rep.converged(1e-12));
/// assert!((rep.x[0] - 0.5_f64.sqrt()).abs() < 1e-10);
/// ```
pub fn solve<const M: usize, const N: usize>(
    problem: &impl LeastSquares<M, N>,
    x0: &SVector<f64, N>,
    bounds: &Bounds<N>,
    params: &LmParams,
) -> Result<LmReport<N>> {
    for i in 0..N {
        crate::input::finite_at("initial guess", i, x0[i])?;
    }
    let mut x = bounds.project(x0);
    let mut r = problem.residual(&x);
    let mut cost = r.norm_squared();
    if !cost.is_finite() {
        return Err(KinError::NonFiniteResidual { value: cost });
    }
    let mut j = problem.jacobian(&x);
    let mut jtj = j.transpose() * j;
    let mut g = j.transpose() * r;
    let max_diag = (0..N).map(|i| jtj[(i, i)]).fold(0.0, f64::max);
    let mut lambda = params.initial_damping * max_diag.max(1e-300);
    let mut nu = 2.0;
    let mut stop = LmStop::MaxIterations;
    let mut iterations = 0;

    while iterations < params.max_iters {
        if cost.sqrt() <= params.residual_tol {
            stop = LmStop::Residual;
            break;
        }
        // Projected gradient: components pushing out of an active bound do not count.
        let pg = bounds.project(&(x - g)) - x;
        if pg.amax() <= params.gradient_tol {
            stop = LmStop::Gradient;
            break;
        }
        iterations += 1;
        let mut a = jtj;
        for i in 0..N {
            a[(i, i)] += lambda * jtj[(i, i)].max(1e-12 * max_diag.max(1e-300));
        }
        let Some(chol) = a.cholesky() else {
            lambda *= nu;
            nu *= 2.0;
            if !lambda.is_finite() || lambda > 1e300 {
                stop = LmStop::Stalled;
                break;
            }
            continue;
        };
        let delta = chol.solve(&(-g));
        let x_new = bounds.project(&(x + delta));
        let step = x_new - x;
        if step.norm() <= params.step_tol * (x.norm() + params.step_tol) {
            stop = LmStop::Step;
            break;
        }
        let r_new = problem.residual(&x_new);
        let cost_new = r_new.norm_squared();
        // Predicted reduction of the linear model along the projected step.
        let predicted = cost - (r + j * step).norm_squared();
        let rho = if predicted > 0.0 { (cost - cost_new) / predicted } else { -1.0 };
        if cost_new.is_finite() && rho > 0.0 {
            x = x_new;
            r = r_new;
            cost = cost_new;
            j = problem.jacobian(&x);
            jtj = j.transpose() * j;
            g = j.transpose() * r;
            lambda *= (1.0_f64 / 3.0).max(1.0 - (2.0 * rho - 1.0).powi(3));
            nu = 2.0;
        } else {
            lambda *= nu;
            nu *= 2.0;
            if !lambda.is_finite() || lambda > 1e300 {
                stop = LmStop::Stalled;
                break;
            }
        }
    }
    if stop == LmStop::MaxIterations && cost.sqrt() <= params.residual_tol {
        stop = LmStop::Residual;
    }
    Ok(LmReport { x, residual_norm: cost.sqrt(), iterations, stop })
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector2, Vector3};

    /// Rosenbrock as residuals (10 (y - x²), 1 - x): root at (1, 1).
    struct Rosenbrock;
    impl LeastSquares<2, 2> for Rosenbrock {
        fn residual(&self, x: &SVector<f64, 2>) -> SVector<f64, 2> {
            Vector2::new(10.0 * (x[1] - x[0] * x[0]), 1.0 - x[0])
        }
        fn jacobian(&self, x: &SVector<f64, 2>) -> SMatrix<f64, 2, 2> {
            SMatrix::<f64, 2, 2>::new(-20.0 * x[0], 10.0, -1.0, 0.0)
        }
    }

    /// x² + 1 = 0 has no real root: the minimum |r| = 1 at x = 0.
    struct NoRoot;
    impl LeastSquares<1, 1> for NoRoot {
        fn residual(&self, x: &SVector<f64, 1>) -> SVector<f64, 1> {
            SVector::<f64, 1>::new(x[0] * x[0] + 1.0)
        }
    }

    /// Distance to the point (2, 2, 2), bounded to the unit box: the minimum is the corner.
    struct ToPoint;
    impl LeastSquares<3, 3> for ToPoint {
        fn residual(&self, x: &SVector<f64, 3>) -> SVector<f64, 3> {
            x - Vector3::new(2.0, 2.0, 2.0)
        }
    }

    #[test]
    fn converges_on_rosenbrock() {
        let rep =
            solve(&Rosenbrock, &Vector2::new(-1.2, 1.0), &Bounds::unbounded(), &LmParams::default()).unwrap();
        assert!(rep.converged(1e-12), "{rep:?}");
        assert_eq!(rep.stop, LmStop::Residual);
        assert!((rep.x - Vector2::new(1.0, 1.0)).norm() < 1e-10);
    }

    #[test]
    fn reports_failure_on_an_unsolvable_problem() {
        let rep =
            solve(&NoRoot, &SVector::<f64, 1>::new(3.0), &Bounds::unbounded(), &LmParams::default()).unwrap();
        assert!(!rep.converged(1e-6));
        assert!(matches!(rep.stop, LmStop::Gradient | LmStop::Step | LmStop::Stalled), "{rep:?}");
        assert!((rep.residual_norm - 1.0).abs() < 1e-6);
    }

    #[test]
    fn respects_bounds() {
        let b = Bounds::new(Vector3::repeat(-1.0), Vector3::repeat(1.0)).unwrap();
        let rep = solve(&ToPoint, &Vector3::zeros(), &b, &LmParams::default()).unwrap();
        assert!((rep.x - Vector3::repeat(1.0)).norm() < 1e-12, "{rep:?}");
        assert!(!rep.converged(1e-3));
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(Bounds::new(Vector2::new(0.0, 1.0), Vector2::new(1.0, 0.0)).is_err());
        assert!(Bounds::new(Vector2::new(f64::NAN, 0.0), Vector2::new(1.0, 1.0)).is_err());
        assert!(
            solve(&Rosenbrock, &Vector2::new(f64::NAN, 1.0), &Bounds::unbounded(), &LmParams::default())
                .is_err()
        );
    }
}
