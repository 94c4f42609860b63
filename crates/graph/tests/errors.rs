//! One test per error case of the format: the right kind, the right place (line:column of the
//! offending value, counted by hand from the text below), and a hint.

use screwkit_graph::{ErrorKind, GraphError, ParamOverride, Source, load};

const BASE: &str = r#"name = "four-bar"
ground = "frame"
[params]
a = 1.0
[[joint]]
id = "O2"
kind = "revolute"
bodies = ["frame", "crank"]
at = [0, 0, 0]
axis = [0, 0, 1]
[[joint]]
id = "A"
kind = "revolute"
bodies = ["crank", "coupler"]
at = ["a", 0.5, 0]
axis = [0, 0, 1]
[[joint]]
id = "B"
kind = "revolute"
bodies = ["coupler", "rocker"]
at = [2, 1.5, 0]
axis = [0, 0, 1]
[[joint]]
id = "O4"
kind = "revolute"
bodies = ["frame", "rocker"]
at = [2.5, 0, 0]
axis = [0, 0, 1]
[[point]]
id = "P"
body = "coupler"
at = [1, 1, 0]
[input]
joints = ["O2"]
"#;

/// BASE with the first occurrence of `from` replaced by `to`.
fn variant(from: &str, to: &str) -> String {
    assert!(BASE.contains(from), "test bug: `{from}` not in BASE");
    BASE.replacen(from, to, 1)
}

fn error_of(text: &str) -> (GraphError, Source) {
    error_with(text, &[])
}

fn error_with(text: &str, overrides: &[ParamOverride]) -> (GraphError, Source) {
    let src = Source::new("test.toml", text);
    match load(&src, overrides) {
        Ok(_) => panic!("expected an error for:\n{text}"),
        Err(e) => (e, src),
    }
}

/// Assert kind and the line:column where the error's span starts, and that there is a hint.
/// Lines of BASE: 1 name, 2 ground, 4 a, 5–10 O2, 11–16 A, 17–22 B, 23–28 O4, 29–32 point P,
/// 33–34 input. A wrong-typed array element is reported at its array (toml's span for untagged
/// values); a division by zero at the divisor.
fn assert_error(text: &str, kind: ErrorKind, line: usize, column: usize, fragment: &str) {
    let (e, src) = error_of(text);
    assert_eq!(e.kind, kind, "{e:?}");
    let span = e.span.clone().unwrap_or_else(|| panic!("no span: {e:?}"));
    assert_eq!(src.line_col(span.start), (line, column), "{e:?}");
    assert!(
        e.message.contains(fragment),
        "message `{}` lacks `{fragment}`",
        e.message
    );
    assert!(!e.help.is_empty(), "no help: {e:?}");
}

#[test]
fn base_file_is_valid() {
    let m = load(&Source::new("test.toml", BASE), &[]).expect("BASE is valid");
    assert_eq!((m.bodies.len(), m.joints.len(), m.points.len()), (4, 4, 1));
}

#[test]
fn toml_syntax() {
    assert_error(
        &variant("id = \"A\"", "id = \"A"),
        ErrorKind::Syntax,
        12,
        8,
        "invalid basic string",
    );
}

#[test]
fn unknown_field() {
    assert_error(
        &variant(
            "axis = [0, 0, 1]\n[[joint]]\nid = \"A\"",
            "axiss = [0, 0, 1]\n[[joint]]\nid = \"A\"",
        ),
        ErrorKind::UnknownField,
        10,
        1,
        "axiss",
    );
}

#[test]
fn unknown_top_level_field() {
    assert_error(
        &variant("ground = \"frame\"", "ground = \"frame\"\ngrund = 1"),
        ErrorKind::UnknownField,
        3,
        1,
        "grund",
    );
}

#[test]
fn unknown_kind() {
    assert_error(
        &variant(
            "kind = \"revolute\"\nbodies = [\"crank\"",
            "kind = \"revolut\"\nbodies = [\"crank\"",
        ),
        ErrorKind::UnknownKind,
        13,
        8,
        "revolut",
    );
}

#[test]
fn missing_joint_id() {
    assert_error(
        &variant("id = \"A\"\n", ""),
        ErrorKind::MissingField,
        11,
        1,
        "`id`",
    );
}

