//! `screwkit bench`: the user's own benchmark end to end against the built binary — the CSV's
//! promised columns and one row per configuration × task, sane results (every time positive,
//! the mobility that `screwkit mobility` reports), the report's log–log chart, the errors that
//! exit 2, and the peer: the "not installed" line, and the peer path through a fake Python that
//! prints the peer's output format. No assertion on how long anything takes.

use crate::common;

use common::{TempDir, json_of, read_csv, run, screwkit, uint};
use std::collections::HashMap;

/// The CSV as maps from the header's names, with the header itself.
fn csv_rows(text: &str) -> (Vec<String>, Vec<HashMap<String, String>>) {
    let records = read_csv(text);
    let (head, body) = records.split_first().expect("a header row");
    let rows = body
        .iter()
        .map(|r| {
            assert_eq!(r.len(), head.len(), "a record of {} fields: {r:?}", r.len());
            head.iter().cloned().zip(r.iter().cloned()).collect()
        })
        .collect();
    (head.clone(), rows)
}

const COLUMNS: [&str; 15] = [
    "joints",
    "freedoms",
    "loops",
    "task",
    "implementation",
    "runs",
    "min_s",
    "median_s",
    "mean_s",
    "max_s",
    "min_per_joint_s",
    "mobility",
    "agreement",
    "status",
    "note",
];

/// Quick settings: two runs, a short budget.
const QUICK: [&str; 4] = ["--repeats", "2", "--budget", "2"];

fn mobility_of(file: &str, param: &str) -> u64 {
    uint(
        &json_of(&["mobility", file, "--param", param, "--json"]),
        "mobility",
    )
}

#[test]
fn the_ring_gives_one_row_per_size_and_task_with_the_csv_columns_and_a_log_log_report() {
    let dir = TempDir::new("bench-ring");
    let csv = dir.path("ring.csv");
    let report = dir.path("report");
    let mut args = vec![
        "bench",
        "graphs/tsdam-ring.toml",
        "--vary",
        "units=4,6",
        "--peers",
        "off",
        "--csv",
        &csv,
        "--report",
        &report,
    ];
    args.extend(QUICK);
    let r = run(&args);
    r.success();
    assert!(r.stdout.contains("min/joint"), "{}", r.describe());
    let (head, rows) = csv_rows(&std::fs::read_to_string(&csv).expect("the CSV is written"));
    let mut expected = vec!["param:units".to_string()];
    expected.extend(COLUMNS.map(String::from));
    assert_eq!(head, expected);
    assert_eq!(rows.len(), 2 * 4, "one row per configuration × task");
    for (i, row) in rows.iter().enumerate() {
        let units: u64 = row["param:units"].parse().unwrap();
        assert_eq!(units, [4, 6][i / 4]);
        assert_eq!(
            row["task"],
            ["mobility", "position", "motion", "step"][i % 4]
        );
        assert_eq!(row["implementation"], "screwkit");
        assert_eq!(row["status"], "ok", "{row:?}");
        // The ring's header: 25 N joints, 9 N + 1 loops.
        assert_eq!(row["joints"], (25 * units).to_string());
        assert_eq!(row["loops"], (9 * units + 1).to_string());
        for col in ["min_s", "median_s", "mean_s", "max_s", "min_per_joint_s"] {
            let t: f64 = row[col]
                .parse()
                .unwrap_or_else(|_| panic!("{col}: {row:?}"));
            assert!(t > 0.0 && t.is_finite(), "{col} = {t}: {row:?}");
        }
        let min: f64 = row["min_s"].parse().unwrap();
        let max: f64 = row["max_s"].parse().unwrap();
        assert!(min <= max, "{row:?}");
        if row["task"] == "mobility" {
            let expected = mobility_of("graphs/tsdam-ring.toml", &format!("units={units}"));
            assert_eq!(row["mobility"], expected.to_string(), "{row:?}");
        }
    }
    let svg = std::fs::read_to_string(dir.join("report").join("bench.svg")).expect("the chart");
    assert!(svg.starts_with("<svg"), "{svg}");
    assert!(svg.contains("joints (log scale)") && svg.contains("fastest run (s, log scale)"));
    assert!(svg.contains("O(n): slope 1"));
    let html = std::fs::read_to_string(dir.join("report").join("index.html")).unwrap();
    assert!(html.contains("src=\"bench.svg\"") && html.contains("href=\"bench.csv\""));
    let beside = std::fs::read_to_string(dir.join("report").join("bench.csv")).unwrap();
    assert_eq!(csv_rows(&beside).1.len(), 8);
}

