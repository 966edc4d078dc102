//! The MJCF exports (issue 14): well-formed XML, the documented names, and a small
//! re-implementation of MuJoCo's tree kinematics (body placement, then each joint: hinge and
//! slide by `qpos - ref` along their axis, ball by its quaternion) that evaluates the written
//! models at the reference poses and compares them with our kinematics, computed here through
//! the mechanism crates directly.

use std::collections::BTreeMap;

use nalgebra::{Isometry3, Quaternion, Rotation3, SVector, Translation3, UnitQuaternion, Vector3};
use quick_xml::events::Event;
use serde_json::Value;

#[derive(Debug, Clone)]
struct Node {
    name: String,
    attrs: BTreeMap<String, String>,
    children: Vec<Node>,
}

impl Node {
    fn get(&self, k: &str) -> Option<&str> {
        self.attrs.get(k).map(String::as_str)
    }
    fn nums(&self, k: &str) -> Option<Vec<f64>> {
        self.get(k).map(|s| s.split_whitespace().map(|x| x.parse::<f64>().expect(x)).collect())
    }
    fn all(&self) -> Vec<&Node> {
        let mut out = vec![self];
        for c in &self.children {
            out.extend(c.all());
        }
        out
    }
    fn names(&self, tag: &str) -> Vec<String> {
        self.all()
            .into_iter()
            .filter(|n| n.name == tag)
            .filter_map(|n| n.get("name").map(str::to_owned))
            .collect()
    }
}

/// Parses the document strictly (quick-xml checks that end tags match).
fn parse(text: &str) -> Node {
    let mut reader = quick_xml::Reader::from_str(text);
    reader.config_mut().check_end_names = true;
    let mut stack = vec![Node { name: "#doc".into(), attrs: BTreeMap::new(), children: vec![] }];
    let node = |e: &quick_xml::events::BytesStart| Node {
        name: String::from_utf8(e.name().as_ref().to_vec()).unwrap(),
        attrs: e
            .attributes()
            .map(|a| {
                let a = a.expect("well-formed attribute");
                (
                    String::from_utf8(a.key.as_ref().to_vec()).unwrap(),
                    a.unescape_value().unwrap().into_owned(),
                )
            })
            .collect(),
        children: vec![],
    };
    loop {
        match reader.read_event().expect("well-formed XML") {
            Event::Start(e) => stack.push(node(&e)),
            Event::Empty(e) => {
                let n = node(&e);
                stack.last_mut().unwrap().children.push(n);
            }
            Event::End(_) => {
                let n = stack.pop().unwrap();
                stack.last_mut().unwrap().children.push(n);
            }
            Event::Eof => break,
            _ => {}
        }
    }
    assert_eq!(stack.len(), 1, "unclosed elements");
    let mut doc = stack.pop().unwrap();
    assert_eq!(doc.children.len(), 1, "one root element");
    let root = doc.children.remove(0);
    assert_eq!(root.name, "mujoco");
    root
}

fn quat(v: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(v[0], v[1], v[2], v[3]))
}

fn vec3(v: &[f64]) -> Vector3<f64> {
    Vector3::new(v[0], v[1], v[2])
}

/// World poses of every body and site for joint values `qpos` (by joint name; unset joints at
/// their reference).
fn kinematics(root: &Node, qpos: &BTreeMap<String, Vec<f64>>) -> BTreeMap<String, Isometry3<f64>> {
    fn walk(
        n: &Node,
        parent: Isometry3<f64>,
        q: &BTreeMap<String, Vec<f64>>,
        out: &mut BTreeMap<String, Isometry3<f64>>,
    ) {
        let pos = n.nums("pos").map(|v| vec3(&v)).unwrap_or_default();
        let rot = n.nums("quat").map(|v| quat(&v)).unwrap_or_else(UnitQuaternion::identity);
        let mut t = parent * Isometry3::from_parts(Translation3::from(pos), rot);
        for j in n.children.iter().filter(|c| c.name == "joint") {
            assert!(j.get("pos").is_none(), "joints sit at their body's origin");
            let name = j.get("name").unwrap();
            let r = j.nums("ref").map(|v| v[0]).unwrap_or(0.0);
            let axis = j.nums("axis").map(|v| vec3(&v)).unwrap_or_else(Vector3::z);
            match j.get("type").unwrap() {
                "hinge" => {
                    let a = q.get(name).map(|v| v[0]).unwrap_or(r) - r;
                    t *= UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_normalize(axis), a);
                }
                "slide" => {
                    let a = q.get(name).map(|v| v[0]).unwrap_or(r) - r;
                    t *= Translation3::from(axis * a);
                }
                "ball" => {
                    if let Some(v) = q.get(name) {
                        t *= quat(v);
                    }
                }
                other => panic!("joint type {other}"),
            }
        }
        for c in &n.children {
            match c.name.as_str() {
                "body" => walk(c, t, q, out),
                "site" => {
                    let p = c.nums("pos").map(|v| vec3(&v)).unwrap_or_default();
                    let r = c.nums("quat").map(|v| quat(&v)).unwrap_or_else(UnitQuaternion::identity);
                    out.insert(
                        c.get("name").unwrap().into(),
                        t * Isometry3::from_parts(Translation3::from(p), r),
                    );
                }
                _ => {}
            }
        }
        if let Some(name) = n.get("name") {
            out.insert(name.into(), t);
        }
    }
    let world = root.children.iter().find(|c| c.name == "worldbody").expect("worldbody");
    let mut out = BTreeMap::new();
    for b in world.children.iter().filter(|c| c.name == "body") {
        walk(b, Isometry3::identity(), qpos, &mut out);
    }
    out
}

