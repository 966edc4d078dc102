//! Design exploration from Python: the mechanisms' metric registrations (the one list,
//! [`MECHANISMS`]), `evaluate` over a batch of designs in parallel, and space files.

use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rayon::prelude::*;
use serde_json::Value;
use workspace_sweep::explore::evaluate::{Origin, Record, evaluate_at, evaluate_paper, evaluate_samples};
use workspace_sweep::explore::field::merge_overrides;
use workspace_sweep::explore::metric::MetricResolution;
use workspace_sweep::explore::report::{designs_csv, finish, pareto_csv, summary};
use workspace_sweep::explore::shard::Shard;
use workspace_sweep::figure::DesignFile;
use workspace_sweep::mechanism::Mechanism;
use xtask::registry::MECHANISMS;

use crate::arrays::{self, Matrix};
use crate::design::{design_file, to_py};
use crate::errors::{Fault, IntoPy, detached, input};

/// The registered mechanism `name` (canonical or alias) that has metrics, from the xtask's one
/// list ([`xtask::registry::MECHANISMS`]).
pub fn mechanism(name: &str) -> PyResult<&'static dyn Mechanism> {
    let with_metrics = || MECHANISMS.iter().filter(|m| !m.groups().is_empty());
    with_metrics().find(|m| m.names().matches(name)).copied().ok_or_else(|| {
        let known: Vec<String> = with_metrics().map(|m| m.names().listed()).collect();
        input(format!("unknown mechanism {name:?}; known: {}", known.join(", ")))
    })
}

fn resolution(name: &str) -> PyResult<MetricResolution> {
    match name {
        "test" => Ok(MetricResolution::Test),
        "default" => Ok(MetricResolution::Default),
        "full" => Ok(MetricResolution::Full),
        other => Err(input(format!("resolution {other:?}: expected 'test', 'default' or 'full'"))),
    }
}

/// The indices of the groups named (every group when None).
fn group_indices(spec: &dyn Mechanism, groups: Option<Vec<String>>) -> PyResult<Vec<usize>> {
    let all = spec.groups();
    match groups {
        None => Ok((0..all.len()).collect()),
        Some(names) => names
            .iter()
            .map(|n| {
                all.iter().position(|g| g.name == n).ok_or_else(|| {
                    let known: Vec<&str> = all.iter().map(|g| g.name).collect();
                    let name = spec.names().canonical;
                    input(format!("unknown metric group {n:?} of {name}; known: {}", known.join(", ")))
                })
            })
            .collect(),
    }
}

/// The metrics of the groups of one design: (name, value) in registry order.
fn evaluate_design(
    spec: &dyn Mechanism,
    design: &Value,
    res: MetricResolution,
    groups: &[usize],
) -> Result<Vec<(&'static str, f64)>, String> {
    let values = spec.evaluate(design, groups, res).map_err(|e| e.to_string())?;
    let all = spec.groups();
    Ok(groups.iter().zip(values).flat_map(|(&g, v)| all[g].metrics.iter().map(|m| m.name).zip(v)).collect())
}

/// One design's metrics as a dict (the `metrics` method of each mechanism class).
pub fn metrics_of<'py>(
    py: Python<'py>,
    mech: &str,
    design: &Value,
    res: &str,
    groups: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    let spec = mechanism(mech)?;
    let res = resolution(res)?;
    let groups = group_indices(spec, groups)?;
    let values = detached(py, || evaluate_design(spec, design, res, &groups).map_err(Fault::input))?;
    let d = PyDict::new(py);
    for (k, v) in values {
        d.set_item(k, v)?;
    }
    Ok(d)
}

/// The mechanisms' canonical names.
#[pyfunction]
pub fn mechanisms() -> Vec<&'static str> {
    MECHANISMS.iter().filter(|m| !m.groups().is_empty()).map(|m| m.names().canonical).collect()
}

/// A mechanism's metrics: a list of dicts with name, unit, description and group.
#[pyfunction]
pub fn metric_specs<'py>(py: Python<'py>, mechanism: &str) -> PyResult<Vec<Bound<'py, PyDict>>> {
    let spec = self::mechanism(mechanism)?;
    let mut out = Vec::new();
    for g in spec.groups() {
        for m in g.metrics {
            let d = PyDict::new(py);
            d.set_item("name", m.name)?;
            d.set_item("unit", m.unit)?;
            d.set_item("description", m.description)?;
            d.set_item("group", g.name)?;
            d.set_item("better", m.better.name())?;
            out.push(d);
        }
    }
    Ok(out)
}

/// A mechanism's paper design as a dict (the base that `evaluate`'s dicts override).
#[pyfunction]
pub fn paper_design<'py>(py: Python<'py>, mechanism: &str) -> PyResult<Bound<'py, PyAny>> {
    to_py(py, &self::mechanism(mechanism)?.paper_design())
}

