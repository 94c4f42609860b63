//! The committed `reports/tsdam/` is exactly what `screwkit report` (no FILE) writes: the same
//! files with the same bytes. Regenerating runs the 12-unit ring deployment (about a minute in
//! a test build); if this fails after a change, rebuild the report with `cargo run --release`
//! and commit it.

mod common;

use common::{TempDir, files_in, root, run};
use std::collections::BTreeMap;
use std::path::Path;

/// The report's files by name (not the screenshots' folder: reports/screenshot.sh makes those,
/// and they are not part of the report).
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    files_in(dir)
        .into_iter()
        .map(|path| {
            let name = path.file_name().unwrap().to_string_lossy().to_string();
            (name, std::fs::read(&path).unwrap())
        })
        .collect()
}

#[test]
fn committed_tsdam_report_is_what_the_command_produces() {
    let committed = root().join("reports/tsdam");
    let tmp = TempDir::new("tsdam");
    let fresh = tmp.join("report");
    run(&["report", "--out", fresh.to_str().unwrap()]).success();
    let (a, b) = (files(&committed), files(&fresh));
    let names_a: Vec<&String> = a.keys().collect();
    let names_b: Vec<&String> = b.keys().collect();
    assert_eq!(
        names_a, names_b,
        "the committed report has other files than the command writes"
    );
    for (name, bytes) in &a {
        assert!(
            bytes == &b[name],
            "reports/tsdam/{name} differs from what `screwkit report` writes now: run `cargo run --release` and commit the report"
        );
    }
    for required in ["index.html", "node-stats.csv", "audit.csv"] {
        assert!(a.contains_key(required), "{required} missing");
    }
}
