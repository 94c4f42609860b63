//! Exit status and error text of every command, end to end through the binary: 0 on success;
//! 2 for bad usage or input (a missing file, a malformed graph file, a bad flag value) with the
//! message naming the file, `file:line:column` or the flag, and a help line; 1 for a computation
//! that failed, with the reason. On an error stdout stays empty; nothing ever panics or prints
//! a backtrace (the error runs set `RUST_BACKTRACE=1` to be sure).
//!
//! tests/cli.rs has the graph-file error catalogue for `mobility` and `loops`, and the
//! simulate, export, report and sensitivity tests their own success cases; this file runs the
//! same kinds of failure through every command.

use crate::common;

use common::{TempDir, root, run};
use std::path::Path;

const FOUR_BAR: &str = "graphs/four-bar.toml";

/// A good invocation of every command for the graph file `file` (`out`: a directory the report
/// may write).
fn invocations(file: &str, out: &str) -> Vec<(&'static str, Vec<String>)> {
    let v = |a: &[&str]| a.iter().map(|s| s.to_string()).collect::<Vec<_>>();
    vec![
        ("mobility", v(&["mobility", file])),
        ("loops", v(&["loops", file])),
        (
            "solve",
            v(&["solve", file, "--set", "O2=30deg", "--rate", "O2=1"]),
        ),
        (
            "simulate",
            v(&[
                "simulate",
                file,
                "--input",
                "O2",
                "--from",
                "0",
                "--to",
                "10deg",
                "--duration",
                "1",
                "--steps",
                "2",
            ]),
        ),
        ("report", v(&["report", file, "--out", out])),
        ("export", v(&["export", file, "--json"])),
        (
            "tolerance",
            v(&["tolerance", file, "--set", "O2=30deg", "--sigma", "a=0.1mm"]),
        ),
    ]
}

// ---------------------------------------------------------------------------------------------
// success and help

#[test]
fn every_command_succeeds_with_exit_0_and_quiet_stderr() {
    let dir = TempDir::new("ok");
    let out = dir.path("report");
    for (command, args) in invocations(FOUR_BAR, &out) {
        let r = run(&args);
        r.success();
        assert!(r.stderr.is_empty(), "{command}: stderr\n{}", r.describe());
    }
    assert!(Path::new(&out).join("index.html").is_file());
}

#[test]
fn every_command_has_help_with_an_example() {
    for (command, example) in [
        ("solve", "Example: screwkit solve"),
        ("simulate", "Example: screwkit simulate"),
        ("report", "screwkit report graphs/bennett.toml"),
        ("export", "Example: screwkit export"),
        ("tolerance", "Example: screwkit tolerance"),
    ] {
        for args in [vec![command, "--help"], vec!["help", command]] {
            let r = run(&args);
            r.success();
            for s in [format!("Usage: screwkit {command}"), example.to_string()] {
                assert!(r.stdout.contains(&s), "help lacks `{s}`\n{}", r.describe());
            }
        }
    }
    // No command at all builds the TSDAM reproduction (not run here: half a minute); the help
    // says so, and `report` without FILE does the same.
    let r = run(&["--help"]);
    r.success();
    assert!(
        r.stdout.contains("With no command at all"),
        "{}",
        r.describe()
    );
    let r = run(&["report", "--help"]);
    assert!(
        r.stdout.contains("With no FILE it builds the TSDAM"),
        "{}",
        r.describe()
    );
}

// ---------------------------------------------------------------------------------------------
// input errors: exit status 2

#[test]
fn a_missing_file_exits_2_naming_the_path() {
    let dir = TempDir::new("missing");
    let file = dir.path("no-such-graph.toml");
    let out = dir.path("report");
    for (_, args) in invocations(&file, &out) {
        run(&args).input_error(&[&format!("cannot read `{file}`: No such file")]);
    }
    assert!(!Path::new(&out).exists(), "nothing written for a bad input");
}

