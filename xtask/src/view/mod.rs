//! `cargo xtask view --mechanism NAME [--design FILE] [--out FILE.html] [--snapshot]`: one
//! self-contained HTML file showing a mechanism in 3D, written atomically.
//!
//! The page is generated, never hand-edited: the mechanism crate's scene data
//! ([`workspace_sweep::scene::Scene`], from `parallel_shoulder::scene`, `actuated_arm::scene`
//! or `serial_arm_dh::korayem::scene`) as JSON, filled into [`TEMPLATE`] (this folder's
//! `template.html`) together with three.js [`THREE_VERSION`] and its OrbitControls addon,
//! vendored as one minified bundle under `xtask/assets/three/` with its MIT licence. The page
//! fetches nothing: it opens offline. The drawing code is one copy, [`VIEWER_JS`]
//! (`viewer.js`, with [`VIEWER_CSS`] and [`VIEWER_PANELS`]), which the exploration's
//! `report.html` ([`crate::explore::report`]) fills in by the same [`fill`] ([`viewer_values`]).
//!
//! It shows the parts coloured by kind with a legend, a pose slider with the pose's numbers
//! (play and pause for an animated scene, Korayem's push), colliding parts in red, the workspace
//! cloud coloured by a chosen metric with its colour scale, orbit controls, and axes labelled
//! with their length. `window.viewState` exposes what the browser test (`view/check.sh`)
//! reads: the part and pose counts, the pose shown, and `setPose(i)`.
//!
//! ```
//! let html = xtask::view::html_of("suh", None, workspace_sweep::figure::Resolution::Snapshot)?;
//! assert!(html.starts_with("<!DOCTYPE html>") && html.len() < xtask::view::MAX_HTML_BYTES);
//! assert!(!html.contains("{{"), "every placeholder is filled");
//! # Ok::<(), xtask::XtaskError>(())
//! ```

use std::path::{Path, PathBuf};

use workspace_sweep::figure::{DesignFile, Resolution};
use workspace_sweep::scene::Scene;

use crate::error::{Result, XtaskError};

/// The page template: `{{TITLE}}`, `{{THREE_VERSION}}`, `{{SCENE_JSON}}`, `{{THREE_JS}}` and the
/// shared viewer's `{{VIEWER_CSS}}`, `{{VIEWER_PANELS}}`, `{{VIEWER_JS}}` ([`viewer_values`]).
pub const TEMPLATE: &str = include_str!("template.html");
/// The 3D viewer's script, one copy for every page that shows a scene (this page and the
/// exploration's `report.html`): `window.mountScene(data, state)` draws a scene's JSON.
pub const VIEWER_JS: &str = include_str!("viewer.js");
/// The viewer's styles (its panels, positioned inside the element `#view3d`).
pub const VIEWER_CSS: &str = include_str!("viewer.css");
/// The viewer's elements (canvas host, legend, pose slider, cloud panel), placed in `#view3d`.
pub const VIEWER_PANELS: &str = include_str!("viewer-panels.html");
/// three.js and OrbitControls, one minified bundle exposing `THREE` (xtask/assets/three/README.md).
pub const THREE_JS: &str = include_str!("../../assets/three/three-view.min.js");
/// The vendored three.js release.
pub const THREE_VERSION: &str = "r187 (npm three@0.187.0)";
/// The most cloud points a page holds (clouds are thinned to it, [`Scene::with_clouds_within`]).
pub const MAX_VIEW_POINTS: usize = 8_000;
/// The largest page written (issue 26: under 5 MB).
pub const MAX_HTML_BYTES: usize = 5_000_000;

fn view_err(e: impl core::fmt::Display) -> XtaskError {
    XtaskError::View(e.to_string())
}

/// The scene of the mechanism `name` (canonical or alias) for a design file, or the paper's
/// design without one.
pub fn scene_of(name: &str, design: Option<&DesignFile>, res: Resolution) -> Result<Scene> {
    let m = crate::registry::resolve(name)?;
    if !m.has_scene() {
        let views: Vec<String> = crate::registry::MECHANISMS
            .iter()
            .filter(|m| m.has_scene())
            .map(|m| m.names().listed())
            .collect();
        return Err(XtaskError::View(format!(
            "mechanism `{}` has no 3D view; the views are: {}",
            m.names().canonical,
            views.join(", ")
        )));
    }
    m.scene(design, res).map_err(|e| XtaskError::View(e.to_string()))
}

/// Replaces each `{{KEY}}` of `template` by its value, scanning the template only (a value's
/// own text is never searched for placeholders). An unknown or unclosed placeholder is an error.
pub fn fill(template: &str, values: &[(&str, &str)]) -> Result<String> {
    let mut out = String::with_capacity(template.len() + values.iter().map(|(_, v)| v.len()).sum::<usize>());
    let mut rest = template;
    while let Some(start) = rest.find("{{") {
        out.push_str(&rest[..start]);
        let after = &rest[start + 2..];
        let end = after.find("}}").ok_or_else(|| view_err("the template has an unclosed {{"))?;
        let key = &after[..end];
        let value = values
            .iter()
            .find(|(k, _)| *k == key)
            .ok_or_else(|| view_err(format!("the template names an unknown placeholder {{{{{key}}}}}")))?;
        out.push_str(value.1);
        rest = &after[end + 2..];
    }
    out.push_str(rest);
    Ok(out)
}

