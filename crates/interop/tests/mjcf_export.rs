//! The MJCF export's mass properties, read back from the XML: each body's centre of mass in
//! world coordinates (the chain of body positions plus the inertial's `pos`, every frame
//! parallel to the world at the reference), its mass and `fullinertia` against the graph
//! file's `[[body]]` table as written (products Ixy = ∫ x y dm, so MuJoCo's M12 = −Ixy), and
//! gravity; without mass properties the uniform kinematic masses.

use nalgebra::Vector3;
use screwkit_graph::{JointKind, Source, load};
use screwkit_interop::model_mjcf;
use screwkit_kinematics::MassModel;

fn export(m: &screwkit_graph::Mechanism, with_mass: bool) -> String {
    let k = screwkit_test_support::kinematics_of(m);
    let anchors = m.joint_positions::<f64>(&m.param_values_f64()).unwrap();
    let kinds: Vec<JointKind> = m.joints.iter().map(|j| j.kind).collect();
    let mass = MassModel::from_tables(m, &m.param_values_f64()).unwrap();
    model_mjcf(&k, &kinds, &anchors, with_mass.then_some(&mass))
}

fn numbers(s: &str) -> Vec<f64> {
    s.split_whitespace().map(|x| x.parse().unwrap()).collect()
}

/// World position of a body's frame: the sum of `pos` up its ancestors.
fn body_origin(node: roxmltree::Node) -> Vector3<f64> {
    node.ancestors()
        .filter(|n| n.has_tag_name("body"))
        .map(|n| {
            let v = numbers(n.attribute("pos").unwrap_or("0 0 0"));
            Vector3::new(v[0], v[1], v[2])
        })
        .sum()
}

fn inertial<'a>(doc: &'a roxmltree::Document, body: &str) -> roxmltree::Node<'a, 'a> {
    let b = doc
        .descendants()
        .find(|n| n.has_tag_name("body") && n.attribute("name") == Some(body))
        .unwrap_or_else(|| panic!("no body {body}"));
    b.children().find(|n| n.has_tag_name("inertial")).unwrap()
}

#[test]
fn the_pendulum_exports_its_rod_and_gravity() {
    let m = screwkit_test_support::load_graph("pendulum.toml", &[]);
    let text = export(&m, true);
    let doc = roxmltree::Document::parse(&text).unwrap();
    let i = inertial(&doc, "rod");
    let p = numbers(i.attribute("pos").unwrap());
    let com = body_origin(i) + Vector3::new(p[0], p[1], p[2]);
    // pendulum.toml: l = 0.5, m = 1.2, w = 0.02, com (0, −l/2, 0).
    assert!(
        (com - Vector3::new(0.0, -0.25, 0.0)).norm() < 1e-15,
        "{com}"
    );
    assert_eq!(i.attribute("mass"), Some("1.2"));
    let full = numbers(i.attribute("fullinertia").unwrap());
    let (l, mass, w) = (0.5f64, 1.2f64, 0.02f64);
    let want = [
        mass * (l * l + w * w) / 12.0,
        mass * w * w / 6.0,
        mass * (l * l + w * w) / 12.0,
        0.0,
        0.0,
        0.0,
    ];
    for (a, b) in full.iter().zip(want) {
        assert!((a - b).abs() <= 1e-15, "{full:?} against {want:?}");
    }
    let option = doc
        .descendants()
        .find(|n| n.has_tag_name("option"))
        .unwrap();
    assert_eq!(option.attribute("gravity"), Some("0 -9.80665 0"));
}

#[test]
fn products_of_inertia_are_negated_into_fullinertia_and_massless_bodies_get_a_trace() {
    let text = r#"
name = "crank with a product of inertia"
ground = "frame"
[[joint]]
id = "O"
kind = "revolute"
bodies = ["frame", "crank"]
at = [0, 0, 0]
axis = [0, 0, 1]
[[joint]]
id = "P"
kind = "revolute"
bodies = ["crank", "tip"]
at = [1, 0, 0]
axis = [0, 0, 1]
[input]
joints = ["O", "P"]
[[body]]
id = "crank"
mass = 2
com = [0.5, 0.1, 0]
inertia = [0.3, 0.4, 0.5, 0.02, -0.01, 0.03]
"#;
    let m = load(&Source::new("crank.toml", text), &[]).unwrap();
    let xml = export(&m, true);
    let doc = roxmltree::Document::parse(&xml).unwrap();
    let i = inertial(&doc, "crank");
    let full = numbers(i.attribute("fullinertia").unwrap());
    assert_eq!(full, vec![0.3, 0.4, 0.5, -0.02, 0.01, -0.03]);
    let p = numbers(i.attribute("pos").unwrap());
    let com = body_origin(i) + Vector3::new(p[0], p[1], p[2]);
    assert!((com - Vector3::new(0.5, 0.1, 0.0)).norm() < 1e-15, "{com}");
    // The tip has no table: a negligible mass MuJoCo accepts, not the kinematic 0.1 kg.
    let tip: f64 = inertial(&doc, "tip")
        .attribute("mass")
        .unwrap()
        .parse()
        .unwrap();
    assert!(tip > 0.0 && tip < 1e-6, "{tip}");

    // Without mass properties: the uniform kinematic masses and no gravity.
    let plain = export(&m, false);
    let doc = roxmltree::Document::parse(&plain).unwrap();
    assert_eq!(inertial(&doc, "crank").attribute("mass"), Some("0.1"));
    let option = doc
        .descendants()
        .find(|n| n.has_tag_name("option"))
        .unwrap();
    assert_eq!(option.attribute("gravity"), Some("0 0 0"));
}
