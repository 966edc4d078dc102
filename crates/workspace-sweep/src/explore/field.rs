//! Field paths into a design's serde value: `phi_r0_rad`, `path.centre_m[1]`,
//! `shoulder.base_mm[0][2]`. One generic path serves every mechanism: a parameter is applied by
//! setting the number at its path in the serialised design, which is then deserialised and
//! validated by the mechanism's own check.

use serde_json::Value;

use super::ExploreError;

/// One step of a field path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Step {
    /// A key of a table.
    Key(String),
    /// An index of an array.
    Index(usize),
}

/// A parsed field path.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldPath {
    text: String,
    steps: Vec<Step>,
}

/// Longest field path accepted (characters).
pub const MAX_PATH_LEN: usize = 200;

impl FieldPath {
    /// Parses `a.b[2].c`: keys of letters, digits and `_`, indices in brackets.
    ///
    /// ```
    /// use workspace_sweep::explore::field::{FieldPath, Step};
    /// let p = FieldPath::parse("shoulder.base_mm[0][2]").unwrap();
    /// assert_eq!(p.steps()[2], Step::Index(0));
    /// assert!(FieldPath::parse("a..b").is_err() && FieldPath::parse("a[x]").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Self, ExploreError> {
        let bad = |why: &str| ExploreError::FieldPath { path: shorten(text), reason: why.to_string() };
        if text.is_empty() || text.len() > MAX_PATH_LEN {
            return Err(bad("must have 1 to 200 characters"));
        }
        let mut steps = Vec::new();
        for part in text.split('.') {
            let (key, mut rest) = part.split_at(part.find('[').unwrap_or(part.len()));
            if key.is_empty() || !key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
                return Err(bad("each key must be letters, digits or '_' (a..b, a.[0] are not paths)"));
            }
            steps.push(Step::Key(key.to_string()));
            while !rest.is_empty() {
                let close = rest.find(']').ok_or_else(|| bad("unclosed '['"))?;
                let index: usize =
                    rest[1..close].parse().map_err(|_| bad("an index must be a non-negative integer"))?;
                steps.push(Step::Index(index));
                rest = &rest[close + 1..];
                if !rest.is_empty() && !rest.starts_with('[') {
                    return Err(bad("text after ']' must be another '[index]' or '.'"));
                }
            }
        }
        Ok(Self { text: text.to_string(), steps })
    }

    /// The steps.
    pub fn steps(&self) -> &[Step] {
        &self.steps
    }

    /// The path as written.
    pub fn as_str(&self) -> &str {
        &self.text
    }

    /// The value at the path, if the path exists.
    pub fn get<'a>(&self, v: &'a Value) -> Option<&'a Value> {
        self.steps.iter().try_fold(v, |v, s| match s {
            Step::Key(k) => v.as_object()?.get(k),
            Step::Index(i) => v.as_array()?.get(*i),
        })
    }

    /// Sets the number at the path; the path must exist and hold a number.
    pub fn set_number(&self, v: &mut Value, x: f64) -> Result<(), ExploreError> {
        let mut cur = v;
        for s in &self.steps {
            cur = match s {
                Step::Key(k) => cur.as_object_mut().and_then(|o| o.get_mut(k)),
                Step::Index(i) => cur.as_array_mut().and_then(|a| a.get_mut(*i)),
            }
            .ok_or_else(|| self.missing())?;
        }
        if !cur.is_number() {
            return Err(ExploreError::FieldPath {
                path: self.text.clone(),
                reason: "is not a number".into(),
            });
        }
        *cur = serde_json::Number::from_f64(x)
            .map(Value::Number)
            .ok_or(ExploreError::NonFinite { what: format!("value of {}", self.text), value: x })?;
        Ok(())
    }

    fn missing(&self) -> ExploreError {
        ExploreError::FieldPath {
            path: self.text.clone(),
            reason: "is not a field of the design (see the design type's fields)".into(),
        }
    }
}

fn shorten(s: &str) -> String {
    s.chars().take(60).collect()
}

/// Merges `overrides` into `base`: every key of `overrides` must exist in `base` (unknown fields
/// are errors, naming the path), arrays must keep their length, and numbers stay numbers.
pub fn merge_overrides(base: &mut Value, overrides: &Value, at: &str) -> Result<(), ExploreError> {
    let unknown = |path: String, reason: &str| ExploreError::FieldPath { path, reason: reason.into() };
    match (base, overrides) {
        (Value::Object(b), Value::Object(o)) => {
            for (k, ov) in o {
                let path = if at.is_empty() { k.clone() } else { format!("{at}.{k}") };
                let bv = b.get_mut(k).ok_or_else(|| unknown(path.clone(), "is not a field of the design"))?;
                merge_overrides(bv, ov, &path)?;
            }
            Ok(())
        }
        (Value::Array(b), Value::Array(o)) if b.len() == o.len() => {
            for (i, (bv, ov)) in b.iter_mut().zip(o).enumerate() {
                merge_overrides(bv, ov, &format!("{at}[{i}]"))?;
            }
            Ok(())
        }
        (Value::Array(_), _) => Err(unknown(at.to_string(), "must be an array of the design's length")),
        (Value::Object(_), _) => Err(unknown(at.to_string(), "must be a table")),
        (b, o) if b.is_number() == o.is_number() && b.is_boolean() == o.is_boolean() => {
            *b = o.clone();
            Ok(())
        }
        _ => Err(unknown(at.to_string(), "has the wrong type (a number, a boolean or a name)")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn paths_get_and_set() {
        let mut v = json!({"a": {"b": [[1.0, 2.0], [3.0, 4.0]]}, "c": 5.0, "s": "x"});
        let p = FieldPath::parse("a.b[1][0]").unwrap();
        assert_eq!(p.get(&v), Some(&json!(3.0)));
        p.set_number(&mut v, 7.5).unwrap();
        assert_eq!(v["a"]["b"][1][0], json!(7.5));
        assert!(FieldPath::parse("a.b[2][0]").unwrap().set_number(&mut v, 1.0).is_err());
        assert!(FieldPath::parse("s").unwrap().set_number(&mut v, 1.0).is_err());
        assert!(FieldPath::parse("c").unwrap().set_number(&mut v, f64::NAN).is_err());
        for bad in ["", "a.", ".a", "a[", "a[1]x", "a[-1]", "a b"] {
            assert!(FieldPath::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn overrides_must_name_existing_fields() {
        let mut v = json!({"a": {"b": [1.0, 2.0]}, "c": 5.0, "f": true});
        merge_overrides(&mut v, &json!({"a": {"b": [3.0, 4.0]}, "f": false}), "").unwrap();
        assert_eq!(v, json!({"a": {"b": [3.0, 4.0]}, "c": 5.0, "f": false}));
        let e = merge_overrides(&mut v, &json!({"a": {"x": 1.0}}), "").unwrap_err().to_string();
        assert!(e.contains("a.x"), "{e}");
        assert!(merge_overrides(&mut v, &json!({"a": {"b": [1.0]}}), "").is_err());
        assert!(merge_overrides(&mut v, &json!({"c": "five"}), "").is_err());
    }
}
