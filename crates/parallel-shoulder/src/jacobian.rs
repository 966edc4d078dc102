//! The Jacobian of Eqs. (15)-(18), the angular-velocity map of Eq. (19) and singularity measures.
//!
//! Two forms ([`CentralLeg`]): the paper's, which differentiates Eq. (7) with the central leg
//! vector `l0 = (0, 0, l0)` held fixed (Eqs. 16-18 contain no `∂l0` term), and the total
//! derivative, which adds the motion of C through the control law l0(φ(φ_F, φ_A)) of Eqs. (13)-(14).
//! The two agree in the φ_R column (l0 does not depend on φ_R) and at φ = 0 (dl0/dφ = 0 there).

use kin_core::trig::sin_cos;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::design::Mechanism;
use crate::error::{Result, ShoulderError};
use crate::inverse::{Legs, PlatformAngles};

/// Which derivative of the outer leg lengths.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum CentralLeg {
    /// l0 held fixed, as Eqs. (16)-(18) print it.
    Fixed,
    /// l0 follows the control law of Eq. (13): the total derivative.
    ControlLaw,
}

/// Singular values of a 3x3 Jacobian and the measures built from them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditioning {
    /// Smallest singular value (h/rad); zero at a singularity.
    pub sigma_min: f64,
    /// Largest singular value (h/rad).
    pub sigma_max: f64,
}

impl Conditioning {
    /// The singular values of `j` (allocation-free SVD of a stack matrix, at most
    /// [`Conditioning::MAX_SVD_ITERATIONS`] sweeps).
    ///
    /// Errors: an entry not finite or above 1e100 in magnitude; an SVD that does not converge.
    pub fn of(j: &Matrix3<f64>) -> Result<Self> {
        kin_core::input::bounded_all("Jacobian entry", j.as_slice(), 1e100)?;
        let svd = nalgebra::SVD::try_new(*j, false, false, f64::EPSILON, Self::MAX_SVD_ITERATIONS)
            .ok_or(ShoulderError::SvdNotConverged { iterations: Self::MAX_SVD_ITERATIONS })?;
        let s = svd.singular_values;
        Ok(Self { sigma_min: s.min(), sigma_max: s.max() })
    }

    /// The sweeps the SVD of [`Conditioning::of`] may take (a 3x3 needs a handful).
    pub const MAX_SVD_ITERATIONS: usize = 1000;

    /// The 2-norm condition number σ_max / σ_min (infinite at a singularity).
    pub fn condition_number(&self) -> f64 {
        if self.sigma_min > 0.0 { self.sigma_max / self.sigma_min } else { f64::INFINITY }
    }
}

/// `sin(k φ) / sin φ` given `sin φ`, continuous at φ = 0 (where it is k).
#[inline]
fn sin_ratio(k: f64, phi: f64, sin_phi: f64) -> f64 {
    if phi.abs() < 1e-4 {
        // Taylor: k (1 + (1 - k²) φ² / 6) + O(φ⁴), below 1e-16 relative for |φ| < 1e-4.
        k * (1.0 + (1.0 - k * k) * phi * phi / 6.0)
    } else {
        sin_cos(k * phi).0 / sin_phi
    }
}

/// The matrix of Eq. (19) mapping Euler rates (φ̇_F, φ̇_A, φ̇_R) to the platform's angular velocity
/// in the base frame: its columns are `e_x`, `T_F e_y` and `T_F T_A e_z`.
///
/// Errors: a non-finite angle.
#[inline]
pub fn euler_rate_matrix(angles: &PlatformAngles) -> Result<Matrix3<f64>> {
    angles.check()?;
    Ok(euler_rate_matrix_unchecked(angles))
}

#[inline]
fn euler_rate_matrix_unchecked(angles: &PlatformAngles) -> Matrix3<f64> {
    let (sf, cf) = sin_cos(angles.phi_f);
    let (sa, ca) = sin_cos(angles.phi_a);
    Matrix3::new(1.0, 0.0, sa, 0.0, cf, -sf * ca, 0.0, sf, cf * ca)
}

