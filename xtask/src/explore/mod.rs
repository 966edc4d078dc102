//! `cargo xtask explore`: design exploration on the command line (see the README section
//! "Design exploration" and `workspace_sweep::explore`).
//!
//! * `cargo xtask explore SPACE.toml [--out DIR] [--shard I/N]` samples the space, evaluates
//!   the designs (in parallel, in batches journalled to `DIR.partial/records.jsonl`, so an
//!   interrupted run resumes from the designs already written), and, for a whole run, sorts out
//!   the front, refines the best designs and writes `designs.csv`, `pareto.csv`, `pareto.svg`,
//!   `summary.json`, `designs/*.json` (design files for `cargo xtask figures --design`),
//!   `report.html` (the interactive report, [`report`]), the
//!   space file and the records. A shard writes only its records.
//! * `cargo xtask explore --merge DIR... [--out DIR]` merges the shards' records and writes
//!   exactly what a single run writes.
//!
//! Every output folder is built as `DIR.partial` and swapped into place when complete
//! ([`crate::output::swap_dir_into`]); an existing `DIR` that is not a folder is an error
//! before any work. A damaged journal in `DIR.partial` is an error naming it; `--restart`
//! discards it and starts over.

pub mod output;
pub mod report;

use std::io::IsTerminal;
use std::path::{Path, PathBuf};

use workspace_sweep::explore::evaluate::{evaluate_paper, evaluate_samples};
use workspace_sweep::explore::report::finish;
use workspace_sweep::explore::shard::{
    Journal, check_record, header_line, merge, parse_journal, read_journal, record_line,
};
use workspace_sweep::explore::{Origin, Record, Shard, Space};
use workspace_sweep::figure::DesignFile;

use crate::error::{Result, XtaskError};

/// The journal's file name inside an output folder.
pub const RECORDS: &str = "records.jsonl";

/// The command line of `cargo xtask explore`.
#[derive(Debug, Clone, clap::Args)]
pub struct ExploreArgs {
    /// The design-space file (TOML or JSON).
    #[arg(required_unless_present_any = ["merge", "fields", "metrics", "reference", "list", "spans"])]
    pub space: Option<PathBuf>,
    /// List the mechanisms a space file can name, with their aliases.
    #[arg(long, conflicts_with_all = ["space", "merge", "fields", "metrics", "reference"])]
    pub list: bool,
    /// List every number of mechanism NAME's design a space can vary: path, unit, the paper's
    /// value and the valid range.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["space", "merge", "metrics", "reference"])]
    pub fields: Option<String>,
    /// List every metric of mechanism NAME: unit, which way is better, group, resolution.
    #[arg(long, value_name = "NAME", conflicts_with_all = ["space", "merge", "reference"])]
    pub metrics: Option<String>,
    /// Print the space-file reference (docs/explore/space-file.md), or write it to --out.
    #[arg(long, conflicts_with_all = ["space", "merge"])]
    pub reference: bool,
    /// Rewrite the exploration numbers of README.md and docs/*.md (`<!-- explore ... -->`
    /// spans) from the committed docs/explore/*/summary.json.
    #[arg(long, conflicts_with_all = ["space", "merge", "fields", "metrics", "reference", "list"])]
    pub spans: bool,
    /// Output folder (default: `target/explore/<space stem>`, with -shard-I-of-N for a shard).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Evaluate only shard I of N (1 <= I <= N): the designs whose index is I - 1 modulo N.
    #[arg(long, conflicts_with = "merge")]
    pub shard: Option<String>,
    /// Merge these shard folders into one result (exactly the bytes of a single run).
    #[arg(long, num_args = 1.., conflicts_with = "space")]
    pub merge: Vec<PathBuf>,
    /// Discard the unfinished run in `DIR.partial` (a damaged journal, say) and start over.
    #[arg(long, conflicts_with = "merge")]
    pub restart: bool,
}

