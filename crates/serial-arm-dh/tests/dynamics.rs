//! Integration tests of the dynamics half: Korayem's arm with de Leva's inertias, the URDF
//! export read back, and the torque figure.

use kin_core::rotation::EulerZyx;
use nalgebra::{Isometry3, Point3, SVector, Translation3, UnitQuaternion, Vector3};
use serial_arm_dh::korayem::Design;
use serial_arm_dh::korayem::anthropometry::{BodyParams, korayem_dynamic_chain};
use serial_arm_dh::korayem::urdf::korayem_urdf;
use serial_arm_dh::urdf::{ChainDesign, chain_design_urdf, to_urdf};

/// One XML element's attributes, by a minimal scan (no XML crate in the workspace): enough
/// for the flat, attribute-only elements `to_urdf` writes.
fn attr(element: &str, name: &str) -> Option<String> {
    let key = format!(" {name}=\"");
    let start = element.find(&key)? + key.len();
    let len = element[start..].find('"')?;
    Some(element[start..start + len].to_string())
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace().map(|x| x.parse::<f64>().unwrap_or_else(|e| panic!("{x}: {e}"))).collect()
}

/// The first `<tag .../>` element inside `block`.
fn element<'a>(block: &'a str, tag: &str) -> Option<&'a str> {
    let start = block.find(&format!("<{tag} "))?;
    let end = block[start..].find('>')?;
    Some(&block[start..start + end + 1])
}

/// Every `<tag ...> ... </tag>` block (or self-closed `<tag .../>` element) of the text.
fn blocks<'a>(text: &'a str, tag: &str) -> Vec<&'a str> {
    let (open, close) = (format!("<{tag}"), format!("</{tag}>"));
    let mut out = Vec::new();
    let mut at = 0;
    while let Some(found) = text[at..].find(&open) {
        let s = at + found;
        let after = text[s + open.len()..].chars().next().unwrap_or('>');
        if !matches!(after, ' ' | '>' | '/') {
            at = s + open.len();
            continue;
        }
        let head_end = text[s..].find('>').unwrap_or_else(|| panic!("unterminated <{tag}")) + s;
        let e = if text[..head_end].ends_with('/') {
            head_end + 1
        } else {
            text[s..].find(&close).unwrap_or_else(|| panic!("unclosed <{tag}>")) + s + close.len()
        };
        out.push(&text[s..e]);
        at = e;
    }
    out
}

fn origin_of(block: &str) -> Isometry3<f64> {
    let o = element(block, "origin").unwrap_or_else(|| panic!("no origin in {block}"));
    let xyz = numbers(&attr(o, "xyz").unwrap_or_default());
    let rpy = numbers(&attr(o, "rpy").unwrap_or_default());
    let r = EulerZyx::new(rpy[2], rpy[1], rpy[0]).to_rotation();
    Isometry3::from_parts(Translation3::new(xyz[0], xyz[1], xyz[2]), UnitQuaternion::from_rotation_matrix(&r))
}

/// Link poses by composing the URDF joints (parents first, as written) at joint values `q`.
fn urdf_fk(text: &str, q: &[f64]) -> std::collections::BTreeMap<String, Isometry3<f64>> {
    let mut poses = std::collections::BTreeMap::new();
    poses.insert("world".to_string(), Isometry3::identity());
    poses.insert("base".to_string(), Isometry3::identity());
    let mut k = 0;
    for j in blocks(text, "joint") {
        let head = &j[..j.find('>').unwrap_or(j.len()) + 1];
        let kind = attr(head, "type").unwrap_or_default();
        let parent = attr(element(j, "parent").unwrap_or_default(), "link").unwrap_or_default();
        let child = attr(element(j, "child").unwrap_or_default(), "link").unwrap_or_default();
        let motion = match kind.as_str() {
            "fixed" => Isometry3::identity(),
            "revolute" | "continuous" | "prismatic" => {
                let axis = numbers(&attr(element(j, "axis").unwrap_or_default(), "xyz").unwrap_or_default());
                let axis = Vector3::new(axis[0], axis[1], axis[2]);
                let v = q[k];
                k += 1;
                if kind == "prismatic" {
                    Isometry3::translation(axis.x * v, axis.y * v, axis.z * v)
                } else {
                    Isometry3::rotation(axis * v)
                }
            }
            other => panic!("joint type {other}"),
        };
        let parent_pose = *poses.get(&parent).unwrap_or_else(|| panic!("parent {parent} before its joint"));
        poses.insert(child, parent_pose * origin_of(j) * motion);
    }
    poses
}

