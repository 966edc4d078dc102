//! Numerical inverse kinematics of any chain: the end point alone (redundant: the solution
//! nearest a seed, within the limits) and the full pose. (Korayem's geometric closed form is
//! [`crate::korayem::closed_form`].)
//!
//! An unreachable target is an [`ArmError::Unreachable`] that states how far the target lies
//! from the nearest reachable point found, never a wrong answer.

use kin_core::lm::{self, Bounds, LeastSquares, LmParams};
use nalgebra::{Matrix3, SMatrix, SVector, Vector3};

use crate::chain::check_joints;
use crate::chain::{Pose, SerialChain};
use crate::error::{ArmError, MAX_LENGTH_M, Result};
use crate::sampling::halton_joints_unchecked;

/// Settings of the numerical solvers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkParams {
    /// Iteration limit of one solve.
    pub max_iters: usize,
    /// Accept a position when the error is at most this (m).
    pub tol_m: f64,
    /// Accept an orientation when the error is at most this (rad).
    pub tol_rad: f64,
    /// The nearest-to-seed iteration stops when its step is at most this (rad or m).
    pub step_tol: f64,
    /// Largest joint step per iteration (rad or m), a trust region.
    pub max_step: f64,
    /// Extra starts (Halton samples of the joint box) tried before a target is declared
    /// unreachable.
    pub restarts: usize,
}

impl Default for IkParams {
    fn default() -> Self {
        Self { max_iters: 100, tol_m: 1e-12, tol_rad: 1e-12, step_tol: 1e-11, max_step: 0.5, restarts: 24 }
    }
}

impl IkParams {
    /// Checks the settings: 1 to 100 000 iterations, at most 10 000 restarts, tolerances and
    /// step sizes finite and positive (at most 1 m or rad for tolerances, 10 for the step).
    pub fn validate(&self) -> Result<()> {
        use kin_core::input::{count, positive};
        count("IK iterations", self.max_iters, 1, 100_000)?;
        count("IK restarts", self.restarts, 0, 10_000)?;
        positive("IK position tolerance (m)", self.tol_m, 1.0)?;
        positive("IK orientation tolerance (rad)", self.tol_rad, 1.0)?;
        positive("IK step tolerance", self.step_tol, 1.0)?;
        positive("IK largest step", self.max_step, 10.0)?;
        Ok(())
    }
}

/// Checks a target point and a seed: the point within ±[`MAX_LENGTH_M`], the seed a valid
/// configuration ([`crate::chain::MAX_JOINT_VALUE`]).
fn check_point_and_seed(target: &Vector3<f64>, seed: &[f64], params: &IkParams) -> Result<()> {
    kin_core::input::bounded_all("target (m)", target.as_slice(), MAX_LENGTH_M)?;
    check_joints("seed", seed)?;
    params.validate()
}

/// Checks a target pose: translation within ±[`MAX_LENGTH_M`], rotation a rotation matrix
/// (`RᵀR = I` to 1e-6).
pub fn check_pose(target: &Pose) -> Result<()> {
    kin_core::input::bounded_all("target translation (m)", target.translation.as_slice(), MAX_LENGTH_M)?;
    kin_core::input::bounded_all("target rotation", target.rotation.as_slice(), 1.0 + 1e-6)?;
    let defect = (target.rotation.transpose() * target.rotation - Matrix3::identity()).amax();
    kin_core::input::in_range("target rotation |RᵀR - I|", defect, 0.0, 1e-6)?;
    Ok(())
}

/// A position solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PositionSolution<const N: usize> {
    /// The joints (within the limits).
    pub joints: SVector<f64, N>,
    /// Distance from the end point to the target (m).
    pub residual_m: f64,
    /// Iterations used.
    pub iterations: usize,
    /// Whether the nearest-to-seed iteration settled (its step fell below `step_tol`). When it
    /// did not within `max_iters` (it can cycle as joints enter and leave their limits), the
    /// joints still reach the target within `tol_m` but need not be the local minimum of
    /// `|q - seed|`.
    pub settled: bool,
}

/// Distance between two joint vectors (the norm of the difference, rad or m).
pub fn joint_distance<const N: usize>(a: &SVector<f64, N>, b: &SVector<f64, N>) -> f64 {
    (a - b).norm()
}

