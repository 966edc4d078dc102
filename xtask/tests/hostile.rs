//! Hostile inputs for `cargo xtask mjcf` (the public entry `xtask::mjcf::export`): design files
//! with arbitrary numbers in the fields a user edits most, and arbitrary pose counts. An `Ok`
//! must hold only finite numbers, in the model and in the reference data.

use proptest::prelude::*;
use test_support::{Outcome, check, hostile_f64, hostile_in};
use workspace_sweep::figure::DesignFile;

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

fn run(model: &str, toml: String, poses: usize) -> Outcome {
    let f = DesignFile { path: "hostile.toml".into(), text: toml };
    match xtask::mjcf::export(model, Some(&f), poses) {
        Ok(e) => Outcome::Ok(e.numbers()),
        Err(_) => Outcome::Err,
    }
}

#[test]
fn hostile_lenarcic_designs() {
    let s = (hostile_in(0.05, 2.0), hostile_in(-1.5, 0.0), hostile_in(0.3, 0.6), hostile_f64(), 0usize..3);
    check("mjcf::export(lenarcic)", s, |(h, phi_r0, r_b, r_p, poses)| {
        let text = format!(
            "h = {}\nphi_r0_rad = {}\nr_b_over_h = {}\nr_p_over_h = {}\n",
            toml_num(h),
            toml_num(phi_r0),
            toml_num(r_b),
            toml_num(r_p)
        );
        run("lenarcic", text, poses)
    });
}

#[test]
fn hostile_suh_designs() {
    let s = (hostile_in(200.0, 500.0), hostile_in(100.0, 400.0), hostile_f64(), 0usize..3);
    check("mjcf::export(suh)", s, |(d0, d2, a3, poses)| {
        let text = format!(
            "[chain]\nd0_mm = {}\nd2_mm = {}\na3_mm = {}\n",
            toml_num(d0),
            toml_num(d2),
            toml_num(a3)
        );
        run("suh", text, poses)
    });
}

#[test]
fn hostile_korayem_designs() {
    let s = (hostile_in(30.0, 150.0), hostile_in(1.2, 2.1), hostile_in(0.1, 0.5), 0usize..3);
    check("mjcf::export(korayem)", s, |(mass, height, upper, poses)| {
        let text = format!(
            "[body]\nmass_kg = {}\nheight_m = {}\n[geometry]\nshoulder_m = 0.11\nshoulder_offset_m = 0.0\nupper_arm_m = {}\nforearm_m = 0.23\n",
            toml_num(mass),
            toml_num(height),
            toml_num(upper)
        );
        run("korayem", text, poses)
    });
}

#[test]
fn hostile_models_and_counts() {
    let s = (
        prop_oneof![Just("lenarcic"), Just("suh"), Just("korayem"), Just(""), Just("LENARCIC\u{0}")],
        0usize..4,
    );
    check("mjcf::export(model, poses)", s, |(model, poses)| {
        let poses = if poses == 3 { xtask::mjcf::MAX_POSES + 1 } else { poses };
        match xtask::mjcf::export(model, None, poses) {
            Ok(e) => Outcome::Ok(e.numbers()),
            Err(_) => Outcome::Err,
        }
    });
}