impl Mechanism {
    /// The gradient of the central leg (Eqs. 13-14) with respect to (φ_F, φ_A, φ_R):
    /// `dl0/dφ · (s_F c_A, c_F s_A, 0) / sin φ`, continuous at φ = 0 where it vanishes.
    ///
    /// Errors: a non-finite angle.
    #[inline]
    pub fn central_gradient(&self, angles: &PlatformAngles) -> Result<Vector3<f64>> {
        angles.check()?;
        let (sf, cf) = sin_cos(angles.phi_f);
        let (sa, ca) = sin_cos(angles.phi_a);
        Ok(self.central_gradient_parts(sf * ca, cf * sa, sa.hypot(sf * ca), cf * ca))
    }

    /// [`Mechanism::central_gradient`] from `s_F c_A`, `c_F s_A`, `sin φ` and `cos φ`.
    #[inline]
    fn central_gradient_parts(&self, sf_ca: f64, cf_sa: f64, sin_phi: f64, cos_phi: f64) -> Vector3<f64> {
        let phi = sin_phi.atan2(cos_phi);
        let k = self.law_rate();
        // dl0/dφ = -(l0max - l0min) k sin(kφ), and dφ/dφ_F = s_F c_A / sin φ, dφ/dφ_A = c_F s_A / sin φ.
        let g = -(self.l0_max() - self.l0_min()) * k * sin_ratio(k, phi, sin_phi);
        Vector3::new(g * sf_ca, g * cf_sa, 0.0)
    }

    /// The Jacobian J = ∂(l1, l2, l3)/∂(φ_F, φ_A, φ_R) of Eq. (15), from the inverse kinematics of
    /// the same pose, in the chosen form.
    ///
    /// Eqs. (16)-(18), `∂l_i/∂φ_j = l_iᵀ (∂T/∂φ_j p_i) / l_i`, are evaluated with the identity
    /// `∂T/∂φ_j p = e_j × (T p)`, where e_j is column j of Eq. (19)'s matrix ([`euler_rate_matrix`]):
    /// the same numbers as the printed products of `∂T_F/∂φ_F T_A T_R` etc. (checked against
    /// finite differences and against `lenarcic_platform_partials` in the tests), at a third of
    /// the cost.
    #[inline]
    pub(crate) fn jacobian_of(&self, angles: &PlatformAngles, legs: &Legs, form: CentralLeg) -> Matrix3<f64> {
        let (sf, cf) = sin_cos(angles.phi_f);
        let r = legs.rotation.matrix();
        // Columns of Eq. (19)'s matrix: e_x, T_F e_y = (0, c_F, s_F), T_F T_A e_z = R e_z.
        let axes = [Vector3::x(), Vector3::new(0.0, cf, sf), r.column(2).into_owned()];
        let mut j = Matrix3::zeros();
        for i in 0..3 {
            let rp = r * self.platform_points()[i];
            let u = legs.vectors[i] / legs.lengths[i];
            for (col, e) in axes.iter().enumerate() {
                j[(i, col)] = u.dot(&e.cross(&rp));
            }
        }
        match form {
            CentralLeg::Fixed => j,
            CentralLeg::ControlLaw => self.add_central_term(j, angles, legs),
        }
    }

    /// The total-derivative Jacobian from the fixed-l0 one: `J + (l_i,z / l_i) ∂l0/∂φ_j`, the
    /// motion of C = (0, 0, l0(φ)) seen along each leg.
    #[inline]
    pub(crate) fn add_central_term(
        &self,
        fixed: Matrix3<f64>,
        angles: &PlatformAngles,
        legs: &Legs,
    ) -> Matrix3<f64> {
        let r = legs.rotation.matrix();
        // R e_z = (s_A, -s_F c_A, c_F c_A); c_F s_A = c_F R_02.
        let cf = sin_cos(angles.phi_f).1;
        let dl0 =
            self.central_gradient_parts(-r[(1, 2)], cf * r[(0, 2)], r[(0, 2)].hypot(r[(1, 2)]), r[(2, 2)]);
        let uz = Vector3::from_fn(|i, _| legs.vectors[i].z / legs.lengths[i]);
        fixed + uz * dl0.transpose()
    }

