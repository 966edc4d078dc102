//! Figs. 3-4: the plan-view section and the volume of the wrist's reachable workspace, on one
//! convergence ladder (the membership survey that checks the volume is in `membership.rs`).

use workspace_sweep::figure::{
    Column, Dash, Figure, FigureContext, FigureError, Headline, Marker, Plot, Resolution, Series, Shape,
    Table, Value,
};

use super::{compute_err, design};
use crate::chain::SerialChain;
use crate::workspace::{self, Convergence, ConvergenceRow, Torso, Workspace, WorkspaceSpec};
use workspace_sweep::voxel::OccupancyGrid;

/// The figures' sweep of `samples` joint samples on a ladder of `levels` voxel sizes from
/// `coarsest` (m), with the section at z = 0.
pub(super) fn workspace_spec(torso: Torso, samples: usize, coarsest: f64, levels: usize) -> WorkspaceSpec {
    WorkspaceSpec { samples, coarsest_voxel_m: coarsest, levels, torso, section_z_m: 0.0 }
}

pub(super) fn run_plan(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    let samples = ctx.resolution.pick(200_000, 4_000_000);
    let (counts, coarsest, levels) = volume_ladder(ctx.resolution);
    // The volume ladder's counts below the plan's, then the plan's: at full resolution a prefix
    // of the volume figure's counts, so that the two figures share one sweep.
    let counts: Vec<usize> = counts.iter().copied().take_while(|&c| c < samples).chain([samples]).collect();
    with_chain!(d, |chain| {
        let spec = workspace_spec(d.torso, samples, coarsest, levels);
        with_ladder(&chain, &spec, &counts, |_, w| plan_figure(w, &spec))?
    })
}

/// The voxel level of the volume ladder that the plan figure cuts: 0.02 m at full resolution,
/// 0.04 m for the snapshot.
const PLAN_LEVEL: usize = 1;

fn plan_figure(w: &Workspace, spec: &WorkspaceSpec) -> Result<Figure, FigureError> {
    let voxel = w.free.get(PLAN_LEVEL).map_or(f64::NAN, OccupancyGrid::size);
    let mut table = Table::new(vec![
        Column::new("x", "m", 3),
        Column::new("y", "m", 3),
        Column::new("with_torso", "1", 0),
    ]);
    for (x, y, t) in workspace::plan_section(w, PLAN_LEVEL, spec.section_z_m) {
        table.push(vec![x.into(), y.into(), Value::Int(i64::from(t))])?;
    }
    let t = spec.torso;
    let outline = (0..=48)
        .map(|k| {
            let a = core::f64::consts::TAU * k as f64 / 48.0;
            (t.centre_x_m + t.semi_axis_x_m * a.cos(), t.centre_y_m + t.semi_axis_y_m * a.sin())
        })
        .collect();
    let in_section = (t.z_min_m..=t.z_max_m).contains(&spec.section_z_m);
    let mut shapes = Vec::new();
    if in_section {
        shapes.push(Shape {
            color: Some(2),
            width: 2.0,
            ..Shape::polygon("torso (assumed elliptic cylinder)", outline)
        });
    }
    shapes.push(Shape {
        marker: Some(Marker::Star),
        color: Some(4),
        ..Shape::polyline("inner shoulder joint (base origin)", vec![(0.0, 0.0)])
    });
    let plot = Plot {
        shapes,
        ..Plot::new(
            &format!("Wrist workspace, section z = {:.2} m (plan view)", spec.section_z_m),
            "x (m)",
            "y (m)",
            vec![
                Series::points("reachable only if the torso is ignored", 0, 1, Marker::Dot)
                    .only(2, Value::Int(0))
                    .colored(7),
                Series::points("reachable clear of the torso", 0, 1, Marker::Dot)
                    .only(2, Value::Int(1))
                    .colored(0),
            ],
        )
        .equal()
    };
    let e = w.bbox_free.extent();
    let note = format!("{} samples, voxel {voxel} m", w.samples);
    let headlines = vec![
        Headline::new("bounding box x extent", e.x, "m", &note),
        Headline::new("bounding box y extent", e.y, "m", &note),
        Headline::new("bounding box z extent", e.z, "m", &note),
        Headline::new("bounding box x max", w.bbox_free.max.x, "m", "reach 0.11 + 0.27 + 0.23 m along +x"),
        Headline::new("samples clear of the torso", w.clear as f64 / w.samples as f64, "1", &note),
    ];
    Ok(Figure { table, plot: Some(plot), headlines })
}

/// The voxel ladder of the volume figure by resolution: the sample counts, the coarsest voxel
/// side (m) and the number of sizes (each half the last).
fn volume_ladder(resolution: Resolution) -> (&'static [usize], f64, usize) {
    match resolution {
        Resolution::Snapshot => (&[25_000, 50_000, 100_000], 0.08, 2),
        Resolution::Full => (&[1_000_000, 2_000_000, 4_000_000, 8_000_000, 16_000_000], 0.04, 3),
    }
}

