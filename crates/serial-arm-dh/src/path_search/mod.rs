//! The joint path of a redundant chain through a list of end-point targets that keeps the
//! largest knot-to-knot joint change smallest ("the smoothest branch"), within the joint limits.
//!
//! A chain of N joints reaching a point (3 coordinates) has, at each target, a set of solutions
//! of dimension N - 3 (the self-motion), possibly in several pieces (the branches). Which
//! solution is taken at each target decides how far the joints travel between targets. The
//! search, [`smoothest_path`], minimises the bottleneck
//!
//! `max over k, i of |q_{k+1,i} - q_{k,i}|` (rad or m),
//!
//! in four stages:
//!
//! 1. **Candidates** ([`candidates`]): at every target, the nearest-to-seed solutions of
//!    [`crate::inverse::solve_position`] from Halton joint samples (alternately uniform and
//!    concentrated on the limits, [`crate::sampling`]), from the caller's seeds, and from every
//!    candidate of the previous target (a forward pass, which carries each branch along by
//!    continuation) and of the next one (a backward pass); solutions closer than
//!    [`PathSearchParams::merge_tol`] in every joint are merged.
//! 2. **Bottleneck path** ([`bottleneck_path`]): the minimax path through the layered graph of
//!    candidates, by dynamic programming: first the smallest achievable largest step `B*`
//!    (exact: `b_k(j) = min_i max(b_{k-1}(i), w_ij)`), then, over the edges with `w_ij <= B*`,
//!    the path of least sum of squared joint steps `Σ |Δq|²` (the tie-break; a lexicographic
//!    (max, sum) recursion would not be exact, as a larger sum can win after a dominating step).
//! 3. **Refinement** (inside [`smoothest_path`]): projected descent on the p-norm
//!    `Σ (Δq_{k,i} / m)^p` (p = 8, 32, 128, a smooth stand-in for the maximum, `m` the current
//!    largest step), each knot moved along its gradient and put back on its target by
//!    [`crate::inverse::solve_position`] seeded at the moved point (a projection onto the
//!    target's solution set within the limits). A step is kept only if it lowers the p-norm;
//!    the best path by its true largest step is kept, so this never makes the DP's answer worse.
//! 4. **Smoothing**: the same projected descent on the squared second differences
//!    `Σ |q_{k+1} - 2 q_k + q_{k-1}|²`, keeping the largest step within 5% of stage 3's (and
//!    never above the DP's). Why: the minimax criterion leaves the knots free up to the
//!    bottleneck, and stage 3 ends on zig-zags that a time law through the knots turns into
//!    large accelerations (on Korayem's path the smoothing divides the peak torques several
//!    times for a few percent more step: compare the headlines of `korayem_fig5_joints` and
//!    `korayem_fig7_torques`); the slack is what gives the smoothing room to move, since at
//!    the strict minimax almost every move lengthens an active step.
//!
//! The answer is a local optimum of a non-convex problem: smaller than any path through the
//! candidates (stage 2 is exact over them) and than the start of stage 3, not proven global.

use nalgebra::{SVector, Vector3};

use crate::chain::SerialChain;
use crate::error::{MAX_LENGTH_M, Result};
use crate::inverse::{IkParams, solve_position};
use crate::sampling::{halton_joints_towards_limits_unchecked, halton_joints_unchecked};

/// Most targets of one search.
pub const MAX_TARGETS: usize = 2_000;
/// Most Halton seeds per target.
pub const MAX_SEEDS: usize = 1_000;
/// Most candidates kept per target (bounds the DP's `K C²` work and its memory).
pub const MAX_CANDIDATES: usize = 1_000;
/// Most iterations of each descent stage.
pub const MAX_REFINE_ITERS: usize = 10_000;

/// Settings of [`smoothest_path`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSearchParams {
    /// Halton joint samples solved from at every target (0 to [`MAX_SEEDS`]).
    pub seeds: usize,
    /// Candidates kept per target, the first found (1 to [`MAX_CANDIDATES`]).
    pub max_candidates: usize,
    /// Candidates within this of each other in every joint are one (rad or m, in (0, 1]).
    pub merge_tol: f64,
    /// Iterations of each descent (the three p-norm stages and the smoothing; 0 to
    /// [`MAX_REFINE_ITERS`]; 0: the DP's path).
    pub refine_iters: usize,
    /// The inverse-kinematics settings of every solve.
    pub ik: IkParams,
}

