//! Every assembly of a three-leg spherical parallel wrist, and a Newton tracker.
//!
//! A platform turns about a fixed centre O; leg i joins base point `b_i` to platform point
//! `R p_i` (both relative to O, `b_i` in the base frame, `p_i` in the platform frame) and has
//! length `l_i`. This is the central problem of both parallel mechanisms of the workspace:
//! Lenarčič et al.'s shoulder once the central leg fixes the centre C (Eq. 7), and Suh et al.'s
//! shoulder, whose centre is the spherical joint (Sec. IV-A).
//!
//! ## The eighth-degree univariate
//! `|R p_i - b_i|² = l_i²` is linear in R: `b_iᵀ R p_i = k_i` with
//! `k_i = (|p_i|² + |b_i|² - l_i²) / 2`. Every R satisfying leg 1 can be written
//! `R = Rot(e, α) M Rot(f, γ)` with `e = b_1/|b_1|`, `f = p_1/|p_1|` and a fixed M whose tilt
//! `cos β = k_1 / (|b_1| |p_1|)` is set by leg 1. Legs 2 and 3 then read
//! `A_i(α) cos γ + B_i(α) sin γ + C_i(α) = 0` with A, B, C linear in (1, cos α, sin α).
//! Eliminating γ (`(B_1C_2 - C_1B_2)² + (A_2C_1 - A_1C_2)² = (A_1B_2 - B_1A_2)²`) and putting
//! `x = tan(α/2)` gives a polynomial of degree 8 in x, the univariate of Innocenti and
//! Parenti-Castelli (1993) for the general fully parallel spherical wrist: at most eight real
//! assemblies. Every real root gives one rotation, which is polished by Newton's method and
//! certified by its length residual.

use nalgebra::{Matrix3, Rotation3, Unit, Vector3};

use crate::error::{KinError, Result};
use crate::input;
use crate::poly;

mod univariate;
use crate::rotation::rotation_distance;

/// The geometry of a three-leg spherical wrist.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ThreeLegSpherical {
    /// Base attachment points relative to the centre, base frame.
    pub base: [Vector3<f64>; 3],
    /// Platform attachment points relative to the centre, platform frame.
    pub platform: [Vector3<f64>; 3],
}

/// One assembly (solution of the direct kinematics).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Assembly {
    /// The platform rotation.
    pub rotation: Rotation3<f64>,
    /// `max_i |l_i(R) - l_i|`, in the length unit.
    pub residual: f64,
}

/// Up to eight assemblies, with what the univariate said.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Assemblies {
    items: [Assembly; 8],
    len: usize,
    /// Roots of the univariate that are not real (each a complex assembly).
    pub complex_roots: usize,
    /// Real roots that did not certify (residual above tolerance after polishing).
    pub rejected_roots: usize,
    /// The univariate's coefficients in x = tan(α/2), lowest first.
    pub univariate: [f64; 9],
}