    /// Inverse kinematics and the Jacobian of a pose. Errors: a non-finite angle.
    ///
    /// ```
    /// use parallel_shoulder::{design::Design, inverse::PlatformAngles, jacobian::{CentralLeg, Conditioning}};
    /// let m = Design::default().build()?;
    /// // Eq. (15)'s J is singular at φ_F = φ_A = φ_R = 0 (Sec. 4).
    /// let (_, j) = m.jacobian(&PlatformAngles::new(0.0, 0.0, 0.0), CentralLeg::Fixed)?;
    /// assert!(Conditioning::of(&j)?.sigma_min < 1e-15);
    /// # Ok::<(), parallel_shoulder::ShoulderError>(())
    /// ```
    #[inline]
    pub fn jacobian(&self, angles: &PlatformAngles, form: CentralLeg) -> Result<(Legs, Matrix3<f64>)> {
        let legs = self.inverse(angles)?;
        let j = self.jacobian_of(angles, &legs, form);
        Ok((legs, j))
    }

    /// The platform's angular velocity (rad/s, base frame) from the outer legs' rates, Eq. (19):
    /// `ω = E J⁻¹ dl/dt` with E of [`euler_rate_matrix`].
    ///
    /// Errors: a non-finite input, or J singular (smallest singular value below 1e-12 h/rad).
    pub fn angular_velocity(
        &self,
        angles: &PlatformAngles,
        leg_rates: &Vector3<f64>,
        form: CentralLeg,
    ) -> Result<Vector3<f64>> {
        kin_core::input::finite_all("leg rate", leg_rates.as_slice())?;
        let (_, j) = self.jacobian(angles, form)?;
        const THRESHOLD: f64 = 1e-12;
        let c = Conditioning::of(&j)?;
        let inv = j.try_inverse().filter(|_| c.sigma_min >= THRESHOLD);
        match inv {
            Some(inv) => {
                let omega = euler_rate_matrix_unchecked(angles) * (inv * leg_rates);
                kin_core::input::finite_output("angular velocity", omega.as_slice())?;
                Ok(omega)
            }
            None => Err(ShoulderError::Singular { sigma_min: c.sigma_min, threshold: THRESHOLD }),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use approx::assert_relative_eq;
    use kin_core::{fd, rotation::lenarcic_platform, tol};
    use proptest::prelude::*;

    fn angles_of(x: &Vector3<f64>) -> PlatformAngles {
        PlatformAngles::new(x[0], x[1], x[2])
    }

    fn check_against_fd(m: &Mechanism, x: Vector3<f64>) {
        let p = angles_of(&x);
        let (legs, fixed) = m.jacobian(&p, CentralLeg::Fixed).unwrap();
        let num_fixed = fd::jacobian(
            |y: &Vector3<f64>| Vector3::from(m.outer_lengths(&angles_of(y).rotation(), legs.l0).unwrap()),
            &x,
            tol::FD_STEP,
        );
        assert_relative_eq!(fixed, num_fixed, epsilon = tol::FD_DERIVATIVE);
        let (_, total) = m.jacobian(&p, CentralLeg::ControlLaw).unwrap();
        let num_total = fd::jacobian(
            |y: &Vector3<f64>| Vector3::from(m.inverse(&angles_of(y)).unwrap().lengths),
            &x,
            tol::FD_STEP,
        );
        assert_relative_eq!(total, num_total, epsilon = tol::FD_DERIVATIVE);
        let num_l0 = fd::jacobian(
            |y: &Vector3<f64>| nalgebra::Vector1::new(m.inverse(&angles_of(y)).unwrap().l0),
            &x,
            tol::FD_STEP,
        );
        assert_relative_eq!(
            m.central_gradient(&p).unwrap().transpose(),
            num_l0,
            epsilon = tol::FD_DERIVATIVE
        );
    }

    #[test]
    fn both_forms_match_finite_differences() {
        let m = Design::default().build().unwrap();
        for x in [
            Vector3::new(0.2, -0.3, -1.0),
            Vector3::new(-0.4, 0.1, -1.3),
            Vector3::new(0.0, 0.35, -0.9),
            Vector3::new(1e-6, -2e-6, 0.4),
        ] {
            check_against_fd(&m, x);
        }
    }

    #[test]
    fn printed_products_equal_the_cross_product_form() {
        // Eqs. (16)-(18) literally: ∂T/∂φ_j p_i from kin-core's partials of T_F T_A T_R.
        let m = Design::default().build().unwrap();
        let p = PlatformAngles::new(0.3, -0.25, -0.8);
        let (legs, j) = m.jacobian(&p, CentralLeg::Fixed).unwrap();
        let d = kin_core::rotation::lenarcic_platform_partials(p.phi_f, p.phi_a, p.phi_r);
        for i in 0..3 {
            for col in 0..3 {
                let printed = legs.vectors[i].dot(&(d[col] * m.platform_points()[i])) / legs.lengths[i];
                assert_relative_eq!(j[(i, col)], printed, epsilon = tol::EXACT);
            }
        }
    }

    #[test]
    fn forms_agree_where_the_central_leg_is_stationary() {
        let m = Design::default().build().unwrap();
        let p = PlatformAngles::new(0.25, -0.2, -1.1);
        let (legs, fixed) = m.jacobian(&p, CentralLeg::Fixed).unwrap();
        let total = m.jacobian_of(&p, &legs, CentralLeg::ControlLaw);
        assert_relative_eq!(fixed.column(2), total.column(2), epsilon = tol::EXACT);
        assert!((fixed - total).norm() > 1e-3, "the l0 term matters away from φ = 0");
        let up = PlatformAngles::new(0.0, 0.0, -1.0);
        let (legs, fixed) = m.jacobian(&up, CentralLeg::Fixed).unwrap();
        assert_relative_eq!(fixed, m.jacobian_of(&up, &legs, CentralLeg::ControlLaw), epsilon = tol::EXACT);
    }

    #[test]
    fn singular_at_all_zero_angles() {
        let m = Design::default().build().unwrap();
        let (_, j) = m.jacobian(&PlatformAngles::new(0.0, 0.0, 0.0), CentralLeg::Fixed).unwrap();
        // The φ_R column vanishes: each leg is perpendicular to its platform point's tangent.
        assert!(j.column(2).norm() < 1e-15);
        let c = Conditioning::of(&j).unwrap();
        assert!(c.sigma_min < 1e-15 && c.condition_number() > 1e14);
        let e = m.angular_velocity(&PlatformAngles::new(0.0, 0.0, 0.0), &Vector3::x(), CentralLeg::Fixed);
        assert!(matches!(e, Err(ShoulderError::Singular { .. })));
        // The starting angle φ_R0 = -π/3 moves away from it.
        let (_, j) = m.jacobian(&PlatformAngles::new(0.0, 0.0, m.phi_r0()), CentralLeg::Fixed).unwrap();
        assert!(Conditioning::of(&j).unwrap().sigma_min > 0.1);
    }

    #[test]
    fn eq_19_is_the_angular_velocity() {
        let m = Design::default().build().unwrap();
        let x = Vector3::new(0.2, -0.15, -1.2);
        let rates = Vector3::new(0.3, -0.2, 0.5);
        for form in [CentralLeg::Fixed, CentralLeg::ControlLaw] {
            let (_, j) = m.jacobian(&angles_of(&x), form).unwrap();
            let euler_rates = j.try_inverse().unwrap() * rates;
            let omega = m.angular_velocity(&angles_of(&x), &rates, form).unwrap();
            // [ω]x = Ṙ Rᵀ along the Euler-rate direction.
            let r = |t: f64| {
                let y = x + euler_rates * t;
                *lenarcic_platform(y[0], y[1], y[2]).matrix()
            };
            let w = fd::derivative(r, 0.0, tol::FD_STEP) * r(0.0).transpose();
            assert_relative_eq!(
                omega,
                Vector3::new(w[(2, 1)], w[(0, 2)], w[(1, 0)]),
                epsilon = tol::FD_DERIVATIVE
            );
        }
    }

    proptest! {
        #[test]
        fn fd_agreement_over_the_workspace(f in -0.5..0.5f64, a in -0.5..0.5f64, r in -1.5..0.0f64) {
            let m = Design::default().build().unwrap();
            check_against_fd(&m, Vector3::new(f, a, r));
        }
    }
}
