//! Snapshot tests of every figure at reduced resolution (`Resolution::Snapshot`).

use workspace_sweep::figure::{DesignFile, FigureContext, Resolution};

#[test]
fn figure_tables() {
    for spec in parallel_shoulder::figures::figures() {
        let fig = (spec.run)(&FigureContext::paper(Resolution::Snapshot)).unwrap();
        insta::assert_snapshot!(spec.id, fig.table.to_csv());
        insta::assert_snapshot!(format!("{}_headlines", spec.id), fig.headlines_text());
    }
}

#[test]
fn figures_run_on_a_user_design() {
    let user = DesignFile { path: "user.toml".into(), text: "r_p_over_h = 0.2\nphi_r0_rad = -0.9\n".into() };
    let ctx = FigureContext { resolution: Resolution::Snapshot, design: Some(user) };
    let paper =
        (parallel_shoulder::figures::figures()[1].run)(&FigureContext::paper(Resolution::Snapshot)).unwrap();
    let fig = (parallel_shoulder::figures::figures()[1].run)(&ctx).unwrap();
    assert_ne!(fig.table, paper.table, "the user's r_P changes Fig. 7");
    let bad = DesignFile { path: "bad.toml".into(), text: "phi_max_rad = 0.1\n".into() };
    let ctx = FigureContext { resolution: Resolution::Snapshot, design: Some(bad) };
    for spec in parallel_shoulder::figures::figures() {
        let err = (spec.run)(&ctx).unwrap_err().to_string();
        assert!(err.contains("bad.toml") && err.contains("phi_max"), "{err}");
    }
}
