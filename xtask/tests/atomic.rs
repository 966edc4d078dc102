//! Atomic outputs of `cargo xtask figures` and `urdf`: a failed, interrupted (SIGINT) or killed
//! (SIGKILL) run leaves the output folder byte for byte as the previous complete set, or as the
//! complete new set, and a failed or interrupted run leaves no staging folder behind.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;

/// Cheap figures at snapshot resolution: enough to make a set of several files per figure.
const FIGURES: [&str; 3] = ["so3_coverage", "lenarcic_dk_counts", "suh_fig10"];

fn xtask() -> Command {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
}

fn figures_cmd(out: &Path) -> Command {
    let mut c = xtask();
    c.args(["figures", "--snapshot", "--out"]).arg(out);
    for f in FIGURES {
        c.args(["--only", f]);
    }
    c.stdout(Stdio::null()).stderr(Stdio::null());
    c
}

/// A folder's files by name, with their bytes.
type Files = BTreeMap<String, Vec<u8>>;

/// Every file of `dir` with its bytes.
fn snapshot(dir: &Path) -> Files {
    let mut m = BTreeMap::new();
    for e in std::fs::read_dir(dir).unwrap().flatten() {
        m.insert(e.file_name().to_string_lossy().into_owned(), std::fs::read(e.path()).unwrap());
    }
    m
}

/// Leftover staging folders or temporary files beside `out`.
fn leftovers(out: &Path) -> Vec<String> {
    let name = out.file_name().unwrap().to_string_lossy().into_owned();
    std::fs::read_dir(out.parent().unwrap())
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(&format!(".{name}.")))
        .collect()
}

/// A fresh folder `root/out` holding the "old" set: a complete run whose files are then marked
/// (so the old and new sets differ in every file), plus one file no run writes.
fn setup(tag: &str) -> (PathBuf, Files, Files) {
    let root = std::env::temp_dir().join(format!("xtask-atomic-{tag}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&root);
    std::fs::create_dir_all(&root).unwrap();
    let out = root.join("out");
    assert!(figures_cmd(&out).status().unwrap().success());
    let new = snapshot(&out);
    assert!(new.len() >= FIGURES.len() + 2, "csv, svg and summary.json: {:?}", new.keys());
    for (name, bytes) in &new {
        let mut b = bytes.clone();
        b.extend_from_slice(b"\n<!-- old -->\n");
        std::fs::write(out.join(name), b).unwrap();
    }
    std::fs::write(out.join("notes.txt"), "kept by every run").unwrap();
    let old = snapshot(&out);
    let mut new = new;
    new.insert("notes.txt".into(), b"kept by every run".to_vec());
    (out, old, new)
}

#[test]
fn a_failure_at_any_figure_or_at_the_commit_leaves_the_old_set() {
    let (out, old, _) = setup("fail");
    for at in FIGURES.iter().copied().chain(["commit"]) {
        let status = figures_cmd(&out).env("XTASK_FAIL_AT", at).status().unwrap();
        assert_eq!(status.code(), Some(1), "failure injected at {at}");
        assert!(snapshot(&out) == old, "failure at {at} changed the output");
        assert!(leftovers(&out).is_empty(), "failure at {at} left {:?}", leftovers(&out));
    }
    std::fs::remove_dir_all(out.parent().unwrap()).ok();
}

/// Deterministic pseudo-random delays (ms) for the kills.
fn delays(n: usize, max_ms: u64) -> Vec<u64> {
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    (0..n)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x % max_ms
        })
        .collect()
}

