//! End-to-end tests of the machinery on a toy mechanism with known fronts.

use super::evaluate::{evaluate_paper, evaluate_samples};
use super::metric::{Better, DesignError, MetricGroup, MetricResolution, MetricSpec};
use super::report::{designs_csv, finish, pareto_csv, summary};
use super::shard::{Journal, JournalHeader, Shard, merge};
use super::*;
use crate::figure::DesignFile;
use crate::mechanism::{Mechanism, Names, Registered, Registration};

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Toy {
    x: f64,
    y: f64,
    inner: Inner,
}

#[derive(serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct Inner {
    w: [f64; 2],
}

fn toy(t: &Toy) -> Result<(), DesignError> {
    if t.x.is_nan() || t.x.abs() > 10.0 {
        return Err(format!("x = {} is outside [-10, 10]", t.x).into());
    }
    Ok(())
}

fn eval(t: &Toy, res: MetricResolution) -> Result<Vec<f64>, DesignError> {
    if t.y > 2.5 {
        return Err("y above 2.5 cannot be computed".into());
    }
    // A reduction like the mechanisms' sweeps (the resolution picks its length).
    let n = res.pick(10, 100, 1000);
    let s: crate::sweep::Stats =
        crate::sweep::reduce(n, Default::default, |i| t.inner.w[0] * i as f64 / n as f64);
    Ok(vec![t.x * t.x + t.y * t.y, (t.x - 2.0).powi(2) + t.y * t.y, t.x + t.y, s.max])
}

struct ToyMechanism;

const fn m(name: &'static str) -> MetricSpec {
    MetricSpec::new(name, "1", Better::Lower, "toy")
}

impl Registration for ToyMechanism {
    type Design = Toy;
    type Built = Toy;
    const NAMES: Names = Names { canonical: "toy", aliases: &["plaything"] };
    const DESIGN_TYPE: &'static str = "Toy";
    const GROUPS: &'static [MetricGroup<Toy>] = &[MetricGroup {
        name: "toy",
        resolution: "n = 10, 100, 1000",
        metrics: &[m("f1"), m("f2"), m("sum"), m("w_max")],
        eval,
    }];
    fn paper_design() -> Toy {
        Toy { x: 1.0, y: 1.0, inner: Inner { w: [1.0, 2.0] } }
    }
    fn build(d: &Toy) -> Result<Toy, DesignError> {
        toy(d)?;
        Ok(Toy { x: d.x, y: d.y, inner: Inner { w: d.inner.w } })
    }
}

static TOY: Registered<ToyMechanism> = Registered::new();

fn mechanism() -> &'static dyn Mechanism {
    &TOY
}

const SPACE: &str = r#"
mechanism = "toy"
designs = 200
seed = 3
resolution = "test"
report = ["w_max"]
[design]
inner = { w = [0.5, 2.0] }
[[parameter]]
field = "x"
min = -1.0
max = 3.0
[[parameter]]
field = "y"
min = -1.0
max = 3.0
[[objective]]
metric = "f1"
direction = "minimize"
[[objective]]
metric = "f2"
direction = "minimize"
[[constraint]]
metric = "sum"
at_least = 0.5
[refine]
designs = 2
iterations = 60
"#;

fn space(text: &str) -> Result<Space, ExploreError> {
    Space::parse(&DesignFile { path: "s.toml".into(), text: text.into() }, &[mechanism()])
}

#[test]
fn bad_space_files_are_clear_errors() {
    let cases = [
        (SPACE.replace("field = \"y\"", "field = \"z\""), "field `z`"),
        (SPACE.replace("metric = \"f2\"", "metric = \"f3\""), "unknown metric `f3`"),
        (SPACE.replace("max = 3.0\n[[parameter]]", "max = 11.0\n[[parameter]]"), "x = 11"),
        (SPACE.replace("designs = 200", "designs = 0"), "designs"),
        (SPACE.replace("mechanism = \"toy\"", "mechanism = \"robot\""), "unknown mechanism"),
        (SPACE.replace("seed = 3", "seed = 3\ncolour = 1"), "unknown field"),
        (SPACE.replace("w = [0.5, 2.0]", "v = 1.0"), "inner.v"),
        (SPACE.replace("at_least = 0.5", ""), "at_least or at_most"),
        (
            SPACE.replace("min = -1.0\nmax = 3.0\n[[objective]]", "min = 3.0\nmax = -1.0\n[[objective]]"),
            "min < max",
        ),
    ];
    for (text, expected) in cases {
        let e = space(&text).unwrap_err().to_string();
        assert!(e.contains(expected), "{expected}: {e}");
    }
}

