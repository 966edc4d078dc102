//! Repository checks `.ci/run` calls:
//!
//! * [`architecture`]: the crate edges `docs/ARCHITECTURE.md` lists (between its
//!   `<!-- crate-edges:begin -->` and `<!-- crate-edges:end -->` markers, one `a -> b, c` line
//!   per crate) are exactly the normal dependencies among workspace crates in `cargo metadata`.
//! * [`dependencies`]: every declared dependency is named in the code that can use it (normal
//!   ones in `src/` or `build.rs`, dev ones in `tests/`, `benches/`, `examples/` or `src/`), the
//!   equivalent of `cargo machete`; exceptions are listed with their reason in
//!   `xtask/unused-deps-allowed.txt`.
//! * [`snapshots`]: every `.snap` file was read by a test of the run (insta writes the paths
//!   it reads to `INSTA_SNAPSHOT_REFERENCES_FILE`), and none is pending (`.snap.new`,
//!   `.pending-snap`).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

use serde_json::Value;

use crate::error::{Result, XtaskError};

fn cargo_metadata(root: &Path) -> Result<Value> {
    let out = std::process::Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(["metadata", "--format-version", "1", "--no-deps", "--offline"])
        .current_dir(root)
        .output()
        .map_err(XtaskError::io("cannot run cargo metadata in", root))?;
    if !out.status.success() {
        return Err(XtaskError::Check {
            check: "cargo metadata",
            details: String::from_utf8_lossy(&out.stderr).into_owned(),
        });
    }
    serde_json::from_slice(&out.stdout)
        .map_err(|e| XtaskError::Check { check: "cargo metadata", details: e.to_string() })
}

fn packages(meta: &Value) -> Vec<&Value> {
    meta["packages"].as_array().map(|v| v.iter().collect()).unwrap_or_default()
}

/// The normal (not dev, not build) dependency edges among workspace packages.
pub fn metadata_edges(meta: &Value) -> BTreeSet<(String, String)> {
    let names: BTreeSet<&str> = packages(meta).iter().filter_map(|p| p["name"].as_str()).collect();
    let mut edges = BTreeSet::new();
    for p in packages(meta) {
        let from = p["name"].as_str().unwrap_or_default();
        for d in p["dependencies"].as_array().into_iter().flatten() {
            let to = d["name"].as_str().unwrap_or_default();
            if d["kind"].is_null() && names.contains(to) {
                edges.insert((from.to_string(), to.to_string()));
            }
        }
    }
    edges
}

/// The edges listed in the marked block of an ARCHITECTURE.md text.
pub fn documented_edges(text: &str) -> Result<BTreeSet<(String, String)>> {
    let missing = || XtaskError::Check {
        check: "check-architecture",
        details: "docs/ARCHITECTURE.md has no <!-- crate-edges:begin --> ... <!-- crate-edges:end --> block"
            .into(),
    };
    let start = text.find("<!-- crate-edges:begin -->").ok_or_else(missing)?;
    let end = text[start..].find("<!-- crate-edges:end -->").ok_or_else(missing)? + start;
    let mut edges = BTreeSet::new();
    for line in text[start..end].lines().skip(1) {
        let line = line.trim().trim_start_matches(['-', '*']).replace('`', "");
        let Some((from, tos)) = line.split_once("->") else { continue };
        for to in tos.split(',').map(str::trim).filter(|t| !t.is_empty()) {
            edges.insert((from.trim().to_string(), to.to_string()));
        }
    }
    Ok(edges)
}

/// `cargo xtask check-architecture`.
pub fn architecture(root: &Path) -> Result<()> {
    let path = root.join("docs/ARCHITECTURE.md");
    let text = std::fs::read_to_string(&path).map_err(XtaskError::io("cannot read", &path))?;
    let documented = documented_edges(&text)?;
    let actual = metadata_edges(&cargo_metadata(root)?);
    let mut details: Vec<String> = actual
        .difference(&documented)
        .map(|(a, b)| format!("  {a} -> {b}: in Cargo.toml, missing from docs/ARCHITECTURE.md"))
        .collect();
    details.extend(
        documented
            .difference(&actual)
            .map(|(a, b)| format!("  {a} -> {b}: in docs/ARCHITECTURE.md, not in Cargo.toml")),
    );
    if details.is_empty() {
        crate::diag!(
            "check-architecture: the {} documented crate edges are those of cargo metadata",
            actual.len()
        );
        Ok(())
    } else {
        Err(XtaskError::Check { check: "check-architecture", details: details.join("\n") })
    }
}

