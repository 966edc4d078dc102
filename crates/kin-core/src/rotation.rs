//! Elementary rotations, their angle derivatives, and the papers' composition conventions.
//!
//! All matrices are *active* rotations acting on column vectors in a right-handed frame:
//! `rot_z(a) * x` turns `x` by `a` about +z. Every composition convention used anywhere in the
//! workspace is a named function here; no crate re-derives one locally.
//!
//! | function | matrix | paper |
//! |---|---|---|
//! | [`lenarcic_platform`] | `T_F T_A T_R = Rx(φ_F) Ry(φ_A) Rz(φ_R)` | Lenarčič et al., Eq. (11) with Eq. (7) |
//! | [`zyx`] | `Rz(ψ) Ry(θ) Rx(φ)` | the standard ZYX (yaw-pitch-roll) |
//! | [`suh_zyx_printed`] | `(Rz(ψ) Ry(θ) Rx(φ))ᵀ` | Suh et al., Sec. IV-A, the "ZYX Euler" matrix as printed |

use nalgebra::{Matrix3, Rotation3};

/// Rotation by `a` (rad) about x.
#[inline]
pub fn rot_x(a: f64) -> Rotation3<f64> {
    let (s, c) = a.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c))
}

/// Rotation by `a` (rad) about y.
#[inline]
pub fn rot_y(a: f64) -> Rotation3<f64> {
    let (s, c) = a.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c))
}

/// Rotation by `a` (rad) about z.
#[inline]
pub fn rot_z(a: f64) -> Rotation3<f64> {
    let (s, c) = a.sin_cos();
    Rotation3::from_matrix_unchecked(Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0))
}

/// d/da of [`rot_x`]`(a)`.
#[inline]
pub fn d_rot_x(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(0.0, 0.0, 0.0, 0.0, -s, -c, 0.0, c, -s)
}

/// d/da of [`rot_y`]`(a)`.
#[inline]
pub fn d_rot_y(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(-s, 0.0, c, 0.0, 0.0, 0.0, -c, 0.0, -s)
}

/// d/da of [`rot_z`]`(a)`.
#[inline]
pub fn d_rot_z(a: f64) -> Matrix3<f64> {
    let (s, c) = a.sin_cos();
    Matrix3::new(-s, -c, 0.0, c, -s, 0.0, 0.0, 0.0, 0.0)
}

/// The platform orientation of Lenarčič et al., Eq. (11) as composed in Eq. (7):
/// `T_F(φ_F) T_A(φ_A) T_R(φ_R) = Rx(φ_F) Ry(φ_A) Rz(φ_R)`.
///
/// φ_F (flexion-extension) turns about x, φ_A (abduction-adduction) about y and φ_R (shoulder
/// rotation) about z; each matrix is printed in Eq. (11) and they multiply left to right.
///
/// ```
/// use kin_core::rotation::{lenarcic_platform, rot_x, rot_y, rot_z};
/// let r = lenarcic_platform(0.1, -0.2, 0.3);
/// assert!((r.matrix() - (rot_x(0.1) * rot_y(-0.2) * rot_z(0.3)).matrix()).norm() < 1e-15);
/// ```
#[inline]
pub fn lenarcic_platform(phi_f: f64, phi_a: f64, phi_r: f64) -> Rotation3<f64> {
    EulerXyz::new(phi_f, phi_a, phi_r).to_rotation()
}

/// The partial derivatives of [`lenarcic_platform`] with respect to (φ_F, φ_A, φ_R).
#[inline]
pub fn lenarcic_platform_partials(phi_f: f64, phi_a: f64, phi_r: f64) -> [Matrix3<f64>; 3] {
    EulerXyz::new(phi_f, phi_a, phi_r).partials()
}

/// The standard ZYX (yaw-pitch-roll) matrix `Rz(ψ) Ry(θ) Rx(φ)`.
#[inline]
pub fn zyx(psi: f64, theta: f64, phi: f64) -> Rotation3<f64> {
    EulerZyx::new(psi, theta, phi).to_rotation()
}

