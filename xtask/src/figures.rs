//! `cargo xtask figures`: compute the selected figures, refuse non-finite numbers, and write
//! `ID.csv`, `ID.svg` and `summary.json` as one atomic set ([`crate::output::StagedDir`]);
//! `--check` recomputes them and compares with the committed set instead of writing.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::Instant;

use workspace_sweep::figure::{DesignFile, Figure, FigureContext, FigureError, Resolution, Value};

use crate::error::{Result, XtaskError};
use crate::output::StagedDir;
use crate::plot;
use crate::progress::RunProgress;
use crate::registry::{self, Entry};

/// What `cargo xtask figures` was asked for.
#[derive(Debug, Clone, Default)]
pub struct FiguresArgs {
    /// Output folder, if given.
    pub out: Option<PathBuf>,
    /// Only these ids (all when empty).
    pub only: Vec<String>,
    /// A user's design file.
    pub design: Option<PathBuf>,
    /// The mechanism the design describes.
    pub mechanism: Option<String>,
    /// Snapshot resolution.
    pub snapshot: bool,
}

/// The figures `only`, `design` and `mechanism` select, in registry order. With a design, the
/// mechanism (a canonical name or an alias; without one, that of the `--only` figures) picks its
/// figures; a `--mechanism` without a design is refused (the paper's figures need none).
pub fn select(only: &[String], design: bool, mechanism: Option<&str>) -> Result<Vec<Entry>> {
    let all = registry::entries();
    if let Some(id) = only.iter().find(|id| !all.iter().any(|f| f.spec.id == id.as_str())) {
        return Err(XtaskError::UnknownFigure(id.clone()));
    }
    let mut chosen: Vec<Entry> =
        all.into_iter().filter(|f| only.is_empty() || only.iter().any(|o| o == f.spec.id)).collect();
    if design {
        let mech: &'static str = match mechanism {
            Some(m) => registry::resolve(m)?.names().canonical,
            None => {
                let mut ms: Vec<&str> = chosen.iter().map(|f| f.mechanism).collect();
                ms.sort_unstable();
                ms.dedup();
                match ms.as_slice() {
                    [m] if *m != registry::PIPELINE => m,
                    _ => return Err(XtaskError::DesignNeedsMechanism),
                }
            }
        };
        chosen.retain(|f| f.mechanism == mech);
        if chosen.is_empty() {
            return Err(XtaskError::NoFigureOfMechanism(mech.to_string()));
        }
    }
    Ok(chosen)
}

/// The default output folder: `target/figures/paper`, or `target/figures/<design stem>`.
/// The committed figures are refreshed only with `--out docs/figures`.
pub fn default_out(root: &Path, design: Option<&Path>) -> PathBuf {
    let stem = design
        .map(|d| d.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_else(|| "design".into()))
        .unwrap_or_else(|| "paper".into());
    root.join("target/figures").join(stem)
}

/// One computed figure with its time.
struct Computed {
    spec: Entry,
    figure: Figure,
    /// Its own wall time (s), overlapping the figures of other mechanisms.
    secs: f64,
}

/// What [`compute_all`] computed, with the wall time of the whole (s).
struct Run {
    computed: Vec<Computed>,
    /// The figures that do not apply to the design ([`FigureError::NotApplicable`]), with why.
    skipped: Vec<(Entry, String)>,
    wall: f64,
}

/// One figure's outcome: computed, or skipped because it does not apply to the design.
enum Outcome {
    Computed(Box<Computed>),
    Skipped(Entry, String),
}

