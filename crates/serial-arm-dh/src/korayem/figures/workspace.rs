//! Figs. 3-4: the plan-view section and the volume of the wrist's reachable workspace.

use workspace_sweep::figure::{
    Column, Figure, FigureContext, FigureError, Headline, Plot, Resolution, Series, SeriesStyle, Table, Value,
};

use super::{compute_err, design};
use crate::chain::SerialChain;
use crate::workspace::{self, Torso, WorkspaceSpec};

fn workspace_spec(
    ctx: &FigureContext,
    torso: Torso,
    samples: usize,
    coarsest: f64,
    levels: usize,
) -> WorkspaceSpec {
    let _ = ctx;
    WorkspaceSpec { samples, coarsest_voxel_m: coarsest, levels, torso, section_z_m: 0.0 }
}

pub(super) fn run_plan(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    let (samples, voxel) = ctx.resolution.pick((200_000, 0.04), (4_000_000, 0.02));
    with_chain!(d, |chain| plan_figure(&chain, &workspace_spec(ctx, d.torso, samples, voxel, 1)))
}

fn plan_figure<const N: usize>(chain: &SerialChain<N>, spec: &WorkspaceSpec) -> Result<Figure, FigureError> {
    let w = workspace::sweep(chain, spec).map_err(compute_err)?;
    let mut table = Table::new(vec![
        Column::new("x", "m", 3),
        Column::new("y", "m", 3),
        Column::new("with_torso", "1", 0),
    ]);
    for (x, y, t) in workspace::plan_section(&w, 0, spec.section_z_m) {
        table.push(vec![x.into(), y.into(), Value::Int(i64::from(t))])?;
    }
    let plot = Plot {
        title: format!("Wrist workspace, section z = {:.2} m (plan view)", spec.section_z_m),
        x_label: "x (m)".into(),
        y_label: "y (m)".into(),
        series: vec![
            Series {
                label: "no torso".into(),
                x: 0,
                y: 1,
                style: SeriesStyle::Points,
                filter: Some((2, Value::Int(0))),
            },
            Series {
                label: "clear of torso".into(),
                x: 0,
                y: 1,
                style: SeriesStyle::Points,
                filter: Some((2, Value::Int(1))),
            },
        ],
        equal_axes: true,
    };
    let e = w.bbox_free.extent();
    let note = format!("{} samples, voxel {} m", spec.samples, spec.free_voxel());
    let headlines = vec![
        Headline::new("bounding box x extent", e.x, "m", &note),
        Headline::new("bounding box y extent", e.y, "m", &note),
        Headline::new("bounding box z extent", e.z, "m", &note),
        Headline::new("bounding box x max", w.bbox_free.max.x, "m", "reach 0.11 + 0.27 + 0.23 m along +x"),
        Headline::new("samples clear of the torso", w.clear as f64 / w.samples as f64, "1", &note),
    ];
    Ok(Figure { table, plot: Some(plot), headlines })
}

impl WorkspaceSpec {
    fn free_voxel(&self) -> f64 {
        self.coarsest_voxel_m / f64::powi(2.0, self.levels as i32 - 1)
    }
}

pub(super) fn run_volume(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    let (counts, coarsest, levels): (Vec<usize>, f64, usize) = match ctx.resolution {
        Resolution::Snapshot => (vec![25_000, 50_000, 100_000], 0.08, 2),
        Resolution::Full => (vec![1_000_000, 2_000_000, 4_000_000, 8_000_000, 16_000_000], 0.04, 3),
    };
    with_chain!(d, |chain| volume_figure(&chain, &workspace_spec(ctx, d.torso, 1, coarsest, levels), &counts))
}

