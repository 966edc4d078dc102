//! The design parameters of Tb. 4 and the derived geometry of Eqs. (4)-(6) and (8)-(10).
//!
//! [`Design`] is what a user writes (serde, TOML or JSON; every field optional, defaulting to the
//! paper's values); [`Mechanism`] is a validated design with its derived quantities, the type
//! every kinematic function takes.
//!
//! Lengths are in units of `h` times [`Design::h`]: with the default `h = 1` every length is in
//! units of the shoulder size h, as the paper reports them; [`Design::physical_model`] sets
//! `h = 0.17` m, the size of the paper's physical model (Sec. 5, Fig. 9), so lengths are in metres.

use core::f64::consts::{FRAC_PI_2, PI, TAU};
use kin_core::input::in_range;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::{Result, ShoulderError};

/// The shoulder size of the paper's physical model, h = 17 cm (Sec. 5), in metres.
pub const PHYSICAL_MODEL_H_M: f64 = 0.17;

/// The valid range of [`Design::h`] (length unit): wide enough for metres, millimetres or units
/// of h, narrow enough that no squared length overflows or underflows.
pub const H_RANGE: (f64, f64) = (1e-6, 1e6);
/// The valid range of the size ratios [`Design::r_b_over_h`] and [`Design::r_p_over_h`] (and
/// the lower end of [`Design::d_over_h`], whose upper end is 1).
pub const RATIO_RANGE: (f64, f64) = (1e-6, 1e3);
/// The smallest angle limit accepted (rad): s_max, φ_max and the workspace inclination.
pub const MIN_ANGLE: f64 = 1e-6;
/// The largest double below π/2: s_max and φ_max must be less than a right angle.
const BELOW_RIGHT_ANGLE: f64 = FRAC_PI_2.next_down();

/// The input parameters of the parallel shoulder (Tb. 4), the starting angle φ_R0 and the
/// workspace limits.
///
/// ```
/// use parallel_shoulder::design::Design;
/// let m = Design::default().build()?;
/// // Eq. (4): a = d sin s_max / sin φ_max with d = 4/5 h.
/// assert!((m.a() - 0.8 * (std::f64::consts::PI / 12.0).sin() / (0.175 * std::f64::consts::PI).sin()).abs() < 1e-15);
/// # Ok::<(), parallel_shoulder::ShoulderError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Design {
    /// The shoulder size h, the unit of every length (1 for "units of h"; 0.17 for metres).
    pub h: f64,
    /// Maximum inclination s_max of the shoulder link O-G about z (rad); Tb. 4: π/12.
    pub s_max_rad: f64,
    /// Maximum inclination φ_max of the platform about C (rad); Tb. 4: 21π/120.
    pub phi_max_rad: f64,
    /// |OG| at maximum inclination, d, as a fraction of h; Tb. 4: 4/5.
    pub d_over_h: f64,
    /// Radius r_B of the base attachment circle, as a fraction of h; Tb. 4: 8/17.
    pub r_b_over_h: f64,
    /// Radius r_P of the platform attachment circle, as a fraction of h; Tb. 4: 4/17.
    pub r_p_over_h: f64,
    /// The starting angle φ_R0 (rad) of the shoulder rotation; the paper's choice is -π/3 (Sec. 5).
    pub phi_r0_rad: f64,
    /// The workspace (our reading; see [`WorkspaceLimits`]).
    pub workspace: WorkspaceLimits,
}

impl Default for Design {
    /// The paper's Tb. 4 with φ_R0 = -π/3, in units of h.
    fn default() -> Self {
        Self {
            h: 1.0,
            s_max_rad: PI / 12.0,
            phi_max_rad: 21.0 * PI / 120.0,
            d_over_h: 4.0 / 5.0,
            r_b_over_h: 8.0 / 17.0,
            r_p_over_h: 4.0 / 17.0,
            phi_r0_rad: -PI / 3.0,
            workspace: WorkspaceLimits::default(),
        }
    }
}

impl Design {
    /// The paper's design at the size of its physical model, h = 0.17 m: lengths in metres.
    pub fn physical_model() -> Self {
        Self { h: PHYSICAL_MODEL_H_M, ..Self::default() }
    }

    /// The same design with another starting angle φ_R0 (rad), as Figs. 6-8 sweep it.
    pub fn with_phi_r0(self, phi_r0_rad: f64) -> Self {
        Self { phi_r0_rad, ..self }
    }

