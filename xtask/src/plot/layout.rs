//! The layout of a drawn plot as it was laid out: every text box, every legend box, every
//! plotted mark and every series' style, and the checks a reader's eye makes of them.

use workspace_sweep::figure::{Dash, Marker, SeriesStyle};

/// An axis-aligned box in canvas pixels (y down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rect {
    /// Left edge.
    pub x: f64,
    /// Top edge.
    pub y: f64,
    /// Width.
    pub w: f64,
    /// Height.
    pub h: f64,
}

impl Rect {
    /// The box at (x, y) of size w x h.
    pub fn new(x: f64, y: f64, w: f64, h: f64) -> Self {
        Self { x, y, w, h }
    }

    /// Right edge.
    pub fn right(&self) -> f64 {
        self.x + self.w
    }

    /// Bottom edge.
    pub fn bottom(&self) -> f64 {
        self.y + self.h
    }

    /// Whether the two boxes share more than `slack` px in both directions.
    pub fn overlaps(&self, o: &Rect, slack: f64) -> bool {
        self.x + slack < o.right()
            && o.x + slack < self.right()
            && self.y + slack < o.bottom()
            && o.y + slack < self.bottom()
    }

    /// Whether `o` lies inside this box (to `slack` px).
    pub fn contains(&self, o: &Rect, slack: f64) -> bool {
        o.x >= self.x - slack
            && o.y >= self.y - slack
            && o.right() <= self.right() + slack
            && o.bottom() <= self.bottom() + slack
    }

    fn contains_point(&self, (x, y): (f64, f64)) -> bool {
        (self.x..=self.right()).contains(&x) && (self.y..=self.bottom()).contains(&y)
    }

    /// Whether the segment p-q passes through the box (Liang-Barsky clipping).
    pub fn meets_segment(&self, p: (f64, f64), q: (f64, f64)) -> bool {
        if self.contains_point(p) || self.contains_point(q) {
            return true;
        }
        let (dx, dy) = (q.0 - p.0, q.1 - p.1);
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for (num, den) in
            [(p.0 - self.x, -dx), (self.right() - p.0, dx), (p.1 - self.y, -dy), (self.bottom() - p.1, dy)]
        {
            if den == 0.0 {
                if num < 0.0 {
                    return false;
                }
            } else {
                let t = num / den;
                if den < 0.0 {
                    t0 = t0.max(t);
                } else {
                    t1 = t1.min(t);
                }
            }
        }
        t0 <= t1
    }
}

/// A text element as laid out.
#[derive(Debug, Clone, PartialEq)]
pub struct TextBox {
    /// The label as given (markup included).
    pub text: String,
    /// Its estimated box.
    pub rect: Rect,
}

/// A plotted mark: a marker's box or a line segment.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MarkShape {
    /// A marker's box.
    Point(Rect),
    /// A line segment between two pixel points.
    Segment((f64, f64), (f64, f64)),
}

/// A plotted mark and what it belongs to (a series' label, a shape's or a guide's).
#[derive(Debug, Clone, PartialEq)]
pub struct Mark {
    /// The label of what drew it.
    pub owner: String,
    /// Its shape.
    pub shape: MarkShape,
}

/// How one series looks: what tells it from the others of its panel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Look {
    /// Palette index; `None` = grey.
    pub color: Option<usize>,
    /// Dash pattern.
    pub dash: Dash,
    /// Marker, if any.
    pub marker: Option<Marker>,
    /// Joined by a line.
    pub joined: bool,
}

impl Look {
    /// The look of a series of this colour, dash, marker and style.
    pub fn of(color: Option<usize>, dash: Dash, marker: Option<Marker>, style: SeriesStyle) -> Self {
        Self { color, dash, marker, joined: style != SeriesStyle::Points }
    }
}

/// One series as drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct SeriesLook {
    /// Its label.
    pub label: String,
    /// Its panel.
    pub panel: usize,
    /// Its look.
    pub look: Look,
    /// How many markers it drew.
    pub points: usize,
}

/// Everything a drawn plot laid out.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Layout {
    /// Canvas width (px).
    pub width: f64,
    /// Canvas height (px).
    pub height: f64,
    /// Every text.
    pub texts: Vec<TextBox>,
    /// Every legend box.
    pub legends: Vec<Rect>,
    /// Every plotted mark (series, shapes, guides).
    pub marks: Vec<Mark>,
    /// Every table series.
    pub series: Vec<SeriesLook>,
}

impl Layout {
    /// What a reader would stumble on: text outside the canvas, text over text, a legend over a
    /// plotted mark, two series of one panel that look alike (or one label drawn two ways).
    pub fn problems(&self) -> Vec<String> {
        let mut out = Vec::new();
        let canvas = Rect::new(0.0, 0.0, self.width, self.height);
        for t in &self.texts {
            if !canvas.contains(&t.rect, 0.5) {
                out.push(format!(
                    "text \"{}\" at {:?} outside the {}x{} canvas",
                    t.text, t.rect, self.width, self.height
                ));
            }
        }
        for (i, a) in self.texts.iter().enumerate() {
            for b in &self.texts[i + 1..] {
                if a.rect.overlaps(&b.rect, 0.5) {
                    out.push(format!("text \"{}\" overlaps text \"{}\"", a.text, b.text));
                }
            }
        }
        for l in &self.legends {
            if let Some(m) = self.marks.iter().find(|m| match m.shape {
                MarkShape::Point(r) => l.overlaps(&r, 0.0),
                MarkShape::Segment(p, q) => l.meets_segment(p, q),
            }) {
                out.push(format!("legend at {l:?} covers a mark of \"{}\"", m.owner));
            }
        }
        for (i, a) in self.series.iter().enumerate() {
            for b in &self.series[i + 1..] {
                if a.label == b.label && a.look != b.look {
                    out.push(format!("\"{}\" is drawn two ways", a.label));
                } else if a.label != b.label && a.panel == b.panel && a.look == b.look {
                    out.push(format!("\"{}\" and \"{}\" look alike ({:?})", a.label, b.label, a.look));
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn segments_meet_boxes() {
        let r = Rect::new(0.0, 0.0, 10.0, 10.0);
        assert!(r.meets_segment((-5.0, 5.0), (15.0, 5.0)));
        assert!(r.meets_segment((5.0, 5.0), (50.0, 50.0)));
        assert!(!r.meets_segment((-5.0, 20.0), (20.0, 11.0)));
        assert!(!r.meets_segment((11.0, -1.0), (11.0, 20.0)));
        assert!(r.overlaps(&Rect::new(9.0, 9.0, 5.0, 5.0), 0.5));
        assert!(!r.overlaps(&Rect::new(10.0, 0.0, 5.0, 5.0), 0.5));
    }
}