/// Computes every figure of `specs`, checking each for non-finite numbers; prints the
/// per-figure times and the total on standard error.
///
/// The figures of one mechanism run one after another, in registry order (they share memos:
/// the Korayem plan and volume figures grow one convergence ladder); the mechanisms run side by
/// side, so that one's serial stretches (a reduction's last chunk, a figure's sequential part)
/// overlap another's sweeps on the second core. Every figure is a pure function of its
/// context, so the numbers do not depend on this schedule; the per-figure times overlap, and
/// the total is the wall time of the whole computation.
fn compute_all(specs: &[Entry], ctx: &FigureContext) -> Result<Run> {
    use rayon::prelude::*;
    let start = Instant::now();
    let progress = RunProgress::start(specs.len());
    let mut groups: Vec<Vec<(usize, Entry)>> = Vec::new();
    for (k, entry) in specs.iter().enumerate() {
        match groups.iter_mut().find(|g| g[0].1.mechanism == entry.mechanism) {
            Some(g) => g.push((k, *entry)),
            None => groups.push(vec![(k, *entry)]),
        }
    }
    let one = |entry: &Entry| -> Result<Outcome> {
        let spec = &entry.spec;
        crate::fail_point(spec.id)?;
        progress.started(spec.id);
        let begin = Instant::now();
        let figure = (spec.run)(ctx);
        let secs = begin.elapsed().as_secs_f64();
        progress.finished(spec.id);
        let figure = match figure {
            Err(FigureError::NotApplicable(why)) => {
                progress.println(&format!("{:<28} skipped: does not apply to this design: {why}", spec.id));
                return Ok(Outcome::Skipped(*entry, why));
            }
            other => other.map_err(|source| XtaskError::Figure { id: spec.id, source })?,
        };
        check_finite(spec.id, &figure)?;
        progress.println(&format!("{:<28} {:>8.2} s  {} rows", spec.id, secs, figure.table.rows.len()));
        Ok(Outcome::Computed(Box::new(Computed { spec: *entry, figure, secs })))
    };
    // Each group stops at its first error; the first error in registry order is reported.
    let mut done: Vec<(usize, Result<Outcome>)> = groups
        .par_iter()
        .flat_map_iter(|g| {
            let mut failed = false;
            g.iter()
                .map_while(move |(k, spec)| {
                    (!failed).then(|| {
                        let r = one(spec);
                        failed = r.is_err();
                        (*k, r)
                    })
                })
                .collect::<Vec<_>>()
        })
        .collect();
    done.sort_by_key(|(k, _)| *k);
    let (mut computed, mut skipped) = (Vec::new(), Vec::new());
    for (_, outcome) in done {
        match outcome? {
            Outcome::Computed(c) => computed.push(*c),
            Outcome::Skipped(spec, why) => skipped.push((spec, why)),
        }
    }
    let wall = start.elapsed().as_secs_f64();
    drop(progress);
    let sum: f64 = computed.iter().map(|c| c.secs).sum();
    crate::diag!(
        "{:<28} {:>8.2} s  compute (wall), {} figures; mechanisms side by side, figure times sum to {sum:.2} s",
        "total",
        wall,
        specs.len()
    );
    Ok(Run { computed, skipped, wall })
}

/// An error naming the first NaN or infinite cell (figure, column, row) or headline.
pub fn check_finite(id: &'static str, fig: &Figure) -> Result<()> {
    for (r, row) in fig.table.rows.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            if let Value::Num(x) = v
                && !x.is_finite()
            {
                let column = fig.table.columns.get(c).map(|c| c.header()).unwrap_or_else(|| format!("#{c}"));
                return Err(XtaskError::NonFinite {
                    id,
                    place: format!("column \"{column}\", row {r}"),
                    value: *x,
                });
            }
        }
    }
    for h in &fig.headlines {
        let paper = h.paper.as_ref().map_or(0.0, |p| p.value);
        for x in [h.value, paper] {
            if !x.is_finite() {
                return Err(XtaskError::NonFinite {
                    id,
                    place: format!("headline \"{}\"", h.name),
                    value: x,
                });
            }
        }
    }
    Ok(())
}

/// The `summary.json` entry of one figure.
fn summary_entry(c: &Computed, design: Option<&DesignFile>, snapshot: bool) -> serde_json::Value {
    serde_json::json!({
        "paper": c.spec.spec.paper,
        "description": c.spec.spec.description,
        "mechanism": c.spec.mechanism,
        "design": design.map(|d| d.path.clone()).unwrap_or_else(|| "paper".into()),
        "resolution": if snapshot { "snapshot" } else { "full" },
        "headlines": c.figure.headlines,
    })
}

