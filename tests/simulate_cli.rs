//! End-to-end tests of `screwkit simulate` against the command-line contract
//! (`shared/design/cli-contract.md`, "simulate"): the CSV's header and rows, `--out`, and the
//! exit status and message of bad invocations and of runs that cannot proceed.

use crate::common;

use common::{TempDir, read_csv, run};

/// Header and rows of a CSV of numbers (read as RFC 4180, so a stray quote fails too).
fn parse_csv(text: &str) -> (Vec<String>, Vec<Vec<f64>>) {
    let mut records = read_csv(text).into_iter();
    let header = records.next().expect("a header row");
    let rows = records
        .map(|r| {
            r.iter()
                .map(|v| v.parse::<f64>().unwrap_or_else(|e| panic!("`{v}`: {e}")))
                .collect::<Vec<f64>>()
        })
        .collect();
    (header, rows)
}

/// The contract's columns for the four-bar: freedoms O2, A, B, O4 and point P.
fn four_bar_header() -> Vec<String> {
    let mut h = vec!["t".to_string()];
    for j in ["O2", "A", "B", "O4"] {
        for c in ["q", "qd", "qdd"] {
            h.push(format!("{c}:{j}"));
        }
    }
    for c in ["x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"] {
        h.push(format!("{c}:P"));
    }
    h
}

const FOUR_BAR: &str = "graphs/four-bar.toml";

#[test]
fn four_bar_csv_follows_the_contract() {
    let n = 40;
    let steps = n.to_string();
    let r = run(&[
        "simulate",
        FOUR_BAR,
        "--input",
        "O2",
        "--from",
        "0",
        "--to",
        "300deg",
        "--duration",
        "2",
        "--steps",
        &steps,
    ]);
    r.status(0);
    let (header, rows) = parse_csv(&r.stdout);
    assert_eq!(header, four_bar_header());
    assert_eq!(rows.len(), n + 1);
    for (k, r) in rows.iter().enumerate() {
        assert_eq!(r.len(), header.len(), "row {k}");
        assert!(r.iter().all(|v| v.is_finite()), "row {k}");
        assert!(
            (r[0] - 2.0 * k as f64 / n as f64).abs() < 1e-15,
            "t of row {k}"
        );
    }
    let (first, last) = (&rows[0], &rows[n]);
    assert_eq!((first[1], first[2], first[3]), (0.0, 0.0, 0.0));
    assert!(
        (last[1] - 300f64.to_radians()).abs() < 1e-14,
        "q:O2 ends at 300°"
    );
    // quintic (the default): at rest at both ends
    assert!(last[2].abs() < 1e-12 && last[3].abs() < 1e-12);
    // the coupler point at the reference (crank at 60°) and at 360° = 0° (closed form:
    // A = (a, 0), B on the circles (A, b) and (O4, c), P at p from A, 30° from A→B)
    let (a, b, c, d, p) = (0.04f64, 0.12f64, 0.09f64, 0.10f64, 0.08f64);
    let e = d - a; // A→O4 along x
    let gamma = ((b * b + e * e - c * c) / (2.0 * b * e)).acos();
    let beta = gamma + 30f64.to_radians();
    let (px, py) = (a + p * beta.cos(), p * beta.sin());
    let ix = header.iter().position(|h| h == "x:P").unwrap();
    assert!((last[ix] - px).abs() < 1e-9 && (last[ix + 1] - py).abs() < 1e-9);
    assert_eq!(last[ix + 2], 0.0, "z:P of a planar linkage");
}

#[test]
fn out_writes_the_same_csv_into_a_file() {
    let dir = TempDir::new("csv");
    let file = dir.join("motion.csv");
    let f = file.to_str().unwrap();
    let args = [
        "simulate",
        FOUR_BAR,
        "--input",
        "O2",
        "--from",
        "-30deg",
        "--to",
        "90deg",
        "--duration",
        "0.5",
        "--steps",
        "8",
        "--profile",
        "cycloidal",
    ];
    let to_stdout = run(&args);
    to_stdout.status(0);
    let mut with_out = args.to_vec();
    with_out.extend(["--out", f]);
    let r = run(&with_out);
    r.status(0);
    assert!(r.stdout.is_empty(), "nothing on stdout with --out");
    assert!(r.stderr.contains("motion.csv"), "says where: {}", r.stderr);
    let text = std::fs::read_to_string(&file).unwrap();
    assert_eq!(text, to_stdout.stdout);
    let (_, rows) = parse_csv(&text);
    assert_eq!(rows.len(), 9);
    assert!((rows[0][1] + 30f64.to_radians()).abs() < 1e-15);
}

