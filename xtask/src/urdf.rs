//! `cargo xtask urdf MODEL [--design FILE] [--out FILE]`: the URDF of a serial chain (`korayem`,
//! `chain`) or of a closed-loop mechanism's spanning tree with its cut joints (`lenarcic`,
//! `suh`: `parallel_shoulder::mjcf::urdf`, `actuated_arm::mjcf::urdf`), on standard output (with
//! write errors handled) or written atomically to `--out`.

use std::io::Write;
use std::path::Path;

use workspace_sweep::export::ExportError;

use crate::error::{Result, XtaskError};
use crate::mjcf::design_or_default;

/// The URDF text of `model`: `serial-arm-dh` (or `korayem`), optionally with a design; `chain`,
/// with one; the spanning trees of the closed loops `parallel-shoulder` (or `lenarcic`) and
/// `actuated-arm` (or `suh`), optionally with a design.
pub fn urdf_text(model: &str, design: Option<&Path>) -> Result<String> {
    let canonical = crate::registry::resolve(model)?.names().canonical;
    if !matches!(canonical, "serial-arm-dh" | "parallel-shoulder" | "actuated-arm" | "chain") {
        return Err(XtaskError::UnknownModel(canonical.to_string()));
    }
    if canonical == "chain" && design.is_none() {
        return Err(XtaskError::ChainNeedsDesign);
    }
    let design = design.map(crate::design::read_design).transpose()?;
    let design = design.as_ref();
    let text = match canonical {
        "parallel-shoulder" => design_or_default(design).and_then(|d| parallel_shoulder::mjcf::urdf(&d)),
        "actuated-arm" => design_or_default(design).and_then(|d| actuated_arm::mjcf::urdf(&d)),
        "serial-arm-dh" => design_or_default(design)
            .and_then(|d| serial_arm_dh::korayem::urdf::korayem_urdf(&d).map_err(ExportError::design)),
        _ => {
            let file = design.ok_or(XtaskError::ChainNeedsDesign)?;
            file.parse::<serial_arm_dh::urdf::ChainDesign>()
                .map_err(ExportError::design)
                .and_then(|d| serial_arm_dh::urdf::chain_design_urdf(&d).map_err(ExportError::design))
        }
    };
    text.map_err(XtaskError::Urdf)
}

/// `cargo xtask urdf`: prints the text, or writes it to `out` through a temporary name.
pub fn urdf(model: &str, design: Option<&Path>, out: Option<&Path>) -> Result<()> {
    let text = urdf_text(model, design)?;
    crate::fail_point("urdf")?;
    match out {
        Some(path) => crate::output::write_file_atomic(path, text.as_bytes()),
        None => {
            let mut stdout = std::io::stdout().lock();
            stdout.write_all(text.as_bytes()).and_then(|()| stdout.flush()).map_err(XtaskError::Stdout)
        }
    }
}
