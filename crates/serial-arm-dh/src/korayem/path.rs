//! Korayem's wheelchair-propulsion simulation (Sec. "Simulation", Fig. 5): the wrist follows 14
//! points on a 75° arc (from -15° to 60°) of the hand rim, a circle of diameter 0.50 m centred
//! at (0.14, -0.04, 0.45) m in the base frame; the joint displacements come from the inverse
//! kinematics and are continuous from point to point. [`JointTrajectory`] follows one IK branch
//! by continuation from a seed; the figures take the smoothest branch instead
//! ([`super::branch`]) and show this one beside it.
//!
//! **Reading of the arc** (the paper says only "according to the vertical axis on the ring"; the
//! evidence is in the errata): the rim lies in the wheel's plane, the sagittal y-z plane through
//! the centre; the angle is measured at the centre from the vertical, zero at the top of the rim,
//! positive forwards (+y, anterior, the direction of the push). The top of the rim is towards the
//! shoulder, which in the arm's frame is -z: the arm hangs along +z in the base position and the
//! rim's centre is at z = +0.45 m. With +z as "up" (the text's "z cranial") the whole arc lies
//! 0.71 m or more from the shoulder, beyond the arm's 0.61 m reach.
//!
//! **For the dynamics** ([`JointTrajectory`]): the arc is traversed with a quintic
//! (minimum-jerk) time law `s(τ) = 10τ³ - 15τ⁴ + 6τ⁵`, `τ = t / T` ([`time_law`]: an assumption,
//! the paper gives no time law), so that joint velocities and accelerations start and end at
//! zero. Positions are the nearest-to-previous inverse
//! kinematics (sub-stepped); velocities and accelerations are the resolved rates of that
//! redundant solution, `q' = J⁺ x'` and its derivative (the limit of "nearest to the previous
//! solution" as the step shrinks), times the time law. Call [`JointTrajectory::korayem`] (the
//! paper's arm and path) or [`JointTrajectory::new`], then [`JointTrajectory::state`]`(t)` or
//! [`JointTrajectory::states`]`(n)` for `(t, q, q̇, q̈)`.

use nalgebra::{Matrix3, SMatrix, SVector, Vector3};
use serde::{Deserialize, Serialize};

use super::model as korayem;
use crate::chain::SerialChain;
use crate::dynamics::JointState;
use crate::error::Result;
use crate::inverse::{IkParams, solve_position};

/// The hand-rim arc.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PropulsionPath {
    /// Centre of the rim (m).
    pub centre_m: [f64; 3],
    /// Rim diameter (m).
    pub diameter_m: f64,
    /// First angle (deg), from the vertical.
    pub start_deg: f64,
    /// Last angle (deg).
    pub end_deg: f64,
    /// Number of points, ends included.
    pub points: usize,
    /// Unit direction of angle zero from the centre (the top of the rim).
    pub up: [f64; 3],
    /// Unit direction of +90° (forwards).
    pub forward: [f64; 3],
    /// Duration of the push for the time law (s).
    pub duration_s: f64,
}

impl Default for PropulsionPath {
    /// The paper's path; the plane, the angle origin and the 0.5 s push duration are this
    /// crate's reading (see the module docs).
    fn default() -> Self {
        Self {
            centre_m: [0.14, -0.04, 0.45],
            diameter_m: 0.50,
            start_deg: -15.0,
            end_deg: 60.0,
            points: 14,
            up: [0.0, 0.0, -1.0],
            forward: [0.0, 1.0, 0.0],
            duration_s: 0.5,
        }
    }
}

impl PropulsionPath {
    /// Checks: centre within ±100 m, diameter in [1e-3, 100] m, angles within ±720° with a span
    /// of at least 1e-3°, duration in [1e-3, 1e3] s, 2 to [`MAX_PATH_POINTS`] points, `up` and
    /// `forward` orthonormal.
    pub fn validate(&self) -> Result<()> {
        use kin_core::input::{bounded_all, in_range};
        bounded_all("rim centre (m)", &self.centre_m, 100.0)?;
        in_range("rim diameter (m)", self.diameter_m, 1e-3, 100.0)?;
        in_range("first rim angle (deg)", self.start_deg, -720.0, 720.0)?;
        in_range("last rim angle (deg)", self.end_deg, -720.0, 720.0)?;
        in_range("rim arc span |end - start| (deg)", (self.end_deg - self.start_deg).abs(), 1e-3, 1440.0)?;
        in_range("push duration (s)", self.duration_s, 1e-3, 1e3)?;
        kin_core::input::count("path points", self.points, 2, MAX_PATH_POINTS)?;
        bounded_all("rim up direction", &self.up, 2.0)?;
        bounded_all("rim forward direction", &self.forward, 2.0)?;
        let (u, f) = (Vector3::from(self.up), Vector3::from(self.forward));
        for (name, v) in
            [("|up| - 1", u.norm() - 1.0), ("|forward| - 1", f.norm() - 1.0), ("up · forward", u.dot(&f))]
        {
            in_range(name, v, -1e-9, 1e-9)?;
        }
        Ok(())
    }

