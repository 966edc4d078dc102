//! Evaluating designs: each design's metrics through its mechanism's registered groups, the
//! constraints, and a [`Record`] that keeps the reason of every infeasible or invalid design.
//!
//! Designs are evaluated in parallel with rayon and collected in index order; every design's
//! metrics are a deterministic function of the design (the mechanism crates' sweeps are
//! `sweep::reduce`s), so records are bit-identical at any thread count.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::metric::MetricResolution;
use super::sample::design_parameters;
use super::space::Space;
use kin_core::input::Sci;

/// Which design a record is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Origin {
    /// The base design (the paper's, with the file's overrides).
    Paper,
    /// Sobol design `i`.
    Sample(usize),
    /// Refinement `k` (of the k-th starting design).
    Refined(usize),
}

impl Origin {
    /// `paper`, `42`, `refined_1`: the row label and design-file stem.
    pub fn label(&self) -> String {
        match self {
            Origin::Paper => "paper".into(),
            Origin::Sample(i) => format!("{i}"),
            Origin::Refined(k) => format!("refined_{k}"),
        }
    }
}

/// Whether a design counts.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "status", content = "reason")]
pub enum Status {
    /// Valid and within every constraint.
    Feasible,
    /// Valid, but a constraint fails (the reason names it and the value).
    Infeasible(String),
    /// Rejected by the design validation or a metric's computation (the reason is its message).
    Invalid(String),
}

impl Status {
    /// `feasible`, `infeasible`, `invalid`.
    pub fn name(&self) -> &'static str {
        match self {
            Status::Feasible => "feasible",
            Status::Infeasible(_) => "infeasible",
            Status::Invalid(_) => "invalid",
        }
    }
    /// The reason (empty when feasible).
    pub fn reason(&self) -> &str {
        match self {
            Status::Feasible => "",
            Status::Infeasible(r) | Status::Invalid(r) => r,
        }
    }
}

/// One evaluated design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// Which design.
    pub origin: Origin,
    /// Its parameter values, one per [`Space::parameters`].
    pub parameters: Vec<f64>,
    /// Its metrics, one per [`Space::metrics`] (None where not computed: invalid designs).
    pub metrics: Vec<Option<f64>>,
    /// Feasibility.
    pub status: Status,
}

impl Record {
    /// Whether it is feasible.
    pub fn is_feasible(&self) -> bool {
        self.status == Status::Feasible
    }

    /// The objective costs (to minimise), if every objective metric was computed.
    pub fn costs(&self, space: &Space) -> Option<Vec<f64>> {
        space
            .objectives
            .iter()
            .map(|&(c, d)| self.metrics.get(c).copied().flatten().map(|v| d.to_cost(v)))
            .collect()
    }
}

/// Evaluates the design with parameter values `x` at the space's resolution.
pub fn evaluate(space: &Space, origin: Origin, x: Vec<f64>) -> Record {
    evaluate_at(space, origin, x, space.file.resolution)
}

/// Evaluates the design with parameter values `x` at resolution `res`.
pub fn evaluate_at(space: &Space, origin: Origin, x: Vec<f64>, res: MetricResolution) -> Record {
    let invalid = |x: Vec<f64>, why: String| Record {
        origin,
        parameters: x,
        metrics: vec![None; space.metrics.len()],
        status: Status::Invalid(why.chars().take(400).collect()),
    };
    let design = match space.design_at(&x) {
        Ok(d) => d,
        Err(e) => return invalid(x, e.to_string()),
    };
    let groups = space.groups();
    let values = match space.mechanism.evaluate(&design, &groups, res) {
        Ok(v) => v,
        Err(e) => return invalid(x, e.to_string()),
    };
    let mut metrics = vec![None; space.metrics.len()];
    for (g, values) in groups.iter().zip(&values) {
        for (slot, m) in metrics.iter_mut().zip(&space.metrics) {
            if m.group == *g {
                *slot = values.get(m.index).copied();
            }
        }
    }
    let status = constraint_status(space, &metrics);
    Record { origin, parameters: x, metrics, status }
}

pub(crate) fn constraint_status(space: &Space, metrics: &[Option<f64>]) -> Status {
    let mut broken = Vec::new();
    for c in &space.constraints {
        let name = space.metrics[c.column].name;
        let v = metrics[c.column].unwrap_or(f64::NAN);
        if v.is_nan() || v < c.at_least {
            broken.push(format!("{name} = {} < {}", Sci(v), Sci(c.at_least)));
        }
        if v.is_nan() || v > c.at_most {
            broken.push(format!("{name} = {} > {}", Sci(v), Sci(c.at_most)));
        }
    }
    if broken.is_empty() { Status::Feasible } else { Status::Infeasible(broken.join("; ")) }
}

/// Evaluates Sobol designs `indices` in parallel, in the order given.
pub fn evaluate_samples(space: &Space, indices: &[usize]) -> Vec<Record> {
    indices
        .par_iter()
        .with_max_len(1)
        .map(|&i| evaluate(space, Origin::Sample(i), design_parameters(space, i)))
        .collect()
}

/// Evaluates the base (paper) design.
pub fn evaluate_paper(space: &Space) -> Record {
    evaluate(space, Origin::Paper, space.base_parameters())
}
