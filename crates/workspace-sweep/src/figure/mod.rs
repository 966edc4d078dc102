//! The figure data model: what a mechanism crate computes for one of the papers' figures.
//!
//! A mechanism crate registers [`FigureSpec`]s (in its [`crate::mechanism::Registration`]); each `run` computes a [`Figure`] (a [`Table`],
//! an optional [`Plot`] drawn from the table's columns and any extra geometry it carries, and [`Headline`] numbers beside the
//! paper's stated values). Library crates only compute: the xtask writes `ID.csv`, `ID.svg` and
//! `summary.json`, and snapshot tests compare [`Table::to_csv`] at [`Resolution::Snapshot`].

use serde::Serialize;
use serde::de::DeserializeOwned;
use std::fmt::Write as _;
use thiserror::Error;

/// How finely a figure is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Resolution {
    /// Reduced but meaningful resolution, for insta snapshot tests in CI (seconds, in debug).
    Snapshot,
    /// The resolution of `cargo xtask figures` (release mode).
    Full,
}

impl Resolution {
    /// `snapshot` at [`Resolution::Snapshot`], `full` at [`Resolution::Full`].
    pub fn pick<T>(self, snapshot: T, full: T) -> T {
        match self {
            Resolution::Snapshot => snapshot,
            Resolution::Full => full,
        }
    }
}

mod design_file;
mod plot;
pub use design_file::{DesignFile, MAX_DESIGN_BYTES};
pub use plot::{Dash, Guide, Marker, Panel, Plot, Series, SeriesStyle, Shape};

/// What a figure's `run` is given.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FigureContext {
    /// Snapshot or full resolution.
    pub resolution: Resolution,
    /// A user's design instead of the paper's, if given (`--design FILE`).
    pub design: Option<DesignFile>,
}

impl FigureContext {
    /// The paper's design at the given resolution.
    pub fn paper(resolution: Resolution) -> Self {
        Self { resolution, design: None }
    }

    /// The user's design if one was given, else `default`.
    pub fn design_or<T: DeserializeOwned>(&self, default: impl FnOnce() -> T) -> Result<T, FigureError> {
        match &self.design {
            Some(f) => f.parse(),
            None => Ok(default()),
        }
    }
}

/// Why a figure could not be computed.
#[derive(Debug, Clone, Error)]
#[non_exhaustive]
pub enum FigureError {
    /// The design file does not parse or is inconsistent.
    #[error("design file {path}: {message}")]
    Design {
        /// The file.
        path: String,
        /// The parser's or validator's message (naming the line and field where it can).
        message: String,
    },
    /// The computation failed: the mechanism crate's own error, kept as the source.
    #[error("{0}")]
    Compute(#[source] std::sync::Arc<dyn std::error::Error + Send + Sync>),
    /// A table row without one value per column (a figure's own bug, named).
    #[error("table row has {values} values for {columns} columns")]
    RowLength {
        /// Values in the row.
        values: usize,
        /// Columns of the table.
        columns: usize,
    },
    /// The figure does not apply to this (valid) design, for the reason given: the run skips
    /// it and says why, in its output and in `summary.json`, instead of failing.
    #[error("does not apply to this design: {0}")]
    NotApplicable(String),
}

impl FigureError {
    /// A failed computation, keeping the mechanism crate's error (or a message) as the source.
    ///
    /// ```
    /// use workspace_sweep::figure::FigureError;
    /// let e = FigureError::compute(kin_core::input::count("samples", 0, 1, 10).unwrap_err());
    /// assert!(std::error::Error::source(&e).is_some() && e.to_string().contains("samples"));
    /// ```
    pub fn compute(source: impl Into<Box<dyn std::error::Error + Send + Sync>>) -> Self {
        FigureError::Compute(std::sync::Arc::from(source.into()))
    }
}

/// One table column: a name and its unit (shown in the CSV header as `name (unit)`), and how
/// many decimals its numbers are written with.
#[derive(Debug, Clone, PartialEq, Eq, Serialize)]
pub struct Column {
    /// Column name, e.g. `phi_R0`.
    pub name: String,
    /// Unit, e.g. `deg`, `m`, `h`, `1` for dimensionless, `` for text.
    pub unit: String,
    /// Fixed number of decimals for numbers.
    pub decimals: usize,
}

impl Column {
    /// A numeric column.
    pub fn new(name: &str, unit: &str, decimals: usize) -> Self {
        Self { name: name.into(), unit: unit.into(), decimals }
    }

    /// The CSV header cell: `name (unit)`, or `name` for a text or dimensionless column.
    pub fn header(&self) -> String {
        if self.unit.is_empty() { self.name.clone() } else { format!("{} ({})", self.name, self.unit) }
    }
}

/// One table cell.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    /// A number, written with the column's decimals.
    Num(f64),
    /// An integer count.
    Int(i64),
    /// A label.
    Text(String),
}

impl From<f64> for Value {
    fn from(v: f64) -> Self {
        Value::Num(v)
    }
}
impl From<usize> for Value {
    fn from(v: usize) -> Self {
        Value::Int(v as i64)
    }
}
impl From<i64> for Value {
    fn from(v: i64) -> Self {
        Value::Int(v)
    }
}
impl From<&str> for Value {
    fn from(v: &str) -> Self {
        Value::Text(v.into())
    }
}
impl From<String> for Value {
    fn from(v: String) -> Self {
        Value::Text(v)
    }
}

/// A figure's table: columns with units and rows in a fixed, deterministic order.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct Table {
    /// The columns.
    pub columns: Vec<Column>,
    /// The rows, each as long as `columns`.
    pub rows: Vec<Vec<Value>>,
}