impl Assemblies {
    /// The certified real assemblies.
    pub fn as_slice(&self) -> &[Assembly] {
        &self.items[..self.len]
    }
    /// How many.
    pub fn len(&self) -> usize {
        self.len
    }
    /// Whether there is none (the lengths are not assemblable).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
    /// The assembly nearest `r` (geodesic angle), with that angle.
    pub fn nearest(&self, r: &Rotation3<f64>) -> Option<(usize, f64)> {
        self.as_slice()
            .iter()
            .enumerate()
            .map(|(i, a)| (i, rotation_distance(&a.rotation, r)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
    }
    fn empty() -> Self {
        let empty = Assembly { rotation: Rotation3::identity(), residual: f64::INFINITY };
        Self { items: [empty; 8], len: 0, complex_roots: 0, rejected_roots: 0, univariate: [0.0; 9] }
    }
    fn push(&mut self, a: Assembly) -> bool {
        if self.len < 8 && self.as_slice().iter().all(|b| rotation_distance(&a.rotation, &b.rotation) > 1e-7)
        {
            self.items[self.len] = a;
            self.len += 1;
            true
        } else {
            false
        }
    }
}

/// Settings of the Newton tracker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackParams {
    /// Newton iterations at most.
    pub max_iters: usize,
    /// Accept when the length residual is below this (length unit).
    pub tol: f64,
    /// A converged step turning the platform by more than this (rad) is flagged as a suspected
    /// branch switch.
    pub max_step: f64,
    /// A converged pose whose leg Jacobian's Hadamard ratio is below this is flagged near-singular.
    pub min_conditioning: f64,
}

/// Largest coordinate or leg length accepted (in the caller's length unit): far beyond any
/// mechanism, small enough that squared lengths and the octic's coefficients (degree 8 in
/// squared lengths' products) stay finite.
pub const MAX_LENGTH: f64 = 1e9;

/// Largest `TrackParams::max_iters`.
pub const MAX_TRACK_ITERS: usize = 10_000;

/// The error of a point's coordinate check, with the leg's index in place of the coordinate's.
fn at_leg(e: crate::InputError, leg: usize) -> crate::InputError {
    match e {
        crate::InputError::NonFinite { name, value, .. } => {
            crate::InputError::NonFinite { name, index: input::At(Some(leg)), value }
        }
        crate::InputError::OutOfRange { name, value, min, max, .. } => {
            crate::InputError::OutOfRange { name, index: input::At(Some(leg)), value, min, max }
        }
        other => other,
    }
}

impl TrackParams {
    /// Checks the settings: `max_iters` in `[1, MAX_TRACK_ITERS]`, `tol` in `(0, 1]`, `max_step`
    /// in `[0, π]`, `min_conditioning` in `[0, 1]`.
    pub fn check(&self) -> crate::input::Result<()> {
        input::count("max_iters", self.max_iters, 1, MAX_TRACK_ITERS)?;
        input::positive("tol (length unit)", self.tol, 1.0)?;
        input::in_range("max_step (rad)", self.max_step, 0.0, core::f64::consts::PI)?;
        input::in_range("min_conditioning", self.min_conditioning, 0.0, 1.0)?;
        Ok(())
    }
}

impl Default for TrackParams {
    fn default() -> Self {
        Self { max_iters: 20, tol: 1e-12, max_step: 0.25, min_conditioning: 1e-3 }
    }
}

/// One step of the tracker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackStep {
    /// The new rotation.
    pub rotation: Rotation3<f64>,
    /// Newton iterations used.
    pub iterations: usize,
    /// Final length residual.
    pub residual: f64,
    /// Angle (rad) between the previous and the new rotation.
    pub step_angle: f64,
    /// The Hadamard ratio `|det J| / Π |row_i|` of the leg Jacobian at the new pose: 1 when the
    /// rows are orthogonal, 0 at a singularity (cheaper than `σ_min / σ_max`, same zeros).
    pub conditioning: f64,
    /// `step_angle > max_step`: the solution may be on another assembly branch.
    pub branch_switch_suspected: bool,
    /// `conditioning < min_conditioning`.
    pub near_singular: bool,
}

/// `|det J| / Π |row_i|`, in [0, 1] by Hadamard's inequality.
#[inline]
pub fn hadamard_ratio(j: &Matrix3<f64>) -> f64 {
    let rows = j.row(0).norm() * j.row(1).norm() * j.row(2).norm();
    if rows > 0.0 { (j.determinant().abs() / rows).min(1.0) } else { 0.0 }
}

#[inline]
pub(crate) fn rot(axis: &Vector3<f64>, angle: f64) -> Rotation3<f64> {
    Rotation3::from_axis_angle(&Unit::new_unchecked(*axis), angle)
}

/// A unit vector perpendicular to the unit vector `f`.
pub(crate) fn perpendicular(f: &Vector3<f64>) -> Vector3<f64> {
    let t = if f.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    f.cross(&t).normalize()
}

impl ThreeLegSpherical {
    /// A wrist from its attachment points; all finite, and leg 1's points away from the centre.
    pub fn new(base: [Vector3<f64>; 3], platform: [Vector3<f64>; 3]) -> Result<Self> {
        for (i, v) in base.iter().enumerate() {
            input::bounded_all("base attachment point (length unit)", v.as_slice(), MAX_LENGTH)
                .map_err(|e| at_leg(e, i))?;
        }
        for (i, v) in platform.iter().enumerate() {
            input::bounded_all("platform attachment point (length unit)", v.as_slice(), MAX_LENGTH)
                .map_err(|e| at_leg(e, i))?;
        }
        if base[0].norm() < 1e-12 || platform[0].norm() < 1e-12 {
            return Err(KinError::Degenerate("leg 1 is attached at the rotation centre"));
        }
        Ok(Self { base, platform })
    }

    /// The leg lengths `|R p_i - b_i|` (the inverse kinematics).
    #[inline]
    pub fn lengths(&self, r: &Rotation3<f64>) -> [f64; 3] {
        core::array::from_fn(|i| (r * self.platform[i] - self.base[i]).norm())
    }

    /// The leg Jacobian `∂l/∂ω` at `r`: row i maps the platform's angular velocity ω (base frame)
    /// to `dl_i/dt = ((R p_i) × (R p_i - b_i))ᵀ ω / l_i`.
    #[inline]
    pub fn jacobian(&self, r: &Rotation3<f64>) -> Matrix3<f64> {
        let mut j = Matrix3::zeros();
        for i in 0..3 {
            let rp = r * self.platform[i];
            let leg = rp - self.base[i];
            let l = leg.norm();
            let row = if l > 0.0 { rp.cross(&leg) / l } else { Vector3::zeros() };
            j.set_row(i, &row.transpose());
        }
        j
    }