pub(super) fn run_volume(ctx: &FigureContext) -> Result<Figure, FigureError> {
    let d = design(ctx)?;
    let (counts, coarsest, levels) = volume_ladder(ctx.resolution);
    with_chain!(d, |chain| {
        volume_figure(&chain, &workspace_spec(d.torso, 1, coarsest, levels), counts, ctx.resolution)
    })
}

/// The convergence ladder `f` is given: its rows at `counts` and its workspace at the last count.
/// A ladder whose counts so far are a prefix of `counts` is grown on from the memo
/// ([`LADDER`]); any other starts afresh. Growing is exact (`workspace::Convergence`), so the
/// memo changes no number, only the time: the plan figure's sweep is the first quarter of the
/// volume figure's.
fn with_ladder<const N: usize, T>(
    chain: &SerialChain<N>,
    spec: &WorkspaceSpec,
    counts: &[usize],
    f: impl FnOnce(&[ConvergenceRow], &Workspace) -> T,
) -> Result<T, FigureError> {
    let key = (chain.to_spec(), WorkspaceSpec { samples: 1, ..*spec });
    let cached = LADDER
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .take()
        .filter(|(k, _)| *k == key)
        .and_then(|(_, ladder)| ladder.downcast::<Convergence<N>>().ok())
        .filter(|ladder| counts.starts_with(ladder.counts()));
    let mut ladder = match cached {
        Some(ladder) => *ladder,
        None => Convergence::new(chain, spec).map_err(compute_err)?,
    };
    for &n in &counts[ladder.counts().len()..] {
        ladder.grow_to(n).map_err(compute_err)?;
    }
    let out = f(ladder.rows(), ladder.workspace());
    *LADDER.lock().unwrap_or_else(std::sync::PoisonError::into_inner) = Some((key, Box::new(ladder)));
    Ok(out)
}

/// The last convergence ladder of this process, with its chain and spec: the plan and volume
/// figures run one after the other on one ladder.
static LADDER: std::sync::Mutex<Option<LadderEntry>> = std::sync::Mutex::new(None);

/// A ladder ([`workspace::Convergence`] of some chain length) with what it sweeps.
type LadderEntry = ((crate::chain::ChainSpec, WorkspaceSpec), Box<dyn std::any::Any + Send>);

fn volume_figure<const N: usize>(
    chain: &SerialChain<N>,
    spec: &WorkspaceSpec,
    counts: &[usize],
    resolution: Resolution,
) -> Result<Figure, FigureError> {
    // The ladder's sweeps and the membership survey are independent pure functions: side by
    // side, the survey's few uneven chunks (a point outside tries every start) overlap the
    // ladder's many even ones instead of idling a core at the end.
    let (rows, mc) = rayon::join(
        || with_ladder(chain, spec, counts, |rows, _| rows.to_vec()),
        || super::membership::survey(chain, spec, resolution),
    );
    let (rows, mc) = (rows?, mc?);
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
    // One colour and marker per voxel size; without the torso solid, with it dashed.
    const MARKS: [Marker; 6] = [
        Marker::Circle,
        Marker::Square,
        Marker::TriangleUp,
        Marker::Diamond,
        Marker::TriangleDown,
        Marker::Plus,
    ];
    let series = sizes
        .iter()
        .enumerate()
        .flat_map(|(k, &h)| {
            let m = MARKS[k % MARKS.len()];
            [
                Series::line(&format!("no torso, voxel {h} m"), 0, 2)
                    .only(1, Value::Num(h))
                    .marked(m)
                    .colored(k),
                Series::line(&format!("with torso, voxel {h} m"), 0, 3)
                    .only(1, Value::Num(h))
                    .marked(m)
                    .colored(k)
                    .dashed(Dash::Dashed),
            ]
        })
        .collect();
    let plot =
        Plot::new("Wrist workspace volume: convergence", "joint samples", "volume (m^3)", series).log_x();
    let mut headlines = volume_headlines(&rows, counts);
    headlines.extend(super::membership::monte_carlo_headlines(&mc));
    headlines.extend(fit_headlines(&rows, counts));
    Ok(Figure { table, plot: Some(plot), headlines })
}

/// The headlines of the volume figure: the converged voxel volume.
fn volume_headlines(rows: &[workspace::ConvergenceRow], counts: &[usize]) -> Vec<Headline> {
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
    headlines
}

/// `V0` of `V(h) = V0 + a h + b h²` through the three coarsest voxel sizes at `n` samples
/// (Lagrange interpolation at h = 0), without and with the torso.
fn quadratic_fit(rows: &[workspace::ConvergenceRow], n: usize) -> Option<(f64, f64)> {
    let at: Vec<&workspace::ConvergenceRow> = rows.iter().filter(|r| r.samples == n).take(3).collect();
    let [a, b, c] = at.as_slice() else { return None };
    let h = [a.voxel_m, b.voxel_m, c.voxel_m];
    let w = |i: usize| (0..3).filter(|&j| j != i).map(|j| h[j] / (h[j] - h[i])).product::<f64>();
    let fit = |v: [f64; 3]| (0..3).map(|i| w(i) * v[i]).sum::<f64>();
    let v0 = fit([a.volume_free_m3, b.volume_free_m3, c.volume_free_m3]);
    let v0t = fit([a.volume_torso_m3, b.volume_torso_m3, c.volume_torso_m3]);
    (v0.is_finite() && v0t.is_finite()).then_some((v0, v0t))
}

