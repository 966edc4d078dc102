//! The plot specification of a figure: which table columns to draw and how, the extra geometry
//! a paper draws beside its data (links, plates, a torso outline), marked values and panels.
//!
//! The specification says *what* each series is (its role by colour, dash and marker); the
//! xtask's renderer decides *where* things go (legend placement, ticks, wrapping) and records
//! the layout so that a test can check it. Labels may use Greek letters directly and `_x`,
//! `_{xy}`, `^x`, `^{xy}` for sub- and superscripts (`δ_R`, `φ_{R0}`, `m^3`).

use serde::Serialize;

use super::Value;

/// How a series is drawn.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SeriesStyle {
    /// Points joined by lines, in row order (with a marker at each point if the series has one).
    Line,
    /// Unjoined points (the series' marker, a circle if it has none).
    Points,
    /// A staircase through the points sorted by x, each step vertical first: the attained
    /// boundary of a front whose x objective is maximised.
    StepsYFirst,
    /// A staircase through the points sorted by x, each step horizontal first: the attained
    /// boundary of a front whose x objective is minimised.
    StepsXFirst,
}

/// A point marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Marker {
    /// A small dot, for dense scatters.
    Dot,
    /// An open circle.
    Circle,
    /// A filled square.
    Square,
    /// A filled diamond (refined designs).
    Diamond,
    /// A filled triangle, apex up.
    TriangleUp,
    /// A filled triangle, apex down.
    TriangleDown,
    /// A five-pointed star (the paper's design).
    Star,
    /// A diagonal cross.
    Cross,
    /// An upright cross.
    Plus,
}

/// A line's dash pattern.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Dash {
    /// Unbroken.
    #[default]
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Dash and dot.
    DashDot,
}

/// One plotted series: two columns of the figure's table, optionally only the rows whose
/// `filter` column equals a value (for a table holding several curves in long form).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    /// Legend label (series with equal labels share one legend entry and one style).
    pub label: String,
    /// Column index of x.
    pub x: usize,
    /// Column index of y.
    pub y: usize,
    /// Line, points or staircase.
    pub style: SeriesStyle,
    /// Keep only rows where column `.0` equals the value `.1`.
    pub filter: Option<(usize, Value)>,
    /// The marker at each point (required look of [`SeriesStyle::Points`]; optional on lines).
    pub marker: Option<Marker>,
    /// The dash pattern of a line.
    pub dash: Dash,
    /// Palette index; `None` = the order in which the label first appears among the series.
    pub color: Option<usize>,
    /// The panel it is drawn in (index into [`Plot::panels`]; 0 when there are none).
    pub panel: usize,
}

impl Series {
    fn new(label: &str, x: usize, y: usize, style: SeriesStyle, marker: Option<Marker>) -> Self {
        Self {
            label: label.into(),
            x,
            y,
            style,
            filter: None,
            marker,
            dash: Dash::Solid,
            color: None,
            panel: 0,
        }
    }

    /// A solid line of columns `x`, `y`.
    pub fn line(label: &str, x: usize, y: usize) -> Self {
        Self::new(label, x, y, SeriesStyle::Line, None)
    }

    /// Unjoined points of columns `x`, `y` with `marker`.
    pub fn points(label: &str, x: usize, y: usize, marker: Marker) -> Self {
        Self::new(label, x, y, SeriesStyle::Points, Some(marker))
    }

    /// A staircase of columns `x`, `y` (see [`SeriesStyle::StepsYFirst`]).
    pub fn steps(label: &str, x: usize, y: usize, style: SeriesStyle) -> Self {
        Self::new(label, x, y, style, None)
    }

    /// Only the rows whose column `column` equals `value`.
    pub fn only(mut self, column: usize, value: impl Into<Value>) -> Self {
        self.filter = Some((column, value.into()));
        self
    }

    /// With a marker at each point.
    pub fn marked(mut self, marker: Marker) -> Self {
        self.marker = Some(marker);
        self
    }

    /// With a dash pattern.
    pub fn dashed(mut self, dash: Dash) -> Self {
        self.dash = dash;
        self
    }

