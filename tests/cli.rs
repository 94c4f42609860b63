//! End-to-end tests of the `screwkit` binary: the command-line contract
//! (`shared/design/cli-contract.md`) for `mobility` and `loops`, errors on the command line, and
//! named failures of `solve`, run against the built executable. The graph format's error rules
//! are in `graph_errors_cli.rs`.
//!
//! Every run (but the closed-pipe one, which checks the same itself) goes through [`run`],
//! which also checks that nothing panicked.

use crate::common;

use common::{PANIC_SIGNS, TempDir, field, graph, int, num, run, screwkit, uint};
use screwkit_test_support::read_graph;
use serde_json::Value;
use std::process::Stdio;

// ---------------------------------------------------------------------------------------------
// helpers

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

// ---------------------------------------------------------------------------------------------
// help

#[test]
fn top_level_help_exits_0_and_shows_examples() {
    let r = run(&["--help"]);
    r.success();
    for s in [
        "Examples:",
        "screwkit mobility graphs/bennett.toml",
        "screwkit loops",
        "mobility",
        "loops",
        "Exit status",
    ] {
        assert!(
            r.stdout.contains(s),
            "`--help` lacks `{s}`\n{}",
            r.describe()
        );
    }
}

#[test]
fn mobility_help_exits_0_and_shows_an_example() {
    for args in [&["mobility", "--help"][..], &["help", "mobility"][..]] {
        let r = run(args);
        r.success();
        for s in [
            "Example: screwkit mobility",
            "--param",
            "--json",
            "--tolerance",
            "Grübler–Kutzbach",
        ] {
            assert!(r.stdout.contains(s), "help lacks `{s}`\n{}", r.describe());
        }
    }
}

#[test]
fn loops_help_exits_0_and_shows_an_example() {
    for args in [&["loops", "--help"][..], &["help", "loops"][..]] {
        let r = run(args);
        r.success();
        for s in [
            "Example: screwkit loops",
            "--param",
            "--format",
            "latex",
            "json",
        ] {
            assert!(r.stdout.contains(s), "help lacks `{s}`\n{}", r.describe());
        }
    }
}

// ---------------------------------------------------------------------------------------------
// mobility

/// The contract's `mobility --json` fields, in the contract's order.
const CONTRACT_FIELDS: [&str; 15] = [
    "mechanism",
    "bodies",
    "joints",
    "freedoms",
    "loops",
    "rank",
    "mobility",
    "redundant_constraints",
    "gruebler_kutzbach",
    "singular",
    "finite_mobility",
    "idle_freedoms",
    "tolerance",
    "smallest_kept_sigma",
    "largest_dropped_sigma",
];

/// `fields` appear in `v` with exactly these names and in this relative order.
#[track_caller]
fn assert_fields_in_order(v: &Value, fields: &[&str]) {
    let obj = v.as_object().expect("a JSON object");
    let keys: Vec<&str> = obj.keys().map(String::as_str).collect();
    let mut last = None;
    for f in fields {
        let pos = keys
            .iter()
            .position(|k| k == f)
            .unwrap_or_else(|| panic!("no contract field `{f}`; fields are {keys:?}"));
        if let Some(prev) = last {
            assert!(
                pos > prev,
                "`{f}` is out of the contract's order in {keys:?}"
            );
        }
        last = Some(pos);
    }
}

