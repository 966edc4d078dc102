//! Laying out and drawing a [`Plot`]: the header (title wrapped to the width, the source or
//! the design's name), the panels with their axes, the series and shapes, the guides, and the
//! legend where it hides nothing.

use workspace_sweep::figure::{Dash, Plot};

use super::canvas::{Anchor, Canvas, marker_radius};
use super::layout::{Layout, MarkShape, Rect, SeriesLook};
use super::legend::{self, Placement};
use super::text;
use super::ticks::{self, Axis, Tick};
use super::{Prepared, Source};

pub const WIDTH: f64 = 900.0;
const SINGLE_HEIGHT: f64 = 620.0;
const PANEL_HEIGHT: f64 = 300.0;
const SINGLE_ROW_HEIGHT: f64 = 460.0;
const TITLE_SIZE: f64 = 16.0;
const SOURCE_SIZE: f64 = 12.0;
const TICK_SIZE: f64 = 11.0;
const LABEL_SIZE: f64 = 13.0;
const PANEL_TITLE_SIZE: f64 = 13.0;
const GUIDE_SIZE: f64 = 10.5;

/// One panel as laid out: its data area, axes and ticks.
pub struct PanelPlan {
    pub index: usize,
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub area: Rect,
    pub xa: Axis,
    pub ya: Axis,
    pub x_ticks: Vec<Tick>,
    pub y_ticks: Vec<Tick>,
}

impl PanelPlan {
    /// The pixel position of a data point (`None` off a log axis).
    pub fn px(&self, (x, y): (f64, f64)) -> Option<(f64, f64)> {
        let (cx, cy) = (self.xa.coord(x)?, self.ya.coord(y)?);
        Some((
            self.area.x + self.xa.frac(cx) * self.area.w,
            self.area.bottom() - self.ya.frac(cy) * self.area.h,
        ))
    }
}

/// The padded range of axis coordinates; `None` when it is not finite.
pub fn range(values: impl Iterator<Item = f64>, pad_frac: f64) -> Option<(f64, f64)> {
    let (lo, hi) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo == f64::INFINITY && hi == f64::NEG_INFINITY {
        return Some((0.0, 1.0));
    }
    let pad = if hi > lo { pad_frac * (hi - lo) } else { 0.5 * lo.abs().max(1.0) };
    let (a, b) = (lo - pad, hi + pad);
    (a.is_finite() && b.is_finite() && b - a > 0.0 && (b - a).is_finite()).then_some((a, b))
}

/// The axes of panel `p` over its data (axis coordinates), `None` if undrawable.
fn axes(plot: &Plot, prep: &Prepared, p: usize) -> Option<(Axis, Axis)> {
    let pts = prep.panel_points(p);
    let xs = pts.iter().filter_map(|&(x, _)| Axis { lo: 0.0, hi: 1.0, log: plot.x_log }.coord(x));
    let guides = plot.guides.iter().filter(|g| g.vertical).map(|g| g.value);
    let (x0, x1) =
        range(xs.chain(guides.filter_map(|v| Axis { lo: 0.0, hi: 1.0, log: plot.x_log }.coord(v))), 0.04)?;
    let ys = pts.iter().filter_map(|&(_, y)| Axis { lo: 0.0, hi: 1.0, log: plot.y_log }.coord(y));
    let (y0, y1) = range(ys, 0.05)?;
    Some((Axis { lo: x0, hi: x1, log: plot.x_log }, Axis { lo: y0, hi: y1, log: plot.y_log }))
}

fn widest(ticks: &[Tick], size: f64) -> f64 {
    ticks.iter().map(|t| text::width(&t.label, size)).fold(0.0, f64::max)
}

