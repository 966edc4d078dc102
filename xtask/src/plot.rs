//! SVG plots of figure tables with plotters (SVG backend): axes, labels with units, a legend.

use std::path::Path;

use plotters::prelude::*;

use crate::error::{Result, XtaskError};
use workspace_sweep::figure::{FigureSpec, Plot, SeriesStyle, Table, Value};

const PALETTE: [RGBColor; 10] = [
    RGBColor(31, 119, 180),
    RGBColor(255, 127, 14),
    RGBColor(44, 160, 44),
    RGBColor(214, 39, 40),
    RGBColor(148, 103, 189),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
    RGBColor(23, 190, 207),
];

fn number(v: &Value) -> Option<f64> {
    match v {
        Value::Num(x) if x.is_finite() => Some(*x),
        Value::Int(i) => Some(*i as f64),
        _ => None,
    }
}

/// The (x, y) points of each series, in row order.
fn series_points(table: &Table, plot: &Plot) -> Vec<Vec<(f64, f64)>> {
    plot.series
        .iter()
        .map(|s| {
            table
                .rows
                .iter()
                .filter(|r| s.filter.as_ref().is_none_or(|(c, v)| r.get(*c) == Some(v)))
                .filter_map(|r| Some((number(r.get(s.x)?)?, number(r.get(s.y)?)?)))
                .collect()
        })
        .collect()
}

/// The padded axis range of `values`; `None` when the padded range is not finite (a value so
/// large that the range overflows), which the renderer would otherwise loop on.
fn range(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo == f64::INFINITY && hi == f64::NEG_INFINITY {
        return Some((0.0, 1.0));
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 0.5 * lo.abs().max(1.0) };
    let (a, b) = (lo - pad, hi + pad);
    (a.is_finite() && b.is_finite() && b - a > 0.0 && (b - a).is_finite()).then_some((a, b))
}

/// Refuses a plotted column holding a non-finite number (named by figure and column), and a
/// range the renderer cannot draw.
fn check_plotted(spec: &FigureSpec, table: &Table, plot: &Plot) -> Result<()> {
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
    Ok(())
}

/// Draws `plot` of `table` as SVG text.
pub fn svg_string(spec: &FigureSpec, table: &Table, plot: &Plot) -> Result<String> {
    check_plotted(spec, table, plot)?;
    let mut text = String::new();
    draw(SVGBackend::with_string(&mut text, (900, 620)), spec, table, plot)?;
    Ok(text)
}

/// Draws `plot` of `table` into an SVG file (written whole, through a temporary name).
pub fn render_svg(path: &Path, spec: &FigureSpec, table: &Table, plot: &Plot) -> Result<()> {
    let text = svg_string(spec, table, plot)?;
    crate::output::write_file_atomic(path, text.as_bytes())
}

fn draw(backend: SVGBackend<'_>, spec: &FigureSpec, table: &Table, plot: &Plot) -> Result<()> {
    let pts = series_points(table, plot);
    let unplottable = |axis: &str| XtaskError::Plot {
        id: spec.id,
        message: format!("the {axis} values span a range too large to draw"),
    };
    let (mut x0, mut x1) = range(pts.iter().flatten().map(|p| p.0)).ok_or_else(|| unplottable("x"))?;
    let (mut y0, mut y1) = range(pts.iter().flatten().map(|p| p.1)).ok_or_else(|| unplottable("y"))?;
    let (w, h) = (900u32, 620u32);
    if plot.equal_axes {
        let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
        let half = ((x1 - x0) / (w as f64 - 120.0)).max((y1 - y0) / (h as f64 - 110.0)) / 2.0;
        (x0, x1) = (cx - half * (w as f64 - 120.0), cx + half * (w as f64 - 120.0));
        (y0, y1) = (cy - half * (h as f64 - 110.0), cy + half * (h as f64 - 110.0));
    }
    let drawable = [x0, x1, y0, y1].iter().all(|v| v.is_finite()) && x1 > x0 && y1 > y0;
    if !drawable {
        return Err(unplottable("x or y"));
    }
    let err = |e: &dyn std::fmt::Display| XtaskError::Plot { id: spec.id, message: e.to_string() };
    let root = backend.into_drawing_area();
    root.fill(&WHITE).map_err(|e| err(&e))?;
    let caption = format!("{} — {}", plot.title, spec.paper);
    let mut chart = ChartBuilder::on(&root)
        .caption(caption, ("sans-serif", 17))
        .margin(12)
        .x_label_area_size(45)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| err(&e))?;
    chart
        .configure_mesh()
        .x_desc(plot.x_label.as_str())
        .y_desc(plot.y_label.as_str())
        .label_style(("sans-serif", 13))
        .draw()
        .map_err(|e| err(&e))?;
    for (k, (s, p)) in plot.series.iter().zip(&pts).enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let anno = match s.style {
            SeriesStyle::Line => chart.draw_series(LineSeries::new(p.iter().copied(), color.stroke_width(2))),
            SeriesStyle::Points => {
                chart.draw_series(p.iter().map(|&(x, y)| Circle::new((x, y), 2, color.filled())))
            }
        }
        .map_err(|e| err(&e))?;
        anno.label(s.label.as_str())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
    }
    if plot.series.len() > 1 || plot.series.iter().any(|s| !s.label.is_empty()) {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 12))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(|e| err(&e))?;
    }
    root.present().map_err(|e| err(&e))?;
    Ok(())
}
