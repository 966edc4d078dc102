//! Direct kinematics: every assembly for the four leg lengths (l0, l1, l2, l3), and a tracker.
//!
//! The central leg fixes the spherical joint C = (0, 0, l0), and the platform turns about C. The
//! three outer legs then make exactly the three-leg spherical wrist of
//! [`kin_core::spherical::ThreeLegSpherical`] with base points `b_i - C` and platform points `p_i`
//! (Eq. 7 read as `l_i = R p_i - (b_i - C)`), whose eighth-degree univariate (Innocenti and
//! Parenti-Castelli 1993, the paper's ref. \[7\]) gives up to eight assemblies (Sec. 5: "eight
//! assemblies of legs of the same lengths").
//!
//! The control law (Eq. 13) is not used to solve: four lengths fix the rotation whatever l0 is.
//! It pairs l0 with an inclination φ (its inverse, [`Mechanism::inclination_from_central_length`]),
//! and each assembly reports how far its own inclination is from that φ
//! ([`DirectSolution::control_law_residual`]), so a controller can tell the commanded assembly
//! from assemblies that merely fit the lengths.

use kin_core::spherical::{ThreeLegSpherical, TrackParams, TrackStep};
use nalgebra::{Rotation3, Vector3};

use crate::design::Mechanism;
use kin_core::input::{finite_all, in_range, in_range_at, positive};

use crate::error::{Result, ShoulderError};
use crate::inverse::PlatformAngles;

/// Slack (rad) on the workspace limits when marking an assembly as inside: assemblies are
/// certified to [`kin_core::tol::ASSEMBLY_RESIDUAL`] in length, far below this in angle.
pub const WORKSPACE_SLACK: f64 = 1e-7;

/// One assembly of the direct kinematics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectSolution {
    /// The platform rotation.
    pub rotation: Rotation3<f64>,
    /// Its angles (φ_F, φ_A, φ_R) of Eq. (11).
    pub angles: PlatformAngles,
    /// Largest outer-leg length error of the certified root (length unit).
    pub residual: f64,
    /// Whether it lies in the workspace (to [`WORKSPACE_SLACK`]).
    pub in_workspace: bool,
    /// `l0 - l0(φ)`: the given central length minus the control law (Eq. 13) at this assembly's
    /// inclination φ (Eq. 14). Zero for the assembly the control law commanded.
    pub control_law_residual: f64,
}

/// Every real assembly for one set of leg lengths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectKinematics {
    items: [Option<DirectSolution>; 8],
    len: usize,
    /// Roots of the univariate that are not real (complex assemblies).
    pub complex_roots: usize,
    /// Real roots that did not certify.
    pub rejected_roots: usize,
    /// The inclination φ the control law pairs with l0 (inverse of Eq. 13), if l0 is in
    /// [l0min, l0max].
    pub commanded_inclination: Option<f64>,
}

impl DirectKinematics {
    /// The certified real assemblies.
    pub fn solutions(&self) -> impl Iterator<Item = &DirectSolution> {
        self.items[..self.len].iter().flatten()
    }

    /// Number of real assemblies.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether the lengths cannot be assembled.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Number of assemblies inside the workspace.
    pub fn in_workspace_count(&self) -> usize {
        self.solutions().filter(|s| s.in_workspace).count()
    }

    /// The assembly inside the workspace when there is exactly one.
    pub fn unique_in_workspace(&self) -> Option<&DirectSolution> {
        let mut it = self.solutions().filter(|s| s.in_workspace);
        let first = it.next();
        if it.next().is_some() { None } else { first }
    }

