//! The TSDAM measurement plugins against hand computations: eq. 9's screw as r × ω, node
//! path lengths and bar turns stowed → deployed by closed forms, and the plugins' trees (every
//! path the paper's claims use has the shape the plugin promised before it ran).

use screwkit_deployable::Node;
use screwkit_deployable::eq9::eq9_from_unit_file;
use screwkit_deployable::measure::{TsdamMeasurements, node_bar_rotation, node_path_length};
use screwkit_validate::tree::{Node as Tree, Value};
use screwkit_validate::{Measurement, Options};

#[test]
fn eq9_engine_screw_is_r_cross_omega() {
    let c = eq9_from_unit_file().unwrap();
    let [x, y, z] = c.r;
    assert!(y.abs() < 1e-15 && x > 0.0 && z > 0.0);
    let want = [0.0, 1.0, 0.0, -z, 0.0, x];
    for (g, w) in c.screw.iter().zip(want) {
        assert!((g - w).abs() < 1e-12, "{:?} vs {want:?}", c.screw);
    }
}

#[test]
fn path_lengths_and_bar_turns_by_hand() {
    // stowed φ = 6.27° to the lock φ = 40°. node_path_length sums 20 000 chords, whose relative
    // shortfall on a smooth path is about Δφ²/(24·20 000²) ≈ 4e-11: checked to 1e-9.
    let a = 5.09 / 50f64.to_radians().sin() / 2.0;
    let (p0, p1) = (6.27f64.to_radians(), 40f64.to_radians());
    let dphi = p1 - p0;
    let rel = |got: f64, want: f64, what: &str| {
        assert!((got - want).abs() <= 1e-9 * want, "{what}: {got} vs {want}");
    };
    // Corner A circles O at radius a: path a·Δφ.
    rel(node_path_length(Node::A), a * dphi, "A");
    // Quarter point M at lattice (0, 1), radius a/2.
    rel(node_path_length(Node::M), a / 2.0 * dphi, "M");
    assert!(node_path_length(Node::O) < 1e-15);
    // Edge node E at lattice (−1, 2): (x, z) = (a/2)(−3 sin φ, cos φ), speed
    // (a/2)√(9 cos²φ + sin²φ) per radian; integrated by Simpson's rule (1000 panels, error
    // ~1e-14 relative).
    let speed = |phi: f64| a / 2.0 * (9.0 * phi.cos().powi(2) + phi.sin().powi(2)).sqrt();
    let n = 1000;
    let h = dphi / n as f64;
    let simpson: f64 = (0..=n)
        .map(|i| {
            let w = if i == 0 || i == n {
                1.0
            } else if i % 2 == 1 {
                4.0
            } else {
                2.0
            };
            w * speed(p0 + i as f64 * h)
        })
        .sum::<f64>()
        * h
        / 3.0;
    rel(node_path_length(Node::E), simpson, "E");
    // Lattice bars turn by Δφ; the knee half L3 (node B) from its stowed angle above the chord
    // line, cos β = sin φ / sin 40° (eqs. 1–2), to 0 at the lock.
    rel(node_bar_rotation(Node::A), dphi, "bar of A");
    let beta_stowed = (p0.sin() / p1.sin()).acos();
    rel(node_bar_rotation(Node::B), beta_stowed, "knee L3");
    rel(node_bar_rotation(Node::H), beta_stowed, "knee L5");
}

#[test]
fn geometry_tree_has_its_shape_and_the_closed_form_values() {
    let m = TsdamMeasurements::new();
    let none = Options::default();
    let tree = m.geometry.run(&none).unwrap();
    assert_eq!(tree.shape("geometry"), m.geometry.shape(&none).unwrap());
    let get = |path: &[&str]| -> f64 {
        let mut t = &tree;
        for p in path {
            let Tree::Map(entries) = t else {
                panic!("{path:?}")
            };
            t = &entries
                .iter()
                .find(|(k, _)| k == p)
                .unwrap_or_else(|| panic!("{path:?}"))
                .1;
        }
        match t {
            Tree::Leaf(Value::Num(x)) => *x,
            other => panic!("{path:?}: {other:?}"),
        }
    };
    // L1 = 5.09 / sin 50°, L7 = L1/2; the deployed unit is 3·L7·sin 40° wide and 5.09 m
    // between its chords (2·L7·cos 40°).
    let l1 = 5.09 / 50f64.to_radians().sin();
    assert!((get(&["links", "L1"]) - l1).abs() < 1e-12);
    assert!((get(&["unit", "width"]) - 1.5 * l1 * 40f64.to_radians().sin()).abs() < 1e-12);
    assert!((get(&["unit", "height_between_chords"]) - 5.09).abs() < 1e-12);
    // A 25 m ring is 25 m across the hubs; the Table-1 ring's scale is 1.
    assert!((get(&["table2", "aperture25", "12", "deployed_diameter"]) - 25.0).abs() < 1e-9);
    assert_eq!(get(&["table2", "table1", "18", "scale"]), 1.0);
    // Eq. 9's screw is the same as the eq9 module's.
    let c = eq9_from_unit_file().unwrap();
    assert_eq!(get(&["eq9", "screw", "3"]), c.screw[3]);
    // Unknown options are refused, not ignored.
    let bad = Options(vec![("units".into(), "12".into())]);
    assert!(
        m.geometry
            .shape(&bad)
            .unwrap_err()
            .contains("unknown option `units`")
    );
}

#[test]
fn deployment_options_are_checked_before_anything_runs() {
    let m = TsdamMeasurements::new();
    let opt = |k: &str, v: &str| Options(vec![(k.into(), v.into())]);
    assert!(
        m.deployment
            .shape(&opt("units", "2"))
            .unwrap_err()
            .contains("at least 3")
    );
    assert!(
        m.deployment
            .shape(&opt("steps", "x"))
            .unwrap_err()
            .contains("not a whole number")
    );
    assert!(m.deployment.shape(&opt("profile", "wobbly")).is_err());
    assert!(
        m.deployment
            .shape(&opt("speed", "1"))
            .unwrap_err()
            .contains("unknown option `speed`")
    );
    // The shape names both frames, both units and every statistic.
    let shape = m.deployment.shape(&Options::default()).unwrap();
    let text = format!("{shape:?}");
    for key in [
        "\"unit\"",
        "\"ring\"",
        "\"u1\"",
        "\"u2\"",
        "\"path\"",
        "\"turn\"",
        "\"mse_velocity\"",
    ] {
        assert!(text.contains(key), "{key} in the deployment's shape");
    }
    assert!(m.deployment.deployment().is_none(), "nothing ran");
}