fn qpos_of(v: &Value) -> BTreeMap<String, Vec<f64>> {
    serde_json::from_value(v.clone()).unwrap()
}

fn closures(root: &Node) -> Vec<(String, String)> {
    root.all()
        .into_iter()
        .filter(|n| n.name == "connect")
        .map(|n| (n.get("site1").unwrap().to_owned(), n.get("site2").unwrap().to_owned()))
        .collect()
}

fn worst_closure(root: &Node, poses: &BTreeMap<String, Isometry3<f64>>) -> f64 {
    closures(root)
        .iter()
        .map(|(a, b)| (poses[a].translation.vector - poses[b].translation.vector).norm())
        .fold(0.0, f64::max)
}

fn export(model: &str, poses: usize) -> (Node, Option<Value>) {
    let e = xtask::mjcf::export(model, None, poses).unwrap();
    (parse(&e.mjcf), e.reference)
}

fn has_all(have: &[String], want: &[&str]) {
    for w in want {
        assert!(have.iter().any(|h| h == w), "{w} missing from {have:?}");
    }
}

#[test]
fn lenarcic_names_are_the_documented_contract() {
    let (root, _) = export("lenarcic", 0);
    has_all(
        &root.names("body"),
        &["base", "leg0_rod", "platform", "leg1_housing", "leg1_rod", "leg2_housing", "leg3_rod"],
    );
    has_all(
        &root.names("joint"),
        &["leg0_slide", "platform_ball", "leg1_ball", "leg1_slide", "leg3_ball", "leg3_slide"],
    );
    has_all(
        &root.names("site"),
        &["platform_p1", "platform_p2", "platform_p3", "platform_centre", "base_b1", "leg1_tip"],
    );
    assert_eq!(root.names("position"), ["l0", "l1", "l2", "l3"]);
    assert_eq!(root.names("connect"), ["leg1_closure", "leg2_closure", "leg3_closure"]);
}

#[test]
fn suh_names_are_the_documented_contract() {
    let (root, _) = export("suh", 0);
    has_all(
        &root.names("body"),
        &[
            "base",
            "upper_arm",
            "forearm",
            "wrist_link",
            "hand",
            "shoulder_1_housing",
            "elbow_l1_rod",
            "wrist_l3_housing",
        ],
    );
    has_all(
        &root.names("joint"),
        &[
            "upper_arm_ball",
            "elbow",
            "wrist_servo",
            "wrist",
            "shoulder_2_slide",
            "elbow_l2_slide",
            "wrist_l3_slide",
        ],
    );
    has_all(&root.names("site"), &["tool", "upper_arm_r1", "forearm_l1", "forearm_l2", "hand_l3"]);
    assert_eq!(
        root.names("position"),
        ["shoulder_1", "shoulder_2", "shoulder_3", "elbow_l1", "elbow_l2", "wrist_l3", "wrist_servo"]
    );
    assert_eq!(root.names("connect").len(), 6);
}

#[test]
fn korayem_names_are_the_documented_contract() {
    let (root, _) = export("korayem", 0);
    let bodies: Vec<String> = ["mount", "base", "link_1", "link_2", "link_3", "link_4", "link_5", "link_6"]
        .map(String::from)
        .to_vec();
    assert_eq!(root.names("body"), bodies);
    assert_eq!(root.names("joint"), (1..=6).map(|k| format!("joint_{k}")).collect::<Vec<_>>());
    has_all(&root.names("site"), &["dh_frame_1", "dh_frame_6", "shoulder"]);
    assert_eq!(root.names("motor"), (1..=6).map(|k| format!("tau_{k}")).collect::<Vec<_>>());
}