/// The "ZYX Euler angle to rotation matrix" of Suh, Deacon and Keller (Sec. IV-A), exactly as
/// printed: its first row is `(cψcθ, sψcθ, -sθ)`.
///
/// That matrix is the **transpose** of the standard `Rz(ψ) Ry(θ) Rx(φ)` ([`zyx`]): it maps
/// shoulder-frame coordinates into the elbow frame, i.e. it is `R_s^e`, not `R_e^s`. The crate
/// that implements the paper states which of the two its results need.
///
/// ```
/// use kin_core::rotation::{suh_zyx_printed, zyx};
/// let (psi, theta, phi) = (0.4_f64, -0.3_f64, 1.1_f64);
/// let r = suh_zyx_printed(psi, theta, phi);
/// // Row 0 as printed in the paper.
/// assert!((r[(0, 0)] - psi.cos() * theta.cos()).abs() < 1e-15);
/// assert!((r[(0, 1)] - psi.sin() * theta.cos()).abs() < 1e-15);
/// assert!((r[(0, 2)] + theta.sin()).abs() < 1e-15);
/// assert!((r.matrix() - zyx(psi, theta, phi).matrix().transpose()).norm() < 1e-15);
/// ```
#[inline]
pub fn suh_zyx_printed(psi: f64, theta: f64, phi: f64) -> Rotation3<f64> {
    zyx(psi, theta, phi).inverse()
}

/// Euler angles of `R = Rx(x) Ry(y) Rz(z)` (intrinsic x-y'-z'', Lenarčič's T_F T_A T_R).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EulerXyz {
    /// First angle, about x (rad); Lenarčič's φ_F.
    pub x: f64,
    /// Second angle, about y (rad), in [-π/2, π/2]; Lenarčič's φ_A.
    pub y: f64,
    /// Third angle, about z (rad); Lenarčič's φ_R.
    pub z: f64,
}

/// Euler angles of `R = Rz(z) Ry(y) Rx(x)` (intrinsic z-y'-x'', yaw-pitch-roll; Suh's ψ, θ, φ).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EulerZyx {
    /// First angle, about z (rad); Suh's ψ.
    pub z: f64,
    /// Second angle, about y (rad), in [-π/2, π/2]; Suh's θ.
    pub y: f64,
    /// Third angle, about x (rad); Suh's φ.
    pub x: f64,
}

impl EulerXyz {
    /// The angles `(x, y, z)` in radians.
    #[inline]
    pub fn new(x: f64, y: f64, z: f64) -> Self {
        Self { x, y, z }
    }

    /// `Rx(x) Ry(y) Rz(z)`, multiplied out (tested against the product of [`rot_x`], [`rot_y`],
    /// [`rot_z`]).
    #[inline]
    pub fn to_rotation(self) -> Rotation3<f64> {
        // The branch-free array form of the fast sin_cos (libm to 1e-15), so that the inverse
        // kinematics built on this matrix is not dominated by three libm calls.
        let (s, c) = crate::trig::sin_cos_array(&[self.x, self.y, self.z]);
        let ((sx, cx), (sy, cy), (sz, cz)) = ((s[0], c[0]), (s[1], c[1]), (s[2], c[2]));
        Rotation3::from_matrix_unchecked(Matrix3::new(
            cy * cz,
            -cy * sz,
            sy,
            sx * sy * cz + cx * sz,
            cx * cz - sx * sy * sz,
            -sx * cy,
            sx * sz - cx * sy * cz,
            cx * sy * sz + sx * cz,
            cx * cy,
        ))
    }

    /// `[∂R/∂x, ∂R/∂y, ∂R/∂z]`.
    #[inline]
    pub fn partials(self) -> [Matrix3<f64>; 3] {
        let (rx, ry, rz) = (rot_x(self.x), rot_y(self.y), rot_z(self.z));
        [
            d_rot_x(self.x) * ry.matrix() * rz.matrix(),
            rx.matrix() * d_rot_y(self.y) * rz.matrix(),
            rx.matrix() * ry.matrix() * d_rot_z(self.z),
        ]
    }

    /// The angles of a rotation, with `y` in [-π/2, π/2] and `x`, `z` in (-π, π].
    ///
    /// At gimbal lock (`cos y` below [`crate::tol::GIMBAL`]) only `x ± z` is defined: `z` is set
    /// to 0 and `x` carries the whole turn, so that `to_rotation` still reproduces `r`.
    pub fn from_rotation(r: &Rotation3<f64>) -> Self {
        let m = r.matrix();
        // R = Rx Ry Rz: R02 = sin y, R00 = cy cz, R01 = -cy sz, R12 = -sx cy, R22 = cx cy.
        let cy = m[(0, 0)].hypot(m[(0, 1)]);
        let y = m[(0, 2)].atan2(cy);
        if cy > crate::tol::GIMBAL {
            Self { x: (-m[(1, 2)]).atan2(m[(2, 2)]), y, z: (-m[(0, 1)]).atan2(m[(0, 0)]) }
        } else {
            // R Ry(y)^T = Rx(x) when z = 0.
            let a = m * rot_y(y).matrix().transpose();
            Self { x: a[(2, 1)].atan2(a[(1, 1)]), y, z: 0.0 }
        }
    }

