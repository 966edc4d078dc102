//! The outcome of an exploration (front and refinements) and its outputs as text: the xtask
//! writes them (`designs.csv`, `pareto.csv`, `summary.json`, one design file per front design).
//! Everything here is a function of the records alone, which is why a merge of shards gives the
//! bytes of a single run.

use serde_json::{Value, json};

use super::evaluate::{Origin, Record};
use super::pareto::{dominates, front};
use super::refine::{Refinement, refine};
use super::space::{Direction, Space};
use crate::figure::format_fixed;

/// Decimals of every number in the CSV files.
pub const CSV_DECIMALS: usize = 6;

/// Front, refinements and the paper's design, from the evaluated records.
#[derive(Debug, Clone, PartialEq)]
pub struct Outcome {
    /// The base (paper) design.
    pub paper: Record,
    /// Every Sobol design, in index order.
    pub records: Vec<Record>,
    /// Indices into `records` of the feasible non-dominated designs.
    pub front: Vec<usize>,
    /// The refinements of the best designs.
    pub refinements: Vec<Refinement>,
}

/// Sorts out the front of the feasible designs and refines the best ones.
pub fn finish(space: &Space, paper: Record, records: Vec<Record>) -> Outcome {
    let costs: Vec<Option<Vec<f64>>> =
        records.iter().map(|r| if r.is_feasible() { r.costs(space) } else { None }).collect();
    let front = front(&costs);
    let refinements = refine(space, &records);
    Outcome { paper, records, front, refinements }
}

fn header(space: &Space) -> String {
    let mut h = vec!["design".to_string()];
    h.extend(space.parameters.iter().map(|p| p.path.as_str().to_string()));
    h.extend(space.metrics.iter().map(|m| format!("{} ({})", m.name, m.unit)));
    h.extend(["status".to_string(), "reason".to_string()]);
    h.join(",") + "\n"
}

fn row(r: &Record) -> String {
    let mut cells = vec![r.origin.label()];
    cells.extend(r.parameters.iter().map(|&x| format_fixed(x, CSV_DECIMALS)));
    cells.extend(r.metrics.iter().map(|m| m.map_or_else(String::new, |x| format_fixed(x, CSV_DECIMALS))));
    cells.push(r.status.name().into());
    let reason = r.status.reason();
    cells.push(if reason.contains([',', '"', '\n']) {
        format!("\"{}\"", reason.replace('"', "\"\""))
    } else {
        reason.into()
    });
    cells.join(",") + "\n"
}

/// `designs.csv`: the paper's design, every Sobol design, then the refined ones.
pub fn designs_csv(space: &Space, o: &Outcome) -> String {
    let mut s = header(space);
    s.push_str(&row(&o.paper));
    o.records.iter().for_each(|r| s.push_str(&row(r)));
    o.refinements.iter().for_each(|r| s.push_str(&row(&r.record)));
    s
}

/// `pareto.csv`: the front's designs in index order.
pub fn pareto_csv(space: &Space, o: &Outcome) -> String {
    let mut s = header(space);
    o.front.iter().for_each(|&i| s.push_str(&row(&o.records[i])));
    s
}

/// The design file stem of a front or refined design.
pub fn design_stem(origin: &Origin) -> String {
    match origin {
        Origin::Sample(i) => format!("front_{i:05}"),
        other => other.label(),
    }
}

/// Each front design and each refined design as a design file (JSON, the mechanism's design
/// type, which `cargo xtask figures --design` reads): (file name, text).
pub fn design_files(space: &Space, o: &Outcome) -> Vec<(String, String)> {
    let recs = o.front.iter().map(|&i| &o.records[i]).chain(o.refinements.iter().map(|r| &r.record));
    recs.filter_map(|r| {
        let d = space.design_at(&r.parameters).ok()?;
        Some((format!("{}.json", design_stem(&r.origin)), serde_json::to_string_pretty(&d).ok()? + "\n"))
    })
    .collect()
}

fn objective_summary(space: &Space, o: &Outcome, k: usize) -> Value {
    let (col, dir) = space.objectives[k];
    let best = o
        .front
        .iter()
        .filter_map(|&i| o.records[i].metrics[col])
        .min_by(|a, b| dir.to_cost(*a).total_cmp(&dir.to_cost(*b)));
    let paper = o.paper.metrics[col];
    let improvement = best.zip(paper).map(|(b, p)| dir.to_cost(p) - dir.to_cost(b));
    json!({
        "metric": space.metrics[col].name,
        "unit": space.metrics[col].unit,
        "direction": match dir { Direction::Minimize => "minimize", Direction::Maximize => "maximize" },
        "paper": paper,
        "best_on_front": best,
        "improvement_over_paper": improvement,
        "improvement_percent": improvement.zip(paper).filter(|(_, p)| *p != 0.0).map(|(i, p)| 100.0 * i / p.abs()),
    })
}

/// `summary.json`.
pub fn summary(space: &Space, o: &Outcome) -> Value {
    let count = |name: &str| o.records.iter().filter(|r| r.status.name() == name).count();
    let paper_costs = o.paper.costs(space).filter(|_| o.paper.is_feasible());
    let dominating: Vec<String> = match &paper_costs {
        Some(p) => o
            .front
            .iter()
            .filter(|&&i| o.records[i].costs(space).is_some_and(|c| dominates(&c, p)))
            .map(|&i| o.records[i].origin.label())
            .collect(),
        None => Vec::new(),
    };
    let refinements: Vec<Value> = o
        .refinements
        .iter()
        .map(|r| {
            json!({
                "start": r.start.label(),
                "metric": space.metrics[space.objectives[r.objective].0].name,
                "before": r.before,
                "after": r.after,
                "gain": r.gain,
                "design_file": format!("designs/{}.json", design_stem(&r.record.origin)),
            })
        })
        .collect();
    json!({
        "mechanism": space.mechanism.names().canonical,
        "design_type": space.mechanism.design_type(),
        "designs": space.file.designs,
        "seed": space.file.seed,
        "resolution": space.file.resolution.name(),
        "parameters": space.parameters.iter().map(|p| json!({"field": p.path.as_str(), "min": p.min, "max": p.max})).collect::<Vec<_>>(),
        "feasible": count("feasible"),
        "infeasible": count("infeasible"),
        "invalid": count("invalid"),
        "front_size": o.front.len(),
        "front": o.front.iter().map(|&i| o.records[i].origin.label()).collect::<Vec<_>>(),
        "paper": {
            "status": o.paper.status.name(),
            "reason": o.paper.status.reason(),
            "dominated_by_front_designs": dominating,
        },
        "objectives": (0..space.objectives.len()).map(|k| objective_summary(space, o, k)).collect::<Vec<_>>(),
        "refinements": refinements,
    })
}
