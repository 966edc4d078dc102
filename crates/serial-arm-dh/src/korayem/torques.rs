//! Inverse dynamics along the wheelchair-propulsion path (Korayem, Sec. "Simulation"): at each
//! instant of the push, the joint state `(θ, θ̇, θ̈)` of [`super::path::JointTrajectory`] (the
//! inverse kinematics along the hand-rim arc under its quintic time law) goes into the left-hand
//! side of Eq. (5-1), without and with a hand-rim force.
//!
//! **Assumed force (not the paper's).** The paper takes the hand forces from Moienzadeh (its
//! reference \[10\], plotted in its Fig. 7); the data are not in the text. We use a half-sine push
//! profile `sin(π s)` over the arc (`s` the arc parameter, zero force where the hand meets and
//! leaves the rim) with peaks of 40 N tangential (along the hand's motion), 20 N radial (towards
//! the rim centre) and 10 N lateral (along `n̂ = t̂ × ĉ`, normal to the rim plane): plausible
//! magnitudes of a few tens of newtons, of the order reported for steady wheelchair propulsion,
//! *not* measurements. These are the hand's pushes on the rim; the rim pushes back on the hand,
//! `F_ext = −(F_t t̂ + F_r ĉ + F_l n̂)`, which enters `Q = τ + Jᵀ F_ext` of Eq. (5-1).

use super::path::{PathSample, PropulsionPath, time_law};
use crate::dynamics::{DynamicChain, DynamicsError, JointState, Result, Wrench};
use kin_core::input;
use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};

/// The largest hand-rim force peak accepted (N).
pub const MAX_FORCE_N: f64 = 1e6;
/// Most time samples of a push.
pub const MAX_TIME_SAMPLES: usize = 1_000_000;

/// A natural cubic spline through joint vectors at equally spaced parameters `s ∈ [0, 1]`.
#[derive(Debug, Clone, PartialEq)]
pub struct JointSpline<const N: usize> {
    knots: Vec<SVector<f64, N>>,
    /// Second derivatives d²q/ds² at the knots.
    second: Vec<SVector<f64, N>>,
}

impl<const N: usize> JointSpline<N> {
    /// The spline through `knots` (at least 2, all finite). Natural end conditions (zero
    /// curvature at both ends); the tridiagonal system is solved by the Thomas algorithm.
    pub fn new(knots: &[SVector<f64, N>]) -> Result<Self> {
        let k = input::count("spline knots", knots.len(), 2, super::path::MAX_PATH_POINTS)?;
        for q in knots {
            input::bounded_all("path joint vector (rad)", q.as_slice(), 1e3)?;
        }
        let h = 1.0 / (k - 1) as f64;
        let mut second = vec![SVector::<f64, N>::zeros(); k];
        if k > 2 {
            // M_{i-1} + 4 M_i + M_{i+1} = 6 (q_{i+1} − 2 q_i + q_{i-1}) / h², M_0 = M_{k-1} = 0.
            let m = k - 2;
            let mut c = vec![0.0; m];
            let mut d = vec![SVector::<f64, N>::zeros(); m];
            for i in 0..m {
                let rhs = (knots[i + 2] - knots[i + 1] * 2.0 + knots[i]) * (6.0 / (h * h));
                let (prev_c, prev_d) = if i == 0 { (0.0, SVector::zeros()) } else { (c[i - 1], d[i - 1]) };
                let denom = 4.0 - prev_c;
                c[i] = 1.0 / denom;
                d[i] = (rhs - prev_d) / denom;
            }
            for i in (0..m).rev() {
                let next = if i + 1 < m { second[i + 2] } else { SVector::zeros() };
                second[i + 1] = d[i] - next * c[i];
            }
        }
        Ok(Self { knots: knots.to_vec(), second })
    }

    /// `(q, dq/ds, d²q/ds²)` at `s ∈ [0, 1]` (clamped).
    pub fn eval(&self, s: f64) -> Result<(SVector<f64, N>, SVector<f64, N>, SVector<f64, N>)> {
        input::finite("arc parameter s", s)?;
        Ok(self.at(s))
    }