#[test]
fn a_malformed_graph_file_exits_2_with_file_line_column_and_help() {
    let dir = TempDir::new("malformed");
    let out = dir.path("report");
    let good = std::fs::read_to_string(root().join(FOUR_BAR)).unwrap();
    // (name, text, the text's location of the error, what the message says)
    let cases = [
        (
            "syntax",
            good.replacen("kind = \"revolute\"", "kind = \"revolute", 1),
            "kind = \"revolute",
            "kind = \"revolute".len(),
            "invalid basic string",
        ),
        (
            "unknown-field",
            good.replacen("axis = [0, 0, 1]", "axiss = [0, 0, 1]", 1),
            "axiss",
            0,
            "unknown field `axiss`",
        ),
        (
            "expression",
            good.replacen("a = 0.04", "a = \"0.04*(\"", 1),
            "a = \"0.04*(\"",
            "a = \"0.04*(".len(),
            "expression `0.04*(`: unexpected end of expression",
        ),
    ];
    for (name, text, mark, offset, says) in cases {
        let at = text.find(mark).expect("the edit is in the text") + offset;
        let line = text[..at].matches('\n').count() + 1;
        let col = at - text[..at].rfind('\n').map_or(0, |i| i + 1) + 1;
        let file = dir.write(&format!("{name}.toml"), &text);
        let location = format!("{file}:{line}:{col}");
        for (command, args) in invocations(&file, &out) {
            let r = run(&args);
            r.input_error(&[&format!("{location}: "), says]);
            // The offending line is shown, the place underlined.
            assert!(
                r.stderr.contains(&format!("[{location}]")),
                "{command}\n{}",
                r.describe()
            );
        }
    }
    assert!(!Path::new(&out).exists(), "nothing written for a bad input");
}

/// Bytes that are not UTF-8 are an input error at the first bad one, `file:line:column` with
/// the column in characters (as for every other error), through every command.
#[test]
fn a_graph_file_that_is_not_utf8_exits_2_at_the_bad_byte() {
    let dir = TempDir::new("encoding");
    let out = dir.path("report");
    let good = std::fs::read(root().join(FOUR_BAR)).unwrap();
    // Line 2 is "# Grübler–Kutzbach, Gr" (22 characters, 25 bytes) and then ü in Latin-1.
    let latin1 = [
        b"# four-bar\n# Gr\xC3\xBCbler\xE2\x80\x93Kutzbach, Gr\xFCbler\n",
        &good[..],
    ]
    .concat();
    let mut utf16 = vec![0xFF, 0xFE];
    let text = String::from_utf8(good).unwrap();
    utf16.extend(text.encode_utf16().flat_map(u16::to_le_bytes));
    for (name, bytes, line_col, help) in [
        ("latin1", latin1, "2:23", "save the file as UTF-8"),
        ("utf16", utf16, "1:1", "UTF-16 byte-order mark"),
    ] {
        let file = dir.write_bytes(&format!("{name}.toml"), &bytes);
        let location = format!("{file}:{line_col}");
        let mut runs = invocations(&file, &out);
        runs.push((
            "sweep",
            ["sweep", &file, "--vary", "a=0.03..0.04:2"]
                .map(String::from)
                .to_vec(),
        ));
        for (command, args) in runs {
            let r = run(&args);
            r.input_error(&[&format!("{location}: the file is not UTF-8 text"), help]);
            assert!(
                r.stderr.contains(&format!("[{location}]")),
                "{command}: the line is shown\n{}",
                r.describe()
            );
        }
    }
    assert!(!Path::new(&out).exists(), "nothing written for a bad input");
}

