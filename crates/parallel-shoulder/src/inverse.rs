//! Inverse kinematics, Eqs. (7)-(14): platform orientation to the four leg lengths.

use kin_core::rotation::{EulerXyz, lenarcic_platform};
use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use crate::design::Mechanism;
use crate::error::Result;
use kin_core::input::finite;

/// The platform's external coordinates (φ_F, φ_A, φ_R) of Eq. (11), in radians:
/// `R = T_F T_A T_R = Rx(φ_F) Ry(φ_A) Rz(φ_R)` ([`lenarcic_platform`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlatformAngles {
    /// Flexion-extension φ_F, about x (rad).
    pub phi_f: f64,
    /// Abduction-adduction φ_A, about y (rad).
    pub phi_a: f64,
    /// Shoulder rotation φ_R, about z (rad); it includes the starting angle φ_R0.
    pub phi_r: f64,
}

impl PlatformAngles {
    /// The angles (φ_F, φ_A, φ_R) in radians.
    #[inline]
    pub fn new(phi_f: f64, phi_a: f64, phi_r: f64) -> Self {
        Self { phi_f, phi_a, phi_r }
    }

    /// `T_F T_A T_R`, Eq. (11).
    #[inline]
    pub fn rotation(&self) -> Rotation3<f64> {
        lenarcic_platform(self.phi_f, self.phi_a, self.phi_r)
    }

    /// The angles of a rotation (φ_A in [-π/2, π/2]), through kin-core's [`EulerXyz`].
    #[inline]
    pub fn from_rotation(r: &Rotation3<f64>) -> Self {
        let e = EulerXyz::from_rotation(r);
        Self { phi_f: e.x, phi_a: e.y, phi_r: e.z }
    }

    /// The platform inclination φ = arccos(cos φ_F cos φ_A), Eq. (14): the angle between the
    /// platform normal `R e_z = (s_A, -s_F c_A, c_F c_A)` and the base z axis.
    #[inline]
    pub fn inclination(&self) -> f64 {
        // atan2 of the normal's horizontal and vertical parts avoids acos's cancellation near 0.
        let (sa, ca) = self.phi_a.sin_cos();
        let (sf, cf) = self.phi_f.sin_cos();
        sa.hypot(sf * ca).atan2(cf * ca)
    }

    /// The angles as an array `[φ_F, φ_A, φ_R]`.
    #[inline]
    pub fn to_array(self) -> [f64; 3] {
        [self.phi_f, self.phi_a, self.phi_r]
    }

    /// Checks that every angle is finite.
    pub fn check(&self) -> Result<()> {
        finite("phi_F (rad)", self.phi_f)?;
        finite("phi_A (rad)", self.phi_a)?;
        finite("phi_R (rad)", self.phi_r)?;
        Ok(())
    }
}

/// The legs of one pose: the vectors of Eq. (7), the lengths of Eq. (12) and the central leg of
/// Eq. (13).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Legs {
    /// The platform rotation `T_F T_A T_R`.
    pub rotation: Rotation3<f64>,
    /// The inclination φ of Eq. (14) (rad).
    pub phi: f64,
    /// The central leg length l0 of Eq. (13); the central leg vector is (0, 0, l0).
    pub l0: f64,
    /// The outer leg vectors l_i = l0 + R p_i - b_i of Eq. (7), from b_i to the platform joint.
    pub vectors: [Vector3<f64>; 3],
    /// The outer leg lengths l_i of Eq. (12).
    pub lengths: [f64; 3],
}

impl Legs {
    /// The four actuator lengths `[l0, l1, l2, l3]`.
    #[inline]
    pub fn actuators(&self) -> [f64; 4] {
        [self.l0, self.lengths[0], self.lengths[1], self.lengths[2]]
    }

    /// The centre of the spherical joint C = (0, 0, l0).
    #[inline]
    pub fn centre(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.l0)
    }
}

impl Mechanism {
    /// Inverse kinematics, Eqs. (7)-(14): the leg vectors and the four lengths of a pose.
    ///
    /// Allocation-free. Errors: a non-finite angle.
    ///
    /// ```
    /// use parallel_shoulder::{design::Design, inverse::PlatformAngles};
    /// let m = Design::default().build()?;
    /// let legs = m.inverse(&PlatformAngles::new(0.0, 0.0, 0.0))?;
    /// // Upright, the central leg is at its longest (Eq. 13) and the outer legs are equal.
    /// assert!((legs.l0 - m.l0_max()).abs() < 1e-15);
    /// assert!((legs.lengths[0] - legs.lengths[2]).abs() < 1e-14);
    /// # Ok::<(), parallel_shoulder::ShoulderError>(())
    /// ```
    #[inline]
    pub fn inverse(&self, angles: &PlatformAngles) -> Result<Legs> {
        angles.check()?;
        Ok(self.inverse_unchecked(angles))
    }

    /// The four actuator lengths `[l0, l1, l2, l3]` of a pose (Eqs. 7, 12-14), without the leg
    /// vectors: the controller's inverse kinematics. Errors: a non-finite angle.
    #[inline]
    pub fn actuator_lengths(&self, angles: &PlatformAngles) -> Result<[f64; 4]> {
        angles.check()?;
        Ok(self.inverse_unchecked(angles).actuators())
    }