/// The design values of a list of override dicts, each merged onto the paper's design.
fn overrides(
    py: Python<'_>,
    spec: &dyn Mechanism,
    designs: &Bound<'_, PyList>,
) -> PyResult<Vec<Result<Value, String>>> {
    let n = designs.len();
    if n > workspace_sweep::explore::space::MAX_DESIGNS {
        return Err(input(format!(
            "{n} designs is above the limit {}",
            workspace_sweep::explore::space::MAX_DESIGNS
        )));
    }
    designs
        .iter()
        .enumerate()
        .map(|(i, d)| {
            let file = design_file(py, Some(&d)).map_err(|e| input(format!("design {i}: {e}")))?;
            let Some(file) = file else { return Ok(Ok(spec.paper_design())) };
            let over: Value = match file.parse::<Value>() {
                Ok(v) => v,
                Err(e) => return Ok(Err(e.to_string())),
            };
            let mut base = spec.paper_design();
            Ok(merge_overrides(&mut base, &over, "").map(|()| base).map_err(|e| e.to_string()))
        })
        .collect()
}

/// The dict `evaluate` returns: one float array per metric (NaN where the design is invalid),
/// `valid` (bool array) and `error` (the reason, '' where valid).
fn result_dict<'py>(
    py: Python<'py>,
    names: &[&str],
    rows: Vec<Result<Vec<f64>, String>>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    for (k, name) in names.iter().enumerate() {
        let col: Vec<f64> = rows.iter().map(|r| r.as_ref().map_or(f64::NAN, |v| v[k])).collect();
        d.set_item(*name, arrays::vec1(py, col))?;
    }
    let valid: Vec<bool> = rows.iter().map(Result::is_ok).collect();
    d.set_item("valid", numpy::PyArray1::from_vec(py, valid))?;
    let errors: Vec<String> = rows.into_iter().map(|r| r.err().unwrap_or_default()).collect();
    d.set_item("error", errors)?;
    Ok(d)
}

/// Metrics of a batch of designs, in parallel (the GIL released). `mechanism` is a name or
/// alias with `designs` a list of dicts (each overrides the paper's design; `{}` is the paper's
/// design), or a `Space` with `designs` an (N, k) array over the space's k parameters (its
/// metrics, constraints and resolution apply, and `feasible` is added). Returns a dict of
/// float arrays, one per metric, NaN where a design is invalid, plus `valid` and `error`.
#[pyfunction]
#[pyo3(signature = (mechanism, designs, resolution=None, groups=None))]
pub fn evaluate<'py>(
    py: Python<'py>,
    mechanism: &Bound<'py, PyAny>,
    designs: &Bound<'py, PyAny>,
    resolution: Option<&str>,
    groups: Option<Vec<String>>,
) -> PyResult<Bound<'py, PyDict>> {
    if let Ok(space) = mechanism.cast::<Space>() {
        let x: Matrix<'_> = designs
            .extract()
            .map_err(|_| input("designs: a Space takes an (N, k) array of parameter values"))?;
        return space.get().evaluate_array(py, x, resolution);
    }
    let name: String =
        mechanism.extract().map_err(|_| input("mechanism: expected a mechanism name or a Space"))?;
    let spec = self::mechanism(&name)?;
    let res = self::resolution(resolution.unwrap_or("default"))?;
    let groups = group_indices(spec, groups)?;
    let list = designs.cast::<PyList>().map_err(|_| input("designs: expected a list of dicts"))?;
    let values = overrides(py, spec, list)?;
    let all = spec.groups();
    let names: Vec<&str> = groups.iter().flat_map(|&g| all[g].metrics.iter().map(|m| m.name)).collect();
    let rows = detached(py, || {
        Ok(values
            .par_iter()
            .with_max_len(1)
            .map(|v| {
                let v = v.as_ref().map_err(|e| format!("design: {e}"))?;
                evaluate_design(spec, v, res, &groups).map(|m| m.into_iter().map(|(_, x)| x).collect())
            })
            .collect::<Vec<_>>())
    })?;
    result_dict(py, &names, rows)
}

/// A design space (a space file of `cargo xtask explore`): its mechanism, parameters and
/// their ranges, metrics, objectives and constraints.
#[pyclass(module = "shoulder_kinematics", frozen)]
pub struct Space {
    space: workspace_sweep::explore::Space,
}

