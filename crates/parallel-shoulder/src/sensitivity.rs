//! The sensitivity norms of Eqs. (20)-(22): how much the outer legs move per radian of each
//! platform angle, the others held fixed. They are the column norms of J (Eq. 15); a norm near
//! zero means the legs barely resist a moment about that angle's axis (at φ_F = φ_A = φ_R = 0
//! δ_R vanishes, the singularity of Sec. 4).

use nalgebra::Matrix3;

/// δ_F, δ_A, δ_R of Eqs. (20)-(22), in h/rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SensitivityNorms {
    /// Eq. (20): `|dl/dφ_F|` with dφ_A = dφ_R = 0.
    pub delta_f: f64,
    /// Eq. (21): `|dl/dφ_A|` with dφ_F = dφ_R = 0.
    pub delta_a: f64,
    /// Eq. (22): `|dl/dφ_R|` with dφ_F = dφ_A = 0.
    pub delta_r: f64,
}

impl SensitivityNorms {
    /// The column norms of a Jacobian J of Eq. (15) (either [`crate::jacobian::CentralLeg`] form).
    ///
    /// Errors: an entry not finite or above 1e150 in magnitude (its square would overflow).
    #[inline]
    pub fn of(j: &Matrix3<f64>) -> crate::Result<Self> {
        kin_core::input::bounded_all("Jacobian entry", j.as_slice(), 1e150)?;
        Ok(Self::of_unchecked(j))
    }

    /// [`SensitivityNorms::of`] for a Jacobian of checked input (the sweeps).
    #[inline]
    pub(crate) fn of_unchecked(j: &Matrix3<f64>) -> Self {
        Self { delta_f: j.column(0).norm(), delta_a: j.column(1).norm(), delta_r: j.column(2).norm() }
    }

    /// `[δ_F, δ_A, δ_R]`.
    #[inline]
    pub fn to_array(self) -> [f64; 3] {
        [self.delta_f, self.delta_a, self.delta_r]
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use crate::inverse::PlatformAngles;
    use crate::jacobian::CentralLeg;
    use kin_core::tol;

    #[test]
    fn norms_are_leg_displacements_per_radian() {
        let m = Design::default().build().unwrap();
        let p = PlatformAngles::new(0.1, -0.2, -1.0);
        let (legs, j) = m.jacobian(&p, CentralLeg::Fixed).unwrap();
        let n = SensitivityNorms::of(&j).unwrap();
        // Eq. (22) by a finite difference of the leg lengths in φ_R alone.
        let h = tol::FD_STEP;
        let plus = m.outer_lengths(&PlatformAngles::new(0.1, -0.2, -1.0 + h).rotation(), legs.l0).unwrap();
        let minus = m.outer_lengths(&PlatformAngles::new(0.1, -0.2, -1.0 - h).rotation(), legs.l0).unwrap();
        let d: f64 = (0..3).map(|i| ((plus[i] - minus[i]) / (2.0 * h)).powi(2)).sum::<f64>().sqrt();
        assert!((d - n.delta_r).abs() < tol::FD_DERIVATIVE);
        // δ_R vanishes at the singular pose of Sec. 4.
        let (_, j0) = m.jacobian(&PlatformAngles::new(0.0, 0.0, 0.0), CentralLeg::Fixed).unwrap();
        assert!(SensitivityNorms::of(&j0).unwrap().delta_r < 1e-15);
    }
}