/// One nearest-to-seed iteration run (see [`solve_position`]); returns the end configuration,
/// the residual and the iterations, and whether it converged.
fn nearest_iterate<const N: usize>(
    chain: &SerialChain<N>,
    target: &Vector3<f64>,
    seed: &SVector<f64, N>,
    start: &SVector<f64, N>,
    params: &IkParams,
) -> (SVector<f64, N>, f64, usize, bool) {
    let (lo, hi) = (chain.lower(), chain.upper());
    let mut q = chain.clamp(start);
    let mut last_step = f64::INFINITY;
    for it in 0..params.max_iters {
        let (p, j) = chain.position_jacobian_unchecked(&q);
        let e = target - p;
        let err = e.norm();
        if err <= params.tol_m && last_step <= params.step_tol {
            return (q, err, it, true);
        }
        let h = seed - q;
        let mut frozen = [false; N];
        let mut dq = SVector::<f64, N>::zeros();
        for _ in 0..=N {
            let mut jf = j;
            let mut hf = h;
            for i in 0..N {
                if frozen[i] {
                    jf.column_mut(i).fill(0.0);
                    hf[i] = 0.0;
                }
            }
            // The smallest deviation from the step to the seed that satisfies the linearised
            // constraint: dq = hf + Jfᵀ (Jf Jfᵀ)⁻¹ (e - Jf hf). Its fixed points are the KKT points
            // of min |q - seed|² subject to p(q) = target.
            let a: Matrix3<f64> = jf * jf.transpose();
            let mu = 1e-14 * a.trace().max(1e-300);
            let y = (a + Matrix3::identity() * mu)
                .cholesky()
                .map_or_else(Vector3::zeros, |c| c.solve(&(e - jf * hf)));
            dq = hf + jf.transpose() * y;
            let mut changed = false;
            for i in 0..N {
                if !frozen[i] && ((q[i] <= lo[i] && dq[i] < 0.0) || (q[i] >= hi[i] && dq[i] > 0.0)) {
                    frozen[i] = true;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        let big = dq.amax();
        if big > params.max_step {
            dq *= params.max_step / big;
        }
        let q_new = chain.clamp(&(q + dq));
        last_step = (q_new - q).amax();
        q = q_new;
    }
    let err = (target - chain.end_position_unchecked(&q)).norm();
    (q, err, params.max_iters, false)
}

/// The residual `p(q) - target` for the bounded least-squares reachability search.
struct PointResidual<'a, const N: usize> {
    chain: &'a SerialChain<N>,
    target: Vector3<f64>,
}

impl<const N: usize> LeastSquares<3, N> for PointResidual<'_, N> {
    fn residual(&self, x: &SVector<f64, N>) -> SVector<f64, 3> {
        self.chain.end_position_unchecked(x) - self.target
    }
    fn jacobian(&self, x: &SVector<f64, N>) -> SMatrix<f64, 3, N> {
        self.chain.position_jacobian_unchecked(x).1
    }
}

/// The starts of the multi-start searches: the seed, the middle of the joint box and Halton
/// samples of it.
fn starts<const N: usize>(
    chain: &SerialChain<N>,
    seed: &SVector<f64, N>,
    restarts: usize,
) -> impl Iterator<Item = SVector<f64, N>> {
    let mid = SVector::from_fn(|i, _| {
        let (lo, hi) = crate::sampling::finite_range(&chain.limits()[i]);
        0.5 * (lo + hi)
    });
    let limits = *chain.limits();
    [chain.clamp(seed), mid]
        .into_iter()
        .chain((0..restarts as u64).map(move |k| halton_joints_unchecked(&limits, 7 * k)))
}

/// The reachable end point nearest `target` that a multi-start bounded Levenberg-Marquardt
/// search finds, with its joints: `(joints, point, distance)`.
pub fn nearest_reachable<const N: usize>(
    chain: &SerialChain<N>,
    target: &Vector3<f64>,
    seed: &SVector<f64, N>,
    params: &IkParams,
) -> Result<(SVector<f64, N>, Vector3<f64>, f64)> {
    check_point_and_seed(target, seed.as_slice(), params)?;
    let bounds = Bounds::new(chain.lower(), chain.upper())?;
    let problem = PointResidual { chain, target: *target };
    let lm_params = LmParams { max_iters: 200, residual_tol: params.tol_m, ..LmParams::default() };
    let mut best: Option<(SVector<f64, N>, f64)> = None;
    for x0 in starts(chain, seed, params.restarts) {
        let rep = lm::solve(&problem, &x0, &bounds, &lm_params)?;
        if best.is_none_or(|(_, d)| rep.residual_norm < d) {
            best = Some((rep.x, rep.residual_norm));
        }
        if rep.residual_norm <= params.tol_m {
            break;
        }
    }
    let (q, d) = best.ok_or(ArmError::InvalidChain { reason: "no start configuration".into() })?;
    Ok((q, chain.end_position_unchecked(&q), d))
}

/// Position-only inverse kinematics of the end point (Korayem's wrist): the configuration
/// within the limits that reaches `target` and lies nearest `seed` (a local minimum of
/// `|q - seed|`, found by iterating the minimum-deviation Gauss-Newton step with an active set
/// for the limits; the fixed points are the first-order optimality points). If the iteration
/// does not settle within `max_iters`, the result still reaches the target but need not be that
/// minimum; [`PositionSolution::settled`] says which.
///
/// If the iteration from the seed fails, a multi-start bounded least-squares search decides
/// whether the target is reachable; if it is, the iteration restarts from the point found (still
/// pulled towards the seed); if not, [`ArmError::Unreachable`] gives the distance.
///
/// ```
/// use serial_arm_dh::{inverse::{solve_position, IkParams}, korayem};
/// let arm = korayem::arm();
/// let seed = korayem::base_position();
/// let target = nalgebra::Vector3::new(0.2, 0.1, 0.4);
/// let sol = solve_position(&arm, &target, &seed, &IkParams::default()).unwrap();
/// assert!((arm.end_pose(&sol.joints).unwrap().translation - target).norm() < 1e-12);
/// assert!(arm.within_limits(&sol.joints));
/// ```
pub fn solve_position<const N: usize>(
    chain: &SerialChain<N>,
    target: &Vector3<f64>,
    seed: &SVector<f64, N>,
    params: &IkParams,
) -> Result<PositionSolution<N>> {
    check_point_and_seed(target, seed.as_slice(), params)?;
    let (q, err, iterations, ok) = nearest_iterate(chain, target, seed, seed, params);
    if ok {
        return Ok(PositionSolution { joints: q, residual_m: err, iterations, settled: true });
    }
    let (start, nearest, distance) = nearest_reachable(chain, target, seed, params)?;
    if distance > params.tol_m {
        return Err(ArmError::Unreachable {
            target: (*target).into(),
            nearest: nearest.into(),
            distance_m: distance,
        });
    }
    let (q, err, more, ok) = nearest_iterate(chain, target, seed, &start, params);
    if ok || err <= params.tol_m {
        Ok(PositionSolution { joints: q, residual_m: err, iterations: iterations + more, settled: ok })
    } else {
        Ok(PositionSolution {
            joints: start,
            residual_m: distance,
            iterations: iterations + more,
            settled: false,
        })
    }
}

/// The orientation error `log(R Rtᵀ)` as a rotation vector (rad).
fn rotation_error(r: &Matrix3<f64>, target: &Matrix3<f64>) -> Vector3<f64> {
    // Through the quaternion: its angle is computed with atan2, so a product that is not quite
    // orthonormal (rounding) never gives NaN, as an arccos of the trace could.
    nalgebra::UnitQuaternion::from_rotation_matrix(&nalgebra::Rotation3::from_matrix_unchecked(
        r * target.transpose(),
    ))
    .scaled_axis()
}

/// The pose residual for full-pose solving: position error (m) and orientation error (rad).
struct PoseResidual<'a, const N: usize> {
    chain: &'a SerialChain<N>,
    target: Pose,
}