    /// Whether `r` is at (numerical) gimbal lock for this convention, |y| = π/2.
    pub fn is_gimbal_lock(r: &Rotation3<f64>) -> bool {
        r.matrix()[(0, 0)].hypot(r.matrix()[(0, 1)]) <= crate::tol::GIMBAL
    }
}

impl EulerZyx {
    /// The angles `(z, y, x)` in radians, in the order they are applied.
    #[inline]
    pub fn new(z: f64, y: f64, x: f64) -> Self {
        Self { z, y, x }
    }

    /// `Rz(z) Ry(y) Rx(x)`, multiplied out (tested against the product of [`rot_z`], [`rot_y`],
    /// [`rot_x`]).
    #[inline]
    pub fn to_rotation(self) -> Rotation3<f64> {
        let ((sx, cx), (sy, cy), (sz, cz)) = (self.x.sin_cos(), self.y.sin_cos(), self.z.sin_cos());
        Rotation3::from_matrix_unchecked(Matrix3::new(
            cz * cy,
            cz * sy * sx - sz * cx,
            cz * sy * cx + sz * sx,
            sz * cy,
            sz * sy * sx + cz * cx,
            sz * sy * cx - cz * sx,
            -sy,
            cy * sx,
            cy * cx,
        ))
    }

    /// `[∂R/∂z, ∂R/∂y, ∂R/∂x]`, in the order of the angles.
    #[inline]
    pub fn partials(self) -> [Matrix3<f64>; 3] {
        let (rz, ry, rx) = (rot_z(self.z), rot_y(self.y), rot_x(self.x));
        [
            d_rot_z(self.z) * ry.matrix() * rx.matrix(),
            rz.matrix() * d_rot_y(self.y) * rx.matrix(),
            rz.matrix() * ry.matrix() * d_rot_x(self.x),
        ]
    }

    /// The angles of a rotation, with `y` in [-π/2, π/2] and `z`, `x` in (-π, π].
    ///
    /// At gimbal lock (`cos y` below [`crate::tol::GIMBAL`]) `x` is set to 0 and `z` carries the
    /// whole turn, so that `to_rotation` still reproduces `r`.
    pub fn from_rotation(r: &Rotation3<f64>) -> Self {
        let m = r.matrix();
        // R = Rz Ry Rx: R20 = -sin y, R00 = cz cy, R10 = sz cy, R21 = cy sx, R22 = cy cx.
        let cy = m[(2, 1)].hypot(m[(2, 2)]);
        let y = (-m[(2, 0)]).atan2(cy);
        if cy > crate::tol::GIMBAL {
            Self { z: m[(1, 0)].atan2(m[(0, 0)]), y, x: m[(2, 1)].atan2(m[(2, 2)]) }
        } else {
            // R Ry(y)^T = Rz(z) when x = 0.
            let a = m * rot_y(y).matrix().transpose();
            Self { z: a[(1, 0)].atan2(a[(0, 0)]), y, x: 0.0 }
        }
    }

    /// The angles `(ψ, θ, φ)` whose [`suh_zyx_printed`] matrix is `r`.
    pub fn from_suh_printed(r: &Rotation3<f64>) -> Self {
        Self::from_rotation(&r.inverse())
    }

    /// Whether `r` is at (numerical) gimbal lock for this convention, |y| = π/2.
    pub fn is_gimbal_lock(r: &Rotation3<f64>) -> bool {
        r.matrix()[(2, 1)].hypot(r.matrix()[(2, 2)]) <= crate::tol::GIMBAL
    }
}

/// Unit quaternion of a rotation matrix (nalgebra's robust Shepperd-style conversion).
#[inline]
pub fn quaternion_of(r: &Rotation3<f64>) -> nalgebra::UnitQuaternion<f64> {
    nalgebra::UnitQuaternion::from_rotation_matrix(r)
}

/// Rotation matrix of a unit quaternion.
#[inline]
pub fn rotation_of(q: &nalgebra::UnitQuaternion<f64>) -> Rotation3<f64> {
    q.to_rotation_matrix()
}

/// The angle (rad, in [0, π]) of the relative rotation `aᵀ b`: the geodesic distance on SO(3).
#[inline]
pub fn rotation_distance(a: &Rotation3<f64>, b: &Rotation3<f64>) -> f64 {
    rotation_angle(&Rotation3::from_matrix_unchecked(a.matrix().transpose() * b.matrix()))
}

/// The angle (rad, in [0, π]) of a rotation: its distance from the identity.
#[inline]
pub fn rotation_angle(r: &Rotation3<f64>) -> f64 {
    let (c, s) = angle_cos_sin(r);
    // atan2 of |sin| and cos is accurate at both ends, unlike acos((tr - 1) / 2).
    s.atan2(c)
}

