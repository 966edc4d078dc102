//! The figures of this crate's paper, registered for `cargo xtask figures`.
//!
//! | id | paper | what |
//! |---|---|---|
//! | `lenarcic_fig6` | Fig. 6 | minimum over the workspace of δ_F, δ_A, δ_R (Eqs. 20-22) against φ_R0 |
//! | `lenarcic_fig7` | Fig. 7 | l_imin, l_imax and o_i (Eq. 23), i = 0..3, against φ_R0 |
//! | `lenarcic_fig8` | Fig. 8 | minimum leg distances L_ij and L_i0 (Eqs. 25-30) against φ_R0 |
//! | `lenarcic_dk_counts` | Sec. 5 text | real assemblies and assemblies in the workspace over random workspace poses |
//!
//! Every figure runs on the user's design (`--design FILE`, a TOML/JSON [`Design`]); Figs. 6-8
//! replace its φ_R0 by each swept value, and the headlines are at the design's own φ_R0 (the
//! paper's -π/3 by default).

use core::f64::consts::FRAC_PI_2;
use std::sync::{Arc, Mutex};
use workspace_sweep::figure::{
    Column, Dash, Figure, FigureContext, FigureError, FigureSpec, Guide, Headline, Marker, Panel, Plot,
    Resolution, Series, Table, Value,
};
use workspace_sweep::sweep::{design_sweep, linspace};

use kin_core::input::count;

use crate::design::{Design, Mechanism};
use crate::jacobian::CentralLeg;
use crate::survey::{NaiveClampSurvey, SingularityMargin, WorkspaceSurvey};
use crate::workspace::WorkspaceGrid;

/// Every figure of this crate, in the order `cargo xtask figures --list` shows them.
pub fn figures() -> Vec<FigureSpec> {
    vec![
        FigureSpec {
            id: "lenarcic_fig6",
            paper: "Lenarčič et al., Fig. 6",
            description: "minimum over the workspace of the sensitivity norms delta_F, delta_A, delta_R (Eqs. 20-22) vs phi_R0",
            run: fig6,
        },
        FigureSpec {
            id: "lenarcic_fig7",
            paper: "Lenarčič et al., Fig. 7",
            description: "minimum and maximum leg lengths and overlap o_i = 2 l_imin - l_imax (Eq. 23) vs phi_R0",
            run: fig7,
        },
        FigureSpec {
            id: "lenarcic_fig8",
            paper: "Lenarčič et al., Fig. 8",
            description: "minimum distances between outer legs and between outer legs and the central leg (Eqs. 25-30) vs phi_R0",
            run: fig8,
        },
        FigureSpec {
            id: "lenarcic_dk_counts",
            paper: "Lenarčič et al., Sec. 5 (eight assemblies, one in the workspace)",
            description: "direct kinematics over random workspace poses: real assemblies, assemblies inside the workspace",
            run: dk_counts,
        },
    ]
}

/// The number of φ_R0 values of Figs. 6-8 at full resolution: 2° steps over [-π/2, 0].
pub const FULL_PHI_R0_VALUES: usize = 46;

/// The workspace grid of Figs. 6-8 at full resolution: 25 inclinations x 64 azimuths x 64
/// rotations = 102 400 orientations per φ_R0.
pub fn full_grid() -> WorkspaceGrid {
    WorkspaceGrid::from_valid_counts(25, 64, 64)
}

fn snapshot_grid() -> WorkspaceGrid {
    WorkspaceGrid::from_valid_counts(6, 12, 6)
}

fn mechanism(ctx: &FigureContext, design: &Design) -> Result<Mechanism, FigureError> {
    design.build().map_err(|e| FigureError::Design {
        path: ctx.design.as_ref().map_or_else(|| "(paper design)".into(), |d| d.path.clone()),
        message: e.to_string(),
    })
}

