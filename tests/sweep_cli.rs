//! `screwkit sweep`: a parameter sweep run in parallel, checked end to end against the built
//! binary — against closed forms the example files state in their header comments (lazy tongs:
//! mobility 1 for every cell count; the TSDAM ring: mobility 1 and 9N + 1 loops for N units),
//! for the sweep order under parallel completion, for failing configurations (a row each, exit
//! status 1), for bad usage (exit status 2) and for CSV quoting (read back with an RFC 4180
//! reader written here).

use crate::common;

use common::{TempDir, flatten, int, read_csv, root, run, uint};

/// The CSV as maps from the header's column names, checking every record has every column.
fn csv_rows(text: &str) -> Vec<std::collections::HashMap<String, String>> {
    let records = read_csv(text);
    let (head, body) = records.split_first().expect("a header row");
    body.iter()
        .map(|r| {
            assert_eq!(r.len(), head.len(), "a record of {} fields: {r:?}", r.len());
            head.iter().cloned().zip(r.iter().cloned()).collect()
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------

/// graphs/lazy-tongs.toml, header: mobility 1 for every n; bodies 2n + 2, joints 3n + 1, n loops,
/// rank 3n, 3n redundant constraints, Grübler–Kutzbach 1 − 3n.
#[test]
fn lazy_tongs_have_mobility_one_for_every_cell_count() {
    let r = run(&[
        "sweep",
        "graphs/lazy-tongs.toml",
        "--vary",
        "n=1..24",
        "--format",
        "json",
    ]);
    let v = r.status(0).json();
    assert_eq!(v["task"], "mobility");
    assert_eq!(uint(&v, "configurations"), 24);
    assert_eq!(uint(&v, "failed"), 0);
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 24);
    for (i, row) in rows.iter().enumerate() {
        let n = i as u64 + 1;
        assert_eq!(uint(&row["params"], "n"), n, "{row}");
        assert_eq!(row["status"], "ok", "{row}");
        assert_eq!(uint(row, "mobility"), 1, "n = {n}: {row}");
        assert_eq!(uint(row, "bodies"), 2 * n + 2, "{row}");
        assert_eq!(uint(row, "joints"), 3 * n + 1, "{row}");
        assert_eq!(uint(row, "loops"), n, "{row}");
        assert_eq!(uint(row, "rank"), 3 * n, "{row}");
        assert_eq!(uint(row, "redundant_constraints"), 3 * n, "{row}");
        assert_eq!(int(row, "gruebler_kutzbach"), 1 - 3 * n as i64, "{row}");
        // The rank gap of every decision: kept values far above dropped ones.
        let kept = row["smallest_kept_sigma"].as_f64().expect("kept σ");
        let dropped = row["largest_dropped_sigma"].as_f64().expect("dropped σ");
        assert!(
            kept > 1e6 * dropped,
            "n = {n}: kept {kept}, dropped {dropped}"
        );
        assert!(row["time_s"].as_f64().is_some_and(|t| t >= 0.0), "{row}");
    }
}

/// graphs/tsdam-ring.toml, header: for N units bodies 16N, joints 25N, loops 9N + 1, rank
/// 25N − 1, mobility 1, redundant 29N + 7, Grübler–Kutzbach −29N − 6. Read from the CSV.
#[test]
fn tsdam_rings_of_6_to_9_units_have_mobility_one_and_9n_plus_1_loops() {
    let r = run(&[
        "sweep",
        "graphs/tsdam-ring.toml",
        "--vary",
        "units=6..9",
        "--format",
        "csv",
    ]);
    r.status(0);
    let rows = csv_rows(&r.stdout);
    assert_eq!(rows.len(), 4, "{}", r.describe());
    for (row, n) in rows.iter().zip(6i64..) {
        let get = |k: &str| -> i64 {
            row[k]
                .parse()
                .unwrap_or_else(|_| panic!("`{k}` = `{}` in {row:?}", row[k]))
        };
        assert_eq!(get("param:units"), n);
        assert_eq!(row["status"], "ok");
        assert_eq!(row["error"], "");
        assert_eq!(get("mobility"), 1, "N = {n}");
        assert_eq!(get("loops"), 9 * n + 1, "N = {n}");
        assert_eq!(get("bodies"), 16 * n);
        assert_eq!(get("joints"), 25 * n);
        assert_eq!(get("freedoms"), 25 * n);
        assert_eq!(get("rank"), 25 * n - 1);
        assert_eq!(get("redundant_constraints"), 29 * n + 7);
        assert_eq!(get("gruebler_kutzbach"), -29 * n - 6);
        assert!(row["time_s"].parse::<f64>().is_ok_and(|t| t >= 0.0));
    }
}

/// The expensive configurations first, on two workers: the cheap ones finish first, and the rows
/// still come in the order of the --vary list, in every format; and the numbers do not depend on
/// the number of workers.
#[test]
fn rows_come_in_sweep_order_whatever_finishes_first() {
    let order = [90u64, 1, 60, 2, 40, 3, 20, 4, 10, 5];
    let list = order.map(|n| n.to_string()).join(",");
    let vary = format!("n={list}");
    let args = |jobs: &str, format: &str| {
        run(&[
            "sweep",
            "graphs/lazy-tongs.toml",
            "--vary",
            &vary,
            "--jobs",
            jobs,
            "--format",
            format,
        ])
    };
    let json = args("2", "json");
    let v = json.status(0).json();
    let got: Vec<u64> = v["rows"]
        .as_array()
        .expect("rows")
        .iter()
        .map(|r| uint(&r["params"], "n"))
        .collect();
    assert_eq!(got, order);

    let csv = args("2", "csv");
    let got: Vec<String> = csv_rows(&csv.status(0).stdout)
        .iter()
        .map(|r| r["param:n"].clone())
        .collect();
    assert_eq!(got, order.map(|n| n.to_string()));

    let table = args("2", "table");
    let got: Vec<&str> = table
        .status(0)
        .stdout
        .lines()
        .skip(2)
        .map(|l| l.split_whitespace().next().unwrap_or(""))
        .collect();
    assert_eq!(got, order.map(|n| n.to_string()));

    // The same numbers with one worker (all but the times).
    let one = args("1", "csv");
    let without_time = |text: &str| -> Vec<Vec<(String, String)>> {
        csv_rows(text)
            .into_iter()
            .map(|r| {
                let mut r: Vec<_> = r.into_iter().filter(|(k, _)| k != "time_s").collect();
                r.sort();
                r
            })
            .collect()
    };
    assert_eq!(
        without_time(&one.status(0).stdout),
        without_time(&csv.stdout)
    );
}

/// n = 0 is refused by the file (a module count of 0): its row says so, the other rows are
/// computed, the exit status is 1 and stderr names the failed configuration.
#[test]
fn a_failing_configuration_is_a_row_with_its_error() {
    let r = run(&[
        "sweep",
        "graphs/lazy-tongs.toml",
        "--vary",
        "n=0..3",
        "--format",
        "json",
    ]);
    let v = r.status(1).json();
    assert_eq!(uint(&v, "failed"), 1);
    assert_eq!(uint(&v, "ok"), 3);
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows.len(), 4);
    assert_eq!(rows[0]["status"], "invalid");
    let e = rows[0]["error"].as_str().expect("an error message");
    assert!(
        e.contains("graphs/lazy-tongs.toml:") && e.contains("count must be a whole number"),
        "{e}"
    );
    assert!(rows[0].get("mobility").is_none());
    for row in &rows[1..] {
        assert_eq!(row["status"], "ok");
        assert_eq!(uint(row, "mobility"), 1);
        assert!(row.get("error").is_none());
    }
    let flat = r.flat_stderr();
    assert!(
        flat.contains("1 of 4 configurations failed") && flat.contains("n=0"),
        "{}",
        r.describe()
    );

    // The table keeps the row too, with its message, in its place.
    let t = run(&["sweep", "graphs/lazy-tongs.toml", "--vary", "n=0..3"]);
    t.status(1);
    let lines: Vec<&str> = t.stdout.lines().collect();
    assert_eq!(lines.len(), 6, "{}", t.describe());
    assert!(
        lines[2]
            .trim_start()
            .starts_with("0  invalid: graphs/lazy-tongs.toml:"),
        "{}",
        t.describe()
    );
}

/// --task solve: a four-bar whose coupler is too short to reach the crank angle fails with the
/// solver's reason; the others converge. And the TSDAM ring deploys a little for N = 6, 7.
#[test]
fn solve_sweeps_report_convergence_or_why_not() {
    let r = run(&[
        "sweep",
        "graphs/four-bar.toml",
        "--task",
        "solve",
        "--set",
        "O2=90deg",
        "--vary",
        "b=0.02,0.12",
        "--format",
        "json",
    ]);
    let v = r.status(1).json();
    let rows = v["rows"].as_array().expect("rows");
    assert_eq!(rows[0]["converged"], false);
    assert_eq!(rows[0]["status"], "failed");
    assert!(
        rows[0]["error"]
            .as_str()
            .is_some_and(|e| e.contains("the position solve stopped at O2")),
        "{}",
        rows[0]
    );
    assert_eq!(rows[1]["converged"], true);
    assert!(rows[1]["residual"].as_f64().is_some_and(|x| x < 1e-12));
    assert!(uint(&rows[1], "iterations") >= 1 && uint(&rows[1], "steps") >= 1);
    assert!(rows[1]["solve_s"].as_f64().is_some());

    let ring = run(&[
        "sweep",
        "graphs/tsdam-ring.toml",
        "--vary",
        "units=6,7",
        "--task",
        "solve",
        "--set",
        "O#1=0.1",
        "--format",
        "csv",
    ]);
    for row in csv_rows(&ring.status(0).stdout) {
        assert_eq!(row["converged"], "true", "{row:?}");
        assert!(row["residual"].parse::<f64>().is_ok_and(|x| x < 1e-12));
    }
}

#[test]
fn bad_usage_exits_2_with_a_helpful_message() {
    let tongs = "graphs/lazy-tongs.toml";
    let cases: &[(&[&str], &[&str])] = &[
        (
            &["--vary", "n"],
            &["`--vary n`: not of the form NAME=RANGE", "NAME=FROM..TO"],
        ),
        (
            &["--vary", "n=1.."],
            &["`--vary n=1..`: a value is missing"],
        ),
        (&["--vary", "n=1..5:0"], &["the count `0` after `:`"]),
        (&["--vary", "n=1..5/-1"], &["it must be positive"]),
        (
            &["--vary", "n=1..x"],
            &["`--vary n=1..x`", "values are numbers, not params"],
        ),
        (
            &["--vary", "nn=1..3"],
            &[
                "the file has no param `nn`",
                "the params of this file are: n, s, phi",
            ],
        ),
        (
            &["--vary", "s=1..3"],
            &["`s` is 0.05 in the file, not a whole number", "s=1..3:11"],
        ),
        (
            &["--vary", "n=1..3", "--vary", "n=4..5"],
            &["`n` is varied twice"],
        ),
        (
            &["--vary", "n=1..3", "--param", "n=4"],
            &["also fixed by --param"],
        ),
        (
            &["--vary", "n=1..1000", "--vary", "phi=10deg..80deg:1000"],
            &["1000000 configurations", "more than the limit of 100000"],
        ),
        (
            &["--vary", "n=1..3", "--set", "S=0.01"],
            &["--set belongs to --task solve"],
        ),
        (
            &["--vary", "n=1..3", "--tolerance", "2"],
            &["--tolerance 2 is not between 0 and 1"],
        ),
    ];
    for (args, fragments) in cases {
        let mut all = vec!["sweep", tongs];
        all.extend_from_slice(args);
        run(&all).usage_error(fragments);
    }
    // clap's own checks: no --vary at all, --jobs 0, an unknown format.
    for args in [
        &["sweep", tongs][..],
        &["sweep", tongs, "--vary", "n=1..3", "--jobs", "0"],
        &["sweep", tongs, "--vary", "n=1..3", "--format", "xml"],
    ] {
        run(args).status(2);
    }
}

/// Error messages start with the file's path; a path with a comma and quotes must come back
/// from the CSV intact, in the `error` field, with every record the header's width; --out
/// writes the same CSV into a file.
#[test]
fn csv_quotes_fields_with_commas_and_quotes() {
    let dir = TempDir::new("quoting");
    let path = dir.join("tongs, \"quoted\".toml");
    std::fs::copy(root().join("graphs/lazy-tongs.toml"), &path).expect("copy");
    let path = path.display().to_string();
    let out = dir.join("sweep.csv");
    let r = run(&[
        "sweep",
        &path,
        "--vary",
        "n=0..1",
        "--format",
        "csv",
        "--out",
        &out.display().to_string(),
    ]);
    r.status(1);
    assert!(r.stdout.is_empty(), "{}", r.describe());
    let text = std::fs::read_to_string(&out).expect("the --out file");
    assert!(text.contains("tongs, \"\"quoted\"\".toml"), "{text}");
    let rows = csv_rows(&text);
    assert_eq!(rows.len(), 2, "{text}");
    let error = &rows[0]["error"];
    assert!(
        error.starts_with(&format!("{path}:")) && error.contains("count must be a whole number"),
        "{error}"
    );
    assert_eq!(rows[0]["status"], "invalid");
    assert_eq!(rows[1]["status"], "ok");
    assert_eq!(rows[1]["mobility"], "1");
    assert_eq!(rows[1]["error"], "");
}

#[test]
fn help_explains_the_sweep() {
    let r = run(&["sweep", "--help"]);
    r.status(0);
    let flat = flatten(&r.stdout);
    for f in [
        "NAME=FROM..TO:COUNT",
        "at most 100000 configurations",
        "stay single-threaded",
        "Exit status: 0 every configuration succeeded; 1 at least one failed",
        "2 bad usage or input",
        "screwkit sweep graphs/tsdam-ring.toml --vary units=6..48 --jobs 2",
    ] {
        assert!(flat.contains(f), "--help lacks `{f}`\n{}", r.stdout);
    }
}
