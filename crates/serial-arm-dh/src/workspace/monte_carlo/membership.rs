//! Whether a point is reachable: a bounded Gauss-Newton search for a configuration within the
//! joint limits whose end point is the point, that can converge with joints resting on their
//! limits, and that gives up early when its residual stalls above the tolerance.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::chain::SerialChain;

/// Iteration limit of one search (the starts are near the point: a reachable point takes a few).
pub const MAX_ITERS: usize = 60;

/// An accepted step that keeps more than this share of the residual is slow.
const SLOW_RATIO: f64 = 0.8;

/// The search gives up after this many slow or failed steps in a row (the residual is settling
/// on the distance to the workspace: the point is outside, or this start's branch cannot reach
/// it). Two: a third start costs less than a third slow step on every outside point, and the
/// survey measures what a start misses ([`super::MembershipSurvey::missed_fraction`]).
const SLOW_STEPS: usize = 2;

/// Largest joint step (rad or m) per iteration, a trust region.
const MAX_STEP: f64 = 0.5;

/// The minimum-norm step of the joints not held by a limit: `dq_F = J_Fᵀ (J_F J_Fᵀ + μ I)⁻¹ e`,
/// `dq = 0` on the held joints. A joint is held when it sits on a limit and the step would push
/// it through; the set grows until no free joint does (at most N rounds), so the iteration can
/// converge with joints resting on their limits (the projected step alone would be cut by the
/// clamp every time and stall).
#[inline]
fn active_set_step<const N: usize>(
    j: &SMatrix<f64, 3, N>,
    e: &Vector3<f64>,
    q: &SVector<f64, N>,
    (lo, hi): (&SVector<f64, N>, &SVector<f64, N>),
    damping: f64,
) -> SVector<f64, N> {
    let mut held = [false; N];
    let mut dq = SVector::<f64, N>::zeros();
    let mut jf = *j;
    let mut a: Matrix3<f64> = jf * jf.transpose();
    for _ in 0..=N {
        let mu = (damping + 1e-12) * (a.trace() / 3.0).max(1e-300);
        let y = (a + Matrix3::identity() * mu).cholesky().map_or_else(Vector3::zeros, |c| c.solve(e));
        dq = jf.transpose() * y;
        let mut changed = false;
        for i in 0..N {
            if !held[i] && ((q[i] <= lo[i] && dq[i] < 0.0) || (q[i] >= hi[i] && dq[i] > 0.0)) {
                held[i] = true;
                changed = true;
                // Drop the column: J_F J_Fᵀ loses its outer product.
                let c = jf.column(i).into_owned();
                a -= c * c.transpose();
                jf.column_mut(i).fill(0.0);
            }
        }
        if !changed {
            break;
        }
    }
    dq
}

/// A configuration within the limits whose end point lies within `tol_m` of `x`, searched from
/// `start` (clamped into the limits), or `None` if this start does not find one.
///
/// Gauss-Newton with the minimum-norm active-set step ([`active_set_step`]), a trust region of
/// [`MAX_STEP`] and Levenberg damping (relative to the Jacobian's scale) raised tenfold on a
/// failed step and lowered tenfold on a good one. Gives up after [`MAX_ITERS`] iterations or
/// after [`SLOW_STEPS`] steps in a row that failed or kept more than 80% of the residual. A
/// `Some` is certified: its residual was evaluated by the forward kinematics. A `None` is not a
/// proof that `x` is unreachable.
pub(crate) fn reach<const N: usize>(
    chain: &SerialChain<N>,
    x: &Vector3<f64>,
    start: &SVector<f64, N>,
    tol_m: f64,
) -> Option<SVector<f64, N>> {
    reach_box(chain, (x, x), start, tol_m)
}