/// Lays out panel `p` in `cell`.
fn plan_panel(plot: &Plot, prep: &Prepared, p: usize, cell: Rect) -> Option<PanelPlan> {
    let (mut xa, mut ya) = axes(plot, prep, p)?;
    let (title, x_label, y_label) = match plot.panels.get(p) {
        Some(panel) => (panel.title.clone(), panel.x_label.clone(), panel.y_label.clone()),
        None => (String::new(), plot.x_label.clone(), plot.y_label.clone()),
    };
    let top = cell.y + if title.is_empty() { 10.0 } else { 10.0 + PANEL_TITLE_SIZE * 1.5 };
    let bottom = cell.bottom() - (8.0 + LABEL_SIZE * 1.3 + 6.0 + TICK_SIZE * 1.3 + 4.0);
    let h = bottom - top;
    let y_ticks = ticks::ticks(&ya, ((h / 55.0) as usize).clamp(3, 8));
    let left = cell.x + 8.0 + LABEL_SIZE * 1.3 + 8.0 + widest(&y_ticks, TICK_SIZE) + 6.0;
    let right = cell.right() - 16.0;
    let mut area = Rect::new(left, top, right - left, h);
    if area.w < 40.0 || area.h < 40.0 {
        return None;
    }
    if plot.equal_axes && !plot.x_log && !plot.y_log {
        // One scale for both: the range that needs more pixels per unit sets it; the other
        // range widens about its centre.
        let s = ((xa.hi - xa.lo) / area.w).max((ya.hi - ya.lo) / area.h);
        let (cx, cy) = ((xa.lo + xa.hi) / 2.0, (ya.lo + ya.hi) / 2.0);
        (xa.lo, xa.hi) = (cx - s * area.w / 2.0, cx + s * area.w / 2.0);
        (ya.lo, ya.hi) = (cy - s * area.h / 2.0, cy + s * area.h / 2.0);
    }
    let y_ticks = ticks::ticks(&ya, ((area.h / 55.0) as usize).clamp(3, 8));
    // Keeps the area as laid out for the first ticks; the final ticks are no wider (same step
    // or one of the same range), or the area is narrowed to fit them.
    let need = cell.x + 8.0 + LABEL_SIZE * 1.3 + 8.0 + widest(&y_ticks, TICK_SIZE) + 6.0;
    if need > area.x {
        let shift = need - area.x;
        area.x += shift;
        area.w -= shift;
    }
    let mut target = ((area.w / 90.0) as usize).clamp(2, 10);
    let x_ticks = loop {
        let t = ticks::ticks(&xa, target);
        let spacing = if t.len() > 1 { area.w * (t[1].at - t[0].at) / (xa.hi - xa.lo) } else { area.w };
        if widest(&t, TICK_SIZE) + 8.0 <= spacing || target <= 2 {
            break t;
        }
        target -= 1;
    };
    Some(PanelPlan { index: p, title, x_label, y_label, area, xa, ya, x_ticks, y_ticks })
}

/// The marks panel `plan` would draw, in pixels (for placing a legend where it hides none).
fn probe(plot: &Plot, prep: &Prepared, plan: &PanelPlan) -> Vec<MarkShape> {
    let mut out = Vec::new();
    for d in prep.drawn.iter().filter(|d| d.panel == plan.index) {
        let path: Vec<(f64, f64)> = d.path.iter().filter_map(|&q| plan.px(q)).collect();
        out.extend(path.windows(2).map(|w| MarkShape::Segment(w[0], w[1])));
        if let Some(m) = d.marker {
            let r = marker_radius(m);
            out.extend(
                d.points
                    .iter()
                    .filter_map(|&q| plan.px(q))
                    .map(|(x, y)| MarkShape::Point(Rect::new(x - r, y - r, 2.0 * r, 2.0 * r))),
            );
        }
    }
    for g in plot.guides.iter().filter(|g| g.vertical) {
        if let Some((x, _)) = plan.px((g.value, plan_y_any(plan))) {
            out.push(MarkShape::Segment((x, plan.area.y), (x, plan.area.bottom())));
            out.push(MarkShape::Point(guide_label_rect(plan, x, &g.label)));
        }
    }
    out
}

/// Any y value on the panel's axis (for projecting an x value).
fn plan_y_any(plan: &PanelPlan) -> f64 {
    let c = (plan.ya.lo + plan.ya.hi) / 2.0;
    if plan.ya.log { 10f64.powf(c) } else { c }
}

