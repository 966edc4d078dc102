//! Output targets and full disks (issue 29): an `--out` that names an existing non-directory is
//! an error before any work (figures, explore); single-file outputs (urdf, mjcf) replace only a
//! regular file and refuse a directory, a fifo, a socket, a device or a symlink to one; a
//! write that fails part-way (the hidden hook `XTASK_FAIL_AT=enospc:NAME[@K]`, a full disk)
//! leaves the old outputs as they were and an exploration's journal resumable; explore's
//! journal errors name the file and the way out (`--restart`).

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const SPACE: &str = r#"
mechanism = "parallel-shoulder"
designs = 12
seed = 5
resolution = "test"
[[parameter]]
field = "phi_r0_rad"
min = -1.5
max = -0.05
[[objective]]
metric = "min_delta_r"
direction = "maximize"
[[objective]]
metric = "min_leg_central_distance"
direction = "maximize"
[refine]
designs = 0
"#;

fn xtask(args: &[&str], at: &Path) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask")).args(args).current_dir(at).output().unwrap()
}

fn xtask_env(args: &[&str], at: &Path, fail_at: &str) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .current_dir(at)
        .env("XTASK_FAIL_AT", fail_at)
        .output()
        .unwrap()
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn dir(name: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR")).join("outputs-tests").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The names in `d`, sorted.
fn names(d: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(d)
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// Every file under `root` with its bytes, sorted by path.
fn tree(root: &Path) -> Vec<(String, Vec<u8>)> {
    let mut out = Vec::new();
    let mut stack = vec![root.to_path_buf()];
    while let Some(d) = stack.pop() {
        for e in std::fs::read_dir(&d).unwrap().flatten() {
            let p = e.path();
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
fn figures_and_explore_refuse_an_out_that_is_a_file_before_any_work() {
    let d = dir("out-file");
    std::fs::write(d.join("space.toml"), SPACE).unwrap();
    std::fs::write(d.join("mine"), "the user's file").unwrap();
    std::os::unix::fs::symlink(d.join("mine"), d.join("link")).unwrap();
    std::os::unix::fs::symlink("/dev/null", d.join("dev")).unwrap();
    for out in ["mine", "link", "dev"] {
        for args in [
            vec!["figures", "--snapshot", "--only", "so3_coverage", "--out", out],
            vec!["explore", "space.toml", "--out", out],
        ] {
            let o = xtask(&args, &d);
            assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
            assert!(stderr(&o).contains("not a folder"), "{args:?}: {}", stderr(&o));
            assert!(!stderr(&o).contains("so3_coverage"), "refused before the compute: {}", stderr(&o));
        }
    }
    assert_eq!(std::fs::read_to_string(d.join("mine")).unwrap(), "the user's file");
    assert!(std::fs::symlink_metadata(d.join("link")).unwrap().file_type().is_symlink());
    assert_eq!(names(&d), ["dev", "link", "mine", "space.toml"], "nothing made, moved or left");
    // A symlink to a folder stands for the folder: the link stays, the folder gets the set.
    std::fs::create_dir(d.join("real")).unwrap();
    std::os::unix::fs::symlink(d.join("real"), d.join("to-real")).unwrap();
    let o = xtask(&["figures", "--snapshot", "--only", "so3_coverage", "--out", "to-real"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::symlink_metadata(d.join("to-real")).unwrap().file_type().is_symlink());
    assert!(d.join("real/so3_coverage.csv").is_file());
}

#[test]
fn single_file_outputs_replace_only_a_regular_file() {
    let d = dir("single-file");
    std::fs::create_dir(d.join("folder")).unwrap();
    assert!(Command::new("mkfifo").arg(d.join("fifo")).status().unwrap().success());
    let _socket = std::os::unix::net::UnixListener::bind(d.join("socket")).unwrap();
    std::os::unix::fs::symlink("/dev/null", d.join("to-dev")).unwrap();
    std::os::unix::fs::symlink(d.join("folder"), d.join("to-folder")).unwrap();
    std::os::unix::fs::symlink(d.join("nothing"), d.join("dangling")).unwrap();
    // A character device of our own (root, as CI runs; skipped where mknod is not allowed).
    let device =
        Command::new("mknod").arg(d.join("null")).args(["c", "1", "3"]).status().is_ok_and(|s| s.success());
    let mut targets = vec!["folder", "fifo", "socket", "to-dev", "to-folder", "dangling"];
    if device {
        targets.push("null");
    } else {
        eprintln!("mknod is not permitted here: the device case is covered by the symlink to /dev/null");
    }
    let before = names(&d);
    for t in &targets {
        for args in [vec!["urdf", "korayem", "--out", t], vec!["mjcf", "korayem", "--out", t]] {
            let o = xtask(&args, &d);
            assert_eq!(o.status.code(), Some(1), "{args:?}: {}", stderr(&o));
            assert!(stderr(&o).contains("only a regular file is replaced"), "{args:?}: {}", stderr(&o));
        }
    }
    assert_eq!(names(&d), before, "nothing replaced, made or left behind");
    let kinds = |p: &str| std::fs::symlink_metadata(d.join(p)).unwrap().file_type();
    use std::os::unix::fs::FileTypeExt;
    assert!(kinds("fifo").is_fifo() && kinds("socket").is_socket() && kinds("folder").is_dir());
    if device {
        assert!(kinds("null").is_char_device());
    }
    // A regular file is replaced, and so is the regular file a symlink names (the link stays).
    std::fs::write(d.join("arm.urdf"), "old").unwrap();
    std::os::unix::fs::symlink(d.join("arm.urdf"), d.join("to-arm")).unwrap();
    for out in ["arm.urdf", "to-arm"] {
        std::fs::write(d.join("arm.urdf"), "old").unwrap();
        let o = xtask(&["urdf", "korayem", "--out", out], &d);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(std::fs::read_to_string(d.join("arm.urdf")).unwrap().contains("<robot"));
    }
    assert!(kinds("to-arm").is_symlink());
}

#[test]
fn a_full_disk_during_figures_leaves_the_old_set() {
    let d = dir("figures-enospc");
    let args = ["figures", "--snapshot", "--only", "so3_coverage", "--only", "suh_fig10", "--out", "out"];
    assert!(xtask(&args, &d).status.success());
    let old = tree(&d.join("out"));
    for hook in ["enospc:suh_fig10.csv", "enospc:summary.json", "enospc:so3_coverage.svg"] {
        let o = xtask_env(&args, &d, hook);
        assert_eq!(o.status.code(), Some(1), "{hook}: {}", stderr(&o));
        assert!(stderr(&o).contains("cannot write"), "{hook}: {}", stderr(&o));
        assert!(tree(&d.join("out")) == old, "{hook} changed the old set");
        assert_eq!(names(&d), ["out"], "{hook} left a staging folder");
    }
}

#[test]
fn a_full_disk_during_explore_keeps_the_old_results_and_a_resumable_journal() {
    let d = dir("explore-enospc");
    std::fs::write(d.join("space.toml"), SPACE).unwrap();
    let args = ["explore", "space.toml", "--out", "clean"];
    assert!(xtask(&args, &d).status.success());
    let clean = tree(&d.join("clean"));
    // An old result in `out` (another space's), kept through every failure below.
    let other = SPACE.replace("seed = 5", "seed = 6");
    std::fs::write(d.join("other.toml"), other).unwrap();
    assert!(xtask(&["explore", "other.toml", "--out", "out"], &d).status.success());
    let old = tree(&d.join("out"));
    let run = ["explore", "space.toml", "--out", "out"];
    // The journal's 3rd write (header, paper, first batch) and an output file fail part-way.
    for hook in ["enospc:records.jsonl@3", "enospc:summary.json", "enospc:designs.csv"] {
        let o = xtask_env(&run, &d, hook);
        assert_eq!(o.status.code(), Some(1), "{hook}: {}", stderr(&o));
        assert!(tree(&d.join("out")) == old, "{hook} changed the old results");
    }
    let o = xtask(&run, &d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("resuming from"), "{}", stderr(&o));
    assert!(tree(&d.join("out")) == clean, "the resumed run gives the bytes of a clean one");
    assert_eq!(names(&d), ["clean", "other.toml", "out", "space.toml"]);
}

#[test]
fn a_damaged_staging_journal_names_the_file_and_restart_starts_over() {
    let d = dir("explore-journal");
    std::fs::write(d.join("space.toml"), SPACE).unwrap();
    assert!(xtask(&["explore", "space.toml", "--out", "clean"], &d).status.success());
    let clean = tree(&d.join("clean"));
    let journal = std::fs::read_to_string(d.join("clean/records.jsonl")).unwrap();
    let lines: Vec<&str> = journal.lines().collect();
    std::fs::create_dir(d.join("out.partial")).unwrap();
    let run = ["explore", "space.toml", "--out", "out"];
    for (case, text, says) in [
        ("a garbled record", format!("{}\n{}\n{{oops\n", lines[0], lines[1]), "line 3"),
        (
            "a design twice",
            format!("{}\n{}\n{}\n{}\n", lines[0], lines[1], lines[2], lines[2]),
            "lines 3 and 4",
        ),
        ("a garbled header", "{\"space_file\": 3}\n".to_string(), "line 1"),
        ("a forged shard", lines[0].replace("\"index\":1", "\"index\":0") + "\n", "must be I/N"),
    ] {
        std::fs::write(d.join("out.partial/records.jsonl"), &text).unwrap();
        let o = xtask(&run, &d);
        let e = stderr(&o);
        assert_eq!(o.status.code(), Some(1), "{case}: {e}");
        assert!(e.contains("out.partial/records.jsonl") && e.contains(says), "{case}: {e}");
        assert!(e.contains("--restart"), "{case} names the way out: {e}");
        assert_eq!(std::fs::read_to_string(d.join("out.partial/records.jsonl")).unwrap(), text, "{case}");
    }
    let o = xtask(&["explore", "space.toml", "--out", "out", "--restart"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(tree(&d.join("out")) == clean, "--restart starts over cleanly");
    // A folder of the user's where the staging folder goes is never deleted without --restart.
    std::fs::create_dir(d.join("out.partial")).unwrap();
    std::fs::write(d.join("out.partial/notes"), "mine").unwrap();
    let o = xtask(&run, &d);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("holds no journal"), "{}", stderr(&o));
    assert!(d.join("out.partial/notes").is_file());
}

/// Writes `files` as the whole content of the folder `root`.
fn restore(root: &Path, files: &[(String, Vec<u8>)]) {
    let _ = std::fs::remove_dir_all(root);
    for (name, bytes) in files {
        let p = root.join(name);
        std::fs::create_dir_all(p.parent().unwrap()).unwrap();
        std::fs::write(p, bytes).unwrap();
    }
}

#[test]
fn a_kill_at_any_moment_of_explore_leaves_the_old_or_the_new_results() {
    let d = dir("explore-kill");
    std::fs::write(d.join("space.toml"), SPACE).unwrap();
    std::fs::write(d.join("other.toml"), SPACE.replace("seed = 5", "seed = 6")).unwrap();
    assert!(xtask(&["explore", "space.toml", "--out", "new"], &d).status.success());
    assert!(xtask(&["explore", "other.toml", "--out", "out"], &d).status.success());
    let (old, new) = (tree(&d.join("out")), tree(&d.join("new")));
    let (mut saw_old, mut saw_new) = (0, 0);
    let mut x = 0x9E37_79B9_7F4A_7C15u64;
    for _ in 0..10 {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        let ms = x % 1200;
        // Each run starts afresh (--restart), so that the kill can land anywhere in it.
        let mut child = Command::new(env!("CARGO_BIN_EXE_xtask"))
            .args(["explore", "space.toml", "--out", "out", "--restart"])
            .current_dir(&d)
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(std::time::Duration::from_millis(ms));
        let _ = child.kill();
        let status = child.wait().unwrap();
        let now = tree(&d.join("out"));
        if now == old {
            saw_old += 1;
        } else if now == new {
            saw_new += 1;
            restore(&d.join("out"), &old);
        } else {
            panic!("a kill after {ms} ms ({status}) left neither the old nor the new results");
        }
    }
    eprintln!("SIGKILL: {saw_old} runs left the old results, {saw_new} the new");
    // Whatever the last kill left in out.partial, a rerun finishes to the bytes of a clean run.
    let o = xtask(&["explore", "space.toml", "--out", "out"], &d);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(tree(&d.join("out")) == new);
}