/// `(cos θ, sin θ)` of the angle θ of `r`: `(tr − 1) / 2` and half the norm of the skew part.
#[inline]
fn angle_cos_sin(r: &Rotation3<f64>) -> (f64, f64) {
    let m = r.matrix();
    let c = (m.trace() - 1.0) * 0.5;
    let v = nalgebra::Vector3::new(m[(2, 1)] - m[(1, 2)], m[(0, 2)] - m[(2, 0)], m[(1, 0)] - m[(0, 1)]);
    (c, 0.5 * v.norm())
}

/// Whether the angle θ of `r` is at most α, for α in (0, π) given as `(sin α, cos α)`:
/// `sin(α − θ) = sin α cos θ − cos α sin θ ≥ 0`, a sign instead of [`rotation_angle`]'s
/// arctangent. It agrees with `rotation_angle(r) <= α` except where θ is within rounding of
/// α; where samples can lie exactly on the boundary (a grid), compare [`rotation_angle`].
///
/// ```
/// use kin_core::rotation::{rot_x, within_angle};
/// let alpha = 0.5_f64.sin_cos();
/// assert!(within_angle(&rot_x(0.49), alpha) && !within_angle(&rot_x(0.51), alpha));
/// ```
#[inline]
pub fn within_angle(r: &Rotation3<f64>, (sin_alpha, cos_alpha): (f64, f64)) -> bool {
    let (c, s) = angle_cos_sin(r);
    sin_alpha * c - cos_alpha * s >= 0.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{fd, tol};
    use approx::assert_relative_eq;
    use core::f64::consts::FRAC_PI_2;
    use proptest::prelude::*;

    #[test]
    fn within_angle_agrees_with_the_angle_and_distance_with_angle() {
        let id = Rotation3::identity();
        for i in 0..20_000u64 {
            let r = crate::so3::random_rotation(7, i).to_rotation_matrix();
            let angle = rotation_angle(&r);
            assert_eq!(angle.to_bits(), rotation_distance(&id, &r).to_bits());
            let (a, b) = (rot_x(0.3) * r, rot_z(-1.2) * r);
            assert_relative_eq!(
                rotation_distance(&a, &b),
                rotation_angle(&(a.inverse() * b)),
                epsilon = 1e-14
            );
            for alpha in [0.1, 0.5, 1.0, FRAC_PI_2, 2.0, 3.0] {
                if (angle - alpha).abs() > 1e-12 {
                    assert_eq!(
                        within_angle(&r, alpha.sin_cos()),
                        angle <= alpha,
                        "angle {angle}, alpha {alpha}"
                    );
                }
            }
        }
    }

    #[test]
    fn derivatives_match_finite_differences() {
        for &a in &[-2.0, -0.3, 0.0, 0.7, 3.0] {
            for (f, d) in [
                (rot_x as fn(f64) -> Rotation3<f64>, d_rot_x as fn(f64) -> Matrix3<f64>),
                (rot_y, d_rot_y),
                (rot_z, d_rot_z),
            ] {
                let num = fd::derivative(|t| *f(t).matrix(), a, tol::FD_STEP);
                assert_relative_eq!(num, d(a), epsilon = tol::FD_DERIVATIVE);
            }
        }
        let e = EulerXyz::new(0.3, -0.5, 1.2);
        let p = e.partials();
        let num = [
            fd::derivative(|t| *EulerXyz::new(t, e.y, e.z).to_rotation().matrix(), e.x, tol::FD_STEP),
            fd::derivative(|t| *EulerXyz::new(e.x, t, e.z).to_rotation().matrix(), e.y, tol::FD_STEP),
            fd::derivative(|t| *EulerXyz::new(e.x, e.y, t).to_rotation().matrix(), e.z, tol::FD_STEP),
        ];
        for k in 0..3 {
            assert_relative_eq!(num[k], p[k], epsilon = tol::FD_DERIVATIVE);
        }
        let e = EulerZyx::new(0.3, -0.5, 1.2);
        let p = e.partials();
        let num = [
            fd::derivative(|t| *EulerZyx::new(t, e.y, e.x).to_rotation().matrix(), e.z, tol::FD_STEP),
            fd::derivative(|t| *EulerZyx::new(e.z, t, e.x).to_rotation().matrix(), e.y, tol::FD_STEP),
            fd::derivative(|t| *EulerZyx::new(e.z, e.y, t).to_rotation().matrix(), e.x, tol::FD_STEP),
        ];
        for k in 0..3 {
            assert_relative_eq!(num[k], p[k], epsilon = tol::FD_DERIVATIVE);
        }
    }

    #[test]
    fn elementary_rotations_are_proper() {
        for r in [rot_x(0.4), rot_y(-1.3), rot_z(2.2)] {
            assert_relative_eq!(r.matrix() * r.matrix().transpose(), Matrix3::identity(), epsilon = 1e-15);
            assert_relative_eq!(r.matrix().determinant(), 1.0, epsilon = 1e-15);
        }
        // Active, right-handed: rot_z(π/2) takes x to y.
        let v = rot_z(FRAC_PI_2) * nalgebra::Vector3::x();
        assert_relative_eq!(v, nalgebra::Vector3::y(), epsilon = 1e-15);
    }

    #[test]
    fn gimbal_lock_is_handled() {
        for &y in &[FRAC_PI_2, -FRAC_PI_2] {
            for &(x, z) in &[(0.3, 0.5), (-1.0, 2.0), (0.0, 0.0)] {
                let r = EulerXyz::new(x, y, z).to_rotation();
                assert!(EulerXyz::is_gimbal_lock(&r));
                let e = EulerXyz::from_rotation(&r);
                assert!(e.x.is_finite() && e.z == 0.0);
                assert_relative_eq!(e.to_rotation().matrix(), r.matrix(), epsilon = 1e-14);
                let r = EulerZyx::new(z, y, x).to_rotation();
                assert!(EulerZyx::is_gimbal_lock(&r));
                let e = EulerZyx::from_rotation(&r);
                assert!(e.z.is_finite() && e.x == 0.0);
                assert_relative_eq!(e.to_rotation().matrix(), r.matrix(), epsilon = 1e-14);
            }
        }
    }

    #[test]
    fn quaternion_round_trip() {
        let r = zyx(0.3, 0.2, -2.9);
        let q = quaternion_of(&r);
        assert_relative_eq!(rotation_of(&q).matrix(), r.matrix(), epsilon = tol::EXACT);
        assert_relative_eq!(rotation_distance(&r, &rotation_of(&q)), 0.0, epsilon = 1e-7);
        assert_relative_eq!(rotation_distance(&rot_x(0.0), &rot_x(3.0)), 3.0, epsilon = tol::EXACT);
    }

    proptest! {
        #[test]
        fn multiplied_out_matrices_equal_the_products(x in -7.0..7.0f64, y in -7.0..7.0f64, z in -7.0..7.0f64) {
            let a = EulerXyz::new(x, y, z).to_rotation();
            let b = rot_x(x) * rot_y(y) * rot_z(z);
            prop_assert!((a.matrix() - b.matrix()).amax() < 4.0 * f64::EPSILON);
            let a = EulerZyx::new(z, y, x).to_rotation();
            let b = rot_z(z) * rot_y(y) * rot_x(x);
            prop_assert!((a.matrix() - b.matrix()).amax() < 4.0 * f64::EPSILON);
        }

        #[test]
        fn xyz_round_trip(x in -3.1..3.1f64, y in -1.5..1.5f64, z in -3.1..3.1f64) {
            let e = EulerXyz::from_rotation(&EulerXyz::new(x, y, z).to_rotation());
            prop_assert!((e.x - x).abs() < tol::EXACT && (e.y - y).abs() < tol::EXACT && (e.z - z).abs() < tol::EXACT,
                "{:?} vs {:?}", e, (x, y, z));
        }

        #[test]
        fn zyx_round_trip(z in -3.1..3.1f64, y in -1.5..1.5f64, x in -3.1..3.1f64) {
            let e = EulerZyx::from_rotation(&EulerZyx::new(z, y, x).to_rotation());
            prop_assert!((e.x - x).abs() < tol::EXACT && (e.y - y).abs() < tol::EXACT && (e.z - z).abs() < tol::EXACT);
            let e = EulerZyx::from_suh_printed(&suh_zyx_printed(z, y, x));
            prop_assert!((e.x - x).abs() < tol::EXACT && (e.y - y).abs() < tol::EXACT && (e.z - z).abs() < tol::EXACT);
        }

        #[test]
        fn quaternion_angles_round_trip(x in -3.1..3.1f64, y in -1.5..1.5f64, z in -3.1..3.1f64) {
            let q = quaternion_of(&EulerXyz::new(x, y, z).to_rotation());
            let e = EulerXyz::from_rotation(&rotation_of(&q));
            prop_assert!((e.x - x).abs() < tol::EXACT && (e.y - y).abs() < tol::EXACT && (e.z - z).abs() < tol::EXACT);
        }
    }
}