    /// [`Self::eval`] at a finite `s`.
    fn at(&self, s: f64) -> (SVector<f64, N>, SVector<f64, N>, SVector<f64, N>) {
        let k = self.knots.len();
        let h = 1.0 / (k - 1) as f64;
        let s = s.clamp(0.0, 1.0);
        let i = ((s / h).floor() as usize).min(k - 2);
        let (a, b) = (self.knots[i], self.knots[i + 1]);
        let (ma, mb) = (self.second[i], self.second[i + 1]);
        let u = s - i as f64 * h; // distance from knot i
        let v = h - u; // distance to knot i+1
        let q = (ma * v.powi(3) + mb * u.powi(3)) / (6.0 * h)
            + (a / h - ma * (h / 6.0)) * v
            + (b / h - mb * (h / 6.0)) * u;
        let dq = (mb * u * u - ma * v * v) / (2.0 * h) + (b - a) / h - (mb - ma) * (h / 6.0);
        let ddq = (ma * v + mb * u) / h;
        (q, dq, ddq)
    }
}

/// The assumed hand-rim force profile (see the module doc for why these values).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct HandRimForce {
    /// Peak tangential force of the hand on the rim, along the hand's motion (N).
    pub peak_tangential_n: f64,
    /// Peak radial force of the hand on the rim, towards the rim centre (N).
    pub peak_radial_n: f64,
    /// Peak lateral force of the hand on the rim, along `t̂ × ĉ` (N).
    pub peak_lateral_n: f64,
}

impl Default for HandRimForce {
    fn default() -> Self {
        Self { peak_tangential_n: 40.0, peak_radial_n: 20.0, peak_lateral_n: 10.0 }
    }
}

impl HandRimForce {
    /// Checks the peaks: finite, of magnitude at most [`MAX_FORCE_N`].
    pub fn validate(&self) -> Result<()> {
        input::bounded_all(
            "hand-rim force peaks (N)",
            &[self.peak_tangential_n, self.peak_radial_n, self.peak_lateral_n],
            MAX_FORCE_N,
        )?;
        Ok(())
    }

    /// The rim's force on the hand (N, base frame) at arc parameter `s` of `path`.
    pub fn on_hand(&self, path: &PropulsionPath, s: f64) -> Result<Vector3<f64>> {
        self.validate()?;
        input::finite("arc parameter s", s)?;
        path.validate()?;
        let (p, dp, _) = path.point(s);
        let tangent = dp.normalize();
        let inward = (Vector3::from(path.centre_m) - p).normalize();
        let normal = tangent.cross(&inward);
        let shape = (core::f64::consts::PI * s.clamp(0.0, 1.0)).sin();
        let push =
            (tangent * self.peak_tangential_n + inward * self.peak_radial_n + normal * self.peak_lateral_n)
                * shape;
        if push.iter().all(|v| v.is_finite()) {
            Ok(-push)
        } else {
            Err(DynamicsError::Overflow { what: "hand-rim force" })
        }
    }
}

/// One instant of the propulsion experiment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropulsionSample<const N: usize> {
    /// The joint state (time, arc parameter, `θ, θ̇, θ̈`).
    pub state: PathSample<N>,
    /// The rim's force on the hand (N, base frame).
    pub rim_force: Vector3<f64>,
    /// Joint torques without the hand-rim force (N m): `H θ̈ + C θ̇ + G`.
    pub tau_free: SVector<f64, N>,
    /// Joint torques with it (N m): `H θ̈ + C θ̇ + G − Jᵀ F_ext`.
    pub tau_rim: SVector<f64, N>,
}