#[test]
fn urdf_of_korayem_arm_reads_back_to_the_dh_forward_kinematics() {
    let text = korayem_urdf(&Design::default()).unwrap();
    let arm = korayem_dynamic_chain(&BodyParams::default()).unwrap();
    for seed in 0..20u64 {
        let q = SVector::<f64, 6>::from_fn(|i, _| ((seed * 7 + i as u64 * 13) % 17) as f64 * 0.37 - 3.0);
        let poses = urdf_fk(&text, q.as_slice());
        let frames = arm.frames(&q);
        // The world link turns the base by π about x, so that the file's z is up: gravity,
        // along the base's +z, points along the world's -z.
        let world_base = poses["base"];
        assert!((world_base * arm.gravity() - Vector3::new(0.0, 0.0, -arm.gravity().norm())).norm() < 1e-12);
        for (i, f) in frames.iter().enumerate() {
            let u = world_base.inverse() * poses[&format!("dh_frame_{}", i + 1)];
            // 1e-12: both are products of six exact-to-rounding transforms.
            assert!((u.to_homogeneous() - f.to_homogeneous()).amax() < 1e-12, "frame {} at {q}", i + 1);
        }
        // The centres of mass agree too.
        let mut checked = 0;
        for (i, block) in blocks(&text, "link").iter().enumerate() {
            let Some(inertial) = blocks(block, "inertial").first().copied() else { continue };
            checked += 1;
            let name = attr(block, "name").unwrap_or_default();
            let com =
                world_base.inverse() * poses[&name] * Point3::from(origin_of(inertial).translation.vector);
            let link: usize =
                name.trim_start_matches("link_").parse().unwrap_or_else(|e| panic!("{name}: {e} ({i})"));
            let expected = frames[link - 1] * Point3::from(arm.inertia()[link - 1].com);
            assert!((com - expected).norm() < 1e-12);
        }
        assert_eq!(checked, 2, "the upper arm and the forearm carry mass");
    }
    // Limits of Eq. (4-1), in radians: θ5 ∈ [30°, 270°].
    let j5 = blocks(&text, "joint").into_iter().find(|b| b.contains("name=\"joint_5\"")).unwrap();
    let lim = element(j5, "limit").unwrap();
    assert!((numbers(&attr(lim, "upper").unwrap())[0] - 270f64.to_radians()).abs() < 1e-15);
    // The masses written are de Leva's.
    let total: f64 = blocks(&text, "inertial")
        .iter()
        .map(|b| numbers(&attr(element(b, "mass").unwrap(), "value").unwrap())[0])
        .sum();
    assert!((total - 0.0494 * 73.0).abs() < 1e-12);
}

