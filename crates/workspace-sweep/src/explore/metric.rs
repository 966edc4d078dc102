//! The metric registry: what a mechanism crate registers so that designs of its mechanism can
//! be explored, the way it registers its figures ([`crate::figure::FigureSpec`]).
//!
//! A [`MechanismSpec`] names the mechanism, gives its paper design as a serde value and a check
//! that a value is a valid design, and lists [`MetricGroup`]s: each group is one pass of the
//! crate's own machinery (one workspace survey, one dexterity search, ...) that yields several
//! named [`MetricSpec`]s at once, so that metrics sharing a sweep never repeat it.

use serde::{Deserialize, Serialize};

/// The error a mechanism's check or metric evaluation returns: the crate's own error, boxed so
/// that its message and source survive into the exploration's record of the design.
pub type DesignError = Box<dyn std::error::Error + Send + Sync>;

/// How finely metrics are computed. Each group documents what each level means for it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MetricResolution {
    /// Reduced resolution for tests (the figures' snapshot resolution where a figure computes
    /// the same quantity, so the two can be compared exactly).
    Test,
    /// The exploration default: within 1% of [`MetricResolution::Full`] on the paper's design.
    #[default]
    Default,
    /// The resolution of `cargo xtask figures` (release mode; slow for thousands of designs).
    Full,
}

impl MetricResolution {
    /// The value for this level.
    pub fn pick<T>(self, test: T, default: T, full: T) -> T {
        match self {
            MetricResolution::Test => test,
            MetricResolution::Default => default,
            MetricResolution::Full => full,
        }
    }

    /// The level's name as written in space files.
    pub fn name(self) -> &'static str {
        self.pick("test", "default", "full")
    }
}

/// One named metric of a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MetricSpec {
    /// The name space files use, e.g. `min_delta_r`.
    pub name: &'static str,
    /// Its unit (`1` for a pure number or fraction).
    pub unit: &'static str,
    /// What it is, with the paper's equation where there is one.
    pub description: &'static str,
}

impl MetricSpec {
    /// A metric's name, unit and description.
    pub const fn new(name: &'static str, unit: &'static str, description: &'static str) -> Self {
        Self { name, unit, description }
    }
}

/// A group's values, or an error naming the group when one is not finite (a design at the edge
/// of what a mechanism's machinery handles, e.g. an enormous length scale): the guard every
/// mechanism's metric groups pass their results through, so that `Ok` is always finite.
pub fn checked_group(
    group: &'static str,
    values: Result<Vec<f64>, DesignError>,
) -> Result<Vec<f64>, DesignError> {
    let values = values?;
    kin_core::input::finite_output(group, &values)?;
    Ok(values)
}

/// Evaluates every metric of a group for one design (a serde value of the mechanism's design
/// type, already checked by [`MechanismSpec::check`]); one value per [`MetricGroup::metrics`].
pub type GroupEval = fn(&serde_json::Value, MetricResolution) -> Result<Vec<f64>, DesignError>;

/// Metrics computed together by one pass of the mechanism crate's machinery.
#[derive(Debug, Clone)]
pub struct MetricGroup {
    /// Short name, used in messages (`survey`, `dexterity`, ...).
    pub name: &'static str,
    /// What the three resolution levels mean for this group.
    pub resolution: &'static str,
    /// The metrics, in the order `eval` returns them.
    pub metrics: Vec<MetricSpec>,
    /// Computes them.
    pub eval: GroupEval,
}

/// A mechanism whose designs can be explored.
#[derive(Debug, Clone)]
pub struct MechanismSpec {
    /// The mechanism crate's name, as in [`crate::figure::FigureSpec::mechanism`].
    pub name: &'static str,
    /// The design type's path (for messages and docs), e.g. `parallel_shoulder::design::Design`.
    pub design_type: &'static str,
    /// The paper's design as a serde value (the design type serialised).
    pub paper_design: fn() -> serde_json::Value,
    /// Deserialises a value into the design type and validates it.
    pub check: fn(&serde_json::Value) -> Result<(), DesignError>,
    /// The metric groups.
    pub groups: Vec<MetricGroup>,
}

impl MechanismSpec {
    /// Every metric of `design` at `resolution`, `(name, value)` in registry order: each group
    /// evaluated once.
    pub fn evaluate(
        &self,
        design: &serde_json::Value,
        resolution: MetricResolution,
    ) -> Result<Vec<(&'static str, f64)>, DesignError> {
        let mut out = Vec::new();
        for g in &self.groups {
            let values = (g.eval)(design, resolution)?;
            out.extend(g.metrics.iter().map(|m| m.name).zip(values));
        }
        Ok(out)
    }

    /// Every metric with its group index and its index inside the group, in registry order.
    pub fn metrics(&self) -> impl Iterator<Item = (usize, usize, &MetricSpec)> {
        self.groups
            .iter()
            .enumerate()
            .flat_map(|(g, group)| group.metrics.iter().enumerate().map(move |(k, m)| (g, k, m)))
    }

    /// The group and in-group index of metric `name`.
    pub fn find(&self, name: &str) -> Option<(usize, usize)> {
        self.metrics().find(|(_, _, m)| m.name == name).map(|(g, k, _)| (g, k))
    }
}

/// Deserialises a design value into its type (the common first step of every check and group
/// evaluation).
pub fn design_from_value<T: serde::de::DeserializeOwned>(
    value: &serde_json::Value,
) -> Result<T, DesignError> {
    Ok(T::deserialize(value)?)
}

/// The serde value of a design (the common body of every `paper_design`).
pub fn design_to_value<T: Serialize>(design: &T) -> serde_json::Value {
    serde_json::to_value(design).unwrap_or(serde_json::Value::Null)
}
