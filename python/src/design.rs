//! Design arguments: `None` (the paper's design), a dict, or a path to a TOML or JSON design
//! file (read with the xtask's size cap), always parsed by the one design-file parser,
//! `workspace_sweep::figure::DesignFile::parse`, so errors name the field as the CLI's do.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString};
use workspace_sweep::figure::DesignFile;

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
    Ok(Some(xtask::design::read_design(std::path::Path::new(&path)).map_err(|e| input(e.to_string()))?))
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

/// The JSON design file of a design value (for the exporters, which take design files).
pub fn as_file<T: serde::Serialize>(v: &T) -> PyResult<DesignFile> {
    let text = serde_json::to_string(v).map_err(|e| input(format!("cannot serialise the design: {e}")))?;
    Ok(DesignFile { path: "design.json".into(), text })
}

/// The MJCF text of `model` for a design.
pub fn mjcf<T: serde::Serialize>(model: &str, design: &T) -> PyResult<String> {
    let file = as_file(design)?;
    xtask::mjcf::export(model, Some(&file), 0).map(|e| e.mjcf).map_err(input)
}
