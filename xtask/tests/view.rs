//! `cargo xtask view` (issue 26): hostile design files never panic and an `Ok` scene holds only
//! finite numbers; the command writes one page atomically and replaces nothing that is not a
//! regular file.

use std::process::Command;

use proptest::prelude::*;
use test_support::{Outcome, check, hostile_f64, hostile_in};
use workspace_sweep::figure::{DesignFile, Resolution};

/// A float as TOML writes it (`nan`, `inf`, `-inf` included).
fn toml_num(x: f64) -> String {
    if x.is_nan() {
        "nan".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{x:e}")
    }
}

fn run(mechanism: &str, text: String) -> Outcome {
    let f = DesignFile { path: "hostile.toml".into(), text };
    match xtask::view::scene_of(mechanism, Some(&f), Resolution::Snapshot) {
        Ok(s) => {
            Outcome::Ok(workspace_sweep::export::json_numbers(&serde_json::from_str(&s.to_json()).unwrap()))
        }
        Err(_) => Outcome::Err,
    }
}

#[test]
fn hostile_lenarcic_designs() {
    let s = (hostile_in(0.05, 2.0), hostile_in(-1.5, 0.0), hostile_in(0.3, 0.6), hostile_f64());
    check("view::scene_of(lenarcic)", s, |(h, phi_r0, r_b, r_p)| {
        let text = format!(
            "h = {}\nphi_r0_rad = {}\nr_b_over_h = {}\nr_p_over_h = {}\n",
            toml_num(h),
            toml_num(phi_r0),
            toml_num(r_b),
            toml_num(r_p)
        );
        run("lenarcic", text)
    });
}

#[test]
fn hostile_suh_designs() {
    let s = (hostile_in(20.0, 80.0), hostile_in(100.0, 400.0), hostile_f64());
    check("view::scene_of(suh)", s, |(diameter, stroke_max, standoff)| {
        let text = format!(
            "[bodies]\nactuator_diameter_mm = {}\nplate_standoff_mm = {}\n[shoulder.stroke]\nmin_mm = 150.0\nmax_mm = {}\n",
            toml_num(diameter),
            toml_num(standoff),
            toml_num(stroke_max)
        );
        run("suh", text)
    });
}

#[test]
fn hostile_korayem_designs() {
    let s = (hostile_in(0.05, 0.4), hostile_in(0.1, 0.5), hostile_f64());
    check("view::scene_of(korayem)", s, |(upper, forearm, duration)| {
        let text = format!(
            "[geometry]\nupper_arm_m = {}\nforearm_m = {}\n[path]\nduration_s = {}\n",
            toml_num(upper),
            toml_num(forearm),
            toml_num(duration)
        );
        run("korayem", text)
    });
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, failure_persistence: None, ..ProptestConfig::default() })]
    /// Any text as a design file is a parse error or a scene, never a panic.
    #[test]
    fn any_text_is_refused_or_viewed(text in ".{0,200}", which in 0usize..3) {
        let name = ["lenarcic", "suh", "korayem"][which];
        let _ = run(name, text);
    }
}

fn xtask() -> Command {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
}

#[test]
fn the_command_writes_one_page_and_replaces_only_a_file() {
    let dir = std::env::temp_dir().join(format!("xtask-view-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("suh.html");
    std::fs::write(&out, "old").unwrap();
    // An unknown mechanism and a bad design fail, and the old file stays.
    let bad = dir.join("bad.toml");
    std::fs::write(&bad, "no_such_key = 1\n").unwrap();
    for args in [vec!["--mechanism", "nope"], vec!["--mechanism", "suh", "--design", bad.to_str().unwrap()]] {
        let o = xtask().arg("view").args(&args).arg("--out").arg(&out).arg("--snapshot").output().unwrap();
        assert!(!o.status.success());
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            e.contains("error:") && (e.contains("parallel-shoulder (or lenarcic)") || e.contains("bad.toml")),
            "{e}"
        );
        assert_eq!(std::fs::read_to_string(&out).unwrap(), "old");
    }
    let o = xtask().args(["view", "--mechanism", "suh", "--snapshot", "--out"]).arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let page = std::fs::read_to_string(&out).unwrap();
    assert!(page.starts_with("<!DOCTYPE html>") && page.contains("\"parts\":["));
    // A folder at --out is refused, and left as it was.
    let o = xtask().args(["view", "--mechanism", "suh", "--snapshot", "--out"]).arg(&dir).output().unwrap();
    assert!(!o.status.success());
    assert!(dir.join("suh.html").exists());
    let leftovers: Vec<_> = std::fs::read_dir(&dir).unwrap().flatten().map(|e| e.file_name()).collect();
    assert_eq!(leftovers.len(), 2, "{leftovers:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Issue 26's budget: each paper design's page at full resolution is under 5 MB (the clouds
/// thinned to `MAX_VIEW_POINTS`).
#[test]
fn paper_pages_are_under_five_megabytes() {
    for name in ["lenarcic", "suh", "korayem"] {
        let page = xtask::view::html_of(name, None, Resolution::Full).unwrap();
        assert!(page.len() < 5_000_000, "{name}: {} bytes", page.len());
    }
}
