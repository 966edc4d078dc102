//! `cargo xtask urdf MODEL [--design FILE] [--out FILE]`: the URDF of a serial chain (`korayem`,
//! `chain`) or of a closed-loop mechanism's spanning tree with its cut joints (`lenarcic`,
//! `suh`: `parallel_shoulder::mjcf::urdf`, `actuated_arm::mjcf::urdf`), on standard output (with
//! write errors handled) or written atomically to `--out`.

use std::io::Write;
use std::path::Path;

use crate::error::{Result, XtaskError};

/// The URDF text of `model`: `serial-arm-dh` (or `korayem`), optionally with a design; `chain`,
/// with one; the spanning trees of the closed loops `parallel-shoulder` (or `lenarcic`) and
/// `actuated-arm` (or `suh`), optionally with a design.
pub fn urdf_text(model: &str, design: Option<&Path>) -> Result<String> {
    let m = crate::registry::resolve(model)?;
    if !m.has_urdf() {
        return Err(XtaskError::UnknownModel(m.names().canonical.to_string()));
    }
    if !m.has_paper_design() && design.is_none() {
        return Err(XtaskError::ChainNeedsDesign);
    }
    let design = design.map(crate::design::read_design).transpose()?;
    m.urdf(design.as_ref())
        .ok_or_else(|| XtaskError::UnknownModel(m.names().canonical.to_string()))?
        .map_err(XtaskError::Urdf)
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
