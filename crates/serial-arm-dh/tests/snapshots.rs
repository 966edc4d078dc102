//! Snapshots of every figure of this crate at the reduced (snapshot) resolution, and the
//! `--design FILE` path: a user's chain runs through the same figures.

use serial_arm_dh::korayem::Design;
use serial_arm_dh::korayem::figures::figures;
use workspace_sweep::figure::{DesignFile, FigureContext, FigureError, Resolution};

#[test]
fn figure_tables() {
    // The torque figure is the dynamics half's, snapshotted in tests/dynamics.rs.
    for spec in figures().into_iter().filter(|s| s.id != "korayem_fig7_torques") {
        let fig = (spec.run)(&FigureContext::paper(Resolution::Snapshot)).unwrap();
        assert!(!fig.table.rows.is_empty(), "{}", spec.id);
        insta::assert_snapshot!(spec.id, fig.table.to_csv());
    }
}

/// The headlines of every figure (the torque figure's included), beside the tables.
#[test]
fn figure_headlines() {
    for spec in figures() {
        let fig = (spec.run)(&FigureContext::paper(Resolution::Snapshot)).unwrap();
        insta::assert_snapshot!(format!("{}_headlines", spec.id), fig.headlines_text());
    }
}

#[test]
fn kinematic_figures_run_on_a_users_chain() {
    // A 4-joint arm in modified DH with a prismatic joint, as a user's TOML design.
    let text = r#"
[chain]
name = "user arm"
[[chain.joints]]
convention = "modified"
joint = "revolute"
a_m = 0.0
alpha_deg = 0.0
d_m = 0.0
range_deg = [-90.0, 90.0]
[[chain.joints]]
convention = "modified"
joint = "revolute"
a_m = 0.05
alpha_deg = 90.0
d_m = 0.0
range_deg = [0.0, 150.0]
[[chain.joints]]
convention = "modified"
joint = "prismatic"
a_m = 0.3
alpha_deg = 0.0
d_m = 0.0
range_m = [0.0, 0.1]
[[chain.joints]]
convention = "modified"
joint = "revolute"
a_m = 0.0
alpha_deg = -90.0
d_m = 0.25
range_deg = [-120.0, 120.0]
"#;
    let ctx = FigureContext {
        resolution: Resolution::Snapshot,
        design: Some(DesignFile { path: "user.toml".into(), text: text.into() }),
    };
    for spec in figures() {
        match (spec.run)(&ctx) {
            Ok(fig) => assert!(!fig.table.rows.is_empty(), "{}", spec.id),
            // The torque figures need Korayem's arm: with a general chain they do not apply.
            Err(FigureError::NotApplicable(why)) => assert!(
                matches!(spec.id, "korayem_fig7_torques" | "korayem_time_law") && why.contains("chain"),
                "{}: {why}",
                spec.id
            ),
            // The paper's arc need not be reachable by a user's arm: then the error says how far.
            Err(e) => assert!(
                spec.id == "korayem_fig5_joints" && e.to_string().contains("no inverse-kinematics solution"),
                "{}: {e}",
                spec.id
            ),
        }
    }
    // The default design round-trips through TOML.
    let d = Design::default();
    let back: Design = toml::from_str(&toml::to_string(&d).unwrap()).unwrap();
    assert_eq!(back, d);
    assert_eq!(back.kinematic_chain().unwrap().dof(), 6);
    // A bad design names the problem.
    let bad = FigureContext {
        resolution: Resolution::Snapshot,
        design: Some(DesignFile { path: "bad.toml".into(), text: "[chain]\nname = 1\n".into() }),
    };
    let err = (figures()[0].run)(&bad).unwrap_err().to_string();
    assert!(err.contains("bad.toml"), "{err}");
}
