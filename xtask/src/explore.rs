//! `cargo xtask explore`: design exploration on the command line (see the README section
//! "Design exploration" and `workspace_sweep::explore`).
//!
//! * `cargo xtask explore SPACE.toml [--out DIR] [--shard I/N]` samples the space, evaluates
//!   the designs (in parallel, in batches journalled to `DIR.partial/records.jsonl`, so an
//!   interrupted run resumes from the designs already written), and, for a whole run, sorts out
//!   the front, refines the best designs and writes `designs.csv`, `pareto.csv`, `pareto.svg`,
//!   `summary.json`, `designs/*.json` (design files for `cargo xtask figures --design`), the
//!   space file and the records. A shard writes only its records.
//! * `cargo xtask explore --merge DIR... [--out DIR]` merges the shards' records and writes
//!   exactly what a single run writes.
//!
//! Every output folder is built as `DIR.partial` and renamed into place when complete.

pub mod output;

use std::io::{IsTerminal, Write as _};
use std::path::{Path, PathBuf};

use workspace_sweep::explore::evaluate::{evaluate_paper, evaluate_samples};
use workspace_sweep::explore::report::finish;
use workspace_sweep::explore::shard::{Journal, header_line, merge, parse_journal, record_line};
use workspace_sweep::explore::{MechanismSpec, Origin, Record, Shard, Space};
use workspace_sweep::figure::DesignFile;

/// The journal's file name inside an output folder.
pub const RECORDS: &str = "records.jsonl";

/// Every mechanism that registers metrics.
pub fn mechanisms() -> Vec<MechanismSpec> {
    vec![
        parallel_shoulder::metrics::mechanism(),
        serial_arm_dh::korayem::metrics::mechanism(),
        actuated_arm::metrics::mechanism(),
    ]
}

/// The command line of `cargo xtask explore`.
#[derive(Debug, Clone, clap::Args)]
pub struct ExploreArgs {
    /// The design-space file (TOML or JSON).
    #[arg(required_unless_present = "merge")]
    pub space: Option<PathBuf>,
    /// Output folder (default: `target/explore/<space stem>`, with -shard-I-of-N for a shard).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Evaluate only shard I of N (1 <= I <= N): the designs whose index is I - 1 modulo N.
    #[arg(long, conflicts_with = "merge")]
    pub shard: Option<String>,
    /// Merge these shard folders into one result (exactly the bytes of a single run).
    #[arg(long, num_args = 1.., conflicts_with = "space")]
    pub merge: Vec<PathBuf>,
}

/// Runs `cargo xtask explore`.
pub fn run(args: &ExploreArgs, root: &Path) -> Result<(), String> {
    if !args.merge.is_empty() {
        let out = args.out.clone().unwrap_or_else(|| root.join("target/explore/merged"));
        return merge_dirs(&args.merge, &out);
    }
    let space_path = args.space.as_deref().ok_or("a space file or --merge is needed")?;
    let shard =
        args.shard.as_deref().map(Shard::parse).transpose().map_err(|e| e.to_string())?.unwrap_or(Shard::ALL);
    let stem = space_path.file_stem().map_or_else(|| "space".into(), |s| s.to_string_lossy().into_owned());
    let default_name =
        if shard == Shard::ALL { stem } else { format!("{stem}-shard-{}-of-{}", shard.index, shard.count) };
    let out = args.out.clone().unwrap_or_else(|| root.join("target/explore").join(default_name));
    explore(space_path, &out, shard, std::io::stderr().is_terminal())
}

fn read_space(path: &Path) -> Result<(Space, String), String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read space file {}: {e}", path.display()))?;
    let name = path.file_name().map_or_else(|| "space.toml".into(), |n| n.to_string_lossy().into_owned());
    let file = DesignFile { path: name.clone(), text };
    let space = Space::parse(&file, &mechanisms()).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok((space, name))
}

/// `DIR.partial`, the staging folder of `DIR`.
pub fn staging(out: &Path) -> PathBuf {
    let mut s = out.as_os_str().to_owned();
    s.push(".partial");
    PathBuf::from(s)
}

