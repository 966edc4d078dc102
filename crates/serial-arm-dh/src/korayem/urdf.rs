//! Korayem's arm as URDF: the matrices (3-1), the ranges (4-1) and de Leva's inertias, under a
//! `world` link whose z is up (Korayem's base z points down, see
//! [`super::anthropometry::KORAYEM_GRAVITY`]).

use nalgebra::{Isometry3, Vector3};
use serde::{Deserialize, Serialize};

use super::anthropometry::{BodyParams, korayem_dynamic_chain_with};
use super::model::{KorayemGeometry, limits};
use crate::dynamics::Result;
use crate::urdf::to_urdf_in_world;

/// The design file of `cargo xtask urdf korayem --design FILE`: Korayem's lengths and the
/// subject (both optional, defaulting to the paper's lengths and de Leva's reference male).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct KorayemDesign {
    /// Link lengths (m).
    pub geometry: KorayemGeometry,
    /// Body mass, stature, sex, hand.
    pub body: BodyParams,
}

/// The URDF text of Korayem's arm for `design`, robot name `korayem`.
///
/// ```
/// use serial_arm_dh::korayem::urdf::{KorayemDesign, korayem_urdf};
/// let urdf = korayem_urdf(&KorayemDesign::default()).unwrap();
/// assert!(urdf.contains("<robot name=\"korayem\">") && urdf.matches("type=\"revolute\"").count() == 6);
/// ```
pub fn korayem_urdf(design: &KorayemDesign) -> Result<String> {
    let arm = korayem_dynamic_chain_with(&design.geometry, &design.body)?;
    // Korayem's +z points down: a `world` link turned by π about x makes the file's z up, as
    // simulators assume.
    let world = Isometry3::rotation(Vector3::x() * core::f64::consts::PI);
    to_urdf_in_world(arm.links(), arm.inertia(), &limits(), "korayem", &world)
}
