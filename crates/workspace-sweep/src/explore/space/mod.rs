//! The design-space file (TOML or JSON, read through [`DesignFile`] like a design file) and its
//! validation into a [`Space`] before any work starts.
//!
//! ```toml
//! mechanism = "parallel-shoulder"
//! designs = 256          # Sobol points
//! seed = 1               # scrambling seed of the Sobol sequence
//! resolution = "default" # "test", "default" or "full"
//! report = ["sigma_min"] # further metrics to record (optional)
//!
//! [design]               # overrides of the paper's design (optional)
//! h = 1.0
//!
//! [[parameter]]
//! field = "phi_r0_rad"   # a number in the design type, by field path
//! min = -1.5
//! max = -0.3
//! # linked = [{ field = "other.number", scale = -0.5 }]  # fields that follow it
//!
//! [[objective]]
//! metric = "min_delta_r"
//! direction = "maximize"
//!
//! [[constraint]]
//! metric = "min_leg_distance"
//! at_least = 0.05
//!
//! [refine]               # Nelder-Mead from the best designs (optional)
//! designs = 2
//! iterations = 40
//! ```

use serde::{Deserialize, Serialize};
use serde_json::Value;

use super::ExploreError;
use super::field::{FieldPath, merge_overrides};
use super::metric::MetricResolution;
use crate::figure::DesignFile;

mod keys;
use crate::mechanism::Mechanism;
pub use keys::{KeyDoc, keys};

/// Most designs one space may sample: 2^20, a cluster run (through shards) of a million
/// designs; the non-dominated sort is O(N log N) for two objectives (see [`super::pareto`]).
pub const MAX_DESIGNS: usize = 1 << 20;
/// Most parameters.
pub const MAX_PARAMETERS: usize = 32;
/// Most objectives.
pub const MAX_OBJECTIVES: usize = 4;
/// Most constraints (and most extra reported metrics).
pub const MAX_CONSTRAINTS: usize = 16;
/// Most refinement starts.
pub const MAX_REFINE_DESIGNS: usize = 16;
/// Most Nelder-Mead iterations per refinement.
pub const MAX_REFINE_ITERATIONS: usize = 10_000;

/// Minimise or maximise.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Direction {
    /// Smaller is better.
    Minimize,
    /// Larger is better.
    Maximize,
}

impl Direction {
    /// The value to minimise: `x` or `-x`.
    pub fn to_cost(self, x: f64) -> f64 {
        match self {
            Direction::Minimize => x,
            Direction::Maximize => -x,
        }
    }
}

/// One varied number of the design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParameterSpec {
    /// Field path into the design type (`path.centre_m[1]`).
    pub field: String,
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
    /// Further fields set to `scale` times the value (symmetric designs: the three attachment
    /// points of a circle move together).
    #[serde(default)]
    pub linked: Vec<LinkedSpec>,
}

/// A field that follows a parameter: `field = scale * value`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinkedSpec {
    /// Field path.
    pub field: String,
    /// Factor.
    pub scale: f64,
}

/// One objective.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectiveSpec {
    /// Metric name.
    pub metric: String,
    /// Minimise or maximise.
    pub direction: Direction,
}

/// One constraint: `at_least <= metric <= at_most` (either end optional, at least one given).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConstraintSpec {
    /// Metric name.
    pub metric: String,
    /// Lower bound.
    #[serde(default)]
    pub at_least: Option<f64>,
    /// Upper bound.
    #[serde(default)]
    pub at_most: Option<f64>,
}

/// The local refinement.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RefineSpec {
    /// Designs refined (0: none): the best feasible design of each objective in turn.
    pub designs: usize,
    /// Nelder-Mead iterations per refinement.
    pub iterations: usize,
}

impl Default for RefineSpec {
    fn default() -> Self {
        Self { designs: 2, iterations: 40 }
    }
}

/// A design-space file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpaceFile {
    /// The mechanism: its canonical name or an alias (`parallel-shoulder` or `lenarcic`).
    pub mechanism: String,
    /// Number of Sobol designs.
    pub designs: usize,
    /// Scrambling seed.
    #[serde(default)]
    pub seed: u32,
    /// Metric resolution.
    #[serde(default)]
    pub resolution: MetricResolution,
    /// Overrides of the paper's design.
    #[serde(default)]
    pub design: Option<Value>,
    /// Varied parameters.
    #[serde(rename = "parameter")]
    pub parameters: Vec<ParameterSpec>,
    /// Objectives.
    #[serde(rename = "objective")]
    pub objectives: Vec<ObjectiveSpec>,
    /// Constraints.
    #[serde(rename = "constraint", default)]
    pub constraints: Vec<ConstraintSpec>,
    /// Extra metrics to record.
    #[serde(default)]
    pub report: Vec<String>,
    /// Refinement.
    #[serde(default)]
    pub refine: RefineSpec,
}