fn kill_at_random_points(signal: nix::sys::signal::Signal, tag: &str, runs: usize, max_ms: u64) {
    let (out, old, new) = setup(tag);
    let (mut saw_old, mut saw_new) = (0, 0);
    for ms in delays(runs, max_ms) {
        let mut child = figures_cmd(&out).spawn().unwrap();
        std::thread::sleep(Duration::from_millis(ms));
        let pid = nix::unistd::Pid::from_raw(child.id() as i32);
        let _ = nix::sys::signal::kill(pid, signal);
        let status = child.wait().unwrap();
        let now = snapshot(&out);
        if now == old {
            saw_old += 1;
        } else if now == new {
            saw_new += 1;
            // Back to the old set for the next round.
            for (name, bytes) in &old {
                std::fs::write(out.join(name), bytes).unwrap();
            }
        } else {
            panic!("{signal} after {ms} ms ({status}) left a mix of the old and new sets");
        }
        if signal == nix::sys::signal::Signal::SIGINT {
            assert!(leftovers(&out).is_empty(), "SIGINT after {ms} ms left {:?}", leftovers(&out));
        }
    }
    eprintln!("{signal}: {saw_old} runs left the old set, {saw_new} the new set");
    std::fs::remove_dir_all(out.parent().unwrap()).ok();
}

#[test]
fn sigint_at_random_points_leaves_old_or_new_set_and_no_staging() {
    kill_at_random_points(nix::sys::signal::Signal::SIGINT, "int", 12, 1500);
}

/// The first ~150 ms, where the staging folder is created and filled with a copy of the old set
/// (a SIGINT there once left the staging folder behind: its deletion raced the copy).
#[test]
fn sigint_while_staging_is_set_up_leaves_no_staging() {
    kill_at_random_points(nix::sys::signal::Signal::SIGINT, "int-early", 40, 150);
}

#[test]
fn sigkill_at_random_points_leaves_old_or_new_set() {
    kill_at_random_points(nix::sys::signal::Signal::SIGKILL, "kill", 12, 1500);
}

#[test]
fn urdf_out_is_atomic_and_stdout_errors_are_handled() {
    let root = std::env::temp_dir().join(format!("xtask-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&root).unwrap();
    let file = root.join("arm.urdf");
    std::fs::write(&file, "old").unwrap();
    let status =
        xtask().args(["urdf", "korayem", "--out"]).arg(&file).env("XTASK_FAIL_AT", "urdf").status().unwrap();
    assert_eq!(status.code(), Some(1));
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "old");
    assert!(xtask().args(["urdf", "korayem", "--out"]).arg(&file).status().unwrap().success());
    assert!(std::fs::read_to_string(&file).unwrap().contains("<robot name=\"korayem\">"));
    assert!(leftovers(&file).is_empty());
    // A full standard output is an error with a message, not a panic.
    if let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") {
        let o = xtask().args(["urdf", "korayem"]).stdout(full).output().unwrap();
        assert_eq!(o.status.code(), Some(1));
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("cannot write to standard output"), "{err}");
    }
    std::fs::remove_dir_all(&root).ok();
}

#[test]
fn design_files_are_capped_and_bad_ones_named() {
    let o = xtask()
        .args(["figures", "--snapshot", "--only", "lenarcic_fig6", "--design", "/dev/zero", "--out"])
        .arg(std::env::temp_dir().join("xtask-never-written"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("larger than"), "{err}");
    assert!(!std::env::temp_dir().join("xtask-never-written").exists());
}

/// An output folder that cannot be created is an error before any figure is computed (the
/// staging folder is made first), so a long run does not fail only at its end.
#[test]
fn an_output_that_cannot_be_created_fails_before_the_compute() {
    let o =
        xtask().args(["figures", "--only", "lenarcic_fig6", "--out", "/dev/null/figures"]).output().unwrap();
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cannot create") && !err.contains("lenarcic_fig6"), "{err}");
}

/// A standard error whose reader has gone (a pipe into `head` that has exited) makes the
/// messages fail to write: the command still ends with its own status, not a panic's 101.
#[test]
fn a_broken_standard_error_is_not_a_panic() {
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let status = xtask().args(["figures", "--only", "no_such_figure"]).stderr(writer).status().unwrap();
    assert_eq!(status.code(), Some(1));
    let (reader, writer) = std::io::pipe().unwrap();
    drop(reader);
    let status = xtask().args(["figures", "--list"]).stdout(Stdio::null()).stderr(writer).status().unwrap();
    assert_eq!(status.code(), Some(0));
}