impl Default for PathSearchParams {
    /// 32 seeds, at most 160 candidates merged at 0.5°, 40 refinement iterations per stage; IK
    /// without restarts (a seed that does not converge is dropped, not searched further).
    fn default() -> Self {
        Self {
            seeds: 32,
            max_candidates: 160,
            merge_tol: 0.5f64.to_radians(),
            refine_iters: 40,
            ik: IkParams { restarts: 0, ..IkParams::default() },
        }
    }
}

impl PathSearchParams {
    /// Checks the counts against their caps, `merge_tol` in (0, 1] and the IK settings.
    pub fn validate(&self) -> Result<()> {
        use kin_core::input::{count, positive};
        count("path-search seeds", self.seeds, 0, MAX_SEEDS)?;
        count("path-search candidates per target", self.max_candidates, 1, MAX_CANDIDATES)?;
        count("path-search refinement iterations", self.refine_iters, 0, MAX_REFINE_ITERS)?;
        positive("path-search merge tolerance (rad or m)", self.merge_tol, 1.0)?;
        self.ik.validate()
    }
}

/// The result of [`smoothest_path`].
#[derive(Debug, Clone, PartialEq)]
pub struct JointPath<const N: usize> {
    /// One configuration per target, each within the limits and reaching its target to the IK
    /// tolerance.
    pub knots: Vec<SVector<f64, N>>,
    /// Its largest knot-to-knot joint change (rad or m).
    pub largest_step: f64,
    /// The smallest largest step the minimax refinement (stage 3) found; [`Self::knots`] is
    /// its smoothed successor, whose largest step is at most 5% more (and never more than the
    /// DP's).
    pub minimax_step: f64,
    /// The largest step of the DP's path through the candidates, before refinement.
    pub dp_largest_step: f64,
    /// Candidates per target.
    pub candidates: Vec<usize>,
}

/// The largest change of one joint between consecutive configurations (0 for fewer than two).
pub fn largest_step<const N: usize>(knots: &[SVector<f64, N>]) -> f64 {
    knots.windows(2).map(|w| (w[1] - w[0]).amax()).fold(0.0, f64::max)
}

/// Checks the targets: 2 to [`MAX_TARGETS`] of them, each within ±[`MAX_LENGTH_M`].
fn check_targets(targets: &[Vector3<f64>]) -> Result<()> {
    kin_core::input::count("path targets", targets.len(), 2, MAX_TARGETS)?;
    for t in targets {
        kin_core::input::bounded_all("path target (m)", t.as_slice(), MAX_LENGTH_M)?;
    }
    Ok(())
}

/// Adds `q` to `layer` unless a member is within `tol` of it in every joint or the layer is full.
fn merge_into<const N: usize>(
    layer: &mut Vec<SVector<f64, N>>,
    q: SVector<f64, N>,
    params: &PathSearchParams,
) {
    if layer.len() < params.max_candidates && layer.iter().all(|c| !((c - q).amax() <= params.merge_tol)) {
        layer.push(q);
    }
}

/// Solves `target` from each seed and merges the solutions within the limits into `layer`.
fn solve_from<const N: usize>(
    chain: &SerialChain<N>,
    target: &Vector3<f64>,
    seeds: &[SVector<f64, N>],
    params: &PathSearchParams,
    layer: &mut Vec<SVector<f64, N>>,
) {
    for seed in seeds {
        if let Ok(sol) = solve_position(chain, target, seed, &params.ik)
            && sol.residual_m <= params.ik.tol_m
            && chain.within_limits(&sol.joints)
        {
            merge_into(layer, sol.joints, params);
        }
    }
}

