//! The figure gallery, `docs/figures/README.md`: every registered figure with its plot shown
//! inline and one line on what the paper's figure shows and where ours differs. `figures`
//! writes it beside the figures of the paper's design; `figures --check` compares it.

use std::path::Path;

use crate::registry;

/// One figure's gallery line: what the paper's figure shows, where ours differs, and whether
/// the figure has a plot (the layout test checks this against the figure).
pub struct Note {
    /// The figure id.
    pub id: &'static str,
    /// What the paper's figure shows.
    pub paper: &'static str,
    /// Where ours differs.
    pub ours: &'static str,
    /// Whether the figure has a plot.
    pub plot: bool,
}

const fn note(id: &'static str, plot: bool, paper: &'static str, ours: &'static str) -> Note {
    Note { id, paper, ours, plot }
}

/// The notes, one per registered figure.
pub const NOTES: &[Note] = &[
    note(
        "so3_coverage",
        true,
        "no figure: the pipeline's own check of its SO(3) samplers.",
        "the share of samples within α of the identity against the exact (α − sin α)/π, for the Euler grid, super-Fibonacci and random rotations.",
    ),
    note(
        "lenarcic_fig6",
        true,
        "the minimum over the workspace of the norms δ_F, δ_A, δ_R against φ_R0 in (−π/2, 0); δ_R peaks at about φ_R0 = −π/8.",
        "the same norms with l0 held fixed as Eqs. (16)-(18) print; where our δ_R peaks is discussed in docs/errata.md (\"Fig. 6\"); the design's φ_R0 is marked.",
    ),
    note(
        "lenarcic_fig7",
        true,
        "l_imin, l_imax and the overlap o_i of the outer legs i = 1..3 against φ_R0.",
        "one panel per quantity with the central leg 0 added; legs 1-3 differ slightly, against the paper's \"identical for all legs\" (docs/errata.md); the design's φ_R0 is marked.",
    ),
    note(
        "lenarcic_fig8",
        true,
        "the minimum distances L_ij between outer legs and L_i0 to the central leg against φ_R0.",
        "segment distances (Eqs. 25-30 with the clamping and the sign of Eq. 30 corrected, docs/errata.md); L_i0 split into the central leg's lower and upper parts, one panel each; the design's φ_R0 is marked.",
    ),
    note(
        "lenarcic_dk_counts",
        false,
        "no figure: Sec. 5 says the direct kinematics has eight assemblies, one in the workspace.",
        "a table of real assemblies and assemblies inside the workspace over random workspace poses.",
    ),
    note(
        "korayem_fig3_plan",
        true,
        "the approximated workspace of the wrist in plan view, drawn in AutoCAD.",
        "a voxel section at z = 0 of a joint-space sweep, with and without our assumed elliptic torso (drawn, with the shoulder), on equal axes.",
    ),
    note(
        "korayem_fig4_volume",
        true,
        "a three-dimensional view of the wrist workspace; the paper gives no volume.",
        "the voxel volume against the joint samples (log axis) at each voxel size, without and with the torso.",
    ),
    note(
        "korayem_fig4_membership",
        true,
        "no figure: the paper gives no volume.",
        "the Monte-Carlo volume through the inverse kinematics against the IK starts per point (log axis), a check of the voxel volume.",
    ),
    note(
        "korayem_fig5_joints",
        true,
        "the joint responses along the digitised wheelchair-propulsion path.",
        "one panel per joint: the smoothest IK branch through the fourteen points, and the continuation branch from Table 2's base position.",
    ),
    note(
        "korayem_fig7_torques",
        true,
        "the hand forces against time from Moienzadeh's experiment, whose data the paper does not print.",
        "the joint torques of Eq. (5-1) along the path with de Leva's inertias and an assumed half-sine hand-rim force, one panel per joint.",
    ),
    note(
        "korayem_time_law",
        false,
        "no figure: the paper does not give the push's time law.",
        "a table of the assumed time law along the path.",
    ),
    note(
        "suh_fig3_sections",
        true,
        "the result of the dexterity-space search (Algorithm 1) for the shoulder's attachment points.",
        "the boundary tilt of the arm axis per azimuth as a polar section, at twist 0 and any twist, strokes only and clear of our body model (sizes assumed).",
    ),
    note(
        "suh_fig3_clearance",
        true,
        "Fig. 3's dexterity space; Sec. V-A: the built arm reaches 45° off z.",
        "the collision-free share of SO(3) against the clearance required between bodies.",
    ),
    note(
        "suh_cone_sensitivity",
        false,
        "no figure: the paper gives no body sizes.",
        "a table of the collision cone with each assumed body size 20% smaller and larger.",
    ),
    note(
        "suh_fig5",
        true,
        "the lengths of the elbow actuators L1 and L2 against the elbow angle.",
        "the same, with the ends of the range the strokes allow marked.",
    ),
    note(
        "suh_fig7",
        true,
        "the length of the wrist actuator L3 against the wrist angle.",
        "the same, with the ends of the allowed range marked; the map folds inside the range (docs/errata.md).",
    ),
    note(
        "suh_fig10",
        true,
        "the arm at the maximum shoulder angle in 3-D: links black, frames green, actuators red.",
        "every solution of the forward kinematics in a front and a top view: links through the frame origins, joints marked, shoulder actuators and plates; the elbow and wrist actuators are not drawn.",
    ),
    note(
        "suh_fig12",
        true,
        "the shoulder platform turned about z (circumduction) in 3-D.",
        "every solution in a front and a top view, drawn as for Fig. 10.",
    ),
];

/// The gallery's Markdown.
pub fn markdown() -> String {
    let mut out = String::from(
        "# Figures\n\n<!-- generated by `cargo xtask figures --out docs/figures`; checked by `figures --check` -->\n\n\
         Every figure of the paper's designs, as `cargo xtask figures` draws it: under each, what the paper's figure \
         shows and where ours differs. The numbers are in each figure's CSV and in `summary.json`.\n",
    );
    for spec in registry::all() {
        out.push_str(&format!("\n## {} (`{}`)\n\n", spec.paper, spec.id));
        match NOTES.iter().find(|n| n.id == spec.id) {
            Some(n) => {
                if n.plot {
                    out.push_str(&format!("![{}]({}.svg)\n\n", spec.id, spec.id));
                }
                out.push_str(&format!(
                    "**Paper:** {} **Ours:** {} Table: [{}.csv]({}.csv).\n",
                    n.paper, n.ours, spec.id, spec.id
                ));
            }
            None => {
                out.push_str(&format!("{} Table: [{}.csv]({}.csv).\n", spec.description, spec.id, spec.id))
            }
        }
    }
    out
}

/// Where the committed gallery in `dir` differs from [`markdown`], if it does.
pub fn difference(dir: &Path) -> Option<String> {
    let fresh = markdown();
    match std::fs::read_to_string(dir.join("README.md")) {
        Ok(old) if old == fresh => None,
        Ok(_) => {
            Some("  README.md: the gallery differs from what `figures --out docs/figures` writes".into())
        }
        Err(e) => Some(format!("  README.md: {e}")),
    }
}