    /// [`Mechanism::inverse`] without the finiteness check (for sweeps over generated angles).
    #[inline]
    pub(crate) fn inverse_unchecked(&self, angles: &PlatformAngles) -> Legs {
        let rotation = angles.rotation();
        let m = rotation.matrix();
        // Eq. (14): cos φ = c_F c_A is R's (2, 2) entry. acos loses digits of φ near 0, where
        // Eq. (13) is flat (dl0/dφ = 0), so l0 keeps full precision.
        let phi = kin_core::trig::acos(m[(2, 2)].clamp(-1.0, 1.0));
        let l0 = self.central_length_unchecked(phi);
        let c = Vector3::new(0.0, 0.0, l0);
        let (b, p) = (self.base_points(), self.platform_points());
        // Eq. (7). Array literals, not `[0, 1, 2].map`: the map's closure was left out of line
        // (three calls and a spill of the vectors, 9% of the inverse kinematics; perf, issue 12).
        let leg = |i: usize| c + m * p[i] - b[i];
        let vectors = [leg(0), leg(1), leg(2)];
        // Eq. (12).
        let lengths = [vectors[0].norm(), vectors[1].norm(), vectors[2].norm()];
        Legs { rotation, phi, l0, vectors, lengths }
    }

    /// The outer leg lengths of Eq. (12) for a rotation `r` about a centre C = (0, 0, `l0`), with
    /// no control law: the map the direct kinematics inverts.
    ///
    /// Errors: `l0` outside [0, [`Mechanism::max_leg_length`]]; `r` not finite.
    pub fn outer_lengths(&self, r: &Rotation3<f64>, l0: f64) -> Result<[f64; 3]> {
        kin_core::input::in_range("l0", l0, 0.0, self.max_leg_length())?;
        kin_core::input::bounded_all("rotation matrix entry", r.matrix().as_slice(), 1.0 + 1e-6)?;
        Ok(self.outer_lengths_unchecked(r, l0))
    }

    /// [`Mechanism::outer_lengths`] for checked input.
    #[inline]
    pub(crate) fn outer_lengths_unchecked(&self, r: &Rotation3<f64>, l0: f64) -> [f64; 3] {
        let c = Vector3::new(0.0, 0.0, l0);
        let (b, p) = (self.base_points(), self.platform_points());
        let length = |i: usize| (c + r * p[i] - b[i]).norm();
        [length(0), length(1), length(2)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use approx::assert_relative_eq;
    use kin_core::tol;
    use proptest::prelude::*;

    #[test]
    fn eq_14_matches_acos_form() {
        for &(f, a) in &[(0.1, 0.2), (-0.4, 0.3), (0.0, -0.5), (0.5, 0.0)] {
            let p = PlatformAngles::new(f, a, 0.7);
            assert_relative_eq!(p.inclination(), (f64::cos(f) * f64::cos(a)).acos(), epsilon = tol::EXACT);
            let m = Design::default().build().unwrap();
            assert_relative_eq!(m.inverse(&p).unwrap().phi, p.inclination(), epsilon = 1e-12);
        }
    }

    #[test]
    fn control_law_end_points_and_inverse() {
        let m = Design::default().build().unwrap();
        assert_relative_eq!(m.central_length(0.0).unwrap(), m.l0_max(), epsilon = tol::EXACT);
        assert_relative_eq!(m.central_length(m.phi_max()).unwrap(), m.l0_min(), epsilon = tol::EXACT);
        for k in 0..=20 {
            let phi = m.phi_max() * k as f64 / 20.0;
            let back = m.inclination_from_central_length(m.central_length(phi).unwrap()).unwrap();
            assert_relative_eq!(back, phi, epsilon = 1e-7); // acos loses half the digits at φ = 0
        }
        assert!(m.inclination_from_central_length(m.l0_max() + 1e-3).is_err());
        assert!(m.inclination_from_central_length(f64::INFINITY).is_err());
    }

    #[test]
    fn eq_7_by_hand_upright() {
        // φ = 0: l_1 = (0, r_P - r_B, l0max + a), so l_1 = sqrt((4/17)^2 + h^2) in units of h.
        let m = Design::default().build().unwrap();
        let legs = m.inverse(&PlatformAngles::new(0.0, 0.0, 0.0)).unwrap();
        assert_relative_eq!(legs.vectors[0], Vector3::new(0.0, -4.0 / 17.0, 1.0), epsilon = tol::EXACT);
        assert_relative_eq!(legs.lengths[1], (1.0 + (4.0f64 / 17.0).powi(2)).sqrt(), epsilon = tol::EXACT);
    }

    #[test]
    fn non_finite_angles_are_errors() {
        let m = Design::default().build().unwrap();
        let e = m.inverse(&PlatformAngles::new(0.0, f64::NAN, 0.0)).unwrap_err();
        assert!(e.to_string().contains("phi_A"), "{e}");
    }

    proptest! {
        #[test]
        fn platform_points_land_at_leg_ends(f in -0.6..0.6f64, a in -0.6..0.6f64, r in -3.0..3.0f64) {
            let m = Design::default().build().unwrap();
            let legs = m.inverse(&PlatformAngles::new(f, a, r)).unwrap();
            for i in 0..3 {
                let end = m.base_points()[i] + legs.vectors[i];
                let expected = legs.centre() + legs.rotation * m.platform_points()[i];
                prop_assert!((end - expected).norm() < tol::EXACT);
            }
            prop_assert_eq!(m.outer_lengths(&legs.rotation, legs.l0).unwrap(), legs.lengths);
            prop_assert_eq!(m.actuator_lengths(&PlatformAngles::new(f, a, r)).unwrap(), legs.actuators());
            let back = PlatformAngles::from_rotation(&legs.rotation);
            prop_assert!((back.phi_f - f).abs() < tol::ROUND_TRIP && (back.phi_a - a).abs() < tol::ROUND_TRIP);
        }
    }
}
