//! Design files and their validation: the paper's defaults, named errors, unknown fields.

use actuated_arm::design::{BodyDesign, Design, ShoulderDesign, Stroke};
use nalgebra::Vector2;
use workspace_sweep::figure::DesignFile;

#[test]
fn the_default_is_the_papers_table_and_valid() {
    let d = Design::default();
    d.validate().unwrap();
    // Sec. III-B: base on a 200 mm circle, platform on a 35 mm circle, 120° apart.
    for i in 0..3 {
        let b = d.shoulder.base_mm[i];
        let p = d.shoulder.platform_mm[i];
        assert!((b.xy().norm() - 200.0).abs() < 1e-3 && (p.xy().norm() - 35.0).abs() < 1e-3);
        let ang = (b.y.atan2(b.x) - p.y.atan2(p.x)).abs();
        assert!(ang < 1e-5);
    }
    assert_eq!(d.elbow.l1.stroke, Stroke { min_mm: 197.0, max_mm: 347.0 });
    assert_eq!(d.wrist.l3.stroke, Stroke { min_mm: 147.0, max_mm: 247.0 });
}

fn parse(path: &str, text: &str) -> Result<Design, String> {
    let d: Design = DesignFile { path: path.into(), text: text.into() }.parse().map_err(|e| e.to_string())?;
    d.validate().map_err(|e| e.to_string())?;
    Ok(d)
}

#[test]
fn toml_and_json_round_trip() {
    let d = Design::default();
    assert_eq!(parse("d.toml", &toml::to_string(&d).unwrap()).unwrap(), d);
    assert_eq!(parse("d.json", &serde_json::to_string(&d).unwrap()).unwrap(), d);
}

/// Every table rejects unknown fields, the nested ones included; partial tables take the
/// paper's values where a default exists.
#[test]
fn unknown_fields_are_rejected_everywhere() {
    for text in [
        "[chain]\nd0_m = 3.0",
        "[shoulder.stroke]\nmin_mm = 197.0\nmax_mm = 347.0\nmid_mm = 1.0",
        "[elbow.l1]\nfixed_mm = [31.75, 270.0]\nmoving_mm = [-31.75, 76.2]\nstroke = { min_mm = 197.0, max_mm = 347.0 }\nextra = 1",
        "[rim-force]\nx = 1",
        "[bodies]\nball_radius_mm = 3.0",
    ] {
        let e = parse("x.toml", text).unwrap_err();
        assert!(e.contains("unknown field"), "{text}: {e}");
    }
    let partial = parse("p.toml", "[bodies]\nball_diameter_mm = 40.0").unwrap();
    assert_eq!(partial.bodies.ball_diameter_mm, 40.0);
    assert_eq!(partial.bodies.rod_end_mm, BodyDesign::default().rod_end_mm);
}

#[test]
fn bad_designs_give_named_errors() {
    let mut d = Design::default();
    d.shoulder.platform_mm[1] = d.shoulder.platform_mm[0];
    let e = d.validate().unwrap_err().to_string();
    assert!(e.contains("shoulder.platform_mm[1]"), "{e}");

    let mut d = Design::default();
    d.elbow.range_deg = [0.0, -10.0];
    assert!(d.validate().unwrap_err().to_string().contains("elbow.range_deg[1]"));

    let mut d = Design::default();
    d.chain.d2_mm = f64::NAN;
    assert!(d.validate().unwrap_err().to_string().contains("chain.d2_mm"));

    let mut d = Design::default();
    d.wrist.l3.moving_mm = Vector2::zeros();
    assert!(d.validate().unwrap_err().to_string().contains("wrist.l3.moving_mm"));

    let mut d = Design::default();
    d.bodies.actuator_diameter_mm = -1.0;
    assert!(d.validate().unwrap_err().to_string().contains("actuator_diameter_mm"));

    let mut d = Design::default();
    d.chain.d0_mm = 1e300;
    assert!(d.validate().unwrap_err().to_string().contains("chain.d0_mm = 1e300"));

    let mut d = Design::default();
    d.elbow.range_deg = [f64::NEG_INFINITY, f64::INFINITY];
    assert!(d.validate().is_err());

    assert!(parse("x.toml", "shoulder = 3").is_err());
    let partial = parse("x.toml", "[chain]\nd0_mm = 400.0").unwrap();
    assert_eq!(partial.chain.d0_mm, 400.0);
    assert_eq!(partial.shoulder, ShoulderDesign::default());
}
