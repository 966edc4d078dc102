//! Inertial parameters of one link, and the external wrench on the end effector.

use super::error::{DynamicsError, Result};
use kin_core::input::Sci;

/// The largest link mass (kg) accepted: far beyond any arm, small enough that momenta stay finite.
pub const MAX_MASS_KG: f64 = 1e6;
/// The largest |entry| of an inertia tensor (kg m²) accepted.
pub const MAX_INERTIA: f64 = 1e9;
/// The largest |component| of an external force (N) or moment (N m) accepted.
pub const MAX_WRENCH: f64 = 1e6;
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// The inertial parameters of one rigid link, in that link's DH frame `F_i` (the frame of
/// the link transform `T_i^{i-1}`, Korayem Eq. (3-1)).
///
/// * `mass` in kg;
/// * `com`: the centre of mass in `F_i` coordinates (m);
/// * `inertia`: the inertia tensor about the centre of mass, in `F_i` axes (kg m²) — the
///   `I_A` of Korayem Eq. (5-1) once rotated into the base frame.
///
/// ```
/// use serial_arm_dh::dynamics::LinkInertia;
/// use nalgebra::{Matrix3, Vector3};
/// // A 2 kg slender rod of length 0.3 m along -x of its frame, about its middle.
/// let rod = LinkInertia::rod(2.0, Vector3::new(-0.3, 0.0, 0.0), Vector3::zeros(), 0.0);
/// assert!((rod.inertia[(1, 1)] - 2.0 * 0.09 / 12.0).abs() < 1e-15);
/// assert!(rod.validate(0).is_ok());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkInertia {
    /// Mass (kg).
    pub mass: f64,
    /// Centre of mass in the link's DH frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, in the link frame's axes (kg m²).
    pub inertia: Matrix3<f64>,
}

impl LinkInertia {
    /// A massless link.
    pub const ZERO: Self = Self {
        mass: 0.0,
        com: Vector3::new(0.0, 0.0, 0.0),
        inertia: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// A point mass at `com`.
    pub fn point(mass: f64, com: Vector3<f64>) -> Self {
        Self { mass, com, inertia: Matrix3::zeros() }
    }

    /// A uniform slender rod from `start` to `end` (link-frame points), thickened to a solid
    /// cylinder of `radius` (m): `I = m L²/12 + m r²/4` across the rod, `m r²/2` along it.
    pub fn rod(mass: f64, start: Vector3<f64>, end: Vector3<f64>, radius: f64) -> Self {
        let axis = end - start;
        let len = axis.norm();
        let across = mass * (len * len / 12.0 + radius * radius / 4.0);
        let along = mass * radius * radius / 2.0;
        Self::axisymmetric(mass, (start + end) / 2.0, axis, along, across)
    }

    /// A body symmetric about `axis` (any non-zero direction; if zero, the inertia is
    /// isotropic with `across`): moment `along` about the axis, `across` about every
    /// perpendicular axis through the centre of mass.
    pub fn axisymmetric(mass: f64, com: Vector3<f64>, axis: Vector3<f64>, along: f64, across: f64) -> Self {
        let n = axis.norm();
        let u = if n > 0.0 { axis / n } else { Vector3::zeros() };
        let inertia = Matrix3::identity() * across + u * u.transpose() * (along - across);
        Self { mass, com, inertia }
    }

    /// The inertia about the link frame's origin (parallel-axis theorem, Steiner):
    /// `I_O = I_C + m (|c|² 1 - c cᵀ)`.
    pub fn inertia_about_origin(&self) -> Matrix3<f64> {
        let c = self.com;
        self.inertia + (Matrix3::identity() * c.norm_squared() - c * c.transpose()) * self.mass
    }

    /// The same body seen from a frame `G` with `F_i = G · (r, p)`, i.e. a point `x` in `F_i`
    /// is `r x + p` in `G`.
    pub fn transformed(&self, r: &Matrix3<f64>, p: &Vector3<f64>) -> Self {
        Self { mass: self.mass, com: r * self.com + p, inertia: r * self.inertia * r.transpose() }
    }

    /// Two bodies rigidly joined, in the same frame (masses add; the inertia about the joint
    /// centre of mass by the parallel-axis theorem). Two massless bodies give a massless one.
    pub fn combined(&self, other: &Self) -> Self {
        let m = self.mass + other.mass;
        if m <= 0.0 {
            return Self::ZERO;
        }
        let com = (self.com * self.mass + other.com * other.mass) / m;
        let shift = |b: &Self| {
            let d = b.com - com;
            b.inertia + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * b.mass
        };
        Self { mass: m, com, inertia: shift(self) + shift(other) }
    }

    /// Checks that this is a physical rigid body: finite numbers, `mass >= 0`, a symmetric
    /// inertia (to 1e-12 relative) whose principal moments are `>= 0` and satisfy the triangle
    /// inequality `I_1 + I_2 >= I_3` (to 1e-9 relative, for slender rods whose moments sit on
    /// the boundary). `link` names the link in the error.
    pub fn validate(&self, link: usize) -> Result<()> {
        if !(self.mass >= 0.0 && self.mass <= MAX_MASS_KG) {
            return Err(DynamicsError::BadMass { link, mass: self.mass });
        }
        let bad = |reason: String| DynamicsError::BadInertia { link, reason };
        kin_core::input::bounded_all("centre of mass (m)", self.com.as_slice(), crate::error::MAX_LENGTH_M)?;
        kin_core::input::bounded_all("inertia tensor (kg m^2)", self.inertia.as_slice(), MAX_INERTIA)?;
        let scale = self.inertia.abs().max().max(f64::MIN_POSITIVE);
        let asym = (self.inertia - self.inertia.transpose()).abs().max();
        if !(asym <= 1e-12 * scale) {
            return Err(bad(format!("not symmetric (largest |I - Iᵀ| entry {})", Sci(asym))));
        }
        let ev = self.inertia.symmetric_eigenvalues();
        let (mut e0, mut e1, mut e2) = (ev[0], ev[1], ev[2]);
        if e0 > e1 {
            core::mem::swap(&mut e0, &mut e1);
        }
        if e1 > e2 {
            core::mem::swap(&mut e1, &mut e2);
        }
        if e0 > e1 {
            core::mem::swap(&mut e0, &mut e1);
        }
        if e0 < -1e-12 * scale {
            return Err(bad(format!("principal moment {} kg m² is negative", Sci(e0))));
        }
        if e0 + e1 < e2 - 1e-9 * scale {
            return Err(bad(format!(
                "principal moments {}, {}, {} violate I1 + I2 >= I3",
                Sci(e0),
                Sci(e1),
                Sci(e2)
            )));
        }
        Ok(())
    }
}

/// A wrench the environment exerts on the end effector: force and moment in base-frame
/// coordinates, the force acting at the origin of the last DH frame `F_N` (the wrist of
/// Korayem's arm). It enters Korayem Eq. (5-1) as `F_ext` in `Q = τ + Jᵀ F_ext`, with `J` the
/// 6×N geometric Jacobian of that point (linear rows first).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wrench {
    /// Force on the end effector (N), base frame.
    pub force: Vector3<f64>,
    /// Moment on the end effector (N m), base frame.
    pub moment: Vector3<f64>,
}

