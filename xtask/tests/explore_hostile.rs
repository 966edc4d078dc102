//! Hostile inputs against the exploration's public entry points: the metric groups of every
//! mechanism on designs with one hostile number, the space-file parser with hostile ranges and
//! bounds, and the shard and journal parsers on arbitrary text.

use proptest::prelude::*;
use serde_json::Value;
use test_support::{Outcome, check, hostile_f64};
use workspace_sweep::explore::shard::{Shard, parse_journal};
use workspace_sweep::explore::{MetricResolution, Space};
use workspace_sweep::figure::DesignFile;
use xtask::registry::MECHANISMS;

/// Every numeric leaf of a design value, as (path through objects and arrays).
fn leaves(v: &Value, at: &mut Vec<Value>, out: &mut Vec<Vec<Value>>) {
    match v {
        Value::Object(m) => m.iter().for_each(|(k, x)| {
            at.push(Value::String(k.clone()));
            leaves(x, at, out);
            at.pop();
        }),
        Value::Array(a) => a.iter().enumerate().for_each(|(i, x)| {
            at.push(Value::from(i));
            leaves(x, at, out);
            at.pop();
        }),
        Value::Number(_) => out.push(at.clone()),
        _ => {}
    }
}

fn set(v: &mut Value, path: &[Value], x: f64) {
    let mut cur = v;
    for s in path {
        cur = match s {
            Value::String(k) => &mut cur[k.as_str()],
            _ => &mut cur[s.as_u64().unwrap_or(0) as usize],
        };
    }
    // Non-finite numbers have no JSON form: they arrive as null, which the check must reject.
    *cur = serde_json::Number::from_f64(x).map_or(Value::Null, Value::Number);
}

#[test]
fn hostile_metric_groups() {
    for mech in MECHANISMS.iter().filter(|m| !m.groups().is_empty()) {
        let paper = mech.paper_design();
        let mut paths = Vec::new();
        leaves(&paper, &mut Vec::new(), &mut paths);
        let n = paths.len();
        check(mech.names().canonical, (0..n, hostile_f64()), |(k, x)| {
            let mut v = paper.clone();
            set(&mut v, &paths[k], x);
            match mech.evaluate_all(&v, MetricResolution::Test) {
                Ok(values) => Outcome::Ok(values.into_iter().map(|(_, x)| x).collect()),
                Err(_) => Outcome::Err,
            }
        });
    }
}

const SPACE: &str = "mechanism = \"parallel-shoulder\"\ndesigns = DESIGNS\n[[parameter]]\nfield = \"phi_r0_rad\"\nmin = MIN\nmax = MAX\n[[objective]]\nmetric = \"min_delta_r\"\ndirection = \"maximize\"\n[[constraint]]\nmetric = \"overlap_min\"\nat_least = BOUND\n";

#[test]
fn hostile_space_files() {
    let spec = (hostile_f64(), hostile_f64(), hostile_f64(), any::<u64>());
    check("Space::parse", spec, |(lo, hi, bound, designs)| {
        let text = SPACE
            .replace("DESIGNS", &designs.to_string())
            .replace("MIN", &format!("{lo:?}"))
            .replace("MAX", &format!("{hi:?}"))
            .replace("BOUND", &format!("{bound:?}"));
        let file = DesignFile { path: "s.toml".into(), text };
        match Space::parse(&file, &MECHANISMS) {
            Ok(s) => {
                let p = &s.parameters[0];
                Outcome::Ok(vec![p.min, p.max, s.constraints[0].at_least])
            }
            Err(_) => Outcome::Err,
        }
    });
}

#[test]
fn hostile_shard_and_journal_text() {
    check("Shard::parse", ".{0,40}", |t: String| Outcome::of(Shard::parse(&t).map(|_| 0.0)));
    check("parse_journal", ".{0,400}", |t: String| {
        Outcome::of(
            parse_journal("j", &t)
                .map(|j| j.records.iter().flat_map(|r| r.parameters.clone()).collect::<Vec<f64>>()),
        )
    });
}