#[test]
fn bennett_json_has_the_contract_fields_and_values() {
    // Bennett (1903): a movable spatial 4R loop. One loop of four revolutes whose screws lie
    // in a 3-system: rank 3, mobility 4 - 3 = 1, 3 redundant constraints, while the spatial
    // Grübler–Kutzbach count says 6(4 - 1 - 4) + 4 = -2.
    let v = run(&["mobility", &graph("bennett.toml"), "--json"])
        .success()
        .json();
    assert_fields_in_order(&v, &CONTRACT_FIELDS);
    assert!(
        field(&v, "mechanism").as_str().unwrap().contains("Bennett"),
        "{v}"
    );
    assert_eq!(uint(&v, "bodies"), 4);
    assert_eq!(uint(&v, "joints"), 4);
    assert_eq!(uint(&v, "freedoms"), 4);
    assert_eq!(uint(&v, "loops"), 1);
    assert_eq!(uint(&v, "rank"), 3);
    assert_eq!(uint(&v, "mobility"), 1);
    assert_eq!(uint(&v, "redundant_constraints"), 3);
    assert_eq!(int(&v, "gruebler_kutzbach"), -2);
    assert_eq!(num(&v, "tolerance"), 1e-9);
    // The rank decision has a wide margin: a real constraint far above, noise far below.
    assert!(num(&v, "smallest_kept_sigma") > 1e-3, "{v}");
    assert!(num(&v, "largest_dropped_sigma") < 1e-12, "{v}");
    // A regular configuration: the first-order mobility is a real, finite one-parameter
    // motion, and no joint spins idly.
    assert_eq!(field(&v, "singular"), &Value::Bool(false), "{v}");
    assert_eq!(uint(&v, "finite_mobility"), 1);
    assert_eq!(uint(&v, "idle_freedoms"), 0);
    // One loop transmits its loop wrench through every joint: each of the four carries all
    // three states of self-stress.
    let stress = field(&v, "self_stress");
    assert_eq!(uint(stress, "states"), 3);
    let carried = field(stress, "carried").as_array().unwrap();
    assert_eq!(carried.len(), 4, "{v}");
    assert!(carried.iter().all(|j| uint(j, "states") == 3), "{v}");
    assert_eq!(field(stress, "basis").as_array().unwrap().len(), 3, "{v}");
}

#[test]
fn bennett_text_names_the_singular_values_and_grubler_kutzbach() {
    let r = run(&["mobility", &graph("bennett.toml")]);
    r.success();
    for s in [
        "Bennett linkage",
        "independent loops 1",
        "6×4",
        "singular values",
        "smallest kept",
        "largest dropped",
        "tolerance",
        "mobility (first order): 1",
        "redundant constraints: 3",
        "states of self-stress: 3, carried by",
        "Grübler–Kutzbach",
        "-2",
    ] {
        assert!(r.stdout.contains(s), "text lacks `{s}`\n{}", r.describe());
    }
}

#[test]
fn lazy_tongs_param_n_sets_the_number_of_loops() {
    // n scissor cells: bodies 2n + 2, joints 3n + 1, n loops, mobility 1 for every n;
    // Grübler–Kutzbach 1 - 3n.
    let v = run(&["mobility", &graph("lazy-tongs.toml"), "--json"])
        .success()
        .json();
    assert_eq!(uint(&v, "loops"), 5, "the file's own n = 5");
    assert_eq!(uint(&v, "mobility"), 1);

    let v = run(&[
        "mobility",
        &graph("lazy-tongs.toml"),
        "--param",
        "n=12",
        "--json",
    ])
    .success()
    .json();
    assert_eq!(uint(&v, "loops"), 12);
    assert_eq!(uint(&v, "mobility"), 1);
    assert_eq!(uint(&v, "bodies"), 26);
    assert_eq!(uint(&v, "joints"), 37);
    assert_eq!(uint(&v, "freedoms"), 37);
    assert_eq!(uint(&v, "rank"), 36);
    assert_eq!(uint(&v, "redundant_constraints"), 36);
    assert_eq!(int(&v, "gruebler_kutzbach"), -35);

    // The value of a --param is an expression too.
    let v = run(&[
        "mobility",
        &graph("lazy-tongs.toml"),
        "--param",
        "n=2*4",
        "--json",
    ])
    .success()
    .json();
    assert_eq!(uint(&v, "loops"), 8);
    assert_eq!(uint(&v, "mobility"), 1);
}

/// Every example graph gives the mobility its file derives from the literature, and the
/// counts obey the contract's definitions.
#[test]
fn example_graphs_give_their_expected_mobility() {
    // (file, first-order mobility, idle freedoms): every reference here is regular, so the
    // finite mobility equals the first-order one; only the RSSR coupler spins idly.
    let expected = [
        ("bennett.toml", 1, 0),
        ("bennett-perturbed.toml", 0, 0),
        ("bricard-line-symmetric.toml", 1, 0),
        ("five-bar.toml", 2, 0),
        ("four-bar.toml", 1, 0),
        ("lazy-tongs.toml", 1, 0),
        ("rssr.toml", 2, 1),
        ("sarrus.toml", 1, 0),
        ("six-bar.toml", 1, 0),
        ("slider-crank.toml", 1, 0),
        ("spatial-4r-generic.toml", 0, 0),
        ("spherical-four-bar.toml", 1, 0),
    ];
    for (file, mobility, idle) in expected {
        let v = run(&["mobility", &graph(file), "--json"]).success().json();
        let (b, j, f) = (uint(&v, "bodies"), uint(&v, "joints"), uint(&v, "freedoms"));
        let (l, rank) = (uint(&v, "loops"), uint(&v, "rank"));
        assert_fields_in_order(&v, &CONTRACT_FIELDS);
        assert_eq!(uint(&v, "mobility"), mobility, "{file}: {v}");
        assert_eq!(field(&v, "singular"), &Value::Bool(false), "{file}: {v}");
        assert_eq!(uint(&v, "finite_mobility"), mobility, "{file}: {v}");
        assert_eq!(uint(&v, "idle_freedoms"), idle, "{file}: {v}");
        assert_eq!(l, j + 1 - b, "{file}: loops = joints - bodies + 1");
        assert_eq!(
            uint(&v, "mobility"),
            f - rank,
            "{file}: mobility = freedoms - rank"
        );
        assert_eq!(
            uint(&v, "redundant_constraints"),
            6 * l - rank,
            "{file}: redundant = 6 loops - rank"
        );
        assert_eq!(
            int(&v, "gruebler_kutzbach"),
            6 * (b as i64 - 1 - j as i64) + f as i64,
            "{file}: Grübler–Kutzbach"
        );
    }
}

