//! Design arguments: `None` (the paper's design), a dict, or a path to a TOML or JSON design
//! file (read with the CLI's size cap, [`MAX_DESIGN_BYTES`]), always parsed by the one
//! design-file parser, `workspace_sweep::figure::DesignFile::parse`, so errors name the field as
//! the CLI's do.

use std::io::Read;
use std::path::Path;

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use workspace_sweep::figure::{DesignFile, MAX_DESIGN_BYTES};

use crate::errors::{IntoPy, input};

/// The design file of a Python argument: `None`, a dict (as JSON) or a path (str or PathLike).
pub fn design_file(py: Python<'_>, design: Option<&Bound<'_, PyAny>>) -> PyResult<Option<DesignFile>> {
    let Some(d) = design else { return Ok(None) };
    if d.is_none() {
        return Ok(None);
    }
    if d.is_instance_of::<PyDict>() {
        let text: String = py.import("json")?.call_method1("dumps", (d,))?.extract()?;
        return Ok(Some(DesignFile { path: "design.json".into(), text }));
    }
    let path = if d.is_instance_of::<PyString>() {
        d.extract::<String>()?
    } else if d.hasattr("__fspath__")? {
        d.call_method0("__fspath__")?.extract::<String>()?
    } else {
        return Err(input(format!(
            "design: expected None, a dict or a path to a TOML or JSON file, got {}",
            d.get_type().name()?
        )));
    };
    Ok(Some(read_design(Path::new(&path))?))
}

/// Reads `path` into a [`DesignFile`], reading at most one byte past [`MAX_DESIGN_BYTES`] (so
/// `/dev/zero` or a huge file is refused at once, never read to the end); the text must be
/// UTF-8. The messages are the CLI's (`cargo xtask ... --design`).
fn read_design(path: &Path) -> PyResult<DesignFile> {
    let shown = path.display();
    let file =
        std::fs::File::open(path).map_err(|e| input(format!("cannot open design file {shown}: {e}")))?;
    let mut bytes = Vec::new();
    file.take(MAX_DESIGN_BYTES as u64 + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| input(format!("cannot read design file {shown}: {e}")))?;
    if bytes.len() > MAX_DESIGN_BYTES {
        return Err(input(format!(
            "design file {shown} is larger than {MAX_DESIGN_BYTES} bytes: a design is a few kilobytes of TOML or JSON"
        )));
    }
    let text =
        String::from_utf8(bytes).map_err(|_| input(format!("design file {shown} is not UTF-8 text")))?;
    Ok(DesignFile { path: shown.to_string(), text })
}

/// The design of type `T`: parsed from the argument, or `default`.
pub fn parse_design<T: serde::de::DeserializeOwned>(
    py: Python<'_>,
    design: Option<&Bound<'_, PyAny>>,
    default: T,
) -> PyResult<(T, Option<DesignFile>)> {
    match design_file(py, design)? {
        Some(f) => Ok((f.parse().py()?, Some(f))),
        None => Ok((default, None)),
    }
}

/// A serde value as a Python object (through `json.loads`).
pub fn to_py<'py, T: serde::Serialize>(py: Python<'py>, v: &T) -> PyResult<Bound<'py, PyAny>> {
    let text = serde_json::to_string(v).map_err(|e| input(format!("cannot serialise: {e}")))?;
    py.import("json")?.call_method1("loads", (text,))
}

/// The MJCF text of an export (the model alone).
pub fn mjcf(
    export: Result<workspace_sweep::export::Export, workspace_sweep::export::ExportError>,
) -> PyResult<String> {
    crate::errors::IntoPy::py(export.map(|e| e.mjcf))
}
