//! Design exploration: quasi-random search of a mechanism's design space, the Pareto front of
//! its objectives under constraints, and a local refinement of the best designs.
//!
//! Mechanism-agnostic: a mechanism crate's [`crate::mechanism::Registration`] gives its paper
//! design, its validation and groups of named metrics computed by its own machinery, and a
//! design-space file ([`space`]) names the fields to vary, the objectives and the constraints.
//!
//! | step | module |
//! |---|---|
//! | the space file, checked before any work (unknown fields and metrics, rejected ranges) | [`space`], [`field`] |
//! | the Sobol sample of the parameter box | [`sample`] |
//! | parallel, deterministic evaluation; every rejected design kept with its reason | [`evaluate`] |
//! | non-dominated sorting | [`pareto`] |
//! | Nelder-Mead refinement under the constraints | [`refine`] |
//! | shards, journals, resume and merge | [`shard`] |
//! | the outputs as text | [`report`] |
//!
//! **Invariant:** every output is a function of the space file alone: design `i` is Sobol point
//! `i`, records are collected in index order, and the mechanisms' metrics are bit-identical at
//! any thread count, so a run, a resumed run and a merge of shards give the same bytes.

pub mod evaluate;
pub mod field;
pub mod metric;
pub mod pareto;
pub mod refine;
pub mod report;
pub mod sample;
pub mod shard;
pub mod space;

#[cfg(test)]
mod tests;

pub use evaluate::{Origin, Record, Status};
pub use metric::{Better, DesignError, MetricGroup, MetricResolution, MetricSpec};
pub use report::Outcome;
pub use shard::Shard;
pub use space::Space;

use kin_core::input::Sci;
use thiserror::Error;

/// Why an exploration cannot start or merge.
#[derive(Debug, Error)]
#[non_exhaustive]
pub enum ExploreError {
    /// A count out of its range (designs, parameters, objectives, ...).
    #[error(transparent)]
    Input(#[from] kin_core::InputError),
    /// The space file does not parse (the message names the line and field).
    #[error("space file: {message}")]
    SpaceFile {
        /// The parser's message.
        message: String,
    },
    /// The space file is inconsistent.
    #[error("space file: {message}")]
    Space {
        /// What is wrong.
        message: String,
    },
    /// No registered mechanism has this name.
    #[error("unknown mechanism `{name}`; known: {known}")]
    UnknownMechanism {
        /// The name given.
        name: String,
        /// The registered names.
        known: String,
    },
    /// The mechanism has no metric of this name.
    #[error("unknown metric `{name}` of {mechanism}; known: {known}")]
    UnknownMetric {
        /// The name given.
        name: String,
        /// The mechanism.
        mechanism: &'static str,
        /// Its metrics.
        known: String,
    },
    /// A field path is malformed or names no number of the design.
    #[error("field `{path}` {reason}")]
    FieldPath {
        /// The path.
        path: String,
        /// What is wrong.
        reason: String,
    },
    /// A parameter range is not accepted.
    #[error("parameter {field} range [{}, {}]: {reason}", Sci(*min), Sci(*max))]
    Range {
        /// The field.
        field: String,
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
        /// Why.
        reason: String,
    },
    /// A value that must be finite is not.
    #[error("{what} must be finite, got {}", Sci(*value))]
    NonFinite {
        /// What.
        what: String,
        /// The value.
        value: f64,
    },
    /// The paper's design with the file's overrides fails the design validation.
    #[error("the base design (the paper's with the [design] overrides) is invalid: {message}")]
    InvalidBase {
        /// The validation's message.
        message: String,
    },
    /// A shard specification is not `I/N` with 1 <= I <= N.
    #[error("shard `{text}` must be I/N with 1 <= I <= N <= 65536")]
    Shard {
        /// As given.
        text: String,
    },
    /// A journal does not parse.
    #[error("journal {path}: {message}")]
    Journal {
        /// The file.
        path: String,
        /// Where and why.
        message: String,
    },
    /// Shards that do not merge.
    #[error("merge: {message}")]
    Merge {
        /// Why.
        message: String,
    },
}