fn volume_figure<const N: usize>(
    chain: &SerialChain<N>,
    spec: &WorkspaceSpec,
    counts: &[usize],
) -> Result<Figure, FigureError> {
    let rows = workspace::convergence(chain, spec, counts).map_err(compute_err)?;
    let n_max = counts.last().copied().unwrap_or(1);
    let bbox = workspace::sweep(chain, &WorkspaceSpec { samples: n_max.min(1_000_000), levels: 1, ..*spec })
        .map_err(compute_err)?
        .bbox_free;
    let mc_points = if n_max >= 1_000_000 { 32_000 } else { 400 };
    let (mc, mc_se) = workspace::monte_carlo_volume(chain, &bbox, mc_points, 1e-9).map_err(compute_err)?;
    let mut table = Table::new(vec![
        Column::new("samples", "1", 0),
        Column::new("voxel", "m", 3),
        Column::new("volume_free", "m^3", 4),
        Column::new("volume_torso", "m^3", 4),
    ]);
    for r in &rows {
        table.push(vec![
            r.samples.into(),
            r.voxel_m.into(),
            r.volume_free_m3.into(),
            r.volume_torso_m3.into(),
        ])?;
    }
    let sizes: Vec<f64> = rows.iter().filter(|r| r.samples == counts[0]).map(|r| r.voxel_m).collect();
    let series = sizes
        .iter()
        .flat_map(|&h| {
            [
                Series {
                    label: format!("free, voxel {h} m"),
                    x: 0,
                    y: 2,
                    style: SeriesStyle::Line,
                    filter: Some((1, Value::Num(h))),
                },
                Series {
                    label: format!("torso, voxel {h} m"),
                    x: 0,
                    y: 3,
                    style: SeriesStyle::Line,
                    filter: Some((1, Value::Num(h))),
                },
            ]
        })
        .collect();
    let plot = Plot {
        title: "Wrist workspace volume: convergence".into(),
        x_label: "joint samples".into(),
        y_label: "volume (m^3)".into(),
        series,
        equal_axes: false,
    };
    let headlines = volume_headlines(&rows, counts, (mc, mc_se, mc_points));
    Ok(Figure { table, plot: Some(plot), headlines })
}

/// The headlines of the volume figure: the converged voxel volume, the Monte-Carlo estimate
/// `(volume, standard error, points)` and the Richardson extrapolation.
fn volume_headlines(
    rows: &[workspace::ConvergenceRow],
    counts: &[usize],
    (mc, mc_se, mc_points): (f64, f64, usize),
) -> Vec<Headline> {
    let n_max = counts.last().copied().unwrap_or(1);
    let mut headlines = Vec::new();
    match workspace::converged_volume(rows, 0.01) {
        Some((h, vf, vt, cf, ct)) => {
            let note = format!(
                "voxel {h} m at {} samples; doubling the samples changed it by {:.2}% (free) and {:.2}% (torso); \
                 a voxel volume overestimates by a boundary layer of order h x area",
                counts.last().copied().unwrap_or(0),
                100.0 * cf,
                100.0 * ct
            );
            headlines.push(Headline::new("workspace volume without torso", vf, "m^3", &note));
            headlines.push(Headline::new("workspace volume with torso", vt, "m^3", &note));
        }
        None => headlines.push(Headline::new(
            "workspace volume converged",
            0.0,
            "1",
            "no voxel size converged to 1% at these sample counts: no volume is quoted",
        )),
    }
    headlines.push(Headline::new(
        "workspace volume without torso, Monte-Carlo through the IK",
        mc,
        "m^3",
        &format!("{mc_points} Halton points of the bounding box, standard error {mc_se:.4} m^3; errs low where the IK misses"),
    ));
    let top: Vec<&workspace::ConvergenceRow> = rows.iter().filter(|r| r.samples == n_max).collect();
    if let [coarse, fine, ..] = top.as_slice() {
        headlines.push(Headline::new(
            "workspace volume without torso, Richardson h -> 0 from the two coarsest voxels",
            2.0 * fine.volume_free_m3 - coarse.volume_free_m3,
            "m^3",
            &format!(
                "2 V({}) - V({}) at {n_max} samples, assuming an O(h) boundary layer",
                fine.voxel_m, coarse.voxel_m
            ),
        ));
    }
    headlines
}
