//! The serial model of the human shoulder complex, Sec. 2 (Fig. 1), and its map onto the
//! parallel mechanism.
//!
//! Body frame (from the names of the measurement planes: frontal = x-z, horizontal = y-z,
//! sagittal = x-y): x vertical, y anterior-posterior, z medial-lateral along the shoulder link.
//! The shoulder angles s_F (about x), s_A (about y) and s_R (about z) are composed like the
//! platform's, `Rx(s_F) Ry(s_A) Rz(s_R)` (Eq. 11's convention, [`kin_core::rotation::lenarcic_platform`]).
//!
//! * Coupled joint limits of Tbs. 1-3 as functions ([`frontal_s_a_range`], [`frontal_g_a_range`],
//!   [`S_F_RANGE`], [`G_R_RANGE`], [`S_R_RANGE`], [`G_F_RANGE`]), the humeral elevation
//!   `e_A = s_A + g_A` (our reading; it makes Tb. 1's limits consistent at both ends).
//! * The shoulder translation laws, Eqs. (1)-(2) *as reconciled* ([`translation_frontal`],
//!   [`translation_horizontal`]): as printed, `s_T = (4/3 + 6/3 s/π) s_T0`, they give
//!   `4/3 s_T0` at zero angle, contradicting "s_T0 is the length when the abduction is zero" and
//!   "shortens ... to about 80% at the upper limit"; the linear laws through s_T0 and 4/5 s_T0 are
//!   used (docs/errata.md).
//! * Eq. (3), `s_R = g_F / 9` ([`sagittal_s_r`]).
//! * The map from (s_F, s_A, s_R) to the platform with the base inclined by π/12 upward and
//!   forward ([`BaseMounting`], [`HumanMapping`], [`Mechanism::platform_from_human`]), and the
//!   coverage of the human ranges by the workspace ([`Mechanism::human_coverage`]).

use core::f64::consts::PI;
use kin_core::rotation::{lenarcic_platform, rot_x, rot_y};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::design::Mechanism;
use kin_core::input::{self, finite};

use crate::error::Result;
use crate::inverse::PlatformAngles;
use crate::workspace::tilt_to_angles;

/// Tb. 1: humeral elevation e_A in the frontal plane (rad).
pub const E_A_RANGE: (f64, f64) = (0.0, PI);
/// Tb. 1: upper limit of s_A (rad).
pub const S_A_MAX: f64 = PI / 6.0;
/// Tb. 1: upper limit of g_A (rad).
pub const G_A_MAX: f64 = 5.0 * PI / 6.0;
/// Tb. 2: shoulder flexion-extension s_F (rad).
pub const S_F_RANGE: (f64, f64) = (-PI / 6.0, 0.0);
/// Tb. 2: upper-arm rotation g_R (rad).
pub const G_R_RANGE: (f64, f64) = (-PI / 2.0, PI / 6.0);
/// Tb. 3: shoulder rotation s_R (rad).
pub const S_R_RANGE: (f64, f64) = (-PI / 10.0, PI / 30.0);
/// Tb. 3: upper-arm flexion-extension g_F (rad).
pub const G_F_RANGE: (f64, f64) = (-9.0 * PI / 10.0, 9.0 * PI / 30.0);
/// The shoulder link at the extreme of s_A or s_F, as a fraction of s_T0 (Sec. 2: "about 80%";
/// Tbs. 1-2, printed `4/3`, read `4/5`).
pub const S_T_MIN_RATIO: f64 = 4.0 / 5.0;

fn in_range(name: &'static str, v: f64, (min, max): (f64, f64)) -> Result<f64> {
    Ok(input::in_range(name, v, min, max)?)
}

/// Tb. 1: the range of s_A (rad) at humeral elevation `e_a` (rad): `[e_A / 6, π/6]`.
/// Errors: `e_a` outside [0, π].
pub fn frontal_s_a_range(e_a: f64) -> Result<(f64, f64)> {
    in_range("e_A (rad)", e_a, E_A_RANGE)?;
    Ok((e_a / 6.0, S_A_MAX))
}

/// Tb. 1: the range of g_A (rad) at shoulder abduction `s_a` (rad): `[-s_A, 5π/6]`.
/// Errors: `s_a` outside [0, π/6].
pub fn frontal_g_a_range(s_a: f64) -> Result<(f64, f64)> {
    in_range("s_A (rad)", s_a, (0.0, S_A_MAX))?;
    Ok((-s_a, G_A_MAX))
}

