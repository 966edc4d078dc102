//! The one design-file parser of the workspace: a user's design or design-space file (TOML or
//! JSON by extension, at most 1 MiB, unknown fields rejected by the target types).

use serde::de::DeserializeOwned;

use super::FigureError;

/// A user's design file, as text, with the path it came from (for messages).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct DesignFile {
    /// Where it was read from; its extension (`.toml` or `.json`) picks the format.
    pub path: String,
    /// Its contents.
    pub text: String,
}

/// The largest design file accepted (1 MiB): a design is a few kilobytes of TOML or JSON, and
/// a cap keeps a mistaken path (`/dev/zero`, a data file) from exhausting memory.
pub const MAX_DESIGN_BYTES: usize = 1 << 20;

impl DesignFile {
    /// Parses the file as TOML or JSON (by extension) into a design type.
    ///
    /// A file that does not parse gives [`FigureError::Design`] with the field's path (for
    /// example `field geometry.d0_mm`) and the parser's message, which names the line. A text
    /// longer than [`MAX_DESIGN_BYTES`] is refused before parsing. Unknown fields are refused
    /// by the design types themselves (`#[serde(deny_unknown_fields)]`).
    ///
    /// ```
    /// #[derive(serde::Deserialize, Debug)]
    /// struct D { h: f64 }
    /// let f = workspace_sweep::figure::DesignFile { path: "d.toml".into(), text: "h = \"x\"".into() };
    /// let err = f.parse::<D>().err().unwrap().to_string();
    /// assert!(err.contains("d.toml") && err.contains("line 1") && err.contains("field h"), "{err}");
    /// ```
    pub fn parse<T: DeserializeOwned>(&self) -> Result<T, FigureError> {
        let design_err = |message: String| FigureError::Design {
            path: self.path.clone(),
            message: clip_long_lines(&message),
        };
        if self.text.len() > MAX_DESIGN_BYTES {
            return Err(design_err(format!(
                "{} bytes is more than the {MAX_DESIGN_BYTES} a design file may have",
                self.text.len()
            )));
        }
        let with_field = |path: String, message: String| {
            if path.is_empty() || path == "." { message } else { format!("field {path}: {message}") }
        };
        let lower = self.path.to_ascii_lowercase();
        if lower.ends_with(".json") {
            let mut de = serde_json::Deserializer::from_str(&self.text);
            let value: T = serde_path_to_error::deserialize(&mut de)
                .map_err(|e| design_err(with_field(e.path().to_string(), e.inner().to_string())))?;
            de.end().map_err(|e| design_err(e.to_string()))?;
            Ok(value)
        } else if lower.ends_with(".toml") {
            let table: toml::Table = toml::from_str(&self.text).map_err(|e| design_err(e.to_string()))?;
            if let Some((field, x)) = non_finite_toml("", &toml::Value::Table(table)) {
                return Err(design_err(format!("field {field}: {x} is not a finite number")));
            }
            let de = toml::Deserializer::parse(&self.text).map_err(|e| design_err(e.to_string()))?;
            serde_path_to_error::deserialize(de)
                .map_err(|e| design_err(with_field(e.path().to_string(), e.inner().to_string())))
        } else {
            Err(design_err("the file name must end in .toml or .json".into()))
        }
    }
}

/// Longest line of a parser's message kept whole: the TOML parser quotes the offending source
/// line, and a one-line file of up to a mebibyte would otherwise be echoed in full.
const MAX_MESSAGE_LINE: usize = 160;

/// `message` with every line longer than [`MAX_MESSAGE_LINE`] characters cut to its start and
/// its length (the header line still names the line and column of the error).
fn clip_long_lines(message: &str) -> String {
    let clip = |line: &str| {
        let n = line.chars().count();
        if n <= MAX_MESSAGE_LINE {
            line.to_string()
        } else {
            let head: String = line.chars().take(MAX_MESSAGE_LINE / 2).collect();
            format!("{head}... ({n} characters)")
        }
    };
    message.lines().map(clip).collect::<Vec<_>>().join("\n")
}

/// The first NaN or infinite float of a TOML value (TOML has `nan` and `inf` literals; JSON has
/// none), with its field path.
fn non_finite_toml(path: &str, v: &toml::Value) -> Option<(String, f64)> {
    match v {
        toml::Value::Float(x) if !x.is_finite() => Some((path.to_string(), *x)),
        toml::Value::Table(t) => t.iter().find_map(|(k, v)| {
            non_finite_toml(&if path.is_empty() { k.clone() } else { format!("{path}.{k}") }, v)
        }),
        toml::Value::Array(a) => {
            a.iter().enumerate().find_map(|(i, v)| non_finite_toml(&format!("{path}[{i}]"), v))
        }
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn design_files_parse_by_extension() {
        #[derive(serde::Deserialize, Debug, PartialEq)]
        struct D {
            h: f64,
        }
        let ok = DesignFile { path: "a.json".into(), text: "{\"h\": 0.5}".into() };
        assert_eq!(ok.parse::<D>().unwrap(), D { h: 0.5 });
        let bad = DesignFile { path: "a.json".into(), text: "{\"h\": true}".into() };
        let msg = bad.parse::<D>().unwrap_err().to_string();
        assert!(msg.contains("line 1"), "{msg}");
        let other = DesignFile { path: "a.yaml".into(), text: String::new() };
        assert!(other.parse::<D>().is_err());
    }

    /// A syntax error deep in a long one-line file is reported in a few hundred bytes, with its
    /// line and column, not by echoing the whole line.
    #[test]
    fn errors_in_long_lines_are_clipped() {
        #[derive(serde::Deserialize, Debug)]
        #[allow(dead_code)]
        struct D {
            h: Vec<f64>,
        }
        let text = format!("h = [{}, x]", vec!["1.0"; 50_000].join(", "));
        let msg = DesignFile { path: "a.toml".into(), text }.parse::<D>().unwrap_err().to_string();
        assert!(msg.len() < 1000 && msg.contains("line 1") && msg.contains("column"), "{msg}");
        assert!(msg.contains("characters)"), "{msg}");
        // Short messages are kept whole.
        assert_eq!(clip_long_lines("a\nb"), "a\nb");
    }
}