/// The joint states of the push as the paper describes them, "time functions θ_i(t)"
/// through the joint displacements at the digitised path points (Fig. 5): a natural cubic
/// spline through `knots` in the arc parameter, under the quintic time law of
/// [`super::path::time_law`] over `duration_s`, at `samples >= 2` equally spaced instants.
///
/// Unlike the resolved-rate states of [`super::path::JointTrajectory::states`], whose
/// accelerations jump where the redundancy resolution switches joints on and off their limits,
/// these are twice continuously differentiable; the wrist passes exactly through the digitised
/// points and between them follows the arc to the spline's accuracy.
pub fn spline_states<const N: usize>(
    knots: &[SVector<f64, N>],
    duration_s: f64,
    samples: usize,
) -> Result<Vec<PathSample<N>>> {
    // The range PropulsionPath::validate gives a push: a subnormal duration squared is zero,
    // and the accelerations 1/T² infinite.
    input::in_range("push duration (s)", duration_s, 1e-3, 1e3)?;
    input::count("time samples", samples, 2, MAX_TIME_SAMPLES)?;
    let spline = JointSpline::new(knots)?;
    let states: Vec<PathSample<N>> = (0..samples)
        .map(|k| {
            let t = duration_s * k as f64 / (samples - 1) as f64;
            let (s, sd, sdd) = time_law(t, duration_s);
            let (q, q1, q2) = spline.at(s);
            PathSample { t, s, joints: JointState { q, qd: q1 * sd }, qdd: q2 * (sd * sd) + q1 * sdd }
        })
        .collect();
    let finite =
        |st: &PathSample<N>| st.joints.q.iter().chain(&st.joints.qd).chain(&st.qdd).all(|v| v.is_finite());
    if !states.iter().all(finite) {
        return Err(DynamicsError::Overflow { what: "spline joint rates" });
    }
    Ok(states)
}

