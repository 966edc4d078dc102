//! The shoulder's inverse kinematics (Sec. III-B): actuator lengths from a rotation.
//!
//! `S_i = R_e^s(ψ, θ, φ) r_i^e - r_i^s`, `d_Si = |S_i|`. The shoulder is exactly the three-leg
//! spherical parallel wrist of [`kin_core::spherical::ThreeLegSpherical`] with base points `r_i^s`
//! and platform points `r_i^e`.
//!
//! ## Which Euler matrix
//! The text defines `R_e^s(ψ, θ, φ)` as "the elbow frame seen from the shoulder frame ... as a
//! function of ZYX Euler angles" and applies it to e-coordinates; the matrix printed in Sec. IV-A
//! is the transpose of `Rz(ψ) Ry(θ) Rx(φ)` ([`kin_core::rotation::suh_zyx_printed`]), i.e. `R_s^e`.
//! We take the standard [`kin_core::rotation::zyx`] ([`EulerConvention::Zyx`]) as `R_e^s`. None of
//! the paper's numbers tells the two apart: Fig. 8's ambiguity (equal lengths <-> a turn
//! `(±ψ, 0, 0)` about z) holds in both, the Haar fraction of Algorithm 1 is the same (inversion
//! preserves the Haar measure) and the simulation cases are given as lengths. The printed matrix
//! is kept as [`EulerConvention::Printed`] for users who enter the paper's angles.

use nalgebra::{Rotation3, Vector3};
use serde::{Deserialize, Serialize};

use kin_core::rotation::{EulerZyx, suh_zyx_printed, zyx};
use kin_core::spherical::ThreeLegSpherical;

use kin_core::input;

use crate::design::{ShoulderDesign, Stroke};
use crate::error::{ArmError, Result, check_rotation};
use crate::revolute::MAX_ANGLE_RAD;

/// How Euler angles (ψ, θ, φ) are turned into `R_e^s`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case")]
pub enum EulerConvention {
    /// `Rz(ψ) Ry(θ) Rx(φ)`, the standard ZYX: the crate's choice.
    #[default]
    Zyx,
    /// The matrix as printed in Sec. IV-A, `(Rz(ψ) Ry(θ) Rx(φ))ᵀ`.
    Printed,
}

impl EulerConvention {
    /// The rotation `R_e^s` of the angles (rad). Errors: an angle not finite or beyond ±1e6 rad.
    pub fn rotation(self, psi: f64, theta: f64, phi: f64) -> Result<Rotation3<f64>> {
        for (name, v) in [("psi (rad)", psi), ("theta (rad)", theta), ("phi (rad)", phi)] {
            input::in_range(name, v, -MAX_ANGLE_RAD, MAX_ANGLE_RAD)?;
        }
        Ok(match self {
            EulerConvention::Zyx => zyx(psi, theta, phi),
            EulerConvention::Printed => suh_zyx_printed(psi, theta, phi),
        })
    }

    /// The angles (ψ, θ, φ) (rad) of a rotation, θ in [-π/2, π/2]. Errors: a matrix entry
    /// that is not finite.
    pub fn angles(self, r: &Rotation3<f64>) -> Result<EulerZyx> {
        check_rotation("rotation matrix entries", r)?;
        Ok(match self {
            EulerConvention::Zyx => EulerZyx::from_rotation(r),
            EulerConvention::Printed => EulerZyx::from_suh_printed(r),
        })
    }
}

/// The shoulder: the spherical wrist and the actuators' stroke (built from a validated design
/// by [`Shoulder::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shoulder {
    legs: ThreeLegSpherical,
    stroke: Stroke,
}

/// Names of the shoulder actuators, for messages.
pub const SHOULDER_ACTUATORS: [&str; 3] = ["S1", "S2", "S3"];

impl Shoulder {
    /// The shoulder of a design (validated first, [`ShoulderDesign::validate`]).
    pub fn new(d: &ShoulderDesign) -> Result<Self> {
        d.validate()?;
        Ok(Self { legs: ThreeLegSpherical::new(d.base_mm, d.platform_mm)?, stroke: d.stroke })
    }

    /// The three-leg spherical wrist (base `r_i^s`, platform `r_i^e`, mm).
    pub fn legs(&self) -> &ThreeLegSpherical {
        &self.legs
    }

    /// The stroke of each actuator.
    pub fn stroke(&self) -> Stroke {
        self.stroke
    }

    /// `(d_S1, d_S2, d_S3) = |R r_i^e - r_i^s|` (mm) for `R = R_e^s`: Sec. III-B's
    /// `S_i = R_e^s r_i^e - r_i^s`. Allocation-free; no stroke check.
    ///
    /// ```
    /// use actuated_arm::{design::Design, shoulder::Shoulder};
    /// let s = Shoulder::new(&Design::default().shoulder).unwrap();
    /// let l = s.lengths(&nalgebra::Rotation3::identity());
    /// assert!((l[0] - 226.11).abs() < 0.01); // sqrt(165² + 154.6²)
    /// ```
    ///
    /// Unchecked (NaN in, NaN out; the kernel of Algorithm 1's sweep): [`Self::try_lengths`]
    /// checks the rotation first.
    #[inline]
    pub fn lengths(&self, r: &Rotation3<f64>) -> [f64; 3] {
        self.legs.lengths(r)
    }

