//! The legend: one entry per distinct label (a line swatch with its dash for lines, the marker
//! for points), placed in a corner of the data area that no mark crosses, else right of the
//! plot, else below it.

use super::Prepared;
use super::canvas::{Anchor, Canvas, GREY, PALETTE};
use super::layout::{Look, MarkShape, Rect};
use super::text;
use workspace_sweep::figure::Plot;

const SIZE: f64 = 12.0;
const ROW: f64 = 18.0;
const SWATCH: f64 = 30.0;
const PAD: f64 = 8.0;

/// One legend entry.
pub struct Entry {
    pub label: String,
    pub look: Look,
    pub width: f64,
    pub closed: bool,
}

/// Where the legend goes.
pub enum Placement {
    /// No legend (one entry or none: the title says it).
    None,
    /// Inside the data area, in a corner that no mark crosses.
    Inside(Rect),
    /// Right of the panels.
    Right(Rect),
    /// Below the panels, entries flowed into rows (indices into the entries).
    Below(Rect, Vec<Vec<usize>>),
}

/// The entries: series first, then labelled shapes, each label once.
pub fn entries(_plot: &Plot, prep: &Prepared) -> Vec<Entry> {
    let mut out: Vec<Entry> = Vec::new();
    let ordered = prep.drawn.iter().filter(|d| d.series).chain(prep.drawn.iter().filter(|d| !d.series));
    for d in ordered {
        if !d.label.is_empty() && !out.iter().any(|e| e.label == d.label) {
            out.push(Entry { label: d.label.clone(), look: d.look, width: d.width, closed: d.closed });
        }
    }
    out
}

fn entry_width(e: &Entry) -> f64 {
    SWATCH + 6.0 + text::width(&e.label, SIZE)
}

/// The size of the legend as one column.
pub fn size(entries: &[Entry]) -> (f64, f64) {
    let w = entries.iter().map(entry_width).fold(0.0, f64::max);
    (w + 2.0 * PAD, entries.len() as f64 * ROW + PAD)
}

/// The first corner (or edge middle) of `area` where a legend of `size` covers no mark.
pub fn free_corner(area: &Rect, (w, h): (f64, f64), marks: &[MarkShape]) -> Option<Rect> {
    let inset = 6.0;
    if w + 2.0 * inset > area.w || h + 2.0 * inset > area.h {
        return None;
    }
    let (l, r) = (area.x + inset, area.right() - inset - w);
    let (t, b, m) = (area.y + inset, area.bottom() - inset - h, area.y + (area.h - h) / 2.0);
    [(r, t), (l, t), (r, b), (l, b), (r, m), (l, m)].into_iter().map(|(x, y)| Rect::new(x, y, w, h)).find(
        |c| {
            let grown = Rect::new(c.x - 3.0, c.y - 3.0, c.w + 6.0, c.h + 6.0);
            !marks.iter().any(|m| match *m {
                MarkShape::Point(p) => grown.overlaps(&p, 0.0),
                MarkShape::Segment(p, q) => grown.meets_segment(p, q),
            })
        },
    )
}

/// The entries flowed into rows no wider than `width`.
pub fn flow(entries: &[Entry], width: f64) -> Vec<Vec<usize>> {
    let mut rows: Vec<Vec<usize>> = vec![Vec::new()];
    let mut used = PAD;
    for (k, e) in entries.iter().enumerate() {
        let w = entry_width(e) + 18.0;
        if used + w > width
            && let Some(last) = rows.last()
            && !last.is_empty()
        {
            rows.push(Vec::new());
            used = PAD;
        }
        if let Some(last) = rows.last_mut() {
            last.push(k);
        }
        used += w;
    }
    rows
}

/// The height of a flowed legend.
pub fn flow_height(rows: &[Vec<usize>]) -> f64 {
    rows.len() as f64 * ROW + PAD
}

fn color(look: &Look) -> String {
    look.color.map_or_else(|| GREY.to_string(), |k| PALETTE[k % PALETTE.len()].to_string())
}

/// Draws entry `e` with its swatch starting at (x, y) (y = the row's middle).
fn draw_entry(c: &mut Canvas, e: &Entry, x: f64, y: f64) {
    let col = color(&e.look);
    if e.closed {
        c.polyline(
            &[
                (x + 4.0, y - 5.0),
                (x + SWATCH - 4.0, y - 5.0),
                (x + SWATCH - 4.0, y + 5.0),
                (x + 4.0, y + 5.0),
            ],
            &col,
            e.width,
            e.look.dash,
            Some(&col),
            None,
        );
    } else if e.look.joined {
        c.polyline(&[(x, y), (x + SWATCH, y)], &col, e.width, e.look.dash, None, None);
    }
    if let Some(m) = e.look.marker {
        c.marker((x + SWATCH / 2.0, y), m, &col, None);
    }
    c.text(x + SWATCH + 6.0, y + 0.35 * SIZE, SIZE, Anchor::Start, &e.label, "");
}

/// Draws the legend and records its box.
pub fn draw(c: &mut Canvas, entries: &[Entry], placement: &Placement) {
    match placement {
        Placement::None => {}
        Placement::Inside(r) | Placement::Right(r) => {
            c.rect(*r, "white", "#999");
            for (k, e) in entries.iter().enumerate() {
                draw_entry(c, e, r.x + PAD, r.y + PAD / 2.0 + ROW * (k as f64 + 0.5));
            }
            c.layout.legends.push(*r);
        }
        Placement::Below(r, rows) => {
            c.rect(*r, "white", "#999");
            for (i, row) in rows.iter().enumerate() {
                let mut x = r.x + PAD;
                for &k in row {
                    let e = &entries[k];
                    draw_entry(c, e, x, r.y + PAD / 2.0 + ROW * (i as f64 + 0.5));
                    x += entry_width(e) + 18.0;
                }
            }
            c.layout.legends.push(*r);
        }
    }
}