    fn check_lengths(lengths: &[f64; 3]) -> Result<()> {
        for (i, &l) in lengths.iter().enumerate() {
            input::in_range_at("leg length (length unit)", i, l, 0.0, MAX_LENGTH)?;
        }
        Ok(())
    }

    /// Newton on the leg lengths with left increments `R <- exp(δ) R`; returns the rotation, the
    /// iterations and the final residual `max_i |l_i(R) - l_i|`.
    fn newton(
        &self,
        r0: Rotation3<f64>,
        lengths: &[f64; 3],
        max_iters: usize,
        tol: f64,
    ) -> (Rotation3<f64>, usize, f64) {
        let mut r = r0;
        let mut it = 0;
        loop {
            // One pass gives the residual and the Jacobian rows ((R p_i) × leg_i / l_i).
            let mut j = Matrix3::zeros();
            let mut res = Vector3::zeros();
            for i in 0..3 {
                let rp = r * self.platform[i];
                let leg = rp - self.base[i];
                let l = leg.norm();
                res[i] = l - lengths[i];
                let row = if l > 0.0 { rp.cross(&leg) / l } else { Vector3::zeros() };
                j.set_row(i, &row.transpose());
            }
            let residual = res.amax();
            if residual <= tol || it >= max_iters || !residual.is_finite() {
                return (r, it, residual);
            }
            it += 1;
            let Some(delta) = j.lu().solve(&(-res)) else { return (r, it, residual) };
            let angle = delta.norm();
            if !angle.is_finite() {
                return (r, it, residual);
            }
            // Limit the step to keep Newton in its basin.
            let delta = if angle > 0.5 { delta * (0.5 / angle) } else { delta };
            r = Rotation3::new(delta) * r;
        }
    }

    /// Every real assembly for the leg lengths `lengths` (the direct kinematics, complete).
    ///
    /// Errors: a length that is NaN, infinite or negative; a degenerate design whose univariate
    /// vanishes identically (a continuum of assemblies). Unassemblable lengths give an empty set.
    ///
    /// ```
    /// use kin_core::spherical::ThreeLegSpherical;
    /// use kin_core::rotation::{zyx, rotation_distance};
    /// use nalgebra::Vector3;
    /// let w = ThreeLegSpherical::new(
    ///     [Vector3::new(1.0, 0.0, -1.0), Vector3::new(-0.5, 0.9, -1.0), Vector3::new(-0.5, -0.9, -1.0)],
    ///     [Vector3::new(0.5, 0.1, 0.3), Vector3::new(-0.3, 0.4, 0.3), Vector3::new(-0.2, -0.5, 0.3)],
    /// ).unwrap();
    /// let r = zyx(0.3, -0.2, 0.1);
    /// let all = w.solve_all(w.lengths(&r)).unwrap();
    /// assert!(all.nearest(&r).unwrap().1 < 1e-9);
    /// ```
    pub fn solve_all(&self, lengths: [f64; 3]) -> Result<Assemblies> {
        Self::check_lengths(&lengths)?;
        let mut out = Assemblies::empty();
        // Step 1: leg 1 fixes the tilt β between the axes e and f.
        let Some(leg1) = univariate::LegOne::new(self, &lengths) else {
            return Ok(out); // leg 1 alone cannot reach
        };
        // Step 2: the octic in x = tan(α/2), for a shift of α that keeps its degree.
        let octic = univariate::Octic::with_good_shift(self, &leg1)?;
        out.univariate = octic.poly;
        octic.check_not_identically_zero()?;
        // Steps 3 and 4: each real root gives γ from legs 2 and 3, then Newton certifies it.
        let roots = poly::roots(&octic.poly)?;
        let length_scale = lengths.iter().fold(1.0f64, |s, &l| s.max(l));
        let tol = crate::tol::ASSEMBLY_RESIDUAL * length_scale;
        for z in roots.as_slice() {
            if z.im.abs() > 1e-6 * (1.0 + z.re.abs()) {
                out.complex_roots += 1;
                continue;
            }
            if !self.certify_root(&leg1, &octic, z.re, &lengths, tol, &mut out) {
                out.rejected_roots += 1;
            }
        }
        Ok(out)
    }