    /// Validates the design and derives a, l0min, l0max and the attachment points.
    ///
    /// Errors ([`ShoulderError::Input`] unless named): a non-finite value; `h` outside
    /// [`H_RANGE`]; `d/h` outside [1e-6, 1]; `r_B/h` or `r_P/h` outside [`RATIO_RANGE`]; `s_max`
    /// or `φ_max` outside [[`MIN_ANGLE`], π/2); `φ_R0` outside [-2π, 2π];
    /// [`ShoulderError::InclinationLimits`] when `φ_max <= s_max`;
    /// [`ShoulderError::CentralLegRange`] when `l0max <= l0min` (no stroke for the central leg);
    /// a workspace limit out of range or an empty rotation range
    /// ([`WorkspaceLimits`]).
    pub fn build(&self) -> Result<Mechanism> {
        Mechanism::new(*self)
    }
}

/// The workspace limits, a table of the design file (our reading of "the workspace"; see
/// [`crate::workspace`]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct WorkspaceLimits {
    /// Largest inclination φ (rad); `None` means φ_max of the design.
    pub inclination_max_rad: Option<f64>,
    /// Smallest φ_R - φ_R0 (rad); default -π/10 (Tb. 3, lower limit of s_R).
    pub rotation_min_rad: f64,
    /// Largest φ_R - φ_R0 (rad); default π/30 (Tb. 3, upper limit of s_R).
    pub rotation_max_rad: f64,
}

impl Default for WorkspaceLimits {
    fn default() -> Self {
        Self { inclination_max_rad: None, rotation_min_rad: -PI / 10.0, rotation_max_rad: PI / 30.0 }
    }
}

impl WorkspaceLimits {
    /// Errors: the inclination limit outside [[`MIN_ANGLE`], φ_max]; a rotation limit outside
    /// [-2π, 2π]; `min >= max` or a range of 2π or more
    /// ([`ShoulderError::EmptyRotationRange`]).
    fn validate(&self, phi_max: f64) -> Result<()> {
        if let Some(v) = self.inclination_max_rad {
            in_range("workspace.inclination_max_rad", v, MIN_ANGLE, phi_max)?;
        }
        let (min, max) = (self.rotation_min_rad, self.rotation_max_rad);
        in_range("workspace.rotation_min_rad", min, -TAU, TAU)?;
        in_range("workspace.rotation_max_rad", max, -TAU, TAU)?;
        if !(min < max && max - min < TAU) {
            return Err(ShoulderError::EmptyRotationRange { min, max });
        }
        Ok(())
    }
}

/// A validated [`Design`] with the geometry derived from it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mechanism {
    design: Design,
    a: f64,
    l0_min: f64,
    l0_max: f64,
    base: [Vector3<f64>; 3],
    platform: [Vector3<f64>; 3],
    /// k = π / (2 φ_max), the rate of Eq. (13)'s cosine (once, not a division per pose).
    law_rate: f64,
}

/// The three attachment directions of Eqs. (8)-(10) (Fig. 5): at 90°, 210° and 330° about z.
fn attachment_directions() -> [Vector3<f64>; 3] {
    let c = 3f64.sqrt() / 2.0;
    [Vector3::new(0.0, 1.0, 0.0), Vector3::new(-c, -0.5, 0.0), Vector3::new(c, -0.5, 0.0)]
}