/// A validated parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// Its path.
    pub path: FieldPath,
    /// Lower end.
    pub min: f64,
    /// Upper end.
    pub max: f64,
    /// Fields set to `scale * value` with it.
    pub linked: Vec<(FieldPath, f64)>,
}

impl Parameter {
    /// Sets the parameter (and its linked fields) in a design value.
    pub fn apply(&self, v: &mut Value, x: f64) -> Result<(), ExploreError> {
        self.path.set_number(v, x)?;
        for (p, s) in &self.linked {
            p.set_number(v, s * x)?;
        }
        Ok(())
    }
}

/// A recorded metric: its name, unit, group and index in the group.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MetricColumn {
    /// Name.
    pub name: &'static str,
    /// Unit.
    pub unit: &'static str,
    /// Group index in the mechanism.
    pub group: usize,
    /// Index inside the group.
    pub index: usize,
}

/// A validated constraint on recorded metric `column`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Constraint {
    /// Column in [`Space::metrics`].
    pub column: usize,
    /// Lower bound (-inf if none).
    pub at_least: f64,
    /// Upper bound (+inf if none).
    pub at_most: f64,
}

/// A design space checked against its mechanism: every path exists and holds a number, every
/// metric exists, every range is finite and ordered and its ends pass the design validation.
#[derive(Debug, Clone)]
pub struct Space {
    /// The file as read (its text is part of every shard's identity).
    pub file: SpaceFile,
    /// The source text.
    pub text: String,
    /// The mechanism.
    pub mechanism: &'static dyn Mechanism,
    /// The base design: the paper's with the file's overrides.
    pub base: Value,
    /// The parameters.
    pub parameters: Vec<Parameter>,
    /// Recorded metrics: objectives first, then constraints, then `report`, without repeats.
    pub metrics: Vec<MetricColumn>,
    /// Objectives: (column, direction).
    pub objectives: Vec<(usize, Direction)>,
    /// Constraints.
    pub constraints: Vec<Constraint>,
}

