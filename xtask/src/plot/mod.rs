//! SVG plots of figure tables, in one style: legends where they hide nothing, markers that say
//! a point's role, clean ticks, wrapped titles, small multiples, the geometry a paper draws,
//! and a [`Layout`] record of everything laid out that the layout test checks.
//!
//! `text` (label markup, widths, wrapping), `ticks` (scales and labels), `canvas` (the SVG
//! writer that records), `legend`, `draw` (the layout of header, panels and legend),
//! `layout` (the record and its checks).

use std::path::Path;

use crate::error::{Result, XtaskError};
use workspace_sweep::figure::{FigureSpec, Marker, Plot, SeriesStyle, Table, Value};

mod canvas;
mod draw;
pub mod layout;
mod legend;
mod text;
mod ticks;

pub use layout::Layout;
use layout::Look;

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Num(x) if x.is_finite() => Some(*x),
        Value::Int(i) => Some(*i as f64),
        _ => None,
    }
}

/// What the header names: the paper's figure, and the design when it is not the paper's.
struct Source<'a> {
    paper: &'a str,
    design: Option<&'a str>,
}

/// One thing to draw (a series or a shape), in data coordinates.
struct Drawn {
    label: String,
    panel: usize,
    /// The line's vertices (a staircase expanded), empty when unjoined.
    path: Vec<(f64, f64)>,
    /// Where markers go.
    points: Vec<(f64, f64)>,
    marker: Option<Marker>,
    look: Look,
    width: f64,
    closed: bool,
    /// A table series (else a shape).
    series: bool,
}

impl Drawn {
    fn color_str(&self) -> String {
        self.look
            .color
            .map_or_else(|| canvas::GREY.to_string(), |k| canvas::PALETTE[k % canvas::PALETTE.len()].into())
    }
}

/// The shapes, then the series, ready to draw.
struct Prepared {
    drawn: Vec<Drawn>,
}

impl Prepared {
    fn new(table: &Table, plot: &Plot) -> Self {
        let mut drawn: Vec<Drawn> = plot
            .shapes
            .iter()
            .map(|s| Drawn {
                label: s.label.clone(),
                panel: s.panel,
                path: s.points.clone(),
                points: if s.marker.is_some() { s.points.clone() } else { Vec::new() },
                marker: s.marker,
                look: Look::of(
                    s.color.map(|k| k % canvas::PALETTE.len()),
                    s.dash,
                    s.marker,
                    if s.points.len() > 1 { SeriesStyle::Line } else { SeriesStyle::Points },
                ),
                width: s.width,
                closed: s.closed,
                series: false,
            })
            .collect();
        let mut labels: Vec<&str> = Vec::new();
        for s in &plot.series {
            let first = labels.iter().position(|l| *l == s.label).unwrap_or_else(|| {
                labels.push(&s.label);
                labels.len() - 1
            });
            let pts: Vec<(f64, f64)> = table
                .rows
                .iter()
                .filter(|r| s.filter.as_ref().is_none_or(|(c, v)| r.get(*c) == Some(v)))
                .filter_map(|r| Some((number(r.get(s.x)?)?, number(r.get(s.y)?)?)))
                .collect();
            let marker = match s.style {
                SeriesStyle::Points => Some(s.marker.unwrap_or(Marker::Circle)),
                _ => s.marker,
            };
            let path = match s.style {
                SeriesStyle::Points => Vec::new(),
                SeriesStyle::Line => pts.clone(),
                SeriesStyle::StepsYFirst | SeriesStyle::StepsXFirst => {
                    let mut sorted = pts.clone();
                    sorted.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
                    let mut path = Vec::new();
                    for w in sorted.windows(2) {
                        path.push(w[0]);
                        path.push(if s.style == SeriesStyle::StepsYFirst {
                            (w[0].0, w[1].1)
                        } else {
                            (w[1].0, w[0].1)
                        });
                    }
                    path.extend(sorted.last());
                    path
                }
            };
            drawn.push(Drawn {
                label: s.label.clone(),
                panel: s.panel,
                path,
                points: if marker.is_some() { pts } else { Vec::new() },
                marker,
                look: Look::of(
                    Some(s.color.unwrap_or(first) % canvas::PALETTE.len()),
                    s.dash,
                    marker,
                    s.style,
                ),
                width: 2.0,
                closed: false,
                series: true,
            });
        }
        Self { drawn }
    }