#[test]
fn the_lazy_tongs_json_has_every_size_and_the_mobility_of_the_command() {
    let mut args = vec![
        "bench",
        "graphs/lazy-tongs.toml",
        "--vary",
        "n=2..3",
        "--peers",
        "off",
        "--json",
    ];
    args.extend(QUICK);
    let v = json_of(&args);
    assert_eq!(v["param"], "n");
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 2 * 4);
    for row in rows {
        let n = uint(row, "value");
        assert_eq!(uint(row, "joints"), 3 * n + 1, "{row}");
        assert!(row["min_s"].as_f64().unwrap() > 0.0, "{row}");
        if row["task"] == "mobility" {
            let expected = mobility_of("graphs/lazy-tongs.toml", &format!("n={n}"));
            assert_eq!(uint(row, "mobility"), expected, "{row}");
        }
    }
}

#[test]
fn bad_requests_exit_2_and_say_what_to_fix() {
    let ring = "graphs/tsdam-ring.toml";
    run(&["bench", ring, "--vary", "units=4..x"]).input_error(&["`--vary units=4..x`"]);
    run(&["bench", ring, "--vary", "n=2,3"]).input_error(&["the file has no param `n`", "units"]);
    run(&["bench", ring, "--task", "mobility,speed"]).input_error(&[
        "there is no task `speed`",
        "mobility, position, motion and step",
    ]);
    run(&["bench", "graphs/spatial-4r-generic.toml"])
        .input_error(&["drives an input, and the file has no [input]", "--input J"]);
    run(&["bench", ring, "--repeats", "0"]).input_error(&["--repeats 0"]);
    run(&["bench", ring, "--increment", "0"]).input_error(&["`--increment 0`"]);
    run(&["bench", ring, "--increment", "x"]).input_error(&["`--increment x`"]);
    // Mobility alone needs no input.
    let mut args = vec![
        "bench",
        "graphs/spatial-4r-generic.toml",
        "--task",
        "mobility",
        "--peers",
        "off",
    ];
    args.extend(QUICK);
    run(&args).success();
}

#[test]
fn help_teaches_what_is_timed_and_how_to_read_it() {
    let help = run(&["bench", "--help"]).success().stdout.clone();
    for needle in [
        "warm-up",
        "--budget",
        "min/joint",
        "noisy",
        "O(n)",
        "benches/peers/run --help",
    ] {
        assert!(help.contains(needle), "`{needle}` in\n{help}");
    }
}

/// A bench run with the peers looked for in `peers_dir`.
fn bench_with_peers(peers_dir: &str, extra: &[&str]) -> common::Run {
    let mut args = vec!["bench", "graphs/lazy-tongs.toml", "--vary", "n=2,3"];
    args.extend(QUICK);
    args.extend(extra);
    let out = screwkit()
        .env("SCREWKIT_PEERS_DIR", peers_dir)
        .args(&args)
        .output()
        .expect("runs");
    common::Run {
        args: args.iter().map(|a| a.to_string()).collect(),
        status: out.status.code(),
        stdout: String::from_utf8_lossy(&out.stdout).into_owned(),
        stderr: String::from_utf8_lossy(&out.stderr).into_owned(),
    }
}

#[test]
fn without_the_peers_environment_one_line_says_how_to_install_it() {
    let empty = TempDir::new("no-peers");
    let r = bench_with_peers(&empty.path(""), &[]);
    r.success();
    assert!(
        r.stderr.contains("peers: not installed") && r.stderr.contains("benches/peers/run --help"),
        "{}",
        r.describe()
    );
    assert!(!r.stdout.contains("numpy"), "{}", r.describe());
    // Off: not a word about them.
    let r = bench_with_peers(&empty.path(""), &["--peers", "off"]);
    assert!(!r.success().stderr.contains("peers:"), "{}", r.describe());
}