/// The φ_R0 sweep of Figs. 6-8: surveys of the design at each φ_R0, plus the design's own.
struct PhiR0Sweep {
    rows: Vec<(f64, WorkspaceSurvey)>,
    at_design: WorkspaceSurvey,
    /// σ_min(J) over the workspace at the design's φ_R0, J as printed (l0 fixed) and total.
    margins: [SingularityMargin; 2],
    /// Fig. 8 by the naive reading of Eqs. (28)-(29), at the design's φ_R0.
    naive: NaiveClampSurvey,
    design: Design,
}

/// The most φ_R0 values of [`phi_r0_sweep`] (a quarter degree apart over [-π/2, 0]).
pub const MAX_PHI_R0_VALUES: usize = 361;

/// The most poses of one [`phi_r0_sweep`] (values times grid size): 2^23, 1.8 times the full
/// resolution of Figs. 6-8 (46 x 102 400).
pub const MAX_SWEEP_POSES: usize = 1 << 23;

/// Surveys the workspace of `design` over `grid` at `n_values` evenly spaced φ_R0 from -π/2 to 0
/// (both included), in order; each survey is parallel inside, so the result is thread-count free.
///
/// Errors: `n_values` outside [2, [`MAX_PHI_R0_VALUES`]], `n_values * grid.len()` above
/// [`MAX_SWEEP_POSES`], or a design that does not build at some φ_R0.
pub fn phi_r0_sweep(
    design: &Design,
    grid: &WorkspaceGrid,
    n_values: usize,
) -> crate::Result<Vec<(f64, WorkspaceSurvey)>> {
    count("phi_R0 values", n_values, 2, MAX_PHI_R0_VALUES)?;
    count("phi_R0 sweep poses", n_values.saturating_mul(grid.len()), 1, MAX_SWEEP_POSES)?;
    let values = linspace(-FRAC_PI_2, 0.0, n_values)?;
    let mechanisms =
        values.iter().map(|&v| design.with_phi_r0(v).build()).collect::<crate::Result<Vec<_>>>()?;
    Ok(design_sweep(&mechanisms, |m| (m.phi_r0(), m.survey(grid))))
}

/// The last φ_R0 sweep, keyed by design and resolution: Figs. 6-8 share one sweep when the
/// xtask runs them one after another (a pure memo: the same key always gives the same sweep).
static LAST_SWEEP: Mutex<Option<(Design, bool, Arc<PhiR0Sweep>)>> = Mutex::new(None);

fn sweep(ctx: &FigureContext) -> Result<Arc<PhiR0Sweep>, FigureError> {
    let design: Design = ctx.design_or(Design::default)?;
    let m = mechanism(ctx, &design)?;
    let full = ctx.resolution == Resolution::Full;
    if let Ok(guard) = LAST_SWEEP.lock()
        && let Some((d, f, sw)) = guard.as_ref()
        && *d == design
        && *f == full
    {
        return Ok(Arc::clone(sw));
    }
    let grid = ctx.resolution.pick(snapshot_grid(), full_grid());
    let n = ctx.resolution.pick(10, FULL_PHI_R0_VALUES);
    let rows = phi_r0_sweep(&design, &grid, n).map_err(FigureError::compute)?;
    let margin = |form| m.singularity_margin(&grid, form).map_err(FigureError::compute);
    let margins = [margin(CentralLeg::Fixed)?, margin(CentralLeg::ControlLaw)?];
    let naive = m.naive_clamp_survey(&grid);
    let sw = Arc::new(PhiR0Sweep { rows, at_design: m.survey(&grid), margins, naive, design });
    if let Ok(mut guard) = LAST_SWEEP.lock() {
        *guard = Some((design, full, Arc::clone(&sw)));
    }
    Ok(sw)
}

fn line(label: &str, x: usize, y: usize) -> Series {
    Series::line(label, x, y)
}

/// The looks of up to four near-identical curves (legs): each its colour, dash and marker, so
/// that a curve under another still shows.
const LOOKS: [(Dash, Option<Marker>); 4] = [
    (Dash::Solid, None),
    (Dash::Dashed, Some(Marker::Circle)),
    (Dash::Dotted, Some(Marker::Square)),
    (Dash::DashDot, Some(Marker::TriangleUp)),
];

