//! `report.html`: the exploration as one interactive, self-contained page, written beside its
//! other outputs (by a whole run and by `--merge`, from the records alone, so both give the
//! same bytes).
//!
//! The page is [`REPORT_TEMPLATE`] (this folder's `report.html`) filled by
//! [`crate::view::fill`] with the report's JSON and the shared 3D viewer of `cargo xtask view`
//! ([`crate::view::viewer_values`]: three.js once, `viewer.js`, its styles and panels). It
//! draws the feasible designs as an SVG scatter whose axes are chosen among the objectives, the
//! recorded metrics and the parameters; the front, the refined designs and the paper's design
//! are marked; hovering a point shows its parameters and metrics with their units; clicking a
//! front, refined or paper point shows its scene (the mechanism's
//! [`workspace_sweep::mechanism::Mechanism::scene`] at [`Resolution::Snapshot`], clouds thinned
//! to [`REPORT_CLOUD_POINTS`]) and links its design file (`designs/<stem>.json`). A mechanism
//! without a scene gets the page without the 3D panel.

use serde_json::{Value, json};
use workspace_sweep::explore::report::{Outcome, design_stem};
use workspace_sweep::explore::space::Direction;
use workspace_sweep::explore::{Origin, Record, Space};
use workspace_sweep::figure::{DesignFile, Resolution};
use workspace_sweep::scene::Scene;

use crate::error::{Result, XtaskError};
use crate::view::{MAX_HTML_BYTES, escape_html, fill, scene_json, viewer_values};

/// The page template: `{{TITLE}}`, `{{REPORT_JSON}}` and the viewer's placeholders.
pub const REPORT_TEMPLATE: &str = include_str!("report.html");
/// The most workspace-cloud points each design's scene keeps in the report.
pub const REPORT_CLOUD_POINTS: usize = 400;

/// One design of the page: its record, its set (`feasible`, `front`, `refined`, `paper`) and
/// whether it gets a scene and a design file.
struct Shown<'a> {
    record: &'a Record,
    set: &'static str,
    with_scene: bool,
}

fn shown(o: &Outcome) -> Vec<Shown<'_>> {
    let on_front = |i: usize| o.front.contains(&i);
    let mut v = vec![Shown { record: &o.paper, set: "paper", with_scene: true }];
    v.extend(
        o.records.iter().enumerate().filter(|(i, r)| r.is_feasible() && !on_front(*i)).map(|(_, r)| Shown {
            record: r,
            set: "feasible",
            with_scene: false,
        }),
    );
    v.extend(o.front.iter().map(|&i| Shown { record: &o.records[i], set: "front", with_scene: true }));
    v.extend(o.refinements.iter().map(|r| Shown { record: &r.record, set: "refined", with_scene: true }));
    v
}

/// The design file of a shown design, as `design_files` writes it (`designs/<stem>.json`,
/// `None` for the paper's design, which has none), and its text.
fn design_file(space: &Space, r: &Record) -> Option<(Option<String>, String)> {
    let design = space.design_at(&r.parameters).ok()?;
    let text = serde_json::to_string_pretty(&design).ok()? + "\n";
    let path = match r.origin {
        Origin::Paper => None,
        _ => Some(format!("designs/{}.json", design_stem(&r.origin))),
    };
    Some((path, text))
}

/// The scene of a shown design, or why it has none.
fn scene_of(space: &Space, r: &Record) -> core::result::Result<Scene, String> {
    let (path, text) = design_file(space, r).ok_or("its design cannot be written as a design file")?;
    let path = path.unwrap_or_else(|| "paper.json".into());
    space.mechanism.scene(Some(&DesignFile { path, text }), Resolution::Snapshot).map_err(|e| e.to_string())
}

fn columns(space: &Space) -> Vec<Value> {
    let mut c: Vec<Value> = space
        .parameters
        .iter()
        .map(|p| json!({ "name": p.path.as_str(), "unit": "", "kind": "parameter" }))
        .collect();
    c.extend(space.metrics.iter().enumerate().map(|(k, m)| {
        let objective = space.objectives.iter().find(|(col, _)| *col == k).map(|(_, d)| match d {
            Direction::Minimize => "minimize",
            Direction::Maximize => "maximize",
        });
        json!({ "name": m.name, "unit": m.unit, "kind": "metric", "objective": objective })
    }));
    c
}