/// Writes the CSV and SVG of every figure and the merged `summary.json` into `stage`; a
/// skipped figure gets a `skipped` entry with its reason, and loses any earlier run's files.
fn stage_all(stage: &mut StagedDir, run: &Run, design: Option<&DesignFile>, snapshot: bool) -> Result<()> {
    let computed = &run.computed;
    let mut summary: BTreeMap<String, serde_json::Value> = stage
        .read("summary.json")
        .and_then(|s| serde_json::from_str::<serde_json::Value>(&s).ok())
        .and_then(|v| v.get("figures").cloned())
        .and_then(|v| serde_json::from_value(v).ok())
        .unwrap_or_default();
    for c in computed {
        stage.write(&format!("{}.csv", c.spec.spec.id), c.figure.table.to_csv().as_bytes())?;
        if let Some(p) = &c.figure.plot {
            let svg = plot::svg_for(&c.spec.spec, &c.figure.table, p, design.map(|d| d.path.as_str()))?;
            stage.write(&format!("{}.svg", c.spec.spec.id), svg.as_bytes())?;
        }
        summary.insert(c.spec.spec.id.to_string(), summary_entry(c, design, snapshot));
    }
    for (spec, why) in &run.skipped {
        for ext in ["csv", "svg"] {
            stage.remove(&format!("{}.{ext}", spec.spec.id))?;
        }
        let entry = serde_json::json!({
            "paper": spec.spec.paper,
            "description": spec.spec.description,
            "mechanism": spec.mechanism,
            "design": design.map(|d| d.path.clone()).unwrap_or_else(|| "paper".into()),
            "resolution": if snapshot { "snapshot" } else { "full" },
            "skipped": format!("does not apply to this design: {why}"),
        });
        summary.insert(spec.spec.id.to_string(), entry);
    }
    if design.is_none() {
        stage.write("README.md", crate::gallery::markdown().as_bytes())?;
    }
    let json = serde_json::to_string_pretty(&serde_json::json!({ "figures": summary }))
        .map_err(|e| XtaskError::Check { check: "summary.json", details: e.to_string() })?;
    stage.write("summary.json", (json + "\n").as_bytes())
}

/// `cargo xtask figures`: computes, then puts the whole set into place atomically.
pub fn figures(root: &Path, args: &FiguresArgs) -> Result<()> {
    let chosen = select(&args.only, args.design.is_some(), args.mechanism.as_deref())?;
    let design = args.design.as_deref().map(crate::design::read_design).transpose()?;
    let out = args.out.clone().unwrap_or_else(|| default_out(root, args.design.as_deref()));
    let ctx = FigureContext {
        resolution: if args.snapshot { Resolution::Snapshot } else { Resolution::Full },
        design: design.clone(),
    };
    // The staging folder first: an output folder that cannot be created fails before the
    // compute, not after it.
    let mut stage = StagedDir::new(&out)?;
    let run = compute_all(&chosen, &ctx)?;
    stage_all(&mut stage, &run, design.as_ref(), args.snapshot)?;
    stage.commit()?;
    if crate::output::interrupt::pending() {
        return Err(XtaskError::Interrupted);
    }
    let skipped = match run.skipped.len() {
        0 => String::new(),
        n => format!(", {n} skipped (not applicable to the design; see summary.json)"),
    };
    crate::diag!(
        "wrote {} figures to {}{skipped} ({:.2} s of compute)",
        run.computed.len(),
        out.display(),
        run.wall
    );
    let committed = root.join("docs/figures");
    let is_committed =
        out.canonicalize().ok().zip(committed.canonicalize().ok()).is_some_and(|(a, b)| a == b);
    if is_committed && args.design.is_none() && !args.snapshot {
        let n = crate::spans::update(root, &read_summary(&committed))?;
        crate::diag!("rewrote the generated numbers of {n} doc file(s) from summary.json");
    }
    Ok(())
}

/// How `figures --check` compares the numbers of `summary.json`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Compare {
    /// To 1e-9 relative: for a check on another machine, whose libm may differ in the last bit.
    #[default]
    Tolerant,
    /// Bit for bit: on the machine class that wrote the committed set (what CI runs, and what a
    /// change claiming "same bits" must pass).
    Exact,
}

