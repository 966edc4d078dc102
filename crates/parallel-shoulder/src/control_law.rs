//! The control law of Eq. (13), its inverse, and the triangle O-C-G of Fig. 4 that it moves: the
//! central leg length l0 as a function of the platform inclination φ (Eq. 14), the distance |OG|
//! and the inclination s of the shoulder link O-G.

use core::f64::consts::{FRAC_PI_2, PI};
use kin_core::input::in_range;

use crate::design::Mechanism;
use crate::error::Result;

impl Mechanism {
    /// The central leg length of the control law, Eq. (13):
    /// `l0 = l0min + (l0max - l0min) cos(π/2 · φ/φ_max)`.
    ///
    /// It is l0max at φ = 0 and l0min at φ = φ_max, with zero slope at φ = 0 ("a smooth motion
    /// through the initial position").
    ///
    /// Errors: `phi` outside [0, π] (the inclinations of Eq. 14; beyond φ_max the law is
    /// extrapolated, as the direct kinematics needs for assemblies outside the workspace).
    #[inline]
    pub fn central_length(&self, phi: f64) -> Result<f64> {
        in_range("platform inclination phi (rad)", phi, 0.0, PI)?;
        Ok(self.central_length_unchecked(phi))
    }

    /// [`Mechanism::central_length`] for an inclination known to be in range.
    #[inline]
    pub(crate) fn central_length_unchecked(&self, phi: f64) -> f64 {
        self.l0_min() + (self.l0_max() - self.l0_min()) * kin_core::trig::sin_cos(self.law_rate() * phi).1
    }

    /// The inverse of Eq. (13) on [0, φ_max]: the inclination φ (rad) that the control law pairs
    /// with a central leg length `l0`.
    ///
    /// Errors: `l0` non-finite or outside [l0min, l0max].
    pub fn inclination_from_central_length(&self, l0: f64) -> Result<f64> {
        let (lo, hi) = (self.l0_min(), self.l0_max());
        in_range("l0", l0, lo, hi)?;
        Ok(self.phi_max() / FRAC_PI_2 * ((l0 - lo) / (hi - lo)).clamp(0.0, 1.0).acos())
    }

    /// The distance |OG| from the base centre O to the platform centre G = C + R (0, 0, a), for a
    /// central leg `l0` and a platform inclination `phi` (rad) (triangle O-C-G of Fig. 4).
    ///
    /// By construction it is h at φ = 0 with l0 = l0max and d at φ = φ_max with l0 = l0min.
    ///
    /// Errors: `l0` outside [0, [`Mechanism::max_leg_length`]] or `phi` outside [0, π].
    #[inline]
    pub fn og_distance(&self, l0: f64, phi: f64) -> Result<f64> {
        in_range("l0", l0, 0.0, self.max_leg_length())?;
        in_range("platform inclination phi (rad)", phi, 0.0, PI)?;
        let a = self.a();
        Ok((l0 * l0 + a * a + 2.0 * l0 * a * phi.cos()).sqrt())
    }

    /// The inclination s (rad) of the shoulder link O-G about z for a platform inclination `phi`
    /// (rad) under the control law of Eq. (13); s = s_max at φ = φ_max (Fig. 4).
    ///
    /// Errors: `phi` outside [0, π].
    #[inline]
    pub fn link_inclination(&self, phi: f64) -> Result<f64> {
        in_range("platform inclination phi (rad)", phi, 0.0, PI)?;
        Ok(self.link_inclination_unchecked(phi))
    }

    #[inline]
    fn link_inclination_unchecked(&self, phi: f64) -> f64 {
        let l0 = self.central_length_unchecked(phi);
        let a = self.a();
        (a * phi.sin()).atan2(l0 + a * phi.cos())
    }

    /// The platform inclination φ (rad, in [0, φ_max]) whose link inclination
    /// [`Mechanism::link_inclination`] is `s` (rad), by bisection (s(φ) increases on [0, φ_max]).
    ///
    /// Errors: `s` non-finite or outside [0, s_max].
    pub fn inclination_from_link(&self, s: f64) -> Result<f64> {
        let s_max = self.link_inclination_unchecked(self.phi_max());
        in_range("link inclination s (rad)", s, 0.0, s_max)?;
        let (mut lo, mut hi) = (0.0, self.phi_max());
        // 60 halvings bring the bracket of width < π/2 below 1e-18 rad.
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.link_inclination_unchecked(mid) < s {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        Ok(0.5 * (lo + hi))
    }
}