    /// Step 4 of [`Self::solve_all`]: the rotations of the real root `x`, polished by Newton and
    /// kept when their residual is at most `tol`. Returns whether any was kept.
    fn certify_root(
        &self,
        leg1: &univariate::LegOne,
        octic: &univariate::Octic,
        x: f64,
        lengths: &[f64; 3],
        tol: f64,
        out: &mut Assemblies,
    ) -> bool {
        let alpha = 2.0 * x.atan();
        let mut found = false;
        for g in octic.gammas(x).into_iter().filter(|g| g.is_finite()) {
            let r = rot(&leg1.e, alpha) * octic.m_eff * rot(&leg1.f, g);
            let (r, _, residual) = self.newton(r, lengths, 6, 0.1 * tol);
            if residual <= tol {
                out.push(Assembly { rotation: r, residual });
                found = true;
            }
        }
        found
    }

    /// Follows the assembly of `previous` to the new lengths by Newton's method.
    ///
    /// Errors: bad lengths, or no convergence within `params.max_iters` (the lengths may be
    /// unassemblable near `previous`, or the path crossed a singularity).
    pub fn track(
        &self,
        lengths: [f64; 3],
        previous: &Rotation3<f64>,
        params: &TrackParams,
    ) -> Result<TrackStep> {
        Self::check_lengths(&lengths)?;
        params.check()?;
        input::finite_all("previous rotation", previous.matrix().as_slice())?;
        let (r, iterations, residual) = self.newton(*previous, &lengths, params.max_iters, params.tol);
        // A NaN residual fails: only a residual at or below the bound converges.
        let converged = residual <= params.tol.max(1e-12) * 10.0;
        if !converged || !r.matrix().iter().all(|x| x.is_finite()) {
            return Err(KinError::NotConverged { what: "spherical-wrist tracker", iterations, residual });
        }
        let conditioning = hadamard_ratio(&self.jacobian(&r));
        let step_angle = rotation_distance(previous, &r);
        Ok(TrackStep {
            rotation: r,
            iterations,
            residual,
            step_angle,
            conditioning,
            branch_switch_suspected: step_angle > params.max_step,
            near_singular: conditioning < params.min_conditioning,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fd;
    use crate::so3::random_rotation;

    fn wrist() -> ThreeLegSpherical {
        ThreeLegSpherical::new(
            [Vector3::new(1.0, 0.0, -1.0), Vector3::new(-0.5, 0.9, -1.1), Vector3::new(-0.6, -0.8, -0.9)],
            [Vector3::new(0.5, 0.1, 0.3), Vector3::new(-0.3, 0.4, 0.35), Vector3::new(-0.2, -0.5, 0.25)],
        )
        .unwrap()
    }

    #[test]
    fn jacobian_matches_finite_differences() {
        let w = wrist();
        let r = random_rotation(1, 2).to_rotation_matrix();
        let j = w.jacobian(&r);
        let num = fd::jacobian(
            |d: &Vector3<f64>| Vector3::from(w.lengths(&(Rotation3::new(*d) * r))),
            &Vector3::zeros(),
            1e-6,
        );
        assert!((j - num).norm() < 1e-8, "{j} vs {num}");
    }

    #[test]
    fn every_random_pose_is_found_from_its_own_lengths() {
        let w = wrist();
        let mut counts = [0usize; 9];
        for i in 0..2000 {
            let r = random_rotation(5, i).to_rotation_matrix();
            let all = w.solve_all(w.lengths(&r)).unwrap();
            counts[all.len()] += 1;
            let (_, d) = all.nearest(&r).unwrap();
            assert!(d < 1e-8, "pose {i} missed by {d}: {} found", all.len());
            // Complex roots of the real octic come in conjugate pairs.
            assert_eq!(all.complex_roots % 2, 0, "{} complex roots", all.complex_roots);
            assert!(all.complex_roots + all.len() <= 8);
        }
        // Solutions come in even numbers generically (real roots of a real octic pair with complex ones).
        assert!(counts[8] + counts[6] + counts[4] + counts[2] > 1900, "{counts:?}");
    }

    #[test]
    fn unassemblable_and_bad_lengths() {
        let w = wrist();
        assert!(w.solve_all([10.0, 10.0, 10.0]).unwrap().is_empty());
        assert!(w.solve_all([f64::NAN, 1.0, 1.0]).is_err());
        assert!(w.solve_all([-1.0, 1.0, 1.0]).is_err());
        assert!(ThreeLegSpherical::new([Vector3::zeros(); 3], [Vector3::x(); 3]).is_err());
    }

    #[test]
    fn tracker_follows_a_path_and_flags_jumps() {
        let w = wrist();
        let mut prev = crate::rotation::zyx(0.1, 0.2, -0.1);
        for k in 1..50 {
            let t = k as f64 * 0.01;
            let target = crate::rotation::zyx(0.1 + t, 0.2 - t, -0.1 + 0.5 * t);
            let step = w.track(w.lengths(&target), &prev, &TrackParams::default()).unwrap();
            assert!(rotation_distance(&step.rotation, &target) < 1e-9);
            assert!(!step.branch_switch_suspected);
            prev = step.rotation;
        }
    }
}
