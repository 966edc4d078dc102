//! Design-exploration speed at the default metric resolution: one design's metrics per
//! mechanism (the groups of its worked example, every group, and each group alone), and a whole
//! exploration of 1 000 designs of each worked example (evaluation only; the refinement is
//! excluded), and of 200 designs of Korayem's with the workspace volume too (its goal counts the
//! volume; the worked example does not ask for it).
//! Goals (designs/s, this 2-core machine): parallel shoulder >= 200, Suh >= 500, Korayem >= 50.

use std::hint::black_box;
use std::path::Path;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use workspace_sweep::explore::evaluate::evaluate_samples;
use workspace_sweep::explore::{MetricResolution, Space};
use workspace_sweep::figure::DesignFile;

fn space(file: &str, designs: usize) -> Space {
    space_reporting(file, designs, &[])
}

/// The worked example's space with `designs` designs, reporting `extra` metrics besides its own
/// (so that their groups are evaluated too).
fn space_reporting(file: &str, designs: usize, extra: &[&str]) -> Space {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../docs/designs").join(file);
    let text = std::fs::read_to_string(&path).unwrap();
    let quoted: String = extra.iter().map(|m| format!("\"{m}\", ")).collect();
    let text = text.replacen("report = [", &format!("report = [{quoted}"), 1);
    let text = text.replacen(
        &text.lines().find(|l| l.starts_with("designs =")).unwrap().to_string(),
        &format!("designs = {designs}"),
        1,
    );
    Space::parse(&DesignFile { path: file.into(), text }, &xtask::registry::MECHANISMS).unwrap()
}

const EXAMPLES: [(&str, &str); 3] = [
    ("parallel-shoulder", "lenarcic-space.toml"),
    ("actuated-arm", "suh-space.toml"),
    ("serial-arm-dh", "korayem-space.toml"),
];

fn one_design(c: &mut Criterion) {
    let mut g = c.benchmark_group("explore/one_design");
    g.sample_size(10);
    for (name, file) in EXAMPLES {
        let s = space(file, 1);
        g.bench_function(format!("{name}/example_metrics"), |b| {
            b.iter(|| black_box(evaluate_samples(&s, &[0])))
        });
        let mech = xtask::registry::resolve(name).unwrap();
        let v = mech.paper_design();
        g.bench_function(format!("{name}/all_metrics"), |b| {
            b.iter(|| black_box(mech.evaluate_all(&v, MetricResolution::Default).unwrap()))
        });
        // Each group on its own: which one an exploration pays for.
        for (k, grp) in mech.groups().iter().enumerate() {
            g.bench_function(format!("{name}/group/{}", grp.name), |b| {
                b.iter(|| black_box(mech.evaluate(&v, &[k], MetricResolution::Default).unwrap()))
            });
        }
    }
    g.finish();
}

fn thousand_designs(c: &mut Criterion) {
    let mut g = c.benchmark_group("explore/1000_designs");
    g.sample_size(10);
    g.throughput(Throughput::Elements(1000));
    for (name, file) in EXAMPLES {
        let s = space(file, 1000);
        let all: Vec<usize> = (0..1000).collect();
        g.bench_function(name, |b| b.iter(|| black_box(evaluate_samples(&s, &all))));
    }
    g.finish();
    // The example's space with the workspace group as well, 200 designs (a volume costs many
    // path groups).
    let mut g = c.benchmark_group("explore/200_designs");
    g.sample_size(10);
    g.throughput(Throughput::Elements(200));
    let s = space_reporting("korayem-space.toml", 200, &["workspace_volume"]);
    let all: Vec<usize> = (0..200).collect();
    g.bench_function("serial-arm-dh_with_volume", |b| b.iter(|| black_box(evaluate_samples(&s, &all))));
    g.finish();
}

criterion_group!(benches, one_design, thousand_designs);
criterion_main!(benches);
