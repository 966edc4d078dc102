//! Reading a user's design file: at most [`MAX_DESIGN_BYTES`], UTF-8, then parsed by
//! [`DesignFile::parse`] in the crate that owns the design type.

use std::io::Read;
use std::path::Path;

use workspace_sweep::figure::DesignFile;

use crate::error::{Result, XtaskError};

/// The cap on a design file, the same as the parser's.
pub const MAX_DESIGN_BYTES: u64 = workspace_sweep::figure::MAX_DESIGN_BYTES as u64;

/// Reads `path` into a [`DesignFile`], reading at most one byte past the cap (so `/dev/zero`
/// or a huge file is refused at once, never read to the end).
pub fn read_design(path: &Path) -> Result<DesignFile> {
    let file = std::fs::File::open(path).map_err(XtaskError::io("cannot open design file", path))?;
    let mut bytes = Vec::new();
    file.take(MAX_DESIGN_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(XtaskError::io("cannot read design file", path))?;
    if bytes.len() as u64 > MAX_DESIGN_BYTES {
        return Err(XtaskError::DesignTooLarge { path: path.to_path_buf(), max: MAX_DESIGN_BYTES });
    }
    let text =
        String::from_utf8(bytes).map_err(|_| XtaskError::DesignNotText { path: path.to_path_buf() })?;
    Ok(DesignFile { path: path.display().to_string(), text })
}