#[test]
fn the_input_flag_overrides_the_files_input() {
    // slider-crank.toml drives the crank O; here the slider S drives it, 5 mm inwards.
    let r = run(&[
        "simulate",
        "graphs/slider-crank.toml",
        "--input",
        "S",
        "--from",
        "0",
        "--to",
        "-0.005",
        "--duration",
        "1",
        "--steps",
        "5",
        "--profile",
        "constant",
    ]);
    r.status(0);
    let (header, rows) = parse_csv(&r.stdout);
    let s = header.iter().position(|h| h == "qd:S").unwrap();
    for r in &rows {
        assert!((r[s] + 0.005).abs() < 1e-15, "constant slider rate");
    }
    let o = header.iter().position(|h| h == "qd:O").unwrap();
    assert!(
        rows.iter().all(|r| r[o] != 0.0),
        "the crank is driven by the slider"
    );
}

#[test]
fn bad_invocations_exit_2_with_a_help_line() {
    // a good invocation with one flag's value replaced (or the flag added)
    let base = |extra: &[&'static str]| {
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
            "10",
        ];
        match v.iter().position(|a| *a == extra[0]) {
            Some(i) => v[i + 1] = extra[1],
            None => v.extend_from_slice(extra),
        }
        v
    };
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (base(&["--steps", "0"]), "at least 1"),
        (base(&["--duration", "0"]), "positive"),
        (base(&["--duration", "-2"]), "positive"),
        (base(&["--profile", "sinusoid"]), "quintic"),
        (base(&["--to", "ninety"]), "--to"),
        (
            vec![
                "simulate",
                FOUR_BAR,
                "--input",
                "Q9",
                "--from",
                "0",
                "--to",
                "1",
                "--duration",
                "1",
                "--steps",
                "10",
            ],
            "Q9",
        ),
        (
            vec![
                "simulate",
                "graphs/none.toml",
                "--input",
                "O2",
                "--from",
                "0",
                "--to",
                "1",
                "--duration",
                "1",
                "--steps",
                "10",
            ],
            "cannot read",
        ),
        (base(&["--out", "/nonexistent-dir/x.csv"]), "does not exist"),
    ];
    for (args, says) in cases {
        let r = run(&args);
        // `says` and a help line in stderr, nothing on stdout
        r.fails(2, &[says, "help:"]);
    }
    // a missing required flag: clap's own usage error, also status 2
    let r = run(&["simulate", FOUR_BAR, "--input", "O2"]);
    r.status(2);
    // one input cannot drive the two-freedom five-bar: an input error, before any sample
    let r = run(&[
        "simulate",
        "graphs/five-bar.toml",
        "--input",
        "O1",
        "--from",
        "0",
        "--to",
        "0.5",
        "--duration",
        "1",
        "--steps",
        "10",
    ]);
    r.status(2);
    assert!(r.flat_stderr().contains("t = 0 s"), "{}", r.stderr);
}

#[test]
fn a_run_past_the_stroke_exits_1_says_when_and_writes_nothing() {
    let dir = TempDir::new("csv");
    let file = dir.join("stroke.csv");
    let r = run(&[
        "simulate",
        "graphs/slider-crank.toml",
        "--input",
        "S",
        "--from",
        "0",
        "--to",
        "0.05",
        "--duration",
        "1",
        "--steps",
        "50",
        "--profile",
        "constant",
        "--out",
        file.to_str().unwrap(),
    ]);
    r.status(1);
    let err = r.flat_stderr();
    // the slider reaches its dead centre 14.43 mm out, at t = 0.2886 s: sample 15 (t = 0.3 s)
    assert!(err.contains("t = 0.3 s"), "{err}");
    assert!(err.contains("nothing was written"), "{err}");
    assert!(!err.contains("NaN") && !err.contains("inf"), "{err}");
    assert!(!file.exists(), "no partial file");
    assert!(r.stdout.is_empty());
}

#[test]
fn help_teaches_the_profiles_and_the_columns() {
    let r = run(&["simulate", "--help"]);
    r.status(0);
    for word in [
        "quintic",
        "cycloidal",
        "trapezoid",
        "triangular",
        "constant",
        "q:ID",
        "Example:",
    ] {
        assert!(r.stdout.contains(word), "--help lacks `{word}`");
    }
}
