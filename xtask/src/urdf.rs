//! `cargo xtask urdf MODEL [--design FILE] [--out FILE]`: the URDF of a serial chain (`korayem`,
//! `chain`) or of a closed-loop mechanism's spanning tree with its cut joints (`lenarcic`,
//! `suh`: [`crate::mjcf::to_urdf`]), on standard output (with write errors handled) or written
//! atomically to `--out`.

use std::io::Write;
use std::path::Path;

use crate::error::{Result, XtaskError};

/// The URDF text of `model`: `serial-arm-dh` (or `korayem`), optionally with a design; `chain`,
/// with one; the spanning trees of the closed loops `parallel-shoulder` (or `lenarcic`) and
/// `actuated-arm` (or `suh`), optionally with a design.
pub fn urdf_text(model: &str, design: Option<&Path>) -> Result<String> {
    let model = match crate::registry::resolve(model)?.names().canonical {
        "serial-arm-dh" => "korayem",
        "parallel-shoulder" => "lenarcic",
        "actuated-arm" => "suh",
        "chain" => "chain",
        other => return Err(XtaskError::UnknownModel(other.to_string())),
    };
    if model == "chain" && design.is_none() {
        return Err(XtaskError::ChainNeedsDesign);
    }
    let design = design.map(crate::design::read_design).transpose()?;
    let parse_err = |e: workspace_sweep::figure::FigureError| XtaskError::Urdf(e.to_string());
    if model == "lenarcic" || model == "suh" {
        let built = match model {
            "lenarcic" => crate::mjcf::lenarcic::export_model(design.as_ref()),
            _ => crate::mjcf::suh::export_model(design.as_ref()),
        };
        return built.and_then(|m| crate::mjcf::to_urdf::urdf_of(&m)).map_err(XtaskError::Urdf);
    }
    let text = match (model, design) {
        ("korayem", design) => {
            let d: serial_arm_dh::korayem::Design = match design {
                Some(f) => f.parse().map_err(parse_err)?,
                None => Default::default(),
            };
            serial_arm_dh::korayem::urdf::korayem_urdf(&d)
        }
        (_, Some(f)) => serial_arm_dh::urdf::chain_design_urdf(&f.parse().map_err(parse_err)?),
        (_, None) => return Err(XtaskError::ChainNeedsDesign),
    };
    text.map_err(|e| XtaskError::Urdf(e.to_string()))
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