#[test]
fn default_configurations_are_assembled() {
    for model in ["lenarcic", "suh"] {
        let (root, _) = export(model, 0);
        let poses = kinematics(&root, &BTreeMap::new());
        assert!(worst_closure(&root, &poses) < 1e-14, "{model}: {}", worst_closure(&root, &poses));
    }
}

#[test]
fn lenarcic_reference_poses_reproduce_our_kinematics() {
    use parallel_shoulder::{design::Design, inverse::PlatformAngles};
    let m = Design::physical_model().build().unwrap();
    let (root, reference) = export("lenarcic", 20);
    let reference = reference.unwrap();
    for pose in reference["static"].as_array().unwrap() {
        let q = qpos_of(&pose["qpos"]);
        let t = kinematics(&root, &q);
        assert!(worst_closure(&root, &t) < 1e-15, "{}", worst_closure(&root, &t));
        let a: Vec<f64> = serde_json::from_value(pose["angles"].clone()).unwrap();
        let legs = m.inverse(&PlatformAngles::new(a[0], a[1], a[2])).unwrap();
        // The platform's frame is C with R (Eq. 11); its sites are C + R p_i (Eq. 7).
        // In the base's frame (the base is turned under a z-up world).
        let base = t["base"].inverse();
        let platform = base * t["platform"];
        assert!((platform.translation.vector - legs.centre()).norm() < 1e-15);
        let r: Rotation3<f64> = platform.rotation.to_rotation_matrix();
        assert!(kin_core::rotation::rotation_distance(&r, &legs.rotation) < 1e-14);
        for i in 0..3 {
            let p = (base * t[&format!("platform_p{}", i + 1)]).translation.vector;
            assert!((p - (m.base_points()[i] + legs.vectors[i])).norm() < 1e-15);
            assert!((q[&format!("leg{}_slide", i + 1)][0] - legs.lengths[i]).abs() < 1e-15);
        }
        assert_eq!(q["leg0_slide"][0], legs.l0);
    }
    // The commanded poses sit inside the actuators' control ranges.
    let ctrl: BTreeMap<String, [f64; 2]> = root
        .all()
        .into_iter()
        .filter(|n| n.name == "position")
        .map(|n| (n.get("name").unwrap().into(), n.nums("ctrlrange").unwrap().try_into().unwrap()))
        .collect();
    for pose in reference["dynamic"].as_array().unwrap() {
        for (name, v) in pose["ctrl"].as_object().unwrap() {
            let (v, r) = (v.as_f64().unwrap(), ctrl[name]);
            assert!(r[0] <= v && v <= r[1], "{name} = {v} outside {r:?}");
        }
    }
}

#[test]
fn suh_reference_poses_reproduce_our_kinematics() {
    use actuated_arm::arm::{Arm, JointAngles};
    let arm = Arm::new(&actuated_arm::Design::default()).unwrap();
    let (root, reference) = export("suh", 20);
    let reference = reference.unwrap();
    for pose in reference["static"].as_array().unwrap() {
        let q = qpos_of(&pose["qpos"]);
        let t = kinematics(&root, &q);
        assert!(worst_closure(&root, &t) < 1e-12, "{}", worst_closure(&root, &t));
        let base = t["base"];
        let upper = base.inverse() * t["upper_arm"];
        let joints = JointAngles {
            shoulder: upper.rotation.to_rotation_matrix(),
            theta1: q["elbow"][0],
            theta2: q["wrist_servo"][0],
            theta3: q["wrist"][0],
        };
        // The tool site is g_T^s of the serial chain (Sec. IV-C), in metres.
        let tool = arm.chain().tool(&joints).unwrap();
        let site = base.inverse() * t["tool"];
        assert!((site.translation.vector - tool.translation.vector * 1e-3).norm() < 1e-14);
        assert!(site.rotation.angle_to(&tool.rotation) < 1e-12);
        // The slides' values are the actuators of Sec. VI.
        let x = arm.actuators_of(&joints).unwrap();
        for (i, s) in x.shoulder_mm.iter().enumerate() {
            assert!((q[&format!("shoulder_{}_slide", i + 1)][0] - s * 1e-3).abs() < 1e-14);
        }
        assert!((q["elbow_l1_slide"][0] - x.l1_mm * 1e-3).abs() < 1e-14);
        assert!((q["wrist_l3_slide"][0] - x.l3_mm * 1e-3).abs() < 1e-14);
        assert!((q["wrist_servo"][0] - x.theta2).abs() < 1e-15);
    }
}

