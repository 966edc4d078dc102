//! Scaling past one machine: shard `I/N` evaluates the designs whose index is `I - 1` modulo
//! `N`; each shard keeps its records in a journal (one JSON line per design, lossless), and the
//! merge of all `N` journals gives exactly the records, and so the bytes, of a single run.
//!
//! The journal is also what a run resumes from: a line is trusted only when it is complete (a
//! run killed mid-write leaves a last line without its newline, which is dropped and redone).

use serde::{Deserialize, Serialize};

use super::ExploreError;
use super::evaluate::{Origin, Record};

/// Most shards.
pub const MAX_SHARDS: usize = 1 << 16;

/// Shard `index` of `count` (1-based, like `split -n K/N`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct Shard {
    /// 1..=count.
    pub index: usize,
    /// Number of shards.
    pub count: usize,
}

impl Shard {
    /// The whole run.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// Parses `I/N` with 1 <= I <= N <= 65536.
    ///
    /// ```
    /// use workspace_sweep::explore::shard::Shard;
    /// assert_eq!(Shard::parse("2/4").unwrap(), Shard { index: 2, count: 4 });
    /// assert!(Shard::parse("0/4").is_err() && Shard::parse("5/4").is_err() && Shard::parse("x").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Self, ExploreError> {
        let bad = || ExploreError::Shard { text: text.chars().take(40).collect() };
        let (i, n) = text.split_once('/').ok_or_else(bad)?;
        let (index, count): (usize, usize) =
            (i.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if index == 0 || index > count || count > MAX_SHARDS {
            return Err(bad());
        }
        Ok(Self { index, count })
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
    /// The shard.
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

/// Parses a journal, dropping an incomplete last line. `name` is used in messages.
pub fn parse_journal(name: &str, text: &str) -> Result<Journal, ExploreError> {
    let bad = |line: usize, e: &dyn std::fmt::Display| ExploreError::Journal {
        path: name.to_string(),
        message: format!("line {line}: {e}"),
    };
    let complete = &text[..text.rfind('\n').map_or(0, |k| k + 1)];
    let mut lines = complete.lines();
    let header: JournalHeader = serde_json::from_str(lines.next().ok_or_else(|| bad(1, &"empty journal"))?)
        .map_err(|e| bad(1, &e))?;
    let records = lines
        .enumerate()
        .map(|(k, l)| serde_json::from_str::<Record>(l).map_err(|e| bad(k + 2, &e)))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Journal { header, records })
}

/// Merges the journals of every shard of one space into the paper record and the sample
/// records in index order, checking they come from the same space file, that every shard of
/// `1..=N` is there once, and that every design is there exactly once.
pub fn merge(journals: &[Journal], designs: usize) -> Result<(Record, Vec<Record>), ExploreError> {
    let err = |m: String| ExploreError::Merge { message: m };
    let first = journals.first().ok_or_else(|| err("no shard given".into()))?;
    let n = first.header.shard.count;
    let mut seen = vec![false; n];
    for j in journals {
        if (&j.header.space, &j.header.space_file) != (&first.header.space, &first.header.space_file) {
            return Err(err(format!("shard {} comes from another space file", j.header.shard)));
        }
        if j.header.shard.count != n {
            return Err(err(format!("shard {} is not one of {n} shards", j.header.shard)));
        }
        if std::mem::replace(&mut seen[j.header.shard.index - 1], true) {
            return Err(err(format!("shard {} is given twice", j.header.shard)));
        }
    }
    if let Some(k) = seen.iter().position(|s| !s) {
        return Err(err(format!("shard {}/{n} is missing", k + 1)));
    }
    let mut slots: Vec<Option<Record>> = vec![None; designs];
    let mut paper = None;
    for r in journals.iter().flat_map(|j| &j.records) {
        match r.origin {
            Origin::Paper => paper = paper.or_else(|| Some(r.clone())),
            Origin::Sample(i) if i < designs => slots[i] = Some(r.clone()),
            _ => return Err(err(format!("record {} does not belong to this space", r.origin.label()))),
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

    #[test]
    fn shards_partition_the_designs() {
        let n = 103;
        let mut all: Vec<usize> = (1..=4).flat_map(|i| Shard { index: i, count: 4 }.indices(n)).collect();
        all.sort_unstable();
        assert_eq!(all, (0..n).collect::<Vec<_>>());
        assert!(Shard { index: 3, count: 4 }.contains(6));
    }

    #[test]
    fn a_torn_last_line_is_dropped() {
        let rec = Record {
            origin: Origin::Sample(0),
            parameters: vec![0.1],
            metrics: vec![Some(1.0 / 3.0), None],
            status: super::super::evaluate::Status::Feasible,
        };
        let text = header_line("s.toml", "x", Shard::ALL) + &record_line(&rec) + &record_line(&rec)[..10];
        let j = parse_journal("j", &text).unwrap();
        assert_eq!(j.records, vec![rec.clone()], "lossless, and the torn line dropped");
        assert!(parse_journal("j", "").is_err());
        assert!(merge(&[j.clone(), j.clone()], 1).is_err(), "a shard twice");
    }
}