/// The placeholders of the shared viewer, with three.js: `THREE_VERSION`, `THREE_JS`,
/// `VIEWER_CSS`, `VIEWER_PANELS`, `VIEWER_JS`.
pub fn viewer_values() -> [(&'static str, &'static str); 5] {
    [
        ("THREE_VERSION", THREE_VERSION),
        ("THREE_JS", THREE_JS),
        ("VIEWER_CSS", VIEWER_CSS),
        ("VIEWER_PANELS", VIEWER_PANELS),
        ("VIEWER_JS", VIEWER_JS),
    ]
}

/// A scene's JSON for a script element: its clouds thinned to `max_points` and every `<`
/// written `\u003c`, so that no text in it can close the element.
pub fn scene_json(scene: Scene, max_points: usize) -> Result<String> {
    let scene = scene.with_clouds_within(max_points).map_err(view_err)?;
    Ok(scene.to_json().replace('<', "\\u003c"))
}

/// `s` with `&`, `<`, `>`, `"` escaped for HTML text.
pub fn escape_html(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;")
}

/// The page of a scene: its clouds thinned to [`MAX_VIEW_POINTS`], its JSON (every `<` written
/// `\u003c`, so that no text in it can close the script element) and three.js in the template.
/// Errors: a page above [`MAX_HTML_BYTES`].
pub fn html(scene: Scene) -> Result<String> {
    let title = escape_html(scene.title());
    let json = scene_json(scene, MAX_VIEW_POINTS)?;
    let mut values = vec![("TITLE", title.as_str()), ("SCENE_JSON", json.as_str())];
    values.extend(viewer_values());
    let page = fill(TEMPLATE, &values)?;
    if page.len() > MAX_HTML_BYTES {
        return Err(XtaskError::View(format!(
            "the page would be {} bytes, above the {MAX_HTML_BYTES} a view may have",
            page.len()
        )));
    }
    Ok(page)
}

/// The page of mechanism `name` for a design (see [`scene_of`], [`html`]).
pub fn html_of(name: &str, design: Option<&DesignFile>, res: Resolution) -> Result<String> {
    html(scene_of(name, design, res)?)
}

/// `cargo xtask view`: the page of `mechanism` (the paper's design, or `design`'s) written
/// atomically to `out` (default `target/view/<canonical name>.html`).
pub fn run(
    root: &Path,
    mechanism: &str,
    design: Option<&Path>,
    out: Option<PathBuf>,
    snapshot: bool,
) -> Result<()> {
    let names = crate::registry::resolve(mechanism)?;
    let design = design.map(crate::design::read_design).transpose()?;
    let res = if snapshot { Resolution::Snapshot } else { Resolution::Full };
    let page = html_of(names.names().canonical, design.as_ref(), res)?;
    let out =
        out.unwrap_or_else(|| root.join("target/view").join(format!("{}.html", names.names().canonical)));
    crate::output::write_file_atomic(&out, page.as_bytes())?;
    crate::diag!("{}: {} ({} bytes)", names.names().canonical, out.display(), page.len());
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fill_replaces_only_the_templates_placeholders() {
        assert_eq!(fill("a{{X}}b{{Y}}", &[("X", "{{Y}}"), ("Y", "2")]).unwrap(), "a{{Y}}b2");
        assert!(fill("a{{X", &[("X", "1")]).is_err());
        assert!(fill("{{Z}}", &[("X", "1")]).is_err());
        assert_eq!(escape_html("<a & \"b\">"), "&lt;a &amp; &quot;b&quot;&gt;");
    }

    #[test]
    fn the_template_names_exactly_the_placeholders_html_fills() {
        let mut keys: Vec<&str> = TEMPLATE.split("{{").skip(1).map(|s| &s[..s.find("}}").unwrap()]).collect();
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(
            keys,
            ["SCENE_JSON", "THREE_JS", "THREE_VERSION", "TITLE", "VIEWER_CSS", "VIEWER_JS", "VIEWER_PANELS"]
        );
        assert!(THREE_JS.contains("OrbitControls") && !THREE_JS.contains("</script"));
        assert!(!TEMPLATE.contains("http"), "the template loads nothing");
        for (name, text) in
            [("viewer.js", VIEWER_JS), ("viewer.css", VIEWER_CSS), ("viewer-panels.html", VIEWER_PANELS)]
        {
            assert!(
                !text.contains("http") && !text.contains("</script"),
                "{name} loads nothing, closes no script"
            );
            assert!(!text.contains("{{"), "{name}: no placeholder inside the shared parts");
        }
    }

    #[test]
    fn every_view_is_a_page_of_its_scene() {
        for (name, parts) in [("lenarcic", 19), ("suh", 21), ("korayem", 15)] {
            let scene = scene_of(name, None, Resolution::Snapshot).unwrap();
            assert_eq!(scene.parts().len(), parts);
            let page = html(scene.clone()).unwrap();
            let json = scene_json(scene.clone(), MAX_VIEW_POINTS).unwrap();
            assert!(page.contains(&json), "{name}: the page holds the scene's JSON");
            assert!(!page.contains("src=\"http") && !page.contains("href=\"http"), "{name}: nothing to load");
        }
        assert!(matches!(scene_of("chain", None, Resolution::Snapshot), Err(XtaskError::View(_))));
        assert!(matches!(
            scene_of("nope", None, Resolution::Snapshot),
            Err(XtaskError::UnknownMechanism { .. })
        ));
        let bad = DesignFile { path: "bad.toml".into(), text: "h = \"one\"".into() };
        let e = scene_of("lenarcic", Some(&bad), Resolution::Snapshot).unwrap_err().to_string();
        assert!(e.contains("bad.toml"), "{e}");
    }
}