#[test]
fn korayem_sites_are_our_forward_kinematics() {
    let (root, _) = export("korayem", 0);
    let arm = serial_arm_dh::korayem::arm();
    let world = serial_arm_dh::korayem::mjcf::world_t_base();
    for k in 0..20 {
        let q = SVector::<f64, 6>::from_fn(|i, _| {
            let l = arm.limits()[i];
            l.lower + (l.upper - l.lower) * ((k * 7 + i * 3) % 11) as f64 / 10.0
        });
        let qpos = (0..6).map(|i| (format!("joint_{}", i + 1), vec![q[i]])).collect();
        let t = kinematics(&root, &qpos);
        let frames = arm.forward(&q).unwrap();
        for i in 0..6 {
            let f = frames.frame(i + 1).to_isometry();
            let site = t[&format!("dh_frame_{}", i + 1)];
            let expected = world * f;
            assert!((site.translation.vector - expected.translation.vector).norm() < 1e-15);
            assert!(site.rotation.angle_to(&expected.rotation) < 1e-14);
        }
    }
    // The inertias add up to the arm's mass (the 1e-14 kg that MuJoCo needs on each of our massless
    // links, `MUJOCO_MIN_LINK_MASS`, lies within the tolerance).
    let chain = serial_arm_dh::korayem::anthropometry::korayem_dynamic_chain(&Default::default()).unwrap();
    let moving =
        root.all().into_iter().filter(|n| n.name == "body" && n.get("name").unwrap().starts_with("link_"));
    let inertial = moving.flat_map(|b| b.children.iter().filter(|c| c.name == "inertial"));
    let mass: f64 = inertial.map(|n| n.nums("mass").unwrap()[0]).sum();
    assert!((mass - chain.total_mass()).abs() < 1e-12);
}

/// The joints in MuJoCo's qpos order (document order), with their widths.
fn joint_order(root: &Node) -> Vec<(String, usize)> {
    let world = root.children.iter().find(|c| c.name == "worldbody").unwrap();
    world
        .all()
        .into_iter()
        .filter(|n| n.name == "joint")
        .map(|j| (j.get("name").unwrap().to_owned(), if j.get("type") == Some("ball") { 4 } else { 1 }))
        .collect()
}

/// Every model starts right (issue 28): an inertial on every body (Pinocchio's parser needs one),
/// a floor and a light, a `home` keyframe equal to `qpos0` (the bodies' placement: the joints at
/// their `ref`, balls at the identity) strictly inside every joint range, and every keyframe
/// assembled and within the ranges.
#[test]
fn models_start_inside_their_ranges_with_keyframes() {
    for (model, keys) in [
        (
            "lenarcic",
            &["home", "tilt_az0", "tilt_az90", "tilt_az180", "tilt_az270", "rotation_min", "rotation_max"][..],
        ),
        ("suh", &["home", "elbow_min", "elbow_max", "wrist_min", "wrist_max"][..]),
        ("korayem", &["home", "table2_base"][..]),
    ] {
        let (root, _) = export(model, 0);
        for b in root.all().into_iter().filter(|n| n.name == "body") {
            assert!(
                b.children.iter().any(|c| c.name == "inertial"),
                "{model}: {:?} has no inertial",
                b.get("name")
            );
        }
        assert!(
            root.all().iter().any(|n| n.name == "geom" && n.get("type") == Some("plane")),
            "{model}: floor"
        );
        assert!(root.all().iter().any(|n| n.name == "light"), "{model}: light");
        assert_eq!(root.names("key"), keys, "{model}");
        let order = joint_order(&root);
        let joints: BTreeMap<String, &Node> = root
            .all()
            .into_iter()
            .filter(|n| n.name == "joint")
            .map(|n| (n.get("name").unwrap().into(), n))
            .collect();
        for key in root.all().into_iter().filter(|n| n.name == "key") {
            let name = key.get("name").unwrap();
            let v = key.nums("qpos").unwrap();
            assert_eq!(v.len(), order.iter().map(|o| o.1).sum::<usize>(), "{model} {name}");
            let mut q = BTreeMap::new();
            let mut at = 0;
            for (joint, width) in &order {
                let vals = v[at..at + width].to_vec();
                at += width;
                let j = joints[joint];
                if let Some(r) = j.nums("range") {
                    let x = vals[0];
                    // home strictly inside (no limit active at load), the papers' poses within.
                    let inside = if name == "home" { r[0] < x && x < r[1] } else { r[0] <= x && x <= r[1] };
                    assert!(inside, "{model} {name}: {joint} = {x} outside {r:?}");
                    if name == "home" {
                        let reference = j.nums("ref").map_or(0.0, |r| r[0]);
                        assert!(
                            (x - reference).abs() < 1e-15,
                            "{model}: home {joint} {x} is not qpos0 {reference}"
                        );
                    }
                } else if name == "home" {
                    assert!(
                        (vals[0] - 1.0).abs() < 1e-15,
                        "{model}: home {joint} is not the identity: {vals:?}"
                    );
                }
                q.insert(joint.clone(), vals);
            }
            let t = kinematics(&root, &q);
            assert!(worst_closure(&root, &t) < 1e-12, "{model} {name}: {}", worst_closure(&root, &t));
        }
    }
}