#[test]
fn missing_axis() {
    assert_error(
        &variant(
            "axis = [0, 0, 1]\n[[joint]]\nid = \"A\"",
            "[[joint]]\nid = \"A\"",
        ),
        ErrorKind::MissingField,
        5,
        1,
        "`axis`",
    );
}

#[test]
fn missing_name_and_ground() {
    let (e, _) = error_of(&variant("name = \"four-bar\"\n", ""));
    assert_eq!(e.kind, ErrorKind::MissingField);
    assert!(e.message.contains("`name`"));
    let (e, _) = error_of(&variant("ground = \"frame\"\n", ""));
    assert_eq!(e.kind, ErrorKind::MissingField);
    assert!(e.message.contains("`ground`"));
}

#[test]
fn wrong_shape_of_at() {
    assert_error(
        &variant("at = [\"a\", 0.5, 0]", "at = [\"a\", 0.5]"),
        ErrorKind::BadValue,
        15,
        6,
        "three coordinates",
    );
}

#[test]
fn wrong_type_of_number() {
    assert_error(
        &variant("at = [2, 1.5, 0]", "at = [2, true, 0]"),
        ErrorKind::BadValue,
        21,
        6,
        "expected a number or an expression string",
    );
}

#[test]
fn duplicate_joint_id() {
    assert_error(
        &variant("id = \"B\"", "id = \"A\""),
        ErrorKind::DuplicateId,
        18,
        6,
        "duplicate joint id `A`",
    );
}

#[test]
fn duplicate_point_id() {
    let text = BASE.replace(
        "[input]",
        "[[point]]\nid = \"P\"\nbody = \"crank\"\nat = [0, 0, 0]\n[input]",
    );
    assert_error(
        &text,
        ErrorKind::DuplicateId,
        34,
        6,
        "duplicate point id `P`",
    );
}

#[test]
fn joint_with_the_same_body_twice() {
    assert_error(
        &variant("[\"coupler\", \"rocker\"]", "[\"rocker\", \"rocker\"]"),
        ErrorKind::SameBodies,
        20,
        10,
        "to itself",
    );
}

#[test]
fn zero_axis() {
    assert_error(
        &variant(
            "axis = [0, 0, 1]\n[[joint]]\nid = \"B\"",
            "axis = [0, 0, 0]\n[[joint]]\nid = \"B\"",
        ),
        ErrorKind::BadAxis,
        16,
        8,
        "zero",
    );
}

#[test]
fn non_finite_axis() {
    assert_error(
        &variant(
            "axis = [0, 0, 1]\n[[joint]]\nid = \"B\"",
            "axis = [0, 0, inf]\n[[joint]]\nid = \"B\"",
        ),
        ErrorKind::BadValue,
        16,
        15,
        "finite",
    );
    assert_error(
        &variant(
            "axis = [0, 0, 1]\n[[joint]]\nid = \"B\"",
            "axis = [0, 0, \"1e308*1e308\"]\n[[joint]]\nid = \"B\"",
        ),
        ErrorKind::ExpressionDomain,
        16,
        16,
        "not a finite number",
    );
}

#[test]
fn ground_that_no_joint_names() {
    assert_error(
        &variant("ground = \"frame\"", "ground = \"fram\""),
        ErrorKind::UnknownGround,
        2,
        10,
        "fram",
    );
}

#[test]
fn expression_that_does_not_parse() {
    assert_error(
        &variant("at = [\"a\", 0.5, 0]", "at = [\"2*(a\", 0.5, 0]"),
        ErrorKind::ExpressionSyntax,
        15,
        10,
        "2*(a",
    );
}

#[test]
fn expression_with_unknown_parameter() {
    assert_error(
        &variant("at = [\"a\", 0.5, 0]", "at = [\"a + bb\", 0.5, 0]"),
        ErrorKind::UnknownParameter,
        15,
        12,
        "bb",
    );
}

#[test]
fn param_with_unknown_parameter_and_cycle() {
    assert_error(
        &variant("a = 1.0", "a = \"2*c\""),
        ErrorKind::UnknownParameter,
        4,
        8,
        "`c`",
    );
    assert_error(
        &variant("a = 1.0", "a = \"b\"\nb = \"a+1\""),
        ErrorKind::UnknownParameter,
        4,
        5,
        "itself",
    );
}

#[test]
fn expression_dividing_by_zero() {
    assert_error(
        &variant("at = [2.5, 0, 0]", "at = [2.5, 0, \"1/(a-1)\"]"),
        ErrorKind::DivisionByZero,
        27,
        19,
        "division by zero",
    );
}

