//! Korayem's arm as URDF: the matrices (3-1), the ranges (4-1) and de Leva's inertias, under a
//! `world` link whose z is up (Korayem's base z points down, see
//! [`super::anthropometry::KORAYEM_GRAVITY`]).

use super::anthropometry::korayem_dynamic_chain_with;
use super::design::{Design, NEEDS_KORAYEM_ARM};
use super::model::limits;
use crate::dynamics::Result;
use crate::error::ArmError;
use crate::urdf::to_urdf_in_world;
use nalgebra::{Isometry3, Vector3};

/// The URDF text of Korayem's arm for `design` (its lengths and subject), robot name `korayem`.
/// A design that gives a general `chain` is an error: its URDF is `urdf chain`'s.
///
/// ```
/// use serial_arm_dh::korayem::{Design, urdf::korayem_urdf};
/// let urdf = korayem_urdf(&Design::default()).unwrap();
/// assert!(urdf.contains("<robot name=\"korayem\">") && urdf.matches("type=\"revolute\"").count() == 6);
/// ```
pub fn korayem_urdf(design: &Design) -> Result<String> {
    if !design.is_korayem_arm() {
        return Err(ArmError::InvalidChain { reason: format!("the Korayem URDF {NEEDS_KORAYEM_ARM}") }.into());
    }
    let arm = korayem_dynamic_chain_with(&design.geometry, &design.body)?;
    // Korayem's +z points down: a `world` link turned by π about x makes the file's z up, as
    // simulators assume.
    let world = Isometry3::rotation(Vector3::x() * core::f64::consts::PI);
    to_urdf_in_world(arm.links(), arm.inertia(), &limits(), "korayem", &world)
}
