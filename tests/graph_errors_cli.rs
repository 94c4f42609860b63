//! End-to-end tests of the graph format's error rules (`docs/graph-format.md`, "Errors"): every
//! bad file is refused with exit status 2, `file:line:column` and a hint, never a panic.
//!
//! Bad graph files are written into a fresh directory under the system temp dir, each from one
//! valid base text with a single edit, so the expected `file:line:column` is computed from the
//! edit itself.

use crate::common;

use common::{TempDir, graph, run, uint};
use screwkit_test_support::read_graph;

/// 1-based line and column (in characters) of a byte offset, as `file:line:column` counts them.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let start = before.rfind('\n').map_or(0, |i| i + 1);
    (line, before[start..].chars().count() + 1)
}

/// A valid four-bar that uses params, an expression and a point: every bad file is this text
/// with one edit.
const BASE: &str = r#"name = "test four-bar"
ground = "frame"

[params]
a = 0.04
b = "a/2"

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
at = ["a", 0, 0]
axis = [0, 0, 1]

[[joint]]
id = "B"
kind = "revolute"
bodies = ["coupler", "rocker"]
at = ["a", "b", 0]
axis = [0, 0, 1]

[[joint]]
id = "O4"
kind = "revolute"
bodies = ["rocker", "frame"]
at = [0, 0.1, 0]
axis = [0, 0, 1]

[[point]]
id = "P"
body = "coupler"
at = ["a", 0.01, 0]
"#;

/// One bad file: replace the first `from` of [`BASE`] by `to`; the error points at `mark`
/// inside `to` (its first occurrence; empty: the end of `to`).
struct Case {
    name: &'static str,
    from: &'static str,
    to: &'static str,
    mark: &'static str,
    message: &'static str,
}

const CASES: &[Case] = &[
    Case {
        name: "toml-syntax",
        from: "name = \"test four-bar\"",
        to: "name = \"test four-bar",
        mark: "",
        message: "invalid basic string",
    },
    Case {
        name: "unknown-field",
        from: "axis = [0, 0, 1]",
        to: "axiss = [0, 0, 1]",
        mark: "axiss",
        message: "unknown field `axiss`",
    },
    Case {
        name: "missing-field",
        from: "[[joint]]\nid = \"O2\"\nkind = \"revolute\"\nbodies = [\"frame\", \"crank\"]\n\
               at = [0, 0, 0]\naxis = [0, 0, 1]\n",
        to: "[[joint]]\nid = \"O2\"\nkind = \"revolute\"\nbodies = [\"frame\", \"crank\"]\n\
             at = [0, 0, 0]\n",
        mark: "[[joint]]",
        message: "joint `O2` has no `axis`",
    },
    Case {
        name: "unknown-kind",
        from: "kind = \"revolute\"",
        to: "kind = \"revolut\"",
        mark: "\"revolut\"",
        message: "joint `O2`: unknown kind `revolut`",
    },
    Case {
        name: "wrong-shape",
        from: "at = [\"a\", 0, 0]",
        to: "at = [\"a\", 0]",
        mark: "[",
        message: "`at` needs three coordinates, got 2",
    },
    Case {
        name: "duplicate-id",
        from: "id = \"A\"",
        to: "id = \"O2\"",
        mark: "\"O2\"",
        message: "duplicate joint id `O2`",
    },
    Case {
        name: "duplicate-point-id",
        from: "at = [\"a\", 0.01, 0]\n",
        to: "at = [\"a\", 0.01, 0]\n\n[[point]]\nid = \"P\"\nbody = \"crank\"\nat = [0, 0, 0]\n",
        mark: "\"P\"",
        message: "duplicate point id `P`",
    },
    Case {
        name: "self-joint",
        from: "bodies = [\"crank\", \"coupler\"]",
        to: "bodies = [\"crank\", \"crank\"]",
        mark: "[",
        message: "joint `A` joins body `crank` to itself",
    },
    Case {
        name: "zero-axis",
        from: "at = [\"a\", 0, 0]\naxis = [0, 0, 1]",
        to: "at = [\"a\", 0, 0]\naxis = [0, 0, 0]",
        mark: "[0, 0, 0]",
        message: "joint `A`: the axis is zero",
    },
    Case {
        name: "parallel-universal-axes",
        from: "kind = \"revolute\"\nbodies = [\"frame\", \"crank\"]\nat = [0, 0, 0]\n\
               axis = [0, 0, 1]",
        to: "kind = \"universal\"\nbodies = [\"frame\", \"crank\"]\nat = [0, 0, 0]\n\
             axes = [[0, 0, 1], [0, 0, 2]]",
        mark: "[[",
        message: "joint `O2`: the two axes of a universal joint are parallel",
    },
    Case {
        name: "unknown-ground",
        from: "ground = \"frame\"",
        to: "ground = \"fram\"",
        mark: "\"fram\"",
        message: "ground `fram` is not a body of any joint",
    },
    Case {
        name: "expression-syntax",
        from: "b = \"a/2\"",
        to: "b = \"2*(a\"",
        mark: "(",
        message: "expression `2*(a`",
    },
    Case {
        name: "unknown-param",
        from: "b = \"a/2\"",
        to: "b = \"c/2\"",
        mark: "c",
        message: "param `b` uses `c`, which is not a param",
    },
    Case {
        name: "param-cycle",
        from: "a = 0.04",
        to: "a = \"b*2\"",
        mark: "\"",
        message: "param `a` depends on itself",
    },
    Case {
        name: "division-by-zero",
        from: "b = \"a/2\"",
        to: "b = \"a/0\"",
        mark: "0",
        message: "division by zero",
    },
    Case {
        name: "domain-error",
        from: "b = \"a/2\"",
        to: "b = \"sqrt(-a)\"",
        mark: "sqrt",
        message: "`sqrt` is undefined here",
    },
    Case {
        name: "non-finite-axis",
        from: "at = [0, 0, 0]\naxis = [0, 0, 1]",
        to: "at = [0, 0, 0]\naxis = [\"1/0\", 0, 1]",
        mark: "0\"",
        message: "division by zero",
    },
    Case {
        name: "point-on-unknown-body",
        from: "body = \"coupler\"",
        to: "body = \"couple\"",
        mark: "\"couple\"",
        message: "point `P` is on body `couple`, which no joint names",
    },
    Case {
        name: "unknown-input",
        from: "at = [\"a\", 0.01, 0]\n",
        to: "at = [\"a\", 0.01, 0]\n\n[input]\njoints = [\"O9\"]\n",
        mark: "\"O9\"",
        message: "input `O9` is not a joint",
    },
    Case {
        name: "disconnected",
        from: "[[point]]",
        to: "[[joint]]\nid = \"X\"\nkind = \"revolute\"\nbodies = [\"island1\", \"island2\"]\n\
             at = [1, 0, 0]\naxis = [0, 0, 1]\n\n[[point]]",
        mark: "\"X\"",
        message: "the graph is not connected: 2 bodies cannot be reached from the ground",
    },
];

