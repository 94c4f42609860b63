//! Replays the committed fuzz corpus (`fuzz/corpus/<target>/`) and every saved reproducer
//! (`fuzz/regressions/<target>/`) through the very harness code the cargo-fuzz targets run
//! (`fuzz/harness.rs`), on stable and without libFuzzer, so CI catches a regression the fuzzers
//! once found without a nightly toolchain. `fuzz/run` is the fuzzing itself.

use crate::harness;

use crate::common;

use common::{files_in as files, root};
use screwkit_test_support::{graph_files, graph_path, graphs_dir};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::PathBuf;

/// Reproducers whose fix belongs in `crates/kinematics`, which is being refactored on another
/// branch: they are kept (and fuzzing still reports them) but not replayed until that fix lands.
/// Each entry is `(dir/file, why)`, e.g. `("mobility/crash-…", "…")`; remove it with the fix.
/// (A misspelt entry skips nothing, so the input fails loudly rather than hiding.)
const KNOWN_KINEMATICS_FINDINGS: &[(&str, &str)] = &[];

type Harness = fn(&[u8]);

/// Each directory with the harnesses its files go through. Graph files go through both graph
/// harnesses: the mobility corpus keeps only what adds to the graph corpus's coverage (see
/// `fuzz/run`), so the two together are what the mobility fuzzer covered.
const TARGETS: [(&str, &[(&str, Harness)]); 5] = [
    (
        "graph",
        &[("graph", harness::graph), ("mobility", harness::mobility)],
    ),
    ("expr", &[("expr", harness::expr)]),
    (
        "mobility",
        &[("mobility", harness::mobility), ("graph", harness::graph)],
    ),
    ("urdf", &[("urdf", harness::urdf)]),
    ("mjcf", &[("mjcf", harness::mjcf)]),
];

fn fuzz_dir() -> PathBuf {
    root().join("fuzz")
}

/// Runs every file of `fuzz/<kind>/<target>/` through its harness and fails listing every file
/// that panicked (not just the first), each with its panic message.
fn replay(kind: &str) -> usize {
    let mut failures = Vec::new();
    let mut count = 0;
    for (dir, harnesses) in TARGETS {
        for path in files(&fuzz_dir().join(kind).join(dir)) {
            let name = format!("{dir}/{}", path.file_name().unwrap().to_string_lossy());
            if KNOWN_KINEMATICS_FINDINGS.iter().any(|(n, _)| *n == name) {
                continue;
            }
            let data = std::fs::read(&path).expect("readable corpus file");
            count += 1;
            for &(target, harness) in harnesses {
                if let Err(panic) = catch_unwind(AssertUnwindSafe(|| harness(&data))) {
                    let message = panic
                        .downcast_ref::<String>()
                        .map(String::as_str)
                        .or_else(|| panic.downcast_ref::<&str>().copied())
                        .unwrap_or("(no message)");
                    failures.push(format!("fuzz/{kind}/{name} ({target} harness): {message}"));
                }
            }
        }
    }
    assert!(
        failures.is_empty(),
        "{} of {count} inputs fail:\n{}",
        failures.len(),
        failures.join("\n")
    );
    count
}

#[test]
fn corpus_replays_cleanly() {
    let n = replay("corpus");
    // An empty or misplaced corpus would pass vacuously.
    assert!(n >= 50, "only {n} corpus files under fuzz/corpus");
}

#[test]
fn regressions_replay_cleanly() {
    let n = replay("regressions");
    assert!(n >= 6, "only {n} reproducers under fuzz/regressions");
}

/// The worked examples were the seeds; whatever the corpus keeps of them, they pass too.
#[test]
fn example_graphs_pass_the_graph_harnesses() {
    let examples: Vec<PathBuf> = graph_files().iter().map(|n| graph_path(n)).collect();
    assert!(
        examples.len() >= 20,
        "{} examples in graphs/",
        examples.len()
    );
    for path in examples {
        let data = std::fs::read(&path).expect("readable example");
        harness::graph(&data);
        harness::mobility(&data);
    }
}

/// The URDF and MJCF worked examples (and the MJCF export of every example graph) pass the
/// readers' harnesses, whatever the corpora keep of them.
#[test]
fn example_models_pass_the_import_harnesses() {
    let dir = graphs_dir().join("interop");
    let urdf = std::fs::read_to_string(dir.join("four-bar.urdf")).expect("the URDF example");
    let closures =
        std::fs::read_to_string(dir.join("four-bar.closures.toml")).expect("its closure file");
    harness::urdf(urdf.as_bytes());
    harness::urdf(format!("{urdf}{}{closures}", harness::CLOSURES_SEPARATOR).as_bytes());
    let mjcf = std::fs::read(dir.join("four-bar-connect.xml")).expect("the MJCF example");
    harness::mjcf(&mjcf);
}