impl Mechanism {
    fn new(design: Design) -> Result<Self> {
        let h = in_range("h", design.h, H_RANGE.0, H_RANGE.1)?;
        let s_max = in_range("s_max_rad", design.s_max_rad, MIN_ANGLE, BELOW_RIGHT_ANGLE)?;
        let phi_max = in_range("phi_max_rad", design.phi_max_rad, MIN_ANGLE, BELOW_RIGHT_ANGLE)?;
        // Written so that NaN fails it (the inputs are checked finite above anyway).
        let ordered = phi_max > s_max;
        if !ordered {
            return Err(ShoulderError::InclinationLimits { s_max, phi_max });
        }
        let d = in_range("d_over_h", design.d_over_h, RATIO_RANGE.0, 1.0)? * h;
        let r_b = in_range("r_b_over_h", design.r_b_over_h, RATIO_RANGE.0, RATIO_RANGE.1)? * h;
        let r_p = in_range("r_p_over_h", design.r_p_over_h, RATIO_RANGE.0, RATIO_RANGE.1)? * h;
        in_range("phi_r0_rad", design.phi_r0_rad, -TAU, TAU)?;
        design.workspace.validate(phi_max)?;
        // Eq. (4), with the printed 4/5 h read as d (Tb. 4 gives d = 4/5 h).
        let a = d * s_max.sin() / phi_max.sin();
        // Eq. (5).
        let l0_min = d * (phi_max - s_max).sin() / phi_max.sin();
        // Eq. (6).
        let l0_max = h - a;
        let stroke = l0_max > l0_min;
        if !stroke {
            return Err(ShoulderError::CentralLegRange { l0_min, l0_max });
        }
        let dirs = attachment_directions();
        let base = dirs.map(|u| u * r_b);
        let platform = dirs.map(|u| u * r_p + Vector3::new(0.0, 0.0, a));
        Ok(Self {
            design,
            a,
            l0_min,
            l0_max,
            base,
            platform,
            law_rate: core::f64::consts::FRAC_PI_2 / phi_max,
        })
    }

    /// The design this mechanism was built from.
    #[inline]
    pub fn design(&self) -> &Design {
        &self.design
    }

    /// The shoulder size h (the length unit times the scale of [`Design::h`]).
    #[inline]
    pub fn h(&self) -> f64 {
        self.design.h
    }

    /// Distance a from C to the platform plane, Eq. (4).
    #[inline]
    pub fn a(&self) -> f64 {
        self.a
    }

    /// The shortest central leg, at φ = φ_max, Eq. (5).
    #[inline]
    pub fn l0_min(&self) -> f64 {
        self.l0_min
    }

    /// The longest central leg, at φ = 0, Eq. (6).
    #[inline]
    pub fn l0_max(&self) -> f64 {
        self.l0_max
    }

    /// φ_max (rad).
    #[inline]
    pub fn phi_max(&self) -> f64 {
        self.design.phi_max_rad
    }

    /// k = π / (2 φ_max) of Eq. (13): `l0 = l0min + (l0max − l0min) cos(k φ)`.
    #[inline]
    pub(crate) fn law_rate(&self) -> f64 {
        self.law_rate
    }

    /// The starting angle φ_R0 (rad).
    #[inline]
    pub fn phi_r0(&self) -> f64 {
        self.design.phi_r0_rad
    }

    /// The base attachment points b_1, b_2, b_3 of Eqs. (8)-(10), base frame, origin O.
    #[inline]
    pub fn base_points(&self) -> &[Vector3<f64>; 3] {
        &self.base
    }