#[test]
fn bad_input_is_a_clear_error() {
    let nan = workspace_sweep::figure::DesignFile { path: "d.toml".into(), text: "h = nan".into() };
    assert!(xtask::mjcf::export("lenarcic", Some(&nan), 10).unwrap_err().to_string().contains("h"));
    let bad = workspace_sweep::figure::DesignFile { path: "d.toml".into(), text: "nonsense = 1".into() };
    assert!(xtask::mjcf::export("suh", Some(&bad), 0).is_err());
    assert!(xtask::mjcf::export("korayem", Some(&bad), 0).is_err());
    let unknown = xtask::mjcf::export("<x>", None, 0).unwrap_err().to_string();
    assert!(unknown.contains("`<x>`") && unknown.contains("parallel-shoulder (or lenarcic)"), "{unknown}");
    // The canonical names and the aliases name the same model.
    assert_eq!(
        xtask::mjcf::export("actuated-arm", None, 0).unwrap().mjcf,
        xtask::mjcf::export("suh", None, 0).unwrap().mjcf
    );
    assert!(xtask::mjcf::export("chain", None, 0).unwrap_err().to_string().contains("no MJCF model"));
}

/// The closed loops' URDF (issue 28): the MJCF's tree, link for body, a ball as three
/// continuous joints, each site a fixed link, each `equality connect` a `loop_closure` naming
/// the same two sites; a bad design is an error.
#[test]
fn closed_loop_urdf_is_the_mjcf_tree_with_its_cut_joints() {
    for model in ["lenarcic", "suh"] {
        let (root, _) = export(model, 0);
        let urdf = parse(&xtask::urdf::urdf_text(model, None).unwrap().replace("robot", "mujoco"));
        let links = urdf.names("link");
        let joints: Vec<&Node> = urdf.all().into_iter().filter(|n| n.name == "joint").collect();
        for body in root.names("body").iter().chain(&root.names("site")) {
            assert!(links.contains(body), "{model}: no link {body}");
        }
        for j in root.all().into_iter().filter(|n| n.name == "joint") {
            let name = j.get("name").unwrap();
            let want: Vec<String> = if j.get("type") == Some("ball") {
                ["x", "y", "z"].iter().map(|a| format!("{name}_{a}")).collect()
            } else {
                vec![name.to_owned()]
            };
            for w in want {
                let found = joints.iter().find(|u| u.get("name") == Some(w.as_str()));
                let kind = found.unwrap_or_else(|| panic!("{model}: no URDF joint {w}")).get("type").unwrap();
                let expected = match j.get("type") {
                    Some("ball") => "continuous",
                    Some("slide") => "prismatic",
                    _ => "revolute",
                };
                assert_eq!(kind, expected, "{model}: {w}");
            }
        }
        let loops: Vec<(String, String)> = urdf
            .all()
            .into_iter()
            .filter(|n| n.name == "loop_closure")
            .map(|n| (n.get("frame1").unwrap().to_owned(), n.get("frame2").unwrap().to_owned()))
            .collect();
        assert_eq!(loops, closures(&root), "{model}");
        let visuals = urdf.all().into_iter().filter(|n| n.name == "visual").count();
        assert!(visuals >= root.all().into_iter().filter(|n| n.name == "geom").count() - 1, "{model}");
    }
    let dir = std::env::temp_dir().join(format!("mjcf-urdf-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let nan = dir.join("nan.toml");
    std::fs::write(&nan, "h = nan").unwrap();
    assert!(xtask::urdf::urdf_text("lenarcic", Some(&nan)).is_err());
    assert!(xtask::urdf::urdf_text("suh", Some(&nan)).is_err());
    std::fs::remove_dir_all(&dir).unwrap();
}