fn styled(s: Series, k: usize) -> Series {
    let (dash, marker) = LOOKS[k % LOOKS.len()];
    let s = s.dashed(dash).colored(k);
    match marker {
        Some(m) => s.marked(m),
        None => s,
    }
}

/// The x axis label of the φ_R0 sweeps.
const PHI_R0_AXIS: &str = "φ_{R0} (rad)";

/// The design's φ_R0 marked on a φ_R0 sweep, and the paper's where the design's differs.
fn phi_r0_guides(design: &Design) -> Vec<Guide> {
    let paper = -core::f64::consts::FRAC_PI_3;
    if (design.phi_r0_rad - paper).abs() < 1e-12 {
        vec![Guide::at_x(paper, "design φ_{R0} = −π/3")]
    } else {
        vec![
            Guide::at_x(design.phi_r0_rad, &format!("design φ_{{R0}} = {:.3}", design.phi_r0_rad)),
            Guide::at_x(paper, "paper's φ_{R0} = −π/3"),
        ]
    }
}

fn table_of(
    columns: &[(&str, &str)],
    rows: &[(f64, WorkspaceSurvey)],
    f: impl Fn(&WorkspaceSurvey) -> Vec<f64>,
) -> Result<Table, FigureError> {
    let mut cols = vec![Column::new("phi_R0", "rad", 4)];
    cols.extend(columns.iter().map(|(n, u)| Column::new(n, u, 4)));
    let mut t = Table::new(cols);
    for (phi_r0, s) in rows {
        let mut row: Vec<Value> = vec![(*phi_r0).into()];
        row.extend(f(s).into_iter().map(Value::from));
        t.push(row)?;
    }
    Ok(t)
}

const PAPER_PHI_R0: &str = "Sec. 5: the paper's choice phi_R0 = -pi/3";

fn fig6(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let sw = sweep(ctx)?;
    let cols = [
        ("delta_F", "h/rad"),
        ("delta_A", "h/rad"),
        ("delta_R", "h/rad"),
        ("delta_F_total", "h/rad"),
        ("delta_A_total", "h/rad"),
        ("delta_R_total", "h/rad"),
    ];
    let h = sw.design.h;
    let table = table_of(&cols, &sw.rows, |s| {
        let (a, b) = (s.min_norms.to_array(), s.min_norms_total.to_array());
        [a, b].concat().into_iter().map(|v| v / h).collect()
    })?;
    let (arg, max) = sw
        .rows
        .iter()
        .map(|(p, s)| (*p, s.min_norms.delta_r / h))
        .fold((0.0, f64::NEG_INFINITY), |a, b| if b.1 > a.1 { b } else { a });
    let n = sw.at_design.min_norms;
    let series =
        [("δ_F", 1), ("δ_A", 2), ("δ_R", 3)].iter().enumerate().map(|(k, (l, c))| styled(line(l, 0, *c), k));
    let mut plot = Plot::new(
        "Fig. 6: sensitivity norms (Eqs. 20-22), minimum over the workspace",
        PHI_R0_AXIS,
        "minimum over the workspace (h/rad)",
        series.collect(),
    );
    plot.guides = phi_r0_guides(&sw.design);
    let note = "l0 held fixed as Eqs. (16)-(18) print; the *_total columns include l0(phi)";
    let headlines = vec![
        Headline::new("min delta_F at design phi_R0", n.delta_f / h, "h/rad", note),
        Headline::new("min delta_A at design phi_R0", n.delta_a / h, "h/rad", note),
        Headline::new("min delta_R at design phi_R0", n.delta_r / h, "h/rad", note),
        Headline::new(
            "phi_R0 of the largest min delta_R",
            arg,
            "rad",
            "over the swept values; see docs/errata.md",
        )
        .with_paper(-core::f64::consts::PI / 8.0, "Sec. 4: 'the maximum is at about phi_R0 = -pi/8'"),
        Headline::new("largest min delta_R", max, "h/rad", ""),
        Headline::new("design phi_R0", sw.design.phi_r0_rad, "rad", "")
            .with_paper(-core::f64::consts::PI / 3.0, PAPER_PHI_R0),
    ];
    let mut headlines = headlines;
    for (margin, form) in sw.margins.iter().zip(["l0 fixed", "total"]) {
        headlines.extend(margin_headlines(margin, form, h));
    }
    Ok(Figure { table, plot: Some(plot), headlines })
}

