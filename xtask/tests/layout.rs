//! The layout test of issue 25: every figure (snapshot resolution, on the paper's design and
//! named as a user's design) and every committed exploration plot is drawn, and the layout the
//! plot module recorded is checked as a reader would: no text outside the canvas, no text over
//! text, no legend over a plotted mark, every series of a panel distinguishable by its colour,
//! dash and marker, and every series drawn.

use workspace_sweep::explore::Space;
use workspace_sweep::figure::{DesignFile, FigureContext, Resolution};
use xtask::plot::{self, Layout};

fn problems(name: &str, layout: &Layout) -> Vec<String> {
    let mut out: Vec<String> = layout.problems().into_iter().map(|p| format!("{name}: {p}")).collect();
    for s in layout.series.iter().filter(|s| s.points == 0 && s.look.marker.is_some()) {
        out.push(format!("{name}: series \"{}\" has no point", s.label));
    }
    out
}

#[test]
fn every_figure_lays_out_cleanly() {
    let ctx = FigureContext::paper(Resolution::Snapshot);
    let mut found = Vec::new();
    let mut drawn = 0;
    for spec in xtask::registry::all() {
        let fig = (spec.run)(&ctx).unwrap_or_else(|e| panic!("{}: {e}", spec.id));
        let Some(p) = &fig.plot else { continue };
        for design in [None, Some("docs/designs/a-design-of-my-own-with-a-long-name.toml")] {
            let (_, layout) = plot::render(&spec, &fig.table, p, design).unwrap();
            found.extend(problems(spec.id, &layout));
            drawn += 1;
        }
    }
    assert!(drawn >= 28, "{drawn} plots drawn");
    assert!(found.is_empty(), "{} layout problems:\n{}", found.len(), found.join("\n"));
}

/// The fields of one CSV line (quoted fields may hold commas).
fn fields(line: &str) -> Vec<String> {
    let (mut out, mut cur, mut quoted) = (Vec::new(), String::new(), false);
    for c in line.chars() {
        match c {
            '"' => quoted = !quoted,
            ',' if !quoted => out.push(std::mem::take(&mut cur)),
            c => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// The points of each exploration plot, rebuilt from the committed `designs.csv` and
/// `pareto.csv` in the order `explore` draws them (feasible, front, refined, paper).
#[test]
fn every_exploration_plot_lays_out_cleanly() {
    let root = xtask::project_root().join("docs/explore");
    let mut found = Vec::new();
    let mut drawn = 0;
    for name in ["lenarcic", "suh", "korayem"] {
        let dir = root.join(name);
        let space_path = dir.join(format!("{name}-space.toml"));
        let text = std::fs::read_to_string(&space_path).unwrap();
        let file = DesignFile { path: space_path.display().to_string(), text };
        let space = Space::parse(&file, &xtask::registry::MECHANISMS).unwrap();
        let read = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap();
        let (designs, pareto) = (read("designs.csv"), read("pareto.csv"));
        let mut lines = designs.lines();
        let header = fields(lines.next().unwrap());
        let rows: Vec<Vec<String>> = lines.map(fields).collect();
        let front: Vec<String> = pareto.lines().skip(1).map(|l| fields(l)[0].clone()).collect();
        let col = |name: &str| {
            header.iter().position(|h| h == name || h.starts_with(&format!("{name} ("))).unwrap()
        };
        let status = col("status");
        for (file, a, b) in xtask::explore::output::plot_pairs(&space) {
            let xc = match a {
                Some(a) => col(space.metrics[space.objectives[a].0].name),
                None => col(space.parameters[0].path.as_str()),
            };
            let yc = col(space.metrics[space.objectives[b].0].name);
            let point = |r: &Vec<String>| Some((r[xc].parse::<f64>().ok()?, r[yc].parse::<f64>().ok()?));
            let mut points: Vec<(f64, f64, &str)> = Vec::new();
            let numbered = |r: &&Vec<String>| r[0].parse::<usize>().is_ok();
            for r in rows.iter().filter(numbered).filter(|r| r[status] == "feasible") {
                points.extend(point(r).map(|(x, y)| (x, y, "feasible")));
            }
            for d in &front {
                let r = rows.iter().find(|r| &r[0] == d).unwrap();
                points.extend(point(r).map(|(x, y)| (x, y, "front")));
            }
            for r in rows.iter().filter(|r| r[0].starts_with("refined_")) {
                points.extend(point(r).map(|(x, y)| (x, y, "refined")));
            }
            for r in rows.iter().filter(|r| r[0] == "paper") {
                points.extend(point(r).map(|(x, y)| (x, y, "paper")));
            }
            let (spec, table, p) = xtask::explore::output::pareto_figure(&space, a, b, &points).unwrap();
            let (_, layout) = plot::render(spec, &table, &p, None).unwrap();
            found.extend(problems(&format!("{name}/{file}"), &layout));
            drawn += 1;
        }
    }
    assert!(drawn >= 3);
    assert!(found.is_empty(), "{} layout problems:\n{}", found.len(), found.join("\n"));
}
