//! Helpers the workspace's tests share, written once: the example graph files ([`graphs`]) and
//! the planar four-bar's closed form ([`four_bar`]), the independent truth several kinematics
//! tests check the solver against, reproducible test vectors ([`noise`]), and the check that a
//! crate's one integration-test binary declares every test file ([`binary`]), and a test run alone
//! in a child process ([`child`]).
//!
//! A dev-dependency only (`publish = false`): no library crate depends on it. The CLI's
//! end-to-end harness lives in `tests/common/mod.rs` instead, because only the top-level
//! package's tests know where the built `screwkit` binary is (`CARGO_BIN_EXE_screwkit`).

#![deny(missing_docs)]

pub mod binary;
pub mod child;
pub mod four_bar;
pub mod graphs;
pub mod noise;

pub use binary::unlisted_test_files;
pub use child::run_ignored_test_alone;
pub use four_bar::{FourBar, Pose};
pub use graphs::{
    graph_files, graph_path, graphs_dir, kinematics, kinematics_of, load_graph, overrides,
    read_graph,
};
pub use noise::noise;
