//! Numbers in the docs that the code computes, generated from `summary.json`.
//!
//! A span is written `<!-- summary FIGURE_ID "HEADLINE NAME" DECIMALS -->VALUE<!-- /summary -->`
//! in README.md or a file of `docs/`. `cargo xtask figures --out docs/figures` rewrites every
//! VALUE from the new summary (in the same atomic manner as the figures); `cargo xtask figures
//! --check` and [`check`] fail when a VALUE differs from the committed summary.
//!
//! An exploration's numbers are spans of the same kind over its committed `summary.json`:
//! `<!-- explore DIR POINTER DECIMALS [percent|count] -->VALUE<!-- /explore -->`, DIR a folder
//! of `docs/explore/`, POINTER a JSON pointer into its `summary.json` (`/objectives/0/paper`);
//! `percent` writes the value times 100, `count` the length of the list there. `cargo xtask explore --spans` rewrites them, and
//! [`check_explore`] (a test) fails when one differs.

use std::path::{Path, PathBuf};

use crate::error::{Result, XtaskError};

const OPEN: &str = "<!-- summary ";
const CLOSE: &str = "<!-- /summary -->";

/// The files that may hold spans: README.md and every `.md` of docs/.
pub fn files(root: &Path) -> Vec<PathBuf> {
    let mut v = vec![root.join("README.md")];
    if let Ok(entries) = std::fs::read_dir(root.join("docs")) {
        let mut md: Vec<PathBuf> = entries
            .flatten()
            .map(|e| e.path())
            .filter(|p| p.extension().is_some_and(|x| x == "md"))
            .collect();
        md.sort();
        v.extend(md);
    }
    v
}

/// The value of headline `name` of figure `id` in a summary, with `decimals` decimals.
fn value(summary: &serde_json::Value, id: &str, name: &str, decimals: usize) -> Option<String> {
    let h =
        summary["figures"][id]["headlines"].as_array()?.iter().find(|h| h["name"].as_str() == Some(name))?;
    Some(workspace_sweep::figure::format_fixed(h["value"].as_f64()?, decimals))
}

/// `text` with every span's value taken from `summary`; errors name the file and the span.
pub fn rewrite(text: &str, summary: &serde_json::Value, file: &Path) -> Result<String> {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find(OPEN) {
        let bad = |why: &str| XtaskError::Check {
            check: "summary spans",
            details: format!("  {}: {why}", file.display()),
        };
        let head_end = rest[start..].find("-->").ok_or_else(|| bad("unclosed span header"))? + start;
        let header = &rest[start + OPEN.len()..head_end];
        let close =
            rest[head_end..].find(CLOSE).ok_or_else(|| bad("span without <!-- /summary -->"))? + head_end;
        let (id, after) =
            header.trim().split_once(' ').ok_or_else(|| bad("span header needs ID \"NAME\" DECIMALS"))?;
        let after = after.trim().strip_prefix('"').ok_or_else(|| bad("headline name must be quoted"))?;
        let (name, decimals) = after.split_once('"').ok_or_else(|| bad("headline name must be quoted"))?;
        let decimals: usize = decimals.trim().parse().map_err(|_| bad("decimals must be a count"))?;
        let v = value(summary, id, name, decimals)
            .ok_or_else(|| bad(&format!("summary.json has no headline \"{name}\" of figure {id}")))?;
        out.push_str(&rest[..head_end + 3]);
        out.push_str(&v);
        out.push_str(CLOSE);
        rest = &rest[close + CLOSE.len()..];
    }
    out.push_str(rest);
    Ok(out)
}

/// Fails when a span of the docs differs from `summary`.
pub fn check(root: &Path, summary: &serde_json::Value) -> Result<()> {
    check_with(root, "summary spans", "cargo xtask figures --out docs/figures", |t, f| rewrite(t, summary, f))
}

/// Rewrites the spans of the docs from `summary`, each file atomically.
pub fn update(root: &Path, summary: &serde_json::Value) -> Result<usize> {
    update_with(root, |t, f| rewrite(t, summary, f))
}

/// Fails when an explore span of the docs differs from its committed `summary.json`.
pub fn check_explore(root: &Path) -> Result<()> {
    check_with(root, "explore spans", "cargo xtask explore --spans", |t, f| rewrite_explore(t, root, f))
}

/// Rewrites the explore spans of the docs, each file atomically; the count of files changed.
pub fn update_explore(root: &Path) -> Result<usize> {
    update_with(root, |t, f| rewrite_explore(t, root, f))
}

type Rewrite<'a> = dyn Fn(&str, &Path) -> Result<String> + 'a;

/// Fails, naming the files, when `rewrite` would change a file of the docs.
fn check_with(
    root: &Path,
    check: &'static str,
    fix: &str,
    rewrite: impl Fn(&str, &Path) -> Result<String>,
) -> Result<()> {
    let rewrite: &Rewrite<'_> = &rewrite;
    let mut details = Vec::new();
    for f in files(root) {
        let Ok(text) = std::fs::read_to_string(&f) else { continue };
        if rewrite(&text, &f)? != text {
            details.push(format!("  {}: a generated number differs from its summary.json", f.display()));
        }
    }
    if details.is_empty() {
        return Ok(());
    }
    details.push(format!("  run `{fix}` to rewrite them"));
    Err(XtaskError::Check { check, details: details.join("\n") })
}

