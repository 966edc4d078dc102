//! The metric registry: what a mechanism crate registers so that designs of its mechanism can
//! be explored, the way it registers its figures ([`crate::figure::FigureSpec`]).
//!
//! A mechanism's [`crate::mechanism::Registration`] lists [`MetricGroup`]s: each group is one
//! pass of the crate's own machinery (one workspace survey, one dexterity search, ...) over the
//! prepared design that yields several named [`MetricSpec`]s at once, so that metrics sharing a
//! sweep never repeat it.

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

/// Which way a metric is better, as a designer reads it (a space file's objective may still
/// go either way).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Better {
    /// Larger is better (a volume, a coverage, a clearance).
    Higher,
    /// Smaller is better (a torque, a joint step).
    Lower,
    /// Neither by itself: a size or range whose right value depends on the goal (a leg's
    /// shortest length).
    Either,
}

impl Better {
    /// `higher`, `lower`, `either`.
    pub fn name(self) -> &'static str {
        match self {
            Better::Higher => "higher",
            Better::Lower => "lower",
            Better::Either => "either",
        }
    }
}

/// One named metric of a design.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct MetricSpec {
    /// The name space files use, e.g. `min_delta_r`.
    pub name: &'static str,
    /// Its unit (`1` for a pure number or fraction).
    pub unit: &'static str,
    /// Which way it is better.
    pub better: Better,
    /// What it is, with the paper's equation where there is one.
    pub description: &'static str,
}

impl MetricSpec {
    /// A metric's name, unit, direction and description.
    pub const fn new(
        name: &'static str,
        unit: &'static str,
        better: Better,
        description: &'static str,
    ) -> Self {
        Self { name, unit, better, description }
    }
}

/// Evaluates every metric of a group for one prepared design `B` (a mechanism's
/// [`crate::mechanism::Registration::Built`]); one value per [`MetricGroup::metrics`].
pub type GroupEval<B> = fn(&B, MetricResolution) -> Result<Vec<f64>, DesignError>;

/// Metrics computed together by one pass of the mechanism crate's machinery, on the prepared
/// design `B`. The registry checks that a group returns one finite value per metric.
#[derive(Debug)]
pub struct MetricGroup<B: 'static> {
    /// Short name, used in messages (`survey`, `dexterity`, ...).
    pub name: &'static str,
    /// What the three resolution levels mean for this group.
    pub resolution: &'static str,
    /// The metrics, in the order `eval` returns them.
    pub metrics: &'static [MetricSpec],
    /// Computes them.
    pub eval: GroupEval<B>,
}