#[test]
fn tolerance_flag_moves_the_rank_decision() {
    // bennett-perturbed is rigid, but its smallest singular value is ~2e-4 of the largest:
    // a tolerance above that reads it as the mobile Bennett loop.
    let v = run(&["mobility", &graph("bennett-perturbed.toml"), "--json"])
        .success()
        .json();
    assert_eq!(uint(&v, "mobility"), 0);
    let kept = num(&v, "smallest_kept_sigma");
    assert!(kept > 1e-5 && kept < 1e-3, "{v}");
    let v = run(&[
        "mobility",
        &graph("bennett-perturbed.toml"),
        "--tolerance",
        "1e-3",
        "--json",
    ])
    .success()
    .json();
    assert_eq!(num(&v, "tolerance"), 1e-3);
    assert_eq!(uint(&v, "rank"), 3);
    assert_eq!(uint(&v, "mobility"), 1);
}

// ---------------------------------------------------------------------------------------------
// loops

#[test]
fn loops_text_prints_one_equation_per_loop_and_the_screws() {
    let r = run(&["loops", &graph("four-bar.toml")]);
    r.success();
    let out = &r.stdout;
    assert_eq!(out.matches("Loop ").count(), 1, "{}", r.describe());
    assert!(out.contains("= 0"), "{}", r.describe());
    assert!(out.contains("Screws:"), "{}", r.describe());
    for id in ["O2", "A", "B", "O4"] {
        assert!(
            out.contains(&format!("$_{id}")),
            "no screw of `{id}`\n{}",
            r.describe()
        );
    }
    // The screws stay expressions of the params.
    assert!(out.contains("Ax") && out.contains("By"), "{}", r.describe());

    let r = run(&["loops", &graph("lazy-tongs.toml"), "--param", "n=3"]);
    r.success();
    assert_eq!(r.stdout.matches("Loop ").count(), 3, "{}", r.describe());
}

#[test]
fn loops_latex_is_an_align_with_escaped_ids() {
    let r = run(&["loops", &graph("four-bar.toml"), "--format", "latex"]);
    r.success();
    for s in [
        "\\begin{align*}",
        "\\end{align*}",
        "\\omega_{\\mathrm{O2}}",
        "\\$_{\\mathrm{O4}}",
    ] {
        assert!(r.stdout.contains(s), "latex lacks `{s}`\n{}", r.describe());
    }
    assert_eq!(
        r.stdout.matches("\\begin{").count(),
        r.stdout.matches("\\end{").count()
    );

    // Module ids hold `#`, which LaTeX needs escaped.
    let r = run(&[
        "loops",
        &graph("lazy-tongs.toml"),
        "--param",
        "n=2",
        "--format",
        "latex",
    ]);
    r.success();
    assert!(r.stdout.contains("C\\#1"), "{}", r.describe());
    for line in r.stdout.lines().filter(|l| !l.starts_with('%')) {
        for (i, _) in line.match_indices('#') {
            assert!(
                i > 0 && line.as_bytes()[i - 1] == b'\\',
                "unescaped `#` in `{line}`"
            );
        }
    }
}