    /// The assembly nearest a rotation (geodesic angle), with that angle.
    /// `None` when there is none, or when `r` is not finite.
    pub fn nearest(&self, r: &Rotation3<f64>) -> Option<(&DirectSolution, f64)> {
        if r.matrix().iter().any(|x| !x.is_finite()) {
            return None;
        }
        self.solutions()
            .map(|s| (s, kin_core::rotation::rotation_distance(&s.rotation, r)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
}

/// One step of the tracker: kin-core's Newton step with the pose's angles and checks.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackedPose {
    /// The Newton step (rotation, iterations, residual, step angle, conditioning, and the
    /// `branch_switch_suspected` and `near_singular` flags).
    pub step: TrackStep,
    /// The angles of the new rotation.
    pub angles: PlatformAngles,
    /// Whether the new pose lies in the workspace.
    pub in_workspace: bool,
    /// `l0 - l0(φ)` at the new pose (see [`DirectSolution::control_law_residual`]).
    pub control_law_residual: f64,
}

impl Mechanism {
    /// The longest leg length the direct kinematics accepts: 1000 times h + r_B + r_P, far
    /// beyond any assembly (a leg is at most |C| + r_B + r_P long), so that squared lengths stay
    /// finite.
    #[inline]
    pub fn max_leg_length(&self) -> f64 {
        1e3 * (self.h() + self.base_points()[0].norm() + self.platform_points()[0].norm())
    }

    /// Checks the actuator lengths `[l0, l1, l2, l3]`: each finite, positive and at most
    /// [`Mechanism::max_leg_length`].
    fn check_actuators(&self, actuators: &[f64; 4]) -> Result<()> {
        let max = self.max_leg_length();
        for (i, &l) in actuators.iter().enumerate() {
            in_range_at("actuator length [l0, l1, l2, l3]", i, l, f64::MIN_POSITIVE, max)?;
        }
        Ok(())
    }

    /// The three-leg spherical wrist about C = (0, 0, `l0`): base points `b_i - C`, platform points
    /// `p_i`. Errors: `l0` not finite, positive and at most [`Mechanism::max_leg_length`].
    pub fn wrist(&self, l0: f64) -> Result<ThreeLegSpherical> {
        positive("l0", l0, self.max_leg_length())?;
        let c = Vector3::new(0.0, 0.0, l0);
        Ok(ThreeLegSpherical::new(self.base_points().map(|b| b - c), *self.platform_points())?)
    }

    fn classify(&self, rotation: Rotation3<f64>, l0: f64) -> (PlatformAngles, bool, f64) {
        let angles = PlatformAngles::from_rotation(&rotation);
        let inside = self.in_workspace(&angles, WORKSPACE_SLACK);
        (angles, inside, l0 - self.central_length_unchecked(angles.inclination()))
    }

    /// Every assembly for the actuator lengths `[l0, l1, l2, l3]`, each marked inside the
    /// workspace or not and checked against the control law.
    ///
    /// Errors: a length not finite, not positive or above [`Mechanism::max_leg_length`]. Lengths
    /// that cannot be assembled give an empty result.
    ///
    /// ```
    /// use parallel_shoulder::{design::Design, inverse::PlatformAngles};
    /// let m = Design::default().build()?;
    /// let pose = PlatformAngles::new(0.2, -0.1, m.phi_r0() + 0.05);
    /// let dk = m.direct(m.inverse(&pose)?.actuators())?;
    /// let found = dk.unique_in_workspace().expect("one assembly in the workspace");
    /// assert!((found.angles.phi_f - 0.2).abs() < 1e-9 && found.control_law_residual.abs() < 1e-9);
    /// # Ok::<(), parallel_shoulder::ShoulderError>(())
    /// ```
    pub fn direct(&self, actuators: [f64; 4]) -> Result<DirectKinematics> {
        self.check_actuators(&actuators)?;
        let [l0, l1, l2, l3] = actuators;
        let wrist = self.wrist(l0)?;
        let all = wrist.solve_all([l1, l2, l3])?;
        let mut out = DirectKinematics {
            items: [None; 8],
            len: 0,
            complex_roots: all.complex_roots,
            rejected_roots: all.rejected_roots,
            commanded_inclination: self.inclination_from_central_length(l0).ok(),
        };
        for (slot, a) in out.items.iter_mut().zip(all.as_slice()) {
            let (angles, in_workspace, control_law_residual) = self.classify(a.rotation, l0);
            *slot = Some(DirectSolution {
                rotation: a.rotation,
                angles,
                residual: a.residual,
                in_workspace,
                control_law_residual,
            });
            out.len += 1;
        }
        Ok(out)
    }

    /// Follows the assembly of `previous` to new actuator lengths by Newton's method (kin-core's
    /// tracker), flagging a suspected branch switch or a near-singular pose.
    ///
    /// Errors: bad lengths (as [`Mechanism::direct`]); a `previous` rotation that is not finite
    /// or not orthonormal (to 1e-6); parameters out of range ([`check_track_params`]); no
    /// convergence, a NaN residual included ([`ShoulderError::TrackerNotConverged`]; then call
    /// [`Mechanism::direct`]).
    pub fn track(
        &self,
        actuators: [f64; 4],
        previous: &Rotation3<f64>,
        params: &TrackParams,
    ) -> Result<TrackedPose> {
        self.check_actuators(&actuators)?;
        check_rotation("previous rotation", previous)?;
        check_track_params(params)?;
        let [l0, l1, l2, l3] = actuators;
        let step = self.wrist(l0)?.track([l1, l2, l3], previous, params)?;
        // NaN fails this test: a broken-down iteration is not convergence.
        let converged = step.residual <= params.tol.max(1e-12) * 10.0;
        if !converged || check_rotation("tracked rotation", &step.rotation).is_err() {
            return Err(ShoulderError::TrackerNotConverged {
                iterations: step.iterations,
                residual: step.residual,
            });
        }
        let (angles, in_workspace, control_law_residual) = self.classify(step.rotation, l0);
        finite_all("tracked pose", &[step.step_angle, step.conditioning, control_law_residual])?;
        Ok(TrackedPose { step, angles, in_workspace, control_law_residual })
    }
}

/// How many of a set of poses' assemblies lie in the workspace: none, exactly one, several.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct InWorkspaceCounts {
    /// Poses none of whose assemblies lies in the workspace.
    pub none: usize,
    /// Poses with exactly one assembly in the workspace (the paper's "only one solution").
    pub one: usize,
    /// Poses with several assemblies in the workspace.
    pub several: usize,
}

impl InWorkspaceCounts {
    /// All poses counted.
    pub fn total(&self) -> usize {
        self.none + self.one + self.several
    }

