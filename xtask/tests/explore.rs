//! `cargo xtask explore` end to end on small spaces at the test resolution: shards merge into
//! the bytes of a single run, an interrupted run resumes to the same bytes, and the front's
//! design files make `cargo xtask figures --design` reproduce their metrics, and the run's
//! report.html is complete and within its size.

use std::path::{Path, PathBuf};

use workspace_sweep::explore::report::finish;
use workspace_sweep::explore::shard::parse_journal;
use workspace_sweep::explore::{Origin, Shard};
use workspace_sweep::explore::{Record, Space};
use workspace_sweep::figure::{DesignFile, FigureContext, Resolution};
use xtask::explore::report::report_html_within;
use xtask::explore::{RECORDS, explore, merge_dirs, staging};

const SHOULDER: &str = r#"
mechanism = "parallel-shoulder"
designs = 14
seed = 5
resolution = "test"
[[parameter]]
field = "phi_r0_rad"
min = -1.5
max = -0.05
[[parameter]]
field = "r_p_over_h"
min = 0.15
max = 0.3
[[objective]]
metric = "min_delta_r"
direction = "maximize"
[[objective]]
metric = "min_leg_central_distance"
direction = "maximize"
[[constraint]]
metric = "overlap_min"
at_least = 0.0
[refine]
designs = 1
iterations = 4
"#;

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("explore-tests").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn same_files(a: &Path, b: &Path) {
    let (fa, fb) = (files(a), files(b));
    let names = |f: &[(String, Vec<u8>)]| f.iter().map(|x| x.0.clone()).collect::<Vec<_>>();
    assert_eq!(names(&fa), names(&fb));
    for ((n, x), (_, y)) in fa.iter().zip(&fb) {
        assert!(x == y, "{n} differs between {} and {}", a.display(), b.display());
    }
}

fn files(root: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else {
                out.push((p.strip_prefix(root).unwrap().display().to_string(), std::fs::read(&p).unwrap()));
            }
        }
    }
    out.sort();
    out
}