impl<const N: usize> LeastSquares<6, N> for PoseResidual<'_, N> {
    fn residual(&self, x: &SVector<f64, N>) -> SVector<f64, 6> {
        let p = self.chain.end_pose_unchecked(x);
        let dp = p.translation - self.target.translation;
        let dr = rotation_error(&p.rotation, &self.target.rotation);
        SVector::<f64, 6>::new(dp.x, dp.y, dp.z, dr.x, dr.y, dr.z)
    }
    /// The geometric Jacobian: exact for the position rows, and for the orientation rows at a
    /// root (where the log map's differential is the identity), which is where it matters.
    fn jacobian(&self, x: &SVector<f64, N>) -> SMatrix<f64, 6, N> {
        self.chain.jacobian_unchecked(x)
    }
}

/// A full-pose solution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoseSolution<const N: usize> {
    /// The joints (within the limits).
    pub joints: SVector<f64, N>,
    /// Position error (m).
    pub pos_err_m: f64,
    /// Orientation error (rad).
    pub ang_err_rad: f64,
}

pub(crate) fn pose_errors<const N: usize>(
    chain: &SerialChain<N>,
    q: &SVector<f64, N>,
    target: &Pose,
) -> (f64, f64) {
    let p = chain.end_pose_unchecked(q);
    ((p.translation - target.translation).norm(), rotation_error(&p.rotation, &target.rotation).norm())
}