#[test]
fn loops_json_lists_terms_and_screws_of_every_joint() {
    let v = run(&["loops", &graph("four-bar.toml"), "--format", "json"])
        .success()
        .json();
    let ids = ["O2", "A", "B", "O4"];

    let loops = field(&v, "loops").as_array().expect("`loops` is an array");
    assert_eq!(loops.len(), 1, "{v}");
    assert_eq!(uint(&loops[0], "loop"), 1);
    let terms = field(&loops[0], "terms")
        .as_array()
        .expect("`terms` is an array");
    assert_eq!(
        terms.len(),
        4,
        "the four-bar's loop runs through its 4 joints: {v}"
    );
    let mut seen: Vec<&str> = terms
        .iter()
        .map(|t| {
            let sign = int(t, "sign");
            assert!(sign == 1 || sign == -1, "sign {sign} in {t}");
            field(t, "joint").as_str().expect("joint id")
        })
        .collect();
    seen.sort_unstable();
    let mut all = ids.to_vec();
    all.sort_unstable();
    assert_eq!(seen, all, "each joint once in the loop");

    // The file's numbers (checked against the text, so this test follows the file).
    let text = read_graph("four-bar.toml");
    for line in [
        "d = 0.10",
        "a = 0.04",
        "b = 0.12",
        "c = 0.09",
        "theta = \"60 deg\"",
        "at = [\"Ax\", \"Ay\", 0]",
        "at = [\"Bx\", \"By\", 0]",
        "at = [\"d\", 0, 0]",
    ] {
        assert!(text.contains(line), "four-bar.toml no longer has `{line}`");
    }
    let (d, a, b, c) = (0.10_f64, 0.04_f64, 0.12_f64, 0.09_f64);
    let theta = 60f64.to_radians();
    let (ax, ay) = (a * theta.cos(), a * theta.sin());
    let e = ((d - ax).powi(2) + ay.powi(2)).sqrt();
    let phi = (-ay).atan2(d - ax);
    let gamma = ((b * b + e * e - c * c) / (2.0 * b * e)).acos();
    let (bx, by) = (ax + b * (phi + gamma).cos(), ay + b * (phi + gamma).sin());
    // The open assembly really closes: |AB| = b and |B O4| = c.
    assert!(((bx - ax).hypot(by - ay) - b).abs() < 1e-12);
    assert!(((bx - d).hypot(by) - c).abs() < 1e-12);
    let at = [[0.0, 0.0, 0.0], [ax, ay, 0.0], [bx, by, 0.0], [d, 0.0, 0.0]];

    let screws = field(&v, "screws")
        .as_array()
        .expect("`screws` is an array");
    assert_eq!(screws.len(), 4, "one screw entry per joint: {v}");
    for ((s, id), p) in screws.iter().zip(ids).zip(at) {
        assert_eq!(field(s, "joint").as_str(), Some(id), "{s}");
        assert_eq!(field(s, "kind").as_str(), Some("revolute"), "{s}");
        let freedoms = field(s, "freedoms").as_array().expect("`freedoms` array");
        assert_eq!(freedoms.len(), 1, "a revolute has one freedom: {s}");
        let symbolic = field(&freedoms[0], "symbolic")
            .as_array()
            .expect("symbolic");
        assert_eq!(symbolic.len(), 6, "{s}");
        let value: Vec<f64> = field(&freedoms[0], "value")
            .as_array()
            .expect("`value` is an array")
            .iter()
            .map(|x| x.as_f64().expect("a number"))
            .collect();
        assert_eq!(value.len(), 6, "{s}");
        let w = [0.0, 0.0, 1.0];
        let pw = cross(p, w);
        let want = [w[0], w[1], w[2], pw[0], pw[1], pw[2]];
        for (got, want) in value.iter().zip(want) {
            assert!(
                (got - want).abs() < 1e-12,
                "joint {id}: {value:?} != {want:?}"
            );
        }
    }
}

#[test]
fn loops_json_follows_param_overrides() {
    let v = run(&[
        "loops",
        &graph("lazy-tongs.toml"),
        "--param",
        "n=12",
        "--format",
        "json",
    ])
    .success()
    .json();
    let loops = field(&v, "loops").as_array().unwrap();
    assert_eq!(loops.len(), 12);
    for (i, l) in loops.iter().enumerate() {
        assert_eq!(uint(l, "loop"), i as u64 + 1);
        assert!(!field(l, "terms").as_array().unwrap().is_empty());
    }
    // One screw entry per joint: 3n + 1.
    assert_eq!(field(&v, "screws").as_array().unwrap().len(), 37);
}