#[test]
fn base_file_is_valid() {
    let dir = TempDir::new("base");
    let path = dir.write("base.toml", BASE);
    let v = run(&["mobility", &path, "--json"]).success().json();
    assert_eq!(uint(&v, "mobility"), 1);
    run(&["loops", &path]).success();
}

#[test]
fn invalid_files_are_rejected_with_file_line_column_and_help() {
    let dir = TempDir::new("bad");
    for case in CASES {
        let at = BASE
            .find(case.from)
            .unwrap_or_else(|| panic!("{}: `from` is not in BASE", case.name));
        let text = BASE.replacen(case.from, case.to, 1);
        let delta = if case.mark.is_empty() {
            case.to.len()
        } else {
            case.to
                .find(case.mark)
                .unwrap_or_else(|| panic!("{}: `mark` is not in `to`", case.name))
        };
        let (line, col) = line_col(&text, at + delta);
        let path = dir.write(&format!("{}.toml", case.name), &text);
        let location = format!("{path}:{line}:{col}");
        for command in ["mobility", "loops"] {
            let r = run(&[command, &path]);
            r.input_error(&[&location, case.message]);
            // The location comes first, on the message's own line.
            let first = r.stderr.lines().find(|l| l.contains('×')).unwrap_or("");
            assert!(
                first.contains(&format!("{location}:")),
                "{}: the message line does not start with `{location}:`\n{}",
                case.name,
                r.describe()
            );
        }
    }
}

/// A path longer than the report's width (100 columns) is not broken across lines: the
/// location stays one `file:line:column` word on the message's line.
#[test]
fn a_long_path_keeps_its_location_on_one_line() {
    let dir = TempDir::new("long");
    let case = &CASES[0];
    let text = BASE.replacen(case.from, case.to, 1);
    let name = format!(
        "{}-{}.toml",
        "a-deliberately-long-file-name".repeat(4),
        case.name
    );
    let path = dir.write(&name, &text);
    assert!(path.len() > 100, "{path}");
    let r = run(&["mobility", &path]);
    let first = r.stderr.lines().find(|l| l.contains('×')).unwrap_or("");
    assert!(
        first.contains(&format!("{path}:")),
        "the location is broken:\n{}",
        r.describe()
    );
}

#[test]
fn module_count_errors_point_at_the_count() {
    let text = read_graph("lazy-tongs.toml");
    let at = text
        .find("count = \"n\"")
        .expect("lazy-tongs has `count = \"n\"`")
        + 8;
    let (line, col) = line_col(&text, at);
    let location = format!("{}:{line}:{col}", graph("lazy-tongs.toml"));
    for n in ["n=0", "n=2.5", "n=2000000"] {
        let r = run(&["mobility", &graph("lazy-tongs.toml"), "--param", n]);
        r.input_error(&[&location, "module `cell`: count must be a whole number"]);
    }
}