/// The voxel extrapolation to h -> 0 (fitting the h and h² terms) at the largest sample count,
/// with its change from half the samples: the fit is a cross-check of the Monte-Carlo volume
/// only where that change is small.
fn fit_headlines(rows: &[workspace::ConvergenceRow], counts: &[usize]) -> Vec<Headline> {
    let n = counts.last().copied().unwrap_or(1);
    let (Some((v0, v0t)), Some((p0, p0t))) = (quadratic_fit(rows, n), quadratic_fit(rows, n / 2)) else {
        return Vec::new();
    };
    let sizes: Vec<String> =
        rows.iter().filter(|r| r.samples == n).take(3).map(|r| format!("{}", r.voxel_m)).collect();
    let note = |v: f64, p: f64, name: &str| {
        let change = (v - p).abs() / v.abs().max(1e-300);
        let verdict = if change < 0.01 {
            "converged in the sample count to 1%: a cross-check of the Monte-Carlo volume".to_string()
        } else {
            format!(
                "NOT converged in the sample count ({:.1}% from {} samples: the finest voxels are still \
                 being filled, which lowers V at the finest h and drags V0 down), so it is no cross-check \
                 of the Monte-Carlo volume {name}",
                100.0 * change,
                n / 2
            )
        };
        format!("V0 + a h + b h^2 through h = {} m at {n} samples; {verdict}", sizes.join(", "))
    };
    let change_note = format!("V0 at {n} samples minus V0 at {} samples", n / 2);
    vec![
        Headline::new(
            "workspace volume without torso, voxel fit h -> 0 (h and h^2 terms)",
            v0,
            "m^3",
            &note(v0, p0, "without the torso"),
        ),
        Headline::new(
            "workspace volume with torso, voxel fit h -> 0 (h and h^2 terms)",
            v0t,
            "m^3",
            &note(v0t, p0t, "with the torso"),
        ),
        Headline::new(
            "change of the voxel fit without torso when the samples double",
            v0 - p0,
            "m^3",
            &change_note,
        ),
        Headline::new(
            "change of the voxel fit with torso when the samples double",
            v0t - p0t,
            "m^3",
            &change_note,
        ),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_voxel_fit_is_exact_for_a_quadratic_in_h() {
        let v = |h: f64| 0.5 + 2.0 * h + 30.0 * h * h;
        let row = |n, h: f64| workspace::ConvergenceRow {
            samples: n,
            voxel_m: h,
            volume_free_m3: v(h),
            volume_torso_m3: 0.8 * v(h),
        };
        let rows: Vec<_> = [4, 8].iter().flat_map(|&n| [0.04, 0.02, 0.01].map(|h| row(n, h))).collect();
        let (v0, v0t) = quadratic_fit(&rows, 8).unwrap();
        assert!((v0 - 0.5).abs() < 1e-12 && (v0t - 0.4).abs() < 1e-12, "{v0} {v0t}");
        assert!(quadratic_fit(&rows[..2], 4).is_none());
        let heads = fit_headlines(&rows, &[4, 8]);
        assert_eq!(heads.len(), 4);
        assert!(heads[0].note.contains("converged in the sample count") && heads[2].value.abs() < 1e-12);
    }

    /// The memo changes no number: a ladder grown on from the memo gives the rows of one
    /// convergence table and the workspace of one sweep, and a plan figure through it is the
    /// plan of a direct sweep.
    #[test]
    fn the_ladder_memo_is_exact() {
        let (arm, torso) = (crate::korayem::arm(), crate::korayem::torso());
        let spec = workspace_spec(torso, 3_000, 0.16, 2);
        let first = with_ladder(&arm, &spec, &[500, 3_000], |_, w| plan_figure(w, &spec)).unwrap().unwrap();
        let direct = workspace::sweep(&arm, &spec).unwrap();
        assert_eq!(first.table.rows, plan_figure(&direct, &spec).unwrap().table.rows);
        let counts = [500, 3_000, 8_000];
        let (rows, w) = with_ladder(&arm, &spec, &counts, |r, w| (r.to_vec(), w.clone())).unwrap();
        assert_eq!(rows, workspace::convergence(&arm, &spec, &counts).unwrap());
        assert_eq!(w, workspace::sweep(&arm, &WorkspaceSpec { samples: 8_000, ..spec }).unwrap());
        // Counts that do not extend the memo's start afresh.
        let rows = with_ladder(&arm, &spec, &[2_000], |r, _| r.to_vec()).unwrap();
        assert_eq!(rows, workspace::convergence(&arm, &spec, &[2_000]).unwrap());
    }
}
