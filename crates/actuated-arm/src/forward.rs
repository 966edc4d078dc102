//! The shoulder's forward kinematics (Sec. IV-A): the rotation `R_e^s` from the three lengths.
//!
//! Three solvers:
//! * [`ShoulderForward::levenberg_marquardt`]: the paper's method, a bounded Levenberg-Marquardt
//!   on the Euler angles (ψ, θ, φ), whose bounds pick one assembly (Fig. 8's ambiguity);
//! * [`ShoulderForward::solve_all`]: every real assembly (up to eight), from the eighth-degree
//!   univariate of [`kin_core::spherical`];
//! * [`ShoulderForward::track`]: Newton from a nearby previous pose, the fast path of a
//!   controller.

use nalgebra::{Rotation3, SMatrix, SVector, Vector3};

use kin_core::lm::{Bounds, LeastSquares, LmParams, LmReport, solve};
use kin_core::rotation::EulerZyx;
use kin_core::spherical::{Assemblies, TrackParams, TrackStep};

use kin_core::input;

use crate::error::{ArmError, Result};
use crate::revolute::MAX_ANGLE_RAD;
use crate::shoulder::Shoulder;

/// Box bounds on the ZYX angles (ψ, θ, φ) (rad) of the paper's optimisation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EulerBounds {
    /// `[ψ_min, θ_min, φ_min]`.
    pub lower: [f64; 3],
    /// `[ψ_max, θ_max, φ_max]`.
    pub upper: [f64; 3],
}

impl Default for EulerBounds {
    /// ψ, φ in [-π, π], θ in [-π/2, π/2]: every rotation once (apart from the Euler boundary).
    fn default() -> Self {
        use core::f64::consts::{FRAC_PI_2, PI};
        Self { lower: [-PI, -FRAC_PI_2, -PI], upper: [PI, FRAC_PI_2, PI] }
    }
}

/// The outcome of the paper's Levenberg-Marquardt solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmSolution {
    /// The angles found (ZYX, [`crate::shoulder::EulerConvention::Zyx`]).
    pub angles: EulerZyx,
    /// `R_e^s` of the angles.
    pub rotation: Rotation3<f64>,
    /// The solver's report (residual in mm).
    pub report: LmReport<3>,
}

/// Sec. IV-A's residual `f(ψ, θ, φ)`: the length errors `|R r_i^e - r_i^s| - |S_i|` (mm).
///
/// The paper squares each error; as residuals of a least-squares solver those squares would make
/// the Jacobian vanish at every root and reduce Levenberg-Marquardt to linear convergence, so
/// the plain errors are used (the same minimisers; `docs/errata.md`).
struct LengthResidual<'a> {
    shoulder: &'a Shoulder,
    lengths: [f64; 3],
}

impl LeastSquares<3, 3> for LengthResidual<'_> {
    fn residual(&self, x: &SVector<f64, 3>) -> SVector<f64, 3> {
        let r = EulerZyx::new(x[0], x[1], x[2]).to_rotation();
        let l = self.shoulder.lengths(&r);
        Vector3::new(l[0] - self.lengths[0], l[1] - self.lengths[1], l[2] - self.lengths[2])
    }

    /// `∂l_i/∂(ψ, θ, φ) = S_iᵀ (∂R/∂angle) r_i^e / l_i`.
    fn jacobian(&self, x: &SVector<f64, 3>) -> SMatrix<f64, 3, 3> {
        let e = EulerZyx::new(x[0], x[1], x[2]);
        let r = e.to_rotation();
        let parts = e.partials();
        let legs = &self.shoulder.legs();
        SMatrix::<f64, 3, 3>::from_fn(|i, k| {
            let s = r * legs.platform[i] - legs.base[i];
            let l = s.norm();
            if l > 0.0 { s.dot(&(parts[k] * legs.platform[i])) / l } else { 0.0 }
        })
    }
}

/// Forward kinematics of the shoulder.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShoulderForward {
    pub(crate) shoulder: Shoulder,
    track_params: TrackParams,
}

impl ShoulderForward {
    /// The forward kinematics of a shoulder.
    pub fn new(shoulder: Shoulder) -> Self {
        Self { shoulder, track_params: TrackParams::default() }
    }

    /// The shoulder.
    pub fn shoulder(&self) -> &Shoulder {
        &self.shoulder
    }

    /// The tracker's settings (kin-core's defaults).
    pub fn track_params(&self) -> &TrackParams {
        &self.track_params
    }

