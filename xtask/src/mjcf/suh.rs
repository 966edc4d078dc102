//! Suh et al.'s closed-loop arm as MJCF (to come).

use workspace_sweep::figure::DesignFile;

use super::Export;

/// `cargo xtask mjcf suh`.
pub fn export(_design: Option<&DesignFile>, _poses: usize) -> Result<Export, String> {
    Err("the Suh arm's MJCF export is not built yet".into())
}