impl Space {
    /// Parses and validates a space file against the registered mechanisms.
    pub fn parse(file: &DesignFile, mechanisms: &[&'static dyn Mechanism]) -> Result<Self, ExploreError> {
        let spec: SpaceFile = file.parse().map_err(|e| ExploreError::SpaceFile { message: e.to_string() })?;
        Self::new(spec, file.text.clone(), mechanisms)
    }

    /// Validates a parsed space file.
    pub fn new(
        file: SpaceFile,
        text: String,
        mechanisms: &[&'static dyn Mechanism],
    ) -> Result<Self, ExploreError> {
        let mechanism = *mechanisms.iter().find(|m| m.names().matches(&file.mechanism)).ok_or_else(|| {
            ExploreError::UnknownMechanism {
                name: file.mechanism.chars().take(60).collect(),
                known: mechanisms.iter().map(|m| m.names().listed()).collect::<Vec<_>>().join(", "),
            }
        })?;
        count("designs", file.designs, 1, MAX_DESIGNS)?;
        count("parameters", file.parameters.len(), 1, MAX_PARAMETERS)?;
        count("objectives", file.objectives.len(), 1, MAX_OBJECTIVES)?;
        count("constraints", file.constraints.len(), 0, MAX_CONSTRAINTS)?;
        count("report", file.report.len(), 0, MAX_CONSTRAINTS)?;
        count("refine.designs", file.refine.designs, 0, MAX_REFINE_DESIGNS)?;
        count("refine.iterations", file.refine.iterations, 0, MAX_REFINE_ITERATIONS)?;
        let mut base = mechanism.paper_design();
        if let Some(o) = &file.design {
            merge_overrides(&mut base, o, "")?;
        }
        mechanism.check(&base).map_err(|e| ExploreError::InvalidBase { message: e.to_string() })?;
        let parameters = parameters(&file.parameters, &base, mechanism)?;
        let mut space = Self {
            file,
            text,
            mechanism,
            base,
            parameters,
            metrics: Vec::new(),
            objectives: Vec::new(),
            constraints: Vec::new(),
        };
        space.resolve_metrics()?;
        Ok(space)
    }

    fn column(&mut self, name: &str) -> Result<usize, ExploreError> {
        if let Some(c) = self.metrics.iter().position(|m| m.name == name) {
            return Ok(c);
        }
        let metrics = self.mechanism.metrics();
        let (group, index, m) =
            metrics.iter().find(|(_, _, m)| m.name == name).copied().ok_or_else(|| {
                ExploreError::UnknownMetric {
                    name: name.chars().take(60).collect(),
                    mechanism: self.mechanism.names().canonical,
                    known: metrics.iter().map(|(_, _, m)| m.name).collect::<Vec<_>>().join(", "),
                }
            })?;
        self.metrics.push(MetricColumn { name: m.name, unit: m.unit, group, index });
        Ok(self.metrics.len() - 1)
    }

    fn resolve_metrics(&mut self) -> Result<(), ExploreError> {
        for o in self.file.objectives.clone() {
            let c = self.column(&o.metric)?;
            if self.objectives.iter().any(|(k, _)| *k == c) {
                return Err(ExploreError::Space {
                    message: format!("objective {} is given twice", o.metric),
                });
            }
            self.objectives.push((c, o.direction));
        }
        for c in self.file.constraints.clone() {
            let column = self.column(&c.metric)?;
            let (lo, hi) = (c.at_least.unwrap_or(f64::NEG_INFINITY), c.at_most.unwrap_or(f64::INFINITY));
            if c.at_least.is_none() && c.at_most.is_none() {
                return Err(ExploreError::Space {
                    message: format!("constraint on {} needs at_least or at_most", c.metric),
                });
            }
            if lo.is_nan() || hi.is_nan() || lo == f64::INFINITY || hi == f64::NEG_INFINITY || lo > hi {
                return Err(ExploreError::Space {
                    message: format!(
                        "constraint on {}: bounds must be finite with at_least <= at_most",
                        c.metric
                    ),
                });
            }
            self.constraints.push(Constraint { column, at_least: lo, at_most: hi });
        }
        for r in self.file.report.clone() {
            self.column(&r)?;
        }
        Ok(())
    }

    /// The design at parameter values `x` (one per parameter).
    pub fn design_at(&self, x: &[f64]) -> Result<Value, ExploreError> {
        let mut v = self.base.clone();
        for (p, &xi) in self.parameters.iter().zip(x) {
            p.apply(&mut v, xi)?;
        }
        Ok(v)
    }

    /// The base design's own parameter values (the paper's design, or its override).
    pub fn base_parameters(&self) -> Vec<f64> {
        self.parameters
            .iter()
            .map(|p| p.path.get(&self.base).and_then(Value::as_f64).unwrap_or(f64::NAN))
            .collect()
    }

    /// The groups any recorded metric needs, in registry order.
    pub fn groups(&self) -> Vec<usize> {
        let mut g: Vec<usize> = self.metrics.iter().map(|m| m.group).collect();
        g.sort_unstable();
        g.dedup();
        g
    }
}

fn count(name: &'static str, value: usize, min: usize, max: usize) -> Result<(), ExploreError> {
    kin_core::input::count(name, value, min, max)?;
    Ok(())
}

fn parameters(
    specs: &[ParameterSpec],
    base: &Value,
    mech: &dyn Mechanism,
) -> Result<Vec<Parameter>, ExploreError> {
    let mut out: Vec<Parameter> = Vec::with_capacity(specs.len());
    for s in specs {
        let path = FieldPath::parse(&s.field)?;
        if out.iter().any(|p| p.path == path) {
            return Err(ExploreError::Space { message: format!("parameter {} is given twice", s.field) });
        }
        let number_field = |f: &str| -> Result<FieldPath, ExploreError> {
            let p = FieldPath::parse(f)?;
            if !p.get(base).is_some_and(Value::is_number) {
                let known: Vec<String> =
                    super::field::numeric_fields(base).into_iter().map(|(path, _)| path).collect();
                return Err(ExploreError::FieldPath {
                    path: f.chars().take(60).collect(),
                    reason: format!(
                        "is not a number field of {}; nearest: {} (cargo xtask explore --fields {} lists them all)",
                        mech.design_type(),
                        super::field::nearest(f, &known).join(", "),
                        mech.names().canonical
                    ),
                });
            }
            Ok(p)
        };
        number_field(&s.field)?;
        count("linked fields", s.linked.len(), 0, MAX_PARAMETERS)?;
        let linked = s
            .linked
            .iter()
            .map(|l| {
                if !l.scale.is_finite() {
                    return Err(ExploreError::NonFinite {
                        what: format!("scale of {}", l.field),
                        value: l.scale,
                    });
                }
                Ok((number_field(&l.field)?, l.scale))
            })
            .collect::<Result<Vec<_>, _>>()?;
        if !(s.min.is_finite() && s.max.is_finite() && s.min < s.max) {
            return Err(ExploreError::Range {
                field: s.field.clone(),
                min: s.min,
                max: s.max,
                reason: "must be finite with min < max".into(),
            });
        }
        let param = Parameter { path, min: s.min, max: s.max, linked };
        for end in [s.min, s.max] {
            let mut v = base.clone();
            param.apply(&mut v, end)?;
            mech.check(&v).map_err(|e| ExploreError::Range {
                field: s.field.clone(),
                min: s.min,
                max: s.max,
                reason: format!(
                    "the design validation rejects {} = {}: {e}",
                    s.field,
                    kin_core::input::Sci(end)
                ),
            })?;
        }
        out.push(param);
    }
    Ok(out)
}
