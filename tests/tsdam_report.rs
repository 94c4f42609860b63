//! The committed `reports/tsdam/` is what `screwkit report` (no FILE) writes: the same files,
//! the same text, and the same numbers to 1e-12 relative ([`numeric_diff`]; bytes would fail
//! on a machine whose SIMD kernels or libm move the last bits). Regenerating runs the 12-unit
//! ring deployment (seconds in a test build); if this fails after a change, rebuild the report
//! with `cargo run --release` and commit it. That the committed numbers are right is checked
//! independently, against the closed form, by crates/deployable/tests/committed_report.rs.

use crate::common;
use crate::numeric_diff;

use common::{TempDir, files_in, root, run};
use numeric_diff::{Tolerance, compare};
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
        let (committed, fresh) = (std::str::from_utf8(bytes), std::str::from_utf8(&b[name]));
        let (Ok(committed), Ok(fresh)) = (committed, fresh) else {
            panic!("reports/tsdam/{name} is not UTF-8 text");
        };
        if let Err(m) = compare(committed, fresh, Tolerance::REPORT) {
            panic!(
                "reports/tsdam/{name} differs from what `screwkit report` writes now ({m}): run `cargo run --release` and commit the report"
            );
        }
    }
    for required in ["index.html", "node-stats.csv", "audit.csv"] {
        assert!(a.contains_key(required), "{required} missing");
    }
}