/// Full-pose inverse kinematics within the limits, from `seed` (then from the multi-start set):
/// bounded Levenberg-Marquardt on the position and rotation-vector errors.
pub fn solve_pose<const N: usize>(
    chain: &SerialChain<N>,
    target: &Pose,
    seed: &SVector<f64, N>,
    params: &IkParams,
) -> Result<PoseSolution<N>> {
    check_pose(target)?;
    check_joints("seed", seed.as_slice())?;
    params.validate()?;
    let bounds = Bounds::new(chain.lower(), chain.upper())?;
    let problem = PoseResidual { chain, target: *target };
    let lm_params =
        LmParams { max_iters: 200, residual_tol: params.tol_m.min(params.tol_rad), ..LmParams::default() };
    let mut best = (*seed, f64::INFINITY, f64::INFINITY);
    for x0 in starts(chain, seed, params.restarts) {
        let rep = lm::solve(&problem, &x0, &bounds, &lm_params)?;
        let (ep, er) = pose_errors(chain, &rep.x, target);
        if ep + er < best.1 + best.2 {
            best = (rep.x, ep, er);
        }
        if ep <= params.tol_m * 10.0 && er <= params.tol_rad * 10.0 {
            break;
        }
    }
    let (q, ep, er) = best;
    if ep <= params.tol_m * 10.0 && er <= params.tol_rad * 10.0 {
        Ok(PoseSolution { joints: q, pos_err_m: ep, ang_err_rad: er })
    } else {
        Err(ArmError::PoseUnreachable { pos_err_m: ep, ang_err_rad: er })
    }
}

/// `angle + 2πk` inside `limits` if some k allows it (`(value, true)`), else the angle wrapped to
/// (-π, π] (`(value, false)`).
/// The angle must be finite and within ±[`crate::chain::MAX_JOINT_VALUE`].
pub fn wrap_into_range(angle: f64, limits: crate::chain::JointLimits) -> Result<(f64, bool)> {
    use core::f64::consts::TAU;
    check_joints("angle (rad)", &[angle])?;
    let w = kin_core::wrap_to_pi(angle);
    for k in [0.0, 1.0, -1.0, 2.0, -2.0] {
        let v = w + k * TAU;
        if limits.contains(v) {
            return Ok((v, true));
        }
    }
    Ok((w, false))
}

#[cfg(test)]
mod tests {
    use super::*;
    use kin_core::tol;

    #[test]
    fn general_chains_solve_too() {
        let chain = crate::chain::tests::mixed_chain();
        let q = SVector::<f64, 6>::from([0.3, -0.2, 0.1, 0.7, -0.4, 0.2]);
        let pose = chain.end_pose(&q).unwrap();
        let seed = q + SVector::repeat(0.1);
        let sol = solve_pose(&chain, &pose, &seed, &IkParams::default()).unwrap();
        assert!(sol.pos_err_m < tol::ROUND_TRIP && sol.ang_err_rad < tol::ROUND_TRIP);
        let sp = solve_position(&chain, &pose.translation, &seed, &IkParams::default()).unwrap();
        assert!(
            (chain.end_pose(&sp.joints).unwrap().translation - pose.translation).norm() < tol::ROUND_TRIP
        );
    }
}