    /// The angle (rad) at arc parameter `s ∈ [0, 1]`.
    pub fn angle(&self, s: f64) -> f64 {
        (self.start_deg + s * (self.end_deg - self.start_deg)).to_radians()
    }

    /// The point at arc parameter `s` and its first two derivatives in `s`.
    pub fn point(&self, s: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
        let r = 0.5 * self.diameter_m;
        let span = (self.end_deg - self.start_deg).to_radians();
        let (sp, cp) = self.angle(s).sin_cos();
        let (u, f, c) = (Vector3::from(self.up), Vector3::from(self.forward), Vector3::from(self.centre_m));
        let radial = u * cp + f * sp;
        let tangent = f * cp - u * sp;
        (c + radial * r, tangent * (r * span), -radial * (r * span * span))
    }

    /// Arc parameter of point `k` of the `points` digitised ones.
    pub fn point_parameter(&self, k: usize) -> f64 {
        k as f64 / (self.points - 1) as f64
    }
}

/// The time law of the push: `(s, ṡ, s̈)` at time `t` of a push of `duration` (clamped to the
/// push), the quintic rest-to-rest polynomial `s(τ) = 10τ³ - 15τ⁴ + 6τ⁵`, `τ = t / T`: the
/// minimum-jerk profile (Flash and Hogan, 1985), which starts and ends with zero velocity and
/// acceleration, applied to the arc parameter, so the wrist's speed along the arc follows it.
///
/// **Not the paper's.** Korayem gives no time law and no duration: the text says only that the
/// inputs are "time functions θ_i(t)" and that the velocities and accelerations were computed
/// from them, and Fig. 7 plots the hand forces "against time" (its axis is not in the text).
/// The law and [`PropulsionPath::duration_s`] (0.5 s by default) are this crate's
/// assumptions; the figure `korayem_time_law` shows how the peak torques depend on the duration
/// (the inertial part scales as `1/T²`, the gravity and rim-force parts not at all).
pub fn time_law(t: f64, duration: f64) -> (f64, f64, f64) {
    let tau = (t / duration).clamp(0.0, 1.0);
    let (t2, t3) = (tau * tau, tau * tau * tau);
    let s = t3 * (10.0 - 15.0 * tau + 6.0 * t2);
    let sd = 30.0 * t2 * (1.0 - tau) * (1.0 - tau) / duration;
    let sdd = 60.0 * tau * (1.0 - 3.0 * tau + 2.0 * t2) / (duration * duration);
    (s, sd, sdd)
}

/// Most digitised points a path may have (each is solved by 16 sub-stepped inverse kinematics).
pub const MAX_PATH_POINTS: usize = 10_000;

/// The arm's state at one instant of the push: time, arc parameter, joint positions and rates
/// ([`JointState`], rad and rad/s) and accelerations (rad/s²).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSample<const N: usize> {
    /// Time (s).
    pub t: f64,
    /// Arc parameter.
    pub s: f64,
    /// Joint positions and velocities.
    pub joints: JointState<N>,
    /// Joint accelerations (rad/s²).
    pub qdd: SVector<f64, N>,
}

/// The joint trajectory of the wrist along the path: the dynamics' input.
#[derive(Debug, Clone)]
pub struct JointTrajectory<const N: usize> {
    chain: SerialChain<N>,
    path: PropulsionPath,
    /// Solutions at `substeps * (points - 1) + 1` equally spaced arc parameters.
    fine: Vec<SVector<f64, N>>,
}

impl JointTrajectory<6> {
    /// The paper's arm and path, from the base position of Table 2.
    pub fn korayem() -> Result<Self> {
        JointTrajectory::new(&korayem::arm(), &PropulsionPath::default(), &korayem::base_position())
    }
}

/// Sub-steps of the continuation between consecutive digitised points.
const SUBSTEPS: usize = 16;

impl<const N: usize> JointTrajectory<N> {
    /// Solves the path by continuation from `seed` (the first point's solution is the one
    /// nearest the seed; each next one, nearest the previous). An unreachable point is an
    /// [`crate::ArmError::Unreachable`] naming its distance from the workspace.
    pub fn new(chain: &SerialChain<N>, path: &PropulsionPath, seed: &SVector<f64, N>) -> Result<Self> {
        path.validate()?;
        let n = SUBSTEPS * (path.points - 1) + 1;
        let params = IkParams::default();
        let mut fine = Vec::with_capacity(n);
        let mut prev = *seed;
        for k in 0..n {
            let s = k as f64 / (n - 1) as f64;
            let sol = solve_position(chain, &path.point(s).0, &prev, &params)?;
            prev = sol.joints;
            fine.push(prev);
        }
        Ok(Self { chain: chain.clone(), path: *path, fine })
    }