#[test]
fn shards_merge_and_resume_into_the_bytes_of_a_single_run() {
    let d = dir("shards");
    let space = d.join("space.toml");
    std::fs::write(&space, SHOULDER).unwrap();
    explore(&space, &d.join("single"), Shard::ALL, false).unwrap();
    let single = files(&d.join("single"));
    for name in
        ["designs.csv", "pareto.csv", "pareto.svg", "summary.json", "report.html", "space.toml", RECORDS]
    {
        assert!(single.iter().any(|(n, _)| n == name), "{name} missing");
    }
    assert!(!staging(&d.join("single")).exists(), "the staging folder is renamed into place");

    let shards: Vec<PathBuf> = (1..=3)
        .map(|i| {
            let out = d.join(format!("shard{i}"));
            explore(&space, &out, Shard::new(i, 3).unwrap(), false).unwrap();
            out
        })
        .collect();
    merge_dirs(&shards, &d.join("merged")).unwrap();
    same_files(&d.join("merged"), &d.join("single"));
    assert!(merge_dirs(&shards[..2], &d.join("bad")).unwrap_err().to_string().contains("missing"));

    // An interrupted run: the staging journal holds the paper, five designs and a torn line.
    let resumed = d.join("resumed");
    let text = std::fs::read_to_string(d.join("single").join(RECORDS)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let header = format!("{}\n", lines[0]);
    let journal = parse_journal("single", &text).unwrap();
    assert_eq!(journal.records.len(), 15);
    let mut partial = header.clone();
    for l in &lines[1..7] {
        partial.push_str(l);
        partial.push('\n');
    }
    partial.push_str(&lines[7][..20]);
    std::fs::create_dir_all(staging(&resumed)).unwrap();
    std::fs::write(staging(&resumed).join(RECORDS), partial).unwrap();
    explore(&space, &resumed, Shard::ALL, false).unwrap();
    same_files(&resumed, &d.join("single"));
}

fn headline(id: &str, design: &Path, name: &str) -> f64 {
    let spec = xtask::registry::all().into_iter().find(|f| f.id == id).unwrap();
    let text = std::fs::read_to_string(design).unwrap();
    let ctx = FigureContext {
        resolution: Resolution::Snapshot,
        design: Some(DesignFile { path: design.display().to_string(), text }),
    };
    let fig = (spec.run)(&ctx).unwrap();
    fig.headlines.iter().find(|h| h.name == name).unwrap_or_else(|| panic!("{name}")).value
}

#[test]
fn front_design_files_reproduce_their_metrics_in_the_figures() {
    let d = dir("figures");
    let space = d.join("space.toml");
    std::fs::write(&space, SHOULDER).unwrap();
    let out = d.join("out");
    explore(&space, &out, Shard::ALL, false).unwrap();
    let journal = parse_journal("r", &std::fs::read_to_string(out.join(RECORDS)).unwrap()).unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let front = summary["front"].as_array().unwrap();
    assert!(!front.is_empty());
    for label in front.iter().take(2) {
        let i: usize = label.as_str().unwrap().parse().unwrap();
        let rec = journal.records.iter().find(|r| r.origin == Origin::Sample(i)).unwrap();
        let file = out.join("designs").join(format!("front_{i:05}.json"));
        // The test resolution's grid is the figures' snapshot grid: the same numbers exactly.
        let fig = headline("lenarcic_fig6", &file, "min delta_R at design phi_R0");
        assert_eq!(Some(fig), rec.metrics[0], "{}", file.display());
    }

    let korayem = r#"
mechanism = "serial-arm-dh"
designs = 4
resolution = "test"
[[parameter]]
field = "path.centre_m[1]"
min = -0.1
max = 0.0
[[objective]]
metric = "peak_shoulder_torque"
direction = "minimize"
[refine]
designs = 0
"#;
    let space = d.join("korayem.toml");
    std::fs::write(&space, korayem).unwrap();
    let out = d.join("korayem");
    explore(&space, &out, Shard::ALL, false).unwrap();
    let journal = parse_journal("r", &std::fs::read_to_string(out.join(RECORDS)).unwrap()).unwrap();
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let i: usize = summary["front"][0].as_str().unwrap().parse().unwrap();
    let rec = journal.records.iter().find(|r| r.origin == Origin::Sample(i)).unwrap();
    let file = out.join("designs").join(format!("front_{i:05}.json"));
    let fig = headline(
        "korayem_fig7_torques",
        &file,
        "peak |outer-shoulder torque| (joints 3-5) with rim force, continuation branch from Table 2's base position",
    );
    assert_eq!(Some(fig), rec.metrics[0]);
}

/// The JSON of the script element `id` of a page.
fn script_json(page: &str, id: &str) -> serde_json::Value {
    let open = format!("<script id=\"{id}\" type=\"application/json\">");
    let start = page.find(&open).unwrap() + open.len();
    let end = start + page[start..].find("</script>").unwrap();
    serde_json::from_str(&page[start..end]).unwrap()
}

#[test]
fn a_run_writes_a_complete_report_with_every_front_design_and_its_scene() {
    let d = dir("report");
    let space = d.join("space.toml");
    std::fs::write(&space, SHOULDER).unwrap();
    let out = d.join("out");
    explore(&space, &out, Shard::ALL, false).unwrap();
    let page = std::fs::read_to_string(out.join("report.html")).unwrap();
    assert!(page.starts_with("<!DOCTYPE html>") && page.trim_end().ends_with("</html>"));
    assert!(page.len() < xtask::view::MAX_HTML_BYTES, "{} bytes", page.len());
    for key in [
        "{{TITLE}}",
        "{{REPORT_JSON}}",
        "{{THREE_JS}}",
        "{{VIEWER_JS}}",
        "{{VIEWER_CSS}}",
        "{{VIEWER_PANELS}}",
    ] {
        assert!(!page.contains(key), "{key} is filled");
    }
    assert_eq!(page.matches(xtask::view::THREE_JS).count(), 1, "three.js once");
    assert_eq!(page.matches(xtask::view::VIEWER_JS).count(), 1, "the viewer's script once");
    assert!(!page.contains("src=\"http") && !page.contains("href=\"http"), "nothing to load");

    let data = script_json(&page, "report-data");
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let designs = data["report"]["designs"].as_array().unwrap();
    let of_set = |set: &str| designs.iter().filter(|d| d["set"] == set).collect::<Vec<_>>();
    let front = of_set("front");
    assert_eq!(front.len() as u64, summary["front_size"].as_u64().unwrap());
    assert_eq!(of_set("paper").len(), 1);
    assert_eq!(of_set("refined").len(), summary["refinements"].as_array().unwrap().len());
    assert_eq!((of_set("feasible").len() + front.len()) as u64, summary["feasible"].as_u64().unwrap());
    let columns = data["report"]["columns"].as_array().unwrap().len();
    for d in front.iter().chain(&of_set("refined")) {
        let label = d["label"].as_str().unwrap();
        let scene = &data["scenes"][label];
        assert!(scene["parts"].as_array().is_some_and(|p| !p.is_empty()), "{label}: a scene");
        let file = d["file"].as_str().unwrap();
        assert!(out.join(file).is_file(), "{label}: its design file {file} is written");
        assert_eq!(d["values"].as_array().unwrap().len(), columns);
    }
    assert!(data["scenes"]["paper"]["parts"].is_array(), "the paper's design has a scene");
    assert!(of_set("feasible").iter().all(|d| data["scenes"].get(d["label"].as_str().unwrap()).is_none()));
    let clouds: usize = data["scenes"]
        .as_object()
        .unwrap()
        .values()
        .flat_map(|s| s["clouds"].as_array().unwrap())
        .map(|c| c["points"].as_array().unwrap().len())
        .max()
        .unwrap_or(0);
    assert!(clouds <= xtask::explore::report::REPORT_CLOUD_POINTS, "{clouds} points in a cloud");
}

/// The number of scenes of a report and the most points of a cloud in them.
fn scenes_and_cloud_points(page: &str) -> (usize, usize) {
    let data = script_json(page, "report-data");
    let scenes = data["scenes"].as_object().unwrap();
    let points = scenes
        .values()
        .flat_map(|s| s["clouds"].as_array().unwrap())
        .map(|c| c["points"].as_array().unwrap().len())
        .max()
        .unwrap_or(0);
    (scenes.len(), points)
}

#[test]
fn a_report_above_its_size_thins_its_clouds_then_leaves_out_scenes_then_refuses() {
    let d = dir("report-cap");
    let space_path = d.join("space.toml");
    std::fs::write(&space_path, SHOULDER).unwrap();
    let out = d.join("out");
    explore(&space_path, &out, Shard::ALL, false).unwrap();
    let journal = parse_journal("r", &std::fs::read_to_string(out.join(RECORDS)).unwrap()).unwrap();
    let file = DesignFile { path: "space.toml".into(), text: SHOULDER.into() };
    let space = Space::parse(&file, &xtask::registry::MECHANISMS).unwrap();
    let (paper, records): (Vec<Record>, Vec<Record>) =
        journal.records.into_iter().partition(|r| r.origin == Origin::Paper);
    let o = finish(&space, paper.into_iter().next().unwrap(), records);
    let full = report_html_within(&space, "space.toml", &o, usize::MAX).unwrap();
    assert_eq!(full, std::fs::read_to_string(out.join("report.html")).unwrap(), "the run's page");
    let (scenes, points) = scenes_and_cloud_points(&full);
    let shown = 1 + o.front.len() + o.refinements.len();
    assert_eq!(scenes, shown, "the paper's, the front's and the refined designs' scenes");
    assert!(points > 1);

    let thinned = report_html_within(&space, "space.toml", &o, full.len() - 1).unwrap();
    assert!(thinned.len() < full.len());
    assert_eq!(scenes_and_cloud_points(&thinned), (shown, 1), "every cloud down to one point");

    let fewer = report_html_within(&space, "space.toml", &o, thinned.len() - 1).unwrap();
    let (left, _) = scenes_and_cloud_points(&fewer);
    assert!(left < shown && fewer.len() < thinned.len(), "{left} of {shown} scenes");

    let e = report_html_within(&space, "space.toml", &o, 1000).unwrap_err().to_string();
    assert!(e.contains("without any scene") && e.contains("1000"), "{e}");
}