/// Explores the space of `space_path` (shard `shard`), writing `out` atomically.
pub fn explore(space_path: &Path, out: &Path, shard: Shard, progress: bool) -> Result<(), String> {
    let (space, name) = read_space(space_path)?;
    let stage = staging(out);
    let journal_path = stage.join(RECORDS);
    let header = header_line(&name, &space.text, shard);
    let mut done = resume(&journal_path, &header)?;
    if done.is_empty() {
        if stage.exists() {
            std::fs::remove_dir_all(&stage).map_err(|e| format!("cannot clear {}: {e}", stage.display()))?;
        }
        std::fs::create_dir_all(&stage).map_err(|e| format!("cannot create {}: {e}", stage.display()))?;
        std::fs::write(&journal_path, &header)
            .map_err(|e| format!("cannot write {}: {e}", journal_path.display()))?;
    }
    let mut journal = std::fs::OpenOptions::new()
        .append(true)
        .open(&journal_path)
        .map_err(|e| format!("cannot open {}: {e}", journal_path.display()))?;
    let mut append = |recs: &[Record], done: &mut Vec<Record>| -> Result<(), String> {
        let text: String = recs.iter().map(record_line).collect();
        journal
            .write_all(text.as_bytes())
            .and_then(|()| journal.sync_data())
            .map_err(|e| format!("journal: {e}"))?;
        done.extend_from_slice(recs);
        Ok(())
    };
    if !done.iter().any(|r| r.origin == Origin::Paper) {
        append(&[evaluate_paper(&space)], &mut done)?;
    }
    let have: std::collections::BTreeSet<usize> =
        done.iter().filter_map(|r| if let Origin::Sample(i) = r.origin { Some(i) } else { None }).collect();
    let todo: Vec<usize> =
        shard.indices(space.file.designs).into_iter().filter(|i| !have.contains(i)).collect();
    let bar = progress.then(|| output::progress_bar(todo.len(), have.len()));
    let batch = (4 * rayon::current_num_threads()).max(8);
    for chunk in todo.chunks(batch) {
        append(&evaluate_samples(&space, chunk), &mut done)?;
        if let Some(b) = &bar {
            b.inc(chunk.len() as u64);
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    let journal = Journal {
        header: parse_journal("header", &header).map_err(|e| e.to_string())?.header,
        records: done,
    };
    let (paper, mut records) = split(journal.records);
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

/// The records already journalled in a staging folder for the same space and shard (empty if
/// there is none, or it is for another space or shard).
fn resume(journal_path: &Path, header: &str) -> Result<Vec<Record>, String> {
    let Ok(text) = std::fs::read_to_string(journal_path) else { return Ok(Vec::new()) };
    if !text.starts_with(header) {
        return Ok(Vec::new());
    }
    let j = parse_journal(&journal_path.display().to_string(), &text).map_err(|e| e.to_string())?;
    // Rewrite without a torn last line, so appends start on a fresh line.
    let complete = &text[..text.rfind('\n').map_or(0, |k| k + 1)];
    if complete.len() != text.len() {
        std::fs::write(journal_path, complete)
            .map_err(|e| format!("cannot repair {}: {e}", journal_path.display()))?;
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

fn write_result(
    space: &Space,
    name: &str,
    paper: Record,
    records: Vec<Record>,
    stage: &Path,
) -> Result<(), String> {
    let outcome = finish(space, paper, records);
    output::write_all(stage, space, name, &outcome)
}

/// Merges shard folders into `out`.
pub fn merge_dirs(dirs: &[PathBuf], out: &Path) -> Result<(), String> {
    let journals = dirs
        .iter()
        .map(|d| {
            let p = d.join(RECORDS);
            let text =
                std::fs::read_to_string(&p).map_err(|e| format!("cannot read {}: {e}", p.display()))?;
            parse_journal(&p.display().to_string(), &text).map_err(|e| e.to_string())
        })
        .collect::<Result<Vec<_>, _>>()?;
    let first = journals.first().ok_or("--merge needs at least one folder")?;
    let name = first.header.space_file.clone();
    let file = DesignFile { path: name.clone(), text: first.header.space.clone() };
    let space = Space::parse(&file, &mechanisms()).map_err(|e| e.to_string())?;
    let (paper, records) = merge(&journals, space.file.designs).map_err(|e| e.to_string())?;
    let stage = staging(out);
    if stage.exists() {
        std::fs::remove_dir_all(&stage).map_err(|e| format!("cannot clear {}: {e}", stage.display()))?;
    }
    std::fs::create_dir_all(&stage).map_err(|e| format!("cannot create {}: {e}", stage.display()))?;
    write_result(&space, &name, paper, records, &stage)?;
    output::commit(&stage, out)?;
    crate::diag!("explore: merged {} shards -> {}", journals.len(), out.display());
    Ok(())
}