impl Space {
    fn evaluate_array<'py>(
        &self,
        py: Python<'py>,
        x: Matrix<'_>,
        resolution: Option<&str>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let k = self.space.parameters.len();
        let (n, v) = arrays::rows("designs", &x.as_array(), k)?;
        if n > workspace_sweep::explore::space::MAX_DESIGNS {
            return Err(input(format!(
                "{n} designs is above the limit {}",
                workspace_sweep::explore::space::MAX_DESIGNS
            )));
        }
        let res = match resolution {
            Some(r) => self::resolution(r)?,
            None => self.space.file.resolution,
        };
        let space = &self.space;
        let records: Vec<Record> = detached(py, || {
            Ok(v.par_chunks(k.max(1))
                .take(n)
                .enumerate()
                .with_max_len(1)
                .map(|(i, row)| evaluate_at(space, Origin::Sample(i), row.to_vec(), res))
                .collect())
        })?;
        let names: Vec<&str> = space.metrics.iter().map(|m| m.name).collect();
        let rows: Vec<Result<Vec<f64>, String>> = records
            .iter()
            .map(|r| match &r.status {
                workspace_sweep::explore::Status::Invalid(why) => Err(why.clone()),
                _ => Ok(r.metrics.iter().map(|m| m.unwrap_or(f64::NAN)).collect()),
            })
            .collect();
        let d = result_dict(py, &names, rows)?;
        d.set_item(
            "feasible",
            numpy::PyArray1::from_vec(py, records.iter().map(Record::is_feasible).collect()),
        )?;
        d.set_item("status", records.iter().map(|r| r.status.reason().to_string()).collect::<Vec<_>>())?;
        Ok(d)
    }
}

#[pymethods]
impl Space {
    /// A space from a space file (path) or its text with a name (`text=...`, `name=...`).
    #[new]
    #[pyo3(signature = (path=None, text=None, name="space.toml"))]
    fn new(
        py: Python<'_>,
        path: Option<&Bound<'_, PyAny>>,
        text: Option<String>,
        name: &str,
    ) -> PyResult<Self> {
        let file = match (path, text) {
            (Some(p), None) => design_file(py, Some(p))?.ok_or_else(|| input("path: None"))?,
            (None, Some(t)) => DesignFile { path: name.into(), text: t },
            _ => return Err(input("give a path or text, not both")),
        };
        Ok(Space { space: workspace_sweep::explore::Space::parse(&file, &MECHANISMS).py()? })
    }

    /// The mechanism's canonical name.
    #[getter]
    fn mechanism(&self) -> &'static str {
        self.space.mechanism.names().canonical
    }

    /// The parameters' field paths, in column order.
    #[getter]
    fn parameters(&self) -> Vec<String> {
        self.space.parameters.iter().map(|p| p.path.as_str().to_string()).collect()
    }

    /// The parameters' ranges (k, 2): min, max.
    #[getter]
    fn bounds<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let p = &self.space.parameters;
        arrays::mat(py, p.iter().flat_map(|p| [p.min, p.max]).collect(), p.len(), 2)
    }

    /// The metric columns the space computes.
    #[getter]
    fn metrics(&self) -> Vec<&'static str> {
        self.space.metrics.iter().map(|m| m.name).collect()
    }

    /// The objectives: (metric, 'minimize' or 'maximize').
    #[getter]
    fn objectives(&self) -> Vec<(&'static str, String)> {
        self.space
            .objectives
            .iter()
            .map(|&(c, d)| {
                (
                    self.space.metrics[c].name,
                    if d.to_cost(1.0) < 0.0 { "maximize".into() } else { "minimize".into() },
                )
            })
            .collect()
    }

    /// The paper's (base) design's parameter values (k,).
    #[getter]
    fn base_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, numpy::PyArray1<f64>> {
        arrays::vec1(py, self.space.base_parameters())
    }

    /// The design (a dict) at parameter values x (k,).
    fn design_at<'py>(&self, py: Python<'py>, x: crate::arrays::Vector<'_>) -> PyResult<Bound<'py, PyAny>> {
        let v = arrays::exact("x", &x.as_array(), self.space.parameters.len())?;
        to_py(py, &self.space.design_at(&v).py()?)
    }

    /// Runs the space as `cargo xtask explore` does, without writing files: returns a dict with
    /// designs_csv, pareto_csv (the texts the CLI writes) and summary (its summary.json).
    fn run<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let space = &self.space;
        let (designs, pareto, summary) = detached(py, || {
            let paper = evaluate_paper(space);
            let records = evaluate_samples(space, &Shard::ALL.indices(space.file.designs));
            let o = finish(space, paper, records);
            Ok((designs_csv(space, &o), pareto_csv(space, &o), summary(space, &o)))
        })?;
        let d = PyDict::new(py);
        d.set_item("designs_csv", designs)?;
        d.set_item("pareto_csv", pareto)?;
        d.set_item("summary", to_py(py, &summary)?)?;
        Ok(d)
    }

    fn __repr__(&self) -> String {
        format!("Space({}, parameters={:?})", self.space.mechanism.names().canonical, self.parameters())
    }
}
