//! `screwkit report` end to end: every example graph (the TSDAM files excepted — their
//! reproduction is a report of its own) gives a non-trivial, self-contained index.html.

use std::path::{Path, PathBuf};
use std::process::Command;

fn screwkit(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_screwkit"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("the screwkit binary runs")
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("screwkit-report-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    d
}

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
    let dir = temp_dir("bennett");
    let out = screwkit(&[
        "report",
        "graphs/bennett.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("index.html"));
    assert_report(&dir, "bennett");
    assert!(
        dir.join("motion.csv").is_file(),
        "the Bennett file has an input: a sweep"
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_example_graph_reports() {
    let mut graphs: Vec<PathBuf> =
        std::fs::read_dir(Path::new(env!("CARGO_MANIFEST_DIR")).join("graphs"))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "toml"))
            .filter(|p| {
                !p.file_name()
                    .unwrap()
                    .to_string_lossy()
                    .starts_with("tsdam-")
            })
            .collect();
    graphs.sort();
    assert!(graphs.len() >= 10, "the examples are there");
    for g in &graphs {
        let stem = g.file_stem().unwrap().to_string_lossy().into_owned();
        // Its own prefix: `bennett_report` runs in parallel and owns `bennett`.
        let dir = temp_dir(&format!("every-{stem}"));
        let rel = format!("graphs/{}", g.file_name().unwrap().to_string_lossy());
        let out = screwkit(&["report", &rel, "--out", dir.to_str().unwrap()]);
        assert!(
            out.status.success(),
            "{rel}: exit {:?}\n{}",
            out.status.code(),
            String::from_utf8_lossy(&out.stderr)
        );
        assert_report(&dir, &rel);
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

#[test]
fn params_override_and_bad_input() {
    let dir = temp_dir("tongs");
    let out = screwkit(&[
        "report",
        "graphs/lazy-tongs.toml",
        "--param",
        "n=3",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let html = std::fs::read_to_string(dir.join("index.html")).unwrap();
    assert!(html.contains("set with --param"), "the override is shown");
    std::fs::remove_dir_all(&dir).unwrap();

    let out = screwkit(&[
        "report",
        "graphs/no-such-file.toml",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(out.status.code(), Some(2));
    assert!(!dir.exists(), "nothing written for a bad input");

    // `report` without FILE builds the TSDAM reproduction: tests/tsdam_report.rs checks it
    // (into a temporary directory, never over the committed reports/tsdam/).
}