    fn add(&mut self, inside: usize) {
        match inside {
            0 => self.none += 1,
            1 => self.one += 1,
            _ => self.several += 1,
        }
    }

    fn merge(&mut self, later: &Self) {
        self.none += later.none;
        self.one += later.one;
        self.several += later.several;
    }
}

/// What the direct kinematics gave for one pose of [`tally_workspace`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PoseOutcome {
    /// Real assemblies.
    pub real: usize,
    /// Of those, assemblies in the workspace.
    pub in_workspace: usize,
    /// Whether the pose's own rotation is among them (within 1e-8 rad).
    pub found: bool,
}

/// The most Newton iterations a [`TrackParams`] may ask for.
pub const MAX_TRACK_ITERATIONS: usize = 1000;

/// Checks tracker settings: `max_iters` in [1, [`MAX_TRACK_ITERATIONS`]], `tol` in [1e-15, 1],
/// `max_step` in [0, π] (rad), `min_conditioning` in [0, 1].
pub fn check_track_params(p: &TrackParams) -> Result<()> {
    kin_core::input::count("tracker max_iters", p.max_iters, 1, MAX_TRACK_ITERATIONS)?;
    in_range("tracker tol (length unit)", p.tol, 1e-15, 1.0)?;
    in_range("tracker max_step (rad)", p.max_step, 0.0, core::f64::consts::PI)?;
    in_range("tracker min_conditioning", p.min_conditioning, 0.0, 1.0)?;
    Ok(())
}

/// Checks that `r` is finite and orthonormal to 1e-6 (`|RᵀR - I|` in the Frobenius norm).
fn check_rotation(name: &'static str, r: &Rotation3<f64>) -> Result<()> {
    finite_all(name, r.matrix().as_slice())?;
    let err = (r.matrix().transpose() * r.matrix() - nalgebra::Matrix3::identity()).norm();
    in_range("rotation orthonormality error |R^T R - I|", err, 0.0, 1e-6)?;
    Ok(())
}