/// The page of an exploration (`name` its space file's name) within [`MAX_HTML_BYTES`]
/// ([`report_html_within`]).
pub fn report_html(space: &Space, name: &str, o: &Outcome) -> Result<String> {
    report_html_within(space, name, o, MAX_HTML_BYTES)
}

/// The page of an exploration: every scene's clouds thinned to [`REPORT_CLOUD_POINTS`], or to
/// one point each, or the scenes left out from the last (a left-out design says so when
/// clicked), until the page is within `max_bytes`. Errors: a page above `max_bytes` without
/// any scene.
pub fn report_html_within(space: &Space, name: &str, o: &Outcome, max_bytes: usize) -> Result<String> {
    let designs = shown(o);
    let mechanism = space.mechanism;
    let has_scene = mechanism.has_scene();
    let mut scenes: Vec<(String, Scene)> = Vec::new();
    let mut missing: Vec<(String, String)> = Vec::new();
    if has_scene {
        for d in designs.iter().filter(|d| d.with_scene) {
            match scene_of(space, d.record) {
                Ok(s) => scenes.push((d.record.origin.label(), s)),
                Err(e) => missing.push((d.record.origin.label(), format!("No 3D view of this design: {e}"))),
            }
        }
    }
    let rows: Vec<Value> = designs
        .iter()
        .map(|d| {
            let r = d.record;
            let label = r.origin.label();
            let mut values: Vec<Option<f64>> = r.parameters.iter().map(|&x| Some(x)).collect();
            values.extend(r.metrics.iter().copied());
            let file = if d.with_scene { design_file(space, r).and_then(|(p, _)| p) } else { None };
            let no_scene = missing.iter().find(|(l, _)| *l == label).map(|(_, e)| e.clone());
            json!({
                "label": label, "set": d.set, "status": r.status.name(), "values": values,
                "file": file, "no_scene": no_scene,
            })
        })
        .collect();
    let title = format!("{}: design exploration of {name}", mechanism.names().canonical);
    let report = json!({
        "title": title,
        "mechanism": mechanism.names().canonical,
        "has_scene": has_scene,
        "evaluated": o.records.len(),
        "feasible": o.records.iter().filter(|r| r.is_feasible()).count(),
        "columns": columns(space),
        "designs": rows,
    });
    let report = serde_json::to_string(&report)
        .map_err(|source| XtaskError::Json { what: "report.html", source })?
        .replace('<', "\\u003c");
    let page = |scenes: &[(String, Scene)], budget: usize| -> Result<String> {
        let mut parts = Vec::with_capacity(scenes.len());
        for (label, s) in scenes {
            let key = serde_json::to_string(label)
                .map_err(|source| XtaskError::Json { what: "report.html", source })?;
            parts.push(format!("{key}:{}", scene_json(s.clone(), budget)?));
        }
        let json = format!("{{\"report\":{report},\"scenes\":{{{}}}}}", parts.join(","));
        let mut values = vec![("TITLE", escape_html(&title)), ("REPORT_JSON", json)];
        let viewer = viewer_values();
        values.extend(viewer.iter().map(|(k, v)| (*k, (*v).to_string())));
        let refs: Vec<(&str, &str)> = values.iter().map(|(k, v)| (*k, v.as_str())).collect();
        fill(REPORT_TEMPLATE, &refs)
    };
    let mut html = page(&scenes, REPORT_CLOUD_POINTS)?;
    if html.len() > max_bytes {
        html = page(&scenes, 1)?;
    }
    while html.len() > max_bytes && !scenes.is_empty() {
        scenes.pop();
        html = page(&scenes, 1)?;
    }
    if html.len() > max_bytes {
        return Err(XtaskError::View(format!(
            "report.html would be {} bytes without any scene, above the {max_bytes} a page may have",
            html.len()
        )));
    }
    Ok(html)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_template_names_the_report_and_the_viewer_placeholders() {
        let mut keys: Vec<&str> =
            REPORT_TEMPLATE.split("{{").skip(1).map(|s| &s[..s.find("}}").unwrap()]).collect();
        keys.sort_unstable();
        keys.dedup();
        let mut want = vec!["REPORT_JSON", "TITLE"];
        want.extend(viewer_values().iter().map(|(k, _)| *k));
        want.sort_unstable();
        assert_eq!(keys, want);
        assert!(!REPORT_TEMPLATE.contains("src=\"http") && !REPORT_TEMPLATE.contains("href=\"http"));
    }
}
