//! The example graph files in `graphs/` at the workspace root, found and loaded the same way by
//! every crate's tests (each crate's `CARGO_MANIFEST_DIR` differs; this crate's is fixed).

use screwkit_graph::{Mechanism, ParamOverride, Source, Topology, load};
use screwkit_kinematics::Kinematics;
use std::path::{Path, PathBuf};

/// `graphs/` at the workspace root.
pub fn graphs_dir() -> PathBuf {
    let crates = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("crates/test-support is inside crates/");
    crates
        .parent()
        .expect("crates/ is inside the workspace")
        .join("graphs")
}

/// The path of the example `name`, e.g. `graph_path("four-bar.toml")`.
pub fn graph_path(name: &str) -> PathBuf {
    graphs_dir().join(name)
}

/// The text of the example `name`; panics naming the path when it cannot be read.
pub fn read_graph(name: &str) -> String {
    let path = graph_path(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// The file names of every example (`*.toml` in `graphs/`), sorted.
pub fn graph_files() -> Vec<String> {
    let dir = graphs_dir();
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.expect("readable directory entry").file_name())
        .map(|n| n.into_string().expect("UTF-8 file name"))
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    names
}

/// `--param NAME=VALUE` overrides, parsed; a malformed one is the test's own mistake: a panic.
pub fn overrides(params: &[&str]) -> Vec<ParamOverride> {
    params
        .iter()
        .map(|p| ParamOverride::parse(p).unwrap_or_else(|e| panic!("`{p}`: {e:?}")))
        .collect()
}

/// The example `name` loaded with the `params` overrides. The source is named `graphs/NAME`,
/// as the CLI run from the workspace root names it (reports print it). A file that does not
/// load panics with the whole graph error (kind, span and help).
pub fn load_graph(name: &str, params: &[&str]) -> Mechanism {
    let source = Source::new(format!("graphs/{name}"), read_graph(name));
    load(&source, &overrides(params)).unwrap_or_else(|e| panic!("{name}: {e:?}"))
}

/// The kinematics of a loaded mechanism, on its own topology (fundamental cycle basis).
pub fn kinematics_of(m: &Mechanism) -> Kinematics {
    Kinematics::new(m, &Topology::new(m)).unwrap_or_else(|e| panic!("{}: {e}", m.file))
}

/// The kinematics of the example `name` with the `params` overrides.
pub fn kinematics(name: &str, params: &[&str]) -> Kinematics {
    kinematics_of(&load_graph(name, params))
}
