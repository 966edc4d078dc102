//! Hostile inputs against every public entry point of workspace-sweep's sweep and figure
//! modules: no panic, no hang, and `Ok` always finite.

use proptest::prelude::*;
use test_support::{Outcome, array, check, hostile_f64, hostile_in};
use workspace_sweep::figure::{Column, DesignFile, Table, format_fixed};
use workspace_sweep::sweep::{Coverage, Extremum, Histogram, Stats, linspace, reduce};

#[test]
fn histograms() {
    check("Histogram::new", (array::<2, _>(hostile_in(-2.0, 2.0)), any::<usize>()), |([lo, hi], n)| {
        Outcome::of(Histogram::new(lo, hi, n).map(|h| h.bins().len()))
    });
    check(
        "Histogram::new (small counts)",
        (array::<2, _>(hostile_in(-2.0, 2.0)), 0usize..100),
        |([lo, hi], n)| Outcome::of(Histogram::new(lo, hi, n).map(|h| h.bins().len())),
    );
    let h0 = Histogram::new(-1.0, 1.0, 16).unwrap();
    check("Histogram::add_weighted", array::<2, _>(hostile_in(-2.0, 2.0)), |[x, w]| {
        let mut h = h0.clone();
        h.add_weighted(x, if w.is_finite() { w } else { 1.0 });
        Outcome::ok((h.bins().to_vec(), h.underflow(), h.overflow()))
    });
}

#[test]
fn accumulators() {
    check("reduce (Stats, Extremum, Coverage)", (0usize..20_000, hostile_f64()), |(n, x)| {
        let (s, (e, c)): (Stats, (Extremum<usize>, Coverage)) = reduce(
            n,
            || (Stats::default(), (Extremum::min(), Coverage::default())),
            |i| (if i % 7 == 3 { x } else { i as f64 }, (((i as f64 - 5.0).abs(), i), (i % 3 == 0, 1.0))),
        );
        let finite_inputs = x.is_finite() && x.abs() <= 1e300;
        if finite_inputs && s.count > 0 {
            Outcome::ok((s.sum, e.value(), c.fraction()))
        } else {
            Outcome::Err
        }
    });
}

#[test]
fn formatting() {
    check("format_fixed", (hostile_f64(), any::<usize>()), |(x, d)| {
        let s = format_fixed(x, d);
        if s.len() > 400 { Outcome::ok(f64::NAN) } else { Outcome::ok(()) }
    });
    check("Table::to_csv", (hostile_in(-1e6, 1e6), 0usize..64), |(x, d)| {
        let mut t = Table::new(vec![Column::new("x", "m", d)]);
        let _ = t.push(vec![x.into()]);
        Outcome::ok(t.to_csv())
    });
    check(
        "linspace",
        (array::<2, _>(hostile_in(-10.0, 10.0)), prop_oneof![0usize..1000, Just(usize::MAX)]),
        |([lo, hi], n)| Outcome::of(linspace(lo, hi, n)),
    );
}

#[derive(serde::Deserialize, Debug)]
#[serde(deny_unknown_fields)]
#[allow(dead_code)]
struct D {
    h: f64,
    n: Option<u32>,
}

#[test]
fn design_files() {
    let text = prop_oneof![
        "[ -~\n]{0,64}",
        Just("h = 1e400".to_string()),
        Just("h = nan\n".to_string()),
        Just("h = 0.5\nextra = 1\n".to_string()),
        Just("{\"h\": 1e999}".to_string()),
    ];
    check(
        "DesignFile::parse",
        (text, prop_oneof![Just("d.toml"), Just("d.json"), Just("d.yaml")]),
        |(text, path)| {
            let f = DesignFile { path: path.into(), text };
            Outcome::of(f.parse::<D>().map(|d| d.h))
        },
    );
}