/// σ_min(J) over the workspace and its pose, for one form of J.
fn margin_headlines(margin: &SingularityMargin, form: &str, h: f64) -> Vec<Headline> {
    let at = format!("at the pose of the smallest sigma_min(J), J {form}");
    vec![
        Headline::new(
            &format!("min sigma_min(J) over the workspace, J {form}, at design phi_R0"),
            margin.sigma_min / h,
            "h/rad",
            "Sec. 6: 'doesn't suffer from singularities inside the imposed workspace'",
        ),
        Headline::new(&format!("phi_F {at}"), margin.at.phi_f, "rad", ""),
        Headline::new(&format!("phi_A {at}"), margin.at.phi_a, "rad", ""),
        Headline::new(&format!("phi_R {at}"), margin.at.phi_r, "rad", ""),
    ]
}

fn fig7(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let sw = sweep(ctx)?;
    let h = sw.design.h;
    let names: Vec<(String, &str)> = (0..4)
        .flat_map(|i| [(format!("l{i}_min"), "h"), (format!("l{i}_max"), "h"), (format!("o{i}"), "h")])
        .collect();
    let cols: Vec<(&str, &str)> = names.iter().map(|(n, u)| (n.as_str(), *u)).collect();
    let table = table_of(&cols, &sw.rows, |s| {
        let o = s.overlap();
        (0..4).flat_map(|i| [s.leg_min[i] / h, s.leg_max[i] / h, o[i] / h]).collect()
    })?;
    // Small multiples: one panel per quantity, the four legs in each (legs 1-3 nearly coincide).
    let series = (0..3)
        .flat_map(|q| {
            (0..4).map(move |i| {
                let name = if i == 0 { "leg 0 (central)".to_string() } else { format!("leg {i}") };
                styled(line(&name, 0, 1 + 3 * i + q), i).in_panel(q)
            })
        })
        .collect();
    let mut plot = Plot::new(
        "Fig. 7: leg lengths and overlap (Eq. 23) over the workspace",
        PHI_R0_AXIS,
        "length (h)",
        series,
    );
    plot.panels = ["shortest, l_{i min}", "longest, l_{i max}", "overlap o_i = 2 l_{i min} − l_{i max}"]
        .iter()
        .map(|t| Panel { title: (*t).into(), x_label: PHI_R0_AXIS.into(), y_label: "length (h)".into() })
        .collect();
    plot.guides = phi_r0_guides(&sw.design);
    let s = sw.at_design;
    let o = s.overlap();
    let mut headlines = Vec::new();
    for (i, ((lo, hi), o)) in s.leg_min.iter().zip(s.leg_max).zip(o).enumerate() {
        let note = if i == 0 {
            "Eqs. (5)-(6): constant"
        } else {
            "the legs differ slightly (Euler phi_R workspace)"
        };
        headlines.push(Headline::new(&format!("l{i}min at design phi_R0"), lo / h, "h", note));
        headlines.push(Headline::new(&format!("l{i}max at design phi_R0"), hi / h, "h", note));
        headlines.push(Headline::new(&format!("o{i} at design phi_R0"), o / h, "h", "Eq. (23)"));
    }
    Ok(Figure { table, plot: Some(plot), headlines })
}

const DISTANCE_NAMES: [&str; 9] =
    ["L12", "L13", "L23", "L10_lower", "L20_lower", "L30_lower", "L10_upper", "L20_upper", "L30_upper"];

