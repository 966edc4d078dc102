//! Scaling past one machine: shard `I/N` evaluates the designs whose index is `I - 1` modulo
//! `N`; each shard keeps its records in a journal (one JSON line per design, lossless), and the
//! merge of all `N` journals gives exactly the records, and so the bytes, of a single run.
//!
//! The journal is also what a run resumes from: a line is trusted only when it is complete (a
//! run killed mid-write leaves a last line without its newline, which is dropped and redone).
//!
//! Nothing read from a journal is trusted: the header's shard is checked as `--shard` is, a
//! line is at most [`MAX_LINE_BYTES`] (the header [`MAX_HEADER_BYTES`]), a journal holds at most
//! [`MAX_RECORDS`] records, a design recorded twice is an error naming both lines, and
//! [`merge`] and [`check_record`] hold every record against the space it claims (its shard, its
//! index, the lengths and finiteness of its numbers). Journals are read line by line
//! ([`read_journal`]), so a journal never sits in memory beside its records.

use std::collections::BTreeMap;
use std::io::{BufRead, Read};

use serde::{Deserialize, Serialize};

use super::ExploreError;
use super::evaluate::{Origin, Record};
use super::space::{MAX_DESIGNS, Space};

/// Most shards.
pub const MAX_SHARDS: usize = 1 << 16;
/// Most records in one journal: the paper's design and every Sobol design.
pub const MAX_RECORDS: usize = MAX_DESIGNS + 1;
/// Longest record line (a record of the largest space, with its 400-character reason, is a few
/// kilobytes).
pub const MAX_LINE_BYTES: usize = 1 << 16;
/// Longest header line (it holds the space file, at most 1 MiB, as a JSON string).
pub const MAX_HEADER_BYTES: usize = 8 << 20;

/// Shard `index` of `count` (1-based, like `split -n K/N`), with 1 <= index <= count <=
/// [`MAX_SHARDS`]: the fields are private, so every shard, parsed, built or read from a
/// journal's header, passed [`Shard::new`]'s check.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(try_from = "RawShard")]
pub struct Shard {
    index: usize,
    count: usize,
}

/// A shard as written in a journal's header, before its check.
#[derive(Deserialize)]
struct RawShard {
    index: usize,
    count: usize,
}

impl TryFrom<RawShard> for Shard {
    type Error = ExploreError;
    fn try_from(r: RawShard) -> Result<Self, ExploreError> {
        Shard::new(r.index, r.count)
    }
}

impl Shard {
    /// The whole run.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Shard `index` of `count`, with 1 <= index <= count <= [`MAX_SHARDS`].
    ///
    /// ```
    /// use workspace_sweep::explore::shard::Shard;
    /// let s = Shard::new(2, 4).unwrap();
    /// assert_eq!((s.index(), s.count()), (2, 4));
    /// assert!(Shard::new(0, 4).is_err() && Shard::new(5, 4).is_err() && Shard::new(1, 0).is_err());
    /// ```
    pub fn new(index: usize, count: usize) -> Result<Self, ExploreError> {
        if index == 0 || index > count || count > MAX_SHARDS {
            return Err(ExploreError::Shard { text: format!("{index}/{count}") });
        }
        Ok(Self { index, count })
    }

    /// Parses `I/N` with 1 <= I <= N <= 65536.
    ///
    /// ```
    /// use workspace_sweep::explore::shard::Shard;
    /// assert_eq!(Shard::parse("2/4").unwrap(), Shard::new(2, 4).unwrap());
    /// assert!(Shard::parse("0/4").is_err() && Shard::parse("5/4").is_err() && Shard::parse("x").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Self, ExploreError> {
        let bad = || ExploreError::Shard { text: text.chars().take(40).collect() };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) =
            (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        Self::new(index, count).map_err(|_| bad())
    }

    /// This shard's number, 1..=[`Shard::count`].
    pub fn index(&self) -> usize {
        self.index
    }

    /// The number of shards.
    pub fn count(&self) -> usize {
        self.count
    }

    /// Whether design `i` belongs to this shard.
    pub fn contains(&self, i: usize) -> bool {
        i % self.count == self.index - 1
    }

    /// This shard's designs among `0..n`, in order.
    pub fn indices(&self, n: usize) -> Vec<usize> {
        (self.index - 1..n).step_by(self.count).collect()
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

/// The first line of a journal: which space and which shard.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct JournalHeader {
    /// The space file's name (its extension picks TOML or JSON).
    pub space_file: String,
    /// The space file's text.
    pub space: String,
    /// The shard (checked when read, as `--shard` is).
    pub shard: Shard,
}

/// A journal's header line (with its newline).
pub fn header_line(space_file: &str, space_text: &str, shard: Shard) -> String {
    let h = JournalHeader { space_file: space_file.to_string(), space: space_text.to_string(), shard };
    serde_json::to_string(&h).unwrap_or_default() + "\n"
}

/// A record's journal line (with its newline).
pub fn record_line(r: &Record) -> String {
    serde_json::to_string(r).unwrap_or_default() + "\n"
}