    /// The paper's solve (Sec. IV-A): minimise the length errors over (ψ, θ, φ) inside `bounds`,
    /// from `start` (ZYX angles, rad; `None`: the middle of the bounds).
    ///
    /// Errors: lengths outside the stroke; crossed or NaN bounds; no root inside the bounds
    /// (residual above 1e-9 mm), [`ArmError::NotConverged`].
    pub fn levenberg_marquardt(
        &self,
        lengths: [f64; 3],
        bounds: &EulerBounds,
        start: Option<EulerZyx>,
    ) -> Result<LmSolution> {
        self.shoulder.check_lengths(lengths)?;
        input::bounded_all("Euler bounds lower (rad)", &bounds.lower, MAX_ANGLE_RAD)?;
        input::bounded_all("Euler bounds upper (rad)", &bounds.upper, MAX_ANGLE_RAD)?;
        if let Some(e) = start {
            input::bounded_all("start angles (rad)", &[e.z, e.y, e.x], MAX_ANGLE_RAD)?;
        }
        let b = Bounds::new(Vector3::from(bounds.lower), Vector3::from(bounds.upper))?;
        let x0 = match start {
            Some(e) => Vector3::new(e.z, e.y, e.x),
            None => Vector3::from_fn(|i, _| 0.5 * (bounds.lower[i] + bounds.upper[i])),
        };
        let problem = LengthResidual { shoulder: &self.shoulder, lengths };
        let params = LmParams { residual_tol: 1e-11, ..LmParams::default() };
        let report = solve(&problem, &x0, &b, &params)?;
        if !report.converged(1e-9) {
            return Err(ArmError::NotConverged {
                what: "shoulder Levenberg-Marquardt",
                iterations: report.iterations,
                residual: report.residual_norm,
            });
        }
        let angles = EulerZyx::new(report.x[0], report.x[1], report.x[2]);
        Ok(LmSolution { angles, rotation: angles.to_rotation(), report })
    }

    /// Every real assembly for the lengths (mm). Errors: lengths outside the stroke, or a
    /// degenerate design; lengths with no real assembly give an empty set.
    pub fn solve_all(&self, lengths: [f64; 3]) -> Result<Assemblies> {
        self.shoulder.check_lengths(lengths)?;
        Ok(self.shoulder.legs().solve_all(lengths)?)
    }

    /// The assembly nearest `previous`, by Newton from it (the tracker).
    ///
    /// Errors: lengths outside the stroke; a `previous` matrix that is not finite or not a
    /// rotation (orthonormal to 1e-9); no convergence.
    pub fn track(&self, lengths: [f64; 3], previous: &Rotation3<f64>) -> Result<TrackStep> {
        self.shoulder.check_lengths(lengths)?;
        crate::error::check_rotation("previous rotation matrix entries", previous)?;
        Ok(self.shoulder.legs().track(lengths, previous, &self.track_params)?)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use kin_core::fd;
    use kin_core::rotation::rotation_distance;
    use kin_core::so3::random_rotation;

    fn fk() -> ShoulderForward {
        ShoulderForward::new(Shoulder::new(&Design::default().shoulder).unwrap())
    }

    #[test]
    fn lm_jacobian_matches_finite_differences() {
        let f = fk();
        let p = LengthResidual { shoulder: &f.shoulder, lengths: [250.0; 3] };
        let x = Vector3::new(0.3, -0.2, 0.5);
        let num = fd::jacobian(|y| p.residual(y), &x, 1e-6);
        assert!((p.jacobian(&x) - num).norm() < 1e-6, "{}", p.jacobian(&x) - num);
    }

    #[test]
    fn lm_round_trip_near_the_start() {
        let f = fk();
        let truth = EulerZyx::new(0.3, 0.25, -0.2);
        let l = f.shoulder.lengths(&truth.to_rotation());
        let sol =
            f.levenberg_marquardt(l, &EulerBounds::default(), Some(EulerZyx::new(0.2, 0.2, -0.1))).unwrap();
        assert!(rotation_distance(&sol.rotation, &truth.to_rotation()) < 1e-9);
    }

    #[test]
    fn tracker_follows_a_small_step() {
        let f = fk();
        let r0 = kin_core::rotation::zyx(0.2, 0.3, -0.1);
        let r1 = kin_core::rotation::zyx(0.21, 0.31, -0.09);
        let step = f.track(f.shoulder.lengths(&r1), &r0).unwrap();
        assert!(rotation_distance(&step.rotation, &r1) < 1e-10);
        assert!(!step.branch_switch_suspected);
    }

    /// Completeness: every pose whose lengths are in stroke is among the assemblies of its own
    /// lengths.
    #[test]
    fn every_pose_is_among_its_assemblies() {
        let f = fk();
        let mut tested = 0;
        for i in 0..3000 {
            let r = random_rotation(21, i).to_rotation_matrix();
            if !f.shoulder.in_stroke(&r) {
                continue;
            }
            tested += 1;
            let all = f.solve_all(f.shoulder.lengths(&r)).unwrap();
            let (_, d) = all.nearest(&r).unwrap();
            assert!(d < 1e-8, "pose {i} missed by {d} rad ({} assemblies)", all.len());
        }
        assert!(tested > 500, "{tested}");
    }

    #[test]
    fn bad_lengths_are_errors() {
        let f = fk();
        assert!(f.solve_all([100.0, 250.0, 250.0]).is_err());
        assert!(f.track([f64::NAN, 250.0, 250.0], &Rotation3::identity()).is_err());
        assert!(f.levenberg_marquardt([250.0, 250.0, 400.0], &EulerBounds::default(), None).is_err());
    }
}