/// Eq. (1) reconciled: `s_T / s_T0 = 1 - (6/5) s_A / π`, from 1 at s_A = 0 to 4/5 at s_A = π/6.
/// Errors: `s_a` outside [0, π/6].
pub fn translation_frontal(s_a: f64) -> Result<f64> {
    in_range("s_A (rad)", s_a, (0.0, S_A_MAX))?;
    Ok(1.0 - 6.0 / 5.0 * s_a / PI)
}

/// Eq. (2) reconciled: `s_T / s_T0 = 1 + (6/5) s_F / π`, from 4/5 at s_F = -π/6 to 1 at s_F = 0.
/// Errors: `s_f` outside [-π/6, 0].
pub fn translation_horizontal(s_f: f64) -> Result<f64> {
    in_range("s_F (rad)", s_f, S_F_RANGE)?;
    Ok(1.0 + 6.0 / 5.0 * s_f / PI)
}

/// Eq. (3): `s_R = g_F / 9` (rad). Errors: `g_f` outside Tb. 3's range.
pub fn sagittal_s_r(g_f: f64) -> Result<f64> {
    in_range("g_F (rad)", g_f, G_F_RANGE)?;
    Ok(g_f / 9.0)
}

/// The largest number of samples per range of [`Mechanism::human_coverage`] (its box has n³
/// poses: 100 gives 10⁶, a fraction of a second).
pub const MAX_COVERAGE_SAMPLES: usize = 100;

/// The human shoulder angles of Fig. 1 (rad).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HumanAngles {
    /// Flexion-extension s_F, about the vertical x.
    pub s_f: f64,
    /// Abduction-adduction s_A, about the anterior-posterior y.
    pub s_a: f64,
    /// Rotation s_R, about the medial-lateral z.
    pub s_r: f64,
}

/// How the base is attached to the body (Sec. 5: "an additional initial inclination (of axis z)
/// upward and forward of about π/12"). Our reading: the base frame is the body frame turned by
/// `Rx(forward_rad) Ry(upward_rad)`, with defaults -π/12 and π/12, the centres of Tb. 2's s_F
/// range and Tb. 1's s_A range (so the centre of the human ranges is the mechanism's upright pose).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct BaseMounting {
    /// Turn about the body's x (rad).
    pub forward_rad: f64,
    /// Turn about the body's y (rad).
    pub upward_rad: f64,
}

impl Default for BaseMounting {
    fn default() -> Self {
        Self { forward_rad: -PI / 12.0, upward_rad: PI / 12.0 }
    }
}

/// Which mechanism quantity mirrors the human shoulder angles (the paper does not say; both are
/// offered and compared).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum HumanMapping {
    /// The platform orientation is the human shoulder orientation:
    /// `R = Bᵀ Rx(s_F) Ry(s_A) Rz(s_R + φ_R0)`. Its inclination limit is φ_max.
    PlatformOrientation,
    /// The shoulder link S-G is the mechanism's O-G (Fig. 4): its direction fixes the platform
    /// inclination through [`Mechanism::inclination_from_link`] (limit s_max), and
    /// φ_R = φ_R0 + s_R.
    LinkDirection,
}

/// Fractions of the human ranges whose platform pose lies in the workspace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HumanCoverage {
    /// Frontal plane (s_F = s_R = 0, s_A over Tb. 1).
    pub frontal: f64,
    /// Horizontal plane (s_A = s_R = 0, s_F over Tb. 2).
    pub horizontal: f64,
    /// Sagittal plane (s_F = s_A = 0, s_R = g_F / 9 over Tb. 3).
    pub sagittal: f64,
    /// The box of all three ranges combined.
    pub combined: f64,
}