    /// The path.
    pub fn path(&self) -> &PropulsionPath {
        &self.path
    }

    /// The joints at the `points` digitised path points (Fig. 5).
    pub fn digitised(&self) -> Vec<SVector<f64, N>> {
        (0..self.path.points).map(|k| self.fine[k * SUBSTEPS]).collect()
    }

    /// The continuation's solutions at all sub-steps.
    pub fn fine(&self) -> &[SVector<f64, N>] {
        &self.fine
    }

    /// The position Jacobian with the joints that sit on a limit frozen (their columns zeroed),
    /// as the inverse kinematics' active set does.
    fn free_jacobian(&self, q: &SVector<f64, N>) -> SMatrix<f64, 3, N> {
        let (_, mut j) = self.chain.position_jacobian_unchecked(q);
        for (i, l) in self.chain.limits().iter().enumerate() {
            if q[i] <= l.lower + 1e-9 || q[i] >= l.upper - 1e-9 {
                j.column_mut(i).fill(0.0);
            }
        }
        j
    }

    /// `(q, q', q'')` at arc parameter `s`: q by the inverse kinematics seeded from the nearest
    /// continuation sample, q' = J⁺ x' and q'' = (J⁺)' x' + J⁺ x'' with
    /// `(J⁺)' = J'ᵀ A⁻¹ - J⁺ (J' Jᵀ + J J'ᵀ) A⁻¹`, `A = J Jᵀ`, `J' = dJ/ds` along q'.
    pub fn at_parameter(&self, s: f64) -> Result<(SVector<f64, N>, SVector<f64, N>, SVector<f64, N>)> {
        let s = s.clamp(0.0, 1.0);
        let k = (s * (self.fine.len() - 1) as f64).round() as usize;
        let seed = self.fine[k.min(self.fine.len() - 1)];
        let (x, x1, x2) = self.path.point(s);
        let q = solve_position(&self.chain, &x, &seed, &IkParams::default())?.joints;
        let j = self.free_jacobian(&q);
        let a_inv = (j * j.transpose()).try_inverse().unwrap_or_else(Matrix3::zeros);
        let pinv = j.transpose() * a_inv;
        let q1 = pinv * x1;
        let mut jd: SMatrix<f64, 3, N> = self.chain.jacobian_dot(&q, &q1)?.fixed_rows::<3>(0).into();
        for i in 0..N {
            if j.column(i).iter().all(|v| *v == 0.0) {
                jd.column_mut(i).fill(0.0);
            }
        }
        let pinv_d = jd.transpose() * a_inv - pinv * (jd * j.transpose() + j * jd.transpose()) * a_inv;
        let q2 = pinv_d * x1 + pinv * x2;
        Ok((q, q1, q2))
    }

    /// The joint state at time `t ∈ [0, duration]` (s) under the quintic time law.
    pub fn state(&self, t: f64) -> Result<PathSample<N>> {
        crate::error::check_finite_all("time (s)", &[t])?;
        let (s, sd, sdd) = time_law(t, self.path.duration_s);
        let (q, q1, q2) = self.at_parameter(s)?;
        let all = [q.as_slice(), q1.as_slice(), q2.as_slice(), &[sd, sdd]].concat();
        if !all.iter().all(|v| v.is_finite()) {
            return Err(crate::ArmError::Overflow { what: "path joint rates" });
        }
        Ok(PathSample { t, s, joints: JointState { q, qd: q1 * sd }, qdd: q2 * sd * sd + q1 * sdd })
    }

