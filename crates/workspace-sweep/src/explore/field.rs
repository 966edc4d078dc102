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

/// One number of a design that a space file can name: its path, its unit (read off the key's
/// suffix, the naming convention of every design type), its value in the base design, and the
/// interval around that value the design's validation accepts with every other field held.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldInfo {
    /// The field path (`shoulder.base_mm[0][2]`).
    pub path: String,
    /// The unit by the key's suffix ([`unit_of`]).
    pub unit: &'static str,
    /// The value in the base design.
    pub value: f64,
    /// Whether the design stores an integer here (a count): a space varies real numbers, so an
    /// integer field can be overridden in `[design]` but not varied.
    pub integer: bool,
    /// The valid interval around `value`, the other fields held ([`valid_interval`]); `None`
    /// for an integer field.
    pub valid: Option<(f64, f64)>,
}

/// The unit a design key's suffix states: `_mm` mm, `_m` m, `_deg` deg, `_rad` rad, `_s` s,
/// `_kg` kg, `_n` N, `_over_h` h (a length divided by the shoulder size h); the key `h` itself
/// (that size) is a `length` in the design's own unit; no suffix: `1` (a ratio, a direction's
/// component or a count).
///
/// ```
/// use workspace_sweep::explore::field::unit_of;
/// assert_eq!(unit_of("shoulder.base_mm[0][2]"), "mm");
/// assert_eq!(unit_of("r_b_over_h"), "h");
/// assert_eq!(unit_of("path.up[1]"), "1");
/// ```
pub fn unit_of(path: &str) -> &'static str {
    let key = path.rsplit('.').next().unwrap_or(path);
    let key = key.split('[').next().unwrap_or(key);
    if key == "h" {
        return "length";
    }
    const SUFFIXES: [(&str, &str); 8] = [
        ("_over_h", "h"),
        ("_mm", "mm"),
        ("_deg", "deg"),
        ("_rad", "rad"),
        ("_kg", "kg"),
        ("_m", "m"),
        ("_s", "s"),
        ("_n", "N"),
    ];
    SUFFIXES.iter().find(|(s, _)| key.ends_with(s)).map_or("1", |(_, u)| u)
}

