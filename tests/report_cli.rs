//! `screwkit report` end to end: every example graph (the TSDAM files excepted — their
//! reproduction is a report of its own) gives a non-trivial, self-contained index.html.

use crate::common;

use common::{TempDir, graph, run};
use screwkit_test_support::graph_files;
use std::path::Path;

#[track_caller]
fn assert_report(dir: &Path, what: &str) {
    let html = std::fs::read_to_string(dir.join("index.html"))
        .unwrap_or_else(|e| panic!("{what}: no index.html in {}: {e}", dir.display()));
    assert!(
        html.len() > 5_000,
        "{what}: index.html is only {} bytes",
        html.len()
    );
    assert!(
        html.trim_end().ends_with("</html>"),
        "{what}: index.html is cut short"
    );
    for part in [
        "Summary",
        "Topology",
        "Loop-closure equations",
        "Mobility",
        "<math",
    ] {
        assert!(html.contains(part), "{what}: `{part}` missing");
    }
    for svg in ["topology.svg", "mechanism.svg", "mobility.svg"] {
        assert!(dir.join(svg).is_file(), "{what}: {svg} missing");
    }
}

#[test]
fn bennett_report() {
    let tmp = TempDir::new("bennett");
    let dir = tmp.join("report");
    let r = run(&[
        "report",
        "graphs/bennett.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    r.success();
    assert!(r.stdout.contains("index.html"), "{}", r.describe());
    assert_report(&dir, "bennett");
    assert!(
        dir.join("motion.csv").is_file(),
        "the Bennett file has an input: a sweep"
    );
}

#[test]
fn every_example_graph_reports() {
    let graphs: Vec<String> = graph_files()
        .into_iter()
        .filter(|name| !name.starts_with("tsdam-"))
        .collect();
    assert!(graphs.len() >= 10, "the examples are there");
    for name in &graphs {
        let tmp = TempDir::new(name.trim_end_matches(".toml"));
        let dir = tmp.join("report");
        let rel = graph(name);
        run(&["report", &rel, "--out", dir.to_str().unwrap()]).success();
        assert_report(&dir, &rel);
    }
}

#[test]
fn params_override_and_bad_input() {
    let tmp = TempDir::new("tongs");
    let dir = tmp.join("report");
    run(&[
        "report",
        "graphs/lazy-tongs.toml",
        "--param",
        "n=3",
        "--out",
        dir.to_str().unwrap(),
    ])
    .success();
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(html.contains("set with --param"), "the override is shown");
    std::fs::remove_dir_all(&dir).unwrap();

    run(&[
        "report",
        "graphs/no-such-file.toml",
        "--out",
        dir.to_str().unwrap(),
    ])
    .status(2);
    assert!(!dir.exists(), "nothing written for a bad input");

    // `report` without FILE builds the TSDAM reproduction: tests/tsdam_report.rs checks it
    // (into a temporary directory, never over the committed reports/tsdam/).
}