/// Runs `cargo xtask explore`.
pub fn run(args: &ExploreArgs, root: &Path) -> Result<()> {
    if args.spans {
        let n = crate::spans::update_explore(root)?;
        crate::diag!("explore: rewrote the exploration numbers of {n} file(s)");
        return Ok(());
    }
    if let Some(text) = describe(args, root)? {
        return match &args.out {
            Some(path) if args.reference => crate::output::write_file_atomic(path, text.as_bytes()),
            _ => {
                use std::io::Write as _;
                let mut out = std::io::stdout().lock();
                out.write_all(text.as_bytes()).and_then(|()| out.flush()).map_err(XtaskError::Stdout)
            }
        };
    }
    if !args.merge.is_empty() {
        let out = args.out.clone().unwrap_or_else(|| root.join("target/explore/merged"));
        return merge_dirs(&args.merge, &out);
    }
    let space_path = args.space.as_deref().ok_or(XtaskError::NoSpace)?;
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?.unwrap_or(Shard::ALL);
    let stem = space_path.file_stem().map_or_else(|| "space".into(), |s| s.to_string_lossy().into_owned());
    let default_name = if shard == Shard::ALL {
        stem
    } else {
        format!("{stem}-shard-{}-of-{}", shard.index(), shard.count())
    };
    let out = args.out.clone().unwrap_or_else(|| root.join("target/explore").join(default_name));
    let how = Run { shard, progress: std::io::stderr().is_terminal(), restart: args.restart };
    explore_with(space_path, &out, &how)
}

/// The text of `--list`, `--fields`, `--metrics` or `--reference`, if one was asked for.
fn describe(args: &ExploreArgs, root: &Path) -> Result<Option<String>> {
    use crate::reference::{EXAMPLE, explorable, fields_table, metrics_table, space_reference};
    let explorable_named = |name: &str| -> Result<_> {
        let m = crate::registry::resolve(name)?;
        if m.groups().is_empty() {
            let known: Vec<String> = explorable().map(|m| m.names().listed()).collect();
            return Err(XtaskError::NoMetrics { name: m.names().canonical, known: known.join(", ") });
        }
        Ok(m)
    };
    Ok(if args.list {
        Some(explorable().map(|m| format!("{}\n", m.names().listed())).collect())
    } else if let Some(name) = &args.fields {
        Some(fields_table(explorable_named(name)?))
    } else if let Some(name) = &args.metrics {
        Some(metrics_table(explorable_named(name)?))
    } else if args.reference {
        let path = root.join(EXAMPLE);
        let example = std::fs::read_to_string(&path).map_err(XtaskError::io("cannot read", &path))?;
        Some(space_reference(&example))
    } else {
        None
    })
}

fn read_space(path: &Path) -> Result<(Space, String)> {
    let text = std::fs::read_to_string(path).map_err(XtaskError::io("cannot read space file", path))?;
    let name = path.file_name().map_or_else(|| "space.toml".into(), |n| n.to_string_lossy().into_owned());
    let file = DesignFile { path: name.clone(), text };
    let space = Space::parse(&file, &crate::registry::MECHANISMS)
        .map_err(|source| XtaskError::Space { path: path.to_path_buf(), source })?;
    Ok((space, name))
}