/// `cargo xtask figures --check [--exact]`: recomputes the selected figures of the paper at
/// full resolution and compares them with the committed set in `committed`: every CSV byte for
/// byte (the CSVs hold each number at its printed precision), and every number of
/// `summary.json` to 1e-9 relative, or with [`Compare::Exact`] bit for bit (JSON prints all 17
/// digits, which differ across libms only in the last). SVGs are drawn from the same tables and
/// are not compared.
pub fn check(root: &Path, only: &[String], compare: Compare) -> Result<()> {
    let committed = root.join("docs/figures");
    let summary = read_summary(&committed);
    crate::spans::check(root, &summary)?;
    let chosen = select(only, false, None)?;
    let run = compute_all(&chosen, &FigureContext::paper(Resolution::Full))?;
    let computed = run.computed;
    // Every figure applies to the paper's design.
    let mut diffs: Vec<String> = run
        .skipped
        .iter()
        .map(|(spec, why)| format!("  {}: skipped on the paper's design: {why}", spec.spec.id))
        .collect();
    for c in &computed {
        let name = format!("{}.csv", c.spec.spec.id);
        let fresh = c.figure.table.to_csv();
        match std::fs::read_to_string(committed.join(&name)) {
            Ok(old) if old == fresh => {}
            Ok(old) => diffs.push(format!("  {name}: {}", first_difference(&old, &fresh))),
            Err(e) => diffs.push(format!("  {name}: {e}")),
        }
        let entry = summary_entry(c, None, false);
        let old = &summary["figures"][c.spec.spec.id];
        if let Some(d) = json_difference(old, &entry, c.spec.spec.id, compare) {
            diffs.push(format!("  summary.json: {d}"));
        }
    }
    diffs.extend(crate::gallery::difference(&committed));
    if diffs.is_empty() {
        let how = match compare {
            Compare::Exact => "bit for bit",
            Compare::Tolerant => "numbers to 1e-9 relative",
        };
        crate::diag!(
            "figures --check: {} figures agree with {} ({how})",
            computed.len(),
            committed.display()
        );
        Ok(())
    } else {
        Err(XtaskError::FiguresDiffer { count: diffs.len(), details: diffs.join("\n") })
    }
}

/// The `summary.json` of a folder (JSON null if absent or unreadable).
fn read_summary(dir: &Path) -> serde_json::Value {
    std::fs::read_to_string(dir.join("summary.json"))
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok())
        .unwrap_or(serde_json::Value::Null)
}

/// The first differing line of two CSV texts.
fn first_difference(old: &str, new: &str) -> String {
    let (a, b): (Vec<&str>, Vec<&str>) = (old.lines().collect(), new.lines().collect());
    for (i, (x, y)) in a.iter().zip(&b).enumerate() {
        if x != y {
            return format!("line {}: committed `{x}`, computed `{y}`", i + 1);
        }
    }
    format!("{} committed lines, {} computed", a.len(), b.len())
}

/// Where two JSON values differ (numbers to 1e-9 relative, or bit for bit), if they do. The
/// committed numbers are read exactly (serde_json's `float_roundtrip`, which workspace-sweep
/// enables), so a bit-for-bit comparison sees the last digit.
pub fn json_difference(
    old: &serde_json::Value,
    new: &serde_json::Value,
    at: &str,
    compare: Compare,
) -> Option<String> {
    use serde_json::Value as J;
    match (old, new) {
        (J::Number(a), J::Number(b)) => {
            let (x, y) = (a.as_f64()?, b.as_f64()?);
            let same = match compare {
                Compare::Exact => a == b || x.to_bits() == y.to_bits(),
                Compare::Tolerant => (x - y).abs() <= 1e-9 * x.abs().max(y.abs()).max(1e-300),
            };
            (!same).then(|| format!("{at}: committed {a}, computed {b}"))
        }
        (J::Object(a), J::Object(b)) => {
            let keys: std::collections::BTreeSet<&String> = a.keys().chain(b.keys()).collect();
            keys.into_iter().find_map(|k| {
                json_difference(
                    a.get(k).unwrap_or(&J::Null),
                    b.get(k).unwrap_or(&J::Null),
                    &format!("{at}.{k}"),
                    compare,
                )
            })
        }
        (J::Array(a), J::Array(b)) if a.len() == b.len() => a
            .iter()
            .zip(b)
            .enumerate()
            .find_map(|(i, (x, y))| json_difference(x, y, &format!("{at}[{i}]"), compare)),
        _ => (old != new).then(|| format!("{at}: committed {old}, computed {new}")),
    }
}