/// Every number of a design value, with its field path, in the order of the serialised design
/// (booleans, names and absent options are not numbers and are left out).
pub fn numeric_fields(design: &Value) -> Vec<(String, &serde_json::Number)> {
    fn walk<'a>(v: &'a Value, at: String, out: &mut Vec<(String, &'a serde_json::Number)>) {
        match v {
            Value::Number(n) => out.push((at, n)),
            Value::Object(o) => {
                for (k, x) in o {
                    walk(x, if at.is_empty() { k.clone() } else { format!("{at}.{k}") }, out);
                }
            }
            Value::Array(a) => {
                for (i, x) in a.iter().enumerate() {
                    walk(x, format!("{at}[{i}]"), out);
                }
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    walk(design, String::new(), &mut out);
    out
}

/// The interval around `value` (the number at `path` in `base`, which `accepts`) over which
/// `accepts` holds with every other field of `base` unchanged: each end found by widening steps
/// (×4 from 10⁻⁶ of the value's scale) until the design is refused or the step passes 10³⁰⁰,
/// then by bisection to a relative width of 10⁻⁹. An end that is never refused is infinite; an
/// end within 10⁻¹² of the value's scale from zero is 0 (the validation may refuse 0 itself).
/// It reads the validation as it is: where the accepted set has a gap, the interval stops at it.
pub fn valid_interval(
    base: &Value,
    path: &FieldPath,
    value: f64,
    accepts: &dyn Fn(&Value) -> bool,
) -> (f64, f64) {
    let at = |x: f64| {
        let mut v = base.clone();
        path.set_number(&mut v, x).is_ok() && accepts(&v)
    };
    let end = |sign: f64| -> f64 {
        let scale = value.abs().max(1.0);
        let mut good = value;
        let mut step = 1e-6 * scale;
        let bad = loop {
            let x = value + sign * step;
            if !x.is_finite() || step > 1e300 {
                return sign * f64::INFINITY;
            }
            if !at(x) {
                break x;
            }
            good = x;
            step *= 4.0;
        };
        let (mut good, mut bad) = (good, bad);
        for _ in 0..200 {
            if (bad - good).abs() <= 1e-9 * good.abs().max(bad.abs()).max(1e-300) {
                break;
            }
            let mid = 0.5 * (good + bad);
            if at(mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        // An end that closes in on zero (a "positive" check) is zero itself, not the last
        // bisection step; otherwise the shortest decimal between the last accepted and the
        // first refused value that is accepted (`1e6`, not `999999.9999995`).
        if good.abs() <= 1e-12 * scale {
            return 0.0;
        }
        let (lo, hi) = (good.min(bad), good.max(bad));
        (0..17)
            .filter_map(|digits| format!("{good:.digits$e}").parse::<f64>().ok())
            .find(|&x| (lo..=hi).contains(&x) && at(x))
            .unwrap_or(good)
    };
    (end(-1.0), end(1.0))
}

/// Every number of `base` as a [`FieldInfo`], its valid interval read off `accepts`.
pub fn field_infos(base: &Value, accepts: &dyn Fn(&Value) -> bool) -> Vec<FieldInfo> {
    numeric_fields(base)
        .into_iter()
        .map(|(path, n)| {
            let integer = !n.is_f64();
            let value = n.as_f64().unwrap_or(f64::NAN);
            let valid = (!integer)
                .then(|| FieldPath::parse(&path).ok())
                .flatten()
                .map(|p| valid_interval(base, &p, value, accepts));
            FieldInfo { unit: unit_of(&path), path, value, integer, valid }
        })
        .collect()
}

/// Up to three of `candidates` nearest to `path`, for a "did you mean" in an unknown-field
/// error: first those that contain `path` (a path given in part), then by edit distance, ties in
/// the candidates' order.
///
/// ```
/// use workspace_sweep::explore::field::nearest;
/// let c = ["r_b_over_h".to_string(), "r_p_over_h".into(), "h".into()];
/// assert_eq!(nearest("r_b", &c)[0], "r_b_over_h");
/// ```
pub fn nearest<'a>(path: &str, candidates: &'a [String]) -> Vec<&'a str> {
    let mut scored: Vec<(bool, usize, usize, &str)> = candidates
        .iter()
        .enumerate()
        .map(|(i, c)| (!c.contains(path), edit_distance(path, c), i, c.as_str()))
        .collect();
    scored.sort_unstable();
    scored.into_iter().take(3).map(|(_, _, _, c)| c).collect()
}

/// Levenshtein distance over characters (paths are at most [`MAX_PATH_LEN`] long).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().take(MAX_PATH_LEN).collect();
    let b: Vec<char> = b.chars().take(MAX_PATH_LEN).collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb)).min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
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

    #[test]
    fn intervals_are_the_validations() {
        let base = json!({"a": 1.0, "b": {"c": [2.0, 3]}, "n": "x"});
        let accepts = |v: &Value| {
            let a = v["a"].as_f64().unwrap_or(f64::NAN);
            let c = v["b"]["c"][0].as_f64().unwrap_or(f64::NAN);
            (0.5..=7.25).contains(&a) && c > -1e6
        };
        let f = field_infos(&base, &accepts);
        assert_eq!(f.iter().map(|f| f.path.as_str()).collect::<Vec<_>>(), ["a", "b.c[0]", "b.c[1]"]);
        let (lo, hi) = f[0].valid.unwrap();
        assert!((lo - 0.5).abs() < 1e-8 && (hi - 7.25).abs() < 1e-8, "{lo} {hi}");
        let (lo, hi) = f[1].valid.unwrap();
        assert!((lo + 1e6).abs() < 1e-2 && hi == f64::INFINITY, "{lo} {hi}");
        assert!(f[2].integer && f[2].valid.is_none());
        assert_eq!(nearest("b.c[O]", &f.iter().map(|f| f.path.clone()).collect::<Vec<_>>())[0], "b.c[0]");
    }
}
