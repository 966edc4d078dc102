//! An SVG canvas that records what it draws into a [`Layout`]: text boxes, marks, legends.

use std::fmt::Write as _;

use workspace_sweep::figure::{Dash, Marker};

use super::layout::{Layout, Mark, MarkShape, Rect, TextBox};
use super::text;

/// Colour-blind-safe palette (Okabe and Ito), then black and grey.
pub const PALETTE: [&str; 8] =
    ["#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000", "#999999"];

/// The colour of geometry without a palette colour.
pub const GREY: &str = "#777777";

/// Text anchoring.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Anchor {
    Start,
    Middle,
    End,
}

/// The drawing: SVG text and the layout record.
pub struct Canvas {
    svg: String,
    pub layout: Layout,
    clip: Option<usize>,
}

fn dasharray(d: Dash) -> &'static str {
    match d {
        Dash::Solid => "",
        Dash::Dashed => " stroke-dasharray=\"7 4\"",
        Dash::Dotted => " stroke-dasharray=\"1.5 3\" stroke-linecap=\"round\"",
        Dash::DashDot => " stroke-dasharray=\"8 3 2 3\"",
    }
}

/// Half the drawn size of a marker (px).
pub fn marker_radius(m: Marker) -> f64 {
    match m {
        Marker::Dot => 1.6,
        Marker::Star => 7.0,
        Marker::Diamond => 5.0,
        _ => 3.8,
    }
}

impl Canvas {
    pub fn new(width: f64, height: f64) -> Self {
        let mut svg = String::new();
        let _ = write!(
            svg,
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        );
        Self { svg, layout: Layout { width, height, ..Layout::default() }, clip: None }
    }

    pub fn finish(mut self) -> (String, Layout) {
        self.svg.push_str("</svg>\n");
        (self.svg, self.layout)
    }

    /// Starts clipping to `r` (the data area of a panel) until [`Canvas::unclip`].
    pub fn clip_to(&mut self, r: Rect) {
        let id = self.clip.map_or(0, |k| k + 1);
        let _ = writeln!(
            self.svg,
            "<clipPath id=\"c{id}\"><rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\"/></clipPath><g clip-path=\"url(#c{id})\">",
            r.x - 8.0,
            r.y - 8.0,
            r.w + 16.0,
            r.h + 16.0
        );
        self.clip = Some(id);
    }

    pub fn unclip(&mut self) {
        self.svg.push_str("</g>\n");
    }

    /// A text at (x, y) (baseline), recorded with its estimated box.
    pub fn text(&mut self, x: f64, y: f64, size: f64, anchor: Anchor, label: &str, extra: &str) -> Rect {
        let bold = if extra.contains("bold") { 1.1 } else { 1.0 };
        let w = text::width(label, size) * bold;
        let left = match anchor {
            Anchor::Start => x,
            Anchor::Middle => x - w / 2.0,
            Anchor::End => x - w,
        };
        let a = match anchor {
            Anchor::Start => "start",
            Anchor::Middle => "middle",
            Anchor::End => "end",
        };
        let scripts = text::runs(label).iter().any(|r| r.shift != 0);
        let rect = Rect::new(left, y - 0.95 * size, w, 1.22 * size + if scripts { 0.2 * size } else { 0.0 });
        let _ = writeln!(
            self.svg,
            "<text x=\"{x:.1}\" y=\"{y:.1}\" xml:space=\"preserve\" font-family=\"{}\" font-size=\"{size:.1}\" text-anchor=\"{a}\"{extra}>{}</text>",
            text::FONT,
            text::svg_content(label, size)
        );
        self.layout.texts.push(TextBox { text: label.to_string(), rect });
        rect
    }

    /// A text turned by -90° about (x, y), centred there (an axis label on the left).
    pub fn text_vertical(&mut self, x: f64, y: f64, size: f64, label: &str) -> Rect {
        let w = text::width(label, size);
        let rect = Rect::new(x - 0.95 * size, y - w / 2.0, 1.25 * size, w);
        let _ = writeln!(
            self.svg,
            "<text x=\"{x:.1}\" y=\"{y:.1}\" xml:space=\"preserve\" font-family=\"{}\" font-size=\"{size:.1}\" text-anchor=\"middle\" transform=\"rotate(-90 {x:.1} {y:.1})\">{}</text>",
            text::FONT,
            text::svg_content(label, size)
        );
        self.layout.texts.push(TextBox { text: label.to_string(), rect });
        rect
    }

    /// A rectangle outline and fill, not recorded.
    pub fn rect(&mut self, r: Rect, fill: &str, stroke: &str) {
        let _ = writeln!(
            self.svg,
            "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{fill}\" stroke=\"{stroke}\" stroke-width=\"1\"/>",
            r.x, r.y, r.w, r.h
        );
    }

