//! `[[module.body]]`: a module's mass properties given once and placed in every copy, against
//! the placement written out here with nalgebra's own rotation (not the builder's symbolic
//! Rodrigues), and its bad values refused at their line:column (counted by hand).

use crate::mass::assert_error;
use nalgebra::{Matrix3, Rotation3, Unit, Vector3};
use screwkit_graph::{ErrorKind, Source, load};

/// Lines: 1 name, 2 ground, 3–4 params, 5–12 module, 13–18 joint, 19–23 body.
const BASE: &str = r#"name = "three arms"
ground = "hub"
[params]
m = 2.0
[[module]]
id = "arm"
count = 3
rotate_axis = [1, 2, 2]
rotate_angle = "(k-1)*120deg"
rotate_at = [0.1, 0, 0]
shared = ["hub"]
translate = [0, 0, "0.05*k"]
[[module.joint]]
id = "P"
kind = "revolute"
bodies = ["hub", "bar"]
at = [0.2, 0, 0]
axis = [0, 0, 1]
[[module.body]]
id = "bar"
mass = "m*k"
com = [0.3, "0.1*k", -0.02]
inertia = [0.04, 0.05, 0.07, 0.01, -0.005, 0.008]
"#;

#[test]
fn every_copy_carries_the_module_body_placed_with_its_transform() {
    let m = load(&Source::new("arms.toml", BASE), &[]).unwrap();
    let values = m.mass_values::<f64>(&m.param_values_f64()).unwrap();
    assert_eq!(values.len(), 3);
    let axis = Unit::new_normalize(Vector3::new(1.0, 2.0, 2.0));
    let (xx, yy, zz, xy, xz, yz) = (0.04, 0.05, 0.07, 0.01, -0.005, 0.008);
    let local = Matrix3::new(xx, -xy, -xz, -xy, yy, -yz, -xz, -yz, zz);
    let centre = Vector3::new(0.1, 0.0, 0.0);
    for k in 1..=3 {
        let kf = k as f64;
        let v = values
            .iter()
            .find(|v| m.bodies[v.body] == format!("bar#{k}"))
            .unwrap_or_else(|| panic!("bar#{k} has its table"));
        let r = Rotation3::from_axis_angle(&axis, (kf - 1.0) * 120f64.to_radians());
        let com = r * (Vector3::new(0.3, 0.1 * kf, -0.02) - centre)
            + centre
            + Vector3::new(0.0, 0.0, 0.05 * kf);
        let inertia = r.matrix() * local * r.matrix().transpose();
        assert!((v.mass - 2.0 * kf).abs() < 1e-15, "mass of copy {k}");
        assert!(
            (v.com - com).norm() < 1e-15,
            "com of copy {k}: {} vs {com}",
            v.com
        );
        assert!(
            (v.inertia - inertia).norm() < 1e-15,
            "inertia of copy {k}: {} vs {inertia}",
            v.inertia
        );
    }
}

#[test]
fn bad_module_bodies_are_refused_at_their_place() {
    // A mass negative in one copy only (k = 3): the copy's variables are in scope.
    assert_error(
        &BASE.replace("mass = \"m*k\"", "mass = \"m*(2 - k)\""),
        ErrorKind::BadValue,
        21,
        8,
        "[[module.body]] `bar#3`",
    );
    assert_error(
        &BASE.replace("id = \"bar\"\nmass", "id = \"rod\"\nmass"),
        ErrorKind::UnknownBody,
        20,
        6,
        "`rod#1`",
    );
    // The hub is shared by the copies (it is the ground here, but any shared body): one body.
    let shared = BASE.replace("id = \"bar\"\nmass", "id = \"hub\"\nmass");
    assert_error(&shared, ErrorKind::BadModule, 20, 6, "shared body");
    assert_error(
        &BASE.replace("0.07, 0.01", "0.2, 0.01"),
        ErrorKind::BadValue,
        23,
        11,
        "triangle",
    );
    // A copy's table and a top-level one for the same body.
    assert_error(
        &(BASE.to_string() + "[[body]]\nid = \"bar#2\"\nmass = 1\ncom = [0, 0, 0]\n"),
        ErrorKind::DuplicateId,
        20,
        6,
        "second [[body]] table",
    );
}
