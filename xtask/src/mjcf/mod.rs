//! `cargo xtask mjcf`: the three mechanisms as MuJoCo MJCF models, closed loops as
//! `equality connect` constraints between sites, and the reference data (poses from our own
//! kinematics and dynamics) that `sim/` checks inside MuJoCo. This module only finds the
//! mechanism in the registry; each registration's `MJCF` is its crate's builder:
//!
//! | model | builder | what the reference data holds |
//! |---|---|---|
//! | Lenarčič's parallel shoulder | `parallel_shoulder::mjcf` | joint values of 100 IK poses, 20 commanded poses with the direct kinematics' workspace assembly |
//! | Suh's closed-loop arm | `actuated_arm::mjcf` | joint values of 100 IK poses (shoulder, elbow, wrist), 20 commanded poses |
//! | Korayem's arm | `serial_arm_dh::korayem::mjcf` | 100 random states with our RNEA torques and CRBA mass matrix |
//!
//! The general pieces (element builder, keyframes, the telescopic leg, the MJCF tree as URDF,
//! [`ExportError`](workspace_sweep::export::ExportError)) are `workspace_sweep::export`. The body, joint, site and actuator names are a
//! contract, listed in README.md ("Simulators") and asserted by the tests.

pub use workspace_sweep::export::{Export, MAX_POSES};
use workspace_sweep::figure::DesignFile;

use crate::error::{Result, XtaskError};

/// The mechanisms with an MJCF model, as an error message lists them.
pub fn models() -> String {
    let with = crate::registry::MECHANISMS.iter().filter(|m| m.has_mjcf());
    with.map(|m| m.names().listed()).collect::<Vec<_>>().join(", ")
}

/// The export for the command line: `model` a mechanism with an MJCF model ([`models`]), an
/// optional design file of that mechanism's design type, and `poses` reference poses (0: the
/// model alone).
///
/// Errors: an unknown model or one without an MJCF model; a design file that does not parse or
/// does not build, `poses` above [`MAX_POSES`], a pose our kinematics cannot solve
/// ([`XtaskError::Mjcf`]).
pub fn export(model: &str, design: Option<&DesignFile>, poses: usize) -> Result<Export> {
    let m = crate::registry::resolve(model)?;
    m.mjcf(design, poses)
        .ok_or_else(|| XtaskError::NoMjcfModel(m.names().canonical.to_string()))?
        .map_err(XtaskError::Mjcf)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unknown_models_and_huge_counts_are_errors() {
        assert!(export("puma", None, 0).unwrap_err().to_string().contains("lenarcic"));
        let huge = export("korayem", None, MAX_POSES + 1).unwrap_err();
        assert!(
            matches!(
                huge,
                XtaskError::Mjcf(workspace_sweep::export::ExportError::TooManyPoses { limit: MAX_POSES, .. })
            ),
            "{huge}"
        );
        assert!(matches!(export("chain", None, 0), Err(XtaskError::NoMjcfModel(_))));
    }
}