/// Where a guide's label goes: right of its line at the top, or left when it does not fit.
fn guide_label_rect(plan: &PanelPlan, x: f64, label: &str) -> Rect {
    let w = text::width(label, GUIDE_SIZE);
    let left = if x + 4.0 + w <= plan.area.right() - 2.0 { x + 4.0 } else { x - 4.0 - w };
    Rect::new(left, plan.area.y + 4.0, w, GUIDE_SIZE * 1.22)
}

/// Draws the whole plot; returns the SVG text and its layout.
pub fn draw(plot: &Plot, prep: &Prepared, source: &Source) -> Option<(String, Layout)> {
    let n = plot.panels.len().max(1);
    let cols = match n {
        1..=3 => n,
        4 => 2,
        _ => 3,
    };
    let rows = n.div_ceil(cols);
    let title = match source.design {
        Some(d) => format!("{d}: {}", plot.title),
        None => plot.title.clone(),
    };
    let source_line = match source.design {
        Some(d) => format!("computed on the design {d}; the paper's figure: {}", source.paper),
        None => source.paper.to_string(),
    };
    // Bold text runs about a tenth wider than the estimate.
    let title_lines = text::wrap(&title, TITLE_SIZE, (WIDTH - 40.0) / 1.1);
    let source_lines = text::wrap(&source_line, SOURCE_SIZE, WIDTH - 40.0);
    let header = 10.0
        + title_lines.len() as f64 * TITLE_SIZE * 1.3
        + source_lines.len() as f64 * SOURCE_SIZE * 1.35
        + 4.0;
    let entries = legend::entries(plot, prep);
    let body_h = match (n, rows) {
        (1, _) => SINGLE_HEIGHT - header,
        (_, 1) => SINGLE_ROW_HEIGHT,
        _ => rows as f64 * PANEL_HEIGHT,
    };
    let full = Rect::new(0.0, header, WIDTH, body_h);
    let mut placement = Placement::None;
    let mut plans: Vec<PanelPlan> = Vec::new();
    let box_size = legend::size(&entries);
    let cells = |region: Rect| -> Vec<Rect> {
        let (cw, ch) = (region.w / cols as f64, region.h / rows as f64);
        (0..n)
            .map(|k| Rect::new(region.x + (k % cols) as f64 * cw, region.y + (k / cols) as f64 * ch, cw, ch))
            .collect()
    };
    let plan_all = |region: Rect| -> Option<Vec<PanelPlan>> {
        cells(region).into_iter().enumerate().map(|(k, c)| plan_panel(plot, prep, k, c)).collect()
    };
    if entries.len() > 1 {
        if n == 1 {
            let plan = plan_all(full)?;
            let marks = probe(plot, prep, &plan[0]);
            if let Some(r) = legend::free_corner(&plan[0].area, box_size, &marks) {
                placement = Placement::Inside(r);
                plans = plan;
            }
        }
        if plans.is_empty() && box_size.0 <= 0.3 * WIDTH {
            let region = Rect::new(0.0, header, WIDTH - box_size.0 - 12.0, body_h);
            plans = plan_all(region)?;
            let top = plans[0].area.y;
            placement = Placement::Right(Rect::new(WIDTH - box_size.0 - 10.0, top, box_size.0, box_size.1));
        }
        if plans.is_empty() {
            let rows = legend::flow(&entries, WIDTH - 40.0);
            let h = legend::flow_height(&rows);
            plans = plan_all(full)?;
            placement = Placement::Below(Rect::new(20.0, header + body_h + 4.0, WIDTH - 40.0, h), rows);
        }
    } else {
        plans = plan_all(full)?;
    }
    let height = match &placement {
        Placement::Below(r, _) => r.bottom() + 8.0,
        Placement::Right(r) => (header + body_h).max(r.bottom() + 8.0),
        _ => header + body_h,
    };
    let mut c = Canvas::new(WIDTH, height.ceil());
    let mut y = 10.0;
    for line in &title_lines {
        y += TITLE_SIZE * 1.45;
        c.text(WIDTH / 2.0, y - 0.3 * TITLE_SIZE, TITLE_SIZE, Anchor::Middle, line, " font-weight=\"bold\"");
    }
    for line in &source_lines {
        y += SOURCE_SIZE * 1.35;
        c.text(WIDTH / 2.0, y - 0.3 * SOURCE_SIZE, SOURCE_SIZE, Anchor::Middle, line, " fill=\"#444\"");
    }
    for plan in &plans {
        draw_panel(&mut c, plot, prep, plan);
    }
    legend::draw(&mut c, &entries, &placement);
    let (svg, mut layout) = c.finish();
    layout.series = prep
        .drawn
        .iter()
        .filter(|d| d.series)
        .map(|d| SeriesLook { label: d.label.clone(), panel: d.panel, look: d.look, points: d.points.len() })
        .collect();
    Some((svg, layout))
}