    /// `n >= 2` equally spaced states from t = 0 to the push's duration.
    pub fn states(&self, n: usize) -> Result<Vec<PathSample<N>>> {
        let n = n.max(2);
        (0..n).map(|k| self.state(self.path.duration_s * k as f64 / (n - 1) as f64)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use kin_core::tol;

    #[test]
    fn the_path_is_the_papers_arc() {
        let p = PropulsionPath::default();
        let c = Vector3::from(p.centre_m);
        for k in 0..p.points {
            let (x, ..) = p.point(p.point_parameter(k));
            assert!(((x - c).norm() - 0.25).abs() < tol::EXACT);
            assert!((x.x - 0.14).abs() < tol::EXACT);
        }
        assert!((p.angle(0.0).to_degrees() + 15.0).abs() < tol::EXACT);
        assert!((p.angle(1.0).to_degrees() - 60.0).abs() < tol::EXACT);
        let (top, ..) = PropulsionPath { start_deg: 0.0, ..p }.point(0.0);
        assert!((top - Vector3::new(0.14, -0.04, 0.20)).norm() < tol::EXACT);
        // Derivatives in s.
        let h = 1e-5;
        let (_, d1, d2) = p.point(0.3);
        assert!(((p.point(0.3 + h).0 - p.point(0.3 - h).0) / (2.0 * h) - d1).norm() < 1e-8);
        assert!(((p.point(0.3 + h).1 - p.point(0.3 - h).1) / (2.0 * h) - d2).norm() < 1e-8);
    }

    #[test]
    fn time_law_is_smooth_rest_to_rest() {
        let t = 0.5;
        assert_eq!(time_law(0.0, t), (0.0, 0.0, 0.0));
        let (s1, sd1, sdd1) = time_law(t, t);
        assert!((s1 - 1.0).abs() < 1e-15 && sd1.abs() < 1e-12 && sdd1.abs() < 1e-9);
        let h = 1e-6;
        let (_, sd, sdd) = time_law(0.2, t);
        assert!(((time_law(0.2 + h, t).0 - time_law(0.2 - h, t).0) / (2.0 * h) - sd).abs() < 1e-7);
        assert!(((time_law(0.2 + h, t).1 - time_law(0.2 - h, t).1) / (2.0 * h) - sdd).abs() < 1e-5);
    }

    #[test]
    fn the_path_is_reachable_and_its_joint_trajectory_continuous() {
        let tr = JointTrajectory::korayem().unwrap();
        let arm = korayem::arm();
        let path = tr.path();
        let qs = tr.digitised();
        assert_eq!(qs.len(), 14);
        for (k, q) in qs.iter().enumerate() {
            assert!(arm.within_limits(q));
            let x = arm.end_pose(q).unwrap().translation;
            assert!((x - path.point(path.point_parameter(k)).0).norm() < tol::ROUND_TRIP);
        }
        // Continuation sub-steps of 75° / (13 x 16) = 0.36° of arc (docs/errata.md, "The
        // propulsion path") never move a joint by more than 3°.
        let sub_step_deg = (path.end_deg - path.start_deg) / ((qs.len() - 1) * SUBSTEPS) as f64;
        assert!((sub_step_deg - 0.36).abs() < 0.005, "{sub_step_deg}");
        let worst = tr.fine().windows(2).map(|w| (w[1] - w[0]).amax()).fold(0.0, f64::max);
        assert!(worst < 3f64.to_radians(), "{}", worst.to_degrees());
    }

    #[test]
    fn velocities_and_accelerations_reproduce_the_wrist_motion() {
        let tr = JointTrajectory::korayem().unwrap();
        let arm = korayem::arm();
        let path = tr.path();
        for st in tr.states(11).unwrap() {
            let (sd, sdd) = (time_law(st.t, path.duration_s).1, time_law(st.t, path.duration_s).2);
            let (_, x1, x2) = path.point(st.s);
            let j = arm.jacobian(&st.joints.q).unwrap();
            let jd = arm.jacobian_dot(&st.joints.q, &st.joints.qd).unwrap();
            let v: Vector3<f64> = (j * st.joints.qd).fixed_rows::<3>(0).into();
            let a: Vector3<f64> = (j * st.qdd + jd * st.joints.qd).fixed_rows::<3>(0).into();
            assert!((v - x1 * sd).norm() < 1e-9, "t = {}: {:e}", st.t, (v - x1 * sd).norm());
            assert!((a - (x2 * sd * sd + x1 * sdd)).norm() < 1e-8, "t = {}", st.t);
        }
    }

    #[test]
    fn with_z_up_the_arc_is_out_of_reach() {
        let up = PropulsionPath { up: [0.0, 0.0, 1.0], ..PropulsionPath::default() };
        let err = JointTrajectory::new(&korayem::arm(), &up, &korayem::base_position()).unwrap_err();
        assert!(matches!(err, crate::ArmError::Unreachable { distance_m, .. } if distance_m > 0.1), "{err}");
    }

    #[test]
    fn bad_paths_are_errors() {
        let p = PropulsionPath::default();
        for bad in [
            PropulsionPath { diameter_m: 0.0, ..p },
            PropulsionPath { points: 1, ..p },
            PropulsionPath { up: [0.0, 1.0, 0.0], ..p },
            PropulsionPath { centre_m: [f64::NAN, 0.0, 0.0], ..p },
            PropulsionPath { duration_s: -1.0, ..p },
        ] {
            assert!(JointTrajectory::new(&korayem::arm(), &bad, &korayem::base_position()).is_err());
        }
    }
}