#[test]
fn expression_outside_its_domain() {
    assert_error(
        &variant("at = [2.5, 0, 0]", "at = [2.5, 0, \"sqrt(-a)\"]"),
        ErrorKind::ExpressionDomain,
        27,
        16,
        "`sqrt` is undefined here: argument -1 is negative",
    );
}

#[test]
fn point_on_a_body_no_joint_names() {
    assert_error(
        &variant("body = \"coupler\"", "body = \"couple\""),
        ErrorKind::UnknownBody,
        31,
        8,
        "couple",
    );
}

#[test]
fn input_that_is_no_joint() {
    assert_error(
        &variant("joints = [\"O2\"]", "joints = [\"O9\"]"),
        ErrorKind::UnknownJoint,
        34,
        11,
        "O9",
    );
}

#[test]
fn graph_that_is_not_connected() {
    let text = BASE.replace("[[point]]", "[[joint]]\nid = \"X\"\nkind = \"revolute\"\nbodies = [\"island\", \"reef\"]\nat = [9, 9, 0]\naxis = [0, 0, 1]\n[[point]]");
    assert_error(&text, ErrorKind::Disconnected, 30, 6, "not connected");
}

#[test]
fn helical_needs_pitch_and_others_refuse_it() {
    assert_error(
        &variant(
            "kind = \"revolute\"\nbodies = [\"crank\"",
            "kind = \"helical\"\nbodies = [\"crank\"",
        ),
        ErrorKind::MissingField,
        11,
        1,
        "`pitch`",
    );
    assert_error(
        &variant(
            "axis = [0, 0, 1]\n[[joint]]\nid = \"A\"",
            "axis = [0, 0, 1]\npitch = 0.1\n[[joint]]\nid = \"A\"",
        ),
        ErrorKind::UnknownField,
        5,
        1,
        "pitch",
    );
}

#[test]
fn universal_axes_must_not_be_parallel() {
    let text = variant(
        "kind = \"revolute\"\nbodies = [\"crank\", \"coupler\"]\nat = [\"a\", 0.5, 0]\naxis = [0, 0, 1]",
        "kind = \"universal\"\nbodies = [\"crank\", \"coupler\"]\nat = [\"a\", 0.5, 0]\naxes = [[0, 0, 1], [0, 0, 2]]",
    );
    assert_error(&text, ErrorKind::BadAxis, 16, 8, "parallel");
}

#[test]
fn module_count_must_be_a_whole_number() {
    let text = format!(
        "{BASE}\n[[module]]\nid = \"m\"\ncount = \"a/2\"\n[[module.joint]]\nid = \"M\"\nkind = \"revolute\"\nbodies = [\"x\", \"y\"]\nat = [0, 0, 0]\naxis = [0, 0, 1]\n"
    );
    assert_error(&text, ErrorKind::BadModule, 38, 9, "whole number");
}

#[test]
fn next_only_in_links() {
    let text = format!(
        "{BASE}\n[[module]]\nid = \"m\"\ncount = 2\nshared = [\"frame\"]\n[[module.joint]]\nid = \"M\"\nkind = \"revolute\"\nbodies = [\"frame\", \"next:y\"]\nat = [0, 0, 0]\naxis = [0, 0, 1]\n"
    );
    assert_error(&text, ErrorKind::BadModule, 43, 20, "next:");
}

#[test]
fn overrides_must_name_a_param_and_parse() {
    let (e, _) = error_with(BASE, &[ParamOverride::parse("b=2").unwrap()]);
    assert_eq!(e.kind, ErrorKind::BadOverride);
    assert!(e.help.contains("`a`"), "{e:?}");
    let (e, _) = error_with(BASE, &[ParamOverride::parse("a=2*(").unwrap()]);
    assert_eq!(e.kind, ErrorKind::BadOverride);
    assert_eq!(
        ParamOverride::parse("a").unwrap_err().kind,
        ErrorKind::BadOverride
    );
    // An override that makes a later expression divide by zero is caught like the file's own,
    // at the same place; one that repairs it loads, and the expression sees the new value.
    let text = variant("at = [2.5, 0, 0]", "at = [2.5, 0, \"1/(a-2)\"]");
    let m = load(&Source::new("t.toml", text.clone()), &[]).expect("a = 1 divides by -1");
    let o4 = m.joint_index("O4").unwrap();
    let z = |m: &screwkit_graph::Mechanism| {
        m.joint_positions::<f64>(&m.param_values_f64()).unwrap()[o4].z
    };
    assert_eq!(z(&m), -1.0);
    let (e, src) = error_with(&text, &[ParamOverride::parse("a=2").unwrap()]);
    assert_eq!(e.kind, ErrorKind::DivisionByZero, "{e:?}");
    assert_eq!(src.text.get(e.span.clone().expect("a span")), Some("a-2"));
    let m = load(
        &Source::new("t.toml", text),
        &[ParamOverride::parse("a=3").unwrap()],
    )
    .expect("a = 3 divides by 1");
    assert_eq!(z(&m), 1.0);
}