#[test]
fn a_bad_flag_value_exits_2_naming_the_flag() {
    let solve = |extra: &[&str]| -> Vec<String> {
        ["solve", FOUR_BAR]
            .iter()
            .chain(extra)
            .map(|s| s.to_string())
            .collect()
    };
    let simulate = |flag: &str, value: &str| {
        let mut v = vec![
            "simulate",
            FOUR_BAR,
            "--input",
            "O2",
            "--from",
            "0",
            "--to",
            "1",
            "--duration",
            "1",
            "--steps",
            "2",
        ]
        .into_iter()
        .map(String::from)
        .collect::<Vec<_>>();
        match v.iter().position(|a| a == flag) {
            Some(i) => v[i + 1] = value.to_string(),
            None => v.extend([flag.to_string(), value.to_string()]),
        }
        v
    };
    let cases: Vec<(Vec<String>, &[&str])> = vec![
        (
            solve(&["--set", "O2=abc"]),
            &["`--set O2=abc`", "unknown variable `abc`"],
        ),
        (
            solve(&["--set", "O2"]),
            &["`--set O2`", "not of the form J=V"],
        ),
        (
            solve(&["--set", "X=1"]),
            &["`--set X=…`", "`X` is not a joint freedom"],
        ),
        (
            solve(&["--set", "O2=1", "--rate", "Z=1"]),
            &["`--rate Z=…`", "`Z` is not a joint freedom"],
        ),
        (
            solve(&["--set", "O2=1", "--rate", "B=1"]),
            &["`--rate B=…`", "`B` is not an input"],
        ),
        (
            solve(&["--accel", "O2=1/0"]),
            &["`--accel O2=1/0`", "division by zero"],
        ),
        (
            solve(&["--set", "O2=1", "--input", "Q9"]),
            &["`--input Q9`", "`Q9` is not a joint freedom"],
        ),
        (simulate("--steps", "0"), &["--steps 0", "at least 1"]),
        (
            simulate("--duration", "-1"),
            &["--duration -1", "must be positive"],
        ),
        (
            simulate("--from", "abc"),
            &["`--from abc`", "unknown variable"],
        ),
        (simulate("--to", "1/0"), &["`--to 1/0`", "division by zero"]),
        (
            simulate("--profile", "wobble"),
            &["`--profile wobble`", "quintic"],
        ),
        (
            simulate("--input", "Q9"),
            &["`--input Q9`", "`Q9` is not a joint freedom"],
        ),
        (
            simulate("--out", "/nonexistent-screwkit-dir/x.csv"),
            &["--out `/nonexistent-screwkit-dir/x.csv`", "does not exist"],
        ),
        (
            ["report", FOUR_BAR, "--param", "zz=1"]
                .map(String::from)
                .to_vec(),
            &["`--param zz`", "the file has no param `zz`"],
        ),
        (
            ["report", "--param", "a=1"].map(String::from).to_vec(),
            &["--param needs a graph file"],
        ),
        (
            ["report", FOUR_BAR, "--out", "/dev/null/report"]
                .map(String::from)
                .to_vec(),
            &["--out `/dev/null/report`", "cannot write"],
        ),
        (
            ["export", FOUR_BAR, "--json", "--param", "a="]
                .map(String::from)
                .to_vec(),
            &["`--param a=` is not of the form NAME=VALUE"],
        ),
    ];
    for (args, says) in cases {
        run(&args).input_error(says);
    }
    // clap's own usage errors: exit 2, the flag named, nothing on stdout.
    for (args, says) in [
        (simulate("--steps", "abc"), "--steps"),
        (simulate("--steps", "-3"), "--steps"),
        (solve(&["--json=yes"]), "--json"),
        (["export", FOUR_BAR].map(String::from).to_vec(), "--json"),
    ] {
        run(&args).fails(2, &[says]);
    }
}

// ---------------------------------------------------------------------------------------------
// computations that fail: exit status 1