/// Stage 1: the candidate configurations of every target (see the module docs), in a
/// deterministic order. A target none of whose seeds converges has an empty layer.
pub fn candidates<const N: usize>(
    chain: &SerialChain<N>,
    targets: &[Vector3<f64>],
    extra_seeds: &[SVector<f64, N>],
    params: &PathSearchParams,
) -> Result<Vec<Vec<SVector<f64, N>>>> {
    check_targets(targets)?;
    params.validate()?;
    kin_core::input::count("path-search extra seeds", extra_seeds.len(), 0, MAX_SEEDS)?;
    for s in extra_seeds {
        crate::chain::check_joints("path-search seed", s.as_slice())?;
    }
    let limits = chain.limits();
    let mut seeds: Vec<SVector<f64, N>> = extra_seeds.to_vec();
    seeds.extend((0..params.seeds as u64).map(|k| {
        if k % 2 == 0 {
            halton_joints_unchecked(limits, k / 2)
        } else {
            halton_joints_towards_limits_unchecked(limits, k / 2)
        }
    }));
    let mut layers: Vec<Vec<SVector<f64, N>>> = Vec::with_capacity(targets.len());
    for (k, target) in targets.iter().enumerate() {
        let mut layer = Vec::new();
        if k > 0 {
            let prev = layers[k - 1].clone();
            solve_from(chain, target, &prev, params, &mut layer);
        }
        solve_from(chain, target, &seeds, params, &mut layer);
        layers.push(layer);
    }
    for k in (0..targets.len() - 1).rev() {
        let next = layers[k + 1].clone();
        solve_from(chain, &targets[k], &next, params, &mut layers[k]);
    }
    Ok(layers)
}

/// Stage 2: the minimax path through `layers` (one candidate index per layer) and its largest
/// step, ties broken by the least sum of squared joint steps; `None` if there are no layers, a
/// layer is empty, or a value is not finite or exceeds ±[`crate::chain::MAX_JOINT_VALUE`].
pub fn bottleneck_path<const N: usize>(layers: &[Vec<SVector<f64, N>>]) -> Option<(Vec<usize>, f64)> {
    let valid = |q: &SVector<f64, N>| q.iter().all(|v| v.abs() <= crate::chain::MAX_JOINT_VALUE);
    if layers.is_empty() || layers.iter().any(|l| l.is_empty() || !l.iter().all(valid)) {
        return None;
    }
    let step = |k: usize, i: usize, j: usize| (layers[k + 1][j] - layers[k][i]).amax();
    // Pass 1: the bottleneck value.
    let mut b = vec![0.0f64; layers[0].len()];
    for k in 0..layers.len() - 1 {
        b = (0..layers[k + 1].len())
            .map(|j| (0..b.len()).map(|i| b[i].max(step(k, i, j))).fold(f64::INFINITY, f64::min))
            .collect();
    }
    let bound = b.iter().copied().fold(f64::INFINITY, f64::min);
    // Pass 2: the least sum of squares over the edges within the bound.
    let mut cost = vec![0.0f64; layers[0].len()];
    let mut parent: Vec<Vec<usize>> = Vec::with_capacity(layers.len() - 1);
    for k in 0..layers.len() - 1 {
        let mut next = vec![f64::INFINITY; layers[k + 1].len()];
        let mut from = vec![usize::MAX; layers[k + 1].len()];
        for (j, (nj, fj)) in next.iter_mut().zip(&mut from).enumerate() {
            for (i, &ci) in cost.iter().enumerate() {
                if step(k, i, j) <= bound {
                    let c = ci + (layers[k + 1][j] - layers[k][i]).norm_squared();
                    if c < *nj {
                        (*nj, *fj) = (c, i);
                    }
                }
            }
        }
        cost = next;
        parent.push(from);
    }
    let mut j = (0..cost.len()).fold(0, |best, j| if cost[j] < cost[best] { j } else { best });
    let mut path = vec![j];
    for from in parent.iter().rev() {
        j = from[j];
        path.push(j);
    }
    path.reverse();
    Some((path, bound))
}

/// `Σ (Δq_{k,i} / scale)^p` over all steps and joints (p even).
fn p_norm<const N: usize>(knots: &[SVector<f64, N>], scale: f64, p: i32) -> f64 {
    knots.windows(2).map(|w| ((w[1] - w[0]) / scale).iter().map(|d| d.powi(p)).sum::<f64>()).sum()
}