/// Korayem Eq. (5-1) solved for the torques (by Newton-Euler) at every state of the push.
pub fn propulsion_torques<const N: usize>(
    chain: &DynamicChain<N>,
    path: &PropulsionPath,
    states: &[PathSample<N>],
    force: &HandRimForce,
) -> Result<Vec<PropulsionSample<N>>> {
    states
        .iter()
        .map(|state| {
            let rim_force = force.on_hand(path, state.s)?;
            let (q, qd) = (&state.joints.q, &state.joints.qd);
            let tau_free = chain.inverse_dynamics(q, qd, &state.qdd, None)?;
            let tau_rim = chain.inverse_dynamics(q, qd, &state.qdd, Some(&Wrench::force(rim_force)))?;
            Ok(PropulsionSample { state: *state, rim_force, tau_free, tau_rim })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

    #[test]
    fn spline_interpolates_and_is_twice_continuous() {
        let knots: Vec<Vector2<f64>> =
            (0..14).map(|i| Vector2::new((i as f64 * 0.4).sin(), (i as f64).powi(2) * 0.01)).collect();
        let sp = JointSpline::new(&knots).unwrap();
        let h = 1.0 / 13.0;
        for (i, k) in knots.iter().enumerate() {
            assert!((sp.at(i as f64 * h).0 - k).amax() < 1e-14);
        }
        // Derivatives against finite differences, and continuity across a knot.
        let s = 0.37;
        let e = 1e-6;
        let fd = (sp.at(s + e).0 - sp.at(s - e).0) / (2.0 * e);
        assert!((fd - sp.at(s).1).amax() < 1e-7);
        let fd2 = (sp.at(s + e).1 - sp.at(s - e).1) / (2.0 * e);
        assert!((fd2 - sp.at(s).2).amax() < 1e-5);
        let knot = 5.0 * h;
        assert!((sp.at(knot - 1e-12).2 - sp.at(knot + 1e-12).2).amax() < 1e-6);
        // Natural ends.
        assert!(sp.at(0.0).2.amax() < 1e-12 && sp.at(1.0).2.amax() < 1e-12);
        assert!(JointSpline::<2>::new(&knots[..1]).is_err());
    }

    #[test]
    fn spline_states_follow_the_time_law() {
        let knots: Vec<nalgebra::Vector2<f64>> =
            (0..14).map(|i| nalgebra::Vector2::new(i as f64 * 0.1, 0.0)).collect();
        let st = spline_states(&knots, 0.5, 21).unwrap();
        // A straight line in q: q = 1.3 s, so q̇ = 1.3 ṡ.
        for s in &st {
            let (_, sd, _) = time_law(s.t, 0.5);
            assert!((s.joints.q[0] - 1.3 * s.s).abs() < 1e-12 && (s.joints.qd[0] - 1.3 * sd).abs() < 1e-9);
        }
        assert!(spline_states(&knots, 0.0, 21).is_err() && spline_states(&knots, 0.5, 1).is_err());
    }

    /// The frame reading (z caudal, gravity +z) is the z-mirror of a z-cranial one: mirror the
    /// whole experiment through the plane z = 0 (the DH twists α and offsets d negated, as
    /// `S A(θ, d, a, α) S = A(θ, -d, a, -α)` with `S = diag(1, 1, -1)`; the centres of mass and
    /// inertias `S c`, `S I S`; the rim centre and its top at -z; gravity along -z; the lateral
    /// rim force, a cross product, negated). The joint angles on the path and the joint torques
    /// come out the same (to rounding), with the same joint ranges (4-1).
    #[test]
    fn the_z_mirror_of_the_experiment_has_the_same_joints_and_torques() {
        use crate::chain::SerialChain;
        use crate::korayem::anthropometry::{BodyParams, korayem_inertia};
        use crate::korayem::path::JointTrajectory;
        use crate::korayem::{KorayemGeometry, base_position, limits};
        let s = nalgebra::Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, -1.0));
        let links = KorayemGeometry::default().links();
        let mut mirrored = links;
        for l in &mut mirrored {
            l.params.alpha = -l.params.alpha;
            l.params.d = -l.params.d;
        }
        let body = BodyParams::default();
        let inertia = korayem_inertia(&links, &body).unwrap();
        let mirrored_inertia =
            inertia.map(|b| crate::dynamics::LinkInertia { com: s * b.com, inertia: s * b.inertia * s, ..b });
        let g = super::super::anthropometry::KORAYEM_GRAVITY;
        let chain = DynamicChain::new(links, inertia).unwrap().with_gravity(g).unwrap();
        let chain_m = DynamicChain::new(mirrored, mirrored_inertia).unwrap().with_gravity(s * g).unwrap();
        let path = PropulsionPath::default();
        let c = path.centre_m;
        let path_m = PropulsionPath { centre_m: [c[0], c[1], -c[2]], up: [0.0, 0.0, 1.0], ..path };
        let force = HandRimForce::default();
        let force_m = HandRimForce { peak_lateral_n: -force.peak_lateral_n, ..force };
        let arm = SerialChain::new("korayem", links, limits()).unwrap();
        let arm_m = SerialChain::new("korayem mirrored", mirrored, limits()).unwrap();
        let knots = JointTrajectory::new(&arm, &path, &base_position()).unwrap().digitised();
        let knots_m = JointTrajectory::new(&arm_m, &path_m, &base_position()).unwrap().digitised();
        for (q, qm) in knots.iter().zip(&knots_m) {
            assert!((q - qm).amax() < 1e-9, "{q} vs {qm}");
        }
        let rows =
            propulsion_torques(&chain, &path, &spline_states(&knots, 0.5, 11).unwrap(), &force).unwrap();
        let states_m = spline_states(&knots_m, 0.5, 11).unwrap();
        let rows_m = propulsion_torques(&chain_m, &path_m, &states_m, &force_m).unwrap();
        for (r, m) in rows.iter().zip(&rows_m) {
            assert!((r.rim_force - s * m.rim_force).norm() < 1e-9);
            assert!(
                (r.tau_free - m.tau_free).amax() < 1e-6 * (1.0 + r.tau_free.amax()),
                "{} {}",
                r.tau_free,
                m.tau_free
            );
            assert!((r.tau_rim - m.tau_rim).amax() < 1e-6 * (1.0 + r.tau_rim.amax()));
        }
    }

    #[test]
    fn rim_force_profile_has_the_assumed_peaks_and_directions() {
        let path = PropulsionPath::default();
        let f = HandRimForce::default();
        assert!(f.on_hand(&path, 0.0).unwrap().norm() < 1e-12);
        let mid = f.on_hand(&path, 0.5).unwrap();
        assert!((mid.norm() - (40f64.powi(2) + 20f64.powi(2) + 10f64.powi(2)).sqrt()).abs() < 1e-12);
        // The tangential part opposes the hand's motion along the arc.
        let (_, dp, _) = path.point(0.5);
        assert!((mid.dot(&dp.normalize()) + 40.0).abs() < 1e-12);
        let bad = HandRimForce { peak_radial_n: f64::NAN, ..f };
        assert!(bad.on_hand(&path, 0.5).is_err());
    }
}