    /// Every point of panel `p` (for its axis ranges).
    fn panel_points(&self, p: usize) -> Vec<(f64, f64)> {
        self.drawn
            .iter()
            .filter(|d| d.panel == p)
            .flat_map(|d| d.path.iter().chain(&d.points).copied())
            .collect()
    }
}

/// Refuses a plotted column holding a non-finite number (named by figure and column), and a
/// series or panel index that does not exist.
fn check_plotted(spec: Caption, table: &Table, plot: &Plot) -> Result<()> {
    let panels = plot.panels.len().max(1);
    let bad_panel =
        plot.series.iter().map(|s| s.panel).chain(plot.shapes.iter().map(|s| s.panel)).find(|&p| p >= panels);
    if let Some(p) = bad_panel {
        return Err(XtaskError::Plot { id: spec.id, message: format!("panel {p} of {panels}") });
    }
    for s in &plot.series {
        for col in [s.x, s.y] {
            let name = table.columns.get(col).map(|c| c.header()).unwrap_or_else(|| format!("#{col}"));
            let bad = table.rows.iter().filter_map(|r| r.get(col)).find_map(|v| match v {
                Value::Num(x) if !x.is_finite() => Some(*x),
                _ => None,
            });
            if let Some(x) = bad {
                return Err(XtaskError::NonFinite {
                    id: spec.id,
                    place: format!("plotted column \"{name}\""),
                    value: x,
                });
            }
        }
    }
    let shape_bad = plot
        .shapes
        .iter()
        .flat_map(|s| &s.points)
        .flat_map(|&(x, y)| [x, y])
        .chain(plot.guides.iter().map(|g| g.value));
    if let Some(x) = shape_bad.into_iter().find(|v| !v.is_finite()) {
        return Err(XtaskError::NonFinite { id: spec.id, place: "plot geometry".into(), value: x });
    }
    Ok(())
}

/// What a plot is of: the id its errors name and the source its header credits (a figure's
/// paper, or the exploration).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Caption {
    /// The figure's id (`lenarcic_fig6`, `pareto`).
    pub id: &'static str,
    /// Where it comes from (`Lenarčič et al., Fig. 6`).
    pub paper: &'static str,
}

impl From<&FigureSpec> for Caption {
    fn from(spec: &FigureSpec) -> Self {
        Caption { id: spec.id, paper: spec.paper }
    }
}

/// Draws `plot` of `table` as SVG text with its layout; `design` is the path of a user's design
/// file, named in the title by its file name.
pub fn render(
    spec: impl Into<Caption>,
    table: &Table,
    plot: &Plot,
    design: Option<&str>,
) -> Result<(String, Layout)> {
    let spec = spec.into();
    check_plotted(spec, table, plot)?;
    let prep = Prepared::new(table, plot);
    let name = design.map(|d| {
        Path::new(d).file_name().map_or_else(|| d.to_string(), |n| n.to_string_lossy().into_owned())
    });
    draw::draw(plot, &prep, &Source { paper: spec.paper, design: name.as_deref() }).ok_or_else(|| {
        XtaskError::Plot { id: spec.id, message: "the values span a range too large to draw".into() }
    })
}

/// Draws `plot` of `table` as SVG text, naming `design` when it is not the paper's.
pub fn svg_for(spec: impl Into<Caption>, table: &Table, plot: &Plot, design: Option<&str>) -> Result<String> {
    render(spec, table, plot, design).map(|(svg, _)| svg)
}

/// Draws `plot` of `table` (the paper's design) as SVG text.
pub fn svg_string(spec: impl Into<Caption>, table: &Table, plot: &Plot) -> Result<String> {
    svg_for(spec, table, plot, None)
}

/// Draws `plot` of `table` into an SVG file (written whole, through a temporary name).
pub fn render_svg(path: &Path, spec: impl Into<Caption>, table: &Table, plot: &Plot) -> Result<()> {
    let text = svg_string(spec, table, plot)?;
    crate::output::write_file_atomic(path, text.as_bytes())
}
