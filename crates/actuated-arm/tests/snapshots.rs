//! Snapshot tests of every figure at reduced resolution (`Resolution::Snapshot`).

use workspace_sweep::figure::{DesignFile, FigureContext, Resolution};

#[test]
fn figure_tables() {
    for spec in actuated_arm::figures::figures() {
        let fig = (spec.run)(&FigureContext::paper(Resolution::Snapshot)).unwrap();
        insta::assert_snapshot!(spec.id, fig.table.to_csv());
        insta::assert_snapshot!(format!("{}_headlines", spec.id), fig.headlines_text());
    }
}

#[test]
fn figures_run_on_a_user_design() {
    let user = DesignFile { path: "user.toml".into(), text: "[elbow.l1]\nfixed_mm = [31.75, 260.0]\nmoving_mm = [-31.75, 76.2]\nstroke = { min_mm = 197.0, max_mm = 347.0 }\n".into() };
    let ctx = FigureContext { resolution: Resolution::Snapshot, design: Some(user) };
    let specs = actuated_arm::figures::figures();
    let fig5 = specs.iter().find(|s| s.id == "suh_fig5").unwrap();
    let paper = (fig5.run)(&FigureContext::paper(Resolution::Snapshot)).unwrap();
    let mine = (fig5.run)(&ctx).unwrap();
    assert_ne!(mine.table, paper.table, "the user's r_1^e changes Fig. 5");
    let bad = DesignFile { path: "bad.toml".into(), text: "[chain]\nd0_mm = -3.0\n".into() };
    let ctx = FigureContext { resolution: Resolution::Snapshot, design: Some(bad) };
    for spec in &specs {
        let err = (spec.run)(&ctx).unwrap_err().to_string();
        assert!(err.contains("bad.toml") && err.contains("chain.d0_mm"), "{err}");
    }
}