/// How much the smoothing stage may let the largest step grow, relative to the minimax found
/// (never beyond the DP's).
const SMOOTHING_SLACK: f64 = 0.05;

/// A path and its objective's value and gradient (one vector per knot).
type Scored<const N: usize> = (Vec<SVector<f64, N>>, f64, Vec<SVector<f64, N>>);

/// A path objective: its value and gradient.
type Objective<'a, const N: usize> = &'a dyn Fn(&[SVector<f64, N>]) -> (f64, Vec<SVector<f64, N>>);

/// Projected descent: each knot moved against the gradient (the largest move `alpha`), then put
/// back on its target by the nearest-to-seed IK; a move is kept if `admissible` accepts the new
/// path and the objective decreases (then `alpha` grows by 1.5, else it halves).
fn descend<const N: usize>(
    chain: &SerialChain<N>,
    targets: &[Vector3<f64>],
    start: Scored<N>,
    params: &PathSearchParams,
    objective: Objective<'_, N>,
    admissible: &mut dyn FnMut(&[SVector<f64, N>]) -> bool,
    alpha0: f64,
) -> Vec<SVector<f64, N>> {
    let (mut q, mut value, mut grad) = start;
    let mut alpha = alpha0;
    for _ in 0..params.refine_iters {
        let big = grad.iter().map(|g| g.amax()).fold(0.0, f64::max);
        if !(big > 0.0) || !(alpha > 1e-9 * alpha0) {
            break;
        }
        let moved: Option<Vec<SVector<f64, N>>> = q
            .iter()
            .zip(&grad)
            .zip(targets)
            .map(|((qk, gk), x)| {
                let seed = chain.clamp(&(qk - gk * (alpha / big)));
                solve_position(chain, x, &seed, &params.ik)
                    .ok()
                    .filter(|s| s.residual_m <= params.ik.tol_m && chain.within_limits(&s.joints))
                    .map(|s| s.joints)
            })
            .collect();
        if let Some(m) = moved.filter(|m| admissible(m)) {
            let (v, g) = objective(&m);
            if v < value {
                (q, value, grad) = (m, v, g);
                alpha *= 1.5;
                continue;
            }
        }
        alpha *= 0.5;
    }
    q
}

/// `Σ (Δq_{k,i} / scale)^p` (p even) and its gradient.
fn p_norm_scored<const N: usize>(q: &[SVector<f64, N>], scale: f64, p: i32) -> (f64, Vec<SVector<f64, N>>) {
    let mut grad = vec![SVector::<f64, N>::zeros(); q.len()];
    for k in 0..q.len().saturating_sub(1) {
        let g = ((q[k + 1] - q[k]) / scale).map(|d| f64::from(p) * d.powi(p - 1) / scale);
        grad[k + 1] += g;
        grad[k] -= g;
    }
    (p_norm(q, scale, p), grad)
}

/// `Σ |q_{k+1} - 2 q_k + q_{k-1}|²` (the squared second differences) and its gradient.
fn curvature_scored<const N: usize>(q: &[SVector<f64, N>]) -> (f64, Vec<SVector<f64, N>>) {
    let mut grad = vec![SVector::<f64, N>::zeros(); q.len()];
    let mut value = 0.0;
    for k in 1..q.len().saturating_sub(1) {
        let r = q[k + 1] - q[k] * 2.0 + q[k - 1];
        value += r.norm_squared();
        grad[k - 1] += r * 2.0;
        grad[k] -= r * 4.0;
        grad[k + 1] += r * 2.0;
    }
    (value, grad)
}