#[test]
fn a_failed_computation_exits_1_with_the_reason() {
    let dir = TempDir::new("fail");
    let csv = dir.path("rocker.csv");
    let cases: Vec<(Vec<&str>, &[&str])> = vec![
        // The rocker of the crank-rocker is driven past its extreme position (crank and coupler
        // collinear, about 59° on from the reference).
        (
            vec!["solve", FOUR_BAR, "--input", "O4", "--set", "O4=80deg"],
            &[
                "the position solve stopped at O4 = 1.03",
                "workspace boundary",
            ],
        ),
        (
            vec![
                "simulate",
                FOUR_BAR,
                "--input",
                "O4",
                "--from",
                "0",
                "--to",
                "120deg",
                "--duration",
                "1",
                "--steps",
                "20",
                "--out",
                &csv,
            ],
            &[
                "the simulation stopped at t = 0.5 s",
                "workspace boundary",
                "nothing was written",
            ],
        ),
        // A stretched four-bar driven by two independent inputs: first-order motion, none at
        // second order.
        (
            vec![
                "solve",
                "graphs/four-bar-dead-centre.toml",
                "--input",
                "O2,A",
                "--set",
                "O2=0",
                "--set",
                "A=0",
                "--rate",
                "O2=1",
            ],
            &[
                "singular to second order",
                "Lie-bracket",
                "rank 2",
                "relative residual",
            ],
        ),
        // Rigid (a perturbed Bennett loop): its input cannot move it.
        (
            vec!["solve", "graphs/bennett-perturbed.toml", "--set", "J1=1deg"],
            &["cannot all be met", "not independent"],
        ),
        // Too large for the dense solver where only it will do: exact sensitivities.
        (
            vec![
                "solve",
                "graphs/lazy-tongs.toml",
                "--param",
                "n=600",
                "--set",
                "S=0.001",
                "--sensitivity",
                "s",
            ],
            &["too large for the dense solver", "3600×1801"],
        ),
    ];
    for (args, says) in cases {
        let r = run(&args);
        r.fails(1, says);
        assert!(
            r.stderr.contains(&args[1].to_string()),
            "the file is named\n{}",
            r.describe()
        );
    }
    assert!(!Path::new(&csv).exists(), "no partial CSV");
}

/// J1 = +60° folds the Bennett linkage flat (θ1 = π, θ2 = 0). It is not singular: the passive
/// accelerations pass through zero there, and the bias that should be zero is roundoff — which
/// used to fail as "the inputs are not independent". The CLI now solves it: the velocity is
/// Bennett's closed form dθ2/dθ1 = −K, K = sin((β + α)/2) / sin((β − α)/2), and the
/// accelerations vanish.
#[test]
fn bennett_at_its_fold_solves_velocity_and_acceleration() {
    let r = run(&[
        "solve",
        "graphs/bennett.toml",
        "--set",
        "J1=60deg",
        "--rate",
        "J1=1",
        "--json",
    ]);
    r.success();
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    let (alpha, beta) = (40f64.to_radians(), 70f64.to_radians());
    let k = ((beta + alpha) / 2.0).sin() / ((beta - alpha) / 2.0).sin();
    let joint = |id: &str, what: &str| v["joints"][id][what].as_f64().unwrap();
    assert!((joint("J2", "qd") + k).abs() < 1e-9, "{}", r.stdout);
    assert!((joint("J4", "qd") - k).abs() < 1e-9, "{}", r.stdout);
    for id in ["J2", "J3", "J4"] {
        assert!(joint(id, "qdd").abs() < 1e-9, "{id}: {}", r.stdout);
    }
    // And a regular pose, for comparison.
    run(&[
        "solve",
        "graphs/bennett.toml",
        "--set",
        "J1=30deg",
        "--rate",
        "J1=1",
        "--accel",
        "J1=0.5",
    ])
    .success();
}

#[test]
fn mobility_beyond_the_dense_limit_is_sparse_and_says_what_it_skips() {
    // 600 cells: a 3600×1801 matrix, above the 1e6 entries of the dense rank decision. Closed
    // form (the file's header): mobility 1 for every n.
    let r = run(&[
        "mobility",
        "graphs/lazy-tongs.toml",
        "--param",
        "n=600",
        "--json",
    ]);
    assert_eq!(r.status, Some(0), "{}", r.describe());
    let v: serde_json::Value = serde_json::from_str(&r.stdout).unwrap();
    assert_eq!(v["mobility"], 1);
    assert_eq!(v["method"], "sparse shift-invert");
    assert!(v["finite_mobility"].is_null());
    assert!(
        v["finite_mobility_note"]
            .as_str()
            .unwrap()
            .contains("not analysed")
    );
}