fn run(s: &Space) -> Outcome {
    let records = evaluate_samples(s, &(0..s.file.designs).collect::<Vec<_>>());
    finish(s, evaluate_paper(s), records)
}

#[test]
fn the_front_of_two_paraboloids_is_the_segment_between_their_minima() {
    let s = space(SPACE).unwrap();
    let o = run(&s);
    assert_eq!(o.records.len(), 200);
    // Invalid (y > 2.5) and infeasible (x + y < 0.5) designs are kept with their reasons.
    let invalid = o.records.iter().find(|r| r.status.name() == "invalid").unwrap();
    assert!(invalid.status.reason().contains("y above 2.5"), "{:?}", invalid.status);
    let infeasible = o.records.iter().find(|r| r.status.name() == "infeasible").unwrap();
    assert!(infeasible.status.reason().starts_with("sum = "), "{:?}", infeasible.status);
    // The unconstrained front is y = 0, 0 <= x <= 2; x + y >= 0.5 bends its end at x < 0.5; 200 points sample it near y = 0.
    for &i in &o.front {
        let p = &o.records[i].parameters;
        assert!(p[1].abs() < 0.5 && p[0] > 0.0 && p[0] < 2.3, "{p:?}");
    }
    assert!(o.front.len() >= 3);
    // The paper's (1, 1) is dominated by front points near (1, 0).
    let sum = summary(&s, &o);
    assert!(!sum["paper"]["dominated_by_front_designs"].as_array().unwrap().is_empty(), "{sum}");
    // Refinement moves the best design of f1 towards x + y = 0.5 at y = x (f1 = 0.125).
    let r = &o.refinements[0];
    assert!(r.gain >= 0.0 && r.record.is_feasible());
    assert!(r.after < r.before && r.after < 0.2, "{r:?}");
    // The resolution reaches the metrics and the design overrides the base.
    assert_eq!(o.paper.metrics[3], Some(0.5 * 9.0 / 10.0));
}

#[test]
fn bit_identical_at_any_thread_count_and_through_shards() {
    let s = space(&SPACE.replace("designs = 200", "designs = 61")).unwrap();
    let pool = |n| rayon::ThreadPoolBuilder::new().num_threads(n).build().unwrap();
    let one = pool(1).install(|| run(&s));
    let three = pool(3).install(|| run(&s));
    assert_eq!(one, three);
    let journals: Vec<Journal> = (1..=4)
        .map(|i| {
            let shard = Shard::new(i, 4).unwrap();
            let mut records = vec![evaluate_paper(&s)];
            records.extend(evaluate_samples(&s, &shard.indices(61)));
            Journal {
                header: JournalHeader { space_file: "s.toml".into(), space: s.text.clone(), shard },
                records,
            }
        })
        .rev()
        .collect();
    let (paper, records) = merge(journals.clone(), &s).unwrap();
    let merged = finish(&s, paper, records);
    assert_eq!(designs_csv(&s, &merged), designs_csv(&s, &one));
    assert_eq!(pareto_csv(&s, &merged), pareto_csv(&s, &one));
    assert_eq!(summary(&s, &merged), summary(&s, &one));
    assert!(merge(journals[..3].to_vec(), &s).unwrap_err().to_string().contains("missing"));
    // A record moved to another shard, a design twice, a forged number: each an error.
    let mut moved = journals.clone();
    let r = moved[0].records.pop().unwrap();
    moved[1].records.push(r);
    assert!(merge(moved, &s).unwrap_err().to_string().contains("belongs to another shard"));
    let mut twice = journals.clone();
    let r = twice[0].records[1].clone();
    twice[0].records.push(r);
    assert!(merge(twice, &s).unwrap_err().to_string().contains("twice"));
    let mut forged = journals.clone();
    forged[2].records[1].parameters[0] += 1e-9;
    assert!(merge(forged, &s).unwrap_err().to_string().contains("parameters are not"));
    let mut short = journals;
    short[3].records[1].metrics.pop();
    assert!(merge(short, &s).unwrap_err().to_string().contains("metrics, the space has"));
}