/// Direct-kinematics statistics over workspace poses (the `lenarcic_dk_counts` figure).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DirectTally {
    /// `by_real[k]`: the poses with k real assemblies (k = 0..=8), by how many of those lie in
    /// the workspace.
    pub by_real: [InWorkspaceCounts; 9],
    /// Poses whose own rotation is among the solutions (within 1e-8 rad).
    pub found: usize,
    /// Poses whose solve returned an error.
    pub errors: usize,
}

impl DirectTally {
    /// Poses with exactly one assembly in the workspace, whatever their number of real ones.
    pub fn one_in_workspace(&self) -> usize {
        self.by_real.iter().map(|c| c.one).sum()
    }

    /// Poses tallied (solved or failed).
    pub fn poses(&self) -> usize {
        self.by_real.iter().map(InWorkspaceCounts::total).sum::<usize>() + self.errors
    }
}

impl workspace_sweep::sweep::Reduce<Option<PoseOutcome>> for DirectTally {
    fn add(&mut self, _index: usize, item: &Option<PoseOutcome>) {
        match item {
            Some(o) => {
                self.by_real[o.real.min(8)].add(o.in_workspace);
                self.found += usize::from(o.found);
            }
            None => self.errors += 1,
        }
    }
    fn merge(&mut self, later: Self) {
        for (a, b) in self.by_real.iter_mut().zip(&later.by_real) {
            a.merge(b);
        }
        self.found += later.found;
        self.errors += later.errors;
    }
}

/// The most poses of [`tally_workspace`] (each a complete direct kinematics, 10-50 µs): 2^15,
/// enough for the 20 000 poses of the `lenarcic_dk_counts` figure.
pub const MAX_TALLY_POSES: usize = 1 << 15;

