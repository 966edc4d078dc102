//! Writing an exploration's outputs into its staging folder, and renaming it into place.

use std::path::Path;

use workspace_sweep::explore::report::{Outcome, design_files, designs_csv, pareto_csv, summary};
use workspace_sweep::explore::shard::{header_line, record_line};
use workspace_sweep::explore::space::Direction;
use workspace_sweep::explore::{Record, Shard, Space};
use workspace_sweep::figure::{Column, Marker, Plot, Series, SeriesStyle, Table};

use crate::error::{Result, XtaskError};
use crate::plot::Caption;

use super::RECORDS;

fn write(path: &Path, text: &str) -> Result<()> {
    crate::output::write_staged(path, text.as_bytes())
}

/// The output folder `out` stands for, checked before any work ([`crate::output::out_dir`]).
pub fn target(out: &Path) -> Result<std::path::PathBuf> {
    crate::output::out_dir(out)
}

/// An empty staging folder `stage` (an unfinished run's is deleted first: the caller has
/// checked it is a folder of explore's).
pub fn fresh_stage(stage: &Path) -> Result<()> {
    if std::fs::symlink_metadata(stage).is_ok() {
        crate::output::discard_dir(stage)?;
    }
    std::fs::create_dir_all(stage).map_err(XtaskError::io("cannot create", stage))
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
) -> Result<()> {
    let mut s = header_line(name, text, shard);
    s.push_str(&record_line(paper));
    records.iter().for_each(|r| s.push_str(&record_line(r)));
    write(&stage.join(RECORDS), &s)
}

/// Every output of a whole run.
pub fn write_all(stage: &Path, space: &Space, name: &str, o: &Outcome) -> Result<()> {
    write_journal(stage, name, &space.text, Shard::ALL, &o.paper, &o.records)?;
    write(&stage.join(name), &space.text)?;
    write(&stage.join("designs.csv"), &designs_csv(space, o))?;
    write(&stage.join("pareto.csv"), &pareto_csv(space, o))?;
    let json = serde_json::to_string_pretty(&summary(space, o))
        .map_err(|source| XtaskError::Json { what: "summary.json", source })?;
    write(&stage.join("summary.json"), &(json + "\n"))?;
    let designs = stage.join("designs");
    std::fs::create_dir_all(&designs).map_err(XtaskError::io("cannot create", &designs))?;
    for (file, text) in design_files(space, o) {
        write(&designs.join(file), &text)?;
    }
    write(&stage.join("report.html"), &super::report::report_html(space, name, o)?)?;
    plots(stage, space, o)
}

/// The plots of an exploration: `pareto.svg` (objectives 1 and 2; against the first parameter
/// for a single objective) and `pareto_A_B.svg` for the further pairs, as (file name, x
/// objective or `None` for the first parameter, y objective).
pub fn plot_pairs(space: &Space) -> Vec<(String, Option<usize>, usize)> {
    let k = space.objectives.len();
    let pairs: Vec<(Option<usize>, usize)> = if k == 1 {
        vec![(None, 0)]
    } else {
        (0..k).flat_map(|a| (a + 1..k).map(move |b| (Some(a), b))).collect()
    };
    pairs
        .into_iter()
        .enumerate()
        .map(|(n, (a, b))| {
            let file = if n == 0 {
                "pareto.svg".to_string()
            } else {
                format!("pareto_{}_{}.svg", a.map_or(0, |a| a + 1), b + 1)
            };
            (file, a, b)
        })
        .collect()
}

fn plots(stage: &Path, space: &Space, o: &Outcome) -> Result<()> {
    for (file, a, b) in plot_pairs(space) {
        let x_of = |r: &Record| match a {
            Some(a) => r.metrics[space.objectives[a].0],
            None => r.parameters.first().copied(),
        };
        let y_of = |r: &Record| r.metrics[space.objectives[b].0];
        let mut points: Vec<(f64, f64, &str)> = Vec::new();
        let mut push = |r: &Record, set: &'static str| {
            if let (Some(x), Some(y)) = (x_of(r), y_of(r)) {
                points.push((x, y, set));
            }
        };
        o.records.iter().filter(|r| r.is_feasible()).for_each(|r| push(r, "feasible"));
        o.front.iter().for_each(|&i| push(&o.records[i], "front"));
        o.refinements.iter().for_each(|r| push(&r.record, "refined"));
        push(&o.paper, "paper");
        let (spec, table, plot) = pareto_figure(space, a, b, &points)?;
        crate::plot::render_svg(&stage.join(file), spec, &table, &plot)?;
    }
    Ok(())
}

/// The table and plot of one pair of objectives, from its points in drawing order (`set` one of
/// `feasible`, `front`, `refined`, `paper`).
pub fn pareto_figure(
    space: &Space,
    a: Option<usize>,
    b: usize,
    points: &[(f64, f64, &str)],
) -> Result<(Caption, Table, Plot)> {
    let metric = |k: usize| &space.metrics[space.objectives[k].0];
    let (x_name, x_unit) = match a {
        Some(a) => (metric(a).name.to_string(), metric(a).unit.to_string()),
        None => (space.parameters[0].path.as_str().to_string(), String::new()),
    };
    let mut table = Table::new(vec![
        Column::new("x", &x_unit, 6),
        Column::new("y", metric(b).unit, 6),
        Column::new("set", "", 0),
    ]);
    for &(x, y, set) in points {
        table
            .push(vec![x.into(), y.into(), set.into()])
            .map_err(|source| XtaskError::Figure { id: "pareto", source })?;
    }
    // Roles by marker as well as colour: the sample grey dots, the front a staircase through
    // its designs (vertical first when x is maximised), refined designs diamonds, the paper's
    // design a star, drawn last.
    let steps = match a.map(|a| space.objectives[a].1) {
        Some(Direction::Maximize) => Some(SeriesStyle::StepsYFirst),
        Some(Direction::Minimize) => Some(SeriesStyle::StepsXFirst),
        None => None,
    };
    let front = match steps {
        Some(style) => Series::steps("Pareto front", 0, 1, style).marked(Marker::Circle),
        None => Series::points("Pareto front", 0, 1, Marker::Circle),
    };
    let series = vec![
        Series::points("feasible designs", 0, 1, Marker::Dot).only(2, "feasible").colored(7),
        front.only(2, "front").colored(0),
        Series::points("refined designs", 0, 1, Marker::Diamond).only(2, "refined").colored(1),
        Series::points("paper's design", 0, 1, Marker::Star).only(2, "paper").colored(4),
    ];
    // Metric and parameter names are identifiers: their underscores are not subscripts.
    let literal = |s: &str| s.replace('_', "\\_");
    let with_unit = |name: &str, unit: &str| {
        if unit.is_empty() || unit == "1" { literal(name) } else { format!("{} ({unit})", literal(name)) }
    };
    let plot = Plot::new(
        &format!(
            "{}: {} against {}",
            space.mechanism.names().canonical,
            literal(metric(b).name),
            literal(&x_name)
        ),
        &with_unit(&x_name, &x_unit),
        &with_unit(metric(b).name, metric(b).unit),
        series,
    );
    Ok((Caption { id: "pareto", paper: "design exploration" }, table, plot))
}

/// Puts the complete staging folder in place ([`crate::output::swap_dir_into`]: the old set
/// or the new one at every moment, nothing of the user's moved or deleted).
pub fn commit(stage: &Path, out: &Path) -> Result<()> {
    crate::output::swap_dir_into(stage, out)
}
