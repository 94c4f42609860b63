//! `[[body]]` and `[dynamics]`: values as expressions of the params, evaluated generically, and
//! every bad value refused at its line:column (counted by hand from the text below) with a hint.

use num_dual::Dual64;
use screwkit_graph::{ErrorKind, Source, load};

/// Lines: 1 name, 2 ground, 3–5 params, 6–11 joint O, 12–15 body, 16–17 dynamics.
const BASE: &str = r#"name = "pendulum"
ground = "frame"
[params]
l = 0.5
m = 2.0
[[joint]]
id = "O"
kind = "revolute"
bodies = ["frame", "rod"]
at = [0, 0, 0]
axis = [0, 0, 1]
[[body]]
id = "rod"
mass = "m"
com = [0, "-l/2", 0]
inertia = ["m*l^2/12", 0, "m*l^2/12", 0, 0, 0]
[dynamics]
gravity = [0, -9.81, 0]
"#;

fn variant(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "test bug: `{from}` not in BASE");
    BASE.replacen(from, to, 1)
}

/// Assert the error's kind, its line:column and message fragment, and that it has a hint (also
/// used by `module_mass.rs`).
pub(crate) fn assert_error(
    text: &str,
    kind: ErrorKind,
    line: usize,
    column: usize,
    fragment: &str,
) {
    let src = Source::new("test.toml", text);
    let e = match load(&src, &[]) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => e,
    };
    assert_eq!(e.kind, kind, "{e:?}");
    let span = e.span.clone().unwrap_or_else(|| panic!("no span: {e:?}"));
    assert_eq!(src.line_col(span.start), (line, column), "{e:?}");
    assert!(
        e.message.contains(fragment),
        "`{}` lacks `{fragment}`",
        e.message
    );
    assert!(!e.help.is_empty(), "no help: {e:?}");
}

#[test]
fn values_are_expressions_evaluated_in_any_scalar() {
    let m = load(&Source::new("test.toml", BASE), &[]).unwrap();
    assert!(m.dynamics.has_mass());
    let v = m.mass_values::<f64>(&m.param_values_f64()).unwrap();
    assert_eq!(v.len(), 1);
    assert_eq!(m.bodies[v[0].body], "rod");
    assert_eq!(v[0].mass, 2.0);
    assert_eq!(v[0].com.y, -0.25);
    assert!((v[0].inertia[(0, 0)] - 2.0 * 0.25 / 12.0).abs() < 1e-15);
    assert_eq!(m.gravity::<f64>(&m.param_values_f64()).unwrap().y, -9.81);
    // Derivatives flow: d/dl of Izz = m l/6.
    let params = m
        .param_values::<Dual64>(&|p| (p.name == "l").then(|| Dual64::new(0.5, 1.0)))
        .unwrap();
    let d = m.mass_values::<Dual64>(&params).unwrap();
    assert!((d[0].inertia[(2, 2)].eps - 2.0 * 0.5 / 6.0).abs() < 1e-15);
    assert_eq!(d[0].com.y.eps, -0.5);
    // Products enter the tensor negated: Ixy = ∫ x y dm.
    let m = load(
        &Source::new(
            "t.toml",
            variant(
                "inertia = [\"m*l^2/12\", 0, \"m*l^2/12\", 0, 0, 0]",
                "inertia = [1, 1, 1, 0.25, 0, 0]",
            ),
        ),
        &[],
    )
    .unwrap();
    let v = m.mass_values::<f64>(&m.param_values_f64()).unwrap();
    assert_eq!(v[0].inertia[(0, 1)], -0.25);
    assert_eq!(v[0].inertia[(1, 0)], -0.25);
}

#[test]
fn a_file_without_tables_has_no_mass() {
    let text = BASE.split("[[body]]").next().unwrap();
    let m = load(&Source::new("t.toml", text), &[]).unwrap();
    assert!(!m.dynamics.has_mass());
    assert_eq!(
        m.gravity::<f64>(&[0.5, 2.0]).unwrap(),
        nalgebra::Vector3::zeros()
    );
}

#[test]
fn an_unknown_body() {
    assert_error(
        &variant("id = \"rod\"", "id = \"rdo\""),
        ErrorKind::UnknownBody,
        13,
        6,
        "no joint names a body `rdo`",
    );
}

#[test]
fn a_body_given_twice() {
    let text = format!("{BASE}[[body]]\nid = \"rod\"\nmass = 1\ncom = [0, 0, 0]\n");
    assert_error(
        &text,
        ErrorKind::DuplicateId,
        20,
        6,
        "second [[body]] table",
    );
}

#[test]
fn a_negative_mass() {
    assert_error(
        &variant("mass = \"m\"", "mass = \"-m\""),
        ErrorKind::BadValue,
        14,
        8,
        "zero or positive",
    );
}

#[test]
fn a_missing_mass_or_com() {
    assert_error(
        &variant("mass = \"m\"\n", ""),
        ErrorKind::MissingField,
        12,
        1,
        "has no `mass`",
    );
    assert_error(
        &variant("com = [0, \"-l/2\", 0]\n", ""),
        ErrorKind::MissingField,
        12,
        1,
        "has no `com`",
    );
}

#[test]
fn wrong_array_lengths() {
    assert_error(
        &variant("com = [0, \"-l/2\", 0]", "com = [0, \"-l/2\"]"),
        ErrorKind::BadValue,
        15,
        7,
        "three coordinates",
    );
    assert_error(
        &variant(", 0, 0, 0]", ", 0, 0]"),
        ErrorKind::BadValue,
        16,
        11,
        "six values",
    );
    assert_error(
        &variant("gravity = [0, -9.81, 0]", "gravity = [-9.81]"),
        ErrorKind::BadValue,
        18,
        11,
        "three coordinates",
    );
}

#[test]
fn an_inertia_no_mass_distribution_has() {
    // Not positive semi-definite: a negative moment, or a product larger than the moments allow.
    assert_error(
        &variant("\"m*l^2/12\", 0, \"m*l^2/12\", 0", "-1, 1, 1, 0"),
        ErrorKind::BadValue,
        16,
        11,
        "not positive semi-definite",
    );
    assert_error(
        &variant("\"m*l^2/12\", 0, \"m*l^2/12\", 0", "1, 1, 1, 2"),
        ErrorKind::BadValue,
        16,
        11,
        "not positive semi-definite",
    );
    // The triangle inequality: Izz > Ixx + Iyy.
    assert_error(
        &variant("\"m*l^2/12\", 0, \"m*l^2/12\", 0", "1, 1, 3, 0"),
        ErrorKind::BadValue,
        16,
        11,
        "triangle inequality",
    );
}

#[test]
fn an_expression_error_points_into_the_value() {
    assert_error(
        &variant("mass = \"m\"", "mass = \"k2\""),
        ErrorKind::UnknownParameter,
        14,
        9,
        "k2",
    );
    assert_error(
        &variant("mass = \"m\"", "mass = \"m/0\""),
        ErrorKind::DivisionByZero,
        14,
        11,
        "division by zero",
    );
}

#[test]
fn an_unknown_field() {
    assert_error(
        &variant("mass = \"m\"", "mas = \"m\""),
        ErrorKind::UnknownField,
        14,
        1,
        "unknown field `mas`",
    );
}