    /// [`Self::lengths`], checked: `r` a rotation (finite, orthonormal to 1e-9).
    pub fn try_lengths(&self, r: &Rotation3<f64>) -> Result<[f64; 3]> {
        check_rotation("rotation matrix entries", r)?;
        let l = self.lengths(r);
        crate::error::finite_output("shoulder lengths (mm)", &l)?;
        Ok(l)
    }

    /// The lengths for Euler angles (rad) in a named convention (checked as
    /// [`EulerConvention::rotation`]).
    pub fn lengths_euler(
        &self,
        convention: EulerConvention,
        psi: f64,
        theta: f64,
        phi: f64,
    ) -> Result<[f64; 3]> {
        Ok(self.lengths(&convention.rotation(psi, theta, phi)?))
    }

    /// The actuator vectors `S_i` (mm, shoulder frame), checked as [`Self::try_lengths`].
    pub fn vectors(&self, r: &Rotation3<f64>) -> Result<[Vector3<f64>; 3]> {
        check_rotation("rotation matrix entries", r)?;
        Ok(core::array::from_fn(|i| r * self.legs.platform[i] - self.legs.base[i]))
    }

    /// Whether all three lengths are inside the stroke (step 4 of Algorithm 1).
    #[inline]
    pub fn in_stroke(&self, r: &Rotation3<f64>) -> bool {
        self.lengths(r).iter().all(|&l| self.stroke.contains(l))
    }

    /// The lengths, checked against the stroke.
    pub fn lengths_checked(&self, r: &Rotation3<f64>) -> Result<[f64; 3]> {
        let l = self.try_lengths(r)?;
        for (i, &li) in l.iter().enumerate() {
            self.stroke.check(SHOULDER_ACTUATORS[i], li)?;
        }
        Ok(l)
    }

    /// Checks lengths given by a caller: finite and inside the stroke.
    pub fn check_lengths(&self, lengths: [f64; 3]) -> Result<()> {
        for (i, &l) in lengths.iter().enumerate() {
            if !self.stroke.contains(l) {
                return Err(ArmError::OutOfStroke {
                    actuator: SHOULDER_ACTUATORS[i],
                    length_mm: l,
                    min_mm: self.stroke.min_mm,
                    max_mm: self.stroke.max_mm,
                });
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use kin_core::rotation::rot_z;
    use kin_core::so3::random_rotation;

    fn shoulder() -> Shoulder {
        Shoulder::new(&Design::default().shoulder).unwrap()
    }

    #[test]
    fn lengths_are_the_papers_vector_norms() {
        let s = shoulder();
        let r = zyx(0.3, -0.4, 0.2);
        let v = s.vectors(&r).unwrap();
        let l = s.lengths(&r);
        for i in 0..3 {
            assert!((v[i].norm() - l[i]).abs() < 1e-12);
        }
    }

    /// Fig. 8: a turn about z by +ψ or -ψ gives the same three equal lengths, in both Euler
    /// conventions. Equal to 1e-4 mm: the table's coordinates are rounded to 1e-4 mm.
    #[test]
    fn fig8_sign_ambiguity() {
        let s = shoulder();
        for conv in [EulerConvention::Zyx, EulerConvention::Printed] {
            let a = s.lengths_euler(conv, 0.7, 0.0, 0.0).unwrap();
            let b = s.lengths_euler(conv, -0.7, 0.0, 0.0).unwrap();
            for i in 0..3 {
                assert!((a[i] - b[i]).abs() < 1e-4 && (a[i] - a[0]).abs() < 1e-4, "{a:?} {b:?}");
            }
        }
        // (260, 260, 260) mm of Sec. V-B is a turn of ±100.19° about z.
        let psi = ((65126.16 - 260.0f64 * 260.0) / 14000.0).acos();
        let l = s.lengths(&rot_z(psi));
        assert!(l.iter().all(|&x| (x - 260.0).abs() < 1e-3), "{l:?}");
    }

    #[test]
    fn the_printed_matrix_is_the_inverse_rotation() {
        let s = shoulder();
        for i in 0..20 {
            let r = random_rotation(11, i).to_rotation_matrix();
            let e = EulerConvention::Zyx.angles(&r).unwrap();
            let p = EulerConvention::Printed.angles(&r.inverse()).unwrap();
            assert!((e.z - p.z).abs() < 1e-9 && (e.y - p.y).abs() < 1e-9 && (e.x - p.x).abs() < 1e-9);
            let a = s.lengths_euler(EulerConvention::Zyx, e.z, e.y, e.x).unwrap();
            let b = s.lengths(&r);
            for k in 0..3 {
                assert!((a[k] - b[k]).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn stroke_violations_name_the_actuator() {
        let s = shoulder();
        assert!(s.lengths_checked(&Rotation3::identity()).is_ok());
        let e = s.check_lengths([250.0, 100.0, 250.0]).unwrap_err();
        assert!(e.to_string().contains("S2"), "{e}");
        assert!(s.check_lengths([f64::NAN, 250.0, 250.0]).is_err());
    }
}