    /// The platform attachment points p_1, p_2, p_3 of Eqs. (8)-(10), platform frame, origin C.
    #[inline]
    pub fn platform_points(&self) -> &[Vector3<f64>; 3] {
        &self.platform
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;
    use kin_core::tol;

    #[test]
    fn paper_values_of_eqs_4_to_6() {
        let m = Design::default().build().unwrap();
        // Hand evaluation of Eqs. (4)-(6) with Tb. 4 (sin 15° = 0.258819, sin 31.5° = 0.522499,
        // sin 16.5° = 0.284015); 1e-5 covers the six printed digits.
        assert_relative_eq!(m.a(), 0.8 * 0.258819 / 0.522499, epsilon = 1e-5);
        assert_relative_eq!(m.l0_min(), 0.8 * 0.284015 / 0.522499, epsilon = 1e-5);
        assert_relative_eq!(m.l0_max(), 1.0 - m.a(), epsilon = tol::EXACT);
        assert_relative_eq!(m.a(), 0.396279, epsilon = 1e-6);
        assert_relative_eq!(m.l0_min(), 0.434857, epsilon = 1e-6);
        assert_relative_eq!(m.l0_max(), 0.603721, epsilon = 1e-6);
    }

    #[test]
    fn og_is_h_upright_and_d_at_full_inclination() {
        for design in [Design::default(), Design::physical_model()] {
            let m = design.build().unwrap();
            let h = m.h();
            assert_relative_eq!(m.og_distance(m.l0_max(), 0.0).unwrap(), h, epsilon = tol::EXACT);
            assert_relative_eq!(
                m.og_distance(m.l0_min(), m.phi_max()).unwrap(),
                0.8 * h,
                epsilon = tol::EXACT
            );
            // The link then leans by exactly s_max (Fig. 4).
            assert_relative_eq!(
                m.link_inclination(m.phi_max()).unwrap(),
                design.s_max_rad,
                epsilon = tol::EXACT
            );
        }
    }

    #[test]
    fn physical_model_scales_lengths() {
        let (u, p) = (Design::default().build().unwrap(), Design::physical_model().build().unwrap());
        assert_relative_eq!(p.a(), 0.17 * u.a(), epsilon = tol::EXACT);
        assert_relative_eq!(p.base_points()[2], 0.17 * u.base_points()[2], epsilon = tol::EXACT);
        assert_relative_eq!(p.base_points()[0].y, 0.17 * 8.0 / 17.0, epsilon = tol::EXACT);
    }

    #[test]
    fn link_inclination_inverts() {
        let m = Design::default().build().unwrap();
        for k in 0..=10 {
            let phi = m.phi_max() * k as f64 / 10.0;
            let s = m.link_inclination(phi).unwrap();
            assert_relative_eq!(m.inclination_from_link(s).unwrap(), phi, epsilon = tol::ROUND_TRIP);
        }
        assert!(m.inclination_from_link(0.3).is_err());
        assert!(m.inclination_from_link(f64::NAN).is_err());
    }

    #[test]
    fn inconsistent_designs_are_rejected() {
        let d = Design::default();
        let e = Design { phi_max_rad: d.s_max_rad, ..d }.build().unwrap_err();
        assert!(matches!(e, ShoulderError::InclinationLimits { .. }), "{e}");
        assert!(e.to_string().contains("phi_max"));
        let e = Design { r_b_over_h: -0.1, ..d }.build().unwrap_err();
        assert!(e.to_string().contains("r_b_over_h = -0.1"), "{e}");
        assert!(Design { r_p_over_h: 0.0, ..d }.build().is_err());
        assert!(Design { h: f64::NAN, ..d }.build().is_err());
        assert!(Design { d_over_h: 1.2, ..d }.build().is_err());
        assert!(Design { s_max_rad: 2.0, ..d }.build().is_err());
        // d close to h leaves no stroke for the central leg.
        let e = Design { d_over_h: 0.99, s_max_rad: 0.5, phi_max_rad: 0.55, ..d }.build().unwrap_err();
        assert!(matches!(e, ShoulderError::CentralLegRange { .. }), "{e}");
    }

    #[test]
    fn huge_or_tiny_sizes_are_rejected() {
        // Issue 10: h = 1e300 used to build, and `inverse` then returned infinite lengths.
        let d = Design::default();
        for h in [1e300, 1e7, 1e-300, 0.0, -1.0] {
            let e = Design { h, ..d }.build().unwrap_err();
            assert!(matches!(e, ShoulderError::Input(_)), "{e}");
            assert!(e.to_string().starts_with("h = "), "{e}");
        }
        assert!(Design { r_b_over_h: 1e200, ..d }.build().is_err());
        assert!(Design { phi_r0_rad: 1e300, ..d }.build().is_err());
        // The largest accepted sizes give finite lengths.
        let big = Design { h: H_RANGE.1, r_b_over_h: RATIO_RANGE.1, r_p_over_h: RATIO_RANGE.1, ..d };
        let m = big.build().unwrap();
        let p = crate::inverse::PlatformAngles::new(0.3, -0.2, 1.0);
        assert!(m.inverse(&p).unwrap().actuators().iter().all(|l| l.is_finite()));
    }

    #[test]
    fn design_files_round_trip_and_default_missing_fields() {
        let d: Design = toml::from_str("phi_r0_rad = -0.5").unwrap();
        assert_eq!(d, Design::default().with_phi_r0(-0.5));
        let text = toml::to_string(&Design::physical_model()).unwrap();
        assert_eq!(toml::from_str::<Design>(&text).unwrap(), Design::physical_model());
        let json: Design =
            serde_json::from_str("{\"h\": 0.17, \"workspace\": {\"rotation_max_rad\": 0.2}}").unwrap();
        assert_eq!((json.h, json.workspace.rotation_max_rad), (0.17, 0.2));
        assert!(toml::from_str::<Design>("phi_r0 = -0.5").is_err(), "unknown fields are errors");
    }
}