/// A journal read back: its header and its complete records.
#[derive(Debug, Clone, PartialEq)]
pub struct Journal {
    /// The header.
    pub header: JournalHeader,
    /// The records, in the order written.
    pub records: Vec<Record>,
}

/// The next complete line of `reader` into `buf` (without its newline): `None` at the end, or
/// for a last line without its newline (a torn write); an error for a line longer than `max`.
fn next_line(reader: &mut impl BufRead, buf: &mut Vec<u8>, max: usize) -> Result<Option<usize>, String> {
    buf.clear();
    let n = reader
        .by_ref()
        .take(max as u64 + 1)
        .read_until(b'\n', buf)
        .map_err(|e| format!("cannot read: {e}"))?;
    if buf.last() == Some(&b'\n') {
        buf.pop();
        Ok(Some(n))
    } else if buf.len() > max {
        Err(format!("a line longer than {max} bytes"))
    } else {
        Ok(None)
    }
}

/// Reads a journal line by line, dropping an incomplete last line; returns it with the length
/// in bytes of its complete lines (where a resumed run appends). `name` is used in messages.
///
/// A design recorded twice is an error naming both lines, as are more than [`MAX_RECORDS`]
/// records, a Sobol index beyond [`MAX_DESIGNS`] and a refined design (never journalled).
pub fn read_journal(name: &str, mut reader: impl BufRead) -> Result<(Journal, u64), ExploreError> {
    let bad = |line: usize, e: &dyn std::fmt::Display| ExploreError::Journal {
        path: name.to_string(),
        message: format!("line {line}: {e}"),
    };
    let mut buf = Vec::new();
    let mut complete = match next_line(&mut reader, &mut buf, MAX_HEADER_BYTES).map_err(|e| bad(1, &e))? {
        Some(n) => n as u64,
        None => return Err(bad(1, &"no complete header line (an empty or torn journal)")),
    };
    let header: JournalHeader = serde_json::from_slice(&buf).map_err(|e| bad(1, &e))?;
    let mut records = Vec::new();
    let mut seen: BTreeMap<Origin, usize> = BTreeMap::new();
    let mut line = 1;
    while let Some(n) = next_line(&mut reader, &mut buf, MAX_LINE_BYTES).map_err(|e| bad(line + 1, &e))? {
        line += 1;
        let r: Record = serde_json::from_slice(&buf).map_err(|e| bad(line, &e))?;
        match r.origin {
            Origin::Sample(i) if i >= MAX_DESIGNS => {
                return Err(bad(
                    line,
                    &format!("design {i} is beyond the largest space ({MAX_DESIGNS} designs)"),
                ));
            }
            Origin::Refined(_) => return Err(bad(line, &"a refined design is never journalled")),
            _ => {}
        }
        if let Some(first) = seen.insert(r.origin, line) {
            return Err(bad(
                line,
                &format!("design {} is recorded twice, on lines {first} and {line}", r.origin.label()),
            ));
        }
        if records.len() == MAX_RECORDS {
            return Err(bad(line, &format!("more than {MAX_RECORDS} records")));
        }
        records.push(r);
        complete += n as u64;
    }
    Ok((Journal { header, records }, complete))
}

/// Parses a journal's text ([`read_journal`] on a string).
pub fn parse_journal(name: &str, text: &str) -> Result<Journal, ExploreError> {
    read_journal(name, text.as_bytes()).map(|(j, _)| j)
}

/// Whether record `r` can be a record of `space`: its parameters are exactly the design's
/// (the Sobol point of its index, or the base design), its numbers as many as the space's and
/// finite, and its status the one its metrics give.
pub fn check_record(space: &Space, r: &Record) -> Result<(), String> {
    let label = r.origin.label();
    let expected = match r.origin {
        Origin::Paper => space.base_parameters(),
        Origin::Sample(i) if i < space.file.designs => super::sample::design_parameters(space, i),
        Origin::Sample(i) => {
            return Err(format!("design {i} is beyond the space's {} designs", space.file.designs));
        }
        Origin::Refined(_) => return Err(format!("design {label}: a refined design is never journalled")),
    };
    if r.parameters.len() != expected.len()
        || r.parameters.iter().zip(&expected).any(|(a, b)| a.to_bits() != b.to_bits())
    {
        return Err(format!("design {label}: its parameters are not this space's design {label}"));
    }
    if r.metrics.len() != space.metrics.len() {
        return Err(format!(
            "design {label}: {} metrics, the space has {}",
            r.metrics.len(),
            space.metrics.len()
        ));
    }
    if r.metrics.iter().flatten().any(|m| !m.is_finite()) {
        return Err(format!("design {label}: a metric is not finite"));
    }
    match &r.status {
        super::Status::Invalid(_) => Ok(()),
        s if *s == super::evaluate::constraint_status(space, &r.metrics) => Ok(()),
        _ => Err(format!("design {label}: its status does not follow from its metrics and the constraints")),
    }
}