#[test]
fn urdf_of_a_modified_prismatic_chain_from_a_design_file() {
    let toml = r#"
[chain]
name = "mixed"
[[chain.joints]]
convention = "modified"
joint = "revolute"
a_m = 0.1
alpha_deg = 30.0
d_m = 0.05
theta_deg = 10.0
range_deg = [-90.0, 90.0]
[[chain.joints]]
convention = "standard"
joint = "prismatic"
a_m = 0.2
alpha_deg = -60.0
d_m = 0.1
theta_deg = 45.0
range_m = [0.0, 0.3]
[[chain.joints]]
convention = "modified"
joint = "revolute"
a_m = 0.0
alpha_deg = 90.0
d_m = 0.2
[[inertia]]
mass = 1.0
com = [0.0, 0.0, 0.1]
inertia = [0.01, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.005]
[[inertia]]
mass = 0.5
com = [-0.1, 0.0, 0.0]
inertia = [0.001, 0.0, 0.0, 0.0, 0.002, 0.0, 0.0, 0.0, 0.002]
[[inertia]]
mass = 0.0
com = [0.0, 0.0, 0.0]
inertia = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]
"#;
    let design = workspace_sweep::figure::DesignFile { path: "mixed.toml".into(), text: toml.into() };
    let text = chain_design_urdf(&design.parse::<ChainDesign>().unwrap()).unwrap();
    assert!(text.contains("type=\"prismatic\"") && text.contains("type=\"continuous\""));
    let spec: serial_arm_dh::urdf::ChainDesign = design.parse().unwrap();
    let chain = spec.chain.build::<3>().unwrap();
    let q = [0.4, 0.12, -1.1];
    let poses = urdf_fk(&text, &q);
    let mut t = Isometry3::identity();
    for (i, l) in chain.links().iter().enumerate() {
        t *= l.transform(q[i]);
        let u = poses[&format!("dh_frame_{}", i + 1)];
        assert!((u.to_homogeneous() - t.to_homogeneous()).amax() < 1e-12, "frame {}", i + 1);
    }
    // Bad inputs are errors naming the problem.
    let bad = workspace_sweep::figure::DesignFile {
        path: "x.toml".into(),
        text: toml.replace("mass = 0.5", "mass = -0.5"),
    };
    let e = chain_design_urdf(&bad.parse::<ChainDesign>().unwrap()).unwrap_err().to_string();
    assert!(e.contains("mass -0.5"), "{e}");
    let links = chain.links();
    assert!(
        to_urdf(links, &[], chain.limits(), "x")
            .unwrap_err()
            .to_string()
            .contains("expected 3 entries, got 0")
    );
}

/// The torque figure at snapshot resolution (11 instants of the 0.5 s push).
#[test]
fn torque_figure_snapshot() {
    use workspace_sweep::figure::{FigureContext, Resolution};
    let spec = serial_arm_dh::korayem::figures::torque_figure_spec();
    let fig = (spec.run)(&FigureContext::paper(Resolution::Snapshot)).unwrap();
    insta::assert_snapshot!(spec.id, fig.table.to_csv());
    // The rim force changes the torques mid-push (row 5, s = 0.5, the force's peak).
    let mid = &fig.table.rows[5];
    assert!((2..8).any(|c| mid[c] != mid[c + 6]));
    // At rest at both ends of the push (zero velocity and acceleration of the time law, zero
    // force), the torques are the gravity torques, identical in both cases.
    let first = &fig.table.rows[0];
    for j in 0..6 {
        let (free, rim) = (&first[2 + j], &first[8 + j]);
        assert_eq!(free, rim);
    }
    // A user's design changes the result; a bad one is a clear error.
    let heavy = workspace_sweep::figure::DesignFile {
        path: "d.toml".into(),
        text: "[body]\nmass_kg = 100.0\n".into(),
    };
    let fig2 = (spec.run)(&FigureContext { resolution: Resolution::Snapshot, design: Some(heavy) }).unwrap();
    assert!(fig2.headlines[0].value > fig.headlines[0].value);
    let bad = workspace_sweep::figure::DesignFile {
        path: "d.toml".into(),
        text: "[body]\nmass_kg = -1.0\n".into(),
    };
    let e = (spec.run)(&FigureContext { resolution: Resolution::Snapshot, design: Some(bad) }).unwrap_err();
    assert!(e.to_string().contains("body mass"), "{e}");
}

/// Static check on Korayem's arm: in the base position of Table 2 the arm hangs straight along
/// gravity from the shoulder centre, so gravity exerts no torque on the outer shoulder and the
/// elbow (joints 3-6), and the inner shoulder holds the arm's weight on the 0.11 m shoulder
/// link: `|τ| = m g a2` about the horizontal axis normal to the shoulder link.
#[test]
fn korayem_gravity_torques() {
    let arm = korayem_dynamic_chain(&BodyParams::default()).unwrap();
    let base = serial_arm_dh::korayem::base_position();
    let g = arm.gravity_torques(&base).unwrap();
    assert!(g.fixed_rows::<4>(2).amax() < 1e-12, "{g}");
    let expected = arm.total_mass() * arm.gravity().norm() * 0.11;
    assert!((g.fixed_rows::<2>(0).norm() - expected).abs() < 1e-12, "{g} vs {expected}");
    // H is symmetric positive definite there.
    let h = arm.mass_matrix(&base).unwrap();
    assert!(h.symmetric_eigenvalues().min() > 0.0, "{h}");
}
