//! Every committed design file runs through every figure, every export and the 3D view of its
//! mechanism:
//! the example designs of `docs/designs/` and the front and refined designs that
//! `cargo xtask explore` wrote under `docs/explore/*/designs/`. A figure may report that it does
//! not apply to a design (it is then skipped with its reason in `summary.json`); none may fail.

use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().unwrap().to_path_buf()
}

/// The mechanism a committed design file describes, from where it lies: `(figures name,
/// export model)`.
fn mechanism_of(path: &Path) -> Option<(&'static str, &'static str)> {
    let text = path.to_string_lossy();
    [
        ("lenarcic", "parallel-shoulder", "lenarcic"),
        ("parallel-shoulder", "parallel-shoulder", "lenarcic"),
        ("suh", "actuated-arm", "suh"),
        ("actuated-arm", "actuated-arm", "suh"),
        ("korayem", "serial-arm-dh", "korayem"),
        ("serial-arm-dh", "serial-arm-dh", "korayem"),
        ("chain", "chain", "chain"),
    ]
    .into_iter()
    .find(|(key, _, _)| {
        let in_folder = text.contains(&format!("docs/explore/{key}/designs/"));
        let named = path.file_name().is_some_and(|n| n.to_string_lossy().starts_with(&format!("{key}-")));
        in_folder || named
    })
    .map(|(_, figures, export)| (figures, export))
}

/// Every committed design file (a space file, `*-space.toml`, describes a search, not a design).
fn design_files() -> Vec<PathBuf> {
    let root = root();
    let mut dirs = vec![root.join("docs/designs")];
    for e in std::fs::read_dir(root.join("docs/explore")).unwrap().flatten() {
        if e.path().join("designs").is_dir() {
            dirs.push(e.path().join("designs"));
        }
    }
    let mut files: Vec<PathBuf> = dirs
        .iter()
        .flat_map(|d| std::fs::read_dir(d).unwrap().flatten().map(|e| e.path()))
        .filter(|p| {
            let name = p.file_name().unwrap().to_string_lossy();
            (name.ends_with(".toml") || name.ends_with(".json")) && !name.ends_with("-space.toml")
        })
        .collect();
    files.sort();
    files
}

/// Runs `cmd`, returning its standard error, or a message naming the file on failure.
fn run(mut cmd: Command, what: &str) -> Result<String, String> {
    let out = cmd.output().map_err(|e| format!("{what}: {e}"))?;
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    if out.status.success() { Ok(stderr) } else { Err(format!("{what} failed ({}):\n{stderr}", out.status)) }
}

/// One design through `figures --snapshot` (every figure of its mechanism, no `--only`) and
/// through the MJCF and URDF exports and the 3D view; a chain file through the URDF export.
fn check_design(file: &Path, scratch: &Path) -> Result<(), String> {
    let (mechanism, model) = mechanism_of(file).ok_or_else(|| format!("{}: no mechanism", file.display()))?;
    let stem = file.file_stem().unwrap().to_string_lossy().into_owned();
    let tag =
        format!("{}-{stem}", file.parent().unwrap().parent().unwrap().file_name().unwrap().to_string_lossy());
    let out = scratch.join(&tag);
    if model == "chain" {
        // A chain file has no figures of its own; its export is the URDF.
        let mut urdf = Command::new(env!("CARGO_BIN_EXE_xtask"));
        urdf.args(["urdf", "chain", "--design"])
            .arg(file)
            .arg("--out")
            .arg(scratch.join(format!("{tag}.urdf")));
        return run(urdf, &format!("urdf chain --design {}", file.display())).map(|_| ());
    }
    let mut figures = Command::new(env!("CARGO_BIN_EXE_xtask"));
    figures
        .args(["figures", "--snapshot", "--mechanism", mechanism, "--design"])
        .arg(file)
        .arg("--out")
        .arg(&out);
    run(figures, &format!("figures --design {}", file.display()))?;
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).map_err(|e| e.to_string())?)
            .map_err(|e| e.to_string())?;
    let entries = summary["figures"].as_object().ok_or("summary.json without figures")?;
    for (id, entry) in entries {
        let skipped = entry.get("skipped").is_some();
        let has_table = out.join(format!("{id}.csv")).is_file();
        if skipped == has_table {
            return Err(format!(
                "{}: figure {id} is neither computed nor skipped with a reason",
                file.display()
            ));
        }
    }
    let mut mjcf = Command::new(env!("CARGO_BIN_EXE_xtask"));
    mjcf.args(["mjcf", model, "--design"]).arg(file).arg("--out").arg(scratch.join(format!("{tag}.xml")));
    run(mjcf, &format!("mjcf {model} --design {}", file.display()))?;
    // The URDF (a tree, or a closed loop's spanning tree) and the 3D view.
    let mut urdf = Command::new(env!("CARGO_BIN_EXE_xtask"));
    urdf.args(["urdf", model, "--design"]).arg(file).arg("--out").arg(scratch.join(format!("{tag}.urdf")));
    run(urdf, &format!("urdf {model} --design {}", file.display()))?;
    let mut view = Command::new(env!("CARGO_BIN_EXE_xtask"));
    view.args(["view", "--snapshot", "--mechanism", model, "--design"])
        .arg(file)
        .arg("--out")
        .arg(scratch.join(format!("{tag}.html")));
    run(view, &format!("view --mechanism {model} --design {}", file.display()))?;
    Ok(())
}

#[test]
fn every_committed_design_runs_through_every_figure_and_export() {
    let files = design_files();
    assert!(files.len() >= 4, "found only {files:?}");
    let scratch = std::env::temp_dir().join(format!("xtask-design-files-{}", std::process::id()));
    std::fs::create_dir_all(&scratch).unwrap();
    // Two at a time: each run is itself parallel, and the machine has two cores.
    let (left, right) = files.split_at(files.len() / 2);
    let failures: Vec<String> = std::thread::scope(|s| {
        let a = s.spawn(|| left.iter().filter_map(|f| check_design(f, &scratch).err()).collect::<Vec<_>>());
        let b = s.spawn(|| right.iter().filter_map(|f| check_design(f, &scratch).err()).collect::<Vec<_>>());
        let mut v = a.join().unwrap();
        v.extend(b.join().unwrap());
        v
    });
    let _ = std::fs::remove_dir_all(&scratch);
    assert!(
        failures.is_empty(),
        "{} of {} design files failed:\n{}",
        failures.len(),
        files.len(),
        failures.join("\n")
    );
}
