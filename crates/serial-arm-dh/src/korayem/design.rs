//! Korayem's mechanism as one design: what every figure, the exploration metrics and the exports
//! read, each the part it needs.
//!
//! A design file (`--design FILE`, TOML or JSON, parsed through
//! `workspace_sweep::figure::DesignFile`) may give any part; a part it leaves out is the paper's.
//! Unknown keys are errors, so a misspelled table never falls back to the paper's silently.
//!
//! | part | default | read by |
//! |---|---|---|
//! | `geometry` | the link lengths of Eq. (3-1): 0.11, 0.27, 0.23 m | every figure, the metrics |
//! | `chain` | none: Korayem's arm from `geometry`, with the ranges of Eq. (4-1) | the kinematic figures |
//! | `torso` | [`super::torso`], the assumed elliptical cylinder | the workspace figures and metrics |
//! | `body` | de Leva's reference male ([`BodyParams`]) | the torque figures and metrics |
//! | `path` | the paper's hand-rim arc and the 0.5 s push ([`PropulsionPath`]) | the joint and torque figures, the metrics |
//! | `rim_force` | the assumed half-sine hand-rim force ([`HandRimForce`]) | the torque figures and metrics |
//! | `seed` | Table 2's base position (Korayem's arm), mid-range (a `chain`) | the continuation branch of Fig. 5 |
//!
//! A `chain` replaces Korayem's arm by a general DH chain of 1 to 8 joints (see
//! [`crate::chain::ChainSpec`]) in the kinematic figures (plan, volume, membership, joints). The
//! dynamic figures and the exploration metrics need Korayem's structure (de Leva's segments sit
//! on its links), so with a `chain` they report that they do not apply.

use serde::{Deserialize, Serialize};

use super::anthropometry::{BodyParams, korayem_dynamic_chain_with};
use super::model::{self, KorayemGeometry};
use super::path::PropulsionPath;
use super::torques::HandRimForce;
use crate::chain::ChainSpec;
use crate::dynamics::DynamicsError;
use crate::error::ArmError;
use crate::workspace::Torso;

/// Korayem's arm, its body and its wheelchair task: the one design type of this mechanism.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Design {
    /// Link lengths of Korayem's arm (m).
    pub geometry: KorayemGeometry,
    /// A general DH chain instead of Korayem's arm, for the kinematic figures only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub chain: Option<ChainSpec>,
    /// The body the arm must not enter (base-frame metres).
    pub torso: Torso,
    /// The subject whose segments give the link inertias (de Leva 1996).
    pub body: BodyParams,
    /// The hand-rim arc and the push duration.
    pub path: PropulsionPath,
    /// The assumed hand-rim force.
    pub rim_force: HandRimForce,
    /// Seed of the first path point's inverse kinematics, one value per joint (deg for a
    /// revolute joint, m for a prismatic one); default: see [`Design::seed`].
    #[serde(skip_serializing_if = "Option::is_none")]
    pub seed: Option<Vec<f64>>,
}

impl Default for Design {
    /// The paper's: Korayem's arm, the assumed torso, de Leva's reference male, the paper's
    /// path, the assumed rim force, the continuation from Table 2's base position.
    fn default() -> Self {
        Self {
            geometry: KorayemGeometry::default(),
            chain: None,
            torso: model::torso(),
            body: BodyParams::default(),
            path: PropulsionPath::default(),
            rim_force: HandRimForce::default(),
            seed: None,
        }
    }
}

/// Why a part of the toolkit does not apply to a design (it gives a general chain).
pub const NEEDS_KORAYEM_ARM: &str =
    "needs Korayem's arm (de Leva's segments sit on its links); the design gives a general `chain`";

impl Design {
    /// Checks every part but a general `chain`: the lengths and the body through the dynamic
    /// chain they build, the path, the torso and the rim force. A `chain` is checked where it is built for its
    /// joint count ([`ChainSpec::build`]).
    pub fn validate(&self) -> Result<(), DynamicsError> {
        korayem_dynamic_chain_with(&self.geometry, &self.body)?;
        self.path.validate()?;
        self.torso.validate()?;
        self.rim_force.validate()?;
        Ok(())
    }

    /// The chain of the kinematic figures: the design's `chain`, else Korayem's arm.
    pub fn kinematic_chain(&self) -> Result<ChainSpec, ArmError> {
        match &self.chain {
            Some(c) => Ok(c.clone()),
            None => Ok(model::arm_with(&self.geometry)?.to_spec()),
        }
    }

    /// Whether the design is Korayem's arm (no general `chain`), which the dynamic figures and
    /// the exploration metrics need.
    pub fn is_korayem_arm(&self) -> bool {
        self.chain.is_none()
    }

    /// The seed of the continuation branch (deg or m per joint): the design's, else Table 2's
    /// base position for Korayem's arm, else `None` (mid-range of a general chain).
    pub fn seed(&self) -> Option<Vec<f64>> {
        match (&self.seed, &self.chain) {
            (Some(s), _) => Some(s.clone()),
            (None, None) => Some(model::BASE_POSITION_DEG.to_vec()),
            (None, Some(_)) => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_the_paper_and_round_trips() {
        let d = Design::default();
        d.validate().unwrap();
        assert_eq!(d.kinematic_chain().unwrap(), model::arm().to_spec());
        assert_eq!(d.seed().unwrap(), model::BASE_POSITION_DEG.to_vec());
        let toml_text = toml::to_string(&d).unwrap();
        assert_eq!(toml::from_str::<Design>(&toml_text).unwrap(), d);
        let json = serde_json::to_string(&d).unwrap();
        assert_eq!(serde_json::from_str::<Design>(&json).unwrap(), d);
        // An empty file is the paper's design.
        assert_eq!(toml::from_str::<Design>("").unwrap(), d);
    }

    #[test]
    fn unknown_keys_and_bad_parts_are_errors() {
        assert!(toml::from_str::<Design>("[geometri]\nshoulder_m = 0.1\n").is_err());
        let mut d = Design::default();
        d.geometry.forearm_m = -0.2;
        let e = d.validate().unwrap_err().to_string();
        assert!(e.contains("forearm"), "{e}");
    }

    #[test]
    fn a_general_chain_seeds_mid_range_and_is_not_korayem_arm() {
        let d = Design { chain: Some(model::arm().to_spec()), ..Design::default() };
        assert!(!d.is_korayem_arm());
        assert_eq!(d.seed(), None);
        d.validate().unwrap();
    }
}
