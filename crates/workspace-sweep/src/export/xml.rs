//! A small XML element builder for MJCF: attributes in insertion order, text escaped, numbers in
//! their shortest round-trip form (so a model reproduces the kinematics to the last bit).

use std::fmt::Write as _;

/// What [`num`] writes for a non-finite number (MuJoCo rejects it; [`super::Export::checked`]
/// refuses it first).
pub const NON_FINITE: &str = "nan";

/// A number as MJCF reads it: the shorter of Rust's shortest round-trip decimal and its
/// shortest round-trip scientific form (`1e-20`, not twenty zeros), `-0` as `0`.
///
/// Only called on finite numbers (the model builders check their input first); a non-finite
/// number is written as `nan`, which MuJoCo rejects at load time rather than silently.
///
/// ```
/// use workspace_sweep::export::xml::num;
/// assert_eq!(num(0.25), "0.25");
/// assert_eq!(num(-0.0), "0");
/// assert_eq!(num(1e-20), "1e-20");
/// assert_eq!(num(0.1 + 0.2), "0.30000000000000004");
/// assert_eq!(num(3.0e8), "3e8");
/// ```
pub fn num(x: f64) -> String {
    if !x.is_finite() {
        return NON_FINITE.into();
    }
    if x == 0.0 {
        return "0".into();
    }
    let plain = format!("{x}");
    let sci = format!("{x:e}");
    if sci.len() < plain.len() { sci } else { plain }
}

/// Whether an XML text holds a [`NON_FINITE`] token (an attribute value or a word of one).
pub fn holds_non_finite(text: &str) -> bool {
    text.split(|c: char| c == '"' || c.is_whitespace()).any(|t| t == NON_FINITE)
}

/// Every numeric token of an XML text (attribute values split at spaces; [`NON_FINITE`] reads
/// as NaN), for checks that a written model is finite.
pub fn numbers(text: &str) -> Vec<f64> {
    text.split(|c: char| c == '"' || c.is_whitespace()).filter_map(|t| t.parse().ok()).collect()
}

/// Several numbers separated by spaces.
pub fn nums(xs: &[f64]) -> String {
    xs.iter().map(|&x| num(x)).collect::<Vec<_>>().join(" ")
}

/// `text` escaped for an attribute value or element text.
///
/// ```
/// assert_eq!(workspace_sweep::export::xml::escape("a<b & \"c\" 'd'>"), "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;");
/// ```
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Control characters other than tab and newline are not allowed in XML 1.0.
            c if (c as u32) < 0x20 && c != '\t' && c != '\n' => out.push(' '),
            c => out.push(c),
        }
    }
    out
}

/// One XML element: a name, attributes in order, child elements and an optional comment
/// written just before it; written on lines of its own, indented by depth, or (marked
/// [`Element::inline`]) on one line with all its descendants.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Element {
    name: String,
    attrs: Vec<(String, String)>,
    children: Vec<Element>,
    comment: Option<String>,
    inline: bool,
}

impl Element {
    /// An element `<name/>`.
    pub fn new(name: &str) -> Self {
        Self { name: name.into(), ..Self::default() }
    }

    /// Adds an attribute (its value escaped on output).
    #[must_use]
    pub fn attr(mut self, key: &str, value: impl Into<String>) -> Self {
        self.attrs.push((key.into(), value.into()));
        self
    }

    /// Adds a numeric attribute.
    #[must_use]
    pub fn num(self, key: &str, value: f64) -> Self {
        self.attr(key, num(value))
    }

    /// Adds an attribute of several numbers.
    #[must_use]
    pub fn nums(self, key: &str, values: &[f64]) -> Self {
        self.attr(key, nums(values))
    }

    /// Adds a child element.
    #[must_use]
    pub fn child(mut self, child: Element) -> Self {
        self.children.push(child);
        self
    }

    /// Adds child elements.
    #[must_use]
    pub fn children(mut self, children: impl IntoIterator<Item = Element>) -> Self {
        self.children.extend(children);
        self
    }

    /// Adds a child in place.
    pub fn push(&mut self, child: Element) {
        self.children.push(child);
    }

    /// A comment written on the line before the element (`--` is replaced, as XML requires).
    #[must_use]
    pub fn comment(mut self, text: &str) -> Self {
        self.comment = Some(text.replace("--", "- -"));
        self
    }