#[test]
fn loops_json_screws_of_a_spatial_loop_are_unit_lines() {
    // Bennett: every revolute screw (ω; p × ω) has |ω| = 1 and ω · v = 0 (pitch 0).
    let v = run(&["loops", &graph("bennett.toml"), "--format", "json"])
        .success()
        .json();
    for s in field(&v, "screws").as_array().unwrap() {
        let f = &field(s, "freedoms").as_array().unwrap()[0];
        let x: Vec<f64> = field(f, "value")
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let norm = (x[0] * x[0] + x[1] * x[1] + x[2] * x[2]).sqrt();
        let pitch = x[0] * x[3] + x[1] * x[4] + x[2] * x[5];
        assert!((norm - 1.0).abs() < 1e-12, "{s}");
        assert!(pitch.abs() < 1e-12, "{s}");
    }
}

// ---------------------------------------------------------------------------------------------
// errors on the command line

#[test]
fn missing_file_is_an_input_error() {
    let dir = TempDir::new("missing");
    let path = dir.path("no-such-graph.toml");
    for command in ["mobility", "loops"] {
        let r = run(&[command, &path]);
        r.input_error(&[&format!("cannot read `{path}`")]);
    }
}

#[test]
fn unknown_param_override_is_an_input_error() {
    for command in ["mobility", "loops"] {
        let r = run(&[command, &graph("lazy-tongs.toml"), "--param", "nosuch=1"]);
        r.input_error(&["the file has no param `nosuch`"]);
        // The help names the params there are.
        assert!(r.stderr.contains("`n`"), "{}", r.describe());
    }
}

#[test]
fn malformed_param_override_is_an_input_error() {
    for p in ["n=", "n", "=5", " = "] {
        let r = run(&["mobility", &graph("lazy-tongs.toml"), "--param", p]);
        r.input_error(&["is not of the form NAME=VALUE"]);
    }
    let r = run(&["loops", &graph("lazy-tongs.toml"), "--param", "n="]);
    r.input_error(&["`--param n=` is not of the form NAME=VALUE"]);
    // A value that does not parse as an expression.
    let r = run(&["mobility", &graph("lazy-tongs.toml"), "--param", "n=2*("]);
    r.input_error(&["`--param n=2*(`"]);
}

#[test]
fn tolerance_outside_0_1_is_an_input_error() {
    let r = run(&["mobility", &graph("bennett.toml"), "--tolerance", "2"]);
    r.input_error(&["--tolerance 2 is not between 0 and 1"]);
    // A negative value needs the `=` form (clap reads `-1` as a flag otherwise).
    for t in ["1", "0", "-1e-9", "NaN", "inf"] {
        let r = run(&[
            "mobility",
            &graph("bennett.toml"),
            &format!("--tolerance={t}"),
        ]);
        r.input_error(&["is not between 0 and 1"]);
    }
    // Not a number at all: clap's own usage error, also exit 2.
    let r = run(&["mobility", &graph("bennett.toml"), "--tolerance", "abc"]);
    assert_eq!(r.status, Some(2), "{}", r.describe());
    assert!(r.stderr.contains("--tolerance"), "{}", r.describe());
}

#[test]
fn usage_errors_exit_2() {
    let r = run(&["frobnicate"]);
    assert_eq!(r.status, Some(2), "{}", r.describe());
    assert!(r.stderr.contains("frobnicate"), "{}", r.describe());
    assert!(r.stderr.contains("--help"), "{}", r.describe());

    let r = run(&["loops", &graph("four-bar.toml"), "--format", "xml"]);
    assert_eq!(r.status, Some(2), "{}", r.describe());
    assert!(r.stderr.contains("text, latex, json"), "{}", r.describe());

    let r = run(&["mobility"]);
    assert_eq!(r.status, Some(2), "no FILE\n{}", r.describe());

    let r = run(&["mobility", &graph("bennett.toml"), "--no-such-flag"]);
    assert_eq!(r.status, Some(2), "{}", r.describe());
}