/// Applies `rewrite` to every file of the docs, writing each changed file atomically.
fn update_with(root: &Path, rewrite: impl Fn(&str, &Path) -> Result<String>) -> Result<usize> {
    let mut changed = 0;
    for f in files(root) {
        let Ok(text) = std::fs::read_to_string(&f) else { continue };
        let new = rewrite(&text, &f)?;
        if new != text {
            crate::output::write_file_atomic(&f, new.as_bytes())?;
            changed += 1;
        }
    }
    Ok(changed)
}

const EXPLORE_OPEN: &str = "<!-- explore ";
const EXPLORE_CLOSE: &str = "<!-- /explore -->";

/// `text` with every explore span's value read from `docs/explore/DIR/summary.json` under `root`.
pub fn rewrite_explore(text: &str, root: &Path, file: &Path) -> Result<String> {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    let mut summaries: std::collections::BTreeMap<String, serde_json::Value> = Default::default();
    while let Some(start) = rest.find(EXPLORE_OPEN) {
        let bad = |why: &str| XtaskError::Check {
            check: "explore spans",
            details: format!("  {}: {why}", file.display()),
        };
        let head_end = rest[start..].find("-->").ok_or_else(|| bad("unclosed span header"))? + start;
        let header = &rest[start + EXPLORE_OPEN.len()..head_end];
        let close =
            rest[head_end..].find(EXPLORE_CLOSE).ok_or_else(|| bad("span without <!-- /explore -->"))?
                + head_end;
        let words: Vec<&str> = header.split_whitespace().collect();
        let (dir, pointer, decimals, how) = match words.as_slice() {
            [d, p, n] => (*d, *p, *n, ""),
            [d, p, n, how @ ("percent" | "count")] => (*d, *p, *n, *how),
            _ => return Err(bad("span header needs DIR POINTER DECIMALS [percent|count]")),
        };
        let decimals: usize = decimals.parse().map_err(|_| bad("decimals must be a count"))?;
        if !dir.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') {
            return Err(bad("DIR must be a folder name of docs/explore/"));
        }
        if !summaries.contains_key(dir) {
            let path = root.join("docs/explore").join(dir).join("summary.json");
            let text = std::fs::read_to_string(&path).map_err(XtaskError::io("cannot read", &path))?;
            let v = serde_json::from_str(&text).map_err(|e| bad(&format!("{}: {e}", path.display())))?;
            summaries.insert(dir.to_string(), v);
        }
        let at = summaries[dir].pointer(pointer);
        let x = match how {
            "count" => at.and_then(serde_json::Value::as_array).map(|a| a.len() as f64),
            _ => at.and_then(serde_json::Value::as_f64),
        }
        .ok_or_else(|| {
            bad(&format!(
                "docs/explore/{dir}/summary.json has no {} at {pointer}",
                if how == "count" { "list" } else { "number" }
            ))
        })?;
        let x = if how == "percent" { 100.0 * x } else { x };
        out.push_str(&rest[..head_end + 3]);
        out.push_str(&workspace_sweep::figure::format_fixed(x, decimals));
        out.push_str(EXPLORE_CLOSE);
        rest = &rest[close + EXPLORE_CLOSE.len()..];
    }
    out.push_str(rest);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spans_are_rewritten_from_the_summary() {
        let s =
            serde_json::json!({"figures": {"f": {"headlines": [{"name": "peak torque", "value": 149.72}]}}});
        let t = "Peak <!-- summary f \"peak torque\" 1 -->0<!-- /summary --> N m.";
        let r = rewrite(t, &s, Path::new("x.md")).unwrap();
        assert_eq!(r, "Peak <!-- summary f \"peak torque\" 1 -->149.7<!-- /summary --> N m.");
        assert_eq!(rewrite(&r, &s, Path::new("x.md")).unwrap(), r);
        assert!(rewrite("<!-- summary g \"x\" 1 -->0<!-- /summary -->", &s, Path::new("x.md")).is_err());
    }

    #[test]
    fn the_docs_exploration_numbers_are_the_committed_summaries() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        check_explore(&root).unwrap();
        let t = "<!-- explore lenarcic /objectives/0/improvement_percent 0 -->1<!-- /explore -->";
        assert_ne!(rewrite_explore(t, &root, Path::new("x.md")).unwrap(), t);
        assert!(
            rewrite_explore("<!-- explore ../x /a 1 -->0<!-- /explore -->", &root, Path::new("x.md"))
                .is_err()
        );
        assert!(
            rewrite_explore(
                "<!-- explore lenarcic /nothing 1 -->0<!-- /explore -->",
                &root,
                Path::new("x.md")
            )
            .is_err()
        );
    }
}