fn fig8(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let sw = sweep(ctx)?;
    let h = sw.design.h;
    let cols: Vec<(&str, &str)> = DISTANCE_NAMES.iter().map(|n| (*n, "h")).collect();
    let table = table_of(&cols, &sw.rows, |s| s.min_distances.iter().map(|v| v / h).collect())?;
    // Small multiples: outer legs against each other, and each outer leg against the central
    // leg's lower and upper part; three near-identical curves per panel.
    let labels = ["L_{12}", "L_{13}", "L_{23}", "L_{10}", "L_{20}", "L_{30}", "L_{10}", "L_{20}", "L_{30}"];
    let series =
        labels.iter().enumerate().map(|(k, l)| styled(line(l, 0, k + 1), k % 3).in_panel(k / 3)).collect();
    let mut plot =
        Plot::new("Fig. 8: minimum distances between legs (Eqs. 25-30)", PHI_R0_AXIS, "distance (h)", series);
    plot.panels = ["outer legs, L_{ij}", "outer to central, lower part", "outer to central, upper part"]
        .iter()
        .map(|t| Panel { title: (*t).into(), x_label: PHI_R0_AXIS.into(), y_label: "distance (h)".into() })
        .collect();
    plot.guides = phi_r0_guides(&sw.design);
    let mut headlines: Vec<Headline> = DISTANCE_NAMES
        .iter()
        .zip(sw.at_design.min_distances)
        .map(|(n, v)| {
            Headline::new(
                &format!("min {n} at design phi_R0"),
                v / h,
                "h",
                "segment distance (collision crate)",
            )
        })
        .collect();
    let naive_note = "Eqs. (28)-(29) read literally, each parameter clamped on its own (docs/errata.md)";
    for (k, n) in DISTANCE_NAMES.iter().enumerate() {
        headlines.push(Headline::new(
            &format!("min {n} at design phi_R0, naive clamp"),
            sw.naive.min_naive[k] / h,
            "h",
            naive_note,
        ));
        headlines.push(Headline::new(
            &format!("largest naive-clamp error of {n} over the workspace"),
            sw.naive.max_error[k] / h,
            "h",
            naive_note,
        ));
    }
    Ok(Figure { table, plot: Some(plot), headlines })
}

fn dk_counts(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let design: Design = ctx.design_or(Design::default)?;
    let m = mechanism(ctx, &design)?;
    let n = ctx.resolution.pick(200, 20_000);
    let tally = crate::direct::tally_workspace(&m, n, 2026).map_err(FigureError::compute)?;
    let mut table = Table::new(vec![
        Column::new("real_assemblies", "1", 0),
        Column::new("poses", "1", 0),
        Column::new("none_in_workspace", "1", 0),
        Column::new("one_in_workspace", "1", 0),
        Column::new("several_in_workspace", "1", 0),
    ]);
    for (k, c) in tally.by_real.iter().enumerate() {
        if c.total() > 0 {
            table.push(vec![k.into(), c.total().into(), c.none.into(), c.one.into(), c.several.into()])?;
        }
    }
    let unique = tally.one_in_workspace();
    let max_real = tally.by_real.iter().rposition(|c| c.total() > 0).unwrap_or(0);
    let headlines = vec![
        Headline::new("poses", n as f64, "1", "seeded random workspace poses (seed 2026)"),
        Headline::new("largest number of real assemblies", max_real as f64, "1", "").with_paper(
            8.0,
            "Sec. 5: 'eight assemblies of legs of the same lengths' (the complex count included)",
        ),
        Headline::new(
            "fraction with exactly one assembly in the workspace",
            unique as f64 / n as f64,
            "1",
            "",
        )
        .with_paper(1.0, "Sec. 5: 'we can find only one solution'"),
        Headline::new(
            "fraction whose own pose is among the solutions",
            tally.found as f64 / n as f64,
            "1",
            "completeness",
        ),
        Headline::new("failed solves", tally.errors as f64, "1", ""),
    ];
    Ok(Figure { table, plot: None, headlines })
}