    /// Writes this element and its descendants on one line (`<a><b/><c/></a>`), as URDF's
    /// short elements (`<visual>`, `<material>`) are usually written.
    #[must_use]
    pub fn inline(mut self) -> Self {
        self.inline = true;
        self
    }

    /// The element's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The value of attribute `key`, if set.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.attrs.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// The child elements.
    pub fn child_elements(&self) -> &[Element] {
        &self.children
    }

    /// This element and all its descendants, depth first.
    pub fn descendants(&self) -> Vec<&Element> {
        let mut out = vec![self];
        for c in &self.children {
            out.extend(c.descendants());
        }
        out
    }

    fn write(&self, out: &mut String, depth: usize) {
        let pad = "  ".repeat(depth);
        if let Some(c) = &self.comment {
            let _ = writeln!(out, "{pad}<!-- {} -->", escape_comment(c));
        }
        if self.inline {
            out.push_str(&pad);
            self.write_inline(out);
            out.push('\n');
            return;
        }
        self.open_tag(out, &pad);
        if self.children.is_empty() {
            out.push_str("/>\n");
        } else {
            out.push_str(">\n");
            for c in &self.children {
                c.write(out, depth + 1);
            }
            let _ = writeln!(out, "{pad}</{}>", self.name);
        }
    }

    fn open_tag(&self, out: &mut String, pad: &str) {
        let _ = write!(out, "{pad}<{}", self.name);
        for (k, v) in &self.attrs {
            let _ = write!(out, " {k}=\"{}\"", escape(v));
        }
    }

    fn write_inline(&self, out: &mut String) {
        if let Some(c) = &self.comment {
            let _ = write!(out, "<!-- {} -->", escape_comment(c));
        }
        self.open_tag(out, "");
        if self.children.is_empty() {
            out.push_str("/>");
        } else {
            out.push('>');
            for c in &self.children {
                c.write_inline(out);
            }
            let _ = write!(out, "</{}>", self.name);
        }
    }

    /// The document: an XML declaration (`<?xml version="1.0" encoding="UTF-8"?>`) and this
    /// element, indented by two spaces.
    pub fn to_document(&self) -> String {
        self.to_document_with("<?xml version=\"1.0\" encoding=\"UTF-8\"?>")
    }

    /// The document with another `declaration` line (URDF files often write
    /// `<?xml version="1.0"?>`).
    pub fn to_document_with(&self, declaration: &str) -> String {
        let mut out = String::from(declaration);
        out.push('\n');
        self.write(&mut out, 0);
        out
    }
}

fn escape_comment(text: &str) -> String {
    text.chars().map(|c| if (c as u32) < 0x20 && c != '\t' { ' ' } else { c }).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_round_trip_exactly() {
        for x in [0.1, 1.0 / 3.0, -2.5e-17, 123456789.125, f64::MIN_POSITIVE, 1e300, -7.0] {
            assert_eq!(num(x).parse::<f64>().unwrap(), x, "{x}");
            assert!(num(x).len() <= 24, "{}", num(x));
        }
        assert_eq!(num(f64::NAN), "nan");
    }

    #[test]
    fn document_is_nested_and_escaped() {
        let doc = Element::new("mujoco")
            .attr("model", "a&b")
            .child(
                Element::new("worldbody")
                    .comment("x -- y")
                    .child(Element::new("geom").nums("size", &[0.5, 2.0])),
            )
            .to_document();
        assert_eq!(
            doc,
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<mujoco model=\"a&amp;b\">\n  <!-- x - - y -->\n  \
             <worldbody>\n    <geom size=\"0.5 2\"/>\n  </worldbody>\n</mujoco>\n"
        );
    }

    #[test]
    fn inline_elements_take_one_line_with_their_descendants() {
        let shape = Element::new("geometry").child(Element::new("sphere").attr("radius", "1"));
        let doc = Element::new("robot")
            .child(
                Element::new("visual")
                    .child(Element::new("origin").attr("xyz", "0 0 0"))
                    .child(shape)
                    .inline(),
            )
            .child(Element::new("link").attr("name", "a"))
            .to_document_with("<?xml version=\"1.0\"?>");
        assert_eq!(
            doc,
            "<?xml version=\"1.0\"?>\n<robot>\n  <visual><origin xyz=\"0 0 0\"/><geometry><sphere radius=\"1\"/></geometry></visual>\n  \
             <link name=\"a\"/>\n</robot>\n"
        );
    }
}
