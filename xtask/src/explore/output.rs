//! Writing an exploration's outputs into its staging folder, and renaming it into place.

use std::path::Path;

use workspace_sweep::explore::report::{Outcome, design_files, designs_csv, pareto_csv, summary};
use workspace_sweep::explore::shard::{header_line, record_line};
use workspace_sweep::explore::{Record, Shard, Space};
use workspace_sweep::figure::{
    Column, Figure, FigureContext, FigureError, FigureSpec, Plot, Series, SeriesStyle, Table, Value,
};

use super::RECORDS;

fn write(path: &Path, text: &str) -> Result<(), String> {
    crate::output::write_staged(path, text.as_bytes()).map_err(|e| e.to_string())
}

/// The output folder `out` stands for, checked before any work ([`crate::output::out_dir`]).
pub fn target(out: &Path) -> Result<std::path::PathBuf, String> {
    crate::output::out_dir(out).map_err(|e| e.to_string())
}

/// An empty staging folder `stage` (an unfinished run's is deleted first: the caller has
/// checked it is a folder of explore's).
pub fn fresh_stage(stage: &Path) -> Result<(), String> {
    if std::fs::symlink_metadata(stage).is_ok() {
        crate::output::discard_dir(stage).map_err(|e| e.to_string())?;
    }
    std::fs::create_dir_all(stage).map_err(|e| format!("cannot create {}: {e}", stage.display()))
}

/// A progress bar on standard error: designs evaluated of those to do.
pub fn progress_bar(todo: usize, already: usize) -> indicatif::ProgressBar {
    let b = indicatif::ProgressBar::new(todo as u64);
    b.set_style(
        indicatif::ProgressStyle::with_template(
            "explore [{bar:40}] {pos}/{len} designs ({per_sec}, {eta}) {msg}",
        )
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    if already > 0 {
        b.set_message(format!("{already} resumed"));
    }
    b
}

/// The canonical journal: header, the paper's record, the samples in index order.
pub fn write_journal(
    stage: &Path,
    name: &str,
    text: &str,
    shard: Shard,
    paper: &Record,
    records: &[Record],
) -> Result<(), String> {
    let mut s = header_line(name, text, shard);
    s.push_str(&record_line(paper));
    records.iter().for_each(|r| s.push_str(&record_line(r)));
    write(&stage.join(RECORDS), &s)
}

/// Every output of a whole run.
pub fn write_all(stage: &Path, space: &Space, name: &str, o: &Outcome) -> Result<(), String> {
    write_journal(stage, name, &space.text, Shard::ALL, &o.paper, &o.records)?;
    write(&stage.join(name), &space.text)?;
    write(&stage.join("designs.csv"), &designs_csv(space, o))?;
    write(&stage.join("pareto.csv"), &pareto_csv(space, o))?;
    let json = serde_json::to_string_pretty(&summary(space, o)).map_err(|e| format!("summary.json: {e}"))?;
    write(&stage.join("summary.json"), &(json + "\n"))?;
    let designs = stage.join("designs");
    std::fs::create_dir_all(&designs).map_err(|e| format!("cannot create {}: {e}", designs.display()))?;
    for (file, text) in design_files(space, o) {
        write(&designs.join(file), &text)?;
    }
    plots(stage, space, o)
}

fn no_run(_: &FigureContext) -> Result<Figure, FigureError> {
    Err(FigureError::Compute("the exploration plot is drawn by the xtask, not run".into()))
}

/// `pareto.svg` (objectives 1 and 2; against the first parameter for a single objective) and
/// `pareto_A_B.svg` for the further pairs.
fn plots(stage: &Path, space: &Space, o: &Outcome) -> Result<(), String> {
    let k = space.objectives.len();
    let pairs: Vec<(Option<usize>, usize)> = if k == 1 {
        vec![(None, 0)]
    } else {
        (0..k).flat_map(|a| (a + 1..k).map(move |b| (Some(a), b))).collect()
    };
    for (n, &(a, b)) in pairs.iter().enumerate() {
        let file = if n == 0 {
            "pareto.svg".to_string()
        } else {
            format!("pareto_{}_{}.svg", a.map_or(0, |a| a + 1), b + 1)
        };
        plot_pair(&stage.join(file), space, o, a, b)?;
    }
    Ok(())
}

fn plot_pair(path: &Path, space: &Space, o: &Outcome, a: Option<usize>, b: usize) -> Result<(), String> {
    let metric = |k: usize| &space.metrics[space.objectives[k].0];
    let (x_name, x_unit) = match a {
        Some(a) => (metric(a).name.to_string(), metric(a).unit.to_string()),
        None => (space.parameters[0].path.as_str().to_string(), String::new()),
    };
    let x_of = |r: &Record| match a {
        Some(a) => r.metrics[space.objectives[a].0],
        None => r.parameters.first().copied(),
    };
    let y_of = |r: &Record| r.metrics[space.objectives[b].0];
    let mut table = Table::new(vec![
        Column::new("x", &x_unit, 6),
        Column::new("y", metric(b).unit, 6),
        Column::new("set", "", 0),
    ]);
    let mut push = |r: &Record, set: &str| -> Result<(), String> {
        if let (Some(x), Some(y)) = (x_of(r), y_of(r)) {
            table.push(vec![x.into(), y.into(), set.into()]).map_err(|e| e.to_string())?;
        }
        Ok(())
    };
    for r in o.records.iter().filter(|r| r.is_feasible()) {
        push(r, "feasible")?;
    }
    for &i in &o.front {
        push(&o.records[i], "front")?;
    }
    for r in &o.refinements {
        push(&r.record, "refined")?;
    }
    push(&o.paper, "paper")?;
    let series = ["feasible", "front", "refined", "paper"]
        .iter()
        .map(|s| Series {
            label: (*s).into(),
            x: 0,
            y: 1,
            style: SeriesStyle::Points,
            filter: Some((2, Value::from(*s))),
        })
        .collect();
    let plot = Plot {
        title: format!("{}: {} against {x_name}", space.mechanism.name, metric(b).name),
        x_label: if x_unit.is_empty() { x_name.clone() } else { format!("{x_name} ({x_unit})") },
        y_label: format!("{} ({})", metric(b).name, metric(b).unit),
        series,
        equal_axes: false,
    };
    let spec = FigureSpec {
        id: "pareto",
        mechanism: space
            .mechanism
            .name
            .parse()
            .map_err(|e: workspace_sweep::figure::UnknownMechanism| e.to_string())?,
        paper: "design exploration",
        description: "Pareto front",
        run: no_run,
    };
    crate::plot::render_svg(path, &spec, &table, &plot).map_err(|e| e.to_string())
}

/// Puts the complete staging folder in place ([`crate::output::swap_dir_into`]: the old set
/// or the new one at every moment, nothing of the user's moved or deleted).
pub fn commit(stage: &Path, out: &Path) -> Result<(), String> {
    crate::output::swap_dir_into(stage, out).map_err(|e| e.to_string())
}