fn draw_panel(c: &mut Canvas, plot: &Plot, prep: &Prepared, plan: &PanelPlan) {
    let a = plan.area;
    for t in &plan.y_ticks {
        let y = a.bottom() - plan.ya.frac(t.at) * a.h;
        c.rule((a.x, y), (a.right(), y), "#e6e6e6", 1.0);
        c.rule((a.x - 4.0, y), (a.x, y), "#333", 1.0);
        c.text(a.x - 7.0, y + 0.35 * TICK_SIZE, TICK_SIZE, Anchor::End, &t.label, "");
    }
    for t in &plan.x_ticks {
        let x = a.x + plan.xa.frac(t.at) * a.w;
        c.rule((x, a.y), (x, a.bottom()), "#e6e6e6", 1.0);
        c.rule((x, a.bottom()), (x, a.bottom() + 4.0), "#333", 1.0);
        c.text(x, a.bottom() + 6.0 + TICK_SIZE, TICK_SIZE, Anchor::Middle, &t.label, "");
    }
    c.rect(a, "none", "#333");
    let xl = a.bottom() + 6.0 + TICK_SIZE * 1.3 + 4.0 + LABEL_SIZE;
    c.text(a.x + a.w / 2.0, xl, LABEL_SIZE, Anchor::Middle, &axis_label(&plan.x_label), "");
    let cell_left = a.x - (8.0 + 6.0 + widest(&plan.y_ticks, TICK_SIZE) + 8.0);
    c.text_vertical(cell_left.max(LABEL_SIZE), a.y + a.h / 2.0, LABEL_SIZE, &axis_label(&plan.y_label));
    if !plan.title.is_empty() {
        c.text(
            a.x + a.w / 2.0,
            a.y - 8.0,
            PANEL_TITLE_SIZE,
            Anchor::Middle,
            &plan.title,
            " font-weight=\"bold\"",
        );
    }
    c.clip_to(a);
    for d in prep.drawn.iter().filter(|d| d.panel == plan.index) {
        let color = d.color_str();
        let path: Vec<(f64, f64)> = d.path.iter().filter_map(|&q| plan.px(q)).collect();
        if d.look.joined || d.closed {
            let fill = d.closed.then_some(color.as_str());
            c.polyline(&path, &color, d.width, d.look.dash, fill, Some(&d.label));
        }
        if let Some(m) = d.marker {
            for q in d.points.iter().filter_map(|&q| plan.px(q)) {
                c.marker(q, m, &color, Some(&d.label));
            }
        }
    }
    c.unclip();
    for g in plot.guides.iter().filter(|g| g.vertical) {
        if let Some((x, _)) = plan.px((g.value, plan_y_any(plan))) {
            c.polyline(&[(x, a.y), (x, a.bottom())], "#555", 1.2, Dash::Dashed, None, Some(&g.label));
            let r = guide_label_rect(plan, x, &g.label);
            c.text(r.x, r.y + 0.95 * GUIDE_SIZE, GUIDE_SIZE, Anchor::Start, &g.label, " fill=\"#333\"");
        }
    }
}

/// An axis label without a dimensionless "(1)" unit.
fn axis_label(label: &str) -> String {
    label.strip_suffix(" (1)").unwrap_or(label).to_string()
}
