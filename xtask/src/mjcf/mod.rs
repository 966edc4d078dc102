//! `cargo xtask mjcf`: the three mechanisms as MuJoCo MJCF models, closed loops as
//! `equality connect` constraints between sites, and the reference data (poses from our own
//! kinematics and dynamics) that `sim/` checks inside MuJoCo. This module only parses the
//! design file and dispatches by canonical name; the builders live in the mechanism crates:
//!
//! | model | builder | what the reference data holds |
//! |---|---|---|
//! | Lenarčič's parallel shoulder | `parallel_shoulder::mjcf` | joint values of 100 IK poses, 20 commanded poses with the direct kinematics' workspace assembly |
//! | Suh's closed-loop arm | `actuated_arm::mjcf` | joint values of 100 IK poses (shoulder, elbow, wrist), 20 commanded poses |
//! | Korayem's arm | `serial_arm_dh::korayem::mjcf` | 100 random states with our RNEA torques and CRBA mass matrix |
//!
//! The general pieces (element builder, keyframes, the telescopic leg, the MJCF tree as URDF,
//! [`ExportError`]) are `workspace_sweep::export`. The body, joint, site and actuator names are a
//! contract, listed in README.md ("Simulators") and asserted by the tests.

use serde::de::DeserializeOwned;
use workspace_sweep::export::ExportError;
pub use workspace_sweep::export::{Export, MAX_POSES};
use workspace_sweep::figure::DesignFile;

use crate::error::{Result, XtaskError};

/// The models `cargo xtask mjcf` knows.
pub const MODELS: &str = "parallel-shoulder (or lenarcic), actuated-arm (or suh), serial-arm-dh (or korayem)";

/// The design file parsed into the mechanism's design type, or its default (the paper's design;
/// each builder states how it treats it, e.g. `parallel_shoulder::mjcf::physical`).
pub fn design_or_default<T: DeserializeOwned + Default>(
    design: Option<&DesignFile>,
) -> Result<T, ExportError> {
    design.map_or_else(|| Ok(T::default()), |f| f.parse().map_err(ExportError::design))
}

/// The export for the command line: `model` one of [`MODELS`], an optional design file of that
/// mechanism's design type, and `poses` reference poses (0: the model alone).
///
/// Errors: an unknown model or one without an MJCF model; a design file that does not parse or
/// does not build, `poses` above [`MAX_POSES`], a pose our kinematics cannot solve
/// ([`XtaskError::Mjcf`]).
pub fn export(model: &str, design: Option<&DesignFile>, poses: usize) -> Result<Export> {
    let out = match crate::registry::resolve(model)?.names().canonical {
        "parallel-shoulder" => {
            design_or_default(design).and_then(|d| parallel_shoulder::mjcf::export(&d, poses))
        }
        "actuated-arm" => design_or_default(design).and_then(|d| actuated_arm::mjcf::export(&d, poses)),
        "serial-arm-dh" => {
            design_or_default(design).and_then(|d| serial_arm_dh::korayem::mjcf::export(&d, poses))
        }
        other => return Err(XtaskError::NoMjcfModel(other.to_string())),
    };
    out.map_err(XtaskError::Mjcf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_models_and_huge_counts_are_errors() {
        assert!(export("puma", None, 0).unwrap_err().to_string().contains("lenarcic"));
        let huge = export("korayem", None, MAX_POSES + 1).unwrap_err();
        assert!(
            matches!(huge, XtaskError::Mjcf(ExportError::TooManyPoses { limit: MAX_POSES, .. })),
            "{huge}"
        );
        assert!(matches!(export("chain", None, 0), Err(XtaskError::NoMjcfModel(_))));
    }
}