impl Table {
    /// An empty table with these columns.
    pub fn new(columns: Vec<Column>) -> Self {
        Self { columns, rows: Vec::new() }
    }

    /// Appends a row; it must have one value per column.
    pub fn push(&mut self, row: Vec<Value>) -> Result<(), FigureError> {
        if row.len() != self.columns.len() {
            return Err(FigureError::RowLength { values: row.len(), columns: self.columns.len() });
        }
        self.rows.push(row);
        Ok(())
    }

    /// Index of the column called `name`.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c.name == name)
    }

    /// The numbers of column `index` (text cells are skipped).
    pub fn numbers(&self, index: usize) -> Vec<f64> {
        self.rows
            .iter()
            .filter_map(|r| match r.get(index) {
                Some(Value::Num(v)) => Some(*v),
                Some(Value::Int(v)) => Some(*v as f64),
                _ => None,
            })
            .collect()
    }

    /// The table as CSV with fixed decimals: the same numbers give the same bytes on every
    /// machine, which is what the snapshot tests compare. `-0.000` is written as `0.000`.
    pub fn to_csv(&self) -> String {
        let mut out = String::new();
        let header: Vec<String> = self.columns.iter().map(|c| csv_escape(&c.header())).collect();
        out.push_str(&header.join(","));
        out.push('\n');
        for row in &self.rows {
            for (k, v) in row.iter().enumerate() {
                if k > 0 {
                    out.push(',');
                }
                let decimals = self.columns.get(k).map_or(6, |c| c.decimals);
                match v {
                    Value::Num(x) => out.push_str(&format_fixed(*x, decimals)),
                    Value::Int(i) => {
                        let _ = write!(out, "{i}");
                    }
                    Value::Text(s) => out.push_str(&csv_escape(s)),
                }
            }
            out.push('\n');
        }
        out
    }
}

/// The most decimals [`format_fixed`] writes (17 significant digits are all an f64 has).
pub const MAX_DECIMALS: usize = 20;

/// A number with a fixed count of decimals (at most [`MAX_DECIMALS`]; more are written as
/// that many); negative zero prints as zero, NaN as `nan`.
///
/// ```
/// use workspace_sweep::figure::format_fixed;
/// assert_eq!(format_fixed(-0.0001, 2), "0.00");
/// assert_eq!(format_fixed(1.5, 65536).len(), 22);
/// ```
pub fn format_fixed(x: f64, decimals: usize) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    let decimals = decimals.min(MAX_DECIMALS);
    let s = format!("{x:.decimals$}");
    if s.starts_with('-') && s[1..].chars().all(|c| c == '0' || c == '.') { s[1..].to_string() } else { s }
}

fn csv_escape(s: &str) -> String {
    if s.contains([',', '"', '\n']) { format!("\"{}\"", s.replace('"', "\"\"")) } else { s.to_string() }
}

/// A value the paper states, to stand beside ours in `summary.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PaperValue {
    /// The number as the paper gives it (in the headline's unit).
    pub value: f64,
    /// Where the paper says it (e.g. `"Sec. V, text"`), and any caveat.
    pub source: String,
}

/// A headline number of a figure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Headline {
    /// What it is.
    pub name: String,
    /// Our value.
    pub value: f64,
    /// Its unit.
    pub unit: String,
    /// The paper's value, where the paper states one.
    pub paper: Option<PaperValue>,
    /// Interpretation or caveat.
    pub note: String,
}

impl Headline {
    /// A headline without a paper value.
    pub fn new(name: &str, value: f64, unit: &str, note: &str) -> Self {
        Self { name: name.into(), value, unit: unit.into(), paper: None, note: note.into() }
    }

    /// Adds the paper's value and where it is stated.
    pub fn with_paper(mut self, value: f64, source: &str) -> Self {
        self.paper = Some(PaperValue { value, source: source.into() });
        self
    }
}

/// A computed figure.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Figure {
    /// The table (written to `ID.csv`).
    pub table: Table,
    /// The plot (written to `ID.svg`), if the figure has one.
    pub plot: Option<Plot>,
    /// Headline numbers (collected into `summary.json`).
    pub headlines: Vec<Headline>,
}

impl Figure {
    /// The headlines one per line, `name = value unit (paper value)` with four decimals: what the
    /// crates' snapshot tests compare beside the table, so that a changed headline shows in
    /// review like a changed row.
    pub fn headlines_text(&self) -> String {
        self.headlines
            .iter()
            .map(|h| {
                format!(
                    "{} = {:.4} {} (paper {:?})",
                    h.name,
                    h.value,
                    h.unit,
                    h.paper.as_ref().map(|p| p.value)
                )
            })
            .collect::<Vec<_>>()
            .join("\n")
    }
}

/// A registered figure.
#[derive(Debug, Clone, Copy)]
pub struct FigureSpec {
    /// Unique id, also the output file stem, e.g. `lenarcic_fig6`.
    pub id: &'static str,
    /// Paper and figure, e.g. `Lenarčič et al., Fig. 6`.
    pub paper: &'static str,
    /// One line on what it shows.
    pub description: &'static str,
    /// Computes it.
    pub run: fn(&FigureContext) -> Result<Figure, FigureError>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_is_fixed_and_escaped() {
        let mut t = Table::new(vec![
            Column::new("a", "deg", 2),
            Column::new("name", "", 0),
            Column::new("n", "1", 0),
        ]);
        t.push(vec![(-0.0001).into(), "x,y".into(), 3usize.into()]).unwrap();
        t.push(vec![1.005.into(), "z".into(), 4usize.into()]).unwrap();
        assert_eq!(t.to_csv(), "a (deg),name,n (1)\n0.00,\"x,y\",3\n1.00,z,4\n");
        assert!(t.push(vec![1.0.into()]).is_err());
    }
}