impl Wrench {
    /// Checks the force and moment: finite, each component within ± `MAX_WRENCH`.
    pub fn validate(&self) -> Result<()> {
        kin_core::input::bounded_all("external force (N)", self.force.as_slice(), MAX_WRENCH)?;
        kin_core::input::bounded_all("external moment (N m)", self.moment.as_slice(), MAX_WRENCH)?;
        Ok(())
    }

    /// A pure force at the end-frame origin.
    pub fn force(force: Vector3<f64>) -> Self {
        Self { force, moment: Vector3::zeros() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rod_and_combination_agree_with_textbook_moments() {
        // Two half rods joined make the whole rod.
        let a = LinkInertia::rod(1.0, Vector3::zeros(), Vector3::new(0.5, 0.0, 0.0), 0.0);
        let b = LinkInertia::rod(1.0, Vector3::new(0.5, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0), 0.0);
        let whole = a.combined(&b);
        let expected = LinkInertia::rod(2.0, Vector3::zeros(), Vector3::new(1.0, 0.0, 0.0), 0.0);
        assert!((whole.inertia - expected.inertia).norm() < 1e-15);
        assert!((whole.com - expected.com).norm() < 1e-15);
        // About the end: m L² / 3.
        assert!((expected.inertia_about_origin()[(2, 2)] - 2.0 / 3.0).abs() < 1e-15);
    }

    #[test]
    fn invalid_bodies_are_rejected_with_the_link_named() {
        let mut b = LinkInertia::point(1.0, Vector3::zeros());
        b.mass = -1.0;
        assert!(matches!(b.validate(3), Err(DynamicsError::BadMass { link: 3, .. })));
        let mut b = LinkInertia::point(1.0, Vector3::zeros());
        b.inertia = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0, 3.0));
        let msg = b.validate(2).unwrap_err().to_string();
        assert!(msg.contains("link 2") && msg.contains("I1 + I2 >= I3"), "{msg}");
        b.inertia = Matrix3::from_diagonal(&Vector3::new(-1.0, 1.0, 1.0));
        assert!(b.validate(0).is_err());
        b.inertia = Matrix3::new(1.0, 0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        assert!(b.validate(0).unwrap_err().to_string().contains("symmetric"));
        b.inertia[(0, 0)] = f64::NAN;
        assert!(b.validate(0).is_err());
    }
}