/// The Rust sources under `dir` (recursively), with their text.
fn sources(dir: &Path, out: &mut Vec<(PathBuf, String)>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        if p.is_dir() {
            sources(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs")
            && let Ok(t) = std::fs::read_to_string(&p)
        {
            out.push((p, t));
        }
    }
}

/// `text` with its comments and its string and char literals blanked (every byte a space, the
/// newlines kept), so that a crate named in prose or in a message is not taken for a use. With
/// `keep_doc_tests`, the lines inside the fenced code blocks of doc comments (`///`, `//!`) stay:
/// they are doc tests, which may use dev-dependencies.
fn code_only(text: &str, keep_doc_tests: bool) -> String {
    let b = text.as_bytes();
    let mut out = b.to_vec();
    let blank = |out: &mut Vec<u8>, from: usize, to: usize| {
        for c in &mut out[from..to] {
            if *c != b'\n' {
                *c = b' ';
            }
        }
    };
    let ident = |c: u8| c.is_ascii_alphanumeric() || c == b'_';
    let (mut i, mut in_fence) = (0, false);
    while i < b.len() {
        let rest = &b[i..];
        if rest.starts_with(b"//") {
            let end = b[i..].iter().position(|&c| c == b'\n').map_or(b.len(), |k| i + k);
            let doc = (rest.starts_with(b"///") && !rest.starts_with(b"////")) || rest.starts_with(b"//!");
            let body = &text[(i + 3).min(end)..end];
            if doc && keep_doc_tests && body.trim_start().starts_with("```") {
                in_fence = !in_fence;
                blank(&mut out, i, end);
            } else if !(doc && keep_doc_tests && in_fence) {
                blank(&mut out, i, end);
            } else {
                blank(&mut out, i, i + 3);
            }
            i = end;
        } else if rest.starts_with(b"/*") {
            let (mut depth, mut k) = (1, i + 2);
            while k < b.len() && depth > 0 {
                if b[k..].starts_with(b"/*") {
                    depth += 1;
                    k += 2;
                } else if b[k..].starts_with(b"*/") {
                    depth -= 1;
                    k += 2;
                } else {
                    k += 1;
                }
            }
            blank(&mut out, i, k);
            i = k;
        } else if b[i] == b'r' && (i == 0 || !ident(b[i - 1])) && matches!(b.get(i + 1), Some(b'#' | b'"')) {
            let hashes = b[i + 1..].iter().take_while(|&&c| c == b'#').count();
            if b.get(i + 1 + hashes) != Some(&b'"') {
                i += 1;
                continue;
            }
            let close: Vec<u8> = std::iter::once(b'"').chain(std::iter::repeat_n(b'#', hashes)).collect();
            let start = i + 2 + hashes;
            let end = b[start..]
                .windows(close.len())
                .position(|w| w == close)
                .map_or(b.len(), |k| start + k + close.len());
            blank(&mut out, i, end);
            i = end;
        } else if b[i] == b'"' {
            let mut k = i + 1;
            while k < b.len() && b[k] != b'"' {
                k += if b[k] == b'\\' { 2 } else { 1 };
            }
            let end = (k + 1).min(b.len());
            blank(&mut out, i, end);
            i = end;
        } else if b[i] == b'\'' {
            // A char literal ('x', '\n', '\u{..}', a multi-byte char) or a lifetime ('a).
            let close = if b.get(i + 1) == Some(&b'\\') {
                b[i + 2..].iter().position(|&c| c == b'\'').map(|k| i + 2 + k)
            } else {
                text[i + 1..].chars().next().and_then(|c| {
                    let k = i + 1 + c.len_utf8();
                    (b.get(k) == Some(&b'\'')).then_some(k)
                })
            };
            match close {
                Some(k) => {
                    blank(&mut out, i, k + 1);
                    i = k + 1;
                }
                None => i += 1,
            }
        } else {
            i += 1;
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// Whether `text` names the crate `ident` as code does (`ident::`, `use ident`, `ident!`).
fn names_crate(text: &str, ident: &str) -> bool {
    text.match_indices(ident).any(|(i, _)| {
        let before = text[..i].chars().next_back();
        let after = &text[i + ident.len()..];
        let boundary = before.is_none_or(|c| !(c.is_alphanumeric() || c == '_'));
        boundary
            && (after.starts_with("::")
                || after.starts_with(';')
                || after.starts_with(" as ")
                || after.starts_with(" {"))
    })
}

/// `cargo xtask check-deps`.
pub fn dependencies(root: &Path) -> Result<()> {
    let allowed_path = root.join("xtask/unused-deps-allowed.txt");
    let allowed: BTreeSet<String> = std::fs::read_to_string(&allowed_path)
        .unwrap_or_default()
        .lines()
        .filter_map(|l| l.split('#').next().map(str::trim).filter(|s| !s.is_empty()).map(str::to_string))
        .collect();
    let meta = cargo_metadata(root)?;
    let mut unused = Vec::new();
    for p in packages(&meta) {
        let name = p["name"].as_str().unwrap_or_default();
        let dir =
            Path::new(p["manifest_path"].as_str().unwrap_or_default()).parent().unwrap_or(root).to_path_buf();
        let mut by_kind: BTreeMap<&str, Vec<(PathBuf, String)>> = BTreeMap::new();
        for (kind, folders) in [
            ("normal", &["src", "build.rs"][..]),
            ("dev", &["src", "tests", "benches", "examples", "it"][..]),
        ] {
            let v = by_kind.entry(kind).or_default();
            for f in folders {
                sources(&dir.join(f), v);
                if let Ok(t) = std::fs::read_to_string(dir.join(f)) {
                    v.push((dir.join(f), t));
                }
            }
            for (_, t) in v.iter_mut() {
                *t = code_only(t, kind == "dev");
            }
        }
        for d in p["dependencies"].as_array().into_iter().flatten() {
            let dep = d["rename"].as_str().or(d["name"].as_str()).unwrap_or_default();
            let kind = if d["kind"].as_str() == Some("dev") { "dev" } else { "normal" };
            let ident = dep.replace('-', "_");
            let used = by_kind.get(kind).is_some_and(|v| v.iter().any(|(_, t)| names_crate(t, &ident)));
            if !used && !allowed.contains(&format!("{name} {dep}")) {
                unused.push(format!("  {name}: {kind} dependency `{dep}` is never used (remove it, or make it a dev-dependency)"));
            }
        }
    }
    if unused.is_empty() {
        crate::diag!("check-deps: every declared dependency is used");
        Ok(())
    } else {
        Err(XtaskError::Check { check: "check-deps", details: unused.join("\n") })
    }
}

/// Every `.snap` file and pending snapshot under `dir`.
fn snapshot_files(dir: &Path, snaps: &mut Vec<PathBuf>, pending: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else { return };
    for e in entries.flatten() {
        let p = e.path();
        let name = p.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
        if p.is_dir() {
            if name != "target" && !name.starts_with('.') {
                snapshot_files(&p, snaps, pending);
            }
        } else if name.ends_with(".snap") {
            snaps.push(p);
        } else if name.ends_with(".snap.new") || name.ends_with(".pending-snap") {
            pending.push(p);
        }
    }
}

/// `cargo xtask check-snapshots REFERENCES`: `references` is the file insta filled during the
/// test run (`INSTA_SNAPSHOT_REFERENCES_FILE`).
pub fn snapshots(root: &Path, references: &Path) -> Result<()> {
    let text = std::fs::read_to_string(references).map_err(XtaskError::io("cannot read", references))?;
    let read: BTreeSet<PathBuf> =
        text.lines().map(|l| std::fs::canonicalize(l).unwrap_or_else(|_| PathBuf::from(l))).collect();
    let (mut snaps, mut pending) = (Vec::new(), Vec::new());
    for top in ["crates", "tests", "xtask"] {
        snapshot_files(&root.join(top), &mut snaps, &mut pending);
    }
    let mut details: Vec<String> =
        pending.iter().map(|p| format!("  pending snapshot {}", p.display())).collect();
    for s in &snaps {
        let c = std::fs::canonicalize(s).unwrap_or_else(|_| s.clone());
        if !read.contains(&c) {
            details.push(format!(
                "  unreferenced snapshot {} (no test reads it: delete it or restore its test)",
                s.display()
            ));
        }
    }
    if details.is_empty() {
        crate::diag!("check-snapshots: all {} snapshots are referenced, none pending", snaps.len());
        Ok(())
    } else {
        Err(XtaskError::Check { check: "check-snapshots", details: details.join("\n") })
    }
}

#[cfg(test)]
mod tests {
    use super::{code_only, names_crate};

    #[test]
    fn a_mention_in_a_comment_or_a_string_is_not_a_use() {
        for text in [
            "// see faer::Mat for the reference\nfn f() {}",
            "/* faer::Mat /* nested */ faer::Mat */ fn f() {}",
            "fn f() -> &'static str { \"faer::Mat\" }",
            "fn f() -> &'static str { r#\"a \"quoted\" faer::Mat\"# }",
            "/// Compared with faer::Mat in the tests.\nfn f() {}",
            "fn f() { let c = '\"'; let s = \"faer::x\"; }",
        ] {
            assert!(!names_crate(&code_only(text, false), "faer"), "{text}");
            assert!(!names_crate(&code_only(text, true), "faer"), "{text}");
        }
    }

    #[test]
    fn code_and_doc_tests_are_uses() {
        let code = "fn f<'a>(x: &'a u8) -> faer::Mat<f64> { faer::Mat::zeros(1, 1) }";
        assert!(names_crate(&code_only(code, false), "faer"));
        let doc = "/// ```\n/// use approx::assert_relative_eq;\n/// ```\nfn f() {}";
        assert!(names_crate(&code_only(doc, true), "approx"));
        assert!(!names_crate(&code_only(doc, false), "approx"));
        // Blanking keeps every line where it was.
        assert_eq!(code_only("a // b\nc", false), "a     \nc");
    }
}
