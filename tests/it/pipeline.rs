//! The figure pipeline across crates: the registry is consistent, the renderer writes files, and
//! a design file that does not parse is rejected with its line named.

use std::collections::BTreeSet;

use workspace_sweep::figure::{DesignFile, FigureContext, FigureError, Resolution};

#[test]
fn figure_ids_are_unique_and_described() {
    let mut ids = BTreeSet::new();
    for xtask::registry::Entry { mechanism, spec: f } in xtask::registry::entries() {
        assert!(ids.insert(f.id), "figure id {} registered twice", f.id);
        assert!(!f.description.is_empty() && !f.paper.is_empty(), "{} lacks a description", f.id);
        assert!(
            mechanism == xtask::registry::PIPELINE || xtask::registry::resolve(mechanism).is_ok(),
            "{}: {mechanism}",
            f.id
        );
        assert!(f.id.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '_'), "{}", f.id);
    }
}

#[test]
fn a_figure_renders_to_csv_and_svg() {
    let spec = xtask::registry::all().into_iter().find(|f| f.id == "so3_coverage").unwrap();
    let fig = (spec.run)(&FigureContext::paper(Resolution::Snapshot)).unwrap();
    let dir = std::env::temp_dir().join(format!("xtask-render-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let svg = dir.join("so3_coverage.svg");
    xtask::plot::render_svg(&svg, &spec, &fig.table, fig.plot.as_ref().unwrap()).unwrap();
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.starts_with("<svg") && text.contains("samples"), "axis label missing");
    assert!(fig.table.to_csv().starts_with("sampler,samples (1),"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn malformed_design_files_name_the_line() {
    let bad = DesignFile { path: "user.toml".into(), text: "# my design\nthis is = not toml\n".into() };
    let ctx = FigureContext { resolution: Resolution::Snapshot, design: Some(bad) };
    for xtask::registry::Entry { spec, .. } in
        xtask::registry::entries().into_iter().filter(|f| f.mechanism != xtask::registry::PIPELINE)
    {
        match (spec.run)(&ctx) {
            Err(FigureError::Design { message, .. }) => {
                assert!(message.contains("line 2"), "{}: message does not name the line: {message}", spec.id)
            }
            Err(e) => panic!("{}: a malformed design gave a non-design error: {e}", spec.id),
            Ok(_) => panic!("{}: a malformed design file was accepted", spec.id),
        }
    }
}