    /// With palette colour `k`.
    pub fn colored(mut self, k: usize) -> Self {
        self.color = Some(k);
        self
    }

    /// In panel `p`.
    pub fn in_panel(mut self, p: usize) -> Self {
        self.panel = p;
        self
    }
}

/// A marked value on one axis: a thin line across the panel with a short label (the design's
/// φ_R0 on a sweep of φ_R0).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Guide {
    /// The x value of a vertical line (`true`) or the y value of a horizontal one (`false`).
    pub vertical: bool,
    /// The value.
    pub value: f64,
    /// Its label.
    pub label: String,
}

impl Guide {
    /// A vertical line at `x`.
    pub fn at_x(x: f64, label: &str) -> Self {
        Self { vertical: true, value: x, label: label.into() }
    }
}

/// Geometry drawn beside the table's series, in data coordinates: a polyline or polygon (the
/// links of an assembly, a plate seen edge-on, a torso outline) with its own style.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Shape {
    /// Legend label; shapes with equal labels share one legend entry, an empty label none.
    pub label: String,
    /// The vertices.
    pub points: Vec<(f64, f64)>,
    /// Joined back to the first vertex and lightly filled.
    pub closed: bool,
    /// Palette index (see [`Series::color`]); `None` = grey.
    pub color: Option<usize>,
    /// Dash pattern.
    pub dash: Dash,
    /// Line width in pixels.
    pub width: f64,
    /// A marker at each vertex, if any.
    pub marker: Option<Marker>,
    /// The panel it is drawn in.
    pub panel: usize,
}

impl Shape {
    /// An open polyline, grey, 1.5 px.
    pub fn polyline(label: &str, points: Vec<(f64, f64)>) -> Self {
        Self {
            label: label.into(),
            points,
            closed: false,
            color: None,
            dash: Dash::Solid,
            width: 1.5,
            marker: None,
            panel: 0,
        }
    }

    /// A closed, lightly filled polygon, grey, 1.5 px.
    pub fn polygon(label: &str, points: Vec<(f64, f64)>) -> Self {
        Self { closed: true, ..Self::polyline(label, points) }
    }
}

/// One panel of a plot of small multiples, with its own axes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Panel {
    /// The panel's title.
    pub title: String,
    /// Its x-axis label with unit.
    pub x_label: String,
    /// Its y-axis label with unit.
    pub y_label: String,
}

/// A 2-D plot of some of a table's columns, or small multiples of them.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Plot {
    /// Plot title.
    pub title: String,
    /// x-axis label with unit (of every panel, unless [`Plot::panels`] says otherwise).
    pub x_label: String,
    /// y-axis label with unit.
    pub y_label: String,
    /// The series.
    pub series: Vec<Series>,
    /// Equal scale on both axes (plan views, assemblies: both axes lengths).
    pub equal_axes: bool,
    /// Logarithmic x axis (a quantity spanning decades).
    pub x_log: bool,
    /// Logarithmic y axis.
    pub y_log: bool,
    /// Marked values (the design's value on a design sweep).
    pub guides: Vec<Guide>,
    /// Extra geometry.
    pub shapes: Vec<Shape>,
    /// Small multiples: one panel each; empty = a single panel with the plot's labels.
    pub panels: Vec<Panel>,
}

impl Plot {
    /// A single-panel plot with linear axes, no guides and no shapes.
    pub fn new(title: &str, x_label: &str, y_label: &str, series: Vec<Series>) -> Self {
        Self {
            title: title.into(),
            x_label: x_label.into(),
            y_label: y_label.into(),
            series,
            equal_axes: false,
            x_log: false,
            y_log: false,
            guides: Vec::new(),
            shapes: Vec::new(),
            panels: Vec::new(),
        }
    }

    /// With equal scales on both axes.
    pub fn equal(mut self) -> Self {
        self.equal_axes = true;
        self
    }

    /// With a logarithmic x axis.
    pub fn log_x(mut self) -> Self {
        self.x_log = true;
        self
    }
}