impl Mechanism {
    /// The platform pose for human shoulder angles. Errors: non-finite angles; a mounting angle
    /// outside [-π, π]; for
    /// [`HumanMapping::LinkDirection`], a link inclination beyond s_max (the mechanism cannot
    /// lean its link so far).
    pub fn platform_from_human(
        &self,
        h: &HumanAngles,
        mount: &BaseMounting,
        mapping: HumanMapping,
    ) -> Result<PlatformAngles> {
        input::in_range("mount forward_rad", mount.forward_rad, -PI, PI)?;
        input::in_range("mount upward_rad", mount.upward_rad, -PI, PI)?;
        finite("s_F (rad)", h.s_f)?;
        finite("s_A (rad)", h.s_a)?;
        finite("s_R (rad)", h.s_r)?;
        let base = rot_x(mount.forward_rad) * rot_y(mount.upward_rad);
        match mapping {
            HumanMapping::PlatformOrientation => {
                let r = base.inverse() * lenarcic_platform(h.s_f, h.s_a, h.s_r + self.phi_r0());
                Ok(PlatformAngles::from_rotation(&r))
            }
            HumanMapping::LinkDirection => {
                let u = base.inverse() * (rot_x(h.s_f) * rot_y(h.s_a) * Vector3::z());
                let s = u.xy().norm().atan2(u.z);
                let phi = self.inclination_from_link(s)?;
                tilt_to_angles(phi, u.y.atan2(u.x), self.phi_r0() + h.s_r)
            }
        }
    }