/// Stages 3 and 4: the refinement of `knots` (one per target, each reaching it) described in
/// the module docs: the smoothed path (its largest step at most that of `knots`) and the
/// largest step of stage 3's best path.
fn refine<const N: usize>(
    chain: &SerialChain<N>,
    targets: &[Vector3<f64>],
    knots: &[SVector<f64, N>],
    params: &PathSearchParams,
) -> (Vec<SVector<f64, N>>, f64) {
    let mut best = knots.to_vec();
    let mut best_step = largest_step(&best);
    let mut q = best.clone();
    for p in [8, 32, 128] {
        let scale = largest_step(&q);
        if !(scale > 0.0) {
            break;
        }
        let objective = |m: &[SVector<f64, N>]| p_norm_scored(m, scale, p);
        let mut record = |m: &[SVector<f64, N>]| {
            let s = largest_step(m);
            if s < best_step {
                (best, best_step) = (m.to_vec(), s);
            }
            true
        };
        let (v, g) = objective(&q);
        q = descend(chain, targets, (q, v, g), params, &objective, &mut record, 0.25 * scale);
    }
    // Stage 4: less curvature (the accelerations of any time law through the knots) at no
    // larger a largest step.
    let (v, g) = curvature_scored(&best);
    let bound = (best_step * (1.0 + SMOOTHING_SLACK)).min(largest_step(knots));
    let mut within = |m: &[SVector<f64, N>]| largest_step(m) <= bound;
    let alpha = 0.25 * best_step;
    (descend(chain, targets, (best.clone(), v, g), params, &curvature_scored, &mut within, alpha), best_step)
}

/// The joint path through `targets` with the smallest largest knot-to-knot change the three
/// stages of the module docs find, within the chain's limits, every knot reaching its target
/// to `params.ik.tol_m`. `extra_seeds` (for example a rest posture) join the Halton seeds.
///
/// An unreachable target (no seed converges) is an [`crate::ArmError::Unreachable`] from the
/// multi-start search of [`crate::inverse::nearest_reachable`], naming how far it is.
///
/// ```
/// use nalgebra::{SVector, Vector3};
/// use serial_arm_dh::{path_search::{smoothest_path, PathSearchParams}, JointLimits, SerialChain};
/// use kin_core::dh::{DhConvention, DhLink, DhParams, JointKind};
/// // A planar 3-link arm (redundant for a point in its plane), three targets on a line.
/// let link = |a| DhLink { params: DhParams::new(a, 0.0, 0.0, 0.0), joint: JointKind::Revolute,
///     convention: DhConvention::Standard };
/// let lim = JointLimits::new(-2.5, 2.5).unwrap();
/// let arm = SerialChain::new("planar", [link(0.4), link(0.3), link(0.2)], [lim; 3]).unwrap();
/// let targets: Vec<Vector3<f64>> = (0..3).map(|k| Vector3::new(0.5, 0.1 * k as f64, 0.0)).collect();
/// let path = smoothest_path(&arm, &targets, &[], &PathSearchParams::default()).unwrap();
/// for (q, x) in path.knots.iter().zip(&targets) {
///     assert!((arm.end_pose(q).unwrap().translation - x).norm() < 1e-10);
/// }
/// assert!(path.largest_step <= path.dp_largest_step);
/// ```
pub fn smoothest_path<const N: usize>(
    chain: &SerialChain<N>,
    targets: &[Vector3<f64>],
    extra_seeds: &[SVector<f64, N>],
    params: &PathSearchParams,
) -> Result<JointPath<N>> {
    let mut layers = candidates(chain, targets, extra_seeds, params)?;
    for (target, layer) in targets.iter().zip(&mut layers).filter(|(_, l)| l.is_empty()) {
        // No seed converged: the multi-start search decides (and if the target is out of reach,
        // its error says how far).
        let seed = extra_seeds.first().copied().unwrap_or_else(|| chain.clamp(&SVector::zeros()));
        let full = IkParams { restarts: params.ik.restarts.max(24), ..params.ik };
        layer.push(solve_position(chain, target, &seed, &full)?.joints);
    }
    let (path, dp_largest_step) =
        bottleneck_path(&layers).ok_or(crate::ArmError::Overflow { what: "path" })?;
    let dp: Vec<SVector<f64, N>> = path.iter().zip(&layers).map(|(&i, l)| l[i]).collect();
    let (knots, minimax_step) = refine(chain, targets, &dp, params);
    let largest = largest_step(&knots);
    Ok(JointPath {
        knots,
        largest_step: largest,
        minimax_step,
        dp_largest_step,
        candidates: layers.iter().map(Vec::len).collect(),
    })
}

#[cfg(test)]
mod tests;