/// [`reach`] for a box target `[lo, hi]` (corners, `lo <= hi`): a configuration whose end point
/// lies within `tol_m` of the box. The residual is the end point's offset to its projection on
/// the box (the gradient of half the squared distance to a convex set), so a point target is the
/// box `[x, x]` (the projection is then `x`, bit for bit: [`reach`] is this).
pub(crate) fn reach_box<const N: usize>(
    chain: &SerialChain<N>,
    (b_lo, b_hi): (&Vector3<f64>, &Vector3<f64>),
    start: &SVector<f64, N>,
    tol_m: f64,
) -> Option<SVector<f64, N>> {
    let (lo, hi) = (chain.lower(), chain.upper());
    let offset = |p: Vector3<f64>| p.sup(b_lo).inf(b_hi) - p;
    let mut q = chain.clamp(start);
    let (p, mut j) = chain.position_jacobian_unchecked(&q);
    let mut e = offset(p);
    let mut r = e.norm();
    let mut damping = 0.0;
    let mut slow = 0;
    for _ in 0..MAX_ITERS {
        if r <= tol_m {
            return Some(q);
        }
        let mut dq = active_set_step(&j, &e, &q, (&lo, &hi), damping);
        let big = dq.amax();
        if big > MAX_STEP {
            dq *= MAX_STEP / big;
        }
        let q_new = chain.clamp(&(q + dq));
        let (p_new, j_new) = chain.position_jacobian_unchecked(&q_new);
        let e_new = offset(p_new);
        let r_new = e_new.norm();
        if r_new < r {
            slow = if r_new > SLOW_RATIO * r { slow + 1 } else { 0 };
            (q, j, e, r) = (q_new, j_new, e_new, r_new);
            damping *= 0.1;
            if slow >= SLOW_STEPS && !(r <= tol_m) {
                return None;
            }
        } else {
            damping = if damping < 1e-6 { 1e-4 } else { damping * 10.0 };
            slow += 1;
            if slow >= SLOW_STEPS {
                return None;
            }
        }
    }
    (r <= tol_m).then_some(q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chain::JointLimits;
    use crate::sampling::halton_joints_towards_limits_unchecked;
    use kin_core::lm::{self, Bounds, LeastSquares, LmParams};

    struct Point<'a>(&'a SerialChain<6>, Vector3<f64>);
    impl LeastSquares<3, 6> for Point<'_> {
        fn residual(&self, x: &SVector<f64, 6>) -> Vector3<f64> {
            self.0.end_position_unchecked(x) - self.1
        }
        fn jacobian(&self, x: &SVector<f64, 6>) -> SMatrix<f64, 3, 6> {
            self.0.position_jacobian_unchecked(x).1
        }
    }

    /// Targets reached by configurations with two or more joints on a limit, from starts 30% of
    /// the way towards the middle of the box: the active-set search must walk back onto the
    /// limits (or find another configuration), and it must do at least as well as kin-core's
    /// projected LM from the same starts (which clamps each step and so crawls along a bound).
    #[test]
    fn the_search_reaches_points_that_need_joints_on_their_limits() {
        let limits = [JointLimits::new(-1.0, 1.5).unwrap(); 6];
        let chain = crate::chain::tests::mixed_chain().with_limits(limits).unwrap();
        let (lo, hi) = (chain.lower(), chain.upper());
        let bounds = Bounds::new(lo, hi).unwrap();
        let mid = (lo + hi) * 0.5;
        let (mut ours, mut projected, mut n) = (0, 0, 0);
        for k in 0..400u64 {
            let target_q = halton_joints_towards_limits_unchecked(&limits, k);
            if (0..6).filter(|&i| target_q[i] == lo[i] || target_q[i] == hi[i]).count() < 2 {
                continue;
            }
            n += 1;
            let x = chain.end_position_unchecked(&target_q);
            let start = target_q + (mid - target_q) * 0.3;
            if let Some(q) = reach(&chain, &x, &start, 1e-9) {
                assert!(chain.within_limits(&q) && (chain.end_position_unchecked(&q) - x).norm() <= 1e-9);
                ours += 1;
            }
            let params = LmParams { residual_tol: 1e-9, ..LmParams::default() };
            if lm::solve(&Point(&chain, x), &start, &bounds, &params).unwrap().converged(1e-9) {
                projected += 1;
            }
        }
        assert!(n > 100 && 100 * ours >= 95 * n && ours >= projected, "{n}: {ours} against {projected}");
    }

    #[test]
    fn an_unreachable_point_gives_up_early() {
        let chain = crate::chain::tests::mixed_chain();
        let far = Vector3::new(5.0, 0.0, 0.0);
        assert!(reach(&chain, &far, &SVector::zeros(), 1e-9).is_none());
    }
}