/// `DIR.partial`, the staging folder of `DIR`.
pub fn staging(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// How to run one exploration.
#[derive(Debug, Clone, Copy)]
pub struct Run {
    /// The shard to evaluate.
    pub shard: Shard,
    /// Show a progress bar.
    pub progress: bool,
    /// Discard an unfinished run's staging folder instead of resuming from it.
    pub restart: bool,
}

/// Explores the space of `space_path` (shard `shard`), writing `out` atomically.
pub fn explore(space_path: &Path, out: &Path, shard: Shard, progress: bool) -> Result<()> {
    explore_with(space_path, out, &Run { shard, progress, restart: false })
}

/// Explores the space of `space_path` as `how` says, writing `out` atomically.
pub fn explore_with(space_path: &Path, out: &Path, how: &Run) -> Result<()> {
    let shard = how.shard;
    let out = &output::target(out)?;
    let (space, name) = read_space(space_path)?;
    let stage = staging(out);
    let journal_path = stage.join(RECORDS);
    let header = header_line(&name, &space.text, shard);
    let mut done = resume(&stage, &space, &header, how.restart)?;
    if done.is_empty() {
        output::fresh_stage(&stage)?;
        crate::output::write_staged(&journal_path, header.as_bytes())?;
    }
    let mut journal = std::fs::OpenOptions::new()
        .append(true)
        .open(&journal_path)
        .map_err(XtaskError::io("cannot open", &journal_path))?;
    let mut append = |recs: Vec<Record>, done: &mut Vec<Record>| -> Result<()> {
        let text: String = recs.iter().map(record_line).collect();
        crate::output::append_synced(&mut journal, &journal_path, text.as_bytes())
            .map_err(|e| XtaskError::JournalAppend(Box::new(e)))?;
        done.extend(recs);
        Ok(())
    };
    if !done.iter().any(|r| r.origin == Origin::Paper) {
        append(vec![evaluate_paper(&space)], &mut done)?;
    }
    let have: std::collections::BTreeSet<usize> =
        done.iter().filter_map(|r| if let Origin::Sample(i) = r.origin { Some(i) } else { None }).collect();
    let todo: Vec<usize> =
        shard.indices(space.file.designs).into_iter().filter(|i| !have.contains(i)).collect();
    drop(have);
    let bar = how.progress.then(|| output::progress_bar(todo.len(), done.len().saturating_sub(1)));
    let batch = (4 * rayon::current_num_threads()).max(8);
    for chunk in todo.chunks(batch) {
        append(evaluate_samples(&space, chunk), &mut done)?;
        if let Some(b) = &bar {
            b.inc(chunk.len() as u64);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let (paper, mut records) = split(done);
    records.sort_by_key(|r| r.origin);
    if shard == Shard::ALL {
        write_result(&space, &name, paper, records, &stage)?;
    } else {
        output::write_journal(&stage, &name, &space.text, shard, &paper, &records)?;
    }
    output::commit(&stage, out)?;
    crate::diag!(
        "explore: {} designs of shard {shard} -> {}",
        shard.indices(space.file.designs).len(),
        out.display()
    );
    Ok(())
}

fn split(records: Vec<Record>) -> (Record, Vec<Record>) {
    let mut paper = None;
    let mut rest = Vec::with_capacity(records.len());
    for r in records {
        if r.origin == Origin::Paper {
            paper = paper.or(Some(r));
        } else {
            rest.push(r);
        }
    }
    (paper.unwrap_or_else(unreachable_paper), rest)
}

fn unreachable_paper() -> Record {
    Record {
        origin: Origin::Paper,
        parameters: Vec::new(),
        metrics: Vec::new(),
        status: workspace_sweep::explore::Status::Invalid("no record".into()),
    }
}

/// Reads a journal file line by line ([`read_journal`]).
fn read_journal_file(path: &Path, advice: &str) -> Result<(Journal, u64)> {
    let file = std::fs::File::open(path).map_err(XtaskError::io("cannot read", path))?;
    read_journal(&path.display().to_string(), std::io::BufReader::new(file)).map_err(|source| {
        XtaskError::Journal { path: path.to_path_buf(), source: source.into(), advice: advice.to_string() }
    })
}

/// The records already journalled in the staging folder `stage` for the same space and shard:
/// empty if there is no staging folder, or it holds an unfinished run of another space or
/// shard (which is discarded, with a note), or `restart` is set. A staging folder that is not
/// one (no journal, not a directory) or whose journal is damaged is an error naming the file
/// and the way out.
fn resume(stage: &Path, space: &Space, header: &str, restart: bool) -> Result<Vec<Record>> {
    let Ok(meta) = std::fs::symlink_metadata(stage) else { return Ok(Vec::new()) };
    if !meta.is_dir() {
        return Err(XtaskError::Stage {
            path: stage.to_path_buf(),
            what: "exists and is not a folder: explore keeps its unfinished runs there; remove it or choose another --out"
                .into(),
        });
    }
    if restart {
        crate::diag!("explore: --restart: discarding the unfinished run in {}", stage.display());
        return Ok(Vec::new());
    }
    let journal_path = stage.join(RECORDS);
    let recovery =
        format!("rerun with --restart to discard {} and start over (or delete that folder)", stage.display());
    if is_empty_dir(stage) || (journal_path.is_file() && !has_a_line(&journal_path)) {
        // Killed before its journal's header was complete: nothing was evaluated yet.
        return Ok(Vec::new());
    }
    if std::fs::symlink_metadata(&journal_path).is_err() {
        return Err(XtaskError::Stage {
            path: stage.to_path_buf(),
            what: format!("holds no journal ({RECORDS}): it is not an unfinished exploration; {recovery}"),
        });
    }
    let (j, complete) = read_journal_file(
        &journal_path,
        &format!("the journal of an interrupted run is damaged; {recovery}"),
    )?;
    let expected = parse_journal("header", header)?.header;
    if j.header != expected {
        crate::diag!(
            "explore: {} holds an unfinished run of another space file or shard; starting over",
            stage.display()
        );
        return Ok(Vec::new());
    }
    for r in &j.records {
        check_record(space, r).map_err(|source| XtaskError::Journal {
            path: journal_path.clone(),
            source: source.into(),
            advice: format!("the journal is not this space's; {recovery}"),
        })?;
    }
    // Cut a torn last line, so appends start on a fresh line.
    let len = std::fs::metadata(&journal_path).map(|m| m.len()).unwrap_or(complete);
    if len != complete {
        let f = std::fs::OpenOptions::new()
            .write(true)
            .open(&journal_path)
            .and_then(|f| f.set_len(complete).map(|()| f))
            .map_err(XtaskError::io("cannot repair", &journal_path))?;
        drop(f);
    }
    if !j.records.is_empty() {
        crate::diag!(
            "explore: resuming from {} designs already in {}",
            j.records.len(),
            journal_path.display()
        );
    }
    Ok(j.records)
}

fn is_empty_dir(dir: &Path) -> bool {
    std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_none())
}

/// Whether the file holds a complete first line (a journal's header written to its end).
fn has_a_line(path: &Path) -> bool {
    use std::io::{BufRead, Read};
    let Ok(f) = std::fs::File::open(path) else { return false };
    let mut buf = Vec::new();
    let limit = workspace_sweep::explore::shard::MAX_HEADER_BYTES as u64 + 1;
    std::io::BufReader::new(f).take(limit).read_until(b'\n', &mut buf).is_ok() && buf.ends_with(b"\n")
}

/// Whether `stage` is a staging folder a merge may clear: empty, or holding a journal whose
/// header reads (one of explore's); anything else is the user's.
fn is_explore_stage(stage: &Path) -> bool {
    if is_empty_dir(stage) {
        return true;
    }
    let Ok(f) = std::fs::File::open(stage.join(RECORDS)) else { return false };
    let mut first = String::new();
    let limit = workspace_sweep::explore::shard::MAX_HEADER_BYTES as u64 + 1;
    use std::io::{BufRead, Read};
    std::io::BufReader::new(f).take(limit).read_line(&mut first).is_ok()
        && serde_json::from_str::<workspace_sweep::explore::shard::JournalHeader>(&first).is_ok()
}

fn write_result(space: &Space, name: &str, paper: Record, records: Vec<Record>, stage: &Path) -> Result<()> {
    let outcome = finish(space, paper, records);
    output::write_all(stage, space, name, &outcome)
}

/// Merges shard folders into `out`.
pub fn merge_dirs(dirs: &[PathBuf], out: &Path) -> Result<()> {
    let out = &output::target(out)?;
    let journals = dirs
        .iter()
        .map(|d| {
            read_journal_file(&d.join(RECORDS), "a shard's journal is damaged: rerun that shard")
                .map(|(j, _)| j)
        })
        .collect::<Result<Vec<_>, _>>()?;
    let first = journals.first().ok_or(XtaskError::MergeNeedsFolder)?;
    let name = first.header.space_file.clone();
    let file = DesignFile { path: name.clone(), text: first.header.space.clone() };
    let space = Space::parse(&file, &crate::registry::MECHANISMS)
        .map_err(|source| XtaskError::Space { path: PathBuf::from(&name), source })?;
    let count = journals.len();
    let (paper, records) = merge(journals, &space)?;
    let stage = staging(out);
    if std::fs::symlink_metadata(&stage).is_ok() && !is_explore_stage(&stage) {
        return Err(XtaskError::Stage {
            path: stage.clone(),
            what:
                "exists and is not an unfinished exploration's folder: remove it, or merge into another --out"
                    .into(),
        });
    }
    output::fresh_stage(&stage)?;
    write_result(&space, &name, paper, records, &stage)?;
    output::commit(&stage, out)?;
    crate::diag!("explore: merged {count} shards -> {}", out.display());
    Ok(())
}