    /// The coverage of the human ranges (Tbs. 1-3) by the workspace, each range sampled at `n`
    /// evenly spaced values (ends included; the combined box at `n³`).
    /// Errors: `n` outside [2, [`MAX_COVERAGE_SAMPLES`]].
    pub fn human_coverage(
        &self,
        mount: &BaseMounting,
        mapping: HumanMapping,
        n: usize,
    ) -> Result<HumanCoverage> {
        input::count("human coverage samples per range", n, 2, MAX_COVERAGE_SAMPLES)?;
        let at = |(lo, hi): (f64, f64), k: usize| lo + (hi - lo) * k as f64 / (n - 1) as f64;
        let inside = |h: HumanAngles| {
            self.platform_from_human(&h, mount, mapping).is_ok_and(|p| self.in_workspace(&p, 1e-12))
        };
        let frac = |hits: usize, total: usize| hits as f64 / total as f64;
        let count = |f: &dyn Fn(usize) -> HumanAngles| (0..n).filter(|&k| inside(f(k))).count();
        let frontal = count(&|k| HumanAngles { s_f: 0.0, s_a: at((0.0, S_A_MAX), k), s_r: 0.0 });
        let horizontal = count(&|k| HumanAngles { s_f: at(S_F_RANGE, k), s_a: 0.0, s_r: 0.0 });
        let sagittal = count(&|k| HumanAngles { s_f: 0.0, s_a: 0.0, s_r: at(G_F_RANGE, k) / 9.0 });
        let mut combined = 0;
        for i in 0..n {
            for j in 0..n {
                for k in 0..n {
                    let h = HumanAngles {
                        s_f: at(S_F_RANGE, i),
                        s_a: at((0.0, S_A_MAX), j),
                        s_r: at(S_R_RANGE, k),
                    };
                    combined += usize::from(inside(h));
                }
            }
        }
        Ok(HumanCoverage {
            frontal: frac(frontal, n),
            horizontal: frac(horizontal, n),
            sagittal: frac(sagittal, n),
            combined: frac(combined, n * n * n),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design::Design;
    use approx::assert_relative_eq;
    use kin_core::tol;

    #[test]
    fn tb_1_limits_are_consistent_with_e_a_equal_s_a_plus_g_a() {
        // Upper ends: e_A = π forces s_A = π/6 and then g_A = e_A - s_A = 5π/6, Tb. 1's upper g_A.
        let (lo, hi) = frontal_s_a_range(PI).unwrap();
        assert_relative_eq!(lo, hi);
        assert_relative_eq!(PI - hi, G_A_MAX, epsilon = tol::EXACT);
        // Lower ends: g_A = -s_A is e_A = 0, where s_A's lower limit is zero (Fig. 2 text).
        assert_eq!(frontal_s_a_range(0.0).unwrap().0, 0.0);
        assert_eq!(frontal_g_a_range(0.3).unwrap(), (-0.3, G_A_MAX));
        assert!(frontal_s_a_range(-0.1).is_err() && frontal_g_a_range(0.6).is_err());
    }

    #[test]
    fn translation_laws_reconciled() {
        // Sec. 2: s_T0 at zero abduction, about 80% of it at the upper limit of s_A.
        assert_eq!(translation_frontal(0.0).unwrap(), 1.0);
        assert_relative_eq!(translation_frontal(S_A_MAX).unwrap(), S_T_MIN_RATIO, epsilon = tol::EXACT);
        assert_relative_eq!(
            translation_horizontal(S_F_RANGE.0).unwrap(),
            S_T_MIN_RATIO,
            epsilon = tol::EXACT
        );
        assert_eq!(translation_horizontal(0.0).unwrap(), 1.0);
        // As printed, (4/3 + 6/3 s/π) s_T0 is 4/3 s_T0 at zero angle: not the s_T0 of the text.
        let printed = |s: f64| 4.0 / 3.0 + 6.0 / 3.0 * s / PI;
        assert!((printed(0.0) - 1.0).abs() > 0.3 && printed(S_A_MAX) > printed(0.0));
        // d/h = 4/5 is the same 80% (Sec. 3: "according to the range of translation s_T ... d").
        assert_relative_eq!(Design::default().d_over_h, S_T_MIN_RATIO);
        assert!(translation_frontal(1.0).is_err() && translation_horizontal(0.1).is_err());
    }

    #[test]
    fn eq_3_maps_tb_3_ranges_onto_each_other() {
        assert_relative_eq!(sagittal_s_r(G_F_RANGE.0).unwrap(), S_R_RANGE.0, epsilon = tol::EXACT);
        assert_relative_eq!(sagittal_s_r(G_F_RANGE.1).unwrap(), S_R_RANGE.1, epsilon = tol::EXACT);
        assert!(sagittal_s_r(3.0).is_err() && sagittal_s_r(f64::NAN).is_err());
    }

    #[test]
    fn centre_of_the_human_ranges_is_upright() {
        let m = Design::default().build().unwrap();
        let h = HumanAngles { s_f: -PI / 12.0, s_a: PI / 12.0, s_r: 0.0 };
        for mapping in [HumanMapping::PlatformOrientation, HumanMapping::LinkDirection] {
            let p = m.platform_from_human(&h, &BaseMounting::default(), mapping).unwrap();
            assert!(p.inclination() < 1e-9, "{mapping:?}: {p:?}");
            assert_relative_eq!(kin_core::wrap_to_pi(p.phi_r + p.phi_f - m.phi_r0()), 0.0, epsilon = 1e-9);
        }
    }

    #[test]
    fn link_mapping_reaches_s_max_exactly() {
        let m = Design::default().build().unwrap();
        let mount = BaseMounting { forward_rad: 0.0, upward_rad: 0.0 };
        let h = HumanAngles { s_f: 0.0, s_a: PI / 12.0, s_r: 0.0 };
        let p = m.platform_from_human(&h, &mount, HumanMapping::LinkDirection).unwrap();
        assert_relative_eq!(p.inclination(), m.phi_max(), epsilon = 1e-12);
        let h = HumanAngles { s_a: PI / 10.0, ..h };
        assert!(m.platform_from_human(&h, &mount, HumanMapping::LinkDirection).is_err());
    }

    #[test]
    fn coverage_of_the_planar_ranges() {
        // docs/errata.md: with the default mounting the platform reading covers the frontal and
        // horizontal ranges completely, the link reading less than half of either (a cap of
        // radius s_max cannot hold the s_A = π/6 and s_F = -π/6 directions with the neutral one).
        let m = Design::default().build().unwrap();
        let mount = BaseMounting::default();
        let p = m.human_coverage(&mount, HumanMapping::PlatformOrientation, 41).unwrap();
        assert_eq!((p.frontal, p.horizontal), (1.0, 1.0), "{p:?}");
        let l = m.human_coverage(&mount, HumanMapping::LinkDirection, 41).unwrap();
        assert!(l.frontal < 0.5 && l.horizontal < 0.5, "{l:?}");
    }

    #[test]
    fn coverage_counts_are_fractions() {
        let m = Design::default().build().unwrap();
        let c = m.human_coverage(&BaseMounting::default(), HumanMapping::PlatformOrientation, 7).unwrap();
        for f in [c.frontal, c.horizontal, c.sagittal, c.combined] {
            assert!((0.0..=1.0).contains(&f));
        }
        assert!(m.human_coverage(&BaseMounting::default(), HumanMapping::LinkDirection, 1).is_err());
    }
}