/// Merges the journals of every shard of `space` into the paper record and the sample records
/// in index order, checking they come from the same space file, that every shard of `1..=N` is
/// there once, that every design is there exactly once and in its own shard, and every record
/// with [`check_record`]. The records are moved, not copied.
pub fn merge(journals: Vec<Journal>, space: &Space) -> Result<(Record, Vec<Record>), ExploreError> {
    let err = |m: String| ExploreError::Merge { message: m };
    let designs = space.file.designs;
    let first = journals.first().ok_or_else(|| err("no shard given".into()))?;
    let n = first.header.shard.count();
    let (space_text, space_file) = (first.header.space.clone(), first.header.space_file.clone());
    let mut seen = vec![false; n];
    for j in &journals {
        if (&j.header.space, &j.header.space_file) != (&space_text, &space_file) {
            return Err(err(format!("shard {} comes from another space file", j.header.shard)));
        }
        if j.header.shard.count() != n {
            return Err(err(format!("shard {} is not one of {n} shards", j.header.shard)));
        }
        if std::mem::replace(&mut seen[j.header.shard.index() - 1], true) {
            return Err(err(format!("shard {} is given twice", j.header.shard)));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(err(format!("shard {}/{n} is missing", k + 1)));
    }
    let mut slots: Vec<Option<Record>> = Vec::new();
    slots.resize_with(designs, || None);
    let mut paper = None;
    for j in journals {
        let shard = j.header.shard;
        for r in j.records {
            check_record(space, &r).map_err(|m| err(format!("shard {shard}: {m}")))?;
            match r.origin {
                Origin::Paper => paper = paper.or(Some(r)),
                Origin::Sample(i) if !shard.contains(i) => {
                    return Err(err(format!(
                        "shard {shard} holds design {i}, which belongs to another shard"
                    )));
                }
                Origin::Sample(i) if slots[i].is_some() => {
                    return Err(err(format!("shard {shard} holds design {i} twice")));
                }
                Origin::Sample(i) => slots[i] = Some(r),
                Origin::Refined(_) => return Err(err(format!("shard {shard} holds a refined design"))),
            }
        }
    }
    let paper = paper.ok_or_else(|| err("no shard holds the paper design's record".into()))?;
    let missing = slots.iter().filter(|s| s.is_none()).count();
    if missing > 0 {
        return Err(err(format!("{missing} of {designs} designs are missing (an unfinished shard?)")));
    }
    Ok((paper, slots.into_iter().flatten().collect()))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rec(i: usize) -> Record {
        Record {
            origin: Origin::Sample(i),
            parameters: vec![0.1],
            metrics: vec![Some(1.0 / 3.0), None],
            status: super::super::evaluate::Status::Feasible,
        }
    }

    #[test]
    fn shards_partition_the_designs() {
        let n = 103;
        let mut all: Vec<usize> = (1..=4).flat_map(|i| Shard::new(i, 4).unwrap().indices(n)).collect();
        all.sort_unstable();
        assert_eq!(all, (0..n).collect::<Vec<_>>());
        assert!(Shard::new(3, 4).unwrap().contains(6));
    }

    #[test]
    fn a_torn_last_line_is_dropped() {
        let text =
            header_line("s.toml", "x", Shard::ALL) + &record_line(&rec(0)) + &record_line(&rec(1))[..10];
        let (j, complete) = read_journal("j", text.as_bytes()).unwrap();
        assert_eq!(j.records, vec![rec(0)], "lossless, and the torn line dropped");
        assert_eq!(complete as usize, text.len() - 10);
        assert!(parse_journal("j", "").is_err());
    }

    #[test]
    fn a_header_is_checked_as_the_command_line_is() {
        for (index, count) in [(0, 4), (5, 4), (1, 0), (1, MAX_SHARDS + 1), (usize::MAX, usize::MAX)] {
            let line = format!(
                "{{\"space_file\":\"s.toml\",\"space\":\"x\",\"shard\":{{\"index\":{index},\"count\":{count}}}}}\n"
            );
            let e = parse_journal("j", &line).unwrap_err().to_string();
            assert!(e.contains("journal j: line 1") && e.contains("must be I/N"), "{e}");
        }
    }

    #[test]
    fn a_design_recorded_twice_names_both_lines() {
        let text = header_line("s.toml", "x", Shard::ALL)
            + &record_line(&rec(0))
            + &record_line(&rec(1))
            + &record_line(&rec(0));
        let e = parse_journal("j", &text).unwrap_err().to_string();
        assert!(e.contains("design 0 is recorded twice, on lines 2 and 4"), "{e}");
        let far = header_line("s.toml", "x", Shard::ALL) + &record_line(&rec(MAX_DESIGNS));
        assert!(parse_journal("j", &far).unwrap_err().to_string().contains("beyond"));
        let long = header_line("s.toml", "x", Shard::ALL) + &"x".repeat(MAX_LINE_BYTES + 1) + "\n";
        assert!(parse_journal("j", &long).unwrap_err().to_string().contains("line 2: a line longer"));
    }
}