/// `screwkit loops FILE | head`: a reader that stops early ends the command quietly (by SIGPIPE,
/// as for any Unix filter), never with a "failed printing to stdout" panic.
#[cfg(unix)]
#[test]
fn closed_stdout_is_not_a_panic() {
    use std::os::unix::process::ExitStatusExt;
    const SIGPIPE: i32 = 13; // on Linux and the BSDs; no libc dependency for one number
    for args in [
        &["loops", "graphs/lazy-tongs.toml", "--param", "n=200"][..],
        &[
            "mobility",
            "graphs/lazy-tongs.toml",
            "--param",
            "n=50",
            "--json",
        ][..],
    ] {
        let mut child = screwkit()
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("the screwkit binary runs");
        // Close the read end before the child writes its output.
        drop(child.stdout.take());
        let out = child.wait_with_output().expect("wait for screwkit");
        let stderr = String::from_utf8_lossy(&out.stderr);
        for bad in PANIC_SIGNS {
            assert!(
                !stderr.contains(bad),
                "{args:?}: stderr contains `{bad}`\n{stderr}"
            );
        }
        let quiet = out.status.signal() == Some(SIGPIPE) || out.status.code().is_some();
        assert!(quiet, "{args:?}: ended by {:?}\n{stderr}", out.status);
    }
}

#[test]
fn driving_a_linkage_locked_at_its_reference_names_the_singular_configuration() {
    // Closed form: d = a + b + c folded straight is an isolated point of the configuration
    // space (finite mobility 0), though its screws allow first-order motion.
    let r = run(&[
        "solve",
        "graphs/four-bar-dead-centre.toml",
        "--set",
        "O2=5deg",
    ]);
    r.status(1);
    assert!(
        r.stderr.contains("singular configuration"),
        "{}",
        r.describe()
    );
}

#[test]
fn driving_a_slider_past_its_stroke_names_the_workspace_boundary() {
    // Closed form: the slider's far dead centre has crank and rod collinear, at
    // x = sqrt((r + l)^2 - e^2); the reference has x0 = r cos 45° + sqrt(l^2 - (e - r sin 45°)^2).
    let (r, l, e) = (0.05f64, 0.15f64, 0.02f64);
    let t = 45f64.to_radians();
    let x0 = r * t.cos() + (l * l - (e - r * t.sin()).powi(2)).sqrt();
    let stroke = ((r + l).powi(2) - e * e).sqrt() - x0;
    let r = run(&[
        "solve",
        "graphs/slider-crank.toml",
        "--input",
        "S",
        "--set",
        "S=0.5",
    ]);
    r.status(1);
    let err = &r.stderr;
    assert!(err.contains("workspace boundary"), "{err}");
    let at: f64 = err
        .split("S = ")
        .nth(1)
        .and_then(|s| s.split(':').next())
        .and_then(|s| s.trim().parse().ok())
        .unwrap_or_else(|| panic!("no stopping value in {err}"));
    assert!(
        (at - stroke).abs() < 1e-5,
        "stopped at {at}, the stroke ends at {stroke}"
    );
}

#[test]
fn a02_flat_lists_its_branches_in_json_and_text() {
    // graphs/n-four-bar.toml's header, N = 3 laid flat: freedoms 3N + 1 = 10, rank 2N = 6, first
    // order N + 1 = 4; the motion is N + 1 = 4 curves (branch j: cranks 0 … j-1 flat, the others
    // turn), one-dimensional; along the branches j ≥ 2 (two of them) the rank stays deficient.
    let args = [
        "mobility",
        "graphs/n-four-bar.toml",
        "--param",
        "n=3",
        "--param",
        "theta=0",
    ];
    let mut json = args.to_vec();
    json.push("--json");
    let v = run(&json).success().json();
    assert_fields_in_order(&v, &CONTRACT_FIELDS);
    assert_eq!(uint(&v, "mobility"), 4, "{v}");
    assert_eq!(uint(&v, "finite_mobility"), 1, "{v}");
    assert_eq!(uint(&v, "branches"), 4, "{v}");
    let list = field(&v, "branch_list").as_array().unwrap();
    assert_eq!(list.len(), 4, "{v}");
    let mut deficient = 0;
    for (i, b) in list.iter().enumerate() {
        assert_eq!(uint(b, "branch"), i as u64 + 1);
        assert_eq!(uint(b, "dimension"), 1, "{b}");
        let t = field(b, "tangents").as_array().unwrap();
        // One rate per freedom, by label.
        assert_eq!(t[0].as_object().unwrap().len(), 10, "{b}");
        if field(b, "rank_deficient") == &Value::Bool(true) {
            deficient += 1;
            assert!(uint(b, "first_order_nearby") >= 2, "{b}");
        }
    }
    assert_eq!(deficient, 2, "{v}");
    let r = run(&args);
    r.success();
    for s in ["branch 4 (dimension 1", "rank deficient along it", "stay"] {
        assert!(r.stdout.contains(s), "no `{s}` in\n{}", r.stdout);
    }
}