/// A fake peer: a Python stand-in that records its arguments, drains the model on its stdin
/// and prints the peer's output format (a right mobility, a point far from screwkit's).
fn fake_peer(dir: &TempDir, body: &str) -> String {
    std::fs::write(
        dir.join("numpy_peer.py"),
        "# the fake does not read its script\n",
    )
    .unwrap();
    let args = dir.path("args.txt");
    let script = format!(
        "#!/bin/sh\necho \"$@\" >> '{args}'\ncat > '{}'\n{body}\n",
        dir.path("model.json")
    );
    let path = dir.write("python", &script);
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&path, std::fs::Permissions::from_mode(0o755)).unwrap();
    path
}

#[test]
fn the_peers_times_and_agreement_join_the_rows() {
    let dir = TempDir::new("fake-peer");
    let answer = r#"{"linear_algebra": "fake", "mobility": {"mobility": 1, "mean_s": 0.002, "min_s": 0.001, "reps": 3}, "position": {"points": {}, "mean_s": 0.02, "min_s": 0.01, "reps": 4}, "trajectory1000": {"points": {}, "mean_s": 2.0, "min_s": 1.5, "reps": 1}}"#;
    let python = fake_peer(&dir, &format!("echo '{answer}'"));
    let csv = dir.path("out.csv");
    let r = bench_with_peers(&dir.path(""), &["--python", &python, "--csv", &csv]);
    r.success();
    let calls = std::fs::read_to_string(dir.join("args.txt")).unwrap();
    assert_eq!(
        calls.lines().count(),
        2,
        "one call per configuration: {calls}"
    );
    assert!(
        calls.contains("- --tasks mobility,position,trajectory1000 --position-value"),
        "{calls}"
    );
    let model: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("model.json")).unwrap()).unwrap();
    assert_eq!(
        model["inputs"][0], "S",
        "the exported model, on the peer's stdin"
    );
    let (_, rows) = csv_rows(&std::fs::read_to_string(&csv).unwrap());
    assert_eq!(
        rows.len(),
        2 * (4 + 3),
        "screwkit's 4 tasks and the peer's 3, per size"
    );
    let peer: Vec<&HashMap<String, String>> = rows
        .iter()
        .filter(|r| r["implementation"] == "numpy")
        .collect();
    assert_eq!(peer.len(), 6);
    assert_eq!(peer[0]["task"], "mobility");
    assert_eq!(peer[0]["min_s"], "0.001");
    assert_eq!(peer[0]["agreement"], "yes (mobility 1, screwkit 1)");
    assert!(
        peer[1]["agreement"].starts_with("NO (the peer has no point"),
        "{:?}",
        peer[1]
    );
    assert_eq!(peer[2]["task"], "step");
    assert_eq!(peer[2]["min_s"], "0.0015", "trajectory1000 per step");
}

#[test]
fn a_failing_peer_is_one_line_and_screwkit_s_rows_stay() {
    let dir = TempDir::new("failing-peer");
    let python = fake_peer(&dir, "echo 'Traceback: boom' >&2\nexit 3");
    let r = bench_with_peers(&dir.path(""), &["--python", &python]);
    r.success();
    assert!(
        r.stdout
            .contains("peer at n=2: the peer exited with exit status: 3: Traceback: boom"),
        "{}",
        r.describe()
    );
    assert_eq!(r.stdout.matches("screwkit").count(), 8, "{}", r.describe());
}

#[test]
fn a_spent_budget_leaves_the_warm_up_as_the_one_cold_run() {
    let v = json_of(&[
        "bench",
        "graphs/four-bar.toml",
        "--budget",
        "0",
        "--peers",
        "off",
        "--json",
    ]);
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 4);
    for row in rows {
        assert_eq!(uint(row, "runs"), 1, "{row}");
        assert!(row["note"].as_str().unwrap().starts_with("cold"), "{row}");
        assert!(row["min_s"].as_f64().unwrap() > 0.0, "{row}");
    }
}