/// Solves the direct kinematics from the lengths of `n` seeded random workspace poses
/// ([`crate::workspace::random_pose`]) and tallies the assemblies (parallel, deterministic).
///
/// Errors: `n` outside [1, [`MAX_TALLY_POSES`]].
pub fn tally_workspace(m: &Mechanism, n: usize, seed: u64) -> Result<DirectTally> {
    kin_core::input::count("direct-kinematics poses", n, 1, MAX_TALLY_POSES)?;
    Ok(workspace_sweep::sweep::reduce(n, DirectTally::default, |i| {
        let p = crate::workspace::random_pose(m, seed, i as u64);
        let legs = m.inverse(&p).ok()?;
        let dk = m.direct(legs.actuators()).ok()?;
        let found = dk.nearest(&legs.rotation).is_some_and(|(_, angle)| angle < 1e-8);
        Some(PoseOutcome { real: dk.len(), in_workspace: dk.in_workspace_count(), found })
    }))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::workspace::random_pose;

    #[test]
    fn complete_and_unique_in_the_workspace() {
        let m = Design::default().build().unwrap();
        for i in 0..300 {
            let p = random_pose(&m, 4, i);
            let legs = m.inverse(&p).unwrap();
            let dk = m.direct(legs.actuators()).unwrap();
            let (s, angle) = dk.nearest(&legs.rotation).unwrap();
            assert!(angle < 1e-8, "pose {p:?} not among its own solutions ({angle})");
            assert!(s.in_workspace && s.control_law_residual.abs() < 1e-9);
            assert_eq!(dk.in_workspace_count(), 1, "{p:?}: {dk:?}");
            assert!(dk.len() + dk.complex_roots + dk.rejected_roots <= 8);
            for s in dk.solutions() {
                assert!(s.residual < kin_core::tol::ASSEMBLY_RESIDUAL);
            }
        }
    }

    #[test]
    fn tally_counts_every_pose() {
        let m = Design::default().build().unwrap();
        let t = tally_workspace(&m, 64, 1).unwrap();
        assert_eq!(t.poses(), 64);
        assert_eq!((t.found, t.errors), (64, 0));
        assert_eq!(t.one_in_workspace(), 64, "{t:?}");
        assert!(tally_workspace(&m, 0, 1).is_err() && tally_workspace(&m, usize::MAX, 1).is_err());
    }

    #[test]
    fn tracker_follows_a_path_and_flags_jumps() {
        let m = Design::default().build().unwrap();
        let params = TrackParams::default();
        let mut r = PlatformAngles::new(0.0, 0.0, m.phi_r0()).rotation();
        for k in 1..=50 {
            let t = k as f64 / 50.0;
            let p = PlatformAngles::new(0.3 * t, -0.2 * t, m.phi_r0() + 0.1 * t);
            let tracked = m.track(m.inverse(&p).unwrap().actuators(), &r, &params).unwrap();
            assert!(!tracked.step.branch_switch_suspected && !tracked.step.near_singular);
            assert!(kin_core::rotation::rotation_distance(&tracked.step.rotation, &p.rotation()) < 1e-9);
            assert!(tracked.in_workspace && tracked.control_law_residual.abs() < 1e-9);
            r = tracked.step.rotation;
        }
        // A jump of 0.5 rad in one step is reported as a suspected branch switch.
        let far = PlatformAngles::new(0.0, 0.0, m.phi_r0());
        let tracked = m.track(m.inverse(&far).unwrap().actuators(), &r, &params).unwrap();
        assert!(tracked.step.branch_switch_suspected, "{tracked:?}");
    }

    #[test]
    fn near_singular_steps_are_flagged() {
        // Tracking to the singular pose φ = 0 with φ_R = 0 (Sec. 4).
        let m = Design::default().build().unwrap();
        let p = PlatformAngles::new(0.0, 0.0, 1e-4);
        let prev = PlatformAngles::new(0.0, 0.0, 0.02).rotation();
        let params = TrackParams { max_iters: 60, tol: 1e-10, ..TrackParams::default() };
        match m.track(m.inverse(&p).unwrap().actuators(), &prev, &params) {
            Ok(t) => assert!(t.step.near_singular, "{t:?}"),
            Err(e) => assert!(matches!(e, ShoulderError::TrackerNotConverged { .. }), "{e}"),
        }
    }

    #[test]
    fn tracker_rejects_a_nan_or_non_rotation_previous_pose() {
        // Issue 10: kin-core's `residual > tol` is false for NaN, so a NaN previous rotation came
        // back as `Ok` with a NaN rotation; it is now an input error.
        let m = Design::default().build().unwrap();
        let l = m.inverse(&PlatformAngles::new(0.1, 0.0, m.phi_r0())).unwrap().actuators();
        let nan = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::from_element(f64::NAN));
        let e = m.track(l, &nan, &TrackParams::default()).unwrap_err();
        assert!(matches!(e, ShoulderError::Input(_)), "{e}");
        let scaled = Rotation3::from_matrix_unchecked(nalgebra::Matrix3::identity() * 2.0);
        assert!(m.track(l, &scaled, &TrackParams::default()).is_err());
        let forever = TrackParams { max_iters: usize::MAX, ..TrackParams::default() };
        assert!(m.track(l, &Rotation3::identity(), &forever).is_err());
    }

    #[test]
    fn bad_lengths_are_errors() {
        let m = Design::default().build().unwrap();
        // One condition, one variant: the central length is checked here, the outer ones in
        // kin-core, and both are `Input`.
        let a = m.direct([f64::NAN, 1.0, 1.0, 1.0]).unwrap_err();
        let b = m.direct([1.0, f64::NAN, 1.0, 1.0]).unwrap_err();
        assert!(matches!((&a, &b), (ShoulderError::Input(_), ShoulderError::Input(_))), "{a:?} {b:?}");
        assert!(m.direct([-0.5, 1.0, 1.0, 1.0]).is_err());
        assert!(m.direct([0.5, -1.0, 1.0, 1.0]).is_err());
        // Far too short to assemble: no solution, no error.
        assert!(m.direct([0.5, 0.01, 0.01, 0.01]).unwrap().is_empty());
    }
}