/// Fuzzing (fuzz/regressions/graph/escaped-string-expression-span): an expression written with
/// TOML escapes was underlined at a constant shift from its opening quote, so past an escape
/// the underline missed the offending text, or cut a character in two.
#[test]
fn expression_spans_point_into_escaped_strings() {
    for (written, at) in [
        (r#"p = "\té(""#, "é"),
        (r#"p = "\u0031 + é""#, "é"),
        // An offending character written as an escape: the escape is underlined.
        (r#"p = "1 + \u00e9""#, r"\u00e9"),
        (r#"p = "\"1""#, r#"\""#),
        // A line-ending backslash in a multi-line string.
        ("p = \"\"\"\n1 + \\\n   é\"\"\"", "é"),
        ("p = '1 + é'", "é"),
        ("p = '''\n1 + é'''", "é"),
    ] {
        let text = BASE.replacen("a = 1.0", &format!("a = 1.0\n{written}"), 1);
        let (e, src) = error_of(&text);
        assert_eq!(e.kind, ErrorKind::ExpressionSyntax, "{written}: {e:?}");
        let span = e.span.clone().expect("a span");
        assert_eq!(src.text.get(span), Some(at), "{written}: {e:?}");
    }
    // Spans kept in the tree for evaluation errors are mapped the same way.
    let text = BASE.replacen("a = 1.0", "a = 1.0\np = \"\\t1/(a-1)\"", 1);
    let (e, src) = error_of(&text);
    assert_eq!(e.kind, ErrorKind::DivisionByZero, "{e:?}");
    assert_eq!(src.text.get(e.span.clone().expect("a span")), Some("a-1"));
}

/// Found writing the fuzz harness (fuzz/regressions/graph/override-evaluation-span): an
/// override whose value parses but cannot be evaluated was reported with spans into the
/// `--param` value as if they were the file's, underlining unrelated file text (or cutting a
/// character of it in two). It is the command line's error.
#[test]
fn override_that_does_not_evaluate_is_the_command_lines_error() {
    for (o, fragment) in [
        ("a=1/0", "division by zero"),
        ("a=sqrt(-1)", "`sqrt` is undefined"),
        ("a=1e300*1e300", "not a finite number"),
    ] {
        let (e, _) = error_with(BASE, &[ParamOverride::parse(o).unwrap()]);
        assert_eq!(e.kind, ErrorKind::BadOverride, "{o}: {e:?}");
        assert_eq!(e.span, None, "{o}: {e:?}");
        assert!(
            e.message.contains(&format!("`--param {o}`")) && e.message.contains(fragment),
            "{o}: {e:?}"
        );
        assert!(!e.help.is_empty(), "{o}: {e:?}");
    }
}

/// A ring module of `count` copies of three joints around a shared frame.
fn ring(count: &str, modules: usize) -> String {
    let mut text = "name = \"ring\"\nground = \"frame\"\n".to_string();
    for m in 0..modules {
        text.push_str(&format!(
            "[[module]]\nid = \"m{m}\"\ncount = {count}\nshared = [\"frame\"]\n"
        ));
        for (id, bodies) in [
            ("A", "frame\", \"b"),
            ("B", "b\", \"c"),
            ("C", "c\", \"frame"),
        ] {
            text.push_str(&format!(
                "[[module.joint]]\nid = \"{id}{m}\"\nkind = \"revolute\"\nbodies = [\"{bodies}\"]\nat = [0, 0, 0]\naxis = [0, 0, 1]\n"
            ));
        }
    }
    text
}

/// Found writing the fuzz harness (fuzz/regressions/graph/module-copies-times-joints): the
/// per-module count limit did not bound the work, since copies multiply the joints of a module
/// and modules add up; a 400-byte file expanded to three million joints (33 s, 3.4 GB). The
/// total is checked before anything is expanded.
#[test]
fn expansion_beyond_the_element_limit_is_refused_before_it_is_made() {
    use screwkit_graph::build::MAX_GRAPH_ELEMENTS;
    // Elements are joints, points and copies: a copy of `ring`'s module is 3 joints + 1.
    let (e, src) = error_of(&ring("1000000", 1));
    assert_eq!(e.kind, ErrorKind::TooLarge, "{e:?}");
    assert_eq!(
        src.text.get(e.span.clone().expect("a span")),
        Some("1000000")
    );
    assert!(
        e.message.contains(&format!(
            "would make 1000000 copies of 3 joints and points, 4000000 elements with the 0 \
             before it, above the limit of {MAX_GRAPH_ELEMENTS}"
        )),
        "{e:?}"
    );
    assert!(!e.help.is_empty());
    // Modules add up: each within the limit, together over it, refused at the second count.
    // The first makes 4·(L/8 + 1) elements, the second as many again: L + 8 in all.
    let half = MAX_GRAPH_ELEMENTS / 4 / 2 + 1;
    let (e, src) = error_of(&ring(&half.to_string(), 2));
    assert_eq!(e.kind, ErrorKind::TooLarge, "{e:?}");
    let span = e.span.clone().expect("a span");
    let first = 4 * half;
    assert!(
        e.message.contains(&format!(
            "module `m1` would make {half} copies of 3 joints and points, {} elements with the \
             {first} before it",
            2 * first
        )),
        "{e:?}"
    );
    assert_eq!(2 * first, MAX_GRAPH_ELEMENTS + 8);
    assert_eq!(src.line_col(span.start), (27, 9), "{e:?}");
    // One copy over the limit is refused; exactly at the limit loads.
    let over = MAX_GRAPH_ELEMENTS / 4 + 1;
    let (e, _) = error_of(&ring(&over.to_string(), 1));
    assert_eq!(e.kind, ErrorKind::TooLarge, "{e:?}");
    assert!(
        e.message
            .contains(&format!("{} elements", MAX_GRAPH_ELEMENTS + 4)),
        "{e:?}"
    );
    let most = MAX_GRAPH_ELEMENTS / 4;
    let m = load(&Source::new("t.toml", ring(&most.to_string(), 1)), &[]).expect("at the limit");
    assert_eq!(m.joints.len() + most, MAX_GRAPH_ELEMENTS);
}

#[test]
fn a_fixed_joint_takes_no_axis() {
    // Joint B (lines 17–22) made a weld but keeping its axis: reported at its table.
    assert_error(
        &variant(
            "id = \"B\"\nkind = \"revolute\"",
            "id = \"B\"\nkind = \"fixed\"",
        ),
        ErrorKind::UnknownField,
        17,
        1,
        "a fixed joint has no `axis`",
    );
}

#[test]
fn a_fixed_joint_is_not_an_input() {
    // O2 made a weld (its axis line removed, so the input moves up to line 33).
    let text = variant(
        "kind = \"revolute\"\nbodies = [\"frame\", \"crank\"]\nat = [0, 0, 0]\naxis = [0, 0, 1]",
        "kind = \"fixed\"\nbodies = [\"frame\", \"crank\"]\nat = [0, 0, 0]",
    );
    assert_error(
        &text,
        ErrorKind::BadValue,
        33,
        11,
        "input `O2` is a fixed joint",
    );
}

#[test]
fn a_fixed_joint_needs_no_axis_and_has_no_freedom() {
    let text = variant(
        "id = \"B\"\nkind = \"revolute\"\nbodies = [\"coupler\", \"rocker\"]\nat = [2, 1.5, 0]\naxis = [0, 0, 1]",
        "id = \"B\"\nkind = \"fixed\"\nbodies = [\"coupler\", \"rocker\"]\nat = [2, 1.5, 0]",
    );
    let m = load(&Source::new("test.toml", &text), &[]).expect("a weld is valid");
    let b = m.joints.iter().find(|j| j.id == "B").unwrap();
    assert_eq!((b.kind.name(), b.kind.freedoms()), ("fixed", 0));
    assert_eq!(m.freedoms(), 3);
}
