//! Snapshot of the pipeline's own figure at the reduced (snapshot) resolution.

use workspace_sweep::figure::{FigureContext, Resolution};

#[test]
fn so3_coverage_table() {
    for spec in workspace_sweep::figures::figures() {
        let fig = (spec.run)(&FigureContext::paper(Resolution::Snapshot)).unwrap();
        insta::assert_snapshot!(spec.id, fig.table.to_csv());
        insta::assert_snapshot!(format!("{}_headlines", spec.id), fig.headlines_text());
    }
}