    /// A polyline; recorded as marks of `owner` when given.
    #[allow(clippy::too_many_arguments)]
    pub fn polyline(
        &mut self,
        pts: &[(f64, f64)],
        color: &str,
        width: f64,
        dash: Dash,
        fill: Option<&str>,
        owner: Option<&str>,
    ) {
        if pts.len() < 2 {
            return;
        }
        let mut d = String::new();
        for (k, (x, y)) in pts.iter().enumerate() {
            let _ = write!(d, "{}{x:.1} {y:.1}", if k == 0 { "M" } else { " L" });
        }
        let fill_attr = match fill {
            Some(f) => {
                d.push_str(" Z");
                format!("fill=\"{f}\" fill-opacity=\"0.12\"")
            }
            None => "fill=\"none\"".into(),
        };
        let _ = writeln!(
            self.svg,
            "<path d=\"{d}\" {fill_attr} stroke=\"{color}\" stroke-width=\"{width:.1}\" stroke-linejoin=\"round\"{}/>",
            dasharray(dash)
        );
        if let Some(owner) = owner {
            let closing = fill.map(|_| (pts[pts.len() - 1], pts[0]));
            for (p, q) in pts.windows(2).map(|w| (w[0], w[1])).chain(closing) {
                self.layout.marks.push(Mark { owner: owner.to_string(), shape: MarkShape::Segment(p, q) });
            }
        }
    }

    /// A marker centred at (x, y), recorded as a mark of `owner` when given.
    pub fn marker(&mut self, (x, y): (f64, f64), m: Marker, color: &str, owner: Option<&str>) {
        let r = marker_radius(m);
        let poly = |pts: Vec<(f64, f64)>| {
            pts.iter().map(|(a, b)| format!("{:.1},{:.1}", x + a, y + b)).collect::<Vec<_>>().join(" ")
        };
        let s = match m {
            Marker::Dot => format!("<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{r}\" fill=\"{color}\"/>"),
            Marker::Circle => format!(
                "<circle cx=\"{x:.1}\" cy=\"{y:.1}\" r=\"{r}\" fill=\"white\" stroke=\"{color}\" stroke-width=\"1.5\"/>"
            ),
            Marker::Square => format!(
                "<rect x=\"{:.1}\" y=\"{:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"{color}\"/>",
                x - r * 0.85,
                y - r * 0.85,
                r * 1.7,
                r * 1.7
            ),
            Marker::Diamond => format!(
                "<polygon points=\"{}\" fill=\"{color}\" stroke=\"white\" stroke-width=\"0.8\"/>",
                poly(vec![(0.0, -r), (r * 0.75, 0.0), (0.0, r), (-r * 0.75, 0.0)])
            ),
            Marker::TriangleUp | Marker::TriangleDown => {
                let s = if m == Marker::TriangleUp { 1.0 } else { -1.0 };
                format!(
                    "<polygon points=\"{}\" fill=\"{color}\"/>",
                    poly(vec![(0.0, -r * s), (r * 0.9, r * 0.7 * s), (-r * 0.9, r * 0.7 * s)])
                )
            }
            Marker::Star => {
                let pts = (0..10)
                    .map(|k| {
                        let a = std::f64::consts::PI * (k as f64 / 5.0 - 0.5);
                        let rr = if k % 2 == 0 { r } else { r * 0.45 };
                        (rr * a.cos(), rr * a.sin())
                    })
                    .collect();
                format!(
                    "<polygon points=\"{}\" fill=\"{color}\" stroke=\"black\" stroke-width=\"0.8\"/>",
                    poly(pts)
                )
            }
            Marker::Cross | Marker::Plus => {
                let (a, b) = if m == Marker::Cross { (r * 0.8, r * 0.8) } else { (r, 0.0) };
                format!(
                    "<path d=\"M{:.1} {:.1} L{:.1} {:.1} M{:.1} {:.1} L{:.1} {:.1}\" stroke=\"{color}\" stroke-width=\"1.6\"/>",
                    x - a,
                    y - b,
                    x + a,
                    y + b,
                    x - b,
                    y + a,
                    x + b,
                    y - a
                )
            }
        };
        self.svg.push_str(&s);
        self.svg.push('\n');
        if let Some(owner) = owner {
            let rect = Rect::new(x - r, y - r, 2.0 * r, 2.0 * r);
            self.layout.marks.push(Mark { owner: owner.to_string(), shape: MarkShape::Point(rect) });
        }
    }

    /// A thin line, not recorded (grid, axes, ticks).
    pub fn rule(&mut self, p: (f64, f64), q: (f64, f64), color: &str, width: f64) {
        let _ = writeln!(
            self.svg,
            "<path d=\"M{:.1} {:.1} L{:.1} {:.1}\" stroke=\"{color}\" stroke-width=\"{width}\"/>",
            p.0, p.1, q.0, q.1
        );
    }
}
